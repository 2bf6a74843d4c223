//! The signing rules of a study's `signoff:` block (`study::signoff`) applied to a
//! record: which role the next signature may be ([`check_rules`], `wearwork sign`), one key per
//! signature, and what every signature of a record must have kept ([`rule_problems`],
//! `verify` and the report's writer).

use super::check::{same_key, who};
use super::keys;
use super::record::{RECORD_FILE, Record};
use crate::study::names::{self, NameMatch};
use crate::study::signoff::{self, Signed, Signoff};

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

/// One key signs one signature (finding 3 of the review of issue 28): the key `k` may not
/// have signed a role of `record` already.
pub fn refuse_reused_key(record: &Record, k: &ed25519_dalek::SigningKey) -> Result<(), String> {
    let pk = keys::public_key(&k.verifying_key());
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
/// record of this document and revision, then the study's rules
/// ([`signoff::role_index`], [`signoff::may_sign`]); the role's index in the block, or
/// why not.
pub fn check_rules(
    record: &Record,
    block: &Signoff,
    role_key: &str,
    name: &str,
) -> Result<usize, String> {
    let pos = signoff::role_index(block, role_key)?;
    if record.document != block.document || record.revision != block.revision {
        return Err(format!(
            "{RECORD_FILE} holds signatures of {} revision {}, but the study as run is {} revision {}",
            record.document, record.revision, block.document, block.revision
        ));
    }
    let signed: Vec<Signed<'_>> = record
        .signatures
        .iter()
        .map(|s| Signed {
            role: &s.role,
            name: &s.name,
            time_utc: &s.time_utc,
        })
        .collect();
    signoff::may_sign(block, pos, &signed, name)?;
    Ok(pos)
}

#[cfg(test)]
mod tests {
    use super::super::check::check_chain;
    use super::super::record::{
        PublicKey, RECORD_FORMAT, ReportHash, Seal, Signature, manifest_text,
    };
    use super::*;
    use crate::runner::store::sha256_hex;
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
                s.key = Some(keys::public_key(&k.verifying_key()));
                s.key_signature = Some(keys::sign(&k, &s.signed_bytes()));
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
        s.key = Some(keys::public_key(&other.verifying_key()));
        s.key_signature = Some(keys::sign(&other, &s.signed_bytes()));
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
