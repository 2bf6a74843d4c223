//! `wearwork regress`: a run folder (or a study, run first) against the study's published
//! expectations; the scorecard; a regression is an error (exit 1).
//!
//! The gate reads confident outcomes only ([`crate::analysis::expect::status_of`]): each
//! row carries the share p of bootstrap resamples of its case's samples in which it passes
//! ([`crate::analysis::expect::RESAMPLES`] per case). A regression is a row not declared
//! a known failure whose value is outside its band with p < 0.1 (confidently not
//! reproduced), or a declared known failure inside its band with p ≥ 0.9 (the
//! declaration is out of date). A fragile row — 0.1 ≤ p < 0.9, or a value and resamples
//! that disagree — is printed as fragile, with p, and does not fail the gate: the run
//! cannot tell whether it holds. A row without a probability (the extremes ratio, which a
//! bootstrap cannot resample) is judged on its value.

use super::AppError;
use super::args::RegressArgs;
use super::error::json_text;
use crate::runner;
use crate::study;
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

/// `wearwork regress`: run the study if given one, print the scorecard to `out`; a lost
/// expectation is [`AppError::Regression`].
pub fn execute(args: &RegressArgs, out: &mut impl Write) -> Result<ExitCode, AppError> {
    let dir = match &args.target {
        Some(t) if t.is_dir() => t.clone(),
        target => {
            let s = super::load(target)?;
            let valid = s.validate(&study::Overrides::none())?;
            if s.study.expect.is_empty() {
                return Err(AppError::Unusable(format!(
                    "study `{}` has no `expect:` block: nothing to regress",
                    s.study.name
                )));
            }
            let needed = study::expect::samples_needed(&s.study) as u64;
            let n = args
                .sampling
                .samples
                .unwrap_or(s.study.sampling.samples.max(needed));
            let opts = runner::RunOptions {
                samples: Some(n),
                threads: super::slurm::run_threads(args.threads.threads)?,
                out: Some(args.output.out.clone().unwrap_or_else(|| {
                    PathBuf::from("reports").join(format!("{}-regress", s.study.name))
                })),
                resume: args.resume.resume,
                progress: true,
                interrupt: Some(super::interrupt::on_ctrl_c()),
                ..Default::default()
            };
            let report = runner::run(&valid, &opts)?;
            super::save_report(&report)?;
            report.out
        }
    };
    // measured again on the saved samples (this program's analysis)
    let sc = runner::open(&dir)?.summary.expectations.ok_or_else(|| {
        AppError::Unusable(format!(
            "the study of {} has no `expect:` block: nothing to regress",
            dir.display()
        ))
    })?;
    if args.json {
        out.write_all(json_text("the scorecard", &sc)?.as_bytes())?;
    } else {
        writeln!(out, "scorecard of {}", dir.display())?;
        out.write_all(crate::analysis::expect::text_table(&sc).as_bytes())?;
    }
    out.flush()?;
    if !sc.gate {
        // nothing regressed, but not everything could be measured (a run too small for
        // some rows): not a pass, and not a regression either
        if sc.failed == 0 && sc.unexpected_passes == 0 && sc.not_evaluated > 0 {
            return Err(AppError::Incomplete {
                summary: sc.summary_line(),
                report: dir.join("index.html"),
            });
        }
        return Err(AppError::Regression {
            summary: sc.summary_line(),
            report: dir.join("index.html"),
        });
    }
    Ok(ExitCode::SUCCESS)
}
