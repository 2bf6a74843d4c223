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

pub mod csv;
pub mod merge;

use crate::dynamics;
use crate::sampling::Plan;
use crate::study::schema::Scalar;
use crate::study::{LoadedStudy, ResolvedCase, StudyError};
use csv::{CaseFile, Row};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::fs;
use std::io::Write;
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
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), RunError> {
    let tmp = path.with_extension(format!(
        "{}.tmp",
        path.extension().and_then(|e| e.to_str()).unwrap_or("")
    ));
    let mut f = fs::File::create(&tmp).map_err(io("cannot create", &tmp))?;
    f.write_all(bytes).map_err(io("cannot write", &tmp))?;
    f.sync_all().map_err(io("cannot flush", &tmp))?;
    drop(f);
    fs::rename(&tmp, path).map_err(io("cannot rename into place", path))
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

/// Test hook: abort the process after this many rows were appended (simulates a crash).
fn abort_after() -> Option<u64> {
    std::env::var("WEARWORK_TEST_ABORT_AFTER")
        .ok()
        .and_then(|s| s.parse().ok())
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
    fs::create_dir_all(&out).map_err(io("cannot create output folder", &out))?;
    // the study as run, verbatim: the report re-renders from it without the original file
    write_atomic(&out.join("study.yaml"), study.text.as_bytes())?;
    // a study's own report template, copied so that `report DIR` finds it
    if let Some(t) = &study.study.report.templates {
        let base = Path::new(&study.file).parent().unwrap_or(Path::new("."));
        let base = if base.as_os_str().is_empty() {
            Path::new(".")
        } else {
            base
        };
        let folder = base.join(t);
        // resolved through any symbolic link, the folder must stay inside the study's folder
        let inside = match (folder.canonicalize(), base.canonicalize()) {
            (Ok(f), Ok(b)) => f.starts_with(&b),
            _ => false,
        };
        if !inside {
            return Err(RunError::Input(format!(
                "{}: report.templates `{t}` is not a folder inside the study's folder {}",
                study.file,
                base.display()
            )));
        }
        let src = folder.join("report.html");
        let text = fs::read(&src).map_err(io("cannot read the study's report template", &src))?;
        let dst = out.join("templates");
        fs::create_dir_all(&dst).map_err(io("cannot create", &dst))?;
        write_atomic(&dst.join("report.html"), &text)?;
    }

    // refuse to mix with saved work unless resuming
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

    let total: u64 = cases
        .iter()
        .map(|pc| {
            (0..pc.id.samples)
                .filter(|i| opts.shard.is_none_or(|s| s.contains(*i)))
                .count() as u64
        })
        .sum();
    let bar = progress_bar(opts.progress, total);
    let abort = abort_after();
    let mut appended = 0u64;
    let mut computed = 0u64;
    let mut summaries = Vec::new();
    let mut analysed: Vec<Analysed> = Vec::new();
    for pc in &cases {
        let dir = out.join(&pc.id.case);
        fs::create_dir_all(&dir).map_err(io("cannot create output folder", &dir))?;
        let file = CaseFile::new(&dir);
        let wanted: Vec<u64> = (0..pc.id.samples)
            .filter(|i| opts.shard.is_none_or(|s| s.contains(*i)))
            .collect();
        // saved rows (resume), checked against this run's identity
        let mut rows: Vec<Option<Row>> = vec![None; pc.id.samples as usize];
        if opts.resume {
            for r in file.load(&pc.id)? {
                let i = r.index as usize;
                // (index < samples is checked by the parser; a lookup in `wanted` would
                // make a resume quadratic in the sample count)
                if !opts.shard.is_none_or(|s| s.contains(r.index)) {
                    return Err(RunError::Input(format!(
                        "{}: sample {} is not part of this run (shard {:?})",
                        file.csv().display(),
                        r.index,
                        opts.shard
                    )));
                }
                rows[i] = Some(r);
            }
        } else {
            file.start(&pc.id)?;
        }
        let missing: Vec<u64> = wanted
            .iter()
            .copied()
            .filter(|&i| rows[i as usize].is_none())
            .collect();
        bar.inc(wanted.len() as u64 - missing.len() as u64);
        bar.set_message(pc.id.case.clone());
        let mut journal = file.append()?;
        let (tx, rx) = mpsc::channel::<Row>();
        let mut write_err: Option<RunError> = None;
        std::thread::scope(|scope| {
            let missing = &missing;
            let pool = &pool;
            scope.spawn(move || {
                pool.install(|| {
                    use rayon::prelude::*;
                    // BATCH consecutive samples per task: simulated side by side
                    missing
                        .par_chunks(dynamics::BATCH)
                        .for_each_with(tx, |tx, chunk| {
                            for row in sample_rows(pc, chunk) {
                                let _ = tx.send(row);
                            }
                        });
                });
            });
            for row in rx.iter() {
                if write_err.is_none()
                    && let Err(e) = journal.append(&row)
                {
                    write_err = Some(e);
                }
                appended += 1;
                computed += 1;
                bar.inc(1);
                if abort.is_some_and(|n| appended >= n) {
                    std::process::abort();
                }
                let i = row.index as usize;
                rows[i] = Some(row);
            }
        });
        if let Some(e) = write_err {
            return Err(e);
        }
        drop(journal);
        let mut done: Vec<Row> = rows.into_iter().flatten().collect();
        file.finish(&pc.id, &done)?;
        // the text of the rows is on disk now; the statistics do not read it
        for r in &mut done {
            r.line = String::new();
        }
        let (cs, an) = case_summary_analysed(&pc.id, &done);
        summaries.push(cs);
        analysed.extend(an);
    }
    bar.finish_and_clear();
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
