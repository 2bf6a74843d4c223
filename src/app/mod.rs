//! The application layer: one module per command of the `wearwork` binary. Each
//! command's `execute(args, out)` loads what it needs, calls the library (runner, report,
//! kernel, beam solver), writes what it prints to `out` (standard output for the binary,
//! a `Vec<u8>` in a test) and returns the exit code or an [`AppError`]; progress and
//! messages go to standard error. The pure formatters of each command's text live beside
//! it. `src/main.rs` keeps only the clap parser and the dispatch.

pub mod args;
pub mod bench;
pub mod calibrate;
pub mod check;
pub mod compare;
pub mod error;
pub mod init;
pub mod interrupt;
pub mod merge;
pub mod modes;
pub mod regress;
pub mod report;
pub mod run;
pub mod sandbox;
pub mod sign;
pub mod simulate;
pub mod slurm;

pub use crate::runner::outfile;
pub use error::AppError;

use crate::study::{self, LoadedStudy, StudyError};
use std::path::PathBuf;

/// The study of a command: the file given, or the embedded paper study.
pub fn load(path: &Option<PathBuf>) -> Result<LoadedStudy, StudyError> {
    match path {
        Some(p) => study::load_file(p),
        None => study::load_str(study::DELAUNE2000, "<embedded studies/delaune2000.yaml>"),
    }
}

/// Render a run's report and save it as `DIR/index.html` (atomically); its path. A
/// folder signed with `wearwork sign` gets its signatures in the approval table
/// (`DIR/signoff.json`, [`sign::read_record`]), and its report is written only when it is
/// the report signed last, byte for byte ([`sign::check_report_may_be_written`]: exit 2
/// otherwise, nothing written).
pub fn save_report(r: &crate::runner::RunResult) -> Result<PathBuf, AppError> {
    let record = sign::read_record(&r.out)?;
    let html = crate::report::render_signed(r, record.as_ref())?;
    if let Some(rec) = &record {
        // a signed report is replaced only by itself
        sign::check_report_may_be_written(r, rec, &html)?;
    }
    let out = r.out.join("index.html");
    crate::runner::store::write_atomic(&out, html.as_bytes())?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::args::CheckArgs;
    use super::*;
    use crate::runner::{RunError, StoreError};

    #[test]
    fn a_command_writes_to_any_writer() {
        let mut out = Vec::new();
        let code = check::execute(&CheckArgs::default(), &mut out).unwrap();
        assert_eq!(code, std::process::ExitCode::SUCCESS);
        let text = String::from_utf8(out).unwrap();
        assert!(text.starts_with("<embedded studies/delaune2000.yaml>: study `"));
    }

    #[test]
    fn exit_codes() {
        let io = || std::io::Error::other("x");
        let store_io = || StoreError::Io {
            what: "w",
            path: "p".into(),
            source: io(),
        };
        let cases: [(AppError, u8); 12] = [
            (RunError::Options("x".into()).into(), 2),
            (RunError::Unfinished("x".into()).into(), 2),
            (RunError::Merge("x".into()).into(), 2),
            (
                RunError::Threads {
                    threads: 2,
                    message: "x".into(),
                }
                .into(),
                1,
            ),
            (RunError::Store(store_io()).into(), 1),
            (store_io().into(), 1),
            (
                RunError::Store(StoreError::Corrupt {
                    path: "p".into(),
                    line: 3,
                    column: None,
                    what: "x".into(),
                })
                .into(),
                2,
            ),
            (StoreError::Locked { dir: "d".into() }.into(), 2),
            (AppError::Unusable("x".into()), 2),
            (AppError::Usage("x".into()), 2),
            (AppError::Output(io()), 1),
            (
                AppError::Regression {
                    summary: "s".into(),
                    report: "r".into(),
                },
                1,
            ),
        ];
        for (e, code) in cases {
            assert_eq!(e.exit_code(), code, "{e}");
        }
        let pipe = AppError::Output(std::io::Error::from(std::io::ErrorKind::BrokenPipe));
        assert!(pipe.is_broken_pipe());
    }
}
