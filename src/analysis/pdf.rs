//! Probability density of a case's samples (the mean wear work rate W̄): Gaussian kernel
//! density estimate on a regular grid, histogram and bandwidth rules (the quantiles and
//! the standard deviation they use are [`super::stats`]').
//!
//! Every function is pure and total: it never panics and gives the same result for the same
//! input on every machine and thread count (sequential sums in a fixed order, no hashing).
//!
//! **Input handling.** Non-finite values (NaN, ±∞) are removed before anything else, and the
//! remaining values are sorted (`f64::total_cmp`); `n` below always means the number of
//! finite values.
//!
//! **Bandwidth rules** ([`bandwidth`], used by [`kde`]); `sd` is the sample standard
//! deviation (divisor n − 1), IQR the type-7 interquartile range:
//! - Silverman (1986, eq. 3.31), R's `bw.nrd0`: h = 0.9 · min(sd, IQR/1.34) · n^(−1/5).
//! - Scott (1992), normal reference: h = 1.06 · sd · n^(−1/5) (R's `bw.nrd` without its
//!   IQR term).
//! - Degenerate scale (as R's `bw.nrd0`): if the scale (min(sd, IQR/1.34) for Silverman,
//!   sd for Scott) is 0, it is replaced by sd, then by |x₍₁₎| (the smallest value), then
//!   by 1, whichever is first non-zero; a single value has sd taken as 0.
//! - ISJ: improved Sheather–Jones of Botev, Grotowski & Kroese (2010), "Kernel density
//!   estimation via diffusion", Ann. Statist. 38(5), 2916–2957: data binned on 2^14 points
//!   over [min − range/10, max + range/10], DCT-II, fixed point t = ξγ^[7](t) solved by
//!   Brent's method in a growing bracket [0, τ ≤ 0.1], h = √t·(1.2·range). The formulas are
//!   in the doc comment of the private function `isj` below. Fallbacks to Silverman, named in
//!   [`Kde::method`]: "silverman (isj found no root)", "silverman (isj needs two distinct
//!   values)", "silverman (isj: data range overflows)", "silverman (isj: 5 % or more of the
//!   values are one value)" — ISJ assumes a smooth density; a point mass (W̄ = 0 for every
//!   sample that never touches) makes its roughness estimate diverge and its bandwidth
//!   collapse onto that one value, hiding the rest of the distribution.
//! - Fixed(h): h in data units; a non-finite or non-positive h falls back to Silverman
//!   (method "silverman (invalid fixed bandwidth)").
//!
//! With no finite value at all the bandwidth is NaN, and [`kde`] returns empty vectors.

use serde::{Deserialize, Serialize};
use std::cmp::Ordering;
use std::f64::consts::PI;

mod method;

pub use method::{Fallback, Method, Rule};

use super::nullable;
use super::stats::{self, quantile};

/// Bandwidth selector of the KDE. Serialised externally tagged in snake case:
/// `isj`, `silverman`, `scott`, `{fixed: 0.05}` (data units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Bandwidth {
    /// Improved Sheather–Jones (Botev, Grotowski & Kroese 2010); suited to multimodal data.
    Isj,
    /// 0.9 · min(sd, IQR/1.34) · n^(−1/5).
    Silverman,
    /// 1.06 · sd · n^(−1/5).
    Scott,
    /// A bandwidth in data units.
    Fixed(f64),
}

/// A Gaussian KDE evaluated on a regular grid. A value that is not a finite number is
/// written null in summary.json and read back as NaN ([`super::nullable`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Kde {
    /// Regular, ascending grid over [min − 3h, max + 3h] of the finite data.
    #[serde(deserialize_with = "nullable::vec")]
    pub grid: Vec<f64>,
    /// Density at each grid point (1/data unit).
    #[serde(deserialize_with = "nullable::vec")]
    pub density: Vec<f64>,
    /// Bandwidth h actually used (standard deviation of the Gaussian kernel, data units).
    #[serde(deserialize_with = "nullable::f64")]
    pub bandwidth: f64,
    /// How h was chosen: the rule, a fallback, a reflection at 0.
    pub method: Method,
}

/// A histogram: `counts[i]` values in [edges[i], edges[i+1]) (the last bin is closed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Histogram {
    /// Bin edges, one more than the bins (data units).
    #[serde(deserialize_with = "nullable::vec")]
    pub edges: Vec<f64>,
    /// Number of values per bin.
    pub counts: Vec<u64>,
    /// count / (n · bin width): integrates to 1 over the bins.
    #[serde(deserialize_with = "nullable::vec")]
    pub density: Vec<f64>,
}

/// Largest grid of [`kde`] (larger requests are reduced to this).
pub const MAX_GRID_POINTS: usize = 1 << 20;
/// Cap of the automatic (Freedman–Diaconis / Sturges) bin count of [`histogram`].
pub const MAX_AUTO_BINS: usize = 200;
/// Cap of an explicit bin count of [`histogram`].
pub const MAX_BINS: usize = 1 << 16;
/// ISJ: the data are binned on 2^ISJ_GRID_LOG2 points.
pub const ISJ_GRID_LOG2: u32 = 14;
/// The largest share of the values that may be one value for ISJ to be used (5 %): above
/// it [`select`] falls back to Silverman ([`Fallback::IsjTies`]).
pub const ISJ_MAX_TIE_SHARE: f64 = 0.05;

/// The largest share of the sorted values `v` equal to one value (0 for no value).
fn largest_tie_share(v: &[f64]) -> f64 {
    let (mut best, mut run) = (0usize, 0usize);
    for (i, x) in v.iter().enumerate() {
        run = if i > 0 && v[i - 1] == *x { run + 1 } else { 1 };
        best = best.max(run);
    }
    if v.is_empty() {
        0.0
    } else {
        best as f64 / v.len() as f64
    }
}

/// Kernel truncation in [`kde`]: points farther than this many bandwidths from a grid
/// point are skipped (their weight is below exp(−50) ≈ 2e−22 of the peak).
const KERNEL_CUTOFF: f64 = 10.0;

/// The finite values of `data`, sorted ascending.
fn finite_sorted(data: &[f64]) -> Vec<f64> {
    let mut v: Vec<f64> = data.iter().copied().filter(|x| x.is_finite()).collect();
    v.sort_unstable_by(f64::total_cmp);
    v
}

/// The standard deviation of the bandwidth rules: about the refined mean
/// ([`stats::refined_mean`]), divisor n − 1, 0 for n < 2.
fn rule_sd(x: &[f64]) -> f64 {
    stats::sd(x, stats::refined_mean(x))
}

/// Replace a zero (or non-finite) scale as R's `bw.nrd0` does: sd, then |x₍₁₎|, then 1.
fn scale_fallback(scale: f64, sd: f64, sorted: &[f64]) -> f64 {
    [scale, sd, sorted[0].abs()]
        .into_iter()
        .find(|s| s.is_finite() && *s > 0.0)
        .unwrap_or(1.0)
}

