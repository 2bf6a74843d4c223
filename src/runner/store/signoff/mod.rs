//! A signed run folder on disk: `signoff.json`'s types ([`record`]), read safely
//! ([`read`]), checked against itself ([`check`]: chain, keys, seal) and against the
//! study's `signoff:` block ([`rules`]); the Ed25519 side of a signature ([`keys`]); and
//! what a signature's manifest leaves out. `wearwork sign` / `verify` (the runner's
//! `signoff`, the app's `sign`) use them; the report shows the record. docs/SIGNOFF.md
//! is the user's account.
//!
//! Parts, lowest first: `record`, `read`, `keys`, `check`, `rules`.

pub mod check;
pub mod keys;
pub mod read;
pub mod record;
pub mod rules;

pub use read::{RECORD_CAP, read_record};
pub use record::{
    COVERED, PublicKey, RECORD_FILE, RECORD_FORMAT, Record, ReportHash, Seal, Signature,
    manifest_text, program,
};

use std::time::Duration;

/// The report file of a run folder (not in the manifest: re-rendered by each signature).
pub const REPORT_FILE: &str = "index.html";

/// The run lock (not in the manifest: it comes and goes with the runs).
pub const LOCK_FILE: &str = ".wearwork.lock";

/// The top-level files the manifest leaves out.
pub const NOT_COVERED: [&str; 3] = [RECORD_FILE, REPORT_FILE, LOCK_FILE];

/// How long `sign` waits for the folder's lock when another process holds it.
pub const LOCK_WAIT: Duration = Duration::from_secs(30);

/// The largest report read: 1 GiB.
pub const REPORT_CAP: u64 = 1 << 30;
