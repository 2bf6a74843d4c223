//! Global sensitivity of a scalar output to the random inputs: rank correlations
//! (Spearman, PRCC), the given-data first-order Sobol index, and the Saltelli pick-freeze
//! estimators of first-order and total Sobol indices, with analytic test functions.
//!
//! Conventions shared by every function here:
//!
//! * Pure and deterministic: the result depends only on the arguments. Bootstrap resamples
//!   come from `crate::rng::stream(seed, purpose, replicate)`, one ChaCha20 stream per
//!   replicate, and every sum is taken in index order.
//! * Non-finite data: observations (pairs, rows) containing a NaN or ±∞ anywhere in the
//!   quantities a function uses are dropped before anything else is computed. Slices that
//!   should have equal lengths but do not are cut to their common prefix.
//! * Nothing panics on degenerate input. NaN is returned only where the quantity is
//!   mathematically undefined (a zero variance in a denominator, too few observations);
//!   each function says when.
//! * Bootstrap intervals are percentile intervals: the `(1 − level)/2` and `(1 + level)/2`
//!   quantiles ([`super::stats::percentile_interval`]: the one type-7 quantile) of the
//!   finite bootstrap replicates. `level` must lie in the open interval (0, 1) and `n_boot` must be
//!   positive, otherwise the interval is `(NaN, NaN)`.

use super::stats::{draw_index, level_ok, mean, percentile_interval, variance};
use nalgebra::DMatrix;
use rand_chacha::ChaCha20Rng;
use serde::Serialize;

// ---------------------------------------------------------------------------------------
// small helpers
// ---------------------------------------------------------------------------------------

/// Pearson correlation, two-pass (centred) sums in index order. NaN if fewer than two
/// values or if either variable has zero variance.
pub(crate) fn pearson(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len().min(y.len());
    if n < 2 {
        return f64::NAN;
    }
    let (x, y) = (&x[..n], &y[..n]);
    let (mx, my) = (mean(x), mean(y));
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        let (dx, dy) = (a - mx, b - my);
        sxy += dx * dy;
        sxx += dx * dx;
        syy += dy * dy;
    }
    if sxx <= 0.0 || syy <= 0.0 {
        return f64::NAN;
    }
    (sxy / (sxx.sqrt() * syy.sqrt())).clamp(-1.0, 1.0)
}

/// The pairs of the common prefix of `x` and `y` in which both values are finite.
fn finite_pairs(x: &[f64], y: &[f64]) -> (Vec<f64>, Vec<f64>) {
    x.iter()
        .zip(y)
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(a, b)| (*a, *b))
        .unzip()
}

// ---------------------------------------------------------------------------------------
// rank correlations
// ---------------------------------------------------------------------------------------

/// Ranks 1..=m of the finite values of `x` (m = their number), ties receiving the average
/// of the ranks they span ("fractional" ranking). Non-finite entries are left out of the
/// ranking and get rank NaN.
pub fn ranks(x: &[f64]) -> Vec<f64> {
    let mut r = vec![f64::NAN; x.len()];
    let mut idx: Vec<usize> = (0..x.len()).filter(|&i| x[i].is_finite()).collect();
    // stable sort: ties stay in index order (irrelevant to the result, but deterministic)
    idx.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    let mut s = 0;
    while s < idx.len() {
        let mut e = s + 1;
        while e < idx.len() && x[idx[e]] == x[idx[s]] {
            e += 1;
        }
        // positions s..e (0-based) share ranks s+1..=e, whose average is (s + 1 + e) / 2
        let avg = (s + 1 + e) as f64 / 2.0;
        for &i in &idx[s..e] {
            r[i] = avg;
        }
        s = e;
    }
    r
}

/// Spearman's rank correlation: Pearson's correlation of the (tie-averaged) ranks.
///
/// Pairs with a non-finite value are dropped first. NaN if fewer than two pairs remain or
/// if either variable is constant (zero rank variance: correlation undefined).
pub fn spearman(x: &[f64], y: &[f64]) -> f64 {
    let (x, y) = finite_pairs(x, y);
    pearson(&ranks(&x), &ranks(&y))
}

/// Percentile bootstrap interval for [`spearman`] at confidence `level` (e.g. 0.95) from
/// `n_boot` resamples of the (finite) pairs with replacement. Replicate `b` draws its
/// indices from `stream(seed, "spearman-bootstrap", b)`. Replicates that are undefined
/// (a resample with a constant variable) are left out. `(NaN, NaN)` if the estimate itself
/// is undefined, if `n_boot == 0` or if `level ∉ (0, 1)`.
pub fn spearman_ci(x: &[f64], y: &[f64], n_boot: usize, level: f64, seed: u64) -> (f64, f64) {
    use rayon::prelude::*;
    let (x, y) = finite_pairs(x, y);
    let n = x.len();
    if n_boot == 0
        || !level_ok(level)
        || n >= 1 << 31
        || !pearson(&ranks(&x), &ranks(&y)).is_finite()
    {
        return (f64::NAN, f64::NAN);
    }
    // a resample holds only the sample's values, so its tie-averaged ranks follow from
    // how many times it holds each distinct value (a counting pass, not a sort): the
    // same ranks as `ranks` of the resample, bit for bit (both are (s + 1 + e) / 2 of
    // the integer positions s..e a value spans)
    let (gx, kx) = value_groups(&x);
    let (gy, ky) = value_groups(&y);
    // each replicate on its own stream, on the thread pool, collected in replicate order
    let reps: Vec<f64> = (0..n_boot)
        .into_par_iter()
        .map_init(
            || ResampleRanks::new(n, kx, ky),
            |buf, b| {
                let mut rng = crate::rng::stream(seed, "spearman-bootstrap", b as u64);
                buf.draw(&mut rng, &gx, &gy);
                pearson(&buf.rx, &buf.ry)
            },
        )
        .collect();
    percentile_interval(reps, level)
}

