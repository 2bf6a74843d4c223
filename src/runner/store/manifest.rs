//! The manifest of a run folder: the SHA-256 of every file the report is made from, for
//! `wearwork sign` and `wearwork verify` (docs/SIGNOFF.md), and the safe, bounded reading
//! of a file that a signed folder holds.
//!
//! What the walk does and does not do:
//!
//! * it reads **regular files only**, each opened without following a symbolic link
//!   (`O_NOFOLLOW`) and without waiting (`O_NONBLOCK`: a FIFO swapped in after the listing
//!   cannot block the open), then checked to be a regular file on the open handle;
//! * a **symbolic link** is never followed, neither to a file nor to a folder: it is
//!   listed as a link with its target's text ([`Entry::Symlink`]), so that `verify`
//!   reports a signed file replaced by a link (even to an identical copy) and `sign`
//!   refuses a folder that holds one;
//! * a **FIFO, a device or a socket** is refused (exit code 2, naming the file): reading
//!   one could block forever or never end;
//! * what it reads is **bounded**: at most [`MAX_FILE_BYTES`] per file, [`MAX_TOTAL_BYTES`]
//!   in all, [`MAX_ENTRIES`] files and folders, [`MAX_DEPTH`] folders deep; a folder over a
//!   bound is refused, naming the file and the bound. Files are hashed in 64 KiB chunks, so
//!   memory does not grow with their size.

use super::{StoreError, io};
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::fs;
use std::io::Read;
use std::path::Path;

/// The largest file the manifest hashes: 16 GiB (a case of 10 million samples writes a
/// samples.csv of about 3 GB).
pub const MAX_FILE_BYTES: u64 = 16 << 30;
/// The most the manifest reads in all: 64 GiB.
pub const MAX_TOTAL_BYTES: u64 = 64 << 30;
/// The most files and folders the manifest lists.
pub const MAX_ENTRIES: usize = 100_000;
/// The deepest folder the manifest descends into (the run folder is depth 0).
pub const MAX_DEPTH: usize = 16;

/// One entry of a folder as the manifest sees it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Entry {
    /// A regular file: its SHA-256 (hex), size and hard-link count.
    File {
        /// SHA-256 of the content, hex.
        sha256: String,
        /// Size in bytes.
        bytes: u64,
        /// Its hard links (names of the same file, here or anywhere on its file system):
        /// 1 for a file of its own; `sign` refuses more ([`hard_links`]).
        links: u64,
    },
    /// A symbolic link (never followed): the text of its target.
    Symlink {
        /// What the link points to, as written in it.
        target: String,
    },
}

/// The files of a folder by path relative to it (with `/`), sorted.
pub type Listing = BTreeMap<String, Entry>;

/// What kind of file a non-regular, non-folder, non-link entry is, in words.
fn special_kind(ft: &fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if ft.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if ft.is_socket() {
            return "a socket";
        }
        if ft.is_block_device() {
            return "a block device";
        }
        if ft.is_char_device() {
            return "a character device";
        }
    }
    let _ = ft;
    "not a regular file, a folder or a symbolic link"
}

fn refuse(path: &Path, what: String, detail: &str) -> StoreError {
    StoreError::NotOurs {
        path: path.display().to_string(),
        what,
        detail: detail.to_string(),
    }
}

/// Open `path` for reading: never through a symbolic link, never waiting on a FIFO;
/// anything but a regular file is refused (exit code 2), naming what it is.
pub fn open_regular(path: &Path) -> Result<(fs::File, u64), StoreError> {
    let mut o = fs::OpenOptions::new();
    o.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        o.custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK | libc::O_NOCTTY);
    }
    let f = match o.open(path) {
        Ok(f) => f,
        Err(e) => {
            // O_NOFOLLOW on a link fails with ELOOP: say what it is
            if let Ok(m) = fs::symlink_metadata(path)
                && m.file_type().is_symlink()
            {
                let target = fs::read_link(path)
                    .map(|t| t.display().to_string())
                    .unwrap_or_default();
                return Err(refuse(
                    path,
                    format!("a symbolic link (to {target}), not a regular file"),
                    "wearwork never follows a link in a run folder",
                ));
            }
            return Err(io("cannot read", path)(e));
        }
    };
    let m = f.metadata().map_err(io("cannot read", path))?;
    if !m.is_file() {
        let what = if m.is_dir() {
            "a folder"
        } else {
            special_kind(&m.file_type())
        };
        return Err(refuse(
            path,
            format!("{what}, not a regular file"),
            "wearwork reads only regular files in a run folder (remove it)",
        ));
    }
    Ok((f, m.len()))
}

