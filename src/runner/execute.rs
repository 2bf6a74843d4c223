//! One run into one folder: the cases planned, the study as run written and checked, the
//! folder claimed (`folder`), the samples computed (`schedule`), the statistics waited
//! for and the run's ending (`conclude`) computed while watching for Ctrl-C (`tail`), then
//! provenance.json and the result.

use super::RunError;
use super::conclude::{Ending, Head, Record, Summarised, settle};
use super::estimate;
use super::folder::{CaseState, claim};
use super::plan::{
    CaseCost, PreparedCase, RunOptions, SampleHook, default_out, duration_notice, prepare,
    sample_seconds,
};
use super::result::{RunResult, RunTiming};
use super::schedule::{interrupted, simulate};
use super::store::names::PROVENANCE;
use super::store::{self, Provenance, write_atomic};
use super::tail;
use crate::study::{AsRun, ValidStudy};
use std::sync::Arc;
use std::time::Instant;

pub use super::tail::process_cpu_seconds;

/// Run (or resume) the cases of `study` into their folder (`opts.out`, else
/// [`default_out`]): every sample computed and saved, each case analysed once, the
/// representatives of each case simulated again for their traces, summary.json and
/// provenance.json written. `as_run`: the study as run ([`ValidStudy::as_run`], made once
/// per invocation). `hook`: a drift stage's change of each sample (its representatives
/// are then not simulated again: the drift's report section reads the stage's summary).
/// The report is not written here: the caller renders the result (the report layer's
/// `render`) and saves it.
pub(super) fn run_cases(
    study: &ValidStudy,
    as_run: &AsRun,
    opts: &RunOptions,
    hook: Option<Arc<dyn SampleHook>>,
) -> Result<RunResult, RunError> {
    let t0 = Instant::now();
    let started = store::utc_now();
    let stage = hook.is_some();
    let mut cases = prepare(study, opts)?;
    for pc in &mut cases {
        pc.hook = hook.clone();
    }
    let out = opts
        .out
        .clone()
        .unwrap_or_else(|| default_out(study, opts.shard));
    let (threads, pool) = worker_pool(opts)?;
    // the peak memory, before anything is written
    estimate::check_memory(&cases, opts.shard, opts.progress).map_err(RunError::Options)?;
    // read (and checked) again: the folder may have changed since validation read it;
    // these bytes are the ones copied into the run folder
    let own_template = study.report_template()?;
    let study_file = std::path::Path::new(&study.file);
    let claimed = claim(&out, study_file, &cases, opts, stage)?;
    let template = claimed.write_study(&as_run.text, study_file, &study.text, own_template)?;
    super::folder::write_inputs(&out, study_file, &input_files(&cases))?;
    // a long run says how long before it starts
    if opts.progress {
        announce(study, &cases, &claimed.states, &pool, threads);
    }
    let total: u64 = claimed
        .states
        .iter()
        .map(|st| st.saved + st.missing.len() as u64)
        .sum();
    let saved_before: u64 = claimed.states.iter().map(|st| st.saved).sum();
    let bar = progress_bar(opts.progress, total);
    let start_s = t0.elapsed().as_secs_f64();
    let sim = simulate(&cases, claimed.states, &pool, opts, &bar);
    // from the last sample on, the statistics, the representatives' motions and the
    // files: the serial tail of a run (`wearwork bench` times it)
    let t_stats = Instant::now();
    let cpu_stats = process_cpu_seconds();
    let sim = sim.inspect_err(|_| bar.abandon())?;
    let interrupted_now = || RunError::Interrupted {
        saved: saved_before + sim.appended,
        total,
        out: out.clone(),
    };
    if interrupted(opts) {
        // every finished sample is in the journal; the unfinished case files stay so
        bar.abandon();
        return Err(interrupted_now());
    }
    // the statistics of every case, then the run's ending, waited for while watching for
    // Ctrl-C: an interrupt stops the run within a poll, the samples saved (every case
    // file is finished), the statistics left to `--resume`
    let Some(stats) = tail::wait(sim.stats, sim.queued, sim.drain, opts.interrupt) else {
        bar.abandon();
        return Err(interrupted_now());
    };
    let first = cases.first().map(|pc| &pc.id);
    let head = Head {
        study_sha256: store::sha256_hex(study.text.as_bytes()),
        study_as_run_sha256: store::sha256_hex(as_run.text.as_bytes()),
        design: first
            .map(|i| i.design.as_str().to_string())
            .unwrap_or_default(),
        seed: first.map(|i| i.seed).unwrap_or_default(),
        overrides: study.overrides.args().to_vec(),
        shard: opts.shard,
    };
    let (summaries, analysed): (Vec<_>, Vec<_>) = stats.into_iter().unzip();
    let ending = Ending {
        out: out.clone(),
        study: as_run.study.clone(),
        cases: cases.iter().map(|pc| pc.id.clone()).zip(analysed).collect(),
        summary: Summarised::New(head, summaries),
        traces: opts.shard.is_none() && !stage,
        whole: opts.shard.is_none(),
        kernel: opts
            .kernel
            .unwrap_or_else(crate::dynamics::LaneKernel::best),
        pool: Some(Arc::clone(&pool)),
    };
    let Some(settled) = tail::wait_for(opts.interrupt, move || settle(ending)) else {
        bar.abandon();
        return Err(interrupted_now());
    };
    bar.finish_and_clear();
    let settled = settled?;
    settled.write()?;
    let timing = RunTiming {
        start_s,
        samples_s: (t_stats - t0).as_secs_f64() - start_s,
        tail_s: t_stats.elapsed().as_secs_f64(),
        tail_cpu_s: process_cpu_seconds() - cpu_stats,
        analysed_early: sim.analysed_early,
    };
    let computed = sim.appended;
    let wall_s = t0.elapsed().as_secs_f64();
    let inputs = (
        input_files(&cases),
        as_run.study.study.time.dt_chosen.as_ref(),
    );
    let provenance = provenance(&out, opts, started, (threads, wall_s, computed), inputs)?;
    Ok(settled.into_result(Record {
        original: study.text.clone(),
        report_date: provenance.date_utc.clone().unwrap_or_default(),
        provenance: Some(provenance),
        template,
        computed,
        threads,
        wall_s,
        timing,
        recomputed: Vec::new(),
    }))
}

