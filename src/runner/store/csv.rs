//! `samples.csv`: one row per sample — index, inputs (each random variable in its display
//! unit: lengths in mm, angles in °, …, see [`super::units`]), the eccentricity `e_mm`,
//! every kernel output (W̄ in mW, the others in SI), the regime, and an error column for a
//! failed sample. An analytic test model's file has only the index, its inputs, its value
//! `y` and the error column. Values are converted from SI once, when the row is built, and
//! written in Rust's shortest round-trip form, so the text of a row is a pure function of
//! its values and a row parsed back holds the same numbers.
//!
//! A rig with supports besides the wear specimen has, after `regime` and before `error`,
//! four columns per support (`wbar_mw_<name>`, `contact_fraction_<name>`,
//! `impacts_per_cycle_<name>`, `regime_<name>`; the wear specimen first, then the others
//! in the study's order: [`super::supports`]); a one-support rig's file has none and is
//! the historical one.
//!
//! After the outputs and before `regime`, [`SE_COLUMN`] (`wbar_se_pct`): the batch-means
//! standard error of W̄ over the window in % of W̄ (`Outputs::wbar_batch_se_rel` × 100).
//! A file written before it has no such column: its layout is read from its header
//! ([`Layout::of`]), its rows' [`Row::wbar_se_pct`] are None.

pub use super::supports::SupportCells;
use super::supports::{SUPPORT_NUMBERS, support_fault};
use super::units::InputColumn;
use super::{CaseIdentity, StoreError};
use crate::dynamics::{Outputs, Regime};
use crate::study::ResolvedCase;
use std::path::Path;

/// Kernel output columns of the rig, in order: (name, unit, meaning). Every one is SI but
/// W̄, which is in mW.
pub const OUTPUT_COLUMNS: [(&str, &str, &str); 13] = [
    (
        "wbar_mw",
        "mW",
        "mean wear work rate W̄ over the averaging window: the time average of the normal force times the sliding speed",
    ),
    (
        "contact_fraction",
        "1",
        "fraction of the averaging window in contact",
    ),
    (
        "impacts_per_second",
        "1/s",
        "impacts (starts of contact) per second of the window",
    ),
    (
        "impacts_per_cycle",
        "1",
        "impacts per drive cycle (impacts per second / f)",
    ),
    ("fn_mean_n", "N", "mean normal force over the contact time"),
    ("fn_rms_n", "N", "RMS normal force over the contact time"),
    ("fn_max_n", "N", "largest normal force in the window"),
    (
        "fn_mean_all_n",
        "N",
        "mean normal force over all the window",
    ),
    ("impact_duration_s", "s", "mean duration of one contact"),
    (
        "stick_fraction",
        "1",
        "fraction of the contact time spent sticking",
    ),
    (
        "sliding_speed_m_s",
        "m/s",
        "mean tangential speed |v_t| over the sliding contact time",
    ),
    (
        "impact_speed_m_s",
        "m/s",
        "mean normal approach speed at the start of contacts",
    ),
    (
        "orbit_turns_per_cycle",
        "1",
        "net turns of the tube around the support centre per drive cycle, signed (counter-clockwise in x, y positive); ±1 whirling, near 0 to and fro",
    ),
];

/// Kernel output columns, in order.
pub const OUTPUTS: [&str; 13] = {
    let mut n = [""; 13];
    let mut i = 0;
    while i < 13 {
        n[i] = OUTPUT_COLUMNS[i].0;
        i += 1;
    }
    n
};

/// The batch-means standard error of W̄ (in % of W̄), after the outputs; its unit and
/// meaning.
pub const SE_COLUMN: (&str, &str, &str) = (
    "wbar_se_pct",
    "%",
    "batch-means standard error of W̄ over the averaging window (10 batches of equal step count: the standard deviation of the batch means over √10), in % of W̄; 0 when W̄ = 0",
);

/// The eccentricity column of the rig: sqrt(x² + y²) of the support offset (mm).
pub const E_COLUMN: &str = "e_mm";

/// The response column of an analytic test model (its dimensionless value).
pub const Y_COLUMN: &str = "y";

/// The regime name of a sample without a motion (an analytic model's, whose file has no
/// regime column).
pub const NO_REGIME: &str = "none";

/// The header of a case's CSV.
pub fn columns(rc: &ResolvedCase) -> Vec<String> {
    let inputs = super::units::input_columns(rc);
    let mut c = vec!["index".to_string()];
    c.extend(super::runs::columns(rc.realisations()));
    c.extend(inputs.iter().map(|v| v.column.clone()));
    if rc.study.model.inputs().is_some() {
        c.push(Y_COLUMN.into());
    } else {
        c.push(E_COLUMN.into());
        c.extend(OUTPUTS.iter().map(|s| s.to_string()));
        c.push(SE_COLUMN.0.into());
        c.push("regime".into());
        for name in super::supports::support_names(rc) {
            c.extend(super::supports::columns_of(&name));
        }
    }
    c.push("error".into());
    c
}

