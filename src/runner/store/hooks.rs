//! Test hooks: environment variables that make `run` crash, pause, run out of disk space
//! or misjudge its duration at a chosen point, so that the fault tests can drive the real
//! binary. They exist only in a build with the `fault-hooks` feature, which the test suite
//! turns on (the crate is its own dev-dependency with that feature, see Cargo.toml): a
//! `cargo build`/`cargo install` binary ignores these variables, and its hooks compile to
//! nothing. In a test build each variable is read once; when none is set the cost is one
//! relaxed atomic load per write.
//!
//! | variable | effect |
//! |---|---|
//! | `WEARWORK_TEST_ABORT_AFTER=K` | abort (SIGABRT) right after the K-th row was appended |
//! | `WEARWORK_TEST_PAUSE_AT=append:K` | after the K-th appended row (0: before the first), print `wearwork test hook: paused at append:K` on stderr and sleep until killed |
//! | `WEARWORK_TEST_PAUSE_AT=write:NAME[:K]` | the same, inside the first (K-th) atomic write of a file named NAME (`summary.json`, `samples.csv`, `index.html`, …): half of its bytes are in the temporary file, not yet flushed nor renamed. A fresh run writes each case's `samples.csv` twice: its header when it starts (all cases start before the first sample) and the sorted rows when the case is done |
//! | `WEARWORK_TEST_PAUSE_AT=sign:read` | `sign`, under the folder's lock, after it read `signoff.json` and before it hashes, renders and writes anything: print the pause line, then wait until the file `WEARWORK_TEST_RESUME_FILE` exists (forever when unset) and go on (the test of two signers at once) |
//! | `WEARWORK_TEST_DISK_BYTES=N` | a disk that is full after N bytes: the runner's writes (rows, atomic files) together get N bytes, then fail with `No space left on device` (the write that overflows stores what fits) |
//! | `WEARWORK_TEST_PAUSE_AT=analysis` | the same, when the first case's statistics start (its `samples.csv` is finished): the statistics then never end, as if they took very long |
//! | `WEARWORK_TEST_SAMPLE_SECONDS=S` | the estimate of one sample's duration (s) used for the estimated duration, instead of a timed probe |
//! | `WEARWORK_TEST_STATS_SECONDS=S` | the estimate of the statistics' duration per sample (s), instead of a timed probe |
//! | `WEARWORK_TEST_MEMORY_BYTES=N` | the machine's memory (all of it and what is available), instead of /proc/meminfo |
//!
//! K counts the rows appended by this process, over all cases.

/// The message printed when a pause point is reached (tests wait for it on stderr).
pub const PAUSED: &str = "wearwork test hook: paused at ";

#[cfg(feature = "fault-hooks")]
pub use imp::{
    after_append, at, memory_bytes, pause_point, sample_seconds, statistics_seconds, write_all,
    write_file,
};

/// Without the `fault-hooks` feature: no crash, no pause, no simulated disk.
#[cfg(not(feature = "fault-hooks"))]
mod off {
    use std::io::{self, Write};

    /// Called after each appended row (nothing happens in this build).
    #[inline(always)]
    pub fn after_append(_appended: u64) {}

    /// A named pause point (nothing happens in this build).
    #[inline(always)]
    pub fn pause_point(_point: &str) {}

    /// No forced estimate in this build.
    #[inline(always)]
    pub fn sample_seconds() -> Option<f64> {
        None
    }

    /// No forced estimate in this build.
    #[inline(always)]
    pub fn statistics_seconds() -> Option<f64> {
        None
    }

    /// No forced memory in this build.
    #[inline(always)]
    pub fn memory_bytes() -> Option<u64> {
        None
    }

    /// A named pause point (nothing happens in this build).
    #[inline(always)]
    pub fn at(_point: &str) {}

    /// `w.write_all(bytes)`.
    #[inline(always)]
    pub fn write_all(w: &mut impl Write, bytes: &[u8]) -> io::Result<()> {
        w.write_all(bytes)
    }

    /// `w.write_all(bytes)`.
    #[inline(always)]
    pub fn write_file(_name: &str, w: &mut impl Write, bytes: &[u8]) -> io::Result<()> {
        w.write_all(bytes)
    }
}
#[cfg(not(feature = "fault-hooks"))]
pub use off::{
    after_append, at, memory_bytes, pause_point, sample_seconds, statistics_seconds, write_all,
    write_file,
};

#[cfg(feature = "fault-hooks")]
mod imp {
    use super::PAUSED;
    use std::io::{self, Write};
    use std::sync::OnceLock;
    use std::sync::atomic::{AtomicU64, Ordering};

    struct Hooks {
        abort_after: Option<u64>,
        pause_at: Option<String>,
        disk_bytes: Option<u64>,
        sample_seconds: Option<f64>,
        statistics_seconds: Option<f64>,
        memory_bytes: Option<u64>,
    }

