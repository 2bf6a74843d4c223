//! The study runner: every sample of every case, in parallel, saved as it finishes,
//! resumable, shardable, and byte-identical whatever the thread count or shard split.
//!
//! Layout of an output folder:
//! ```text
//! DIR/summary.json            per case: counts and W̄ statistics (deterministic)
//! DIR/provenance.json         threads, wall time, versions, date (not deterministic)
//! DIR/<case>/run.json         what these samples are: study hash, design, seed, count, shard
//! DIR/<case>/samples.csv      one row per sample, sorted by index once the case is done
//! ```
//! While a case runs, `samples.csv` is its journal: rows are appended and flushed in
//! completion order, so an interrupted run keeps every finished sample. At the end of the
//! case the file is rewritten sorted by index (temporary file, then rename). A row is a
//! pure function of (study, overrides, design, seed, index), so the sorted file does not
//! depend on threads, shards or interruptions.
//!
//! Faults: every case's saved rows are read and checked (line by line, against the design)
//! before the first sample is computed. A write that fails (disk full, no permission)
//! stops the run at once with exit code 1, naming the file and the OS error; files are
//! replaced atomically, so the ones written before keep their content, and the journal
//! keeps every row appended before the failure (a row cut short is dropped and computed
//! again by `--resume`). The fault tests reach these points through [`hooks`].

pub mod csv;
pub mod hooks;
pub mod merge;

use crate::dynamics;
use crate::sampling::Plan;
use crate::study::schema::Scalar;
use crate::study::{LoadedStudy, ResolvedCase, StudyError};
use csv::{CaseFile, Row};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::fs;
use std::path::{Path, PathBuf};
use std::sync::mpsc;

/// Why a run could not go on.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Study(#[from] StudyError),
    /// Bad command-line values or mismatched saved work (exit code 2).
    #[error("{0}")]
    Input(String),
    #[error("{what} {path}: {source}")]
    Io {
        what: &'static str,
        path: String,
        #[source]
        source: std::io::Error,
    },
}

impl RunError {
    pub fn exit_code(&self) -> i32 {
        match self {
            RunError::Study(e) => e.exit_code(),
            RunError::Input(_) => 2,
            RunError::Io { .. } => 1,
        }
    }
}

pub(crate) fn io(what: &'static str, path: &Path) -> impl FnOnce(std::io::Error) -> RunError {
    let path = path.display().to_string();
    move |source| RunError::Io { what, path, source }
}

/// Write a file atomically: a temporary file in the same folder, flushed, then renamed.
/// On failure (disk full, no permission) the temporary file is removed and `path` keeps
/// its previous content, if it had any.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), RunError> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    write_atomic_with(path, bytes, |f, b| hooks::write_file(&name, f, b))
}

/// [`write_atomic`] with the function that writes the bytes into the temporary file (the
/// seam of the fault tests: a writer that fails like a full disk).
pub fn write_atomic_with(
    path: &Path,
    bytes: &[u8],
    write: impl FnOnce(&mut fs::File, &[u8]) -> std::io::Result<()>,
) -> Result<(), RunError> {
    let tmp = path.with_extension(format!(
        "{}.tmp",
        path.extension().and_then(|e| e.to_str()).unwrap_or("")
    ));
    let mut f = fs::File::create(&tmp).map_err(io("cannot create", &tmp))?;
    let written = write(&mut f, bytes).and_then(|()| f.sync_all());
    drop(f);
    if let Err(e) = written {
        let _ = fs::remove_file(&tmp);
        return Err(io("cannot write", path)(e));
    }
    fs::rename(&tmp, path).map_err(|e| {
        let _ = fs::remove_file(&tmp);
        io("cannot rename into place", path)(e)
    })
}

/// A shard: this run does the indices i with i % count == index.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    pub index: u64,
    pub count: u64,
}

impl Shard {
    /// `I/N` with 0 ≤ I < N.
    pub fn parse(s: &str) -> Result<Shard, String> {
        let (i, n) = s.split_once('/').ok_or_else(|| {
            format!("--shard {s}: expected I/N, e.g. 0/4 (shard I of N, counted from 0)")
        })?;
        let index: u64 = i
            .trim()
            .parse()
            .map_err(|_| format!("--shard {s}: `{i}` is not a number"))?;
        let count: u64 = n
            .trim()
            .parse()
            .map_err(|_| format!("--shard {s}: `{n}` is not a number"))?;
        if count == 0 {
            return Err(format!("--shard {s}: the shard count N must be at least 1"));
        }
        if index >= count {
            return Err(format!(
                "--shard {s}: the shard index must be from 0 to N-1 (here 0 to {})",
                count - 1
            ));
        }
        Ok(Shard { index, count })
    }

    pub fn contains(&self, i: u64) -> bool {
        i % self.count == self.index
    }
}

