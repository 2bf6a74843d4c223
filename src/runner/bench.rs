//! The measurements of `wearwork bench`: the speed of the kernel and of a whole study,
//! measured here (the app prints them).
//!
//! * Kernel, one thread: ns per time step per sample on the first case's nominal sample
//!   and a few of each case's design points, alone ([`dynamics::simulate`]) and side by
//!   side as the runner runs them ([`dynamics::simulate_batch`]); samples per second.
//! * The study end to end (simulation, statistics, report), through the real pipeline
//!   into a temporary folder, with 1 and 2 threads; parallel efficiency T1 / (2 T2).
//! * Peak resident memory of the process (VmHWM).
//!
//! Every time is the best of `repeat` runs (wall clock); the CPU time of the measuring
//! thread is kept beside the kernel numbers, and the load average at the start, so that a
//! number taken on a busy machine can be recognised as such. The app's text and JSON are
//! pure functions of the [`Bench`] result.

use crate::dynamics::{self, Params};
use crate::runner::{self, PreparedCase, RunError, RunOptions, RunResult};
use crate::study::{LoadedStudy, ValidStudy};
use crate::units::{MS, NS};
use serde::Serialize;
use std::path::PathBuf;
use std::time::Instant;

/// What the caller does with each study run (the app renders and saves its report).
pub type SaveRun<'a, E> = &'a dyn Fn(&RunResult) -> Result<(), E>;

/// Options of `wearwork bench`.
#[derive(Debug, Clone, Default)]
pub struct BenchOptions {
    /// Run the whole table on this instruction set's kernels (None: every kernel path this
    /// processor runs; the study on the widest).
    pub kernel: Option<dynamics::Isa>,
    /// Short version: kernel samples of 2 s simulated time, 1 repeat, the study with
    /// `samples` (default 20) samples per case.
    pub quick: bool,
    /// Samples per case of the study runs (default: the study's; quick: 20).
    pub samples: Option<u64>,
    /// Best of this many runs (default 3; quick: 1).
    pub repeat: Option<usize>,
    /// Skip the end-to-end study runs (kernel only).
    pub kernel_only: bool,
    /// Simulated time of the kernel samples (s; default: the study's t_end, quick: 2 s).
    pub kernel_seconds: Option<f64>,
    /// Samples of the large-M row ([`LargeRun`]); None: no such row.
    pub large: Option<u64>,
}

/// Simulated time of a large-M row's samples (s).
pub const LARGE_T_END: f64 = 0.2;
/// Start of its averaging window (s).
pub const LARGE_T_AVG: f64 = 0.1;
/// Target of a large-M row: statistics and report within this many seconds after the
/// last sample.
pub const LARGE_TARGET_S: f64 = 10.0;
/// Target of a large-M row: peak resident memory (MB).
pub const LARGE_TARGET_MB: f64 = 200.0;

/// The large-M row: many short samples of the first case, through the real pipeline on
/// every thread, and what happens after the last sample.
#[derive(Debug, Clone, Serialize)]
pub struct LargeRun {
    /// Case run.
    pub case: String,
    /// Samples.
    pub samples: u64,
    /// Worker threads.
    pub threads: usize,
    /// Simulated time of a sample (s).
    pub t_end_s: f64,
    /// The whole run, simulation included (s).
    pub run_s: f64,
    /// From the last sample to the run's result: statistics, representatives, whirl
    /// check, summary files (s, wall).
    pub statistics_s: f64,
    /// CPU time of the process in that stretch (s, all threads).
    pub statistics_cpu_s: f64,
    /// Rendering and writing the report (s, wall).
    pub report_s: f64,
    /// statistics_s + report_s against [`LARGE_TARGET_S`].
    pub after_last_sample_s: f64,
    /// Peak resident memory of the process after the row (MB, VmHWM).
    pub peak_rss_mb: Option<f64>,
    /// Whether both targets are met.
    pub pass: bool,
}

