//! `wearwork sign DIR --role ROLE --name NAME [--comment TEXT] [--key FILE]`,
//! `wearwork verify DIR` and `wearwork keygen --out FILE`: the arguments checked and
//! mapped to the runner's sign-off ([`crate::runner::signoff`]: the rules, the record's
//! chain and seal, the checks of `verify`), the report rendered with the new signature,
//! and what each command prints. docs/SIGNOFF.md is the user's account of all this.
//!
//! A refusal is bad input: exit code 2, with the reason; nothing is written.

pub mod key;
pub mod verify;

pub use crate::runner::signoff::check_report_may_be_written;
pub use crate::runner::store::signoff::{
    LOCK_FILE, LOCK_WAIT, NOT_COVERED, RECORD_CAP, REPORT_CAP, REPORT_FILE, read_record,
};
pub use verify::execute_verify;

use super::AppError;
use super::args::SignArgs;
use crate::runner::signoff::{SignRequest, begin, finish};
use crate::runner::store::signoff::RECORD_FILE;
use crate::study::names;
use std::io::Write;
use std::process::ExitCode;

/// One line of text given on the command line: not empty (unless allowed), no control
/// character, no invisible or direction-changing character, at most `max` characters.
fn one_line(flag: &str, s: &str, may_be_empty: bool, max: usize) -> Result<(), AppError> {
    let bad = |why: String| Err(AppError::Usage(format!("{flag}: {why}")));
    if !may_be_empty && s.trim().is_empty() {
        return bad("is empty".into());
    }
    if s.chars().any(char::is_control) {
        return bad("contains a line break or another control character".into());
    }
    if let Some(m) = names::hidden_message(s) {
        return bad(m);
    }
    if s.chars().count() > max {
        return bad(format!(
            "is {} characters long (at most {max})",
            s.chars().count()
        ));
    }
    Ok(())
}

/// `wearwork sign`: record a signature, render the report again; a refusal is exit 2.
pub fn execute_sign(args: &SignArgs, out: &mut impl Write) -> Result<ExitCode, AppError> {
    let dir = &args.dir;
    one_line("--name", &args.name, false, 120)?;
    one_line("--comment", &args.comment, true, 500)?;
    let name = args.name.split_whitespace().collect::<Vec<_>>().join(" ");
    let signing_key = args.key.as_deref().map(key::load_signing_key).transpose()?;
    let pending = begin(SignRequest {
        dir,
        role: &args.role,
        name: &name,
        comment: &args.comment,
        key: signing_key,
    })?;
    // the report with the new signature in its approval table
    let html = crate::report::render_signed(&pending.run, Some(&pending.record))?;
    let pos = pending.role;
    let (record, r) = finish(pending, &html)?;
    let block = r.study.study.signoff.as_ref().expect("checked by begin");
    let role = &block.roles[pos];
    let s = record.signatures.last().expect("pushed above");
    let signed = record.signatures.len();
    writeln!(
        out,
        "signed: {} revision {}, {} ({}) by {name} at {}; manifest {} of {} files ({signed} of {} roles signed)",
        block.document,
        block.revision,
        role.label(),
        role.role,
        s.time_utc,
        &s.manifest_sha256[..16],
        s.manifest.len(),
        block.roles.len()
    )?;
    if let Some(k) = &s.key {
        writeln!(out, "key: {} (Ed25519, fingerprint)", k.fingerprint)?;
    }
    writeln!(out, "record: {}", dir.join(RECORD_FILE).display())?;
    writeln!(out, "report: {}", dir.join(REPORT_FILE).display())?;
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_line_refuses_hidden_characters_naming_them() {
        let e = one_line("--name", "\u{202e}htimS boB", false, 120)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("--name: contains U+202E RIGHT-TO-LEFT OVERRIDE at character 1"),
            "{e}"
        );
        assert!(one_line("--comment", "fine, checked", true, 500).is_ok());
    }
}
