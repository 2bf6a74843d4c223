//! User-facing errors about a study file: what is wrong, where (key path, line, column),
//! and what was expected.

use std::fmt;

/// A position in the study text (1-based line and column).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Loc {
    /// Line, 1-based.
    pub line: usize,
    /// Column, 1-based.
    pub col: usize,
}

/// A number in a message, as a person would write it: at most 10 significant digits (no
/// rounding noise such as 0.30000000000000004, no 300-digit integer for 1e308), plain from
/// 1e-4 to 1e7, in scientific notation outside (`1e308`, `3e-5`), NaN and inf as Rust
/// writes them. The one formatting of numbers in wearwork's messages (the report's
/// tables and sentences have their own, `report::format`).
pub fn number(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".into();
    }
    let r: f64 = format!("{x:.9e}").parse().unwrap_or(x);
    if (1e-4..1e7).contains(&r.abs()) {
        format!("{r}")
    } else {
        format!("{r:e}")
    }
}

/// One problem in a study, located where possible.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostic {
    /// Key path, e.g. `cases[1].random.g.uniform.min` (empty for the whole file).
    pub path: String,
    /// Line and column in the study file, when known.
    pub loc: Option<Loc>,
    /// What is wrong.
    pub message: String,
    /// What was expected instead, if it can be said.
    pub expected: Option<String>,
}

impl Diagnostic {
    /// A diagnostic at key path `path`, without location or expectation.
    pub fn new(path: &str, message: &str) -> Self {
        Diagnostic {
            path: path.to_string(),
            loc: None,
            message: message.to_string(),
            expected: None,
        }
    }
    /// The same diagnostic, saying what was expected.
    pub fn expected(mut self, e: &str) -> Self {
        self.expected = Some(e.to_string());
        self
    }
    /// The same diagnostic, located at `loc`.
    pub fn at(mut self, loc: Loc) -> Self {
        self.loc = Some(loc);
        self
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(l) = self.loc {
            write!(f, "line {}, column {}: ", l.line, l.col)?;
        }
        if !self.path.is_empty() {
            write!(f, "`{}`: ", self.path)?;
        }
        write!(f, "{}", self.message)?;
        if let Some(e) = &self.expected {
            write!(f, " (expected {e})")?;
        }
        Ok(())
    }
}

/// Why a study could not be used.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// The study file could not be read.
    #[error("cannot read study file {file}: {source}")]
    Read {
        /// File name as given.
        file: String,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// Not UTF-8 text (binary, UTF-16, NUL bytes); where the text stops being text.
    #[error("{file}{}: not a text file: {detail}", .loc.map(|l| format!(":{}:{}", l.line, l.col)).unwrap_or_default())]
    NotText {
        /// File name as given.
        file: String,
        /// Where the text stops being text, when known.
        loc: Option<Loc>,
        /// What was found (e.g. invalid UTF-8, a NUL byte).
        detail: String,
    },
    /// The file is larger than [`super::limits::MAX_STUDY_BYTES`].
    #[error("{file}: the study file is larger than {} MiB; a study is a short text (is this the right file?)", .limit >> 20)]
    TooLarge {
        /// File name as given.
        file: String,
        /// The size limit (bytes).
        limit: u64,
    },
    /// The study parses but has problems (YAML type errors or failed validation).
    #[error("{}", render(.file, .diagnostics))]
    Invalid {
        /// File name as given.
        file: String,
        /// Every problem found, located where possible.
        diagnostics: Vec<Diagnostic>,
    },
    /// A bad command-line argument or override (e.g. `--set`, an unknown case).
    #[error("{0}")]
    Usage(String),
}

fn render(file: &str, diags: &[Diagnostic]) -> String {
    let mut s = String::new();
    for (i, d) in diags.iter().enumerate() {
        if i > 0 {
            s.push('\n');
        }
        s.push_str(file);
        if let Some(l) = d.loc {
            s.push_str(&format!(":{}:{}", l.line, l.col));
        }
        s.push_str(": ");
        let mut d2 = d.clone();
        d2.loc = None;
        s.push_str(&d2.to_string());
    }
    if diags.len() > 1 {
        s.push_str(&format!("\n{} problems in {file}", diags.len()));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::number;

    /// Numbers in messages: as typed for the usual ones, 10 significant digits at most,
    /// scientific outside 1e-4 to 1e7, never hundreds of digits.
    #[test]
    fn numbers_in_messages() {
        for (x, want) in [
            (1e308, "1e308"),
            (-1e308, "-1e308"),
            (1.7e308, "1.7e308"),
            (3e-5, "3e-5"),
            (0.925e-3, "0.000925"),
            (15.65, "15.65"),
            (-0.0001, "-0.0001"),
            (0.1 + 0.2, "0.3"),
            (200.0 / 3.0, "66.66666667"),
            (2.4e6, "2400000"),
            (1e12, "1e12"),
            (0.0, "0"),
            (f64::NAN, "NaN"),
            (f64::INFINITY, "inf"),
            (f64::NEG_INFINITY, "-inf"),
        ] {
            assert_eq!(number(x), want, "{x:e}");
        }
        assert!(number(f64::MAX).len() < 30, "{}", number(f64::MAX));
        assert!(number(f64::MIN_POSITIVE).len() < 30);
    }
}
