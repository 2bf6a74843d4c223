//! `runner::run`: a study's ordinary run (stage 0) and, for a drift study run with
//! [`RunOptions::drift`], its wear-drift stages after it, their figures added to the
//! summary; `run_stage`: one stage of the drift (`wearwork run --stage S`).

use super::RunError;
use super::drift;
use super::execute::run_cases;
use super::open::open;
use super::plan::{RunOptions, default_out};
use super::result::{RunResult, StageRun};
use super::store::{self, names::SUMMARY};
use crate::study::ValidStudy;

/// Run (or resume) a validated study into `opts.out`: every sample of every case (or of
/// `opts.case`, or of `opts.shard`) computed and saved, each case analysed once, the
/// representatives of each case simulated again for their traces, summary.json and
/// provenance.json written; then, with [`RunOptions::drift`], the drift stages of a drift
/// study ([`RunResult::stages`]), their figures added to the summary once every stage of
/// a whole run is complete. The report is not written here: the caller renders the result
/// (the report layer's `render`) and saves it.
pub fn run(study: &ValidStudy, opts: &RunOptions) -> Result<RunResult, RunError> {
    let mut result = run_cases(study, opts, None)?;
    if opts.drift && study.study.drift.is_some() {
        result.stages = drift::run_stages(study, opts, None)?;
        if !result.stages.is_empty() && result.summary.shard.is_none() {
            drift::add_to_summary(study, &result.out)?;
            result.summary = store::read_json(&result.out.join(SUMMARY), "run summary")?;
        }
    }
    Ok(result)
}

/// One stage (≥ 1) of the drift cases (`wearwork run --stage S`); the result of the whole
/// run folder (opened again) once every stage of a whole (not shard) run is complete and
/// its figures were added to the summary, for the report.
pub fn run_stage(
    study: &ValidStudy,
    opts: &RunOptions,
    stage: u32,
) -> Result<(Vec<StageRun>, Option<RunResult>), RunError> {
    let stages = drift::run_stages(study, opts, Some(stage))?;
    let dir = opts
        .out
        .clone()
        .unwrap_or_else(|| default_out(study, opts.shard));
    let complete = opts.shard.is_none()
        && dir.join(SUMMARY).is_file()
        && !drift::add_to_summary(study, &dir)?.is_empty();
    let result = if complete { Some(open(&dir)?) } else { None };
    Ok((stages, result))
}
