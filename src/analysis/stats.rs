//! The one statistics core every module of the analysis uses: the type-7 quantile, the
//! mean and standard deviation, percentile intervals of bootstrap replicates and the
//! uniform index draw of a bootstrap resample.
//!
//! **Rounding.** Each function is one fixed sequence of floating-point operations, the
//! same on every machine and thread count: sums in the slice's order, the quantile as R
//! computes it. A result that the run folders keep (summary.json, the report) is only
//! ever computed here, so that two modules never give two roundings of one statistic.

use rand_chacha::ChaCha20Rng;
use rand_chacha::rand_core::Rng;

/// Quantile of type 7 in Hyndman & Fan (1996), R's default: with h = (n − 1)·p,
/// Q(p) = x₍⌊h⌋₎ + (h − ⌊h⌋)·(x₍⌊h⌋+1₎ − x₍⌊h⌋₎) (0-based order statistics), computed as
/// R does, (1 − f)·x₍ⱼ₎ + f·x₍ⱼ₊₁₎, and only where the two differ (so that a quantile
/// between two equal values is that value, bit for bit, and one between a finite value
/// and ∞ is not NaN).
///
/// `sorted` must be ascending (it is not checked nor filtered: NaN in it propagates).
/// p is clamped to [0, 1]; an empty slice or a NaN p gives NaN.
pub fn quantile(sorted: &[f64], p: f64) -> f64 {
    let n = sorted.len();
    if n == 0 || p.is_nan() {
        return f64::NAN;
    }
    let h = (n - 1) as f64 * p.clamp(0.0, 1.0);
    let j = (h.floor() as usize).min(n - 1);
    let f = h - j as f64;
    let lo = sorted[j];
    let hi = sorted[(j + 1).min(n - 1)];
    if f > 0.0 && hi != lo {
        (1.0 - f) * lo + f * hi
    } else {
        lo
    }
}

/// The mean Σx / n, summed in the slice's order (NaN for an empty slice).
pub fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

/// The sample variance about `mean`: Σ(x − mean)² / (n − 1), summed in the slice's
/// order (NaN for one value, as the estimator is undefined there; 0 / 0 for none).
pub fn variance(x: &[f64], mean: f64) -> f64 {
    let ss: f64 = x.iter().map(|v| (v - mean) * (v - mean)).sum();
    ss / (x.len() as f64 - 1.0)
}

/// The sample standard deviation about `mean`: √[`variance`]; 0 for fewer than two
/// values.
pub fn sd(x: &[f64], mean: f64) -> f64 {
    if x.len() < 2 {
        return 0.0;
    }
    variance(x, mean).sqrt()
}

/// The mean refined by one correction pass, [`mean`] + Σ(x − mean) / n (removes most of
/// the rounding error of the first sum): the centre of the KDE's bandwidth rules'
/// standard deviation ([`super::pdf`]), NaN for an empty slice.
pub fn refined_mean(x: &[f64]) -> f64 {
    let m = mean(x);
    m + x.iter().map(|v| v - m).sum::<f64>() / x.len() as f64
}

/// The quantiles `lo` and `hi` of the ascending `sorted` ([`quantile`]): the ends of a
/// percentile interval given by its tails (the convergence bands' 5 % and 95 %).
pub fn quantile_pair(sorted: &[f64], lo: f64, hi: f64) -> (f64, f64) {
    (quantile(sorted, lo), quantile(sorted, hi))
}

/// Whether `level` is a coverage a percentile interval can have: in (0, 1).
pub fn level_ok(level: f64) -> bool {
    level.is_finite() && level > 0.0 && level < 1.0
}

