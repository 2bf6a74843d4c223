//! Computing the samples: each sample's row (the rig's samples side by side in SIMD
//! lanes), and the run itself — the saved work checked, the worker threads, the journal
//! that keeps every finished sample, the sorted files at the end of each case, and the
//! result handed to the caller.

use super::RunError;
use super::estimate;
use super::plan::{
    CaseCost, PreparedCase, RunOptions, default_out, duration_notice, prepare, sample_seconds,
    sample_values,
};
use super::result::{RunResult, study_basis};
use super::store::csv::{CaseFile, Row};
use super::store::{self, Provenance, RunLock, Shard, Summary, hooks, io, write_atomic};
use super::tail;
use crate::dynamics;
use crate::study::LoadedStudy;
use std::fs;
use std::sync::mpsc;

/// Simulate one sample: its row of the CSV (a pure function of the case and the index).
pub fn sample_row(pc: &PreparedCase, index: u64) -> Row {
    sample_rows(pc, &[index])
        .pop()
        .unwrap_or_else(|| unreachable!("one index in, one row out"))
}

/// The rows of several samples, in the order of `indices`; the rig's samples are
/// simulated side by side ([`dynamics::simulate_batch`]), each row identical to the one
/// [`sample_row`] gives alone.
pub fn sample_rows(pc: &PreparedCase, indices: &[u64]) -> Vec<Row> {
    enum Todo {
        Done(Row),
        Sim(u64, Vec<f64>, dynamics::Params),
    }
    // each input in its column's unit (converted once, here)
    let columns = store::units::input_columns(&pc.rc);
    let todo: Vec<Todo> = indices
        .iter()
        .map(|&index| {
            let values = sample_values(pc, index);
            // a wear-drift stage: this sample's gap widened by its wear so far
            let widen = match pc.gap_growth.as_deref().map(|g| g.get(&index)) {
                None => 0.0,
                Some(Some(dg)) => *dg,
                Some(None) => {
                    let msg = format!("no gap growth for sample {index} in this drift stage");
                    return Todo::Done(Row::failed(index, &columns, &values, true, msg));
                }
            };
            let model = &pc.rc.study.model;
            let y = match super::drift::gap_input(&pc.rc) {
                Some(g) if widen != 0.0 && model.inputs().is_some() => {
                    let mut x = values.clone();
                    x[g] += widen;
                    model.evaluate(&x)
                }
                _ => model.evaluate(&values),
            };
            if let Some(y) = y {
                return Todo::Done(Row::analytic(index, values, y));
            }
            match pc.rc.params(&values) {
                Ok(mut p) => {
                    p.contact.gap += widen;
                    Todo::Sim(index, values, p)
                }
                Err(msg) => Todo::Done(Row::failed(index, &columns, &values, true, msg)),
            }
        })
        .collect();
    let params: Vec<&dynamics::Params> = todo
        .iter()
        .filter_map(|t| match t {
            Todo::Sim(_, _, p) => Some(p),
            Todo::Done(_) => None,
        })
        .collect();
    let mut runs = dynamics::simulate_batch(&params).into_iter();
    todo.into_iter()
        .map(|t| match t {
            Todo::Done(row) => row,
            Todo::Sim(index, values, p) => match runs.next() {
                Some(Ok(r)) => {
                    let mut row = Row::ok(
                        index,
                        &columns,
                        &values,
                        p.contact.x0.hypot(p.contact.y0),
                        &r.outputs,
                    );
                    if r.outputs.regime == dynamics::Regime::Rubbing {
                        // the whirl check's prediction, while the parameters are at hand
                        row.whirl_n = Some(
                            super::result::predicted_whirl_n(&p, r.outputs.orbit_turns_per_cycle)
                                .unwrap_or(f64::NAN),
                        );
                    }
                    row
                }
                Some(Err(err)) => Row::failed(index, &columns, &values, true, err.to_string()),
                None => unreachable!("one run per simulated sample"),
            },
        })
        .collect()
}

