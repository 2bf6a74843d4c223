//! The wear drift's part of the report: per drifting case, W̄ quantiles, regime fractions
//! and gap quantiles against test hours, a table per stage and the sentences the numbers
//! support (from `cases[].drift` of summary.json, [`crate::runner::drift`]).

use super::*;
use crate::analysis::verdict::Verdict;
use crate::dynamics::Regime;
use crate::runner::drift::{DriftStage, DriftSummary, LEAVE_FRACTION};
use figures::{Band, drift_figure};

/// One figure of a drift section.
#[derive(Serialize)]
pub(super) struct DriftFigure {
    pub(super) svg: String,
    pub(super) title: String,
}

/// The wear-drift section of one case.
#[derive(Serialize)]
pub(super) struct DriftView {
    pub(super) case: String,
    /// What was computed: stages, durations, k, scar model (words).
    pub(super) text: String,
    /// The sentences about the regime and the verdict (only those that are true).
    pub(super) findings: Vec<String>,
    /// Failed samples, in words (empty when none failed).
    pub(super) failures: String,
    pub(super) figures: Vec<DriftFigure>,
    pub(super) head: Vec<String>,
    pub(super) rows: Vec<Vec<String>>,
    /// The gap at the end of the test, in words.
    pub(super) end: String,
}

/// Test hours in words: a whole number of hours without decimals ("300 h", not "300.0 h"),
/// else the report's one formatting ([`g`]).
fn hours_text(h: f64) -> String {
    if h.is_finite() && h.fract() == 0.0 && h.abs() < 1e9 {
        format!("{h:.0}")
    } else {
        g(h)
    }
}

fn opt(x: Option<f64>) -> f64 {
    x.unwrap_or(f64::NAN)
}

/// The drift sections of a run's summary (cases without `drift` have none).
pub(super) fn drift_views(summary: &crate::runner::Summary) -> Vec<DriftView> {
    summary
        .cases
        .iter()
        .filter_map(|cs| Some(drift_view(&cs.name, cs.drift.as_ref()?)))
        .collect()
}

/// One column of the stage table: `f` of every stage.
fn col(d: &DriftSummary, f: &dyn Fn(&DriftStage) -> f64) -> Vec<f64> {
    d.stage.iter().map(f).collect()
}

/// A stage's share of a regime (0 when it has none).
fn share(s: &DriftStage, r: Regime) -> f64 {
    s.regimes.get(&r).copied().unwrap_or(0.0)
}

fn drift_view(case: &str, d: &DriftSummary) -> DriftView {
    // the regimes some stage has samples in, in the report's order
    let names: Vec<Regime> = Regime::ALL
        .into_iter()
        .filter(|r| d.stage.iter().any(|s| share(s, *r) > 0.0))
        .collect();
    let (head, rows) = drift_table(d, &names);
    let findings: Vec<String> = [regime_sentence(d), verdict_sentence(d)]
        .into_iter()
        .flatten()
        .collect();
    let failed: u64 = d.stage.iter().map(|s| s.failed).sum();
    let failures = if failed == 0 {
        String::new()
    } else {
        format!(
            "{failed} simulation(s) failed over the stages ({} sample(s)): a sample adds no wear in a stage it failed, so it keeps its gap for the next stage; it is left out of that stage's W̄ quantiles, regime fractions and verdict, and counted in the table's `failed` column.",
            d.samples_with_failures
        )
    };
    let first = d.stage.first();
    let text = format!(
        "The planned {} h test is split into {} stage(s) of {} h. Stage 0 runs each sample at its new-specimen gap (the case above); each later stage runs the same samples, their other inputs kept, with the gap widened by their own wear in the stages before: V = k · W̄ · Δt per stage (k = {} Pa⁻¹, drawn per sample as the wear forecast draws it), turned into depths by the {}.{}",
        hours_text(d.duration_h),
        d.stages,
        hours_text(d.stage_h),
        d.k,
        d.scar,
        if findings.is_empty() {
            format!(
                " No stage has {:.0} % or more of its samples in another type of motion than at the new-specimen gap, and the verdict stays {}.",
                100.0 * crate::runner::drift::LEAVE_FRACTION,
                first.map_or(Verdict::NoVerdict, |s| s.verdict).words()
            )
        } else {
            String::new()
        }
    );
    let end = format!(
        "At the end of the test ({} h) the diametral gap is {} / {} / {} mm (5 / 50 / 95 %), against {} / {} / {} mm with the new specimens.",
        hours_text(d.duration_h),
        g(d.end_gap_q05_mm),
        g(d.end_gap_q50_mm),
        g(d.end_gap_q95_mm),
        first.map(|s| g(s.gap_q05_mm)).unwrap_or_else(|| "–".into()),
        first.map(|s| g(s.gap_q50_mm)).unwrap_or_else(|| "–".into()),
        first.map(|s| g(s.gap_q95_mm)).unwrap_or_else(|| "–".into()),
    );
    DriftView {
        case: case.to_string(),
        text,
        findings,
        failures,
        figures: drift_figures(case, d, &names),
        head,
        rows,
        end,
    }
}

