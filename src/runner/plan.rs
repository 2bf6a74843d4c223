//! What a run will do before it does it: the options, each case resolved and planned
//! (design, identity), the values of a sample's random variables, the output folder, and
//! the estimated duration.

use super::RunError;
use super::store::{CaseIdentity, ModelKind, Shard, csv, sha256_hex};
use crate::dynamics::{self, LaneKernel, Params};
use crate::sampling::Plan;
use crate::study::{LoadedStudy, ResolvedCase, ValidStudy};
use std::path::PathBuf;
use std::sync::Arc;

/// Most samples per case from `--samples`: the limit on `sampling.samples` in a study.
pub use crate::study::MAX_SAMPLES;

/// Options of `wearwork run` (`RunOptions { threads: Some(2), ..Default::default() }`;
/// the `--set` overrides are the study's: [`ValidStudy::overrides`]).
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Run only this case (default: every case).
    pub case: Option<String>,
    /// Samples per case (default: the study's `sampling.samples`).
    pub samples: Option<u64>,
    /// Worker threads (default: all cores).
    pub threads: Option<usize>,
    /// Output folder (default: [`default_out`]).
    pub out: Option<PathBuf>,
    /// Complete an interrupted run: compute only the missing samples.
    pub resume: bool,
    /// Run only this shard of the sample indices.
    pub shard: Option<Shard>,
    /// Show progress (and the estimated duration) on stderr.
    pub progress: bool,
    /// Set (by the application's Ctrl-C handler) to stop the run: the samples in progress
    /// are finished and saved, no new ones are started, and the run returns
    /// [`super::RunError::Interrupted`].
    pub interrupt: Option<&'static std::sync::atomic::AtomicBool>,
    /// The lane kernel the samples are simulated on (default: the fastest this processor
    /// runs, [`LaneKernel::best`]). Every kernel gives the same results bit for bit: this
    /// changes speed only (`wearwork bench` compares them).
    pub kernel: Option<LaneKernel>,
    /// After the ordinary run (stage 0), the wear-drift stages of a study with `drift:`,
    /// their figures added to the summary (`wearwork run`; `--stage 0`: false).
    pub drift: bool,
    /// A `time.dt: auto` study: the pilot's wall time (s) when this invocation chose the
    /// step (set by `runner::run`, recorded in provenance.json).
    pub dt_pilot_s: Option<f64>,
}

/// The default output folder: `reports/<study name>/` (a shard: `…/shard-I-of-N/`).
pub fn default_out(study: &LoadedStudy, shard: Option<Shard>) -> PathBuf {
    let base = PathBuf::from("reports").join(&study.study.name);
    match shard {
        Some(s) => base.join(format!("shard-{}-of-{}", s.index, s.count)),
        None => base,
    }
}

/// A change of each sample's inputs or parameters before it runs, made by the run's
/// caller: a wear-drift stage widens each sample's gap by its own wear in the stages
/// before ([`super::drift`]). The run itself knows nothing of why.
pub trait SampleHook: Send + Sync {
    /// The inputs of analytic sample `index` (its random variables' values, each in its
    /// own unit), changed in place; an error fails the sample with this message.
    fn inputs(&self, index: u64, x: &mut [f64]) -> Result<(), String>;
    /// The parameters of rig sample `index`, changed in place; an error fails the sample.
    fn params(&self, index: u64, p: &mut Params) -> Result<(), String>;
}

/// A case prepared for running: resolved parameters, design and identity.
pub struct PreparedCase {
    /// The case, overrides applied and validated (the study's, not resolved again).
    pub rc: Arc<ResolvedCase>,
    /// Its sampling plan (design points).
    pub plan: Plan,
    /// Its identity, recorded in run.json (checked on resume and merge).
    pub id: CaseIdentity,
    /// The lane kernel its samples are simulated on ([`RunOptions::kernel`]).
    pub kernel: LaneKernel,
    /// The caller's change of each sample before it runs (None: the samples as the
    /// design gives them).
    pub hook: Option<Arc<dyn SampleHook>>,
}

