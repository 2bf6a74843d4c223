//! The end a run, a merge and an opened folder share: from each case's identity and
//! analysed samples, the test planning added to the cases' summaries, the scorecard of
//! the study's expectations, the sweeps' tables and summary.json (a new summary: a run or
//! a merge; an opened folder keeps its own, its scorecard measured again), the data
//! dictionary written, and each case with a section resolved into its result with its
//! representatives' motions ([`case_result`]).

use super::RunError;
use super::result::{CaseResult, RunResult, RunTiming, case_result, has_section};
use super::store::{self, CaseIdentity, CaseSummary, ModelKind, Provenance, Shard, Summary};
use super::summary::{Analysed, add_planning, plan_case, scorecard, sweeps};
use crate::dynamics::LaneKernel;
use crate::study::ValidStudy;
use std::path::PathBuf;
use std::sync::Arc;

/// What a new summary.json says besides its cases.
pub(super) struct Head {
    /// SHA-256 of the study file as given.
    pub(super) study_sha256: String,
    /// SHA-256 of the study as run.
    pub(super) study_as_run_sha256: String,
    /// The first case's design.
    pub(super) design: String,
    /// The first case's seed.
    pub(super) seed: u64,
    /// The `--set` overrides as typed.
    pub(super) overrides: Vec<String>,
    /// The shard, if one.
    pub(super) shard: Option<Shard>,
}

/// The summary a result ends with.
pub(super) enum Summarised {
    /// A new one (a run, a merge): every case's summary in order, the rest computed here.
    New(Head, Vec<CaseSummary>),
    /// The folder's own (an opened folder): only its scorecard is measured again.
    Saved(Summary),
}

/// Everything the end starts from.
pub(super) struct Ending {
    /// The run folder.
    pub(super) out: PathBuf,
    /// The study as run, validated (its cases resolved).
    pub(super) study: ValidStudy,
    /// Each case's identity and analysed samples (None: a shard's), in the summary's
    /// order (an opened folder: only the cases read again).
    pub(super) cases: Vec<(CaseIdentity, Option<Analysed>)>,
    /// The summary.
    pub(super) summary: Summarised,
    /// The representatives' motions are simulated (not for a shard or a drift stage).
    pub(super) traces: bool,
    /// A whole run (not a shard): the scorecard and the sweeps are made.
    pub(super) whole: bool,
    /// The lane kernel of the representatives' motions.
    pub(super) kernel: LaneKernel,
    /// The run's thread pool (None: the global one, one case after the other).
    pub(super) pool: Option<Arc<rayon::ThreadPool>>,
}

/// The end computed: nothing written yet.
pub(super) struct Settled {
    out: PathBuf,
    study: ValidStudy,
    /// Whether the summary is new (it and the dictionary are then written).
    new: bool,
    summary: Summary,
    ids: Vec<CaseIdentity>,
    results: Vec<CaseResult>,
    /// The repeats simulated here (`repeats.csv` of a case: path, bytes).
    repeats: Vec<(PathBuf, Vec<u8>)>,
    /// The cases that have a repeats.csv (simulated here or read), for the dictionary.
    repeat_cases: Vec<String>,
}

/// What a result says of the invocation that made it.
pub(super) struct Record {
    /// The study file as given (a run folder's `study-original.yaml`).
    pub(super) original: String,
    /// provenance.json (None for a folder without one).
    pub(super) provenance: Option<Provenance>,
    /// The study's own report template, if it has one.
    pub(super) template: Option<String>,
    /// The date the report gives for itself.
    pub(super) report_date: String,
    /// Samples computed by this invocation.
    pub(super) computed: u64,
    /// Worker threads of this invocation (0: none).
    pub(super) threads: usize,
    /// Wall time of this invocation (s; NaN: none).
    pub(super) wall_s: f64,
    /// The cases of a folder written by another build whose statistics this build computed
    /// again from the samples (what differed, in words; empty: none).
    pub(super) recomputed: Vec<String>,
    /// Where that time went.
    pub(super) timing: RunTiming,
}

/// The end of a merge and of an opened folder: [`settle`], the new summary and the
/// dictionary written, the result.
pub(super) fn conclude(e: Ending, record: Record) -> Result<RunResult, RunError> {
    let settled = settle(e)?;
    settled.write()?;
    Ok(settled.into_result(record))
}

