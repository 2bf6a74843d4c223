//! The one loader of a run folder: the study as run, the summary, the provenance, the
//! study's own report template and every case's rows, for `report`, `regress` and
//! `calibrate`.

use super::casefile::CaseFile;
use super::csv::{Row, parse_rows};
use super::files::{Provenance, Summary};
use super::names::{PROVENANCE, RUN_JSON, STUDY_AS_RUN, STUDY_ORIGINAL, SUMMARY};
use super::{CaseIdentity, StoreError, read_json};
use crate::study::{self, LoadedStudy};
use std::fs;
use std::path::{Path, PathBuf};

/// A complete run folder as saved.
pub struct SavedRun {
    /// The folder.
    pub dir: PathBuf,
    /// The study as run (DIR/study.yaml).
    pub study: LoadedStudy,
    /// The study file as given (DIR/study-original.yaml; the study as run when absent).
    pub original: String,
    /// DIR/summary.json.
    pub summary: Summary,
    /// DIR/provenance.json (None when the file is missing or unreadable).
    pub provenance: Option<Provenance>,
    /// The study's own report template (DIR/templates/report.html), when the study as run
    /// names one ([`run_template`]).
    pub template: Option<String>,
    /// Every case of the summary, in its order.
    pub cases: Vec<SavedCase>,
}

/// The study's own report template kept in run folder `dir` (`templates/report.html`),
/// read only when the study as run names one (`report.templates`): a copy in the folder of
/// a study that names none is never used (it would put a page nobody chose under the
/// study's name). Read like the study's file ([`study::template::read_inside`]): a regular
/// file inside the folder, bounded, UTF-8, no element the page's policy cannot make inert;
/// a missing or refused copy is exit 2.
pub fn run_template(dir: &Path, study: &LoadedStudy) -> Result<Option<String>, StoreError> {
    let Some(named) = &study.study.report.templates else {
        return Ok(None);
    };
    let file = dir
        .join(study::template::TEMPLATES_DIR)
        .join(study::template::TEMPLATE_FILE);
    study::template::read_inside(&file, dir, "the run folder")
        .map(Some)
        .map_err(|m| {
            StoreError::NotARun(format!(
                "the study of {} names its own report template (report.templates: {named}), kept in the folder as {}/{}: {m}",
                dir.display(),
                study::template::TEMPLATES_DIR,
                study::template::TEMPLATE_FILE
            ))
        })
}

/// One case's saved samples.
pub struct SavedCase {
    /// `DIR/<case>/run.json`.
    pub id: CaseIdentity,
    /// Its rows in sample order (their CSV text dropped).
    pub rows: Vec<Row>,
}

/// Why a folder with a study but no summary cannot be read: a run is writing into it
/// (its lock is held), or it holds an unfinished run (interrupted, or stopped by a crash);
/// with the samples saved so far.
fn unfinished(dir: &Path) -> StoreError {
    // the lock is only tried, and released at once
    if matches!(super::RunLock::acquire(dir), Err(StoreError::Locked { .. })) {
        return StoreError::NotARun(format!(
            "{} is being written by a run in progress (its lock {}/.wearwork.lock is held): that run writes the report when it finishes",
            dir.display(),
            dir.display()
        ));
    }
    let (mut saved, mut total) = (0u64, 0u64);
    if let Ok(entries) = fs::read_dir(dir) {
        let mut cases: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.join(RUN_JSON).is_file())
            .collect();
        cases.sort();
        for c in cases {
            if let Ok(id) = read_json::<CaseIdentity>(&c.join(RUN_JSON), "run.json") {
                total += match id.shard {
                    Some(s) => (0..id.samples).filter(|i| s.contains(*i)).count() as u64,
                    None => id.samples,
                };
                let csv = CaseFile::new(&c).csv();
                if let Ok(text) = super::read::text(&csv) {
                    saved += text.lines().skip(1).filter(|l| !l.is_empty()).count() as u64;
                }
            }
        }
    }
    StoreError::NotARun(format!(
        "{} holds an unfinished run ({saved} of {total} samples saved, no summary yet): complete it with the command that started it plus --resume, e.g. `wearwork run {}/study-original.yaml --resume --out {}` with the same --set and --samples",
        dir.display(),
        dir.display(),
        dir.display()
    ))
}