/// Silverman's rule on sorted finite data (n ≥ 1).
fn silverman(sorted: &[f64]) -> f64 {
    let n = sorted.len() as f64;
    let sd = rule_sd(sorted);
    let iqr = quantile(sorted, 0.75) - quantile(sorted, 0.25);
    let scale = scale_fallback(sd.min(iqr / 1.34), sd, sorted);
    0.9 * scale * n.powf(-0.2)
}

/// Scott's rule on sorted finite data (n ≥ 1).
fn scott(sorted: &[f64]) -> f64 {
    let n = sorted.len() as f64;
    let sd = rule_sd(sorted);
    1.06 * scale_fallback(sd, sd, sorted) * n.powf(-0.2)
}

/// Bandwidth and how it was chosen, for sorted finite data (n ≥ 1).
fn select(sorted: &[f64], bw: Bandwidth) -> (f64, Method) {
    let fallback = |why| (silverman(sorted), Method::fallback(why));
    let (h, mut method) = match bw {
        Bandwidth::Silverman => (silverman(sorted), Method::of(Rule::Silverman)),
        Bandwidth::Scott => (scott(sorted), Method::of(Rule::Scott)),
        Bandwidth::Fixed(h) if h.is_finite() && h > 0.0 => (h, Method::of(Rule::Fixed)),
        Bandwidth::Fixed(_) => fallback(Fallback::InvalidFixed),
        Bandwidth::Isj if (ISJ_MAX_TIE_SHARE..1.0).contains(&largest_tie_share(sorted)) => {
            fallback(Fallback::IsjTies)
        }
        Bandwidth::Isj => match isj(sorted) {
            IsjResult::Bandwidth(h) => (h, Method::of(Rule::Isj)),
            IsjResult::Degenerate => fallback(Fallback::IsjDegenerate),
            IsjResult::Overflow => fallback(Fallback::IsjOverflow),
            IsjResult::NoRoot => fallback(Fallback::IsjNoRoot),
        },
    };
    // last guard (overflowing data ranges): a bandwidth is always finite and positive
    if h.is_finite() && h > 0.0 {
        (h, method)
    } else {
        method.replaced = true;
        (1.0, method)
    }
}

/// The bandwidth (data units) that [`kde`] uses with this selector; NaN with no finite value.
pub fn bandwidth(data: &[f64], bw: Bandwidth) -> f64 {
    let sorted = finite_sorted(data);
    if sorted.is_empty() {
        return f64::NAN;
    }
    select(&sorted, bw).0
}

/// Gaussian kernel density estimate f̂(x) = 1/(n h) Σᵢ φ((x − xᵢ)/h), evaluated on
/// `grid_points` regularly spaced points from min − 3h to max + 3h (both included).
///
/// `grid_points` is raised to 2 and capped at [`MAX_GRID_POINTS`]. The kernel is truncated
/// at 10 h (relative weight < 2e−22). The density is not renormalised: its integral over
/// the grid is 1 minus the kernel mass of the extreme points beyond 3h (≤ 0.27 % for a
/// single value, far less for spread data). No finite value: empty grid and density,
/// bandwidth NaN, method "none (no finite data)". (Data within a few bandwidths of ±f64::MAX
/// give grid ends that are not finite: no panic, but no usable density either.)
pub fn kde(data: &[f64], bw: Bandwidth, grid_points: usize) -> Kde {
    let sorted = finite_sorted(data);
    if sorted.is_empty() {
        return Kde {
            grid: Vec::new(),
            density: Vec::new(),
            bandwidth: f64::NAN,
            method: Method::of(Rule::None),
        };
    }
    let (h, method) = select(&sorted, bw);
    let m = grid_points.clamp(2, MAX_GRID_POINTS);
    let lo = sorted[0] - 3.0 * h;
    let hi = sorted[sorted.len() - 1] + 3.0 * h;
    let step = (hi - lo) / (m - 1) as f64;
    let grid: Vec<f64> = (0..m)
        .map(|i| if i == m - 1 { hi } else { lo + step * i as f64 })
        .collect();
    let norm = 1.0 / (sorted.len() as f64 * h * (2.0 * PI).sqrt());
    let density = grid
        .iter()
        .map(|&g| {
            let a = sorted.partition_point(|&x| x < g - KERNEL_CUTOFF * h);
            let b = sorted.partition_point(|&x| x <= g + KERNEL_CUTOFF * h);
            let s: f64 = sorted[a..b.max(a)]
                .iter()
                .map(|&x| {
                    let z = (g - x) / h;
                    (-0.5 * z * z).exp()
                })
                .sum();
            s * norm
        })
        .collect();
    Kde {
        grid,
        density,
        bandwidth: h,
        method,
    }
}

/// [`kde`] with a fixed bandwidth `h` (> 0, finite), for many resamples of a sample: the
/// same grid (min − 3h to max + 3h, `grid_points` points) and the same truncation at 10 h,
/// but each distinct value's kernel is evaluated along the grid by the exact Gaussian
/// recurrence φ(z + d) = φ(z)·exp(−z d − d²/2), whose ratio itself is multiplied by
/// exp(−d²) each step (d = grid step / h): three exponentials per distinct value instead
/// of one per (value, grid point), and a value repeated c times (a resample's ties) is
/// counted c times at once. Agrees with [`kde`] to about 1e-12 relative (the recurrence's
/// rounding over at most 20 h / step steps); each grid point's sum is taken in ascending
/// order of the values, as in [`kde`]. Method: "fixed". No finite value: as [`kde`].
pub fn kde_fixed_fast(data: &[f64], h: f64, grid_points: usize) -> Kde {
    let sorted = finite_sorted(data);
    if sorted.is_empty() || !(h.is_finite() && h > 0.0) {
        return kde(data, Bandwidth::Fixed(h), grid_points);
    }
    let m = grid_points.clamp(2, MAX_GRID_POINTS);
    let lo = sorted[0] - 3.0 * h;
    let hi = sorted[sorted.len() - 1] + 3.0 * h;
    let step = (hi - lo) / (m - 1) as f64;
    let grid: Vec<f64> = (0..m)
        .map(|i| if i == m - 1 { hi } else { lo + step * i as f64 })
        .collect();
    let mut density = vec![0.0; m];
    gauss_sums(&sorted, lo, step, h, &mut density);
    let norm = 1.0 / (sorted.len() as f64 * h * (2.0 * PI).sqrt());
    for v in density.iter_mut() {
        *v *= norm;
    }
    Kde {
        grid,
        density,
        bandwidth: h,
        method: Method::of(Rule::Fixed),
    }
}

