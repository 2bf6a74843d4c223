//! A study file read and parsed: its text, the typed study (the sweeps' grid points
//! appended to its cases) and the position of every key, for messages. Nothing here checks
//! the physics ([`LoadedStudy::validate`] does).

use super::error::{Diagnostic, Loc, StudyError};
use super::limits::MAX_STUDY_BYTES;
use super::schema::Study;
use super::template;
use super::yaml::{self, Locations};
use std::path::Path;

/// A parsed study with its source text and location index.
#[derive(Debug, Clone)]
pub struct LoadedStudy {
    /// File name as given (for messages).
    pub file: String,
    /// The exact bytes of the study, as text.
    pub text: String,
    /// The study; its `cases` end with the grid points of its sweeps
    /// ([`super::planning::sweep_cases`]).
    pub study: Study,
    /// Key path → line and column in `text`, for locating diagnostics.
    pub locations: Locations,
    /// How many of `study.cases` are written in the file (the rest are sweep points).
    pub file_cases: usize,
}

/// Read and parse a study file (not yet validated physically).
pub fn load_file(path: &Path) -> Result<LoadedStudy, StudyError> {
    let file = path.display().to_string();
    let read = |source| StudyError::Read {
        file: file.clone(),
        source,
    };
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| {
            use std::io::Read;
            f.take(MAX_STUDY_BYTES + 1).read_to_end(&mut bytes)
        })
        .map_err(read)?;
    if bytes.len() as u64 > MAX_STUDY_BYTES {
        return Err(StudyError::TooLarge {
            file,
            limit: MAX_STUDY_BYTES,
        });
    }
    load_bytes(&bytes, &file)
}

/// Parse a study from the bytes of a file named `file` (not yet validated physically).
pub fn load_bytes(bytes: &[u8], file: &str) -> Result<LoadedStudy, StudyError> {
    let text = text_of(bytes).map_err(|(loc, detail)| StudyError::NotText {
        file: file.to_string(),
        loc,
        detail,
    })?;
    load_str(text, file)
}

/// Line and column (1-based, in characters) of byte `at` of `bytes`, whose first `at`
/// bytes are UTF-8.
fn position(bytes: &[u8], at: usize) -> Loc {
    let head = &bytes[..at];
    let line_start = head.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
    let col =
        std::str::from_utf8(&head[line_start..]).map_or(at - line_start, |s| s.chars().count());
    Loc {
        line: head.iter().filter(|&&b| b == b'\n').count() + 1,
        col: col + 1,
    }
}

/// The bytes of a study as text, or where and why they are not UTF-8 text.
fn text_of(bytes: &[u8]) -> Result<&str, (Option<Loc>, String)> {
    if bytes.starts_with(&[0xFF, 0xFE]) || bytes.starts_with(&[0xFE, 0xFF]) {
        return Err((
            Some(Loc { line: 1, col: 1 }),
            "it starts with a UTF-16 byte-order mark (save the study as UTF-8)".into(),
        ));
    }
    match std::str::from_utf8(bytes) {
        Ok(t) => Ok(t),
        Err(e) => {
            let at = e.valid_up_to();
            Err((
                Some(position(bytes, at)),
                format!(
                    "byte 0x{:02X} is not UTF-8 (a study is a YAML text file in UTF-8)",
                    bytes[at]
                ),
            ))
        }
    }
}

/// Parse a study from text (not yet validated physically).
pub fn load_str(text: &str, file: &str) -> Result<LoadedStudy, StudyError> {
    if let Some(at) = text.find('\0') {
        // UTF-16 text of ASCII characters has every other byte 0
        let head = &text.as_bytes()[..text.len().min(128)];
        let utf16 = head.len() >= 8 && 3 * head.iter().filter(|&&b| b == 0).count() > head.len();
        return Err(StudyError::NotText {
            file: file.to_string(),
            loc: Some(position(text.as_bytes(), at)),
            detail: if utf16 {
                "NUL bytes between the characters: UTF-16 text? (save the study as UTF-8)".into()
            } else {
                "a NUL byte (a study is a YAML text file)".into()
            },
        });
    }
    let (mut study, locations) = yaml::parse::<Study>(text).map_err(|d| StudyError::Invalid {
        file: file.to_string(),
        diagnostics: vec![d],
    })?;
    // the rig's sections are required unless the model is an analytic function
    if study.model.inputs().is_none()
        && let Some(d) = yaml::missing_rig_section(&locations)
    {
        return Err(StudyError::Invalid {
            file: file.to_string(),
            diagnostics: vec![d],
        });
    }
    // `time.dt: auto` without dt0: the smallest candidate from the stability limit
    super::dt_auto::set_default_dt0(&mut study);
    let file_cases = study.cases.len();
    let generated = super::planning::sweep_cases(&study);
    study.cases.extend(generated);
    Ok(LoadedStudy {
        file: file.to_string(),
        text: text.to_string(),
        study,
        locations,
        file_cases,
    })
}

