//! The report as a controlled document: the title page of a study with a `signoff:` block
//! (document number, title, revision, purpose, one line per case verdict, the approval
//! table, the revision history) and the identity every printed page carries in its
//! footer (document number, revision, study hash; the study name and hash without a
//! block).
//!
//! The signatures come from the run folder's `signoff.json` ([`Record`], written by
//! `wearwork sign`, read by the app layer and handed to [`super::render_signed`]): the
//! report stays a pure function of what it is given. The approval table shows each
//! signature's name, function, time, comment, manifest hash and key fingerprint, and
//! nothing that is set after the report is rendered (the report's own hash, the key's
//! signature, the seal), so a signature can hold the hash of the report that displays
//! it. What `signoff.json` holds is documented on [`Record`] and in docs/SIGNOFF.md.

use crate::analysis::verdict::Verdict;
use crate::runner::RunResult;
use crate::runner::store::sha256_hex;
use crate::study::signoff::Signoff;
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
    let b = super::provenance::build();
    format!(
        "{} {}, git {} ({})",
        b.program, b.version, b.git_commit, b.git_state
    )
}

/// The title page (only for a study with a `signoff:` block).
#[derive(Debug, Serialize)]
pub(super) struct TitlePage {
    document: String,
    title: String,
    revision: String,
    purpose: String,
    /// `[name, verdict word, verdict class, summary line]` per case.
    verdicts: Vec<[String; 4]>,
    /// One row per declared role, in signing order.
    approvals: Vec<Approval>,
    /// `[revision, date, description]`, oldest first.
    history: Vec<[String; 3]>,
    /// The sentence under the approval table: how many roles signed, what is covered.
    status: String,
}

#[derive(Debug, Serialize)]
struct Approval {
    role: String,
    label: String,
    /// The name signed, else the one the block names, else empty (for ink).
    name: String,
    function: String,
    /// Filled when signed.
    signed: bool,
    time_utc: String,
    comment: String,
    /// The first 16 hex digits of the manifest's SHA-256.
    manifest: String,
    /// The first 16 hex digits of the fingerprint of the key that signed (empty: no key).
    key: String,
}

/// The identity printed on every page, and the page size.
#[derive(Debug, Serialize)]
pub(super) struct PrintInfo {
    /// `WW-… rev B` with a block, else the study's name.
    pub(super) identity: String,
    /// The first 12 hex digits of the SHA-256 of the study as run.
    pub(super) study_hash: String,
    /// The CSS page size (`A4`, `letter`).
    pub(super) paper: String,
    /// The footer line: identity and study hash.
    pub(super) footer: String,
    /// The footer line as the body of a CSS string inside the `<style>` element
    /// ([`css_string`]), written unescaped into the page margin box.
    pub(super) footer_css: String,
}

/// `s` as the body of a double-quoted CSS string that is also safe as the raw text of an
/// HTML `<style>` element: letters, digits, space and `.-_·` as they are, every other
/// character as a CSS hex escape (`\3c ` for `<`), so that no quote, backslash, `<` or
/// line break of a study's text can end the string or the element.
pub fn css_string(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || " .-_·".contains(c) {
                c.to_string()
            } else {
                format!("\\{:x} ", c as u32)
            }
        })
        .collect()
}

/// The print identity of a run's report.
pub(super) fn print_info(r: &RunResult) -> PrintInfo {
    let b = r.study.study.signoff.as_ref();
    let identity = match b {
        Some(b) => format!("{} rev {}", b.document, b.revision),
        None => r.study.study.name.clone(),
    };
    // the file's hash (what `sha256sum` gives) first, then the study as run's
    let short = |h: &str| -> String { h.chars().take(12).collect() };
    let (file, as_run) = (
        short(&r.summary.study_sha256),
        short(&r.summary.study_as_run_sha256),
    );
    let study_hash = as_run.clone();
    let footer = match (file.is_empty(), as_run.is_empty()) {
        (true, true) => identity.clone(),
        (false, true) => format!("{identity} · study file {file}"),
        (true, false) => format!("{identity} · study as run {as_run}"),
        (false, false) if file == as_run => format!("{identity} · study file {file}"),
        (false, false) => format!("{identity} · study file {file} · as run {as_run}"),
    };
    PrintInfo {
        identity,
        study_hash,
        paper: b.map(|b| b.paper).unwrap_or_default().css().to_string(),
        footer_css: css_string(&footer),
        footer,
    }
}

