//! A measured drive's force history (`drive.measured.file`): the CSV read (relative to
//! the study file, inside its folder), parsed and checked — a header `t_s,fx_n,fy_n`,
//! finite numbers, t strictly increasing, at least two rows, long enough for the run
//! when replayed once, a period no shorter than the record — and its SHA-256 kept (in
//! the run's identity and provenance: a changed file is another run). The replay itself
//! is [`crate::dynamics::measured_force`]'s.

use crate::dynamics::Params;
use crate::dynamics::measured_force::Table;
use crate::dynamics::params::DriveParams;
use std::path::Path;
use std::sync::Arc;

use super::schema::MeasuredDrive;

/// The largest force history file read (bytes).
pub const MAX_HISTORY_BYTES: u64 = 64 << 20;

/// The folder of a run folder that holds the copies of the files its study reads (at
/// their paths in the study): a run folder's study (`report DIR`, `merge`, a resume from
/// the folder's own study) finds a history there when it is not beside the study.
pub const INPUTS_DIR: &str = "inputs";

/// The CSV header a force history starts with.
pub const HEADER: [&str; 3] = ["t_s", "fx_n", "fy_n"];

/// A force history read: the record and the file's SHA-256.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// SHA-256 of the file's bytes (hex).
    pub sha256: String,
    /// The rows.
    pub table: Arc<Table>,
}

/// Why a history cannot be used: (message, what was expected), at `drive.measured.file`
/// (or `drive.measured.period_s` when `period` is true).
#[derive(Debug, Clone, PartialEq)]
pub struct Refusal {
    /// What is wrong, naming the file and its line.
    pub message: String,
    /// What was expected.
    pub expected: String,
    /// The key it is about: `drive.measured.file` or `drive.measured.period_s`.
    pub path: &'static str,
}

fn refuse(message: String, expected: &str) -> Refusal {
    Refusal {
        message,
        expected: expected.to_string(),
        path: "drive.measured.file",
    }
}

/// Read `m.file` next to the study file `study_file` and check it for a run of duration
/// `t_end` (s).
pub fn load(study_file: &str, m: &MeasuredDrive, t_end: f64) -> Result<Record, Refusal> {
    let base = Path::new(study_file).parent().unwrap_or(Path::new("."));
    let base = if base.as_os_str().is_empty() {
        Path::new(".")
    } else {
        base
    };
    let bytes = read_history(base, &m.file)?;
    let sha256 = {
        use sha2::Digest;
        let d = sha2::Sha256::digest(&bytes);
        d.iter().map(|b| format!("{b:02x}")).collect::<String>()
    };
    let text = std::str::from_utf8(&bytes).map_err(|e| {
        refuse(
            format!("`{}` is not UTF-8 text ({e})", m.file),
            "a CSV text file `t_s,fx_n,fy_n`",
        )
    })?;
    let table = parse(&m.file, text)?;
    check(&m.file, &table, m, t_end)?;
    Ok(Record {
        sha256,
        table: Arc::new(table),
    })
}

/// The bytes of history `file` next to the study file `study_file` (or in a run folder's
/// [`INPUTS_DIR`]), as [`load`] reads them: what a run copies into its folder.
pub fn history_bytes(study_file: &Path, file: &str) -> Result<Vec<u8>, Refusal> {
    let base = study_file.parent().unwrap_or(Path::new("."));
    let base = if base.as_os_str().is_empty() {
        Path::new(".")
    } else {
        base
    };
    read_history(base, file)
}

/// `file` beside the study, else (a run folder's study) the copy in [`INPUTS_DIR`].
fn read_history(base: &Path, file: &str) -> Result<Vec<u8>, Refusal> {
    match read_inside(base, file) {
        Err(e) if !base.join(file).exists() && base.join(INPUTS_DIR).join(file).is_file() => {
            read_inside(&base.join(INPUTS_DIR), file).map_err(|_| e)
        }
        r => r,
    }
}

