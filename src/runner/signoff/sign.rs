//! `wearwork sign`'s work: the folder claimed (its lock, its record checked, its files
//! hashed), the signing rules kept, the signature added ([`begin`]); then, with the
//! report rendered with it, the report's hash, the key's signature, the seal, and the
//! record and report written ([`finish`]). A refusal is bad input (exit code 2), with the
//! reason; nothing is written.

use crate::runner::store::signoff::{
    COVERED, LOCK_FILE, LOCK_WAIT, NOT_COVERED, RECORD_FILE, RECORD_FORMAT, REPORT_FILE, Record,
    ReportHash, Seal, Signature, check, keys, manifest_text, program, read_record, rules,
};
use crate::runner::store::{self, RunLock, StoreError, hooks, manifest, sha256_hex, write_atomic};
use crate::runner::{RunError, RunResult};
use crate::study::names;
use ed25519_dalek::SigningKey;
use std::collections::BTreeMap;
use std::path::Path;
use std::time::{Duration, Instant};

/// What `sign` asks for: who signs which role, with what comment and key.
pub struct SignRequest<'a> {
    /// The run folder.
    pub dir: &'a Path,
    /// The role signed (a `signoff.roles[].role` key).
    pub role: &'a str,
    /// Who signs (one line, spaces collapsed).
    pub name: &'a str,
    /// The comment recorded.
    pub comment: &'a str,
    /// The key the signature is also signed with.
    pub key: Option<SigningKey>,
}

/// A signature added to the record under the folder's lock, waiting for the report
/// rendered with it ([`finish`]).
pub struct Pending {
    _lock: RunLock,
    /// The folder's run (to render the report from).
    pub run: RunResult,
    /// The record with the new signature last (its report hash, key signature and seal
    /// not yet filled).
    pub record: Record,
    /// The role's index in the block.
    pub role: usize,
    key: Option<SigningKey>,
    files: BTreeMap<String, String>,
    dir: std::path::PathBuf,
}

/// The current UTC time, ISO 8601 (`2026-12-15T05:30:00Z`).
fn iso_now() -> String {
    // store::utc_now gives `YYYY-MM-DD HH:MM:SS UTC`
    let t = store::utc_now();
    format!("{}T{}Z", &t[..10], &t[11..19])
}

/// The folder's lock for signing: taken at once, or after waiting up to [`LOCK_WAIT`]
/// for the process that holds it (said once on standard error); still held after that is
/// bad input (exit 2).
fn lock_for_signing(dir: &Path) -> Result<RunLock, RunError> {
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
                return Err(RunError::Unusable(format!(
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
fn refuse_links(dir: &Path, listing: &manifest::Listing) -> Result<(), RunError> {
    match manifest::links(listing).first() {
        Some((p, t)) => Err(RunError::Unusable(format!(
            "cannot sign {}: {p} is a symbolic link (to {t}); a signed folder holds its files themselves (wearwork never follows a link in it): replace the link by the file, or remove it",
            dir.display()
        ))),
        None => Ok(()),
    }
}

/// A file with more than one hard link in a folder to be signed is refused: another name
/// of the same file (perhaps outside the folder) would change it unseen by the folder.
fn refuse_hard_links(dir: &Path, listing: &manifest::Listing) -> Result<(), RunError> {
    match manifest::hard_links(listing).first() {
        Some((p, n)) => Err(RunError::Unusable(format!(
            "cannot sign {}: {p} has {n} hard links (other names of the same file, perhaps outside the folder, would change it unseen); a signed folder holds files of its own: replace it by a copy (`cp {p} {p}.new && mv {p}.new {p}`)",
            dir.display()
        ))),
        None => Ok(()),
    }
}

/// The folder's record (if any), read under the lock; one whose chain or seal does not
/// check is refused.
fn checked_record(dir: &Path) -> Result<Option<Record>, RunError> {
    let earlier = read_record(dir)?;
    if let Some(rec) = &earlier {
        let checked = check::check_chain(rec);
        if !checked.problems.is_empty() {
            return Err(RunError::Unusable(format!(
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
) -> Result<BTreeMap<String, String>, RunError> {
    let listing = manifest::walk(dir, &NOT_COVERED)?;
    if let Some(last) = earlier.and_then(|rec| rec.signatures.last()) {
        let c = manifest::compare(&last.manifest, &listing);
        if !c.matches() {
            return Err(RunError::Unusable(format!(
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
fn refuse_recomputed(r: &crate::runner::RunResult) -> Result<(), RunError> {
    match r.recomputed.first() {
        None => Ok(()),
        Some(first) => Err(RunError::Unusable(format!(
            "cannot sign {}: it was written by another build of wearwork, whose statistics differ from this build's ({first}); sign it with the build that ran it, or run the study again with this build into a new --out folder",
            r.out.display()
        ))),
    }
}

/// Claim the folder and add the signature of `req` to its record (the report not yet
/// rendered: [`finish`]).
pub fn begin(req: SignRequest<'_>) -> Result<Pending, RunError> {
    let dir = req.dir;
    let name = req.name.to_string();
    let refuse = |why: String| RunError::Unusable(format!("cannot sign {}: {why}", dir.display()));
    if !dir.is_dir() {
        return Err(refuse("it is not a folder".into()));
    }
    // a folder without a summary: the runner's own words (an unfinished run, a run in
    // progress, not a run folder), which try the lock themselves
    if std::fs::symlink_metadata(dir.join("summary.json")).is_err() {
        crate::runner::open(dir)?;
    }
    // the lock first: the record is read, checked and written under it
    let lock = lock_for_signing(dir)?;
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
    let pos = rules::check_rules(&record, block, req.role, &name).map_err(refuse)?;
    if let Some(k) = &req.key {
        rules::refuse_reused_key(&record, k).map_err(refuse)?;
    }
    let role = &block.roles[pos];
    let signing_program = program();
    record.signatures.push(Signature {
        role: role.role.clone(),
        label: role.label().to_string(),
        name: name.clone(),
        function: role.function.clone(),
        time_utc: iso_now(),
        comment: req.comment.trim().to_string(),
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
        key: req
            .key
            .as_ref()
            .map(|k| keys::public_key(&k.verifying_key())),
        key_signature: None,
    });
    Ok(Pending {
        _lock: lock,
        run: r,
        record,
        role: pos,
        key: req.key,
        files: now,
        dir: dir.to_path_buf(),
    })
}

/// Finish the signature of `p` with `html`, the report rendered with it: its hash into
/// the signature, the key's signature of it all, the seal; the folder's files checked
/// unchanged; the record written, then the report. The record and the folder's run.
pub fn finish(p: Pending, html: &str) -> Result<(Record, RunResult), RunError> {
    let Pending {
        _lock,
        run: r,
        mut record,
        key: signing_key,
        files: now,
        dir,
        ..
    } = p;
    let dir = dir.as_path();
    let refuse = |why: String| RunError::Unusable(format!("cannot sign {}: {why}", dir.display()));
    // the report's hash into the signature, the key's signature of it all, and the seal
    {
        let s = record.signatures.last_mut().expect("pushed above");
        s.report.sha256 = sha256_hex(html.as_bytes());
        if let Some(k) = &signing_key {
            s.key_signature = Some(keys::sign(k, &s.signed_bytes()));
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
    Ok((record, r))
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
}
