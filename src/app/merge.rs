//! `wearwork merge`: shard folders of one run into the folder an unsharded run would
//! write, and its report.

use super::AppError;
use super::args::MergeArgs;
use std::io::Write;
use std::process::ExitCode;

/// `wearwork merge`: merge the shard folders into `--out`, print the summary and write the
/// report.
pub fn execute(args: &MergeArgs, out: &mut impl Write) -> Result<ExitCode, AppError> {
    let Some(dest) = &args.output.out else {
        return Err(AppError::Usage(
            "`wearwork merge` needs --out DIR (the merged run folder)".into(),
        ));
    };
    let mut merged = crate::runner::merge::merge(&args.dirs, dest)?;
    // a wear-drift study: its stage folders merged too, and the drift added (the study as
    // run; a study without `drift:` has nothing more)
    if !crate::runner::drift::merge_stages(&merged.study, &args.dirs, dest)?.is_empty() {
        merged.summary =
            crate::runner::store::read_json(&dest.join("summary.json"), "run summary")?;
    }
    out.write_all(super::run::summary_text(&merged.summary, dest).as_bytes())?;
    let html = super::save_report(&merged)?;
    writeln!(out, "report: {}", html.display())?;
    super::run::all_failed(&merged.summary, dest)?;
    Ok(ExitCode::SUCCESS)
}