/// [`spearman_ci`] of every column of `xs` with `y` from one set of resamples: replicate b
/// draws its n indices from `stream(seed, "spearman-bootstrap", b)` once, ranks y once and
/// each column on the same resample (a joint bootstrap of the rows: the columns' intervals
/// come from the same resamples, and y is ranked once per resample instead of once per
/// column). When a value is not finite (rows would be dropped column by column), each
/// column falls back to [`spearman_ci`] with seed `seed + j`. Each interval is
/// `(NaN, NaN)` as in [`spearman_ci`].
pub fn spearman_cis(
    xs: &[&[f64]],
    y: &[f64],
    n_boot: usize,
    level: f64,
    seed: u64,
) -> Vec<(f64, f64)> {
    use rayon::prelude::*;
    let n = y.len();
    let finite = |v: &[f64]| v.len() == n && v.iter().all(|x| x.is_finite());
    if !finite(y) || !xs.iter().all(|x| finite(x)) || n >= 1 << 31 {
        return xs
            .iter()
            .enumerate()
            .map(|(j, x)| spearman_ci(x, y, n_boot, level, seed.wrapping_add(j as u64)))
            .collect();
    }
    if n_boot == 0 || !level_ok(level) {
        return vec![(f64::NAN, f64::NAN); xs.len()];
    }
    let ry = ranks(y);
    let defined: Vec<bool> = xs
        .iter()
        .map(|x| pearson(&ranks(x), &ry).is_finite())
        .collect();
    let (gy, ky) = value_groups(y);
    let gx: Vec<(Vec<u32>, usize)> = xs.iter().map(|x| value_groups(x)).collect();
    let kx = gx.iter().map(|g| g.1).max().unwrap_or(0);
    // each replicate on its own stream, on the thread pool, collected in replicate order
    let reps: Vec<Vec<f64>> = (0..n_boot)
        .into_par_iter()
        .map_init(
            || ResampleRanks::new(n, kx, ky),
            |buf, b| {
                let mut rng = crate::rng::stream(seed, "spearman-bootstrap", b as u64);
                for p in buf.pick.iter_mut() {
                    *p = draw_index(&mut rng, n) as u32;
                }
                ResampleRanks::rank(&buf.pick, &gy, &mut buf.cy, &mut buf.ry);
                gx.iter()
                    .map(|(g, k)| {
                        ResampleRanks::rank(&buf.pick, g, &mut buf.cx[..*k], &mut buf.rx);
                        pearson(&buf.rx, &buf.ry)
                    })
                    .collect()
            },
        )
        .collect();
    (0..xs.len())
        .map(|j| {
            if !defined[j] {
                return (f64::NAN, f64::NAN);
            }
            percentile_interval(reps.iter().map(|r| r[j]).collect(), level)
        })
        .collect()
}

/// The distinct-value group of each (finite) value, groups numbered in ascending value
/// order (equal values, by `==`, share a group), and the number of groups.
fn value_groups(x: &[f64]) -> (Vec<u32>, usize) {
    let mut idx: Vec<usize> = (0..x.len()).collect();
    idx.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    let mut g = vec![0u32; x.len()];
    let mut k = 0usize;
    for (pos, &i) in idx.iter().enumerate() {
        if pos > 0 && x[i] != x[idx[pos - 1]] {
            k += 1;
        }
        g[i] = k as u32;
    }
    (g, if x.is_empty() { 0 } else { k + 1 })
}

/// Buffers of one bootstrap worker: the ranks of a resample's two variables.
struct ResampleRanks {
    pick: Vec<u32>,
    cx: Vec<u32>,
    cy: Vec<u32>,
    rx: Vec<f64>,
    ry: Vec<f64>,
}

impl ResampleRanks {
    fn new(n: usize, kx: usize, ky: usize) -> Self {
        ResampleRanks {
            pick: vec![0; n],
            cx: vec![0; kx],
            cy: vec![0; ky],
            rx: vec![0.0; n],
            ry: vec![0.0; n],
        }
    }

    /// Draw a resample (n indices from `rng`, [`draw_index`]) and rank both variables.
    fn draw(&mut self, rng: &mut ChaCha20Rng, gx: &[u32], gy: &[u32]) {
        let n = self.pick.len();
        for p in self.pick.iter_mut() {
            *p = draw_index(rng, n) as u32;
        }
        Self::rank(&self.pick, gx, &mut self.cx, &mut self.rx);
        Self::rank(&self.pick, gy, &mut self.cy, &mut self.ry);
    }

    /// Tie-averaged ranks of the picked values: a value group holding c of the resample's
    /// values after s smaller ones spans positions s..s+c, rank (2s + 1 + c) / 2.
    /// (Counts and picks as u32, half the memory of u64 and usize: the passes are random
    /// reads; twice a rank is at most 2n + 1, and n < 2³¹ is checked by the caller.)
    fn rank(pick: &[u32], g: &[u32], count: &mut [u32], out: &mut [f64]) {
        count.fill(0);
        for &i in pick {
            count[g[i as usize] as usize] += 1;
        }
        let mut s = 0u32;
        // count[k] becomes twice the group's rank (an integer)
        for c in count.iter_mut() {
            let k = *c;
            *c = 2 * s + 1 + k;
            s += k;
        }
        for (o, &i) in out.iter_mut().zip(pick) {
            *o = count[g[i as usize] as usize] as f64 / 2.0;
        }
    }
}

/// Partial rank correlation coefficient of each input with `y` (`inputs[j]` is column j,
/// one value per sample, aligned with `y`).
///
/// Rows where any input or `y` is non-finite are dropped. Every column and `y` are then
/// rank-transformed ([`ranks`]); for each j, the ranks of x_j and of y are regressed by least
/// squares with intercept on the ranks of the other inputs (the intercept is handled by
/// centring, which gives the identical fit; the solve is an SVD, so collinear regressors
/// are handled by the pseudo-inverse), and PRCC_j is the Pearson correlation of the two
/// residual vectors. With a single input, PRCC is Spearman's coefficient.
///
/// PRCC_j is NaN (undefined) when either residual vector vanishes: y constant, x_j
/// constant or an exact (rank-)function of the other inputs, or too few rows (n ≤ number
/// of inputs). "Vanishes" means a residual sum of squares below 1e-18 of the total
/// (centred) sum of squares, i.e. round-off level. Empty `inputs` give an empty vector.
pub fn prcc(inputs: &[Vec<f64>], y: &[f64]) -> Vec<f64> {
    let k = inputs.len();
    if k == 0 {
        return Vec::new();
    }
    let n0 = inputs.iter().map(Vec::len).fold(y.len(), usize::min);
    let rows: Vec<usize> = (0..n0)
        .filter(|&r| y[r].is_finite() && inputs.iter().all(|c| c[r].is_finite()))
        .collect();
    let n = rows.len();
    if n < 2 {
        return vec![f64::NAN; k];
    }
    let centred = |v: Vec<f64>| -> Vec<f64> {
        let m = mean(&v);
        v.into_iter().map(|a| a - m).collect()
    };
    let rx: Vec<Vec<f64>> = inputs
        .iter()
        .map(|c| centred(ranks(&rows.iter().map(|&r| c[r]).collect::<Vec<_>>())))
        .collect();
    let ry = centred(ranks(&rows.iter().map(|&r| y[r]).collect::<Vec<_>>()));

    (0..k)
        .map(|j| {
            let others: Vec<usize> = (0..k).filter(|&c| c != j).collect();
            let (ex, ey) = if others.is_empty() {
                (rx[j].clone(), ry.clone())
            } else {
                let Some((ex, ey)) = residuals(&rx, &others, &rx[j], &ry) else {
                    return f64::NAN;
                };
                (ex, ey)
            };
            let ssx: f64 = rx[j].iter().map(|v| v * v).sum();
            let ssy: f64 = ry.iter().map(|v| v * v).sum();
            let sex: f64 = ex.iter().map(|v| v * v).sum();
            let sey: f64 = ey.iter().map(|v| v * v).sum();
            const TINY: f64 = 1e-18;
            if !(sex > TINY * ssx && sey > TINY * ssy) {
                return f64::NAN;
            }
            pearson(&ex, &ey)
        })
        .collect()
}

