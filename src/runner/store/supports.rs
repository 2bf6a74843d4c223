//! The supports of a rig as the run's files name them: the wear specimen's name, every
//! support's name in column order, and which names can suffix a `samples.csv` column.
//!
//! A one-support rig has no per-support columns (its samples.csv is the historical one).
//! A rig with supports besides the wear specimen (`Params::others` non-empty) has, after
//! the historical columns, four per support — `wbar_mw_<name>`, `contact_fraction_<name>`,
//! `impacts_per_cycle_<name>`, `regime_<name>` — the **wear specimen first** (its values
//! repeat `wbar_mw`, `contact_fraction`, …), then the others in the study's order (the
//! order of `Params::others` and `Outputs::others`). The same order is used by
//! `simulate --json`'s `supports` array, `check`'s preview and the report.

use crate::dynamics::{Outputs, Regime};
use crate::study::ResolvedCase;
use crate::study::schema::Study;

/// The name of the wear specimen's support, the one place it is taken from: its
/// `supports[].name` in a study with a `supports:` list, `support` (the one-support
/// study's key) otherwise.
pub fn wear_specimen_name(study: &Study) -> String {
    match study.specimen_index() {
        Some(i) if study.support.is_none() => study.supports[i].name.clone(),
        _ => DEFAULT_NAME.to_string(),
    }
}

/// The wear specimen's name when the study does not give one.
pub const DEFAULT_NAME: &str = "support";

/// Every support's name in column order (the wear specimen first, then the others in the
/// study's order) for a rig with several supports; empty for a one-support rig and for
/// an analytic model.
pub fn support_names(rc: &ResolvedCase) -> Vec<String> {
    if rc.study.model.inputs().is_some() {
        return Vec::new();
    }
    let others = rc.nominal_params().others;
    if others.is_empty() {
        return Vec::new();
    }
    std::iter::once(wear_specimen_name(&rc.study))
        .chain(others.into_iter().map(|o| o.name))
        .collect()
}

/// The per-support column prefixes, in order: (prefix, unit, meaning). Each column is
/// `<prefix>_<support name>`.
pub const SUPPORT_COLUMNS: [(&str, &str, &str); 4] = [
    (
        "wbar_mw",
        "mW",
        "mean wear work rate W̄ at this support over the averaging window",
    ),
    (
        "contact_fraction",
        "1",
        "fraction of the averaging window in contact with this support",
    ),
    (
        "impacts_per_cycle",
        "1",
        "impacts (starts of contact) on this support per drive cycle",
    ),
    (
        "regime",
        "",
        "the motion regime at this support (the study's `regimes:` rules on its outputs)",
    ),
];

/// The four column names of the support `name`, in [`SUPPORT_COLUMNS`] order.
pub fn columns_of(name: &str) -> [String; 4] {
    SUPPORT_COLUMNS.map(|(p, _, _)| format!("{p}_{name}"))
}

/// Whether `name` can suffix a column: 1 to 64 ASCII letters, digits and `_`, starting
/// with a letter (no comma, quote, space or dot a CSV reader or a spreadsheet would take
/// apart).
pub fn valid_suffix(name: &str) -> bool {
    let mut c = name.chars();
    name.len() <= 64
        && c.next().is_some_and(|f| f.is_ascii_alphabetic())
        && c.all(|ch| ch.is_ascii_alphanumeric() || ch == '_')
}

/// Refuse a header wearwork could not read back: a support name that is not a valid
/// column suffix ([`valid_suffix`]), or two columns of one name (two supports of one
/// name, or a support's column equal to another column). Err: what, in words.
pub fn check_columns(names: &[String], columns: &[String]) -> Result<(), String> {
    if let Some(bad) = names.iter().find(|n| !valid_suffix(n)) {
        return Err(format!(
            "support name `{bad}` cannot suffix a samples.csv column: a support's name is 1 to 64 ASCII letters, digits and `_`, starting with a letter"
        ));
    }
    let mut seen = std::collections::HashSet::new();
    if let Some(dup) = columns.iter().find(|c| !seen.insert(c.as_str())) {
        return Err(format!(
            "two samples.csv columns would be named `{dup}` (two supports of one name, or a support's column equal to another column): give the supports other names"
        ));
    }
    Ok(())
}

