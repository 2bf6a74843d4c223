//! Modality of a case's samples: modes of a KDE with their topographic prominence and the
//! valley between them, Sarle's bimodality coefficient, and Hartigan's dip test.
//!
//! The paper's criterion (Delaune et al. 2000): a pdf of W̄ well centred on one value makes a
//! test suitable; two peaks with a near-empty valley between them make it unsuitable.
//!
//! Every function is pure and total: no panics on any input, and the same result on every
//! machine and thread count (sequential loops in a fixed order). Non-finite values (NaN,
//! ±∞) of a data slice are removed first; n is the number of finite values.

use crate::analysis::pdf::Kde;
use crate::rng::{open01, stream};
use serde::Serialize;

/// One mode of a density.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct Peak {
    /// Position (the middle of the peak's plateau when several grid points share the top).
    #[serde(deserialize_with = "super::nullable::f64")]
    pub x: f64,
    /// Density at the peak (1/data unit).
    #[serde(deserialize_with = "super::nullable::f64")]
    pub density: f64,
    /// Topographic prominence (density units), see [`kde_modes`].
    #[serde(deserialize_with = "super::nullable::f64")]
    pub prominence: f64,
}

/// The modes of a density and the deepest valley between them ([`kde_modes`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeAnalysis {
    /// peaks whose prominence ≥ threshold × highest density
    pub count: usize,
    /// those peaks, ascending x
    pub peaks: Vec<Peak>,
    /// deepest valley between consecutive retained peaks, as valley density / lower of the
    /// two peak densities (None with < 2 peaks); 0 = empty valley
    pub valley_ratio: Option<f64>,
    /// position of that valley (middle of its flat bottom if several grid points share it)
    pub valley_x: Option<f64>,
    /// every valley between consecutive retained peaks, ascending x (the deepest is
    /// `valley_ratio` at `valley_x`); not written to the run folder
    #[serde(skip)]
    pub valleys: Vec<Valley>,
}

/// The lowest point of the density between two consecutive retained peaks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Valley {
    /// Position (middle of its flat bottom if several grid points share it).
    pub x: f64,
    /// Valley density / lower of the two peak densities (0 = empty valley, 1 = no dip).
    pub ratio: f64,
}

/// Modes of a density given on a grid (a [`Kde`]), kept when their topographic prominence
/// is at least `prominence` × the highest density (e.g. 0.05).
///
/// - Peaks: the local maxima of the density sequence; a plateau of equal values higher than
///   both neighbours is one peak, and an end of the grid counts when its neighbour is lower.
/// - Prominence: walking from the peak to each side until ground strictly higher than the
///   peak, the saddle on that side is the lowest density passed; the prominence is the
///   height above the higher of the two saddles (a side without higher ground does not
///   count). The highest peak's prominence is its height. Equal heights are ranked by
///   position (the leftmost counts as higher), so two equal peaks do not both get their full
///   height. Computed with monotone stacks: O(m) plus sorting the peaks (m grid points).
/// - Valley: for each pair of consecutive retained peaks, the lowest density strictly
///   between them divided by the lower of the two peak densities; the smallest ratio (the
///   first in x on ties) is reported with its position.
///
/// The grid is taken as given (ascending for a [`Kde`]); only the first min(grid, density)
/// points are used; non-finite densities count as 0. A NaN or negative `prominence` counts
/// as 0 (every local maximum kept); above 1 nothing is kept. With no point of positive
/// density the result has count 0 and no peaks.
pub fn kde_modes(kde: &Kde, prominence: f64) -> ModeAnalysis {
    let m = kde.grid.len().min(kde.density.len());
    let grid = &kde.grid[..m];
    let d: Vec<f64> = kde.density[..m]
        .iter()
        .map(|&v| if v.is_finite() { v } else { 0.0 })
        .collect();
    let empty = ModeAnalysis {
        count: 0,
        peaks: Vec::new(),
        valley_ratio: None,
        valley_x: None,
        valleys: Vec::new(),
    };
    let top = d.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b));
    if top <= 0.0 {
        return empty;
    }
    // plateaus [l, r] that are local maxima
    let mut plateaus: Vec<(usize, usize)> = Vec::new();
    let mut i = 0;
    while i < m {
        let mut r = i;
        while r + 1 < m && d[r + 1] == d[i] {
            r += 1;
        }
        if (i == 0 || d[i - 1] < d[i]) && (r == m - 1 || d[r + 1] < d[i]) {
            plateaus.push((i, r));
        }
        i = r + 1;
    }
    // priority of each point: peaks ranked by (height desc, position asc), others 0
    let np = plateaus.len();
    let mut order: Vec<usize> = (0..np).collect();
    order.sort_by(|&a, &b| {
        d[plateaus[b].0]
            .total_cmp(&d[plateaus[a].0])
            .then(a.cmp(&b))
    });
    let mut prio = vec![0usize; m];
    for (rank, &p) in order.iter().enumerate() {
        let (l, r) = plateaus[p];
        prio[l..=r].fill(np - rank);
    }
    let higher = |a: usize, b: usize| d[a] > d[b] || (d[a] == d[b] && prio[a] > prio[b]);
    let left = saddles_to_higher(0..m, m, &d, &higher);
    let right = saddles_to_higher((0..m).rev(), m, &d, &higher);

    let threshold = prominence.max(0.0) * top; // NaN.max(0) = 0
    let kept: Vec<(usize, usize, Peak)> = plateaus
        .iter()
        .filter_map(|&(l, r)| {
            let h = d[l];
            let saddle = match (left[l], right[r]) {
                (None, None) => None,
                (Some(a), None) => Some(a),
                (None, Some(b)) => Some(b),
                (Some(a), Some(b)) => Some(a.max(b)),
            };
            let prom = saddle.map_or(h, |s| h - s);
            (prom >= threshold).then(|| {
                let peak = Peak {
                    x: 0.5 * (grid[l] + grid[r]),
                    density: h,
                    prominence: prom,
                };
                (l, r, peak)
            })
        })
        .collect();

    let mut valleys: Vec<Valley> = Vec::new();
    for w in kept.windows(2) {
        let ((_, ra, pa), (lb, _, pb)) = (&w[0], &w[1]);
        let (a, b) = (ra + 1, *lb);
        if a >= b {
            continue;
        }
        let mut i0 = a;
        for i in a..b {
            if d[i] < d[i0] {
                i0 = i;
            }
        }
        let mut i1 = i0;
        while i1 + 1 < b && d[i1 + 1] == d[i0] {
            i1 += 1;
        }
        valleys.push(Valley {
            x: 0.5 * (grid[i0] + grid[i1]),
            ratio: d[i0] / pa.density.min(pb.density),
        });
    }
    // the deepest valley, the first in x on ties
    let deepest = valleys.iter().fold(None::<Valley>, |best, v| match best {
        Some(b) if b.ratio <= v.ratio => Some(b),
        _ => Some(*v),
    });
    ModeAnalysis {
        count: kept.len(),
        peaks: kept.into_iter().map(|(_, _, p)| p).collect(),
        valley_ratio: deepest.map(|v| v.ratio),
        valley_x: deepest.map(|v| v.x),
        valleys,
    }
}

