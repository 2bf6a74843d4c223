//! `samples.csv`: one row per sample — index, inputs (each random variable in its own
//! unit, and the eccentricity e in m), every kernel output (SI), the regime, and an error
//! column for a failed sample. Numbers are written in Rust's shortest round-trip form, so
//! the text of a row is a pure function of its values.

use super::{CaseIdentity, StoreError, io, write_atomic};
use crate::dynamics::{Outputs, Regime};
use crate::study::ResolvedCase;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Kernel output columns, in order.
pub const OUTPUTS: [&str; 13] = [
    "wbar_w",
    "contact_fraction",
    "impacts_per_second",
    "impacts_per_cycle",
    "fn_mean_n",
    "fn_rms_n",
    "fn_max_n",
    "fn_mean_all_n",
    "impact_duration_s",
    "stick_fraction",
    "sliding_speed_m_s",
    "impact_speed_m_s",
    "orbit_turns_per_cycle",
];

/// The regime column of an analytic model's sample (it has no motion).
pub const NO_REGIME: &str = "none";

/// The header of a case's CSV.
pub fn columns(rc: &ResolvedCase) -> Vec<String> {
    let mut c = vec!["index".to_string()];
    c.extend(rc.vars.iter().map(|v| v.name.clone()));
    c.push("e".into());
    c.extend(OUTPUTS.iter().map(|s| s.to_string()));
    c.push("regime".into());
    c.push("error".into());
    c
}

/// One sample's row, parsed, with its exact text.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Sample index.
    pub index: u64,
    /// Values of the case's random variables, in column order (their units).
    pub inputs: Vec<f64>,
    /// Eccentricity sqrt(x² + y²) of the support offset (m); NaN for a failed sample.
    pub e: f64,
    /// The kernel outputs in [`OUTPUTS`] order (empty for a failed sample).
    pub outputs: Vec<f64>,
    /// W̄ (W), the first output; NaN for a failed sample.
    pub wbar_w: f64,
    /// The rig's motion regime; None for an analytic model's sample (written `none`) and
    /// for a failed sample (written empty).
    pub regime: Option<Regime>,
    /// Why the sample failed; empty for a successful one.
    pub error: String,
    /// The CSV line, without its newline.
    pub line: String,
}

fn num(x: f64) -> String {
    format!("{x}")
}

fn quote(s: &str) -> String {
    let flat: String = s
        .chars()
        .map(|c| if c == '\n' || c == '\r' { ' ' } else { c })
        .collect();
    format!("\"{}\"", flat.replace('"', "\"\""))
}

impl Row {
    /// A successful rig sample: its inputs, eccentricity e (m) and kernel outputs.
    pub fn ok(index: u64, inputs: Vec<f64>, e: f64, o: &Outputs) -> Row {
        let outputs = vec![
            o.wbar_w,
            o.contact_fraction,
            o.impacts_per_second,
            o.impacts_per_cycle,
            o.fn_mean_n,
            o.fn_rms_n,
            o.fn_max_n,
            o.fn_mean_all_n,
            o.impact_duration_s,
            o.stick_fraction,
            o.sliding_speed_m_s,
            o.impact_speed_m_s,
            o.orbit_turns_per_cycle,
        ];
        Row::succeeded(index, inputs, e, outputs, Some(o.regime))
    }

    /// A sample of an analytic test model: its value y goes in the `wbar_w` column (the
    /// response the analysis reads), the rig's other outputs are 0, e is 0 and the regime
    /// is `none`.
    pub fn analytic(index: u64, inputs: Vec<f64>, y: f64) -> Row {
        let mut outputs = vec![0.0; OUTPUTS.len()];
        outputs[0] = y;
        Row::succeeded(index, inputs, 0.0, outputs, None)
    }

    /// A successful sample: outputs in [`OUTPUTS`] order, an empty error column.
    fn succeeded(
        index: u64,
        inputs: Vec<f64>,
        e: f64,
        outputs: Vec<f64>,
        regime: Option<Regime>,
    ) -> Row {
        let mut f: Vec<String> = vec![index.to_string()];
        f.extend(inputs.iter().map(|x| num(*x)));
        f.push(num(e));
        f.extend(outputs.iter().map(|x| num(*x)));
        f.push(regime.map_or(NO_REGIME, Regime::as_str).to_string());
        f.push(String::new());
        Row::success(index, inputs, e, outputs, regime, f.join(","))
    }

