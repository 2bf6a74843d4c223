//! The schedule of a run's samples. The cases are simulated one after the other on the
//! pool, overlapping: the next case's samples are handed to the pool as soon as this
//! case's first sample is in, and the pool's workers take them only when nothing of this
//! case is left to steal, so a worker that would wait for the other's last batch of a
//! case starts the next case instead. Rows are journalled as they come, each in its
//! case's file; a case is complete when its last row is in (or, stopped early or lost,
//! when its simulation ends), its file is finished (sorted) when it is complete and every
//! case before it is finished, and its statistics are then queued for the pool's workers,
//! who take them between the later cases' batches ([`Analyses`]; the same statistics
//! whenever they run).

use super::RunError;
use super::analyses::Analyses;
use super::folder::CaseState;
use super::plan::{PreparedCase, RunOptions};
use super::sample::sample_rows;
use super::store::casefile::{CaseFile, Journal};
use super::store::csv::Row;
use super::store::hooks;
use super::tail::Outcome;
use crate::dynamics;
use std::collections::BTreeMap;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, Sender};
use std::thread::JoinHandle;

/// What the samples' schedule leaves: the rows appended, and the finished cases'
/// statistics, run or under way (those left after the last batch on a thread of their
/// own, not waited for here, so that an interrupt during them is answered at once:
/// [`super::tail::wait`]).
pub(super) struct Simulated {
    /// Rows appended to the journals by this run.
    pub(super) appended: u64,
    /// Where the statistics arrive.
    pub(super) stats: Receiver<Outcome>,
    /// How many cases' statistics were queued.
    pub(super) queued: usize,
    /// The thread running the statistics left after the last batch.
    pub(super) drain: Option<JoinHandle<()>>,
    /// Cases whose statistics the workers ran between batches.
    pub(super) analysed_early: usize,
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

/// Whether the run was asked to stop (Ctrl-C).
pub(super) fn interrupted(opts: &RunOptions) -> bool {
    opts.interrupt.is_some_and(|f| f.load(Ordering::Relaxed))
}

/// Compute the missing samples of every case (`states`, in the cases' order) on `pool`,
/// journalled as they come and each case's file finished in case order; a failed write
/// stops the run (its error). An interrupt stops the workers taking samples: the caller
/// sees it ([`interrupted`]).
pub(super) fn simulate(
    cases: &[PreparedCase],
    states: Vec<CaseState>,
    pool: &Arc<rayon::ThreadPool>,
    opts: &RunOptions,
    bar: &indicatif::ProgressBar,
) -> Result<Simulated, RunError> {
    hooks::after_append(0);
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
    // set on an error: the workers stop taking samples
    let stop = AtomicBool::new(false);
    let (stats_tx, stats_rx) = mpsc::channel();
    let analyses = Arc::new(Analyses::default());
    let mut w = Writer {
        cases,
        files,
        rows,
        journals,
        complete: vec![false; n_cases],
        received: vec![0; n_cases],
        missing: missing.iter().map(Vec::len).collect(),
        next_finish: 0,
        fatal: None,
        appended: 0,
        stop: &stop,
        opts,
        bar,
        stats_tx,
        analyses: &analyses,
        queued: 0,
    };
    std::thread::scope(|scope| {
        let (tx, rx) = mpsc::channel::<Delivery>();
        let (stop, missing, analyses) = (&stop, &missing, &*analyses);
        let start = |k: usize| {
            let tx = tx.clone();
            scope.spawn(move || {
                // says Done(k) after every row of the case (the channel keeps each
                // sender's order), or Lost(k) when the simulation panicked (the scope
                // then panics too, once the writer has stopped waiting)
                let _done = Finished(tx.clone(), k);
                simulate_case(k, &cases[k], &missing[k], pool, stop, opts, analyses, tx);
            });
        };
        let mut started = 0;
        if n_cases > 0 {
            bar.set_message(cases[0].id.case.clone());
            start(0);
            started = 1;
        }
        let mut done = 0;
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
                Delivery::Row(k, row) => w.row(k, row),
                Delivery::Lost(k) => {
                    // the scope panics once this loop ends; no later file is finished
                    done += 1;
                    w.lost(k);
                    continue;
                }
                Delivery::Done(k) => {
                    done += 1;
                    w.complete(k);
                }
            }
            if w.complete[k] && started > k + 1 {
                bar.set_message(cases[k + 1].id.case.clone());
            }
            w.finish_complete();
        }
    });
    let Writer {
        fatal,
        appended,
        queued,
        ..
    } = w;
    match fatal {
        Some(e) => Err(e),
        None => Ok(Simulated {
            appended,
            stats: stats_rx,
            queued,
            analysed_early: analyses.early(),
            drain: (queued > 0).then(|| analyses.drain(Arc::clone(pool))),
        }),
    }
}