/// What a case's saved samples are (DIR/<case>/run.json).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseIdentity {
    pub study: String,
    pub study_sha256: String,
    pub case: String,
    pub design: String,
    pub seed: u64,
    pub samples: u64,
    /// Command-line overrides, `NAME=VALUE`, in the order given.
    pub overrides: Vec<String>,
    /// The CSV header.
    pub columns: Vec<String>,
    pub shard: Option<Shard>,
    /// The study's analysis settings (so that `merge` analyses as the run would).
    pub analysis: crate::analysis::AnalysisSettings,
    /// `rig`, or the analytic test model (`ishigami`, `sobol_g`).
    pub model: String,
}

impl CaseIdentity {
    /// The first field that differs from `other` (shard excluded), for messages.
    pub fn mismatch(&self, other: &CaseIdentity) -> Option<String> {
        self.mismatch_labelled(other, "here", "there")
    }

    /// [`mismatch`](Self::mismatch) with the words that name `self` and `other` in the
    /// message, e.g. "in this run" and "in the saved samples".
    pub fn mismatch_labelled(
        &self,
        other: &CaseIdentity,
        this: &str,
        that: &str,
    ) -> Option<String> {
        let pairs = [
            ("study", self.study.clone(), other.study.clone()),
            (
                "study SHA-256",
                self.study_sha256.clone(),
                other.study_sha256.clone(),
            ),
            ("case", self.case.clone(), other.case.clone()),
            ("design", self.design.clone(), other.design.clone()),
            ("seed", self.seed.to_string(), other.seed.to_string()),
            (
                "sample count",
                self.samples.to_string(),
                other.samples.to_string(),
            ),
            (
                "--set overrides",
                self.overrides.join(" "),
                other.overrides.join(" "),
            ),
            ("columns", self.columns.join(","), other.columns.join(",")),
            ("model", self.model.clone(), other.model.clone()),
            (
                "analysis settings",
                serde_json::to_string(&self.analysis).unwrap_or_default(),
                serde_json::to_string(&other.analysis).unwrap_or_default(),
            ),
        ];
        pairs
            .into_iter()
            .find(|(_, a, b)| a != b)
            .map(|(what, a, b)| format!("{what} differs (`{a}` {this}, `{b}` {that})"))
    }
}

/// Most samples per case from `--samples`: the limit on `sampling.samples` in a study.
pub use crate::study::MAX_SAMPLES;

/// Options of `wearwork run`.
#[derive(Debug, Clone)]
pub struct RunOptions {
    pub case: Option<String>,
    pub samples: Option<u64>,
    pub threads: Option<usize>,
    pub out: Option<PathBuf>,
    pub sets: Vec<(String, Scalar)>,
    /// The `--set` arguments as typed (recorded in run.json).
    pub set_args: Vec<String>,
    pub resume: bool,
    pub shard: Option<Shard>,
    pub progress: bool,
}

/// Per-case result of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseSummary {
    pub name: String,
    pub design: String,
    pub seed: u64,
    pub samples: u64,
    /// Samples in this folder (all of them, or a shard's share).
    pub done: u64,
    pub failed: u64,
    pub wbar_mw: Option<WbarStats>,
    /// Fraction of (successful) samples per motion regime.
    pub regimes: std::collections::BTreeMap<String, f64>,
    /// The statistics of the case ([`crate::analysis::CaseAnalysis`]: verdict, reasons,
    /// modes, sensitivity, convergence, …), for a whole run (not a single shard).
    #[serde(flatten)]
    pub analysis: serde_json::Map<String, serde_json::Value>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WbarStats {
    pub min: f64,
    pub median: f64,
    pub mean: f64,
    pub max: f64,
}

/// DIR/summary.json.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    pub study: String,
    pub study_sha256: String,
    pub design: String,
    pub seed: u64,
    pub overrides: Vec<String>,
    pub shard: Option<Shard>,
    pub cases: Vec<CaseSummary>,
    /// The study's expectations measured on this run (studies with an `expect:` block).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub expectations: Option<crate::analysis::expect::Scorecard>,
}

/// One case's analysed data, kept for the scorecard.
pub struct Analysed {
    pub name: String,
    pub settings: crate::analysis::AnalysisSettings,
    pub samples: crate::analysis::Samples,
    pub analysis: crate::analysis::CaseAnalysis,
}

/// The test-planning figures of each analysed case, added to its summary: the measured
/// result against the predicted W̄ (`measured`) and the wear forecast (`wear_forecast`,
/// without the per-sample volumes).
pub fn add_planning(
    study: &crate::study::schema::Study,
    analysed: &[Analysed],
    cases: &mut [CaseSummary],
) {
    use crate::study::planning;
    for a in analysed {
        let Some(cs) = cases.iter_mut().find(|c| c.name == a.name) else {
            continue;
        };
        let Some(case) = study.cases.iter().find(|c| c.name == a.name) else {
            continue;
        };
        if let Some(m) = &case.measured
            && let Some(pos) = planning::measured_position(m, &a.samples.response)
            && let Ok(v) = serde_json::to_value(pos)
        {
            cs.analysis.insert("measured".into(), v);
        }
        if let Some(w) = &study.wear {
            let wbar_w: Vec<f64> = a.samples.response.iter().map(|x| x * 1e-3).collect();
            let mut f = planning::wear_forecast(w, &wbar_w, &a.samples.index, a.settings.seed);
            f.volumes_mm3.clear();
            if let Ok(v) = serde_json::to_value(f) {
                cs.analysis.insert("wear_forecast".into(), v);
            }
        }
    }
}

