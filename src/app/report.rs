//! `wearwork report`: DIR/index.html again from a run folder's saved samples.

use super::AppError;
use super::args::ReportArgs;
use std::io::Write;
use std::process::ExitCode;

/// `wearwork report`: write DIR/index.html again from the run folder and print its path.
pub fn execute(args: &ReportArgs, out: &mut impl Write) -> Result<ExitCode, AppError> {
    args.shared.only("report", &[])?;
    let html = super::save_report(&crate::runner::open(&args.dir)?)?;
    writeln!(out, "report: {}", html.display())?;
    Ok(ExitCode::SUCCESS)
}
