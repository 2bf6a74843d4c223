//! `signoff.json` read safely and checked: the chain of signatures, the seal that closes
//! it, the keys, and the signing rules of the study's block (docs/SIGNOFF.md).

use super::super::AppError;
use super::key;
use crate::report::signoff::{RECORD_FILE, RECORD_FORMAT, Record, Signature, manifest_text};
use crate::runner::store::{StoreError, io, manifest, sha256_hex};
use crate::study::names::{self, NameMatch};
use crate::study::signoff::Signoff;
use ed25519_dalek::VerifyingKey;
use std::path::Path;

/// The largest `signoff.json` read: 64 MiB (a record of three signatures of a folder of a
/// thousand files is about 300 KB).
pub const RECORD_CAP: u64 = 64 << 20;

fn not_ours(p: &Path, what: &str, detail: String) -> AppError {
    StoreError::NotOurs {
        path: p.display().to_string(),
        what: what.to_string(),
        detail,
    }
    .into()
}

/// The folder's `signoff.json`, if it has one, read without following a link and without
/// waiting on a FIFO, at most [`RECORD_CAP`] bytes. A file that is not a record of this
/// format is bad input (exit 2); a record of format 1 is named as such.
pub fn read_record(dir: &Path) -> Result<Option<Record>, AppError> {
    let p = dir.join(RECORD_FILE);
    match std::fs::symlink_metadata(&p) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(io("cannot read", &p)(e).into()),
        Ok(_) => {}
    }
    let bytes = manifest::read_regular(&p, RECORD_CAP)?;
    let what = "not a wearwork signature record";
    let v: serde_json::Value =
        serde_json::from_slice(&bytes).map_err(|e| not_ours(&p, what, e.to_string()))?;
    match v.get("format").and_then(serde_json::Value::as_u64) {
        Some(f) if f == u64::from(RECORD_FORMAT) => {}
        Some(1) => {
            return Err(not_ours(
                &p,
                "a signature record of format 1",
                format!(
                    "written by an earlier wearwork, whose records left the report's hash, its program and the last signature outside the chain of signatures (a rewritten report or a removed last signature went unseen); this program reads format {RECORD_FORMAT} only: check the folder with the build that signed it, and sign a new run of the study to get a record of format {RECORD_FORMAT}"
                ),
            ));
        }
        Some(f) => {
            return Err(not_ours(
                &p,
                "a signature record of another format",
                format!("format {f}, this program reads format {RECORD_FORMAT}"),
            ));
        }
        None => return Err(not_ours(&p, what, "it has no `format`".into())),
    }
    let r: Record = serde_json::from_value(v).map_err(|e| not_ours(&p, what, e.to_string()))?;
    Ok(Some(r))
}

/// What a record's checks found: the problems, and per signature the key that signed it
/// (None: no key, or a key that did not verify).
pub struct Checked {
    /// One sentence per problem (`signature 2 (checked by B. Checker): …`).
    pub problems: Vec<String>,
    /// The key of each signature that verified.
    pub keys: Vec<Option<VerifyingKey>>,
}

/// Who a signature is, in messages (its role and name escaped: [`names::escaped`]).
pub fn who(i: usize, role: &str, name: &str) -> String {
    format!(
        "signature {} ({} by {})",
        i + 1,
        names::escaped(role),
        names::escaped(name)
    )
}

fn is_sha256(s: &str) -> bool {
    s.len() == 64 && s.bytes().all(|b| matches!(b, b'0'..=b'9' | b'a'..=b'f'))
}

