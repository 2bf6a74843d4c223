//! `wearwork merge`: shards of one run into the folder an unsharded run would have written.

use super::RunError;
use super::conclude::{Ending, Head, Record, Summarised, conclude};
use super::result::RunResult;
use super::store::casefile::CaseFile;
use super::store::csv::{csv_bytes, parse_rows};
use super::store::names::{PROVENANCE, RUN_JSON, SAMPLES, STUDY_AS_RUN, STUDY_ORIGINAL, SUMMARY};
use super::store::{
    self, CaseIdentity, CaseSummary, Provenance, RunLock, Shard, Summary, io, read_json,
    write_atomic,
};
use super::summary::{Analysed, analyse_case};
use crate::dynamics::LaneKernel;
use crate::study::ValidStudy;
use std::fs;
use std::path::{Path, PathBuf};

/// A folder given to `merge`: what it holds, as far as it could be read.
struct Input {
    dir: PathBuf,
    /// The shard it is (from its summary, or from a case's run.json when unfinished).
    shard: Option<Option<Shard>>,
    /// Its summary, when it is a finished shard.
    summary: Option<Summary>,
}

/// Whether `d` looks like a run folder (finished or not): its summary, its study, or a
/// case folder with a run.json.
fn is_run_folder(d: &Path) -> bool {
    d.join(SUMMARY).exists()
        || d.join(STUDY_AS_RUN).exists()
        || d.join(STUDY_ORIGINAL).exists()
        || case_dirs(d).next().is_some()
}

/// The case folders of a run folder (those with a run.json), sorted.
fn case_dirs(d: &Path) -> std::vec::IntoIter<PathBuf> {
    let mut v: Vec<PathBuf> = fs::read_dir(d)
        .map(|it| {
            it.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.join(RUN_JSON).is_file())
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v.into_iter()
}

/// The shard folders of the folders given: a run folder stands for itself, a folder that
/// is none but holds run folders (`reports/x-shards` holding `0`, `1`, …) for those, in
/// the order of their names (numbers by value).
fn expand(dirs: &[PathBuf], problems: &mut Vec<String>) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for d in dirs {
        if !d.is_dir() {
            problems.push(format!("{}: no such folder", d.display()));
            continue;
        }
        if is_run_folder(d) {
            out.push(d.clone());
            continue;
        }
        let mut children: Vec<PathBuf> = fs::read_dir(d)
            .map(|it| {
                it.filter_map(|e| e.ok().map(|e| e.path()))
                    .filter(|p| p.is_dir() && is_run_folder(p))
                    .collect()
            })
            .unwrap_or_default();
        if children.is_empty() {
            problems.push(format!(
                "{} is neither a shard folder (no summary.json, study.yaml or case folder) nor a folder holding shard folders",
                d.display()
            ));
            continue;
        }
        let key = |p: &PathBuf| {
            let name = p
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            (name.parse::<u64>().unwrap_or(u64::MAX), name)
        };
        children.sort_by_key(key);
        out.extend(children);
    }
    out
}

/// A word for the shell: quoted when it holds anything but plain characters.
fn shell_word(s: &str) -> String {
    let plain = |c: char| c.is_ascii_alphanumeric() || "-_./=:,+@%".contains(c);
    if !s.is_empty() && s.chars().all(plain) {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', "'\\''"))
    }
}

