//! A named case (`cases:`): its overrides, random variables and measured result.

use super::values::{OrderedMap, Scalar};
use crate::sampling::distributions::Distribution;
use serde::{Deserialize, Serialize};

/// A named case: overrides and random variables.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Case name; unique in the study, used in output paths and on the command line.
    pub name: String,
    /// Free text (Markdown) describing the case; empty by default.
    #[serde(default)]
    pub description: String,
    /// Short names the case declares for study values, e.g. `gg: supports.guide.gap`:
    /// usable in its `random:` and `set:`, on the command line's `--set` and as a sweep's
    /// axis; its outputs name the variable so (`gg_mm`). Empty by default.
    #[serde(default, skip_serializing_if = "OrderedMap::is_empty")]
    pub names: OrderedMap<String>,
    /// Overrides of study values by dotted path, e.g. `drive.m1: 8.0e-3`.
    #[serde(default)]
    pub set: OrderedMap<Scalar>,
    /// Random variables by name (`f`, `beta`, `mu`, `x`, `y`, `g`, `m1`, `m2`) or dotted path.
    #[serde(default)]
    pub random: OrderedMap<Distribution>,
    /// The measured result of a test run with these settings (drawn on the pdf).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub measured: Option<Measured>,
}

impl Case {
    /// The study path a name stands for in this case: one of its declared `names`, else
    /// a built-in short name or a dotted path ([`super::variable_path`]).
    pub fn path_of(&self, name: &str) -> String {
        match self.names.get(name) {
            Some(target) => super::normalise_path(target),
            None => super::variable_path(name),
        }
    }
}

/// The measured result of a test run of a case (the paper's Fig. 8).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Measured {
    /// Measured mean wear work rate W̄ (mW).
    pub wbar_mw: f64,
    /// Its uncertainty (± mW), if known.
    #[serde(default)]
    pub uncertainty_mw: Option<f64>,
    /// Free text about the measurement (e.g. the source figure).
    #[serde(default)]
    pub note: String,
}
