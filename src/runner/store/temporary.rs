//! The names of the temporary files of an atomic write ([`super::write_atomic`]):
//! exactly `.NAME.XXXXXX.tmp`, with NAME one of the files wearwork writes atomically into
//! its folders ([`WRITTEN`]) and XXXXXX [`RANDOM_CHARS`] ASCII letters and digits (the
//! `tempfile` crate's random part). Only such a name is taken for wearwork's own
//! temporary file: removed when a crash left it ([`super::remove_stale_temporaries`]),
//! and not counted as a file wearwork did not write (`runner::outdir`). Anything else —
//! a user's `.notes.draft.tmp`, `.keep.tmp` — is the user's, never removed.

/// The files wearwork writes atomically into its run, comparison and calibration folders.
pub const WRITTEN: [&str; 15] = [
    super::STUDY_AS_RUN,
    super::STUDY_ORIGINAL,
    "summary.json",
    "provenance.json",
    "columns.json",
    "index.html",
    "signoff.json",
    "run.json",
    "samples.csv",
    "repeats.csv",
    "report.html",
    "drift.csv",
    "compare.json",
    "calibration.json",
    "point.json",
];

/// The length of the random part of a temporary file's name.
pub const RANDOM_CHARS: usize = 6;

/// The suffix of a temporary file's name.
pub const SUFFIX: &str = ".tmp";

/// Whether `name` is the name of one of wearwork's temporary files:
/// `.NAME.XXXXXX.tmp` with NAME in [`WRITTEN`] and XXXXXX [`RANDOM_CHARS`] ASCII letters
/// and digits.
pub fn is_temporary(name: &str) -> bool {
    let Some(inner) = name.strip_prefix('.').and_then(|n| n.strip_suffix(SUFFIX)) else {
        return false;
    };
    let Some((file, random)) = inner.rsplit_once('.') else {
        return false;
    };
    WRITTEN.contains(&file)
        && random.len() == RANDOM_CHARS
        && random.bytes().all(|b| b.is_ascii_alphanumeric())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_names_wearwork_makes_are_its_temporaries() {
        for ours in [
            ".summary.json.a1B2c3.tmp",
            ".samples.csv.ZZZZZZ.tmp",
            ".study-original.yaml.000000.tmp",
        ] {
            assert!(is_temporary(ours), "{ours}");
        }
        for theirs in [
            ".notes.draft.tmp",
            ".keep.tmp",
            ".summary.json.tmp",
            ".summary.json.a1B2c.tmp",
            ".summary.json.a1B2c3d.tmp",
            ".summary.json.a1-2c3.tmp",
            ".notes.txt.a1B2c3.tmp",
            "summary.json.a1B2c3.tmp",
            ".summary.json.a1B2c3.tmp~",
        ] {
            assert!(!is_temporary(theirs), "{theirs}");
        }
    }

    /// The name `write_atomic` makes, seen while it writes, is one recognised.
    #[test]
    fn an_atomic_write_makes_such_a_name() {
        use std::io::Write;
        let d = tempfile::tempdir().unwrap();
        let path = d.path().join("summary.json");
        let mut seen = Vec::new();
        super::super::write_atomic_with(&path, b"{}", |f, b| {
            seen = std::fs::read_dir(d.path())
                .unwrap()
                .map(|e| e.unwrap().file_name().into_string().unwrap())
                .collect();
            f.write_all(b)
        })
        .unwrap();
        assert_eq!(seen.len(), 1, "{seen:?}");
        assert!(is_temporary(&seen[0]), "{seen:?}");
    }
}
