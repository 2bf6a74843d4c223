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
    // `time.dt: auto`: the step chosen first (or the one the folder records)
    let chosen = super::dtauto::for_run(study, opts)?;
    let study = chosen.as_ref().map_or(study, |(s, _)| s);
    let with_pilot;
    let opts = match &chosen {
        Some((_, secs)) => {
            with_pilot = RunOptions {
                dt_pilot_s: *secs,
                ..opts.clone()
            };
            &with_pilot
        }
        None => opts,
    };
    // the study as run, checked to resolve to these cases (before anything is written)
    let as_run = study.as_run()?;
    let mut result = run_cases(study, &as_run, opts, None)?;
    if opts.drift && study.study.drift.is_some() {
        result.stages = drift::run_stages(study, &as_run, opts, None)?;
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
    let chosen = super::dtauto::for_run(study, opts)?;
    let study = chosen.as_ref().map_or(study, |(s, _)| s);
    let stages = drift::run_stages(study, &study.as_run()?, opts, Some(stage))?;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::{Overrides, load_file};

    fn out(name: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("wearwork-run-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    /// A run says where its time went (no process-wide record of the last run), and a
    /// drift study run with `drift` runs its stages after stage 0 and adds their figures
    /// to the summary; without, stage 0 alone.
    #[test]
    fn the_run_runs_the_stages_and_times_itself() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let s = load_file(&root.join("studies/drift.yaml"))
            .unwrap()
            .validate(&Overrides::none())
            .unwrap();
        let dir = out("drift");
        let opts = RunOptions {
            case: Some("case1".into()),
            samples: Some(3),
            threads: Some(1),
            out: Some(dir.clone()),
            ..Default::default()
        };
        let plain = run(&s, &opts).unwrap();
        assert!(plain.stages.is_empty());
        let t = plain.timing;
        assert!(
            t.start_s >= 0.0 && t.samples_s >= 0.0 && t.tail_s >= 0.0,
            "{t:?}"
        );
        assert!(
            t.start_s + t.samples_s + t.tail_s <= plain.wall_s + 1e-9,
            "{t:?}"
        );
        let _ = std::fs::remove_dir_all(&dir);
        let r = run(
            &s,
            &RunOptions {
                drift: true,
                ..opts
            },
        )
        .unwrap();
        let stages: Vec<u32> = r.stages.iter().map(|st| st.stage).collect();
        let n = s.study.drift.as_ref().unwrap().stages;
        assert_eq!(stages, (1..n).collect::<Vec<_>>());
        assert!(
            r.stages
                .iter()
                .all(|st| st.computed == 3 && st.case == "case1")
        );
        let c = r.summary.cases.iter().find(|c| c.name == "case1").unwrap();
        assert!(c.drift.is_some(), "the case has no drift figures: {c:?}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
