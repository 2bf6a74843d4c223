//! The measure of one expectation on the analysed samples of its case (its value, shown,
//! and how it was obtained), and the statistics the resampled measures share.

use super::{
    AnalysisSettings, CaseAnalysis, CaseData, Expectation, Measure, Statistic, Status, show,
};
use crate::analysis::Samples;
use crate::analysis::stats::{mean, quantile, quantile_pair};
use crate::dynamics::Regime;
use crate::rng::stream;
use rand_chacha::rand_core::Rng;

fn median_of(mut v: Vec<f64>) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    Some(quantile(&v, 0.5))
}

/// Median W̄ of the samples in regime `r` (None: no sample is).
pub(super) fn regime_median(response: &[f64], regimes: &[&str], r: &str) -> Option<f64> {
    median_of(
        response
            .iter()
            .zip(regimes)
            .filter(|(_, g)| **g == r)
            .map(|(w, _)| *w)
            .collect(),
    )
}

/// W̄ of the highest representative / W̄ of the lowest (labels in ascending W̄: the last
/// over A; None with fewer than two).
pub(super) fn representative_ratio(wbar: &[f64]) -> Option<f64> {
    match wbar {
        [lo, .., hi] => Some(hi / lo),
        _ => None,
    }
}

/// The 95 % bootstrap band of each statistic over the whole response `y`: (statistic,
/// lower end, upper end), from `stream(seed, "expect-converged", 0)`.
pub(super) fn converged_bands(
    y: &[f64],
    statistics: &[Statistic],
    st: &AnalysisSettings,
) -> Vec<[f64; 3]> {
    use rayon::prelude::*;
    let mut all = y.to_vec();
    all.sort_by(f64::total_cmp);
    let n = all.len();
    let nb = st.bootstrap.max(200);
    // resample b takes n draws (two 32-bit words each) of `stream(seed, "expect-converged",
    // 0)` from word 2·n·b on: each resample a task of the thread pool, the draws of one
    // stream read in turn, collected in order; its sorted values by counting
    // (`super::resample`: the vector sorting gives, bit for bit)
    let groups = crate::analysis::resample::Groups::new(y);
    let reps: Vec<Vec<f64>> = (0..nb)
        .into_par_iter()
        .map_init(
            || (Vec::new(), Vec::new(), Vec::new()),
            |(buf, pick, counts), b| {
                let mut rng = stream(st.seed, "expect-converged", 0);
                rng.set_word_pos(2 * n as u128 * b as u128);
                pick.clear();
                for _ in 0..n {
                    pick.push((rng.next_u64() % n as u64) as usize);
                }
                match &groups {
                    Some(g) => g.sorted(pick, counts, buf),
                    None => {
                        buf.clear();
                        buf.extend(pick.iter().map(|&i| y[i]));
                        buf.sort_by(f64::total_cmp);
                    }
                }
                statistics.iter().map(|s| statistic(buf, *s)).collect()
            },
        )
        .collect();
    statistics
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let mut b: Vec<f64> = reps.iter().map(|r| r[k]).collect();
            b.sort_by(f64::total_cmp);
            let (lo, hi) = quantile_pair(&b, 0.025, 0.975);
            [statistic(&all, *s), lo, hi]
        })
        .collect()
}

/// Distance of `v` from the reference `r` in half-widths of the band [lo, hi] on its
/// side (≤ 1 inside; ∞ on a side of zero width).
pub(super) fn band_distance(v: f64, r: f64, lo: f64, hi: f64) -> f64 {
    if v >= r {
        if hi > r {
            (v - r) / (hi - r)
        } else if v > r {
            f64::INFINITY
        } else {
            0.0
        }
    } else if r > lo {
        (r - v) / (r - lo)
    } else {
        f64::INFINITY
    }
}

pub(super) fn statistic(sorted: &[f64], s: Statistic) -> f64 {
    match s {
        Statistic::Mean => mean(sorted),
        Statistic::Q05 => quantile(sorted, 0.05),
        Statistic::Q50 => quantile(sorted, 0.5),
        Statistic::Q95 => quantile(sorted, 0.95),
    }
}

/// The measured value of one expectation: Ok((value, shown, detail)) or Err((status,
/// detail)) when it cannot be measured.
pub(super) type Measured = Result<(Option<f64>, String, String), (Status, String)>;

