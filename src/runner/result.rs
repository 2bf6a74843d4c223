//! What a run (or a merge, or a saved run folder) gives its caller: the study as run,
//! each case's identity, analysed samples and the motions of its representative samples,
//! the summary and the provenance. The report renders this without reading a file or
//! computing anything (the report layer's `render`).

use super::RunError;
use super::store::{CaseIdentity, Provenance, SavedRun, Summary};
use super::summary::{Analysed, analyse_case, scorecard_of};
use crate::analysis::verdict::Representative;
use crate::analysis::whirl::{self, Sense, WhirlCheck};
use crate::dynamics::{self, Params, VecHistory};
use crate::rig::ModalBasis;
use crate::study::{LoadedStudy, ResolvedCase, build_basis, planning};
use std::path::PathBuf;

/// Everything a run did and found.
pub struct RunResult {
    /// The run folder.
    pub out: PathBuf,
    /// The study as run (a run folder's `study.yaml`: every override applied).
    pub study: LoadedStudy,
    /// The study file as given (a run folder's `study-original.yaml`), with its comments.
    pub original: String,
    /// The modal basis of the study as written (the rig; None for an analytic model).
    pub basis: Option<ModalBasis>,
    /// summary.json.
    pub summary: Summary,
    /// The cases that get a full section in the report (every case but sweep grid
    /// points), in the summary's order; empty for a shard.
    pub cases: Vec<CaseResult>,
    /// provenance.json (None for a saved folder without one).
    pub provenance: Option<Provenance>,
    /// The study's own report template, if it has one.
    pub template: Option<String>,
    /// The date the report gives for itself: the run's (last invocation's) date, or, for
    /// a folder without one (a merge), when the result was made.
    pub report_date: String,
    /// Samples computed in this invocation (resume: only the missing ones).
    pub computed: u64,
    /// Worker threads of this invocation.
    pub threads: usize,
    /// Wall time of this invocation (s).
    pub wall_s: f64,
}

/// One case of a run, analysed.
pub struct CaseResult {
    /// The case resolved with the run's overrides.
    pub rc: ResolvedCase,
    /// What its saved samples are.
    pub id: CaseIdentity,
    /// Its samples and their analysis.
    pub analysed: Analysed,
    /// The motion of each representative sample (A, B, C, …), in the analysis' order; for
    /// the rig only.
    pub traces: Vec<Trace>,
    /// The simulated mean normal force of the case's rubbing samples beside the whirl
    /// force balance's prediction (`analysis::whirl`); None without rubbing samples.
    pub whirl: Option<WhirlCheck>,
}

/// The last drive cycles of one representative sample, simulated again from its inputs.
pub struct Trace {
    /// The representative (label, role, index, W̄, regime, inputs).
    pub representative: Representative,
    /// The simulated history (empty with a note when it could not be simulated).
    pub motion: Result<Motion, String>,
}

/// A simulated history of the contact point: what the orbit and force figures draw.
pub struct Motion {
    /// Time (s).
    pub t: Vec<f64>,
    /// Contact-point displacement in x (m).
    pub ux: Vec<f64>,
    /// Contact-point displacement in y (m).
    pub uy: Vec<f64>,
    /// Normal contact force (N).
    pub f_n: Vec<f64>,
    /// Support centre offset (m).
    pub support_x: f64,
    /// Support centre offset (m).
    pub support_y: f64,
    /// Radial clearance c = g/2 (m).
    pub clearance: f64,
}

/// Drive cycles of a representative's trace (the end of the simulated time).
pub const TRACE_CYCLES: f64 = 4.0;

/// History rows of a trace.
pub const TRACE_ROWS: usize = 2000;