/// For each index, visited in `order`: if an earlier-visited point is strictly higher
/// (`higher(j, i)`), the lowest density strictly between the nearest such point and i
/// (+∞ if adjacent); None if there is none. One monotone stack, O(m).
fn saddles_to_higher(
    order: impl Iterator<Item = usize>,
    m: usize,
    d: &[f64],
    higher: &impl Fn(usize, usize) -> bool,
) -> Vec<Option<f64>> {
    let mut out = vec![None; m];
    // (index, lowest density over (index of the entry below, index])
    let mut stack: Vec<(usize, f64)> = Vec::new();
    for i in order {
        let mut between = f64::INFINITY;
        while let Some(&(j, low)) = stack.last() {
            if higher(j, i) {
                break;
            }
            between = between.min(low);
            stack.pop();
        }
        if !stack.is_empty() {
            out[i] = Some(between);
        }
        stack.push((i, between.min(d[i])));
    }
    out
}

/// Sarle's bimodality coefficient as in SAS (Pfister et al. 2013, Front. Psychol. 4:700):
/// BC = (G₁² + 1) / (G₂ + 3(n−1)²/((n−2)(n−3))), with the bias-adjusted sample skewness
/// G₁ = g₁·√(n(n−1))/(n−2) and excess kurtosis G₂ = ((n+1)g₂ + 6)(n−1)/((n−2)(n−3)),
/// where g₁ = m₃/m₂^(3/2), g₂ = m₄/m₂² − 3 from the central moments m_k (divisor n).
/// BC > 5/9 ≈ 0.555 (its value for a uniform distribution) suggests bimodality; a normal
/// distribution gives 1/3.
///
/// Non-finite values are removed first; returns 0 when n < 4 or all values are equal
/// (zero variance). The data are scaled by their largest magnitude first (BC is scale
/// invariant), so that the moments cannot overflow.
pub fn bimodality_coefficient(data: &[f64]) -> f64 {
    let x: Vec<f64> = data.iter().copied().filter(|v| v.is_finite()).collect();
    let n = x.len();
    if n < 4 {
        return 0.0;
    }
    let (lo, hi) = x
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if lo == hi {
        return 0.0;
    }
    let scale = lo.abs().max(hi.abs());
    let nf = n as f64;
    let mut mean = x.iter().map(|v| v / scale).sum::<f64>() / nf;
    mean += x.iter().map(|v| v / scale - mean).sum::<f64>() / nf;
    let (mut m2, mut m3, mut m4) = (0.0, 0.0, 0.0);
    for v in &x {
        let e = v / scale - mean;
        let e2 = e * e;
        m2 += e2;
        m3 += e2 * e;
        m4 += e2 * e2;
    }
    let (m2, m3, m4) = (m2 / nf, m3 / nf, m4 / nf);
    if m2.is_nan() || m2 <= 0.0 {
        return 0.0;
    }
    let g1 = m3 / m2.powf(1.5);
    let g2 = m4 / (m2 * m2) - 3.0;
    let big_g1 = g1 * (nf * (nf - 1.0)).sqrt() / (nf - 2.0);
    let big_g2 = ((nf + 1.0) * g2 + 6.0) * (nf - 1.0) / ((nf - 2.0) * (nf - 3.0));
    let bc = (big_g1 * big_g1 + 1.0)
        / (big_g2 + 3.0 * (nf - 1.0) * (nf - 1.0) / ((nf - 2.0) * (nf - 3.0)));
    if bc.is_finite() { bc } else { 0.0 }
}

/// Hartigan & Hartigan (1985), "The dip test of unimodality", Ann. Statist. 13(1), 70–84:
/// the dip D = inf over unimodal CDFs G of sup_x |F_n(x) − G(x)|, F_n the empirical CDF.
///
/// Algorithm AS 217 (P. M. Hartigan 1985, Appl. Statist. 34(3), 320–325) as in R's
/// `diptest::dip` (Maechler's C translation, with the 1994 loop fix and Yong Lu's 2003
/// correction), default `min.is.0 = FALSE`: the data are sorted once; the change points of
/// the greatest convex minorant (GCM) and least concave majorant (LCM) are found by one
/// pass each; the modal interval [low, high] is then shrunk, each cycle taking the largest
/// GCM–LCM distance and the dips of the GCM below and the LCM above it, until it no longer
/// changes. Sort O(n log n), then O(n) per cycle (a few cycles in practice).
///
/// As in R, the fit is compared with both sides of each jump of F_n, so D ≥ 1/(2n):
/// D ∈ [1/(2n), 1/4] for n ≥ 2 (1/(2n) for all-equal values, 1/4 for two equal-size point
/// masses), and D = 1/2 for a single value (the result is clamped to that range, which
/// only matters for data spanning more than ~300 decades). Tied values count as AS 217 counts them: as
/// distinct observations an infinitesimal, equal distance apart (all equal → 1/(2n)).
/// Non-finite values are removed first; no value at all gives 0.
///
/// Checked in the tests against an independent brute force (one LP per slope-peak position
/// over all unimodal broken lines) on 1 200 random samples of n ≤ 8.
pub fn dip(data: &[f64]) -> f64 {
    let mut x: Vec<f64> = data.iter().copied().filter(|v| v.is_finite()).collect();
    x.sort_unstable_by(f64::total_cmp);
    // Exact power-of-two scaling to max |x| ∈ [1/2, 1): the dip is scale invariant, and
    // the products of AS 217 then cannot overflow (|x| near f64::MAX); ordinary data are
    // scaled without any rounding, so the result is the unscaled one bit for bit.
    if let (Some(&a), Some(&b)) = (x.first(), x.last()) {
        let amax = a.abs().max(b.abs());
        if amax > 0.0 {
            let (_, e) = libm::frexp(amax);
            for v in &mut x {
                *v = libm::ldexp(*v, -e);
            }
        }
    }
    dip_sorted(&x)
}

/// [`dip`] of ascending finite values.
fn dip_sorted(sorted: &[f64]) -> f64 {
    let n = sorted.len();
    if n == 0 {
        return 0.0;
    }
    // 1-based as in AS 217: x[1..=n]
    let mut x = Vec::with_capacity(n + 1);
    x.push(0.0);
    x.extend_from_slice(sorted);
    let two_n = 2.0 * n as f64;
    // the dip is accumulated in units of 1/(2n)
    let mut dip = 1.0f64;
    if n < 2 || x[n] == x[1] {
        return dip / two_n;
    }
    let (mn, mj) = hull_links(&x, n);
    let mut gcm = vec![0usize; n + 2];
    let mut lcm = vec![0usize; n + 2];
    let (mut low, mut high) = (1usize, n);
    // each cycle strictly shrinks [low, high], so at most n cycles
    for _ in 0..=n {
        if low >= high {
            break;
        }
        // GCM change points from high down to low
        gcm[1] = high;
        let mut i = 1;
        while gcm[i] > low {
            gcm[i + 1] = mn[gcm[i]];
            i += 1;
        }
        let l_gcm = i;
        // LCM change points from low up to high
        lcm[1] = low;
        i = 1;
        while lcm[i] < high {
            lcm[i + 1] = mj[lcm[i]];
            i += 1;
        }
        let l_lcm = i;
        let (d, ig, ih) = largest_distance(&x, &gcm, l_gcm, &lcm, l_lcm);
        if d < dip {
            break;
        }
        dip = dip.max(majorant_dip(&x, &lcm, ih, l_lcm).max(minorant_dip(&x, &gcm, ig, l_gcm)));
        if low == gcm[ig] && high == lcm[ih] {
            break;
        }
        low = gcm[ig];
        high = lcm[ih];
    }
    // The true value lies in [1/(2n), 1/4]; only data spanning more than ~300 decades
    // (differences below the smallest normal f64 after scaling) can push the floating-point
    // result outside, and are brought back into the range.
    let d = dip / two_n;
    if d.is_nan() {
        0.25
    } else {
        d.clamp(1.0 / two_n, 0.25)
    }
}