/// Plan every case to run of a validated study (nothing is simulated or written).
pub fn prepare(study: &ValidStudy, opts: &RunOptions) -> Result<Vec<PreparedCase>, RunError> {
    // checked before planning (a plan of 0 or 10^11 samples fails or exhausts memory)
    match opts.samples {
        Some(0) => {
            return Err(RunError::Options(
                "--samples 0: at least one sample is needed".into(),
            ));
        }
        Some(n) if n > MAX_SAMPLES => {
            return Err(RunError::Options(format!(
                "--samples {n}: at most {MAX_SAMPLES} samples per case"
            )));
        }
        _ => {}
    }
    let chosen: Vec<&Arc<ResolvedCase>> = match &opts.case {
        Some(c) => vec![&study.cases[study.case_index(c)?]],
        None => study.cases.iter().collect(),
    };
    let kernel = match opts.kernel {
        Some(k) if !k.available() => {
            return Err(RunError::Options(k.isa().refusal().unwrap_or_else(|| {
                format!("this processor cannot run the {} kernel", k.name())
            })));
        }
        Some(k) => k,
        None => LaneKernel::best(),
    };
    let sha = sha256_hex(study.text.as_bytes());
    let mut out = Vec::new();
    for rc in chosen {
        let sampling = &rc.study.sampling;
        let n = opts.samples.unwrap_or(sampling.samples);
        let plan = Plan::new(sampling.design, sampling.seed, rc.vars.len(), n)
            .map_err(|m| RunError::Options(format!("case `{}`: {m}", rc.name)))?;
        let columns = csv::columns(rc);
        super::store::supports::check_columns(&super::store::supports::support_names(rc), &columns)
            .map_err(|m| RunError::Options(format!("case `{}`: {m}", rc.name)))?;
        let id = CaseIdentity {
            format: super::store::FORMAT,
            study: study.study.name.clone(),
            study_sha256: sha.clone(),
            case: rc.name.clone(),
            design: sampling.design,
            seed: sampling.seed,
            // N parameter sets × R realisations: the run's rows
            samples: plan.samples() * rc.realisations(),
            overrides: study.overrides.args().to_vec(),
            columns,
            variables: rc.vars.iter().map(|v| v.name.clone()).collect(),
            names: rc
                .names()
                .into_iter()
                .filter(|(n, _)| rc.vars.iter().any(|v| &v.name == n))
                .collect(),
            inputs: super::store::InputFile::of_case(rc),
            shard: opts.shard,
            analysis: rc.study.analysis.clone(),
            model: ModelKind::of(&rc.study.model),
            realisations: rc.realisations(),
        };
        out.push(PreparedCase {
            rc: Arc::clone(rc),
            plan,
            id,
            kernel,
            hook: None,
        });
    }
    // the run's work in all (validation checked the study's own counts; --samples may
    // ask for more)
    if let Some(n) = opts.samples {
        let totals: Vec<(u64, u64)> = out
            .iter()
            .map(|pc| {
                let steps = if pc.rc.study.model.inputs().is_some() {
                    0
                } else {
                    pc.rc.nominal_params().time.steps().0 as u64
                };
                (pc.id.samples, steps)
            })
            .collect();
        crate::study::study_totals(&totals)
            .map_err(|m| RunError::Options(format!("--samples {n}: {m}")))?;
    }
    Ok(out)
}

/// The values of the random variables of sample (run) `index` (each in its own unit): its
/// parameter set's, the design's point index / R.
pub fn sample_values(pc: &PreparedCase, index: u64) -> Vec<f64> {
    set_values(pc, pc.id.run_of(index).0)
}

/// The values of the random variables of parameter set `set` (the design's point).
pub fn set_values(pc: &PreparedCase, set: u64) -> Vec<f64> {
    let mut u = vec![0.0; pc.rc.vars.len()];
    pc.plan.point(set, &mut u);
    pc.rc
        .vars
        .iter()
        .zip(&u)
        .map(|(v, &x)| v.dist.quantile(x))
        .collect()
}

