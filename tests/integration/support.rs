//! The shared scaffolding of the integration tests: running the `wearwork` binary (with
//! arguments, test hooks, a time limit, or as another user), scratch folders, fixture and
//! study paths, reading files, and the `SKIPPED:` line of a test that cannot run here.

use serde_json::Value;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

/// The binary under test.
pub(crate) const BIN: &str = env!("CARGO_BIN_EXE_wearwork");
/// The repository root.
pub(crate) const ROOT: &str = env!("CARGO_MANIFEST_DIR");
/// `tests/fixtures`.
pub(crate) const FIXTURES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures");
/// The shipped studies (`studies/`).
pub(crate) const STUDIES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/studies");

/// The hook that makes `run` abort after the K-th appended row.
pub(crate) const ABORT: &str = "WEARWORK_TEST_ABORT_AFTER";
/// The hook that makes `run` pause (and report it) at a named point.
pub(crate) const PAUSE: &str = "WEARWORK_TEST_PAUSE_AT";
/// The hook that simulates a disk of this many bytes.
pub(crate) const DISK: &str = "WEARWORK_TEST_DISK_BYTES";
/// The hook that overrides the measured CPU time per sample.
pub(crate) const SAMPLE_SECONDS: &str = "WEARWORK_TEST_SAMPLE_SECONDS";

/// The hook that overrides the estimated statistics time per sample.
pub(crate) const STATS_SECONDS: &str = "WEARWORK_TEST_STATS_SECONDS";
/// The hook that sets the machine's memory (bytes).
pub(crate) const MEMORY: &str = "WEARWORK_TEST_MEMORY_BYTES";

/// Every test hook of the runner (`src/runner/hooks.rs`): removed from the environment of
/// each child unless a test sets it.
pub(crate) const HOOKS: [&str; 6] = [ABORT, PAUSE, DISK, SAMPLE_SECONDS, STATS_SECONDS, MEMORY];

/// The variables of a SLURM job that change a run's defaults (`--shard auto`, the thread
/// count): removed from every child's environment, so that the suite means the same
/// inside a SLURM job.
pub(crate) const SLURM_VARS: [&str; 4] = [
    "SLURM_ARRAY_TASK_ID",
    "SLURM_ARRAY_TASK_MIN",
    "SLURM_ARRAY_TASK_COUNT",
    "SLURM_CPUS_PER_TASK",
];

/// A file under `tests/fixtures`, as a string for the command line.
pub(crate) fn fixture(p: &str) -> String {
    format!("{FIXTURES}/{p}")
}

/// A file under `tests/fixtures`, as a path.
pub(crate) fn fixture_path(p: &str) -> PathBuf {
    PathBuf::from(FIXTURES).join(p)
}

/// `tests/fixtures/small.yaml`: a small valid study, 2 tabulated modes, 2 s per sample.
pub(crate) fn small() -> String {
    fixture("small.yaml")
}

/// A shipped study (`studies/NAME`), as a string for the command line.
pub(crate) fn study(name: &str) -> String {
    format!("{STUDIES}/{name}")
}

/// Print that a test did not run here, and why (on stderr, where `cargo test` shows it
/// with `--nocapture` and for a failing test).
pub(crate) fn skipped(test: &str, reason: &str) {
    eprintln!("SKIPPED: {test}: {reason}");
}

// ---------------------------------------------------------------------------------------
// running the binary

/// What one run of the binary gave.
pub(crate) struct Out {
    pub(crate) status: ExitStatus,
    /// `status.code()`: None when killed by a signal.
    pub(crate) code: Option<i32>,
    pub(crate) stdout: String,
    pub(crate) stderr: String,
}

impl Out {
    pub(crate) fn describe(&self) -> String {
        format!(
            "{} (exit code {:?})\n--- stdout\n{}\n--- stderr\n{}",
            self.status, self.code, self.stdout, self.stderr
        )
    }
}

