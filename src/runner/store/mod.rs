//! The run folder on disk: what a run writes and how, and the one loader that reads a
//! run folder back.
//!
//! * [`write_atomic`]: every file that is replaced (summary, sorted samples, report, …)
//!   goes through a uniquely named temporary file in the same folder, is flushed and
//!   fsynced, renamed into place, and the folder is fsynced; a failed write leaves the
//!   previous file as it was.
//! * [`csv`]: `samples.csv` (rows, the append-only journal, the case folder's files).
//! * [`RunLock`]: one run at a time writes into a folder (an advisory lock on
//!   `DIR/.wearwork.lock`, released by the operating system when the process ends).
//! * [`CaseIdentity`] and [`Shard`]: what a case's saved samples are (`run.json`).
//! * [`files`]: `summary.json` and `provenance.json`.
//! * [`units`]: the one table of display units of the outputs (mW, mm, °, …) and the
//!   unit-suffixed names of the columns.
//! * [`dictionary`]: `columns.json`, the name, unit and meaning of every CSV column and
//!   every summary.json key, generated from one table.
//! * [`FORMAT`]: the run folder's format; a folder of another format is refused.
//! * [`folder`]: the loader of a complete run folder ([`load_run`]).
//! * [`manifest`]: the SHA-256 of every file of a folder for `sign` and `verify`
//!   (regular files only, links never followed, bounded), and the safe reading of a file.
//! * [`supports`]: the supports' names in the files (the wear specimen's, the columns
//!   of each support, which names can suffix a column).
//! * [`names`]: the name of every file wearwork writes in a run folder.
//! * [`signoff`]: a signed folder's `signoff.json` (its types, read safely, its chain,
//!   keys and seal checked, the block's signing rules), and what a manifest leaves out.
//! * [`read`]: every read of a run folder's file (no link followed, no FIFO, device or
//!   socket, at most a cap per kind of file, UTF-8 checked at its line).
//! * [`hooks`]: the fault-test seam (crash, pause, full disk), compiled only with the
//!   `fault-hooks` feature that the test suite turns on; a release build has none.

pub mod casefile;
pub mod csv;
pub mod dictionary;
pub mod error;
pub mod files;
pub mod folder;
pub mod hooks;
pub mod manifest;
pub mod names;
pub mod range;
pub mod read;
pub mod runs;
pub mod signoff;
pub mod supports;
pub mod temporary;
pub mod units;

pub use error::{StoreError, io};
pub use files::{
    CaseSummary, DtAutoProvenance, Invocation, Provenance, ShardProvenance, Summary, SweepAxis,
    SweepPoint, SweepSummary, WbarStats, utc_now, utc_string,
};
pub use folder::{SavedCase, SavedRun, load_run, run_template};
pub use names::{STUDY_AS_RUN, STUDY_ORIGINAL};
pub use read::{json_error, read_json};

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Pretty JSON with a trailing newline; a value that cannot be serialised is an error,
/// never an empty file.
pub fn json_bytes<T: Serialize + ?Sized>(what: &str, value: &T) -> Result<Vec<u8>, StoreError> {
    let mut v = serde_json::to_vec_pretty(value).map_err(|source| StoreError::Json {
        what: what.to_string(),
        source,
    })?;
    v.push(b'\n');
    Ok(v)
}

/// The suffix of the temporary files of [`write_atomic`]: `.NAME.<random>.tmp`
/// ([`temporary`]).
const TMP_SUFFIX: &str = temporary::SUFFIX;

/// Write a file atomically: a uniquely named temporary file in the same folder, written,
/// fsynced, renamed over `path`, then the folder fsynced (so the rename survives a power
/// cut). On failure (disk full, no permission) the temporary file is removed and `path`
/// keeps its previous content, if it had any.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), StoreError> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    write_atomic_with(path, bytes, |f, b| hooks::write_file(&name, f, b))
}

