//! Time-step convergence of an ensemble (`wearwork check --dt-check`): the same samples
//! simulated at dt and at dt/2, and how far the ensemble's mean and 5/50/95 % quantiles
//! of the response move, each with a paired percentile-bootstrap interval. Pure
//! functions: the two responses in, the shifts out.

use super::stats::{mean, quantile, quantile_pair};
use serde::Serialize;

/// Shifts inside ± this (%) with an interval inside it too say "adequate".
pub const ADEQUATE_PCT: f64 = 1.0;

/// How one statistic moves from dt to dt/2.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Shift {
    /// The statistic: `mean`, `q05`, `q50`, `q95`.
    pub statistic: String,
    /// Its value at dt (the response's unit).
    pub at_dt: f64,
    /// Its value at dt/2.
    pub at_half: f64,
    /// (at_half − at_dt) / |at_dt| in % (None when at_dt = 0).
    pub shift_pct: Option<f64>,
    /// 95 % paired percentile-bootstrap interval of the shift (%), None without one.
    pub interval_pct: Option<(f64, f64)>,
}

/// The step check of one ensemble.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepCheck {
    /// Pairs compared (samples that succeeded at both steps).
    pub pairs: usize,
    /// Mean, then the 5, 50 and 95 % quantiles.
    pub shifts: Vec<Shift>,
    /// Median over the samples of |y(dt/2) − y(dt)| / |y(dt)| (%): how much one sample's
    /// response moves (None without a sample with y(dt) ≠ 0).
    pub median_sample_change_pct: Option<f64>,
    /// Bootstrap resamples of the intervals.
    pub bootstrap: usize,
}

/// The statistic `k` (0: mean, 1–3: the 5/50/95 % quantiles, type 7) of `v` (sorted in
/// place).
fn stats(v: &mut [f64]) -> [f64; 4] {
    v.sort_by(f64::total_cmp);
    let mean = mean(v);
    [mean, quantile(v, 0.05), quantile(v, 0.5), quantile(v, 0.95)]
}

fn rel(a: f64, b: f64) -> Option<f64> {
    let r = 100.0 * (b - a) / a.abs();
    (a != 0.0 && r.is_finite()).then_some(r)
}

/// Compare the responses `at_dt[i]` and `at_half[i]` of the same samples (pairs with a
/// non-finite value dropped). The intervals resample the pairs (each resample on its own
/// stream `stream(seed, "dt-check", b)`, on the thread pool, collected in order): the
/// same samples at both steps, so the interval measures the shift, not the spread of
/// the ensemble.
pub fn step_check(at_dt: &[f64], at_half: &[f64], n_boot: usize, seed: u64) -> StepCheck {
    use rayon::prelude::*;
    let (a, b): (Vec<f64>, Vec<f64>) = at_dt
        .iter()
        .zip(at_half)
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .map(|(x, y)| (*x, *y))
        .unzip();
    let n = a.len();
    let names = ["mean", "q05", "q50", "q95"];
    if n == 0 {
        return StepCheck {
            pairs: 0,
            shifts: Vec::new(),
            median_sample_change_pct: None,
            bootstrap: n_boot,
        };
    }
    let (sa, sb) = (stats(&mut a.clone()), stats(&mut b.clone()));
    let reps: Vec<[Option<f64>; 4]> = (0..n_boot as u64)
        .into_par_iter()
        .map(|r| {
            let mut rng = crate::rng::stream(seed, "dt-check", r);
            let pick: Vec<usize> = (0..n)
                .map(|_| ((crate::rng::open01(&mut rng) * n as f64) as usize).min(n - 1))
                .collect();
            let mut x: Vec<f64> = pick.iter().map(|&i| a[i]).collect();
            let mut y: Vec<f64> = pick.iter().map(|&i| b[i]).collect();
            let (p, q) = (stats(&mut x), stats(&mut y));
            [0, 1, 2, 3].map(|k| rel(p[k], q[k]))
        })
        .collect();
    let shifts = (0..4)
        .map(|k| {
            let mut v: Vec<f64> = reps.iter().filter_map(|r| r[k]).collect();
            v.sort_by(f64::total_cmp);
            Shift {
                statistic: names[k].into(),
                at_dt: sa[k],
                at_half: sb[k],
                shift_pct: rel(sa[k], sb[k]),
                interval_pct: (!v.is_empty() && rel(sa[k], sb[k]).is_some())
                    .then(|| quantile_pair(&v, 0.025, 0.975)),
            }
        })
        .collect();
    let mut changes: Vec<f64> = a
        .iter()
        .zip(&b)
        .filter_map(|(x, y)| rel(*x, *y).map(f64::abs))
        .collect();
    changes.sort_by(f64::total_cmp);
    StepCheck {
        pairs: n,
        shifts,
        median_sample_change_pct: (!changes.is_empty()).then(|| quantile(&changes, 0.5)),
        bootstrap: n_boot,
    }
}