/// What an unfinished shard folder (a study or case folders, no summary) holds and the
/// command that completes it; with its shard when a run.json says it.
fn unfinished(d: &Path) -> (Option<Option<Shard>>, String) {
    let mut ids: Vec<(PathBuf, CaseIdentity)> = Vec::new();
    for c in case_dirs(d) {
        if let Ok(id) = store::read::identity(&c.join(RUN_JSON)) {
            ids.push((c, id));
        }
    }
    let Some((_, first)) = ids.first() else {
        return (
            None,
            format!(
                "{}: unfinished or cancelled (nothing saved yet, no summary.json): rerun it with the command that started it plus --resume (in a SLURM array: resubmit its task with the same script, `sbatch --array=TASK run.sbatch`)",
                d.display()
            ),
        );
    };
    let shard = first.shard;
    let (mut saved, mut total) = (0u64, 0u64);
    for (c, id) in &ids {
        total += match id.shard {
            Some(s) => (0..id.samples).filter(|i| s.contains(*i)).count() as u64,
            None => id.samples,
        };
        if let Ok(text) = store::read::text(&CaseFile::new(c).csv()) {
            saved += text.lines().skip(1).filter(|l| !l.is_empty()).count() as u64;
        }
    }
    let dir = shell_word(&d.display().to_string());
    // the study file by the name it was run with (the study as run names it, and a
    // shard run from a file of another name would not merge with the others)
    let named = store::read::text(&d.join(STUDY_AS_RUN))
        .ok()
        .and_then(|t| {
            let line = t.lines().next()?;
            let rest = line.strip_prefix("# The study as run: ")?;
            Some(rest.split(" with ").next()?.to_string())
        })
        .filter(|n| !n.is_empty());
    let (study, note) = match &named {
        Some(n) => (
            format!(".../{n}"),
            format!(
                " (.../{n}: the study file the shard was started with; {} in the folder is a copy of it)",
                STUDY_ORIGINAL
            ),
        ),
        None => (
            "STUDY".to_string(),
            " (STUDY: the study file the shard was started with)".to_string(),
        ),
    };
    let mut cmd = format!("wearwork run {}", shell_word(&study));
    // one case of a study of several: the run had --case
    let study_cases = store::read::text(&d.join(STUDY_ORIGINAL))
        .ok()
        .and_then(|t| crate::study::load_str(&t, "study").ok())
        .map(|l| l.file_cases);
    if ids.len() == 1 && study_cases.is_some_and(|n| n > 1) {
        cmd += &format!(" --case {}", shell_word(&first.case));
    }
    if ids.iter().all(|(_, id)| id.samples == first.samples) {
        cmd += &format!(" --samples {}", first.samples);
    }
    for o in &first.overrides {
        cmd += &format!(" --set {}", shell_word(o));
    }
    if let Some(s) = shard {
        cmd += &format!(" --shard {s}");
    }
    cmd += &format!(" --resume --out {dir}");
    let array = match shard {
        Some(s) => format!(
            "; in a SLURM array started at 0, resubmit its task with the same script: `sbatch --array={} run.sbatch`",
            s.index
        ),
        None => String::new(),
    };
    (
        Some(shard),
        format!(
            "{} ({}): unfinished or cancelled ({saved} of {total} samples saved, no summary.json): rerun it with --resume: `{cmd}`{note}{array}",
            d.display(),
            Shard::words(shard)
        ),
    )
}

/// Read what a given shard folder holds; a problem is pushed when it is not a finished
/// shard of this format.
fn inspect(d: &Path, problems: &mut Vec<String>) -> Input {
    let mut input = Input {
        dir: d.to_path_buf(),
        shard: None,
        summary: None,
    };
    let path = d.join(SUMMARY);
    if !path.exists() {
        let (shard, msg) = unfinished(d);
        input.shard = shard;
        problems.push(msg);
        return input;
    }
    match read_json::<Summary>(&path, "not a wearwork run summary")
        .and_then(|s| store::check_format(s.format, &path).map(|()| s))
    {
        Ok(s) => {
            input.shard = Some(s.shard);
            input.summary = Some(s);
        }
        Err(e) => problems.push(e.to_string()),
    }
    input
}

/// The shards' summaries against the first one's: same study, design, overrides, cases.
fn check_same(inputs: &[(&Path, &Summary)], problems: &mut Vec<String>) {
    let Some(&(d0, first)) = inputs.first() else {
        return;
    };
    let names = |x: &Summary| x.cases.iter().map(|c| c.name.clone()).collect::<Vec<_>>();
    for &(d, s) in &inputs[1..] {
        let same = [
            ("study", s.study.clone(), first.study.clone()),
            (
                "study SHA-256",
                s.study_sha256.clone(),
                first.study_sha256.clone(),
            ),
            (
                "SHA-256 of the study as run",
                s.study_as_run_sha256.clone(),
                first.study_as_run_sha256.clone(),
            ),
            ("design", s.design.clone(), first.design.clone()),
            ("seed", s.seed.to_string(), first.seed.to_string()),
            (
                "--set overrides",
                s.overrides.join(" "),
                first.overrides.join(" "),
            ),
            ("cases", names(s).join(", "), names(first).join(", ")),
        ];
        if let Some((what, a, b)) = same.into_iter().find(|(_, a, b)| a != b) {
            let hint = if what.contains("as run") {
                " (the same study file run under another file name, or by another wearwork version: the first line of each study.yaml says which; rerun that shard with the others' file)"
            } else {
                ""
            };
            problems.push(format!(
                "{} and {} are not shards of one run: the {what} differs (`{a}` vs `{b}`){hint}",
                d.display(),
                d0.display()
            ));
        }
    }
}

