//! `wearwork calibrate`: how each expectation of a study moves with each of its unknowns.
//!
//! The study as written is the baseline. For every unknown of its `calibration:` block
//! ([`crate::study::calibration`]) and every listed value, the study runs again with that
//! one value changed (`--set path=value`), every case, the same seed (common random
//! numbers: the variants differ only by the unknown), `calibration.samples` samples per
//! case. Each variant is an ordinary run folder `OUT/<variant>/` (resumable: an
//! interrupted calibration picks up where it stopped), and its scorecard is kept.
//! `OUT/calibration.json` holds every scorecard; `OUT/index.html` shows, per unknown,
//! every expectation against every value, with the study's value marked.

use super::AppError;
use super::args::CalibrateArgs;
use super::error::{json_text, json_value};
use crate::analysis::expect::{Scorecard, Status, show};
use crate::runner::store::write_atomic;
use crate::runner::{self, RunError, RunOptions};
use crate::study::LoadedStudy;
use crate::study::schema::Scalar;
use serde::Serialize;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Template of the calibration page (embedded).
pub const CALIBRATION_TEMPLATE: &str = include_str!("../../templates/calibration.html");

/// `wearwork calibrate`: run every variant, print each one's scorecard line to `out`,
/// write `OUT/calibration.json` and `OUT/index.html`.
pub fn execute(args: &CalibrateArgs, out: &mut impl Write) -> Result<ExitCode, AppError> {
    let sh = &args.shared;
    sh.only("calibrate", &["--samples", "--threads", "--out"])?;
    let s = super::load(&args.study)?;
    let opts = CalibrateOptions {
        out: sh.out.clone().unwrap_or_else(|| default_out(&s)),
        threads: sh.threads,
        samples: sh.samples,
        progress: true,
    };
    let r = calibrate(&s, &opts)?;
    for u in &r.unknowns {
        writeln!(
            out,
            "{} ({}): study value {} {}",
            u.what, u.path, u.baseline, u.unit
        )?;
        for (v, var) in u.values.iter().zip(&u.variants) {
            writeln!(
                out,
                "  {v:>10} {}: {}",
                u.unit,
                var.scorecard.summary_line()
            )?;
        }
    }
    writeln!(
        out,
        "calibration: {}",
        opts.out.join("index.html").display()
    )?;
    Ok(ExitCode::SUCCESS)
}

/// One run of a calibration (the baseline, or one unknown at one value) and its scorecard.
#[derive(Debug, Clone, Serialize)]
pub struct Variant {
    /// Folder name under the calibration folder.
    pub dir: String,
    /// `path=value`, or empty for the baseline.
    pub set: String,
    /// Every expectation measured on this variant's run.
    pub scorecard: Scorecard,
}

/// One unknown of the calibration and the variants run for it.
#[derive(Debug, Clone, Serialize)]
pub struct UnknownResult {
    /// Dotted path of the study value.
    pub path: String,
    /// What it is, in words.
    pub what: String,
    /// Unit of the shown values.
    pub unit: String,
    /// The plausible range, in words.
    pub bounds: String,
    /// Why that range.
    pub why: String,
    /// Why the study's own value was chosen.
    pub choice: String,
    /// The study's value, shown.
    pub baseline: String,
    /// Values in the order tried, the baseline among them (sorted when numeric).
    pub values: Vec<String>,
    /// Index into `values` of the baseline.
    pub baseline_index: usize,
    /// One variant per value (the baseline's is the baseline run).
    pub variants: Vec<Variant>,
}

/// Everything a calibration ran (`OUT/calibration.json`).
#[derive(Debug, Clone, Serialize)]
pub struct CalibrationResult {
    /// Study name.
    pub study: String,
    /// Samples per case and variant.
    pub samples: u64,
    /// Sampling seed, the same for every variant (common random numbers).
    pub seed: u64,
    /// The study as written.
    pub baseline: Variant,
    /// One entry per unknown of the `calibration:` block.
    pub unknowns: Vec<UnknownResult>,
}

