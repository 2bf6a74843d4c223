//! `wearwork run` (the default command): every sample of every case (or one), saved, and
//! the report.

use super::AppError;
use super::args::RunArgs;
use crate::runner::{self, Summary};
use crate::study::{Overrides, ValidStudy};
use std::fmt::Write as _;
use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

/// `wearwork run`: run the study (or one case, or one shard), print the summary to `out`
/// and write the report (not for a shard).
pub fn execute(args: &RunArgs, out: &mut impl Write) -> Result<ExitCode, AppError> {
    let s = super::load(&args.study)?;
    let overrides = Overrides::parse(&args.sets.sets)?;
    let shard = args
        .shard
        .as_deref()
        .map(|v| super::slurm::shard(v, &super::slurm::env))
        .transpose()?;
    // a SLURM task runs on the CPUs it was given; more threads than CPUs are clamped
    let threads = super::slurm::run_threads(args.threads.threads)?;
    let opts = runner::RunOptions {
        case: args.case.clone(),
        samples: args.sampling.samples,
        threads,
        out: args.output.out.clone(),
        resume: args.resume.resume,
        shard,
        progress: true,
        interrupt: Some(super::interrupt::on_ctrl_c()),
        kernel: None,
        // a wear-drift study: its stages, in order, after stage 0 (the ordinary run),
        // unless `--stage 0` asks for stage 0 alone
        drift: args.stage != Some(0),
        dt_pilot_s: None,
    };
    if args.stage == Some(0) && s.study.drift.is_none() {
        return Err(
            runner::RunError::Options("--stage: the study has no `drift:` block".into()).into(),
        );
    }
    // validated once, with the overrides; its plausibility warnings before anything runs
    let s = s.validate(&overrides)?;
    super::check::print_warnings(&s, args.case.as_deref());
    if let Some(stage) = args.stage
        && stage > 0
    {
        return run_stage(&s, &opts, stage, out);
    }
    let report = runner::run(&s, &opts)?;
    stage_lines(&report.stages, out)?;
    out.write_all(summary_text(&report.summary, &report.out).as_bytes())?;
    if report.summary.shard.is_none() {
        let html = super::save_report(&report)?;
        writeln!(out, "report: {}", html.display())?;
    }
    let several = report
        .summary
        .cases
        .iter()
        .any(|c| runs_per_set(c).is_some());
    writeln!(
        out,
        "{} {} computed in {:.1} s on {} thread{}",
        report.computed,
        if several { "runs" } else { "samples" },
        report.wall_s,
        report.threads,
        if report.threads == 1 { "" } else { "s" }
    )?;
    all_failed(&report.summary, &report.out)?;
    Ok(ExitCode::SUCCESS)
}

/// One line per drift stage run: its folder, samples computed and wall time (its cost).
fn stage_lines(stages: &[runner::StageRun], out: &mut impl Write) -> Result<(), AppError> {
    for st in stages {
        writeln!(
            out,
            "drift stage {} of case `{}` → {}: {} samples computed in {:.1} s on {} thread{}",
            st.stage,
            st.case,
            st.dir.display(),
            st.computed,
            st.wall_s,
            st.threads,
            if st.threads == 1 { "" } else { "s" }
        )?;
    }
    Ok(())
}

/// `run --stage S`: one stage of the drift cases; the report again once every stage of a
/// whole (not shard) run is complete.
fn run_stage(
    s: &ValidStudy,
    opts: &runner::RunOptions,
    stage: u32,
    out: &mut impl Write,
) -> Result<ExitCode, AppError> {
    let (stages, complete) = runner::run_stage(s, opts, stage)?;
    stage_lines(&stages, out)?;
    if let Some(report) = complete {
        let html = super::save_report(&report)?;
        writeln!(out, "every stage is complete; report: {}", html.display())?;
    }
    Ok(ExitCode::SUCCESS)
}

/// A case whose every sample failed (after the run folder is written): exit code 3.
pub fn all_failed(s: &Summary, out: &Path) -> Result<(), AppError> {
    let cases: Vec<String> = s
        .cases
        .iter()
        .filter(|c| c.done > 0 && c.failed == c.done)
        .map(|c| c.name.clone())
        .collect();
    if cases.is_empty() {
        Ok(())
    } else {
        Err(AppError::AllFailed {
            cases,
            dir: out.to_path_buf(),
        })
    }
}

/// A random-drive case's force realisations per parameter set R, when it ran R ≥ 2 of
/// them (its samples are then N × R runs; the summary keeps R, so a shard or a case
/// whose variance could not be split says runs too). One realisation per set with
/// repeated sets (the repeats' estimate) is samples, the repeats apart.
fn runs_per_set(c: &crate::runner::store::CaseSummary) -> Option<u64> {
    Some(c.realisations).filter(|&r| r >= 2 && c.samples.is_multiple_of(r))
}

/// What `run` and `merge` print: one block per case.
pub fn summary_text(s: &Summary, out: &Path) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "study `{}` → {}", s.study, out.display());
    // the file's hash as `sha256sum` gives it, and the study as run's when it differs
    let as_run = &s.study_as_run_sha256;
    if as_run.is_empty() || *as_run == s.study_sha256 {
        let _ = writeln!(o, "  study file as given (sha256sum): {}", s.study_sha256);
    } else {
        let _ = writeln!(o, "  study file as given (sha256sum): {}", s.study_sha256);
        let _ = writeln!(o, "  study as run (with overrides): {as_run}");
    }
    for c in &s.cases {
        let counted = match runs_per_set(c) {
            Some(r) => format!(
                "{} of {} runs ({} parameter sets × {r} force realisations, {} design, seed {})",
                c.done,
                c.samples,
                c.samples / r,
                c.design,
                c.seed
            ),
            None => format!(
                "{} of {} samples ({} design, seed {})",
                c.done, c.samples, c.design, c.seed
            ),
        };
        let _ = write!(o, "  {}: {counted}, {} failed", c.name, c.failed);
        if let Some(w) = &c.wbar_mw {
            let _ = write!(
                o,
                "; W̄ min {:.2} / median {:.2} / mean {:.2} / max {:.2} mW",
                w.min, w.median, w.mean, w.max
            );
        }
        o.push('\n');
        let regimes: Vec<String> = c
            .regimes
            .iter()
            .filter(|(_, f)| **f > 0.0)
            .map(|(r, f)| format!("{r} {:.0} %", 100.0 * f))
            .collect();
        if !regimes.is_empty() {
            let _ = writeln!(o, "    regimes: {}", regimes.join(", "));
        }
        if let Some(d) = &c.decision {
            // the report's summary line: the first failing reason (the first reason when
            // every rule passes)
            let word = d.verdict.words();
            match d.first_reason() {
                Some(r) => {
                    let _ = writeln!(o, "    verdict: {word}: {}", r.text);
                }
                None => {
                    let _ = writeln!(o, "    verdict: {word}");
                }
            }
        }
        if let Some(dv) = c.drift.as_ref().and_then(runner::DriftVerdict::of) {
            let _ = writeln!(o, "    over the planned test: {}", dv.sentence());
        }
    }
    if let Some(sc) = &s.expectations {
        let _ = writeln!(
            o,
            "published results: {} (`wearwork regress {}` for the table)",
            sc.summary_line(),
            out.display()
        );
    }
    o
}