/// What a case's simulation sends the run's writer: a row of case k; that case k has
/// sent every row; or that its simulation panicked.
enum Delivery {
    Row(usize, Row),
    Done(usize),
    Lost(usize),
}

/// Sends [`Delivery::Done`] (or [`Delivery::Lost`] when unwinding) when dropped: the end of
/// a case's simulation, however it ends.
struct Finished(mpsc::Sender<Delivery>, usize);

impl Drop for Finished {
    fn drop(&mut self) {
        let k = self.1;
        let _ = self.0.send(if std::thread::panicking() {
            Delivery::Lost(k)
        } else {
            Delivery::Done(k)
        });
    }
}

/// A case ready to compute: its files, its rows so far (by index), and what is missing.
struct CaseState {
    file: CaseFile,
    /// By index; only the rows that exist (a slot per planned sample would cost a shard of
    /// a 10^7-sample run over a gigabyte before its first sample).
    rows: std::collections::BTreeMap<u64, Row>,
    /// Indices of this run (a shard's share) without a saved row.
    missing: Vec<u64>,
    /// Rows already saved (resume).
    saved: u64,
}

/// The saved rows of a case for `--resume`, checked line by line: each must belong to
/// this run (shard) and hold the inputs the design gives its index (a damaged number or
/// a row from elsewhere is refused with its line, not mixed in).
fn load_saved(pc: &PreparedCase, file: &CaseFile, opts: &RunOptions) -> Result<Vec<Row>, RunError> {
    let mut u = vec![0.0; pc.rc.vars.len()];
    let columns = store::units::input_columns(&pc.rc);
    Ok(file.load(&pc.id, |r: &Row| {
        if !opts.shard.is_none_or(|s| s.contains(r.index)) {
            let s = opts.shard.unwrap_or(Shard { index: 0, count: 1 });
            return Err(format!(
                "sample {} is not part of this run (shard {}/{})",
                r.index, s.index, s.count
            ));
        }
        pc.plan.point(r.index, &mut u);
        for (((v, c), &x), (&got, name)) in pc
            .rc
            .vars
            .iter()
            .zip(&columns)
            .zip(&u)
            .zip(r.inputs.iter().zip(&pc.id.columns[1..]))
        {
            let want = c.display(v.dist.quantile(x));
            if got != want {
                return Err(format!(
                    "sample {}: input `{name}` is {got}, the design gives {want}",
                    r.index
                ));
            }
        }
        Ok(())
    })?)
}

/// Run (or resume) the cases into `out`: every sample computed and saved, each case
/// analysed once, the representatives of each case simulated again for their traces,
/// summary.json and provenance.json written. The report is not written here: the caller
/// renders the result (the report layer's `render`) and saves it.
pub fn run(study: &LoadedStudy, opts: &RunOptions) -> Result<RunResult, RunError> {
    run_with(study, opts, None)
}

