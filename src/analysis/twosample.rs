//! Two-sample statistics for comparing two runs (`wearwork compare`): pure functions,
//! slices in, numbers out.
//!
//! * [`ks_2samp`]: the two-sided two-sample Kolmogorov–Smirnov test. The statistic
//!   D = sup |F_a − F_b| is computed exactly (at the distinct values of the pooled data,
//!   so ties are handled). Its p-value P(D ≥ d) under H0 (both samples from one continuous
//!   distribution) is **exact** for n·m ≤ [`KS_EXACT_MAX`]: the probability that a
//!   uniformly random monotone lattice path from (0, 0) to (n, m) leaves the band
//!   |i·m − j·n| < d·n·m (Hodges 1958; computed forward as the mass of the paths that
//!   first leave it, so a small p keeps its digits). Above, the **asymptotic** Kolmogorov
//!   distribution with Stephens' (1970) small-sample correction:
//!   p = Q((√nₑ + 0.12 + 0.11/√nₑ)·D), nₑ = n·m/(n + m), Q(λ) = 2 Σ (−1)^(k−1) e^(−2k²λ²).
//!   With ties (e.g. several W̄ = 0) the exact null is that of continuous data and the
//!   p-value is conservative (too large): the test then rejects less often than its level.
//! * [`wilcoxon_signed_rank`]: the paired test of a location shift, on the per-sample
//!   differences of two runs that share their inputs (common random numbers). Zero
//!   differences are dropped (Wilcoxon's method), tied |d| get average ranks. Exact
//!   permutation distribution of W⁺ for up to [`WILCOXON_EXACT_MAX`] non-zero
//!   differences (over doubled ranks, so exact with ties too), the normal approximation
//!   with the tie correction above (no continuity correction).
//! * [`two_proportions`] (independent runs: pooled two-proportion z test) and
//!   [`mcnemar`] (paired runs: exact binomial McNemar test on the discordant pairs): a
//!   change of a regime's share beyond its sampling error.
//! * [`quantile_shifts`]: the shift of quantiles (and of the mean) from run A to run B with
//!   percentile-bootstrap intervals, independent resampling of the two runs or (paired)
//!   one resample of the shared indices; seeded (`rng::stream(seed, "compare-bootstrap",
//!   b)`), each resample drawn in index order and the shifts reduced in resample order.
//!
//! The reference values of the tests below were computed with scipy 1.17.1
//! (`scipy.stats.ks_2samp`, `kstwobign.sf`, `wilcoxon`, `binomtest`); the test needs no
//! Python.

use super::stats::draw_index;
use crate::rng::stream;
use serde::{Deserialize, Serialize};

/// Largest n·m for which [`ks_2samp`] computes the exact p-value (O(n·m) operations).
pub const KS_EXACT_MAX: u64 = 10_000_000;

/// Largest count of non-zero differences for the exact Wilcoxon distribution.
pub const WILCOXON_EXACT_MAX: usize = 50;

/// The result of a two-sample test.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TestResult {
    /// The test's name ("Kolmogorov–Smirnov", "Wilcoxon signed-rank", …).
    pub test: String,
    /// The statistic (D for KS, W⁺ for Wilcoxon, z for a proportion test, the smaller
    /// discordant count for McNemar).
    pub statistic: f64,
    /// The two-sided p-value.
    pub p_value: f64,
    /// How the p-value was obtained ("exact", "asymptotic with Stephens' correction",
    /// "normal approximation", …).
    pub method: String,
    /// The sample sizes the test used (n, m; for a paired test the pairs used twice).
    pub n: (usize, usize),
}

