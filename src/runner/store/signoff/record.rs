//! `DIR/signoff.json`'s types: the record of a signed run folder, its signatures, their
//! chain and the seal (docs/SIGNOFF.md). The report layer shows them; `wearwork sign`
//! writes them; `verify` checks them ([`super::check`]).

use crate::runner::store::sha256_hex;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The format of `signoff.json` (its `format` key). Format 2 (this program) puts the
/// report's hash and program inside each signature and closes the record with a seal;
/// format 1 records (earlier programs) had the report outside the chain and no seal, and
/// are refused with a message that says so.
pub const RECORD_FORMAT: u32 = 2;

/// The file name of the signature record in a run folder.
pub const RECORD_FILE: &str = "signoff.json";

/// What the manifest of a signature covers, in words (written into signoff.json and
/// shown on the title page).
pub const COVERED: &str = "every file of the run folder (sub-folders included) but signoff.json itself, the report index.html (re-rendered after each signature, so checked by its own hash and by rendering it again) and the run lock .wearwork.lock";

/// `DIR/signoff.json`: the signatures of a run folder, oldest first, and the seal that
/// closes them (docs/SIGNOFF.md).
///
/// Each signature carries a manifest: the SHA-256 of every file of the folder that the
/// report is made from ([`COVERED`]: the study as run and as given, every case's
/// samples.csv and run.json, summary.json, provenance.json, columns.json, a study's own
/// template, …), and the SHA-256 of the report rendered with it in the approval table
/// (the report does not show that hash, so it can be inside the signature it displays).
/// `previous_sha256` chains each signature to the one before it (the first to the
/// record's header: format, document, revision, study hash, what is covered), and the
/// [`Seal`] hashes the count of signatures and the last one, so that removing, adding or
/// editing any signature — the last one included — is seen. A signature made with a key
/// (`sign --key`) carries the public key and an Ed25519 signature of its fields.
///
/// Without a key this is integrity against accidental and naive change, not identity:
/// anyone who can write the folder and recomputes every hash can write a record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Record {
    /// [`RECORD_FORMAT`].
    pub format: u32,
    /// The document number signed (the study's `signoff.document`).
    pub document: String,
    /// The revision signed (`signoff.revision`).
    pub revision: String,
    /// SHA-256 of the study as run (`study.yaml`).
    pub study_as_run_sha256: String,
    /// What each manifest covers, in words ([`COVERED`]).
    pub covered: String,
    /// The signatures, in the order they were made.
    pub signatures: Vec<Signature>,
    /// The hash that closes the record ([`Record::seal_now`]).
    pub seal: Seal,
}

/// One signature.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Signature {
    /// The role's key (`signoff.roles[].role`).
    pub role: String,
    /// The role's words (`Prepared by`).
    pub label: String,
    /// Who signed (`--name`).
    pub name: String,
    /// The role's function, from the block.
    pub function: String,
    /// When, UTC, ISO 8601 (`2026-12-15T05:30:00Z`).
    pub time_utc: String,
    /// The signer's comment (`--comment`; may be empty).
    pub comment: String,
    /// The program that recorded it and rendered its report
    /// (`wearwork 0.1.0, git abc1234 (clean)`).
    pub program: String,
    /// Relative path (with `/`) → SHA-256 (hex) of every covered file at signing.
    pub manifest: BTreeMap<String, String>,
    /// SHA-256 of the manifest written as `sha256sum` lines (`HASH  PATH\n`, paths
    /// sorted): [`manifest_text`].
    pub manifest_sha256: String,
    /// SHA-256 of the previous signature ([`Signature::sha256`]); for the first, of the
    /// record's header ([`Record::header_sha256`]).
    pub previous_sha256: String,
    /// The report as rendered with this signature in its approval table.
    pub report: ReportHash,
    /// The public key that signed (`sign --key`), if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub key: Option<PublicKey>,
    /// The Ed25519 signature (hex, 64 bytes) of [`Signature::signed_bytes`] by that key.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub key_signature: Option<String>,
}

/// The report as rendered with a signature.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReportHash {
    /// `index.html`.
    pub file: String,
    /// Its SHA-256.
    pub sha256: String,
    /// The program that rendered it (only that build renders the same bytes again).
    pub program: String,
}