/// [`run`] with each sample's gap widened by `gaps` (m, by index): one stage of a wear
/// drift ([`super::drift`]); the representatives are not simulated again (the drift's
/// report section reads the stage's summary).
pub fn run_with(
    study: &LoadedStudy,
    opts: &RunOptions,
    gaps: Option<std::sync::Arc<super::drift::GapGrowth>>,
) -> Result<RunResult, RunError> {
    let t0 = std::time::Instant::now();
    let started = store::utc_now();
    let mut cases = prepare(study, opts)?;
    let stage = gaps.is_some();
    for pc in &mut cases {
        pc.gap_growth = gaps.clone();
    }
    // the study as run, checked to resolve to these cases (before anything is written)
    let as_run = study.as_run(&opts.sets, &opts.set_args)?;
    let out = opts
        .out
        .clone()
        .unwrap_or_else(|| default_out(study, opts.shard));
    let (threads, pool) = worker_pool(opts)?;
    // the peak memory, before anything is written
    estimate::check_memory(&cases, opts.shard, opts.progress).map_err(RunError::Options)?;
    // read (and checked) again: the folder may have changed since `prepare` validated
    // the study; these bytes are the ones copied into the run folder
    let own_template = study.report_template()?;

    // never into a signed folder or over the study file (checked before anything is
    // written, the lock file included)
    let study_file = std::path::Path::new(&study.file);
    super::outdir::check_run_out(&out, Some(study_file))?;
    // one run at a time in a folder: an existing folder is locked before its saved work
    // is looked at, a new one as soon as it exists
    let lock = if out.is_dir() {
        Some(RunLock::acquire(&out)?)
    } else {
        None
    };
    // never write over the work of another study, another shard or another shard count
    // (a typo in --out must not destroy finished work), nor mix with saved work unless
    // resuming: every case is checked before anything is written
    refuse_foreign(&out, &cases, opts, stage)?;

    fs::create_dir_all(&out).map_err(io("cannot create output folder", &out))?;
    let _lock = match lock {
        Some(l) => l,
        None => RunLock::acquire(&out)?,
    };
    // what a process killed inside an atomic write left (no other run writes here now)
    store::remove_stale_temporaries(&out)?;
    store::remove_stale_temporaries(&out.join("templates"))?;
    // every case's saved rows (resume) or fresh journal, before any sample is computed:
    // damaged or foreign saved work is refused before the run spends time
    let mut states = Vec::new();
    for pc in &cases {
        let dir = out.join(&pc.id.case);
        fs::create_dir_all(&dir).map_err(io("cannot create output folder", &dir))?;
        store::remove_stale_temporaries(&dir)?;
        let file = CaseFile::new(&dir);
        let mut rows = std::collections::BTreeMap::new();
        if opts.resume {
            for r in load_saved(pc, &file, opts)? {
                rows.insert(r.index, r);
            }
        } else {
            file.start(&pc.id)?;
        }
        let wanted = (0..pc.id.samples).filter(|i| opts.shard.is_none_or(|s| s.contains(*i)));
        let mut saved = 0;
        let mut missing = Vec::new();
        for i in wanted {
            if !rows.contains_key(&i) {
                missing.push(i);
            } else {
                saved += 1;
            }
        }
        states.push(CaseState {
            file,
            rows,
            missing,
            saved,
        });
    }

    // the study as run (every override applied; the report re-renders from it without
    // the original file) and the file as given beside it, written once the saved work is
    // known to be this study's
    write_atomic(&out.join(store::STUDY_AS_RUN), as_run.text.as_bytes())?;
    // (the study file given may be this copy itself, `--resume` of a folder's own copy:
    // never a target)
    if !super::outdir::is_own_original(study_file, &out) {
        write_atomic(&out.join(store::STUDY_ORIGINAL), study.text.as_bytes())?;
    }
    // a study's own report template, copied so that `report DIR` finds it (and uses it
    // only because the study as run names it)
    let mut template = None;
    if let Some(own) = own_template {
        let dst = out.join(crate::study::template::TEMPLATES_DIR);
        fs::create_dir_all(&dst).map_err(io("cannot create", &dst))?;
        write_atomic(
            &dst.join(crate::study::template::TEMPLATE_FILE),
            own.text.as_bytes(),
        )?;
        template = Some(own.text);
    }

    // a long run says how long before it starts
    if opts.progress {
        announce(study, &cases, &states, &pool, threads);
    }

    let total: u64 = states
        .iter()
        .map(|st| st.saved + st.missing.len() as u64)
        .sum();
    let saved_before: u64 = states.iter().map(|st| st.saved).sum();
    let bar = progress_bar(opts.progress, total);
    let mut appended = 0u64;
    hooks::after_append(0);
    // The cases are simulated one after the other on the pool, overlapping: the next
    // case's samples are handed to the pool as soon as this case's first sample is in, and
    // the pool's workers take them only when nothing of this case is left to steal, so a
    // worker that would wait for the other's last batch of a case starts the next case
    // instead. Each finished case's statistics run on the pool while the later cases
    // simulate (the same statistics whenever they run). Rows are journalled as they come,
    // each in its case's file; a case's file is finished when its last row is in and every
    // case before it is finished.
    let n_cases = cases.len();
    let mut files = Vec::with_capacity(n_cases);
    let mut rows = Vec::with_capacity(n_cases);
    let mut missing = Vec::with_capacity(n_cases);
    for st in states {
        bar.inc(st.saved);
        files.push(st.file);
        rows.push(Some(st.rows));
        missing.push(st.missing);
    }
    let mut journals = Vec::with_capacity(n_cases);
    for f in &files {
        journals.push(Some(f.append()?));
    }
    let mut fatal: Option<RunError> = None;
    // set on an error: the workers stop taking samples
    let stop = std::sync::atomic::AtomicBool::new(false);
    // each finished case's statistics: on a thread of their own, not waited for by this
    // scope, so that an interrupt during them is answered at once (tail::wait)
    let (stats_tx, stats_rx) = mpsc::channel();
    let mut stats_threads = Vec::with_capacity(n_cases);
    std::thread::scope(|scope| {
        let (tx, rx) = mpsc::channel::<Delivery>();
        let shared_pool = &pool;
        let (pool, stop, missing, cases) = (&*pool, &stop, &missing, &cases);
        let start = |k: usize| {
            let tx = tx.clone();
            scope.spawn(move || {
                // says Done(k) after every row of the case (the channel keeps each
                // sender's order), or Lost(k) when the simulation panicked (the scope
                // then panics too, once the writer has stopped waiting)
                let _done = Finished(tx.clone(), k);
                pool.install(|| {
                    use rayon::prelude::*;
                    // BATCH consecutive samples per task: simulated side by side
                    missing[k].par_chunks(dynamics::BATCH).for_each_with(
                        tx.clone(),
                        |tx, chunk| {
                            if stop.load(std::sync::atomic::Ordering::Relaxed) || interrupted(opts)
                            {
                                return;
                            }
                            for row in sample_rows(&cases[k], chunk) {
                                let _ = tx.send(Delivery::Row(k, row));
                            }
                        },
                    );
                });
            });
        };
        let mut started = 0;
        if n_cases > 0 {
            bar.set_message(cases[0].id.case.clone());
            start(0);
            started = 1;
        }
        let mut done = 0;
        let mut complete = vec![false; n_cases];
        let mut next_finish = 0;
        while done < n_cases {
            let Ok(msg) = rx.recv() else { break };
            let k = match &msg {
                Delivery::Row(k, _) | Delivery::Done(k) | Delivery::Lost(k) => *k,
            };
            if started == k + 1 && started < n_cases {
                start(started);
                started += 1;
            }
            match msg {
                Delivery::Row(k, row) => {
                    if fatal.is_some() {
                        continue;
                    }
                    let Some(journal) = journals[k].as_mut() else {
                        continue;
                    };
                    if let Err(e) = journal.append(&row) {
                        fatal = Some(e.into());
                        stop.store(true, std::sync::atomic::Ordering::Relaxed);
                        continue;
                    }
                    appended += 1;
                    bar.inc(1);
                    hooks::after_append(appended);
                    if let Some(r) = rows[k].as_mut() {
                        r.insert(row.index, row);
                    }
                }
                Delivery::Lost(k) => {
                    // the scope panics once this loop ends; no later file is finished
                    done += 1;
                    drop(journals[k].take());
                    stop.store(true, std::sync::atomic::Ordering::Relaxed);
                }
                Delivery::Done(k) => {
                    done += 1;
                    drop(journals[k].take());
                    complete[k] = true;
                    if started > k + 1 {
                        bar.set_message(cases[k + 1].id.case.clone());
                    }
                    // the cases' files are finished in case order (a short case may end
                    // before a long one before it)
                    while next_finish < n_cases && complete[next_finish] {
                        let j = next_finish;
                        next_finish += 1;
                        if fatal.is_some() || interrupted(opts) {
                            // every finished sample is in the journal; the file stays
                            // unfinished
                            continue;
                        }
                        let mut finished: Vec<Row> =
                            rows[j].take().unwrap_or_default().into_values().collect();
                        if let Err(e) = files[j].finish(&cases[j].id, &finished) {
                            fatal = Some(e.into());
                            stop.store(true, std::sync::atomic::Ordering::Relaxed);
                            continue;
                        }
                        // the text of the rows is on disk now; the statistics do not read it
                        for r in &mut finished {
                            r.line = String::new();
                        }
                        stats_threads.push(tail::spawn(
                            j,
                            std::sync::Arc::clone(shared_pool),
                            cases[j].id.clone(),
                            finished,
                            stats_tx.clone(),
                        ));
                    }
                }
            }
        }
    });
    drop(stats_tx);
    // from the last sample on, the statistics, the representatives' motions and the
    // files: the serial tail of a run (`wearwork bench` times it)
    let t_stats = std::time::Instant::now();
    let cpu_stats = process_cpu_seconds();
    let interrupted_now = || RunError::Interrupted {
        saved: saved_before + appended,
        total,
        out: out.clone(),
    };
    if let Some(e) = fatal {
        bar.abandon();
        return Err(e);
    }
    if interrupted(opts) {
        // every finished sample is in the journal; the unfinished case files stay so
        bar.abandon();
        return Err(interrupted_now());
    }
    // the statistics of every case, then the test planning, the scorecard and the
    // representatives' motions, waited for while watching for Ctrl-C: an interrupt stops
    // the run within a poll, the samples saved (every case file is finished), the
    // statistics left to `--resume`
    let ids: Vec<store::CaseIdentity> = cases.iter().map(|c| c.id.clone()).collect();
    let job = tail::Job {
        study: study.clone(),
        pool: std::sync::Arc::clone(&pool),
        cases,
        whole: opts.shard.is_none(),
        traces: opts.shard.is_none() && !stage,
    };
    let Some(done) = job.run(stats_rx, stats_threads, opts.interrupt) else {
        bar.abandon();
        return Err(interrupted_now());
    };
    let computed = appended;
    bar.finish_and_clear();
    let tail::Done {
        summaries,
        expectations,
        results,
    } = done;
    let first = ids.first();
    let sweeps = if opts.shard.is_none() {
        super::summary::sweeps(&study.study, &summaries)
    } else {
        Vec::new()
    };
    let summary = Summary {
        format: store::FORMAT,
        study: study.study.name.clone(),
        study_sha256: store::sha256_hex(study.text.as_bytes()),
        study_as_run_sha256: store::sha256_hex(as_run.text.as_bytes()),
        design: first
            .map(|i| i.design.as_str().to_string())
            .unwrap_or_default(),
        seed: first.map(|i| i.seed).unwrap_or_default(),
        overrides: opts.set_args.clone(),
        shard: opts.shard,
        cases: summaries,
        expectations,
        sweeps,
    };
    let id_refs: Vec<&store::CaseIdentity> = ids.iter().collect();
    store::dictionary::write(&out, &summary, &id_refs)?;
    // the study's modal basis, for the report (a shard has no report)
    let basis = if opts.shard.is_none() && !stage {
        study_basis(&as_run.study)?
    } else {
        None
    };
    let stats_s = t_stats.elapsed().as_secs_f64();
    tail::LAST_TAIL_S.store(stats_s.to_bits(), std::sync::atomic::Ordering::Relaxed);
    let cpu_s = process_cpu_seconds() - cpu_stats;
    tail::LAST_TAIL_CPU_S.store(cpu_s.to_bits(), std::sync::atomic::Ordering::Relaxed);
    let wall_s = t0.elapsed().as_secs_f64();
    let date = store::utc_now();
    // a resumed run keeps the record of the invocations before it
    let mut invocations = if opts.resume {
        store::read_json::<Provenance>(&out.join("provenance.json"), "provenance")
            .map(|p| p.all_invocations())
            .unwrap_or_default()
    } else {
        Vec::new()
    };
    invocations.push(store::Invocation {
        date_utc: started.clone(),
        threads,
        wall_time_s: wall_s,
        samples_computed: computed,
        resumed: opts.resume,
    });
    let provenance = Provenance {
        date_utc: Some(date.clone()),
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
    };
    write_atomic(&out.join("provenance.json"), &provenance.json()?)?;
    Ok(RunResult {
        out,
        study: as_run.study,
        original: study.text.clone(),
        basis,
        summary,
        cases: results,
        provenance: Some(provenance),
        template,
        report_date: date,
        computed,
        threads,
        wall_s,
    })
}

