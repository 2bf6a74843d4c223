//! The arguments of each command (clap derive types, parsed by the binary): the
//! [`Command`] enum (one variant per command, its one-line `about` and its `long_about`),
//! each command's own struct, and the small flag groups several commands share
//! ([`Sampling`], [`Threads`], [`Output`], [`Sets`], [`Resume`]). A command flattens only
//! the groups it takes, so clap itself refuses any other flag (exit 2) and a command's
//! `--help` lists only what it accepts; no flag is global.

use std::path::PathBuf;

/// `--samples N` (run, regress, calibrate, bench).
#[derive(clap::Args, Debug, Clone, Default)]
pub struct Sampling {
    /// Samples per case (default: the study's `sampling.samples`; regress: more if an
    /// expectation needs more; calibrate: `calibration.samples`; bench --quick: 20).
    #[arg(long, value_name = "N", value_parser = samples)]
    pub samples: Option<u64>,
}

/// `--threads N` (run, regress, calibrate).
#[derive(clap::Args, Debug, Clone, Default)]
pub struct Threads {
    /// Worker threads (default: SLURM_CPUS_PER_TASK when set, else every CPU this process
    /// may run on; more than that is clamped to it, with a notice).
    #[arg(long, value_name = "N", value_parser = threads)]
    pub threads: Option<usize>,
}

/// `--out DIR`: the folder a command writes (run, merge, regress, calibrate, compare).
#[derive(clap::Args, Debug, Clone, Default)]
pub struct Output {
    /// Output folder (run: reports/<study name>/, a shard: …/shard-I-of-N/; regress:
    /// reports/<study name>-regress/; calibrate: reports/<study name>-calibration/;
    /// compare: reports/compare-A-B/; merge: required).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// `--set NAME=VALUE`, repeatable (run, simulate, check).
#[derive(clap::Args, Debug, Clone, Default)]
pub struct Sets {
    /// NAME=VALUE: a random variable (f Hz, beta °, mu, x m, y m, g m, m1 kg, m2 kg) or a
    /// dotted study path (friction.model=regularized); in `run` a random variable given
    /// here is fixed. Repeatable.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub sets: Vec<String>,
}

/// `--resume` (run, regress, calibrate).
#[derive(clap::Args, Debug, Clone, Default)]
pub struct Resume {
    /// Complete an interrupted run: only the missing samples are computed (calibrate
    /// always resumes: its finished points and variants are reused).
    #[arg(long)]
    pub resume: bool,
}

// Every numeric option has a stated range, checked when the command line is read (exit 2,
// the range in the message): a value outside it is refused before anything runs, so none
// can overflow a conversion (`--timeout 1e300` panicked turning into a Duration) or ask
// for unbounded work. The ranges are listed in docs/STUDY.md ("Limits").

/// Longest `--timeout` of `report --pdf` (s): an hour.
pub const MAX_TIMEOUT_S: f64 = 3600.0;
/// Longest `bench --kernel-seconds` (s): an hour of simulated time.
pub const MAX_KERNEL_SECONDS: f64 = 3600.0;
/// Latest time of `simulate --history-from/--history-to` (s); the window must also lie
/// in the study's 0 to t_end, checked against the study.
pub const MAX_HISTORY_S: f64 = 1.0e9;

/// A time on the command line (s): a finite number from 0 to `max`.
fn seconds_upto(text: &str, max: f64) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(t) if t.is_finite() && (0.0..=max).contains(&t) => Ok(t),
        Ok(_) => Err(format!(
            "a time in seconds from 0 to {max:e} is expected, not {text}"
        )),
        Err(_) => Err(format!("`{text}` is not a number (a time in seconds)")),
    }
}

/// A time of the history window (s): 0 to [`MAX_HISTORY_S`].
fn seconds(text: &str) -> Result<f64, String> {
    seconds_upto(text, MAX_HISTORY_S)
}

/// A duration on the command line (s): above 0 and at most `max`.
fn duration_upto(text: &str, max: f64) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(t) if t.is_finite() && t > 0.0 && t <= max => Ok(t),
        Ok(_) => Err(format!(
            "a duration in seconds above 0 and at most {max} is expected, not {text}"
        )),
        Err(_) => Err(format!("`{text}` is not a number (a duration in seconds)")),
    }
}

/// `report --pdf --timeout`: above 0, at most [`MAX_TIMEOUT_S`].
fn timeout(text: &str) -> Result<f64, String> {
    duration_upto(text, MAX_TIMEOUT_S)
}