/// The chain of a record: each signature's manifest hash is its manifest's; each links to
/// the one before it (the first to the header); each keyed signature verifies; the seal
/// counts the signatures and hashes the last one as it is.
pub fn check_chain(r: &Record) -> Checked {
    let mut problems = Vec::new();
    let mut keys = Vec::new();
    let mut previous = r.header_sha256();
    for (i, s) in r.signatures.iter().enumerate() {
        let who = who(i, &s.role, &s.name);
        if sha256_hex(manifest_text(&s.manifest).as_bytes()) != s.manifest_sha256 {
            problems.push(format!(
                "{who}: its manifest_sha256 is not the hash of its manifest (the manifest or its hash was edited)"
            ));
        }
        if s.previous_sha256 != previous {
            problems.push(if i == 0 {
                format!(
                    "{who}: previous_sha256 is not the hash of the record's header (its document, revision, study hash or format was edited)"
                )
            } else {
                format!(
                    "{who}: previous_sha256 is not the hash of signature {i} (a signature before it was removed, added or edited)"
                )
            });
        }
        if !is_sha256(&s.report.sha256) || s.report.program.is_empty() {
            problems.push(format!(
                "{who}: it holds no hash of the report rendered with it"
            ));
        }
        match (&s.key, &s.key_signature) {
            (Some(pk), sig) => match key::check(pk, &s.signed_bytes(), sig.as_deref()) {
                Ok(k) => keys.push(Some(k)),
                Err(e) => {
                    problems.push(format!("{who}: {e}"));
                    keys.push(None);
                }
            },
            (None, Some(_)) => {
                problems.push(format!(
                    "{who}: it holds a key_signature but no key (the key was removed)"
                ));
                keys.push(None);
            }
            (None, None) => keys.push(None),
        }
        previous = s.sha256();
    }
    let now = r.seal_now();
    let n = r.signatures.len();
    if r.seal.signatures != n {
        problems.push(format!(
            "the seal counts {} signature{}, the record holds {n}: a signature was removed or added after the record was sealed",
            r.seal.signatures,
            if r.seal.signatures == 1 { "" } else { "s" }
        ));
    } else if r.seal.last_sha256 != now.last_sha256 {
        problems.push(format!(
            "the seal does not hold the hash of signature {n} as it is now: the last signature was edited (its name, comment, manifest, report hash or key) or replaced"
        ));
    } else if r.seal.sha256 != now.sha256 {
        problems.push(
            "the seal's sha256 is not the hash of the record's header, count and last signature (the seal or the header was edited)".into(),
        );
    }
    Checked { problems, keys }
}

/// The rules of the study's block that every signature of `r` must have kept: the
/// document and revision, roles declared and signed in order, each once, the block's
/// label and function, no invisible character, one person one role (names compared as
/// [`names::compare_names`] does), and the person the block names for a role.
pub fn rule_problems(r: &Record, b: &Signoff) -> Vec<String> {
    let mut out = Vec::new();
    if r.document != b.document || r.revision != b.revision {
        out.push(format!(
            "{RECORD_FILE} holds signatures of {} revision {}, but the study as run is {} revision {}",
            r.document, r.revision, b.document, b.revision
        ));
    }
    if r.signatures.len() > b.roles.len() {
        out.push(format!(
            "{RECORD_FILE} holds {} signatures, the study's block declares {} roles",
            r.signatures.len(),
            b.roles.len()
        ));
    }
    for (i, s) in r.signatures.iter().enumerate() {
        let who = who(i, &s.role, &s.name);
        match b.roles.get(i) {
            Some(role) if role.role == s.role => {
                if role.label() != s.label || role.function != s.function {
                    out.push(format!(
                        "{who}: its label or function is not the block's (`{}`, `{}`)",
                        role.label(),
                        role.function
                    ));
                }
                if !role.name.trim().is_empty()
                    && names::compare_names(&role.name, &s.name) != NameMatch::Same
                {
                    out.push(format!(
                        "{who}: the study names {} for role `{}`",
                        role.name, role.role
                    ));
                }
            }
            Some(role) => out.push(format!(
                "{who}: signature {} is role `{}` in the block's order",
                i + 1,
                role.role
            )),
            None => {}
        }
        for (field, text) in [("name", &s.name), ("comment", &s.comment)] {
            if let Some(m) = names::unsafe_message(text) {
                out.push(format!("{who}: its {field} {m}"));
            }
        }
        if let Some((j, o)) = same_key(&r.signatures[..i], s) {
            out.push(format!(
                "{who}: it is signed with the key of {} ({}): one key signs one signature (a key is one person's)",
                self::who(j, &o.role, &o.name),
                s.key.as_ref().map_or("", |k| k.fingerprint.as_str())
            ));
        }
        if let Some((j, o)) = r.signatures[..i]
            .iter()
            .enumerate()
            .find(|(_, o)| names::same_or_confusable(&o.name, &s.name))
        {
            out.push(format!(
                "{who}: {} also signed {} (one person does not sign two roles)",
                names::escaped(&s.name),
                self::who(j, &o.role, &o.name)
            ));
        }
    }
    out
}

