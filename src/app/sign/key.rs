//! Ed25519 keys: `wearwork keygen --out FILE` (a private key, mode 0600, and FILE.pub),
//! `sign --key FILE` (the signature's fields signed with it) and `verify --trust FILE`
//! (the public keys a reader requires).
//!
//! The files are PKCS#8 PEM (`-----BEGIN PRIVATE KEY-----`) and SubjectPublicKeyInfo PEM
//! (`-----BEGIN PUBLIC KEY-----`), the forms `openssl genpkey -algorithm ed25519` and
//! `openssl pkey -pubout` write, so a key can also be made and kept with OpenSSL. A public
//! key may also be given as the 64 hex digits that `signoff.json` records. What a
//! signature does with a key (its record, fingerprint, signature and check) is the
//! store's ([`crate::runner::store::signoff::keys`], re-exported here).

use super::super::AppError;
use super::super::args::KeygenArgs;
use crate::runner::store::signoff::keys::unhex;
pub use crate::runner::store::signoff::keys::{ALGORITHM, check, fingerprint, public_key, sign};
use ed25519_dalek::pkcs8::spki::der::pem::LineEnding;
use ed25519_dalek::pkcs8::{DecodePrivateKey, DecodePublicKey, EncodePrivateKey, EncodePublicKey};
use ed25519_dalek::{SigningKey, VerifyingKey};
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The largest key file read (a PEM key is about 120 bytes).
const KEY_FILE_CAP: u64 = 64 << 10;

/// A small text file given on the command line (a link to it is fine; a FIFO, a device
/// or a file over [`KEY_FILE_CAP`] is not).
fn read_key_file(flag: &str, path: &Path) -> Result<String, AppError> {
    let bad = |why: String| AppError::Usage(format!("{flag} {}: {why}", path.display()));
    let meta = std::fs::metadata(path).map_err(|e| bad(format!("cannot read it: {e}")))?;
    if !meta.is_file() {
        return Err(bad("is not a regular file".into()));
    }
    let f = std::fs::File::open(path).map_err(|e| bad(format!("cannot read it: {e}")))?;
    let mut text = String::new();
    f.take(KEY_FILE_CAP + 1)
        .read_to_string(&mut text)
        .map_err(|e| bad(format!("cannot read it as text: {e}")))?;
    if text.len() as u64 > KEY_FILE_CAP {
        return Err(bad(format!(
            "is larger than {KEY_FILE_CAP} bytes: not a key file"
        )));
    }
    Ok(text)
}

/// The private key of `sign --key FILE`. A file others may read is used with a warning
/// on standard error (a private key is kept with mode 0600).
pub fn load_signing_key(path: &Path) -> Result<SigningKey, AppError> {
    let text = read_key_file("--key", path)?;
    let key = SigningKey::from_pkcs8_pem(text.trim()).map_err(|e| {
        AppError::Usage(format!(
            "--key {}: not an Ed25519 private key in PKCS#8 PEM (`-----BEGIN PRIVATE KEY-----`, as `wearwork keygen` or `openssl genpkey -algorithm ed25519` writes it): {e}",
            path.display()
        ))
    })?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        if let Ok(m) = std::fs::metadata(path)
            && m.permissions().mode() & 0o077 != 0
        {
            eprintln!(
                "warning: --key {}: the private key is readable by others (mode {:o}); keep it with mode 0600 (`chmod 600 {}`)",
                path.display(),
                m.permissions().mode() & 0o777,
                path.display()
            );
        }
    }
    Ok(key)
}

/// A public key of `verify --trust FILE`: SubjectPublicKeyInfo PEM, or 64 hex digits.
pub fn load_public_key(path: &Path) -> Result<VerifyingKey, AppError> {
    let text = read_key_file("--trust", path)?;
    let t = text.trim();
    let bad = |why: String| {
        AppError::Usage(format!(
            "--trust {}: not an Ed25519 public key (PEM `-----BEGIN PUBLIC KEY-----` as `wearwork keygen` writes FILE.pub, or the 64 hex digits of a signature's public_key): {why}",
            path.display()
        ))
    };
    if t.starts_with("-----BEGIN") {
        return VerifyingKey::from_public_key_pem(t).map_err(|e| bad(e.to_string()));
    }
    let bytes: [u8; 32] = unhex(t)
        .and_then(|b| b.try_into().ok())
        .ok_or_else(|| bad("neither PEM nor 64 hex digits".into()))?;
    VerifyingKey::from_bytes(&bytes).map_err(|e| bad(e.to_string()))
}