/// What a shift's interval says against ±[`ADEQUATE_PCT`] %.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Resolution {
    /// The interval lies within ±ADEQUATE_PCT: the step is adequate for the statistic.
    Adequate,
    /// The interval lies beyond +ADEQUATE_PCT or below −ADEQUATE_PCT: the step is too large.
    TooLarge,
    /// The interval reaches over a limit (or there is none): more samples would settle it.
    Unresolved,
}

/// The resolution of one shift ([`shift_words`] says the same in words).
pub fn resolution(s: &Shift) -> Resolution {
    resolution_within(s, ADEQUATE_PCT)
}

/// The resolution of one shift against ±`tol` % (`time.dt: auto`'s stated tolerance;
/// [`resolution`] is ±[`ADEQUATE_PCT`]): adequate when its whole interval lies within.
pub fn resolution_within(s: &Shift, tol: f64) -> Resolution {
    match (s.shift_pct, s.interval_pct) {
        (Some(_), Some((lo, hi))) if lo >= -tol && hi <= tol => Resolution::Adequate,
        (Some(_), Some((lo, hi))) if lo > tol || hi < -tol => Resolution::TooLarge,
        _ => Resolution::Unresolved,
    }
}

/// About how many pairs would resolve an unresolved shift measured on `pairs` pairs: the
/// interval's wider half-width h shrinks as 1/√n, so it clears the nearer of the limits
/// ±[`ADEQUATE_PCT`] % (at distance m from the shift) once n > pairs · (h / m)². None when
/// the shift is resolved already, has no interval, or sits on a limit (m = 0: no count
/// would settle it).
pub fn pairs_to_resolve(s: &Shift, pairs: usize) -> Option<u64> {
    let (Some(d), Some((lo, hi))) = (s.shift_pct, s.interval_pct) else {
        return None;
    };
    if resolution(s) != Resolution::Unresolved {
        return None;
    }
    let h = (d - lo).max(hi - d);
    let m = (d - ADEQUATE_PCT).abs().min((d + ADEQUATE_PCT).abs());
    let n = pairs as f64 * (h / m).powi(2);
    (m > 0.0 && h > 0.0 && n.is_finite()).then(|| (n.ceil() as u64).max(pairs as u64 + 1))
}