pub use super::tail::{last_tail_cpu_seconds, last_tail_seconds, process_cpu_seconds};

/// The run's thread count (`--threads`, else every CPU) and its pool.
fn worker_pool(opts: &RunOptions) -> Result<(usize, std::sync::Arc<rayon::ThreadPool>), RunError> {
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
    Ok((threads, std::sync::Arc::new(pool)))
}

/// Print the estimated duration of a long run (the samples still missing, and each case's
/// statistics after them) on standard error.
fn announce(
    study: &LoadedStudy,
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

/// Whether the run was asked to stop (Ctrl-C).
fn interrupted(opts: &RunOptions) -> bool {
    opts.interrupt
        .is_some_and(|f| f.load(std::sync::atomic::Ordering::Relaxed))
}

/// The first 12 hex digits of a SHA-256, for messages.
fn short(sha: &str) -> &str {
    &sha[..sha.len().min(12)]
}

/// Refuse (exit 2), before anything is written, an output folder whose saved work is not
/// this run's: a run of another study (summary.json, study-original.yaml or a case's
/// run.json of another study), of another shard or shard count (with or without
/// `--resume`), an interrupted run without `--resume`, saved samples of another design,
/// seed, count or `--set` with `--resume`, a `samples.csv` without the run.json that
/// wearwork writes beside it (data from elsewhere), and then any file wearwork did not
/// write ([`super::outdir`]; `stage`: a drift stage's folder). The folder is left as it
/// was.
fn refuse_foreign(
    out: &std::path::Path,
    cases: &[PreparedCase],
    opts: &RunOptions,
    stage: bool,
) -> Result<(), RunError> {
    // again under the lock, which `sign` takes too: a signature made since the first look
    super::outdir::refuse_signed(out, "run into")?;
    refuse_other_runs(out, cases, opts)?;
    let folder = super::outdir::RunFolder {
        study_sha256: cases.first().map(|pc| pc.id.study_sha256.as_str()),
        cases: cases
            .iter()
            .map(|pc| (pc.id.case.as_str(), pc.id.columns.join(",")))
            .collect(),
        stage,
    };
    let strangers = super::outdir::run_strangers(out, &folder);
    super::outdir::refuse_strangers(out, &strangers, "a run folder")
}

/// [`refuse_foreign`]'s saved work of other runs.
fn refuse_other_runs(
    out: &std::path::Path,
    cases: &[PreparedCase],
    opts: &RunOptions,
) -> Result<(), RunError> {
    let Some(first) = cases.first() else {
        return Ok(());
    };
    let this = Shard::words(opts.shard);
    let replace = "choose another --out, or delete that folder to replace it";
    let summary_path = out.join("summary.json");
    let original = out.join(store::STUDY_ORIGINAL);
    let finished = summary_path.exists();
    if finished {
        let saved: Summary = store::read_json(&summary_path, "not a wearwork run summary")?;
        if saved.study != first.id.study || saved.study_sha256 != first.id.study_sha256 {
            let what = if saved.study == first.id.study {
                "an earlier version of this study, since edited"
            } else {
                "another study"
            };
            return Err(RunError::Occupied(format!(
                "{} holds a run of {what} (`{}`, SHA-256 {}…; this run: `{}`, {}…); {replace}",
                out.display(),
                saved.study,
                short(&saved.study_sha256),
                first.id.study,
                short(&first.id.study_sha256)
            )));
        }
        if saved.shard != opts.shard {
            return Err(RunError::Occupied(format!(
                "{} holds a finished run of study `{}`, {} (this run: {}); {replace}",
                out.display(),
                saved.study,
                Shard::words(saved.shard),
                this
            )));
        }
    } else if original.is_file() {
        let bytes = store::read::bytes(&original)?;
        let sha = store::sha256_hex(&bytes);
        if sha != first.id.study_sha256 {
            return Err(RunError::Occupied(format!(
                "{} holds an unfinished run of another study (its {} has SHA-256 {}…; this run's study `{}`: {}…); {replace}",
                out.display(),
                store::STUDY_ORIGINAL,
                short(&sha),
                first.id.study,
                short(&first.id.study_sha256)
            )));
        }
    }
    for pc in cases {
        let dir = out.join(&pc.id.case);
        let file = CaseFile::new(&dir);
        let Some(saved) = file.read_identity()? else {
            // a journal with rows but no identity is not ours (a crash between the two
            // writes of a start leaves at most the header)
            let csv = file.csv();
            if csv.is_file() {
                let bytes = store::read::bytes(&csv)?;
                let rows = String::from_utf8_lossy(&bytes)
                    .lines()
                    .skip(1)
                    .filter(|l| !l.trim().is_empty())
                    .count();
                if rows > 0 {
                    return Err(RunError::Occupied(format!(
                        "{} holds {rows} row(s) of data but no run.json (wearwork writes one beside every samples.csv): these are not samples of this run (case `{}` of `{}`, {this}); move that file away, or choose another --out",
                        csv.display(),
                        pc.id.case,
                        pc.id.study
                    )));
                }
            }
            continue;
        };
        if saved.study != pc.id.study || saved.study_sha256 != pc.id.study_sha256 {
            return Err(RunError::Occupied(format!(
                "{} holds the samples of case `{}` of another study (`{}`, SHA-256 {}…; this run: `{}`, {}…); {replace}",
                dir.display(),
                saved.case,
                saved.study,
                short(&saved.study_sha256),
                pc.id.study,
                short(&pc.id.study_sha256)
            )));
        }
        if saved.shard != pc.id.shard {
            return Err(RunError::Occupied(format!(
                "{} holds the samples of case `{}`, {} (this run: {}); {replace}",
                dir.display(),
                pc.id.case,
                Shard::words(saved.shard),
                this
            )));
        }
        if opts.resume {
            store::check_format(saved.format, &file.run_json())?;
            if let Some(m) = pc
                .id
                .mismatch_labelled(&saved, "in this run", "in the saved samples")
            {
                return Err(store::StoreError::Mismatch(format!(
                    "cannot resume {}: the saved samples come from another run: {m}",
                    dir.display()
                ))
                .into());
            }
        } else if file.has_unfinished()? || (!finished && file.has_rows()?) {
            // a case whose rows are all in, in a run without its summary, is as
            // interrupted as one whose rows are not: the run stopped after its samples
            // (in the statistics, or between two cases' sorted rewrites), and a plain
            // rerun would compute them again
            return Err(RunError::Unfinished(format!(
                "{} holds an interrupted run of case `{}` ({}); add --resume to complete it, or delete that folder to start again",
                dir.display(),
                pc.id.case,
                Shard::words(saved.shard)
            )));
        }
    }
    Ok(())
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