/// The shard split: one count, every index once.
fn check_split(inputs: &[Input], problems: &mut Vec<String>) {
    let known: Vec<(&Path, Shard)> = inputs
        .iter()
        .filter_map(|i| {
            i.shard
                .map(|s| (i.dir.as_path(), s.unwrap_or(Shard { index: 0, count: 1 })))
        })
        .collect();
    let Some(&(d0, s0)) = known.first() else {
        return;
    };
    if let Some(&(d, s)) = known.iter().find(|(_, s)| s.count != s0.count) {
        problems.push(format!(
            "the shard counts differ: {} is shard {s}, {} is shard {s0} (shards of one run are I/N with the same N)",
            d.display(),
            d0.display()
        ));
        return;
    }
    let mut owner: Vec<Option<&Path>> = vec![None; s0.count as usize];
    for &(d, s) in &known {
        match owner[s.index as usize] {
            Some(other) => problems.push(format!(
                "shard {s} is given twice: {} and {}",
                other.display(),
                d.display()
            )),
            None => owner[s.index as usize] = Some(d),
        }
    }
    // an input whose shard is unknown (nothing saved yet) may be any of the missing ones
    if inputs.iter().all(|i| i.shard.is_some()) {
        let missing: Vec<String> = owner
            .iter()
            .enumerate()
            .filter(|(_, o)| o.is_none())
            .map(|(i, _)| format!("{i}/{}", s0.count))
            .collect();
        if !missing.is_empty() {
            let shown: Vec<&str> = missing.iter().take(20).map(|s| s.as_str()).collect();
            problems.push(format!(
                "{} of {} shards missing: {}{} (no folder given holds them; run each with --shard I/{} --resume into its folder, or resubmit those tasks of the SLURM array)",
                missing.len(),
                s0.count,
                shown.join(", "),
                if missing.len() > shown.len() { ", …" } else { "" },
                s0.count
            ));
        }
    }
}

/// `--out` against the shards: not one of them, and not another study's run or a shard.
fn check_out(
    out: &Path,
    given: &[PathBuf],
    shards: &[PathBuf],
    first: &Summary,
    problems: &mut Vec<String>,
) {
    let canon = |p: &Path| fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
    let o = canon(out);
    if let Some(d) = given.iter().chain(shards).find(|d| canon(d) == o) {
        problems.push(format!(
            "--out {} is one of the folders being merged ({}); give the merged run a folder of its own",
            out.display(),
            d.display()
        ));
        return;
    }
    // never inside a shard, into a signed folder or over files wearwork did not write
    let inputs: Vec<&Path> = shards.iter().map(PathBuf::as_path).collect();
    let names: Vec<(&str, String)> = first
        .cases
        .iter()
        .map(|c| (c.name.as_str(), String::new()))
        .collect();
    let folder = super::outdir::RunFolder {
        study_sha256: Some(&first.study_sha256),
        cases: names,
        stage: false,
    };
    for check in [
        super::outdir::refuse_not_folder(out),
        super::outdir::refuse_inside_inputs(out, &inputs, "shard folder"),
        super::outdir::refuse_signed(out, "merge into"),
    ] {
        if let Err(e) = check {
            problems.push(e.to_string());
            return;
        }
    }
    let before = problems.len();
    let existing = out.join(SUMMARY);
    if existing.exists() {
        match read_json::<Summary>(&existing, "not a wearwork run summary") {
            Ok(saved) if saved.study != first.study || saved.study_sha256 != first.study_sha256 => {
                problems.push(format!(
                    "--out {} holds a run of another study (`{}`; the shards are of `{}`); choose another --out, or delete that folder to replace it",
                    out.display(),
                    saved.study,
                    first.study
                ))
            }
            Ok(saved) if saved.shard.is_some() => problems.push(format!(
                "--out {} holds {} of study `{}`, not a merged run; choose another --out",
                out.display(),
                Shard::words(saved.shard),
                saved.study
            )),
            Ok(_) => {}
            Err(e) => problems.push(format!("--out: {e}")),
        }
    } else if let Ok(bytes) = store::read::bytes(&out.join(STUDY_ORIGINAL))
        && store::sha256_hex(&bytes) != first.study_sha256
    {
        problems.push(format!(
            "--out {} holds an unfinished run of another study (its {} is not the shards' study); choose another --out, or delete that folder to replace it",
            out.display(),
            STUDY_ORIGINAL
        ));
    }
    if problems.len() == before
        && let Err(e) = super::outdir::refuse_strangers(
            out,
            &super::outdir::run_strangers(out, &folder),
            "the merged run folder",
        )
    {
        problems.push(e.to_string());
    }
}