/// The Kolmogorov distribution's survival function Q(λ) = P(√n·D > λ) as n → ∞
/// (scipy's `kstwobign.sf`): 2 Σ (−1)^(k−1) e^(−2k²λ²) for λ ≥ 1, and for λ < 1
/// 1 − (√(2π)/λ) Σ e^(−(2k−1)²π²/(8λ²)) (both converge fast where they are used).
pub fn kolmogorov_sf(lambda: f64) -> f64 {
    if lambda.is_nan() {
        return f64::NAN;
    }
    if lambda <= 0.0 {
        return 1.0;
    }
    if lambda < 1.0 {
        let pi = std::f64::consts::PI;
        let mut s = 0.0;
        for k in 1..=20 {
            let t = (2 * k - 1) as f64;
            s += (-(t * t) * pi * pi / (8.0 * lambda * lambda)).exp();
        }
        (1.0 - (2.0 * pi).sqrt() / lambda * s).clamp(0.0, 1.0)
    } else {
        let mut s = 0.0;
        for k in 1..=100 {
            let kf = k as f64;
            let term = (-2.0 * kf * kf * lambda * lambda).exp();
            s += if k % 2 == 1 { term } else { -term };
            if term < 1e-300 {
                break;
            }
        }
        (2.0 * s).clamp(0.0, 1.0)
    }
}

/// The finite values of `v`, sorted ascending (every two-sample statistic leaves out a
/// value that is not finite: it is no observation of the response).
fn finite_sorted(v: &[f64]) -> Vec<f64> {
    let mut s: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    s.sort_by(f64::total_cmp);
    s
}

/// The two-sided two-sample Kolmogorov–Smirnov test of `a` against `b` (any order; a
/// value that is not finite is left out). None when either has no finite value.
pub fn ks_2samp(a: &[f64], b: &[f64]) -> Option<TestResult> {
    let x = finite_sorted(a);
    let y = finite_sorted(b);
    let (n, m) = (x.len(), y.len());
    if n == 0 || m == 0 {
        return None;
    }
    // c = max |i·m − j·n| over the distinct values of the pooled data (D = c / (n·m)).
    // Each pass takes at least the smaller of the two next values (compared in the total
    // order, so that the loop ends whatever the values): it always advances.
    let (mut i, mut j) = (0usize, 0usize);
    let mut c: u128 = 0;
    while i < n || j < m {
        let v = match (x.get(i), y.get(j)) {
            (Some(&p), Some(&q)) => {
                if p.total_cmp(&q).is_le() {
                    p
                } else {
                    q
                }
            }
            (Some(&p), None) => p,
            (None, Some(&q)) => q,
            (None, None) => break,
        };
        while i < n && x[i].total_cmp(&v).is_le() {
            i += 1;
        }
        while j < m && y[j].total_cmp(&v).is_le() {
            j += 1;
        }
        let gap = (i as i128 * m as i128 - j as i128 * n as i128).unsigned_abs();
        c = c.max(gap);
    }
    let nm = n as u128 * m as u128;
    let d = c as f64 / nm as f64;
    let (p, method) = if c == 0 {
        (1.0, "exact".to_string())
    } else if (n as u64).saturating_mul(m as u64) <= KS_EXACT_MAX {
        (ks_exact_sf(n, m, c), "exact".to_string())
    } else {
        let ne = (n as f64 * m as f64) / (n as f64 + m as f64);
        let s = ne.sqrt();
        (
            kolmogorov_sf((s + 0.12 + 0.11 / s) * d),
            "asymptotic, with Stephens' small-sample correction".to_string(),
        )
    };
    Some(TestResult {
        test: "Kolmogorov–Smirnov".into(),
        statistic: d,
        p_value: p.clamp(0.0, 1.0),
        method,
        n: (n, m),
    })
}