/// Where a case's fields are in its CSV lines: how many inputs, and whether the rig's
/// columns (e, outputs, regime, each support's four) follow them or an analytic model's
/// `y`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Layout {
    /// Input columns after the index.
    pub n_inputs: usize,
    /// The rig's layout (e, 13 outputs, regime); false: an analytic model's (`y`).
    pub rig: bool,
    /// Supports with their own four columns after `regime` (the wear specimen among
    /// them): 0 for a one-support rig and an analytic model, else every support.
    pub supports: usize,
    /// The rig's [`SE_COLUMN`] after its outputs (false in a file written before it).
    pub se: bool,
}

impl Layout {
    /// The layout of a case's saved samples, from its identity (its header and model).
    /// Err: the header is too short for the model.
    pub fn of(id: &CaseIdentity) -> Result<Layout, String> {
        let rig = id.model.is_wear_rate();
        let supports = if rig {
            super::supports::names_in_header(&id.columns).map_or(0, |n| n.len())
        } else {
            0
        };
        // the standard error's column, just before `regime`, in files written since it
        let se = rig
            && id
                .columns
                .windows(2)
                .any(|w| w[0] == SE_COLUMN.0 && w[1] == "regime");
        let fixed = Layout {
            n_inputs: 0,
            rig,
            supports,
            se,
        }
        .fields();
        id.columns
            .len()
            .checked_sub(fixed + super::runs::extra(id))
            .map(|n_inputs| Layout {
                n_inputs,
                rig,
                supports,
                se,
            })
            .ok_or_else(|| {
                format!(
                    "{} columns, fewer than the {fixed} of every {} sample",
                    id.columns.len(),
                    id.model.as_str()
                )
            })
    }

    /// Output fields (W̄ and the rest for the rig, `y` for an analytic model).
    pub fn n_outputs(&self) -> usize {
        if self.rig { OUTPUTS.len() } else { 1 }
    }

    /// Fields of a line.
    pub fn fields(&self) -> usize {
        if self.rig {
            1 + self.n_inputs + 1 + OUTPUTS.len() + usize::from(self.se) + 1 + 4 * self.supports + 1
        } else {
            1 + self.n_inputs + 1 + 1
        }
    }
}

/// One sample's row, parsed, with its exact text. Its numbers are the file's (display
/// units), whether the row was just computed or read back.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Sample index.
    pub index: u64,
    /// Values of the case's random variables, in column order, each in its column's unit
    /// (lengths in mm, …).
    pub inputs: Vec<f64>,
    /// Eccentricity sqrt(x² + y²) of the support offset (mm); None for a failed sample
    /// and for an analytic model's.
    pub e: Option<f64>,
    /// The outputs in their columns' order and units: the rig's [`OUTPUTS`] (W̄ in mW), or
    /// an analytic model's `y`; empty for a failed sample.
    pub outputs: Vec<f64>,
    /// The response, the first output: W̄ (mW) for the rig, `y` for an analytic model; NaN
    /// for a failed sample.
    pub response: f64,
    /// The rig's motion regime; None for an analytic model's sample and for a failed
    /// sample (written empty).
    pub regime: Option<Regime>,
    /// The batch-means standard error of W̄ in % of W̄ ([`SE_COLUMN`]); None for an
    /// analytic model's sample, a failed one and a row of a file written before it.
    pub wbar_se_pct: Option<f64>,
    /// Each support's cells (the wear specimen first, [`super::supports`]) for a rig with
    /// several supports; empty for a one-support rig, an analytic model and a failed
    /// sample.
    pub supports: Vec<SupportCells>,
    /// Why the sample failed; empty for a successful one.
    pub error: String,
    /// The CSV line, without its newline.
    pub line: String,
    /// For a rubbing sample simulated in this process: the whirl force balance's
    /// predicted mean normal force (N; NaN when the balance has no solution), computed
    /// beside the simulation so that the whirl check need not rebuild the sample's
    /// parameters (`runner::result`). Not saved: None for a row read from a file.
    pub whirl_n: Option<f64>,
}

fn num(x: f64) -> String {
    // −0 is written 0, as it reads back
    format!("{}", x + 0.0)
}