/// Least-squares residuals of the centred vectors `a` and `b` regressed on the centred
/// columns `cols[others]` (SVD solve, singular values below 1e-12 of the largest treated
/// as zero). None if the SVD fails to converge.
fn residuals(
    cols: &[Vec<f64>],
    others: &[usize],
    a: &[f64],
    b: &[f64],
) -> Option<(Vec<f64>, Vec<f64>)> {
    let n = a.len();
    let x = DMatrix::from_fn(n, others.len(), |r, c| cols[others[c]][r]);
    let rhs = DMatrix::from_fn(n, 2, |r, c| if c == 0 { a[r] } else { b[r] });
    let svd = nalgebra::SVD::try_new(x.clone(), true, true, f64::EPSILON, 10_000)?;
    let smax = svd.singular_values.iter().copied().fold(0.0, f64::max);
    let beta = svd.solve(&rhs, smax * 1e-12).ok()?;
    let res = rhs - x * beta;
    Some((
        res.column(0).iter().copied().collect(),
        res.column(1).iter().copied().collect(),
    ))
}

// ---------------------------------------------------------------------------------------
// given-data first-order index
// ---------------------------------------------------------------------------------------

/// Given-data first-order index with its details.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GivenDataS1 {
    /// Bias-corrected estimate, not clamped (can fall slightly below 0 or above 1).
    pub s1: f64,
    /// `s1` clamped to [0, 1] (NaN stays NaN).
    pub s1_clamped: f64,
    /// The plain binned correlation ratio D̂ / V̂, without the bias correction (see
    /// [`s1_given_data_detail`] for when it is the better choice).
    pub s1_raw: f64,
    /// Number of bins actually used.
    pub bins: usize,
    /// Number of finite pairs used.
    pub n: usize,
}

/// Default bin count for `n` pairs: round(√n) clamped to [5, 50].
pub fn default_bins(n: usize) -> usize {
    ((n as f64).sqrt().round() as usize).clamp(5, 50)
}

/// First-order Sobol index of `x` for output `y` from a given sample (no extra model runs):
/// the binned correlation-ratio estimator with its small-sample bias removed. Returns the
/// unclamped estimate; see [`s1_given_data_detail`] for the formula, the binning and the
/// clamped value.
pub fn s1_given_data(x: &[f64], y: &[f64], bins: Option<usize>) -> f64 {
    s1_given_data_detail(x, y, bins).s1
}

/// Given-data first-order index, with details.
///
/// Pairs with a non-finite value are dropped; n is the number left. Bins: M = `bins` or,
/// by default, round(√n) clamped to [5, 50] ([`default_bins`]); M is then limited to
/// [2, ⌊n/2⌋]. The pairs sorted by x are cut into M bins of nearly equal count (nominal
/// boundaries at ⌊b·n/M⌋), except that a boundary never separates equal x values (it moves
/// forward past a tie run) and every bin keeps at least two points, so discrete inputs get
/// one bin per value or group of values and fewer than M bins may result.
///
/// With n_b, ȳ_b and s_b² = Σ_{bin b}(y − ȳ_b)²/(n_b − 1) the count, mean and unbiased
/// variance of bin b, ȳ the overall mean and V̂ = Σ(y − ȳ)²/(n − 1):
///
/// ```text
///   D̂  = Σ_b (n_b/n)(ȳ_b − ȳ)²            between-bin variance (correlation-ratio numerator)
///   C   = Σ_b (n_b/n)(1 − n_b/n) · s_b²/n_b   its expectation when the bin means are equal
///   S1  = (D̂ − C) / V̂
/// ```
///
/// C is the exact expected value of D̂ when all bins share one mean (for fixed bins, any
/// within-bin variances), so D̂ − C is unbiased for the between-bin variance Σ_b (n_b/n)
/// (μ_b − μ̄)². For equal counts and equal within-bin variances it is the one-way ANOVA
/// correction (M − 1)·MS_within/n behind Kelley's ε² (Kelley 1935, the standard bias
/// correction of the correlation ratio); the factor (1 − n_b/n), absent from the simpler
/// form Σ_b (n_b/n)·s_b²/n_b, accounts for ȳ being estimated from the same data. The
/// binning estimator itself is the given-data scheme of Plischke, Borgonovo & Smith (2013,
/// Eur. J. Oper. Res. 226, 536–550), see also Strong & Oakley (2013). Binning biases S1
/// downward by the within-bin variation of E[y|x] (≈ 1/M² of it for a smooth, linear-like
/// dependence).
///
/// The correction assumes independent (Monte Carlo) sampling, under which the estimator is
/// unbiased: over 2000 MC replicates of independent x, y at n = 400 the mean S1 is 1e-4
/// (sd 0.016). Under a scrambled Sobol design the bin means are far more precise than
/// i.i.d. ones, so C over-corrects by up to about C itself (≈ M(1 − S1)/n: for Ishigami at
/// n = 4096, M = 50 the mean over 200 scramblings is 0.3056 / 0.4343 / −0.0116 against
/// 0.3139 / 0.4424 / 0); `s1_raw` (uncorrected: biased upward by ≈ C under MC, by less under QMC) brackets the
/// truth from the other side. LHS behaves like MC here (0.3131 / 0.4393 / 0.0001).
///
/// NaN (undefined) if n < 4 (two bins of two points cannot be formed) or if y is constant
/// (V̂ = 0). If x is constant there is a single bin and S1 = 0 exactly.
pub fn s1_given_data_detail(x: &[f64], y: &[f64], bins: Option<usize>) -> GivenDataS1 {
    let (x, y) = finite_pairs(x, y);
    let n = x.len();
    let undefined = |bins| GivenDataS1 {
        s1: f64::NAN,
        s1_clamped: f64::NAN,
        s1_raw: f64::NAN,
        bins,
        n,
    };
    if n < 4 {
        return undefined(0);
    }
    let m = bins.unwrap_or_else(|| default_bins(n)).clamp(2, n / 2);
    let mut idx: Vec<usize> = (0..n).collect();
    idx.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    let xs: Vec<f64> = idx.iter().map(|&i| x[i]).collect();
    let ys: Vec<f64> = idx.iter().map(|&i| y[i]).collect();

    // bin boundaries in sorted order: 0 = e_0 < e_1 < … < e_B = n
    let mut bounds = vec![0usize];
    for b in 1..m {
        let s = *bounds.last().unwrap_or(&0);
        let mut e = (b * n / m).max(s + 2);
        while e < n && xs[e] == xs[e - 1] {
            e += 1;
        }
        if e + 2 > n {
            break; // the last bin needs at least two points
        }
        bounds.push(e);
    }
    bounds.push(n);

    let ybar = mean(&ys);
    let vy = variance(&ys, ybar);
    let nb_bins = bounds.len() - 1;
    if vy.is_nan() || vy <= 0.0 {
        return undefined(nb_bins);
    }
    let nf = n as f64;
    let (mut between, mut correction) = (0.0, 0.0);
    for w in bounds.windows(2) {
        let seg = &ys[w[0]..w[1]];
        let nb = seg.len() as f64;
        let mb = mean(seg);
        let s2 = variance(seg, mb);
        let wb = nb / nf;
        between += wb * (mb - ybar).powi(2);
        correction += wb * (1.0 - wb) * s2 / nb;
    }
    let s1 = (between - correction) / vy;
    GivenDataS1 {
        s1,
        s1_clamped: s1.clamp(0.0, 1.0),
        s1_raw: between / vy,
        bins: nb_bins,
        n,
    }
}