/// Every case's samples over the shards: each run.json the first shard's (shard
/// excepted), every row readable, every index of the run exactly once.
fn check_samples(shards: &[PathBuf], first: &Summary, problems: &mut Vec<String>) {
    for case in &first.cases {
        let mut id0: Option<CaseIdentity> = None;
        let mut owner: Vec<u32> = Vec::new();
        // (first shard, second shard) → indices in both
        let mut twice: std::collections::BTreeMap<(u32, u32), Vec<u64>> = Default::default();
        let mut readable = true;
        for (k, d) in shards.iter().enumerate() {
            let cdir = d.join(&case.name);
            let id = match store::read::identity(&cdir.join(RUN_JSON))
                .and_then(|id| store::check_format(id.format, &cdir.join(RUN_JSON)).map(|()| id))
            {
                Ok(id) => id,
                Err(e) => {
                    problems.push(e.to_string());
                    readable = false;
                    continue;
                }
            };
            if let Some(i0) = &id0
                && let Some(m) = id.mismatch(i0)
            {
                problems.push(format!(
                    "case `{}` of {} and of {} are not one run: {m}",
                    case.name,
                    d.display(),
                    shards[0].display()
                ));
                readable = false;
                continue;
            }
            let file = CaseFile::new(&cdir);
            let rows =
                store::read::text(&file.csv()).and_then(|text| parse_rows(&text, &id, &file.csv()));
            let rows = match rows {
                Ok(r) => r,
                Err(e) => {
                    problems.push(e.to_string());
                    readable = false;
                    continue;
                }
            };
            if owner.is_empty() {
                owner = vec![u32::MAX; id.samples as usize];
            }
            for r in rows {
                let Some(slot) = owner.get_mut(r.index as usize) else {
                    problems.push(format!(
                        "{}: sample {} is beyond the run's {} samples",
                        file.csv().display(),
                        r.index,
                        id.samples
                    ));
                    continue;
                };
                if *slot != u32::MAX {
                    twice.entry((*slot, k as u32)).or_default().push(r.index);
                } else {
                    *slot = k as u32;
                }
            }
            id0.get_or_insert(id);
        }
        for ((a, b), idx) in &twice {
            let shown: Vec<String> = idx.iter().take(10).map(|i| i.to_string()).collect();
            problems.push(format!(
                "case `{}`: {} samples are in both {} and {} (e.g. {})",
                case.name,
                idx.len(),
                shards[*a as usize].display(),
                shards[*b as usize].display(),
                shown.join(", ")
            ));
        }
        let missing: Vec<usize> = (0..owner.len()).filter(|&i| owner[i] == u32::MAX).collect();
        if readable && !missing.is_empty() {
            let shown: Vec<String> = missing.iter().take(10).map(|i| i.to_string()).collect();
            problems.push(format!(
                "case `{}`: {} of {} samples are missing (e.g. {}); is a shard absent or unfinished?",
                case.name,
                missing.len(),
                owner.len(),
                shown.join(", ")
            ));
        }
    }
}

