//! The scorecard's part of the report: the study's expectations against this run.

use super::*;

pub(super) fn score_view(sc: &crate::analysis::expect::Scorecard) -> ScoreView {
    use crate::analysis::expect::Status;
    ScoreView {
        summary: sc.summary_line(),
        gate: sc.gate,
        resamples: sc.resamples,
        fragile: sc.fragile,
        rows: sc
            .outcomes
            .iter()
            .map(|o| ScoreRow {
                id: o.id.clone(),
                case: o.case.clone(),
                published: o.published.clone(),
                source: o.source.clone(),
                measure: o.measure.clone(),
                reproduced: o.reproduced.clone(),
                detail: o.detail.clone(),
                band: o.band.clone(),
                class: match o.status {
                    Status::Pass => "pass",
                    Status::Fail => "fail",
                    Status::Fragile => "fragile",
                    Status::KnownFailure => "known",
                    Status::UnexpectedPass => "unexpected",
                    Status::NotEvaluated => "none",
                }
                .into(),
                label: o.status.label().into(),
                known_failure: o.known_failure.clone().unwrap_or_default(),
                confidence: o.confidence.clone(),
            })
            .collect(),
    }
}
