//! Ctrl-C (SIGINT) or SIGTERM during a run. SLURM sends SIGTERM to a job's processes when
//! the job is cancelled (`scancel`) or reaches its time limit, and SIGKILL only `KillWait`
//! seconds (30 by default) later. The first of these signals sets a flag that the runner
//! reads between batches of samples: the samples in progress finish and are saved, the run
//! stops with a message saying how many are saved and how to resume (exit code 130). A
//! second signal ends the program at once (the default actions are restored by the
//! first); the samples saved until then are kept either way, as after any crash.

use std::sync::atomic::{AtomicBool, Ordering};

static STOP: AtomicBool = AtomicBool::new(false);

#[cfg(unix)]
extern "C" fn on_sigint(_: libc::c_int) {
    // only async-signal-safe work here: an atomic store and signal()
    STOP.store(true, Ordering::Relaxed);
    // SAFETY: restoring the default actions is async-signal-safe
    unsafe {
        libc::signal(libc::SIGINT, libc::SIG_DFL);
        libc::signal(libc::SIGTERM, libc::SIG_DFL);
    }
}

/// Install the SIGINT and SIGTERM handler (once; later calls return the same flag) and
/// return the flag it sets, for [`crate::runner::RunOptions::interrupt`].
pub fn on_ctrl_c() -> &'static AtomicBool {
    static INSTALLED: std::sync::Once = std::sync::Once::new();
    INSTALLED.call_once(|| {
        #[cfg(unix)]
        // SAFETY: the handler only stores to an atomic and calls signal(), both
        // async-signal-safe; `on_sigint` has the C signature signal() expects
        unsafe {
            let handler = on_sigint as extern "C" fn(libc::c_int) as libc::sighandler_t;
            libc::signal(libc::SIGINT, handler);
            libc::signal(libc::SIGTERM, handler);
        }
    });
    &STOP
}
