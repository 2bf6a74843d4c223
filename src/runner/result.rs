//! What a run (or a merge, or a saved run folder) gives its caller: the study as run,
//! each case's identity, analysed samples and the motions of its representative samples,
//! the summary and the provenance. The report renders this without reading a file or
//! computing anything (the report layer's `render`).

use super::store::{CaseIdentity, Provenance, Summary};
use super::summary::Analysed;
use crate::analysis::verdict::Representative;
use crate::analysis::whirl::{self, Sense, WhirlCheck};
use crate::dynamics::{self, LaneKernel, Params, VecHistory};
use crate::study::{ResolvedCase, ValidStudy, planning};
use std::path::PathBuf;
use std::sync::Arc;

/// Everything a run did and found.
pub struct RunResult {
    /// The run folder.
    pub out: PathBuf,
    /// The study as run (a run folder's `study.yaml`: every override applied), validated:
    /// its cases resolved, its plausibility warnings ([`ValidStudy::warnings`]).
    pub study: ValidStudy,
    /// The study file as given (a run folder's `study-original.yaml`), with its comments.
    pub original: String,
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
    /// Where that time went (all zero for a folder opened or merged).
    pub timing: RunTiming,
    /// The wear-drift stages this invocation ran after the ordinary run (a drift study run
    /// with [`super::RunOptions::drift`]), in order.
    pub stages: Vec<StageRun>,
    /// A saved folder written by another build: the cases whose statistics this build
    /// computed again from the samples, with what differed (empty: none; `sign` refuses a
    /// folder with any, `report` says so).
    pub recomputed: Vec<String>,
}

/// Where the wall time of a run went (s), for `wearwork bench`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RunTiming {
    /// From the start of the run until the first samples are handed to the workers
    /// (planning, checks of the saved work, the files written first).
    pub start_s: f64,
    /// From then until the last sample is in.
    pub samples_s: f64,
    /// From the last sample to the result: the statistics not yet done, the test planning
    /// and scorecard, the representatives' motions and the whirl check, summary.json and
    /// the data dictionary (the serial tail of a run).
    pub tail_s: f64,
    /// CPU time of every thread of the process during the tail (s; NaN where the
    /// platform does not say): on a loaded machine, the work the tail did.
    pub tail_cpu_s: f64,
    /// Cases whose statistics the pool's workers ran between batches, while later cases
    /// simulated (at most all but the last; the rest run after the last sample).
    pub analysed_early: usize,
}

/// What one wear-drift stage run did.
#[derive(Debug, Clone)]
pub struct StageRun {
    /// The case.
    pub case: String,
    /// The stage (≥ 1).
    pub stage: u32,
    /// Its run folder.
    pub dir: PathBuf,
    /// Samples computed by this invocation.
    pub computed: u64,
    /// Wall time (s).
    pub wall_s: f64,
    /// Threads.
    pub threads: usize,
}

/// One case of a run, analysed.
pub struct CaseResult {
    /// The case resolved with the run's overrides (the study as run's).
    pub rc: Arc<ResolvedCase>,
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
    /// What the drive figure draws (a random or harmonic force; the rig only).
    pub drive: Option<super::drive_data::DriveData>,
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
    /// The wear specimen's shape (what the orbit figure draws).
    pub shape: crate::dynamics::params::Shape,
    /// The tube at each support besides the wear specimen ([`Params::others`]' order):
    /// one orbit panel each in the report. Empty until the kernel's history records the
    /// displacement at every support (issue 31: the kernel fills it).
    pub others: Vec<SupportMotion>,
}

/// The tube's displacement at one support besides the wear specimen, with that
/// support's geometry.
pub struct SupportMotion {
    /// The support's name.
    pub name: String,
    /// Displacement at the support in x (m), at the times of [`Motion::t`].
    pub ux: Vec<f64>,
    /// Displacement at the support in y (m).
    pub uy: Vec<f64>,
    /// Its centre offset (m).
    pub support_x: f64,
    /// Its centre offset (m).
    pub support_y: f64,
    /// Its clearance c = g/2 (m).
    pub clearance: f64,
    /// Its shape.
    pub shape: crate::dynamics::params::Shape,
}

/// Drive cycles of a representative's trace (the end of the simulated time).
pub const TRACE_CYCLES: f64 = 4.0;

