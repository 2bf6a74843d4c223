//! `wearwork calibrate`: the arguments mapped to the runner's calibration
//! ([`crate::runner::calibrate`]: how each expectation of a study moves with each of its
//! unknowns, one at a time and jointly), each variant's report saved, every scorecard
//! line printed, and the page (`OUT/index.html`, [`crate::report::calibration`]) written
//! beside `OUT/calibration.json`.

use super::AppError;
use super::args::{CalibrateArgs, CalibrationPart};
use crate::analysis::expect::show;
pub use crate::runner::calibrate::{CalibrateOptions, Part, default_out, joint};
pub use crate::runner::calibration::{CalibrationResult, UnknownResult, Variant};
use crate::runner::store::write_atomic;
use crate::study::LoadedStudy;
use std::io::Write;
use std::process::ExitCode;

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
        only: args.only.map(|p| match p {
            CalibrationPart::Oat => Part::Oat,
            CalibrationPart::Joint => Part::Joint,
        }),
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

/// Run the calibration of a study (every variant's report saved as it finishes) and write
/// its page `OUT/index.html` beside `OUT/calibration.json` (a shard: its joint points
/// only).
pub fn calibrate(
    study: &LoadedStudy,
    opts: &CalibrateOptions,
) -> Result<CalibrationResult, AppError> {
    let save = |r: &crate::runner::RunResult| super::save_report(r).map(|_| ());
    let result = crate::runner::calibrate::calibrate(study, opts, &save)?;
    if opts.shard.is_none() {
        let html = crate::report::calibration::render(&study.study, &result)?;
        write_atomic(&opts.out.join("index.html"), html.as_bytes())?;
    }
    Ok(result)
}