/// [`write_atomic`] with the function that writes the bytes into the temporary file (the
/// seam of the fault tests: a writer that fails like a full disk).
pub fn write_atomic_with(
    path: &Path,
    bytes: &[u8],
    write: impl FnOnce(&mut fs::File, &[u8]) -> std::io::Result<()>,
) -> Result<(), StoreError> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let prefix = format!(".{name}.");
    let mut builder = tempfile::Builder::new();
    builder
        .prefix(&prefix)
        .suffix(TMP_SUFFIX)
        .rand_bytes(temporary::RANDOM_CHARS);
    // the mode a plain `File::create` gives (0666 less the umask: readable by the lab),
    // not tempfile's owner-only 0600
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(fs::Permissions::from_mode(0o666));
    }
    let mut tmp = builder
        .tempfile_in(dir)
        .map_err(io("cannot create a temporary file for", path))?;
    let written = write(tmp.as_file_mut(), bytes).and_then(|()| tmp.as_file().sync_all());
    if let Err(e) = written {
        // dropping `tmp` removes the temporary file
        return Err(io("cannot write", path)(e));
    }
    tmp.persist(path)
        .map_err(|e| io("cannot rename into place", path)(e.error))?;
    sync_folder(dir).map_err(io("cannot sync the folder of", path))
}

/// fsync a folder, so that a rename or a new file in it is on disk.
fn sync_folder(dir: &Path) -> std::io::Result<()> {
    #[cfg(unix)]
    {
        fs::File::open(dir)?.sync_all()
    }
    #[cfg(not(unix))]
    {
        let _ = dir;
        Ok(())
    }
}

/// Remove the temporary files that a process killed inside [`write_atomic`] left in
/// `dir` (only while holding the folder's [`RunLock`]: no other run is writing there):
/// exactly the names wearwork makes ([`temporary::is_temporary`]), regular files only.
pub fn remove_stale_temporaries(dir: &Path) -> Result<(), StoreError> {
    let Ok(entries) = fs::read_dir(dir) else {
        return Ok(());
    };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let regular = fs::symlink_metadata(e.path()).is_ok_and(|m| m.is_file());
        if temporary::is_temporary(&name) && regular {
            fs::remove_file(e.path()).map_err(io("cannot remove", &e.path()))?;
        }
    }
    Ok(())
}

/// The lock of a run folder: held while a run or a merge writes into it.
#[derive(Debug)]
pub struct RunLock {
    file: Option<fs::File>,
    path: PathBuf,
}

impl RunLock {
    /// Take the lock of `dir` (which must exist), or refuse at once when another process
    /// holds it ([`StoreError::Locked`]).
    pub fn acquire(dir: &Path) -> Result<RunLock, StoreError> {
        let path = dir.join(names::LOCK);
        // a run that ends removes the file before the operating system drops its lock: a
        // lock taken on a file that is no longer the one at `path` is taken again
        for _ in 0..8 {
            let mut o = fs::OpenOptions::new();
            o.create(true).truncate(false).write(true);
            // never through a symbolic link (it would write "pid N" into the file it
            // names), never waiting on a FIFO
            #[cfg(unix)]
            {
                use std::os::unix::fs::OpenOptionsExt;
                o.custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK);
            }
            let file = o.open(&path).map_err(io("cannot create", &path))?;
            // "pid N" is written into it: never into a file with other names
            manifest::refuse_hard_linked(&path, &file)?;
            match file.try_lock() {
                Ok(()) => {}
                Err(fs::TryLockError::WouldBlock) => {
                    return Err(StoreError::Locked {
                        dir: dir.display().to_string(),
                    });
                }
                Err(fs::TryLockError::Error(e)) => return Err(io("cannot lock", &path)(e)),
            }
            if !same_file(&file, &path) {
                continue;
            }
            let mut lock = RunLock {
                file: Some(file),
                path,
            };
            if let Some(f) = lock.file.as_mut() {
                // who holds it, for a person looking at the folder
                let _ = writeln!(f, "pid {}", std::process::id());
            }
            return Ok(lock);
        }
        Err(StoreError::Locked {
            dir: dir.display().to_string(),
        })
    }
}