/// The figures of a drift: W̄ and the gap against test hours (median in its 5–95 % band),
/// and the regimes' shares when some stage has samples in one (`names`).
fn drift_figures(case: &str, d: &DriftSummary, names: &[Regime]) -> Vec<DriftFigure> {
    let hours: Vec<f64> = d.stage.iter().map(|s| s.start_h).collect();
    let x_label = "test hours at the start of the stage [h]";
    let mut figures = Vec::new();
    let wbar = Band {
        label: "W̄ median, 5–95 % band".into(),
        n: hours.clone(),
        value: col(d, &|s| opt(s.wbar_q50_mw)),
        lo: col(d, &|s| opt(s.wbar_q05_mw)),
        hi: col(d, &|s| opt(s.wbar_q95_mw)),
    };
    figures.push(DriftFigure {
        svg: drift_figure(&[wbar], &[None], x_label, "W̄ [mW]", ""),
        title: format!("Case {case}: W̄ (median and 5–95 % quantiles) of each stage against the test hours at its start"),
    });
    // the gap at each stage's start, then at the end of the test
    let with_end = |v: Vec<f64>, end: f64| v.into_iter().chain([end]).collect();
    let gap = Band {
        label: "gap median, 5–95 % band".into(),
        n: hours.iter().copied().chain([d.duration_h]).collect(),
        value: with_end(col(d, &|s| s.gap_q50_mm), d.end_gap_q50_mm),
        lo: with_end(col(d, &|s| s.gap_q05_mm), d.end_gap_q05_mm),
        hi: with_end(col(d, &|s| s.gap_q95_mm), d.end_gap_q95_mm),
    };
    figures.push(DriftFigure {
        svg: drift_figure(&[gap], &[None], "test hours [h]", "diametral gap g [mm]", ""),
        title: format!("Case {case}: the diametral gap (median and 5–95 % quantiles) against test hours, from the new specimens to the end of the test"),
    });
    if !names.is_empty() {
        let bands: Vec<Band> = names
            .iter()
            .map(|r| Band {
                label: figures::regime_label(r.as_str()),
                n: hours.clone(),
                value: col(d, &|s| 100.0 * share(s, *r)),
                lo: Vec::new(),
                hi: Vec::new(),
            })
            .collect();
        let keys: Vec<Option<&str>> = names.iter().map(|r| Some(r.as_str())).collect();
        figures.push(DriftFigure {
            svg: drift_figure(&bands, &keys, x_label, "samples in the regime [%]", ""),
            title: format!(
                "Case {case}: fraction of the successful samples in each type of motion, per stage"
            ),
        });
    }
    figures
}

