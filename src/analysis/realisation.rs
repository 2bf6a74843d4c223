//! Where the spread of W̄ comes from under a random drive: the share of W̄'s variance due
//! to the force's realisation against the parameters (docs/MODEL.md §9.14).
//!
//! With R ≥ 2 realisations of each of N parameter sets, W_ir (set i, realisation r), the
//! one-way random-effects analysis of variance (e.g. Montgomery, *Design and Analysis of
//! Experiments*, §3.9):
//!
//! ```text
//!   MSW = Σ_i Σ_r (W_ir − W̄_i)² / (N (R − 1))       within sets: the realisation
//!   MSB = R Σ_i (W̄_i − W̄)² / (N − 1)                between sets
//!   σ²_real = MSW,  σ²_param = max(0, (MSB − MSW) / R)
//!   share = σ²_real / (σ²_real + σ²_param)
//! ```
//!
//! (E[MSW] = σ²_real and E[MSB] = σ²_real + R σ²_param for W_ir = a_i + e_ir.) With one
//! realisation per set, K sets run a second time (realisation 1): each pair's difference
//! W_i0 − W_i1 has variance 2 σ²_real, so σ²_real = Σ (W_i0 − W_i1)² / (2K), and
//! share = min(1, σ²_real / var(W over the N rows)) (the rows' variance is σ²_real +
//! σ²_param). Both intervals are 95 % percentile bootstraps over the parameter sets
//! ([`B`] resamples, resample b from `stream(seed, "realisation-share", b)`, collected in
//! order: the same for any thread count). W is in any one unit (mW in the runner); the
//! variances are in its square.

use super::stats::{draw_index, mean, percentile_interval, variance};
use crate::rng::stream;
use serde::{Deserialize, Serialize};

/// Bootstrap resamples of an interval.
pub const B: u64 = 1000;

/// Coverage of the interval.
pub const LEVEL: f64 = 0.95;

/// How the share was estimated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// R ≥ 2 realisations of every set: the analysis of variance.
    Anova,
    /// One realisation per set, the first K sets repeated once (`repeats.csv`).
    Repeats,
}

/// The share of W̄'s variance from the force's realisation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Share {
    /// How it was estimated.
    pub method: Method,
    /// Parameter sets N whose runs all succeeded (the ANOVA's), or every successful row
    /// (the repeats' denominator).
    pub sets: usize,
    /// Realisations per set R (the ANOVA), 2 for the repeats.
    pub realisations: usize,
    /// Sets repeated with both runs successful (the repeats; 0 for the ANOVA).
    pub repeats: usize,
    /// σ²_real (W's unit squared).
    pub var_real: f64,
    /// σ²_param (the ANOVA's; the repeats': the rows' variance − σ²_real, at least 0).
    pub var_param: f64,
    /// The share σ²_real / (σ²_real + σ²_param) in [0, 1]; None: W has no spread.
    pub share: Option<f64>,
    /// Its 95 % bootstrap interval (None: no finite replicate).
    pub interval: Option<(f64, f64)>,
}

/// The ANOVA's numbers of a table of N sets × R realisations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Anova {
    /// Mean square within sets.
    pub msw: f64,
    /// Mean square between sets.
    pub msb: f64,
    /// σ²_real = MSW.
    pub var_real: f64,
    /// σ²_param = max(0, (MSB − MSW) / R).
    pub var_param: f64,
}

/// The one-way random-effects ANOVA of `w`, the sets' rows one after the other (`r` per
/// set, `w.len() / r` sets); None for fewer than 2 sets or realisations, or a length not a
/// multiple of `r`. Sums in the rows' order.
pub fn anova(w: &[f64], r: usize) -> Option<Anova> {
    if r < 2 || !w.len().is_multiple_of(r) || w.len() / r < 2 {
        return None;
    }
    let n = w.len() / r;
    let means: Vec<f64> = w.chunks(r).map(mean).collect();
    let grand = mean(&means);
    let ssw: f64 = w
        .chunks(r)
        .zip(&means)
        .map(|(c, m)| c.iter().map(|x| (x - m) * (x - m)).sum::<f64>())
        .sum();
    let msw = ssw / (n * (r - 1)) as f64;
    let msb =
        r as f64 * means.iter().map(|m| (m - grand) * (m - grand)).sum::<f64>() / (n - 1) as f64;
    Some(Anova {
        msw,
        msb,
        var_real: msw,
        var_param: ((msb - msw) / r as f64).max(0.0),
    })
}

/// σ²_real / (σ²_real + σ²_param); None when both are 0 (or not finite).
fn ratio(real: f64, param: f64) -> Option<f64> {
    let total = real + param;
    (total.is_finite() && total > 0.0).then(|| (real / total).clamp(0.0, 1.0))
}

