//! Ed25519 as a signature of `signoff.json` uses it: the public key as recorded, its
//! fingerprint, a signature of a signature's fields and its check. The crate is
//! `ed25519-dalek` (signatures checked with `verify_strict`: no malleable or weak-key
//! signature is accepted). Key files are read by the app (`sign --key`, `verify --trust`).

use super::record::PublicKey;
use crate::runner::store::sha256_hex;
use ed25519_dalek::{Signature as EdSignature, Signer, SigningKey, VerifyingKey};

/// The algorithm name a signature records.
pub const ALGORITHM: &str = "ed25519";

/// Bytes as lower-case hex digits.
pub fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// Hex digits as bytes (None: an odd count or a character that is not a hex digit).
pub fn unhex(s: &str) -> Option<Vec<u8>> {
    if !s.len().is_multiple_of(2) || !s.bytes().all(|b| b.is_ascii_hexdigit()) {
        return None;
    }
    (0..s.len())
        .step_by(2)
        .map(|i| u8::from_str_radix(&s[i..i + 2], 16).ok())
        .collect()
}

/// The SHA-256 (hex) of a public key's 32 bytes: its fingerprint.
pub fn fingerprint(k: &VerifyingKey) -> String {
    sha256_hex(k.as_bytes())
}

/// The public key as a signature records it.
pub fn public_key(k: &VerifyingKey) -> PublicKey {
    PublicKey {
        algorithm: ALGORITHM.to_string(),
        public_key: hex(k.as_bytes()),
        fingerprint: fingerprint(k),
    }
}

/// The Ed25519 signature of `bytes` by `key`, hex.
pub fn sign(key: &SigningKey, bytes: &[u8]) -> String {
    hex(&key.sign(bytes).to_bytes())
}

/// Check a recorded key and its signature of `bytes`: the key that signed, or what is
/// wrong (an algorithm other than Ed25519, a fingerprint that is not the key's, a
/// signature that does not verify).
pub fn check(
    pk: &PublicKey,
    bytes: &[u8],
    signature: Option<&str>,
) -> Result<VerifyingKey, String> {
    if pk.algorithm != ALGORITHM {
        return Err(format!(
            "its key is of algorithm `{}` (this program checks {ALGORITHM})",
            pk.algorithm
        ));
    }
    let key_bytes: [u8; 32] = unhex(&pk.public_key)
        .and_then(|b| b.try_into().ok())
        .ok_or("its public_key is not 64 hex digits")?;
    let key = VerifyingKey::from_bytes(&key_bytes)
        .map_err(|e| format!("its public_key is not an Ed25519 key: {e}"))?;
    if fingerprint(&key) != pk.fingerprint {
        return Err("its key fingerprint is not the SHA-256 of its public key".into());
    }
    let sig_hex = signature.ok_or("it names a key but holds no key_signature")?;
    let sig_bytes: [u8; 64] = unhex(sig_hex)
        .and_then(|b| b.try_into().ok())
        .ok_or("its key_signature is not 128 hex digits")?;
    key.verify_strict(bytes, &EdSignature::from_bytes(&sig_bytes))
        .map_err(|_| {
            "its key_signature does not verify: the signature's fields, comment, manifest, report hash or link to the one before were changed after it was signed".to_string()
        })?;
    Ok(key)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_signature_verifies_and_any_change_is_caught() {
        let key = SigningKey::from_bytes(&[7u8; 32]);
        let pk = public_key(&key.verifying_key());
        assert_eq!(pk.public_key.len(), 64);
        assert_eq!(pk.fingerprint, sha256_hex(key.verifying_key().as_bytes()));
        let sig = sign(&key, b"the fields");
        assert!(check(&pk, b"the fields", Some(&sig)).is_ok());
        let e = check(&pk, b"the fieldz", Some(&sig)).unwrap_err();
        assert!(e.contains("does not verify"), "{e}");
        assert!(check(&pk, b"the fields", None).is_err());
        let mut other = pk.clone();
        other.fingerprint = "00".repeat(32);
        assert!(
            check(&other, b"the fields", Some(&sig))
                .unwrap_err()
                .contains("fingerprint")
        );
        let mut weak = pk.clone();
        weak.algorithm = "rsa".into();
        assert!(check(&weak, b"the fields", Some(&sig)).is_err());
    }
}