/// Read the chunks of an open file into `sink`, at most `cap` bytes (more is refused).
fn read_bounded(
    path: &Path,
    f: &mut fs::File,
    cap: u64,
    mut sink: impl FnMut(&[u8]),
) -> Result<u64, StoreError> {
    let mut buf = vec![0u8; 64 << 10];
    let mut total = 0u64;
    loop {
        let n = match f.read(&mut buf) {
            Ok(0) => return Ok(total),
            Ok(n) => n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(io("cannot read", path)(e)),
        };
        total += n as u64;
        if total > cap {
            return Err(refuse(
                path,
                "too large".into(),
                &format!(
                    "more than {} bytes (the bound of what wearwork reads of it)",
                    cap
                ),
            ));
        }
        sink(&buf[..n]);
    }
}

/// The bytes of the regular file `path` (no symbolic link, FIFO, device or socket), at
/// most `cap` of them: for the files a signed folder holds besides its manifest
/// (`signoff.json`).
pub fn read_regular(path: &Path, cap: u64) -> Result<Vec<u8>, StoreError> {
    let (mut f, len) = open_regular(path)?;
    let mut out = Vec::with_capacity(len.min(cap) as usize);
    read_bounded(path, &mut f, cap, |b| out.extend_from_slice(b))?;
    Ok(out)
}

/// The SHA-256 (hex) and size of the regular file `path`, read in chunks, at most `cap`
/// bytes (the report `index.html`, every file of the manifest).
pub fn hash_regular(path: &Path, cap: u64) -> Result<(String, u64), StoreError> {
    hash_regular_links(path, cap).map(|(h, n, _)| (h, n))
}

/// [`hash_regular`], with the file's hard-link count (of the open file).
fn hash_regular_links(path: &Path, cap: u64) -> Result<(String, u64, u64), StoreError> {
    let (mut f, _) = open_regular(path)?;
    let links = link_count(&f);
    let mut h = Sha256::new();
    let n = read_bounded(path, &mut f, cap, |b| h.update(b))?;
    Ok((hex(&h.finalize()), n, links))
}

/// The hard links of an open file (1 off Unix).
pub fn link_count(f: &fs::File) -> u64 {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        f.metadata().map_or(1, |m| m.nlink())
    }
    #[cfg(not(unix))]
    {
        let _ = f;
        1
    }
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// Every entry of `dir` and its sub-folders but the top-level names in `skip`, by path
/// relative to `dir` (with `/`): regular files hashed, symbolic links listed with their
/// target (not followed), a FIFO, device or socket refused; within the bounds above.
pub fn walk(dir: &Path, skip: &[&str]) -> Result<Listing, StoreError> {
    let mut w = Walk {
        out: BTreeMap::new(),
        entries: 0,
        bytes: 0,
    };
    w.folder(dir, "", 0, skip)?;
    Ok(w.out)
}

struct Walk {
    out: Listing,
    entries: usize,
    bytes: u64,
}

