//! The engine of `wearwork calibrate`: how each expectation of a study moves with each of its unknowns,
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
//! `OUT/calibration.json` holds every scorecard ([`crate::runner::calibration`]'s
//! types); the app renders `OUT/index.html` from the same result (the report layer's
//! calibration page). Both are pure functions of the study, the samples and the finished
//! runs: an interrupted calibration run again gives the same bytes as one never
//! interrupted.
//!
//! Parts, lowest first: `variant` (the options, one variant's run), `oat` (one at a
//! time), `joint` (the design's points and their runs), `choice` (score, ranking, the
//! chosen point), `out` (what `--out` may hold); this module runs them in order.

pub mod choice;
pub mod joint;
pub mod oat;
pub mod out;
pub mod variant;

pub use variant::{CalibrateOptions, Part, SaveRun, slug};

use crate::runner::RunError;
use crate::runner::calibration::CalibrationResult;
use crate::runner::store::write_atomic;
use crate::study::LoadedStudy;
use crate::study::calibration::{Calibration, Joint};
use crate::study::schema::Scalar;
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;

/// Run the calibration of a study (it must have `calibration:` and `expect:` blocks),
/// every variant's run handed to `save` as it finishes, and write `OUT/calibration.json`
/// (not for a shard, which writes its joint points only).
pub fn calibrate<E: From<RunError>>(
    study: &LoadedStudy,
    opts: &CalibrateOptions,
    save: SaveRun<'_, E>,
) -> Result<CalibrationResult, E> {
    study
        .validate(&crate::study::Overrides::none())
        .map_err(RunError::from)?;
    let st = &study.study;
    let Some(cal) = &st.calibration else {
        return Err(RunError::Unusable(format!(
            "study `{}` has no `calibration:` block (its unknowns and their ranges)",
            st.name
        ))
        .into());
    };
    if st.expect.is_empty() {
        return Err(RunError::Unusable(format!(
            "study `{}` has no `expect:` block: there is nothing to calibrate against",
            st.name
        ))
        .into());
    }
    let joint_block = match opts.only {
        Some(Part::Oat) => None,
        _ => cal.joint.as_ref(),
    };
    if joint_block.is_none() && (opts.shard.is_some() || opts.only == Some(Part::Joint)) {
        return Err(RunError::Unusable(format!(
            "study `{}` has no `calibration.joint:` block (the unknowns to draw together)",
            st.name
        ))
        .into());
    }
    let with_oat = opts.shard.is_none() && opts.only != Some(Part::Joint);
    let samples = opts.samples.unwrap_or(cal.samples);
    let planned = check_plan(study, cal, joint_block, with_oat)?;
    out::check_out(&opts.out, cal)?;
    std::fs::create_dir_all(&opts.out)
        .map_err(crate::runner::store::io(
            "cannot create output folder",
            &opts.out,
        ))
        .map_err(RunError::from)?;
    let (baseline, unknowns) = if with_oat {
        let (b, u) = oat::one_at_a_time(study, opts, save, samples)?;
        (Some(b), u)
    } else {
        (None, Vec::new())
    };
    let (joint_result, shard_points) = match joint_block {
        Some(j) => run_joint(study, opts, save, cal, j, &planned)?,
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
    let j = variant::json_text("the calibration", &result)?;
    write_atomic(&opts.out.join("calibration.json"), j.as_bytes()).map_err(RunError::from)?;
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
) -> Result<Vec<joint::PlannedPoint>, RunError> {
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
                        RunError::Unusable(format!(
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
fn run_joint<E: From<RunError>>(
    study: &LoadedStudy,
    opts: &CalibrateOptions,
    save: SaveRun<'_, E>,
    cal: &Calibration,
    j: &Joint,
    planned: &[joint::PlannedPoint],
) -> Result<(Option<choice::JointResult>, usize), E> {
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
        let (rec, reused) = joint::run_point(study, opts, save, j, jsamples, &key, p)?;
        if opts.progress {
            let sc = choice::score(&rec.scorecards);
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
        Some(choice::result(study, j, jsamples, planned, &records)?)
    } else {
        None
    };
    Ok((joint_result, records.len()))
}

/// The calibration folder's default: `reports/<study>-calibration/`.
pub fn default_out(study: &LoadedStudy) -> PathBuf {
    Path::new("reports").join(format!("{}-calibration", study.study.name))
}
