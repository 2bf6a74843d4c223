//! `signoff.json` read safely: without following a link, without waiting on a FIFO,
//! bounded, of this program's format only.

use super::record::{RECORD_FILE, RECORD_FORMAT, Record};
use crate::runner::store::{StoreError, io, manifest};
use std::path::Path;

/// The largest `signoff.json` read: 64 MiB (a record of three signatures of a folder of a
/// thousand files is about 300 KB).
pub const RECORD_CAP: u64 = 64 << 20;

fn not_ours(p: &Path, what: &str, detail: String) -> StoreError {
    StoreError::NotOurs {
        path: p.display().to_string(),
        what: what.to_string(),
        detail,
    }
}

/// The folder's `signoff.json`, if it has one, read without following a link and without
/// waiting on a FIFO, at most [`RECORD_CAP`] bytes. A file that is not a record of this
/// format is bad input (exit 2); a record of format 1 is named as such.
pub fn read_record(dir: &Path) -> Result<Option<Record>, StoreError> {
    let p = dir.join(RECORD_FILE);
    match std::fs::symlink_metadata(&p) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(io("cannot read", &p)(e)),
        Ok(_) => {}
    }
    let bytes = manifest::read_regular(&p, RECORD_CAP)?;
    let what = "not a wearwork signature record";
    let v: serde_json::Value =
        serde_json::from_slice(&bytes).map_err(|e| not_ours(&p, what, e.to_string()))?;
    match v.get("format").and_then(serde_json::Value::as_u64) {
        Some(f) if f == u64::from(RECORD_FORMAT) => {}
        Some(1) => {
            return Err(not_ours(
                &p,
                "a signature record of format 1",
                format!(
                    "written by an earlier wearwork, whose records left the report's hash, its program and the last signature outside the chain of signatures (a rewritten report or a removed last signature went unseen); this program reads format {RECORD_FORMAT} only: check the folder with the build that signed it, and sign a new run of the study to get a record of format {RECORD_FORMAT}"
                ),
            ));
        }
        Some(f) => {
            return Err(not_ours(
                &p,
                "a signature record of another format",
                format!("format {f}, this program reads format {RECORD_FORMAT}"),
            ));
        }
        None => return Err(not_ours(&p, what, "it has no `format`".into())),
    }
    let r: Record = serde_json::from_value(v).map_err(|e| not_ours(&p, what, e.to_string()))?;
    Ok(Some(r))
}