impl LoadedStudy {
    /// The study's diagnostics as its error.
    pub(crate) fn invalid(&self, diagnostics: Vec<Diagnostic>) -> StudyError {
        StudyError::Invalid {
            file: self.file.clone(),
            diagnostics,
        }
    }

    /// Attach file positions to diagnostics that lack one.
    pub(crate) fn locate(&self, mut d: Diagnostic) -> Diagnostic {
        // a key the file lacks (`missing field …`, as serde's own): at its section's key
        if d.loc.is_none()
            && d.message.starts_with("missing field `")
            && let Some((section, _)) = d.path.rsplit_once('.')
            && let Some(l) = self.locations.find_key(section)
        {
            d.loc = Some(l);
        }
        if d.loc.is_none()
            && let Some(l) = self.locations.find(&d.path)
        {
            d.loc = Some(l);
        }
        d
    }

    /// Attach the position of the diagnostic's key (`grid:` for a sweep's grid) when it
    /// lacks one.
    pub(crate) fn locate_key(&self, mut d: Diagnostic) -> Diagnostic {
        if d.loc.is_none() {
            d.loc = self.locations.find_key(&d.path);
        }
        d
    }

    /// The study's own report template (`report.templates`, checked by
    /// [`validate`](Self::validate)), read: the folder resolved against the study file's
    /// folder, its `report.html` read by [`template::read_inside`] (canonicalised and
    /// inside the study's folder even through symbolic links, a regular file, bounded,
    /// UTF-8, no element a page's policy cannot make inert). None when not given.
    pub fn report_template(&self) -> Result<Option<template::OwnTemplate>, StudyError> {
        let Some(t) = &self.study.report.templates else {
            return Ok(None);
        };
        let base = Path::new(&self.file).parent().unwrap_or(Path::new("."));
        let base = if base.as_os_str().is_empty() {
            Path::new(".")
        } else {
            base
        };
        let folder = base.join(t);
        let fail = |message: String, expected: &str| {
            self.invalid(vec![self.locate(
                Diagnostic::new("report.templates", &message).expected(expected),
            )])
        };
        let expected = "a folder holding report.html, next to the study file";
        let resolved = folder.canonicalize().map_err(|e| {
            fail(
                format!("`{t}`: cannot open {}: {e}", folder.display()),
                expected,
            )
        })?;
        let inside = base.canonicalize().is_ok_and(|b| resolved.starts_with(&b));
        if !inside {
            return Err(fail(
                format!(
                    "`{t}` leads to {}, outside the study's folder {}",
                    resolved.display(),
                    base.display()
                ),
                "a folder inside the study's own folder (not a link out of it)",
            ));
        }
        let file = folder.join(template::TEMPLATE_FILE);
        if !resolved.is_dir() {
            return Err(fail(format!("`{t}` is not a folder"), expected));
        }
        if std::fs::symlink_metadata(resolved.join(template::TEMPLATE_FILE)).is_err() {
            return Err(fail(format!("`{t}` holds no report.html"), expected));
        }
        let text = template::read_inside(&file, base, "the study's folder").map_err(|m| {
            fail(
                m,
                "a regular file report.html (UTF-8, at most 1 MiB) inside the study's own folder",
            )
        })?;
        Ok(Some(template::OwnTemplate {
            named: format!("{}/{}", t.trim_end_matches('/'), template::TEMPLATE_FILE),
            text,
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn not_text_is_located() {
        let (loc, detail) = text_of(b"a: 1\nb: \xc3\xa9\xff\n").unwrap_err();
        assert_eq!(loc, Some(Loc { line: 2, col: 5 }));
        assert!(detail.contains("0xFF"), "{detail}");
        let (loc, detail) = text_of(b"\xff\xfea\x00:\x00").unwrap_err();
        assert_eq!(loc, Some(Loc { line: 1, col: 1 }));
        assert!(detail.contains("UTF-16"), "{detail}");
        assert_eq!(text_of("é".as_bytes()), Ok("é"));
    }

    #[test]
    fn nul_bytes_are_located() {
        let e = load_str("name: x\nrig: \u{0}\n", "f.yaml").unwrap_err();
        assert_eq!(
            e.to_string(),
            "f.yaml:2:6: not a text file: a NUL byte (a study is a YAML text file)"
        );
        let utf16: String = "name: x\n".chars().flat_map(|c| [c, '\u{0}']).collect();
        let e = load_str(&utf16, "f.yaml").unwrap_err();
        assert!(e.to_string().contains("UTF-16"), "{e}");
    }
}
