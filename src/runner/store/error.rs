//! Why a run folder could not be read or written ([`StoreError`]), and the one way an
//! operating-system error becomes one ([`io`]): its own part, so that every other part of
//! the store names it without importing the folder's face back (no circle).

use std::path::Path;

/// Why the run folder could not be read or written.
#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    /// The study saved in the folder does not load (its own exit code).
    #[error(transparent)]
    Study(#[from] crate::study::StudyError),
    /// The operating system refused a read or a write (exit code 1 in `app::error`).
    #[error("{what} {path}: {source}")]
    Io {
        /// What was being done, e.g. "cannot write".
        what: &'static str,
        /// The file or folder.
        path: String,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A saved file is damaged: the line (and column) at fault and what is wrong (exit
    /// code 2).
    #[error(
        "{path}:{line}{}: {what}; the saved samples are not usable (delete the folder to start again)",
        .column.map(|c| format!(":{c}")).unwrap_or_default()
    )]
    Corrupt {
        /// The file.
        path: String,
        /// Its line (1-based).
        line: usize,
        /// The column (1-based, in characters) where the field at fault starts, when the
        /// fault is in one field.
        column: Option<usize>,
        /// What is wrong with it.
        what: String,
    },
    /// A saved JSON file is not what wearwork writes (exit code 2).
    #[error("{path}: {what}: {detail}")]
    NotOurs {
        /// The file.
        path: String,
        /// What it should have been, e.g. "not a wearwork run description".
        what: String,
        /// The parser's message.
        detail: String,
    },
    /// Saved work that belongs to another run (exit code 2).
    #[error("{0}")]
    Mismatch(String),
    /// The folder is not a complete run folder (exit code 2).
    #[error("{0}")]
    NotARun(String),
    /// Another run is writing into the folder (exit code 2).
    #[error(
        "{dir} is in use by another wearwork run (its lock {dir}/.wearwork.lock is held); wait for that run to finish, or choose another --out"
    )]
    Locked {
        /// The folder.
        dir: String,
    },
    /// A result could not be turned into JSON (a program error; exit code 1 in `app::error`).
    #[error("cannot write {what} as JSON: {source}")]
    Json {
        /// What was being written.
        what: String,
        /// serde_json's error.
        #[source]
        source: serde_json::Error,
    },
}

/// A function that turns an [`std::io::Error`] into a [`StoreError::Io`] naming `path`.
pub fn io(what: &'static str, path: &Path) -> impl FnOnce(std::io::Error) -> StoreError {
    let path = path.display().to_string();
    move |source| StoreError::Io { what, path, source }
}