/// Add Σᵢ exp(−((g − xᵢ)/h)²/2) over the ascending finite values `sorted` within
/// [`KERNEL_CUTOFF`]·h of each grid point g = lo + step·k (k < out.len()) to `out[k]`,
/// by the recurrence of [`kde_fixed_fast`] (tied values once, weighted by their count).
pub fn gauss_sums(sorted: &[f64], lo: f64, step: f64, h: f64, out: &mut [f64]) {
    let m = out.len();
    if m == 0 || !(step.is_finite() && step > 0.0) {
        return;
    }
    let d = step / h;
    // With z the first grid point's offset (g_a − x)/h and i = j − a, z_j = z + i·d and
    //   exp(−z_j²/2) = exp(−z²/2) · exp(−i²d²/2) · exp(−z·d)^i:
    // the middle factor is the same for every value (a table, `tail`), the last a
    // geometric sequence, advanced eight grid points at a time (eight independent products
    // instead of one chain of dependent ones; each term is the same product in every
    // build, so the sums do not depend on the instruction set).
    let window = ((2.0 * KERNEL_CUTOFF / d).floor() + 2.0).min(m as f64);
    if !window.is_finite() || window < 1.0 {
        return;
    }
    let tail: Vec<f64> = (0..window as usize)
        .map(|i| {
            let t = i as f64 * d;
            (-0.5 * t * t).exp()
        })
        .collect();
    let mut s = 0;
    while s < sorted.len() {
        let x = sorted[s];
        let mut e = s + 1;
        while e < sorted.len() && sorted[e] == x {
            e += 1;
        }
        let c = (e - s) as f64;
        s = e;
        // the grid points within the cutoff
        let a = ((x - KERNEL_CUTOFF * h - lo) / step).ceil().max(0.0);
        let b = ((x + KERNEL_CUTOFF * h - lo) / step).floor();
        if !(a.is_finite() && b.is_finite()) || b < a || a >= m as f64 {
            continue;
        }
        let a = a as usize;
        let b = (b as usize).min(m - 1).min(a + tail.len() - 1);
        let z = (lo + step * a as f64 - x) / h;
        let base = c * (-0.5 * z * z).exp();
        let ratio = (-z * d).exp();
        let mut pow = [1.0f64; 8];
        for l in 1..8 {
            pow[l] = pow[l - 1] * ratio;
        }
        let ratio8 = pow[7] * ratio;
        let o = &mut out[a..=b];
        let full = o.len() / 8 * 8;
        // whole blocks of eight in fixed-size arrays (which the compiler keeps in vector
        // registers), then the rest
        for (o, t) in o[..full].chunks_exact_mut(8).zip(tail.chunks_exact(8)) {
            let o: &mut [f64; 8] = o.try_into().expect("a block of 8");
            let t: &[f64; 8] = t.try_into().expect("a block of 8");
            for l in 0..8 {
                o[l] += base * t[l] * pow[l];
            }
            for p in &mut pow {
                *p *= ratio8;
            }
        }
        for (l, (o, t)) in o[full..].iter_mut().zip(&tail[full..]).enumerate() {
            *o += base * t * pow[l];
        }
    }
}

/// Histogram of the finite values over [min, max] with equal-width bins.
///
/// Bin count: `Some(k)` → k, clamped to [1, [`MAX_BINS`]]. `None` → Freedman–Diaconis:
/// width w = 2·IQR·n^(−1/3) (type-7 IQR), k = ⌈(max − min)/w⌉, and the k bins then divide
/// [min, max] exactly (width (max − min)/k ≤ w, as numpy's "fd"); when IQR = 0, Sturges'
/// k = ⌈log₂ n⌉ + 1; the automatic k is capped at [`MAX_AUTO_BINS`] (200).
/// All values equal (x): one bin (or k) over [x − |x|/2, x + |x|/2] ([x − ½, x + ½] if x = 0;
/// ends limited to ±f64::MAX).
/// Bin i is [edges[i], edges[i+1]), the last one closed. Should rounding make two edges
/// equal (ranges of a few ulps), k is halved until they are strictly increasing.
/// No finite value: all three vectors empty.
pub fn histogram(data: &[f64], bins: Option<usize>) -> Histogram {
    let sorted = finite_sorted(data);
    let n = sorted.len();
    if n == 0 {
        return Histogram {
            edges: Vec::new(),
            counts: Vec::new(),
            density: Vec::new(),
        };
    }
    let (mut lo, mut hi) = (sorted[0], sorted[n - 1]);
    let degenerate = lo >= hi;
    if degenerate {
        let half = if lo != 0.0 { 0.5 * lo.abs() } else { 0.5 };
        (lo, hi) = ((lo - half).max(-f64::MAX), (hi + half).min(f64::MAX));
    }
    let mut k = match bins {
        Some(k) => k.clamp(1, MAX_BINS),
        None if degenerate => 1,
        None => {
            let iqr = quantile(&sorted, 0.75) - quantile(&sorted, 0.25);
            let k = if iqr > 0.0 {
                let w = 2.0 * iqr * (n as f64).powf(-1.0 / 3.0);
                // saturating float→int cast: an overflowing ratio becomes usize::MAX
                ((hi - lo) / w).ceil() as usize
            } else {
                (n as f64).log2().ceil() as usize + 1
            };
            k.clamp(1, MAX_AUTO_BINS)
        }
    };
    let make_edges = |k: usize| -> Vec<f64> {
        (0..=k)
            .map(|i| {
                if i == k {
                    hi
                } else {
                    let t = i as f64 / k as f64;
                    if (hi - lo).is_finite() {
                        lo + (hi - lo) * t
                    } else {
                        // the range overflows: interpolate without forming it
                        lo * (1.0 - t) + hi * t
                    }
                }
            })
            .collect()
    };
    let mut edges = make_edges(k);
    while k > 1
        && edges
            .windows(2)
            .any(|w| w[0].partial_cmp(&w[1]) != Some(Ordering::Less))
    {
        k /= 2;
        edges = make_edges(k);
    }
    let mut counts = vec![0u64; k];
    for &x in &sorted {
        let i = edges
            .partition_point(|&e| e <= x)
            .saturating_sub(1)
            .min(k - 1);
        counts[i] += 1;
    }
    let density = counts
        .iter()
        .zip(edges.windows(2))
        .map(|(&c, w)| {
            if c == 0 {
                0.0
            } else {
                c as f64 / (n as f64 * (w[1] - w[0]))
            }
        })
        .collect();
    Histogram {
        edges,
        counts,
        density,
    }
}

// ---------------------------------------------------------------------------------------
// Improved Sheather–Jones (ISJ) bandwidth
// ---------------------------------------------------------------------------------------

enum IsjResult {
    Bandwidth(f64),
    /// fewer than two distinct values
    Degenerate,
    /// range × 1.2 is not a finite f64
    Overflow,
    NoRoot,
}

