//! The wear drift's part of the report: per drifting case, W̄ quantiles, regime fractions
//! and gap quantiles against test hours, a table per stage and the sentences the numbers
//! support (from `cases[].drift` of summary.json, [`crate::runner::drift`]).

use super::*;
use crate::runner::drift::{DriftSummary, regime_sentence, verdict_sentence};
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
        .filter_map(|cs| {
            let d: DriftSummary = serde_json::from_value(cs.analysis.get("drift")?.clone()).ok()?;
            Some(drift_view(&cs.name, &d))
        })
        .collect()
}

fn drift_view(case: &str, d: &DriftSummary) -> DriftView {
    let hours: Vec<f64> = d.stage.iter().map(|s| s.start_h).collect();
    let col = |f: &dyn Fn(&crate::runner::drift::DriftStage) -> f64| -> Vec<f64> {
        d.stage.iter().map(f).collect()
    };
    let x_label = "test hours at the start of the stage [h]";
    let mut figures = Vec::new();
    let wbar = Band {
        label: "W̄ median, 5–95 % band".into(),
        n: hours.clone(),
        value: col(&|s| opt(s.wbar_q50_mw)),
        lo: col(&|s| opt(s.wbar_q05_mw)),
        hi: col(&|s| opt(s.wbar_q95_mw)),
    };
    figures.push(DriftFigure {
        svg: drift_figure(&[wbar], &[None], x_label, "W̄ [mW]", ""),
        title: format!("Case {case}: W̄ (median and 5–95 % quantiles) of each stage against the test hours at its start"),
    });
    let gap = Band {
        label: "gap median, 5–95 % band".into(),
        n: hours.iter().copied().chain([d.duration_h]).collect(),
        value: col(&|s| s.gap_q50_mm)
            .into_iter()
            .chain([d.end_gap_q50_mm])
            .collect(),
        lo: col(&|s| s.gap_q05_mm)
            .into_iter()
            .chain([d.end_gap_q05_mm])
            .collect(),
        hi: col(&|s| s.gap_q95_mm)
            .into_iter()
            .chain([d.end_gap_q95_mm])
            .collect(),
    };
    figures.push(DriftFigure {
        svg: drift_figure(&[gap], &[None], "test hours [h]", "diametral gap g [mm]", ""),
        title: format!("Case {case}: the diametral gap (median and 5–95 % quantiles) against test hours, from the new specimens to the end of the test"),
    });
    let names: Vec<String> = crate::analysis::REGIMES
        .iter()
        .filter(|r| {
            d.stage
                .iter()
                .any(|s| s.regimes.get(**r).is_some_and(|f| *f > 0.0))
        })
        .map(|r| r.to_string())
        .collect();
    if !names.is_empty() {
        let bands: Vec<Band> = names
            .iter()
            .map(|r| Band {
                label: figures::regime_label(r),
                n: hours.clone(),
                value: col(&|s| 100.0 * s.regimes.get(r).copied().unwrap_or(0.0)),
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
            .map(|r| format!("{} (%)", figures::regime_label(r))),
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
            r.extend(
                names
                    .iter()
                    .map(|n| format!("{:.0}", 100.0 * s.regimes.get(n).copied().unwrap_or(0.0))),
            );
            r.push(if s.stage == 0 {
                "–".into()
            } else {
                format!("{:.0}", 100.0 * s.changed_regime)
            });
            r.push(format!("{} of {}", s.failed, s.samples));
            r.push(crate::analysis::verdict::verdict_words(&s.verdict));
            r
        })
        .collect();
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
                first
                    .map(|s| crate::analysis::verdict::verdict_words(&s.verdict))
                    .unwrap_or_else(|| "no verdict".into())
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
        figures,
        head,
        rows,
        end,
    }
}

#[cfg(test)]
mod tests {
    use super::hours_text;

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
