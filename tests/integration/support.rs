//! The shared scaffolding of the integration tests: running the `wearwork` binary (with
//! arguments, test hooks, a time limit, or as another user), scratch folders, fixture and
//! study paths, reading files, and the `SKIPPED:` line of a test that cannot run here.

use serde_json::Value;
use std::collections::HashMap;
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

/// Run a command to the end and collect what it printed. A binary the test has just
/// copied can be "busy" (ETXTBSY) for a moment: another test thread's fork may still hold
/// the copy's write descriptor until its child execs (a known race of copying an
/// executable in a multi-threaded process), so that error is retried for up to 5 s.
pub(crate) fn output(cmd: &mut Command) -> Out {
    let mut tries = 0;
    let o = loop {
        match cmd.output() {
            Err(e) if e.kind() == std::io::ErrorKind::ExecutableFileBusy && tries < 250 => {
                tries += 1;
                std::thread::sleep(std::time::Duration::from_millis(20));
            }
            r => break r.expect("cannot run the wearwork binary"),
        }
    };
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
// study variants

/// A study file's text, changed for one test and written into its scratch folder:
/// `StudyVariant::small().edit("mu: 0.2", "mu: 0.3").write(&t, "mu.yaml")`. Every edit
/// requires the text it replaces to be there (a fixture that drifts fails the test that
/// relies on it, at the edit, instead of testing the unchanged file).
#[derive(Clone)]
pub(crate) struct StudyVariant {
    /// The file it was read from, for the messages.
    origin: String,
    text: String,
}

impl StudyVariant {
    /// `tests/fixtures/small.yaml` (see [`small`]).
    pub(crate) fn small() -> StudyVariant {
        StudyVariant::of(small())
    }

    /// Any study file: a fixture ([`fixture`]), a shipped study ([`study`]), a run
    /// folder's `study.yaml`.
    pub(crate) fn of(path: impl AsRef<Path>) -> StudyVariant {
        let path = path.as_ref();
        StudyVariant {
            origin: path.display().to_string(),
            text: read(path),
        }
    }

    /// `from` replaced by `to`, its first occurrence.
    pub(crate) fn edit(mut self, from: &str, to: &str) -> StudyVariant {
        self.require(from);
        self.text = self.text.replacen(from, to, 1);
        self
    }

    /// `from` replaced by `to`, every occurrence.
    pub(crate) fn edit_all(mut self, from: &str, to: &str) -> StudyVariant {
        self.require(from);
        self.text = self.text.replace(from, to);
        self
    }

    /// Each `(from, to)` in turn, as [`StudyVariant::edit`].
    pub(crate) fn edits(self, edits: &[(&str, &str)]) -> StudyVariant {
        edits.iter().fold(self, |v, (from, to)| v.edit(from, to))
    }

    /// The text before its `cases:` line (the study without its cases), to append others.
    pub(crate) fn without_cases(mut self) -> StudyVariant {
        let at = self
            .text
            .find("\ncases:\n")
            .unwrap_or_else(|| panic!("{} has no `cases:` line", self.origin));
        self.text.truncate(at + 1);
        self
    }

    /// The study's cases replaced by `cases` (the text of the list, and whatever follows
    /// it).
    pub(crate) fn cases(self, cases: &str) -> StudyVariant {
        self.without_cases().append("cases:\n").append(cases)
    }

    /// `more` appended to the text.
    pub(crate) fn append(mut self, more: &str) -> StudyVariant {
        self.text.push_str(more);
        self
    }

    /// Any other change of the text.
    pub(crate) fn map(mut self, f: impl FnOnce(String) -> String) -> StudyVariant {
        self.text = f(self.text);
        self
    }

    /// The text as it is now.
    pub(crate) fn text(&self) -> &str {
        &self.text
    }

    /// Written to `path`.
    pub(crate) fn write_to(&self, path: impl AsRef<Path>) {
        let path = path.as_ref();
        fs::write(path, &self.text)
            .unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
    }

    /// Written as `name` in `t`: its path, as a string for the command line.
    pub(crate) fn write(&self, t: &Scratch, name: &str) -> String {
        let p = t.at(name);
        self.write_to(&p);
        p
    }

    fn require(&self, from: &str) {
        assert!(
            self.text.contains(from),
            "{} (as edited so far) has no `{from}`",
            self.origin
        );
    }
}

// ---------------------------------------------------------------------------------------
// samples.csv

/// `DIR/c1/samples.csv`: the journal of the one case of [`small`].
pub(crate) fn csv_path(dir: &str) -> PathBuf {
    Path::new(dir).join("c1").join("samples.csv")
}

/// A `samples.csv` read whole: its header and its rows, each split into as many fields as
/// the header has (the error column is last and may hold commas); a row with fewer fields
/// fails the test.
pub(crate) struct SamplesCsv {
    pub(crate) header: Vec<String>,
    pub(crate) rows: Vec<Vec<String>>,
}

impl SamplesCsv {
    /// The file at `p`.
    pub(crate) fn read(p: impl AsRef<Path>) -> SamplesCsv {
        let p = p.as_ref();
        let text = read(p);
        let mut lines = text.lines();
        let header: Vec<String> = lines
            .next()
            .unwrap_or_default()
            .split(',')
            .map(str::to_string)
            .collect();
        let rows = lines
            .map(|l| {
                let f: Vec<String> = l.splitn(header.len(), ',').map(str::to_string).collect();
                assert_eq!(f.len(), header.len(), "{}: {l}", p.display());
                f
            })
            .collect();
        SamplesCsv { header, rows }
    }

    /// `DIR/CASE/samples.csv`.
    pub(crate) fn of(dir: impl AsRef<Path>, case: &str) -> SamplesCsv {
        SamplesCsv::read(dir.as_ref().join(case).join("samples.csv"))
    }

    /// The position of the column `name`.
    pub(crate) fn col(&self, name: &str) -> usize {
        self.header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column `{name}` in {:?}", self.header))
    }

    /// The column `name`, as written.
    pub(crate) fn column(&self, name: &str) -> Vec<&str> {
        let j = self.col(name);
        self.rows.iter().map(|r| r[j].as_str()).collect()
    }

    /// The column `name` as numbers, with each row's sample index (a field that is not a
    /// number, such as a failed sample's empty output, fails the test).
    pub(crate) fn indexed(&self, name: &str) -> Vec<(u64, f64)> {
        let j = self.col(name);
        self.rows
            .iter()
            .map(|r| {
                let index = r[0].parse().unwrap_or_else(|_| panic!("index in {r:?}"));
                let value = r[j].parse().unwrap_or_else(|_| panic!("`{name}` in {r:?}"));
                (index, value)
            })
            .collect()
    }

    /// The rows as maps from column name to field.
    pub(crate) fn maps(&self) -> Vec<HashMap<String, String>> {
        self.rows
            .iter()
            .map(|r| self.header.iter().cloned().zip(r.iter().cloned()).collect())
            .collect()
    }
}

/// The complete data lines of a journal (its header and an unterminated last line, a
/// write cut short, left out).
pub(crate) fn data_rows(p: &Path) -> Vec<String> {
    let text = read(p);
    let mut lines: Vec<&str> = text.split('\n').collect();
    lines.pop(); // "" after the final newline, or a line cut short
    lines.iter().skip(1).map(|s| s.to_string()).collect()
}

/// The index column of [`data_rows`].
pub(crate) fn indices(p: &Path) -> Vec<u64> {
    data_rows(p)
        .iter()
        .map(|l| l.split(',').next().unwrap().parse().expect("index"))
        .collect()
}

/// samples.csv, run.json, columns.json (case c1), summary.json and columns.json of two
/// output folders, byte for byte.
pub(crate) fn assert_same_run(a: &str, b: &str) {
    for rel in [
        "c1/samples.csv",
        "c1/run.json",
        "c1/columns.json",
        "summary.json",
        "columns.json",
    ] {
        let (pa, pb) = (Path::new(a).join(rel), Path::new(b).join(rel));
        let (ta, tb) = (read(&pa), read(&pb));
        if ta != tb {
            let first = ta
                .lines()
                .zip(tb.lines())
                .enumerate()
                .find(|(_, (x, y))| x != y)
                .map(|(k, (x, y))| format!("line {}:\n  {x}\n  {y}", k + 1))
                .unwrap_or_else(|| {
                    format!("{} vs {} lines", ta.lines().count(), tb.lines().count())
                });
            panic!("{rel} differs between {a} and {b}: {first}");
        }
    }
}

// ---------------------------------------------------------------------------------------
// the report's page

/// Every `<svg …>…</svg>` element of a page, in order.
pub(crate) fn svgs(html: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut rest = html;
    while let Some(i) = rest.find("<svg") {
        let tail = &rest[i..];
        let j = tail.find("</svg>").expect("an <svg> without </svg>") + "</svg>".len();
        out.push(&tail[..j]);
        rest = &tail[j..];
    }
    out
}

/// The texts of the `<text>` elements of an SVG (trimmed, tags inside removed).
pub(crate) fn svg_texts(svg: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(p) = rest.find("<text") {
        let after = &rest[p..];
        let (Some(open), Some(close)) = (after.find('>'), after.find("</text>")) else {
            break;
        };
        out.push(after[open + 1..close].trim().to_string());
        rest = &after[close..];
    }
    out
}

/// The figure (`<figure>…</figure>`) of the page whose caption contains `caption`.
pub(crate) fn figure_with<'a>(html: &'a str, caption: &str) -> &'a str {
    let at = html
        .find(caption)
        .unwrap_or_else(|| panic!("no caption `{caption}`"));
    let start = html[..at]
        .rfind("<figure>")
        .expect("a caption outside a figure");
    let end = at + html[at..].find("</figure>").unwrap();
    &html[start..end]
}

