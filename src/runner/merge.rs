//! `wearwork merge`: shards of one run into the folder an unsharded run would have written.

use super::RunError;
use super::result::{RunResult, case_result, has_section, study_basis};
use super::store::csv::{CaseFile, csv_bytes, parse_rows};
use super::store::{
    self, CaseIdentity, ModelKind, Provenance, RunLock, Summary, io, read_json, write_atomic,
};
use super::summary::{Analysed, add_planning, analyse_case, scorecard};
use std::fs;
use std::path::{Path, PathBuf};

/// Merge shard folders into `out`. Checks that the shards come from the same study, design
/// and overrides, and that every sample index appears exactly once. The merged cases are
/// analysed once and returned for the report, as [`super::run`] does.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<RunResult, RunError> {
    if dirs.is_empty() {
        return Err(RunError::Merge("merge: no shard folders given".into()));
    }
    let summaries: Vec<Summary> = dirs
        .iter()
        .map(|d| read_json::<Summary>(&d.join("summary.json"), "not a wearwork run summary"))
        .collect::<Result<_, _>>()?;
    for (d, s) in dirs.iter().zip(&summaries) {
        store::check_format(s.format, &d.join("summary.json"))?;
    }
    let first = &summaries[0];
    for (d, s) in dirs.iter().zip(&summaries).skip(1) {
        let same = [
            ("study", &s.study, &first.study),
            ("study SHA-256", &s.study_sha256, &first.study_sha256),
            (
                "SHA-256 of the study as run",
                &s.study_as_run_sha256,
                &first.study_as_run_sha256,
            ),
            ("design", &s.design, &first.design),
        ];
        for (what, a, b) in same {
            if a != b {
                return Err(RunError::Merge(format!(
                    "cannot merge {} with {}: the {what} differs (`{a}` vs `{b}`)",
                    d.display(),
                    dirs[0].display()
                )));
            }
        }
        if s.overrides != first.overrides {
            return Err(RunError::Merge(format!(
                "cannot merge {} with {}: the --set overrides differ ({:?} vs {:?})",
                d.display(),
                dirs[0].display(),
                s.overrides,
                first.overrides
            )));
        }
        let names = |x: &Summary| x.cases.iter().map(|c| c.name.clone()).collect::<Vec<_>>();
        if names(s) != names(first) {
            return Err(RunError::Merge(format!(
                "cannot merge {} with {}: they hold different cases ({:?} vs {:?})",
                d.display(),
                dirs[0].display(),
                names(s),
                names(first)
            )));
        }
    }
    // never over another study's run (a typo in --out)
    let existing = out.join("summary.json");
    if existing.exists() {
        let saved: Summary = read_json(&existing, "not a wearwork run summary")?;
        if saved.study != first.study || saved.study_sha256 != first.study_sha256 {
            return Err(RunError::Occupied(format!(
                "{} holds a run of another study (`{}`; the shards are of `{}`); choose another --out, or delete that folder to replace it",
                out.display(),
                saved.study,
                first.study
            )));
        }
    }
    fs::create_dir_all(out).map_err(io("cannot create output folder", out))?;
    let _lock = RunLock::acquire(out)?;
    store::remove_stale_temporaries(out)?;
    for name in [store::STUDY_AS_RUN, store::STUDY_ORIGINAL] {
        let study_text = dirs[0].join(name);
        if study_text.exists() {
            let bytes = fs::read(&study_text).map_err(io("cannot read", &study_text))?;
            write_atomic(&out.join(name), &bytes)?;
        }
    }
    let mut cases = Vec::new();
    let mut analysed: Vec<Analysed> = Vec::new();
    let mut ids: Vec<CaseIdentity> = Vec::new();
    for case in &first.cases {
        let mut id0: Option<CaseIdentity> = None;
        let mut rows = Vec::new();
        let mut owner: std::collections::HashMap<u64, &Path> = std::collections::HashMap::new();
        for d in dirs {
            let cdir = d.join(&case.name);
            let id: CaseIdentity =
                read_json(&cdir.join("run.json"), "not a wearwork run description")?;
            store::check_format(id.format, &cdir.join("run.json"))?;
            if let Some(i0) = &id0
                && let Some(m) = id.mismatch(i0)
            {
                return Err(RunError::Merge(format!(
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
                    return Err(RunError::Merge(format!(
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
            return Err(RunError::Merge(format!(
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
        store::remove_stale_temporaries(&cdir)?;
        write_atomic(&cdir.join("run.json"), &id.json()?)?;
        write_atomic(&cdir.join("samples.csv"), &csv_bytes(&id, &rows))?;
        rows.sort_by_key(|r| r.index);
        for r in &mut rows {
            r.line = String::new();
        }
        let (cs, an) = analyse_case(&id, &rows);
        cases.push(cs);
        analysed.extend(an);
        ids.push(id);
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
        && ModelKind::of(&l.study.model).is_wear_rate()
    {
        add_planning(&l.study, &analysed, &mut cases);
    }
    let sweeps = loaded
        .as_ref()
        .map(|l| super::summary::sweeps(&l.study, &cases))
        .unwrap_or_default();
    let summary = Summary {
        format: store::FORMAT,
        study: first.study.clone(),
        study_sha256: first.study_sha256.clone(),
        study_as_run_sha256: first.study_as_run_sha256.clone(),
        design: first.design.clone(),
        seed: first.seed,
        overrides: first.overrides.clone(),
        shard: None,
        cases,
        expectations: scorecard(&expect, &analysed),
        sweeps,
    };
    store::dictionary::write(out, &summary, &ids.iter().collect::<Vec<_>>())?;
    let shards = dirs
        .iter()
        .map(|d| store::ShardProvenance {
            dir: d.display().to_string(),
            invocations: read_json::<Provenance>(&d.join("provenance.json"), "provenance")
                .map(|p| p.all_invocations())
                .unwrap_or_default(),
        })
        .collect();
    let provenance = Provenance {
        merged_from: Some(dirs.iter().map(|d| d.display().to_string()).collect()),
        shards,
        program: "wearwork".into(),
        version: env!("CARGO_PKG_VERSION").into(),
        ..Default::default()
    };
    write_atomic(&out.join("provenance.json"), &provenance.json()?)?;
    // the report's parts: the cases resolved with the run's overrides, their
    // representatives' motions, the study's modal basis
    let Some(loaded) = loaded else {
        return Err(RunError::Merge(format!(
            "{} has no readable study.yaml (the shards' study as run): nothing to report",
            dirs[0].display()
        )));
    };
    let mut results = Vec::new();
    for (id, a) in ids.into_iter().zip(analysed) {
        if has_section(&loaded, &id.case) {
            // the study as run has the overrides applied already
            let rc = loaded.case(&id.case, &[])?;
            results.push(case_result(rc, id, a));
        }
    }
    let basis = study_basis(&loaded)?;
    let template = {
        let t = dirs[0].join("templates").join("report.html");
        match fs::read(&t) {
            Ok(bytes) => {
                let dst = out.join("templates");
                fs::create_dir_all(&dst).map_err(io("cannot create", &dst))?;
                write_atomic(&dst.join("report.html"), &bytes)?;
                Some(String::from_utf8_lossy(&bytes).into_owned())
            }
            Err(_) => None,
        }
    };
    let original =
        fs::read_to_string(out.join(store::STUDY_ORIGINAL)).unwrap_or_else(|_| loaded.text.clone());
    Ok(RunResult {
        out: out.to_path_buf(),
        study: loaded,
        original,
        basis,
        summary,
        cases: results,
        provenance: Some(provenance),
        template,
        report_date: store::utc_now(),
        computed: 0,
        threads: 0,
        wall_s: f64::NAN,
    })
}
