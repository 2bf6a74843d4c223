//! `check --dt-check`, printed: the computing is the runner's ([`crate::runner::dtstep`]:
//! the pilot samples of each case at the study's dt and at dt/2, W̄'s statistics, the
//! verdicts and the scorecard compared); here, the bottom line in the terms a lab signs and
//! the check as text.

use super::AppError;
use crate::analysis::step::{ADEQUATE_PCT, Resolution};
use crate::runner::dtstep;
pub use crate::runner::dtstep::{
    BottomLine, DT_CHECK_BOOTSTRAP, DT_CHECK_SAMPLES, DT_SAMPLES_MAX, DtCase, DtCheck,
};
use crate::study::ValidStudy;
use std::fmt::Write as _;

/// [`dtstep::dt_check`], its bottom line in words.
pub fn dt_check(s: &ValidStudy, samples: u64) -> Result<DtCheck, AppError> {
    let mut d = dtstep::dt_check(s, samples)?;
    d.bottom_line.text = bottom_words(samples, &d.cases, &d.bottom_line);
    Ok(d)
}

/// [`dtstep::bottom_line`] with its words.
#[cfg(test)]
fn bottom_line(
    samples: u64,
    cases: &[DtCase],
    cards: Option<(
        &crate::analysis::expect::Scorecard,
        &crate::analysis::expect::Scorecard,
    )>,
) -> BottomLine {
    let mut b = dtstep::bottom_line(cases, cards);
    b.text = bottom_words(samples, cases, &b);
    b
}

/// The bottom line's words.
fn bottom_words(samples: u64, cases: &[DtCase], b: &BottomLine) -> String {
    if !b.applies {
        return "bottom line: the step check does not apply (no case has a time step)".into();
    }
    let run: Vec<&DtCase> = cases.iter().filter(|c| c.applies).collect();
    bottom_text(samples, &run, b)
}

/// A shift in per cent with its interval: "+0.12 % [−0.30, +0.51]".
fn shift_text(d: Option<f64>, iv: Option<(f64, f64)>) -> String {
    match (d, iv) {
        (Some(d), Some((lo, hi))) => format!("{d:+.2} % [{lo:+.2}, {hi:+.2}]"),
        (Some(d), None) => format!("{d:+.2} % (no interval)"),
        _ => "not a percentage (W̄'s mean is 0 at dt)".into(),
    }
}

/// The bottom line in words.
fn bottom_text(samples: u64, run: &[&DtCase], b: &BottomLine) -> String {
    let mut t = String::from("bottom line: ");
    let on = format!("on the {samples} pilot samples per case");
    if b.verdict_same {
        let vs: Vec<String> = run
            .iter()
            .filter_map(|c| {
                c.verdict_at_dt
                    .map(|v| format!("{}: {}", c.case, v.as_str()))
            })
            .collect();
        let _ = write!(
            t,
            "the verdict is the same at dt/2 {on} ({})",
            vs.join(", ")
        );
        let few: Vec<String> = run
            .iter()
            .filter(|c| samples < c.min_samples)
            .map(|c| format!("{} needs {}", c.case, c.min_samples))
            .collect();
        if !few.is_empty() {
            let need = run.iter().map(|c| c.min_samples).max().unwrap_or(0);
            let _ = write!(
                t,
                ", but {samples} pilot samples are fewer than a verdict needs ({}): a verdict on too few samples is inconclusive at any step, so this says nothing about the step's effect on the verdict (use --dt-samples {need} or more)",
                few.join(", ")
            );
        }
    } else {
        let vs: Vec<String> = b
            .verdict_changes
            .iter()
            .map(|(c, v1, v2)| format!("{c}: {} at dt, {} at dt/2", v1.as_str(), v2.as_str()))
            .collect();
        let _ = write!(
            t,
            "the VERDICT CHANGES at dt/2 {on} ({}): the step decides the verdict, run at dt/2",
            vs.join("; ")
        );
    }
    match b.scorecard_rows {
        None => {}
        Some(n) if b.rows_moved.is_empty() => {
            let _ = write!(t, "; the {n} scorecard rows are the same");
        }
        Some(n) => {
            let moved: Vec<String> = b
                .rows_moved
                .iter()
                .map(|r| format!("{}: {} → {}", r.id, r.at_dt.label(), r.at_half.label()))
                .collect();
            let _ = write!(
                t,
                "; {} of the {n} scorecard rows change at dt/2 ({})",
                moved.len(),
                moved.join("; ")
            );
        }
    }
    let would = |n: Option<u64>| match n {
        Some(n) => format!("about {n} samples would resolve it, --dt-samples {n}"),
        None => format!("no count up to {DT_SAMPLES_MAX} samples would resolve it"),
    };
    for m in &b.mean_shifts {
        let what = match m.resolution {
            Resolution::Adequate => format!("within ±{ADEQUATE_PCT} %"),
            Resolution::TooLarge => format!("beyond ±{ADEQUATE_PCT} %: the step is too large"),
            Resolution::Unresolved => format!(
                "not resolved against ±{ADEQUATE_PCT} %: {}",
                would(m.samples_needed)
            ),
        };
        let _ = write!(
            t,
            "; {}: W̄'s mean moves {} ({what})",
            m.case,
            shift_text(m.shift_pct, m.interval_pct)
        );
    }
    let quantiles: Vec<String> = b
        .unresolved
        .iter()
        .map(|u| format!("{} of {}: {}", u.statistic, u.case, would(u.samples_needed)))
        .collect();
    if quantiles.is_empty() {
        t.push_str("; every quantile is resolved");
    } else {
        let _ = write!(t, "; not resolved: {}", quantiles.join(", "));
    }
    t
}