/// Merge shard folders into `out`. Every input is checked before anything is written: the
/// shards come from the same study, design and overrides, make one split (one count,
/// every index once), are finished, and hold every sample index exactly once; `out` is
/// not another study's run. All problems are listed at once (exit 2) and `out` is left
/// untouched. A folder that holds the shard folders stands for them. The merged cases are
/// analysed once and returned for the report, as [`super::run`] does (the same ending).
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<RunResult, RunError> {
    let Checked {
        shards,
        first,
        study,
    } = check_all(dirs, out)?;
    let dirs = &shards;
    // the study's own report template, only when the study names one (read like
    // `report DIR` reads it: a regular file inside the first shard's folder), before
    // anything is written
    let template = store::run_template(&dirs[0], &study)?;
    fs::create_dir_all(out).map_err(io("cannot create output folder", out))?;
    let _lock = RunLock::acquire(out)?;
    // again under the lock, which `sign` takes too: a signature made since the checks
    super::outdir::refuse_signed(out, "merge into")?;
    store::remove_stale_temporaries(out)?;
    for name in [STUDY_AS_RUN, STUDY_ORIGINAL] {
        let study_text = dirs[0].join(name);
        if study_text.exists() {
            let bytes = store::read::bytes(&study_text)?;
            write_atomic(&out.join(name), &bytes)?;
        }
    }
    let mut cases = Vec::new();
    let mut summaries = Vec::new();
    for case in &first.cases {
        if let Some((id, cs, analysed)) = merge_case(dirs, &case.name, out)? {
            summaries.push(cs);
            cases.push((id, analysed));
        }
    }
    // the shards' copies of the files the study reads (the first shard's; every shard's
    // identity holds the same SHA-256)
    let inputs: Vec<store::InputFile> = {
        let mut v: Vec<store::InputFile> = Vec::new();
        for f in cases
            .iter()
            .flat_map(|(id, _): &(store::CaseIdentity, _)| id.inputs.iter())
        {
            if !v.contains(f) {
                v.push(f.clone());
            }
        }
        v
    };
    super::folder::write_inputs(out, &dirs[0].join(STUDY_ORIGINAL), &inputs)?;
    let provenance = Provenance {
        merged_from: Some(dirs.iter().map(|d| d.display().to_string()).collect()),
        shards: dirs
            .iter()
            .map(|d| store::ShardProvenance {
                dir: d.display().to_string(),
                invocations: read_json::<Provenance>(&d.join(PROVENANCE), "provenance")
                    .map(|p| p.all_invocations())
                    .unwrap_or_default(),
            })
            .collect(),
        program: "wearwork".into(),
        version: env!("CARGO_PKG_VERSION").into(),
        git_commit: Some(env!("WEARWORK_GIT_COMMIT").into()),
        inputs,
        ..Default::default()
    };
    let original =
        store::read::text(&out.join(STUDY_ORIGINAL)).unwrap_or_else(|_| study.text.clone());
    let head = Head {
        study_sha256: first.study_sha256.clone(),
        study_as_run_sha256: first.study_as_run_sha256.clone(),
        design: first.design.clone(),
        seed: first.seed,
        overrides: first.overrides.clone(),
        shard: None,
    };
    let ending = Ending {
        out: out.to_path_buf(),
        study,
        cases,
        summary: Summarised::New(head, summaries),
        traces: true,
        whole: true,
        kernel: LaneKernel::best(),
        pool: None,
    };
    let record = Record {
        original,
        report_date: super::result::report_date(Some(&provenance)),
        provenance: Some(provenance.clone()),
        template: template.clone(),
        computed: 0,
        threads: 0,
        wall_s: f64::NAN,
        timing: Default::default(),
        recomputed: Vec::new(),
    };
    let result = conclude(ending, record)?;
    write_atomic(&out.join(PROVENANCE), &provenance.json()?)?;
    if let Some(text) = &template {
        super::folder::write_template(out, text)?;
    }
    Ok(result)
}

/// What the checks of every input found: the shard folders, the first one's summary and
/// the shards' study as run.
struct Checked {
    shards: Vec<PathBuf>,
    first: Summary,
    study: ValidStudy,
}

