//! What wearwork writes into: the `--out` folder of `run`, `merge`, `compare` and
//! `calibrate` is checked before anything is written (docs/RUN-FOLDER.md).
//!
//! * `--out` naming something that is not a folder (a file) is refused.
//! * A **signed** folder (it holds `signoff.json`, [`SIGNOFF_FILE`]) is never written by a
//!   run, a merge or a resume: the new data would sit under signatures nobody gave. The
//!   refusal names the signatures (role, name, time; the record is read leniently, in any
//!   format) and says what to do: a new folder. Re-rendering (`report DIR`) stays allowed.
//! * **Files wearwork did not write are never overwritten.** A folder is written into only
//!   when it is missing, empty, or a folder of the kind wearwork writes there, with nothing
//!   else in it. How wearwork knows what it wrote: by the layout of its folders (the known
//!   names, [`RUN_FILES`], case folders, `templates/`, `drift/`), verified against a marker
//!   that only wearwork writes — a `summary.json` or a case's `run.json` that reads as
//!   wearwork's, or a `study-original.yaml` whose SHA-256 is this study's. A known name in
//!   a folder without a marker (a user's own `index.html`, a study file) is not taken as
//!   wearwork's. Dot files other than the run lock and wearwork's temporary files count
//!   too. The refusal lists a few of the strangers.
//! * The **study file** is never a target: a study inside `--out` is refused, except the
//!   folder's own `study-original.yaml` (the documented `--resume` command names it),
//!   which wearwork then leaves as it is; the inputs of `merge` and `compare` are never
//!   the output, nor hold it.

use super::RunError;
use super::store;
use std::fs;
use std::path::{Path, PathBuf};

/// The signature record of a signed run folder.
pub const SIGNOFF_FILE: &str = "signoff.json";

/// The run lock (created and removed by each run).
const LOCK_FILE: &str = ".wearwork.lock";

/// The files of a run folder's top level that wearwork writes (the case folders,
/// `templates/` and `drift/` aside): the study as run and as given, the summary, the
/// provenance, the data dictionary, the report and the signature record.
pub const RUN_FILES: [&str; 7] = [
    store::STUDY_AS_RUN,
    store::STUDY_ORIGINAL,
    "summary.json",
    "provenance.json",
    "columns.json",
    "index.html",
    SIGNOFF_FILE,
];

/// The folders of a run folder's top level that are not cases: a study's own report
/// template, the stages of a wear drift, the copies of the files the study reads
/// (`inputs/`: a measured drive's history).
pub const RUN_FOLDERS: [&str; 3] = ["templates", "drift", super::store::names::INPUTS_DIR];

/// The files of a case folder.
const CASE_FILES: [&str; 4] = ["run.json", "samples.csv", "columns.json", "repeats.csv"];

/// The most strangers a refusal lists.
const LISTED: usize = 5;

/// One signature of a signed folder, as far as the record says it.
#[derive(Debug, Clone, PartialEq)]
pub struct SignedBy {
    /// The role (its words when the record has them, e.g. "Prepared by").
    pub role: String,
    /// Who signed.
    pub name: String,
    /// When.
    pub time: String,
}

/// The signatures of `dir` when it holds a signature record (None: not signed). Read
/// leniently, in any format: a record that does not read still makes the folder signed.
pub fn signatures(dir: &Path) -> Option<Result<Vec<SignedBy>, String>> {
    let p = dir.join(SIGNOFF_FILE);
    if fs::symlink_metadata(&p).is_err() {
        return None;
    }
    let text = match store::read::text(&p) {
        Ok(t) => t,
        Err(e) => return Some(Err(e.to_string())),
    };
    let v: serde_json::Value = match serde_json::from_str(&text) {
        Ok(v) => v,
        Err(e) => return Some(Err(e.to_string())),
    };
    let field = |s: &serde_json::Value, keys: &[&str]| {
        keys.iter()
            .find_map(|k| s.get(*k).and_then(|x| x.as_str()))
            .filter(|x| !x.trim().is_empty())
            .unwrap_or("?")
            .to_string()
    };
    let list = v
        .get("signatures")
        .and_then(|s| s.as_array())
        .map(|a| {
            a.iter()
                .map(|s| SignedBy {
                    role: field(s, &["label", "role"]),
                    name: field(s, &["name"]),
                    time: field(s, &["time_utc", "time"]),
                })
                .collect()
        })
        .unwrap_or_default();
    Some(Ok(list))
}

