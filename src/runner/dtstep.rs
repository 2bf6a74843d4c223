//! The time-step check's computing (`check --dt-check` prints it: `app::check::dt`): the
//! pilot samples of each case simulated at the study's dt and at dt/2, W̄'s statistics
//! compared ([`crate::analysis::step`]), and one bottom line in the terms a lab signs: is
//! the *verdict* (and each scorecard row, where the study has `expect:`) the same at dt/2,
//! how far the mean of W̄ moves with its interval, and only then the quantiles the pilot
//! could not resolve, with the sample count that would. The bottom line's words
//! ([`BottomLine::text`]) are the printing's: left empty here.

use super::RunError;
use super::store::ModelKind;
use super::{Analysed, PreparedCase, SampleHook, analyse_case, sample_rows};
use crate::analysis::expect::{Scorecard, Status};
use crate::analysis::step::{self, ADEQUATE_PCT, Resolution, shift_words, step_check};
use crate::analysis::verdict::Verdict;
use crate::dynamics;
use crate::study::ValidStudy;
use std::sync::Arc;

/// Samples per case of `--dt-check` by default.
pub const DT_CHECK_SAMPLES: u64 = 32;

/// Paired bootstrap resamples of the `--dt-check` intervals.
pub const DT_CHECK_BOOTSTRAP: usize = 1000;

/// The most samples `--dt-samples` takes (the count the bottom line may suggest is capped
/// here: beyond it, the pilot cannot settle the statistic).
pub const DT_SAMPLES_MAX: u64 = 100_000;

/// What `check --dt-check` found (its JSON).
#[derive(Debug, Clone, serde::Serialize)]
pub struct DtCheck {
    /// Study name.
    pub study: String,
    /// Samples per case asked for.
    pub samples_per_case: u64,
    /// A shift whose interval lies within ± this (%) is called adequate.
    pub adequate_within_pct: f64,
    /// Bootstrap resamples of each interval (95 %, paired).
    pub bootstrap: usize,
    /// One entry per case.
    pub cases: Vec<DtCase>,
    /// The one conclusion: verdicts, scorecard rows, mean shift, unresolved quantiles.
    pub bottom_line: BottomLine,
}

/// The step check of one case.
#[derive(Debug, Clone, serde::Serialize)]
pub struct DtCase {
    /// Case name.
    pub case: String,
    /// Whether the check applies (not to an analytic model, which has no time step).
    pub applies: bool,
    /// The study's time step (s) of the case's nominal sample; None when it does not apply.
    pub dt_s: Option<f64>,
    /// Samples simulated at each step.
    pub samples: u64,
    /// Samples that failed at either step (left out).
    pub failed: usize,
    /// The first failure's message.
    pub first_error: Option<String>,
    /// Samples whose motion regime differs between dt and dt/2.
    pub regime_changes: usize,
    /// The case's verdict on the pilot samples at dt (None when the check does not apply).
    pub verdict_at_dt: Option<Verdict>,
    /// The case's verdict on the same samples at dt/2.
    pub verdict_at_half: Option<Verdict>,
    /// The fewest samples a verdict of this case needs (`analysis.verdict.min_samples`;
    /// 0 when the check does not apply): fewer pilot samples give "inconclusive" at both
    /// steps, which says nothing about the step.
    pub min_samples: u64,
    /// The shifts of W̄'s statistics (mW), None when it does not apply or no pair is left.
    pub check: Option<crate::analysis::step::StepCheck>,
    /// The conclusions in words, one per statistic, then the per-sample one.
    pub conclusions: Vec<String>,
}

/// A scorecard row whose status differs between dt and dt/2.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RowMove {
    /// The expectation's id.
    pub id: String,
    /// Its status at dt.
    pub at_dt: Status,
    /// Its status at dt/2.
    pub at_half: Status,
}

/// A statistic the pilot samples could not resolve against ±[`ADEQUATE_PCT`] %.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Unresolved {
    /// Case name.
    pub case: String,
    /// `mean`, `q05`, `q50` or `q95`.
    pub statistic: String,
    /// About how many samples per case would resolve it (None: no count would, or more
    /// than [`DT_SAMPLES_MAX`]).
    pub samples_needed: Option<u64>,
}

/// How far one case's mean of W̄ moves at dt/2.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MeanShift {
    /// Case name.
    pub case: String,
    /// The shift (%), None when the mean is 0 at dt.
    pub shift_pct: Option<f64>,
    /// Its 95 % paired bootstrap interval (%).
    pub interval_pct: Option<(f64, f64)>,
    /// What the interval says against ±[`ADEQUATE_PCT`] %.
    pub resolution: Resolution,
    /// For an unresolved shift, about how many samples per case would resolve it.
    pub samples_needed: Option<u64>,
}