/// `bench --kernel-seconds`: above 0, at most [`MAX_KERNEL_SECONDS`].
fn kernel_seconds(text: &str) -> Result<f64, String> {
    duration_upto(text, MAX_KERNEL_SECONDS)
}

/// `--samples`: 1 to [`crate::study::MAX_SAMPLES`] per case.
fn samples(text: &str) -> Result<u64, String> {
    let max = crate::study::MAX_SAMPLES;
    match text.trim().parse::<u64>() {
        Ok(n) if (1..=max).contains(&n) => Ok(n),
        Ok(n) => Err(format!(
            "--samples {n}: expected 1 to {max} samples per case"
        )),
        Err(_) => Err(format!(
            "`{text}` is not a whole number of samples (1 to {max} per case)"
        )),
    }
}

/// `--threads`: at least 1 (more than the CPUs available is clamped to them where the
/// threads are started, [`super::slurm::worker_threads`]).
fn threads(text: &str) -> Result<usize, String> {
    match text.trim().parse::<u64>() {
        Ok(0) => Err("--threads 0: at least one thread is needed (1 to the CPUs available)".into()),
        Ok(n) => Ok(usize::try_from(n).unwrap_or(usize::MAX)),
        Err(_) => Err(format!(
            "`{text}` is not a whole number of threads (1 to the CPUs available)"
        )),
    }
}

/// `run`: every sample of every case (or one), saved.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct RunArgs {
    /// Study file (default: the embedded paper study).
    pub study: Option<PathBuf>,
    /// Run only this case.
    #[arg(long, value_name = "NAME")]
    pub case: Option<String>,
    /// Run only shard I of N (indices i with i mod N = I), into its own folder; `auto`:
    /// the task of a SLURM job array (SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN of
    /// SLURM_ARRAY_TASK_COUNT).
    #[arg(long, value_name = "I/N|auto")]
    pub shard: Option<String>,
    /// A wear-drift study: run only this stage of the drift cases (or of `--case`): 0 is
    /// the ordinary run, S ≥ 1 goes into OUT/drift/<case>/stage-SS/ and needs stage S−1
    /// complete. Without it, `run` runs stage 0 and then every stage in order.
    #[arg(long, value_name = "S")]
    pub stage: Option<u32>,
    /// --samples (a flag group).
    #[command(flatten)]
    pub sampling: Sampling,
    /// --threads (a flag group).
    #[command(flatten)]
    pub threads: Threads,
    /// --out (a flag group).
    #[command(flatten)]
    pub output: Output,
    /// --set (a flag group).
    #[command(flatten)]
    pub sets: Sets,
    /// --resume (a flag group).
    #[command(flatten)]
    pub resume: Resume,
}

/// `merge`: shard folders into the folder an unsharded run would write (`--out`).
#[derive(clap::Args, Debug, Clone, Default)]
pub struct MergeArgs {
    /// Shard folders (each written by `run --shard I/N`).
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// --out (a flag group).
    #[command(flatten)]
    pub output: Output,
}

/// `report`: DIR/index.html again.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct ReportArgs {
    /// A run folder (written by `run` or `merge`).
    pub dir: PathBuf,
    /// Print the report to this PDF file through a headless Chromium instead (the run
    /// folder is not written).
    #[arg(long, value_name = "FILE.pdf")]
    pub pdf: Option<PathBuf>,
    /// The browser that prints the PDF (default: the first of chromium, chromium-browser,
    /// google-chrome, google-chrome-stable on PATH).
    #[arg(long, value_name = "PATH", requires = "pdf")]
    pub browser: Option<PathBuf>,
    /// The page size of the PDF (default: the study's `signoff.paper`, else A4).
    #[arg(long, value_enum, value_name = "SIZE", requires = "pdf")]
    pub paper: Option<PaperArg>,
    /// The longest the browser may take to print (s, above 0 and at most 3600); it is
    /// stopped after that.
    #[arg(long, value_name = "S", default_value_t = 60.0, value_parser = timeout, requires = "pdf")]
    pub timeout: f64,
    /// Replace an existing PDF (only a file that is a PDF, never one inside a run folder).
    #[arg(long, requires = "pdf")]
    pub force: bool,
}

