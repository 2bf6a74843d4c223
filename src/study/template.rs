//! A study's own report template (`report.templates`), read so that nothing but a
//! regular file inside the study's folder is ever a template.
//!
//! [`read_inside`] is the one reader, for the study's file at run time and for the run
//! folder's copy (`templates/report.html`) in `report DIR` and `merge`: the file is
//! canonicalised (every symbolic link on its way followed) and must lie inside the given
//! folder, itself canonicalised; it is opened without following a last link and without
//! blocking, and must then be a regular file (not a FIFO, device, socket or folder) of at
//! most [`MAX_TEMPLATE_BYTES`] of UTF-8 text holding none of the elements that a page's
//! Content-Security-Policy cannot make inert ([`forbidden`]). The report checks its
//! rendered output again with [`forbidden`] (a template can write an element from values).

use std::io::Read;
use std::path::{Path, PathBuf};

/// Largest template read: 1 MiB (the standard report template is about 30 KiB; room for
/// a lab's logo as a `data:` image).
pub const MAX_TEMPLATE_BYTES: u64 = 1 << 20;

/// The file a template folder holds.
pub const TEMPLATE_FILE: &str = "report.html";

/// The folder of a run folder that keeps the study's own template.
pub const TEMPLATES_DIR: &str = "templates";

/// A study's own report template, read.
#[derive(Debug, Clone, PartialEq)]
pub struct OwnTemplate {
    /// The file as the study names it (`<report.templates>/report.html`).
    pub named: String,
    /// The file's text.
    pub text: String,
}

/// An element or attribute a wearwork page may not hold, where it is.
#[derive(Debug, Clone, PartialEq)]
pub struct Forbidden {
    /// Line (1-based).
    pub line: usize,
    /// Column (1-based, in characters).
    pub column: usize,
    /// What was found, e.g. `<link`.
    pub what: &'static str,
    /// Why it is refused.
    pub why: &'static str,
}

/// What no Content-Security-Policy makes inert: connections opened before (or outside)
/// the policy, and a navigation when the page is opened. Everything else a template can
/// write (scripts, images, styles, fonts, frames' contents, objects) the page's policy
/// refuses to run or load.
const FORBIDDEN: [(&str, &str); 5] = [
    (
        "<link",
        "a <link> element (preconnect and dns-prefetch links open connections that no Content-Security-Policy stops; a report loads nothing from outside, its styles are inline)",
    ),
    (
        "<iframe",
        "an <iframe> (Chromium opens a connection to its address before the page's policy refuses the frame)",
    ),
    ("<frame", "a <frame> (it opens a connection to its address)"),
    (
        "<portal",
        "a <portal> (it opens a connection to its address)",
    ),
    (
        "<fencedframe",
        "a <fencedframe> (it opens a connection to its address)",
    ),
];

/// The `http-equiv` attribute: `refresh` loads another page as soon as the report is
/// opened (a request the page's policy does not stop), and the policy is wearwork's.
const HTTP_EQUIV: (&str, &str) = (
    "http-equiv",
    "an http-equiv attribute (`refresh` loads another address as soon as the report is opened, which no Content-Security-Policy stops; the page's policy is wearwork's)",
);

/// The first element or attribute of `html` that a wearwork page may not hold
/// ([`FORBIDDEN`] and `http-equiv`), searched as the browser's tokenizer reads names:
/// ASCII case-insensitively, a tag name ending at white space, `/`, `>` or the end. The
/// text is searched everywhere (also in comments, attribute values and `<style>`), so an
/// element a browser would see is never missed; a mention in such a place is refused too.
pub fn forbidden(html: &str) -> Option<Forbidden> {
    let lower = html.to_ascii_lowercase();
    let b = lower.as_bytes();
    let mut first: Option<(usize, &'static str, &'static str)> = None;
    let mut note = |at: usize, what: &'static str, why: &'static str| {
        if first.is_none_or(|(f, ..)| at < f) {
            first = Some((at, what, why));
        }
    };
    for (tag, why) in FORBIDDEN {
        for (at, _) in lower.match_indices(tag) {
            let end = b.get(at + tag.len()).copied();
            if end.is_none_or(|c| matches!(c, b'\t' | b'\n' | b'\x0c' | b'\r' | b' ' | b'/' | b'>'))
            {
                note(at, tag, why);
                break;
            }
        }
    }
    if let Some(at) = lower.find(HTTP_EQUIV.0) {
        note(at, HTTP_EQUIV.0, HTTP_EQUIV.1);
    }
    first.map(|(at, what, why)| {
        let head = &html[..at];
        let line_start = head.rfind('\n').map_or(0, |i| i + 1);
        Forbidden {
            line: head.matches('\n').count() + 1,
            column: head[line_start..].chars().count() + 1,
            what,
            why,
        }
    })
}