/// Refuse (exit 2) to `action` (e.g. "run into") a signed folder, naming its signatures.
pub fn refuse_signed(dir: &Path, action: &str) -> Result<(), RunError> {
    let Some(found) = signatures(dir) else {
        return Ok(());
    };
    let who = match found {
        Ok(list) if list.is_empty() => "a signature record without signatures".to_string(),
        Ok(list) => list
            .iter()
            .map(|s| {
                // the record's text escaped: it can neither drive a terminal nor hide
                let e = crate::study::names::escaped;
                format!("{} {}, {}", e(&s.role), e(&s.name), e(&s.time))
            })
            .collect::<Vec<_>>()
            .join("; "),
        Err(e) => format!("a signature record that does not read: {e}"),
    };
    Err(RunError::Occupied(format!(
        "{} is signed ({}: {who}): wearwork does not {action} a signed folder, whose data would change under the signatures; write into a new --out folder (the signed folder stays as signed; `wearwork report {}` renders its report again)",
        dir.display(),
        dir.join(SIGNOFF_FILE).display(),
        dir.display()
    )))
}

/// Refuse (exit 2) an `--out` that exists and is not a folder, or below a file.
pub fn refuse_not_folder(dir: &Path) -> Result<(), RunError> {
    // a link that leads nowhere: a folder cannot be made there
    if fs::symlink_metadata(dir).is_ok_and(|m| m.file_type().is_symlink())
        && fs::metadata(dir).is_err()
    {
        let to = fs::read_link(dir)
            .map(|t| t.display().to_string())
            .unwrap_or_default();
        return Err(RunError::Occupied(format!(
            "--out {} is a symbolic link to {to}, which leads nowhere: give a folder wearwork may create or write into (remove the link, or create what it points to)",
            dir.display()
        )));
    }
    // the nearest part of the path that exists must be a folder
    let mut p = Some(dir);
    while let Some(q) = p {
        if q.as_os_str().is_empty() {
            break;
        }
        match fs::metadata(q) {
            Ok(m) if m.is_dir() => break,
            Ok(_) => {
                let what = if q == dir {
                    format!("--out {} is a file", dir.display())
                } else {
                    format!("--out {}: {} is a file", dir.display(), q.display())
                };
                return Err(RunError::Occupied(format!(
                    "{what}, not a folder: give the folder wearwork should write into (a new one, or one it wrote before)"
                )));
            }
            Err(_) => p = q.parent(),
        }
    }
    Ok(())
}