// ---------------------------------------------------------------------------------------
// Saltelli pick-freeze estimators
// ---------------------------------------------------------------------------------------

/// First-order and total Sobol indices of one input with percentile bootstrap intervals.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SobolIndex {
    /// First-order index S_i (Saltelli 2010, centred).
    pub s1: f64,
    /// 95 % percentile-bootstrap interval of `s1`.
    pub s1_ci: (f64, f64),
    /// Total-effect index ST_i (Jansen 1999).
    pub st: f64,
    /// 95 % percentile-bootstrap interval of `st`.
    pub st_ci: (f64, f64),
}

/// Row of the Saltelli design: A itself (`i` None) or AB_i, the row of A with column i
/// taken from B. Writes the first `out.len()` columns (`a` and `b` must be at least that
/// long; missing entries leave `out` untouched). An `i` outside `out` gives A's row.
pub fn saltelli_design_point(a: &[f64], b: &[f64], i: Option<usize>, out: &mut [f64]) {
    for (o, v) in out.iter_mut().zip(a) {
        *o = *v;
    }
    if let Some(i) = i
        && let (Some(o), Some(v)) = (out.get_mut(i), b.get(i))
    {
        *o = *v;
    }
}

/// Point estimates (S1, ST) for every input on the rows `rows` (with repetition allowed).
fn saltelli_point(ya: &[f64], yb: &[f64], yab: &[Vec<f64>], rows: &[usize]) -> Vec<(f64, f64)> {
    let n = rows.len() as f64;
    let m = rows.iter().map(|&r| ya[r] + yb[r]).sum::<f64>() / (2.0 * n);
    let v = rows
        .iter()
        .map(|&r| (ya[r] - m).powi(2) + (yb[r] - m).powi(2))
        .sum::<f64>()
        / (2.0 * n);
    yab.iter()
        .map(|ab| {
            if v.is_nan() || v <= 0.0 {
                return (f64::NAN, f64::NAN);
            }
            let (mut s, mut t) = (0.0, 0.0);
            for &r in rows {
                let d = ab[r] - ya[r];
                s += (yb[r] - m) * d;
                t += d * d;
            }
            (s / n / v, t / (2.0 * n) / v)
        })
        .collect()
}

/// Saltelli estimators of first-order and total Sobol indices, one entry per input i.
///
/// Design: matrices A and B of N rows, AB_i = A with column i from B ([`saltelli_design_point`]);
/// `ya[k] = f(A_k)`, `yb[k] = f(B_k)`, `yab[i][k] = f(AB_i,k)`. With V the variance (divisor
/// 2N) of the 2N values ya ∪ yb and m their mean:
///
/// ```text
///   S_i  = (1/N) Σ_k (yb_k − m)(yab_ik − ya_k) / V      Saltelli et al. 2010, Table 2 (b)
///   ST_i = (1/2N) Σ_k (ya_k − yab_ik)² / V              Jansen 1999
/// ```
///
/// The published first-order estimator uses yb_k rather than yb_k − m; subtracting the
/// constant m does not change its expectation (yab_i and ya are identically distributed)
/// but removes the variance term m·mean(yab_i − ya), which dominates when |E[f]| ≫ sd(f),
/// and makes S_i invariant to adding a constant to f.
///
/// Rows k with a non-finite value in ya, yb or any yab[i] are dropped for all inputs alike;
/// lengths are cut to the common prefix. Intervals: `n_boot` resamples of the N rows with
/// replacement, the same resample for every input, replicate b drawn from
/// `stream(seed, "saltelli-bootstrap", b)`; percentile intervals at `level`. All values are
/// NaN (undefined) if fewer than 2 rows remain or V = 0; intervals are (NaN, NaN) if
/// `n_boot == 0` or `level ∉ (0, 1)`.
///
/// The bootstrap treats the rows as i.i.d.; for a Sobol (QMC) design the actual error is
/// usually far smaller than the interval suggests (Ishigami, N = 8192: |S1 − exact| ≤ 0.0015
/// with interval widths ≈ 0.04), so the intervals are conservative there.
pub fn saltelli_indices(
    ya: &[f64],
    yb: &[f64],
    yab: &[Vec<f64>],
    n_boot: usize,
    level: f64,
    seed: u64,
) -> Vec<SobolIndex> {
    let d = yab.len();
    let n0 = yab
        .iter()
        .map(Vec::len)
        .fold(ya.len().min(yb.len()), usize::min);
    let rows: Vec<usize> = (0..n0)
        .filter(|&k| ya[k].is_finite() && yb[k].is_finite() && yab.iter().all(|c| c[k].is_finite()))
        .collect();
    let n = rows.len();
    let nan = (f64::NAN, f64::NAN);
    if n < 2 {
        return vec![
            SobolIndex {
                s1: f64::NAN,
                s1_ci: nan,
                st: f64::NAN,
                st_ci: nan
            };
            d
        ];
    }
    let est = saltelli_point(ya, yb, yab, &rows);

    let mut reps_s: Vec<Vec<f64>> = vec![Vec::with_capacity(n_boot); d];
    let mut reps_t: Vec<Vec<f64>> = vec![Vec::with_capacity(n_boot); d];
    if level_ok(level) {
        use rayon::prelude::*;
        // each replicate on its own stream, on the thread pool, collected in order
        let reps: Vec<Vec<(f64, f64)>> = (0..n_boot)
            .into_par_iter()
            .map_init(
                || vec![0usize; n],
                |sample, b| {
                    let mut rng = crate::rng::stream(seed, "saltelli-bootstrap", b as u64);
                    for s in sample.iter_mut() {
                        *s = rows[draw_index(&mut rng, n)];
                    }
                    saltelli_point(ya, yb, yab, sample)
                },
            )
            .collect();
        for rep in reps {
            for (i, (s, t)) in rep.into_iter().enumerate() {
                reps_s[i].push(s);
                reps_t[i].push(t);
            }
        }
    }
    est.into_iter()
        .zip(reps_s.into_iter().zip(reps_t))
        .map(|((s1, st), (rs, rt))| SobolIndex {
            s1,
            s1_ci: percentile_interval(rs, level),
            st,
            st_ci: percentile_interval(rt, level),
        })
        .collect()
}