/// Every input checked before anything is written ([`merge`]); all problems at once.
fn check_all(dirs: &[PathBuf], out: &Path) -> Result<Checked, RunError> {
    if dirs.is_empty() {
        return Err(RunError::Merge("merge: no shard folders given".into()));
    }
    let mut problems = Vec::new();
    let shards = expand(dirs, &mut problems);
    let inputs: Vec<Input> = shards.iter().map(|d| inspect(d, &mut problems)).collect();
    let finished: Vec<(&Path, &Summary)> = inputs
        .iter()
        .filter_map(|i| i.summary.as_ref().map(|s| (i.dir.as_path(), s)))
        .collect();
    check_same(&finished, &mut problems);
    check_split(&inputs, &mut problems);
    let mut loaded = None;
    if let Some(&(d0, first)) = finished.first() {
        check_out(out, dirs, &shards, first, &mut problems);
        loaded = shards_study(d0, &mut problems);
        if problems.is_empty() {
            check_samples(&shards, first, &mut problems);
        }
    }
    if !problems.is_empty() {
        let n = problems.len();
        return Err(RunError::Merge(format!(
            "cannot merge into {}: {n} problem{}; nothing was written:\n  - {}",
            out.display(),
            if n == 1 { "" } else { "s" },
            problems.join("\n  - ")
        )));
    }
    let (Some(study), Some(&(_, first))) = (loaded, finished.first()) else {
        return Err(RunError::Merge("merge: no shard folders given".into()));
    };
    let first = first.clone();
    Ok(Checked {
        shards,
        first,
        study,
    })
}

/// The shards' study as run (the first shard's `study.yaml`), validated; None with the
/// problem when it cannot be.
fn shards_study(d0: &Path, problems: &mut Vec<String>) -> Option<ValidStudy> {
    let study_path = d0.join(STUDY_AS_RUN);
    match store::read::text(&study_path) {
        Ok(text) => {
            match crate::study::load_str(&text, STUDY_AS_RUN).and_then(|l| l.validate_as_run()) {
                Ok(l) => Some(l),
                Err(e) => {
                    problems.push(format!(
                        "{} (the shards' study as run): {e}",
                        study_path.display()
                    ));
                    None
                }
            }
        }
        Err(e) => {
            problems.push(format!(
                "{}: {e}: the shards' study as run is needed for the report",
                study_path.display()
            ));
            None
        }
    }
}

/// One case's rows over the shards, written into `out` (its run.json without a shard,
/// its samples.csv sorted) and analysed; None when no shard holds it.
fn merge_case(
    dirs: &[PathBuf],
    case: &str,
    out: &Path,
) -> Result<Option<(CaseIdentity, CaseSummary, Option<Analysed>)>, RunError> {
    let mut id0: Option<CaseIdentity> = None;
    let mut rows = Vec::new();
    for d in dirs {
        let cdir = d.join(case);
        let id: CaseIdentity = store::read::identity(&cdir.join(RUN_JSON))?;
        let file = CaseFile::new(&cdir);
        let text = store::read::text(&file.csv())?;
        rows.extend(parse_rows(&text, &id, &file.csv())?);
        id0.get_or_insert(id);
    }
    let Some(mut id) = id0 else { return Ok(None) };
    // checked above; a folder changed since is refused, never merged wrong
    rows.sort_by_key(|r| r.index);
    if rows.len() as u64 != id.samples || rows.iter().enumerate().any(|(i, r)| r.index != i as u64)
    {
        return Err(RunError::Merge(format!(
            "case `{case}`: the shards changed while they were merged; merge again"
        )));
    }
    id.shard = None;
    let cdir = out.join(case);
    fs::create_dir_all(&cdir).map_err(io("cannot create output folder", &cdir))?;
    store::remove_stale_temporaries(&cdir)?;
    write_atomic(&cdir.join(RUN_JSON), &id.json()?)?;
    write_atomic(&cdir.join(SAMPLES), &csv_bytes(&id, &rows))?;
    for r in &mut rows {
        r.line = String::new();
    }
    let (cs, an) = analyse_case(&id, &rows);
    Ok(Some((id, cs, an)))
}
