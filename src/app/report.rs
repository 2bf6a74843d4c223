//! `wearwork report`: DIR/index.html again from a run folder's saved samples, or, with
//! `--pdf FILE`, the report printed to a PDF through a headless Chromium.
//!
//! The PDF is the page a person would print: the report (with the signatures of a signed
//! folder) in a temporary folder, printed by the browser with its own header and footer
//! turned off (they would print a temporary path and the time; the report's print
//! stylesheet puts the document's identity and the page number on every page instead).
//! The browser gets a fresh profile and no network ([`OFFLINE`]), in its own process group, and is
//! stopped after `--timeout` seconds (default 60): a browser that hangs is an error,
//! never a hang. With `--pdf` the run folder is not written (a signed report stays as
//! signed).

mod pdf;

pub use pdf::{BROWSERS, OFFLINE, count_pages, find_browser, print_pdf};

use super::AppError;
use super::args::ReportArgs;
use std::io::Write;
use std::process::ExitCode;
use std::time::Duration;

/// `wearwork report`: write DIR/index.html again from the run folder and print its path;
/// with `--pdf`, print the report to that file instead.
pub fn execute(args: &ReportArgs, out: &mut impl Write) -> Result<ExitCode, AppError> {
    if let Some(pdf) = &args.pdf {
        // the file, then the browser: each refusal said before the folder is read
        let target = super::outfile::Target {
            flag: "--pdf",
            path: pdf,
            kind: super::outfile::Kind::Pdf,
            force: args.force,
            inputs: &[args.dir.as_path()],
        };
        super::outfile::check(&target)?;
        let browser = find_browser(args.browser.as_deref())?;
        let r = crate::runner::open(&args.dir)?;
        recomputed_notice(&r);
        let record = super::sign::read_record(&args.dir)?;
        if let Some(rec) = &record {
            // a signed folder is printed only as `report` would write it: its record
            // checks, its files are the signed ones, its report is the one signed
            let signed = crate::report::render_signed(&r, Some(rec))?;
            super::sign::check_report_may_be_written(&r, rec, &signed)?;
        }
        let html =
            crate::report::render_for_print(&r, record.as_ref(), args.paper.map(|p| p.paper()))?;
        let pages = pdf::print_pdf_to(
            &browser,
            &html,
            &target,
            Duration::from_secs_f64(args.timeout),
        )?;
        writeln!(out, "pdf: {} ({pages} pages)", pdf.display())?;
        return Ok(ExitCode::SUCCESS);
    }
    let r = crate::runner::open(&args.dir)?;
    recomputed_notice(&r);
    let html = super::save_report(&r)?;
    writeln!(out, "report: {}", html.display())?;
    Ok(ExitCode::SUCCESS)
}

/// Say on stderr which cases of a folder written by another build show this build's
/// statistics, computed again from the samples (the folder's summary.json differs).
fn recomputed_notice(r: &crate::runner::RunResult) {
    for why in &r.recomputed {
        eprintln!(
            "notice: {} was written by another build of wearwork; the report shows this build's statistics, computed again from the samples ({why})",
            r.out.display()
        );
    }
}