/// The scorecard of a study's expectations on analysed cases (None without expectations).
pub fn scorecard(
    expect: &[crate::study::expect::Expectation],
    analysed: &[Analysed],
) -> Option<crate::analysis::expect::Scorecard> {
    if expect.is_empty() {
        return None;
    }
    let data: Vec<crate::analysis::expect::CaseData> = analysed
        .iter()
        .map(|a| crate::analysis::expect::CaseData {
            name: &a.name,
            samples: &a.samples,
            analysis: &a.analysis,
            settings: &a.settings,
        })
        .collect();
    Some(crate::analysis::expect::evaluate(expect, &data))
}

/// SHA-256 of the study's exact bytes, hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    let d = Sha256::digest(bytes);
    d.iter().map(|b| format!("{b:02x}")).collect()
}

/// The default output folder: `reports/<study name>/` (a shard: `…/shard-I-of-N/`).
pub fn default_out(study: &LoadedStudy, shard: Option<Shard>) -> PathBuf {
    let base = PathBuf::from("reports").join(&study.study.name);
    match shard {
        Some(s) => base.join(format!("shard-{}-of-{}", s.index, s.count)),
        None => base,
    }
}

/// Summary statistics of the rows of one case (index order).
pub fn case_summary(id: &CaseIdentity, rows: &[Row]) -> CaseSummary {
    case_summary_analysed(id, rows).0
}

/// [`case_summary`], and the analysed data of a whole (not shard) run for the scorecard.
pub fn case_summary_analysed(id: &CaseIdentity, rows: &[Row]) -> (CaseSummary, Option<Analysed>) {
    let ok: Vec<&Row> = rows.iter().filter(|r| r.error.is_empty()).collect();
    // W̄ statistics in mW (none for an analytic test model, whose response is not a W̄)
    let mut w: Vec<f64> = ok.iter().map(|r| r.wbar_w * 1e3).collect();
    let wbar_mw = if w.is_empty() || id.model != "rig" {
        None
    } else {
        let mean = w.iter().sum::<f64>() / w.len() as f64;
        w.sort_by(f64::total_cmp);
        let n = w.len();
        let median = if n % 2 == 1 {
            w[n / 2]
        } else {
            0.5 * (w[n / 2 - 1] + w[n / 2])
        };
        Some(WbarStats {
            min: w[0],
            median,
            mean,
            max: w[n - 1],
        })
    };
    let regimes = crate::analysis::REGIMES
        .iter()
        .map(|name| {
            let k = ok.iter().filter(|r| r.regime == *name).count();
            (
                name.to_string(),
                if ok.is_empty() {
                    0.0
                } else {
                    k as f64 / ok.len() as f64
                },
            )
        })
        .collect();
    let mut analysis = serde_json::Map::new();
    let mut analysed = None;
    if id.shard.is_none() && !ok.is_empty() {
        let (samples, saltelli) = analysis_input(id, rows);
        let a = crate::analysis::analyse(&id.analysis, &samples, saltelli.as_ref());
        if let Ok(serde_json::Value::Object(m)) = serde_json::to_value(&a) {
            // `regimes` is already a field of the summary
            analysis = m.into_iter().filter(|(k, _)| k != "regimes").collect();
        }
        analysed = Some(Analysed {
            name: id.case.clone(),
            settings: id.analysis.clone(),
            samples,
            analysis: a,
        });
    }
    let summary = CaseSummary {
        name: id.case.clone(),
        design: id.design.clone(),
        seed: id.seed,
        samples: id.samples,
        done: rows.len() as u64,
        failed: (rows.len() - ok.len()) as u64,
        wbar_mw,
        regimes,
        analysis,
    };
    (summary, analysed)
}

