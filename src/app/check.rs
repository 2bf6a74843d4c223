//! `wearwork check`: validate a study and print one line per case.

use super::AppError;
use super::args::CheckArgs;
use crate::runner::store::ModelKind;
use crate::study::{CaseSummary, LoadedStudy};
use std::fmt::Write as _;
use std::io::Write;
use std::process::ExitCode;

/// `wearwork check`: validate the study and print one line per case to `out`.
pub fn execute(args: &CheckArgs, out: &mut impl Write) -> Result<ExitCode, AppError> {
    args.shared.only("check", &[])?;
    let s = super::load(&args.study)?;
    let cases = s.validate()?;
    out.write_all(text(&s, &cases).as_bytes())?;
    Ok(ExitCode::SUCCESS)
}

/// One line for the study, one per case.
pub fn text(s: &LoadedStudy, cases: &[CaseSummary]) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "{}: study `{}` is valid, {} case(s)",
        s.file,
        s.study.name,
        cases.len()
    );
    let random = |c: &CaseSummary| {
        if c.vars.is_empty() {
            "none".to_string()
        } else {
            c.vars.join(", ")
        }
    };
    for c in cases {
        // an analytic test function has no modes, friction or time step (the rig sections
        // of its study, written or not, are not read)
        if let Some(n) = s.study.model.inputs() {
            let _ = writeln!(
                o,
                "  {}: analytic model `{}` of {n} inputs, random: {}",
                c.name,
                ModelKind::of(&s.study.model).as_str(),
                random(c)
            );
            continue;
        }
        let _ = writeln!(
            o,
            "  {}: {} modes ({} coordinates), {} friction, dt {:.2e} s (stability limit {:.2e} s), {} steps per sample, random: {}",
            c.name,
            c.n_modes,
            2 * c.n_modes,
            c.friction.as_str(),
            c.dt,
            c.dt_limit,
            c.steps,
            random(c)
        );
    }
    o
}