/// `regress`: a run or a study against the study's published expectations.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct RegressArgs {
    /// A run folder, or a study file (default: the embedded paper study).
    pub target: Option<PathBuf>,
    /// Print the scorecard as JSON.
    #[arg(long)]
    pub json: bool,
    /// --samples (a flag group).
    #[command(flatten)]
    pub sampling: Sampling,
    /// --threads (a flag group).
    #[command(flatten)]
    pub threads: Threads,
    /// --out (a flag group).
    #[command(flatten)]
    pub output: Output,
    /// --resume (a flag group).
    #[command(flatten)]
    pub resume: Resume,
}

/// Which parts of a calibration `calibrate --only` runs.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum CalibrationPart {
    /// The one-at-a-time variants (`calibration.unknowns`): the sensitivity view.
    Oat,
    /// The joint design (`calibration.joint`).
    Joint,
}

/// `calibrate`: each expectation against each unknown of the `calibration:` block.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct CalibrateArgs {
    /// Study file (default: the embedded paper study).
    pub study: Option<PathBuf>,
    /// Run only this part (default: both, the joint design when the study has one).
    #[arg(long, value_enum, value_name = "PART")]
    pub only: Option<CalibrationPart>,
    /// Compute only the joint points i with i mod N = I (into OUT/joint/, nothing else
    /// written); `auto`: the task of a SLURM job array. A later `calibrate` without
    /// --shard (same --out) computes the missing points and writes the page.
    #[arg(long, value_name = "I/N|auto")]
    pub shard: Option<String>,
    /// --samples (a flag group).
    #[command(flatten)]
    pub sampling: Sampling,
    /// --threads (a flag group).
    #[command(flatten)]
    pub threads: Threads,
    /// --out (a flag group).
    #[command(flatten)]
    pub output: Output,
    /// --resume (a flag group).
    #[command(flatten)]
    pub resume: Resume,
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
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=100))]
    pub repeat: Option<u64>,
    /// The kernel only (no end-to-end study runs).
    #[arg(long)]
    pub kernel_only: bool,
    /// Also time the statistics and report of N samples of the first case shortened to
    /// 0.2 s (target: at most 10 s after the last sample, peak memory at most 200 MB).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(8..=10_000_000))]
    pub large: Option<u64>,
    /// Simulated time of the kernel samples (s, above 0 and at most 3600; default: the
    /// study's; --quick: 2; never longer than the study's).
    #[arg(long, value_name = "S", value_parser = kernel_seconds)]
    pub kernel_seconds: Option<f64>,
    /// Run the whole table on one kernel path: the kernel rows of that instruction set
    /// only, and the study runs on its fastest kernel (refused when this processor lacks
    /// it). Default: a row per kernel this processor runs, the study on the widest.
    #[arg(long, value_name = "ISA", value_parser = ["scalar", "sse2", "avx2", "avx512"])]
    pub kernel: Option<String>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// --samples (a flag group).
    #[command(flatten)]
    pub sampling: Sampling,
}

/// `check`: validate a study, one line per case.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct CheckArgs {
    /// Study file (default: the embedded paper study).
    pub study: Option<PathBuf>,
    /// Also check the time step on the ensemble: a few samples per case simulated at the
    /// study's dt and at dt/2, and how far W̄'s mean and 5/50/95 % quantiles move, with
    /// bootstrap intervals and a conclusion in words.
    #[arg(long)]
    pub dt_check: bool,
    /// Samples per case of --dt-check (default 32).
    #[arg(long, value_name = "N", requires = "dt_check", value_parser = clap::value_parser!(u64).range(2..=100_000))]
    pub dt_samples: Option<u64>,
    /// With --dt-check: print its result as one JSON object (instead of the text).
    #[arg(long, requires = "dt_check")]
    pub json: bool,
    /// `--set`: check the study as `run --set` would run it (the rules in force name
    /// such a value "command line").
    #[command(flatten)]
    pub sets: Sets,
}

/// `modes`: the modal basis of a study (or of one case).
#[derive(clap::Args, Debug, Clone, Default)]
pub struct ModesArgs {
    /// Study file (default: the embedded paper study).
    pub study: Option<PathBuf>,
    /// Show this case's basis, its overrides applied (default: the study as written).
    #[arg(long, value_name = "NAME")]
    pub case: Option<String>,
    /// JSON array of {f_hz, m_kg, k_n_per_m, xi, phi_contact, phi_drive, source (each
    /// number: measured, computed or tabulated), beam_f_hz (hybrid)} (with --fit: one
    /// object with the comparisons and the fits).
    #[arg(long)]
    pub json: bool,
    /// Fit the beam model's unknowns (the basis's `fit:` block) to the measured table under
    /// each declared normalisation, and compare the study's own values too.
    #[arg(long)]
    pub fit: bool,
}

