//! The end of a run, after its last sample: the cases' statistics not yet run (each is
//! queued as soon as the case's file is finished, and the pool's workers take them between
//! the later cases' batches: [`super::analyses`]), then the
//! run's ending ([`super::conclude`]: the test planning, the scorecard and the
//! representatives' motions) on another. The run waits
//! for them while watching the interrupt flag every [`POLL`]: Ctrl-C during the statistics
//! (which take longer than the samples at large counts: 33 s for 400 000 samples) stops the
//! run within a poll instead of when they end. Every sample is saved by then (each case's
//! `samples.csv` is finished before its statistics start), and nothing here writes a file:
//! the threads left behind end with the process, and `--resume` computes the statistics
//! from the saved samples without simulating any again.

use super::store::CaseSummary;
use super::summary::Analysed;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::thread::JoinHandle;
use std::time::Duration;

/// How often a wait looks at the interrupt flag.
pub const POLL: Duration = Duration::from_millis(50);

/// One case's statistics: its summary, and (a whole run) its analysed data.
pub type Stats = (CaseSummary, Option<Analysed>);

/// What a case's statistics send: the case's index and its statistics, or the panic that
/// stopped them (raised again where the results are collected, [`wait`]).
pub type Outcome = (usize, std::thread::Result<Stats>);

fn stopped(stop: Option<&AtomicBool>) -> bool {
    stop.is_some_and(|f| f.load(Ordering::Relaxed))
}

/// The statistics of the `expected` cases queued on `analyses` ([`super::analyses`]:
/// run by the pool's workers between batches, the rest by `drain`), in case order; None as
/// soon as `stop` is set. A panic in one is raised here.
pub fn wait(
    rx: Receiver<Outcome>,
    expected: usize,
    drain: Option<JoinHandle<()>>,
    stop: Option<&AtomicBool>,
) -> Option<Vec<Stats>> {
    let mut got: Vec<(usize, Stats)> = Vec::with_capacity(expected);
    while got.len() < expected {
        if stopped(stop) {
            return None;
        }
        match rx.recv_timeout(POLL) {
            Ok((k, Ok(r))) => got.push((k, r)),
            Ok((_, Err(e))) => std::panic::resume_unwind(e),
            Err(RecvTimeoutError::Timeout) => {}
            Err(RecvTimeoutError::Disconnected) => {
                // every job has ended and one did not send: the drain panicked
                if let Some(Err(e)) = drain.map(JoinHandle::join) {
                    std::panic::resume_unwind(e);
                }
                unreachable!("a case's statistics ended without their result and without a panic");
            }
        }
    }
    if let Some(h) = drain {
        let _ = h.join();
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