/// One kernel measurement.
#[derive(Debug, Clone, Serialize)]
pub struct KernelTime {
    /// What was simulated, e.g. `case1 nominal` or `case2 batch of 4`.
    pub what: String,
    /// Samples simulated together (1: alone).
    pub samples: usize,
    /// Time steps of one sample.
    pub steps: usize,
    /// Best wall time per time step per sample (ns).
    pub ns_per_step: f64,
    /// CPU time of the measuring thread per step per sample, same run (ns).
    pub cpu_ns_per_step: f64,
    /// Wall time of one sample (ms) at this rate.
    pub ms_per_sample: f64,
    /// W̄ of the (first) sample (W), to show the same work was done.
    pub wbar_w: f64,
    /// The lane kernel of a side-by-side row ([`dynamics::LaneKernel::name`]; None for the
    /// scalar reference's rows of samples alone).
    pub kernel: Option<String>,
}

/// One end-to-end study run.
#[derive(Debug, Clone, Serialize)]
pub struct StudyTime {
    /// Worker threads of the run.
    pub threads: usize,
    /// The lane kernel the run simulated on ([`dynamics::LaneKernel::name`]).
    pub lanes: String,
    /// Best wall time: run (simulation + statistics) and report (s).
    pub wall_s: f64,
    /// Of which the HTML report (s).
    pub report_s: f64,
    /// Of the run: until the first samples are handed out (s, [`runner::RunTiming`]).
    pub start_s: f64,
    /// From then until the last sample is in (s).
    pub samples_s: f64,
    /// From the last sample to the run's result (s).
    pub tail_s: f64,
    /// Cases analysed while a later case simulated.
    pub analysed_early: usize,
    /// Samples computed.
    pub samples: u64,
    /// Samples computed per second of wall time.
    pub samples_per_s: f64,
}

/// Everything `bench` measured.
#[derive(Debug, Clone, Serialize)]
pub struct Bench {
    /// Study name.
    pub study: String,
    /// Number of cases run.
    pub cases: usize,
    /// Samples per case of the study runs.
    pub samples_per_case: u64,
    /// Simulated duration of a sample (s), the nominal one's.
    pub t_end_s: f64,
    /// Time step (s), the nominal sample's.
    pub dt_s: f64,
    /// Modal coordinates of the nominal sample (2 per mode: x and y).
    pub coordinates: usize,
    /// Whether this was `--quick`.
    pub quick: bool,
    /// Best of this many runs of each measurement.
    pub repeat: usize,
    /// The machine the numbers were taken on.
    pub machine: Machine,
    /// Kernel measurements, one per case and way of running.
    pub kernel: Vec<KernelTime>,
    /// Samples per second on one thread, batched (as the runner runs them), kernel only.
    pub kernel_samples_per_s: f64,
    /// End-to-end study runs (1 and 2 threads on the best kernel, then 2 threads with AVX2
    /// only where the processor has AVX-512; empty with `--kernel-only`).
    pub study_runs: Vec<StudyTime>,
    /// T1 / (2 T2) for the study runs with 1 and 2 threads on the best kernel.
    pub parallel_efficiency: Option<f64>,
    /// The machine's own parallel ceiling (a pure arithmetic loop; not with
    /// `--kernel-only`).
    pub ceiling: Option<Ceiling>,
    /// The study's parallel efficiency as a share of the ceiling's (target ≥ 0.95).
    pub efficiency_of_ceiling: Option<f64>,
    /// The slowest steps of the statistics, timed alone on one thread.
    pub analysis: Vec<AnalysisTime>,
    /// Peak resident set size of this process (MB, VmHWM).
    pub peak_rss_mb: Option<f64>,
    /// The large-M row (`--large N`).
    pub large: Option<LargeRun>,
    /// The cost of other supports against the study's own rig, same samples
    /// ([`crate::runner::bench_rig`]; the first case, a one-support ring study only).
    pub rig: Vec<crate::runner::bench_rig::RigTime>,
    /// The floor of each vector lane kernel on the first case's samples of the kernel rows
    /// ([`crate::runner::bench_floor`]).
    pub floor: Option<crate::runner::bench_floor::Floor>,
}

/// The machine's own parallel ceiling: a pure arithmetic loop without memory traffic
/// ([`dynamics::ceiling`]) on the study runs' lane type, the same work on one thread and
/// split over two at once.
#[derive(Debug, Clone, Serialize)]
pub struct Ceiling {
    /// The lane type's instruction set (`scalar`, `sse2`, `avx2`, `avx512`).
    pub isa: String,
    /// Rounds of the loop per thread in the two-thread run (twice that on one thread).
    pub rounds: u64,
    /// Best wall time on one thread (s).
    pub t1_s: f64,
    /// Best wall time on two threads (s).
    pub t2_s: f64,
    /// T1 / (2 T2).
    pub efficiency: f64,
}

