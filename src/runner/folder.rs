//! The run folder claimed for a run, before its first sample: never a signed folder or
//! the study file, never another study's, shard's or run's saved work (nor an interrupted
//! run without `--resume`), locked, what a killed write left removed, every case's saved
//! rows read and checked (`--resume`) or its journal started, then the study as run, the
//! file as given and the study's own template written.

use super::RunError;
use super::outdir;
use super::plan::{PreparedCase, RunOptions};
use super::store::casefile::CaseFile;
use super::store::csv::Row;
use super::store::names::{STUDY_AS_RUN, STUDY_ORIGINAL, SUMMARY};
use super::store::{self, RunLock, Shard, Summary, io, write_atomic};
use crate::study::template::{OwnTemplate, TEMPLATE_FILE, TEMPLATES_DIR};
use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

/// A case ready to compute: its files, its rows so far (by index), and what is missing.
pub(super) struct CaseState {
    pub(super) file: CaseFile,
    /// By index; only the rows that exist (a slot per planned sample would cost a shard of
    /// a 10^7-sample run over a gigabyte before its first sample).
    pub(super) rows: BTreeMap<u64, Row>,
    /// Indices of this run (a shard's share) without a saved row.
    pub(super) missing: Vec<u64>,
    /// Rows already saved (resume).
    pub(super) saved: u64,
}

/// A run folder held by this run: its lock (released when dropped) and every case's
/// state.
pub(super) struct Claimed {
    /// The folder.
    pub(super) out: PathBuf,
    /// Each case's files and saved rows, in the cases' order.
    pub(super) states: Vec<CaseState>,
    _lock: RunLock,
}

/// Claim `out` for `cases` (`study_file`: the study file given, never a target; `stage`:
/// a drift stage's folder): checked before anything is written (the lock file included),
/// then locked, cleaned of stale temporaries, and every case's saved work read (damaged
/// or foreign saved work is refused before the run spends time).
pub(super) fn claim(
    out: &Path,
    study_file: &Path,
    cases: &[PreparedCase],
    opts: &RunOptions,
    stage: bool,
) -> Result<Claimed, RunError> {
    // never into a signed folder or over the study file
    outdir::check_run_out(out, Some(study_file))?;
    // one run at a time in a folder: an existing folder is locked before its saved work
    // is looked at, a new one as soon as it exists
    let lock = if out.is_dir() {
        Some(RunLock::acquire(out)?)
    } else {
        None
    };
    // never write over the work of another study, another shard or another shard count
    // (a typo in --out must not destroy finished work), nor mix with saved work unless
    // resuming: every case is checked before anything is written
    refuse_foreign(out, cases, opts, stage)?;
    fs::create_dir_all(out).map_err(io("cannot create output folder", out))?;
    let lock = match lock {
        Some(l) => l,
        None => RunLock::acquire(out)?,
    };
    // what a process killed inside an atomic write left (no other run writes here now)
    store::remove_stale_temporaries(out)?;
    store::remove_stale_temporaries(&out.join(TEMPLATES_DIR))?;
    let states = cases
        .iter()
        .map(|pc| case_state(out, pc, opts))
        .collect::<Result<_, _>>()?;
    Ok(Claimed {
        out: out.to_path_buf(),
        states,
        _lock: lock,
    })
}

/// A case's saved rows (resume) or fresh journal, and the samples still missing.
fn case_state(out: &Path, pc: &PreparedCase, opts: &RunOptions) -> Result<CaseState, RunError> {
    let dir = out.join(&pc.id.case);
    fs::create_dir_all(&dir).map_err(io("cannot create output folder", &dir))?;
    store::remove_stale_temporaries(&dir)?;
    let file = CaseFile::new(&dir);
    let mut rows = BTreeMap::new();
    if opts.resume {
        for r in load_saved(pc, &file, opts)? {
            rows.insert(r.index, r);
        }
    } else {
        file.start(&pc.id)?;
    }
    let wanted = (0..pc.id.samples).filter(|i| opts.shard.is_none_or(|s| s.contains(*i)));
    let mut saved = 0;
    let mut missing = Vec::new();
    for i in wanted {
        if !rows.contains_key(&i) {
            missing.push(i);
        } else {
            saved += 1;
        }
    }
    Ok(CaseState {
        file,
        rows,
        missing,
        saved,
    })
}

impl Claimed {
    /// The study as run (every override applied; the report re-renders from it without
    /// the original file), the file as given beside it (`original`; not when the study
    /// file given is this very copy, `--resume` of a folder's own copy) and the study's
    /// own report template (copied so that `report DIR` finds it, and uses it only because
    /// the study as run names it), written once the saved work is known to be this
    /// study's. Returns the template's text.
    pub(super) fn write_study(
        &self,
        as_run: &str,
        study_file: &Path,
        original: &str,
        own: Option<OwnTemplate>,
    ) -> Result<Option<String>, RunError> {
        write_atomic(&self.out.join(STUDY_AS_RUN), as_run.as_bytes())?;
        if !outdir::is_own_original(study_file, &self.out) {
            write_atomic(&self.out.join(STUDY_ORIGINAL), original.as_bytes())?;
        }
        match own {
            Some(own) => {
                write_template(&self.out, &own.text)?;
                Ok(Some(own.text))
            }
            None => Ok(None),
        }
    }
}