/// The planning, the scorecard, the sweeps, the summary and the cases' results, computed
/// (nothing is written: a run computes this on a thread it may leave behind on Ctrl-C).
pub(super) fn settle(e: Ending) -> Result<Settled, RunError> {
    let Ending {
        out,
        study,
        cases,
        summary,
        traces,
        whole,
        kernel,
        pool,
    } = e;
    let (ids, analysed): (Vec<CaseIdentity>, Vec<Option<Analysed>>) = cases.into_iter().unzip();
    let with: Vec<CaseIdentity> = ids
        .iter()
        .zip(&analysed)
        .filter(|(_, a)| a.is_some())
        .map(|(id, _)| id.clone())
        .collect();
    let mut analysed: Vec<Analysed> = analysed.into_iter().flatten().collect();
    let expect = &study.study.expect;
    let mut repeats = Vec::new();
    let mut repeat_cases = Vec::new();
    let (new, summary) = match summary {
        Summarised::New(head, mut cases) => {
            if traces && whole {
                // a random drive of one realisation per set: its repeats, and their share
                for (id, a) in with.iter().zip(&analysed) {
                    let rc = &study.cases[study.case_index(&id.case)?];
                    let Some(r) = on(pool.as_deref(), || {
                        super::repeats::repeats(&out, rc, id, kernel)
                    })?
                    else {
                        continue;
                    };
                    if let Some(c) = cases.iter_mut().find(|c| c.name == id.case) {
                        c.realisation_share = super::summary::repeats_share(id, a, &r.rows);
                    }
                    repeat_cases.push(id.case.clone());
                    repeats.extend(r.write);
                }
            }
            if ModelKind::of(&study.study.model).is_wear_rate() {
                on(pool.as_deref(), || {
                    add_planning(&study.study, &mut analysed, &mut cases)
                });
            }
            let expectations = if whole {
                on(pool.as_deref(), || scorecard(expect, &analysed))
            } else {
                None
            };
            let sweeps = if whole {
                sweeps(&study.study, &cases)
            } else {
                Vec::new()
            };
            let summary = Summary {
                format: store::FORMAT,
                study: study.study.name.clone(),
                study_sha256: head.study_sha256,
                study_as_run_sha256: head.study_as_run_sha256,
                design: head.design,
                seed: head.seed,
                overrides: head.overrides,
                shard: head.shard,
                cases,
                expectations,
                sweeps,
                dt_chosen: study.study.time.dt_chosen.clone(),
            };
            (true, summary)
        }
        Summarised::Saved(mut summary) => {
            // the report's planning figures (the summary read has their numbers)
            for a in analysed
                .iter_mut()
                .filter(|a| has_section(&study.study, &a.name))
            {
                plan_case(&study.study, a);
            }
            // the scorecard measured again on the saved samples, so that it reflects this
            // program's analysis (`regress DIR` after a change of the analysis)
            if !expect.is_empty() {
                summary.expectations = scorecard(expect, &analysed);
            }
            (false, summary)
        }
    };
    let results = if traces {
        results(&study, with, analysed, kernel, pool.as_deref())?
    } else {
        Vec::new()
    };
    Ok(Settled {
        out,
        study,
        new,
        summary,
        ids,
        results,
        repeats,
        repeat_cases,
    })
}

/// `f` on `pool` when given.
fn on<R: Send>(pool: Option<&rayon::ThreadPool>, f: impl FnOnce() -> R + Send) -> R {
    match pool {
        Some(p) => p.install(f),
        None => f(),
    }
}

/// The results of the cases with a section (not a sweep's grid point): each resolved
/// case of the study as run with its representatives' motions (side by side on `pool`
/// when given, each case simulating its representatives in one lane batch).
fn results(
    study: &ValidStudy,
    ids: Vec<CaseIdentity>,
    analysed: Vec<Analysed>,
    kernel: LaneKernel,
    pool: Option<&rayon::ThreadPool>,
) -> Result<Vec<CaseResult>, RunError> {
    let mut todo = Vec::new();
    for (id, a) in ids.into_iter().zip(analysed) {
        if has_section(&study.study, &id.case) {
            let rc = Arc::clone(&study.cases[study.case_index(&id.case)?]);
            todo.push((rc, id, a));
        }
    }
    Ok(match pool {
        Some(p) => p.install(|| {
            use rayon::prelude::*;
            todo.into_par_iter()
                .map(|(rc, id, a)| case_result(rc, id, a, kernel))
                .collect()
        }),
        None => todo
            .into_iter()
            .map(|(rc, id, a)| case_result(rc, id, a, kernel))
            .collect(),
    })
}

impl Settled {
    /// A new summary written, with the data dictionary beside the data (summary.json,
    /// DIR/columns.json and each case's columns.json).
    pub(super) fn write(&self) -> Result<(), RunError> {
        for (path, bytes) in &self.repeats {
            store::write_atomic(path, bytes)?;
        }
        if self.new {
            let ids: Vec<&CaseIdentity> = self.ids.iter().collect();
            store::dictionary::write(&self.out, &self.summary, &ids, &self.repeat_cases)?;
        }
        Ok(())
    }

    /// The result.
    pub(super) fn into_result(self, r: Record) -> RunResult {
        RunResult {
            out: self.out,
            original: r.original,
            study: self.study,
            summary: self.summary,
            cases: self.results,
            provenance: r.provenance,
            template: r.template,
            report_date: r.report_date,
            computed: r.computed,
            threads: r.threads,
            wall_s: r.wall_s,
            timing: r.timing,
            stages: Vec::new(),
            recomputed: r.recomputed,
        }
    }
}