/// The run's input files besides the study, once each, in the cases' order.
fn input_files(cases: &[PreparedCase]) -> Vec<store::InputFile> {
    let mut v: Vec<store::InputFile> = Vec::new();
    for f in cases.iter().flat_map(|pc| pc.id.inputs.iter()) {
        if !v.contains(f) {
            v.push(f.clone());
        }
    }
    v
}

/// provenance.json of this invocation written (a resumed run keeps the record of the
/// invocations before it).
fn provenance(
    out: &std::path::Path,
    opts: &RunOptions,
    started: String,
    (threads, wall_s, computed): (usize, f64, u64),
    (inputs, dt_chosen): (
        Vec<store::InputFile>,
        Option<&crate::study::schema::DtChosen>,
    ),
) -> Result<Provenance, RunError> {
    let date = store::utc_now();
    let mut invocations = if opts.resume {
        store::read_json::<Provenance>(&out.join(PROVENANCE), "provenance")
            .map(|p| p.all_invocations())
            .unwrap_or_default()
    } else {
        Vec::new()
    };
    invocations.push(store::Invocation {
        date_utc: started,
        threads,
        wall_time_s: wall_s,
        samples_computed: computed,
        resumed: opts.resume,
    });
    let provenance = Provenance {
        date_utc: Some(date),
        git_commit: Some(env!("WEARWORK_GIT_COMMIT").into()),
        merged_from: None,
        program: "wearwork".into(),
        resumed: Some(opts.resume),
        samples_computed: Some(computed),
        threads: Some(threads),
        version: env!("CARGO_PKG_VERSION").into(),
        wall_time_s: Some(wall_s),
        invocations,
        shards: Vec::new(),
        inputs,
        dt_auto: dt_chosen.map(|c| store::DtAutoProvenance {
            dt_s: c.dt,
            pilot_wall_s: opts.dt_pilot_s,
        }),
    };
    write_atomic(&out.join(PROVENANCE), &provenance.json()?)?;
    Ok(provenance)
}

/// The run's thread count (`--threads`, else every CPU) and its pool.
pub(super) fn worker_pool(opts: &RunOptions) -> Result<(usize, Arc<rayon::ThreadPool>), RunError> {
    let threads = opts.threads.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    if threads == 0 {
        return Err(RunError::Options(
            "--threads 0: at least one thread is needed".into(),
        ));
    }
    if threads > estimate::MAX_THREADS {
        // (the application clamps --threads to the CPUs available before this)
        return Err(RunError::Options(format!(
            "--threads {threads}: at most {} worker threads",
            estimate::MAX_THREADS
        )));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| RunError::Threads {
            threads,
            message: e.to_string(),
        })?;
    Ok((threads, Arc::new(pool)))
}

/// Print the estimated duration of a long run (the samples still missing, and each case's
/// statistics after them) on standard error.
fn announce(
    study: &ValidStudy,
    cases: &[PreparedCase],
    states: &[CaseState],
    pool: &rayon::ThreadPool,
    threads: usize,
) {
    let per_case: Vec<CaseCost> = cases
        .iter()
        .zip(states)
        .filter(|(_, st)| !st.missing.is_empty())
        .map(|(pc, st)| CaseCost {
            sample_s: sample_seconds(pc),
            samples: st.missing.len() as u64,
            // the statistics run on every sample of the case, the saved ones too
            tail_s: estimate::statistics_seconds(
                pc,
                &study.study.expect,
                st.saved + st.missing.len() as u64,
                pool,
            ),
        })
        .collect();
    if let Some(line) = duration_notice(&per_case, threads) {
        eprintln!("{line}");
    }
}

fn progress_bar(enabled: bool, total: u64) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if !enabled || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::with_draw_target(
        Some(total),
        indicatif::ProgressDrawTarget::stderr(),
    );
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "{msg:>8} [{bar:40}] {pos}/{len} samples, {per_sec}, ETA {eta}",
    ) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}