/// P(max |I·m − J·n| ≥ c) over a uniformly random monotone lattice path from (0, 0) to
/// (n, m): forward over the grid, each point's probability of being reached inside the
/// band; the mass that reaches a point outside the band is summed (and stops there).
/// From (i, j) the path steps to (i+1, j) with probability (n−i)/(n−i+m−j) (draws without
/// replacement), so every path has probability 1/C(n+m, n).
fn ks_exact_sf(n: usize, m: usize, c: u128) -> f64 {
    let outside =
        |i: usize, j: usize| (i as i128 * m as i128 - j as i128 * n as i128).unsigned_abs() >= c;
    let mut prev = vec![0.0f64; m + 1];
    let mut cur = vec![0.0f64; m + 1];
    let mut exit = 0.0;
    for i in 0..=n {
        for j in 0..=m {
            let mut p = if i == 0 && j == 0 { 1.0 } else { 0.0 };
            if i > 0 {
                // from (i−1, j): an x step, probability (n−i+1)/(n−i+1+m−j)
                let left = (n - i + 1) as f64;
                p += prev[j] * left / (left + (m - j) as f64);
            }
            if j > 0 {
                // from (i, j−1): a y step, probability (m−j+1)/(n−i+m−j+1)
                let left = (m - j + 1) as f64;
                p += cur[j - 1] * left / (left + (n - i) as f64);
            }
            if outside(i, j) {
                exit += p;
                p = 0.0;
            }
            cur[j] = p;
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    exit
}

/// The standard normal survival function 1 − Φ(z).
pub fn normal_sf(z: f64) -> f64 {
    0.5 * libm::erfc(z / std::f64::consts::SQRT_2)
}

/// Average ranks (1-based) of `v` (ties share the mean of their ranks).
fn average_ranks(v: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..v.len()).collect();
    order.sort_by(|&a, &b| v[a].total_cmp(&v[b]).then(a.cmp(&b)));
    let mut r = vec![0.0; v.len()];
    let mut k = 0;
    while k < order.len() {
        let mut e = k;
        while e + 1 < order.len() && v[order[e + 1]] == v[order[k]] {
            e += 1;
        }
        let rank = (k + e) as f64 / 2.0 + 1.0;
        for &o in &order[k..=e] {
            r[o] = rank;
        }
        k = e + 1;
    }
    r
}

/// The paired Wilcoxon signed-rank test of the differences `d` (B − A per shared sample)
/// against a zero median; a difference that is not finite is left out. None when no
/// difference is finite.
pub fn wilcoxon_signed_rank(d: &[f64]) -> Option<TestResult> {
    let d: Vec<f64> = d.iter().copied().filter(|x| x.is_finite()).collect();
    let d = d.as_slice();
    if d.is_empty() {
        return None;
    }
    let nz: Vec<f64> = d.iter().copied().filter(|x| *x != 0.0).collect();
    let n = nz.len();
    if n == 0 {
        return Some(TestResult {
            test: "Wilcoxon signed-rank".into(),
            statistic: 0.0,
            p_value: 1.0,
            method: "every difference is zero".into(),
            n: (d.len(), d.len()),
        });
    }
    let abs: Vec<f64> = nz.iter().map(|x| x.abs()).collect();
    let ranks = average_ranks(&abs);
    let w_plus: f64 = nz
        .iter()
        .zip(&ranks)
        .filter(|(x, _)| **x > 0.0)
        .map(|(_, r)| r)
        .sum();
    let (p, method) = if n <= WILCOXON_EXACT_MAX {
        // doubled ranks are integers; counts of the sign patterns per doubled W⁺
        let r2: Vec<usize> = ranks.iter().map(|r| (2.0 * r).round() as usize).collect();
        let total: usize = r2.iter().sum();
        let mut counts = vec![0.0f64; total + 1];
        counts[0] = 1.0;
        for &r in &r2 {
            for s in (r..=total).rev() {
                counts[s] += counts[s - r];
            }
        }
        let all = 2f64.powi(n as i32);
        let w2 = (2.0 * w_plus).round() as usize;
        let le: f64 = counts[..=w2].iter().sum::<f64>() / all;
        let ge: f64 = counts[w2..].iter().sum::<f64>() / all;
        ((2.0 * le.min(ge)).min(1.0), "exact".to_string())
    } else {
        let nf = n as f64;
        let mean = nf * (nf + 1.0) / 4.0;
        let mut var = nf * (nf + 1.0) * (2.0 * nf + 1.0) / 24.0;
        // tie correction: Σ (t³ − t) / 48 over the groups of equal |d|
        let mut sorted = abs.clone();
        sorted.sort_by(f64::total_cmp);
        let mut k = 0;
        while k < n {
            let mut e = k;
            while e + 1 < n && sorted[e + 1] == sorted[k] {
                e += 1;
            }
            let t = (e - k + 1) as f64;
            var -= (t * t * t - t) / 48.0;
            k = e + 1;
        }
        let z = if var > 0.0 {
            (w_plus - mean) / var.sqrt()
        } else {
            0.0
        };
        (
            (2.0 * normal_sf(z.abs())).min(1.0),
            "normal approximation, with the tie correction".to_string(),
        )
    };
    Some(TestResult {
        test: "Wilcoxon signed-rank".into(),
        statistic: w_plus,
        p_value: p,
        method,
        n: (n, n),
    })
}

/// ln C(n, k).
fn ln_choose(n: u64, k: u64) -> f64 {
    libm::lgamma(n as f64 + 1.0) - libm::lgamma(k as f64 + 1.0) - libm::lgamma((n - k) as f64 + 1.0)
}

/// The exact two-sided binomial test of k successes in n trials against probability ½:
/// min(1, 2·P(X ≤ min(k, n−k))).
pub fn binomial_half_two_sided(k: u64, n: u64) -> f64 {
    if n == 0 {
        return 1.0;
    }
    let lo = k.min(n - k);
    let ln2n = n as f64 * std::f64::consts::LN_2;
    let cdf: f64 = (0..=lo).map(|i| (ln_choose(n, i) - ln2n).exp()).sum();
    (2.0 * cdf).min(1.0)
}

/// McNemar's exact test of a paired yes/no outcome: `b` pairs yes in A and no in B, `c`
/// pairs no in A and yes in B (the concordant pairs carry no information).
pub fn mcnemar(b: u64, c: u64, pairs: usize) -> TestResult {
    TestResult {
        test: "McNemar".into(),
        statistic: b.min(c) as f64,
        p_value: binomial_half_two_sided(b.min(c), b + c),
        method: format!("exact binomial, {} discordant pairs", b + c),
        n: (pairs, pairs),
    }
}

/// The pooled two-proportion z test of x1 of n1 against x2 of n2 (independent samples).
/// p = 1 when the pooled share is 0 or 1 (nothing to tell apart). None when n1 or n2 is 0.
pub fn two_proportions(x1: usize, n1: usize, x2: usize, n2: usize) -> Option<TestResult> {
    if n1 == 0 || n2 == 0 {
        return None;
    }
    let (p1, p2) = (x1 as f64 / n1 as f64, x2 as f64 / n2 as f64);
    let pooled = (x1 + x2) as f64 / (n1 + n2) as f64;
    let var = pooled * (1.0 - pooled) * (1.0 / n1 as f64 + 1.0 / n2 as f64);
    let (z, p) = if var > 0.0 {
        let z = (p2 - p1) / var.sqrt();
        (z, (2.0 * normal_sf(z.abs())).min(1.0))
    } else {
        (0.0, 1.0)
    };
    Some(TestResult {
        test: "two-proportion z".into(),
        statistic: z,
        p_value: p,
        method: "normal approximation, pooled share".into(),
        n: (n1, n2),
    })
}

/// The shift of one statistic from run A to run B, with its bootstrap interval.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Shift {
    /// What is shifted ("q05", "q50", "q95", "mean").
    pub statistic: String,
    /// Its value in run A.
    pub a: f64,
    /// Its value in run B.
    pub b: f64,
    /// b − a.
    pub shift: f64,
    /// The percentile-bootstrap interval of the shift (`level` coverage).
    pub lo: f64,
    /// Upper end of the interval.
    pub hi: f64,
}

