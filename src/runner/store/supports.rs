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
