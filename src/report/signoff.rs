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
pub use crate::runner::store::signoff::{
    COVERED, PublicKey, RECORD_FILE, RECORD_FORMAT, Record, ReportHash, Seal, Signature,
    manifest_text, program,
};
use crate::study::signoff::Signoff;
use serde::Serialize;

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
}