fn slug(s: &str) -> String {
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

fn scalar_json(v: &Scalar) -> Result<serde_json::Value, AppError> {
    json_value("a calibration value", v)
}

fn shown(v: &serde_json::Value, scale: f64) -> String {
    match v {
        serde_json::Value::Number(n) => n
            .as_f64()
            .map(|x| show(x * scale))
            .unwrap_or_else(|| n.to_string()),
        serde_json::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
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
}

fn run_variant(
    study: &LoadedStudy,
    opts: &CalibrateOptions,
    samples: u64,
    dir: &str,
    set: Option<(String, Scalar)>,
) -> Result<Variant, AppError> {
    let out = opts.out.join(dir);
    let resume = out.join("summary.json").exists()
        || std::fs::read_dir(&out).is_ok_and(|mut d| d.next().is_some());
    let (sets, set_args) = match &set {
        Some((p, v)) => (vec![(p.clone(), v.clone())], vec![format!("{p}={v}")]),
        None => (Vec::new(), Vec::new()),
    };
    let ro = RunOptions {
        case: None,
        samples: Some(samples),
        threads: opts.threads,
        out: Some(out.clone()),
        sets,
        set_args: set_args.clone(),
        resume,
        shard: None,
        progress: opts.progress,
        interrupt: None,
    };
    let report = runner::run(study, &ro).map_err(|e| match e {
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
    super::save_report(&report)?;
    let scorecard = report.summary.expectations.clone().unwrap_or_default();
    Ok(Variant {
        dir: dir.to_string(),
        set: set_args.join(" "),
        scorecard,
    })
}

/// Run the calibration of a study (it must have `calibration:` and `expect:` blocks).
pub fn calibrate(
    study: &LoadedStudy,
    opts: &CalibrateOptions,
) -> Result<CalibrationResult, AppError> {
    study.validate()?;
    let st = &study.study;
    let Some(cal) = &st.calibration else {
        return Err(AppError::Unusable(format!(
            "study `{}` has no `calibration:` block (its unknowns and their ranges)",
            st.name
        )));
    };
    if st.expect.is_empty() {
        return Err(AppError::Unusable(format!(
            "study `{}` has no `expect:` block: there is nothing to calibrate against",
            st.name
        )));
    }
    let samples = opts.samples.unwrap_or(cal.samples);
    // every variant is checked before anything runs
    for u in &cal.unknowns {
        for v in &u.values {
            for c in &st.cases {
                study.case(&c.name, &[(u.path.clone(), v.clone())])?;
            }
        }
    }
    std::fs::create_dir_all(&opts.out).map_err(crate::runner::store::io(
        "cannot create output folder",
        &opts.out,
    ))?;
    let tree = json_value("the study", st)?;
    let total = 1 + cal.unknowns.iter().map(|u| u.values.len()).sum::<usize>();
    let mut k = 1;
    let say = |k: usize, what: &str, sc: &Scorecard| {
        if opts.progress {
            eprintln!("[{k}/{total}] {what}: {}", sc.summary_line());
        }
    };
    let baseline = run_variant(study, opts, samples, "baseline", None)?;
    say(k, "the study as written", &baseline.scorecard);
    let mut unknowns = Vec::new();
    for u in &cal.unknowns {
        let path = crate::study::tree_path(&u.path);
        let base_v = crate::study::tree_get(&tree, &path).unwrap_or(serde_json::Value::Null);
        let mut entries: Vec<(serde_json::Value, Variant)> =
            vec![(base_v.clone(), baseline.clone())];
        for v in &u.values {
            k += 1;
            let vj = scalar_json(v)?;
            let same = match (&vj, &base_v) {
                (serde_json::Value::Number(a), serde_json::Value::Number(b)) => {
                    a.as_f64() == b.as_f64()
                }
                (a, b) => a == b,
            };
            if same || entries.iter().any(|(e, _)| *e == vj) {
                continue;
            }
            let dir = slug(&format!("{}={}", u.path, v));
            let var = run_variant(
                study,
                opts,
                samples,
                &dir,
                Some((u.path.clone(), v.clone())),
            )?;
            say(k, &format!("{} = {v}", u.path), &var.scorecard);
            entries.push((vj, var));
        }
        let numeric = entries.iter().all(|(v, _)| v.is_number());
        if numeric {
            entries.sort_by(|a, b| {
                a.0.as_f64()
                    .unwrap_or(0.0)
                    .total_cmp(&b.0.as_f64().unwrap_or(0.0))
            });
        }
        let baseline_index = entries
            .iter()
            .position(|(_, v)| v.dir == "baseline")
            .unwrap_or(0);
        unknowns.push(UnknownResult {
            path: u.path.clone(),
            what: u.what.clone(),
            unit: u.unit.clone(),
            bounds: u.bounds.clone(),
            why: u.why.clone(),
            choice: u.choice.clone(),
            baseline: shown(&base_v, u.scale),
            values: entries.iter().map(|(v, _)| shown(v, u.scale)).collect(),
            baseline_index,
            variants: entries.into_iter().map(|(_, v)| v).collect(),
        });
    }
    let seed = st.sampling.seed;
    let result = CalibrationResult {
        study: st.name.clone(),
        samples,
        seed,
        baseline,
        unknowns,
    };
    let j = json_text("the calibration", &result)?;
    write_atomic(&opts.out.join("calibration.json"), j.as_bytes())?;
    let html = render(study, &result)?;
    write_atomic(&opts.out.join("index.html"), html.as_bytes())?;
    Ok(result)
}

#[derive(Serialize)]
struct Cell {
    text: String,
    class: &'static str,
}

#[derive(Serialize)]
struct Row {
    id: String,
    published: String,
    band: String,
    cells: Vec<Cell>,
}

#[derive(Serialize)]
struct Table {
    path: String,
    what: String,
    unit: String,
    bounds: String,
    why: String,
    choice: String,
    baseline: String,
    values: Vec<(String, bool, String)>,
    rows: Vec<Row>,
    counts: Vec<String>,
}

fn class(s: Status) -> &'static str {
    match s {
        Status::Pass => "pass",
        Status::Fail => "fail",
        Status::Fragile => "none",
        Status::KnownFailure => "fail",
        Status::UnexpectedPass => "pass",
        Status::NotEvaluated => "none",
    }
}

/// The calibration page.
pub fn render(study: &LoadedStudy, r: &CalibrationResult) -> Result<String, AppError> {
    let tables: Vec<Table> = r
        .unknowns
        .iter()
        .map(|u| {
            let ids: Vec<&crate::analysis::expect::Outcome> =
                r.baseline.scorecard.outcomes.iter().collect();
            let rows = ids
                .iter()
                .map(|o| Row {
                    id: o.id.clone(),
                    published: o.published.clone(),
                    band: o.band.clone(),
                    cells: u
                        .variants
                        .iter()
                        .map(|v| {
                            match v.scorecard.outcomes.iter().find(|x| x.id == o.id) {
                                Some(x) => Cell {
                                    text: x.reproduced.clone(),
                                    // reproduced or not, regardless of a known-failure note
                                    class: class(match x.status {
                                        Status::UnexpectedPass => Status::Pass,
                                        Status::KnownFailure => Status::Fail,
                                        s => s,
                                    }),
                                },
                                None => Cell {
                                    text: "—".into(),
                                    class: "none",
                                },
                            }
                        })
                        .collect(),
                })
                .collect();
            Table {
                path: u.path.clone(),
                what: u.what.clone(),
                unit: u.unit.clone(),
                bounds: u.bounds.clone(),
                why: u.why.clone(),
                choice: u.choice.clone(),
                baseline: u.baseline.clone(),
                values: u
                    .values
                    .iter()
                    .zip(&u.variants)
                    .enumerate()
                    .map(|(i, (v, var))| {
                        (
                            v.clone(),
                            i == u.baseline_index,
                            format!("{}/index.html", var.dir),
                        )
                    })
                    .collect(),
                rows,
                counts: u
                    .variants
                    .iter()
                    .map(|v| {
                        format!(
                            "{} / {}",
                            v.scorecard.reproduced + v.scorecard.unexpected_passes,
                            v.scorecard.outcomes.len()
                        )
                    })
                    .collect(),
            }
        })
        .collect();
    let ctx = serde_json::json!({
        "study": r.study,
        "samples": r.samples,
        "seed": r.seed,
        "baseline_summary": r.baseline.scorecard.summary_line(),
        "tables": tables,
        "assumptions": study.study.assumptions.iter().map(|a| (a.what.clone(), a.value.clone(), a.why.clone())).collect::<Vec<_>>(),
        "variants": 1 + r.unknowns.iter().map(|u| u.variants.len() - 1).sum::<usize>(),
    });
    Ok(crate::report::render_template(
        "calibration template",
        "calibration.html",
        CALIBRATION_TEMPLATE,
        &ctx,
    )?)
}

/// The calibration folder's default: `reports/<study>-calibration/`.
pub fn default_out(study: &LoadedStudy) -> PathBuf {
    Path::new("reports").join(format!("{}-calibration", study.study.name))
}
