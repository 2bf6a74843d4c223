//! `wearwork sign DIR --role ROLE --name NAME [--comment TEXT]` and `wearwork verify DIR`:
//! a run folder signed as the study's controlled document (its `signoff:` block,
//! [`crate::study::signoff`]).
//!
//! `sign` records a signature in `DIR/signoff.json` ([`Record`]): who, which role, UTC
//! time (ISO 8601), comment, and a manifest — the SHA-256 of every file of the folder the
//! report is made from ([`COVERED`]: every file but signoff.json, index.html and the run
//! lock). Then it renders the report again with the signature in its approval table and
//! records the report's SHA-256. The rules a quality-assurance officer expects:
//!
//! * only a complete, unsharded run folder of a study with a `signoff:` block is signed
//!   (a shard, an unfinished run or a folder being written is refused);
//! * the role is one the block declares; roles sign in the declared order, each once;
//! * one person signs one role of a revision (names compared without case and extra
//!   spaces); a role the block names a person for is signed by that person;
//! * a folder whose files changed since the last signature is refused, naming the files.
//!
//! A refusal is bad input: exit code 2, with the reason; nothing is written.
//!
//! `verify` computes the manifest again and reports, file by file, what matches the last
//! signature and what does not (changed, missing, extra); checks that each signature
//! follows the one before it (the record was not edited by hand); compares index.html
//! with the hash recorded after the last signature, and renders the report again from the
//! folder and the record to compare it byte for byte (the report's date and versions come
//! from the folder's files, so the same build renders the same bytes). Exit 0 when
//! everything matches, 1 otherwise.
//!
//! This is integrity against accidental change and a record of intent, not a
//! cryptographic identity of the signer (README "Signing a report").

use super::AppError;
use super::args::{SignArgs, VerifyArgs};
use crate::report::signoff::{
    COVERED, RECORD_FILE, RECORD_FORMAT, Record, ReportHash, Signature, manifest_text, program,
};
use crate::runner::store::{self, RunLock, StoreError, sha256_hex, write_atomic};
use crate::study::signoff::same_person;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

/// The report file of a run folder (not in the manifest: re-rendered by each signature).
pub const REPORT_FILE: &str = "index.html";

/// The run lock (not in the manifest: it comes and goes with the runs).
const LOCK_FILE: &str = ".wearwork.lock";

/// The folder's `signoff.json`, if it has one (a file wearwork did not write is bad input,
/// exit 2).
pub fn read_record(dir: &Path) -> Result<Option<Record>, AppError> {
    let p = dir.join(RECORD_FILE);
    if !p.exists() {
        return Ok(None);
    }
    let r: Record = store::read_json(&p, "not a wearwork signature record")?;
    if r.format != RECORD_FORMAT {
        return Err(StoreError::NotOurs {
            path: p.display().to_string(),
            what: "a signature record of another format".into(),
            detail: format!(
                "format {}, this program reads format {RECORD_FORMAT}",
                r.format
            ),
        }
        .into());
    }
    Ok(Some(r))
}

/// A warning on standard error when a report rendered again (`wearwork report`) is not
/// the one recorded after the last signature: `verify` will say so.
pub fn warn_if_report_differs(record: &Record, html: &str) {
    if let Some(rep) = &record.report
        && rep.sha256 != sha256_hex(html.as_bytes())
    {
        eprintln!(
            "warning: the report rendered now is not the one recorded after the last signature (rendered by {}; this is {}): `wearwork verify` will report {REPORT_FILE} as changed",
            rep.program,
            program()
        );
    }
}

/// The SHA-256 of every covered file of `dir` ([`COVERED`]), by path relative to it (with
/// `/`), sorted.
pub fn manifest(dir: &Path) -> Result<BTreeMap<String, String>, AppError> {
    let mut out = BTreeMap::new();
    walk(dir, "", &mut out)?;
    Ok(out)
}