/// A measured number, shown, with its detail.
fn num(x: f64, detail: String) -> Measured {
    Ok((Some(x), show(x), detail))
}

/// The response's unit in words: W̄ in mW for the rig (its samples have regimes), an
/// analytic model's y as it is (no unit).
fn unit_of(s: &Samples) -> &'static str {
    if s.regimes.is_some() { " mW" } else { "" }
}

pub(super) fn measure(e: &Expectation, c: &CaseData) -> Measured {
    let a = c.analysis;
    let mw = unit_of(c.samples);
    match &e.measure {
        Measure::Modes => num(
            a.modes as f64,
            format!(
                "peaks at {}",
                a.peaks
                    .iter()
                    .map(|p| format!("{}{mw}", show(p.x)))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        ),
        Measure::ExtremesRatio => num(
            a.extremes_ratio,
            format!(
                "min {}{mw}, max {}{mw}",
                show(a.dispersion.min),
                show(a.dispersion.max)
            ),
        ),
        Measure::ValleyRatio => match a.valley_ratio {
            Some(v) => num(v, format!("between the peaks, {} peaks", a.modes)),
            // one peak: there is no valley to measure, so no value (shown "—"), and the
            // row is outside its band (the published result is two separated peaks)
            None => Ok((None, "—".into(), "one peak: no valley".into())),
        },
        Measure::DominantRegime
        | Measure::RegimeFraction(_)
        | Measure::RegimesPresent(_)
        | Measure::RegimeWbarRatio { .. } => measure_regimes(&e.measure, c),
        Measure::RepresentativeRatio | Measure::RepresentativeRegimes => {
            measure_representatives(&e.measure, a, mw)
        }
        Measure::Verdict => Ok((
            None,
            a.verdict.to_string(),
            a.reasons
                .iter()
                .map(|r| r.text.clone())
                .collect::<Vec<_>>()
                .join("; "),
        )),
        Measure::Spearman(v) | Measure::AbsSpearman(v) | Measure::Influence(v) => {
            measure_sensitivity(&e.measure, a, v)
        }
        Measure::Converged {
            at,
            reference,
            statistics,
        } => measure_converged(*at, *reference, statistics, c),
    }
}

/// The measures of the regimes' shares and of the W̄ of two regimes.
fn measure_regimes(m: &Measure, c: &CaseData) -> Measured {
    let (a, s) = (c.analysis, c.samples);
    let mw = unit_of(s);
    let regime_fraction = |r: &str| {
        Regime::parse(r)
            .and_then(|g| a.regimes.get(&g))
            .copied()
            .unwrap_or(0.0)
    };
    match m {
        Measure::DominantRegime => {
            let (name, f) = a
                .regimes
                .iter()
                .max_by(|x, y| x.1.total_cmp(y.1))
                .map(|(n, f)| (n.as_str(), *f))
                .unwrap_or_default();
            num(
                f,
                format!("{} is the most frequent", name.replace('_', "-")),
            )
        }
        Measure::RegimeFraction(r) => num(regime_fraction(r), String::new()),
        Measure::RegimesPresent(v) => {
            let parts: Vec<String> = v
                .iter()
                .map(|r| {
                    format!(
                        "{} {} %",
                        r.replace('_', "-"),
                        show(100.0 * regime_fraction(r))
                    )
                })
                .collect();
            let m = v
                .iter()
                .map(|r| regime_fraction(r))
                .fold(f64::INFINITY, f64::min);
            num(m, parts.join(", "))
        }
        Measure::RegimeWbarRatio { high, low } => {
            let Some(regimes) = &s.regimes else {
                return Err((Status::NotEvaluated, "no motion regimes in this run".into()));
            };
            let regimes: Vec<&str> = regimes.iter().map(String::as_str).collect();
            let of = |r: &str| regime_median(&s.response, &regimes, r);
            match (of(high), of(low)) {
                (Some(h), Some(l)) => num(
                    h / l,
                    format!(
                        "median W̄ {} {}{mw}, {} {}{mw}",
                        high.replace('_', "-"),
                        show(h),
                        low.replace('_', "-"),
                        show(l)
                    ),
                ),
                (h, l) => {
                    let missing: Vec<String> = [(high, h), (low, l)]
                        .iter()
                        .filter(|(_, m)| m.is_none())
                        .map(|(r, _)| r.replace('_', "-"))
                        .collect();
                    Ok((
                        None,
                        "—".into(),
                        format!("no sample is {}", missing.join(" or ")),
                    ))
                }
            }
        }
        _ => unreachable!("measure_regimes measures the regimes' measures only"),
    }
}

/// The measures of the representatives: the ratio of the highest W̄ to the lowest, and
/// the regimes they are in.
fn measure_representatives(m: &Measure, a: &CaseAnalysis, mw: &str) -> Measured {
    let reps = &a.representatives;
    if let Measure::RepresentativeRegimes = m {
        let mut r: Vec<&str> = reps.iter().map(|x| x.regime.as_str()).collect();
        let detail = reps
            .iter()
            .map(|x| format!("{}: {}", x.label, x.regime.replace('_', "-")))
            .collect::<Vec<_>>()
            .join(", ");
        r.sort();
        r.dedup();
        return num(r.len() as f64, detail);
    }
    let w: Vec<f64> = reps.iter().map(|r| r.wbar).collect();
    match (representative_ratio(&w), reps.first(), reps.last()) {
        (Some(x), Some(lo), Some(hi)) => num(
            x,
            format!(
                "{} {}{mw} ({}; {}) / {} {}{mw} ({}; {})",
                hi.label,
                show(hi.wbar),
                hi.regime.replace('_', "-"),
                hi.role,
                lo.label,
                show(lo.wbar),
                lo.regime.replace('_', "-"),
                lo.role
            ),
        ),
        _ => Ok((
            None,
            "—".into(),
            format!("{} representative(s): no ratio", reps.len()),
        )),
    }
}

/// The measures of a variable's sensitivity `v`: Spearman's ρ, its magnitude, the
/// influence (the larger of |ρ| and S1).
fn measure_sensitivity(m: &Measure, a: &CaseAnalysis, v: &str) -> Measured {
    let x = a.sensitivity.iter().find(|x| x.variable == v).ok_or((
        Status::NotEvaluated,
        format!("no sensitivity for {v:?} in this run"),
    ))?;
    match m {
        Measure::Spearman(_) => num(
            x.spearman,
            format!(
                "95 % CI [{}, {}]",
                show(x.spearman_ci.0),
                show(x.spearman_ci.1)
            ),
        ),
        Measure::AbsSpearman(_) => num(x.spearman.abs(), format!("Spearman {}", show(x.spearman))),
        _ => {
            let s1 = if x.s1.is_finite() { x.s1 } else { 0.0 };
            num(
                x.spearman.abs().max(s1),
                format!("Spearman {}, S1 {}", show(x.spearman), show(x.s1)),
            )
        }
    }
}

/// The convergence measure: the worst distance, over `statistics`, of the first `at`
/// samples' statistic from the whole run's, in half-widths of its 95 % bootstrap band
/// (the run needs at least `reference` samples).
fn measure_converged(
    at: usize,
    reference: usize,
    statistics: &[Statistic],
    c: &CaseData,
) -> Measured {
    let mw = unit_of(c.samples);
    let y = &c.samples.response;
    if y.len() < reference {
        return Err((
            Status::NotEvaluated,
            format!(
                "needs a run of at least {reference} samples, this one has {} (`wearwork regress` runs {reference})",
                y.len()
            ),
        ));
    }
    let n = y.len();
    let mut pre = y[..at].to_vec();
    pre.sort_by(f64::total_cmp);
    let mut worst: f64 = 0.0;
    let mut parts = Vec::new();
    for (st, [r, lo, hi]) in statistics
        .iter()
        .zip(converged_bands(y, statistics, c.settings))
    {
        let v = statistic(&pre, *st);
        worst = worst.max(band_distance(v, r, lo, hi));
        parts.push(format!(
            "{} {}{mw} vs {}{mw} [{}, {}]",
            st.name(),
            show(v),
            show(r),
            show(lo),
            show(hi)
        ));
    }
    num(
        worst,
        format!("first {at} vs all {n}: {}", parts.join("; ")),
    )
}