impl Walk {
    fn folder(
        &mut self,
        dir: &Path,
        prefix: &str,
        depth: usize,
        skip: &[&str],
    ) -> Result<(), StoreError> {
        let entries = fs::read_dir(dir).map_err(io("cannot read the folder", dir))?;
        for e in entries {
            let e = e.map_err(io("cannot read the folder", dir))?;
            let path = e.path();
            let Some(name) = e.file_name().to_str().map(str::to_string) else {
                return Err(refuse(
                    &path,
                    "a file name that is not UTF-8".into(),
                    "it cannot be listed in a manifest (rename it)",
                ));
            };
            if depth == 0 && skip.contains(&name.as_str()) {
                continue;
            }
            self.entries += 1;
            if self.entries > MAX_ENTRIES {
                return Err(refuse(
                    dir,
                    "too many files".into(),
                    &format!("more than {MAX_ENTRIES} files and folders (the bound of a manifest)"),
                ));
            }
            let rel = format!("{prefix}{name}");
            // the entry's own type: a link is not followed
            let ft = e.file_type().map_err(io("cannot read", &path))?;
            if ft.is_symlink() {
                let target = fs::read_link(&path).map_err(io("cannot read the link", &path))?;
                self.out.insert(
                    rel,
                    Entry::Symlink {
                        target: target.display().to_string(),
                    },
                );
            } else if ft.is_dir() {
                if depth + 1 > MAX_DEPTH {
                    return Err(refuse(
                        &path,
                        "too deep".into(),
                        &format!("more than {MAX_DEPTH} folders deep (the bound of a manifest)"),
                    ));
                }
                self.folder(&path, &format!("{rel}/"), depth + 1, skip)?;
            } else if ft.is_file() {
                let left = MAX_TOTAL_BYTES.saturating_sub(self.bytes);
                let cap = MAX_FILE_BYTES.min(left);
                let (sha256, bytes, links) = hash_regular_links(&path, cap).map_err(|e| match e {
                    StoreError::NotOurs { path, what, .. }
                        if what == "too large" && cap < MAX_FILE_BYTES =>
                    {
                        StoreError::NotOurs {
                            path,
                            what,
                            detail: format!(
                                "the folder holds more than {MAX_TOTAL_BYTES} bytes (the bound of what a manifest reads)"
                            ),
                        }
                    }
                    e => e,
                })?;
                self.bytes += bytes;
                self.out.insert(
                    rel,
                    Entry::File {
                        sha256,
                        bytes,
                        links,
                    },
                );
            } else {
                return Err(refuse(
                    &path,
                    format!("{}, not a regular file", special_kind(&ft)),
                    "a signed run folder holds regular files and folders only; wearwork does not read it (remove it)",
                ));
            }
        }
        Ok(())
    }
}