/// The percentile interval of bootstrap replicates at coverage `level` (e.g. 0.95): the
/// quantiles α/2 and 1 − α/2 (α = 1 − level) of the finite replicates; `(NaN, NaN)`
/// without a finite replicate or for a `level` outside (0, 1).
pub fn percentile_interval(mut reps: Vec<f64>, level: f64) -> (f64, f64) {
    reps.retain(|v| v.is_finite());
    if reps.is_empty() || !level_ok(level) {
        return (f64::NAN, f64::NAN);
    }
    reps.sort_by(f64::total_cmp);
    let alpha = 1.0 - level;
    quantile_pair(&reps, alpha / 2.0, 1.0 - alpha / 2.0)
}

/// A uniform index in 0..n (n ≥ 1) by Lemire's multiply-shift of one 64-bit draw; bias
/// at most n / 2^64. The draw of every bootstrap resample that takes its indices so.
pub fn draw_index(rng: &mut ChaCha20Rng, n: usize) -> usize {
    ((rng.next_u64() as u128 * n as u128) >> 64) as usize
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Type 7 against R (`quantile(x, p, type = 7)`), the rounding rule included: the
    /// interpolation (1 − f)·lo + f·hi, not lo + f·(hi − lo), which differ in the last bit
    /// (the rule the snapshot's summaries were made with), and no interpolation between
    /// equal values or towards ∞.
    #[test]
    fn one_quantile_of_type_7() {
        let x = [1.0, 2.0, 4.0, 8.0, 16.0];
        // R: quantile(c(1,2,4,8,16), c(0, .1, .25, .5, .9, 1))
        let want = [1.0, 1.4, 2.0, 4.0, 12.8, 16.0];
        for (p, w) in [0.0, 0.1, 0.25, 0.5, 0.9, 1.0].iter().zip(want) {
            assert!((quantile(&x, *p) - w).abs() < 1e-12, "p = {p}");
        }
        // the rounding rule: h = (3 − 1)·0.3, between 0.1 and 0.9
        let y = [0.1, 0.9, 1.0];
        let (lo, hi, f) = (0.1f64, 0.9f64, 2.0 * 0.3f64);
        assert_eq!(quantile(&y, 0.3), (1.0 - f) * lo + f * hi);
        assert_ne!((1.0 - f) * lo + f * hi, lo + f * (hi - lo));
        // clamped p, empty data, NaN p
        assert_eq!(quantile(&x, -1.0), 1.0);
        assert_eq!(quantile(&x, 2.0), 16.0);
        assert!(quantile(&[], 0.5).is_nan());
        assert!(quantile(&x, f64::NAN).is_nan());
        // between equal values: the value; towards ∞: not NaN
        assert_eq!(quantile(&[3.0, 3.0], 0.5), 3.0);
        assert_eq!(quantile(&[1.0, f64::INFINITY], 0.0), 1.0);
        assert_eq!(
            quantile(&[f64::INFINITY, f64::INFINITY], 0.5),
            f64::INFINITY
        );
    }

    #[test]
    fn mean_sd_and_intervals() {
        let x = [2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0];
        assert_eq!(mean(&x), 5.0);
        assert_eq!(refined_mean(&x), 5.0);
        assert!((sd(&x, 5.0) - (32.0f64 / 7.0).sqrt()).abs() < 1e-15);
        assert_eq!(sd(&[3.0], 3.0), 0.0);
        assert!(mean(&[]).is_nan());
        // replicates 1..=101: the 95 % interval is the 2.5 % and 97.5 % quantiles
        let reps: Vec<f64> = (1..=101).rev().map(f64::from).collect();
        let (lo, hi) = percentile_interval(reps.clone(), 0.95);
        assert!(
            (lo - 3.5).abs() < 1e-9 && (hi - 98.5).abs() < 1e-9,
            "{lo} {hi}"
        );
        // non-finite replicates are left out; a bad level or none finite: NaN
        let mut with_nan = reps.clone();
        with_nan.push(f64::NAN);
        with_nan.push(f64::INFINITY);
        assert_eq!(percentile_interval(with_nan, 0.95), (lo, hi));
        assert!(percentile_interval(reps, 1.0).0.is_nan());
        assert!(percentile_interval(vec![f64::NAN], 0.9).1.is_nan());
    }
}