fn quote(s: &str) -> String {
    let flat: String = s
        .chars()
        .map(|c| if c == '\n' || c == '\r' { ' ' } else { c })
        .collect();
    format!("\"{}\"", flat.replace('"', "\"\""))
}

/// The study's (SI) values of a sample's inputs in their columns' units.
pub fn display_inputs(columns: &[InputColumn], si: &[f64]) -> Vec<f64> {
    columns.iter().zip(si).map(|(c, &x)| c.display(x)).collect()
}

impl Row {
    /// A successful rig sample from the study's (SI) values of its inputs, the
    /// eccentricity e (m) and the kernel outputs (SI); converted here, once, to the
    /// columns' units.
    pub fn ok(index: u64, columns: &[InputColumn], si: &[f64], e_m: f64, o: &Outputs) -> Row {
        // every support has its cells when there are several (the wear specimen first)
        let n_supports = if o.others.is_empty() {
            0
        } else {
            1 + o.others.len()
        };
        let outputs = vec![
            o.wbar_w * super::units::MW.factor,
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
        let inputs = display_inputs(columns, si);
        let e = e_m * super::units::MM.factor;
        let se = super::units::PCT.display(o.wbar_batch_se_rel);
        // a row is written only as it reads back (finite values, W̄ and e at least 0): a
        // sample that gives anything else failed
        let named = OUTPUTS
            .iter()
            .zip(&outputs)
            .chain([(&E_COLUMN, &e), (&SE_COLUMN.0, &se)]);
        let inputs_named = columns.iter().map(|c| c.column.as_str()).zip(&inputs);
        if let Some((name, x)) = named
            .map(|(n, x)| (*n, x))
            .chain(inputs_named)
            .find(|(_, x)| !x.is_finite())
            .or_else(|| (outputs[0] < 0.0).then_some((OUTPUTS[0], &outputs[0])))
            .or_else(|| (e < 0.0).then_some((E_COLUMN, &e)))
            .or_else(|| (se < 0.0).then_some((SE_COLUMN.0, &se)))
        {
            let msg = format!("the simulation gave {name} = {x}, not a value a sample can have");
            return Row::failed(index, columns, si, (true, n_supports), msg);
        }
        if let Some((_, what)) = super::range::out_of_range(&OUTPUTS, &outputs) {
            let msg = format!("the simulation gave {what}, not a value a sample can have");
            return Row::failed(index, columns, si, (true, n_supports), msg);
        }
        let supports: Vec<SupportCells> = if o.others.is_empty() {
            Vec::new()
        } else {
            std::iter::once(o)
                .chain(o.others.iter().map(|s| &s.outputs))
                .map(SupportCells::of)
                .collect()
        };
        for (j, c) in supports.iter().enumerate() {
            if let Some(what) = support_fault(c) {
                let name = if j == 0 {
                    "the wear specimen".to_string()
                } else {
                    format!("support `{}`", o.others[j - 1].name)
                };
                let msg =
                    format!("the simulation gave {what} at {name}, not a value a sample can have");
                return Row::failed(index, columns, si, (true, n_supports), msg);
            }
        }
        let mut f: Vec<String> = vec![index.to_string()];
        f.extend(inputs.iter().map(|x| num(*x)));
        f.push(num(e));
        f.extend(outputs.iter().map(|x| num(*x)));
        f.push(num(se));
        f.push(o.regime.as_str().to_string());
        for c in &supports {
            f.extend(c.numbers().iter().map(|x| num(*x)));
            f.push(c.regime.as_str().to_string());
        }
        f.push(String::new());
        let mut row = Row::success(index, inputs, Some(e), outputs, Some(o.regime), f.join(","));
        row.supports = supports;
        row.wbar_se_pct = Some(se);
        row
    }

    /// A sample of an analytic test model: its (dimensionless) inputs and value y.
    pub fn analytic(index: u64, inputs: Vec<f64>, y: f64) -> Row {
        let mut f: Vec<String> = vec![index.to_string()];
        if !y.is_finite() {
            // written as it reads back: a value that is not finite is a failed sample
            f.extend(inputs.iter().map(|x| num(*x)));
            f.push(String::new());
            let error = format!("the model gave y = {y}, not a finite number");
            f.push(quote(&error));
            return Row::failure(index, inputs, error, f.join(","));
        }
        f.extend(inputs.iter().map(|x| num(*x)));
        f.push(num(y));
        f.push(String::new());
        Row::success(index, inputs, None, vec![y], None, f.join(","))
    }

    /// A successful sample's row from its parts (the response is the first output).
    fn success(
        index: u64,
        inputs: Vec<f64>,
        e: Option<f64>,
        outputs: Vec<f64>,
        regime: Option<Regime>,
        line: String,
    ) -> Row {
        Row {
            index,
            inputs,
            e,
            response: outputs[0],
            outputs,
            regime,
            wbar_se_pct: None,
            supports: Vec::new(),
            error: String::new(),
            line,
            whirl_n: None,
        }
    }

    /// A failed sample: the study's (SI) values of its inputs (converted here to the
    /// columns' units) and the error (written `failed` when empty); `rig`: the rig's
    /// layout (empty e, outputs, regime and `supports` supports' cells), else an analytic
    /// model's (empty y).
    pub fn failed(
        index: u64,
        columns: &[InputColumn],
        si: &[f64],
        (rig, supports): (bool, usize),
        error: String,
    ) -> Row {
        let inputs = display_inputs(columns, si);
        let layout = Layout {
            n_inputs: inputs.len(),
            rig,
            supports,
            se: rig,
        };
        let mut f: Vec<String> = vec![index.to_string()];
        f.extend(inputs.iter().map(|x| num(*x)));
        // e, the outputs and the regime (rig), or y: empty
        f.extend((0..layout.fields() - 2 - inputs.len()).map(|_| String::new()));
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
            e: None,
            outputs: Vec::new(),
            response: f64::NAN,
            regime: None,
            wbar_se_pct: None,
            supports: Vec::new(),
            error,
            line,
            whirl_n: None,
        }
    }

