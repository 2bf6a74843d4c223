//! Study values as text: the `--set NAME=VALUE` overrides of a command line (also saved
//! in a run folder and read back by the report), and a friction law as studies spell it.

use super::StudyError;
use super::schema::{FrictionModel, Scalar};
use super::yaml;

/// `NAME=VALUE` arguments of `--set`.
pub fn parse_sets(args: &[String]) -> Result<Vec<(String, Scalar)>, StudyError> {
    args.iter()
        .map(|a| {
            let (k, v) = a.split_once('=').ok_or_else(|| {
                StudyError::Usage(format!("--set {a}: expected NAME=VALUE, e.g. --set mu=0.2 or --set friction.model=regularized"))
            })?;
            let k = k.trim();
            if k.is_empty() {
                return Err(StudyError::Usage(format!("--set {a}: the name before `=` is empty")));
            }
            let v = yaml::parse_scalar(v.trim()).map_err(|m| StudyError::Usage(format!("--set {a}: {m}")))?;
            Ok((k.to_string(), v))
        })
        .collect()
}

/// A friction law as written in studies.
pub fn friction_name(m: FrictionModel) -> &'static str {
    match m {
        FrictionModel::StickSlip => "stick_slip",
        FrictionModel::Regularized => "regularized",
    }
}