fn walk(dir: &Path, prefix: &str, out: &mut BTreeMap<String, String>) -> Result<(), AppError> {
    let entries = std::fs::read_dir(dir).map_err(store::io("cannot read the folder", dir))?;
    for e in entries {
        let e = e.map_err(store::io("cannot read the folder", dir))?;
        let path = e.path();
        let Some(name) = e.file_name().to_str().map(str::to_string) else {
            return Err(AppError::Unusable(format!(
                "{}: a file name that is not UTF-8 cannot be listed in a manifest",
                path.display()
            )));
        };
        let rel = format!("{prefix}{name}");
        if prefix.is_empty() && (name == RECORD_FILE || name == REPORT_FILE || name == LOCK_FILE) {
            continue;
        }
        let meta = std::fs::metadata(&path).map_err(store::io("cannot read", &path))?;
        if meta.is_dir() {
            walk(&path, &format!("{rel}/"), out)?;
        } else {
            let bytes = std::fs::read(&path).map_err(store::io("cannot read", &path))?;
            out.insert(rel, sha256_hex(&bytes));
        }
    }
    Ok(())
}

/// How the folder's files compare with a manifest.
#[derive(Debug, Default, PartialEq)]
pub struct Comparison {
    /// Files with the hash of the manifest.
    pub ok: Vec<String>,
    /// Files whose content changed.
    pub changed: Vec<String>,
    /// Files of the manifest that are gone.
    pub missing: Vec<String>,
    /// Files not in the manifest.
    pub extra: Vec<String>,
}

impl Comparison {
    /// Whether every file matches.
    pub fn matches(&self) -> bool {
        self.changed.is_empty() && self.missing.is_empty() && self.extra.is_empty()
    }
    /// The files that differ, one phrase (`changed: c1/samples.csv; extra: notes.txt`).
    pub fn differences(&self) -> String {
        [
            ("changed", &self.changed),
            ("missing", &self.missing),
            ("extra", &self.extra),
        ]
        .iter()
        .filter(|(_, v)| !v.is_empty())
        .map(|(w, v)| format!("{w}: {}", v.join(", ")))
        .collect::<Vec<_>>()
        .join("; ")
    }
}

/// The folder's files (`now`) against a signature's manifest (`signed`).
pub fn compare(signed: &BTreeMap<String, String>, now: &BTreeMap<String, String>) -> Comparison {
    let mut c = Comparison::default();
    for (p, h) in signed {
        match now.get(p) {
            Some(x) if x == h => c.ok.push(p.clone()),
            Some(_) => c.changed.push(p.clone()),
            None => c.missing.push(p.clone()),
        }
    }
    c.extra = now
        .keys()
        .filter(|p| !signed.contains_key(*p))
        .cloned()
        .collect();
    c
}

/// The SHA-256 of a signature as the next one chains to it (its compact JSON).
fn signature_hash(s: &Signature) -> Result<String, AppError> {
    let bytes = serde_json::to_vec(s).map_err(|source| AppError::Json {
        what: "a signature",
        source,
    })?;
    Ok(sha256_hex(&bytes))
}

/// The problems of a record's chain: each signature's manifest hash is its manifest's,
/// and each follows the one before it.
fn chain_problems(r: &Record) -> Result<Vec<String>, AppError> {
    let mut out = Vec::new();
    let mut previous: Option<String> = None;
    for (i, s) in r.signatures.iter().enumerate() {
        let who = format!("signature {} ({} by {})", i + 1, s.role, s.name);
        if sha256_hex(manifest_text(&s.manifest).as_bytes()) != s.manifest_sha256 {
            out.push(format!(
                "{who}: its manifest_sha256 is not the hash of its manifest (the record was edited)"
            ));
        }
        if s.previous_sha256 != previous {
            out.push(format!(
                "{who}: previous_sha256 is not the hash of the signature before it (a signature was removed, added or edited by hand)"
            ));
        }
        previous = Some(signature_hash(s)?);
    }
    Ok(out)
}