/// Whether the open `file` is the file at `path` now (not one removed since it was opened).
fn same_file(file: &fs::File, path: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        match (file.metadata(), fs::metadata(path)) {
            (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
            _ => false,
        }
    }
    #[cfg(not(unix))]
    {
        let _ = (file, path);
        true
    }
}

impl Drop for RunLock {
    fn drop(&mut self) {
        // the file goes first, so the folder holds only the run's own files afterwards; a
        // crash leaves it behind unlocked, and the next run takes it
        let _ = fs::remove_file(&self.path);
        drop(self.file.take());
    }
}

/// A shard: this run does the indices i with i % count == index.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// Which shard, from 0.
    pub index: u64,
    /// How many shards.
    pub count: u64,
}

impl Shard {
    /// `I/N` with 0 ≤ I < N.
    pub fn parse(s: &str) -> Result<Shard, String> {
        let (i, n) = s.split_once('/').ok_or_else(|| {
            format!("--shard {s}: expected I/N, e.g. 0/4 (shard I of N, counted from 0)")
        })?;
        let index: u64 = i
            .trim()
            .parse()
            .map_err(|_| format!("--shard {s}: `{i}` is not a number"))?;
        let count: u64 = n
            .trim()
            .parse()
            .map_err(|_| format!("--shard {s}: `{n}` is not a number"))?;
        if count == 0 {
            return Err(format!("--shard {s}: the shard count N must be at least 1"));
        }
        if index >= count {
            return Err(format!(
                "--shard {s}: the shard index must be from 0 to N-1 (here 0 to {})",
                count - 1
            ));
        }
        Ok(Shard { index, count })
    }

    /// Whether sample `i` belongs to this shard.
    pub fn contains(&self, i: u64) -> bool {
        i % self.count == self.index
    }

    /// "shard 1/4", or "unsharded" for `None`, for messages.
    pub fn words(s: Option<Shard>) -> String {
        match s {
            Some(s) => format!("shard {s}"),
            None => "unsharded".into(),
        }
    }
}

/// `I/N`, as `--shard` takes it.
impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// The format of the run folders this version writes and reads (`format` in run.json,
/// summary.json and columns.json). 2: one table of display units (W̄ in mW, lengths in
/// mm, …) and unit-suffixed names; a folder without the key is of format 1 (W̄ in W,
/// lengths in m, bare names) and is refused rather than read in the wrong units.
pub const FORMAT: u32 = 2;

/// Refuse a file of another run-folder format than [`FORMAT`] (`found`; 1 when the file
/// has no `format` key), naming it and saying what to do.
pub fn check_format(found: u32, path: &Path) -> Result<(), StoreError> {
    if found == FORMAT {
        return Ok(());
    }
    let found = found.max(1);
    let what = if found < FORMAT {
        "an older"
    } else {
        "a newer"
    };
    Err(StoreError::Mismatch(format!(
        "{}: written by {what} wearwork (run-folder format {found}; this version reads format {FORMAT}: W̄ in mW, lengths in mm, column names with their units); run the study again into a new --out folder, or delete this one",
        path.display()
    )))
}

/// The run-folder format of a file without a `format` key: 1.
fn format_1() -> u32 {
    1
}

/// What a case's saved samples are (DIR/<case>/run.json).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseIdentity {
    /// The run-folder format ([`FORMAT`]; 1 in a file without it).
    #[serde(default = "format_1")]
    pub format: u32,
    /// The study's name.
    pub study: String,
    /// SHA-256 of the study's text.
    pub study_sha256: String,
    /// The case's name.
    pub case: String,
    /// The sampling design.
    pub design: crate::sampling::Design,
    /// The sampling seed.
    pub seed: u64,
    /// Samples of the whole run (all shards).
    pub samples: u64,
    /// Command-line overrides, `NAME=VALUE`, in the order given.
    pub overrides: Vec<String>,
    /// The CSV header (names with their units: `g_mm`).
    pub columns: Vec<String>,
    /// The random variables as the study names them (`g`), in the order of their columns
    /// (the analysis and the expectations name them so).
    pub variables: Vec<String>,
    /// The variables named by a short name the case declares (`cases[].names`), each
    /// with the study path it stands for (`gg`, `supports.guide.gap`): their columns'
    /// units and meanings are the path's. Absent when the case declares none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub names: Vec<(String, String)>,
    /// The files the case reads besides the study (a measured drive's force history),
    /// each with its SHA-256: a changed file is another run. Absent when there are none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub inputs: Vec<InputFile>,
    /// The shard these samples are, if any.
    pub shard: Option<Shard>,
    /// The study's analysis settings (so that `merge` analyses as the run would).
    pub analysis: crate::analysis::AnalysisSettings,
    /// What computes a sample: the rig, or an analytic test model.
    pub model: ModelKind,
    /// A random drive's force realisations per parameter set R (`samples` = N × R, run
    /// s being set s / R, realisation s % R); absent (1) for one.
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub realisations: u64,
}

