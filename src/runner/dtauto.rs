//! `time.dt: auto`: the step chosen by a pilot ([`choose`], which a run and
//! `check --dt-check` share). The first `samples` samples of every case (the run's design
//! and seed) are simulated at the candidate steps dt0, 2·dt0, 4·dt0, … up to
//! `max_share_of_limit` × the smallest of the cases' stability limits, with the pilot and
//! the comparison of `check --dt-check` ([`super::dtstep`]: the same samples, W̄'s mean
//! with its paired bootstrap interval, the verdicts and the scorecard). Each candidate is
//! compared with the smallest:
//!
//! a candidate **agrees** when, in every case, the verdict on the pilot samples is the
//! smallest's, no more samples fail, and the whole 95 % interval of the shift of W̄'s
//! mean lies within ±`tolerance_pct` %; and every scorecard row (with `expect:`) has the
//! smallest's status. The step chosen is the largest candidate that agrees and below
//! which every candidate agrees: the ladder stops at the first that does not. One step
//! for the study (the largest that agrees in every case): the cases of one study share
//! its `time:` block, and a per-case step would make cases differ in a setting the lab
//! does not choose.
//!
//! Deterministic: the samples are the run's (a pure function of study + seed + index),
//! the intervals' resamples on their own streams, so the same study gives the same step
//! on any thread count.

use super::RunError;
use super::dtstep::{DtCase, bottom_line, compare_case, pilot_scaled};
use crate::analysis::step::{Resolution, resolution_within};
use crate::study::ValidStudy;
use crate::study::schema::{DtChosen, DtRung, DtRungCase};

/// Most candidates of a ladder (dt0 · 2^k, k < this).
pub const MAX_RUNGS: u32 = 24;

/// One candidate step and what the pilot found at it.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Rung {
    /// The candidate (s).
    pub dt: f64,
    /// Each case against the smallest candidate (`at_dt`: the smallest, `at_half`: this).
    pub cases: Vec<DtCase>,
    /// Whether it agrees with the smallest (the rule in the module's words).
    pub pass: bool,
    /// The record written into the study as run.
    pub record: DtRung,
}

/// What [`choose`] found: the ladder, the step chosen, and its record.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Ladder {
    /// Study name.
    pub study: String,
    /// The candidates piloted, smallest first.
    pub rungs: Vec<Rung>,
    /// The record of the choice (`time.dt_chosen` of the study as run).
    pub chosen: DtChosen,
}

/// The candidates dt0 · 2^k (exact: powers of two) not above `max_dt`.
pub fn candidates(dt0: f64, max_dt: f64) -> Vec<f64> {
    (0..MAX_RUNGS)
        .map(|k| dt0 * f64::from(1u32 << k))
        .take_while(|&dt| dt <= max_dt * (1.0 + 1e-12))
        .collect()
}

/// Choose the step of a `time.dt: auto` study by its pilot (the rule: module docs). The
/// study's `time.dt` is the smallest candidate (`dt0`). None for a study whose step is a
/// number.
pub fn choose(s: &ValidStudy) -> Result<Option<Ladder>, RunError> {
    let Some(a) = s.study.time.pilot() else {
        return Ok(None);
    };
    let (samples, tol, share) = (a.samples(), a.tolerance_pct(), a.share());
    let opts = super::RunOptions {
        samples: Some(samples),
        ..Default::default()
    };
    let mut prepared = super::prepare(s, &opts)?;
    let limit = prepared
        .iter()
        .map(|pc| pc.rc.nominal_params().stability_limit())
        .fold(f64::INFINITY, f64::min);
    let max_dt = share * limit;
    let dt0 = s.study.time.dt;
    // dt0 is always piloted (the reference), even above a case's share of its limit
    let mut steps = candidates(dt0, max_dt);
    if steps.is_empty() {
        steps.push(dt0);
    }
    let base: Vec<_> = prepared
        .iter_mut()
        .map(|pc| pilot_scaled(pc, 1.0, Some(share)))
        .collect();
    let expect = &s.study.expect;
    let base_card = super::scorecard_of(expect, &collect(&base));
    let mut rungs: Vec<Rung> = Vec::new();
    for (k, &dt) in steps.iter().enumerate() {
        let factor = f64::from(1u32 << k);
        // the smallest against itself: its own pilot, not simulated again
        let again: Vec<_>;
        let here: &[super::dtstep::Pilot] = if k == 0 {
            &base
        } else {
            again = prepared
                .iter_mut()
                .map(|pc| pilot_scaled(pc, factor, Some(share)))
                .collect();
            &again
        };
        let mut cases: Vec<DtCase> = prepared
            .iter()
            .zip(&base)
            .zip(here)
            .map(|((pc, b), h)| compare_case(pc, &b.0, &h.0, &b.1, &h.1))
            .collect();
        for c in &mut cases {
            c.dt_s = Some(dt);
        }
        let card = super::scorecard_of(expect, &collect(here));
        let bl = bottom_line(&cases, base_card.as_ref().zip(card.as_ref()));
        let base_failed: Vec<usize> = base
            .iter()
            .map(|(rows, _)| rows.iter().filter(|r| !r.error.is_empty()).count())
            .collect();
        let case_records: Vec<DtRungCase> = cases
            .iter()
            .zip(here)
            .zip(&base_failed)
            .map(|((c, h), &bf)| case_record(c, h, bf, tol))
            .collect();
        let pass = bl.rows_moved.is_empty() && case_records.iter().all(|c| c.pass);
        rungs.push(Rung {
            dt,
            cases,
            pass,
            record: DtRung {
                dt,
                pass,
                rows_moved: bl.rows_moved.iter().map(|r| r.id.clone()).collect(),
                cases: case_records,
            },
        });
        if !pass {
            break;
        }
    }
    let chosen_dt = rungs
        .iter()
        .take_while(|r| r.pass)
        .last()
        .map_or(dt0, |r| r.dt);
    let chosen = DtChosen {
        dt: chosen_dt,
        samples,
        tolerance_pct: tol,
        max_dt,
        ladder: rungs.iter().map(|r| r.record.clone()).collect(),
    };
    Ok(Some(Ladder {
        study: s.study.name.clone(),
        rungs,
        chosen,
    }))
}

