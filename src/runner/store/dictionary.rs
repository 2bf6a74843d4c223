//! `columns.json`: the data dictionary beside the data. DIR/columns.json gives the name,
//! unit and meaning of every column of every case's samples.csv and of every key of
//! summary.json (nested keys as dotted paths, `[]` after an array: each of its
//! elements); DIR/<case>/columns.json gives the case's samples.csv columns. Both are
//! generated here, from one table, for the run that was made (its variables, its model,
//! its sweeps): nothing is written by hand per run. An array's key ends with `[]`
//! (`cases[]`, `cases[].histogram.edges[]`); an object's own key is listed as well as
//! its members' (`cases[].wbar_mw`, `cases[].wbar_mw.median`).
//!
//! The analytic test models (Ishigami, Sobol's G) have no rig: their samples.csv holds
//! the index, the (dimensionless) inputs, the value `y` and the error column only, and
//! their summary's response statistics are in the unit of `y` (dimensionless).

use super::csv::{E_COLUMN, OUTPUT_COLUMNS, Y_COLUMN};
use super::units::{AS_DECLARED, input_column, variable_column};
use super::{CaseIdentity, FORMAT, StoreError, Summary, json_bytes, write_atomic};
mod summary;

pub use summary::summary_keys;

use serde::Serialize;
use std::path::Path;

/// The units convention in words (columns.json's `units`).
pub const CONVENTION: &str = "every output (samples.csv, summary.json, the report) uses one table of units: W̄ in mW, lengths in mm, angles in ° (names ending _deg), frequencies in Hz, forces in N, times in s, speeds in m/s, masses in kg, stiffnesses in N/m; a dimensionless value as it is (unit 1); a name ends with its unit (g_mm, f_hz, wbar_mw). The study file (study.yaml) stays in SI, as its schema says";

/// One column of a CSV, or one key of a JSON file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Entry {
    /// The column's name, or the key's dotted path (`cases[].wbar_mw.median`).
    pub name: String,
    /// Its unit (`mm`, `1` for a dimensionless number, empty for text or a group).
    pub unit: String,
    /// What it is, in words.
    pub meaning: String,
}

fn entry(name: impl Into<String>, unit: impl Into<String>, meaning: impl Into<String>) -> Entry {
    Entry {
        name: name.into(),
        unit: unit.into(),
        meaning: meaning.into(),
    }
}

/// The columns of one case's samples.csv, in order.
pub fn csv_columns(id: &CaseIdentity) -> Vec<Entry> {
    let rig = id.model.is_wear_rate();
    let mut out = vec![entry(
        "index",
        "",
        "sample index in the run (0-based); the design's point and so the inputs are a function of it and the seed",
    )];
    let runs = super::runs::extra(id);
    if runs > 0 {
        out.push(entry(
            "set",
            "",
            format!(
                "the parameter set of this run (0-based, index / {R}): the {R} runs of a set have the same inputs, the design's point `set`",
                R = id.r()
            ),
        ));
        out.push(entry(
            "realisation",
            "",
            format!(
                "the random force's realisation of this run (index % {}): the force of a set's runs differs, nothing else",
                id.r()
            ),
        ));
    }
    for (j, v) in id.variables.iter().enumerate() {
        let c = match id.names.iter().find(|(n, _)| n == v) {
            Some((_, path)) => input_column(v, path, !rig),
            None => variable_column(v, !rig),
        };
        let name = id
            .columns
            .get(1 + runs + j)
            .cloned()
            .unwrap_or(c.column.clone());
        let (unit, how) = if name != c.column || c.unit == AS_DECLARED {
            (
                AS_DECLARED.to_string(),
                " (a study path without a known unit: its value as the study declares it)"
                    .to_string(),
            )
        } else if c.factor != 1.0 {
            (
                c.unit.to_string(),
                format!(
                    " (the study gives it in SI; here × {} to {})",
                    c.factor, c.unit
                ),
            )
        } else {
            (c.unit.to_string(), String::new())
        };
        let what = if rig {
            format!("random variable `{v}` (study path {}){how}", c.path)
        } else {
            format!("input `{v}` of the analytic test model (dimensionless)")
        };
        out.push(entry(name, unit, format!("{what}: this sample's value")));
    }
    if rig {
        out.push(entry(
            E_COLUMN,
            "mm",
            "eccentricity e = sqrt(x² + y²) of the support centre's offset (x, y); empty for a failed sample",
        ));
        for (name, unit, meaning) in OUTPUT_COLUMNS {
            out.push(entry(
                name,
                unit,
                format!("{meaning}; empty for a failed sample"),
            ));
        }
        // (a file written before the standard error's column has none)
        if id.columns.iter().any(|c| c == super::csv::SE_COLUMN.0) {
            let (name, unit, meaning) = super::csv::SE_COLUMN;
            out.push(entry(
                name,
                unit,
                format!("{meaning}; empty for a failed sample"),
            ));
        }
        out.push(entry(
            "regime",
            "",
            format!(
                "the motion regime of the sample (one of {}); empty for a failed sample",
                crate::dynamics::Regime::NAMES.join(", ")
            ),
        ));
        let names = super::supports::names_in_header(&id.columns).unwrap_or_default();
        for (j, support) in names.iter().enumerate() {
            let which = if j == 0 {
                format!("the wear specimen `{support}` (the same values as the columns above)")
            } else {
                format!("support `{support}`")
            };
            for ((_, unit, meaning), name) in super::supports::SUPPORT_COLUMNS
                .iter()
                .zip(super::supports::columns_of(support))
            {
                out.push(entry(
                    name,
                    *unit,
                    format!("{meaning}: {which}; empty for a failed sample"),
                ));
            }
        }
    } else {
        out.push(entry(
            Y_COLUMN,
            "1",
            "the analytic test model's value at the inputs (the response the analysis reads; the rig's columns e, outputs and regime do not exist for it); empty for a failed sample",
        ));
    }
    out.push(entry(
        "error",
        "",
        "why the sample failed, quoted; empty for a successful sample",
    ));
    out
}