/// The entries of `dir` (names, sorted), without the run lock and wearwork's temporary
/// files; empty when it cannot be read.
fn entries(dir: &Path) -> Vec<(String, PathBuf)> {
    let mut v: Vec<(String, PathBuf)> = fs::read_dir(dir)
        .map(|it| {
            it.filter_map(|e| e.ok())
                .map(|e| (e.file_name().to_string_lossy().into_owned(), e.path()))
                .filter(|(n, p)| !is_ours_transient(n, p))
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// The run lock and the temporary files of an atomic write (exactly
/// `.NAME.XXXXXX.tmp` with NAME a file wearwork writes: [`store::temporary`]).
fn is_ours_transient(name: &str, p: &Path) -> bool {
    let file = fs::symlink_metadata(p).is_ok_and(|m| m.is_file());
    file && (name == LOCK_FILE || store::temporary::is_temporary(name))
}

/// Whether `p` is a regular file (not a link, not a folder).
fn is_file(p: &Path) -> bool {
    fs::symlink_metadata(p).is_ok_and(|m| m.is_file())
}

/// Whether `p` is a folder holding only regular files and folders of them (no link).
fn only_files(p: &Path) -> bool {
    is_dir(p) && entries(p).iter().all(|(_, f)| is_file(f) || only_files(f))
}

/// Whether `p` is a folder (not a link to one).
fn is_dir(p: &Path) -> bool {
    fs::symlink_metadata(p).is_ok_and(|m| m.is_dir())
}

/// Whether the JSON file `p` is an object with every one of `keys`.
fn json_with(p: &Path, keys: &[&str]) -> bool {
    is_file(p)
        && store::read::text(p)
            .ok()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
            .is_some_and(|v| keys.iter().all(|k| v.get(*k).is_some()))
}

/// Whether `dir` is a case folder wearwork wrote: its run.json reads as wearwork's.
fn is_case_folder(dir: &Path) -> bool {
    is_dir(dir) && json_with(&dir.join("run.json"), &["study_sha256", "case", "columns"])
}

/// What a run folder is expected to hold, for [`run_strangers`].
#[derive(Debug, Clone, Default)]
pub struct RunFolder<'a> {
    /// SHA-256 of this run's study as given (a `study-original.yaml` with it is ours).
    pub study_sha256: Option<&'a str>,
    /// This run's cases and their CSV headers: a case folder of this run without its
    /// run.json yet (a run stopped between the two writes that start a case) may hold an
    /// empty folder or a samples.csv that is exactly its header.
    pub cases: Vec<(&'a str, String)>,
    /// A drift stage's folder: its `drift.csv` record is wearwork's too.
    pub stage: bool,
}

/// Whether `dir` carries a marker only wearwork writes: a summary.json or a case's
/// run.json that reads as wearwork's, a provenance.json of wearwork, or a
/// study-original.yaml of this study.
fn is_marked(dir: &Path, ctx: &RunFolder) -> bool {
    json_with(
        &dir.join("summary.json"),
        &["study", "study_sha256", "cases"],
    ) || store::read::text(&dir.join("provenance.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .is_some_and(|v| v.get("program").and_then(|p| p.as_str()) == Some("wearwork"))
        || ctx.study_sha256.is_some_and(|sha| {
            let p = dir.join(store::STUDY_ORIGINAL);
            is_file(&p) && store::read::bytes(&p).is_ok_and(|b| store::sha256_hex(&b) == sha)
        })
        || entries(dir).iter().any(|(_, p)| is_case_folder(p))
}

/// The entries of the run folder `dir` that wearwork did not write (paths relative to
/// `dir`, with `/`), sorted; empty for a missing or empty folder and for one of
/// wearwork's run folders holding nothing else.
pub fn run_strangers(dir: &Path, ctx: &RunFolder) -> Vec<String> {
    let mut out = Vec::new();
    let marked = is_marked(dir, ctx);
    for (name, p) in entries(dir) {
        let ok = if is_case_folder(&p) {
            case_strangers(&p, &name, &mut out);
            true
        } else if let Some((_, header)) = ctx.cases.iter().find(|(c, _)| *c == name) {
            // a case of this run whose run.json is not written yet
            is_dir(&p)
                && entries(&p).iter().all(|(n, f)| {
                    n == "samples.csv"
                        && is_file(f)
                        && store::read::text(f).is_ok_and(|t| t == format!("{header}\n"))
                })
        } else if ctx.stage && name == super::store::names::DRIFT_CSV {
            // a stage's record of its gaps, written before the stage's run starts
            is_file(&p)
        } else if !marked {
            false
        } else if RUN_FILES.contains(&name.as_str()) {
            is_file(&p)
        } else if name == "templates" {
            is_dir(&p)
                && entries(&p)
                    .iter()
                    .all(|(n, f)| n == "report.html" && is_file(f))
        } else if name == super::store::names::INPUTS_DIR {
            only_files(&p)
        } else if name == "drift" && is_dir(&p) {
            drift_strangers(&p, &mut out);
            true
        } else {
            false
        };
        if !ok {
            out.push(name);
        }
    }
    out.sort();
    out
}

/// The strangers of a case folder (each `CASE/NAME`).
fn case_strangers(dir: &Path, case: &str, out: &mut Vec<String>) {
    for (n, f) in entries(dir) {
        if !(CASE_FILES.contains(&n.as_str()) && is_file(&f)) {
            out.push(format!("{case}/{n}"));
        }
    }
}

/// The strangers of `drift/`: each `drift/<case>/stage-NN/` is a stage's run folder.
fn drift_strangers(dir: &Path, out: &mut Vec<String>) {
    let stage = RunFolder {
        stage: true,
        ..Default::default()
    };
    for (case, c) in entries(dir) {
        if !is_dir(&c) {
            out.push(format!("drift/{case}"));
            continue;
        }
        for (name, s) in entries(&c) {
            let numbered = name
                .strip_prefix("stage-")
                .is_some_and(|k| !k.is_empty() && k.bytes().all(|b| b.is_ascii_digit()));
            if !(numbered && is_dir(&s)) {
                out.push(format!("drift/{case}/{name}"));
                continue;
            }
            let inner = run_strangers(&s, &stage);
            out.extend(
                inner
                    .into_iter()
                    .map(|n| format!("drift/{case}/{name}/{n}")),
            );
        }
    }
}

/// Refuse (exit 2) a folder holding `strangers` (paths relative to it), listing a few.
pub fn refuse_strangers(dir: &Path, strangers: &[String], what: &str) -> Result<(), RunError> {
    if strangers.is_empty() {
        return Ok(());
    }
    let shown: Vec<String> = strangers
        .iter()
        .take(LISTED)
        .map(|s| format!("`{s}`"))
        .collect();
    let more = match strangers.len() - shown.len() {
        0 => String::new(),
        k => format!(" and {k} more"),
    };
    Err(RunError::Occupied(format!(
        "--out {} holds {} wearwork did not write ({}{more}); it would write {what} there and never overwrites what it did not write: choose a new --out folder, or move those away",
        dir.display(),
        if strangers.len() == 1 {
            "a file"
        } else {
            "files"
        },
        shown.join(", ")
    )))
}

/// The canonical form of `p`, or of its nearest existing ancestor with the rest appended
/// (a folder that does not exist yet).
pub fn canonical(p: &Path) -> PathBuf {
    if let Ok(c) = fs::canonicalize(p) {
        return c;
    }
    match (p.parent(), p.file_name()) {
        (Some(parent), Some(name)) => {
            let parent = if parent.as_os_str().is_empty() {
                Path::new(".")
            } else {
                parent
            };
            canonical(parent).join(name)
        }
        _ => p.to_path_buf(),
    }
}

/// Whether the study file `study` (as given) is `out`'s own `study-original.yaml` (the
/// folder's copy of the study, given back to `--resume`): wearwork leaves it as it is.
pub fn is_own_original(study: &Path, out: &Path) -> bool {
    match (
        fs::canonicalize(study),
        fs::canonicalize(out.join(store::STUDY_ORIGINAL)),
    ) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

/// Refuse (exit 2) a study file inside `out` (but its own `study-original.yaml`).
pub fn refuse_study_inside(study: &Path, out: &Path) -> Result<(), RunError> {
    let Ok(s) = fs::canonicalize(study) else {
        // the embedded study, or a file gone since it was read
        return Ok(());
    };
    if s.starts_with(canonical(out)) && !is_own_original(study, out) {
        return Err(RunError::Occupied(format!(
            "--out {} holds the study file {} itself: wearwork would write the run's files over it (the study as run is {}/{}); choose another --out",
            out.display(),
            study.display(),
            out.display(),
            store::STUDY_AS_RUN
        )));
    }
    Ok(())
}

/// The first checks of a run's `--out`, before anything is written (the run lock
/// included): a folder (or nothing), not signed, the study file not in it.
pub fn check_run_out(dir: &Path, study: Option<&Path>) -> Result<(), RunError> {
    refuse_not_folder(dir)?;
    refuse_signed(dir, "run into")?;
    if let Some(s) = study {
        refuse_study_inside(s, dir)?;
    }
    Ok(())
}

/// Refuse (exit 2) an output `out` that is one of the `inputs` or inside one of them:
/// what is read is never written.
pub fn refuse_inside_inputs(out: &Path, inputs: &[&Path], what: &str) -> Result<(), RunError> {
    let o = canonical(out);
    for i in inputs {
        let c = canonical(i);
        if o.starts_with(&c) {
            return Err(RunError::Occupied(format!(
                "--out {} is {} {what} {}: the output is written beside its inputs, never into them; choose another --out",
                out.display(),
                if o == c { "the" } else { "inside the" },
                i.display()
            )));
        }
    }
    Ok(())
}

/// The entries of `dir` wearwork did not write, where it writes only the files `ours`
/// (each a regular file) and `ours` is taken as wearwork's only when `marker` (a file
/// wearwork writes there, checked by the caller) holds: e.g. a comparison's page and
/// compare.json. `folder_ok` accepts a sub-folder by name and path.
pub fn strangers_of(
    dir: &Path,
    ours: &[&str],
    marked: bool,
    folder_ok: &dyn Fn(&str, &Path) -> bool,
) -> Vec<String> {
    entries(dir)
        .into_iter()
        .filter(|(n, p)| {
            let known = marked && ours.contains(&n.as_str()) && is_file(p);
            !(known || (is_dir(p) && folder_ok(n, p)))
        })
        .map(|(n, _)| n)
        .collect()
}

/// Whether `dir` is a folder wearwork wrote as a run folder (its marker, any study).
pub fn is_run_folder(dir: &Path) -> bool {
    is_dir(dir) && is_marked(dir, &RunFolder::default())
}

/// Whether the JSON file `p` is an object with every one of `keys` (a marker of a folder
/// wearwork wrote).
pub fn is_json_with(p: &Path, keys: &[&str]) -> bool {
    json_with(p, keys)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every name at a run folder's top level is a case name the study refuses, so that a
    /// case folder never shares a name with wearwork's own files and folders.
    #[test]
    fn the_run_folder_names_are_reserved_case_names() {
        for n in RUN_FILES.iter().chain(&RUN_FOLDERS) {
            assert!(
                crate::study::RESERVED_CASE_NAMES.contains(n),
                "`{n}` is not reserved"
            );
        }
    }
}