/// ISJ bandwidth of Botev, Grotowski & Kroese (2010), "Kernel density estimation via
/// diffusion", Ann. Statist. 38(5), 2916–2957, following the authors' reference
/// implementation (MATLAB `kde.m`, Botev 2007–2011):
///
/// 1. Grid: 2^14 points over [MIN, MAX] = [min − range/10, max + range/10], R = MAX − MIN;
///    the data, scaled to [0, 1] by (x − MIN)/R, are binned as `histc` does (each value
///    counted at the grid point at or below it) and normalised to sum 1: pⱼ.
/// 2. DCT-II: aₖ = Σⱼ pⱼ cos(π k (2j + 1)/(2·2^14)), k ≥ 1 (the reference's `a/2`).
/// 3. The paper's l-stage plug-in of the functionals ‖f^(s)‖²: with the heat-kernel
///    (diffusion) estimates
///    ‖f^(s)‖²(t) = 2 π^(2s) Σₖ k^(2s) aₖ² exp(−k² π² t),
///    the l-stage map γ^[l] (l = 7) iterates, for s = l−1, …, 2, the time
///    t_s = (2 c_s K_s / (N ‖f^(s+1)‖²))^(2/(3+2s)), c_s = (1 + 2^(−(s+½)))/3,
///    K_s = (1·3·5···(2s−1))/√(2π), starting from ‖f^(7)‖²(t); then
///    ξγ^[l](t) = (2 N √π ‖f^(2)‖²(t₂))^(−2/5) (the AMISE-optimal t = h² of a Gaussian
///    kernel given ‖f''‖²). N is the number of distinct values, as in the reference.
/// 4. t* solves t = ξγ^[7](t): as the reference `root`, the bracket [0, τ] with
///    τ = 10^(−12) + 0.01·(N′ − 50)/1000, N′ = clamp(N, 50, 1050), is doubled (up to 0.1)
///    until the function changes sign, and Brent's method finds the root in it (the
///    reference's way of preferring the smallest root when there are several). No sign change up to 0.1 → no root (the
///    caller falls back to Silverman; the reference would minimise |t − ξγ(t)| instead).
/// 5. h = √t* · R (back to data units).
fn isj(sorted: &[f64]) -> IsjResult {
    let n_grid = 1usize << ISJ_GRID_LOG2;
    let n = sorted.len();
    let (min, max) = (sorted[0], sorted[n - 1]);
    let range = max - min;
    let lo = min - range / 10.0;
    let r = (max + range / 10.0) - lo;
    if range <= 0.0 {
        return IsjResult::Degenerate;
    }
    if !r.is_finite() {
        return IsjResult::Overflow;
    }
    // histc binning on the grid lo + j·R/(n_grid − 1)
    let mut p = vec![0.0; n_grid];
    let scale = (n_grid - 1) as f64 / r;
    for &x in sorted {
        let j = ((x - lo) * scale).floor();
        // saturating cast; NaN cannot occur (finite data, finite range)
        let j = (j.max(0.0) as usize).min(n_grid - 1);
        p[j] += 1.0;
    }
    for v in &mut p {
        *v /= n as f64;
    }
    let a = dct2(&p);
    let k2: Vec<f64> = (1..n_grid).map(|k| (k * k) as f64).collect();
    let a2: Vec<f64> = a[1..].iter().map(|v| v * v).collect();
    let distinct = 1 + sorted.windows(2).filter(|w| w[1] != w[0]).count();
    let nd = distinct as f64;
    let g = |t: f64| isj_fixed_point(t, nd, &k2, &a2);
    match isj_root(g, distinct) {
        Some(t) => IsjResult::Bandwidth(t.sqrt() * r),
        None => IsjResult::NoRoot,
    }
}

/// ‖f^(s)‖²(t) = 2 π^(2s) Σₖ (k²)^s aₖ² exp(−k² π² t) (Botev et al. 2010, eq. (29)).
/// k² ascends, so the sum stops at the first term whose exponential underflows to exactly
/// 0 (exp(−746) = 0 in f64): the result is the full sum, bit for bit.
fn isj_norm(s: i32, t: f64, k2: &[f64], a2: &[f64]) -> f64 {
    let mut sum = 0.0;
    for (&i, &a) in k2.iter().zip(a2) {
        let arg = i * PI * PI * t;
        if arg > 746.0 {
            break;
        }
        sum += i.powi(s) * a * (-arg).exp();
    }
    2.0 * PI.powi(2 * s) * sum
}

/// t − ξγ^[7](t), the reference implementation's `fixed_point` (l = 7).
fn isj_fixed_point(t: f64, n: f64, k2: &[f64], a2: &[f64]) -> f64 {
    const L: i32 = 7;
    let mut f = isj_norm(L, t, k2, a2);
    for s in (2..L).rev() {
        let k0 = (1..=s).map(|j| (2 * j - 1) as f64).product::<f64>() / (2.0 * PI).sqrt();
        let c = (1.0 + 0.5f64.powf(s as f64 + 0.5)) / 3.0;
        let time = (2.0 * c * k0 / n / f).powf(2.0 / (3.0 + 2.0 * s as f64));
        f = isj_norm(s, time, k2, a2);
    }
    t - (2.0 * n * PI.sqrt() * f).powf(-0.4)
}

/// Root search of the reference implementation: growing bracket [0, τ], then Brent.
fn isj_root(f: impl Fn(f64) -> f64, n: usize) -> Option<f64> {
    let n = n.clamp(50, 1050) as f64;
    let mut tol = 1e-12 + 0.01 * (n - 50.0) / 1000.0;
    let f0 = f(0.0);
    if !f0.is_finite() || f0 == 0.0 {
        return None;
    }
    loop {
        let ft = f(tol);
        if ft.is_nan() {
            return None;
        }
        if ft == 0.0 {
            return Some(tol);
        }
        if (ft > 0.0) != (f0 > 0.0) {
            return brent(&f, 0.0, tol, f0, ft).filter(|t| *t > 0.0 && t.is_finite());
        }
        if tol >= 0.1 {
            return None;
        }
        tol = (2.0 * tol).min(0.1);
    }
}

/// Brent's method (Brent 1973, `zeroin`; as in Numerical Recipes' `zbrent`) on [a, b] with
/// f(a), f(b) of opposite signs, to machine precision. None if f gives NaN.
fn brent(f: &impl Fn(f64) -> f64, a: f64, b: f64, fa: f64, fb: f64) -> Option<f64> {
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    let (mut c, mut fc) = (b, fb);
    let (mut d, mut e) = (b - a, b - a);
    for _ in 0..300 {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * f64::MIN_POSITIVE;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 || fb == 0.0 {
            return Some(b);
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            // inverse quadratic interpolation or secant
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                let q0 = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * q0 * (q0 - r) - (b - a) * (r - 1.0));
                q = (q0 - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            }
            p = p.abs();
            let min1 = 3.0 * xm * q - (tol1 * q).abs();
            let min2 = (e * q).abs();
            if 2.0 * p < min1.min(min2) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        fb = f(b);
        if fb.is_nan() {
            return None;
        }
    }
    Some(b)
}

/// DCT-II, Xₖ = Σⱼ xⱼ cos(π k (2j + 1)/(2m)), for a power-of-two length m, by one complex
/// FFT of the reordered sequence (Makhoul 1980): vⱼ = x₂ⱼ, v_(m−1−j) = x₂ⱼ₊₁,
/// Xₖ = Re(e^(−iπk/(2m)) Vₖ). This is the reference `dct1d` without its factor 2 (k ≥ 1).
fn dct2(x: &[f64]) -> Vec<f64> {
    let m = x.len();
    if m < 2 {
        return x.to_vec();
    }
    let mut re = vec![0.0; m];
    let mut im = vec![0.0; m];
    for j in 0..m / 2 {
        re[j] = x[2 * j];
        re[m - 1 - j] = x[2 * j + 1];
    }
    fft(&mut re, &mut im);
    (0..m)
        .map(|k| {
            let (s, c) = (-PI * k as f64 / (2.0 * m as f64)).sin_cos();
            re[k] * c - im[k] * s
        })
        .collect()
}