    /// Parse a line of a case laid out as `layout`. Err: what is wrong with it.
    pub fn parse(line: &str, layout: Layout) -> Result<Row, String> {
        Row::parse_line(line, layout).map_err(|e| e.what)
    }

    /// [`Row::parse`], with the field at fault when the fault is in one. A saved row must
    /// hold what a sample gives: finite numbers (a NaN or an infinity is damage, never a
    /// sample), a W̄ and an eccentricity of at least 0 (the rig).
    pub fn parse_line(line: &str, layout: Layout) -> Result<Row, LineError> {
        let n = layout.fields() - 1; // fields before `error`
        let n_inputs = layout.n_inputs;
        let parts: Vec<&str> = line.splitn(n + 1, ',').collect();
        if parts.len() != n + 1 {
            return Err(LineError::line(format!(
                "{} fields instead of {}",
                parts.len(),
                n + 1
            )));
        }
        let at = |field: usize, what: String| LineError {
            field: Some(field),
            what,
        };
        let index: u64 = parts[0]
            .parse()
            .map_err(|_| at(0, format!("index `{}` is not a whole number", parts[0])))?;
        let number = |k: usize, what: &str| -> Result<f64, LineError> {
            let s = parts[k];
            let x = s
                .parse::<f64>()
                .map_err(|_| at(k, format!("{what} `{s}` is not a number")))?;
            if !x.is_finite() {
                return Err(at(
                    k,
                    format!("{what} `{s}` is not a finite number (a sample gives finite values)"),
                ));
            }
            // −0 is 0 (a value is never shown as "-0")
            Ok(x + 0.0)
        };
        let inputs = (1..=n_inputs)
            .map(|k| number(k, "input"))
            .collect::<Result<Vec<_>, _>>()?;
        let err_field = parts[n];
        let error = if err_field.is_empty() {
            String::new()
        } else {
            let inner = err_field
                .strip_prefix('"')
                .and_then(|s| s.strip_suffix('"'))
                .ok_or_else(|| at(n, format!("error field `{err_field}` is not quoted")))?;
            inner.replace("\"\"", "\"")
        };
        // after the inputs: e, the outputs, the regime (rig); y (an analytic model)
        let first_out = if layout.rig {
            n_inputs + 2
        } else {
            n_inputs + 1
        };
        let out_range = first_out..first_out + layout.n_outputs();
        // the standard error (rig, since its column), the regime, after the outputs; each
        // support's four cells after it
        let se_at = (layout.rig && layout.se).then_some(out_range.end);
        let regime_at = out_range.end + usize::from(se_at.is_some());
        let regime_field = if layout.rig { parts[regime_at] } else { "" };
        let cells = regime_at + 1..n;
        let row = if error.is_empty() {
            let e = if layout.rig {
                let k = n_inputs + 1;
                let e = number(k, "e")?;
                not_negative(e, k, &parts, "e", "an eccentricity", &at)?;
                Some(e)
            } else {
                None
            };
            let outputs = out_range
                .clone()
                .map(|k| number(k, "output"))
                .collect::<Result<Vec<_>, _>>()?;
            if layout.rig {
                not_negative(outputs[0], first_out, &parts, "W̄", "a wear work rate", &at)?;
            }
            if layout.rig
                && let Some((k, what)) = super::range::out_of_range(&OUTPUTS, &outputs)
            {
                return Err(at(first_out + k, what));
            }
            let se = se_at.map(|k| number(k, "wbar_se_pct")).transpose()?;
            if let (Some(k), Some(x)) = (se_at, se) {
                not_negative(x, k, &parts, "wbar_se_pct", "a standard error", &at)?;
            }
            let regime = if layout.rig {
                let name = regime_field;
                Some(parse_regime(name).map_err(|w| at(regime_at, w))?)
            } else {
                None
            };
            let supports = (0..layout.supports)
                .map(|j| support_cells(&parts, regime_at + 1 + 4 * j, &number, &at))
                .collect::<Result<Vec<_>, _>>()?;
            let mut row = Row::success(index, inputs, e, outputs, regime, line.to_string());
            row.supports = supports;
            row.wbar_se_pct = se;
            row
        } else {
            let e_field = if layout.rig { parts[n_inputs + 1] } else { "" };
            if out_range.clone().any(|k| !parts[k].is_empty())
                || cells.clone().any(|k| !parts[k].is_empty())
                || se_at.is_some_and(|k| !parts[k].is_empty())
                || !regime_field.is_empty()
                || !e_field.is_empty()
            {
                return Err(LineError::line("a failed sample has outputs".into()));
            }
            Row::failure(index, inputs, error, line.to_string())
        };
        Ok(row)
    }
}