    fn hooks() -> &'static Hooks {
        static H: OnceLock<Hooks> = OnceLock::new();
        H.get_or_init(|| {
            let var = |k: &str| std::env::var(k).ok();
            Hooks {
                abort_after: var("WEARWORK_TEST_ABORT_AFTER").and_then(|s| s.parse().ok()),
                pause_at: var("WEARWORK_TEST_PAUSE_AT"),
                disk_bytes: var("WEARWORK_TEST_DISK_BYTES").and_then(|s| s.parse().ok()),
                sample_seconds: var("WEARWORK_TEST_SAMPLE_SECONDS").and_then(|s| s.parse().ok()),
                statistics_seconds: var("WEARWORK_TEST_STATS_SECONDS").and_then(|s| s.parse().ok()),
                memory_bytes: var("WEARWORK_TEST_MEMORY_BYTES").and_then(|s| s.parse().ok()),
            }
        })
    }

    /// Bytes the simulated disk still takes (`u64::MAX`: no simulated limit).
    static DISK_LEFT: AtomicU64 = AtomicU64::new(u64::MAX);
    static DISK_INIT: OnceLock<()> = OnceLock::new();

    fn pause(point: &str) -> ! {
        eprintln!("{PAUSED}{point}");
        let _ = io::stderr().flush();
        loop {
            std::thread::sleep(std::time::Duration::from_secs(3600));
        }
    }

    /// Called after each appended row, with the count of rows appended so far by this process
    /// (and with 0 when a case's journal is opened).
    pub fn after_append(appended: u64) {
        let h = hooks();
        if appended > 0 && h.abort_after.is_some_and(|n| appended >= n) {
            std::process::abort();
        }
        if let Some(p) = &h.pause_at
            && p.strip_prefix("append:")
                .and_then(|k| k.parse::<u64>().ok())
                .is_some_and(|k| k == appended)
        {
            pause(p);
        }
    }

    /// The pause point inside the atomic write of `name`, if this write is the one: `write:NAME`
    /// is its first write, `write:NAME:K` its K-th.
    fn pause_in_write(name: &str) -> Option<&'static str> {
        static WRITES: AtomicU64 = AtomicU64::new(0);
        let p = hooks().pause_at.as_deref()?;
        let spec = p.strip_prefix("write:")?;
        let (n, k) = match spec.rsplit_once(':') {
            Some((n, k)) => (n, k.parse::<u64>().ok()?),
            None => (spec, 1),
        };
        if n != name {
            return None;
        }
        (WRITES.fetch_add(1, Ordering::Relaxed) + 1 == k).then_some(p)
    }

    /// The pause point `point` (`sign:read`), if it is the one set: say so, then wait
    /// until the file named by `WEARWORK_TEST_RESUME_FILE` exists (checked every 10 ms),
    /// or forever when that variable is unset.
    pub fn pause_point(point: &str) {
        if hooks().pause_at.as_deref() != Some(point) {
            return;
        }
        let Some(resume) = std::env::var_os("WEARWORK_TEST_RESUME_FILE") else {
            pause(point)
        };
        eprintln!("{PAUSED}{point}");
        let _ = io::stderr().flush();
        while !std::path::Path::new(&resume).exists() {
            std::thread::sleep(std::time::Duration::from_millis(10));
        }
    }

    /// The estimate of one sample's duration forced by the environment, if any.
    pub fn sample_seconds() -> Option<f64> {
        hooks()
            .sample_seconds
            .filter(|s| s.is_finite() && *s >= 0.0)
    }

    /// The estimate of the statistics' duration per sample forced by the environment.
    pub fn statistics_seconds() -> Option<f64> {
        hooks()
            .statistics_seconds
            .filter(|s| s.is_finite() && *s >= 0.0)
    }

    /// The machine's memory forced by the environment (bytes).
    pub fn memory_bytes() -> Option<u64> {
        hooks().memory_bytes
    }

    /// The pause point `point` (`WEARWORK_TEST_PAUSE_AT=point`): pause there, the first
    /// time it is reached.
    pub fn at(point: &str) {
        static ONCE: std::sync::Once = std::sync::Once::new();
        if hooks().pause_at.as_deref() == Some(point) {
            ONCE.call_once(|| pause(point));
        }
    }

    /// Write `bytes` to `w` through the simulated disk: all of them, or what still fits and
    /// then `No space left on device`.
    pub fn write_all(w: &mut impl Write, bytes: &[u8]) -> io::Result<()> {
        DISK_INIT.get_or_init(|| {
            if let Some(n) = hooks().disk_bytes {
                DISK_LEFT.store(n, Ordering::Relaxed);
            }
        });
        if DISK_LEFT.load(Ordering::Relaxed) == u64::MAX {
            return w.write_all(bytes);
        }
        let len = bytes.len() as u64;
        let granted = DISK_LEFT
            .fetch_update(Ordering::Relaxed, Ordering::Relaxed, |left| {
                Some(left.saturating_sub(len))
            })
            .unwrap_or(0)
            .min(len);
        w.write_all(&bytes[..granted as usize])?;
        if granted < len {
            w.flush()?;
            return Err(io::Error::from_raw_os_error(28)); // ENOSPC
        }
        Ok(())
    }

    /// The content of an atomically written file: through the simulated disk, with the pause
    /// point `write:NAME` half-way.
    pub fn write_file(name: &str, w: &mut impl Write, bytes: &[u8]) -> io::Result<()> {
        if let Some(point) = pause_in_write(name) {
            let half = bytes.len() / 2;
            write_all(w, &bytes[..half])?;
            w.flush()?;
            pause(point);
        }
        write_all(w, bytes)
    }
}