/// The files the study reads (a measured drive's history) copied into run folder `out`,
/// under [`store::names::INPUTS_DIR`] at their paths in the study, so that the folder's
/// own study finds them (`report DIR`, `merge`); each read again and refused when it is
/// no longer the file the run's identity holds (changed since validation).
pub(super) fn write_inputs(
    out: &Path,
    study_file: &Path,
    inputs: &[store::InputFile],
) -> Result<(), RunError> {
    for f in inputs {
        let bytes = crate::study::measured::history_bytes(study_file, &f.file)
            .map_err(|e| RunError::Options(format!("`{}`: {}", f.key, e.message)))?;
        if store::sha256_hex(&bytes) != f.sha256 {
            return Err(RunError::Options(format!(
                "`{}`: `{}` changed while the run started (SHA-256 {} when the study was checked); run again",
                f.key, f.file, f.sha256
            )));
        }
        let dst = out.join(store::names::INPUTS_DIR).join(&f.file);
        if let Some(dir) = dst.parent() {
            fs::create_dir_all(dir).map_err(io("cannot create", dir))?;
        }
        write_atomic(&dst, &bytes)?;
    }
    Ok(())
}

/// A study's own report template written into run folder `out`
/// (`templates/report.html`).
pub(super) fn write_template(out: &Path, text: &str) -> Result<(), RunError> {
    let dst = out.join(TEMPLATES_DIR);
    fs::create_dir_all(&dst).map_err(io("cannot create", &dst))?;
    write_atomic(&dst.join(TEMPLATE_FILE), text.as_bytes())?;
    Ok(())
}

/// The saved rows of a case for `--resume`, checked line by line: each must belong to
/// this run (shard) and hold the inputs the design gives its index (a damaged number or
/// a row from elsewhere is refused with its line, not mixed in).
fn load_saved(pc: &PreparedCase, file: &CaseFile, opts: &RunOptions) -> Result<Vec<Row>, RunError> {
    let mut u = vec![0.0; pc.rc.vars.len()];
    let columns = store::units::input_columns(&pc.rc);
    Ok(file.load(&pc.id, |r: &Row| {
        if !opts.shard.is_none_or(|s| s.contains(r.index)) {
            let s = opts.shard.unwrap_or(Shard { index: 0, count: 1 });
            return Err(format!(
                "sample {} is not part of this run (shard {}/{})",
                r.index, s.index, s.count
            ));
        }
        pc.plan.point(pc.id.run_of(r.index).0, &mut u);
        let names = &pc.id.columns[1 + store::runs::extra(&pc.id)..];
        for (((v, c), &x), (&got, name)) in pc
            .rc
            .vars
            .iter()
            .zip(&columns)
            .zip(&u)
            .zip(r.inputs.iter().zip(names))
        {
            let want = c.display(v.dist.quantile(x));
            if got != want {
                return Err(format!(
                    "sample {}: input `{name}` is {got}, the design gives {want}",
                    r.index
                ));
            }
        }
        Ok(())
    })?)
}

/// The first 12 hex digits of a SHA-256, for messages.
fn short(sha: &str) -> &str {
    &sha[..sha.len().min(12)]
}

/// What every refusal of another's saved work ends with.
const REPLACE: &str = "choose another --out, or delete that folder to replace it";

/// Refuse (exit 2), before anything is written, an output folder whose saved work is not
/// this run's: a run of another study (summary.json, study-original.yaml or a case's
/// run.json of another study), of another shard or shard count (with or without
/// `--resume`), an interrupted run without `--resume`, saved samples of another design,
/// seed, count or `--set` with `--resume`, a `samples.csv` without the run.json that
/// wearwork writes beside it (data from elsewhere), and then any file wearwork did not
/// write ([`outdir`]; `stage`: a drift stage's folder). The folder is left as it was.
fn refuse_foreign(
    out: &Path,
    cases: &[PreparedCase],
    opts: &RunOptions,
    stage: bool,
) -> Result<(), RunError> {
    // again under the lock, which `sign` takes too: a signature made since the first look
    outdir::refuse_signed(out, "run into")?;
    if let Some(first) = cases.first() {
        let finished = refuse_other_study(out, first, opts)?;
        for pc in cases {
            refuse_other_case(out, pc, opts, finished)?;
        }
    }
    let folder = outdir::RunFolder {
        study_sha256: cases.first().map(|pc| pc.id.study_sha256.as_str()),
        cases: cases
            .iter()
            .map(|pc| (pc.id.case.as_str(), pc.id.columns.join(",")))
            .collect(),
        stage,
    };
    let strangers = outdir::run_strangers(out, &folder);
    outdir::refuse_strangers(out, &strangers, "a run folder")
}

