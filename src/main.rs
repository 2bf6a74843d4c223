//! `wearwork` command line: the clap parser and the dispatch to the commands of
//! [`wearwork::app`] (each one's arguments are its own struct in `app::args`).

use clap::Parser;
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
    /// Without a command: `wearwork [STUDY] [--case NAME] [--shard I/N] [options]` is
    /// `wearwork run …` (the default command).
    #[command(flatten)]
    run: RunArgs,
    #[command(subcommand)]
    command: Option<Command>,
}

/// The command (each one parsed with only the flags it takes).
fn dispatch(cli: Cli, out: &mut impl std::io::Write) -> Result<ExitCode, AppError> {
    match cli.command {
        None => app::run::execute(&cli.run, out),
        Some(Command::Run(a)) => app::run::execute(&a, out),
        Some(Command::Merge(a)) => app::merge::execute(&a, out),
        Some(Command::Report(a)) => app::report::execute(&a, out),
        Some(Command::Regress(a)) => app::regress::execute(&a, out),
        Some(Command::Calibrate(a)) => app::calibrate::execute(&a, out),
        Some(Command::Bench(a)) => app::bench::execute(&a, out),
        Some(Command::Check(a)) => app::check::execute(&a, out),
        Some(Command::Compare(a)) => app::compare::execute(&a, out),
        Some(Command::Modes(a)) => app::modes::execute(&a, out),
        Some(Command::Simulate(a)) => app::simulate::execute(&a, out),
        Some(Command::Init(a)) => app::init::execute(&a, out),
        Some(Command::Sign(a)) => app::sign::execute_sign(&a, out),
        Some(Command::Verify(a)) => app::sign::execute_verify(&a, out),
        Some(Command::Keygen(a)) => app::sign::key::execute_keygen(&a, out),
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
