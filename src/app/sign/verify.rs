//! `wearwork verify DIR [--hash-only] [--trust PUBKEY]… [--complete]`: the `--trust`
//! keys read, the runner's checks run ([`crate::runner::signoff::verify`]: the record's
//! chain and seal, the folder's files against the last signature, the report by its hash
//! and rendered again, the signing rules, the keys, the roles signed), each line printed
//! as it is found. Exit 0 when everything holds, 1 otherwise.

use super::super::AppError;
use super::super::args::VerifyArgs;
use super::key;
use crate::runner::signoff::{Trusted, VerifyIo, VerifyOptions, verify};
use crate::runner::store::signoff::Record;
use crate::runner::{RunError, RunResult};
use crate::study::names;
use std::io::Write;
use std::process::ExitCode;

/// Where `verify`'s lines go: standard output, every control or hidden character of a
/// record's (or a file name's) text escaped ([`names::escaped`]), so that the output
/// cannot drive the terminal (erase a line, hide text) nor read as another text.
struct Printer<'a, W: Write> {
    out: &'a mut W,
}

impl<W: Write> VerifyIo for Printer<'_, W> {
    type Error = AppError;
    fn line(&mut self, text: &str, escape: bool) -> Result<(), AppError> {
        if escape {
            writeln!(self.out, "{}", names::escaped(text))?;
        } else {
            writeln!(self.out, "{text}")?;
        }
        Ok(())
    }
    /// A folder that does not read back as the run it says (summary.json not what its
    /// samples give, …) is a difference when it is bad input (exit code 2).
    fn does_not_read_back(&mut self, e: RunError) -> Result<String, AppError> {
        let e = AppError::from(e);
        if e.exit_code() == 2 {
            Ok(e.to_string())
        } else {
            Err(e)
        }
    }
    fn render(&mut self, r: &RunResult, record: &Record) -> Result<String, AppError> {
        Ok(crate::report::render_signed(r, Some(record))?)
    }
}

/// `wearwork verify`: the folder against its record; exit 0 when everything holds, 1
/// otherwise.
pub fn execute_verify(args: &VerifyArgs, out: &mut impl Write) -> Result<ExitCode, AppError> {
    let dir = &args.dir;
    if !dir.is_dir() {
        return Err(AppError::Unusable(format!(
            "{} is not a folder",
            dir.display()
        )));
    }
    // the keys first: a bad --trust file is said before the folder is read
    let trusted: Vec<Trusted> = args
        .trust
        .iter()
        .map(|t| {
            key::load_public_key(&t.path).map(|k| Trusted {
                role: t.role.clone(),
                path: t.path.clone(),
                key: k,
            })
        })
        .collect::<Result<_, _>>()?;
    let opts = VerifyOptions {
        hash_only: args.hash_only,
        complete: args.complete,
        trusted: &trusted,
    };
    let verified = verify(dir, &opts, &mut Printer { out })?;
    Ok(if verified {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