/// A fault at field `k` (`parts[k]`, named `what`) when `x` is negative: "`what` `…` is
/// negative (`whose` is at least 0)".
fn not_negative(
    x: f64,
    k: usize,
    parts: &[&str],
    what: &str,
    whose: &str,
    at: &dyn Fn(usize, String) -> LineError,
) -> Result<(), LineError> {
    if x < 0.0 {
        return Err(at(
            k,
            format!("{what} `{}` is negative ({whose} is at least 0)", parts[k]),
        ));
    }
    Ok(())
}

/// The four cells of one support starting at field `k` of a line (`parts`), read with the
/// line's `number` and checked; a fault is reported at the field its message names.
fn support_cells(
    parts: &[&str],
    k: usize,
    number: &dyn Fn(usize, &str) -> Result<f64, LineError>,
    at: &dyn Fn(usize, String) -> LineError,
) -> Result<SupportCells, LineError> {
    let [w, c, i] = [k, k + 1, k + 2].map(|k| number(k, "output"));
    let cells = SupportCells {
        wbar_mw: w?,
        contact_fraction: c?,
        impacts_per_cycle: i?,
        regime: parse_regime(parts[k + 3]).map_err(|w| at(k + 3, w))?,
    };
    match support_fault(&cells) {
        Some(what) => {
            // the field at fault: the one the message names
            let f = SUPPORT_NUMBERS
                .iter()
                .position(|n| what.starts_with(n))
                .unwrap_or(0);
            Err(at(k + f, what))
        }
        None => Ok(cells),
    }
}

/// A regime's name read back, or what is wrong with it.
fn parse_regime(name: &str) -> Result<Regime, String> {
    Regime::parse(name)
        .ok_or_else(|| format!("regime `{name}` is not one of {}", Regime::NAMES.join(", ")))
}

/// What is wrong with a line of a samples.csv: the field (0-based) when the fault is in
/// one, and what.
#[derive(Debug, Clone, PartialEq)]
pub struct LineError {
    /// The field at fault, if the fault is in one.
    pub field: Option<usize>,
    /// What is wrong.
    pub what: String,
}

impl LineError {
    /// A fault of the whole line.
    fn line(what: String) -> LineError {
        LineError { field: None, what }
    }