fn one() -> u64 {
    1
}

fn is_one(r: &u64) -> bool {
    *r == 1
}

impl CaseIdentity {
    /// Realisations per parameter set (at least 1).
    pub fn r(&self) -> u64 {
        self.realisations.max(1)
    }

    /// Parameter sets N (`samples` / R).
    pub fn sets(&self) -> u64 {
        self.samples / self.r()
    }

    /// Run `index`'s parameter set and realisation: (index / R, index % R).
    pub fn run_of(&self, index: u64) -> (u64, u64) {
        (index / self.r(), index % self.r())
    }
}

/// A file a case reads besides the study, as the study names it, with its SHA-256.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct InputFile {
    /// The key that names it (`drive.measured.file`).
    pub key: String,
    /// The path as the study writes it (relative to the study file).
    pub file: String,
    /// SHA-256 of its bytes (hex).
    pub sha256: String,
}

impl InputFile {
    /// The input files of a resolved case: its measured drive's history.
    pub fn of_case(rc: &crate::study::ResolvedCase) -> Vec<InputFile> {
        match (&rc.study.drive.measured, &rc.record) {
            (Some(m), Some(r)) => vec![InputFile {
                key: "drive.measured.file".into(),
                file: m.file.clone(),
                sha256: r.sha256.clone(),
            }],
            _ => Vec::new(),
        }
    }

    /// `file (SHA-256 …)` of each, for messages.
    pub fn words(list: &[InputFile]) -> String {
        list.iter()
            .map(|f| format!("{} (SHA-256 {})", f.file, f.sha256))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

impl CaseIdentity {
    /// The first field that differs from `other` (shard excluded), for messages.
    pub fn mismatch(&self, other: &CaseIdentity) -> Option<String> {
        self.mismatch_labelled(other, "here", "there")
    }

    /// [`mismatch`](Self::mismatch) with the words that name `self` and `other` in the
    /// message, e.g. "in this run" and "in the saved samples".
    pub fn mismatch_labelled(
        &self,
        other: &CaseIdentity,
        this: &str,
        that: &str,
    ) -> Option<String> {
        let pairs = [
            ("study", self.study.clone(), other.study.clone()),
            (
                "study SHA-256",
                self.study_sha256.clone(),
                other.study_sha256.clone(),
            ),
            ("case", self.case.clone(), other.case.clone()),
            (
                "design",
                self.design.as_str().to_string(),
                other.design.as_str().to_string(),
            ),
            ("seed", self.seed.to_string(), other.seed.to_string()),
            (
                "realisations per parameter set",
                self.r().to_string(),
                other.r().to_string(),
            ),
            (
                "sample count",
                self.samples.to_string(),
                other.samples.to_string(),
            ),
            (
                "--set overrides",
                self.overrides.join(" "),
                other.overrides.join(" "),
            ),
            ("columns", self.columns.join(","), other.columns.join(",")),
            (
                "input files",
                InputFile::words(&self.inputs),
                InputFile::words(&other.inputs),
            ),
            (
                "model",
                self.model.as_str().to_string(),
                other.model.as_str().to_string(),
            ),
            (
                "analysis settings",
                settings_json(&self.analysis),
                settings_json(&other.analysis),
            ),
        ];
        pairs
            .into_iter()
            .find(|(_, a, b)| a != b)
            .map(|(what, a, b)| format!("{what} differs (`{a}` {this}, `{b}` {that})"))
    }

    /// The run.json bytes.
    pub fn json(&self) -> Result<Vec<u8>, StoreError> {
        json_bytes("run.json", self)
    }
}

/// Analysis settings as JSON, for a message.
fn settings_json(a: &crate::analysis::AnalysisSettings) -> String {
    serde_json::to_string(a).unwrap_or_else(|e| format!("<{e}>"))
}

/// What computes a case's samples (`model` in run.json).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ModelKind {
    /// The tube–support dynamics of the study's rig: the response is W̄ (mW), each sample
    /// has a regime.
    Rig,
    /// The Ishigami function (a test of the sensitivity code).
    Ishigami,
    /// Sobol's G function (a test of the sensitivity code).
    SobolG,
    /// The drift verification model (W̄ a closed-form function of the gap).
    DriftCheck,
}

impl ModelKind {
    /// The kind of a study's model.
    pub fn of(m: &crate::study::schema::Model) -> ModelKind {
        use crate::study::schema::Model;
        match m {
            Model::Rig => ModelKind::Rig,
            Model::Ishigami(_) => ModelKind::Ishigami,
            Model::SobolG(_) => ModelKind::SobolG,
            Model::DriftCheck(_) => ModelKind::DriftCheck,
        }
    }