/// Case `k`'s missing samples on the pool, [`dynamics::BATCH`] consecutive samples per
/// task (simulated side by side), each row sent to `tx`; before each batch, a worker runs
/// one finished case's statistics if one is queued.
#[allow(clippy::too_many_arguments)]
fn simulate_case(
    k: usize,
    pc: &PreparedCase,
    missing: &[u64],
    pool: &rayon::ThreadPool,
    stop: &AtomicBool,
    opts: &RunOptions,
    analyses: &Analyses,
    tx: Sender<Delivery>,
) {
    pool.install(|| {
        use rayon::prelude::*;
        missing
            .par_chunks(dynamics::BATCH)
            .for_each_with(tx.clone(), |tx, chunk| {
                if stop.load(Ordering::Relaxed) || interrupted(opts) {
                    return;
                }
                // a finished case's statistics first, then this batch
                analyses.run_one();
                for row in sample_rows(pc, chunk) {
                    let _ = tx.send(Delivery::Row(k, row));
                }
            });
    });
}

/// The run's writer: each case's journal, its rows so far, which cases have sent every
/// row, and the first failed write.
struct Writer<'a> {
    cases: &'a [PreparedCase],
    files: Vec<CaseFile>,
    /// Each case's rows by index (taken when its file is finished).
    rows: Vec<Option<BTreeMap<u64, Row>>>,
    /// Each case's open journal (closed when it has sent every row).
    journals: Vec<Option<Journal>>,
    /// Each case's completeness: every row in, or its simulation ended (stopped early or
    /// lost). Not when the pool's call for it returns, which can be much later: a worker
    /// waiting in it for the case's last batch takes the next case's batches meanwhile,
    /// and the call returns only when those are done too.
    complete: Vec<bool>,
    /// Rows received from each case's simulation.
    received: Vec<usize>,
    /// Rows each case's simulation is to send.
    missing: Vec<usize>,
    /// The next case whose file is finished (in case order).
    next_finish: usize,
    fatal: Option<RunError>,
    appended: u64,
    stop: &'a AtomicBool,
    opts: &'a RunOptions,
    bar: &'a indicatif::ProgressBar,
    stats_tx: Sender<Outcome>,
    analyses: &'a Analyses,
    /// Cases whose statistics were queued.
    queued: usize,
}

impl Writer<'_> {
    /// A failed write: the run stops (the workers take no more samples).
    fn fail(&mut self, e: RunError) {
        self.fatal = Some(e);
        self.stop.store(true, Ordering::Relaxed);
    }

    /// A row of case `k`: appended to its journal (flushed), kept for its sorted file.
    fn row(&mut self, k: usize, row: Row) {
        if self.fatal.is_some() {
            return;
        }
        let Some(journal) = self.journals[k].as_mut() else {
            return;
        };
        if let Err(e) = journal.append(&row) {
            self.fail(e.into());
            return;
        }
        self.appended += 1;
        self.bar.inc(1);
        hooks::after_append(self.appended);
        if let Some(r) = self.rows[k].as_mut() {
            r.insert(row.index, row);
        }
        self.received[k] += 1;
        if self.received[k] == self.missing[k] {
            self.complete(k);
        }
    }

    /// Case `k`'s simulation panicked: its journal closed, the run stopped.
    fn lost(&mut self, k: usize) {
        drop(self.journals[k].take());
        self.stop.store(true, Ordering::Relaxed);
    }

    /// Case `k` has sent every row (or its simulation has ended): its journal closed.
    fn complete(&mut self, k: usize) {
        drop(self.journals[k].take());
        self.complete[k] = true;
    }

    /// The files of the cases complete so far finished in case order (a short case may
    /// end before a long one before it).
    fn finish_complete(&mut self) {
        while self.next_finish < self.cases.len() && self.complete[self.next_finish] {
            let j = self.next_finish;
            self.next_finish += 1;
            if self.fatal.is_some() || interrupted(self.opts) {
                // every finished sample is in the journal; the file stays unfinished
                continue;
            }
            self.finish(j);
        }
    }

    /// Case `j`'s file rewritten sorted, and its statistics queued.
    fn finish(&mut self, j: usize) {
        let mut finished: Vec<Row> = self.rows[j]
            .take()
            .unwrap_or_default()
            .into_values()
            .collect();
        if let Err(e) = self.files[j].finish(&self.cases[j].id, &finished) {
            self.fail(e.into());
            return;
        }
        // the text of the rows is on disk now; the statistics do not read it
        for r in &mut finished {
            r.line = String::new();
        }
        self.analyses
            .push(j, self.cases[j].id.clone(), finished, self.stats_tx.clone());
        self.queued += 1;
    }
}
