//! The study runner: every sample of every case, in parallel, saved as it finishes,
//! resumable, shardable, and byte-identical whatever the thread count or shard split.
//!
//! Layout of an output folder:
//! ```text
//! DIR/summary.json            per case: counts and W̄ statistics (deterministic)
//! DIR/columns.json            name, unit and meaning of every CSV column and summary key
//! DIR/provenance.json         threads, wall time, versions, date (not deterministic)
//! DIR/<case>/run.json         what these samples are: study hash, design, seed, count, shard
//! DIR/<case>/samples.csv      one row per sample, sorted by index once the case is done
//! DIR/<case>/columns.json     name, unit and meaning of each of its columns
//! ```
//! Every output is in one table of display units ([`store::units`]: W̄ in mW, lengths in
//! mm, …); the study stays SI.
//! While a case runs, `samples.csv` is its journal: rows are appended and flushed in
//! completion order, so an interrupted run keeps every finished sample. At the end of the
//! case the file is rewritten sorted by index (temporary file, then rename). A row is a
//! pure function of (study, overrides, design, seed, index), so the sorted file does not
//! depend on threads, shards or interruptions.
//!
//! Faults: every case's saved rows are read and checked (line by line, against the design)
//! before the first sample is computed. A write that fails (disk full, no permission)
//! stops the run at once with exit code 1, naming the file and the OS error; files are
//! replaced atomically, so the ones written before keep their content, and the journal
//! keeps every row appended before the failure (a row cut short is dropped and computed
//! again by `--resume`). The fault tests reach these points through [`store::hooks`].
//!
//! Modules, lowest first (each names only modules before it): [`store`] (the run folder
//! on disk: atomic writes, journal, lock, loader, file names), [`error`], [`summary`]
//! (statistics once per case), [`outdir`] (what an `--out` may hold), [`plan`] (options,
//! cases planned, the per-sample hook, duration estimate), [`estimate`] (the statistics'
//! duration and the peak memory, before the run), [`result`] (what a run hands its
//! caller: [`RunResult`]; the representatives' motions), `sample` (one sample's row),
//! `folder` (the run folder claimed: lock, refusals, saved state, the study files),
//! `tail` (the statistics after the last sample, waited for while watching for Ctrl-C),
//! `schedule` (the samples computed and journaled), `conclude` (the end a run, a merge
//! and an opened folder share), `open` (a saved folder as a result), [`merge`] (shards
//! into one folder), [`execute`] (one run into one folder), [`drift`] (the stages of a
//! drift study), `run` ([`run`]: the study, then its stages).
//!
//! The commands' engines beside the run (each names only the modules above, never
//! another of these): [`calibrate`] (calibrate's variants, joint design, scoring; its
//! result types in [`calibration`]), [`signoff`] (sign's claim, rules, seal and write;
//! verify's checks; whether a signed report may be written — the record itself is
//! [`store::signoff`]), [`bench`] (bench's measurements), [`fit`] (`modes --fit`),
//! [`nominal`] (one case's nominal sample: `simulate` and `check`'s preview),
//! [`outfile`] (what a single-file output may replace).

pub mod bench;
pub mod bench_floor;
pub mod bench_rig;
pub mod calibrate;
pub mod calibration;
pub mod drift;
pub mod drift_verdict;
pub mod drive_data;
pub mod dtauto;
pub mod dtstep;
pub mod error;
pub mod estimate;
pub mod execute;
pub mod fit;
pub mod merge;
pub mod nominal;
pub mod outdir;
pub mod outfile;
pub mod plan;
pub mod recheck;
pub mod repeats;
pub mod result;
pub mod signoff;
pub mod store;
pub mod summary;

mod analyses;
mod conclude;
mod folder;
mod open;
mod run;
mod sample;
mod schedule;
mod tail;

pub use drift_verdict::DriftVerdict;
pub use error::RunError;
pub use open::{from_saved, open};
pub use plan::{
    ANNOUNCE_ABOVE_S, CaseCost, MAX_SAMPLES, PROBE_STEPS, PreparedCase, RunOptions, SampleHook,
    default_out, duration_notice, human_duration, prepare, sample_values,
};
pub use result::{CaseResult, Motion, RunResult, RunTiming, StageRun, Trace};
pub use run::{run, run_stage};
pub use sample::{sample_row, sample_rows};
pub use store::{CaseIdentity, CaseSummary, Shard, StoreError, Summary, WbarStats};
pub use summary::{Analysed, analyse_case, analysis_input, scorecard, scorecard_of};
pub use tail::process_cpu_seconds;