// ---------------------------------------------------------------------------------------
// analytic test functions
// ---------------------------------------------------------------------------------------

/// Ishigami function f = sin x₁ + a sin² x₂ + b x₃⁴ sin x₁ (Ishigami & Homma 1990), inputs
/// already mapped to [−π, π] (each uniform there).
pub fn ishigami(x: &[f64; 3], a: f64, b: f64) -> f64 {
    let s1 = x[0].sin();
    let s2 = x[1].sin();
    s1 + a * s2 * s2 + b * x[2].powi(4) * s1
}

/// Analytic (S1, ST) of the Ishigami function with independent U(−π, π) inputs:
/// V₁ = ½(1 + bπ⁴/5)², V₂ = a²/8, V₃ = 0, V₁₃ = b²π⁸(1/18 − 1/50) = 8b²π⁸/225,
/// V = V₁ + V₂ + V₁₃; ST₁ = (V₁ + V₁₃)/V, ST₂ = V₂/V, ST₃ = V₁₃/V.
/// For a = 7, b = 0.1: S1 = (0.3139, 0.4424, 0), ST = (0.5576, 0.4424, 0.2437).
/// NaN if V = 0 (a = 0 and b = −5/π⁴).
pub fn ishigami_indices(a: f64, b: f64) -> ([f64; 3], [f64; 3]) {
    let pi4 = std::f64::consts::PI.powi(4);
    let pi8 = pi4 * pi4;
    let v1 = 0.5 * (1.0 + b * pi4 / 5.0).powi(2);
    let v2 = a * a / 8.0;
    let v13 = b * b * pi8 * (1.0 / 18.0 - 1.0 / 50.0);
    let v = v1 + v2 + v13;
    if v.is_nan() || v <= 0.0 {
        return ([f64::NAN; 3], [f64::NAN; 3]);
    }
    ([v1 / v, v2 / v, 0.0], [(v1 + v13) / v, v2 / v, v13 / v])
}

/// Sobol' G function g = Π_i (|4x_i − 2| + a_i)/(1 + a_i), x ∈ (0, 1)^d (Saltelli & Sobol'
/// 1995). Uses the first min(x.len(), a.len()) coordinates.
pub fn sobol_g(x: &[f64], a: &[f64]) -> f64 {
    x.iter()
        .zip(a)
        .map(|(x, a)| ((4.0 * x - 2.0).abs() + a) / (1.0 + a))
        .product()
}