/// The quantiles whose shift `compare` reports (5, 50, 95 %).
pub const SHIFT_QUANTILES: [(f64, &str); 3] = [(0.05, "q05"), (0.5, "q50"), (0.95, "q95")];

fn stats_of(sorted: &[f64]) -> [f64; 4] {
    let q = |p| super::stats::quantile(sorted, p);
    let mean = super::stats::mean(sorted);
    [
        q(SHIFT_QUANTILES[0].0),
        q(SHIFT_QUANTILES[1].0),
        q(SHIFT_QUANTILES[2].0),
        mean,
    ]
}

/// The shifts of the 5/50/95 % quantiles (type 7) and of the mean from `a` to `b`, with
/// `coverage` (e.g. 0.95) percentile-bootstrap intervals from `resamples` resamples.
/// `paired`: `a[i]` and `b[i]` are one shared sample (same length required), resampled
/// together; otherwise each run is resampled on its own. Deterministic: resample `r`
/// draws from `stream(seed, "compare-bootstrap", r)`, A's indices then B's. A value that
/// is not finite is left out (paired: the pair). Empty when either sample has no finite
/// value (or paired lengths differ).
pub fn quantile_shifts(
    a: &[f64],
    b: &[f64],
    paired: bool,
    resamples: usize,
    coverage: f64,
    seed: u64,
) -> Vec<Shift> {
    if paired && a.len() != b.len() {
        return Vec::new();
    }
    let (a, b): (Vec<f64>, Vec<f64>) = if paired {
        a.iter()
            .zip(b)
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .map(|(x, y)| (*x, *y))
            .unzip()
    } else {
        (
            a.iter().copied().filter(|x| x.is_finite()).collect(),
            b.iter().copied().filter(|x| x.is_finite()).collect(),
        )
    };
    let (a, b) = (a.as_slice(), b.as_slice());
    if a.is_empty() || b.is_empty() {
        return Vec::new();
    }
    let sorted = |v: &[f64]| {
        let mut s = v.to_vec();
        s.sort_by(f64::total_cmp);
        s
    };
    let sa = stats_of(&sorted(a));
    let sb = stats_of(&sorted(b));
    let mut boot: [Vec<f64>; 4] = Default::default();
    let (mut ra, mut rb) = (vec![0.0; a.len()], vec![0.0; b.len()]);
    for r in 0..resamples {
        let mut rng = stream(seed, "compare-bootstrap", r as u64);
        if paired {
            // one list of shared indices: sample k of A with sample k of B
            for (x, y) in ra.iter_mut().zip(rb.iter_mut()) {
                let k = draw_index(&mut rng, a.len());
                *x = a[k];
                *y = b[k];
            }
        } else {
            for x in ra.iter_mut() {
                *x = a[draw_index(&mut rng, a.len())];
            }
            for y in rb.iter_mut() {
                *y = b[draw_index(&mut rng, b.len())];
            }
        }
        ra.sort_by(f64::total_cmp);
        rb.sort_by(f64::total_cmp);
        let (xa, xb) = (stats_of(&ra), stats_of(&rb));
        for k in 0..4 {
            boot[k].push(xb[k] - xa[k]);
        }
    }
    let tail = (1.0 - coverage.clamp(0.0, 1.0)) / 2.0;
    let names = [
        SHIFT_QUANTILES[0].1,
        SHIFT_QUANTILES[1].1,
        SHIFT_QUANTILES[2].1,
        "mean",
    ];
    (0..4)
        .map(|k| {
            let mut s = std::mem::take(&mut boot[k]);
            s.sort_by(f64::total_cmp);
            let shift = sb[k] - sa[k];
            let (lo, hi) = if s.is_empty() {
                (shift, shift)
            } else {
                super::stats::quantile_pair(&s, tail, 1.0 - tail)
            };
            Shift {
                statistic: names[k].to_string(),
                a: sa[k],
                b: sb[k],
                shift,
                lo,
                hi,
            }
        })
        .collect()
}

