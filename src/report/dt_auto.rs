//! The section "Time step chosen automatically" of a `time.dt: auto` study's report: the
//! pilot's evidence (`time.dt_chosen` of the study as run) as a table, the rule and its
//! tolerance in words ([`crate::runner::dtauto`]'s).

use crate::runner::dtauto::{chosen_words, rule_words, shift_text};
use crate::study::schema::DtChosen;
use serde::Serialize;

/// What the template shows.
#[derive(Debug, Clone, Serialize)]
pub(super) struct DtAutoView {
    /// The rule and its tolerance.
    pub(super) rule: String,
    /// The step chosen and why no larger one.
    pub(super) chosen: String,
    /// One row per candidate and case.
    pub(super) rows: Vec<DtAutoRow>,
}

/// One candidate of one case.
#[derive(Debug, Clone, Serialize)]
pub(super) struct DtAutoRow {
    pub(super) dt: String,
    pub(super) case: String,
    pub(super) verdict: String,
    pub(super) mean: String,
    pub(super) shift: String,
    pub(super) failed: usize,
    pub(super) pass: &'static str,
    pub(super) chosen: bool,
}

/// The section of a study whose step a pilot chose (None otherwise).
pub(super) fn view(c: Option<&DtChosen>) -> Option<DtAutoView> {
    let c = c?;
    let rows = c
        .ladder
        .iter()
        .enumerate()
        .flat_map(|(i, r)| {
            r.cases.iter().map(move |k| DtAutoRow {
                dt: format!("{:.3e}", r.dt),
                case: k.case.clone(),
                verdict: k.verdict.clone(),
                mean: format!("{:.3}", k.mean_mw),
                shift: shift_text(k, i == 0),
                failed: k.failed,
                pass: if k.pass { "agrees" } else { "does not agree" },
                chosen: r.dt.to_bits() == c.dt.to_bits(),
            })
        })
        .collect();
    Some(DtAutoView {
        rule: rule_words(c),
        chosen: chosen_words(c),
        rows,
    })
}
