//! `wearwork` command line: the clap parser and the dispatch to the commands of
//! [`wearwork::app`] (each one's arguments are its own struct in `app::args`).

use clap::{Parser, Subcommand};
use std::process::ExitCode;
use wearwork::app::{self, AppError, args::*};

#[derive(Parser)]
#[command(
    name = "wearwork",
    version,
    about = "Probabilistic dynamics of impact-sliding wear tests (Delaune, de Langre & Phalippou 2000)",
    args_conflicts_with_subcommands = true
)]
struct Cli {
    /// --samples, --threads, --out, --set, --resume: once, for every command that takes them.
    #[command(flatten)]
    shared: Shared,
    /// Without a command: `wearwork [STUDY] [--case NAME] [--shard I/N] [options]` is
    /// `wearwork run …` (the default command).
    #[command(flatten)]
    run: RunArgs,
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Run every sample of every case (or one) and save them (the default command).
    Run(RunArgs),
    /// Merge shard folders of one run into the folder an unsharded run would write (--out).
    Merge(MergeArgs),
    /// Render DIR/index.html again from a run folder's saved samples (no simulation of
    /// the samples; the motions of A, B, C are simulated again from their saved inputs).
    Report(ReportArgs),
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
    /// Calibrate a study's unknowns (its `calibration:` block): the joint design (the
    /// unknowns drawn together, each point scored at several seeds, the best point chosen by
    /// a stated rule), then the sensitivity view (the study as written, one unknown changed
    /// at a time)
    Calibrate(CalibrateArgs),
    /// Measure the speed: kernel ns per time step per sample (one thread), samples per
    /// second, the study end to end (simulation, statistics, report) with 1 and 2 threads,
    /// parallel efficiency and peak memory. Take the numbers on a quiet machine.
    Bench(BenchArgs),
    /// Validate a study and print one line per case.
    Check(CheckArgs),
    /// Compare two run folders (A the reference, B checked against it): per case in both,
    /// two-sample tests of W̄ (Kolmogorov–Smirnov; paired Wilcoxon when the runs share
    /// their inputs), the 5/50/95 % quantile shifts with bootstrap intervals, verdict, peaks,
    /// regime shares and sensitivity ranking; the study keys that differ, versions and
    /// commits, expectation rows whose outcome changed. Writes index.html and compare.json
    /// (--out, default reports/compare-A-B/). Exit 0 when nothing moved at --level
    /// (Bonferroni over the tests), 1 when something moved, 2 on bad input.
    Compare(CompareArgs),
    /// Print the modal basis of a study (or of one case).
    Modes(ModesArgs),
    /// Simulate one deterministic sample of a case.
    Simulate(SimulateArgs),
    /// Write a commented starting study (study.yaml, or --out FILE).
    ///
    /// Every key is commented with its unit and what to measure or choose, ASSUMPTION
    /// marks what the laboratory must decide; the study passes `check` and runs as
    /// written (its numbers are an example rig's). A file that exists is not replaced
    /// without --force.
    Init(InitArgs),
    /// Sign a run folder as the study's controlled document: record who signs which role
    /// of its `signoff:` block, when, with a comment and the SHA-256 of every file the
    /// report is made from, in DIR/signoff.json, and render the report again with the
    /// signature in its approval table. Roles sign in the declared order, each once, one
    /// person one role; a folder whose files changed since the last signature is refused
    /// (exit 2, naming the files).
    Sign(SignArgs),
    /// Check a signed run folder: the record's chain of signatures and its seal, the
    /// files against the last signature, file by file (ok, changed, missing, extra), the
    /// report against its signed hash and rendered again (--hash-only: the hash only), the
    /// keys (--trust): exit 0 when everything matches, 1 otherwise.
    Verify(VerifyArgs),
    /// Make an Ed25519 key pair for `sign --key`: the private key in --out FILE (mode
    /// 0600), the public key in FILE.pub (for `verify --trust`); never replaces a file.
    Keygen(KeygenArgs),
    /// (internal) Render a study's own report template from standard input, within the
    /// limits its parent set.
    #[command(name = "__render-template", hide = true)]
    RenderTemplate,
}

/// The command, with the shared flags handed to it.
fn dispatch(cli: Cli, out: &mut impl std::io::Write) -> Result<ExitCode, AppError> {
    let shared = cli.shared;
    match cli.command {
        None => app::run::execute(&RunArgs { shared, ..cli.run }, out),
        Some(Command::Run(a)) => app::run::execute(&RunArgs { shared, ..a }, out),
        Some(Command::Merge(a)) => app::merge::execute(&MergeArgs { shared, ..a }, out),
        Some(Command::Report(a)) => app::report::execute(&ReportArgs { shared, ..a }, out),
        Some(Command::Regress(a)) => app::regress::execute(&RegressArgs { shared, ..a }, out),
        Some(Command::Calibrate(a)) => app::calibrate::execute(&CalibrateArgs { shared, ..a }, out),
        Some(Command::Bench(a)) => app::bench::execute(&BenchArgs { shared, ..a }, out),
        Some(Command::Check(a)) => app::check::execute(&CheckArgs { shared, ..a }, out),
        Some(Command::Compare(a)) => app::compare::execute(&CompareArgs { shared, ..a }, out),
        Some(Command::Modes(a)) => app::modes::execute(&ModesArgs { shared, ..a }, out),
        Some(Command::Simulate(a)) => app::simulate::execute(&SimulateArgs { shared, ..a }, out),
        Some(Command::Init(a)) => app::init::execute(&InitArgs { shared, ..a }, out),
        Some(Command::Sign(a)) => app::sign::execute_sign(&SignArgs { shared, ..a }, out),
        Some(Command::Verify(a)) => app::sign::execute_verify(&VerifyArgs { shared, ..a }, out),
        Some(Command::Keygen(_)) => app::sign::key::execute_keygen(&KeygenArgs { shared }, out),
        Some(Command::RenderTemplate) => app::sandbox::serve(out),
    }
}

fn main() -> ExitCode {
    // a study's own report template renders in a child process with limits
    wearwork::report::bounded::set_own_renderer(app::sandbox::render_in_child);
    let cli = Cli::parse();
    let stdout = std::io::stdout();
    match dispatch(cli, &mut stdout.lock()) {
        Ok(code) => code,
        // a closed pipe (`wearwork ... | head`) is not an error
        Err(e) if e.is_broken_pipe() => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            e.exit()
        }
    }
}