/// The public key of a keyed signature.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PublicKey {
    /// `ed25519`.
    pub algorithm: String,
    /// The 32-byte public key, hex.
    pub public_key: String,
    /// SHA-256 (hex) of the 32 key bytes: the key's fingerprint.
    pub fingerprint: String,
}

/// The hash that closes a record: over its header, the number of signatures and the
/// last signature (which chains to every one before it).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Seal {
    /// How many signatures the record holds.
    pub signatures: usize,
    /// SHA-256 of the last signature ([`Signature::sha256`]).
    pub last_sha256: String,
    /// SHA-256 of [`Record::seal_text`].
    pub sha256: String,
}

/// The fields every signature chains to (the first through its `previous_sha256`).
#[derive(Serialize)]
struct Header<'a> {
    format: u32,
    document: &'a str,
    revision: &'a str,
    study_as_run_sha256: &'a str,
    covered: &'a str,
}

fn compact<T: Serialize>(v: &T) -> Vec<u8> {
    // plain structs of strings, numbers and maps: serialising cannot fail
    serde_json::to_vec(v).unwrap_or_default()
}

impl Signature {
    /// What the key signs and the chain hashes of this signature, without its
    /// `key_signature`: `wearwork signature, signoff.json format 2\n` then the signature's
    /// compact JSON (fields in the order above).
    pub fn signed_bytes(&self) -> Vec<u8> {
        let mut body = self.clone();
        body.key_signature = None;
        let mut out =
            format!("wearwork signature, signoff.json format {RECORD_FORMAT}\n").into_bytes();
        out.extend(compact(&body));
        out
    }

    /// The SHA-256 of the whole signature (its compact JSON, `key_signature` included):
    /// what the next signature's `previous_sha256` and the seal hold.
    pub fn sha256(&self) -> String {
        sha256_hex(&compact(self))
    }
}

impl Record {
    /// The SHA-256 of the record's header (compact JSON of format, document, revision,
    /// study_as_run_sha256, covered): what the first signature chains to.
    pub fn header_sha256(&self) -> String {
        sha256_hex(&compact(&Header {
            format: self.format,
            document: &self.document,
            revision: &self.revision,
            study_as_run_sha256: &self.study_as_run_sha256,
            covered: &self.covered,
        }))
    }

    /// The text the seal hashes: header, number of signatures, last signature.
    pub fn seal_text(&self, signatures: usize, last_sha256: &str) -> String {
        format!(
            "wearwork signoff.json seal, format {}\nheader {}\nsignatures {signatures}\nlast {last_sha256}\n",
            self.format,
            self.header_sha256()
        )
    }

    /// The seal of the record as it is now (its signatures as they are).
    pub fn seal_now(&self) -> Seal {
        let last = self
            .signatures
            .last()
            .map(Signature::sha256)
            .unwrap_or_default();
        let n = self.signatures.len();
        Seal {
            signatures: n,
            sha256: sha256_hex(self.seal_text(n, &last).as_bytes()),
            last_sha256: last,
        }
    }

    /// What the next signature's `previous_sha256` is.
    pub fn next_previous(&self) -> String {
        match self.signatures.last() {
            Some(s) => s.sha256(),
            None => self.header_sha256(),
        }
    }
}

/// A manifest as `sha256sum` lines (`HASH  PATH\n`, paths sorted), which
/// `sha256sum -c` checks inside the folder.
pub fn manifest_text(m: &BTreeMap<String, String>) -> String {
    m.iter().map(|(p, h)| format!("{h}  {p}\n")).collect()
}

/// The program as a signature or report hash records it.
pub fn program() -> String {
    format!(
        "wearwork {}, git {} ({})",
        env!("CARGO_PKG_VERSION"),
        env!("WEARWORK_GIT_COMMIT"),
        env!("WEARWORK_GIT_STATE")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn manifest_text_is_sha256sum_lines_sorted_by_path() {
        let mut m = BTreeMap::new();
        m.insert("summary.json".to_string(), "bb".to_string());
        m.insert("c1/samples.csv".to_string(), "aa".to_string());
        assert_eq!(manifest_text(&m), "aa  c1/samples.csv\nbb  summary.json\n");
    }
}