/// `check --dt-check` as text (appended to the check's lines).
pub fn dt_text(d: &DtCheck) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "step check: {} samples per case at dt and at dt/2 (the same samples), W̄'s mean and 5/50/95 % quantiles, 95 % paired bootstrap intervals ({} resamples); adequate: the interval within ±{} %",
        d.samples_per_case, d.bootstrap, d.adequate_within_pct
    );
    for c in &d.cases {
        let mut head = format!("  {}:", c.case);
        if let Some(dt) = c.dt_s {
            let _ = write!(
                head,
                " dt {dt:.2e} s and {:.2e} s, {} of {} samples compared",
                dt / 2.0,
                c.check.as_ref().map_or(0, |k| k.pairs),
                c.samples
            );
            if c.failed > 0 {
                let _ = write!(head, " ({} failed", c.failed);
                if let Some(e) = &c.first_error {
                    let _ = write!(head, ": {e}");
                }
                head.push(')');
            }
            let _ = write!(
                head,
                ", {} changed regime at dt/2",
                match c.regime_changes {
                    0 => "none".to_string(),
                    k => k.to_string(),
                }
            );
        }
        let _ = writeln!(o, "{head}");
        if let Some(k) = &c.check {
            for sh in &k.shifts {
                let _ = writeln!(
                    o,
                    "    {:<5} {:>10.3} mW at dt, {:>10.3} mW at dt/2",
                    sh.statistic, sh.at_dt, sh.at_half
                );
            }
        }
        for line in &c.conclusions {
            let _ = writeln!(o, "    {line}");
        }
    }
    let _ = writeln!(o, "{}", d.bottom_line.text);
    o
}

/// `check` on a `time.dt: auto` study: the step is chosen at run time (one line, the
/// candidates it will try); empty for a number. `limits`: each case's stability limit.
pub fn auto_line(s: &ValidStudy, limits: &[f64]) -> String {
    let Some(a) = s.study.time.pilot() else {
        return String::new();
    };
    let limit = limits.iter().copied().fold(f64::INFINITY, f64::min);
    let steps = crate::runner::dtauto::candidates(s.study.time.dt, a.share() * limit);
    let list: Vec<String> = steps.iter().map(|d| format!("{d:.3e}")).collect();
    format!(
        "time step: `auto`, chosen at run time by a pilot of {} samples per case at the candidates {} s (up to {} of the smallest stability limit {limit:.3e} s; the mean's shift within ±{} %); the lines above show the smallest, dt0; `check --dt-check` runs the pilot now\n",
        a.samples(),
        list.join(", "),
        crate::study::number(a.share()),
        crate::study::number(a.tolerance_pct())
    )
}