fn out(status: ExitStatus, stdout: Vec<u8>, stderr: Vec<u8>) -> Out {
    Out {
        status,
        code: status.code(),
        stdout: String::from_utf8(stdout).expect("stdout is not UTF-8"),
        stderr: String::from_utf8(stderr).expect("stderr is not UTF-8"),
    }
}

/// The binary with `args`, every test hook removed from its environment.
pub(crate) fn command(args: &[&str]) -> Command {
    let mut cmd = Command::new(BIN);
    cmd.args(args);
    for h in HOOKS.iter().chain(&SLURM_VARS) {
        cmd.env_remove(h);
    }
    cmd
}

/// The uid and gid of `nobody`: a test that needs file permissions to hold runs the binary
/// as this user when it is itself root (root may write into a read-only folder).
pub(crate) const NOBODY: u32 = 65534;

/// `bin` (the binary under test, or a copy of it) with `args`, every test hook removed, run
/// as `user` (uid = gid) when given: the child switches to that uid and gid, with no
/// supplementary groups, between fork and exec (`CommandExt::uid`/`gid`; std clears the
/// groups when a root parent changes the uid), so it has none of root's rights.
pub(crate) fn command_as(bin: &Path, args: &[&str], user: Option<u32>) -> Command {
    let mut cmd = Command::new(bin);
    cmd.args(args);
    for h in HOOKS.iter().chain(&SLURM_VARS) {
        cmd.env_remove(h);
    }
    #[cfg(unix)]
    if let Some(id) = user {
        use std::os::unix::process::CommandExt;
        cmd.uid(id).gid(id);
    }
    cmd
}

/// Run a command to the end and collect what it printed.
pub(crate) fn output(cmd: &mut Command) -> Out {
    let o = cmd.output().expect("cannot run the wearwork binary");
    out(o.status, o.stdout, o.stderr)
}

/// Run the binary with `args`.
pub(crate) fn wearwork(args: &[&str]) -> Out {
    output(&mut command(args))
}

/// Run the binary with some test hooks set (the others removed).
pub(crate) fn wearwork_env(args: &[&str], env: &[(&str, &str)]) -> Out {
    output(command(args).envs(env.iter().copied()))
}