/// What the analysis reads from a case's rows (index order): the successful samples, and
/// for a Saltelli design the A, B and AB_i responses (the pdf uses the A and B rows, which
/// are independent draws of the inputs; AB_i rows mix them).
pub fn analysis_input(
    id: &CaseIdentity,
    rows: &[Row],
) -> (
    crate::analysis::Samples,
    Option<crate::analysis::SaltelliRuns>,
) {
    let n_inputs = id.columns.len() - 3 - csv::OUTPUTS.len() - 1;
    let names: Vec<String> = id.columns[1..=n_inputs].to_vec();
    let width = n_inputs as u64 + 2;
    let saltelli = id.design == "saltelli";
    // W̄ in mW for the rig; an analytic model's value as it is
    let (scale, regimes) = if id.model == "rig" {
        (1e3, Some(Vec::new()))
    } else {
        (1.0, None)
    };
    let role = |r: &Row| {
        if saltelli {
            (r.index % width) as usize
        } else {
            0
        }
    };
    let mut s = crate::analysis::Samples {
        names,
        inputs: vec![Vec::new(); n_inputs],
        e: regimes.as_ref().map(|_| Vec::new()),
        regimes,
        ..Default::default()
    };
    for r in rows.iter().filter(|r| r.error.is_empty() && role(r) <= 1) {
        s.index.push(r.index);
        for (c, x) in s.inputs.iter_mut().zip(&r.inputs) {
            c.push(*x);
        }
        if let Some(e) = s.e.as_mut() {
            e.push(r.e);
        }
        if let Some(g) = s.regimes.as_mut() {
            g.push(r.regime.clone());
        }
        s.response.push(r.wbar_w * scale);
    }
    let runs = saltelli.then(|| {
        let base = (id.samples / width) as usize;
        let mut ya = vec![f64::NAN; base];
        let mut yb = vec![f64::NAN; base];
        let mut yab = vec![vec![f64::NAN; base]; n_inputs];
        for r in rows.iter().filter(|r| r.error.is_empty()) {
            let (k, j) = ((r.index / width) as usize, (r.index % width) as usize);
            let y = r.wbar_w * scale;
            match j {
                0 => ya[k] = y,
                1 => yb[k] = y,
                _ => yab[j - 2][k] = y,
            }
        }
        crate::analysis::SaltelliRuns { ya, yb, yab }
    });
    (s, runs)
}

/// summary.json bytes (pretty JSON, trailing newline).
pub fn summary_json(s: &Summary) -> Vec<u8> {
    let mut v = serde_json::to_vec_pretty(s).unwrap_or_default();
    v.push(b'\n');
    v
}

/// Everything `run` did.
pub struct RunReport {
    pub out: PathBuf,
    pub summary: Summary,
    /// Samples computed in this invocation (resume: only the missing ones).
    pub computed: u64,
    pub threads: usize,
    pub wall_s: f64,
}

/// A case prepared for running: resolved parameters, design and identity.
pub struct PreparedCase {
    pub rc: ResolvedCase,
    pub plan: Plan,
    pub id: CaseIdentity,
}

/// Resolve, validate and plan every case to run (nothing is simulated or written).
pub fn prepare(study: &LoadedStudy, opts: &RunOptions) -> Result<Vec<PreparedCase>, RunError> {
    study.validate()?;
    // checked before planning (a plan of 0 or 10^11 samples fails or exhausts memory)
    match opts.samples {
        Some(0) => {
            return Err(RunError::Input(
                "--samples 0: at least one sample is needed".into(),
            ));
        }
        Some(n) if n > MAX_SAMPLES => {
            return Err(RunError::Input(format!(
                "--samples {n}: at most {MAX_SAMPLES} samples per case"
            )));
        }
        _ => {}
    }
    let names: Vec<String> = match &opts.case {
        Some(c) => vec![c.clone()],
        None => study.study.cases.iter().map(|c| c.name.clone()).collect(),
    };
    let sha = sha256_hex(study.text.as_bytes());
    let mut out = Vec::new();
    for name in names {
        let rc = study.case(&name, &opts.sets)?;
        let sampling = &rc.study.sampling;
        let n = opts.samples.unwrap_or(sampling.samples);
        let plan = Plan::new(sampling.design, sampling.seed, rc.vars.len(), n)
            .map_err(|m| RunError::Input(format!("case `{name}`: {m}")))?;
        let id = CaseIdentity {
            study: study.study.name.clone(),
            study_sha256: sha.clone(),
            case: name.clone(),
            design: sampling.design.as_str().to_string(),
            seed: sampling.seed,
            samples: plan.samples(),
            overrides: opts.set_args.clone(),
            columns: csv::columns(&rc),
            shard: opts.shard,
            analysis: rc.study.analysis.clone(),
            model: match rc.study.model {
                crate::study::schema::Model::Rig => "rig",
                crate::study::schema::Model::Ishigami(_) => "ishigami",
                crate::study::schema::Model::SobolG(_) => "sobol_g",
            }
            .to_string(),
        };
        out.push(PreparedCase { rc, plan, id });
    }
    Ok(out)
}

/// The values of the random variables of sample `index` (each in its own unit).
pub fn sample_values(pc: &PreparedCase, index: u64) -> Vec<f64> {
    let mut u = vec![0.0; pc.rc.vars.len()];
    pc.plan.point(index, &mut u);
    pc.rc
        .vars
        .iter()
        .zip(&u)
        .map(|(v, &x)| v.dist.quantile(x))
        .collect()
}