    /// A successful sample's row from its parts (W̄ is the first output).
    fn success(
        index: u64,
        inputs: Vec<f64>,
        e: f64,
        outputs: Vec<f64>,
        regime: Option<Regime>,
        line: String,
    ) -> Row {
        Row {
            index,
            inputs,
            e,
            wbar_w: outputs[0],
            outputs,
            regime,
            error: String::new(),
            line,
        }
    }

    /// A failed sample: its inputs and the error (written `failed` when empty).
    pub fn failed(index: u64, inputs: Vec<f64>, error: String) -> Row {
        let mut f: Vec<String> = vec![index.to_string()];
        f.extend(inputs.iter().map(|x| num(*x)));
        f.push(String::new()); // e
        f.extend(OUTPUTS.iter().map(|_| String::new()));
        f.push(String::new()); // regime
        let error = if error.is_empty() {
            "failed".to_string()
        } else {
            error
        };
        f.push(quote(&error));
        Row::failure(index, inputs, error, f.join(","))
    }

    /// A failed sample's row from its parts (no outputs, no regime).
    fn failure(index: u64, inputs: Vec<f64>, error: String, line: String) -> Row {
        Row {
            index,
            inputs,
            e: f64::NAN,
            outputs: Vec::new(),
            wbar_w: f64::NAN,
            regime: None,
            error,
            line,
        }
    }

    /// Parse a line with `n_inputs` input columns. Err: what is wrong with it.
    pub fn parse(line: &str, n_inputs: usize) -> Result<Row, String> {
        let n = 1 + n_inputs + 1 + OUTPUTS.len() + 1; // fields before `error`
        let parts: Vec<&str> = line.splitn(n + 1, ',').collect();
        if parts.len() != n + 1 {
            return Err(format!("{} fields instead of {}", parts.len(), n + 1));
        }
        let index: u64 = parts[0]
            .parse()
            .map_err(|_| format!("index `{}` is not a whole number", parts[0]))?;
        let number = |s: &str, what: &str| -> Result<f64, String> {
            s.parse::<f64>()
                .map_err(|_| format!("{what} `{s}` is not a number"))
        };
        let inputs = parts[1..=n_inputs]
            .iter()
            .map(|s| number(s, "input"))
            .collect::<Result<Vec<_>, _>>()?;
        let err_field = parts[n];
        let error = if err_field.is_empty() {
            String::new()
        } else {
            let inner = err_field
                .strip_prefix('"')
                .and_then(|s| s.strip_suffix('"'))
                .ok_or_else(|| format!("error field `{err_field}` is not quoted"))?;
            inner.replace("\"\"", "\"")
        };
        let out_fields = &parts[n_inputs + 2..n_inputs + 2 + OUTPUTS.len()];
        let regime_field = parts[n - 1];
        let row = if error.is_empty() {
            let e = number(parts[n_inputs + 1], "e")?;
            let outputs = out_fields
                .iter()
                .map(|s| number(s, "output"))
                .collect::<Result<Vec<_>, _>>()?;
            // the rig's regimes, or `none` for an analytic model
            let regime = match regime_field {
                NO_REGIME => None,
                name => Some(Regime::parse(name).ok_or_else(|| {
                    format!(
                        "regime `{name}` is not one of {}, {NO_REGIME}",
                        Regime::NAMES.join(", ")
                    )
                })?),
            };
            Row::success(index, inputs, e, outputs, regime, line.to_string())
        } else {
            if out_fields.iter().any(|s| !s.is_empty()) || !regime_field.is_empty() {
                return Err("a failed sample has outputs".into());
            }
            Row::failure(index, inputs, error, line.to_string())
        };
        Ok(row)
    }
}

/// The files of one case's folder.
pub struct CaseFile {
    dir: PathBuf,
}

/// An open `samples.csv` that rows are appended to.
pub struct Journal {
    out: Box<dyn Write + Send>,
    path: PathBuf,
}