/// The analysed cases of one candidate, in the study's order.
fn collect(p: &[super::dtstep::Pilot]) -> Vec<&super::Analysed> {
    p.iter().filter_map(|(_, a)| a.as_ref()).collect()
}

/// One case's record at a candidate: its verdict and mean, the shift of the mean against
/// the smallest, and whether it agrees (the same verdict, no sample failed that did not
/// at the smallest, the shift's interval within ±`tol` %).
fn case_record(
    c: &DtCase,
    here: &super::dtstep::Pilot,
    base_failed: usize,
    tol: f64,
) -> DtRungCase {
    let mean = c
        .check
        .as_ref()
        .and_then(|k| k.shifts.iter().find(|s| s.statistic == "mean"));
    let verdict_same = c.verdict_at_dt == c.verdict_at_half;
    let within = mean.is_some_and(|m| resolution_within(m, tol) == Resolution::Adequate);
    let ok = verdict_same && within && c.failed == base_failed;
    DtRungCase {
        case: c.case.clone(),
        verdict: c
            .verdict_at_half
            .map_or("none".to_string(), |v| v.as_str().to_string()),
        mean_mw: mean.map_or_else(
            || {
                let v: Vec<f64> = here
                    .0
                    .iter()
                    .filter(|r| r.error.is_empty())
                    .map(|r| r.response)
                    .collect();
                if v.is_empty() {
                    0.0
                } else {
                    crate::analysis::stats::mean(&v)
                }
            },
            |m| m.at_half,
        ),
        shift_pct: mean.and_then(|m| m.shift_pct),
        interval_pct: mean.and_then(|m| m.interval_pct),
        failed: c.failed,
        pass: ok,
    }
}

/// The study a run runs: for a `time.dt: auto` study, the study at the step chosen
/// (`ValidStudy::with_chosen_dt`), None for a number. The choice is the one the run folder's
/// study as run (`DIR/study.yaml`, `time.dt_chosen`) records when it was made with the same
/// pilot (samples, tolerance, smallest candidate): a resumed run, a later stage, never
/// chooses again; otherwise the pilot runs (on the run's `--threads`), the same for every
/// shard (a pure function of the study and its seed). With the study, the pilot's wall
/// time (s), None when the recorded choice was kept.
pub fn for_run(
    s: &ValidStudy,
    opts: &super::RunOptions,
) -> Result<Option<(ValidStudy, Option<f64>)>, RunError> {
    let Some(a) = s.study.time.pilot() else {
        return Ok(None);
    };
    let dir = opts
        .out
        .clone()
        .unwrap_or_else(|| super::plan::default_out(s, opts.shard));
    let saved = saved_choice(&dir).filter(|c| {
        c.samples == a.samples()
            && c.tolerance_pct.to_bits() == a.tolerance_pct().to_bits()
            && c.ladder
                .first()
                .is_some_and(|r| r.dt.to_bits() == s.study.time.dt.to_bits())
    });
    let (chosen, piloted) = match saved {
        Some(c) => (c, None),
        None => {
            let t0 = std::time::Instant::now();
            let (_, pool) = super::execute::worker_pool(opts)?;
            let ladder = pool.install(|| choose(s))?;
            match ladder {
                Some(l) => (l.chosen, Some(t0.elapsed().as_secs_f64())),
                None => return Ok(None),
            }
        }
    };
    Ok(Some((s.with_chosen_dt(chosen)?, piloted)))
}