/// Run the binary, killed after `limit` (a regression that starts a huge run instead of
/// refusing it should fail the test, not hang it).
pub(crate) fn wearwork_limited(args: &[&str], limit: Duration) -> Out {
    use std::io::Read;
    let mut child = command(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("cannot run the wearwork binary");
    let t0 = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("try_wait") {
            break status;
        }
        if t0.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            panic!("wearwork {args:?} still running after {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let (mut stdout, mut stderr) = (Vec::new(), Vec::new());
    child
        .stdout
        .take()
        .unwrap()
        .read_to_end(&mut stdout)
        .expect("stdout");
    child
        .stderr
        .take()
        .unwrap()
        .read_to_end(&mut stderr)
        .expect("stderr");
    out(status, stdout, stderr)
}

/// Run and require success: exit 0 and no panic on stderr.
pub(crate) fn ok(args: &[&str]) -> Out {
    let o = wearwork(args);
    assert_eq!(o.code, Some(0), "wearwork {args:?}: {}", o.describe());
    assert!(!o.stderr.contains("panicked"), "{}", o.describe());
    o
}

/// Require success and silence: exit 0 and an empty stderr (no progress bar without a
/// terminal).
pub(crate) fn assert_ok_silent(o: &Out, args: &[&str]) {
    assert_eq!(o.code, Some(0), "wearwork {args:?}: {}", o.describe());
    assert_eq!(
        o.stderr,
        "",
        "wearwork {args:?}: stderr not empty: {}",
        o.describe()
    );
}

/// Run and require success and silence (see [`assert_ok_silent`]).
pub(crate) fn ok_silent(args: &[&str]) -> Out {
    let o = wearwork(args);
    assert_ok_silent(&o, args);
    o
}

/// Require the bad-input exit code 2 with an `error: ` message and no panic.
pub(crate) fn assert_bad_input(o: &Out, args: &[&str]) {
    assert_eq!(o.code, Some(2), "wearwork {args:?}: {}", o.describe());
    assert!(
        !o.stderr.contains("panicked"),
        "wearwork {args:?} panicked: {}",
        o.describe()
    );
    assert!(
        o.stderr.starts_with("error: "),
        "wearwork {args:?}: {}",
        o.describe()
    );
}

/// Run and require bad input (see [`assert_bad_input`]).
pub(crate) fn bad_input(args: &[&str]) -> Out {
    let o = wearwork(args);
    assert_bad_input(&o, args);
    o
}

/// Run with a 20 s limit and require bad input (see [`assert_bad_input`]).
pub(crate) fn bad_input_limited(args: &[&str]) -> Out {
    let o = wearwork_limited(args, Duration::from_secs(20));
    assert_bad_input(&o, args);
    o
}

/// Require that the process died of SIGABRT (the crash hook `ABORT=k`), not a clean exit.
pub(crate) fn assert_crashed(o: &Out, args: &[&str], k: u64) {
    assert!(
        !o.status.success() && o.code != Some(2),
        "wearwork {args:?} with {ABORT}={k} should abort: {}",
        o.describe()
    );
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        assert_eq!(o.status.signal(), Some(6), "not SIGABRT: {}", o.describe());
    }
}

/// Run with the crash hook and require that the process died (abort, not a clean exit).
pub(crate) fn crashed(args: &[&str], k: u64) {
    let o = wearwork_env(args, &[(ABORT, &k.to_string())]);
    assert_crashed(&o, args, k);
}

// ---------------------------------------------------------------------------------------
// folders and files

/// A fresh folder for one test under the system temporary folder, named by the process id
/// and the test name, removed on drop (also when the test fails).
pub(crate) struct Scratch(pub(crate) PathBuf);

impl Scratch {
    pub(crate) fn new(test: &str) -> Scratch {
        let p = std::env::temp_dir().join(format!("wearwork-test-{}-{test}", std::process::id()));
        let _ = fs::remove_dir_all(&p);
        fs::create_dir_all(&p).expect("cannot create the scratch folder");
        Scratch(p)
    }

    pub(crate) fn path(&self) -> &Path {
        &self.0
    }

    /// A path inside the folder.
    pub(crate) fn join(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }

    /// A path inside the folder, as a string for the command line.
    pub(crate) fn at(&self, name: &str) -> String {
        self.0.join(name).display().to_string()
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

/// A text file, or a panic naming it.
pub(crate) fn read(p: impl AsRef<Path>) -> String {
    let p = p.as_ref();
    fs::read_to_string(p).unwrap_or_else(|e| panic!("cannot read {}: {e}", p.display()))
}

/// A JSON file, or a panic naming it.
pub(crate) fn read_json(p: impl AsRef<Path>) -> Value {
    let p = p.as_ref();
    serde_json::from_str(&read(p)).unwrap_or_else(|e| panic!("{} is not JSON: {e}", p.display()))
}

/// The JSON printed on stdout.
pub(crate) fn stdout_json(o: &Out) -> Value {
    serde_json::from_str(&o.stdout)
        .unwrap_or_else(|e| panic!("stdout is not JSON ({e}): {}", o.describe()))
}

// ---------------------------------------------------------------------------------------
// reading what the binary printed

pub(crate) fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

/// The number printed after `marker` (e.g. "stability limit "), up to a space or `)`.
pub(crate) fn number_after(text: &str, marker: &str) -> Option<f64> {
    let i = text.find(marker)? + marker.len();
    let rest = &text[i..];
    let end = rest
        .find(|c: char| c.is_whitespace() || c == ')' || c == ',')
        .unwrap_or(rest.len());
    rest[..end].parse().ok()
}

/// The SVG well-formedness checker of the figure tests (one file, compiled into both test
/// binaries; not part of the shipped library).
#[path = "../../src/report/figures/xmlcheck.rs"]
mod xmlcheck;
pub use xmlcheck::is_well_formed;
