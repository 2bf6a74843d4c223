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
    /// The study has nothing this command can work on (no `calibration:` or `expect:`
    /// block for `calibrate`, a joint design that cannot be drawn).
    #[error("{0}")]
    Unusable(String),
    /// Saved work in the output folder that this run would overwrite.
    #[error("{0}")]
    Unfinished(String),
    /// The output folder holds the samples of another study or another shard.
    #[error("{0}")]
    Occupied(String),
    /// Shard folders that do not make one run.
    #[error("{0}")]
    Merge(String),
    /// Stopped on request (Ctrl-C): every finished sample is saved, the folder is not
    /// complete (when every sample is saved, the statistics were not computed).
    #[error("{}", interrupted_words(*.saved, *.total, .out))]
    Interrupted {
        /// Samples saved in the folder (this invocation's and earlier ones').
        saved: u64,
        /// Samples the run (or the shard) has in all.
        total: u64,
        /// The run folder.
        out: std::path::PathBuf,
    },
    /// The operating system refused the worker threads.
    #[error("cannot start {threads} threads: {message}")]
    Threads {
        /// Threads asked for.
        threads: usize,
        /// rayon's message.
        message: String,
    },
}

/// The message of [`RunError::Interrupted`]: how many samples are saved and what
/// `--resume` does with them (when all are, it only computes the statistics).
fn interrupted_words(saved: u64, total: u64, out: &std::path::Path) -> String {
    if saved >= total {
        format!(
            "interrupted after the last sample, during the statistics: all {total} samples are saved in {}, the statistics and the report are not computed; run the same command with --resume to compute them from the saved samples (no sample is simulated again)",
            out.display()
        )
    } else {
        format!(
            "interrupted: {saved} of {total} samples are saved in {}; run the same command with --resume to compute the other {}",
            out.display(),
            total - saved
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_interrupt_after_the_last_sample_says_what_resume_does() {
        let out = std::path::PathBuf::from("reports/x");
        let e = RunError::Interrupted {
            saved: 400,
            total: 400,
            out: out.clone(),
        };
        let m = e.to_string();
        assert!(
            m.contains("all 400 samples are saved in reports/x")
                && m.contains("--resume to compute them from the saved samples")
                && !m.contains("the other 0"),
            "{m}"
        );
        let e = RunError::Interrupted {
            saved: 10,
            total: 400,
            out,
        };
        assert_eq!(
            e.to_string(),
            "interrupted: 10 of 400 samples are saved in reports/x; run the same command with --resume to compute the other 390"
        );
    }
}