/// A finished run (its summary.json) of another study or shard, or an unfinished run of
/// another study (its study-original.yaml). Returns whether the folder holds a finished
/// run.
fn refuse_other_study(
    out: &Path,
    first: &PreparedCase,
    opts: &RunOptions,
) -> Result<bool, RunError> {
    let summary_path = out.join(SUMMARY);
    let original = out.join(STUDY_ORIGINAL);
    let finished = summary_path.exists();
    if finished {
        let saved: Summary = store::read_json(&summary_path, "not a wearwork run summary")?;
        if saved.study != first.id.study || saved.study_sha256 != first.id.study_sha256 {
            let what = if saved.study == first.id.study {
                "an earlier version of this study, since edited"
            } else {
                "another study"
            };
            return Err(RunError::Occupied(format!(
                "{} holds a run of {what} (`{}`, SHA-256 {}…; this run: `{}`, {}…); {REPLACE}",
                out.display(),
                saved.study,
                short(&saved.study_sha256),
                first.id.study,
                short(&first.id.study_sha256)
            )));
        }
        if saved.shard != opts.shard {
            return Err(RunError::Occupied(format!(
                "{} holds a finished run of study `{}`, {} (this run: {}); {REPLACE}",
                out.display(),
                saved.study,
                Shard::words(saved.shard),
                Shard::words(opts.shard)
            )));
        }
    } else if original.is_file() {
        let bytes = store::read::bytes(&original)?;
        let sha = store::sha256_hex(&bytes);
        if sha != first.id.study_sha256 {
            return Err(RunError::Occupied(format!(
                "{} holds an unfinished run of another study (its {} has SHA-256 {}…; this run's study `{}`: {}…); {REPLACE}",
                out.display(),
                STUDY_ORIGINAL,
                short(&sha),
                first.id.study,
                short(&first.id.study_sha256)
            )));
        }
    }
    Ok(finished)
}

/// One case's saved work that is not this run's (`finished`: the folder holds a finished
/// run's summary).
fn refuse_other_case(
    out: &Path,
    pc: &PreparedCase,
    opts: &RunOptions,
    finished: bool,
) -> Result<(), RunError> {
    let dir = out.join(&pc.id.case);
    let file = CaseFile::new(&dir);
    let Some(saved) = file.read_identity()? else {
        return refuse_rows_without_identity(&file, pc, opts);
    };
    if saved.study != pc.id.study || saved.study_sha256 != pc.id.study_sha256 {
        return Err(RunError::Occupied(format!(
            "{} holds the samples of case `{}` of another study (`{}`, SHA-256 {}…; this run: `{}`, {}…); {REPLACE}",
            dir.display(),
            saved.case,
            saved.study,
            short(&saved.study_sha256),
            pc.id.study,
            short(&pc.id.study_sha256)
        )));
    }
    if saved.shard != pc.id.shard {
        return Err(RunError::Occupied(format!(
            "{} holds the samples of case `{}`, {} (this run: {}); {REPLACE}",
            dir.display(),
            pc.id.case,
            Shard::words(saved.shard),
            Shard::words(opts.shard)
        )));
    }
    if opts.resume {
        store::check_format(saved.format, &file.run_json())?;
        if let Some(m) = pc
            .id
            .mismatch_labelled(&saved, "in this run", "in the saved samples")
        {
            return Err(store::StoreError::Mismatch(format!(
                "cannot resume {}: the saved samples come from another run: {m}",
                dir.display()
            ))
            .into());
        }
    } else if file.has_unfinished()? || (!finished && file.has_rows()?) {
        // a case whose rows are all in, in a run without its summary, is as
        // interrupted as one whose rows are not: the run stopped after its samples
        // (in the statistics, or between two cases' sorted rewrites), and a plain
        // rerun would compute them again
        return Err(RunError::Unfinished(format!(
            "{} holds an interrupted run of case `{}` ({}); add --resume to complete it, or delete that folder to start again",
            dir.display(),
            pc.id.case,
            Shard::words(saved.shard)
        )));
    }
    Ok(())
}

/// A journal with rows but no identity is not ours (a crash between the two writes of a
/// start leaves at most the header).
fn refuse_rows_without_identity(
    file: &CaseFile,
    pc: &PreparedCase,
    opts: &RunOptions,
) -> Result<(), RunError> {
    let csv = file.csv();
    if !csv.is_file() {
        return Ok(());
    }
    let bytes = store::read::bytes(&csv)?;
    let rows = String::from_utf8_lossy(&bytes)
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .count();
    if rows > 0 {
        return Err(RunError::Occupied(format!(
            "{} holds {rows} row(s) of data but no run.json (wearwork writes one beside every samples.csv): these are not samples of this run (case `{}` of `{}`, {}); move that file away, or choose another --out",
            csv.display(),
            pc.id.case,
            pc.id.study,
            Shard::words(opts.shard)
        )));
    }
    Ok(())
}