/// Read a complete (unsharded) run folder.
pub fn load_run(dir: &Path) -> Result<SavedRun, StoreError> {
    let study_path = dir.join(STUDY_AS_RUN);
    if study_path.exists() && !dir.join(SUMMARY).exists() {
        return Err(unfinished(dir));
    }
    if !study_path.exists() || !dir.join(SUMMARY).exists() {
        return Err(StoreError::NotARun(format!(
            "{} is not a wearwork run folder (it needs the study.yaml and summary.json that `wearwork run` writes)",
            dir.display()
        )));
    }
    let text = super::read::text(&study_path)?;
    let loaded = study::load_str(&text, &study_path.display().to_string())?;
    let summary: Summary = read_json(&dir.join(SUMMARY), "not a wearwork run summary")?;
    super::check_format(summary.format, &dir.join(SUMMARY))?;
    let original_path = dir.join(STUDY_ORIGINAL);
    let original = if original_path.exists() {
        super::read::text(&original_path)?
    } else {
        text.clone()
    };
    if summary.shard.is_some() {
        return Err(StoreError::NotARun(format!(
            "{} holds one shard of a run; merge the shards (`wearwork merge`) and use the merged folder",
            dir.display()
        )));
    }
    let provenance = read_json(&dir.join(PROVENANCE), "provenance").ok();
    let template = run_template(dir, &loaded)?;
    let cases = summary
        .cases
        .iter()
        .map(|cs| load_case(&dir.join(&cs.name)))
        .collect::<Result<_, _>>()?;
    Ok(SavedRun {
        dir: dir.to_path_buf(),
        study: loaded,
        original,
        summary,
        provenance,
        template,
        cases,
    })
}

/// A file of a complete run folder that is not there: the folder is damaged (bad input,
/// exit 2), not the machine failing; any other failure to read it is the machine's.
fn read_saved(p: &Path, what: &str) -> Result<String, StoreError> {
    super::read::text(p).map_err(|e| match e {
        StoreError::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound => {
            StoreError::NotARun(format!(
                "{} is missing: {what} (the folder is damaged or incomplete; run the study again into a new --out folder)",
                p.display()
            ))
        }
        e => e,
    })
}

/// A case folder's identity and every one of its rows in sample order (the CSV text is
/// dropped). A finished case has a row for every sample of the run (a failed sample is
/// a row too): fewer is damage.
pub fn load_case(cdir: &Path) -> Result<SavedCase, StoreError> {
    let run_json = cdir.join(RUN_JSON);
    read_saved(
        &run_json,
        "a finished case has the run.json that says what its samples are",
    )?;
    let id: CaseIdentity = read_json(&run_json, "not a wearwork run description")?;
    super::check_format(id.format, &run_json)?;
    super::read::check_identity(&run_json, &id)?;
    let file = CaseFile::new(cdir);
    let csv_text = read_saved(&file.csv(), "a finished case has its samples.csv")?;
    let mut rows = parse_rows(&csv_text, &id, &file.csv())?;
    let lines = csv_text.lines().count();
    drop(csv_text);
    let expected = match id.shard {
        Some(s) => (0..id.samples).filter(|i| s.contains(*i)).count(),
        None => id.samples as usize,
    };
    if rows.len() != expected {
        return Err(StoreError::Corrupt {
            path: file.csv().display().to_string(),
            line: lines + 1,
            column: None,
            what: format!(
                "the file ends after {} of the {expected} samples of the run (a finished case has a row for every sample, a failed one too): rows are missing",
                rows.len()
            ),
        });
    }
    rows.sort_by_key(|r| r.index);
    for r in &mut rows {
        r.line = String::new();
    }
    Ok(SavedCase { id, rows })
}