/// The representatives' motions, simulated again side by side in one lane batch
/// ([`dynamics::simulate_batch_history`]: each lane's history is bit for bit the one the
/// sample alone gives), each with a history of its last [`TRACE_CYCLES`] drive cycles.
/// Their inputs are the design's exact (SI) values for their indices (`plan`: the case's
/// sampling plan), not the saved ones converted back from their display units, so each
/// motion is the sample's own.
pub fn traces(
    rc: &ResolvedCase,
    plan: &crate::sampling::Plan,
    reps: &[Representative],
) -> Vec<Trace> {
    let mut u = vec![0.0; rc.vars.len()];
    let params: Vec<Result<Params, String>> = reps
        .iter()
        .map(|r| {
            plan.point(r.index, &mut u);
            let values: Vec<f64> = rc
                .vars
                .iter()
                .zip(&u)
                .map(|(v, &x)| v.dist.quantile(x))
                .collect();
            rc.params(&values)
        })
        .collect();
    let ok: Vec<&Params> = params.iter().filter_map(|p| p.as_ref().ok()).collect();
    let mut hists: Vec<VecHistory> = ok
        .iter()
        .map(|p| {
            let from = (p.time.t_end - TRACE_CYCLES / p.drive.f_hz).max(0.0);
            VecHistory::new(p, from, p.time.t_end, TRACE_ROWS)
        })
        .collect();
    let mut runs = dynamics::simulate_batch_history(&ok, &mut hists)
        .into_iter()
        .zip(hists);
    reps.iter()
        .zip(&params)
        .map(|(r, p)| {
            let motion = match p {
                Err(m) => Err(m.clone()),
                Ok(p) => match runs.next() {
                    Some((Ok(_), h)) => Ok(Motion {
                        t: h.rows.iter().map(|r| r.t).collect(),
                        ux: h.rows.iter().map(|r| r.ux).collect(),
                        uy: h.rows.iter().map(|r| r.uy).collect(),
                        f_n: h.rows.iter().map(|r| r.f_n).collect(),
                        support_x: p.contact.x0,
                        support_y: p.contact.y0,
                        clearance: p.contact.clearance(),
                    }),
                    Some((Err(e), _)) => Err(e.to_string()),
                    None => unreachable!("one run per simulated representative"),
                },
            };
            Trace {
                representative: r.clone(),
                motion,
            }
        })
        .collect()
}

/// A case's result from its resolved case and analysed samples: the representatives'
/// motions are simulated here (the rig only).
pub fn case_result(rc: ResolvedCase, id: CaseIdentity, analysed: Analysed) -> CaseResult {
    let mut whirl = None;
    let traces = if id.model.is_wear_rate() {
        // the case's sampling plan (a Saltelli design counts its base points)
        let dims = rc.vars.len();
        let base = match id.design {
            crate::sampling::Design::Saltelli => id.samples / (dims as u64 + 2),
            _ => id.samples,
        };
        let plan = crate::sampling::Plan::new(id.design, id.seed, dims, base);
        if let Ok(plan) = &plan {
            whirl = whirl_check(&rc, plan, &analysed);
        }
        match plan {
            // the representatives simulated side by side in one lane batch, in order
            Ok(plan) => traces(&rc, &plan, &analysed.analysis.representatives),
            Err(m) => analysed
                .analysis
                .representatives
                .iter()
                .map(|r| Trace {
                    representative: r.clone(),
                    motion: Err(m.clone()),
                })
                .collect(),
        }
    } else {
        Vec::new()
    };
    CaseResult {
        rc,
        id,
        analysed,
        traces,
        whirl,
    }
}

/// The whirl check of a case's rubbing samples: each one's simulated mean normal force
/// over all time against `analysis::whirl`'s prediction for its exact inputs (the
/// design's SI values for its index, as [`trace`] takes them), in the sense its orbit
/// turns. None without rubbing samples (or without the rig's outputs).
fn whirl_check(
    rc: &ResolvedCase,
    plan: &crate::sampling::Plan,
    analysed: &Analysed,
) -> Option<WhirlCheck> {
    use rayon::prelude::*;
    let s = &analysed.samples;
    let regimes = s.regimes.as_ref()?;
    if analysed.whirl_outputs.len() != s.index.len() {
        return None;
    }
    let rubbing = dynamics::Regime::Rubbing.as_str();
    let known = |k: usize| analysed.whirl_predicted.get(k).copied().flatten();
    let todo: Vec<(usize, u64, f64, f64)> = s
        .index
        .iter()
        .zip(regimes)
        .zip(&analysed.whirl_outputs)
        .enumerate()
        .filter(|(_, ((_, regime), _))| *regime == rubbing)
        .map(|(k, ((index, _), &(f_all, turns)))| (k, *index, f_all, turns))
        .collect();
    let sim: Vec<f64> = todo.iter().map(|t| t.2).collect();
    // the run's own predictions where it made them; the others (a saved run's samples)
    // from the sample's parameters, rebuilt on the thread pool; in sample order
    let pred: Vec<Option<f64>> = todo
        .par_iter()
        .map_init(
            || vec![0.0; rc.vars.len()],
            |u, &(k, index, _, turns)| {
                if let Some(p) = known(k) {
                    return p;
                }
                plan.point(index, u);
                let values: Vec<f64> = rc
                    .vars
                    .iter()
                    .zip(u.iter())
                    .map(|(v, &x)| v.dist.quantile(x))
                    .collect();
                rc.params(&values)
                    .ok()
                    .and_then(|p| predicted_whirl_n(&p, turns))
            },
        )
        .collect();
    whirl::check(&sim, &pred)
}