/// How a folder's files compare with a signed manifest.
#[derive(Debug, Default, PartialEq)]
pub struct Comparison {
    /// Files with the hash of the manifest.
    pub ok: Vec<String>,
    /// Files whose content changed, or that are now a symbolic link (said after the
    /// path: `c1/samples.csv (now a symbolic link to …, not followed)`).
    pub changed: Vec<String>,
    /// Files of the manifest that are gone.
    pub missing: Vec<String>,
    /// Files not in the manifest (a link said as such).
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

fn link_note(now: &str, target: &str) -> String {
    format!(" ({now}a symbolic link to {target}, not followed)")
}

/// The folder's entries (`now`) against a signature's manifest (`signed`: path → SHA-256).
pub fn compare(signed: &BTreeMap<String, String>, now: &Listing) -> Comparison {
    let mut c = Comparison::default();
    for (p, h) in signed {
        match now.get(p) {
            Some(Entry::File { sha256, .. }) if sha256 == h => c.ok.push(p.clone()),
            Some(Entry::File { .. }) => c.changed.push(p.clone()),
            Some(Entry::Symlink { target }) => {
                c.changed.push(format!("{p}{}", link_note("now ", target)))
            }
            None => c.missing.push(p.clone()),
        }
    }
    c.extra = now
        .iter()
        .filter(|(p, _)| !signed.contains_key(*p))
        .map(|(p, e)| match e {
            Entry::File { .. } => p.clone(),
            Entry::Symlink { target } => format!("{p}{}", link_note("", target)),
        })
        .collect();
    c
}

/// The symbolic links of a listing (path and target).
pub fn links(l: &Listing) -> Vec<(String, String)> {
    l.iter()
        .filter_map(|(p, e)| match e {
            Entry::Symlink { target } => Some((p.clone(), target.clone())),
            Entry::File { .. } => None,
        })
        .collect()
}

/// The regular files of a listing with more than one hard link (path and count): another
/// name of the same file, inside the folder or out of it, changes it without a trace in
/// the folder, so `sign` refuses them.
pub fn hard_links(l: &Listing) -> Vec<(String, u64)> {
    l.iter()
        .filter_map(|(p, e)| match e {
            Entry::File { links, .. } if *links > 1 => Some((p.clone(), *links)),
            _ => None,
        })
        .collect()
}

/// The hashes of a listing's regular files (path → SHA-256), as a signature records them.
pub fn hashes(l: &Listing) -> BTreeMap<String, String> {
    l.iter()
        .filter_map(|(p, e)| match e {
            Entry::File { sha256, .. } => Some((p.clone(), sha256.clone())),
            Entry::Symlink { .. } => None,
        })
        .collect()
}

/// Refuse (exit code 2) to write into the open file `f` at `path` in place (a journal
/// appended to, the run lock) when it has more than one hard link: another name of the
/// same file, perhaps outside the folder, would change with it. wearwork never makes a
/// hard link; a file replaced atomically is a new file, so only in-place writes check.
pub fn refuse_hard_linked(path: &Path, f: &std::fs::File) -> Result<(), StoreError> {
    let links = link_count(f);
    if links > 1 {
        return Err(StoreError::NotOurs {
            path: path.display().to_string(),
            what: format!("a file with {links} hard links"),
            detail: "wearwork does not write into a file that has other names (a hard link made to it, perhaps outside the folder, would change with it): replace it by a copy (`cp FILE FILE.new && mv FILE.new FILE`), or run into a new --out folder".into(),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file(h: &str) -> Entry {
        Entry::File {
            sha256: h.into(),
            bytes: 1,
            links: 1,
        }
    }

    #[test]
    fn comparison_names_changed_missing_extra_and_links() {
        let signed: BTreeMap<String, String> = [("a", "1"), ("b", "2"), ("c", "3"), ("e", "5")]
            .iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect();
        let mut now = Listing::new();
        now.insert("a".into(), file("1"));
        now.insert("b".into(), file("9"));
        now.insert("d".into(), file("4"));
        now.insert(
            "e".into(),
            Entry::Symlink {
                target: "/tmp/e".into(),
            },
        );
        let c = compare(&signed, &now);
        assert_eq!(c.ok, ["a"]);
        assert_eq!(
            c.changed,
            ["b", "e (now a symbolic link to /tmp/e, not followed)"]
        );
        assert_eq!(c.missing, ["c"]);
        assert_eq!(c.extra, ["d"]);
        assert!(!c.matches());
        assert!(c.differences().starts_with("changed: b, e (now"));
        let same: Listing = signed.iter().map(|(p, h)| (p.clone(), file(h))).collect();
        assert!(compare(&signed, &same).matches());
    }

    #[cfg(unix)]
    #[test]
    fn the_walk_hashes_files_lists_links_and_refuses_a_fifo() {
        let d = tempfile::tempdir().unwrap();
        fs::create_dir(d.path().join("sub")).unwrap();
        fs::write(d.path().join("sub/a.txt"), b"abc").unwrap();
        fs::write(d.path().join("skipped"), b"x").unwrap();
        std::os::unix::fs::symlink("/etc", d.path().join("etc")).unwrap();
        let l = walk(d.path(), &["skipped"]).unwrap();
        assert_eq!(
            l["sub/a.txt"],
            Entry::File {
                sha256: "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad".into(),
                bytes: 3,
                links: 1
            }
        );
        assert_eq!(
            l["etc"],
            Entry::Symlink {
                target: "/etc".into()
            }
        );
        assert_eq!(l.len(), 2, "{l:?}");
        let fifo = d.path().join("sub/pipe");
        let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o644) }, 0);
        let e = walk(d.path(), &[]).unwrap_err().to_string();
        assert!(
            e.contains("sub/pipe: a FIFO (named pipe), not a regular file"),
            "{e}"
        );
        let e = read_regular(&fifo, 10).unwrap_err().to_string();
        assert!(e.contains("a FIFO (named pipe), not a regular file"), "{e}");
        let e = read_regular(&d.path().join("etc"), 10)
            .unwrap_err()
            .to_string();
        assert!(e.contains("a symbolic link (to /etc)"), "{e}");
        let e = read_regular(&d.path().join("sub/a.txt"), 2)
            .unwrap_err()
            .to_string();
        assert!(e.contains("too large: more than 2 bytes"), "{e}");
        assert_eq!(
            read_regular(&d.path().join("sub/a.txt"), 3).unwrap(),
            b"abc"
        );
    }
}