    /// The 1-based column (in characters) where the field at fault starts in `line`.
    pub fn column(&self, line: &str) -> Option<usize> {
        let k = self.field?;
        Some(
            1 + line
                .split(',')
                .take(k)
                .map(|f| f.chars().count() + 1)
                .sum::<usize>(),
        )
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
    let layout = Layout::of(id).map_err(|what| StoreError::Corrupt {
        path: path.display().to_string(),
        line: 1,
        column: None,
        what: format!("its run.json lists {what}"),
    })?;
    let mut lines: Vec<&str> = text.split('\n').collect();
    // split leaves "" after a final newline, or the cut-short last line
    lines.pop();
    let bad = |line: usize, what: String| StoreError::Corrupt {
        path: path.display().to_string(),
        line,
        column: None,
        what,
    };
    let header = id.columns.join(",");
    match lines.first() {
        // wearwork writes the header first (atomically): an empty file is damage, never
        // an empty run
        None if text.is_empty() => {
            return Err(bad(
                1,
                format!(
                    "the file is empty (no header, no sample; a samples.csv that wearwork writes starts with its header `{header}`)"
                ),
            ));
        }
        None => return Ok(Vec::new()),
        Some(h) if *h != header => {
            return Err(bad(1, format!("the header is `{h}`, expected `{header}`")));
        }
        _ => {}
    }
    let mut seen = std::collections::HashMap::new();
    let mut rows = Vec::new();
    let shift = super::runs::extra(id);
    for (k, line) in lines.iter().enumerate().skip(1) {
        // a case of several realisations per set: its run cells checked and taken off
        let e = match super::runs::strip(line, id) {
            Ok(bare) => Row::parse_line(&bare, layout)
                .map(|mut r| {
                    r.line = line.to_string();
                    r
                })
                .map_err(|mut e| {
                    e.field = e.field.map(|f| if f == 0 { 0 } else { f + shift });
                    e
                }),
            Err((f, what)) => Err(LineError {
                field: Some(f),
                what,
            }),
        };
        let r = e.map_err(|e| StoreError::Corrupt {
            path: path.display().to_string(),
            line: k + 1,
            column: e.column(line),
            what: match e.field.and_then(|f| id.columns.get(f)) {
                Some(name) => format!("{} (column `{name}`)", e.what),
                None => e.what.clone(),
            },
        })?;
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

#[cfg(test)]
mod tests {
    use super::super::units::variable_column;
    use super::*;

    fn outputs() -> Outputs {
        Outputs {
            wbar_w: 0.123_456_789_012_345_67,
            contact_fraction: 0.3,
            impacts_per_second: 120.5,
            impacts_per_cycle: 7.6,
            fn_mean_n: 32.1,
            fn_rms_n: 39.3,
            fn_max_n: 95.5,
            fn_mean_all_n: 5.6,
            impact_duration_s: 1.2e-3,
            stick_fraction: 0.25,
            sliding_speed_m_s: 0.028,
            impact_speed_m_s: 0.053,
            orbit_turns_per_cycle: -1.004,
            regime: Regime::ImpactSliding,
            wbar_batch_se_rel: 0.0125,
            others: Vec::new(),
        }
    }

    /// A rig row is built in display units (W̄ in mW, lengths and e in mm, the others as
    /// given) and its line parses back to the same numbers, bit for bit: a resumed or
    /// merged run analyses what a fresh one does.
    #[test]
    fn a_row_is_written_in_display_units_and_reads_back_exactly() {
        let cols: Vec<_> = ["f", "beta", "mu", "x", "g", "drive.r"]
            .iter()
            .map(|n| variable_column(n, false))
            .collect();
        let si = [15.9, 45.0, 0.2, -3.1e-5, 0.925e-3, 0.0197];
        let o = outputs();
        let r = Row::ok(7, &cols, &si, 3.3e-5, &o);
        assert_eq!(
            r.inputs,
            vec![15.9, 45.0, 0.2, -3.1e-5 * 1e3, 0.925e-3 * 1e3, 19.7]
        );
        assert_eq!(r.e, Some(3.3e-5 * 1e3));
        assert_eq!(r.response, o.wbar_w * 1e3);
        assert_eq!(r.outputs[0], r.response);
        assert_eq!(r.outputs[8], o.impact_duration_s);
        let back = Row::parse(
            &r.line,
            Layout {
                n_inputs: 6,
                rig: true,
                supports: 0,
                se: true,
            },
        )
        .unwrap();
        assert_eq!(back, r);
        for (a, b) in back
            .inputs
            .iter()
            .chain(&back.outputs)
            .zip(r.inputs.iter().chain(&r.outputs))
        {
            assert_eq!(a.to_bits(), b.to_bits());
        }
        // a failed sample: its inputs converted too, every other field empty
        let f = Row::failed(8, &cols, &si, (true, 0), "diverged".into());
        assert_eq!(f.inputs, r.inputs);
        let back = Row::parse(
            &f.line,
            Layout {
                n_inputs: 6,
                rig: true,
                supports: 0,
                se: true,
            },
        )
        .unwrap();
        assert_eq!(
            (back.inputs, back.error),
            (r.inputs.clone(), "diverged".to_string())
        );
        assert_eq!(
            f.line.split(',').count(),
            Layout {
                n_inputs: 6,
                rig: true,
                supports: 0,
                se: true,
            }
            .fields()
        );
    }

    /// An analytic model's row is the index, its inputs, y and the error: no rig columns.
    #[test]
    fn an_analytic_row_has_no_rig_columns() {
        let r = Row::analytic(3, vec![0.5, -1.25], 2.5);
        assert_eq!(r.line, "3,0.5,-1.25,2.5,");
        let layout = Layout {
            n_inputs: 2,
            rig: false,
            supports: 0,
            se: false,
        };
        assert_eq!(Row::parse(&r.line, layout).unwrap(), r);
        let f = Row::failed(
            4,
            &[variable_column("x1", true), variable_column("x2", true)],
            &[0.5, 1.0],
            (false, 0),
            String::new(),
        );
        assert_eq!(f.line, "4,0.5,1,,\"failed\"");
        assert!(
            Row::parse("4,0.5,1,2,\"failed\"", layout).is_err(),
            "a failed row with y"
        );
        assert!(
            Row::parse("4,0.5,1,2,x,", layout).is_err(),
            "too many fields"
        );
    }

    /// Outputs at two supports besides the wear specimen.
    fn three_supports() -> Outputs {
        use crate::dynamics::stats::SupportOutputs;
        let mut o = outputs();
        let mut guide = outputs();
        guide.wbar_w = 0.002_5;
        guide.contact_fraction = 0.75;
        guide.impacts_per_cycle = 2.0;
        guide.regime = Regime::Rubbing;
        let mut far = outputs();
        far.wbar_w = 0.0;
        far.contact_fraction = 0.0;
        far.impacts_per_cycle = 0.0;
        far.regime = Regime::NoContact;
        o.others = vec![
            SupportOutputs {
                name: "guide".into(),
                outputs: guide,
            },
            SupportOutputs {
                name: "far".into(),
                outputs: far,
            },
        ];
        o
    }

    /// A one-support rig's row is today's text, field for field (the historical
    /// samples.csv, byte for byte, with the standard error `wbar_se_pct` before the
    /// regime since issue 32): no per-support cells.
    #[test]
    fn a_one_support_row_is_the_historical_line() {
        let cols = vec![variable_column("g", false)];
        let r = Row::ok(3, &cols, &[0.925e-3], 3.3e-5, &outputs());
        assert_eq!(
            r.line,
            "3,0.925,0.033,123.45678901234567,0.3,120.5,7.6,32.1,39.3,95.5,5.6,0.0012,0.25,0.028,0.053,-1.004,1.25,impact_sliding,"
        );
        assert!(r.supports.is_empty());
    }

    /// Every support's W̄ (mW), contact fraction, impacts per cycle and regime follow the
    /// regime column, the wear specimen first; the line reads back to the same cells, the
    /// layout found from the header's names; a failed row leaves them empty.
    #[test]
    fn each_supports_cells_are_written_and_read_back() {
        let cols = vec![variable_column("g", false)];
        let o = three_supports();
        let r = Row::ok(5, &cols, &[0.925e-3], 3.3e-5, &o);
        assert!(r.error.is_empty(), "{}", r.error);
        assert!(
            r.line.ends_with(
                ",impact_sliding,123.45678901234567,0.3,7.6,impact_sliding,2.5,0.75,2,rubbing,0,0,0,no_contact,"
            ),
            "{}",
            r.line
        );
        let mut header = vec!["index".to_string(), "g_mm".into(), E_COLUMN.into()];
        header.extend(OUTPUTS.iter().map(|s| s.to_string()));
        header.push(SE_COLUMN.0.into());
        header.push("regime".into());
        for n in ["support", "guide", "far"] {
            header.extend(super::super::supports::columns_of(n));
        }
        header.push("error".into());
        let layout = Layout {
            n_inputs: 1,
            rig: true,
            supports: 3,
            se: true,
        };
        assert_eq!(r.line.split(',').count(), layout.fields());
        assert_eq!(header.len(), layout.fields());
        let back = Row::parse(&r.line, layout).unwrap();
        assert_eq!(back, r);
        assert_eq!(back.supports[1].regime, Regime::Rubbing);
        assert_eq!(back.supports[1].wbar_mw, 2.5);
        // a failed sample: every cell empty, and it reads back
        let f = Row::failed(6, &cols, &[0.925e-3], (true, 3), "diverged".into());
        assert_eq!(f.line.split(',').count(), layout.fields());
        assert_eq!(Row::parse(&f.line, layout).unwrap().error, "diverged");
        // a cell out of its range is damage, named at its field
        let bad = r.line.replace(",0.75,2,rubbing,", ",1.5,2,rubbing,");
        let e = Row::parse_line(&bad, layout).unwrap_err();
        assert!(e.what.contains("contact_fraction `1.5`"), "{}", e.what);
        assert_eq!(header[e.field.unwrap()], "contact_fraction_guide");
        let bad = r.line.replace(",2,rubbing,", ",2,whirling,");
        let e = Row::parse_line(&bad, layout).unwrap_err();
        assert_eq!(header[e.field.unwrap()], "regime_guide");
        let bad = r.line.replace(",2.5,0.75,", ",-2.5,0.75,");
        let e = Row::parse_line(&bad, layout).unwrap_err();
        assert_eq!(header[e.field.unwrap()], "wbar_mw_guide");
        // a saved file (resume, merge, open) reads back through its identity's header
        let id = CaseIdentity {
            format: super::super::FORMAT,
            study: "s".into(),
            study_sha256: "0".into(),
            case: "c".into(),
            design: crate::sampling::Design::Mc,
            seed: 0,
            samples: 10,
            overrides: vec![],
            columns: header,
            variables: vec!["g".into()],
            names: Vec::new(),
            inputs: Vec::new(),
            shard: None,
            analysis: Default::default(),
            model: super::super::ModelKind::Rig,
            realisations: 1,
        };
        assert_eq!(Layout::of(&id), Ok(layout));
        let text = String::from_utf8(csv_bytes(&id, &[f.clone(), r.clone()])).unwrap();
        let rows = parse_rows(&text, &id, Path::new("samples.csv")).unwrap();
        assert_eq!(rows[0], r);
        assert_eq!(
            (rows[1].line.as_str(), rows[1].supports.len()),
            (f.line.as_str(), 0)
        );
        assert_eq!(csv_bytes(&id, &rows), text.as_bytes());
    }

    /// A support's output out of its range fails the sample, naming the support.
    #[test]
    fn a_support_output_out_of_range_fails_the_sample() {
        let cols = vec![variable_column("g", false)];
        let mut o = three_supports();
        o.others[1].outputs.contact_fraction = 1.25;
        let r = Row::ok(5, &cols, &[0.925e-3], 3.3e-5, &o);
        assert!(r.error.contains("support `far`"), "{}", r.error);
        assert!(r.error.contains("contact_fraction"), "{}", r.error);
        // (the error, quoted, holds commas: the line is read as the parser reads it)
        let layout = Layout {
            n_inputs: 1,
            rig: true,
            supports: 3,
            se: true,
        };
        assert_eq!(Row::parse(&r.line, layout).unwrap().error, r.error);
    }

    /// A samples.csv written before the standard error's column (no `wbar_se_pct` in its
    /// header) still reads: its layout from its header, its rows' outputs as they were,
    /// their standard error None; a row of today's layout has it.
    #[test]
    fn a_file_without_the_standard_error_still_reads() {
        let cols = vec![variable_column("g", false)];
        let o = outputs();
        let r = Row::ok(4, &cols, &[0.925e-3], 3.3e-5, &o);
        let se = r.wbar_se_pct.unwrap();
        assert_eq!(se, 0.0125 * 100.0);
        let mut header = vec!["index".to_string(), "g_mm".into(), E_COLUMN.into()];
        header.extend(OUTPUTS.iter().map(|s| s.to_string()));
        header.push("regime".into());
        header.push("error".into());
        let old_line = r
            .line
            .replace(&format!(",{se},impact_sliding,"), ",impact_sliding,");
        assert_ne!(old_line, r.line);
        let id = CaseIdentity {
            format: super::super::FORMAT,
            study: "s".into(),
            study_sha256: "0".into(),
            case: "c".into(),
            design: crate::sampling::Design::Mc,
            seed: 0,
            samples: 10,
            realisations: 1,
            overrides: vec![],
            columns: header.clone(),
            variables: vec!["g".into()],
            names: Vec::new(),
            inputs: Vec::new(),
            shard: None,
            analysis: Default::default(),
            model: super::super::ModelKind::Rig,
        };
        let layout = Layout::of(&id).unwrap();
        assert_eq!((layout.n_inputs, layout.se), (1, false));
        let text = format!("{}\n{old_line}\n", header.join(","));
        let rows = parse_rows(&text, &id, Path::new("samples.csv")).unwrap();
        assert_eq!(
            (rows[0].outputs.clone(), rows[0].wbar_se_pct),
            (r.outputs.clone(), None)
        );
        assert_eq!(rows[0].regime, Some(Regime::ImpactSliding));
        // today's header: the column read back
        let mut now = header;
        now.insert(now.len() - 2, SE_COLUMN.0.into());
        let id = CaseIdentity { columns: now, ..id };
        assert!(Layout::of(&id).unwrap().se);
        let text = String::from_utf8(csv_bytes(&id, std::slice::from_ref(&r))).unwrap();
        let rows = parse_rows(&text, &id, Path::new("samples.csv")).unwrap();
        assert_eq!(rows[0], r);
    }
}
