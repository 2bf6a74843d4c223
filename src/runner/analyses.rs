//! The statistics of a run's finished cases, run by the pool's workers between batches of
//! samples of the later cases ([`Analyses`]), the rest after the last sample.

use super::store::csv::Row;
use super::store::{CaseIdentity, hooks};
use super::summary::analyse_case;
use super::tail::Outcome;
use std::collections::VecDeque;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::Sender;
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

/// One case's statistics, waiting for a worker.
struct Job {
    k: usize,
    id: CaseIdentity,
    rows: Vec<Row>,
    tx: Sender<Outcome>,
}

/// The statistics of the finished cases, waiting for a worker: a worker of the pool takes
/// one before each batch of samples it starts ([`Analyses::run_one`]), so a case's
/// statistics run while the cases after it simulate. A job handed to the pool from
/// outside (`pool.install` from a thread of its own) waits until the pool has no batch
/// left, since its workers take their own queued work first: that made a finished case's
/// statistics wait for the next case's last sample. What is left when the simulation ends
/// runs on the pool then ([`Analyses::drain`]). The statistics of a case are the same
/// whenever and wherever they run.
#[derive(Default)]
pub struct Analyses {
    jobs: Mutex<VecDeque<Job>>,
    /// Set while a job is queued (read before each batch without taking the lock).
    queued: AtomicBool,
    /// Set when the simulation has ended ([`Analyses::drain`]).
    draining: AtomicBool,
    /// Jobs run before that, by the workers between batches.
    early: AtomicUsize,
}

impl Analyses {
    /// Queue case `k`'s statistics on its finished rows (in index order); the outcome
    /// goes to `tx`.
    pub fn push(&self, k: usize, id: CaseIdentity, rows: Vec<Row>, tx: Sender<Outcome>) {
        let mut jobs = self.jobs.lock().unwrap_or_else(|e| e.into_inner());
        jobs.push_back(Job { k, id, rows, tx });
        self.queued.store(true, Ordering::Release);
    }

    /// Take the next queued job, if any.
    fn take(&self) -> Option<Job> {
        if !self.queued.load(Ordering::Acquire) {
            return None;
        }
        let mut jobs = self.jobs.lock().unwrap_or_else(|e| e.into_inner());
        let job = jobs.pop_front();
        self.queued.store(!jobs.is_empty(), Ordering::Release);
        job
    }

    /// Run one queued case's statistics, if any (a worker before its next batch); whether
    /// one ran.
    pub fn run_one(&self) -> bool {
        let Some(Job { k, id, rows, tx }) = self.take() else {
            return false;
        };
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            hooks::at("analysis");
            analyse_case(&id, &rows)
        }));
        drop(rows);
        if !self.draining.load(Ordering::Acquire) {
            self.early.fetch_add(1, Ordering::Relaxed);
        }
        let _ = tx.send((k, r));
        true
    }

    /// Jobs the workers ran between batches (before [`Analyses::drain`]).
    pub fn early(&self) -> usize {
        self.early.load(Ordering::Relaxed)
    }

    /// Every job left, on `pool`, on a thread of its own (not waited for here: the
    /// caller waits for the outcomes while watching Ctrl-C).
    pub fn drain(self: Arc<Self>, pool: Arc<rayon::ThreadPool>) -> JoinHandle<()> {
        self.draining.store(true, Ordering::Release);
        std::thread::spawn(move || pool.install(|| while self.run_one() {}))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A worker's call runs one queued case's statistics; the drain every one left; each
    /// outcome names its case, whichever order they ran in.
    #[test]
    fn queued_statistics_run_one_at_a_time_then_the_rest() {
        let study = crate::study::load_str(crate::study::DELAUNE2000, "delaune2000.yaml")
            .expect("the embedded study")
            .validate(&crate::study::Overrides::none())
            .expect("it validates");
        let opts = super::super::RunOptions {
            samples: Some(4),
            threads: Some(1),
            ..Default::default()
        };
        let cases = super::super::prepare(&study, &opts).expect("the study plans");
        assert_eq!(cases.len(), 2);
        let a = Arc::new(Analyses::default());
        assert!(!a.run_one(), "nothing queued yet");
        let (tx, rx) = std::sync::mpsc::channel();
        a.push(1, cases[1].id.clone(), Vec::new(), tx.clone());
        a.push(0, cases[0].id.clone(), Vec::new(), tx);
        assert!(a.run_one());
        let (k, r) = rx.try_recv().expect("one outcome");
        assert_eq!(k, 1);
        assert_eq!(r.expect("no panic").0.name, "case2");
        assert!(rx.try_recv().is_err(), "one job per call");
        assert_eq!(a.early(), 1);
        let pool = Arc::new(
            rayon::ThreadPoolBuilder::new()
                .num_threads(1)
                .build()
                .unwrap(),
        );
        Arc::clone(&a).drain(pool).join().unwrap();
        let (k, r) = rx.try_recv().expect("the rest");
        assert_eq!((k, r.expect("no panic").0.name.as_str()), (0, "case1"));
        assert!(!a.run_one());
        assert_eq!(a.early(), 1, "the drain's jobs are not early");
    }
}