/// The bottom line of `check --dt-check` (its JSON field `bottom_line`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BottomLine {
    /// False when no case has a time step (an analytic model): nothing below applies.
    pub applies: bool,
    /// Every case's verdict is the same at dt/2 on the pilot samples.
    pub verdict_same: bool,
    /// Cases whose verdict differs: (case, at dt, at dt/2).
    pub verdict_changes: Vec<(String, Verdict, Verdict)>,
    /// Scorecard rows compared (None: the study has no `expect:`).
    pub scorecard_rows: Option<usize>,
    /// The rows whose status differs at dt/2.
    pub rows_moved: Vec<RowMove>,
    /// Each case's shift of W̄'s mean.
    pub mean_shifts: Vec<MeanShift>,
    /// The quantiles not resolved, with the samples that would resolve them.
    pub unresolved: Vec<Unresolved>,
    /// The line as printed (filled by the printing, `app::check::dt`).
    pub text: String,
}

/// The caller's hook, then each sample's dt multiplied by `factor` (a power of two: the
/// product is exact); with `share`, a sample whose step is then above `share` × its own
/// stability limit fails (a candidate of `time.dt: auto` the sample cannot take).
pub(super) struct ScaledStep {
    pub(super) inner: Option<Arc<dyn SampleHook>>,
    pub(super) factor: f64,
    pub(super) share: Option<f64>,
}

impl SampleHook for ScaledStep {
    fn inputs(&self, index: u64, x: &mut [f64]) -> Result<(), String> {
        self.inner.as_ref().map_or(Ok(()), |h| h.inputs(index, x))
    }
    fn params(&self, index: u64, p: &mut dynamics::Params) -> Result<(), String> {
        if let Some(h) = &self.inner {
            h.params(index, p)?;
        }
        p.time.dt *= self.factor;
        if let Some(share) = self.share {
            let limit = p.stability_limit();
            if p.time.dt > share * limit {
                return Err(format!(
                    "dt = {:.3e} s is above {share} of this sample's stability limit {limit:.3e} s",
                    p.time.dt
                ));
            }
        }
        Ok(())
    }
}

/// One case's pilot: its rows (index order) and their analysis.
pub(super) type Pilot = (Vec<super::store::csv::Row>, Option<Analysed>);

/// The case's pilot rows (index order), BATCH samples side by side per task as the
/// runner runs them, analysed as a run analyses them.
fn pilot(pc: &PreparedCase) -> Pilot {
    use rayon::prelude::*;
    let indices: Vec<u64> = (0..pc.id.samples).collect();
    let rows: Vec<_> = indices
        .par_chunks(dynamics::BATCH)
        .flat_map_iter(|c| sample_rows(pc, c))
        .collect();
    let (_, analysed) = analyse_case(&pc.id, &rows);
    (rows, analysed)
}

/// The case's pilot with each sample's step multiplied by `factor` ([`ScaledStep`]; the
/// case's own hook first, and kept).
pub(super) fn pilot_scaled(pc: &mut PreparedCase, factor: f64, share: Option<f64>) -> Pilot {
    if factor == 1.0 && share.is_none() {
        return pilot(pc);
    }
    let inner = pc.hook.clone();
    pc.hook = Some(Arc::new(ScaledStep {
        inner: inner.clone(),
        factor,
        share,
    }));
    let out = pilot(pc);
    pc.hook = inner;
    out
}

/// The case that does not apply (an analytic model has no time step).
fn not_applicable(pc: &PreparedCase) -> DtCase {
    DtCase {
        case: pc.id.case.clone(),
        applies: false,
        dt_s: None,
        samples: 0,
        failed: 0,
        first_error: None,
        regime_changes: 0,
        verdict_at_dt: None,
        verdict_at_half: None,
        min_samples: 0,
        check: None,
        conclusions: vec!["does not apply: an analytic model has no time step".to_string()],
    }
}

/// Simulate the first `samples` samples of each case of `s` (the run's design and seed)
/// at the study's dt and at dt/2 (every other parameter the same, the averaging window
/// too), on the thread pool; compare W̄'s ensemble statistics
/// ([`crate::analysis::step::step_check`]), the verdicts and the scorecard on them.
pub fn dt_check(s: &ValidStudy, samples: u64) -> Result<DtCheck, RunError> {
    let opts = super::RunOptions {
        samples: Some(samples),
        ..Default::default()
    };
    let mut prepared = super::prepare(s, &opts)?;
    let mut cases = Vec::new();
    let (mut analysed_dt, mut analysed_half) = (Vec::new(), Vec::new());
    for pc in &mut prepared {
        if !ModelKind::of(&pc.rc.study.model).is_wear_rate() {
            cases.push(not_applicable(pc));
            continue;
        }
        let (rows_dt, a_dt) = pilot_scaled(pc, 1.0, None);
        let (rows_half, a_half) = pilot_scaled(pc, 0.5, None);
        cases.push(compare_case(pc, &rows_dt, &rows_half, &a_dt, &a_half));
        analysed_dt.extend(a_dt);
        analysed_half.extend(a_half);
    }
    let expect = &s.study.expect;
    let cards =
        super::scorecard(expect, &analysed_dt).zip(super::scorecard(expect, &analysed_half));
    let bottom_line = bottom_line(&cases, cards.as_ref().map(|(a, b)| (a, b)));
    Ok(DtCheck {
        study: s.study.name.clone(),
        samples_per_case: samples,
        adequate_within_pct: ADEQUATE_PCT,
        bootstrap: DT_CHECK_BOOTSTRAP,
        cases,
        bottom_line,
    })
}