/// Read `file` as a report template that must lie inside `root` (`where_` names it in
/// messages: "the study's folder", "the run folder"): its text, or a sentence saying what
/// is wrong, naming the file (and, when it leads elsewhere, where it points).
pub fn read_inside(file: &Path, root: &Path, where_: &str) -> Result<String, String> {
    let shown = file.display();
    let resolved = file
        .canonicalize()
        .map_err(|e| format!("{shown}: cannot open: {e}"))?;
    let base = root
        .canonicalize()
        .map_err(|e| format!("{}: cannot open: {e}", root.display()))?;
    if !resolved.starts_with(&base) {
        return Err(format!(
            "{shown} leads to {}, outside {where_} {} (a template is a file inside {where_}, not a link out of it)",
            resolved.display(),
            base.display()
        ));
    }
    // the file itself, not a link to another (its folder canonicalised)
    let direct = file
        .parent()
        .and_then(|p| p.canonicalize().ok())
        .zip(file.file_name())
        .map(|(p, n)| p.join(n));
    let points = |r: &PathBuf| {
        if direct.as_ref() == Some(r) {
            String::new()
        } else {
            format!(" (it leads to {})", r.display())
        }
    };
    let f = open_no_block(&resolved).map_err(|e| format!("{shown}: cannot open: {e}"))?;
    let meta = f
        .metadata()
        .map_err(|e| format!("{shown}: cannot read: {e}"))?;
    if !meta.file_type().is_file() {
        return Err(format!(
            "{shown}{} is {}, not a regular file",
            points(&resolved),
            kind(&meta.file_type())
        ));
    }
    let mut bytes = Vec::new();
    f.take(MAX_TEMPLATE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| format!("{shown}: cannot read: {e}"))?;
    if bytes.len() as u64 > MAX_TEMPLATE_BYTES {
        return Err(format!(
            "{shown}{} holds more than 1 MiB (the limit for a report template; the standard one is about 30 KiB)",
            points(&resolved)
        ));
    }
    let text = String::from_utf8(bytes).map_err(|e| {
        format!(
            "{shown}: not UTF-8 text (byte {} is not; save the template as UTF-8)",
            e.utf8_error().valid_up_to() + 1
        )
    })?;
    if let Some(f) = forbidden(&text) {
        return Err(format!(
            "{shown}:{}:{}: `{}`: a report template may not hold {}",
            f.line, f.column, f.what, f.why
        ));
    }
    Ok(text)
}

/// Open for reading without following a last symbolic link and without blocking (a FIFO
/// opens at once and is then refused as not a regular file).
fn open_no_block(p: &Path) -> std::io::Result<std::fs::File> {
    let mut o = std::fs::OpenOptions::new();
    o.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        o.custom_flags(libc::O_NONBLOCK | libc::O_NOFOLLOW);
    }
    o.open(p)
}

/// What a file that is not a regular file is, in words.
fn kind(t: &std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if t.is_char_device() || t.is_block_device() {
            return "a device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if t.is_dir() { "a folder" } else { "not a file" }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forbidden_elements_are_found_in_any_case_and_position() {
        for (html, what) in [
            ("<p>x</p>\n  <LINK rel=preconnect href=//h>", "<link"),
            ("<link\thref=x>", "<link"),
            ("<link/rel=x>", "<link"),
            ("<iframe src=x></iframe>", "<iframe"),
            ("<FrAmE src=x>", "<frame"),
            ("<portal src=x>", "<portal"),
            ("<fencedframe>", "<fencedframe"),
            (
                "<meta HTTP-EQUIV=refresh content='0;url=http://h/'>",
                "http-equiv",
            ),
            (
                "<meta content='0;url=//h' http-equiv=\"refresh\">",
                "http-equiv",
            ),
            ("<!-- <link rel=x> -->", "<link"),
            ("<link", "<link"),
        ] {
            let f = forbidden(html).unwrap_or_else(|| panic!("{html}: not found"));
            assert_eq!(f.what, what, "{html}");
        }
        let f = forbidden("<p>ok</p>\n<b>é</b><link rel=x>").unwrap();
        assert_eq!((f.line, f.column), (2, 9));
        // the first of several
        assert_eq!(forbidden("<iframe>\n<link>").unwrap().what, "<iframe");
    }

    #[test]
    fn allowed_elements_pass() {
        for html in [
            "<linkage>",
            "<frameset>",
            "<links>",
            "<a href=\"#x\">link</a>",
            "<img src=\"data:image/png;base64,AA\">",
            "&lt;link&gt; in escaped text",
            "<style>a{color:red}</style><script>alert(1)</script>",
            crate::study::DELAUNE2000,
        ] {
            assert_eq!(forbidden(html), None, "{html}");
        }
    }
}