/// The bytes of `file` (relative, no `..`, inside `base` even through links, at most
/// [`MAX_HISTORY_BYTES`]).
fn read_inside(base: &Path, file: &str) -> Result<Vec<u8>, Refusal> {
    let expected = "a CSV file next to the study (a relative path inside the study's folder)";
    let p = Path::new(file);
    if p.is_absolute() || p.components().any(|c| c == std::path::Component::ParentDir) {
        return Err(refuse(
            format!(
                "`{file}` is not a relative path inside the study's folder (no absolute path, no `..`: the study and its data travel together)"
            ),
            expected,
        ));
    }
    let joined = base.join(p);
    let resolved = joined.canonicalize().map_err(|e| {
        refuse(
            format!("`{file}`: cannot open {}: {e}", joined.display()),
            expected,
        )
    })?;
    let inside = base.canonicalize().is_ok_and(|b| resolved.starts_with(&b));
    if !inside {
        return Err(refuse(
            format!(
                "`{file}` leads to {}, outside the study's folder",
                resolved.display()
            ),
            expected,
        ));
    }
    if !resolved.is_file() {
        return Err(refuse(format!("`{file}` is not a regular file"), expected));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(&resolved)
        .and_then(|f| {
            use std::io::Read;
            f.take(MAX_HISTORY_BYTES + 1).read_to_end(&mut bytes)
        })
        .map_err(|e| refuse(format!("`{file}`: cannot read it: {e}"), expected))?;
    if bytes.len() as u64 > MAX_HISTORY_BYTES {
        return Err(refuse(
            format!("`{file}` is larger than {} MiB", MAX_HISTORY_BYTES >> 20),
            "a force history of at most 64 MiB",
        ));
    }
    Ok(bytes)
}

/// The rows of a history CSV: blank lines and lines starting with `#` skipped, then the
/// header [`HEADER`], then `t, fx, fy` per line (SI: s, N).
pub fn parse(file: &str, text: &str) -> Result<Table, Refusal> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let header_expected = format!("a first line `{}`", HEADER.join(","));
    let Some((hl, header)) = lines.next() else {
        return Err(refuse(format!("`{file}` holds no row"), &header_expected));
    };
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    if names != HEADER {
        return Err(refuse(
            format!("`{file}` line {hl}: the header is `{header}`"),
            &header_expected,
        ));
    }
    let mut rows: Vec<(f64, f64, f64)> = Vec::new();
    for (ln, l) in lines {
        let fields: Vec<&str> = l.split(',').map(str::trim).collect();
        if fields.len() != 3 {
            return Err(refuse(
                format!("`{file}` line {ln}: {} fields", fields.len()),
                "three numbers per line: t_s, fx_n, fy_n",
            ));
        }
        let mut v = [0.0; 3];
        for (k, (f, slot)) in fields.iter().zip(&mut v).enumerate() {
            match f.parse::<f64>() {
                Ok(x) if x.is_finite() => *slot = x,
                _ => {
                    return Err(refuse(
                        format!(
                            "`{file}` line {ln}, column `{}`: `{f}` is not a finite number",
                            HEADER[k]
                        ),
                        "a finite number (no NaN, no inf, no empty field)",
                    ));
                }
            }
        }
        if let Some(last) = rows.last()
            && v[0] <= last.0
        {
            return Err(refuse(
                format!(
                    "`{file}` line {ln}: t_s = {} is not after the line before's {} (the rows must be sorted by time, each time once)",
                    v[0], last.0
                ),
                "times strictly increasing down the file",
            ));
        }
        rows.push((v[0], v[1], v[2]));
    }
    Table::new(&rows).ok_or_else(|| {
        refuse(
            format!("`{file}` holds {} row(s) of data", rows.len()),
            "at least two rows (a history to interpolate)",
        )
    })
}

/// The record against the replay: once, it lasts the run; repeated, the period is no
/// shorter than the record.
fn check(file: &str, t: &Table, m: &MeasuredDrive, t_end: f64) -> Result<(), Refusal> {
    use crate::analysis::words::num;
    let span = t.span();
    if !m.repeat && t_end.is_finite() && span < t_end * (1.0 - 1e-12) {
        return Err(refuse(
            format!(
                "`{file}` covers {} s, shorter than the run (`time.t_end` = {} s; the averaging window ends there) and `repeat` is false",
                num(span),
                num(t_end)
            ),
            "a history at least as long as `time.t_end`, or `repeat: true` to replay it periodically",
        ));
    }
    if let Some(p) = m.period_s
        && m.repeat
        && p < span
    {
        return Err(Refusal {
            message: format!(
                "the replay period {} s is shorter than the record `{file}` ({} s)",
                num(p),
                num(span)
            ),
            expected: format!(
                "a period of at least {} s (the record's span; default: the span plus its last interval, {} s)",
                num(span),
                num(t.default_period())
            ),
            path: "drive.measured.period_s",
        });
    }
    Ok(())
}

/// `p` with its measured drive's record: the table, its SHA-256, rows, span, peak,
/// mean frequency and the replay period (the study's, else the record's default).
pub fn attach(mut p: Params, record: Option<&Record>) -> Params {
    if let (DriveParams::Measured(m), Some(r)) = (&mut p.drive, record) {
        m.sha256 = r.sha256.clone();
        m.rows = r.table.len();
        m.span_s = r.table.span();
        m.peak_n = r.table.peak();
        m.mean_hz = r.table.mean_frequency().unwrap_or(f64::NAN);
        if !m.period_s.is_finite() {
            m.period_s = if m.repeat {
                r.table.default_period()
            } else {
                r.table.span()
            };
        }
        m.table = Some(r.table.clone());
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each refusal names the file's line: a wrong header, a missing field, NaN, a time
    /// not after the one before, one row.
    #[test]
    fn refusals_name_the_line() {
        let bad = [
            ("t,fx,fy\n0,1,1\n1,1,1\n", "line 1: the header"),
            ("t_s,fx_n,fy_n\n0,1,1\n1,1\n", "line 3: 2 fields"),
            (
                "t_s,fx_n,fy_n\n0,1,1\n1,NaN,1\n",
                "line 3, column `fx_n`: `NaN`",
            ),
            (
                "t_s,fx_n,fy_n\n# c\n0,1,1\n1,1,1\n1,2,2\n",
                "line 5: t_s = 1 is not after",
            ),
            ("t_s,fx_n,fy_n\n0,1,1\n", "1 row(s)"),
        ];
        for (text, want) in bad {
            let e = parse("f.csv", text).unwrap_err();
            assert!(e.message.contains(want), "{text:?}: {}", e.message);
        }
        let t = parse("f.csv", "# comment\n\nt_s, fx_n, fy_n\n0,1,2\n0.5,3,4\n").unwrap();
        assert_eq!(t.len(), 2);
        assert_eq!(t.span(), 0.5);
    }
}