/// The choice recorded in a run folder's study as run, if it holds one.
fn saved_choice(dir: &std::path::Path) -> Option<DtChosen> {
    let path = dir.join(super::store::STUDY_AS_RUN);
    let text = super::store::read::text(&path).ok()?;
    let l = crate::study::load_str(&text, super::store::STUDY_AS_RUN).ok()?;
    l.study.time.dt_chosen
}

/// The rule of the choice in words, with its tolerance.
pub fn rule_words(c: &DtChosen) -> String {
    format!(
        "The time step was chosen automatically (time.dt: auto): the first {} samples of every case were simulated at the candidate steps dt0, 2·dt0, 4·dt0, … up to {:.3e} s (the study's share of the smallest stability limit of its cases). A candidate agrees with the smallest when, in every case, the verdict on these samples is the same, no more samples fail, and the whole 95 % paired bootstrap interval of the shift of the mean of W̄ lies within ±{} %; and every scorecard row keeps its status. The step chosen is the largest candidate that agrees, every smaller one agreeing too (the pilot stops at the first that does not).",
        c.samples,
        c.max_dt,
        crate::study::number(c.tolerance_pct)
    )
}

/// The choice in words: the step, and why no larger one.
pub fn chosen_words(c: &DtChosen) -> String {
    let n = c.ladder.iter().take_while(|r| r.pass).count();
    let next = match c.ladder.iter().find(|r| !r.pass) {
        Some(r) => {
            let why: Vec<String> = r
                .cases
                .iter()
                .filter(|k| !k.pass)
                .map(|k| k.case.clone())
                .chain(r.rows_moved.iter().map(|id| format!("scorecard row {id}")))
                .collect();
            format!(
                "the next candidate, {:.3e} s, does not agree ({})",
                r.dt,
                why.join(", ")
            )
        }
        None => format!(
            "no larger candidate is within the largest allowed step {:.3e} s",
            c.max_dt
        ),
    };
    format!(
        "Chosen: dt = {:.3e} s, candidate {} of the {} piloted; {next}.",
        c.dt,
        n.max(1),
        c.ladder.len()
    )
}

/// A shift with its interval: "+0.12 % [−0.30, +0.51]" (the smallest: "(the reference)").
pub fn shift_text(k: &DtRungCase, first: bool) -> String {
    if first {
        return "(the reference)".into();
    }
    match (k.shift_pct, k.interval_pct) {
        (Some(d), Some((lo, hi))) => format!("{d:+.2} % [{lo:+.2}, {hi:+.2}]"),
        (Some(d), None) => format!("{d:+.2} % (no interval)"),
        _ => "not a percentage".into(),
    }
}

/// The ladder as text lines (`check --dt-check` on a `dt: auto` study).
pub fn ladder_text(c: &DtChosen) -> String {
    use std::fmt::Write as _;
    let mut o = String::new();
    let _ = writeln!(o, "{}", rule_words(c));
    for (i, r) in c.ladder.iter().enumerate() {
        for k in &r.cases {
            let _ = writeln!(
                o,
                "  dt {:.3e} s  {}: {}, mean of W̄ {:.3} mW, shift {}, {} failed: {}",
                r.dt,
                k.case,
                k.verdict,
                k.mean_mw,
                shift_text(k, i == 0),
                k.failed,
                if k.pass { "agrees" } else { "does not agree" }
            );
        }
        if !r.rows_moved.is_empty() {
            let _ = writeln!(
                o,
                "  dt {:.3e} s  scorecard rows moved: {}",
                r.dt,
                r.rows_moved.join(", ")
            );
        }
    }
    let _ = writeln!(o, "{}", chosen_words(c));
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The ladder doubles exactly (powers of two) and stops at the largest allowed step,
    /// which it may reach.
    #[test]
    fn the_candidates_double_up_to_the_largest_step() {
        let dt0 = 1.920252877062077e-5;
        let c = candidates(dt0, 8.0 * dt0);
        assert_eq!(c, vec![dt0, 2.0 * dt0, 4.0 * dt0, 8.0 * dt0]);
        assert_eq!(candidates(dt0, 7.9 * dt0).len(), 3);
        assert!(candidates(dt0, 0.5 * dt0).is_empty());
        assert_eq!(candidates(1.0, 1e300).len(), MAX_RUNGS as usize);
    }
}
