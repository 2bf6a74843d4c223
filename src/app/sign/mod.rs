//! `wearwork sign DIR --role ROLE --name NAME [--comment TEXT] [--key FILE]`,
//! `wearwork verify DIR` and `wearwork keygen --out FILE`: a run folder signed as the
//! study's controlled document (its `signoff:` block, [`crate::study::signoff`]).
//! docs/SIGNOFF.md is the user's account of all this.
//!
//! `sign` records a signature in `DIR/signoff.json` ([`Record`]): who, which role, UTC
//! time (ISO 8601), comment, the manifest (the SHA-256 of every file the report is made
//! from, [`manifest::walk`]), the link to the signature before it, the hash of the report
//! rendered with it and the program that rendered it, and — with `--key` — the public key
//! and an Ed25519 signature of all of that; then the record's seal, and the report. The
//! rules a quality-assurance officer expects:
//!
//! * only a complete, unsharded run folder of a study with a `signoff:` block is signed
//!   (a shard, an unfinished run or a folder being written is refused);
//! * the role is one the block declares; roles sign in the declared order, each once;
//! * one person signs one role of a revision (names compared after NFKC, without
//!   invisible characters, case and extra spaces, and refused when they only look alike:
//!   [`crate::study::names`]); a role the block names a person for is signed by that
//!   person; a name or comment with an invisible or direction-changing character is
//!   refused;
//! * a folder whose files changed since the last signature is refused, naming the files;
//!   a folder holding a symbolic link, a FIFO, a device or a socket is refused;
//! * signing is serialised: the folder's lock is taken first (waiting up to
//!   [`LOCK_WAIT`] for another signer), then the record is read, checked and written
//!   under it, so two signers at once never lose a signature.
//!
//! A refusal is bad input: exit code 2, with the reason; nothing is written.

pub mod key;
pub mod record;
pub mod verify;

pub use record::read_record;
pub use verify::execute_verify;

use super::AppError;
use super::args::SignArgs;
use crate::report::signoff::{
    COVERED, RECORD_FILE, RECORD_FORMAT, Record, ReportHash, Seal, Signature, manifest_text,
    program,
};
use crate::runner::store::{self, RunLock, StoreError, hooks, manifest, sha256_hex, write_atomic};
use crate::study::names::{self, NameMatch};
use std::io::Write;
use std::path::Path;
use std::process::ExitCode;
use std::time::{Duration, Instant};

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