/// `simulate`: one deterministic sample of a case.
#[derive(clap::Args, Debug, Clone)]
pub struct SimulateArgs {
    /// Study file (default: the embedded paper study).
    pub study: Option<PathBuf>,
    /// The case to simulate.
    #[arg(long, value_name = "NAME")]
    pub case: String,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Write t, u_x, u_y, F_n, F_t, v_t (decimated) to this CSV file.
    #[arg(long, value_name = "FILE.csv")]
    pub history: Option<PathBuf>,
    /// History start (s); default: the start of the averaging window.
    #[arg(long, value_name = "S", value_parser = seconds)]
    pub history_from: Option<f64>,
    /// History end (s); default: t_end.
    #[arg(long, value_name = "S", value_parser = seconds)]
    pub history_to: Option<f64>,
    /// Most rows in the history file.
    #[arg(long, value_name = "N", default_value_t = 20_000, value_parser = clap::value_parser!(u64).range(1..=10_000_000))]
    pub history_rows: u64,
    /// --set (a flag group).
    #[command(flatten)]
    pub sets: Sets,
}

/// The kind of modal basis of the study `init` writes.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum InitBasis {
    /// Measured modes: frequency, modal mass, damping and the shapes at the support and
    /// drive points, mode by mode.
    #[default]
    Tabulated,
    /// Euler–Bernoulli beam finite elements of the tube and its exciter, with damping ratios.
    Beam,
    /// Shapes from a beam model, frequencies, masses and damping measured (the paper's way).
    Hybrid,
}

impl InitBasis {
    /// The basis as written in a study (`tabulated`, `beam`, `hybrid`).
    pub fn name(self) -> &'static str {
        match self {
            InitBasis::Tabulated => "tabulated",
            InitBasis::Beam => "beam",
            InitBasis::Hybrid => "hybrid",
        }
    }
}

/// The drive of `init`'s starting study.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum InitDrive {
    /// The eccentric-mass generator (the paper's).
    #[default]
    Eccentric,
    /// A prescribed harmonic force (a shaker).
    Harmonic,
    /// A random force of a given spectrum (a shaker fed noise).
    Random,
    /// A measured force history replayed (an example record is written beside the study).
    Measured,
}

/// The support of `init`'s starting study.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum InitSupport {
    /// One annular support (a drilled hole).
    #[default]
    Ring,
    /// One support of two parallel flat bars (anti-vibration bars).
    #[value(name = "flat_bars")]
    FlatBars,
    /// One broached support of three flat lands (a trefoil).
    Lands,
    /// Two supports along the tube: a guide ring and the wear specimen.
    Two,
}

/// `init`: a commented starting study.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct InitArgs {
    /// The kind of modal basis of the study.
    #[arg(long, value_enum, default_value_t = InitBasis::Tabulated)]
    pub basis: InitBasis,
    /// The support: one ring (default), flat bars or lands, or two supports.
    #[arg(long, value_enum, default_value_t = InitSupport::Ring)]
    pub support: InitSupport,
    /// The drive: the eccentric-mass generator (default), a prescribed harmonic force, a
    /// random force or a measured force history.
    #[arg(long, value_enum, default_value_t = InitDrive::Eccentric)]
    pub drive: InitDrive,
    /// Replace the file if it exists.
    #[arg(long)]
    pub force: bool,
    /// The study file to write (default study.yaml).
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// A family-wise significance level: a number strictly between 0 and 1.
fn level(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(l) if l > 0.0 && l < 1.0 => Ok(l),
        Ok(_) => Err(format!(
            "a significance level is above 0 and below 1 (e.g. 0.01), not {text}"
        )),
        Err(_) => Err(format!("`{text}` is not a number (a significance level)")),
    }
}

/// `compare`: what moved between two run folders.
#[derive(clap::Args, Debug, Clone)]
pub struct CompareArgs {
    /// Run folder A, the reference (written by `run` or `merge`).
    pub a: PathBuf,
    /// Run folder B, checked against A.
    pub b: PathBuf,
    /// Family-wise significance level: each of the comparison's N tests is held at
    /// LEVEL / N (Bonferroni).
    #[arg(long, value_name = "LEVEL", default_value_t = 0.01, value_parser = level)]
    pub level: f64,
    /// Print compare.json instead of the text summary.
    #[arg(long)]
    pub json: bool,
    /// --out (a flag group).
    #[command(flatten)]
    pub output: Output,
}