/// Seconds one sample of a case takes on one thread: a short stretch of its nominal
/// simulation (at most [`PROBE_STEPS`] steps) is timed and scaled to the full length.
pub(super) fn sample_seconds(pc: &PreparedCase) -> f64 {
    if let Some(s) = super::store::hooks::sample_seconds() {
        return s;
    }
    let t0 = std::time::Instant::now();
    if pc.rc.study.model.inputs().is_some() {
        let x = vec![0.5; pc.rc.vars.len()];
        for _ in 0..100 {
            std::hint::black_box(pc.rc.study.model.evaluate(std::hint::black_box(&x)));
        }
        return t0.elapsed().as_secs_f64() / 100.0;
    }
    let mut p = pc.rc.nominal_params();
    let (steps, _) = p.time.steps();
    let probe = steps.clamp(1, PROBE_STEPS);
    p.time.t_end = p.time.dt * probe as f64;
    p.time.t_avg = 0.5 * p.time.t_end;
    let _ = dynamics::simulate(&p, &dynamics::Options::default(), &mut dynamics::NoHistory);
    let simulate = t0.elapsed().as_secs_f64() * steps as f64 / probe as f64;
    // a random variable that sets a `rig` value gives every sample its own modal basis:
    // built and its stability limit found per sample (the limit is not monotonic in a
    // modal parameter, so no end of a range bounds it): one sample's parameters timed
    if pc.rc.vars.iter().any(|v| v.path.starts_with("rig.")) {
        let t1 = std::time::Instant::now();
        let _ = pc.rc.params(&sample_values(pc, 0));
        return simulate + t1.elapsed().as_secs_f64();
    }
    simulate
}

/// Time steps of the probe that estimates a sample's duration.
pub const PROBE_STEPS: usize = 20_000;

/// A run estimated to take longer than this prints its estimated duration first (s).
pub const ANNOUNCE_ABOVE_S: f64 = 60.0;

/// `1 h 05 min`, `3 min 20 s`, `45 s`, `2.5 days`.
pub fn human_duration(s: f64) -> String {
    let s = s.max(0.0);
    if s >= 2.0 * 86400.0 {
        format!("{:.1} days", s / 86400.0)
    } else if s >= 3600.0 {
        let m = (s / 60.0).round() as u64;
        format!("{} h {:02} min", m / 60, m % 60)
    } else if s >= 60.0 {
        let r = s.round() as u64;
        format!("{} min {:02} s", r / 60, r % 60)
    } else {
        format!("{s:.0} s")
    }
}

/// What one case of a run will take: the samples still to compute and the seconds of
/// each on one thread (`sample_seconds`), and the wall seconds of its statistics after
/// them ([`super::estimate::statistics_seconds`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaseCost {
    /// Seconds per sample on one thread.
    pub sample_s: f64,
    /// Samples still to compute.
    pub samples: u64,
    /// Wall seconds of the case's statistics on the run's threads (0: not counted).
    pub tail_s: f64,
}

