//! The one guard of every single-file output (docs/RUN-FOLDER.md, "Single files"):
//! `report --pdf FILE`, `simulate --history FILE`, `init --out FILE` and `keygen --out
//! FILE` (and `FILE.pub`). As the `--out` folder guard (`runner::outdir`) does for
//! folders, it refuses, before anything is computed (exit code 2: `RunError::Options`):
//!
//! * a path **inside a wearwork folder**: any folder from the file's up to the root that
//!   holds one of [`MARKERS`] (a run folder's `summary.json`, a case's `run.json`, a
//!   signed folder's `signoff.json`, …): a PDF over `samples.csv` or `signoff.json`
//!   would destroy the folder (and a signed one's signatures);
//! * the **study file** given to the command (and any file that is one of the command's
//!   inputs);
//! * anything that is **not a regular file**: a folder, a symbolic link (dangling or not:
//!   it would write where it points), a FIFO, a device, a socket — and a path whose
//!   folder does not exist or is not a folder;
//! * an **existing file** wearwork did not write: a history CSV is replaced when it
//!   starts with its header line; a PDF or a study file only with `--force`, and only
//!   when it is of the kind the command writes ([`Kind`]: a PDF starts with `%PDF-`). wearwork cannot tell a PDF it printed from another
//!   (Chromium's metadata is Chromium's, not wearwork's), so it never replaces one
//!   unasked; and even asked it never replaces a file of another kind (`--pdf s.yaml
//!   --force` is refused).
//!
//! [`write`] checks again just before the file is put in place (the atomic write renames
//! a temporary file over it): a path that became a link, a device or anything but a
//! regular file since is refused, so a rename never replaces a device node.

use crate::runner::RunError;
use std::path::{Path, PathBuf};

/// The files whose presence makes a folder one of wearwork's (a run folder, a case
/// folder, a signed, unfinished, comparison or calibration folder): no single-file
/// output is written inside one.
pub const MARKERS: [&str; 7] = [
    "summary.json",
    "run.json",
    "signoff.json",
    "study-original.yaml",
    ".wearwork.lock",
    "compare.json",
    "calibration.json",
];

/// What a command writes, and so which existing file `--force` may replace.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// `report --pdf`: a PDF (an existing file that starts with `%PDF-`).
    Pdf,
    /// `simulate --history`: the history CSV (an existing file that starts with its
    /// header line, the argument).
    History(&'static str),
    /// `init --out`: a study file (any existing regular file, with `--force`).
    Study,
    /// `keygen --out`: a key file (never replaced, `--force` or not).
    Key,
    /// `init --drive measured`: the example force record beside the study (any existing
    /// regular file, with `--force`).
    Record,
}

impl Kind {
    fn what(self) -> &'static str {
        match self {
            Kind::Pdf => "a PDF",
            Kind::History(_) => "a history CSV of `wearwork simulate`",
            Kind::Study => "a study file",
            Kind::Key => "a key file",
            Kind::Record => "a force record CSV",
        }
    }

    /// Whether the existing file's first KiB `head` shows wearwork wrote it, so that it is
    /// replaced without `--force`: a history CSV (its header line). A PDF cannot be told
    /// from another one (its metadata is the browser's), nor a study or key file.
    fn is_recognised(self, head: &[u8]) -> bool {
        matches!(self, Kind::History(header) if head.starts_with(header.as_bytes()))
    }

    /// Whether the existing `bytes` (its first KiB) are of this kind.
    fn is_of_kind(self, head: &[u8]) -> bool {
        match self {
            Kind::Pdf => head.starts_with(b"%PDF-"),
            Kind::History(header) => head.starts_with(header.as_bytes()),
            Kind::Study | Kind::Record => true,
            Kind::Key => false,
        }
    }
}

/// One output file to check: the option that names it, the path, what it is.
pub struct Target<'a> {
    /// The option, for messages (`--pdf`).
    pub flag: &'a str,
    /// The file.
    pub path: &'a Path,
    /// What the command writes there.
    pub kind: Kind,
    /// `--force`: an existing file of the kind may be replaced.
    pub force: bool,
    /// The command's inputs (the study file, …): never the output.
    pub inputs: &'a [&'a Path],
}

fn refuse(t: &Target, why: String) -> RunError {
    RunError::Options(format!("{} {}: {why}", t.flag, t.path.display()))
}

/// The nearest wearwork folder (one holding a [`MARKERS`] file) at `dir` or above it.
fn wearwork_folder(dir: &Path) -> Option<(PathBuf, &'static str)> {
    let mut p = Some(dir);
    while let Some(d) = p {
        if let Some(m) = MARKERS
            .iter()
            .find(|m| std::fs::symlink_metadata(d.join(m)).is_ok())
        {
            return Some((d.to_path_buf(), m));
        }
        p = d.parent();
    }
    None
}

/// What a file that is not a regular file, a folder or a link is.
fn special(ft: &std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if ft.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if ft.is_socket() {
            return "a socket";
        }
        if ft.is_block_device() || ft.is_char_device() {
            return "a device";
        }
    }
    let _ = ft;
    "not a regular file"
}

