//! `--set NAME=VALUE` overrides as typed on the command line (and saved in run.json).

use super::error::StudyError;
use super::schema::Scalar;
use super::yaml;

/// The command line's `--set NAME=VALUE` overrides of a run, applied to every case: each
/// parsed (NAME a random-variable name or a dotted path, VALUE a YAML scalar) beside the
/// argument as typed (recorded in run.json and summary.json). One value, validated with
/// the study once ([`super::LoadedStudy::validate`]).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Overrides {
    sets: Vec<(String, Scalar)>,
    args: Vec<String>,
}

impl Overrides {
    /// No override.
    pub fn none() -> Self {
        Overrides::default()
    }

    /// The overrides of `--set` arguments as typed.
    pub fn parse(args: &[String]) -> Result<Self, StudyError> {
        Ok(Overrides {
            sets: parse_sets(args)?,
            args: args.to_vec(),
        })
    }

    /// Overrides made by a program (`calibrate`'s variants): each value with the argument
    /// that records it.
    pub fn new(sets: Vec<(String, Scalar)>, args: Vec<String>) -> Self {
        Overrides { sets, args }
    }

    /// The parsed (name, value) pairs, in the order given.
    pub fn sets(&self) -> &[(String, Scalar)] {
        &self.sets
    }

    /// The arguments as typed (`NAME=VALUE`).
    pub fn args(&self) -> &[String] {
        &self.args
    }

    /// Whether there is none.
    pub fn is_empty(&self) -> bool {
        self.sets.is_empty()
    }
}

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
            // the cases (and the sweeps, which make cases) are the run's list, not one value
            // of every case: `--set` applies to every case and cannot reach into them
            let head = k.split(['.', '[']).next().unwrap_or(k);
            if head == "cases" || head == "sweeps" {
                return Err(StudyError::Usage(format!(
                    "--set {a}: `{head}` cannot be set from the command line: --set changes a value of every case (a random variable by its name fixes it in every case, e.g. --set f=15.9; a study value by its dotted path, e.g. --set drive.m1=0.01); to change one case, edit its `set:` or `random:` in the study, or run it alone with --case"
                )));
            }
            let v = yaml::parse_scalar(v.trim())
                .map_err(|m| StudyError::Usage(format!("--set {a}: {m}")))?;
            Ok((k.to_string(), v))
        })
        .collect()
}
