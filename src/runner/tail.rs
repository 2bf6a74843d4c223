//! The end of a run, after its last sample: each case's statistics on a thread of its own
//! (started as soon as the case's file is finished, while later cases simulate), then the
//! run's ending ([`super::conclude`]: the test planning, the scorecard and the
//! representatives' motions) on another. The run waits
//! for them while watching the interrupt flag every [`POLL`]: Ctrl-C during the statistics
//! (which take longer than the samples at large counts: 33 s for 400 000 samples) stops the
//! run within a poll instead of when they end. Every sample is saved by then (each case's
//! `samples.csv` is finished before its statistics start), and nothing here writes a file:
//! the threads left behind end with the process, and `--resume` computes the statistics
//! from the saved samples without simulating any again.

use super::store::csv::Row;
use super::store::{CaseIdentity, CaseSummary, hooks};
use super::summary::{Analysed, analyse_case};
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