/// Analytic (S1, ST) of the G function with independent U(0, 1) inputs:
/// Vᵢ = 1/(3(1 + aᵢ)²), V = Π(1 + Vᵢ) − 1, S1ᵢ = Vᵢ/V, STᵢ = Vᵢ Π_{j≠i}(1 + Vⱼ)/V.
/// NaN everywhere if V = 0 (no input, or every aᵢ infinite).
pub fn sobol_g_indices(a: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let vi: Vec<f64> = a.iter().map(|a| 1.0 / (3.0 * (1.0 + a).powi(2))).collect();
    let v = vi.iter().map(|v| 1.0 + v).product::<f64>() - 1.0;
    if v.is_nan() || v <= 0.0 {
        return (vec![f64::NAN; a.len()], vec![f64::NAN; a.len()]);
    }
    let s1 = vi.iter().map(|x| x / v).collect();
    let st = (0..vi.len())
        .map(|i| {
            let others: f64 = (0..vi.len())
                .filter(|&j| j != i)
                .map(|j| 1.0 + vi[j])
                .product();
            vi[i] * others / v
        })
        .collect();
    (s1, st)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The joint intervals: those of a column equal `spearman_ci` on the same resamples
    /// (checked against resamples drawn and ranked by sorting here), the same for any
    /// thread count; a constant column gets (NaN, NaN); a column with a NaN falls back to
    /// `spearman_ci` with seed + j.
    #[test]
    fn joint_spearman_intervals() {
        let n = 300;
        let mut rng = stream(4, "test", 0);
        let x1: Vec<f64> = (0..n).map(|_| (open01(&mut rng) * 20.0).floor()).collect();
        let x2: Vec<f64> = (0..n).map(|_| open01(&mut rng)).collect();
        let flat = vec![1.0; n];
        let y: Vec<f64> = (0..n)
            .map(|i| x1[i] + 5.0 * x2[i] + open01(&mut rng))
            .collect();
        let cols: [&[f64]; 3] = [&x1, &x2, &flat];
        let got = spearman_cis(&cols, &y, 200, 0.9, 11);
        // the same resamples, ranked by sorting
        for (j, x) in cols.iter().enumerate().take(2) {
            let reps: Vec<f64> = (0..200u64)
                .map(|b| {
                    let mut r = stream(11, "spearman-bootstrap", b);
                    let pick: Vec<usize> = (0..n).map(|_| draw_index(&mut r, n)).collect();
                    let xs: Vec<f64> = pick.iter().map(|&i| x[i]).collect();
                    let ys: Vec<f64> = pick.iter().map(|&i| y[i]).collect();
                    spearman(&xs, &ys)
                })
                .collect();
            assert_eq!(got[j], percentile_interval(reps, 0.9), "column {j}");
        }
        assert!(got[2].0.is_nan() && got[2].1.is_nan());
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let again = one.install(|| spearman_cis(&cols, &y, 200, 0.9, 11));
        assert_eq!(format!("{again:?}"), format!("{got:?}"));
        let mut x3 = x2.clone();
        x3[5] = f64::NAN;
        let fall: [&[f64]; 2] = [&x1, &x3];
        assert_eq!(
            spearman_cis(&fall, &y, 100, 0.9, 11),
            vec![
                spearman_ci(&x1, &y, 100, 0.9, 11),
                spearman_ci(&x3, &y, 100, 0.9, 12)
            ]
        );
    }
    use crate::rng::{open01, stream};
    use crate::sampling::{Design, Plan};
    use std::f64::consts::PI;

    fn points(design: Design, seed: u64, dims: usize, n: u64) -> Vec<Vec<f64>> {
        let p = Plan::new(design, seed, dims, n).unwrap();
        (0..n)
            .map(|i| {
                let mut x = vec![0.0; dims];
                p.point(i, &mut x);
                x
            })
            .collect()
    }

    /// Saltelli evaluation from one Sobol design: A = dims 0..d, B = dims d..2d.
    fn saltelli_run(
        f: impl Fn(&[f64]) -> f64,
        d: usize,
        n: u64,
        seed: u64,
    ) -> (Vec<f64>, Vec<f64>, Vec<Vec<f64>>) {
        let pts = points(Design::Sobol, seed, 2 * d, n);
        let mut row = vec![0.0; d];
        let ya = pts.iter().map(|p| f(&p[..d])).collect();
        let yb = pts.iter().map(|p| f(&p[d..])).collect();
        let yab = (0..d)
            .map(|i| {
                pts.iter()
                    .map(|p| {
                        saltelli_design_point(&p[..d], &p[d..], Some(i), &mut row);
                        f(&row)
                    })
                    .collect()
            })
            .collect();
        (ya, yb, yab)
    }

    fn to_pi(u: &[f64]) -> [f64; 3] {
        [
            -PI + 2.0 * PI * u[0],
            -PI + 2.0 * PI * u[1],
            -PI + 2.0 * PI * u[2],
        ]
    }

    fn normal(rng: &mut ChaCha20Rng) -> f64 {
        let (u1, u2) = (open01(rng), open01(rng));
        (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
    }

    /// The counting ranks of a resample give the interval the sort-based ranks of each
    /// resample give (bit for bit), with ties in both variables, for 1 and 3 threads.
    #[test]
    fn spearman_ci_equals_sorting_each_resample() {
        let mut rng = stream(21, "test-spearman-ci", 0);
        // ties: x on a coarse grid, y with repeated values
        let x: Vec<f64> = (0..150)
            .map(|_| (open01(&mut rng) * 12.0).floor())
            .collect();
        let y: Vec<f64> = x
            .iter()
            .map(|v| ((v + 3.0 * open01(&mut rng)) * 4.0).round() / 4.0)
            .collect();
        let (n_boot, seed) = (64, 9);
        let n = x.len();
        let reps: Vec<f64> = (0..n_boot)
            .map(|b| {
                let mut rng = stream(seed, "spearman-bootstrap", b as u64);
                let (mut xb, mut yb) = (vec![0.0; n], vec![0.0; n]);
                for k in 0..n {
                    let i = draw_index(&mut rng, n);
                    xb[k] = x[i];
                    yb[k] = y[i];
                }
                pearson(&ranks(&xb), &ranks(&yb))
            })
            .collect();
        let want = percentile_interval(reps, 0.9);
        assert!(want.0.is_finite() && want.0 < want.1);
        for threads in [1, 3] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let got = pool.install(|| spearman_ci(&x, &y, n_boot, 0.9, seed));
            assert_eq!(got.0.to_bits(), want.0.to_bits());
            assert_eq!(got.1.to_bits(), want.1.to_bits());
        }
    }

    #[test]
    fn ranks_with_ties_and_nan() {
        assert_eq!(ranks(&[10.0, 20.0, 20.0, 30.0]), vec![1.0, 2.5, 2.5, 4.0]);
        assert_eq!(ranks(&[3.0, 1.0, 2.0]), vec![3.0, 1.0, 2.0]);
        assert_eq!(ranks(&[5.0, 5.0, 5.0]), vec![2.0, 2.0, 2.0]);
        let r = ranks(&[2.0, f64::NAN, 1.0]);
        assert_eq!((r[0], r[2]), (2.0, 1.0));
        assert!(r[1].is_nan());
        assert!(ranks(&[]).is_empty());
    }

    #[test]
    fn spearman_exact_cases() {
        let x: Vec<f64> = (0..50).map(|i| i as f64 * 0.3).collect();
        let up: Vec<f64> = x.iter().map(|v| v.exp()).collect();
        let down: Vec<f64> = x.iter().map(|v| -v.powi(3)).collect();
        assert_eq!(spearman(&x, &up), 1.0);
        assert_eq!(spearman(&x, &down), -1.0);
        // hand computation: ranks x = [1, 2.5, 2.5, 4, 5], ranks y = [2, 1, 3.5, 3.5, 5];
        // deviations from 3: dx = [-2, -.5, -.5, 1, 2], dy = [-1, -2, .5, .5, 2];
        // Σdxdy = 7.25, Σdx² = Σdy² = 9.5 → ρ = 7.25 / 9.5 = 29/38
        let rho = spearman(&[1.0, 2.0, 2.0, 3.0, 4.0], &[2.0, 1.0, 3.0, 3.0, 5.0]);
        assert!((rho - 29.0 / 38.0).abs() < 1e-15, "{rho}");
        // non-finite pairs are dropped
        let rho2 = spearman(
            &[1.0, 2.0, f64::NAN, 2.0, 3.0, 4.0, 9.0],
            &[2.0, 1.0, 7.0, 3.0, 3.0, 5.0, f64::INFINITY],
        );
        assert_eq!(rho, rho2);
        // undefined cases
        assert!(spearman(&[1.0, 2.0, 3.0], &[4.0, 4.0, 4.0]).is_nan());
        assert!(spearman(&[1.0], &[2.0]).is_nan());
        assert!(spearman(&[], &[]).is_nan());
        assert!(
            spearman_ci(&[1.0, 2.0], &[3.0, 3.0], 100, 0.95, 1)
                .0
                .is_nan()
        );
    }

    #[test]
    fn spearman_ci_contains_estimate_and_narrows() {
        let mut width = Vec::new();
        for n in [50usize, 800] {
            let mut rng = stream(1, "test-spearman", n as u64);
            let x: Vec<f64> = (0..n).map(|_| normal(&mut rng)).collect();
            let y: Vec<f64> = x.iter().map(|v| v + normal(&mut rng)).collect();
            let rho = spearman(&x, &y);
            let (lo, hi) = spearman_ci(&x, &y, 1000, 0.95, 7);
            println!("n = {n}: rho = {rho:.4}, 95% CI = ({lo:.4}, {hi:.4})");
            assert!(lo < rho && rho < hi);
            assert_eq!((lo, hi), spearman_ci(&x, &y, 1000, 0.95, 7));
            width.push(hi - lo);
        }
        // width ~ 1/sqrt(n): ratio ≈ 4 expected; require at least 2.5
        println!("width ratio = {:.3}", width[0] / width[1]);
        assert!(width[0] > 2.5 * width[1]);
        assert!(
            spearman_ci(&[1.0, 2.0, 3.0], &[1.0, 3.0, 2.0], 0, 0.95, 1)
                .0
                .is_nan()
        );
        assert!(
            spearman_ci(&[1.0, 2.0, 3.0], &[1.0, 3.0, 2.0], 10, 1.0, 1)
                .0
                .is_nan()
        );
    }

    /// Independent PRCC: invert the correlation matrix of the ranks (Gauss–Jordan, no
    /// nalgebra) and use PRCC_j = −P_jy / √(P_jj P_yy).
    fn prcc_by_inverse(inputs: &[Vec<f64>], y: &[f64]) -> Vec<f64> {
        let mut cols: Vec<Vec<f64>> = inputs.iter().map(|c| ranks(c)).collect();
        cols.push(ranks(y));
        let p = cols.len();
        let mut a = vec![vec![0.0; 2 * p]; p];
        for i in 0..p {
            for j in 0..p {
                a[i][j] = pearson(&cols[i], &cols[j]);
            }
            a[i][p + i] = 1.0;
        }
        for c in 0..p {
            let piv = (c..p)
                .max_by(|&r, &s| a[r][c].abs().total_cmp(&a[s][c].abs()))
                .unwrap();
            a.swap(c, piv);
            let d = a[c][c];
            for v in a[c].iter_mut() {
                *v /= d;
            }
            let pivot_row = a[c].clone();
            for (r, row) in a.iter_mut().enumerate() {
                if r != c {
                    let f = row[c];
                    for (v, pv) in row.iter_mut().zip(&pivot_row) {
                        *v -= f * pv;
                    }
                }
            }
        }
        let inv = |i: usize, j: usize| a[i][p + j];
        let yy = p - 1;
        (0..yy)
            .map(|j| -inv(j, yy) / (inv(j, j) * inv(yy, yy)).sqrt())
            .collect()
    }

    #[test]
    fn prcc_cases() {
        let n = 1000;
        // y = x1 + 0.01 x2, independent inputs: PRCC(x1) ≈ 1
        let pts = points(Design::Lhs, 3, 2, n as u64);
        let x1: Vec<f64> = pts.iter().map(|p| p[0]).collect();
        let x2: Vec<f64> = pts.iter().map(|p| p[1]).collect();
        let y: Vec<f64> = x1.iter().zip(&x2).map(|(a, b)| a + 0.01 * b).collect();
        let inputs = vec![x1.clone(), x2.clone()];
        let p = prcc(&inputs, &y);
        let q = prcc_by_inverse(&inputs, &y);
        println!("y = x1 + 0.01 x2: PRCC = {p:?}, by inverse {q:?}");
        assert!(p[0] > 0.99, "{p:?}");
        for (a, b) in p.iter().zip(&q) {
            assert!((a - b).abs() < 1e-9);
        }

        // y = x1 − x2 with corr(x1, x2) = 0.95: Spearman(x1, y) weak, PRCC(x1) strong
        let mut rng = stream(5, "test-prcc", 0);
        let (mut x1, mut x2, mut x3) = (vec![], vec![], vec![]);
        for _ in 0..n {
            let (z1, z2) = (normal(&mut rng), normal(&mut rng));
            x1.push(z1);
            x2.push(0.95 * z1 + (1.0f64 - 0.95 * 0.95).sqrt() * z2);
            x3.push(normal(&mut rng)); // an irrelevant third input
        }
        let y: Vec<f64> = x1.iter().zip(&x2).map(|(a, b)| a - b).collect();
        let inputs = vec![x1.clone(), x2.clone(), x3.clone()];
        let p = prcc(&inputs, &y);
        let q = prcc_by_inverse(&inputs, &y);
        let s = spearman(&x1, &y);
        println!(
            "y = x1 − x2 (ρ = 0.95): Spearman(x1, y) = {s:.4}, PRCC = {p:?}, by inverse {q:?}"
        );
        assert!(s.abs() < 0.3, "{s}");
        assert!(p[0] > 0.9 && p[1] < -0.9 && p[2].abs() < 0.1, "{p:?}");
        for (a, b) in p.iter().zip(&q) {
            assert!((a - b).abs() < 1e-9);
        }

        // one input: PRCC = Spearman; degenerate cases are NaN, never a panic
        assert!((prcc(&[x1.clone()], &y)[0] - s).abs() < 1e-12);
        assert!(prcc(&[], &y).is_empty());
        let dup = prcc(&[x1.clone(), x1.clone()], &y);
        assert!(dup.iter().all(|v| v.is_nan()), "{dup:?}");
        let cst = prcc(&[x1.clone(), x2.clone()], &vec![1.0; n]);
        assert!(cst.iter().all(|v| v.is_nan()));
        assert!(
            prcc(&[vec![1.0, 2.0], vec![2.0, 1.0]], &[1.0, 2.0])
                .iter()
                .all(|v| v.is_nan())
        );
        // NaN rows are dropped
        let mut y_nan = y.clone();
        y_nan.push(f64::NAN);
        let mut cols = inputs.clone();
        for c in cols.iter_mut() {
            c.push(0.0);
        }
        assert_eq!(prcc(&cols, &y_nan), p);
    }

    #[test]
    fn s1_given_data_simple_cases() {
        let n = 400;
        let mut rng = stream(9, "test-s1", 0);
        let x: Vec<f64> = (0..n).map(|_| open01(&mut rng)).collect();
        let noise: Vec<f64> = (0..n).map(|_| normal(&mut rng)).collect();
        let lin = s1_given_data_detail(&x, &x, None);
        let ind = s1_given_data_detail(&x, &noise, None);
        let xs: Vec<f64> = x.iter().map(|v| 2.0 * v - 1.0).collect();
        let sq: Vec<f64> = xs.iter().map(|v| v * v).collect();
        let quad = s1_given_data_detail(&xs, &sq, None);
        let rho_sq = spearman(&xs, &sq);
        println!(
            "y = x: {lin:?}\ny = noise: {ind:?}\ny = x² (x sym.): {quad:?}, Spearman = {rho_sq:.4}"
        );
        assert_eq!(lin.bins, 20);
        assert!((lin.s1 - 1.0).abs() < 0.01);
        assert!(ind.s1.abs() < 0.03);
        // binning bias for x² on 20 bins of width 0.1: E[within-bin var of x²] / Var(x²)
        // ≈ (4/3 · 0.01/12) / (4/45) = 0.0125, so S1 ≈ 0.9875 is expected, not 1
        assert!((quad.s1 - 1.0).abs() < 0.03 && rho_sq.abs() < 0.1);

        // degenerate input
        assert!(s1_given_data(&[1.0, 2.0, 3.0], &[1.0, 2.0, 3.0], None).is_nan());
        assert!(s1_given_data(&x, &vec![2.0; n], None).is_nan());
        assert_eq!(s1_given_data(&vec![1.0; n], &noise, None), 0.0);
        // a discrete input: bins follow its three values
        let xd: Vec<f64> = (0..n).map(|i| (i % 3) as f64).collect();
        let yd: Vec<f64> = xd.iter().zip(&noise).map(|(a, e)| a + 0.1 * e).collect();
        let d = s1_given_data_detail(&xd, &yd, None);
        println!("discrete x: {d:?}");
        assert_eq!(d.bins, 3);
        assert!((d.s1 - 2.0 / 3.0 / (2.0 / 3.0 + 0.01)).abs() < 0.02);
        // NaN pairs dropped
        let mut xn = x.clone();
        xn.push(f64::NAN);
        let mut yn = x.clone();
        yn.push(1.0);
        assert_eq!(s1_given_data(&xn, &yn, None), lin.s1);
    }

    #[test]
    fn s1_given_data_ishigami() {
        let n = 4096;
        let (s1_true, _) = ishigami_indices(7.0, 0.1);
        for design in [Design::Sobol, Design::Lhs] {
            let pts = points(design, 21, 3, n);
            let xs: Vec<[f64; 3]> = pts.iter().map(|p| to_pi(p)).collect();
            let y: Vec<f64> = xs.iter().map(|x| ishigami(x, 7.0, 0.1)).collect();
            for i in 0..3 {
                let xi: Vec<f64> = xs.iter().map(|x| x[i]).collect();
                let s = s1_given_data_detail(&xi, &y, None);
                println!(
                    "{design:?} S1[{i}] = {:.4} (analytic {:.4}, {} bins)",
                    s.s1, s1_true[i], s.bins
                );
                assert!((s.s1 - s1_true[i]).abs() < 0.05);
            }
        }
    }

    #[test]
    fn analytic_indices() {
        let (s1, st) = ishigami_indices(7.0, 0.1);
        let want_s1 = [0.3139, 0.4424, 0.0];
        let want_st = [0.5576, 0.4424, 0.2437];
        for i in 0..3 {
            assert!((s1[i] - want_s1[i]).abs() < 1e-4 && (st[i] - want_st[i]).abs() < 1e-4);
        }
        // Ishigami variance: 13.8446
        let pts = points(Design::Sobol, 2, 3, 1 << 14);
        let y: Vec<f64> = pts.iter().map(|p| ishigami(&to_pi(p), 7.0, 0.1)).collect();
        let m = mean(&y);
        let v = y.iter().map(|v| (v - m).powi(2)).sum::<f64>() / y.len() as f64;
        assert!((v - 13.8446).abs() < 0.05, "{v}");
        // G function, a = 0 alone: V₁ = 1/3, S1 = ST = 1
        let (s1, st) = sobol_g_indices(&[0.0]);
        assert!((s1[0] - 1.0).abs() < 1e-15 && (st[0] - 1.0).abs() < 1e-15);
        assert!(sobol_g_indices(&[]).0.is_empty());
        assert_eq!(sobol_g(&[0.25, 0.5], &[0.0, 1.0]), 1.0 * 0.5);
    }

    #[test]
    fn saltelli_ishigami() {
        let (ya, yb, yab) = saltelli_run(|u| ishigami(&to_pi(u), 7.0, 0.1), 3, 8192, 4);
        let r = saltelli_indices(&ya, &yb, &yab, 500, 0.95, 11);
        let (s1, st) = ishigami_indices(7.0, 0.1);
        for i in 0..3 {
            println!(
                "Ishigami x{}: {:?} (analytic S1 {:.4}, ST {:.4})",
                i + 1,
                r[i],
                s1[i],
                st[i]
            );
            assert!((r[i].s1 - s1[i]).abs() < 0.03);
            assert!((r[i].st - st[i]).abs() < 0.03);
            assert!(r[i].s1_ci.0 <= r[i].s1_ci.1 && r[i].st_ci.0 <= r[i].st_ci.1);
        }
        assert_eq!(r, saltelli_indices(&ya, &yb, &yab, 500, 0.95, 11));
        // shift invariance of both estimators (the centred first-order form)
        let sh = |v: &[f64]| v.iter().map(|y| y + 1e3).collect::<Vec<_>>();
        let yab_sh: Vec<Vec<f64>> = yab.iter().map(|c| sh(c)).collect();
        let r2 = saltelli_indices(&sh(&ya), &sh(&yb), &yab_sh, 0, 0.95, 11);
        for i in 0..3 {
            assert!((r2[i].s1 - r[i].s1).abs() < 1e-9 && (r2[i].st - r[i].st).abs() < 1e-9);
            assert!(r2[i].s1_ci.0.is_nan());
        }
    }

    #[test]
    fn saltelli_sobol_g() {
        let a = [0.0, 1.0, 4.5, 9.0, 99.0, 99.0];
        let (ya, yb, yab) = saltelli_run(|u| sobol_g(u, &a), 6, 8192, 8);
        let r = saltelli_indices(&ya, &yb, &yab, 500, 0.95, 12);
        let (s1, st) = sobol_g_indices(&a);
        for i in 0..6 {
            println!(
                "G x{}: {:?} (analytic S1 {:.4}, ST {:.4})",
                i + 1,
                r[i],
                s1[i],
                st[i]
            );
            assert!((r[i].s1 - s1[i]).abs() < 0.02);
            assert!((r[i].st - st[i]).abs() < 0.02);
        }
    }

    #[test]
    fn saltelli_degenerate() {
        let r = saltelli_indices(&[1.0; 10], &[1.0; 10], &[vec![1.0; 10]], 50, 0.9, 0);
        assert!(r[0].s1.is_nan() && r[0].st.is_nan() && r[0].s1_ci.0.is_nan());
        let r = saltelli_indices(&[1.0], &[2.0], &[vec![1.0]], 50, 0.9, 0);
        assert!(r[0].s1.is_nan());
        assert!(saltelli_indices(&[1.0, 2.0], &[2.0, 3.0], &[], 50, 0.9, 0).is_empty());
        // non-finite rows dropped for every input
        let ya = [1.0, 2.0, 3.0, f64::NAN, 0.5];
        let yb = [2.0, 1.0, 0.0, 1.0, 4.0];
        let yab = vec![
            vec![1.5, 2.5, 0.5, 1.0, 3.0],
            vec![1.0, 2.0, f64::INFINITY, 1.0, 1.0],
        ];
        let r = saltelli_indices(&ya, &yb, &yab, 20, 0.9, 0);
        let keep = |v: &[f64]| vec![v[0], v[1], v[4]];
        let yab_k: Vec<Vec<f64>> = yab.iter().map(|c| keep(c)).collect();
        assert_eq!(
            r,
            saltelli_indices(&keep(&ya), &keep(&yb), &yab_k, 20, 0.9, 0)
        );
        let mut out = [0.0; 3];
        saltelli_design_point(&[1.0, 2.0, 3.0], &[4.0, 5.0, 6.0], Some(1), &mut out);
        assert_eq!(out, [1.0, 5.0, 3.0]);
        saltelli_design_point(&[1.0, 2.0, 3.0], &[4.0, 5.0, 6.0], None, &mut out);
        assert_eq!(out, [1.0, 2.0, 3.0]);
        saltelli_design_point(&[1.0, 2.0, 3.0], &[4.0, 5.0, 6.0], Some(7), &mut out);
        assert_eq!(out, [1.0, 2.0, 3.0]);
    }
}