fn fi(i: usize) -> f64 {
    i as f64
}

/// The change points of the convex minorant (`mn[j]`: the previous vertex from j) and of
/// the concave majorant (`mj[k]`: the next vertex from k) of the empirical distribution of
/// the 1-based `x[1..=n]` (AS 217).
fn hull_links(x: &[f64], n: usize) -> (Vec<usize>, Vec<usize>) {
    let mut mn = vec![0usize; n + 1];
    let mut mj = vec![0usize; n + 1];
    mn[1] = 1;
    for j in 2..=n {
        mn[j] = j - 1;
        loop {
            let mnj = mn[j];
            let mnmnj = mn[mnj];
            if mnj == 1
                || (x[j] - x[mnj]) * (fi(mnj) - fi(mnmnj)) < (x[mnj] - x[mnmnj]) * (fi(j) - fi(mnj))
            {
                break;
            }
            mn[j] = mnmnj;
        }
    }
    mj[n] = n;
    for k in (1..n).rev() {
        mj[k] = k + 1;
        loop {
            let mjk = mj[k];
            let mjmjk = mj[mjk];
            if mjk == n
                || (x[k] - x[mjk]) * (fi(mjk) - fi(mjmjk)) < (x[mjk] - x[mjmjk]) * (fi(k) - fi(mjk))
            {
                break;
            }
            mj[k] = mjmjk;
        }
    }
    (mn, mj)
}

/// The largest distance between the GCM (`gcm[1..=l_gcm]`, from high down to low) and
/// the LCM (`lcm[1..=l_lcm]`, from low up to high), and where it is (the GCM's and the
/// LCM's indices ig, ih); 1 when both are a single segment.
fn largest_distance(
    x: &[f64],
    gcm: &[usize],
    l_gcm: usize,
    lcm: &[usize],
    l_lcm: usize,
) -> (f64, usize, usize) {
    let (mut ig, mut ih) = (l_gcm, l_lcm);
    if l_gcm == 2 && l_lcm == 2 {
        return (1.0, ig, ih);
    }
    let mut ix = l_gcm - 1;
    let mut iv = 2;
    let mut d = 0.0f64;
    for _ in 0..(l_gcm + l_lcm + 2) {
        let (gcmix, lcmiv) = (gcm[ix], lcm[iv]);
        if gcmix > lcmiv {
            // the next point is from the LCM: distance there
            let gcmi1 = gcm[ix + 1];
            let dx = (fi(lcmiv) - fi(gcmi1) + 1.0)
                - (x[lcmiv] - x[gcmi1]) * (fi(gcmix) - fi(gcmi1)) / (x[gcmix] - x[gcmi1]);
            iv += 1;
            if dx >= d {
                d = dx;
                ig = ix + 1;
                ih = iv - 1;
            }
        } else {
            // the next point is from the GCM: distance there
            let lcmiv1 = lcm[iv - 1];
            let dx = (x[gcmix] - x[lcmiv1]) * (fi(lcmiv) - fi(lcmiv1)) / (x[lcmiv] - x[lcmiv1])
                - (fi(gcmix) - fi(lcmiv1) - 1.0);
            ix -= 1;
            if dx >= d {
                d = dx;
                ig = ix + 1;
                ih = iv;
            }
        }
        ix = ix.max(1);
        iv = iv.min(l_lcm);
        if gcm[ix] == lcm[iv] {
            break;
        }
    }
    (d, ig, ih)
}

/// The dip of the convex minorant on its segments from ig.
fn minorant_dip(x: &[f64], gcm: &[usize], ig: usize, l_gcm: usize) -> f64 {
    let mut dip_l = 0.0f64;
    for j in ig..l_gcm {
        let mut temp = 1.0f64;
        let (jb, je) = (gcm[j + 1], gcm[j]);
        if je - jb > 1 && x[je] != x[jb] {
            let c = (fi(je) - fi(jb)) / (x[je] - x[jb]);
            for (jr, &xr) in x.iter().enumerate().take(je + 1).skip(jb) {
                let t = (fi(jr) - fi(jb) + 1.0) - (xr - x[jb]) * c;
                temp = temp.max(t);
            }
        }
        dip_l = dip_l.max(temp);
    }
    dip_l
}

/// The dip of the concave majorant on its segments from ih.
fn majorant_dip(x: &[f64], lcm: &[usize], ih: usize, l_lcm: usize) -> f64 {
    let mut dip_u = 0.0f64;
    for k in ih..l_lcm {
        let mut temp = 1.0f64;
        let (kb, ke) = (lcm[k], lcm[k + 1]);
        if ke - kb > 1 && x[ke] != x[kb] {
            let c = (fi(ke) - fi(kb)) / (x[ke] - x[kb]);
            for (kr, &xr) in x.iter().enumerate().take(ke + 1).skip(kb) {
                let t = (xr - x[kb]) * c - (fi(kr) - fi(kb) - 1.0);
                temp = temp.max(t);
            }
        }
        dip_u = dip_u.max(temp);
    }
    dip_u
}

/// Monte Carlo p-value of the dip test against the uniform distribution (the least
/// favourable unimodal null of Hartigan & Hartigan): (count + 1)/(n_sim + 1), count being
/// the number of the `n_sim` samples of n uniform values whose dip ≥ the data's dip.
/// Sample k (k = 0, 1, …) is drawn from `stream(seed, "dip", k)`, so the result depends
/// only on (data, n_sim, seed). Non-finite values are removed first (n counts the finite
/// ones). n_sim = 0 gives 1. The same as [`DipNull::new`] then [`DipNull::p_value`].
pub fn dip_p_value(data: &[f64], n_sim: usize, seed: u64) -> f64 {
    let n = data.iter().filter(|v| v.is_finite()).count();
    DipNull::new(n, n_sim, seed).p_value(dip(data))
}

/// The largest sample the dip's null is simulated at. For n above it, the null is simulated
/// with samples of this many values and each simulated dip is scaled by √(m/n): under the
/// uniform null √n·D_n converges in distribution, and Hartigan & Hartigan (1985) read their
/// Table 1 between sample sizes the same way ("√63·D(63) is distributed approximately as
/// √100·D(100)"). The scaled null is the null at n up to the change of √n·D between m and n, so its
/// p-value is an approximation, which the report says. It makes a 100 000-sample case's
/// null of 1000 simulations cost what a 10 000-sample one costs.
pub const DIP_NULL_MAX_N: usize = 10_000;

/// The size of the samples the null of n values is simulated with.
pub fn null_size(n: usize) -> usize {
    n.min(DIP_NULL_MAX_N)
}

/// The resampled nulls kept by [`DipNull::resampled`]: ((n, n_sim, seed), null).
type KeptNulls = Vec<((usize, usize, u64), DipNull)>;

