//! The end of a run, after its last sample: each case's statistics on a thread of its own
//! (started as soon as the case's file is finished, while later cases simulate), then the
//! test planning, the scorecard and the representatives' motions on another. The run waits
//! for them while watching the interrupt flag every [`POLL`]: Ctrl-C during the statistics
//! (which take longer than the samples at large counts: 33 s for 400 000 samples) stops the
//! run within a poll instead of when they end. Every sample is saved by then (each case's
//! `samples.csv` is finished before its statistics start), and nothing here writes a file:
//! the threads left behind end with the process, and `--resume` computes the statistics
//! from the saved samples without simulating any again.

use super::plan::PreparedCase;
use super::result::{CaseResult, case_result, has_section};
use super::store::csv::Row;
use super::store::{CaseIdentity, CaseSummary, ModelKind, hooks};
use super::summary::{Analysed, add_planning, analyse_case, scorecard};
use crate::study::LoadedStudy;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender};
use std::thread::JoinHandle;
use std::time::Duration;

/// How often a wait looks at the interrupt flag.
pub const POLL: Duration = Duration::from_millis(50);

/// One case's statistics: its summary, and (a whole run) its analysed data.
pub type Stats = (CaseSummary, Option<Analysed>);

fn stopped(stop: Option<&AtomicBool>) -> bool {
    stop.is_some_and(|f| f.load(Ordering::Relaxed))
}

/// Start the statistics of case `k` (its finished rows, in index order) on a thread of
/// their own, on `pool`; the result is sent to `tx` with `k`.
pub fn spawn(
    k: usize,
    pool: Arc<rayon::ThreadPool>,
    id: CaseIdentity,
    rows: Vec<Row>,
    tx: Sender<(usize, Stats)>,
) -> (usize, JoinHandle<()>) {
    let h = std::thread::spawn(move || {
        hooks::at("analysis");
        let r = pool.install(|| analyse_case(&id, &rows));
        drop(rows);
        let _ = tx.send((k, r));
    });
    (k, h)
}

/// The statistics of the cases started by [`spawn`] (every sender but theirs dropped), in
/// case order; None as soon as `stop` is set. A panic in one is raised here.
pub fn wait(
    rx: Receiver<(usize, Stats)>,
    threads: Vec<(usize, JoinHandle<()>)>,
    stop: Option<&AtomicBool>,
) -> Option<Vec<Stats>> {
    let mut got: Vec<(usize, Stats)> = Vec::with_capacity(threads.len());
    while got.len() < threads.len() {
        if stopped(stop) {
            return None;
        }
        match rx.recv_timeout(POLL) {
            Ok(r) => got.push(r),
            Err(RecvTimeoutError::Timeout) => {}
            Err(RecvTimeoutError::Disconnected) => {
                // every thread has ended and one did not send: it panicked
                for (_, h) in threads {
                    if let Err(e) = h.join() {
                        std::panic::resume_unwind(e);
                    }
                }
                unreachable!("a statistics thread ended without its result and without a panic");
            }
        }
    }
    got.sort_by_key(|(k, _)| *k);
    Some(got.into_iter().map(|(_, s)| s).collect())
}

/// `f` on a thread of its own, waited for; None as soon as `stop` is set (the thread is
/// left to end with the process). A panic in `f` is raised here.
pub fn wait_for<T: Send + 'static>(
    stop: Option<&AtomicBool>,
    f: impl FnOnce() -> T + Send + 'static,
) -> Option<T> {
    let (tx, rx) = mpsc::channel();
    let h = std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    loop {
        if stopped(stop) {
            return None;
        }
        match rx.recv_timeout(POLL) {
            Ok(v) => {
                let _ = h.join();
                return Some(v);
            }
            Err(RecvTimeoutError::Timeout) => {}
            Err(RecvTimeoutError::Disconnected) => {
                if let Err(e) = h.join() {
                    std::panic::resume_unwind(e);
                }
                unreachable!("the run's tail ended without its result and without a panic");
            }
        }
    }
}