/// The table of a drift's stages: its head and one row per stage.
fn drift_table(d: &DriftSummary, names: &[Regime]) -> (Vec<String>, Vec<Vec<String>>) {
    let mut head: Vec<String> = [
        "stage",
        "hours",
        "gap 5 / 50 / 95 % (mm)",
        "widening median (mm)",
        "W̄ 5 / 50 / 95 % (mW)",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    head.extend(
        names
            .iter()
            .map(|r| format!("{} (%)", figures::regime_label(r.as_str()))),
    );
    head.extend(
        ["other regime than at 0 h (%)", "failed", "verdict"]
            .iter()
            .map(|s| s.to_string()),
    );
    let rows = d
        .stage
        .iter()
        .map(|s| {
            let mut r = vec![
                s.stage.to_string(),
                format!("{} – {}", hours_text(s.start_h), hours_text(s.end_h)),
                format!(
                    "{} / {} / {}",
                    g(s.gap_q05_mm),
                    g(s.gap_q50_mm),
                    g(s.gap_q95_mm)
                ),
                g(s.growth_q50_mm),
                format!(
                    "{} / {} / {}",
                    g(opt(s.wbar_q05_mw)),
                    g(opt(s.wbar_q50_mw)),
                    g(opt(s.wbar_q95_mw))
                ),
            ];
            r.extend(names.iter().map(|n| format!("{:.0}", 100.0 * share(s, *n))));
            r.push(if s.stage == 0 {
                "–".into()
            } else {
                format!("{:.0}", 100.0 * s.changed_regime)
            });
            r.push(format!("{} of {}", s.failed, s.samples));
            r.push(s.verdict.words().to_string());
            r
        })
        .collect();
    (head, rows)
}

/// The sentence of a case's drift about its regime, or None when nothing changes: the
/// first stage where at least [`LEAVE_FRACTION`] of the samples are in another regime
/// than at the new-specimen gap ("leaves its single regime" when stage 0 was suitable).
pub fn regime_sentence(d: &DriftSummary) -> Option<String> {
    let first = d.stage.first()?;
    let s = d
        .stage
        .iter()
        .skip(1)
        .find(|s| s.changed_regime >= LEAVE_FRACTION)?;
    let pct = format!("{:.0} %", 100.0 * s.changed_regime);
    Some(if first.verdict == Verdict::Suitable {
        format!(
            "The test leaves its single regime after about {:.0} h in {pct} of the samples (stage {}, gaps widened by {:.3} mm at the median).",
            s.start_h, s.stage, s.growth_q50_mm
        )
    } else {
        format!(
            "After about {:.0} h, {pct} of the samples are in another regime than with the new specimens (stage {}, gaps widened by {:.3} mm at the median).",
            s.start_h, s.stage, s.growth_q50_mm
        )
    })
}

/// The sentence about the verdict over the stages, or None when it never changes.
pub fn verdict_sentence(d: &DriftSummary) -> Option<String> {
    let first = d.stage.first()?;
    let s = d.stage.iter().find(|s| s.verdict != first.verdict)?;
    Some(format!(
        "The verdict changes from {} with the new specimens to {} after about {:.0} h (stage {}).",
        first.verdict.words(),
        s.verdict.words(),
        s.start_h,
        s.stage
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stage(s: u32, changed: f64, verdict: Verdict) -> DriftStage {
        DriftStage {
            stage: s,
            start_h: 50.0 * s as f64,
            end_h: 50.0 * (s + 1) as f64,
            samples: 10,
            failed: 0,
            gap_q05_mm: 0.9,
            gap_q50_mm: 0.95,
            gap_q95_mm: 1.0,
            growth_q05_mm: 0.0,
            growth_q50_mm: 0.01 * s as f64,
            growth_q95_mm: 0.0,
            wbar_q05_mw: Some(1.0),
            wbar_q50_mw: Some(2.0),
            wbar_q95_mw: Some(3.0),
            regimes: Default::default(),
            changed_regime: changed,
            verdict,
        }
    }

    /// The sentences appear only when true, with the first stage past the threshold.
    #[test]
    fn sentences_only_when_true() {
        let mut d = DriftSummary {
            duration_h: 200.0,
            stages: 4,
            stage_h: 50.0,
            k: String::new(),
            scar: String::new(),
            stage: vec![
                stage(0, 0.0, Verdict::Suitable),
                stage(1, 0.05, Verdict::Suitable),
                stage(2, 0.3, Verdict::Suitable),
                stage(3, 0.5, Verdict::Unsuitable),
            ],
            end_gap_q05_mm: 1.0,
            end_gap_q50_mm: 1.0,
            end_gap_q95_mm: 1.0,
            samples_with_failures: 0,
        };
        let s = regime_sentence(&d).unwrap();
        assert!(
            s.starts_with(
                "The test leaves its single regime after about 100 h in 30 % of the samples"
            ),
            "{s}"
        );
        let v = verdict_sentence(&d).unwrap();
        assert!(
            v.contains("from suitable") && v.contains("after about 150 h"),
            "{v}"
        );
        for st in &mut d.stage {
            st.changed_regime = 0.05;
            st.verdict = Verdict::Suitable;
        }
        assert_eq!(regime_sentence(&d), None);
        assert_eq!(verdict_sentence(&d), None);
    }

    #[test]
    fn whole_hours_have_no_decimals_and_others_keep_theirs() {
        assert_eq!(hours_text(300.0), "300");
        assert_eq!(hours_text(75.0), "75");
        assert_eq!(hours_text(0.0), "0");
        assert_eq!(hours_text(37.5), "37.5");
        assert_eq!(hours_text(112.5), "112.5");
        assert_eq!(hours_text(f64::NAN), "–");
    }
}
