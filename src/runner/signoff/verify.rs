//! `wearwork verify`'s checks: a signed folder against its record, and the record
//! against itself; every line of the account handed to the caller as it is found.
//!
//! In order: the record's chain and seal (each signature's manifest hash, its link to
//! the one before, its key's signature, the seal over the count and the last signature);
//! the folder's files against the last signature's manifest, file by file (ok, changed,
//! missing, extra; a symbolic link is never followed and is reported as such; a FIFO,
//! device or socket is refused, exit 2); `index.html` against the hash of the report
//! signed last; the report rendered again from the folder and the record, byte for byte
//! (only the build that rendered it renders the same bytes: another build fails, saying
//! so, unless `--hash-only`, which checks the hashes only and says it did not render);
//! the signing rules of the study's block; the keys (`--trust`: every signature signed by
//! one of the keys given); the roles signed (`--complete`: every declared role). Exit 0
//! when everything holds, 1 otherwise.

use crate::runner::store::signoff::check::{check_chain, who};
use crate::runner::store::signoff::{
    NOT_COVERED, RECORD_FILE, REPORT_CAP, REPORT_FILE, Record, keys, program, rules,
};
use crate::runner::store::{manifest, sha256_hex};
use crate::runner::{RunError, RunResult};
use ed25519_dalek::VerifyingKey;
use std::path::{Path, PathBuf};

/// What the checks need of their caller: where each line goes, whether a folder that
/// does not read back is a difference, and the report rendered again.
pub trait VerifyIo {
    /// The caller's error (a failure, not a difference).
    type Error: From<RunError>;
    /// One line of the account; `escape`: it may hold a record's or a file name's text,
    /// to be shown with every control or hidden character escaped.
    fn line(&mut self, text: &str, escape: bool) -> Result<(), Self::Error>;
    /// The folder does not open as a run (`e`): its words when that is bad input (a
    /// difference, said as BROKEN), else the failure.
    fn does_not_read_back(&mut self, e: RunError) -> Result<String, Self::Error>;
    /// The report rendered from the folder's run and the record.
    fn render(&mut self, r: &RunResult, record: &Record) -> Result<String, Self::Error>;
}

/// A `--trust` key: for any role, or for one.
pub struct Trusted {
    /// The role it is trusted for (None: any).
    pub role: Option<String>,
    /// The file it was read from.
    pub path: PathBuf,
    /// The key.
    pub key: VerifyingKey,
}

/// What `verify` is asked to require.
pub struct VerifyOptions<'a> {
    /// Check the report by its hash only (do not render it again).
    pub hash_only: bool,
    /// Require every declared role signed.
    pub complete: bool,
    /// The keys every signature must be signed with (none: keys are not required).
    pub trusted: &'a [Trusted],
}

/// What `verify` prints and counts.
struct Report<'a, V: VerifyIo> {
    io: &'a mut V,
    problems: usize,
}

impl<V: VerifyIo> Report<'_, V> {
    fn ok(&mut self, what: &str) -> Result<(), V::Error> {
        self.io.line(&format!("ok       {what}"), true)
    }
    fn note(&mut self, what: &str) -> Result<(), V::Error> {
        self.io.line(&format!("note     {what}"), true)
    }
    /// A problem: `WORD` (CHANGED, MISSING, EXTRA, BROKEN, …) padded to 8 columns.
    fn bad(&mut self, word: &str, what: &str) -> Result<(), V::Error> {
        self.problems += 1;
        self.io.line(&format!("{word:<8} {what}"), true)
    }
}