/// The plain-words conclusion about one statistic's shift.
pub fn shift_words(s: &Shift) -> String {
    let what = match s.statistic.as_str() {
        "mean" => "the mean",
        "q05" => "the 5 % quantile",
        "q50" => "the median",
        "q95" => "the 95 % quantile",
        other => other,
    };
    let (Some(d), Some((lo, hi))) = (s.shift_pct, s.interval_pct) else {
        return match s.shift_pct {
            Some(d) => format!("{what} moves {d:+.2} % at dt/2 (no interval)"),
            None => format!(
                "{what} is 0 at dt, so its shift is not a percentage ({} at dt/2)",
                s.at_half
            ),
        };
    };
    let verdict = if lo >= -ADEQUATE_PCT && hi <= ADEQUATE_PCT {
        format!("the step is adequate for {what} (within ±{ADEQUATE_PCT} %)")
    } else if lo > ADEQUATE_PCT || hi < -ADEQUATE_PCT {
        format!("the step is too large for {what}: try dt/2")
    } else if lo > 0.0 || hi < 0.0 {
        format!(
            "{what} moves with the step, perhaps by more than ±{ADEQUATE_PCT} %: more samples (--dt-samples) or dt/2 would settle it"
        )
    } else {
        format!(
            "no shift is detected, but the interval is wider than ±{ADEQUATE_PCT} %: more samples (--dt-samples) would settle it"
        )
    };
    format!("{what} moves {d:+.2} % [{lo:+.2}, {hi:+.2}] at dt/2: {verdict}")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shift(d: f64, lo: f64, hi: f64) -> Shift {
        Shift {
            statistic: "q05".into(),
            at_dt: 1.0,
            at_half: 1.0 + d / 100.0,
            shift_pct: Some(d),
            interval_pct: Some((lo, hi)),
        }
    }

    /// An interval [−2, +2] around 0 is half-width 2 at distance 1 from the limits: four
    /// times the pairs; resolved shifts need none; a shift on the limit has no count.
    #[test]
    fn the_pairs_that_would_resolve_a_shift() {
        assert_eq!(resolution(&shift(0.0, -2.0, 2.0)), Resolution::Unresolved);
        assert_eq!(pairs_to_resolve(&shift(0.0, -2.0, 2.0), 32), Some(128));
        assert_eq!(resolution(&shift(0.2, -0.5, 0.9)), Resolution::Adequate);
        assert_eq!(pairs_to_resolve(&shift(0.2, -0.5, 0.9), 32), None);
        assert_eq!(resolution(&shift(3.0, 2.0, 4.0)), Resolution::TooLarge);
        assert_eq!(pairs_to_resolve(&shift(1.0, 0.5, 1.5), 32), None);
        // asymmetric: the wider half (3 − 1.5 = 1.5) against the distance 0.5 to +1 %
        assert_eq!(pairs_to_resolve(&shift(1.5, 1.0, 3.0), 10), Some(90));
    }

    /// A response scaled by 1.02 at dt/2 moves every statistic by 2 % (to rounding), with
    /// an interval of zero width at 2 %; the words say too large for ±1 %.
    #[test]
    fn a_uniform_scaling_is_measured_exactly() {
        let mut rng = crate::rng::stream(3, "test-step", 0);
        let a: Vec<f64> = (0..40)
            .map(|_| 1.0 + crate::rng::open01(&mut rng))
            .collect();
        let b: Vec<f64> = a.iter().map(|x| 1.02 * x).collect();
        let c = step_check(&a, &b, 200, 1);
        assert_eq!(c.pairs, 40);
        assert_eq!(c.shifts.len(), 4);
        for s in &c.shifts {
            let d = s.shift_pct.unwrap();
            let (lo, hi) = s.interval_pct.unwrap();
            assert!((d - 2.0).abs() < 1e-9, "{d}");
            assert!((lo - 2.0).abs() < 1e-9 && (hi - 2.0).abs() < 1e-9);
            assert!(shift_words(s).contains("too large"), "{}", shift_words(s));
        }
        assert!((c.median_sample_change_pct.unwrap() - 2.0).abs() < 1e-9);
    }

    /// The same response at both steps: every shift exactly 0, adequate; the same on 1
    /// and 3 threads; a non-finite pair is dropped.
    #[test]
    fn no_change_is_adequate_and_thread_independent() {
        let mut a: Vec<f64> = (0..30).map(|i| 1.0 + (i as f64).sin().abs()).collect();
        let mut b = a.clone();
        a.push(f64::NAN);
        b.push(1.0);
        let on = |t: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .unwrap()
                .install(|| step_check(&a, &b, 100, 4))
        };
        let c = on(1);
        assert_eq!(c, on(3));
        assert_eq!(c.pairs, 30);
        for s in &c.shifts {
            assert_eq!(s.shift_pct, Some(0.0));
            assert_eq!(s.interval_pct, Some((0.0, 0.0)));
            assert!(shift_words(s).contains("adequate"));
        }
    }

    /// A noisy, zero-mean change on few samples: inconclusive words, never NaN.
    #[test]
    fn a_noisy_small_ensemble_is_inconclusive() {
        let mut rng = crate::rng::stream(5, "test-step", 0);
        let a: Vec<f64> = (0..12)
            .map(|_| 1.0 + crate::rng::open01(&mut rng))
            .collect();
        let b: Vec<f64> = a
            .iter()
            .enumerate()
            .map(|(i, x)| x * if i % 2 == 0 { 1.2 } else { 0.8 })
            .collect();
        let c = step_check(&a, &b, 300, 2);
        let w = shift_words(&c.shifts[0]);
        assert!(w.contains("settle"), "{w}");
        assert!(!w.contains("NaN") && !w.contains("inf"), "{w}");
        // a statistic that is 0 at dt: no percentage, no NaN
        let z = step_check(&[0.0; 5], &[1.0; 5], 10, 1);
        let w = shift_words(&z.shifts[0]);
        assert!(w.contains("is 0 at dt") && !w.contains("NaN"), "{w}");
    }
}