/// The interval of replicates `reps` (None without a finite one).
fn interval(reps: Vec<f64>) -> Option<(f64, f64)> {
    let (lo, hi) = percentile_interval(reps, LEVEL);
    (lo.is_finite() && hi.is_finite()).then_some((lo, hi))
}

/// The bootstrap replicates of `f` over `n` sets: resample b draws n sets with
/// replacement from `stream(seed, "realisation-share", b)`; in order of b.
fn replicates(n: usize, seed: u64, f: impl Fn(&[usize]) -> f64 + Sync) -> Vec<f64> {
    use rayon::prelude::*;
    (0..B)
        .into_par_iter()
        .map_init(Vec::new, |pick, b| {
            let mut rng = stream(seed, "realisation-share", b);
            pick.clear();
            pick.extend((0..n).map(|_| draw_index(&mut rng, n)));
            f(pick)
        })
        .collect()
}

/// The share from N sets × R realisations (`w`: the sets' rows one after the other, `r`
/// per set; a set with a failed run, NaN, is left out); None for fewer than 2 complete
/// sets or R < 2.
pub fn anova_share(w: &[f64], r: usize, seed: u64) -> Option<Share> {
    if r < 2 {
        return None;
    }
    let complete: Vec<f64> = w
        .chunks_exact(r)
        .filter(|c| c.iter().all(|x| x.is_finite()))
        .flatten()
        .copied()
        .collect();
    let a = anova(&complete, r)?;
    let n = complete.len() / r;
    let reps = replicates(n, seed, |pick| {
        let t: Vec<f64> = pick
            .iter()
            .flat_map(|&i| complete[i * r..(i + 1) * r].iter().copied())
            .collect();
        anova(&t, r)
            .and_then(|a| ratio(a.var_real, a.var_param))
            .unwrap_or(f64::NAN)
    });
    Some(Share {
        method: Method::Anova,
        sets: n,
        realisations: r,
        repeats: 0,
        var_real: a.var_real,
        var_param: a.var_param,
        share: ratio(a.var_real, a.var_param),
        interval: interval(reps),
    })
}

/// σ²_real from repeat pairs and the share against the rows' variance `var_all`.
fn repeat_ratio(pairs: &[(f64, f64)], var_all: f64) -> (f64, Option<f64>) {
    let real = pairs.iter().map(|(a, b)| (a - b) * (a - b)).sum::<f64>() / (2 * pairs.len()) as f64;
    let share = if var_all.is_finite() && var_all > 0.0 {
        Some((real / var_all).clamp(0.0, 1.0))
    } else if real > 0.0 {
        // rows without spread but repeats that differ: all the spread is the force's
        Some(1.0)
    } else {
        None
    };
    (real, share)
}