/// The null distribution of the dip for samples of n values: the dips of `n_sim` samples
/// of n uniform values (sample k from `stream(seed, "dip", k)`), sorted. Simulated once, it
/// gives the p-value of any number of samples of the same size (the verdict's bootstrap
/// resamples) for the price of their dips alone.
#[derive(Debug, Clone, PartialEq)]
pub struct DipNull {
    dips: Vec<f64>,
}

/// Sort values of [0, 1) ascending in expected O(n): a bucket per 1/n of the interval
/// (uniform values fill each with about one), then insertion sort inside each bucket. The
/// same vector as `sort_unstable_by(f64::total_cmp)` (a value's bucket only grows with
/// it); a slice with a value outside [0, 1) is sorted that way instead.
fn sort_unit(v: &mut [f64]) {
    let n = v.len();
    if n < 64 || v.iter().any(|x| !(x.is_sign_positive() && *x < 1.0)) {
        v.sort_unstable_by(f64::total_cmp);
        return;
    }
    let bucket = |x: f64| ((x * n as f64) as usize).min(n - 1);
    let mut start = vec![0u32; n + 1];
    for &x in v.iter() {
        start[bucket(x) + 1] += 1;
    }
    for k in 0..n {
        start[k + 1] += start[k];
    }
    let mut out = vec![0.0f64; n];
    let mut next = start.clone();
    for &x in v.iter() {
        let b = bucket(x);
        out[next[b] as usize] = x;
        next[b] += 1;
    }
    for k in 0..n {
        let part = &mut out[start[k] as usize..start[k + 1] as usize];
        for i in 1..part.len() {
            let mut j = i;
            while j > 0 && part[j - 1] > part[j] {
                part.swap(j - 1, j);
                j -= 1;
            }
        }
    }
    v.copy_from_slice(&out);
}

impl DipNull {
    /// Simulate the null for samples of `n` values.
    pub fn new(n: usize, n_sim: usize, seed: u64) -> Self {
        use rayon::prelude::*;
        // each simulation on its own stream, on the thread pool, collected in order
        let m = null_size(n);
        let mut dips: Vec<f64> = (0..n_sim)
            .into_par_iter()
            .map_init(
                || vec![0.0; m],
                |u, k| {
                    let mut rng = stream(seed, "dip", k as u64);
                    for v in u.iter_mut() {
                        *v = open01(&mut rng);
                    }
                    sort_unit(u);
                    dip_sorted(u)
                },
            )
            .collect();
        dips.sort_unstable_by(f64::total_cmp);
        DipNull::scaled(dips, m, n)
    }

    /// The null of simulated samples of m values as the null of n (m < n: each dip times
    /// √(m/n), see [`DIP_NULL_MAX_N`]; multiplying keeps the order).
    fn scaled(mut dips: Vec<f64>, m: usize, n: usize) -> DipNull {
        if m < n {
            let f = (m as f64 / n as f64).sqrt();
            for d in &mut dips {
                *d *= f;
            }
        }
        DipNull { dips }
    }

    /// The null for bootstrap resamples of n values: each simulated sample is n values
    /// drawn with replacement from n uniform values (`stream(seed, "dip-resample", k)`), so
    /// that it has the repeated values a resample has. Those repeats raise the dip (AS 217
    /// counts tied values as distinct), and a resample's dip compared with the plain null
    /// would reject one peak far too often.
    pub fn resampled_parallel(n: usize, n_sim: usize, seed: u64) -> Self {
        use rayon::prelude::*;
        let key = (n, n_sim, seed);
        if let Some(d) = Self::cached(key) {
            return d;
        }
        // each simulation on its own stream, on the thread pool, collected in order
        let m = null_size(n);
        let mut dips: Vec<f64> = (0..n_sim)
            .into_par_iter()
            .map_init(
                || (vec![0.0; m], vec![0.0; m]),
                |(u, x), k| Self::resampled_dip(seed, k, u, x),
            )
            .collect();
        dips.sort_unstable_by(f64::total_cmp);
        let d = DipNull::scaled(dips, m, n);
        Self::keep(key, &d);
        d
    }

    /// [`DipNull::resampled_parallel`] for a caller that makes a shared null from inside a
    /// task of the thread pool (a `OnceLock`): waiting on the pool there could run, on the
    /// same thread, another task that asks for the null being made. So the simulations
    /// are split over plain threads of their own (as many as the current pool has), which
    /// the caller waits for without taking other work; each simulation on its own stream,
    /// in order: the same null, bit for bit. The last nulls made are kept (a case's
    /// verdict and its scorecard ask for the same one), so the second asker gets a copy.
    pub fn resampled(n: usize, n_sim: usize, seed: u64) -> Self {
        let key = (n, n_sim, seed);
        if let Some(d) = Self::cached(key) {
            return d;
        }
        let d = Self::resampled_split(n, n_sim, seed);
        Self::keep(key, &d);
        d
    }

    /// [`DipNull::resampled`] without the kept nulls.
    fn resampled_split(n: usize, n_sim: usize, seed: u64) -> Self {
        let threads = rayon::current_num_threads().clamp(1, n_sim.max(1));
        let per = n_sim.div_ceil(threads);
        let m = null_size(n);
        let mut dips: Vec<f64> = std::thread::scope(|scope| {
            let parts: Vec<_> = (0..threads)
                .map(|t| {
                    scope.spawn(move || {
                        let (mut u, mut x) = (vec![0.0; m], vec![0.0; m]);
                        (t * per..((t + 1) * per).min(n_sim))
                            .map(|k| Self::resampled_dip(seed, k, &mut u, &mut x))
                            .collect::<Vec<f64>>()
                    })
                })
                .collect();
            parts
                .into_iter()
                .flat_map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
                .collect()
        });
        dips.sort_unstable_by(f64::total_cmp);
        DipNull::scaled(dips, m, n)
    }