/// Simulate one sample: its row of the CSV (a pure function of the case and the index).
pub fn sample_row(pc: &PreparedCase, index: u64) -> Row {
    sample_rows(pc, &[index])
        .pop()
        .unwrap_or_else(|| unreachable!("one index in, one row out"))
}

/// The rows of several samples, in the order of `indices`; the rig's samples are
/// simulated side by side ([`dynamics::simulate_batch`]), each row identical to the one
/// [`sample_row`] gives alone.
pub fn sample_rows(pc: &PreparedCase, indices: &[u64]) -> Vec<Row> {
    enum Todo {
        Done(Row),
        Sim(u64, Vec<f64>, dynamics::Params),
    }
    let todo: Vec<Todo> = indices
        .iter()
        .map(|&index| {
            let values = sample_values(pc, index);
            if let Some(y) = pc.rc.study.model.evaluate(&values) {
                return Todo::Done(Row::analytic(index, values, y));
            }
            match pc.rc.params(&values) {
                Ok(p) => Todo::Sim(index, values, p),
                Err(msg) => Todo::Done(Row::failed(index, values, msg)),
            }
        })
        .collect();
    let params: Vec<&dynamics::Params> = todo
        .iter()
        .filter_map(|t| match t {
            Todo::Sim(_, _, p) => Some(p),
            Todo::Done(_) => None,
        })
        .collect();
    let mut runs = dynamics::simulate_batch(&params).into_iter();
    todo.into_iter()
        .map(|t| match t {
            Todo::Done(row) => row,
            Todo::Sim(index, values, p) => match runs.next() {
                Some(Ok(r)) => Row::ok(index, values, p.contact.x0.hypot(p.contact.y0), &r.outputs),
                Some(Err(err)) => Row::failed(index, values, err.to_string()),
                None => unreachable!("one run per simulated sample"),
            },
        })
        .collect()
}

/// A case ready to compute: its files, its rows so far (by index), and what is missing.
struct CaseState {
    file: CaseFile,
    /// By index; only the rows that exist (a slot per planned sample would cost a shard of
    /// a 10^7-sample run over a gigabyte before its first sample).
    rows: std::collections::BTreeMap<u64, Row>,
    /// Indices of this run (a shard's share) without a saved row.
    missing: Vec<u64>,
    /// Rows already saved (resume).
    saved: u64,
}

/// The saved rows of a case for `--resume`, checked line by line: each must belong to
/// this run (shard) and hold the inputs the design gives its index (a damaged number or
/// a row from elsewhere is refused with its line, not mixed in).
fn load_saved(pc: &PreparedCase, file: &CaseFile, opts: &RunOptions) -> Result<Vec<Row>, RunError> {
    let mut u = vec![0.0; pc.rc.vars.len()];
    file.load(&pc.id, |r: &Row| {
        if !opts.shard.is_none_or(|s| s.contains(r.index)) {
            let s = opts.shard.unwrap_or(Shard { index: 0, count: 1 });
            return Err(format!(
                "sample {} is not part of this run (shard {}/{})",
                r.index, s.index, s.count
            ));
        }
        pc.plan.point(r.index, &mut u);
        for ((v, &x), (&got, name)) in pc
            .rc
            .vars
            .iter()
            .zip(&u)
            .zip(r.inputs.iter().zip(&pc.id.columns[1..]))
        {
            let want = v.dist.quantile(x);
            if got != want {
                return Err(format!(
                    "sample {}: input `{name}` is {got}, the design gives {want}",
                    r.index
                ));
            }
        }
        Ok(())
    })
}

/// Seconds one sample of a case takes on one thread: a short stretch of its nominal
/// simulation (at most [`PROBE_STEPS`] steps) is timed and scaled to the full length.
fn sample_seconds(pc: &PreparedCase) -> f64 {
    if let Some(s) = hooks::sample_seconds() {
        return s;
    }
    let t0 = std::time::Instant::now();
    if pc.rc.study.model.inputs().is_some() {
        let x = vec![0.5; pc.rc.vars.len()];
        for _ in 0..100 {
            std::hint::black_box(pc.rc.study.model.evaluate(std::hint::black_box(&x)));
        }
        return t0.elapsed().as_secs_f64() / 100.0;
    }
    let mut p = pc.rc.nominal_params();
    let (steps, _) = p.time.steps();
    let probe = steps.clamp(1, PROBE_STEPS);
    p.time.t_end = p.time.dt * probe as f64;
    p.time.t_avg = 0.5 * p.time.t_end;
    let _ = dynamics::simulate(&p, &dynamics::Options::default(), &mut dynamics::NoHistory);
    t0.elapsed().as_secs_f64() * steps as f64 / probe as f64
}

/// Time steps of the probe that estimates a sample's duration.
pub const PROBE_STEPS: usize = 20_000;

/// A run estimated to take longer than this prints its estimated duration first (s).
pub const ANNOUNCE_ABOVE_S: f64 = 60.0;