/// In-place iterative radix-2 FFT (forward, e^(−2πi jk/m)); m must be a power of two.
/// (Also Welch's PSD estimate's, [`super::spectrum`].)
pub(crate) fn fft(re: &mut [f64], im: &mut [f64]) {
    let m = re.len();
    if m < 2 || !m.is_power_of_two() || im.len() != m {
        return;
    }
    let mut j = 0usize;
    for i in 1..m {
        let mut bit = m >> 1;
        while j & bit != 0 {
            j ^= bit;
            bit >>= 1;
        }
        j |= bit;
        if i < j {
            re.swap(i, j);
            im.swap(i, j);
        }
    }
    // twiddles e^(−2πi k/m), k < m/2, each computed directly (no recurrence drift)
    let tw: Vec<(f64, f64)> = (0..m / 2)
        .map(|k| {
            let (s, c) = (-2.0 * PI * k as f64 / m as f64).sin_cos();
            (c, s)
        })
        .collect();
    let mut len = 2;
    while len <= m {
        let half = len / 2;
        let stride = m / len;
        for start in (0..m).step_by(len) {
            for k in 0..half {
                let (wr, wi) = tw[k * stride];
                let (i0, i1) = (start + k, start + k + half);
                let xr = re[i1] * wr - im[i1] * wi;
                let xi = re[i1] * wi + im[i1] * wr;
                re[i1] = re[i0] - xr;
                im[i1] = im[i0] - xi;
                re[i0] += xr;
                im[i0] += xi;
            }
        }
        len <<= 1;
    }
}

/// A local maximum of a density that is not counted as a peak (a mode) because its
/// topographic prominence is below the threshold: a shoulder or a small bump on the curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Shoulder {
    /// Position (data units).
    pub x: f64,
    /// Density at the bump (1/data unit).
    pub density: f64,
    /// Its topographic prominence as a fraction of the highest density (below the threshold).
    pub prominence: f64,
}