/// The folder `dir` against its record, each line to `io`: whether everything holds.
pub fn verify<V: VerifyIo>(
    dir: &Path,
    opts: &VerifyOptions<'_>,
    io: &mut V,
) -> Result<bool, V::Error> {
    let Some(record) = crate::runner::store::signoff::read_record(dir).map_err(RunError::from)?
    else {
        io.line(
            &format!(
                "NOT VERIFIED: {} has no {RECORD_FILE}: nothing was signed (`wearwork sign`)",
                dir.display()
            ),
            false,
        )?;
        return Ok(false);
    };
    let Some(last) = record.signatures.last() else {
        io.line(
            &format!(
                "NOT VERIFIED: {}/{RECORD_FILE} holds no signature",
                dir.display()
            ),
            false,
        )?;
        return Ok(false);
    };
    let n = record.signatures.len();
    io.line(
        &format!(
            "{} revision {}: {n} signature{}, the last {} by {} at {}",
            record.document,
            record.revision,
            if n == 1 { "" } else { "s" },
            last.role,
            last.name,
            last.time_utc
        ),
        true,
    )?;
    let mut rep = Report { io, problems: 0 };
    let checked = check_chain(&record);
    for p in &checked.problems {
        rep.bad("BROKEN", &format!("{RECORD_FILE}: {p}"))?;
    }
    // the covered files against the last manifest
    let now = manifest::walk(dir, &NOT_COVERED).map_err(RunError::from)?;
    let c = manifest::compare(&last.manifest, &now);
    for p in &c.ok {
        rep.ok(p)?;
    }
    for (word, list) in [
        ("CHANGED", &c.changed),
        ("MISSING", &c.missing),
        ("EXTRA", &c.extra),
    ] {
        for p in list {
            rep.bad(word, p)?;
        }
    }
    let status = check_report(dir, &record, opts.hash_only, c.matches(), &mut rep)?;
    check_keys(&record, &checked.keys, opts.trusted, &mut rep)?;
    if let Some((status, complete)) = status {
        if opts.complete && !complete {
            rep.bad(
                "INCOMPLETE",
                &format!("{status}: --complete requires every role"),
            )?;
        } else {
            rep.note(&status)?;
        }
    }
    let ok_files = c.ok.len();
    let Report { io, problems } = rep;
    if problems == 0 {
        io.line(
            &format!(
                "VERIFIED: {ok_files} files and the report match signature {n} ({} by {}, manifest {}){}",
                last.role,
                last.name,
                last.manifest_sha256
                    .get(..16)
                    .unwrap_or(&last.manifest_sha256),
                if opts.hash_only {
                    "; the report checked by its hash only (--hash-only)"
                } else {
                    ""
                }
            ),
            true,
        )?;
        Ok(true)
    } else {
        io.line(
            &format!(
                "NOT VERIFIED: {problems} difference{} from signature {n} ({} by {}, {})",
                if problems == 1 { "" } else { "s" },
                last.role,
                last.name,
                last.time_utc
            ),
            true,
        )?;
        Ok(false)
    }
}

/// `index.html` against the hash of the report signed last, then (unless `hash_only`)
/// rendered again from the folder and the record; with matching files, the signing rules
/// and the roles signed (`k of n roles signed …`, and whether all are).
fn check_report<V: VerifyIo>(
    dir: &Path,
    record: &Record,
    hash_only: bool,
    files_match: bool,
    rep: &mut Report<'_, V>,
) -> Result<Option<(String, bool)>, V::Error> {
    let last = record.signatures.last().expect("checked by the caller");
    let n = record.signatures.len();
    let path = dir.join(REPORT_FILE);
    let on_disk = match std::fs::symlink_metadata(&path) {
        Err(_) => {
            rep.bad("MISSING", REPORT_FILE)?;
            None
        }
        Ok(m) if m.file_type().is_symlink() => {
            let t = std::fs::read_link(&path)
                .map(|t| t.display().to_string())
                .unwrap_or_default();
            rep.bad(
                "CHANGED",
                &format!("{REPORT_FILE} (now a symbolic link to {t}, not followed)"),
            )?;
            None
        }
        Ok(_) => Some(
            manifest::hash_regular(&path, REPORT_CAP)
                .map_err(RunError::from)?
                .0,
        ),
    };
    if let Some(h) = &on_disk {
        if *h == last.report.sha256 {
            rep.ok(&format!(
                "{REPORT_FILE} is the report rendered with signature {n} (its hash)"
            ))?;
        } else {
            rep.bad(
                "CHANGED",
                &format!("{REPORT_FILE}: not the report rendered with signature {n}"),
            )?;
        }
    }
    if !files_match {
        return Ok(None);
    }
    // a folder whose files match but do not read back as the run they say (summary.json
    // not what its samples give, …) is a difference, said as such
    let r = match crate::runner::open(dir) {
        Ok(r) => r,
        Err(e) => {
            let e = rep.io.does_not_read_back(e)?;
            rep.bad("BROKEN", &format!("the folder does not read back: {e}"))?;
            return Ok(None);
        }
    };
    let roles = check_rules(record, &r, rep)?;
    if hash_only {
        rep.note(&format!(
            "{REPORT_FILE} not rendered again (--hash-only): the report is checked by its hash only"
        ))?;
        return Ok(roles);
    }
    let html = rep.io.render(&r, record)?;
    let again = sha256_hex(html.as_bytes());
    if on_disk.as_deref() == Some(again.as_str()) {
        rep.ok(&format!(
            "{REPORT_FILE} is the report rendered again from the folder and {RECORD_FILE}"
        ))?;
    } else if last.report.program != program() {
        rep.bad(
            "CHANGED",
            &format!(
                "{REPORT_FILE} cannot be rendered again byte for byte by this program: it was rendered by {}, this is {} (verify with the build that signed it, or give --hash-only to check the hashes only)",
                last.report.program,
                program()
            ),
        )?;
    } else {
        rep.bad(
            "CHANGED",
            &format!(
                "{REPORT_FILE}: not the report rendered again from the folder and {RECORD_FILE}"
            ),
        )?;
    }
    Ok(roles)
}

