//! Whether a signed folder's report may be written or printed: only the report signed
//! last, from a record that checks and the files signed.

use crate::runner::store::signoff::{
    NOT_COVERED, RECORD_FILE, REPORT_FILE, Record, check, program, rules,
};
use crate::runner::store::{manifest, sha256_hex};
use crate::runner::{RunError, RunResult};
use crate::study::names;

/// Whether the report rendered now may be written over `DIR/index.html` of a signed
/// folder, or printed from it (`report --pdf`): only when the record checks (chain and
/// seal, and the study's signing rules), the folder's files are those of its last
/// signature ([`manifest::compare`]) and the rendering is the report of that signature,
/// byte for byte. Otherwise bad input (exit 2), saying why; nothing is written or printed
/// (`wearwork report DIR` never replaces a signed report by one nobody signed, nor prints
/// signatures from a record that does not check).
pub fn check_report_may_be_written(
    r: &RunResult,
    rec: &Record,
    html: &str,
) -> Result<(), RunError> {
    let dir = &r.out;
    let mut problems = check::check_chain(rec).problems;
    if let Some(block) = r.study.study.signoff.as_ref() {
        problems.extend(rules::rule_problems(rec, block));
    }
    if !problems.is_empty() {
        return Err(RunError::Unusable(format!(
            "{}/{RECORD_FILE} does not check ({}): the report is not rendered from a record that was edited; `wearwork verify {}` says more",
            dir.display(),
            problems.join("; "),
            dir.display()
        )));
    }
    let Some(last) = rec.signatures.last() else {
        return Ok(());
    };
    let c = manifest::compare(&last.manifest, &manifest::walk(dir, &NOT_COVERED)?);
    if !c.matches() {
        return Err(RunError::Unusable(format!(
            "{} is signed and its files changed since the last signature ({} by {}, {}): {}; the report of a signed folder is rendered only from the files signed (restore them, or run the study again into a new folder); `wearwork verify {}` says more",
            dir.display(),
            names::escaped(&last.role),
            names::escaped(&last.name),
            names::escaped(&last.time_utc),
            c.differences(),
            dir.display()
        )));
    }
    if sha256_hex(html.as_bytes()) != last.report.sha256 {
        return Err(RunError::Unusable(format!(
            "{} is signed ({} signature{}) and the report rendered now is not the report signed (that one was rendered by {}; this is {}): {REPORT_FILE} is not replaced nor printed; render it with the build that signed, or run the study again into a new folder",
            dir.display(),
            rec.signatures.len(),
            if rec.signatures.len() == 1 { "" } else { "s" },
            names::escaped(&last.report.program),
            program()
        )));
    }
    Ok(())
}