/// The line printed before a long run, or None for a run of at most a minute: the samples
/// spread over the threads, then the statistics.
pub fn duration_notice(cases: &[CaseCost], threads: usize) -> Option<String> {
    let samples: u64 = cases.iter().map(|c| c.samples).sum();
    let work: f64 = cases.iter().map(|c| c.sample_s * c.samples as f64).sum();
    let tail: f64 = cases.iter().map(|c| c.tail_s).sum();
    // samples are spread over the threads, but a thread cannot share one sample
    let longest = cases
        .iter()
        .filter(|c| c.samples > 0)
        .map(|c| c.sample_s)
        .fold(0.0, f64::max);
    let total = (work / threads.max(1) as f64).max(longest) + tail;
    (total > ANNOUNCE_ABOVE_S).then(|| {
        let per = match work / samples.max(1) as f64 {
            per if per < 1e-3 => format!("{:.0} µs", crate::units::US.display(per)),
            per if per < 1.0 => format!("{:.1} ms", crate::units::MS.display(per)),
            per if per < 60.0 => format!("{per:.2} s"),
            per => human_duration(per),
        };
        let stats = if tail >= 1.0 {
            format!(", then about {} of statistics", human_duration(tail))
        } else {
            String::new()
        };
        format!(
            "estimated duration: {} for {samples} samples on {threads} thread{} (about {per} per sample{stats}); an interrupted run keeps its finished samples (--resume)",
            human_duration(total),
            if threads == 1 { "" } else { "s" },
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Planning resolves nothing again: each prepared case is the validated study's own
    /// resolved case (one resolution per run), with the run's kernel.
    #[test]
    fn prepare_takes_the_validated_cases() {
        let s = crate::study::load_str(crate::study::DELAUNE2000, "p.yaml")
            .unwrap()
            .validate(&crate::study::Overrides::none())
            .unwrap();
        let opts = RunOptions {
            samples: Some(4),
            kernel: Some(LaneKernel::Scalar),
            ..Default::default()
        };
        let cases = prepare(&s, &opts).unwrap();
        assert_eq!(cases.len(), s.cases.len());
        for (pc, rc) in cases.iter().zip(&s.cases) {
            assert!(Arc::ptr_eq(&pc.rc, rc), "{}", pc.id.case);
            assert_eq!(pc.kernel, LaneKernel::Scalar);
            assert!(pc.hook.is_none());
        }
        let one = prepare(
            &s,
            &RunOptions {
                case: Some(s.cases[1].name.clone()),
                ..opts
            },
        )
        .unwrap();
        assert!(Arc::ptr_eq(&one[0].rc, &s.cases[1]));
    }

    #[test]
    fn durations_for_people() {
        assert_eq!(human_duration(45.2), "45 s");
        assert_eq!(human_duration(80.0), "1 min 20 s");
        assert_eq!(human_duration(3600.0 + 5.0 * 60.0 + 10.0), "1 h 05 min");
        assert_eq!(human_duration(3.0 * 86400.0), "3.0 days");
    }

    fn cost(sample_s: f64, samples: u64) -> CaseCost {
        CaseCost {
            sample_s,
            samples,
            tail_s: 0.0,
        }
    }

    #[test]
    fn the_duration_is_announced_above_a_minute() {
        // 40 samples of 2 s: 80 s on one thread, 40 s on two
        let line = duration_notice(&[cost(2.0, 40)], 1).expect("80 s is announced");
        assert!(
            line.starts_with("estimated duration: 1 min 20 s for 40 samples on 1 thread "),
            "{line}"
        );
        assert_eq!(duration_notice(&[cost(2.0, 40)], 2), None);
        // two cases add up; more threads than samples do not make one sample shorter
        let line = duration_notice(&[cost(2.0, 20), cost(1.0, 30)], 1).unwrap();
        assert!(line.contains("1 min 10 s for 50 samples"), "{line}");
        let line = duration_notice(&[cost(100.0, 2)], 8).unwrap();
        assert!(
            line.contains("1 min 40 s for 2 samples on 8 threads"),
            "{line}"
        );
        assert_eq!(duration_notice(&[], 4), None);
    }

    /// The statistics after the last sample count: 10⁶ quick samples (50 s on two
    /// threads) with 3 min of statistics are announced as 3 min 50 s, saying so.
    #[test]
    fn the_duration_includes_the_statistics() {
        let c = CaseCost {
            sample_s: 1e-4,
            samples: 1_000_000,
            tail_s: 180.0,
        };
        let line = duration_notice(&[c], 2).expect("announced");
        assert!(
            line.starts_with(
                "estimated duration: 3 min 50 s for 1000000 samples on 2 threads (about 100 µs per sample, then about 3 min 00 s of statistics)"
            ),
            "{line}"
        );
        assert_eq!(duration_notice(&[CaseCost { tail_s: 0.0, ..c }], 2), None);
    }
}