/// `FILE.pub` beside `FILE`.
pub fn public_path(private: &Path) -> PathBuf {
    let mut s = private.as_os_str().to_os_string();
    s.push(".pub");
    PathBuf::from(s)
}

/// Create `path` (never replacing anything, a dangling link included) with `mode` and
/// write `bytes` to it, flushed to disk.
fn create_new(path: &Path, bytes: &[u8], mode: u32) -> Result<(), AppError> {
    let mut o = std::fs::OpenOptions::new();
    o.write(true).create_new(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        o.mode(mode);
    }
    let _ = mode;
    let err = |source| AppError::WriteFile {
        what: "key file",
        path: path.to_path_buf(),
        source,
    };
    let mut f = o.open(path).map_err(err)?;
    f.write_all(bytes).and_then(|()| f.sync_all()).map_err(err)
}

/// `wearwork keygen --out FILE`: a new Ed25519 key pair, the private key in FILE (mode
/// 0600), the public key in FILE.pub; neither file may exist (exit 2).
pub fn execute_keygen(args: &KeygenArgs, out: &mut impl Write) -> Result<ExitCode, AppError> {
    let Some(private) = args.out.as_deref() else {
        return Err(AppError::Usage(
            "`wearwork keygen` needs --out FILE: the private key file to write (the public key goes to FILE.pub)".into(),
        ));
    };
    let public = public_path(private);
    for p in [private, public.as_path()] {
        if std::fs::symlink_metadata(p).is_ok() {
            return Err(AppError::Usage(format!(
                "{} exists; `wearwork keygen` never replaces a file (a key replaced is a signer lost): give another --out FILE",
                p.display()
            )));
        }
        // a folder that exists, not inside a run folder, not a link
        super::super::outfile::check(&super::super::outfile::Target {
            flag: "--out",
            path: p,
            kind: super::super::outfile::Kind::Key,
            force: false,
            inputs: &[],
        })?;
    }
    let mut seed = [0u8; 32];
    getrandom::fill(&mut seed).map_err(|e| AppError::WriteFile {
        what: "key file",
        path: private.to_path_buf(),
        source: std::io::Error::other(format!("the system's random source failed: {e}")),
    })?;
    let key = SigningKey::from_bytes(&seed);
    seed.fill(0);
    let pem = key
        .to_pkcs8_pem(LineEnding::LF)
        .map_err(|e| AppError::Unusable(format!("cannot write the key as PKCS#8 PEM: {e}")))?;
    let public_pem = key
        .verifying_key()
        .to_public_key_pem(LineEnding::LF)
        .map_err(|e| AppError::Unusable(format!("cannot write the public key as PEM: {e}")))?;
    create_new(private, pem.as_bytes(), 0o600)?;
    if let Err(e) = create_new(&public, public_pem.as_bytes(), 0o644) {
        // no half pair: the private key just written goes again
        let _ = std::fs::remove_file(private);
        return Err(e);
    }
    writeln!(
        out,
        "private key: {} (mode 0600: keep it to yourself; `wearwork sign --key {}`)",
        private.display(),
        private.display()
    )?;
    writeln!(
        out,
        "public key: {} (give it to the readers: `wearwork verify --trust {}`)",
        public.display(),
        public.display()
    )?;
    writeln!(out, "fingerprint: {}", fingerprint(&key.verifying_key()))?;
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pem_files_round_trip() {
        let key = SigningKey::from_bytes(&[9u8; 32]);
        let pem = key.to_pkcs8_pem(LineEnding::LF).unwrap();
        assert!(pem.starts_with("-----BEGIN PRIVATE KEY-----"));
        let back = SigningKey::from_pkcs8_pem(&pem).unwrap();
        assert_eq!(back.to_bytes(), key.to_bytes());
        let pubpem = key
            .verifying_key()
            .to_public_key_pem(LineEnding::LF)
            .unwrap();
        assert!(pubpem.starts_with("-----BEGIN PUBLIC KEY-----"));
        assert_eq!(
            VerifyingKey::from_public_key_pem(&pubpem).unwrap(),
            key.verifying_key()
        );
        assert_eq!(
            public_path(Path::new("/k/lab.pem")),
            Path::new("/k/lab.pem.pub")
        );
    }
}