    /// The name in run.json.
    pub fn as_str(self) -> &'static str {
        match self {
            ModelKind::Rig => "rig",
            ModelKind::Ishigami => "ishigami",
            ModelKind::SobolG => "sobol_g",
            ModelKind::DriftCheck => "drift_check",
        }
    }

    /// Whether the response is a wear work rate W̄ with a motion regime per sample (the
    /// rig), or a dimensionless test value.
    pub fn is_wear_rate(self) -> bool {
        matches!(self, ModelKind::Rig)
    }
}

/// SHA-256 of some bytes (the study's exact text), hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    let d = Sha256::digest(bytes);
    d.iter().map(|b| format!("{b:02x}")).collect()
}

#[cfg(test)]
mod tests {
    use super::casefile::Journal;
    use super::csv::{Row, parse_rows};
    use super::*;
    use std::io::Write;
    use std::path::PathBuf;
    use std::sync::{Arc, Mutex};

    /// A disk with room for `room` bytes: writes store what fits, then fail with ENOSPC.
    struct FullDisk {
        stored: Arc<Mutex<Vec<u8>>>,
        room: usize,
    }

    impl Write for FullDisk {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            let mut s = self.stored.lock().unwrap();
            let n = buf.len().min(self.room - s.len());
            if n == 0 && !buf.is_empty() {
                return Err(std::io::Error::from_raw_os_error(28));
            }
            s.extend_from_slice(&buf[..n]);
            Ok(n)
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("wearwork-unit-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_failed_atomic_write_keeps_the_previous_file() {
        let d = scratch("atomic");
        let path = d.join("summary.json");
        fs::write(&path, b"{\"old\": true}\n").unwrap();
        let stored = Arc::new(Mutex::new(Vec::new()));
        let e = write_atomic_with(&path, &[b'x'; 1000], |f, b| {
            let mut disk = FullDisk {
                stored: stored.clone(),
                room: 100,
            };
            disk.write_all(b)?;
            f.write_all(&stored.lock().unwrap())
        })
        .unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains(&path.display().to_string())
                && msg.contains("No space left on device (os error 28)"),
            "{msg}"
        );
        assert!(
            matches!(e, StoreError::Io { .. }),
            "an I/O failure, not bad input"
        );
        assert_eq!(fs::read(&path).unwrap(), b"{\"old\": true}\n");
        let left: Vec<_> = fs::read_dir(&d).unwrap().collect();
        assert_eq!(
            left.len(),
            1,
            "the temporary file was not removed: {left:?}"
        );
        // and the same write with room succeeds
        write_atomic(&path, b"new\n").unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"new\n");
        let _ = fs::remove_dir_all(&d);
    }

    #[test]
    fn an_atomic_write_into_a_missing_folder_names_the_file() {
        let d = scratch("missing-folder");
        let path = d.join("no").join("such").join("run.json");
        let e = write_atomic(&path, b"{}").unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.starts_with("cannot create ")
                && msg.contains("run.json")
                && msg.contains("No such file or directory"),
            "{msg}"
        );
        assert!(matches!(e, StoreError::Io { .. }));
        let _ = fs::remove_dir_all(&d);
    }

    /// A file written atomically is readable as a plain `File::create` would make it
    /// (0666 less the umask), not owner-only like a temporary file: a report is shared.
    #[cfg(unix)]
    #[test]
    fn an_atomic_write_has_the_usual_permissions() {
        use std::os::unix::fs::PermissionsExt;
        let d = scratch("mode");
        let plain = d.join("plain.txt");
        fs::write(&plain, b"x").unwrap();
        let atomic = d.join("atomic.txt");
        write_atomic(&atomic, b"x").unwrap();
        let mode = |p: &Path| fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&atomic), mode(&plain), "{:o}", mode(&atomic));
        assert_ne!(
            mode(&atomic) & 0o044,
            0,
            "not readable by the group or others"
        );
        let _ = fs::remove_dir_all(&d);
    }

    /// One lock per folder: a second taker is refused while the first holds it (another
    /// open of the file, as another process would have), the file goes with the holder,
    /// and the folder can be locked again afterwards.
    #[test]
    fn a_folder_is_locked_once() {
        let d = scratch("lock");
        let a = RunLock::acquire(&d).unwrap();
        let e = RunLock::acquire(&d).unwrap_err();
        assert!(matches!(e, StoreError::Locked { .. }), "{e}");
        assert!(
            e.to_string().contains("in use by another wearwork run"),
            "{e}"
        );
        assert!(d.join(".wearwork.lock").exists());
        drop(a);
        assert!(
            !d.join(".wearwork.lock").exists(),
            "the lock file outlives its run"
        );
        let b = RunLock::acquire(&d).unwrap();
        drop(b);
        let _ = fs::remove_dir_all(&d);
    }

    fn identity(samples: u64) -> CaseIdentity {
        let columns = vec!["index".to_string(), "x".into(), "y".into(), "error".into()];
        CaseIdentity {
            format: FORMAT,
            study: "s".into(),
            study_sha256: "0".into(),
            case: "c".into(),
            design: crate::sampling::Design::Mc,
            seed: 0,
            samples,
            overrides: vec![],
            columns,
            variables: vec!["x".into()],
            names: Vec::new(),
            inputs: Vec::new(),
            shard: None,
            analysis: Default::default(),
            model: ModelKind::Ishigami,
            realisations: 1,
        }
    }

    /// A journal on a disk that fills up: the append that overflows fails with the file's
    /// name and the OS error, the rows before it stay parseable, and the cut row is the
    /// one a resume drops and computes again.
    #[test]
    fn a_full_disk_while_appending_keeps_the_rows_before() {
        let id = identity(10);
        let header = id.columns.join(",") + "\n";
        let rows: Vec<Row> = (0..10)
            .map(|i| Row::analytic(i, vec![0.1 * i as f64], i as f64 * 1.5))
            .collect();
        let room = header.len() + rows[..4].iter().map(|r| r.line.len() + 1).sum::<usize>() + 7;
        let stored = Arc::new(Mutex::new(header.clone().into_bytes()));
        let path = Path::new("out/c/samples.csv");
        let mut j = Journal::new(
            Box::new(FullDisk {
                stored: stored.clone(),
                room,
            }),
            path,
        );
        for r in &rows[..4] {
            j.append(r).unwrap();
        }
        let e = j.append(&rows[4]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "cannot append to out/c/samples.csv: No space left on device (os error 28)"
        );
        assert!(matches!(e, StoreError::Io { .. }));
        let text = String::from_utf8(stored.lock().unwrap().clone()).unwrap();
        assert!(!text.ends_with('\n'), "the overflowing row is cut: {text}");
        let back = parse_rows(&text, &id, path).unwrap();
        assert_eq!(back, rows[..4].to_vec());
    }
}