/// The share from one realisation per set: `w` the N rows' W (NaN: a failed row), and
/// `repeat[i]` the second realisation of set i for the first K sets (NaN: failed). None
/// for fewer than 2 usable pairs or 2 successful rows.
pub fn repeats_share(w: &[f64], repeat: &[f64], seed: u64) -> Option<Share> {
    let ok: Vec<f64> = w.iter().copied().filter(|x| x.is_finite()).collect();
    let pairs: Vec<(f64, f64)> = w
        .iter()
        .zip(repeat)
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(a, b)| (*a, *b))
        .collect();
    if pairs.len() < 2 || ok.len() < 2 {
        return None;
    }
    let var_all = variance(&ok, mean(&ok));
    let (real, share) = repeat_ratio(&pairs, var_all);
    let k = repeat.len().min(w.len());
    let reps = replicates(w.len(), seed, |pick| {
        let rows: Vec<f64> = pick
            .iter()
            .map(|&i| w[i])
            .filter(|x| x.is_finite())
            .collect();
        let pairs: Vec<(f64, f64)> = pick
            .iter()
            .filter(|&&i| i < k && w[i].is_finite() && repeat[i].is_finite())
            .map(|&i| (w[i], repeat[i]))
            .collect();
        if pairs.len() < 2 || rows.len() < 2 {
            return f64::NAN;
        }
        repeat_ratio(&pairs, variance(&rows, mean(&rows)))
            .1
            .unwrap_or(f64::NAN)
    });
    Some(Share {
        method: Method::Repeats,
        sets: ok.len(),
        realisations: 2,
        repeats: pairs.len(),
        var_real: real,
        var_param: (var_all - real).max(0.0),
        share,
        interval: interval(reps),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A table worked by hand: sets [1, 3], [4, 6], [8, 8]. Set means 2, 5, 8, grand mean
    /// 5; within: (1 + 1) + (1 + 1) + 0 = 4 over N(R − 1) = 3, MSW = 4/3; between:
    /// R Σ (m − 5)² = 2 (9 + 0 + 9) = 36 over N − 1 = 2, MSB = 18; σ²_param = (18 − 4/3)/2
    /// = 25/3; share = (4/3) / (4/3 + 25/3) = 4/29.
    #[test]
    fn anova_of_a_table_worked_by_hand() {
        let w = [1.0, 3.0, 4.0, 6.0, 8.0, 8.0];
        let a = anova(&w, 2).unwrap();
        assert!((a.msw - 4.0 / 3.0).abs() < 1e-12, "{a:?}");
        assert!((a.msb - 18.0).abs() < 1e-12, "{a:?}");
        assert!((a.var_param - 25.0 / 3.0).abs() < 1e-12, "{a:?}");
        let s = anova_share(&w, 2, 1).unwrap();
        assert!((s.share.unwrap() - 4.0 / 29.0).abs() < 1e-12, "{s:?}");
        let (lo, hi) = s.interval.unwrap();
        assert!((0.0..=1.0).contains(&lo) && lo <= hi && hi <= 1.0);
        // a set with a failed run is left out; MSB below MSW gives σ²_param 0, share 1
        let w = [1.0, 3.0, f64::NAN, 6.0, 2.0, 2.5, 1.5, 3.0];
        let s = anova_share(&w, 2, 1).unwrap();
        assert_eq!(s.sets, 3);
        let a = anova(&[1.0, 3.0, 2.0, 2.5, 1.5, 3.0], 2).unwrap();
        assert!(a.msb < a.msw && a.var_param == 0.0, "{a:?}");
        assert_eq!(s.share, Some(1.0));
        // no spread at all: no share, no panic
        let s = anova_share(&[2.0; 8], 2, 1).unwrap();
        assert_eq!(s.share, None);
        assert!(anova(&[1.0, 2.0], 2).is_none() && anova(&[1.0, 2.0, 3.0], 1).is_none());
    }

    /// The repeats by hand: pairs (1, 3), (4, 6), (8, 8): σ²_real = (4 + 4 + 0)/(2·3) =
    /// 4/3; the rows 1, 4, 8, 2, 5: mean 4, Σ(x − 4)² = 30, variance 30/4 = 7.5; share =
    /// (4/3)/7.5 = 8/45.
    #[test]
    fn repeats_worked_by_hand() {
        let s = repeats_share(&[1.0, 4.0, 8.0, 2.0, 5.0], &[3.0, 6.0, 8.0], 3).unwrap();
        assert!((s.var_real - 4.0 / 3.0).abs() < 1e-12, "{s:?}");
        assert!((s.share.unwrap() - 8.0 / 45.0).abs() < 1e-12, "{s:?}");
        assert_eq!((s.sets, s.repeats), (5, 3));
        // capped at 1
        let s = repeats_share(&[1.0, 1.1, 1.2], &[5.0, -3.0], 3).unwrap();
        assert_eq!(s.share, Some(1.0));
        assert!(repeats_share(&[1.0, 2.0], &[1.0], 3).is_none());
        assert_eq!(
            repeats_share(&[2.0, 2.0, 2.0], &[2.0, 2.0], 3)
                .unwrap()
                .share,
            None
        );
    }

    fn normal(rng: &mut rand_chacha::ChaCha20Rng) -> f64 {
        let u1 = crate::rng::open01(rng);
        let u2 = crate::rng::open01(rng);
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }

    /// W_ir = a_i + e_ir with var a = 4 and var e = 1: the share is 1/5. The ANOVA on 400
    /// sets × 4 and the repeats of 400 of 2000 sets find it within 0.05, the interval
    /// holding it; the bootstrap is the same on any thread count.
    #[test]
    fn synthetic_shares_are_found() {
        let mut rng = stream(9, "test", 0);
        let (n, r) = (400, 4);
        let mut w = Vec::new();
        for _ in 0..n {
            let a = 2.0 * normal(&mut rng);
            for _ in 0..r {
                w.push(10.0 + a + normal(&mut rng));
            }
        }
        let s = anova_share(&w, r, 5).unwrap();
        let share = s.share.unwrap();
        assert!((share - 0.2).abs() < 0.05, "{s:?}");
        let (lo, hi) = s.interval.unwrap();
        assert!(lo < 0.2 && 0.2 < hi, "{s:?}");
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap()
            .install(|| anova_share(&w, r, 5).unwrap());
        assert_eq!(one, s);
        let (n, k) = (2000, 400);
        let mut rows = Vec::new();
        let mut again = Vec::new();
        for i in 0..n {
            let a = 2.0 * normal(&mut rng);
            rows.push(10.0 + a + normal(&mut rng));
            let second = 10.0 + a + normal(&mut rng);
            if i < k {
                again.push(second);
            }
        }
        let s = repeats_share(&rows, &again, 5).unwrap();
        assert!((s.share.unwrap() - 0.2).abs() < 0.05, "{s:?}");
        let (lo, hi) = s.interval.unwrap();
        assert!(lo < 0.2 && 0.2 < hi, "{s:?}");
    }
}