impl Journal {
    /// A journal that appends to `out` (the file, or in tests a writer that fails like a
    /// full disk); `path` names it in messages.
    pub fn new(out: Box<dyn Write + Send>, path: &Path) -> Journal {
        Journal {
            out,
            path: path.to_path_buf(),
        }
    }

    /// Append one row and flush it to the operating system (one write call per row).
    pub fn append(&mut self, row: &Row) -> Result<(), StoreError> {
        let mut line = row.line.clone();
        line.push('\n');
        super::hooks::write_all(&mut self.out, line.as_bytes())
            .map_err(io("cannot append to", &self.path))?;
        self.out.flush().map_err(io("cannot flush", &self.path))
    }
}

impl CaseFile {
    /// The files of the case folder `dir`.
    pub fn new(dir: &Path) -> CaseFile {
        CaseFile {
            dir: dir.to_path_buf(),
        }
    }
    /// Path of the samples file, `samples.csv`.
    pub fn csv(&self) -> PathBuf {
        self.dir.join("samples.csv")
    }
    /// Path of the case's identity file, `run.json`.
    pub fn run_json(&self) -> PathBuf {
        self.dir.join("run.json")
    }

    /// What the folder's saved samples are (its run.json), if it has any.
    pub fn read_identity(&self) -> Result<Option<CaseIdentity>, StoreError> {
        let p = self.run_json();
        if !p.exists() {
            return Ok(None);
        }
        let text = fs::read_to_string(&p).map_err(io("cannot read", &p))?;
        serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| StoreError::NotOurs {
                path: p.display().to_string(),
                what: "not a wearwork run description".into(),
                detail: e.to_string(),
            })
    }

    /// Whether the folder holds an interrupted run (rows fewer than planned, or unsorted).
    pub fn has_unfinished(&self) -> Result<bool, StoreError> {
        let Some(id) = self.read_identity()? else {
            return Ok(false);
        };
        let p = self.csv();
        if !p.exists() {
            return Ok(true);
        }
        // (damaged text is reported by the resume that reads it line by line)
        let bytes = fs::read(&p).map_err(io("cannot read", &p))?;
        let text = String::from_utf8_lossy(&bytes);
        let expected = (0..id.samples)
            .filter(|i| id.shard.is_none_or(|s| s.contains(*i)))
            .count();
        let rows = text.lines().count().saturating_sub(1);
        let sorted = text
            .lines()
            .skip(1)
            .map(|l| l.split(',').next().and_then(|s| s.parse::<u64>().ok()))
            .collect::<Option<Vec<u64>>>()
            .is_some_and(|v| v.windows(2).all(|w| w[0] < w[1]));
        Ok(rows != expected || !sorted || !text.ends_with('\n'))
    }

    /// Start afresh: an empty CSV with its header, then the identity. In this order, a crash
    /// between the two writes cannot leave old rows under a new identity (they would be
    /// taken as samples of the new run on resume): it leaves an empty CSV instead.
    pub fn start(&self, id: &CaseIdentity) -> Result<(), StoreError> {
        write_atomic(&self.csv(), (id.columns.join(",") + "\n").as_bytes())?;
        write_atomic(&self.run_json(), &id.json()?)
    }

    /// Saved rows for a resume, after checking they come from the same study and design.
    /// A last line cut short by an interruption is dropped (its sample runs again); any
    /// other bad line is refused with its line number. The file is rewritten without the
    /// cut line so that appending can go on.
    /// `check` is asked about every row; its Err is reported with the row's line.
    pub fn load(
        &self,
        id: &CaseIdentity,
        check: impl FnMut(&Row) -> Result<(), String>,
    ) -> Result<Vec<Row>, StoreError> {
        let Some(saved) = self.read_identity()? else {
            self.start(id)?;
            return Ok(Vec::new());
        };
        if let Some(m) = id.mismatch_labelled(&saved, "in this run", "in the saved samples") {
            return Err(StoreError::Mismatch(format!(
                "cannot resume {}: the saved samples come from another run: {m}",
                self.dir.display()
            )));
        }
        if saved.shard != id.shard {
            return Err(StoreError::Mismatch(format!(
                "cannot resume {}: saved for shard {:?}, this run is shard {:?}",
                self.dir.display(),
                saved.shard,
                id.shard
            )));
        }
        let p = self.csv();
        if !p.exists() {
            self.start(id)?;
            return Ok(Vec::new());
        }
        let bytes = fs::read(&p).map_err(io("cannot read", &p))?;
        let text = String::from_utf8(bytes).map_err(|e| {
            let at = e.utf8_error().valid_up_to();
            let line = e.as_bytes()[..at].iter().filter(|&&b| b == b'\n').count() + 1;
            StoreError::Corrupt {
                path: p.display().to_string(),
                line,
                what: format!("not UTF-8 text (byte {at})"),
            }
        })?;
        let rows = parse_rows_checked(&text, id, &p, check)?;
        let mut out = id.columns.join(",") + "\n";
        for r in &rows {
            out.push_str(&r.line);
            out.push('\n');
        }
        if out != text {
            write_atomic(&p, out.as_bytes())?;
        }
        Ok(rows)
    }

    /// Open the CSV for appending.
    pub fn append(&self) -> Result<Journal, StoreError> {
        let p = self.csv();
        let file = fs::OpenOptions::new()
            .append(true)
            .open(&p)
            .map_err(io("cannot open", &p))?;
        Ok(Journal::new(Box::new(file), &p))
    }

    /// The case is done: rewrite the CSV sorted by index.
    pub fn finish(&self, id: &CaseIdentity, rows: &[Row]) -> Result<(), StoreError> {
        // through the one atomic-write path (its fault seam included); the CSV's bytes are
        // one copy of the rows' text, a few hundred bytes per sample
        write_atomic(&self.csv(), &csv_bytes(id, rows))
    }
}