/// The current UTC time, ISO 8601 (`2026-12-15T05:30:00Z`).
fn iso_now() -> String {
    // store::utc_now gives `YYYY-MM-DD HH:MM:SS UTC`
    let t = store::utc_now();
    format!("{}T{}Z", &t[..10], &t[11..19])
}

/// One line of text given on the command line: not empty (unless allowed), no control
/// character, at most `max` characters.
fn one_line(flag: &str, s: &str, may_be_empty: bool, max: usize) -> Result<(), AppError> {
    let bad = |why: String| Err(AppError::Usage(format!("{flag}: {why}")));
    if !may_be_empty && s.trim().is_empty() {
        return bad("is empty".into());
    }
    if s.chars().any(char::is_control) {
        return bad("contains a line break or another control character".into());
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
    args.shared.only("sign", &[])?;
    let dir = &args.dir;
    one_line("--name", &args.name, false, 120)?;
    one_line("--comment", &args.comment, true, 500)?;
    let name = args.name.split_whitespace().collect::<Vec<_>>().join(" ");
    let refuse = |why: String| AppError::Unusable(format!("cannot sign {}: {why}", dir.display()));
    // a folder signed before: its files first, before anything reads them (a changed
    // samples.csv may no longer parse)
    let earlier = read_record(dir)?;
    let changed_since = |now: &BTreeMap<String, String>| -> Result<(), AppError> {
        let Some(last) = earlier.as_ref().and_then(|rec| rec.signatures.last()) else {
            return Ok(());
        };
        let c = compare(&last.manifest, now);
        if !c.matches() {
            return Err(refuse(format!(
                "its files changed since the last signature ({} by {}, {}): {}; a signed folder is not signed again after a change (run the study again into a new folder, or restore the files)",
                last.role,
                last.name,
                last.time_utc,
                c.differences()
            )));
        }
        Ok(())
    };
    changed_since(&manifest(dir)?)?;
    // a complete, unsharded run folder (`open` refuses a shard, an unfinished run and a
    // folder a run is writing into); the lock keeps a run (or another `sign`) out
    let r = crate::runner::open(dir)?;
    let _lock = RunLock::acquire(dir)?;
    // the files as signed, hashed under the lock
    let now = manifest(dir)?;
    changed_since(&now)?;
    let Some(block) = r.study.study.signoff.as_ref() else {
        return Err(refuse(format!(
            "its study `{}` has no `signoff:` block (document number, revision, the roles that sign); add one to the study and run it again: a report is signed as a numbered, revised document",
            r.study.study.name
        )));
    };
    let declared: Vec<&str> = block.roles.iter().map(|x| x.role.as_str()).collect();
    let Some(pos) = block.roles.iter().position(|x| x.role == args.role) else {
        return Err(refuse(format!(
            "role `{}` is not one the study's signoff block declares (it declares {})",
            args.role,
            declared
                .iter()
                .map(|d| format!("`{d}`"))
                .collect::<Vec<_>>()
                .join(", ")
        )));
    };
    let role = &block.roles[pos];
    let mut record = match earlier {
        Some(rec) => rec,
        None => Record {
            format: RECORD_FORMAT,
            document: block.document.clone(),
            revision: block.revision.clone(),
            study_as_run_sha256: r.summary.study_as_run_sha256.clone(),
            covered: COVERED.to_string(),
            signatures: Vec::new(),
            report: None,
        },
    };
    if record.document != block.document || record.revision != block.revision {
        return Err(refuse(format!(
            "{RECORD_FILE} holds signatures of {} revision {}, but the study as run is {} revision {}",
            record.document, record.revision, block.document, block.revision
        )));
    }
    let chain = chain_problems(&record)?;
    if !chain.is_empty() {
        return Err(refuse(format!(
            "{RECORD_FILE} does not hold an unbroken chain of signatures: {}",
            chain.join("; ")
        )));
    }
    if let Some(s) = record.signatures.iter().find(|s| s.role == role.role) {
        return Err(refuse(format!(
            "role `{}` is already signed (by {}, {}); a role is signed once per revision",
            role.role, s.name, s.time_utc
        )));
    }
    if let Some(s) = record
        .signatures
        .iter()
        .find(|s| same_person(&s.name, &name))
    {
        return Err(refuse(format!(
            "{} already signed role `{}` of this revision; one person does not sign two roles (independence of {} from {})",
            s.name, s.role, role.role, s.role
        )));
    }
    if let Some(before) = block.roles[..pos]
        .iter()
        .find(|x| !record.signatures.iter().any(|s| s.role == x.role))
    {
        return Err(refuse(format!(
            "role `{}` signs after `{}`, which has not signed yet (the roles sign in the order the study declares: {})",
            role.role,
            before.role,
            declared.join(", ")
        )));
    }
    if !role.name.trim().is_empty() && !same_person(&role.name, &name) {
        return Err(refuse(format!(
            "the study names {} for role `{}`, not {name} (to delegate, name the new signer in a new revision of the study)",
            role.name, role.role
        )));
    }
    let previous_sha256 = match record.signatures.last() {
        Some(s) => Some(signature_hash(s)?),
        None => None,
    };
    record.signatures.push(Signature {
        role: role.role.clone(),
        label: role.label().to_string(),
        name: name.clone(),
        function: role.function.clone(),
        time_utc: iso_now(),
        comment: args.comment.trim().to_string(),
        program: program(),
        manifest_sha256: sha256_hex(manifest_text(&now).as_bytes()),
        manifest: now,
        previous_sha256,
    });
    // the report with the new signature; the record first (with the report's hash), then
    // the report: a crash between the two leaves a record whose report `verify` flags and
    // `wearwork report DIR` writes again
    let html = crate::report::render_signed(&r, Some(&record))?;
    record.report = Some(ReportHash {
        file: REPORT_FILE.into(),
        sha256: sha256_hex(html.as_bytes()),
        program: program(),
    });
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
    writeln!(out, "record: {}", dir.join(RECORD_FILE).display())?;
    writeln!(out, "report: {}", dir.join(REPORT_FILE).display())?;
    Ok(ExitCode::SUCCESS)
}

/// `wearwork verify`: the folder against its last signature; exit 0 when everything
/// matches, 1 otherwise.
pub fn execute_verify(args: &VerifyArgs, out: &mut impl Write) -> Result<ExitCode, AppError> {
    args.shared.only("verify", &[])?;
    let dir = &args.dir;
    if !dir.is_dir() {
        return Err(AppError::Unusable(format!(
            "{} is not a folder",
            dir.display()
        )));
    }
    let Some(record) = read_record(dir)? else {
        writeln!(
            out,
            "NOT VERIFIED: {} has no {RECORD_FILE}: nothing was signed (`wearwork sign`)",
            dir.display()
        )?;
        return Ok(ExitCode::from(1));
    };
    let Some(last) = record.signatures.last() else {
        writeln!(
            out,
            "NOT VERIFIED: {}/{RECORD_FILE} holds no signature",
            dir.display()
        )?;
        return Ok(ExitCode::from(1));
    };
    let mut problems = 0usize;
    writeln!(
        out,
        "{} revision {}: {} signature{}, the last {} by {} at {}",
        record.document,
        record.revision,
        record.signatures.len(),
        if record.signatures.len() == 1 {
            ""
        } else {
            "s"
        },
        last.role,
        last.name,
        last.time_utc
    )?;
    for p in chain_problems(&record)? {
        problems += 1;
        writeln!(out, "BROKEN   {RECORD_FILE}: {p}")?;
    }
    // the covered files against the last manifest
    let now = manifest(dir)?;
    let c = compare(&last.manifest, &now);
    for p in &c.ok {
        writeln!(out, "ok       {p}")?;
    }
    for (word, list) in [
        ("CHANGED ", &c.changed),
        ("MISSING ", &c.missing),
        ("EXTRA   ", &c.extra),
    ] {
        for p in list {
            problems += 1;
            writeln!(out, "{word} {p}")?;
        }
    }
    // the report: its recorded hash, then rendered again
    let report_path = dir.join(REPORT_FILE);
    match (std::fs::read(&report_path), &record.report) {
        (Err(_), _) => {
            problems += 1;
            writeln!(out, "MISSING  {REPORT_FILE}")?;
        }
        (Ok(_), None) => {
            problems += 1;
            writeln!(
                out,
                "CHANGED  {REPORT_FILE}: the record holds no hash of the report rendered after the last signature"
            )?;
        }
        (Ok(bytes), Some(rep)) => {
            if sha256_hex(&bytes) == rep.sha256 {
                writeln!(
                    out,
                    "ok       {REPORT_FILE} (the report rendered after the last signature)"
                )?;
            } else {
                problems += 1;
                writeln!(
                    out,
                    "CHANGED  {REPORT_FILE}: not the report rendered after the last signature"
                )?;
            }
            // rendered again from the folder and the record: the same build gives the
            // same bytes; another build may word its provenance differently
            if c.matches() {
                let again = crate::runner::open(dir)
                    .map_err(AppError::from)
                    .and_then(|r| Ok(crate::report::render_signed(&r, Some(&record))?));
                match again {
                    Ok(html) if html.as_bytes() == bytes.as_slice() => writeln!(
                        out,
                        "ok       {REPORT_FILE} is the report rendered again from the folder and {RECORD_FILE}"
                    )?,
                    Ok(_) if rep.program != program() => writeln!(
                        out,
                        "note     {REPORT_FILE} not compared with a rendering by this program: it was rendered by {}, this is {}",
                        rep.program,
                        program()
                    )?,
                    Ok(_) => {
                        problems += 1;
                        writeln!(
                            out,
                            "CHANGED  {REPORT_FILE}: not the report rendered again from the folder and {RECORD_FILE}"
                        )?;
                    }
                    Err(e) => {
                        problems += 1;
                        writeln!(
                            out,
                            "BROKEN   {REPORT_FILE}: the report cannot be rendered again: {e}"
                        )?;
                    }
                }
            }
        }
    }
    if problems == 0 {
        writeln!(
            out,
            "VERIFIED: {} files and the report match signature {} ({} by {}, manifest {})",
            c.ok.len(),
            record.signatures.len(),
            last.role,
            last.name,
            &last.manifest_sha256[..16.min(last.manifest_sha256.len())]
        )?;
        Ok(ExitCode::SUCCESS)
    } else {
        writeln!(
            out,
            "NOT VERIFIED: {problems} difference{} from signature {} ({} by {}, {})",
            if problems == 1 { "" } else { "s" },
            record.signatures.len(),
            last.role,
            last.name,
            last.time_utc
        )?;
        Ok(ExitCode::from(1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(pairs: &[(&str, &str)]) -> BTreeMap<String, String> {
        pairs
            .iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect()
    }

    #[test]
    fn comparison_names_changed_missing_and_extra_files() {
        let signed = m(&[("a", "1"), ("b", "2"), ("c", "3")]);
        let now = m(&[("a", "1"), ("b", "9"), ("d", "4")]);
        let c = compare(&signed, &now);
        assert_eq!(c.ok, ["a"]);
        assert_eq!(c.changed, ["b"]);
        assert_eq!(c.missing, ["c"]);
        assert_eq!(c.extra, ["d"]);
        assert!(!c.matches());
        assert_eq!(c.differences(), "changed: b; missing: c; extra: d");
        assert!(compare(&signed, &signed).matches());
    }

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