/// One case's rows at dt and at dt/2 compared (`time.dt: auto`: at the smallest candidate
/// and at a larger one).
pub(super) fn compare_case(
    pc: &PreparedCase,
    rows_dt: &[super::store::csv::Row],
    rows_half: &[super::store::csv::Row],
    a_dt: &Option<Analysed>,
    a_half: &Option<Analysed>,
) -> DtCase {
    let mut first_error = None;
    let (mut w1, mut w2, mut failed, mut changes) = (Vec::new(), Vec::new(), 0, 0);
    for (a, b) in rows_dt.iter().zip(rows_half) {
        if a.error.is_empty() && b.error.is_empty() {
            // the rows' W̄ is in mW already
            w1.push(a.response);
            w2.push(b.response);
            changes += usize::from(a.regime != b.regime);
        } else {
            failed += 1;
            let e = if a.error.is_empty() {
                &b.error
            } else {
                &a.error
            };
            first_error.get_or_insert_with(|| e.clone());
        }
    }
    let check =
        (!w1.is_empty()).then(|| step_check(&w1, &w2, DT_CHECK_BOOTSTRAP, pc.id.analysis.seed));
    let mut conclusions: Vec<String> = check
        .iter()
        .flat_map(|c| c.shifts.iter().map(shift_words))
        .collect();
    match check.as_ref().map(|c| c.median_sample_change_pct) {
        Some(Some(m)) if m > ADEQUATE_PCT => conclusions.push(format!(
            "one sample's W̄ moves by a median of {m:.2} % between dt and dt/2: the motion itself depends on the step (chaotic, or near a regime boundary), so only the ensemble's statistics can converge, and they are judged by their intervals above"
        )),
        Some(Some(m)) => conclusions.push(format!(
            "one sample's W̄ moves by a median of {m:.2} % between dt and dt/2 (within ±{ADEQUATE_PCT} %)"
        )),
        Some(None) => {}
        None => conclusions.push("no sample succeeded at both steps: nothing to compare".into()),
    }
    DtCase {
        case: pc.id.case.clone(),
        applies: true,
        dt_s: Some(pc.rc.nominal_params().time.dt),
        samples: pc.id.samples,
        failed,
        first_error,
        regime_changes: changes,
        verdict_at_dt: a_dt.as_ref().map(|a| a.analysis.verdict),
        verdict_at_half: a_half.as_ref().map(|a| a.analysis.verdict),
        min_samples: pc.rc.study.analysis.verdict.min_samples as u64,
        check,
        conclusions,
    }
}

/// The bottom line from the cases compared and, with `expect:`, the scorecards at dt and
/// at dt/2 (a pure function of them; its words left to the printing).
pub fn bottom_line(cases: &[DtCase], cards: Option<(&Scorecard, &Scorecard)>) -> BottomLine {
    let run: Vec<&DtCase> = cases.iter().filter(|c| c.applies).collect();
    let mut b = BottomLine {
        applies: !run.is_empty(),
        verdict_same: true,
        verdict_changes: Vec::new(),
        scorecard_rows: cards.map(|(a, _)| a.outcomes.len()),
        rows_moved: Vec::new(),
        mean_shifts: Vec::new(),
        unresolved: Vec::new(),
        text: String::new(),
    };
    if !b.applies {
        return b;
    }
    for c in &run {
        if let (Some(v1), Some(v2)) = (c.verdict_at_dt, c.verdict_at_half)
            && v1 != v2
        {
            b.verdict_changes.push((c.case.clone(), v1, v2));
        }
        let Some(k) = &c.check else { continue };
        for sh in &k.shifts {
            let resolution = step::resolution(sh);
            let samples_needed =
                step::pairs_to_resolve(sh, k.pairs).filter(|&n| n <= DT_SAMPLES_MAX);
            if sh.statistic == "mean" {
                b.mean_shifts.push(MeanShift {
                    case: c.case.clone(),
                    shift_pct: sh.shift_pct,
                    interval_pct: sh.interval_pct,
                    resolution,
                    samples_needed,
                });
            } else if resolution == Resolution::Unresolved {
                b.unresolved.push(Unresolved {
                    case: c.case.clone(),
                    statistic: sh.statistic.clone(),
                    samples_needed,
                });
            }
        }
    }
    b.verdict_same = b.verdict_changes.is_empty();
    if let Some((a, h)) = cards {
        b.rows_moved = a
            .outcomes
            .iter()
            .zip(&h.outcomes)
            .filter(|(x, y)| x.status != y.status)
            .map(|(x, y)| RowMove {
                id: x.id.clone(),
                at_dt: x.status,
                at_half: y.status,
            })
            .collect();
    }
    b
}
