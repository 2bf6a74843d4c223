//! The run cells of a case with several force realisations per parameter set
//! (`drive.random.realisations: R > 1`): samples.csv then has `set` and `realisation`
//! after `index` (run s is parameter set s / R, realisation s % R; docs/RUN-FOLDER.md).
//! A case with one realisation per set has neither (its file as before). The cells are
//! added to a row's line here and checked and taken off here when a file is read, so
//! the rest of the row's layout ([`super::csv::Layout`]) is the same for every R.

use super::CaseIdentity;

/// The two columns after `index` when R > 1.
pub const RUN_COLUMNS: [&str; 2] = ["set", "realisation"];

/// Columns the run cells add to a case's header: 2 when R > 1, else 0.
pub fn extra(id: &CaseIdentity) -> usize {
    if id.r() > 1 { RUN_COLUMNS.len() } else { 0 }
}

/// The header's run columns for `r` realisations per set (none for 1).
pub fn columns(r: u64) -> Vec<String> {
    if r > 1 {
        RUN_COLUMNS.iter().map(|s| s.to_string()).collect()
    } else {
        Vec::new()
    }
}

/// Run `index`'s line (`index,…`) with its run cells (set, realisation) after the index
/// when R > 1.
pub fn with_run(line: &mut String, index: u64, id: &CaseIdentity) {
    if id.r() > 1 {
        let (set, real) = id.run_of(index);
        let rest = line
            .split_once(',')
            .map_or(String::new(), |(_, rest)| rest.to_string());
        *line = format!("{index},{set},{real},{rest}");
    }
}

/// A saved line without its run cells (the line itself when R = 1), after checking them
/// against its index: Err(field, what) at the field at fault.
pub fn strip(line: &str, id: &CaseIdentity) -> Result<String, (usize, String)> {
    if id.r() == 1 {
        return Ok(line.to_string());
    }
    let mut parts = line.splitn(4, ',');
    let (Some(index), Some(set), Some(real), Some(rest)) =
        (parts.next(), parts.next(), parts.next(), parts.next())
    else {
        // too few fields: the ordinary parse says how many
        return Ok(line.to_string());
    };
    if let Ok(i) = index.parse::<u64>() {
        let (s, r) = id.run_of(i);
        for (k, (cell, want, what)) in [(set, s, "set"), (real, r, "realisation")]
            .into_iter()
            .enumerate()
        {
            if cell.parse::<u64>().ok() != Some(want) {
                return Err((
                    1 + k,
                    format!(
                        "{what} `{cell}` is not run {i}'s ({want}: run s is set s / {R}, realisation s % {R})",
                        R = id.r()
                    ),
                ));
            }
        }
    }
    Ok(format!("{index},{rest}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A row's run cells are added after its index and read back checked: a cell that
    /// is not the index's set or realisation is refused at its field; R = 1 adds none.
    #[test]
    fn run_cells_are_added_and_checked() {
        let id = |r: u64| CaseIdentity {
            format: super::super::FORMAT,
            study: "s".into(),
            study_sha256: "0".into(),
            case: "c".into(),
            design: crate::sampling::Design::Mc,
            seed: 0,
            samples: 6 * r,
            overrides: vec![],
            columns: vec!["index".into(), "x".into(), "y".into(), "error".into()],
            variables: vec!["x".into()],
            names: Vec::new(),
            inputs: Vec::new(),
            shard: None,
            analysis: Default::default(),
            model: super::super::ModelKind::Ishigami,
            realisations: r,
        };
        let line = "5,0.5,2,".to_string();
        let mut one = line.clone();
        with_run(&mut one, 5, &id(1));
        assert_eq!(one, line);
        let mut two = line.clone();
        with_run(&mut two, 5, &id(2));
        assert_eq!(two, "5,2,1,0.5,2,");
        assert_eq!(strip(&two, &id(2)).unwrap(), line);
        let bad = two.replacen("5,2,1,", "5,1,1,", 1);
        assert_eq!(strip(&bad, &id(2)).unwrap_err().0, 1);
        let bad = two.replacen("5,2,1,", "5,2,0,", 1);
        assert_eq!(strip(&bad, &id(2)).unwrap_err().0, 2);
        assert_eq!(id(3).run_of(7), (2, 1));
        assert_eq!(extra(&id(1)) + extra(&id(2)), 2);
    }
}