/// The title page of a run whose study has a `signoff:` block, with the signatures of
/// `record` (None: unsigned) in its approval table.
pub(super) fn title_page(
    r: &RunResult,
    cases: &[super::view::CaseView],
    default_title: &str,
    record: Option<&Record>,
) -> Option<TitlePage> {
    let b: &Signoff = r.study.study.signoff.as_ref()?;
    let signatures: &[Signature] = record.map(|x| x.signatures.as_slice()).unwrap_or(&[]);
    let approvals: Vec<Approval> = b
        .roles
        .iter()
        .map(|role| {
            let s = signatures.iter().find(|s| s.role == role.role);
            Approval {
                role: role.role.clone(),
                label: role.label().to_string(),
                name: s
                    .map(|s| s.name.clone())
                    .unwrap_or_else(|| role.name.clone()),
                function: role.function.clone(),
                signed: s.is_some(),
                time_utc: s.map(|s| s.time_utc.clone()).unwrap_or_default(),
                comment: s.map(|s| s.comment.clone()).unwrap_or_default(),
                manifest: s
                    .map(|s| s.manifest_sha256.chars().take(16).collect())
                    .unwrap_or_default(),
                key: s
                    .and_then(|s| s.key.as_ref())
                    .map(|k| k.fingerprint.chars().take(16).collect())
                    .unwrap_or_default(),
            }
        })
        .collect();
    let signed = approvals.iter().filter(|a| a.signed).count();
    let status = if signed == 0 {
        format!(
            "Unsigned: none of the {} roles has signed this revision (signature fields are left for ink; `wearwork sign` records an electronic one).",
            approvals.len()
        )
    } else if signed == approvals.len() {
        format!(
            "Signed by every role ({signed} of {}). Each signature's manifest holds the SHA-256 of {COVERED}; `wearwork verify` checks the folder against the last one.",
            approvals.len()
        )
    } else {
        format!(
            "{signed} of {} roles signed; the others are still to sign, in the order listed. Each signature's manifest holds the SHA-256 of {COVERED}; `wearwork verify` checks the folder against the last one.",
            approvals.len()
        )
    };
    let verdicts = if cases.is_empty() {
        vec![[
            "–".to_string(),
            Verdict::NoVerdict.words().to_string(),
            Verdict::NoVerdict.as_str().to_string(),
            "this run has no case with a section of its own".to_string(),
        ]]
    } else {
        cases
            .iter()
            .map(|c| {
                if c.over_test.is_empty() {
                    [
                        c.name.clone(),
                        c.verdict.clone(),
                        c.verdict_class.clone(),
                        c.summary_line.clone(),
                    ]
                } else {
                    // a drift study: the verdict over the planned test, then stage 0's
                    [
                        c.name.clone(),
                        c.over_test_word.clone(),
                        c.over_test_class.clone(),
                        format!(
                            "over the planned test: {}; with the new specimens: {}",
                            c.over_test, c.summary_line
                        ),
                    ]
                }
            })
            .collect()
    };
    Some(TitlePage {
        document: b.document.clone(),
        title: if b.title.is_empty() {
            default_title.to_string()
        } else {
            b.title.clone()
        },
        revision: b.revision.clone(),
        purpose: b.purpose.clone(),
        verdicts,
        approvals,
        history: b
            .history
            .iter()
            .map(|h| [h.revision.clone(), h.date.clone(), h.description.clone()])
            .collect(),
        status,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn css_string_cannot_end_the_string_or_the_style_element() {
        assert_eq!(css_string("WW-01 rev B"), "WW-01 rev B");
        let e = css_string("a\"b\\c</style>\n");
        assert_eq!(e, "a\\22 b\\5c c\\3c \\2f style\\3e \\a ");
        assert!(!e.contains('"') && !e.contains('<') && !e.contains('\n'));
    }

    #[test]
    fn manifest_text_is_sha256sum_lines_sorted_by_path() {
        let mut m = BTreeMap::new();
        m.insert("summary.json".to_string(), "bb".to_string());
        m.insert("c1/samples.csv".to_string(), "aa".to_string());
        assert_eq!(manifest_text(&m), "aa  c1/samples.csv\nbb  summary.json\n");
    }
}