/// The signing rules of the study's block against the record, and the roles signed
/// (`k of n roles signed …`, and whether every role is).
fn check_rules<V: VerifyIo>(
    record: &Record,
    r: &crate::runner::RunResult,
    rep: &mut Report<'_, V>,
) -> Result<Option<(String, bool)>, V::Error> {
    let n = record.signatures.len();
    let mut roles = None;
    if let Some(block) = r.study.study.signoff.as_ref() {
        for p in rules::rule_problems(record, block) {
            rep.bad("BROKEN", &format!("{RECORD_FILE}: {p}"))?;
        }
        if record.study_as_run_sha256 != r.summary.study_as_run_sha256 {
            rep.bad(
                "BROKEN",
                &format!(
                    "{RECORD_FILE}: study_as_run_sha256 is not the hash of the study as run in summary.json"
                ),
            )?;
        }
        let missing: Vec<&str> = block
            .roles
            .iter()
            .filter(|ro| !record.signatures.iter().any(|s| s.role == ro.role))
            .map(|ro| ro.role.as_str())
            .collect();
        let status = format!(
            "{n} of {} roles signed{}",
            block.roles.len(),
            if missing.is_empty() {
                String::new()
            } else {
                format!(
                    " (not signed: {}; a record cut back to an earlier signature looks like this too)",
                    missing.join(", ")
                )
            }
        );
        roles = Some((status, missing.is_empty()));
    } else {
        rep.bad(
            "BROKEN",
            &format!("{RECORD_FILE}: the study as run has no `signoff:` block"),
        )?;
    }
    Ok(roles)
}

/// Whose key signed each signature; with `--trust`, every signature must be signed by
/// one of the keys given for any role or (`ROLE=FILE`) for its role (one key on two
/// signatures is BROKEN by the record's rules, [`rules::rule_problems`]).
fn check_keys<V: VerifyIo>(
    record: &Record,
    verified: &[Option<VerifyingKey>],
    trusted: &[Trusted],
    rep: &mut Report<'_, V>,
) -> Result<(), V::Error> {
    for (i, (s, k)) in record.signatures.iter().zip(verified).enumerate() {
        let who = who(i, &s.role, &s.name);
        let fp = k.as_ref().map(keys::fingerprint);
        let for_role = |t: &&Trusted| t.role.as_deref().is_none_or(|r| r == s.role);
        let from = k.and_then(|k| trusted.iter().filter(for_role).find(|t| t.key == k));
        let other_role = k.and_then(|k| trusted.iter().find(|t| t.key == k));
        match (&fp, from) {
            (Some(fp), Some(t)) => {
                rep.ok(&format!("{who}: signed with key {fp}, trusted ({})", t.what()))?
            }
            (Some(fp), None) if trusted.is_empty() => rep.note(&format!(
                "{who}: signed with key {fp} (Ed25519; give --trust PUBKEY to require it)"
            ))?,
            (Some(fp), None) => match other_role {
                Some(t) => rep.bad(
                    "UNTRUSTED",
                    &format!(
                        "{who}: signed with key {fp}, which is trusted for another role only ({})",
                        t.what()
                    ),
                )?,
                None => rep.bad(
                    "UNTRUSTED",
                    &format!("{who}: signed with key {fp}, which is none of the --trust keys"),
                )?,
            },
            (None, _) if s.key.is_some() => {} // its key did not verify: said as BROKEN
            (None, _) if trusted.is_empty() => rep.note(&format!(
                "{who}: no key (a record without keys is tamper-evident, not proof of who signed)"
            ))?,
            (None, _) => rep.bad(
                "UNTRUSTED",
                &format!("{who}: not signed with a key, and --trust requires every signature signed by one of its keys"),
            )?,
        }
    }
    for t in trusted {
        if let Some(r) = &t.role
            && !record.signatures.iter().any(|s| s.role == *r)
        {
            rep.note(&format!(
                "--trust {}: no signature of role `{r}` in this record",
                t.what()
            ))?;
        }
    }
    Ok(())
}

impl Trusted {
    fn what(&self) -> String {
        match &self.role {
            Some(r) => format!("{r}={}", self.path.display()),
            None => self.path.display().to_string(),
        }
    }
}
