//! summary.json against its samples (finding 9 of the review of issue 28): the summary a
//! folder holds is what the samples give, key by key. `from_saved` (every `report`,
//! `sign`, `verify`, `regress`, `compare` of a folder) analyses each reported case again
//! from its `samples.csv`; a saved case summary whose value differs from the one
//! computed again is refused (exit code 2), naming the key, so a forged verdict or mean
//! is never signed nor shown beside a report that says otherwise.
//!
//! Keys are compared where both summaries have them (a summary of an older format may
//! lack a newer key; a key a forger removes is not shown anywhere, the report being made
//! from the samples). Numbers compare as numbers (`1` and `1.0` are one value), exactly:
//! the analysis is deterministic, so the same samples give the same bits.

use super::store::{CaseSummary, StoreError};
use serde_json::Value;
use std::path::Path;

/// The first difference of `saved` from `again`: its key path (`verdict`,
/// `wbar_mw.mean`, `modes[1].x`), the saved value and the value computed again.
pub fn first_difference(
    saved: &Value,
    again: &Value,
    at: &str,
) -> Option<(String, String, String)> {
    let show = |v: &Value| {
        let t = v.to_string();
        if t.chars().count() > 80 {
            format!("{}…", t.chars().take(80).collect::<String>())
        } else {
            t
        }
    };
    let differ = || Some((at.to_string(), show(saved), show(again)));
    match (saved, again) {
        (Value::Object(a), Value::Object(b)) => a.iter().find_map(|(k, va)| {
            let vb = b.get(k)?;
            let path = if at.is_empty() {
                k.clone()
            } else {
                format!("{at}.{k}")
            };
            first_difference(va, vb, &path)
        }),
        (Value::Array(a), Value::Array(b)) => {
            if a.len() != b.len() {
                return Some((
                    format!("{at} (its length)"),
                    a.len().to_string(),
                    b.len().to_string(),
                ));
            }
            a.iter()
                .zip(b)
                .enumerate()
                .find_map(|(i, (va, vb))| first_difference(va, vb, &format!("{at}[{i}]")))
        }
        (Value::Number(a), Value::Number(b)) => {
            if a.as_f64() == b.as_f64() {
                None
            } else {
                differ()
            }
        }
        (a, b) if a == b => None,
        _ => differ(),
    }
}

/// Refuse (exit code 2) a saved case summary of `path` (summary.json) that is not what
/// its samples give (`again`, computed from them now).
pub fn check_case(path: &Path, saved: &CaseSummary, again: &CaseSummary) -> Result<(), StoreError> {
    let value = |c: &CaseSummary| serde_json::to_value(c).unwrap_or(Value::Null);
    let Some((key, was, is)) = first_difference(&value(saved), &value(again), "") else {
        return Ok(());
    };
    Err(StoreError::NotOurs {
        path: path.display().to_string(),
        what: format!("case `{}` is not what its samples give", again.name),
        detail: format!(
            "its `{key}` is {was}, the samples in {}/samples.csv give {is}; summary.json was edited (or written by another build of wearwork): run the study again into a new --out folder",
            again.name
        ),
    })
}

/// Refuse (exit code 2) a case's run.json whose analysis settings are not those of the
/// study as run (`settings`, the case resolved from the folder's study.yaml): a run.json
/// edited (finding 7 of the review of issue 28: a bootstrap of 4 000 000 000 resamples).
/// The Limits are checked when the run.json is read ([`super::store::read::check_identity`]).
pub fn check_settings(
    dir: &Path,
    id: &super::store::CaseIdentity,
    settings: &crate::analysis::AnalysisSettings,
) -> Result<(), StoreError> {
    if id.analysis == *settings {
        return Ok(());
    }
    let value =
        |a: &crate::analysis::AnalysisSettings| serde_json::to_value(a).unwrap_or(Value::Null);
    let (key, was, is) = first_difference(&value(&id.analysis), &value(settings), "")
        .unwrap_or_else(|| ("analysis".into(), "?".into(), "?".into()));
    Err(StoreError::NotOurs {
        path: dir.join(&id.case).join("run.json").display().to_string(),
        what: "analysis settings that are not the study's as run".into(),
        detail: format!(
            "its `analysis.{key}` is {was}, the study as run (study.yaml) has {is}; a run.json holds the settings its samples were run with (was it edited?): run the study again into a new --out folder"
        ),
    })
}

/// A saved case summary written by another build replaced by this build's (`again`,
/// computed from the same samples): the statistics and the verdict are this build's; the
/// parts computed after the statistics (the measured test's position, the wear forecast,
/// the drift stages) are kept from the folder.
pub fn take_recomputed(saved: &mut CaseSummary, again: CaseSummary) {
    let measured = saved.measured.take();
    let wear_forecast = saved.wear_forecast.take();
    let drift = saved.drift.take();
    // the repeats' share is computed after the statistics (the ANOVA's with them)
    let realisation_share = again
        .realisation_share
        .clone()
        .or(saved.realisation_share.take());
    *saved = CaseSummary {
        measured,
        wear_forecast,
        drift,
        realisation_share,
        ..again
    };
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn the_first_differing_key_is_named() {
        let a = json!({"verdict": "suitable", "wbar_mw": {"mean": 5.0, "max": 9}, "modes": [1, 2]});
        let b = json!({"verdict": "inconclusive", "wbar_mw": {"mean": 7.5, "max": 9.0}, "modes": [1, 2], "new": 1});
        assert_eq!(
            first_difference(&a, &b, ""),
            Some((
                "verdict".into(),
                "\"suitable\"".into(),
                "\"inconclusive\"".into()
            ))
        );
        let a = json!({"wbar_mw": {"mean": 5.0, "max": 9}, "modes": [1, 2]});
        assert_eq!(first_difference(&a, &b, "").unwrap().0, "wbar_mw.mean");
        let a = json!({"wbar_mw": {"mean": 7.5, "max": 9}, "modes": [1, 3]});
        assert_eq!(first_difference(&a, &b, "").unwrap().0, "modes[1]");
        let a = json!({"wbar_mw": {"mean": 7.5, "max": 9}, "modes": [1, 2]});
        assert_eq!(first_difference(&a, &b, ""), None);
    }
}
