//! The report as a controlled document: the title page of a study with a `signoff:` block
//! (document number, title, revision, purpose, one line per case verdict, the approval
//! table, the revision history) and the identity every printed page carries in its
//! footer (document number, revision, study hash; the study name and hash without a
//! block).
//!
//! The signatures come from the run folder's `signoff.json` ([`Record`], written by
//! `wearwork sign`, read by the app layer and handed to [`super::render_signed`]): the
//! report stays a pure function of what it is given. What `signoff.json` holds and which
//! files its manifest covers is documented on [`Record`] and in README "Signing a report".

use crate::runner::RunResult;
use crate::study::signoff::Signoff;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The format of `signoff.json` (its `format` key).
pub const RECORD_FORMAT: u32 = 1;

/// The file name of the signature record in a run folder.
pub const RECORD_FILE: &str = "signoff.json";

/// What the manifest of a signature covers, in words (written into signoff.json and
/// shown on the title page).
pub const COVERED: &str = "every file of the run folder (sub-folders included) but signoff.json itself, the report index.html (re-rendered after each signature, so checked by its own hash and by rendering it again) and the run lock .wearwork.lock";

/// `DIR/signoff.json`: the signatures of a run folder, oldest first, and the hash of the
/// report as last rendered with them.
///
/// Each signature carries a manifest: the SHA-256 of every file of the folder that the
/// report is made from ([`COVERED`]: the study as run and as given, every case's
/// samples.csv and run.json, summary.json, provenance.json, columns.json, a study's own
/// template, …). The report is not in the manifest, because it changes with every
/// signature (its approval table); `report` records its hash after the last rendering,
/// and `wearwork verify` both compares that hash and renders the report again from the
/// folder and this record, byte for byte. `previous_sha256` chains each signature to the
/// one before it, so that a signature removed or edited by hand is seen.
///
/// This is integrity against accidental change and a record of intent, not a
/// cryptographic identity of the signer: anyone who can write the folder can write a
/// signature.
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
    /// The report as rendered after the last signature (None before the first rendering).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub report: Option<ReportHash>,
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
    #[serde(default)]
    pub function: String,
    /// When, UTC, ISO 8601 (`2026-12-15T05:30:00Z`).
    pub time_utc: String,
    /// The signer's comment (`--comment`; may be empty).
    #[serde(default)]
    pub comment: String,
    /// The program that recorded it (`wearwork 0.1.0, git abc1234 (clean)`).
    pub program: String,
    /// Relative path (with `/`) → SHA-256 (hex) of every covered file at signing.
    pub manifest: BTreeMap<String, String>,
    /// SHA-256 of the manifest written as `sha256sum` lines (`HASH  PATH\n`, paths
    /// sorted): [`manifest_text`].
    pub manifest_sha256: String,
    /// SHA-256 of the previous signature's JSON (compact, as serde writes it); None for
    /// the first.
    #[serde(default)]
    pub previous_sha256: Option<String>,
}

/// The report as last rendered.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReportHash {
    /// `index.html`.
    pub file: String,
    /// Its SHA-256.
    pub sha256: String,
    /// The program that rendered it (a report rendered by another build may differ in
    /// its provenance table).
    pub program: String,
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
    let study_hash: String = r.summary.study_as_run_sha256.chars().take(12).collect();
    let footer = if study_hash.is_empty() {
        identity.clone()
    } else {
        format!("{identity} · study {study_hash}")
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
            "no verdict".to_string(),
            "no_verdict".to_string(),
            "this run has no case with a section of its own".to_string(),
        ]]
    } else {
        cases
            .iter()
            .map(|c| {
                [
                    c.name.clone(),
                    c.verdict.clone(),
                    c.verdict_class.clone(),
                    c.summary_line.clone(),
                ]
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