/// The Chromium of the browser tests: `WEARWORK_CHROMIUM`, else `chromium` on PATH
/// (Debian's package; `.ci/run` installs it). None, with `test`'s `SKIPPED:` line, when
/// there is none — never in CI, where a missing browser fails the test.
pub(crate) fn chromium(test: &str) -> Option<PathBuf> {
    let found = std::env::var_os("WEARWORK_CHROMIUM")
        .map(PathBuf::from)
        .or_else(|| {
            std::env::var_os("PATH").and_then(|paths| {
                std::env::split_paths(&paths)
                    .map(|d| d.join("chromium"))
                    .find(|p| p.is_file())
            })
        });
    if found.is_none() {
        assert!(
            std::env::var_os("CI").is_none(),
            "chromium is missing in CI: .ci/run should have installed it"
        );
        skipped(
            test,
            "no chromium on PATH and WEARWORK_CHROMIUM unset (install Debian's `chromium`)",
        );
    }
    found
}

// ---------------------------------------------------------------------------------------
// reading what the binary printed

pub(crate) fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

/// N in the "N samples computed in …" line of `run`.
pub(crate) fn computed(o: &Out) -> u64 {
    let line = o
        .stdout
        .lines()
        .find(|l| l.contains("samples computed"))
        .unwrap_or_else(|| panic!("no `samples computed` line: {}", o.describe()));
    line.split_whitespace()
        .next()
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("cannot parse `{line}`"))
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