    /// The nulls of [`DipNull::resampled`] kept, by (n, n_sim, seed).
    fn cache() -> &'static std::sync::Mutex<KeptNulls> {
        static C: std::sync::OnceLock<std::sync::Mutex<KeptNulls>> = std::sync::OnceLock::new();
        C.get_or_init(Default::default)
    }

    fn cached(key: (usize, usize, u64)) -> Option<DipNull> {
        let c = Self::cache().lock().unwrap_or_else(|e| e.into_inner());
        c.iter().find(|(k, _)| *k == key).map(|(_, d)| d.clone())
    }

    /// Keep `d` as the null of `key`, with at most the 4 last others.
    fn keep(key: (usize, usize, u64), d: &DipNull) {
        let mut c = Self::cache().lock().unwrap_or_else(|e| e.into_inner());
        if c.iter().any(|(k, _)| *k == key) {
            return;
        }
        if c.len() >= 4 {
            c.remove(0);
        }
        c.push((key, d.clone()));
    }

    /// The dip of simulated resample `k` (`u`, `x`: buffers of n values).
    fn resampled_dip(seed: u64, k: usize, u: &mut [f64], x: &mut [f64]) -> f64 {
        let n = u.len();
        let mut rng = stream(seed, "dip-resample", k as u64);
        for v in u.iter_mut() {
            *v = open01(&mut rng);
        }
        for v in x.iter_mut() {
            *v = u[((open01(&mut rng) * n as f64) as usize).min(n - 1)];
        }
        sort_unit(x);
        dip_sorted(x)
    }

    /// (count + 1)/(n_sim + 1), count being the simulated dips ≥ `d0` (1 with no
    /// simulation).
    pub fn p_value(&self, d0: f64) -> f64 {
        let count = self.dips.len() - self.dips.partition_point(|d| *d < d0);
        (count as f64 + 1.0) / (self.dips.len() as f64 + 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Above `DIP_NULL_MAX_N` values the null is the scaled null of smaller samples: its
    /// median is within 3 % of the median of dips simulated directly at n = 30 000 (an
    /// independent simulation, 150 samples: the median's own spread is about 2 %); a uniform
    /// sample is not rejected and two separated groups are.
    #[test]
    fn scaled_null_matches_a_direct_simulation() {
        let n = 30_000;
        let null = DipNull::new(n, 400, 3);
        assert_eq!(null.dips.len(), 400);
        let median = |v: &mut Vec<f64>| {
            v.sort_unstable_by(f64::total_cmp);
            v[v.len() / 2]
        };
        let mut scaled = null.dips.clone();
        let mut direct: Vec<f64> = (0..150)
            .map(|k| {
                let mut rng = stream(77, "direct", k);
                let mut u: Vec<f64> = (0..n).map(|_| open01(&mut rng)).collect();
                u.sort_unstable_by(f64::total_cmp);
                dip_sorted(&u)
            })
            .collect();
        let (a, b) = (median(&mut scaled), median(&mut direct));
        assert!(
            (a / b - 1.0).abs() < 0.03,
            "scaled null median {a}, direct {b}"
        );
        let mut rng = stream(8, "data", 0);
        let uniform: Vec<f64> = (0..n).map(|_| open01(&mut rng)).collect();
        assert!(null.p_value(dip(&uniform)) > 0.01);
        let two: Vec<f64> = (0..n)
            .map(|i| open01(&mut rng) * 0.2 + if i % 2 == 0 { 0.0 } else { 0.8 })
            .collect();
        assert_eq!(null.p_value(dip(&two)), 1.0 / 401.0);
    }

    /// The bucket sort of unit values gives the vector sorting gives, with ties, for
    /// uniform and clustered values, and falls back outside [0, 1).
    #[test]
    fn unit_sort_equals_sorting() {
        let mut rng = stream(5, "test", 0);
        for n in [0, 1, 63, 64, 65, 1000, 4097] {
            for clustered in [false, true] {
                let mut v: Vec<f64> = (0..n)
                    .map(|_| {
                        let u = open01(&mut rng);
                        if clustered {
                            (u * 7.0).floor() / 8.0 + u * 1e-3
                        } else {
                            u
                        }
                    })
                    .collect();
                if n > 3 {
                    v[1] = v[0];
                    v[2] = 0.0;
                }
                let mut want = v.clone();
                want.sort_unstable_by(f64::total_cmp);
                sort_unit(&mut v);
                assert_eq!(v, want, "n = {n}, clustered {clustered}");
            }
        }
        let mut v = vec![0.5, 2.0, -1.0, 0.25];
        let mut z: Vec<f64> = (0..100)
            .map(|i| if i % 2 == 0 { 0.0 } else { -0.0 })
            .collect();
        sort_unit(&mut z);
        assert!(
            z[..50].iter().all(|x| x.is_sign_negative())
                && z[50..].iter().all(|x| x.is_sign_positive())
        );
        sort_unit(&mut v);
        assert_eq!(v, vec![-1.0, 0.25, 0.5, 2.0]);
    }

    /// The resampled null split over plain threads equals the one made on the thread
    /// pool, bit for bit, for 1 and 3 threads; a second ask gets the kept copy.
    #[test]
    fn resampled_null_is_the_same_however_it_is_made() {
        let want = DipNull::resampled_parallel(57, 41, 12345);
        for threads in [1, 3] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            assert_eq!(
                pool.install(|| DipNull::resampled_split(57, 41, 12345)),
                want
            );
            assert_eq!(pool.install(|| DipNull::resampled(57, 41, 12345)), want);
            let fresh = pool.install(|| DipNull::resampled_parallel(57, 41, 999));
            assert_eq!(fresh, DipNull::resampled_split(57, 41, 999));
        }
        assert_eq!(want.dips.len(), 41);
    }
    use crate::analysis::pdf::{Bandwidth, kde};
    use crate::sampling::distributions::norm_quantile;

    fn normal_sample(n: usize, seed: u64) -> Vec<f64> {
        let mut rng = stream(seed, "test-normal", 0);
        (0..n).map(|_| norm_quantile(open01(&mut rng))).collect()
    }

    /// Equal-weight mixture of N(c, sd²) over the centres, component by one uniform.
    fn mixture_sample(n: usize, centres: &[f64], sd: f64, seed: u64) -> Vec<f64> {
        let mut rng = stream(seed, "test-mixture", 0);
        (0..n)
            .map(|_| {
                let c = ((open01(&mut rng) * centres.len() as f64) as usize).min(centres.len() - 1);
                centres[c] + sd * norm_quantile(open01(&mut rng))
            })
            .collect()
    }

    fn uniform_sample(n: usize, seed: u64) -> Vec<f64> {
        let mut rng = stream(seed, "test-uniform", 0);
        (0..n).map(|_| open01(&mut rng)).collect()
    }

    fn on_grid(density: &[f64]) -> Kde {
        Kde {
            grid: (0..density.len()).map(|i| i as f64).collect(),
            density: density.to_vec(),
            bandwidth: 1.0,
            method: crate::analysis::pdf::Method::of(crate::analysis::pdf::Rule::Fixed),
        }
    }

    #[test]
    fn prominence_by_hand() {
        let m = kde_modes(&on_grid(&[0.0, 1.0, 0.0, 3.0, 0.0, 2.0, 0.0]), 0.0);
        assert_eq!(m.count, 3);
        let p: Vec<(f64, f64, f64)> = m
            .peaks
            .iter()
            .map(|p| (p.x, p.density, p.prominence))
            .collect();
        assert_eq!(p, vec![(1.0, 1.0, 1.0), (3.0, 3.0, 3.0), (5.0, 2.0, 2.0)]);
        assert_eq!((m.valley_ratio, m.valley_x), (Some(0.0), Some(2.0)));
        // nested saddles: the 2 at x = 1 has higher ground (3) to its right past a saddle
        // of 1; the 2.5 at x = 5 has the 3 to its left past a saddle of 0.5
        let m = kde_modes(&on_grid(&[0.0, 2.0, 1.0, 3.0, 0.5, 2.5, 0.0]), 0.0);
        let p: Vec<f64> = m.peaks.iter().map(|p| p.prominence).collect();
        assert_eq!(p, vec![1.0, 3.0, 2.0]);
        // threshold: 0.4 × 3 = 1.2 keeps the 3 and the 2.5 (prominence 2), drops the 2 (1)
        let m = kde_modes(&on_grid(&[0.0, 2.0, 1.0, 3.0, 0.5, 2.5, 0.0]), 0.4);
        assert_eq!(
            m.peaks.iter().map(|p| p.x).collect::<Vec<_>>(),
            vec![3.0, 5.0]
        );
        assert_eq!(m.valley_ratio, Some(0.5 / 2.5));
        assert_eq!(m.valley_x, Some(4.0));
        // a shoulder with a tiny dip is one mode at 5 %
        let m = kde_modes(&on_grid(&[0.0, 1.0, 0.99, 2.0, 0.0]), 0.05);
        assert_eq!(m.count, 1);
        assert_eq!(m.peaks[0].x, 3.0);
    }

    #[test]
    fn plateaus_ties_edges_and_bad_input() {
        // plateau: one peak in its middle, prominence = height
        let m = kde_modes(&on_grid(&[0.0, 1.0, 1.0, 1.0, 0.0]), 0.05);
        assert_eq!(
            m.peaks,
            vec![Peak {
                x: 2.0,
                density: 1.0,
                prominence: 1.0
            }]
        );
        // two equal peaks: the leftmost ranks higher; the other's saddle is the valley
        let m = kde_modes(&on_grid(&[0.0, 1.0, 0.2, 1.0, 0.0]), 0.05);
        assert_eq!(m.count, 2);
        assert_eq!(m.peaks[0].prominence, 1.0);
        assert!((m.peaks[1].prominence - 0.8).abs() < 1e-15);
        assert_eq!(m.valley_ratio, Some(0.2));
        // flat valley bottom: its middle
        let m = kde_modes(&on_grid(&[0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]), 0.05);
        assert_eq!((m.valley_ratio, m.valley_x), (Some(0.0), Some(3.0)));
        // monotone density: the peak is at the edge
        let m = kde_modes(&on_grid(&[3.0, 2.0, 1.0]), 0.05);
        assert_eq!(
            m.peaks,
            vec![Peak {
                x: 0.0,
                density: 3.0,
                prominence: 3.0
            }]
        );
        assert_eq!((m.valley_ratio, m.valley_x), (None, None));
        // nothing: empty, all zero, NaN, mismatched lengths
        for k in [on_grid(&[]), on_grid(&[0.0; 5]), on_grid(&[f64::NAN; 3])] {
            assert_eq!(kde_modes(&k, 0.05).count, 0);
        }
        let mut k = on_grid(&[0.0, 1.0, f64::NAN, 2.0, 0.0]);
        assert_eq!(kde_modes(&k, 0.05).count, 2);
        k.grid.truncate(2);
        assert_eq!(kde_modes(&k, 0.05).count, 1);
        let k = on_grid(&[0.0, 1.0, 0.5, 2.0, 0.0]);
        assert_eq!(kde_modes(&k, f64::NAN).count, 2);
        assert_eq!(kde_modes(&k, -1.0).count, 2);
        assert_eq!(kde_modes(&k, 2.0).count, 0);
        assert_eq!(kde_modes(&on_grid(&[7.0]), 0.05).count, 1);
    }

    /// Fixed before running: 1 mode (normal, n = 400 and 2000), 2 modes with valley ratio
    /// < 0.2 (the ±2 mixture of sd 0.5), 3 modes (centres −4, 0, 4, sd 0.5), at 5 %.
    #[test]
    fn modes_of_kdes() {
        for (n, seed) in [(400, 1), (2000, 2)] {
            let x = normal_sample(n, seed);
            for bw in [Bandwidth::Isj, Bandwidth::Silverman] {
                let m = kde_modes(&kde(&x, bw, 512), 0.05);
                eprintln!(
                    "normal n={n} {bw:?}: {} mode(s) at {:?}",
                    m.count,
                    m.peaks.iter().map(|p| p.x).collect::<Vec<_>>()
                );
                assert_eq!(m.count, 1, "normal n = {n}, {bw:?}: {m:?}");
                assert!(m.valley_ratio.is_none());
            }
        }
        for (n, seed) in [(400, 3), (2000, 4)] {
            let x = mixture_sample(n, &[-2.0, 2.0], 0.5, seed);
            let m = kde_modes(&kde(&x, Bandwidth::Isj, 512), 0.05);
            eprintln!(
                "mixture n={n}: {} modes at {:?}, valley ratio {:?} at {:?}",
                m.count,
                m.peaks.iter().map(|p| p.x).collect::<Vec<_>>(),
                m.valley_ratio,
                m.valley_x
            );
            assert_eq!(m.count, 2, "{m:?}");
            assert!(m.valley_ratio.unwrap() < 0.2);
            assert!(m.valley_x.unwrap().abs() < 1.0);
        }
        let x = mixture_sample(600, &[-4.0, 0.0, 4.0], 0.5, 5);
        let m = kde_modes(&kde(&x, Bandwidth::Isj, 512), 0.05);
        eprintln!(
            "three components n=600: {} modes at {:?}, valley ratio {:?}",
            m.count,
            m.peaks.iter().map(|p| p.x).collect::<Vec<_>>(),
            m.valley_ratio
        );
        assert_eq!(m.count, 3, "{m:?}");
        for (p, c) in m.peaks.iter().zip([-4.0, 0.0, 4.0]) {
            assert!((p.x - c).abs() < 0.5);
        }
    }

    /// Fixed before running: uniform n = 20 000 → 5/9 ± 0.02; normal n = 20 000 → 1/3 ± 0.03;
    /// the ±2 mixture (analytic BC ≈ 0.81) > 5/9.
    #[test]
    fn bimodality_coefficient_values() {
        let u = bimodality_coefficient(&uniform_sample(20_000, 1));
        let z = bimodality_coefficient(&normal_sample(20_000, 2));
        let mix = bimodality_coefficient(&mixture_sample(2000, &[-2.0, 2.0], 0.5, 3));
        eprintln!("BC: uniform {u:.4}, normal {z:.4}, mixture {mix:.4}");
        assert!((u - 5.0 / 9.0).abs() < 0.02);
        assert!((z - 1.0 / 3.0).abs() < 0.03);
        assert!(mix > 5.0 / 9.0);
        // scale invariance, NaN filtering, degenerate inputs
        let x = normal_sample(500, 4);
        let y: Vec<f64> = x
            .iter()
            .map(|v| 1e-3 * v + 0.01)
            .chain([f64::NAN, f64::INFINITY])
            .collect();
        assert!((bimodality_coefficient(&x) - bimodality_coefficient(&y)).abs() < 1e-9);
        assert_eq!(bimodality_coefficient(&[]), 0.0);
        assert_eq!(bimodality_coefficient(&[1.0, 2.0, 3.0]), 0.0);
        assert_eq!(bimodality_coefficient(&[0.1; 50]), 0.0);
        assert!(bimodality_coefficient(&[1.0, 2.0, 3.0, 4.0]).is_finite());
        assert!(bimodality_coefficient(&[-1e308, 1e308, 0.0, 1.0, 1e307]).is_finite());
    }

    // ---- dip: an independent brute-force reference ------------------------------------

    /// Dense simplex (maximise c·x subject to A x ≤ b, x ≥ 0; two phases, Bland-like ties),
    /// after the Stanford ACM notebook's LPSolver. Only for the small reference LPs below.
    struct Lp {
        m: usize,
        n: usize,
        basic: Vec<isize>,
        nonbasic: Vec<isize>,
        t: Vec<Vec<f64>>,
    }

    const EPS: f64 = 1e-11;

    impl Lp {
        fn new(a: &[Vec<f64>], b: &[f64], c: &[f64]) -> Lp {
            let (m, n) = (b.len(), c.len());
            let mut t = vec![vec![0.0; n + 2]; m + 2];
            for i in 0..m {
                t[i][..n].copy_from_slice(&a[i]);
                t[i][n] = -1.0;
                t[i][n + 1] = b[i];
            }
            for j in 0..n {
                t[m][j] = -c[j];
            }
            t[m + 1][n] = 1.0;
            let basic = (0..m).map(|i| (n + i) as isize).collect();
            let nonbasic = (0..n).map(|j| j as isize).chain([-1]).collect();
            Lp {
                m,
                n,
                basic,
                nonbasic,
                t,
            }
        }

        fn pivot(&mut self, r: usize, s: usize) {
            let inv = 1.0 / self.t[r][s];
            for i in 0..self.m + 2 {
                if i != r {
                    for j in 0..self.n + 2 {
                        if j != s {
                            self.t[i][j] -= self.t[r][j] * self.t[i][s] * inv;
                        }
                    }
                }
            }
            for j in 0..self.n + 2 {
                if j != s {
                    self.t[r][j] *= inv;
                }
            }
            for i in 0..self.m + 2 {
                if i != r {
                    self.t[i][s] *= -inv;
                }
            }
            self.t[r][s] = inv;
            std::mem::swap(&mut self.basic[r], &mut self.nonbasic[s]);
        }

        fn simplex(&mut self, phase: u8) -> bool {
            let x = if phase == 1 { self.m + 1 } else { self.m };
            let n = self.n;
            loop {
                let mut s = usize::MAX;
                for j in 0..=n {
                    if phase == 2 && self.nonbasic[j] == -1 {
                        continue;
                    }
                    if s == usize::MAX
                        || self.t[x][j] < self.t[x][s]
                        || (self.t[x][j] == self.t[x][s] && self.nonbasic[j] < self.nonbasic[s])
                    {
                        s = j;
                    }
                }
                if self.t[x][s] > -EPS {
                    return true;
                }
                let mut r = usize::MAX;
                for i in 0..self.m {
                    if self.t[i][s] < EPS {
                        continue;
                    }
                    if r == usize::MAX {
                        r = i;
                        continue;
                    }
                    let (qi, qr) = (
                        self.t[i][n + 1] / self.t[i][s],
                        self.t[r][n + 1] / self.t[r][s],
                    );
                    if qi < qr || (qi == qr && self.basic[i] < self.basic[r]) {
                        r = i;
                    }
                }
                if r == usize::MAX {
                    return false;
                }
                self.pivot(r, s);
            }
        }

        /// max c·x, or −∞ if infeasible (+∞ if unbounded).
        fn solve(mut self) -> f64 {
            let n = self.n;
            let mut r = 0;
            for i in 1..self.m {
                if self.t[i][n + 1] < self.t[r][n + 1] {
                    r = i;
                }
            }
            if self.t[r][n + 1] < -EPS {
                self.pivot(r, n);
                if !self.simplex(1) || self.t[self.m + 1][n + 1] < -EPS {
                    return f64::NEG_INFINITY;
                }
                for i in 0..self.m {
                    if self.basic[i] == -1 {
                        let mut s = 0;
                        for j in 1..=n {
                            if self.t[i][j] < self.t[i][s]
                                || (self.t[i][j] == self.t[i][s]
                                    && self.nonbasic[j] < self.nonbasic[s])
                            {
                                s = j;
                            }
                        }
                        self.pivot(i, s);
                    }
                }
            }
            if !self.simplex(2) {
                return f64::INFINITY;
            }
            self.t[self.m][n + 1]
        }
    }

    #[test]
    fn dip_matches_brute_force_on_small_samples() {
        let mut rng = stream(17, "test-dip-small", 0);
        let mut worst = 0.0f64;
        for n in 1..=8usize {
            for _ in 0..150 {
                // uniform, or two clusters, or a skewed shape
                let shape = open01(&mut rng);
                let mut x: Vec<f64> = (0..n)
                    .map(|_| {
                        let u = open01(&mut rng);
                        if shape < 0.33 {
                            u
                        } else if shape < 0.66 {
                            u + if open01(&mut rng) < 0.5 { 0.0 } else { 5.0 }
                        } else {
                            u * u * u
                        }
                    })
                    .collect();
                x.sort_by(f64::total_cmp);
                let (a, b) = (dip(&x), dip_brute_force(&x));
                worst = worst.max((a - b).abs());
                assert!(
                    (a - b).abs() < 1e-9,
                    "n = {n}, x = {x:?}: AS 217 {a} vs brute force {b}"
                );
            }
        }
        eprintln!("dip vs brute force, 1200 samples n ≤ 8: max |difference| = {worst:.2e}");
        // structured cases
        for x in [
            vec![0.0, 0.1, 0.2, 10.0, 10.1, 10.2],
            vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0],
            vec![0.0, 0.01, 0.02, 0.03, 1.0, 2.0, 3.0, 3.01],
            vec![0.0, 1.0],
        ] {
            assert!((dip(&x) - dip_brute_force(&x)).abs() < 1e-9, "{x:?}");
        }
    }

    #[test]
    fn dip_known_values() {
        // a perfectly regular grid: the line through the mid-steps, D = 1/(2n)
        for n in [2usize, 3, 5, 8, 100, 1000] {
            let x: Vec<f64> = (0..n).map(|i| i as f64).collect();
            assert!((dip(&x) - 0.5 / n as f64).abs() < 1e-12, "n = {n}");
        }
        // two equal point masses: 1/4; all equal: 1/(2n); one value: 1/2; nothing: 0
        assert!((dip(&[0.0, 0.0, 0.0, 1.0, 1.0, 1.0]) - 0.25).abs() < 1e-12);
        assert!((dip(&[3.0; 10]) - 0.05).abs() < 1e-15);
        assert_eq!(dip(&[2.0]), 0.5);
        assert_eq!(dip(&[]), 0.0);
        assert_eq!(dip(&[f64::NAN, f64::INFINITY]), 0.0);
        // NaN filtered, order and affine maps irrelevant
        let x = mixture_sample(300, &[-2.0, 2.0], 0.5, 8);
        let mut y: Vec<f64> = x.iter().rev().map(|v| 3.0 * v + 7.0).collect();
        y.push(f64::NAN);
        assert!((dip(&x) - dip(&y)).abs() < 1e-12);
        // ties, huge values: in range, no panic
        let t = [1.0, 1.0, 2.0, 2.0, 2.0, 3.0, 5.0, 5.0];
        assert!((dip(&t) - 0.125).abs() < 1e-12);
        let h = dip(&[-1e308, 1e308, 0.0, 1.0, 2.0]);
        assert!((0.1..=0.25).contains(&h), "{h}");
    }

    /// The dip from its definition, for sorted distinct x (n ≤ ~10): the smallest d such
    /// that some continuous unimodal CDF G has |G − F_n| ≤ d on both sides of every jump,
    /// i.e. i/n − d ≤ G(xᵢ) ≤ (i−1)/n + d. Only the values G(xᵢ) matter (F_n is constant
    /// between data points, G monotone); G is unimodal iff the slopes of the broken line
    /// through the (xᵢ, G(xᵢ)) rise then fall. For each position k of the largest slope, one
    /// LP in (G(x₁), …, G(x_n), d) minimises d; the dip is the smallest of these minima.
    fn dip_brute_force(ux: &[f64]) -> f64 {
        let nf = ux.len() as f64;
        let lo_hi: Vec<(f64, f64)> = (0..ux.len())
            .map(|i| (i as f64 / nf, (i + 1) as f64 / nf))
            .collect();
        let m = ux.len();
        let nv = m + 1;
        let mut best = f64::INFINITY;
        for k in 0..m.saturating_sub(1).max(1) {
            let (mut a, mut b) = (Vec::new(), Vec::new());
            let mut row = |coef: &[(usize, f64)], rhs: f64| {
                let mut r = vec![0.0; nv];
                for &(j, c) in coef {
                    r[j] += c;
                }
                a.push(r);
                b.push(rhs);
            };
            for (i, &(fl, fr)) in lo_hi.iter().enumerate() {
                row(&[(i, 1.0), (m, -1.0)], fl);
                row(&[(i, -1.0), (m, -1.0)], -fr);
                row(&[(i, 1.0)], 1.0);
            }
            for i in 0..m.saturating_sub(1) {
                row(&[(i, 1.0), (i + 1, -1.0)], 0.0);
            }
            for j in 0..m.saturating_sub(2) {
                let (d0, d1) = (ux[j + 1] - ux[j], ux[j + 2] - ux[j + 1]);
                let sign = if j < k { 1.0 } else { -1.0 };
                row(
                    &[
                        (j, -sign / d0),
                        (j + 1, sign / d0 + sign / d1),
                        (j + 2, -sign / d1),
                    ],
                    0.0,
                );
            }
            let mut c = vec![0.0; nv];
            c[m] = -1.0;
            let v = Lp::new(&a, &b, &c).solve();
            if v.is_finite() {
                best = best.min(-v);
            }
        }
        best
    }

    /// Ties: AS 217 treats tied values as distinct values an infinitesimal, equal distance
    /// apart; compare with the brute force on ties spread by 1e−4 (the dip moves by
    /// O(spread); tolerance 1e−4; smaller spreads make the LP ill-conditioned).
    #[test]
    fn dip_with_ties_matches_brute_force_on_spread_ties() {
        let mut rng = stream(23, "test-dip-ties", 0);
        for n in 2..=8usize {
            for _ in 0..100 {
                let mut x: Vec<f64> = (0..n).map(|_| (open01(&mut rng) * 4.0).floor()).collect();
                x.sort_by(f64::total_cmp);
                let mut spread = x.clone();
                let mut run = 0.0;
                for i in 1..n {
                    run = if x[i] == x[i - 1] { run + 1.0 } else { 0.0 };
                    spread[i] = x[i] + 1e-4 * run;
                }
                let (a, b) = (dip(&x), dip_brute_force(&spread));
                assert!(
                    (a - b).abs() < 1e-4,
                    "x = {x:?}: AS 217 {a} vs brute force {b}"
                );
            }
        }
    }

    /// Fixed before running: 200 uniform samples of 400: all dips < 0.04, mean < 0.025
    /// (the 5 % critical value at n = 400 is about 0.025).
    #[test]
    fn dip_of_uniform_samples_is_small() {
        let dips: Vec<f64> = (0..200)
            .map(|s| dip(&uniform_sample(400, 100 + s)))
            .collect();
        let mean = dips.iter().sum::<f64>() / 200.0;
        let max = dips.iter().fold(0.0f64, |a, &b| a.max(b));
        eprintln!("dip of 200 uniform samples (n = 400): mean {mean:.4}, max {max:.4}");
        assert!(max < 0.04 && mean < 0.025);
        assert!(
            dips.iter()
                .all(|d| (0.5 / 400.0 - 1e-15..=0.25).contains(d))
        );
    }

    /// Fixed before running: bimodal (±2 clusters, sd 0.5, n = 400) p < 0.01; normal
    /// (n = 400) p > 0.05; n_sim = 500.
    #[test]
    fn dip_p_values() {
        let bi = mixture_sample(400, &[-2.0, 2.0], 0.5, 31);
        let z = normal_sample(400, 32);
        let (p_bi, p_z) = (dip_p_value(&bi, 500, 7), dip_p_value(&z, 500, 7));
        eprintln!(
            "dip: bimodal {:.4} (p = {p_bi:.4}), normal {:.4} (p = {p_z:.4})",
            dip(&bi),
            dip(&z)
        );
        assert!(p_bi < 0.01);
        assert!(p_z > 0.05);
        // deterministic; n_sim = 0; no data
        assert_eq!(p_z, dip_p_value(&z, 500, 7));
        assert_eq!(dip_p_value(&z, 0, 7), 1.0);
        assert_eq!(dip_p_value(&[], 10, 7), 1.0);
        assert_eq!(dip_p_value(&[f64::NAN, 1.0], 10, 7), 1.0);
    }

    /// No panics and sane ranges on awkward inputs: NaN, ±∞, ties, huge and tiny values,
    /// lengths 0–12 (run in debug too: integer overflow would panic there).
    #[test]
    fn awkward_inputs_do_not_panic() {
        use crate::analysis::{pdf::histogram, stats::quantile};
        let pool = [
            0.0,
            -0.0,
            1.0,
            1.0,
            2.5,
            -3.0,
            1e-300,
            5e-324,
            1e300,
            -1e308,
            1e308,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        let mut rng = stream(99, "test-awkward", 0);
        for len in 0..=12usize {
            for _ in 0..15 {
                let x: Vec<f64> = (0..len)
                    .map(|_| {
                        pool[((open01(&mut rng) * pool.len() as f64) as usize).min(pool.len() - 1)]
                    })
                    .collect();
                let nf = x.iter().filter(|v| v.is_finite()).count();
                let d = dip(&x);
                if nf >= 2 {
                    assert!(
                        (0.5 / nf as f64 - 1e-12..=0.25 + 1e-12).contains(&d),
                        "{x:?}: {d}"
                    );
                }
                assert!(bimodality_coefficient(&x).is_finite());
                let p = dip_p_value(&x, 3, 1);
                assert!(p > 0.0 && p <= 1.0);
                for bw in [
                    Bandwidth::Isj,
                    Bandwidth::Silverman,
                    Bandwidth::Scott,
                    Bandwidth::Fixed(0.0),
                ] {
                    let k = kde(&x, bw, 16);
                    let m = kde_modes(&k, 0.05);
                    assert!(m.count <= 16);
                }
                let h = histogram(&x, None);
                assert_eq!(h.counts.iter().sum::<u64>() as usize, nf);
                let _ = histogram(&x, Some(usize::MAX));
                let _ = quantile(&x, 0.5);
            }
        }
    }

    /// The dip test does not call a uniform sample multimodal (p > 0.05), and does call a
    /// clearly bimodal one (p < 0.01); fixed seeds, n = 400, 500 simulations.
    #[test]
    fn dip_p_value_uniform_vs_bimodal() {
        let mut rng = crate::rng::stream(77, "dip-uniform-test", 0);
        let u: Vec<f64> = (0..400).map(|_| crate::rng::open01(&mut rng)).collect();
        let p_u = dip_p_value(&u, 500, 5);
        assert!(p_u > 0.05, "uniform sample: p = {p_u}");
        let b: Vec<f64> = u
            .iter()
            .map(|x| if *x < 0.5 { x * 0.4 } else { 0.8 + x * 0.4 })
            .collect();
        let p_b = dip_p_value(&b, 500, 5);
        assert!(p_b < 0.01, "bimodal sample: p = {p_b}");
    }
}