/// Whether the report rendered now may be written over `DIR/index.html` of a signed
/// folder, or printed from it (`report --pdf`): only when the record checks (chain and
/// seal, and the study's signing rules), the folder's files are those of its last
/// signature ([`manifest::compare`]) and the rendering is the report of that signature,
/// byte for byte. Otherwise bad input (exit 2), saying why; nothing is written or printed
/// (`wearwork report DIR` never replaces a signed report by one nobody signed, nor prints
/// signatures from a record that does not check).
pub fn check_report_may_be_written(
    r: &crate::runner::RunResult,
    rec: &Record,
    html: &str,
) -> Result<(), AppError> {
    let dir = &r.out;
    let mut problems = record::check_chain(rec).problems;
    if let Some(block) = r.study.study.signoff.as_ref() {
        problems.extend(record::rule_problems(rec, block));
    }
    if !problems.is_empty() {
        return Err(AppError::Unusable(format!(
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
        return Err(AppError::Unusable(format!(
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
        return Err(AppError::Unusable(format!(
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

/// The current UTC time, ISO 8601 (`2026-12-15T05:30:00Z`).
fn iso_now() -> String {
    // store::utc_now gives `YYYY-MM-DD HH:MM:SS UTC`
    let t = store::utc_now();
    format!("{}T{}Z", &t[..10], &t[11..19])
}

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

/// The folder's lock for signing: taken at once, or after waiting up to [`LOCK_WAIT`]
/// for the process that holds it (said once on standard error); still held after that is
/// bad input (exit 2).
fn lock_for_signing(dir: &Path) -> Result<RunLock, AppError> {
    let t0 = Instant::now();
    let mut said = false;
    loop {
        match RunLock::acquire(dir) {
            Ok(l) => return Ok(l),
            Err(StoreError::Locked { .. }) if t0.elapsed() < LOCK_WAIT => {
                if !said {
                    eprintln!(
                        "waiting for the lock of {} (another wearwork sign or run holds {}/{LOCK_FILE}) …",
                        dir.display(),
                        dir.display()
                    );
                    said = true;
                }
                std::thread::sleep(Duration::from_millis(50));
            }
            Err(StoreError::Locked { .. }) => {
                return Err(AppError::Unusable(format!(
                    "cannot sign {}: another wearwork process (a signature or a run) still holds its lock {}/{LOCK_FILE} after {} s; sign when it has finished",
                    dir.display(),
                    dir.display(),
                    LOCK_WAIT.as_secs()
                )));
            }
            Err(e) => return Err(e.into()),
        }
    }
}

/// A symbolic link in a folder to be signed is refused (a signed folder holds the files
/// themselves; the manifest never follows a link), like a FIFO, device or socket (which
/// [`manifest::walk`] refuses).
fn refuse_links(dir: &Path, listing: &manifest::Listing) -> Result<(), AppError> {
    match manifest::links(listing).first() {
        Some((p, t)) => Err(AppError::Unusable(format!(
            "cannot sign {}: {p} is a symbolic link (to {t}); a signed folder holds its files themselves (wearwork never follows a link in it): replace the link by the file, or remove it",
            dir.display()
        ))),
        None => Ok(()),
    }
}

/// A file with more than one hard link in a folder to be signed is refused: another name
/// of the same file (perhaps outside the folder) would change it unseen by the folder.
fn refuse_hard_links(dir: &Path, listing: &manifest::Listing) -> Result<(), AppError> {
    match manifest::hard_links(listing).first() {
        Some((p, n)) => Err(AppError::Unusable(format!(
            "cannot sign {}: {p} has {n} hard links (other names of the same file, perhaps outside the folder, would change it unseen); a signed folder holds files of its own: replace it by a copy (`cp {p} {p}.new && mv {p}.new {p}`)",
            dir.display()
        ))),
        None => Ok(()),
    }
}

/// The folder's record (if any), read under the lock; one whose chain or seal does not
/// check is refused.
fn checked_record(dir: &Path) -> Result<Option<Record>, AppError> {
    let earlier = read_record(dir)?;
    if let Some(rec) = &earlier {
        let checked = record::check_chain(rec);
        if !checked.problems.is_empty() {
            return Err(AppError::Unusable(format!(
                "cannot sign {}: {RECORD_FILE} does not hold an unbroken, sealed chain of signatures: {}; `wearwork verify` says more",
                dir.display(),
                checked.problems.join("; ")
            )));
        }
    }
    Ok(earlier)
}

/// The files as signed (path → SHA-256), hashed under the lock before anything parses
/// them (a changed samples.csv may no longer parse): the same as the last signature's,
/// and no symbolic link, FIFO, device or socket among them.
fn files_as_signed(
    dir: &Path,
    earlier: Option<&Record>,
) -> Result<std::collections::BTreeMap<String, String>, AppError> {
    let listing = manifest::walk(dir, &NOT_COVERED)?;
    if let Some(last) = earlier.and_then(|rec| rec.signatures.last()) {
        let c = manifest::compare(&last.manifest, &listing);
        if !c.matches() {
            return Err(AppError::Unusable(format!(
                "cannot sign {}: its files changed since the last signature ({} by {}, {}): {}; a signed folder is not signed again after a change (run the study again into a new folder, or restore the files)",
                dir.display(),
                last.role,
                names::escaped(&last.name),
                last.time_utc,
                c.differences()
            )));
        }
    }
    refuse_links(dir, &listing)?;
    refuse_hard_links(dir, &listing)?;
    Ok(manifest::hashes(&listing))
}

/// Refuse (exit 2) to sign a folder another build wrote whose summary.json is not what
/// this build computes from its samples: a signature would cover statistics the signed
/// report does not show.
fn refuse_recomputed(r: &crate::runner::RunResult) -> Result<(), AppError> {
    match r.recomputed.first() {
        None => Ok(()),
        Some(first) => Err(AppError::Unusable(format!(
            "cannot sign {}: it was written by another build of wearwork, whose statistics differ from this build's ({first}); sign it with the build that ran it, or run the study again with this build into a new --out folder",
            r.out.display()
        ))),
    }
}

/// `wearwork sign`: record a signature, render the report again; a refusal is exit 2.
pub fn execute_sign(args: &SignArgs, out: &mut impl Write) -> Result<ExitCode, AppError> {
    let dir = &args.dir;
    one_line("--name", &args.name, false, 120)?;
    one_line("--comment", &args.comment, true, 500)?;
    let name = args.name.split_whitespace().collect::<Vec<_>>().join(" ");
    let signing_key = args.key.as_deref().map(key::load_signing_key).transpose()?;
    let refuse = |why: String| AppError::Unusable(format!("cannot sign {}: {why}", dir.display()));
    if !dir.is_dir() {
        return Err(refuse("it is not a folder".into()));
    }
    // a folder without a summary: the runner's own words (an unfinished run, a run in
    // progress, not a run folder), which try the lock themselves
    if std::fs::symlink_metadata(dir.join("summary.json")).is_err() {
        crate::runner::open(dir)?;
    }
    // the lock first: the record is read, checked and written under it
    let _lock = lock_for_signing(dir)?;
    let earlier = checked_record(dir)?;
    hooks::pause_point("sign:read");
    let now = files_as_signed(dir, earlier.as_ref())?;
    let r = crate::runner::open(dir)?;
    refuse_recomputed(&r)?;
    let Some(block) = r.study.study.signoff.as_ref() else {
        return Err(refuse(format!(
            "its study `{}` has no `signoff:` block (document number, revision, the roles that sign); add one to the study and run it again: a report is signed as a numbered, revised document",
            r.study.study.name
        )));
    };
    let mut record = earlier.unwrap_or_else(|| Record {
        format: RECORD_FORMAT,
        document: block.document.clone(),
        revision: block.revision.clone(),
        study_as_run_sha256: r.summary.study_as_run_sha256.clone(),
        covered: COVERED.to_string(),
        signatures: Vec::new(),
        seal: Seal {
            signatures: 0,
            last_sha256: String::new(),
            sha256: String::new(),
        },
    });
    let pos = check_rules(&record, block, &args.role, &name).map_err(refuse)?;
    if let Some(k) = &signing_key {
        refuse_reused_key(&record, k).map_err(refuse)?;
    }
    let role = &block.roles[pos];
    let signing_program = program();
    record.signatures.push(Signature {
        role: role.role.clone(),
        label: role.label().to_string(),
        name: name.clone(),
        function: role.function.clone(),
        time_utc: iso_now(),
        comment: args.comment.trim().to_string(),
        program: signing_program.clone(),
        manifest_sha256: sha256_hex(manifest_text(&now).as_bytes()),
        manifest: now.clone(),
        previous_sha256: record.next_previous(),
        // filled below: the report does not show it
        report: ReportHash {
            file: REPORT_FILE.into(),
            sha256: String::new(),
            program: signing_program.clone(),
        },
        key: signing_key
            .as_ref()
            .map(|k| key::public_key(&k.verifying_key())),
        key_signature: None,
    });
    // the report with the new signature in its approval table, then its hash into the
    // signature, the key's signature of it all, and the seal
    let html = crate::report::render_signed(&r, Some(&record))?;
    {
        let s = record.signatures.last_mut().expect("pushed above");
        s.report.sha256 = sha256_hex(html.as_bytes());
        if let Some(k) = &signing_key {
            s.key_signature = Some(key::sign(k, &s.signed_bytes()));
        }
    }
    record.seal = record.seal_now();
    // the files the report was made from are the files hashed
    let again = manifest::walk(dir, &NOT_COVERED)?;
    refuse_links(dir, &again)?;
    refuse_hard_links(dir, &again)?;
    if manifest::hashes(&again) != now {
        return Err(refuse(
            "its files changed while it was being signed (another program is writing into it); nothing was written".into(),
        ));
    }
    // the record first (with the report's hash), then the report: a crash between the
    // two leaves a record whose report `verify` flags and `wearwork report DIR` writes
    // again (the same build renders the same bytes)
    write_atomic(
        &dir.join(RECORD_FILE),
        &store::json_bytes(RECORD_FILE, &record)?,
    )?;
    write_atomic(&dir.join(REPORT_FILE), html.as_bytes())?;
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

/// One key signs one signature (finding 3 of the review of issue 28): the key `k` may not
/// have signed a role of `record` already.
fn refuse_reused_key(record: &Record, k: &ed25519_dalek::SigningKey) -> Result<(), String> {
    let pk = key::public_key(&k.verifying_key());
    match record.signatures.iter().find(|o| {
        o.key
            .as_ref()
            .is_some_and(|ok| ok.public_key.eq_ignore_ascii_case(&pk.public_key))
    }) {
        Some(o) => Err(format!(
            "the key {} already signed role `{}` (by {}): one key signs one signature (a key is one person's; give --key the signer's own key, made with `wearwork keygen`)",
            pk.fingerprint,
            names::escaped(&o.role),
            names::escaped(&o.name)
        )),
        None => Ok(()),
    }
}

/// The signing rules for `name` signing `role` after the signatures of `record`: the
/// role's index in the block, or why not.
fn check_rules(
    record: &Record,
    block: &crate::study::signoff::Signoff,
    role_key: &str,
    name: &str,
) -> Result<usize, String> {
    let declared: Vec<&str> = block.roles.iter().map(|x| x.role.as_str()).collect();
    let Some(pos) = block.roles.iter().position(|x| x.role == role_key) else {
        return Err(format!(
            "role `{role_key}` is not one the study's signoff block declares (it declares {})",
            declared
                .iter()
                .map(|d| format!("`{d}`"))
                .collect::<Vec<_>>()
                .join(", ")
        ));
    };
    let role = &block.roles[pos];
    if record.document != block.document || record.revision != block.revision {
        return Err(format!(
            "{RECORD_FILE} holds signatures of {} revision {}, but the study as run is {} revision {}",
            record.document, record.revision, block.document, block.revision
        ));
    }
    if let Some(s) = record.signatures.iter().find(|s| s.role == role.role) {
        return Err(format!(
            "role `{}` is already signed (by {}, {}); a role is signed once per revision",
            role.role,
            names::escaped(&s.name),
            s.time_utc
        ));
    }
    for s in &record.signatures {
        match names::compare_names(&s.name, name) {
            NameMatch::Same => {
                return Err(format!(
                    "{} already signed role `{}` of this revision; one person does not sign two roles (independence of {} from {})",
                    names::escaped(&s.name),
                    s.role,
                    role.role,
                    s.role
                ));
            }
            NameMatch::Confusable => {
                return Err(format!(
                    "`{name}` can be taken for {}, who signed role `{}` of this revision ({}); one person does not sign two roles, and names that look alike are refused",
                    names::escaped(&s.name),
                    s.role,
                    names::confusion_detail(name, &s.name)
                ));
            }
            NameMatch::Different => {}
        }
    }
    if let Some(before) = block.roles[..pos]
        .iter()
        .find(|x| !record.signatures.iter().any(|s| s.role == x.role))
    {
        return Err(format!(
            "role `{}` signs after `{}`, which has not signed yet (the roles sign in the order the study declares: {})",
            role.role,
            before.role,
            declared.join(", ")
        ));
    }
    if !role.name.trim().is_empty() {
        match names::compare_names(&role.name, name) {
            NameMatch::Same => {}
            NameMatch::Confusable => {
                return Err(format!(
                    "the study names {} for role `{}`; `{name}` looks like it but is another text ({}): sign with the name as the study writes it",
                    role.name,
                    role.role,
                    names::confusion_detail(name, &role.name)
                ));
            }
            NameMatch::Different => {
                return Err(format!(
                    "the study names {} for role `{}`, not {name} (to delegate, name the new signer in a new revision of the study)",
                    role.name, role.role
                ));
            }
        }
    }
    Ok(pos)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn iso_time_format() {
        let t = iso_now();
        assert_eq!(t.len(), 20, "{t}");
        let b = t.as_bytes();
        assert_eq!(
            (b[4], b[7], b[10], b[13], b[16], b[19]),
            (b'-', b'-', b'T', b':', b':', b'Z')
        );
    }

    /// SHA-256 as the manifest computes it, against the NIST FIPS 180-2 examples.
    #[test]
    fn sha256_matches_the_nist_vectors() {
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
        assert_eq!(
            sha256_hex(b"abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1"
        );
        assert_eq!(
            sha256_hex(b""),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"
        );
    }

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