/// The metadata of the target when it exists as a regular file; None when it does not
/// exist; refused when it is a link (dangling or not), a folder or a special file.
fn existing(t: &Target) -> Result<Option<std::fs::Metadata>, RunError> {
    Ok(match std::fs::symlink_metadata(t.path) {
        Err(_) => None,
        Ok(m) if m.file_type().is_symlink() => {
            let to = std::fs::read_link(t.path)
                .map(|t| t.display().to_string())
                .unwrap_or_default();
            let dangling = if std::fs::metadata(t.path).is_err() {
                ", which leads nowhere"
            } else {
                ""
            };
            return Err(refuse(
                t,
                format!(
                    "is a symbolic link (to {to}{dangling}): wearwork writes a file itself, never where a link points; give the path of the file"
                ),
            ));
        }
        Ok(m) if m.is_dir() => {
            return Err(refuse(
                t,
                format!("is a folder; give the path of {} to write", t.kind.what()),
            ));
        }
        Ok(m) if !m.is_file() => {
            return Err(refuse(
                t,
                format!(
                    "is {}, not a regular file: wearwork writes regular files only",
                    special(&m.file_type())
                ),
            ));
        }
        Ok(m) => Some(m),
    })
}

/// Refuse (exit code 2) an output file that may not be written (the rules above);
/// Ok(true) when a file of the kind exists and `--force` allows replacing it.
pub fn check(t: &Target) -> Result<bool, RunError> {
    let path = t.path;
    if path.as_os_str().is_empty() || path.to_string_lossy().ends_with('/') {
        return Err(refuse(t, "names a folder, not a file".into()));
    }
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let folder = match std::fs::metadata(&parent) {
        Ok(m) if m.is_dir() => parent.canonicalize().unwrap_or(parent.clone()),
        Ok(_) => {
            return Err(refuse(t, format!("{} is not a folder", parent.display())));
        }
        Err(_) => {
            return Err(refuse(
                t,
                format!(
                    "its folder {} does not exist (create it first)",
                    parent.display()
                ),
            ));
        }
    };
    let existing = existing(t)?;
    if let Some((dir, marker)) = wearwork_folder(&folder) {
        return Err(refuse(
            t,
            format!(
                "is inside the wearwork folder {} (it holds {marker}): wearwork never writes a single file into a run, comparison or calibration folder (it would replace or add to the folder's files); write it elsewhere",
                dir.display()
            ),
        ));
    }
    let target = folder.join(path.file_name().unwrap_or_default());
    for i in t.inputs {
        if i.canonicalize().is_ok_and(|c| c == target) {
            return Err(refuse(
                t,
                format!(
                    "is the command's input {}: wearwork never writes over what it reads",
                    i.display()
                ),
            ));
        }
    }
    let Some(_) = existing else {
        return Ok(false);
    };
    if t.kind == Kind::Key {
        return Err(refuse(
            t,
            "exists; `wearwork keygen` never replaces a file (a key replaced is a signer lost): give another --out FILE".into(),
        ));
    }
    let head = first_bytes(path);
    if t.kind.is_recognised(&head) {
        // wearwork's own file (a history CSV by its header line): replaced
        return Ok(true);
    }
    if let Kind::History(_) = t.kind {
        return Err(refuse(
            t,
            format!(
                "exists and is not {} (its header line): wearwork replaces only a file it wrote; give another path",
                t.kind.what()
            ),
        ));
    }
    if !t.force {
        return Err(refuse(
            t,
            format!(
                "exists; wearwork does not replace a file it cannot tell it wrote: give another path, or --force to replace {}",
                t.kind.what()
            ),
        ));
    }
    if !t.kind.is_of_kind(&head) {
        return Err(refuse(
            t,
            format!(
                "exists and is not {}: --force replaces only a file of the kind this command writes",
                t.kind.what()
            ),
        ));
    }
    Ok(true)
}

/// The first KiB of a regular file (empty when it cannot be read without waiting).
fn first_bytes(path: &Path) -> Vec<u8> {
    use std::io::Read;
    let mut o = std::fs::OpenOptions::new();
    o.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        o.custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK);
    }
    let mut head = Vec::new();
    if let Ok(f) = o.open(path) {
        let _ = f.take(1024).read_to_end(&mut head);
    }
    head
}

/// Write `bytes` to the target checked by [`check`]: the path checked again (it must
/// still be missing or a regular file, never a link or a device), then written
/// atomically (a temporary file beside it, renamed into place).
pub fn write(t: &Target, bytes: &[u8]) -> Result<(), RunError> {
    if let Ok(m) = std::fs::symlink_metadata(t.path)
        && !m.file_type().is_file()
    {
        return Err(refuse(
            t,
            "is no longer a regular file (it changed while wearwork worked): nothing was written"
                .into(),
        ));
    }
    crate::runner::store::write_atomic(t.path, bytes)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn target(p: &Path, kind: Kind, force: bool) -> Target<'_> {
        Target {
            flag: "--pdf",
            path: p,
            kind,
            force,
            inputs: &[],
        }
    }

    #[test]
    fn existing_files_are_replaced_only_when_forced_and_of_the_kind() {
        let d = tempfile::tempdir().unwrap();
        let pdf = d.path().join("a.pdf");
        assert!(!check(&target(&pdf, Kind::Pdf, false)).unwrap());
        std::fs::write(&pdf, b"%PDF-1.4\n").unwrap();
        let e = check(&target(&pdf, Kind::Pdf, false)).unwrap_err();
        assert!(e.to_string().contains("--force"), "{e}");
        assert!(check(&target(&pdf, Kind::Pdf, true)).unwrap());
        let yaml = d.path().join("s.yaml");
        std::fs::write(&yaml, b"name: x\n").unwrap();
        let e = check(&target(&yaml, Kind::Pdf, true)).unwrap_err();
        assert!(e.to_string().contains("is not a PDF"), "{e}");
        assert!(matches!(e, RunError::Options(_)), "exit 2: {e}");
        let e = check(&target(d.path(), Kind::Pdf, true)).unwrap_err();
        assert!(e.to_string().contains("is a folder"), "{e}");
        let e = check(&target(&d.path().join("no/x.pdf"), Kind::Pdf, true)).unwrap_err();
        assert!(e.to_string().contains("does not exist"), "{e}");
    }
}
