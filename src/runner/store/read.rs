//! Every read of a run folder's file goes through here (docs/RUN-FOLDER.md, "Reading a
//! folder"): one open that never follows a symbolic link and never waits (a FIFO opens at
//! once and is refused, as are a device and a socket: [`super::manifest::open_regular`],
//! the manifest's own open), then at most the file's cap ([`cap_of`]) read, and text
//! checked to be UTF-8 (a byte that is not is named with its line and offset).
//!
//! Each refusal is bad input (exit code 2) naming the file; a file that is missing is the
//! operating system's "not found" as before (the callers that expect a file say what it
//! should have been), and any other failure to read is the machine's (exit code 1).
//!
//! The caps, by the file's name (the largest a wearwork run of the largest case writes,
//! with room; what is beyond is not a file wearwork wrote):
//!
//! | file | cap |
//! |---|---|
//! | `samples.csv` | 8 GiB (10 million samples, the most a case may have, are about 3 GB) |
//! | `summary.json` | 1 GiB |
//! | `study.yaml`, `study-original.yaml` | 16 MiB (a study's own cap, [`crate::study::MAX_STUDY_BYTES`]) |
//! | `run.json` | 16 MiB |
//! | `columns.json`, `provenance.json`, `signoff.json`, `drift.csv` | 64 MiB |
//! | `templates/report.html` | 1 MiB (a template's own cap) |
//! | anything else (`compare.json`, `calibration.json`, `point.json`, …) | 256 MiB |

use super::{StoreError, manifest};
use std::path::Path;

/// The cap of `samples.csv`.
pub const SAMPLES_CAP: u64 = 8 << 30;
/// The cap of `summary.json`.
pub const SUMMARY_CAP: u64 = 1 << 30;
/// The cap of `run.json`.
pub const RUN_JSON_CAP: u64 = 16 << 20;
/// The cap of `columns.json`, `provenance.json`, `signoff.json` and `drift.csv`.
pub const SMALL_CAP: u64 = 64 << 20;
/// The cap of a file not named above.
pub const OTHER_CAP: u64 = 256 << 20;

/// The most wearwork reads of a run folder's file named `name` (its last component).
pub fn cap_of(name: &str) -> u64 {
    match name {
        "samples.csv" => SAMPLES_CAP,
        "summary.json" => SUMMARY_CAP,
        "run.json" => RUN_JSON_CAP,
        super::STUDY_AS_RUN | super::STUDY_ORIGINAL => crate::study::MAX_STUDY_BYTES,
        "columns.json" | "provenance.json" | "signoff.json" | "drift.csv" => SMALL_CAP,
        "report.html" => crate::study::template::MAX_TEMPLATE_BYTES,
        _ => OTHER_CAP,
    }
}

fn name_of(path: &Path) -> String {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// The bytes of the run folder's file `path`: a regular file, opened without following a
/// link and without waiting, at most [`cap_of`] its name.
pub fn bytes(path: &Path) -> Result<Vec<u8>, StoreError> {
    manifest::read_regular(path, cap_of(&name_of(path)))
}

/// [`bytes`] as UTF-8 text; a byte that is not UTF-8 is damage (exit code 2) at its line,
/// with its offset in the file.
pub fn text(path: &Path) -> Result<String, StoreError> {
    utf8(path, bytes(path)?)
}

/// `bytes` of the file `path` as UTF-8 text, or the line and byte offset where it is not.
pub fn utf8(path: &Path, bytes: Vec<u8>) -> Result<String, StoreError> {
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let before = &e.as_bytes()[..at];
        let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
        let line_start = before.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        StoreError::Corrupt {
            path: path.display().to_string(),
            line,
            column: Some(at - line_start + 1),
            what: format!(
                "byte {} of the file (0x{:02X}) is not UTF-8 text (wearwork writes its files as UTF-8)",
                at + 1,
                e.as_bytes()[at]
            ),
        }
    })
}

/// A case's `run.json` read back ([`text`]) and checked against the limits a study's
/// settings keep ([`check_identity`]).
pub fn identity(path: &Path) -> Result<super::CaseIdentity, StoreError> {
    let id = read_json(path, "not a wearwork run description")?;
    check_identity(path, &id)?;
    Ok(id)
}

/// Refuse (exit code 2) a run.json whose numbers a study could not have given: analysis
/// settings beyond the limits of a study's `analysis:` block (docs/STUDY.md "Limits",
/// [`crate::study::limits::analysis_settings`]: a bootstrap of 4 000 000 000 resamples
/// would ask for 96 GB), or a sample count outside 1 to
/// [`crate::study::limits::MAX_SAMPLES`].
pub fn check_identity(path: &Path, id: &super::CaseIdentity) -> Result<(), StoreError> {
    let mut problems = crate::study::limits::analysis_settings(&id.analysis);
    let max = crate::study::limits::MAX_SAMPLES;
    if !(1..=max).contains(&id.samples) {
        problems.push(format!(
            "samples: {} (expected 1 to {max}, the samples a case may have)",
            id.samples
        ));
    }
    if problems.is_empty() {
        return Ok(());
    }
    Err(StoreError::NotOurs {
        path: path.display().to_string(),
        what: "settings no study can have".into(),
        detail: format!(
            "{}; a run.json holds the settings of the study as run (was it edited?): run the study again into a new --out folder",
            problems.join("; ")
        ),
    })
}

/// Read a JSON file that wearwork wrote; `what` names it in the message when it is not
/// (with the line and column where reading stopped).
pub fn read_json<T: serde::de::DeserializeOwned>(p: &Path, what: &str) -> Result<T, StoreError> {
    let text = text(p)?;
    serde_json::from_str(&text).map_err(|e| json_error(p, what, &e))
}

/// [`StoreError::NotOurs`] for a JSON text at `p` that does not read: `path:line:column`
/// (where the parser stopped) and the parser's message without its own position.
pub fn json_error(p: &Path, what: &str, e: &serde_json::Error) -> StoreError {
    let detail = e.to_string();
    let (path, detail) = if e.line() > 0 {
        let tail = format!(" at line {} column {}", e.line(), e.column());
        (
            format!("{}:{}:{}", p.display(), e.line(), e.column()),
            detail.strip_suffix(&tail).unwrap_or(&detail).to_string(),
        )
    } else {
        (p.display().to_string(), detail)
    };
    StoreError::NotOurs {
        path,
        what: what.to_string(),
        detail,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_byte_that_is_not_utf8_is_named_with_its_line_and_offset() {
        let e = utf8(
            Path::new("d/c1/samples.csv"),
            b"index,x\n0,1\n2,\xff\n".to_vec(),
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.starts_with("d/c1/samples.csv:3:3: byte 15 of the file (0xFF) is not UTF-8"),
            "{e}"
        );
        assert_eq!(utf8(Path::new("x"), b"ok".to_vec()).unwrap(), "ok");
    }

    #[test]
    fn caps_by_name() {
        assert_eq!(cap_of("samples.csv"), 8 << 30);
        assert_eq!(cap_of("study.yaml"), 16 << 20);
        assert_eq!(cap_of("notes.txt"), OTHER_CAP);
    }
}