/// `1 h 05 min`, `3 min 20 s`, `45 s`, `2.5 days`.
pub fn human_duration(s: f64) -> String {
    let s = s.max(0.0);
    if s >= 2.0 * 86400.0 {
        format!("{:.1} days", s / 86400.0)
    } else if s >= 3600.0 {
        let m = (s / 60.0).round() as u64;
        format!("{} h {:02} min", m / 60, m % 60)
    } else if s >= 60.0 {
        let r = s.round() as u64;
        format!("{} min {:02} s", r / 60, r % 60)
    } else {
        format!("{s:.0} s")
    }
}

/// The line printed before a long run, or None for a run of at most a minute.
pub fn duration_notice(per_sample_s: &[(f64, u64)], threads: usize) -> Option<String> {
    let samples: u64 = per_sample_s.iter().map(|(_, n)| n).sum();
    let work: f64 = per_sample_s.iter().map(|(s, n)| s * *n as f64).sum();
    // samples are spread over the threads, but a thread cannot share one sample
    let longest = per_sample_s
        .iter()
        .filter(|(_, n)| *n > 0)
        .map(|(s, _)| *s)
        .fold(0.0, f64::max);
    let total = (work / threads.max(1) as f64).max(longest);
    (total > ANNOUNCE_ABOVE_S).then(|| {
        format!(
            "estimated duration: {} for {samples} samples on {threads} thread{} (about {} per sample); an interrupted run keeps its finished samples (--resume)",
            human_duration(total),
            if threads == 1 { "" } else { "s" },
            match work / samples.max(1) as f64 {
                per if per < 1.0 => format!("{:.1} ms", 1e3 * per),
                per if per < 60.0 => format!("{per:.2} s"),
                per => human_duration(per),
            }
        )
    })
}