/// The machine's own ceiling on lane type `isa` ([`Ceiling`]): about 0.3 s of work
/// (0.1 s with `quick`), best of `repeat`.
fn measure_ceiling(isa: dynamics::Isa, repeat: usize, quick: bool) -> Ceiling {
    // calibrate: rounds per second on one thread
    let probe = 1u64 << 16;
    let t = Instant::now();
    std::hint::black_box(dynamics::ceiling::arithmetic(isa, probe));
    let rate = probe as f64 / t.elapsed().as_secs_f64().max(1e-9);
    let target = if quick { 0.05 } else { 0.15 };
    let rounds = ((rate * target) as u64).max(probe);
    let (t1_s, _, _) = best(repeat, || {
        std::hint::black_box(dynamics::ceiling::arithmetic(isa, 2 * rounds))
    });
    let (t2_s, _, _) = best(repeat, || {
        let start = std::sync::Barrier::new(2);
        std::thread::scope(|s| {
            let other = s.spawn(|| {
                start.wait();
                std::hint::black_box(dynamics::ceiling::arithmetic(isa, rounds))
            });
            start.wait();
            let mine = std::hint::black_box(dynamics::ceiling::arithmetic(isa, rounds));
            mine + other.join().unwrap_or(f64::NAN)
        })
    });
    Ceiling {
        isa: dynamics::LaneKernel::best_for(isa).isa().key().to_string(),
        rounds,
        t1_s,
        t2_s,
        efficiency: t1_s / (2.0 * t2_s),
    }
}

/// The large-M row: `samples` samples of the first case of `study`, each shortened to
/// [`LARGE_T_END`] s, run into a temporary folder on every thread, then the report.
fn large_run<E: From<RunError>>(
    study: &LoadedStudy,
    samples: u64,
    save: SaveRun<'_, E>,
) -> Result<LargeRun, E> {
    use crate::study::schema::Scalar;
    let first = study
        .study
        .cases
        .first()
        .ok_or_else(|| RunError::Unusable("the study has no case".into()))?
        .name
        .clone();
    let tmp = std::env::temp_dir().join(format!("wearwork-bench-large-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    let threads = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    let opts = RunOptions {
        case: Some(first.clone()),
        samples: Some(samples),
        threads: Some(threads),
        out: Some(tmp.clone()),
        ..Default::default()
    };
    let overrides = crate::study::Overrides::new(
        vec![
            ("time.t_end".into(), Scalar::Number(LARGE_T_END)),
            ("time.t_avg".into(), Scalar::Number(LARGE_T_AVG)),
        ],
        vec![
            format!("time.t_end={LARGE_T_END}"),
            format!("time.t_avg={LARGE_T_AVG}"),
        ],
    );
    let t0 = Instant::now();
    let result = study
        .validate(&overrides)
        .map_err(runner::RunError::from)
        .and_then(|v| runner::run(&v, &opts));
    let run_s = t0.elapsed().as_secs_f64();
    let result = match result {
        Ok(r) => r,
        Err(e) => {
            let _ = std::fs::remove_dir_all(&tmp);
            return Err(e.into());
        }
    };
    let statistics_s = result.timing.tail_s;
    let statistics_cpu_s = result.timing.tail_cpu_s;
    let t1 = Instant::now();
    let saved = save(&result);
    let report_s = t1.elapsed().as_secs_f64();
    drop(result);
    let _ = std::fs::remove_dir_all(&tmp);
    saved?;
    let peak = peak_rss_mb();
    let after = statistics_s + report_s;
    Ok(LargeRun {
        case: first,
        samples,
        threads,
        t_end_s: LARGE_T_END,
        run_s,
        statistics_s,
        statistics_cpu_s,
        report_s,
        after_last_sample_s: after,
        peak_rss_mb: peak,
        pass: after <= LARGE_TARGET_S && peak.is_some_and(|m| m <= LARGE_TARGET_MB),
    })
}

/// One statistic timed alone (best of the repeats).
#[derive(Debug, Clone, Serialize)]
pub struct AnalysisTime {
    /// What was timed.
    pub what: String,
    /// Wall time (ms).
    pub ms: f64,
    /// CPU time of the thread (ms).
    pub cpu_ms: f64,
    /// Its result (so that the work cannot be optimised away, and a change shows).
    pub value: f64,
}

/// Hartigan's dip-test p-value of 400 standard-normal points with 1000 simulated uniform
/// samples (the dip test's share of a case's statistics; it was a timed unit test, and a
/// time belongs here, not in a test), on a pool of 1 and of 2 threads (its simulations
/// run on the pool); the CPU time is the whole process's.
fn dip_times(repeat: usize) -> Vec<AnalysisTime> {
    let mut r = crate::rng::stream(40, "test-normal", 0);
    let z: Vec<f64> = (0..400)
        .map(|_| crate::sampling::distributions::norm_quantile(crate::rng::open01(&mut r)))
        .collect();
    [1usize, 2]
        .into_iter()
        .filter_map(|threads| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .ok()?;
            let (wall, _, (p, cpu)) = best(repeat, || {
                let c0 = runner::execute::process_cpu_seconds();
                let p = pool.install(|| {
                    crate::analysis::modes::dip_p_value(std::hint::black_box(&z), 1000, 1)
                });
                (p, runner::execute::process_cpu_seconds() - c0)
            });
            Some(AnalysisTime {
                what: format!(
                    "dip test p-value, 400 points, 1000 simulations, {threads} thread{}",
                    if threads == 1 { "" } else { "s" }
                ),
                ms: MS.display(wall),
                cpu_ms: MS.display(cpu),
                value: p,
            })
        })
        .collect()
}