/// What the run computes after the statistics: owned, for [`wait_for`].
pub struct Job {
    /// The study as given.
    pub study: LoadedStudy,
    /// The run's thread pool.
    pub pool: Arc<rayon::ThreadPool>,
    /// The run's cases.
    pub cases: Vec<PreparedCase>,
    /// A whole run (not a shard): the scorecard of the expectations is computed.
    pub whole: bool,
    /// The representatives' motions are simulated (a whole run, not a drift stage).
    pub traces: bool,
}

/// What a [`Job`] gives.
pub struct Done {
    /// The summaries, with the test planning added.
    pub summaries: Vec<CaseSummary>,
    /// The scorecard (a whole run with expectations).
    pub expectations: Option<crate::analysis::expect::Scorecard>,
    /// The report's part of each case with a section.
    pub results: Vec<CaseResult>,
}

impl Job {
    /// The statistics of every case ([`wait`]), then [`Self::compute`] on a thread of its
    /// own ([`wait_for`]); None as soon as `stop` is set.
    pub fn run(
        self,
        rx: Receiver<(usize, Stats)>,
        threads: Vec<(usize, JoinHandle<()>)>,
        stop: Option<&AtomicBool>,
    ) -> Option<Done> {
        let stats = wait(rx, threads, stop)?;
        let mut summaries = Vec::new();
        let mut analysed = Vec::new();
        for (cs, an) in stats {
            summaries.push(cs);
            analysed.extend(an);
        }
        wait_for(stop, move || self.compute(summaries, analysed))
    }

    /// The test planning, the scorecard and (when asked) the representatives' motions of
    /// the cases' summaries and analysed data (in case order), the cases side by side
    /// (each simulates its representatives in one lane batch).
    pub fn compute(self, mut summaries: Vec<CaseSummary>, mut analysed: Vec<Analysed>) -> Done {
        let Job {
            study,
            pool,
            cases,
            whole,
            traces,
        } = self;
        if ModelKind::of(&study.study.model).is_wear_rate() {
            pool.install(|| add_planning(&study.study, &mut analysed, &mut summaries));
        }
        let expectations = if whole {
            pool.install(|| scorecard(&study.study.expect, &analysed))
        } else {
            None
        };
        let results = if traces {
            pool.install(|| {
                use rayon::prelude::*;
                cases
                    .into_par_iter()
                    .zip(analysed)
                    .filter(|(pc, _)| has_section(&study, &pc.id.case))
                    .map(|(pc, a)| case_result(pc.rc, pc.id, a))
                    .collect()
            })
        } else {
            Vec::new()
        };
        Done {
            summaries,
            expectations,
            results,
        }
    }
}

/// The serial tail of the last [`super::run`] in this process (s): from its last sample to its
/// result (the last case's statistics, the test planning and scorecard, the
/// representatives' motions and the whirl check, summary.json and provenance.json);
/// what `wearwork bench` reports as "statistics after the last sample".
pub fn last_tail_seconds() -> f64 {
    f64::from_bits(LAST_TAIL_S.load(std::sync::atomic::Ordering::Relaxed))
}

pub(super) static LAST_TAIL_S: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

/// The CPU time of every thread of the process during [`last_tail_seconds`] (s; NaN
/// where the platform does not say): on a loaded machine, the work the tail did.
pub fn last_tail_cpu_seconds() -> f64 {
    f64::from_bits(LAST_TAIL_CPU_S.load(std::sync::atomic::Ordering::Relaxed))
}

pub(super) static LAST_TAIL_CPU_S: std::sync::atomic::AtomicU64 =
    std::sync::atomic::AtomicU64::new(0);

/// User + system CPU time of the whole process so far (s; NaN off Unix).
pub fn process_cpu_seconds() -> f64 {
    #[cfg(unix)]
    {
        // SAFETY: getrusage writes one rusage struct into the zeroed value it is given.
        let mut ru: libc::rusage = unsafe { std::mem::zeroed() };
        if unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut ru) } == 0 {
            let t = |v: libc::timeval| v.tv_sec as f64 + crate::units::US.to_si(v.tv_usec as f64);
            return t(ru.ru_utime) + t(ru.ru_stime);
        }
        f64::NAN
    }
    #[cfg(not(unix))]
    {
        f64::NAN
    }
}