/// The Bonferroni level of each of `tests` tests for a family-wise level `level`.
pub fn bonferroni(level: f64, tests: usize) -> f64 {
    level / tests.max(1) as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    // the reference values (scipy 1.17.1; the calls are in the comments of the tests)
    const SCIPY_KS_D: f64 = 0.625;
    const SCIPY_KS_P: f64 = 0.0005637012776007944;
    const SCIPY_KS_TIES_D: f64 = 0.5;
    const SCIPY_KS_TIES_P: f64 = 0.2826728826728826;
    /// scipy.stats.kstwobign.sf(λ)
    const SCIPY_KSTWOBIGN: [(f64, f64); 7] = [
        (0.3, 0.9999906941986655),
        (0.5, 0.9639452436648751),
        (0.8, 0.5441424115741981),
        (1.0, 0.26999967167735456),
        (1.2, 0.11224966667072497),
        (1.6, 0.011952043239196616),
        (2.5, 7.453306344157342e-06),
    ];
    /// wilcoxon(d, method='exact'): statistic min(W⁺, W⁻) = 11 (W⁺ = 67 of 78)
    const SCIPY_WILCOXON_EXACT_P: f64 = 0.02685546875;
    /// wilcoxon(d2, method='approx', correction=False): statistic 612 = min(W⁺, W⁻),
    /// 59 non-zero differences, so W⁺ = 1770 − 612
    const SCIPY_WILCOXON_APPROX_W: f64 = 1158.0;
    const SCIPY_WILCOXON_APPROX_P: f64 = 0.0393246482200441;
    const SCIPY_BINOM_3_17: f64 = 0.012725830078125;
    const SCIPY_NORM_2SF: f64 = 0.02845973691631055;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs().max(1e-300)
    }

    // scipy 1.17.1:
    //   x = [0.61, 0.29, 0.06, 0.59, -1.73, -0.74, 0.51, -0.56, 0.39, 1.64, 0.05, -0.06,
    //        0.64, -0.82, 0.37, 1.77, 1.09, -1.28, 2.36, 1.31, 1.05, -0.52, -0.74, -0.68]
    //   y = [1.26, 2.11, 1.94, 0.71, 1.87, 2.52, 1.83, 0.16, 1.39, 1.25, 2.81, 2.03, 0.88,
    //        1.47, 0.47, 1.71]
    //   ks_2samp(x, y, method='exact')  -> statistic 0.625, pvalue 0.0005637012776007944
    #[test]
    fn ks_matches_scipy() {
        let x = [
            0.61, 0.29, 0.06, 0.59, -1.73, -0.74, 0.51, -0.56, 0.39, 1.64, 0.05, -0.06, 0.64,
            -0.82, 0.37, 1.77, 1.09, -1.28, 2.36, 1.31, 1.05, -0.52, -0.74, -0.68,
        ];
        let y = [
            1.26, 2.11, 1.94, 0.71, 1.87, 2.52, 1.83, 0.16, 1.39, 1.25, 2.81, 2.03, 0.88, 1.47,
            0.47, 1.71,
        ];
        let t = ks_2samp(&x, &y).unwrap();
        assert!(rel(t.statistic, SCIPY_KS_D) < 1e-12, "{t:?}");
        assert!(rel(t.p_value, SCIPY_KS_P) < 1e-9, "{t:?}");
        assert_eq!(t.method, "exact");
        // symmetric
        let u = ks_2samp(&y, &x).unwrap();
        assert!(rel(u.p_value, t.p_value) < 1e-12);
        // equal samples: D = 0, p = 1
        let s = ks_2samp(&x, &x).unwrap();
        assert_eq!((s.statistic, s.p_value), (0.0, 1.0));
        // n = m with ties: scipy ks_2samp([1,2,2,3,4,5,5,6], [2,3,3,5,7,8,9,9], 'exact')
        let t = ks_2samp(
            &[1.0, 2.0, 2.0, 3.0, 4.0, 5.0, 5.0, 6.0],
            &[2.0, 3.0, 3.0, 5.0, 7.0, 8.0, 9.0, 9.0],
        )
        .unwrap();
        assert!(rel(t.statistic, SCIPY_KS_TIES_D) < 1e-12, "{t:?}");
        assert!(rel(t.p_value, SCIPY_KS_TIES_P) < 1e-9, "{t:?}");
        assert!(ks_2samp(&[], &x).is_none());
    }

    #[test]
    fn kolmogorov_matches_scipy() {
        for (lambda, p) in SCIPY_KSTWOBIGN {
            assert!(rel(kolmogorov_sf(lambda), p) < 1e-10, "λ {lambda}");
        }
    }

    #[test]
    fn ks_exact_agrees_with_enumeration() {
        // every split of 5 + 4 points: the share of orderings with D ≥ d, by brute force
        let (n, m) = (5usize, 4usize);
        let mut ds = Vec::new();
        for mask in 0u32..(1 << (n + m)) {
            if mask.count_ones() as usize != n {
                continue;
            }
            let (mut i, mut j, mut c) = (0i64, 0i64, 0i64);
            for k in 0..n + m {
                if mask >> k & 1 == 1 {
                    i += 1;
                } else {
                    j += 1;
                }
                c = c.max((i * m as i64 - j * n as i64).abs());
            }
            ds.push(c);
        }
        for c in 1..=20i64 {
            let share = ds.iter().filter(|&&d| d >= c).count() as f64 / ds.len() as f64;
            assert!(
                (ks_exact_sf(n, m, c as u128) - share).abs() < 1e-12,
                "c {c}"
            );
        }
    }

    #[test]
    fn wilcoxon_matches_scipy() {
        // scipy.stats.wilcoxon(d, method='exact') and (d2, method='approx')
        let d = [
            0.8, -0.3, 1.2, 0.45, 2.1, -0.15, 0.9, 1.7, 0.05, 0.6, -0.7, 1.35,
        ];
        let t = wilcoxon_signed_rank(&d).unwrap();
        assert_eq!(t.method, "exact");
        assert!(rel(t.statistic, 67.0) < 1e-12, "{t:?}");
        assert!(rel(t.p_value, SCIPY_WILCOXON_EXACT_P) < 1e-9, "{t:?}");
        let d2: Vec<f64> = (0..60)
            .map(|i| ((i * 37 % 61) as f64 - 25.0) / 10.0)
            .collect();
        let t = wilcoxon_signed_rank(&d2).unwrap();
        assert!(t.method.starts_with("normal"));
        assert!(rel(t.statistic, SCIPY_WILCOXON_APPROX_W) < 1e-12, "{t:?}");
        assert!(rel(t.p_value, SCIPY_WILCOXON_APPROX_P) < 1e-9, "{t:?}");
        let z = wilcoxon_signed_rank(&[0.0; 7]).unwrap();
        assert_eq!(z.p_value, 1.0);
    }

    #[test]
    fn binomial_and_proportions() {
        // scipy.stats.binomtest(3, 17, 0.5).pvalue
        assert!(rel(binomial_half_two_sided(3, 17), SCIPY_BINOM_3_17) < 1e-10);
        assert_eq!(binomial_half_two_sided(0, 0), 1.0);
        assert_eq!(binomial_half_two_sided(5, 10), 1.0);
        // the pooled z by hand: 30/100 vs 45/100, pooled 0.375,
        // z = 0.15 / sqrt(0.375·0.625·0.02) = 2.1908902300206647
        let t = two_proportions(30, 100, 45, 100).unwrap();
        assert!(rel(t.statistic, 2.1908902300206647) < 1e-12);
        // 2·(1 − Φ(2.19089…)) (scipy: 2 * norm.sf(z))
        assert!(rel(t.p_value, SCIPY_NORM_2SF) < 1e-9);
        assert_eq!(two_proportions(0, 10, 0, 12).unwrap().p_value, 1.0);
    }

    #[test]
    fn shifts_are_deterministic_and_cover_a_known_shift() {
        let a: Vec<f64> = (0..200)
            .map(|i| (i as f64 * 0.618).fract() * 10.0)
            .collect();
        let b: Vec<f64> = a.iter().map(|x| x + 2.0).collect();
        let p = quantile_shifts(&a, &b, true, 300, 0.95, 4);
        assert_eq!(p, quantile_shifts(&a, &b, true, 300, 0.95, 4));
        // paired with an exact shift of 2: every resample shifts by 2 (rounding aside)
        for s in &p {
            assert!((s.shift - 2.0).abs() < 1e-9, "{s:?}");
            assert!(
                (s.lo - 2.0).abs() < 1e-9 && (s.hi - 2.0).abs() < 1e-9,
                "{s:?}"
            );
        }
        // unpaired: the interval is wider but still holds the shift
        let u = quantile_shifts(&a, &b, false, 300, 0.95, 4);
        for s in &u {
            assert!(s.lo < 2.0 && 2.0 < s.hi && s.hi - s.lo > 0.1, "{s:?}");
        }
        assert!(quantile_shifts(&[], &b, false, 10, 0.95, 0).is_empty());
    }
}