/// Where the numbers came from.
#[derive(Debug, Clone, Serialize)]
pub struct Machine {
    /// CPU model name (`/proc/cpuinfo`), or the architecture when unknown.
    pub cpu: String,
    /// Threads the machine offers (available parallelism).
    pub cores: usize,
    /// 1-minute load average at the start and at the end.
    pub load_start: Option<f64>,
    /// 1-minute load average at the end.
    pub load_end: Option<f64>,
    /// Whether the processor has the FMA instruction (every vector kernel needs it).
    pub fma: bool,
    /// The kernel paths it runs ([`dynamics::Isa::key`]).
    pub paths: Vec<&'static str>,
    /// The path the table was forced to (`--kernel`), if any.
    pub forced: Option<&'static str>,
}

fn machine() -> Machine {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, v)| v.trim().to_string())
        })
        .unwrap_or_else(|| std::env::consts::ARCH.to_string());
    Machine {
        cpu,
        cores: std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1),
        load_start: load(),
        load_end: None,
        fma: dynamics::has_fma(),
        paths: dynamics::Isa::ALL
            .into_iter()
            .filter(|i| i.available())
            .map(dynamics::Isa::key)
            .collect(),
        forced: None,
    }
}

/// 1-minute load average (Linux).
pub fn load() -> Option<f64> {
    std::fs::read_to_string("/proc/loadavg")
        .ok()?
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

/// Peak resident set size (MB) from /proc/self/status (Linux).
pub fn peak_rss_mb() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

/// CPU time of the calling thread (ns), from /proc/thread-self/schedstat (Linux).
fn thread_cpu_ns() -> Option<u64> {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()?
        .split_whitespace()
        .next()?
        .parse()
        .ok()
}

/// Best of `repeat` runs of `f`: (wall s, thread CPU s of that run, its result).
fn best<T>(repeat: usize, mut f: impl FnMut() -> T) -> (f64, f64, T) {
    let mut out = None;
    for _ in 0..repeat.max(1) {
        let c0 = thread_cpu_ns();
        let t0 = Instant::now();
        let r = f();
        let wall = t0.elapsed().as_secs_f64();
        let cpu = match (c0, thread_cpu_ns()) {
            (Some(a), Some(b)) => NS.to_si((b.saturating_sub(a)) as f64),
            _ => f64::NAN,
        };
        if out.as_ref().is_none_or(|(w, _, _)| wall < *w) {
            out = Some((wall, cpu, r));
        }
    }
    out.unwrap_or_else(|| unreachable!("at least one run"))
}

/// Options of one benchmark run: `samples` per case on `threads` threads, into `out`
/// (none: plan only), on lane kernel `kernel` (none: the best this processor runs).
fn run_opts(
    samples: u64,
    threads: usize,
    out: Option<PathBuf>,
    kernel: Option<dynamics::LaneKernel>,
) -> RunOptions {
    RunOptions {
        samples: Some(samples),
        threads: Some(threads),
        out,
        kernel,
        ..Default::default()
    }
}

/// Time steps of a sample with parameters `p`.
fn steps(p: &Params) -> usize {
    p.time.steps().0
}

/// `p` shortened to `kernel_t` seconds when that is shorter than its run, with the same
/// fraction of the run outside the averaging window.
fn shorten(mut p: Params, kernel_t: Option<f64>) -> Params {
    if let Some(t) = kernel_t
        && t < p.time.t_end
    {
        p.time.t_avg *= t / p.time.t_end;
        p.time.t_end = t;
    }
    p
}

/// A case's nominal sample and its first design points (a batch's worth), each named and
/// shortened to `kernel_t`: the samples of the kernel rows.
fn named_group(pc: &PreparedCase, kernel_t: Option<f64>) -> Vec<(String, Params)> {
    let mut group = vec![(format!("{} nominal", pc.id.case), pc.rc.nominal_params())];
    for i in 0..(dynamics::BATCH as u64 - 1).min(pc.id.samples) {
        let values = runner::sample_values(pc, i);
        if let Ok(p) = pc.rc.params(&values) {
            group.push((format!("{} sample {i}", pc.id.case), p));
        }
    }
    group
        .into_iter()
        .map(|(w, p)| (w, shorten(p, kernel_t)))
        .collect()
}

/// [`named_group`]'s samples.
fn kernel_group(pc: &PreparedCase, kernel_t: Option<f64>) -> Vec<Params> {
    named_group(pc, kernel_t)
        .into_iter()
        .map(|(_, p)| p)
        .collect()
}

/// The kernel rows of one case, appended to `kernel`: its nominal sample and its first
/// design points (a batch's worth, each shortened to `kernel_t`), the first 4 alone, then
/// all of them one after the other and side by side on every lane kernel this processor
/// runs (`forced`: only that instruction set's, the scalar rows only for `scalar`). The ns
/// per step of the study runs' lane kernel ([`dynamics::LaneKernel::best_for`]) goes to
/// `batch_rate`.
fn case_kernel_times(
    pc: &PreparedCase,
    forced: Option<dynamics::Isa>,
    kernel_t: Option<f64>,
    repeat: usize,
    kernel: &mut Vec<KernelTime>,
    batch_rate: &mut Vec<f64>,
) {
    let group = named_group(pc, kernel_t);
    // the scalar reference's rows (not with --kernel of a vector path)
    let alone = forced.is_none_or(|i| i == dynamics::Isa::Scalar);
    for (what, p) in group.iter().take(if alone { 4 } else { 0 }) {
        let n = steps(p);
        let (wall, cpu, r) = best(repeat, || {
            dynamics::simulate(p, &dynamics::Options::default(), &mut dynamics::NoHistory)
        });
        kernel.push(KernelTime {
            what: what.clone(),
            samples: 1,
            steps: n,
            ns_per_step: NS.display(wall) / n as f64,
            cpu_ns_per_step: NS.display(cpu) / n as f64,
            ms_per_sample: MS.display(wall),
            wbar_w: r.map(|r| r.outputs.wbar_w).unwrap_or(f64::NAN),
            kernel: None,
        });
    }
    let refs: Vec<&Params> = group.iter().map(|(_, p)| p).collect();
    let n = steps(refs[0]);
    let k = refs.len();
    // one line: k samples in `wall` (`cpu`) seconds, the first one's W̄
    let line = |what: String, samples, wall: f64, cpu: f64, r: &[Result<dynamics::Run, _>]| {
        let per = wall / k as f64;
        KernelTime {
            what,
            samples,
            steps: n,
            ns_per_step: NS.display(per) / n as f64,
            cpu_ns_per_step: NS.display(cpu / k as f64) / n as f64,
            ms_per_sample: MS.display(per),
            wbar_w: r
                .first()
                .and_then(|r| r.as_ref().ok())
                .map(|r| r.outputs.wbar_w)
                .unwrap_or(f64::NAN),
            kernel: None,
        }
    };
    if alone {
        // the same samples one after the other (as long a measurement as the batch)
        let (wall, cpu, r) = best(repeat, || {
            refs.iter()
                .map(|p| {
                    dynamics::simulate(p, &dynamics::Options::default(), &mut dynamics::NoHistory)
                })
                .collect::<Vec<_>>()
        });
        let what = format!("{} {k} alone in a row", pc.id.case);
        kernel.push(line(what, 1, wall, cpu, &r));
    }
    // side by side on every lane kernel this processor runs (or the forced one's), the
    // study runs' kernel's rate kept
    let study_kernel = dynamics::LaneKernel::best_for(forced.unwrap_or_else(dynamics::Isa::widest));
    for lk in dynamics::LaneKernel::ALL {
        if !lk.available() || forced.is_some_and(|i| lk.isa() != i) {
            continue;
        }
        let (wall, cpu, r) = best(repeat, || dynamics::simulate_batch_on(lk, &refs));
        let mut row = line(
            format!("{} batch of {k}, {}", pc.id.case, lk.name()),
            k,
            wall,
            cpu,
            &r,
        );
        row.kernel = Some(lk.name().to_string());
        if lk == study_kernel {
            batch_rate.push(row.ns_per_step);
        }
        kernel.push(row);
    }
}

/// The study end to end (`samples` per case) into a temporary folder, best of `repeat`:
/// 1 and 2 threads on the best kernel; on a processor with AVX-512, 2 threads again with
/// AVX2 only, as on a processor without it (the same results, bit for bit).
fn study_times<E: From<RunError>>(
    valid: &ValidStudy,
    forced: Option<dynamics::Isa>,
    samples: u64,
    repeat: usize,
    save: SaveRun<'_, E>,
) -> Result<Vec<StudyTime>, E> {
    let mut study_runs = Vec::new();
    let tmp = std::env::temp_dir().join(format!("wearwork-bench-{}", std::process::id()));
    let on = forced.map(dynamics::LaneKernel::best_for);
    let mut runs = vec![(1usize, on), (2, on)];
    if forced.is_none() && dynamics::LaneKernel::Avx512.available() {
        runs.push((2, Some(dynamics::LaneKernel::best_for(dynamics::Isa::Avx2))));
    }
    for (threads, kernel) in runs {
        let lanes = kernel
            .unwrap_or_else(dynamics::LaneKernel::best)
            .name()
            .to_string();
        let mut best_run: Option<StudyTime> = None;
        for _ in 0..repeat.max(1) {
            let _ = std::fs::remove_dir_all(&tmp);
            let t0 = Instant::now();
            let report = runner::run(
                valid,
                &run_opts(samples, threads, Some(tmp.clone()), kernel),
            )?;
            let t1 = Instant::now();
            save(&report)?;
            let wall = t0.elapsed().as_secs_f64();
            let report_s = t1.elapsed().as_secs_f64();
            let n = report.computed;
            if best_run.as_ref().is_none_or(|b| wall < b.wall_s) {
                best_run = Some(StudyTime {
                    threads,
                    lanes: lanes.clone(),
                    wall_s: wall,
                    report_s,
                    start_s: report.timing.start_s,
                    samples_s: report.timing.samples_s,
                    tail_s: report.timing.tail_s,
                    analysed_early: report.timing.analysed_early,
                    samples: n,
                    samples_per_s: n as f64 / wall,
                });
            }
        }
        study_runs.extend(best_run);
    }
    let _ = std::fs::remove_dir_all(&tmp);
    Ok(study_runs)
}

/// The ns per step of the side-by-side row of lane kernel `name` among `rows`.
fn batch_ns(rows: &[KernelTime], name: &str) -> Option<f64> {
    let row = rows.iter().find(|k| k.kernel.as_deref() == Some(name));
    row.map(|k| k.ns_per_step)
}

/// Run the benchmark on `study` (the paper study for the documented numbers), each
/// study run's report rendered and saved by `save` (and timed with the run).
pub fn bench<E: From<RunError>>(
    study: &LoadedStudy,
    opts: &BenchOptions,
    save: SaveRun<'_, E>,
) -> Result<Bench, E> {
    let mut machine = machine();
    machine.forced = opts.kernel.map(dynamics::Isa::key);
    let repeat = opts.repeat.unwrap_or(if opts.quick { 1 } else { 3 });
    let samples = opts.samples.unwrap_or(if opts.quick {
        20
    } else {
        study.study.sampling.samples
    });
    let valid = study
        .validate(&crate::study::Overrides::none())
        .map_err(RunError::from)?;
    let cases = runner::prepare(&valid, &run_opts(samples, 1, None, None))?;
    let first = cases
        .first()
        .ok_or_else(|| RunError::Unusable("the study has no case".into()))?;
    let nominal = first.rc.nominal_params();

    // kernel: per case its nominal sample and the first design points
    let kernel_t = opts.kernel_seconds.or(opts.quick.then_some(2.0));
    let floor_isas = opts.kernel.map_or(dynamics::Isa::ALL.to_vec(), |i| vec![i]);
    // the machine's rate before the kernel rows (the floor measures it again after them)
    let rates_before = crate::runner::bench_floor::rates(&floor_isas, repeat);
    let mut kernel = Vec::new();
    // ns per step per sample side by side on the runner's kernel, per case
    let mut batch_rate = Vec::new();
    let mut rig = Vec::new();
    // the first simulated case and where its rows end
    let mut first_rows: Option<(&PreparedCase, usize)> = None;
    for pc in &cases {
        if !crate::runner::store::ModelKind::of(&pc.rc.study.model).is_wear_rate() {
            continue;
        }
        case_kernel_times(
            pc,
            opts.kernel,
            kernel_t,
            repeat,
            &mut kernel,
            &mut batch_rate,
        );
        let one_ring = nominal.others.is_empty() && nominal.contact.shape == dynamics::Shape::Ring;
        if rig.is_empty() && one_ring {
            let group = kernel_group(pc, kernel_t);
            let lk =
                dynamics::LaneKernel::best_for(opts.kernel.unwrap_or_else(dynamics::Isa::widest));
            rig = crate::runner::bench_rig::rig_times(&group, lk, repeat);
        }
        first_rows.get_or_insert((pc, kernel.len()));
    }
    let floor = first_rows.and_then(|(pc, end)| {
        let (rows, group) = (&kernel[..end], kernel_group(pc, kernel_t));
        let what = format!(
            "{}'s {} samples of the kernel rows",
            pc.id.case,
            group.len()
        );
        let measured = |name: &str| batch_ns(rows, name);
        let f = crate::runner::bench_floor::floor_of;
        f(&what, &group, measured, &floor_isas, &rates_before, repeat)
    });
    // full-length samples per second (the kernel lines of --quick are 2-s samples)
    let full = steps(&nominal) as f64;
    let kernel_samples_per_s = if batch_rate.is_empty() {
        0.0
    } else {
        let ns = crate::analysis::stats::mean(&batch_rate);
        1.0 / (NS.to_si(ns) * full)
    };

    // the study end to end, with 1 and 2 threads
    let study_runs = if opts.kernel_only {
        Vec::new()
    } else {
        study_times(&valid, opts.kernel, samples, repeat, save)?
    };
    // the large-M row last: its peak memory is the process's
    let large = match opts.large {
        Some(n) => Some(large_run(study, n, save)?),
        None => None,
    };
    let parallel_efficiency = match study_runs.as_slice() {
        [a, b, ..] => Some(a.wall_s / (2.0 * b.wall_s)),
        _ => None,
    };
    let ceiling = (!opts.kernel_only).then(|| {
        let isa = opts.kernel.unwrap_or_else(dynamics::Isa::widest);
        measure_ceiling(isa, repeat, opts.quick)
    });
    let efficiency_of_ceiling = match (parallel_efficiency, &ceiling) {
        (Some(e), Some(c)) if c.efficiency > 0.0 => Some(e / c.efficiency),
        _ => None,
    };
    machine.load_end = load();
    Ok(Bench {
        study: study.study.name.clone(),
        cases: cases.len(),
        samples_per_case: samples,
        t_end_s: nominal.time.t_end,
        dt_s: nominal.time.dt,
        coordinates: 2 * nominal.basis.modes.len(),
        quick: opts.quick,
        repeat,
        machine,
        kernel,
        kernel_samples_per_s,
        study_runs,
        parallel_efficiency,
        ceiling,
        efficiency_of_ceiling,
        analysis: dip_times(repeat),
        peak_rss_mb: peak_rss_mb(),
        large,
        rig,
        floor,
    })
}