#[derive(Serialize)]
struct CaseGroup {
    cases: Vec<String>,
    columns: Vec<Entry>,
}

#[derive(Serialize)]
struct RunDictionary<'a> {
    format: u32,
    units: &'a str,
    #[serde(rename = "samples.csv")]
    samples_csv: Vec<CaseGroup>,
    #[serde(rename = "summary.json")]
    summary_json: Vec<Entry>,
}

#[derive(Serialize)]
struct CaseDictionary<'a> {
    format: u32,
    units: &'a str,
    case: &'a str,
    #[serde(rename = "samples.csv")]
    samples_csv: Vec<Entry>,
    /// A random-drive case of one realisation per set: its repeated sets' file.
    #[serde(rename = "repeats.csv", skip_serializing_if = "Option::is_none")]
    repeats_csv: Option<Vec<Entry>>,
}

/// The columns of a case's repeats.csv (`crate::runner::repeats`): samples.csv's, with
/// the realisation of the repeat after the index.
pub fn repeats_columns(id: &CaseIdentity) -> Vec<Entry> {
    let mut cols = csv_columns(id);
    cols.insert(
        1.min(cols.len()),
        entry(
            "realisation",
            "",
            "the random force's realisation of this repeat (always 1): the parameter set `index` of samples.csv run once more with another realisation of the force, everything else the same; the pairs give the share of W̄'s variance that comes from the force's realisation",
        ),
    );
    cols
}

/// DIR/columns.json: the columns of the cases' samples.csv (cases with the same columns
/// grouped) and the keys of summary.json.
pub fn run_json(summary: &Summary, ids: &[&CaseIdentity]) -> Result<Vec<u8>, StoreError> {
    let mut groups: Vec<CaseGroup> = Vec::new();
    for id in ids {
        let cols = csv_columns(id);
        match groups.iter_mut().find(|g| g.columns == cols) {
            Some(g) => g.cases.push(id.case.clone()),
            None => groups.push(CaseGroup {
                cases: vec![id.case.clone()],
                columns: cols,
            }),
        }
    }
    json_bytes(
        "columns.json",
        &RunDictionary {
            format: FORMAT,
            units: CONVENTION,
            samples_csv: groups,
            summary_json: summary_keys(summary, ids),
        },
    )
}

/// DIR/<case>/columns.json: the case's samples.csv columns, and its repeats.csv's when it
/// has one (`repeats`).
pub fn case_json(id: &CaseIdentity, repeats: bool) -> Result<Vec<u8>, StoreError> {
    json_bytes(
        "columns.json",
        &CaseDictionary {
            format: FORMAT,
            units: CONVENTION,
            case: &id.case,
            samples_csv: csv_columns(id),
            repeats_csv: repeats.then(|| repeats_columns(id)),
        },
    )
}

/// Write summary.json and the dictionaries beside the data: DIR/columns.json and each
/// case's DIR/<case>/columns.json (with its repeats.csv's columns for the cases named in
/// `repeats`).
pub fn write(
    out: &Path,
    summary: &Summary,
    ids: &[&CaseIdentity],
    repeats: &[String],
) -> Result<(), StoreError> {
    let path = out.join("summary.json");
    let bytes = summary.json(&path)?;
    write_atomic(&path, &bytes)?;
    for id in ids {
        let with = repeats.contains(&id.case);
        write_atomic(
            &out.join(&id.case).join("columns.json"),
            &case_json(id, with)?,
        )?;
    }
    write_atomic(&out.join("columns.json"), &run_json(summary, ids)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every column of a header with per-support columns has its entry, in order, the
    /// support named in its meaning.
    #[test]
    fn each_supports_columns_are_in_the_dictionary() {
        let mut columns = vec!["index".to_string(), "g_mm".into(), E_COLUMN.into()];
        columns.extend(super::super::csv::OUTPUTS.iter().map(|s| s.to_string()));
        columns.push(super::super::csv::SE_COLUMN.0.into());
        columns.push("regime".into());
        for n in ["support", "guide"] {
            columns.extend(super::super::supports::columns_of(n));
        }
        columns.push("error".into());
        let id = CaseIdentity {
            format: FORMAT,
            study: "s".into(),
            study_sha256: "0".into(),
            case: "c".into(),
            design: crate::sampling::Design::Mc,
            seed: 0,
            samples: 1,
            overrides: vec![],
            columns: columns.clone(),
            variables: vec!["g".into()],
            names: Vec::new(),
            inputs: Vec::new(),
            shard: None,
            analysis: Default::default(),
            model: super::super::ModelKind::Rig,
            realisations: 1,
        };
        let entries = csv_columns(&id);
        let names: Vec<&str> = entries.iter().map(|e| e.name.as_str()).collect();
        assert_eq!(
            names,
            columns.iter().map(String::as_str).collect::<Vec<_>>()
        );
        let guide = entries.iter().find(|e| e.name == "wbar_mw_guide").unwrap();
        assert_eq!(guide.unit, "mW");
        assert!(
            guide.meaning.contains("support `guide`"),
            "{}",
            guide.meaning
        );
    }
}