/// The support names of a header written by [`super::csv::columns`] (a rig's): the
/// groups of four per-support columns between `regime` and `error`. None when the header
/// has none (a one-support rig or an analytic model) or they are not in that form.
pub fn names_in_header(columns: &[String]) -> Option<Vec<String>> {
    let end = columns.len().checked_sub(1)?; // `error`
    let regime = columns.iter().rposition(|c| c == "regime")?;
    let cells = &columns[regime + 1..end];
    if cells.is_empty() || !cells.len().is_multiple_of(4) {
        return None;
    }
    cells
        .chunks(4)
        .map(|g| {
            let name = g[0].strip_prefix("wbar_mw_")?;
            (columns_of(name).as_slice() == g).then(|| name.to_string())
        })
        .collect()
}

/// One support's cells of a row ([`SUPPORT_COLUMNS`]), in their columns'
/// units.
#[derive(Debug, Clone, PartialEq)]
pub struct SupportCells {
    /// W̄ at this support (mW).
    pub wbar_mw: f64,
    /// Fraction of the window in contact with it.
    pub contact_fraction: f64,
    /// Impacts on it per drive cycle.
    pub impacts_per_cycle: f64,
    /// The motion regime at it.
    pub regime: Regime,
}

impl SupportCells {
    /// The cells of one support's outputs (SI; W̄ converted here to mW).
    pub fn of(o: &Outputs) -> SupportCells {
        SupportCells {
            wbar_mw: o.wbar_w * super::units::MW.factor,
            contact_fraction: o.contact_fraction,
            impacts_per_cycle: o.impacts_per_cycle,
            regime: o.regime,
        }
    }

    /// Its three numbers in column order.
    pub(super) fn numbers(&self) -> [f64; 3] {
        [self.wbar_mw, self.contact_fraction, self.impacts_per_cycle]
    }
}

/// The names of the numeric per-support columns, as [`super::range::out_of_range`] knows
/// them.
pub(super) const SUPPORT_NUMBERS: [&str; 3] = ["wbar_mw", "contact_fraction", "impacts_per_cycle"];

/// What is wrong with one support's cells, if anything: a W̄ below 0 or beyond the
/// largest a sample may have, a contact fraction outside [0, 1], a negative count
/// ([`super::range`], the rules of the wear specimen's columns). The message starts with
/// the column's prefix.
pub(super) fn support_fault(c: &SupportCells) -> Option<String> {
    if c.wbar_mw < 0.0 {
        return Some(format!(
            "wbar_mw `{}` is negative (a wear work rate is at least 0)",
            crate::study::error::number(c.wbar_mw)
        ));
    }
    if let Some((name, x)) = SUPPORT_NUMBERS
        .iter()
        .zip(c.numbers())
        .find(|(_, x)| !x.is_finite())
    {
        return Some(format!("{name} `{x}` is not a finite number"));
    }
    super::range::out_of_range(&SUPPORT_NUMBERS, &c.numbers()).map(|(_, what)| what)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_name_suffixes_a_column_only_in_plain_ascii() {
        for ok in ["guide", "specimen", "AVB_2", "s1"] {
            assert!(valid_suffix(ok), "{ok}");
        }
        for bad in ["", "2nd", "a,b", "a b", "a.b", "é", "a\"", &"x".repeat(65)] {
            assert!(!valid_suffix(bad), "{bad}");
        }
    }

    #[test]
    fn two_supports_of_one_name_are_refused() {
        let names = vec!["guide".to_string(), "guide".to_string()];
        let cols: Vec<String> = names.iter().flat_map(|n| columns_of(n)).collect();
        let e = check_columns(&names, &cols).unwrap_err();
        assert!(e.contains("`wbar_mw_guide`"), "{e}");
        let e = check_columns(&["a,b".to_string()], &[]).unwrap_err();
        assert!(e.contains("`a,b`"), "{e}");
        let names = vec!["guide".to_string(), "specimen".to_string()];
        let cols: Vec<String> = names.iter().flat_map(|n| columns_of(n)).collect();
        assert_eq!(check_columns(&names, &cols), Ok(()));
    }

    #[test]
    fn the_names_are_read_back_from_a_header() {
        let mut h: Vec<String> = ["index", "g_mm", "e_mm", "wbar_mw", "regime"]
            .map(String::from)
            .to_vec();
        let tail = |h: &[String]| [h, &["error".to_string()]].concat();
        assert_eq!(names_in_header(&tail(&h)), None);
        h.extend(columns_of("support"));
        h.extend(columns_of("guide_2"));
        assert_eq!(
            names_in_header(&tail(&h)),
            Some(vec!["support".to_string(), "guide_2".to_string()])
        );
        h.pop();
        assert_eq!(names_in_header(&tail(&h)), None, "a group cut short");
    }
}