/// Run (or resume) the cases into `out`.
pub fn run(study: &LoadedStudy, opts: &RunOptions) -> Result<RunReport, RunError> {
    let t0 = std::time::Instant::now();
    let cases = prepare(study, opts)?;
    let out = opts
        .out
        .clone()
        .unwrap_or_else(|| default_out(study, opts.shard));
    let threads = opts.threads.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    if threads == 0 {
        return Err(RunError::Input(
            "--threads 0: at least one thread is needed".into(),
        ));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| RunError::Input(format!("cannot start {threads} threads: {e}")))?;
    // checked again: the folder may have changed since `prepare` validated the study
    let templates = study.templates_folder()?;

    // refuse to mix with saved work unless resuming (before anything is written)
    for pc in &cases {
        let dir = out.join(&pc.id.case);
        let file = CaseFile::new(&dir);
        if !opts.resume && file.has_unfinished()? {
            return Err(RunError::Input(format!(
                "{} holds an interrupted run of case `{}`; add --resume to complete it, or delete that folder to start again",
                dir.display(),
                pc.id.case
            )));
        }
    }

    fs::create_dir_all(&out).map_err(io("cannot create output folder", &out))?;
    // every case's saved rows (resume) or fresh journal, before any sample is computed:
    // damaged or foreign saved work is refused before the run spends time
    let mut states = Vec::new();
    for pc in &cases {
        let dir = out.join(&pc.id.case);
        fs::create_dir_all(&dir).map_err(io("cannot create output folder", &dir))?;
        let file = CaseFile::new(&dir);
        let mut rows = std::collections::BTreeMap::new();
        if opts.resume {
            for r in load_saved(pc, &file, opts)? {
                rows.insert(r.index, r);
            }
        } else {
            file.start(&pc.id)?;
        }
        let wanted = (0..pc.id.samples).filter(|i| opts.shard.is_none_or(|s| s.contains(*i)));
        let mut saved = 0;
        let mut missing = Vec::new();
        for i in wanted {
            if !rows.contains_key(&i) {
                missing.push(i);
            } else {
                saved += 1;
            }
        }
        states.push(CaseState {
            file,
            rows,
            missing,
            saved,
        });
    }

    // the study as run, verbatim: the report re-renders from it without the original file
    // (written once the saved work is known to be this study's)
    write_atomic(&out.join("study.yaml"), study.text.as_bytes())?;
    // a study's own report template, copied so that `report DIR` finds it
    if let Some(folder) = &templates {
        let src = folder.join("report.html");
        let text = fs::read(&src).map_err(io("cannot read the study's report template", &src))?;
        let dst = out.join("templates");
        fs::create_dir_all(&dst).map_err(io("cannot create", &dst))?;
        write_atomic(&dst.join("report.html"), &text)?;
    }

    // a long run says how long before it starts
    if opts.progress {
        let per_case: Vec<(f64, u64)> = cases
            .iter()
            .zip(&states)
            .filter(|(_, st)| !st.missing.is_empty())
            .map(|(pc, st)| (sample_seconds(pc), st.missing.len() as u64))
            .collect();
        if let Some(line) = duration_notice(&per_case, threads) {
            eprintln!("{line}");
        }
    }

    let total: u64 = states
        .iter()
        .map(|st| st.saved + st.missing.len() as u64)
        .sum();
    let bar = progress_bar(opts.progress, total);
    let mut appended = 0u64;
    let mut summaries = Vec::new();
    let mut analysed: Vec<Analysed> = Vec::new();
    hooks::after_append(0);
    for (pc, st) in cases.iter().zip(states) {
        let CaseState {
            file,
            mut rows,
            missing,
            saved,
        } = st;
        bar.inc(saved);
        bar.set_message(pc.id.case.clone());
        let mut journal = file.append()?;
        let (tx, rx) = mpsc::channel::<Row>();
        let mut write_err: Option<RunError> = None;
        // set on a write error: the workers stop taking samples
        let stop = std::sync::atomic::AtomicBool::new(false);
        std::thread::scope(|scope| {
            let missing = &missing;
            let pool = &pool;
            let stop = &stop;
            scope.spawn(move || {
                pool.install(|| {
                    use rayon::prelude::*;
                    // BATCH consecutive samples per task: simulated side by side
                    missing
                        .par_chunks(dynamics::BATCH)
                        .for_each_with(tx, |tx, chunk| {
                            if stop.load(std::sync::atomic::Ordering::Relaxed) {
                                return;
                            }
                            for row in sample_rows(pc, chunk) {
                                let _ = tx.send(row);
                            }
                        });
                });
            });
            for row in rx.iter() {
                if write_err.is_some() {
                    continue;
                }
                if let Err(e) = journal.append(&row) {
                    write_err = Some(e);
                    stop.store(true, std::sync::atomic::Ordering::Relaxed);
                    continue;
                }
                appended += 1;
                bar.inc(1);
                hooks::after_append(appended);
                rows.insert(row.index, row);
            }
        });
        if let Some(e) = write_err {
            bar.abandon();
            return Err(e);
        }
        drop(journal);
        let mut done: Vec<Row> = rows.into_values().collect();
        file.finish(&pc.id, &done)?;
        // the text of the rows is on disk now; the statistics do not read it
        for r in &mut done {
            r.line = String::new();
        }
        let (cs, an) = case_summary_analysed(&pc.id, &done);
        summaries.push(cs);
        analysed.extend(an);
    }
    let computed = appended;
    bar.finish_and_clear();
    if study.study.model == crate::study::schema::Model::Rig {
        add_planning(&study.study, &analysed, &mut summaries);
    }
    let first = cases.first().map(|c| &c.id);
    let summary = Summary {
        study: study.study.name.clone(),
        study_sha256: sha256_hex(study.text.as_bytes()),
        design: first.map(|i| i.design.clone()).unwrap_or_default(),
        seed: first.map(|i| i.seed).unwrap_or_default(),
        overrides: opts.set_args.clone(),
        shard: opts.shard,
        cases: summaries,
        expectations: if opts.shard.is_none() {
            scorecard(&study.study.expect, &analysed)
        } else {
            None
        },
    };
    write_atomic(&out.join("summary.json"), &summary_json(&summary))?;
    let wall_s = t0.elapsed().as_secs_f64();
    let prov = serde_json::json!({
        "program": "wearwork",
        "version": env!("CARGO_PKG_VERSION"),
        "date_utc": crate::report::provenance::utc_now(),
        "threads": threads,
        "wall_time_s": wall_s,
        "samples_computed": computed,
        "resumed": opts.resume,
    });
    write_atomic(
        &out.join("provenance.json"),
        (serde_json::to_string_pretty(&prov).unwrap_or_default() + "\n").as_bytes(),
    )?;
    Ok(RunReport {
        out,
        summary,
        computed,
        threads,
        wall_s,
    })
}

fn progress_bar(enabled: bool, total: u64) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if !enabled || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::with_draw_target(
        Some(total),
        indicatif::ProgressDrawTarget::stderr(),
    );
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "{msg:>8} [{bar:40}] {pos}/{len} samples, {per_sec}, ETA {eta}",
    ) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

#[cfg(test)]
mod tests {
    use super::csv::{Journal, OUTPUTS, Row, parse_rows};
    use super::*;
    use std::io::Write;
    use std::sync::{Arc, Mutex};

    /// A disk with room for `room` bytes: writes store what fits, then fail with ENOSPC.
    struct FullDisk {
        stored: Arc<Mutex<Vec<u8>>>,
        room: usize,
    }

