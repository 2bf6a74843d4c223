//! `wearwork calibrate`: how each expectation of a study moves with each of its unknowns,
//! one at a time and jointly.
//!
//! **One at a time** (the sensitivity view). The study as written is the baseline. For
//! every unknown of its `calibration:` block ([`crate::study::calibration`]) and every
//! listed value, the study runs again with that one value changed (`--set path=value`),
//! every case, the same seed (common random numbers: the variants differ only by the
//! unknown), `calibration.samples` samples per case. Each variant is an ordinary run
//! folder `OUT/<variant>/` (resumable: an interrupted calibration picks up where it
//! stopped), and its scorecard is kept.
//!
//! **Jointly** ([`joint`]), when the block has a `joint:` design: its unknowns drawn
//! together, each point at several seeds in `OUT/joint/NNNN/`, scored, the best point
//! chosen by a stated rule. `--shard I/N` computes a share of the points only.
//!
//! `OUT/calibration.json` holds every scorecard; `OUT/index.html` shows the joint design's
//! points by score, the score against each unknown and the chosen point, then, per
//! unknown, every expectation against every value, with the study's value marked.
//! Both are pure functions of the study, the samples and the finished runs: an interrupted
//! calibration run again gives the same bytes as one never interrupted.

pub mod joint;
mod out;

use super::AppError;
use super::args::{CalibrateArgs, CalibrationPart};
use super::error::{json_text, json_value};
use crate::analysis::expect::{Scorecard, show};
pub use crate::runner::calibration::{CalibrationResult, UnknownResult, Variant};
use crate::runner::store::write_atomic;
use crate::runner::{self, RunError, RunOptions, Shard};
use crate::study::LoadedStudy;
use crate::study::calibration::{Calibration, Joint};
use crate::study::schema::Scalar;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::Ordering;

