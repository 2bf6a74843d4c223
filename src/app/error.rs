//! Why a command failed, and the one table from a failure to the process's exit code.

use crate::dynamics::SimError;
use crate::runner::RunError;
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
    /// One sample's simulation failed (it diverged).
    #[error(transparent)]
    Simulation(#[from] SimError),
    /// A bad command line that clap cannot see: a flag the command does not take, an
    /// empty history window.
    #[error("{0}")]
    Usage(String),
    /// A file the command writes besides a run folder (the `--history` CSV).
    #[error("cannot write {what} {}: {source}", path.display())]
    WriteFile {
        what: &'static str,
        path: PathBuf,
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
        what: &'static str,
        #[source]
        source: serde_json::Error,
    },
    /// `regress`: an expectation is lost (or a known failure passes, or one could not be
    /// evaluated).
    #[error("regression: {summary} (report: {})", report.display())]
    Regression { summary: String, report: PathBuf },
}

impl AppError {
    /// The exit code (README "Commands"): 0 ok, 1 a failure of the machine (a write
    /// refused, disk full) or a regression, 2 bad input (the study, the command line,
    /// saved work that cannot be resumed). Clap's own parse errors exit 2 before this.
    pub fn exit_code(&self) -> u8 {
        match self {
            // a study file that cannot be read, or is not a valid study; a bad --set
            AppError::Study(_) => 2,
            // the same, met while running
            AppError::Run(RunError::Study(_)) => 2,
            // bad command-line values, saved work that does not match the study
            AppError::Run(RunError::Input(_)) => 2,
            // a write refused or a read failing in a run folder: the machine
            AppError::Run(RunError::Io { .. }) => 1,
            // a sample that diverged in `simulate`
            AppError::Simulation(_) => 1,
            // a command line clap accepts but the command does not
            AppError::Usage(_) => 2,
            // the history CSV could not be written: the machine
            AppError::WriteFile { .. } => 1,
            // standard output failed (other than a closed pipe): the machine
            AppError::Output(_) => 1,
            // a result that cannot be serialised
            AppError::Json { .. } => 1,
            // `regress` found a regression
            AppError::Regression { .. } => 1,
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
