//! What every part of a calibration shares: its options, one variant run into its own
//! run folder, and the small helpers of names and shown values.

use crate::analysis::expect::show;
use crate::runner::calibration::Variant;
use crate::runner::store::StoreError;
use crate::runner::{RunError, RunOptions, RunResult, Shard};
use crate::study::LoadedStudy;
use crate::study::schema::Scalar;
use std::path::PathBuf;

/// Which parts of a calibration run (`calibrate --only`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    /// The one-at-a-time variants (`calibration.unknowns`): the sensitivity view.
    Oat,
    /// The joint design (`calibration.joint`).
    Joint,
}

/// Options of a calibration.
pub struct CalibrateOptions {
    /// Calibration folder; each variant is a run folder `OUT/<variant>/`.
    pub out: PathBuf,
    /// Worker threads (default: all cores).
    pub threads: Option<usize>,
    /// Samples per case and variant (default: `calibration.samples`).
    pub samples: Option<u64>,
    /// Progress on stderr.
    pub progress: bool,
    /// Only one part (default: both).
    pub only: Option<Part>,
    /// Compute only this shard of the joint points (and write nothing else).
    pub shard: Option<Shard>,
    /// The Ctrl-C flag, for the runs (see [`crate::runner::RunOptions::interrupt`]).
    pub interrupt: Option<&'static std::sync::atomic::AtomicBool>,
}

impl CalibrateOptions {
    /// Options with defaults: `OUT`, all cores, the study's samples, quiet, both parts.
    pub fn new(out: PathBuf) -> CalibrateOptions {
        CalibrateOptions {
            out,
            threads: None,
            samples: None,
            progress: false,
            only: None,
            shard: None,
            interrupt: None,
        }
    }
}

/// What the caller does with each finished variant run (the app renders and saves its
/// report); its error is the calibration's.
pub type SaveRun<'a, E> = &'a dyn Fn(&RunResult) -> Result<(), E>;

/// A variant's folder name: `path=value` with every other character than ASCII letters,
/// digits, `-` and `.` as `_`.
pub fn slug(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '.' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// `v` as pretty JSON with a trailing newline (calibration.json, point.json).
pub fn json_text<T: serde::Serialize + ?Sized>(what: &str, v: &T) -> Result<String, RunError> {
    let mut j = serde_json::to_string_pretty(v).map_err(|source| StoreError::Json {
        what: what.to_string(),
        source,
    })?;
    j.push('\n');
    Ok(j)
}

/// `v` as a JSON value (to read the study's values by path).
pub fn json_value<T: serde::Serialize + ?Sized>(
    what: &str,
    v: &T,
) -> Result<serde_json::Value, RunError> {
    serde_json::to_value(v).map_err(|source| {
        StoreError::Json {
            what: what.to_string(),
            source,
        }
        .into()
    })
}

/// A calibration value as JSON.
pub fn scalar_json(v: &Scalar) -> Result<serde_json::Value, RunError> {
    json_value("a calibration value", v)
}

/// A value as the page shows it: a number times `scale` (the display unit), text as is.
pub fn shown(v: &serde_json::Value, scale: f64) -> String {
    match v {
        serde_json::Value::Number(n) => n
            .as_f64()
            .map(|x| show(x * scale))
            .unwrap_or_else(|| n.to_string()),
        serde_json::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// Run one variant of the study (`sets` applied) into `OUT/<dir>/`, resuming what is
/// there, and hand the run to `save`.
pub fn run_variant<E: From<RunError>>(
    study: &LoadedStudy,
    opts: &CalibrateOptions,
    save: SaveRun<'_, E>,
    samples: u64,
    dir: &str,
    sets: Vec<(String, Scalar)>,
) -> Result<Variant, E> {
    let out = opts.out.join(dir);
    let resume = out.join("summary.json").exists()
        || std::fs::read_dir(&out).is_ok_and(|mut d| d.next().is_some());
    let set_args: Vec<String> = sets.iter().map(|(p, v)| format!("{p}={v}")).collect();
    let ro = RunOptions {
        samples: Some(samples),
        threads: opts.threads,
        out: Some(out.clone()),
        resume,
        progress: opts.progress,
        interrupt: opts.interrupt,
        ..Default::default()
    };
    let valid = study
        .validate(&crate::study::Overrides::new(sets, set_args.clone()))
        .map_err(RunError::from)?;
    let report = crate::runner::run(&valid, &ro).map_err(|e| match e {
        RunError::Options(m) => RunError::Options(format!(
            "calibration variant `{dir}` ({}): {m}",
            if set_args.is_empty() {
                "the study as written".to_string()
            } else {
                set_args.join(" ")
            }
        )),
        other => other,
    })?;
    save(&report)?;
    let scorecard = report.summary.expectations.clone().unwrap_or_default();
    Ok(Variant {
        dir: dir.to_string(),
        set: set_args.join(" "),
        scorecard,
    })
}
