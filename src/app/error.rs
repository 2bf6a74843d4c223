//! Why a command failed, and the one table from a failure to the process's exit code.

use crate::dynamics::SimError;
use crate::report::ReportError;
use crate::runner::{RunError, StoreError};
use crate::study::StudyError;
use std::path::PathBuf;
use std::process::ExitCode;

/// A command's failure. Its `Display` is what `main` prints after `error: `.
#[derive(Debug, thiserror::Error)]
pub enum AppError {
    /// A study that cannot be read or used, or a bad `--set` (the study's own message).
    #[error(transparent)]
    Study(#[from] StudyError),
    /// A run, merge, report or calibration that could not go on.
    #[error(transparent)]
    Run(#[from] RunError),
    /// A run folder that cannot be read or written.
    #[error(transparent)]
    Store(#[from] StoreError),
    /// The report (or the calibration page) could not be rendered.
    #[error(transparent)]
    Report(#[from] ReportError),
    /// The study or folder given has nothing this command can work on (no `expect:` block
    /// for `regress`, no `calibration:` block for `calibrate`).
    #[error("{0}")]
    Unusable(String),
    /// One sample's simulation failed (it diverged).
    #[error(transparent)]
    Simulation(#[from] SimError),
    /// A bad command line that clap cannot see: a combination of flags the command's
    /// logic refuses (`merge` without --out, `calibrate --shard` with `--only oat`), an
    /// empty history window.
    #[error("{0}")]
    Usage(String),
    /// The browser that prints `report --pdf` failed, or did not finish in time.
    #[error("{0}")]
    Browser(String),
    /// A file the command writes besides a run folder (the `--history` CSV).
    #[error("cannot write {what} {}: {source}", path.display())]
    WriteFile {
        /// What the file is (e.g. "history file").
        what: &'static str,
        /// Its path.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// Writing to standard output failed (a closed pipe is not reported: see
    /// [`AppError::is_broken_pipe`]).
    #[error(transparent)]
    Output(#[from] std::io::Error),
    /// A result that cannot be written as JSON.
    #[error("cannot write {what} as JSON: {source}")]
    Json {
        /// What the result is (e.g. "the scorecard").
        what: &'static str,
        /// The serialisation error.
        #[source]
        source: serde_json::Error,
    },
    /// `regress`: an expectation is lost, or a declared known failure now passes (the
    /// declaration is stale); rows not evaluated may come with it.
    #[error("regression: {summary} (report: {})", report.display())]
    Regression {
        /// The scorecard's summary line.
        summary: String,
        /// The run's report (`DIR/index.html`).
        report: PathBuf,
    },
    /// `regress`: nothing regressed, but some expectations could not be evaluated on this
    /// run (too few samples, a case not run).
    #[error(
        "incomplete: {summary}; no expectation regressed, but not every one could be evaluated (run with more samples: `wearwork regress STUDY`) (report: {})",
        report.display()
    )]
    Incomplete {
        /// The scorecard's summary line.
        summary: String,
        /// The report of the run.
        report: PathBuf,
    },
    /// `run` / `merge`: every sample of a case failed to simulate (the run folder, with
    /// each sample's error in its samples.csv, is written).
    #[error("every sample of case{} {} failed to simulate: their errors are in {}", if cases.len() == 1 { "" } else { "s" }, cases.join(", "), cases.iter().map(|c| dir.join(c).join("samples.csv").display().to_string()).collect::<Vec<_>>().join(", "))]
    AllFailed {
        /// The cases with no successful sample.
        cases: Vec<String>,
        /// The run folder.
        dir: PathBuf,
    },
}

impl AppError {
    /// The exit code (docs/CLI.md, "Exit codes"): 0 ok, 1 a failure of the machine (a write
    /// refused, disk full) or a regression, 2 bad input (the study, the command line,
    /// saved work that cannot be resumed), 3 a run whose every sample of some case failed
    /// (the folder is written). Clap's own parse errors exit 2 before this.
    pub fn exit_code(&self) -> u8 {
        match self {
            // a study file that cannot be read, or is not a valid study; a bad --set
            AppError::Study(_) => 2,
            // the same, met while running
            AppError::Run(RunError::Study(_)) => 2,
            // bad command-line values (`--samples 0`, an unknown case, a design that cannot
            // give that many points)
            AppError::Run(RunError::Options(_)) => 2,
            // nothing to calibrate against (no `calibration:` or `expect:` block)
            AppError::Run(RunError::Unusable(_)) => 2,
            // the output folder holds an interrupted run (add --resume)
            AppError::Run(RunError::Unfinished(_)) => 2,
            // the output folder holds another study's or another shard's samples
            AppError::Run(RunError::Occupied(_)) => 2,
            // shard folders that do not make one run
            AppError::Run(RunError::Merge(_)) => 2,
            // the operating system refused the worker threads: the machine
            AppError::Run(RunError::Threads { .. }) => 1,
            // stopped with Ctrl-C (the shell's code for SIGINT; the finished samples saved)
            AppError::Run(RunError::Interrupted { .. }) => 130,
            AppError::Run(RunError::Store(e)) | AppError::Store(e) => match e {
                // the study saved in a run folder does not load
                StoreError::Study(_) => 2,
                // a write refused or a read failing in a run folder: the machine
                StoreError::Io { .. } => 1,
                // a result that cannot be serialised: the program
                StoreError::Json { .. } => 1,
                // a damaged samples.csv (with its line), a run.json or summary.json that
                // wearwork did not write, saved work of another run, a folder that is not
                // a (complete) run folder, a folder another run is writing into
                StoreError::Corrupt { .. }
                | StoreError::NotOurs { .. }
                | StoreError::Mismatch(_)
                | StoreError::NotARun(_)
                | StoreError::Locked { .. } => 2,
            },
            // a report template (the study's own) that does not compile or render
            AppError::Report(ReportError::Template(_)) => 2,
            // its renderer's process could not be started: the machine
            AppError::Report(ReportError::Machine(_)) => 1,
            // nothing to regress or calibrate against
            AppError::Unusable(_) => 2,
            // a sample that diverged in `simulate`
            AppError::Simulation(_) => 1,
            // a command line clap accepts but the command does not
            AppError::Usage(_) => 2,
            // the browser of `report --pdf` failed or hung: the machine (a browser not
            // found is bad input: `Unusable`, 2)
            AppError::Browser(_) => 1,
            // the history CSV could not be written: the machine
            AppError::WriteFile { .. } => 1,
            // standard output failed (other than a closed pipe): the machine
            AppError::Output(_) => 1,
            // a result that cannot be serialised
            AppError::Json { .. } => 1,
            // `regress` found a regression
            AppError::Regression { .. } => 1,
            // 3, an incomplete result: `regress` found no regression but could not
            // evaluate every expectation; `run` / `merge` had a case none of whose samples
            // simulated (the folder is written)
            AppError::Incomplete { .. } => 3,
            AppError::AllFailed { .. } => 3,
        }
    }

    /// The process exit code.
    pub fn exit(&self) -> ExitCode {
        ExitCode::from(self.exit_code())
    }

    /// Standard output was closed (`wearwork … | head`): not an error.
    pub fn is_broken_pipe(&self) -> bool {
        matches!(self, AppError::Output(e) if e.kind() == std::io::ErrorKind::BrokenPipe)
    }
}

/// `v` as pretty JSON with a trailing newline; a value that cannot be serialised is an
/// error, never an empty text.
pub fn json_text<T: serde::Serialize + ?Sized>(
    what: &'static str,
    v: &T,
) -> Result<String, AppError> {
    let mut j =
        serde_json::to_string_pretty(v).map_err(|source| AppError::Json { what, source })?;
    j.push('\n');
    Ok(j)
}

/// `v` as a JSON value (to add keys to it).
pub fn json_value<T: serde::Serialize + ?Sized>(
    what: &'static str,
    v: &T,
) -> Result<serde_json::Value, AppError> {
    serde_json::to_value(v).map_err(|source| AppError::Json { what, source })
}