/// History rows of a trace.
pub const TRACE_ROWS: usize = 2000;

/// The representatives' motions, simulated again side by side in one lane batch on a
/// kernel of `kernel`'s instruction set or a narrower one
/// ([`dynamics::simulate_batch_history`]: each lane's history is bit for bit the one
/// the sample alone gives), each with a history of its last [`TRACE_CYCLES`] drive cycles.
/// Their inputs are the design's exact (SI) values for their indices (`plan`: the case's
/// sampling plan), not the saved ones converted back from their display units, so each
/// motion is the sample's own.
pub fn traces(
    rc: &ResolvedCase,
    plan: &crate::sampling::Plan,
    reps: &[Representative],
    kernel: LaneKernel,
    realisations: u64,
) -> Vec<Trace> {
    let mut u = vec![0.0; rc.vars.len()];
    let params: Vec<Result<Params, String>> = reps
        .iter()
        .map(|r| {
            let (set, real) = (r.index / realisations, r.index % realisations);
            plan.point(set, &mut u);
            let values: Vec<f64> = rc
                .vars
                .iter()
                .zip(&u)
                .map(|(v, &x)| v.dist.quantile(x))
                .collect();
            // the representative's own realisation of a random drive
            rc.params(&values).map(|mut p| {
                p.drive.set_run(set, real);
                p
            })
        })
        .collect();
    let ok: Vec<&Params> = params.iter().filter_map(|p| p.as_ref().ok()).collect();
    let mut hists: Vec<VecHistory> = ok
        .iter()
        .map(|p| {
            let from = (p.time.t_end - TRACE_CYCLES / p.drive.f_hz()).max(0.0);
            VecHistory::new(p, from, p.time.t_end, TRACE_ROWS)
        })
        .collect();
    let mut runs = dynamics::simulate_batch_history(kernel.isa(), &ok, &mut hists)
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
                        shape: p.contact.shape,
                        others: p
                            .others
                            .iter()
                            .take(dynamics::history::OTHER_SUPPORTS)
                            .enumerate()
                            .map(|(s, o)| SupportMotion {
                                name: o.name.clone(),
                                ux: h.rows.iter().map(|r| r.others[s].0).collect(),
                                uy: h.rows.iter().map(|r| r.others[s].1).collect(),
                                support_x: o.contact.x0,
                                support_y: o.contact.y0,
                                clearance: o.contact.clearance(),
                                shape: o.contact.shape,
                            })
                            .collect(),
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
/// motions are simulated here (the rig only), on `kernel` or a narrower one.
pub fn case_result(
    rc: Arc<ResolvedCase>,
    id: CaseIdentity,
    analysed: Analysed,
    kernel: LaneKernel,
) -> CaseResult {
    let mut whirl = None;
    let traces = if id.model.is_wear_rate() {
        // the case's sampling plan (a Saltelli design counts its base points)
        let dims = rc.vars.len();
        let base = match id.design {
            crate::sampling::Design::Saltelli => id.samples / (dims as u64 + 2),
            // N parameter sets (the runs are N × R)
            _ => id.sets(),
        };
        let plan = crate::sampling::Plan::new(id.design, id.seed, dims, base);
        if let Ok(plan) = &plan {
            whirl = whirl_check(&rc, plan, &analysed, id.r());
        }
        match plan {
            // the representatives simulated side by side in one lane batch, in order
            Ok(plan) => traces(
                &rc,
                &plan,
                &analysed.analysis.representatives,
                kernel,
                id.r(),
            ),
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
    let drive = if id.model.is_wear_rate() {
        super::drive_data::drive_data(&rc)
    } else {
        None
    };
    CaseResult {
        rc,
        id,
        analysed,
        traces,
        whirl,
        drive,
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
    realisations: u64,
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
                let (set, real) = (index / realisations, index % realisations);
                plan.point(set, u);
                let values: Vec<f64> = rc
                    .vars
                    .iter()
                    .zip(u.iter())
                    .map(|(v, &x)| v.dist.quantile(x))
                    .collect();
                rc.params(&values).ok().and_then(|mut p| {
                    p.drive.set_run(set, real);
                    predicted_whirl_n(&p, turns)
                })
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
pub fn has_section(study: &crate::study::Study, case: &str) -> bool {
    planning::point_of(study, case).is_none()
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