/// The whirl force balance's mean normal force (N) of a sample with parameters `p` whose
/// orbit turns `turns` times per drive cycle (the sense of its whirl), None without a
/// solution ([`whirl::predicted_whirl_normal_force`]).
pub fn predicted_whirl_n(p: &dynamics::Params, turns: f64) -> Option<f64> {
    whirl::predicted_whirl_normal_force(
        &p.basis,
        &p.drive,
        &p.contact,
        p.friction.mu_d,
        Sense::of_turns(turns),
    )
    .map(|w| w.total_n)
}

/// Whether a case of the study gets a full section (a sweep's grid point does not: it is
/// a row of its sweep's table).
pub fn has_section(study: &LoadedStudy, case: &str) -> bool {
    planning::point_of(&study.study, case).is_none()
}

/// The modal basis of the study as written (None for an analytic model).
pub fn study_basis(study: &LoadedStudy) -> Result<Option<ModalBasis>, RunError> {
    if study.study.model.inputs().is_some() {
        return Ok(None);
    }
    build_basis(&study.study)
        .map(Some)
        .map_err(|(p, m)| RunError::Options(format!("`{p}`: {m}")))
}

/// The date a folder's report gives for itself, from its provenance.json only, so that
/// the report rendered again from the folder is the same file (`wearwork verify` renders a
/// signed report again and compares it byte for byte): the run's (last invocation's)
/// date; for a merged folder, the latest date of its shards' invocations; "an unknown
/// date" without either.
pub fn report_date(p: Option<&Provenance>) -> String {
    p.and_then(|p| {
        p.date_utc.clone().or_else(|| {
            p.shards
                .iter()
                .flat_map(|s| s.invocations.iter().map(|i| i.date_utc.clone()))
                .max()
        })
    })
    .unwrap_or_else(|| "an unknown date".to_string())
}

/// The result of a saved run folder: its cases analysed (once) and their representatives
/// simulated again, for `report`, `regress` and `calibrate`.
pub fn open(dir: &std::path::Path) -> Result<RunResult, RunError> {
    from_saved(super::store::load_run(dir)?)
}

/// [`open`] on a folder already read.
pub fn from_saved(saved: SavedRun) -> Result<RunResult, RunError> {
    let SavedRun {
        dir,
        study,
        original,
        mut summary,
        provenance,
        template,
        cases: saved_cases,
    } = saved;
    let expect = &study.study.expect;
    let mut cases = Vec::new();
    // the cases that only the scorecard reads (sweep grid points)
    let mut others = Vec::new();
    for sc in saved_cases {
        let section = has_section(&study, &sc.id.case);
        if !section && expect.is_empty() {
            continue;
        }
        // the study as run: its case's analysis settings are the run.json's
        let rc = if section {
            Some(study.case(&sc.id.case, &[])?)
        } else {
            None
        };
        if let Some(rc) = &rc {
            super::recheck::check_settings(&dir, &sc.id, &rc.study.analysis)?;
        }
        let (again, analysed) = analyse_case(&sc.id, &sc.rows);
        drop(sc.rows);
        // summary.json is what the samples give (a forged verdict or mean is refused)
        if let Some(saved) = summary.cases.iter().find(|c| c.name == again.name) {
            super::recheck::check_case(&dir.join("summary.json"), saved, &again)?;
        }
        let Some(analysed) = analysed else { continue };
        if let Some(rc) = rc {
            // the study as run has the overrides applied already
            cases.push(case_result(rc, sc.id, analysed));
        } else {
            others.push(analysed);
        }
    }
    // the scorecard measured again on the saved samples, so that it reflects this
    // program's analysis (`regress DIR` after a change of the analysis)
    if !expect.is_empty() {
        let mut all: Vec<&Analysed> = cases.iter().map(|c| &c.analysed).collect();
        all.extend(&others);
        let order = |a: &&Analysed| summary.cases.iter().position(|c| c.name == a.name);
        all.sort_by_key(order);
        summary.expectations = scorecard_of(expect, &all);
    }
    let basis = study_basis(&study)?;
    let threads = provenance.as_ref().and_then(|p| p.threads).unwrap_or(0);
    let report_date = report_date(provenance.as_ref());
    let wall_s = provenance
        .as_ref()
        .and_then(|p| p.wall_time_s)
        .unwrap_or(f64::NAN);
    Ok(RunResult {
        out: dir,
        study,
        original,
        basis,
        summary,
        cases,
        provenance,
        template,
        report_date,
        computed: 0,
        threads,
        wall_s,
    })
}
