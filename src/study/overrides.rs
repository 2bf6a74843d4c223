//! `--set NAME=VALUE` overrides as typed on the command line (and saved in run.json).

use super::StudyError;
use super::schema::Scalar;
use super::yaml;

/// Parse `NAME=VALUE` arguments of `--set` (a value is a YAML scalar).
pub fn parse_sets(args: &[String]) -> Result<Vec<(String, Scalar)>, StudyError> {
    args.iter()
        .map(|a| {
            let (k, v) = a.split_once('=').ok_or_else(|| {
                StudyError::Usage(format!(
                    "--set {a}: expected NAME=VALUE, e.g. --set mu=0.2 or --set friction.model=regularized"
                ))
            })?;
            let k = k.trim();
            if k.is_empty() {
                return Err(StudyError::Usage(format!(
                    "--set {a}: the name before `=` is empty"
                )));
            }
            let v = yaml::parse_scalar(v.trim())
                .map_err(|m| StudyError::Usage(format!("--set {a}: {m}")))?;
            Ok((k.to_string(), v))
        })
        .collect()
}
