//! `wearwork merge`: shards of one run into the folder an unsharded run would have written.

use super::csv::{CaseFile, csv_bytes, parse_rows};
use super::{
    Analysed, CaseIdentity, RunError, Summary, case_summary_analysed, io, scorecard, summary_json,
    write_atomic,
};
use std::fs;
use std::path::{Path, PathBuf};

fn read_json<T: serde::de::DeserializeOwned>(p: &Path, what: &str) -> Result<T, RunError> {
    let text = fs::read_to_string(p).map_err(io("cannot read", p))?;
    serde_json::from_str(&text)
        .map_err(|e| RunError::Input(format!("{}: not a wearwork {what}: {e}", p.display())))
}

/// Merge shard folders into `out`. Checks that the shards come from the same study, design
/// and overrides, and that every sample index appears exactly once.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<Summary, RunError> {
    if dirs.is_empty() {
        return Err(RunError::Input("merge: no shard folders given".into()));
    }
    let summaries: Vec<Summary> = dirs
        .iter()
        .map(|d| read_json::<Summary>(&d.join("summary.json"), "run summary"))
        .collect::<Result<_, _>>()?;
    let first = &summaries[0];
    for (d, s) in dirs.iter().zip(&summaries).skip(1) {
        let same = [
            ("study", &s.study, &first.study),
            ("study SHA-256", &s.study_sha256, &first.study_sha256),
            ("design", &s.design, &first.design),
        ];
        for (what, a, b) in same {
            if a != b {
                return Err(RunError::Input(format!(
                    "cannot merge {} with {}: the {what} differs (`{a}` vs `{b}`)",
                    d.display(),
                    dirs[0].display()
                )));
            }
        }
        if s.overrides != first.overrides {
            return Err(RunError::Input(format!(
                "cannot merge {} with {}: the --set overrides differ ({:?} vs {:?})",
                d.display(),
                dirs[0].display(),
                s.overrides,
                first.overrides
            )));
        }
        let names = |x: &Summary| x.cases.iter().map(|c| c.name.clone()).collect::<Vec<_>>();
        if names(s) != names(first) {
            return Err(RunError::Input(format!(
                "cannot merge {} with {}: they hold different cases ({:?} vs {:?})",
                d.display(),
                dirs[0].display(),
                names(s),
                names(first)
            )));
        }
    }
    fs::create_dir_all(out).map_err(io("cannot create output folder", out))?;
    let study_text = dirs[0].join("study.yaml");
    if study_text.exists() {
        let bytes = fs::read(&study_text).map_err(io("cannot read", &study_text))?;
        write_atomic(&out.join("study.yaml"), &bytes)?;
    }
    let mut cases = Vec::new();
    let mut analysed: Vec<Analysed> = Vec::new();
    for case in &first.cases {
        let mut id0: Option<CaseIdentity> = None;
        let mut rows = Vec::new();
        let mut owner: std::collections::HashMap<u64, &Path> = std::collections::HashMap::new();
        for d in dirs {
            let cdir = d.join(&case.name);
            let id: CaseIdentity = read_json(&cdir.join("run.json"), "run description")?;
            if let Some(i0) = &id0
                && let Some(m) = id.mismatch(i0)
            {
                return Err(RunError::Input(format!(
                    "cannot merge case `{}` of {} with {}: {m}",
                    case.name,
                    d.display(),
                    dirs[0].display()
                )));
            }
            let file = CaseFile::new(&cdir);
            let text = fs::read_to_string(file.csv()).map_err(io("cannot read", &file.csv()))?;
            for r in parse_rows(&text, &id, &file.csv())? {
                if let Some(other) = owner.insert(r.index, d) {
                    return Err(RunError::Input(format!(
                        "case `{}`: sample {} is in both {} and {}",
                        case.name,
                        r.index,
                        other.display(),
                        d.display()
                    )));
                }
                rows.push(r);
            }
            id0.get_or_insert(id);
        }
        let Some(mut id) = id0 else { continue };
        let missing: Vec<u64> = (0..id.samples).filter(|i| !owner.contains_key(i)).collect();
        if !missing.is_empty() {
            let shown: Vec<String> = missing.iter().take(10).map(|i| i.to_string()).collect();
            return Err(RunError::Input(format!(
                "case `{}`: {} of {} samples are missing (e.g. {}); is a shard absent or unfinished?",
                case.name,
                missing.len(),
                id.samples,
                shown.join(", ")
            )));
        }
        id.shard = None;
        let cdir = out.join(&case.name);
        fs::create_dir_all(&cdir).map_err(io("cannot create output folder", &cdir))?;
        let mut j = serde_json::to_string_pretty(&id).unwrap_or_default();
        j.push('\n');
        write_atomic(&cdir.join("run.json"), j.as_bytes())?;
        write_atomic(&cdir.join("samples.csv"), &csv_bytes(&id, &rows))?;
        rows.sort_by_key(|r| r.index);
        let (cs, an) = case_summary_analysed(&id, &rows);
        cases.push(cs);
        analysed.extend(an);
    }
    // the expectations of the study the shards ran (its copy in the merged folder)
    let loaded = fs::read_to_string(out.join("study.yaml"))
        .ok()
        .and_then(|text| crate::study::load_str(&text, "study.yaml").ok());
    let expect = loaded
        .as_ref()
        .map(|l| l.study.expect.clone())
        .unwrap_or_default();
    if let Some(l) = &loaded
        && l.study.model == crate::study::schema::Model::Rig
    {
        super::add_planning(&l.study, &analysed, &mut cases);
    }
    let summary = Summary {
        study: first.study.clone(),
        study_sha256: first.study_sha256.clone(),
        design: first.design.clone(),
        seed: first.seed,
        overrides: first.overrides.clone(),
        shard: None,
        cases,
        expectations: scorecard(&expect, &analysed),
    };
    write_atomic(&out.join("summary.json"), &summary_json(&summary))?;
    let prov = serde_json::json!({
        "program": "wearwork",
        "version": env!("CARGO_PKG_VERSION"),
        "merged_from": dirs.iter().map(|d| d.display().to_string()).collect::<Vec<_>>(),
    });
    write_atomic(
        &out.join("provenance.json"),
        (serde_json::to_string_pretty(&prov).unwrap_or_default() + "\n").as_bytes(),
    )?;
    Ok(summary)
}