    impl Write for FullDisk {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            let mut s = self.stored.lock().unwrap();
            let n = buf.len().min(self.room - s.len());
            if n == 0 && !buf.is_empty() {
                return Err(std::io::Error::from_raw_os_error(28));
            }
            s.extend_from_slice(&buf[..n]);
            Ok(n)
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("wearwork-unit-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_failed_atomic_write_keeps_the_previous_file() {
        let d = scratch("atomic");
        let path = d.join("summary.json");
        fs::write(&path, b"{\"old\": true}\n").unwrap();
        let stored = Arc::new(Mutex::new(Vec::new()));
        let e = write_atomic_with(&path, &[b'x'; 1000], |f, b| {
            let mut disk = FullDisk {
                stored: stored.clone(),
                room: 100,
            };
            disk.write_all(b)?;
            f.write_all(&stored.lock().unwrap())
        })
        .unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains(&path.display().to_string())
                && msg.contains("No space left on device (os error 28)"),
            "{msg}"
        );
        assert_eq!(e.exit_code(), 1, "an I/O failure, not bad input");
        assert_eq!(fs::read(&path).unwrap(), b"{\"old\": true}\n");
        let left: Vec<_> = fs::read_dir(&d).unwrap().collect();
        assert_eq!(
            left.len(),
            1,
            "the temporary file was not removed: {left:?}"
        );
        // and the same write with room succeeds
        write_atomic(&path, b"new\n").unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"new\n");
        let _ = fs::remove_dir_all(&d);
    }

    #[test]
    fn an_atomic_write_into_a_missing_folder_names_the_file() {
        let d = scratch("missing-folder");
        let path = d.join("no").join("such").join("run.json");
        let e = write_atomic(&path, b"{}").unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.starts_with("cannot create ")
                && msg.contains("run.json")
                && msg.contains("No such file or directory"),
            "{msg}"
        );
        assert_eq!(e.exit_code(), 1);
        let _ = fs::remove_dir_all(&d);
    }

    fn identity(samples: u64) -> CaseIdentity {
        let mut columns = vec!["index".to_string(), "x".into(), "e".into()];
        columns.extend(OUTPUTS.iter().map(|s| s.to_string()));
        columns.push("regime".into());
        columns.push("error".into());
        CaseIdentity {
            study: "s".into(),
            study_sha256: "0".into(),
            case: "c".into(),
            design: "mc".into(),
            seed: 0,
            samples,
            overrides: vec![],
            columns,
            shard: None,
            analysis: Default::default(),
            model: "ishigami".into(),
        }
    }

    /// A journal on a disk that fills up: the append that overflows fails with the file's
    /// name and the OS error, the rows before it stay parseable, and the cut row is the
    /// one a resume drops and computes again.
    #[test]
    fn a_full_disk_while_appending_keeps_the_rows_before() {
        let id = identity(10);
        let header = id.columns.join(",") + "\n";
        let rows: Vec<Row> = (0..10)
            .map(|i| Row::analytic(i, vec![0.1 * i as f64], i as f64 * 1.5))
            .collect();
        let room = header.len() + rows[..4].iter().map(|r| r.line.len() + 1).sum::<usize>() + 7;
        let stored = Arc::new(Mutex::new(header.clone().into_bytes()));
        let path = Path::new("out/c/samples.csv");
        let mut j = Journal::new(
            Box::new(FullDisk {
                stored: stored.clone(),
                room,
            }),
            path,
        );
        for r in &rows[..4] {
            j.append(r).unwrap();
        }
        let e = j.append(&rows[4]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "cannot append to out/c/samples.csv: No space left on device (os error 28)"
        );
        assert_eq!(e.exit_code(), 1);
        let text = String::from_utf8(stored.lock().unwrap().clone()).unwrap();
        assert!(!text.ends_with('\n'), "the overflowing row is cut: {text}");
        let back = parse_rows(&text, &id, path).unwrap();
        assert_eq!(back, rows[..4].to_vec());
    }

    #[test]
    fn durations_for_people() {
        assert_eq!(human_duration(45.2), "45 s");
        assert_eq!(human_duration(80.0), "1 min 20 s");
        assert_eq!(human_duration(3600.0 + 5.0 * 60.0 + 10.0), "1 h 05 min");
        assert_eq!(human_duration(3.0 * 86400.0), "3.0 days");
    }

    #[test]
    fn the_duration_is_announced_above_a_minute() {
        // 40 samples of 2 s: 80 s on one thread, 40 s on two
        let line = duration_notice(&[(2.0, 40)], 1).expect("80 s is announced");
        assert!(
            line.starts_with("estimated duration: 1 min 20 s for 40 samples on 1 thread "),
            "{line}"
        );
        assert_eq!(duration_notice(&[(2.0, 40)], 2), None);
        // two cases add up; more threads than samples do not make one sample shorter
        let line = duration_notice(&[(2.0, 20), (1.0, 30)], 1).unwrap();
        assert!(line.contains("1 min 10 s for 50 samples"), "{line}");
        let line = duration_notice(&[(100.0, 2)], 8).unwrap();
        assert!(
            line.contains("1 min 40 s for 2 samples on 8 threads"),
            "{line}"
        );
        assert_eq!(duration_notice(&[], 4), None);
    }
}