/// The bytes of a finished CSV: header, then rows sorted by index.
pub fn csv_bytes(id: &CaseIdentity, rows: &[Row]) -> Vec<u8> {
    let mut sorted: Vec<&Row> = rows.iter().collect();
    sorted.sort_by_key(|r| r.index);
    let mut out = id.columns.join(",") + "\n";
    for r in sorted {
        out.push_str(&r.line);
        out.push('\n');
    }
    out.into_bytes()
}

/// Parse a saved CSV (header + rows in any order). A last line without its newline is an
/// interrupted write and is dropped; every other problem is an error naming the line.
pub fn parse_rows(text: &str, id: &CaseIdentity, path: &Path) -> Result<Vec<Row>, StoreError> {
    parse_rows_checked(text, id, path, |_| Ok(()))
}

/// [`parse_rows`], with `check` asked about every row (its Err names the row's line).
pub fn parse_rows_checked(
    text: &str,
    id: &CaseIdentity,
    path: &Path,
    mut check: impl FnMut(&Row) -> Result<(), String>,
) -> Result<Vec<Row>, StoreError> {
    let n_inputs = id.columns.len() - 3 - OUTPUTS.len() - 1;
    let mut lines: Vec<&str> = text.split('\n').collect();
    // split leaves "" after a final newline, or the cut-short last line
    lines.pop();
    let bad = |line: usize, what: String| StoreError::Corrupt {
        path: path.display().to_string(),
        line,
        what,
    };
    let header = id.columns.join(",");
    match lines.first() {
        None => return Ok(Vec::new()),
        Some(h) if *h != header => {
            return Err(bad(1, format!("the header is `{h}`, expected `{header}`")));
        }
        _ => {}
    }
    let mut seen = std::collections::HashMap::new();
    let mut rows = Vec::new();
    for (k, line) in lines.iter().enumerate().skip(1) {
        let r = Row::parse(line, n_inputs).map_err(|m| bad(k + 1, m))?;
        if r.index >= id.samples {
            return Err(bad(
                k + 1,
                format!(
                    "sample index {} is beyond the {} samples of the run",
                    r.index, id.samples
                ),
            ));
        }
        if let Some(first) = seen.insert(r.index, k + 1) {
            return Err(bad(
                k + 1,
                format!("sample {} appears twice (first on line {first})", r.index),
            ));
        }
        check(&r).map_err(|m| bad(k + 1, m))?;
        rows.push(r);
    }
    Ok(rows)
}
