//! The arguments of each command (clap derive types, parsed by the binary). The flags
//! several commands share are one [`Shared`] struct, flattened once into the top-level
//! parser as global flags; each command's struct carries a copy (`shared`, filled in by
//! the dispatch) and refuses the shared flags it does not use.

use super::AppError;
use std::path::PathBuf;

/// Flags shared by the commands that run a study (global: given before or after the
/// command name).
#[derive(clap::Args, Debug, Clone, Default)]
pub struct Shared {
    /// Samples per case (default: the study's `sampling.samples`; regress: more if an
    /// expectation needs more; calibrate: `calibration.samples`; bench --quick: 20).
    #[arg(long, global = true)]
    pub samples: Option<u64>,
    /// Worker threads (default: all cores).
    #[arg(long, global = true)]
    pub threads: Option<usize>,
    /// Output folder (run: reports/<study name>/, a shard: …/shard-I-of-N/; regress:
    /// reports/<study name>-regress/; calibrate: reports/<study name>-calibration/;
    /// merge: required).
    #[arg(long, global = true)]
    pub out: Option<PathBuf>,
    /// NAME=VALUE (run, simulate): a random variable (f Hz, beta °, mu, x m, y m, g m,
    /// m1 kg, m2 kg) or a dotted study path (friction.model=regularized); in `run` a
    /// random variable given here is fixed. Repeatable.
    #[arg(long = "set", value_name = "NAME=VALUE", global = true)]
    pub sets: Vec<String>,
    /// Complete an interrupted run (run, regress): only the missing samples are computed.
    #[arg(long, global = true)]
    pub resume: bool,
}

impl Shared {
    /// A usage error for a shared flag given to a command that does not take it.
    pub fn only(&self, command: &str, takes: &[&str]) -> Result<(), AppError> {
        let given = [
            ("--samples", self.samples.is_some()),
            ("--threads", self.threads.is_some()),
            ("--out", self.out.is_some()),
            ("--set", !self.sets.is_empty()),
            ("--resume", self.resume),
        ];
        match given.iter().find(|(flag, on)| *on && !takes.contains(flag)) {
            Some((flag, _)) => Err(AppError::Usage(format!(
                "`wearwork {command}` does not take {flag}"
            ))),
            None => Ok(()),
        }
    }
}

/// `run`: every sample of every case (or one), saved.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct RunArgs {
    /// Study file (default: the embedded paper study).
    pub study: Option<PathBuf>,
    /// Run only this case.
    #[arg(long)]
    pub case: Option<String>,
    /// Run only shard I of N (indices i with i mod N = I), into its own folder.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// The shared flags, copied in by the dispatch.
    #[arg(skip)]
    pub shared: Shared,
}

/// `merge`: shard folders into the folder an unsharded run would write (`--out`).
#[derive(clap::Args, Debug, Clone, Default)]
pub struct MergeArgs {
    /// Shard folders (each written by `run --shard I/N`).
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// The shared flags, copied in by the dispatch.
    #[arg(skip)]
    pub shared: Shared,
}

/// `report`: DIR/index.html again.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct ReportArgs {
    /// A run folder (written by `run` or `merge`).
    pub dir: PathBuf,
    /// The shared flags, copied in by the dispatch.
    #[arg(skip)]
    pub shared: Shared,
}

/// `regress`: a run or a study against the study's published expectations.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct RegressArgs {
    /// A run folder, or a study file (default: the embedded paper study).
    pub target: Option<PathBuf>,
    /// Print the scorecard as JSON.
    #[arg(long)]
    pub json: bool,
    /// The shared flags, copied in by the dispatch.
    #[arg(skip)]
    pub shared: Shared,
}

/// `calibrate`: each expectation against each unknown of the `calibration:` block.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct CalibrateArgs {
    /// Study file (default: the embedded paper study).
    pub study: Option<PathBuf>,
    /// The shared flags, copied in by the dispatch.
    #[arg(skip)]
    pub shared: Shared,
}

/// `bench`: the speed of the kernel and of the study end to end.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct BenchArgs {
    /// Study file (default: the embedded paper study).
    pub study: Option<PathBuf>,
    /// Short version: 2-s kernel samples, one repeat, 20 samples per case.
    #[arg(long)]
    pub quick: bool,
    /// Best of N runs of each measurement (default 3; --quick: 1).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=100))]
    pub repeat: Option<u64>,
    /// The kernel only (no end-to-end study runs).
    #[arg(long)]
    pub kernel_only: bool,
    /// Simulated time of the kernel samples (s; default: the study's; --quick: 2).
    #[arg(long, value_name = "S")]
    pub kernel_seconds: Option<f64>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// The shared flags, copied in by the dispatch.
    #[arg(skip)]
    pub shared: Shared,
}

/// `check`: validate a study, one line per case.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct CheckArgs {
    /// Study file (default: the embedded paper study).
    pub study: Option<PathBuf>,
    /// The shared flags, copied in by the dispatch.
    #[arg(skip)]
    pub shared: Shared,
}

/// `modes`: the modal basis of a study (or of one case).
#[derive(clap::Args, Debug, Clone, Default)]
pub struct ModesArgs {
    /// Study file (default: the embedded paper study).
    pub study: Option<PathBuf>,
    /// Show this case's basis, its overrides applied (default: the study as written).
    #[arg(long)]
    pub case: Option<String>,
    /// JSON array of {f_hz, m_kg, k_n_per_m, xi, phi_contact, phi_drive}.
    #[arg(long)]
    pub json: bool,
    /// The shared flags, copied in by the dispatch.
    #[arg(skip)]
    pub shared: Shared,
}

/// `simulate`: one deterministic sample of a case.
#[derive(clap::Args, Debug, Clone)]
pub struct SimulateArgs {
    /// Study file (default: the embedded paper study).
    pub study: Option<PathBuf>,
    /// The case to simulate.
    #[arg(long)]
    pub case: String,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Write t, u_x, u_y, F_n, F_t, v_t (decimated) to this CSV file.
    #[arg(long, value_name = "FILE.csv")]
    pub history: Option<PathBuf>,
    /// History start (s); default: the start of the averaging window.
    #[arg(long)]
    pub history_from: Option<f64>,
    /// History end (s); default: t_end.
    #[arg(long)]
    pub history_to: Option<f64>,
    /// Most rows in the history file.
    #[arg(long, default_value_t = 20_000, value_parser = clap::value_parser!(u64).range(1..=10_000_000))]
    pub history_rows: u64,
    /// The shared flags, copied in by the dispatch.
    #[arg(skip)]
    pub shared: Shared,
}