/// `wearwork calibrate`: run every variant and every joint point, print each one's
/// scorecard line to `out`, write `OUT/calibration.json` and `OUT/index.html` (a shard: its
/// joint points only).
pub fn execute(args: &CalibrateArgs, out: &mut impl Write) -> Result<ExitCode, AppError> {
    let s = super::load(&args.study)?;
    let shard = args
        .shard
        .as_deref()
        .map(|v| super::slurm::shard(v, &super::slurm::env))
        .transpose()?;
    if shard.is_some() && args.only == Some(CalibrationPart::Oat) {
        return Err(AppError::Usage(
            "--shard distributes the joint points; it does not go with --only oat".into(),
        ));
    }
    let opts = CalibrateOptions {
        out: args.output.out.clone().unwrap_or_else(|| default_out(&s)),
        threads: crate::app::slurm::run_threads(args.threads.threads)?,
        samples: args.sampling.samples,
        progress: true,
        only: args.only,
        shard,
        interrupt: Some(super::interrupt::on_ctrl_c()),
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
    if let Some(j) = &r.joint {
        writeln!(
            out,
            "joint design: {} points × seeds {:?}, {} samples per case",
            j.points.len(),
            j.seeds,
            j.samples
        )?;
        for &i in &j.ranking {
            let p = &j.points[i];
            writeln!(
                out,
                "  {:>4}  {:>2} of {} rows reproduced with confidence, {} fragile (per seed {:?}), {} departure(s), distance {}: {}",
                p.index,
                p.score.rows,
                p.score.of,
                p.score.fragile,
                p.score.per_seed,
                p.departures,
                show(p.distance),
                p.set.join(" ")
            )?;
        }
        writeln!(out, "chosen: point {} ({})", j.chosen, j.decided_by)?;
    }
    match r.shard {
        Some(sd) => writeln!(
            out,
            "shard {}/{}: {} of {} joint points finished in {}; `wearwork calibrate` without --shard (same --out and --samples) computes the missing ones and writes the page",
            sd.index,
            sd.count,
            r.shard_points,
            r.joint_points,
            opts.out.join("joint").display()
        )?,
        None => writeln!(
            out,
            "calibration: {}",
            opts.out.join("index.html").display()
        )?,
    }
    Ok(ExitCode::SUCCESS)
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
    /// Only one part (default: both).
    pub only: Option<CalibrationPart>,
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

/// Run one variant of the study (`sets` applied) into `OUT/<dir>/`, resuming what is there.
fn run_variant(
    study: &LoadedStudy,
    opts: &CalibrateOptions,
    samples: u64,
    dir: &str,
    sets: Vec<(String, Scalar)>,
) -> Result<Variant, AppError> {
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
    let valid = study.validate(&crate::study::Overrides::new(sets, set_args.clone()))?;
    let report = runner::run(&valid, &ro).map_err(|e| match e {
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
    study.validate(&crate::study::Overrides::none())?;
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
    let joint_block = match opts.only {
        Some(CalibrationPart::Oat) => None,
        _ => cal.joint.as_ref(),
    };
    if joint_block.is_none() && (opts.shard.is_some() || opts.only == Some(CalibrationPart::Joint))
    {
        return Err(AppError::Unusable(format!(
            "study `{}` has no `calibration.joint:` block (the unknowns to draw together)",
            st.name
        )));
    }
    let with_oat = opts.shard.is_none() && opts.only != Some(CalibrationPart::Joint);
    let samples = opts.samples.unwrap_or(cal.samples);
    let planned = check_plan(study, cal, joint_block, with_oat)?;
    out::check_out(&opts.out, cal)?;
    std::fs::create_dir_all(&opts.out).map_err(crate::runner::store::io(
        "cannot create output folder",
        &opts.out,
    ))?;
    let (baseline, unknowns) = if with_oat {
        let (b, u) = one_at_a_time(study, opts, samples)?;
        (Some(b), u)
    } else {
        (None, Vec::new())
    };
    let (joint_result, shard_points) = match joint_block {
        Some(j) => run_joint(study, opts, cal, j, &planned)?,
        None => (None, 0),
    };
    let seed = st.sampling.seed;
    let result = CalibrationResult {
        study: st.name.clone(),
        samples,
        seed,
        baseline,
        unknowns,
        joint: joint_result,
        shard: opts.shard,
        shard_points,
        joint_points: planned.len(),
    };
    if opts.shard.is_some() {
        return Ok(result);
    }
    let j = json_text("the calibration", &result)?;
    write_atomic(&opts.out.join("calibration.json"), j.as_bytes())?;
    let html = crate::report::calibration::render(&study.study, &result)?;
    write_atomic(&opts.out.join("index.html"), html.as_bytes())?;
    Ok(result)
}

/// Check every one-at-a-time variant (with `with_oat`) and every point of the joint
/// design (`joint_block`) on every case before anything runs; the joint design's
/// points.
fn check_plan(
    study: &LoadedStudy,
    cal: &Calibration,
    joint_block: Option<&Joint>,
    with_oat: bool,
) -> Result<Vec<joint::PlannedPoint>, AppError> {
    let st = &study.study;
    // every variant and every point is checked before anything runs
    if with_oat {
        for u in &cal.unknowns {
            for v in &u.values {
                for c in &st.cases {
                    study.case(&c.name, &[(u.path.clone(), v.clone())])?;
                }
            }
        }
    }
    Ok(match joint_block {
        Some(j) => {
            let pts = joint::plan(j)?;
            for p in &pts {
                let mut sets: Vec<(String, Scalar)> = j
                    .unknowns
                    .iter()
                    .zip(&p.values)
                    .map(|(u, v)| (u.path.clone(), v.clone()))
                    .collect();
                sets.push(("sampling.seed".into(), Scalar::Number(j.seeds[0] as f64)));
                for c in &st.cases {
                    study.case(&c.name, &sets).map_err(|e| {
                        AppError::Unusable(format!(
                            "calibration.joint point {} ({}): {e}",
                            p.index,
                            p.set_args(j).join(" ")
                        ))
                    })?;
                }
            }
            pts
        }
        None => Vec::new(),
    })
}

/// Run this shard's points of the joint design `j` (every point without `--shard`),
/// reusing finished ones, with a progress line each and a clean stop on Ctrl-C between
/// two points; the scored result (none with `--shard`) and the number of points run
/// here.
fn run_joint(
    study: &LoadedStudy,
    opts: &CalibrateOptions,
    cal: &Calibration,
    j: &Joint,
    planned: &[joint::PlannedPoint],
) -> Result<(Option<joint::JointResult>, usize), AppError> {
    let jsamples = opts.samples.or(j.samples).unwrap_or(cal.samples);
    let key = joint::study_key(study)?;
    let mine: Vec<&joint::PlannedPoint> = planned
        .iter()
        .filter(|p| {
            opts.shard
                .is_none_or(|sd| p.index as u64 % sd.count == sd.index)
        })
        .collect();
    let mut records = Vec::new();
    for (k, p) in mine.iter().enumerate() {
        let (rec, reused) = joint::run_point(study, opts, j, jsamples, &key, p)?;
        if opts.progress {
            let sc = joint::score(&rec.scorecards);
            eprintln!(
                "[joint {}/{}] point {}{}: {} of {} rows reproduced with confidence, {} fragile — {}",
                k + 1,
                mine.len(),
                p.index,
                if reused { " (finished before)" } else { "" },
                sc.rows,
                sc.of,
                sc.fragile,
                rec.set.join(" ")
            );
        }
        records.push(rec);
        // Ctrl-C between two points: the finished ones are kept, the rest wait
        if k + 1 < mine.len() && opts.interrupt.is_some_and(|f| f.load(Ordering::Relaxed)) {
            eprintln!(
                "calibrate: interrupted after {} of {} points; the finished points are kept in {}: run the same command again to go on",
                k + 1,
                mine.len(),
                joint::joint_dir(opts).display()
            );
            return Err(RunError::Interrupted {
                saved: (k + 1) as u64,
                total: mine.len() as u64,
                out: joint::joint_dir(opts),
            }
            .into());
        }
    }
    let joint_result = if opts.shard.is_none() {
        Some(joint::result(study, j, jsamples, planned, &records)?)
    } else {
        None
    };
    Ok((joint_result, records.len()))
}

/// The one-at-a-time part: the baseline, then each unknown at each value.
fn one_at_a_time(
    study: &LoadedStudy,
    opts: &CalibrateOptions,
    samples: u64,
) -> Result<(Variant, Vec<UnknownResult>), AppError> {
    let st = &study.study;
    let Some(cal) = &st.calibration else {
        return Ok((
            Variant {
                dir: String::new(),
                set: String::new(),
                scorecard: Scorecard::default(),
            },
            Vec::new(),
        ));
    };
    let tree = json_value("the study", st)?;
    let total = 1 + cal.unknowns.iter().map(|u| u.values.len()).sum::<usize>();
    let mut k = 1;
    let say = |k: usize, what: &str, sc: &Scorecard| {
        if opts.progress {
            eprintln!("[{k}/{total}] {what}: {}", sc.summary_line());
        }
    };
    let baseline = run_variant(study, opts, samples, "baseline", Vec::new())?;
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
                vec![(u.path.clone(), v.clone())],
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
    Ok((baseline, unknowns))
}

/// The calibration folder's default: `reports/<study>-calibration/`.
pub fn default_out(study: &LoadedStudy) -> PathBuf {
    Path::new("reports").join(format!("{}-calibration", study.study.name))
}