/// `check --dt-check` on a `time.dt: auto` study: the pilot a run makes
/// ([`crate::runner::dtauto::choose`]), its ladder.
pub fn ladder(s: &ValidStudy) -> Result<Option<crate::runner::dtauto::Ladder>, AppError> {
    Ok(crate::runner::dtauto::choose(s)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::expect::{Scorecard, Status};
    use crate::analysis::step::{Shift, StepCheck};
    use crate::analysis::verdict::Verdict;

    fn shift(stat: &str, d: f64, lo: f64, hi: f64) -> Shift {
        Shift {
            statistic: stat.into(),
            at_dt: 100.0,
            at_half: 100.0 + d,
            shift_pct: Some(d),
            interval_pct: Some((lo, hi)),
        }
    }

    fn case(v1: Verdict, v2: Verdict, q05: (f64, f64, f64)) -> DtCase {
        DtCase {
            case: "c1".into(),
            applies: true,
            dt_s: Some(3e-5),
            samples: 32,
            failed: 0,
            first_error: None,
            regime_changes: 0,
            verdict_at_dt: Some(v1),
            verdict_at_half: Some(v2),
            min_samples: 30,
            check: Some(StepCheck {
                pairs: 32,
                shifts: vec![
                    shift("mean", 0.12, -0.3, 0.51),
                    shift("q05", q05.0, q05.1, q05.2),
                    shift("q50", 0.1, -0.5, 0.6),
                    shift("q95", 0.2, -0.4, 0.9),
                ],
                median_sample_change_pct: Some(0.1),
                bootstrap: 1000,
            }),
            conclusions: Vec::new(),
        }
    }

    fn card(statuses: &[Status]) -> Scorecard {
        let outcomes = statuses
            .iter()
            .enumerate()
            .map(|(i, s)| crate::analysis::expect::Outcome {
                id: format!("row{i}"),
                case: "c1".into(),
                published: String::new(),
                source: String::new(),
                measure: String::new(),
                band: String::new(),
                value: None,
                reproduced: String::new(),
                status: *s,
                detail: String::new(),
                known_failure: None,
                inside: true,
                pass_probability: None,
                confidence: String::new(),
                per_seed: Vec::new(),
            })
            .collect();
        Scorecard {
            outcomes,
            ..Default::default()
        }
    }

    /// The same verdict, every quantile resolved: the verdict first, then the mean shift.
    #[test]
    fn the_same_verdict_says_so_then_the_mean() {
        let c = case(Verdict::Suitable, Verdict::Suitable, (0.3, -0.2, 0.8));
        let b = bottom_line(32, &[c], None);
        assert!(b.verdict_same && b.unresolved.is_empty(), "{b:?}");
        assert_eq!(
            b.text,
            "bottom line: the verdict is the same at dt/2 on the 32 pilot samples per case (c1: suitable); c1: W̄'s mean moves +0.12 % [-0.30, +0.51] (within ±1 %); every quantile is resolved"
        );
    }

    /// Fewer pilot samples than a verdict needs: the same "inconclusive" at both steps is
    /// said to say nothing about the step (review of issue 30: 16 pilot samples against
    /// min_samples 30).
    #[test]
    fn too_few_pilot_samples_say_so() {
        let mut c = case(
            Verdict::Inconclusive,
            Verdict::Inconclusive,
            (0.3, -0.2, 0.8),
        );
        c.samples = 16;
        let b = bottom_line(16, &[c], None);
        assert!(
            b.text.starts_with(
                "bottom line: the verdict is the same at dt/2 on the 16 pilot samples per case (c1: inconclusive), but 16 pilot samples are fewer than a verdict needs (c1 needs 30): a verdict on too few samples is inconclusive at any step, so this says nothing about the step's effect on the verdict (use --dt-samples 30 or more); "
            ),
            "{}",
            b.text
        );
        let c = case(Verdict::Suitable, Verdict::Suitable, (0.3, -0.2, 0.8));
        assert!(
            !bottom_line(32, &[c], None)
                .text
                .contains("fewer than a verdict needs")
        );
    }

    /// A verdict and a scorecard row that change at dt/2 are named, and an unresolved
    /// quantile comes last with the samples that would resolve it (half-width 2 at 1 from
    /// the limit: 4 × 32).
    #[test]
    fn a_changed_verdict_and_row_are_named_with_the_unresolved_quantile() {
        let c = case(Verdict::Suitable, Verdict::Unsuitable, (0.0, -2.0, 2.0));
        let (a, h) = (
            card(&[Status::Pass, Status::Pass]),
            card(&[Status::Pass, Status::Fragile]),
        );
        let b = bottom_line(32, &[c], Some((&a, &h)));
        assert!(!b.verdict_same);
        assert_eq!(
            b.verdict_changes,
            vec![("c1".into(), Verdict::Suitable, Verdict::Unsuitable)]
        );
        assert_eq!(b.rows_moved.len(), 1);
        assert_eq!(b.unresolved[0].samples_needed, Some(128));
        let t = &b.text;
        assert!(
            t.starts_with("bottom line: the VERDICT CHANGES at dt/2 on the 32 pilot samples per case (c1: suitable at dt, unsuitable at dt/2)"),
            "{t}"
        );
        assert!(
            t.contains("1 of the 2 scorecard rows change at dt/2 (row1: reproduced → fragile)"),
            "{t}"
        );
        assert!(
            t.ends_with(
                "not resolved: q05 of c1: about 128 samples would resolve it, --dt-samples 128"
            ),
            "{t}"
        );
        let mean = t.find("W̄'s mean").unwrap();
        assert!(mean < t.find("not resolved").unwrap(), "{t}");
    }

    #[test]
    fn an_analytic_study_has_no_bottom_line_to_draw() {
        let mut c = case(Verdict::Suitable, Verdict::Suitable, (0.0, -0.1, 0.1));
        c.applies = false;
        let b = bottom_line(32, &[c], None);
        assert!(!b.applies);
        assert!(b.text.contains("does not apply"));
    }
}
