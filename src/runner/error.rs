//! Why a run, a merge or the loading of a run folder could not go on. The exit code of
//! each variant is in the application's one table (`app::error`).

use super::store::StoreError;
use crate::study::StudyError;

/// Why a run could not go on.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The study does not load or validate.
    #[error(transparent)]
    Study(#[from] StudyError),
    /// The run folder could not be read or written.
    #[error(transparent)]
    Store(#[from] StoreError),
    /// A command-line value the run cannot take (`--samples 0`, `--threads 0`, a case
    /// the study does not have, a design that cannot give that many points, …).
    #[error("{0}")]
    Options(String),
    /// Saved work in the output folder that this run would overwrite.
    #[error("{0}")]
    Unfinished(String),
    /// The output folder holds the samples of another study or another shard.
    #[error("{0}")]
    Occupied(String),
    /// Shard folders that do not make one run.
    #[error("{0}")]
    Merge(String),
    /// The operating system refused the worker threads.
    #[error("cannot start {threads} threads: {message}")]
    Threads {
        /// Threads asked for.
        threads: usize,
        /// rayon's message.
        message: String,
    },
}