/// The first of `earlier` signed with the key `s` is signed with (the same public key),
/// with its index: one key signs one signature of a record (finding 3 of the review of
/// issue 28: one key signed all three roles).
pub fn same_key<'a>(earlier: &'a [Signature], s: &Signature) -> Option<(usize, &'a Signature)> {
    let k = s.key.as_ref()?;
    earlier.iter().enumerate().find(|(_, o)| {
        o.key
            .as_ref()
            .is_some_and(|ok| ok.public_key.eq_ignore_ascii_case(&k.public_key))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::signoff::{PublicKey, ReportHash, Seal, Signature};
    use ed25519_dalek::SigningKey;
    use std::collections::BTreeMap;

    fn signature(role: &str, name: &str, previous: String) -> Signature {
        let manifest: BTreeMap<String, String> =
            [("c1/samples.csv".to_string(), "ab".repeat(32))].into();
        Signature {
            role: role.into(),
            label: role.into(),
            name: name.into(),
            function: String::new(),
            time_utc: "2026-12-15T05:30:00Z".into(),
            comment: "fine".into(),
            program: "wearwork test".into(),
            manifest_sha256: sha256_hex(manifest_text(&manifest).as_bytes()),
            manifest,
            previous_sha256: previous,
            report: ReportHash {
                file: "index.html".into(),
                sha256: "cd".repeat(32),
                program: "wearwork test".into(),
            },
            key: None,
            key_signature: None,
        }
    }

    /// A record of `names` signing `prepared`, `checked`, … in order, sealed; the
    /// signatures whose index is in `keyed` signed with a key.
    fn record(names: &[&str], keyed: &[usize]) -> (Record, SigningKey) {
        let k = SigningKey::from_bytes(&[3u8; 32]);
        let mut r = Record {
            format: RECORD_FORMAT,
            document: "WW-1".into(),
            revision: "A".into(),
            study_as_run_sha256: "ef".repeat(32),
            covered: "everything".into(),
            signatures: Vec::new(),
            seal: Seal {
                signatures: 0,
                last_sha256: String::new(),
                sha256: String::new(),
            },
        };
        for (i, n) in names.iter().enumerate() {
            let mut s = signature(["prepared", "checked", "approved"][i], n, r.next_previous());
            if keyed.contains(&i) {
                s.key = Some(key::public_key(&k.verifying_key()));
                s.key_signature = Some(key::sign(&k, &s.signed_bytes()));
            }
            r.signatures.push(s);
        }
        r.seal = r.seal_now();
        (r, k)
    }

    fn problems(r: &Record) -> String {
        check_chain(r).problems.join("\n")
    }

    #[test]
    fn a_sealed_chain_checks_and_each_edit_is_named() {
        let (r, _) = record(&["A. Preparer", "B. Checker"], &[]);
        assert_eq!(problems(&r), "");
        // the last signature removed
        let mut x = r.clone();
        x.signatures.pop();
        assert!(problems(&x).contains("the seal counts 2 signatures, the record holds 1"));
        // its comment edited
        let mut x = r.clone();
        x.signatures[1].comment = "Checked, fine".into();
        assert!(problems(&x).contains("the seal does not hold the hash of signature 2"));
        // its manifest edited with its hash patched
        let mut x = r.clone();
        let s = &mut x.signatures[1];
        s.manifest.insert("c1/samples.csv".into(), "00".repeat(32));
        s.manifest_sha256 = sha256_hex(manifest_text(&s.manifest).as_bytes());
        let p = problems(&x);
        assert!(
            p.contains("the seal does not hold the hash of signature 2"),
            "{p}"
        );
        assert!(!p.contains("manifest_sha256"), "{p}");
        // the report's hash and program of the first edited: the link of the second breaks
        let mut x = r.clone();
        x.signatures[0].report.program = "wearwork 0.0.9".into();
        assert!(problems(&x).contains(
            "signature 2 (checked by B. Checker): previous_sha256 is not the hash of signature 1"
        ));
        // the header
        let mut x = r.clone();
        x.revision = "B".into();
        assert!(problems(&x).contains("previous_sha256 is not the hash of the record's header"));
    }

    /// What remains possible without a key (docs/SIGNOFF.md): whoever recomputes every
    /// hash writes a record that checks; with a key, the same edit is caught.
    #[test]
    fn a_keyless_record_recomputed_checks_a_keyed_one_does_not() {
        let (r, _) = record(&["A. Preparer", "B. Checker"], &[]);
        let mut x = r.clone();
        x.signatures[1].comment = "Checked, fine".into();
        x.seal = x.seal_now();
        assert_eq!(
            problems(&x),
            "",
            "a keyless record rewritten in full checks"
        );
        let (r, k) = record(&["A. Preparer", "B. Checker"], &[1]);
        assert_eq!(problems(&r), "");
        assert!(check_chain(&r).keys[1].is_some() && check_chain(&r).keys[0].is_none());
        let mut x = r.clone();
        x.signatures[1].comment = "Checked, fine".into();
        x.seal = x.seal_now();
        let p = problems(&x);
        assert!(
            p.contains("signature 2 (checked by B. Checker): its key_signature does not verify"),
            "{p}"
        );
        // another key put in its place is not the key a reader trusts (verify --trust)
        let other = SigningKey::from_bytes(&[4u8; 32]);
        let s = &mut x.signatures[1];
        s.key = Some(key::public_key(&other.verifying_key()));
        s.key_signature = Some(key::sign(&other, &s.signed_bytes()));
        x.seal = x.seal_now();
        let c = check_chain(&x);
        assert_eq!(c.problems, Vec::<String>::new());
        assert!(c.keys[1] != Some(k.verifying_key()));
        // a key removed, its signature left
        let mut x = r.clone();
        x.signatures[1].key = None::<PublicKey>;
        assert!(problems(&x).contains("holds a key_signature but no key"));
    }

    #[test]
    fn the_rules_catch_a_forged_record() {
        let block: Signoff = serde_yaml::from_str(
            "{document: WW-1, revision: A, roles: [{role: prepared}, {role: checked}, {role: approved, name: C. Approver}]}",
        )
        .unwrap();
        let (r, _) = record(&["Bob Smith", "B. Checker", "C. Approver"], &[]);
        let mut r = r;
        for (s, role) in r.signatures.iter_mut().zip(&block.roles) {
            s.label = role.label().to_string();
        }
        assert_eq!(rule_problems(&r, &block), Vec::<String>::new());
        let mut x = r.clone();
        x.signatures[1].name = "Воb Smith".into();
        let p = rule_problems(&x, &block).join("\n");
        assert!(
            p.contains("Воb Smith also signed signature 1 (prepared by Bob Smith)"),
            "{p}"
        );
        let mut x = r.clone();
        x.signatures[2].name = "C. Аpprover".into();
        assert!(
            rule_problems(&x, &block)
                .join("\n")
                .contains("the study names C. Approver")
        );
        let mut x = r.clone();
        x.signatures[1].comment = "ok\u{202e}".into();
        assert!(
            rule_problems(&x, &block)
                .join("\n")
                .contains("its comment contains U+202E RIGHT-TO-LEFT OVERRIDE at character 3")
        );
        let mut x = r.clone();
        x.signatures.swap(0, 1);
        assert!(
            rule_problems(&x, &block)
                .join("\n")
                .contains("is role `prepared` in the block's order")
        );
    }
}