/// Visible bumps of the density that the peak finder does not count: the local maxima of
/// `kde` whose topographic prominence (as [`crate::analysis::modes::kde_modes`] defines it)
/// is below `threshold` × the highest density, so they are not modes. A bump counts only
/// when it is visible on the plotted curve: its height is at least 1 % of the highest
/// density (tails' wiggles are not named) and its prominence at least 10⁻⁶ of it (rounding
/// ripple is not named). Ascending x. With a threshold of 0 (every maximum a peak) or a
/// density without a positive value, none.
pub fn shoulders(kde: &Kde, threshold: f64) -> Vec<Shoulder> {
    let all = crate::analysis::modes::kde_modes(kde, 0.0);
    let top = all.peaks.iter().map(|p| p.density).fold(0.0, f64::max);
    if !(top > 0.0 && threshold.is_finite() && threshold > 0.0) {
        return Vec::new();
    }
    all.peaks
        .iter()
        .filter(|p| {
            let rel = p.prominence / top;
            rel < threshold && rel >= 1e-6 && p.density >= 0.01 * top
        })
        .map(|p| Shoulder {
            x: p.x,
            density: p.density,
            prominence: p.prominence / top,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sums against the direct sum of exp(−((g − x)/h)²/2) over every value within the
    /// cutoff: within 1e-12 of the largest sum, for values with ties, beyond both ends of
    /// the grid, wide and narrow kernels, and windows longer and shorter than 8 points.
    #[test]
    fn gauss_sums_match_the_direct_sum() {
        let mut seed = 9u64;
        let mut v: Vec<f64> = (0..1003)
            .map(|_| {
                seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
                let u = (seed >> 11) as f64 / (1u64 << 53) as f64;
                if u < 0.3 {
                    (u * 50.0).floor()
                } else {
                    u * 40.0 - 10.0
                }
            })
            .collect();
        v.sort_unstable_by(f64::total_cmp);
        for (lo, step, h, m) in [
            (0.0, 0.05, 0.7, 512),
            (-3.0, 0.2, 0.05, 64),
            (20.0, 0.01, 2.0, 300),
            (-12.0, 0.1, 0.3, 512),
        ] {
            for len in [0, 1, 3, 4, 5, 1003] {
                let mut got = vec![0.0; m];
                gauss_sums(&v[..len], lo, step, h, &mut got);
                let want: Vec<f64> = (0..m)
                    .map(|k| {
                        let g = lo + step * k as f64;
                        v[..len]
                            .iter()
                            .filter(|x| (g - **x).abs() <= KERNEL_CUTOFF * h)
                            .map(|x| (-0.5 * ((g - x) / h).powi(2)).exp())
                            .sum::<f64>()
                    })
                    .collect();
                let top = want.iter().copied().fold(0.0, f64::max).max(1e-300);
                for k in 0..m {
                    assert!(
                        (got[k] - want[k]).abs() <= 1e-12 * top,
                        "lo {lo} step {step} h {h} len {len} k {k}: {} against {}",
                        got[k],
                        want[k]
                    );
                }
            }
        }
    }

    use crate::rng::{open01, stream};
    use crate::sampling::distributions::{norm_pdf, norm_quantile};

    fn normal_sample(n: usize, seed: u64) -> Vec<f64> {
        let mut rng = stream(seed, "test-normal", 0);
        (0..n).map(|_| norm_quantile(open01(&mut rng))).collect()
    }

    /// 0.5·N(−2, 0.5²) + 0.5·N(2, 0.5²): component by one uniform, value by inverse CDF.
    fn mixture_sample(n: usize, seed: u64) -> Vec<f64> {
        let mut rng = stream(seed, "test-mixture", 0);
        (0..n)
            .map(|_| {
                let c = if open01(&mut rng) < 0.5 { -2.0 } else { 2.0 };
                c + 0.5 * norm_quantile(open01(&mut rng))
            })
            .collect()
    }

    fn mixture_pdf(x: f64) -> f64 {
        0.5 * (norm_pdf((x + 2.0) / 0.5) + norm_pdf((x - 2.0) / 0.5)) / 0.5
    }

    fn trapezoid(x: &[f64], y: &[f64]) -> f64 {
        x.windows(2)
            .zip(y.windows(2))
            .map(|(x, y)| 0.5 * (x[1] - x[0]) * (y[0] + y[1]))
            .sum()
    }

    /// ∫ (f̂ − f)² over the KDE grid (trapezoid). The grid spans the data ± 3h, so the
    /// analytic density outside it adds < 1e−7 here.
    fn ise(k: &Kde, f: impl Fn(f64) -> f64) -> f64 {
        let sq: Vec<f64> = k
            .grid
            .iter()
            .zip(&k.density)
            .map(|(&x, &d)| (d - f(x)).powi(2))
            .collect();
        trapezoid(&k.grid, &sq)
    }

    /// The recurrence KDE of resamples agrees with the direct one within 1e-11 of the
    /// peak density, on a bimodal sample and on a resample of it (ties), on the same grid.
    #[test]
    fn fast_fixed_kde_matches_the_direct_sum() {
        let x = mixture_sample(2000, 4);
        let mut rng = stream(8, "test-resample", 0);
        let r: Vec<f64> = (0..x.len())
            .map(|_| x[((open01(&mut rng) * x.len() as f64) as usize).min(x.len() - 1)])
            .collect();
        for data in [&x, &r] {
            for h in [0.05, 0.3] {
                let a = kde(data, Bandwidth::Fixed(h), 512);
                let b = kde_fixed_fast(data, h, 512);
                assert_eq!(a.grid, b.grid);
                let peak = a.density.iter().copied().fold(0.0, f64::max);
                let worst = a
                    .density
                    .iter()
                    .zip(&b.density)
                    .map(|(p, q)| (p - q).abs())
                    .fold(0.0, f64::max);
                assert!(worst <= 1e-11 * peak, "h {h}: {worst} vs peak {peak}");
                assert_eq!(a.method, b.method);
            }
        }
    }

    #[test]
    fn quantile_type7_known_values() {
        // R: quantile(1:10, c(0, .1, .25, .5, .9, 1)) = 1, 1.9, 3.25, 5.5, 9.1, 10
        let x: Vec<f64> = (1..=10).map(f64::from).collect();
        for (p, q) in [
            (0.0, 1.0),
            (0.1, 1.9),
            (0.25, 3.25),
            (0.5, 5.5),
            (0.9, 9.1),
            (1.0, 10.0),
        ] {
            assert!(
                (quantile(&x, p) - q).abs() < 1e-12,
                "p = {p}: {}",
                quantile(&x, p)
            );
        }
        // R: quantile(c(1, 3, 7, 15), c(.3, .75)) = 2.8, 9
        let y = [1.0, 3.0, 7.0, 15.0];
        assert!((quantile(&y, 0.3) - 2.8).abs() < 1e-12);
        assert!((quantile(&y, 0.75) - 9.0).abs() < 1e-12);
        assert!(quantile(&[], 0.5).is_nan());
        assert!(quantile(&y, f64::NAN).is_nan());
        assert_eq!(quantile(&[4.2], 0.3), 4.2);
        assert_eq!(quantile(&y, -1.0), 1.0);
        assert_eq!(quantile(&y, 2.0), 15.0);
        assert_eq!(quantile(&[2.0, 2.0, 2.0], 0.4), 2.0);
    }

    #[test]
    fn dct_matches_direct_sum() {
        let mut rng = stream(1, "test-dct", 0);
        for m in [2usize, 4, 64, 256] {
            let x: Vec<f64> = (0..m).map(|_| open01(&mut rng) - 0.5).collect();
            let fast = dct2(&x);
            for (k, fk) in fast.iter().enumerate() {
                let direct: f64 = x
                    .iter()
                    .enumerate()
                    .map(|(j, v)| v * (PI * k as f64 * (2 * j + 1) as f64 / (2 * m) as f64).cos())
                    .sum();
                assert!(
                    (fk - direct).abs() < 1e-12,
                    "m = {m}, k = {k}: {fk} vs {direct}"
                );
            }
        }
    }

    #[test]
    fn bandwidth_rules_exact() {
        let x = normal_sample(500, 3);
        let s = finite_sorted(&x);
        let sd = rule_sd(&s);
        let iqr = quantile(&s, 0.75) - quantile(&s, 0.25);
        let n = 500f64;
        let silv = 0.9 * sd.min(iqr / 1.34) * n.powf(-0.2);
        let scott = 1.06 * sd * n.powf(-0.2);
        assert!((bandwidth(&x, Bandwidth::Silverman) - silv).abs() < 1e-14);
        assert!((bandwidth(&x, Bandwidth::Scott) - scott).abs() < 1e-14);
        assert_eq!(bandwidth(&x, Bandwidth::Fixed(0.3)), 0.3);
        // invalid fixed → Silverman
        assert_eq!(
            bandwidth(&x, Bandwidth::Fixed(-1.0)),
            bandwidth(&x, Bandwidth::Silverman)
        );
        assert_eq!(
            kde(&x, Bandwidth::Fixed(f64::NAN), 64).method.to_string(),
            "silverman (invalid fixed bandwidth)"
        );
        // scale fallbacks (R's bw.nrd0): IQR = 0 but sd > 0 → sd
        let y = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 5.0];
        let sdy = rule_sd(&y);
        assert!((bandwidth(&y, Bandwidth::Silverman) - 0.9 * sdy * 8f64.powf(-0.2)).abs() < 1e-14);
        // all equal → |x|; zero → 1
        assert!(
            (bandwidth(&[2.0; 32], Bandwidth::Silverman) - 0.9 * 2.0 * 32f64.powf(-0.2)).abs()
                < 1e-14
        );
        assert!((bandwidth(&[0.0; 32], Bandwidth::Scott) - 1.06 * 32f64.powf(-0.2)).abs() < 1e-14);
        assert!(bandwidth(&[], Bandwidth::Isj).is_nan());
        assert!(bandwidth(&[f64::NAN, f64::INFINITY], Bandwidth::Silverman).is_nan());
    }

    #[test]
    fn bandwidth_serde() {
        for (b, s) in [
            (Bandwidth::Isj, "\"isj\""),
            (Bandwidth::Silverman, "\"silverman\""),
            (Bandwidth::Scott, "\"scott\""),
            (Bandwidth::Fixed(0.25), "{\"fixed\":0.25}"),
        ] {
            assert_eq!(serde_json::to_string(&b).unwrap(), s);
            assert_eq!(serde_json::from_str::<Bandwidth>(s).unwrap(), b);
        }
    }

    /// Tolerances fixed before running: ISE < 0.002 (normal, ISJ and Silverman), < 0.005
    /// (mixture, ISJ); ISJ within 30 % of Silverman for the normal, below 0.6× Silverman
    /// for the mixture (AMISE-optimal h ≈ 0.13 there vs Silverman's ≈ 0.40).
    #[test]
    fn kde_ise_and_isj_vs_silverman() {
        let x = normal_sample(2000, 11);
        let k_isj = kde(&x, Bandwidth::Isj, 512);
        let k_sil = kde(&x, Bandwidth::Silverman, 512);
        assert_eq!(k_isj.method, Method::of(Rule::Isj));
        let (e_isj, e_sil) = (ise(&k_isj, norm_pdf), ise(&k_sil, norm_pdf));
        eprintln!(
            "normal n=2000: h_isj = {:.5}, h_silverman = {:.5}, ISE isj = {e_isj:.3e}, silverman = {e_sil:.3e}",
            k_isj.bandwidth, k_sil.bandwidth
        );
        assert!(e_isj < 0.002 && e_sil < 0.002);
        assert!((k_isj.bandwidth / k_sil.bandwidth - 1.0).abs() < 0.3);

        let y = mixture_sample(2000, 12);
        let m_isj = kde(&y, Bandwidth::Isj, 512);
        let m_sil = kde(&y, Bandwidth::Silverman, 512);
        let e_m = ise(&m_isj, mixture_pdf);
        eprintln!(
            "mixture n=2000: h_isj = {:.5}, h_silverman = {:.5}, ISE isj = {e_m:.3e}, silverman = {:.3e}",
            m_isj.bandwidth,
            m_sil.bandwidth,
            ise(&m_sil, mixture_pdf)
        );
        assert_eq!(m_isj.method, Method::of(Rule::Isj));
        assert!(e_m < 0.005);
        assert!(m_isj.bandwidth < 0.6 * m_sil.bandwidth);
    }

    #[test]
    fn kde_grid_and_integral() {
        let x = mixture_sample(2000, 5);
        for bw in [
            Bandwidth::Isj,
            Bandwidth::Silverman,
            Bandwidth::Scott,
            Bandwidth::Fixed(0.2),
        ] {
            let k = kde(&x, bw, 512);
            assert_eq!(k.grid.len(), 512);
            assert_eq!(k.density.len(), 512);
            let (lo, hi) = x
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                    (a.min(v), b.max(v))
                });
            assert!((k.grid[0] - (lo - 3.0 * k.bandwidth)).abs() < 1e-12);
            assert_eq!(k.grid[511], hi + 3.0 * k.bandwidth);
            let integral = trapezoid(&k.grid, &k.density);
            assert!((integral - 1.0).abs() < 1e-3, "{bw:?}: ∫ = {integral}");
            assert!(k.density.iter().all(|d| d.is_finite() && *d >= 0.0));
        }
    }

    #[test]
    fn kde_edge_cases_do_not_panic() {
        let e = kde(&[], Bandwidth::Isj, 512);
        assert!(e.grid.is_empty() && e.density.is_empty() && e.bandwidth.is_nan());
        let nan_only = kde(&[f64::NAN, f64::NEG_INFINITY], Bandwidth::Silverman, 512);
        assert!(nan_only.grid.is_empty());
        // one value: a single Gaussian, ∫ over ±3h = 0.9973
        let one = kde(&[3.0], Bandwidth::Isj, 1001);
        assert_eq!(
            one.method.to_string(),
            "silverman (isj needs two distinct values)"
        );
        assert!((trapezoid(&one.grid, &one.density) - 0.9973).abs() < 1e-3);
        let eq = kde(&[5.0; 400], Bandwidth::Isj, 512);
        assert!(eq.bandwidth > 0.0 && eq.density.iter().all(|d| d.is_finite()));
        // NaN filtered: same as without
        let x = normal_sample(300, 2);
        let mut with_nan = x.clone();
        with_nan.extend([f64::NAN, f64::INFINITY, f64::NEG_INFINITY]);
        assert_eq!(
            kde(&x, Bandwidth::Isj, 256),
            kde(&with_nan, Bandwidth::Isj, 256)
        );
        // tiny grids are raised to 2 points
        assert_eq!(kde(&x, Bandwidth::Scott, 0).grid.len(), 2);
        // two values, huge values: finite, positive bandwidth, no panic
        for d in [
            vec![1.0, 2.0],
            vec![-1e308, 1e308],
            vec![1e-300, 2e-300],
            vec![0.0, 5e-324],
        ] {
            for bw in [Bandwidth::Isj, Bandwidth::Silverman, Bandwidth::Scott] {
                let k = kde(&d, bw, 64);
                assert!(
                    k.bandwidth.is_finite() && k.bandwidth > 0.0,
                    "{d:?} {bw:?}: {k:?}"
                );
            }
        }
        // order of the data does not matter
        let mut r = x.clone();
        r.reverse();
        assert_eq!(kde(&x, Bandwidth::Isj, 128), kde(&r, Bandwidth::Isj, 128));
    }

    #[test]
    fn isj_falls_back_on_a_point_mass() {
        // a new user's rig (review of issue 30): 38 % of the samples never touch (W̄ = 0
        // exactly), the rest spread over 50–150 mW; ISJ's bandwidth collapsed onto the
        // zeros (0.001 mW) and the pdf showed one peak
        let mut v: Vec<f64> = (0..152).map(|_| 0.0).collect();
        v.extend((0..248).map(|i| 50.0 + 100.0 * (i as f64 + 0.5) / 248.0));
        let k = kde(&v, Bandwidth::Isj, 512);
        assert_eq!(
            k.method,
            Method::fallback(Fallback::IsjTies),
            "{}",
            k.method
        );
        assert!(k.bandwidth > 1.0, "{}", k.bandwidth);
        let m = crate::analysis::modes::kde_modes(&k, 0.05);
        assert!(m.count >= 2, "{m:?}");
        // under 5 % tied, ISJ is kept; every value equal is still "two distinct values"
        let mut w: Vec<f64> = (0..19).map(|_| 0.0).collect();
        w.extend((0..381).map(|i| 50.0 + 100.0 * (i as f64 + 0.5) / 381.0));
        assert_eq!(kde(&w, Bandwidth::Isj, 512).method, Method::of(Rule::Isj));
        let c = kde(&[3.0; 10], Bandwidth::Isj, 64);
        assert_eq!(c.method, Method::fallback(Fallback::IsjDegenerate));
    }

    #[test]
    fn isj_is_deterministic_and_scale_equivariant() {
        let x = normal_sample(400, 9);
        let h = bandwidth(&x, Bandwidth::Isj);
        assert_eq!(h, bandwidth(&x, Bandwidth::Isj));
        let y: Vec<f64> = x.iter().map(|v| 1e-3 * v + 5e-3).collect();
        let hy = bandwidth(&y, Bandwidth::Isj);
        assert!((hy / (1e-3 * h) - 1.0).abs() < 1e-6, "{hy} vs {}", 1e-3 * h);
    }

    #[test]
    fn histogram_counts_density_and_rules() {
        let x = normal_sample(2000, 21);
        let h = histogram(&x, None);
        let s = finite_sorted(&x);
        let iqr = quantile(&s, 0.75) - quantile(&s, 0.25);
        let range = s[1999] - s[0];
        let w = 2.0 * iqr * 2000f64.powf(-1.0 / 3.0);
        let k = (range / w).ceil() as usize;
        assert_eq!(h.counts.len(), k);
        assert_eq!(h.edges.len(), k + 1);
        assert_eq!(h.edges[0], s[0]);
        assert_eq!(h.edges[k], s[1999]);
        for e in h.edges.windows(2) {
            assert!((e[1] - e[0] - range / k as f64).abs() < 1e-12);
            assert!(e[1] - e[0] <= w + 1e-12);
        }
        assert_eq!(h.counts.iter().sum::<u64>(), 2000);
        let integral: f64 = h
            .density
            .iter()
            .zip(h.edges.windows(2))
            .map(|(d, e)| d * (e[1] - e[0]))
            .sum();
        assert!((integral - 1.0).abs() < 1e-12);
        // every value in its bin
        for &v in &s {
            let i = h
                .edges
                .partition_point(|&e| e <= v)
                .saturating_sub(1)
                .min(k - 1);
            assert!(h.edges[i] <= v && (v < h.edges[i + 1] || i == k - 1));
        }
        // explicit count
        let h10 = histogram(&x, Some(10));
        assert_eq!(h10.counts.len(), 10);
        assert_eq!(h10.counts.iter().sum::<u64>(), 2000);
        assert_eq!(histogram(&x, Some(0)).counts, vec![2000]);
    }

    #[test]
    fn histogram_fallbacks() {
        // IQR = 0 → Sturges: ⌈log₂ 11⌉ + 1 = 5
        let mut y = vec![0.0; 9];
        y.extend([1.0, 1.0]);
        let h = histogram(&y, None);
        assert_eq!(h.counts.len(), 5);
        assert_eq!(h.counts, vec![9, 0, 0, 0, 2]);
        // a far outlier: Freedman–Diaconis would ask for ~10^6 bins, capped at 200
        let mut z: Vec<f64> = (0..1000).map(|i| i as f64 / 1000.0).collect();
        z.push(1e6);
        assert_eq!(histogram(&z, None).counts.len(), MAX_AUTO_BINS);
        // all equal, single value, empty, NaN
        let e = histogram(&[2.0; 7], None);
        assert_eq!(
            (e.edges.clone(), e.counts.clone()),
            (vec![1.0, 3.0], vec![7])
        );
        assert!((e.density[0] - 0.5).abs() < 1e-15);
        assert_eq!(histogram(&[0.0], None).edges, vec![-0.5, 0.5]);
        assert_eq!(histogram(&[2.0; 7], Some(4)).counts.iter().sum::<u64>(), 7);
        let empty = histogram(&[f64::NAN], None);
        assert!(empty.edges.is_empty() && empty.counts.is_empty() && empty.density.is_empty());
        let w = histogram(&[1.0, f64::NAN, 2.0, f64::INFINITY, 3.0], Some(2));
        assert_eq!(w.counts, vec![1, 2]);
        // ranges of a few ulps and huge ranges: no panic, all values counted
        let tiny = [1.0, 1.0 + f64::EPSILON];
        assert_eq!(histogram(&tiny, Some(100)).counts.iter().sum::<u64>(), 2);
        let huge = [-1e308, 0.0, 1e308];
        let top = histogram(&[f64::MAX; 3], None);
        assert_eq!(
            (top.edges.clone(), top.counts.clone()),
            (vec![0.5 * f64::MAX, f64::MAX], vec![3])
        );
        let hh = histogram(&huge, None);
        assert_eq!(hh.counts.iter().sum::<u64>(), 3);
        assert!(hh.edges.iter().chain(&hh.density).all(|v| v.is_finite()));
        assert_eq!((hh.edges[0], *hh.edges.last().unwrap()), (-1e308, 1e308));
    }

    /// Reference values of the fixed-point function and root finder, from the doctests of
    /// KDEpy's `bw_selection.py` ("from the matlab code"). KDEpy's a2 is the square of
    /// scipy's DCT-II, i.e. 4× ours, hence the division by 4.
    #[test]
    fn isj_fixed_point_matches_reference_values() {
        let i50: Vec<f64> = (1..=50).map(f64::from).collect();
        let a50: Vec<f64> = i50.iter().map(|v| v / 4.0).collect();
        let v = isj_fixed_point(0.01, 50.0, &i50, &a50);
        assert!((v - 0.009907622029396762).abs() < 1e-15, "{v}");
        let i10: Vec<f64> = (1..=10).map(f64::from).collect();
        let a10: Vec<f64> = i10.iter().map(|v| v / 4.0).collect();
        let v = isj_fixed_point(0.07, 25.0, &i10, &a10);
        assert!((v - 0.06834229152571748).abs() < 1e-15, "{v}");
        // scipy's brentq stops at xtol = 2e-12, hence the looser comparison
        let t = isj_root(|t| isj_fixed_point(t, 50.0, &i50, &a50), 50).unwrap();
        assert!((t - 9.237610787616029e-05).abs() < 1e-11, "{t}");
    }

    /// A constructed density: a main peak at 0 (height 1), a shoulder near 2.1 (a bump of
    /// prominence ≈ 0.007 on the main peak's flank), a clear second peak at 6 (height 0.5),
    /// and a tail wiggle at 9 lower than 1 % of the top.
    #[test]
    fn shoulders_are_the_maxima_below_the_prominence_threshold() {
        let grid: Vec<f64> = (0..=1500).map(|i| -3.0 + i as f64 * 0.01).collect();
        let g = |x: f64, c: f64, s: f64| (-0.5 * ((x - c) / s).powi(2)).exp();
        let density: Vec<f64> = grid
            .iter()
            .map(|&x| {
                g(x, 0.0, 1.0)
                    + 0.08 * g(x, 2.2, 0.15)
                    + 0.5 * g(x, 6.0, 0.5)
                    + 0.004 * g(x, 9.0, 0.1)
            })
            .collect();
        let k = Kde {
            grid,
            density,
            bandwidth: 0.1,
            method: Method::of(Rule::Fixed),
        };
        // the peak finder at 5 %: two modes (0 and 6), the bump is not one of them
        let m = crate::analysis::modes::kde_modes(&k, 0.05);
        assert_eq!(m.count, 2, "{m:?}");
        let s = shoulders(&k, 0.05);
        assert_eq!(s.len(), 1, "{s:?}");
        assert!((s[0].x - 2.13).abs() < 0.05, "{s:?}");
        assert!(s[0].prominence > 0.005 && s[0].prominence < 0.01, "{s:?}");
        assert!((s[0].density - 0.175).abs() < 0.01, "{s:?}");
        // a lower threshold (above the wiggle's 0.4 %) counts the bump as a peak: no
        // shoulder left, the wiggle too low to name
        let lower = s[0].prominence * 0.9;
        assert_eq!(crate::analysis::modes::kde_modes(&k, lower).count, 3);
        assert!(shoulders(&k, lower).is_empty());
        // a threshold above the second peak's prominence names it too (never the top)
        let s2 = shoulders(&k, 0.6);
        assert_eq!(s2.len(), 2, "{s2:?}");
        assert!((s2[1].x - 6.0).abs() < 0.05);
        // nothing to name: a plain Gaussian, an empty or zero density, a zero threshold
        let plain = Kde {
            density: k.grid.iter().map(|&x| g(x, 0.0, 1.0)).collect(),
            ..k.clone()
        };
        assert!(shoulders(&plain, 0.05).is_empty());
        assert!(shoulders(&k, 0.0).is_empty());
        assert!(shoulders(&k, f64::NAN).is_empty());
        let zero = Kde {
            density: vec![0.0; k.grid.len()],
            ..k.clone()
        };
        assert!(shoulders(&zero, 0.05).is_empty());
    }
}
