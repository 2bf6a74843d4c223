//! A record checked against itself: the chain of signatures, each keyed signature's
//! Ed25519 signature, and the seal that closes the chain.

use super::keys;
use super::record::{Record, Signature, manifest_text};
use crate::runner::store::sha256_hex;
use crate::study::names;
use ed25519_dalek::VerifyingKey;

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
            (Some(pk), sig) => match keys::check(pk, &s.signed_bytes(), sig.as_deref()) {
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