/// A printed page size on the command line.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum PaperArg {
    /// ISO A4 (210 × 297 mm).
    A4,
    /// US Letter (8.5 × 11 in).
    Letter,
}

impl PaperArg {
    /// The study's page size.
    pub fn paper(self) -> crate::study::signoff::Paper {
        match self {
            PaperArg::A4 => crate::study::signoff::Paper::A4,
            PaperArg::Letter => crate::study::signoff::Paper::Letter,
        }
    }
}

/// `sign`: record a signature of a run folder in DIR/signoff.json.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct SignArgs {
    /// A complete run folder (written by `run` or `merge`) of a study with a `signoff:`
    /// block.
    pub dir: PathBuf,
    /// The role signed: a `signoff.roles[].role` key of the study (e.g. `prepared`).
    #[arg(long, value_name = "ROLE")]
    pub role: String,
    /// Who signs.
    #[arg(long, value_name = "NAME")]
    pub name: String,
    /// A comment recorded with the signature and shown in the approval table.
    #[arg(long, value_name = "TEXT", default_value = "")]
    pub comment: String,
    /// An Ed25519 private key (PKCS#8 PEM, as `wearwork keygen` writes): the signature is
    /// also signed with it, and records the public key and its fingerprint.
    #[arg(long, value_name = "FILE")]
    pub key: Option<PathBuf>,
}

/// One `verify --trust`: a public key file, for any role or (`ROLE=FILE`) for one.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Trust {
    /// The role the key is trusted for; None: any role.
    pub role: Option<String>,
    /// The public key file.
    pub path: PathBuf,
}

/// `--trust [ROLE=]FILE`: `ROLE=` when the text before the first `=` is a role key (ASCII
/// letters, digits, `_` and `-`) and the whole text is not the name of a file.
fn trust(s: &str) -> Result<Trust, String> {
    if let Some((role, path)) = s.split_once('=')
        && !role.is_empty()
        && role
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b'-')
        && std::fs::symlink_metadata(s).is_err()
    {
        if path.is_empty() {
            return Err(format!("`{s}`: ROLE=FILE names no file after `=`"));
        }
        return Ok(Trust {
            role: Some(role.to_string()),
            path: PathBuf::from(path),
        });
    }
    Ok(Trust {
        role: None,
        path: PathBuf::from(s),
    })
}

/// `verify`: check a signed run folder against its last signature.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct VerifyArgs {
    /// A signed run folder.
    pub dir: PathBuf,
    /// Check the report by its recorded hash only, without rendering it again (for a
    /// report rendered by another build of wearwork; said in the output).
    #[arg(long)]
    pub hash_only: bool,
    /// A public key (PEM, or 64 hex digits) every signature must be signed with one of;
    /// `ROLE=PUBKEY` trusts the key for that role's signature only; repeatable.
    #[arg(long, value_name = "[ROLE=]PUBKEY", value_parser = trust)]
    pub trust: Vec<Trust>,
    /// Require every role of the study's signoff block to have signed.
    #[arg(long)]
    pub complete: bool,
}

/// `keygen`: a new Ed25519 key pair for `sign --key` (the private key in `--out FILE`,
/// the public key in FILE.pub).
#[derive(clap::Args, Debug, Clone, Default)]
pub struct KeygenArgs {
    /// The private key file to write (required; the public key goes to FILE.pub).
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

/// The commands of `wearwork` (each one's first doc line is its `about`, the whole text its
/// `long_about`: `wearwork help COMMAND`).
#[derive(clap::Subcommand, Debug, Clone)]
pub enum Command {
    /// Run every sample of every case (or one), save them and write the report.
    ///
    /// The default command. Writes the run folder (--out, default reports/<study name>/;
    /// a shard: its own folder), one samples.csv per case, summary.json, provenance.json
    /// and the report index.html; --resume completes an interrupted run.
    Run(RunArgs),
    /// Merge shard folders of one run into the folder an unsharded run would write.
    ///
    /// The shards (each written by `run --shard I/N`) must make one run: same study, seed
    /// and sample count, every shard once. The merged folder (--out, required) holds what
    /// an unsharded run writes, its report included.
    Merge(MergeArgs),
    /// Render a run folder's report (DIR/index.html) again, or print it to a PDF.
    ///
    /// No sample is simulated again: the report is made from the saved samples; the
    /// motions of the representatives A, B, C are simulated again from their saved inputs.
    Report(ReportArgs),
    /// Check a run, or run a study, against the study's published expectations.
    ///
    /// Check a run (DIR) or run a study (STUDY, default: the embedded paper study) against
    /// the study's published expectations; print the scorecard, each row with the share of
    /// 200 bootstrap resamples of its case's samples in which it passes. The gate reads
    /// only confident outcomes: exit 1 when a row not declared a known failure is outside
    /// its band and passes in fewer than 10 % of the resamples, or a known failure is
    /// inside in at least 90 % (its note is out of date); a fragile row (passing in 10 % to
    /// 90 %, or a value and resamples that disagree) is printed as fragile and does not
    /// fail. Exit 0 otherwise, 3 when nothing regressed but some rows could not be
    /// evaluated.
    Regress(RegressArgs),
    /// Calibrate a study's unknowns (its `calibration:` block), jointly and one at a time.
    ///
    /// The joint design (the unknowns drawn together, each point scored at several seeds,
    /// the best point chosen by a stated rule), then the sensitivity view (the study as
    /// written, one unknown changed at a time). Writes calibration.json and index.html
    /// (--out, default reports/<study name>-calibration/); finished points and variants are
    /// reused by a later run with the same --out.
    Calibrate(CalibrateArgs),
    /// Measure the speed of the kernel and of the study end to end.
    ///
    /// Kernel ns per time step per sample (one thread), samples per second, the study end
    /// to end (simulation, statistics, report) with 1 and 2 threads, parallel efficiency and
    /// peak memory. Take the numbers on a quiet machine.
    Bench(BenchArgs),
    /// Validate a study and print one line per case.
    ///
    /// Loads and validates the study (every error with its key path, line and column),
    /// prints its plausibility warnings and one line per case with its nominal sample;
    /// --dt-check also checks the time step on a few samples of the ensemble.
    Check(CheckArgs),
    /// Compare two run folders: what moved from run A (the reference) to run B.
    ///
    /// Per case in both, two-sample tests of W̄ (Kolmogorov–Smirnov; paired Wilcoxon when
    /// the runs share their inputs), the 5/50/95 % quantile shifts with bootstrap
    /// intervals, verdict, peaks, regime shares and sensitivity ranking; the study keys
    /// that differ, versions and commits, expectation rows whose outcome changed. Writes
    /// index.html and compare.json (--out, default reports/compare-A-B/). Exit 0 when
    /// nothing moved at --level (Bonferroni over the tests), 1 when something moved, 2 on
    /// bad input.
    Compare(CompareArgs),
    /// Print the modal basis of a study (or of one case).
    ///
    /// One row per mode: frequency, modal mass and stiffness, damping ratio and the shapes
    /// at the contact and drive points (--json: an array); --fit fits a beam model's
    /// unknowns to the measured table (the basis's `fit:` block).
    Modes(ModesArgs),
    /// Simulate one deterministic sample of a case.
    ///
    /// The case's nominal sample (each random variable at its median), or the values given
    /// with --set; prints its wear work rate, regime and contact statistics (--json: one
    /// object) and writes its time history with --history.
    Simulate(SimulateArgs),
    /// Write a commented starting study (study.yaml, or --out FILE).
    ///
    /// Every key is commented with its unit and what to measure or choose, ASSUMPTION
    /// marks what the laboratory must decide; the study passes `check` and runs as
    /// written (its numbers are an example rig's). A file that exists is not replaced
    /// without --force.
    Init(InitArgs),
    /// Sign a run folder as the study's controlled document (DIR/signoff.json).
    ///
    /// Records who signs which role of its `signoff:` block, when, with a comment and the
    /// SHA-256 of every file the report is made from, in DIR/signoff.json, and renders the
    /// report again with the signature in its approval table. Roles sign in the declared
    /// order, each once, one person one role; a folder whose files changed since the last
    /// signature is refused (exit 2, naming the files).
    Sign(SignArgs),
    /// Check a signed run folder against its last signature.
    ///
    /// The record's chain of signatures and its seal, the files against the last
    /// signature, file by file (ok, changed, missing, extra), the report against its signed
    /// hash and rendered again (--hash-only: the hash only), the keys (--trust): exit 0
    /// when everything matches, 1 otherwise.
    Verify(VerifyArgs),
    /// Make an Ed25519 key pair for `sign --key`.
    ///
    /// The private key in --out FILE (mode 0600), the public key in FILE.pub (for `verify
    /// --trust`); never replaces a file.
    Keygen(KeygenArgs),
    /// (internal) Render a study's own report template from standard input, within the
    /// limits its parent set.
    #[command(name = "__render-template", hide = true)]
    RenderTemplate,
}
