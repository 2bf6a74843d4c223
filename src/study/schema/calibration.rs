//! The study's unknowns for `wearwork calibrate` (`calibration:`; the checks and the
//! method: [`crate::study::calibration`]).

use super::values::Scalar;
use serde::{Deserialize, Serialize};

/// The `calibration:` block: samples per variant and the unknowns to vary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Calibration {
    /// Samples per case for each variant.
    #[serde(default = "default_samples")]
    pub samples: u64,
    /// The unknowns, each varied alone over its listed values.
    pub unknowns: Vec<Unknown>,
    /// The joint design: unknowns drawn together (optional).
    #[serde(default)]
    pub joint: Option<Joint>,
}

/// The `calibration.joint:` block: a design over several unknowns at once.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Joint {
    /// Points of the design (each one is a run of the study per seed).
    pub points: u64,
    /// Seed of the Sobol design of the points.
    #[serde(default = "one_u64")]
    pub seed: u64,
    /// Sampling seeds each point runs at (at least 2; the same at every point).
    pub seeds: Vec<u64>,
    /// Samples per case, point and seed (default: `calibration.samples`).
    #[serde(default)]
    pub samples: Option<u64>,
    /// The unknowns drawn together.
    pub unknowns: Vec<JointUnknown>,
}

fn one_u64() -> u64 {
    1
}

/// One unknown of the joint design: a continuous range (`min`, `max`) or a list of values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointUnknown {
    /// Dotted path of the study value (as in a case's `set:`).
    pub path: String,
    /// What it is, in words (default: the path).
    #[serde(default)]
    pub what: String,
    /// Unit of the shown values.
    #[serde(default)]
    pub unit: String,
    /// Shown value = value × scale (e.g. 1000 for m → mm).
    #[serde(default = "one")]
    pub scale: f64,
    /// Lower end of a continuous unknown (in the study's unit).
    #[serde(default)]
    pub min: Option<f64>,
    /// Upper end of a continuous unknown.
    #[serde(default)]
    pub max: Option<f64>,
    /// The values of a discrete unknown (instead of `min` and `max`).
    #[serde(default)]
    pub values: Option<Vec<Scalar>>,
    /// The value the paper states (a point whose value differs departs from the paper).
    #[serde(default)]
    pub paper: Option<Scalar>,
    /// How far a continuous value may be from `paper` and still be the paper's (default:
    /// 5 % of max − min).
    #[serde(default)]
    pub tolerance: Option<f64>,
    /// Why that range.
    pub why: String,
}

impl JointUnknown {
    /// The range of a continuous unknown (`min`, `max`), None for a discrete one.
    pub fn range(&self) -> Option<(f64, f64)> {
        match (self.min, self.max, &self.values) {
            (Some(a), Some(b), None) => Some((a, b)),
            _ => None,
        }
    }

    /// The paper tolerance of a continuous unknown.
    pub fn tolerance(&self) -> f64 {
        match (self.tolerance, self.range()) {
            (Some(t), _) => t,
            (None, Some((a, b))) => 0.05 * (b - a),
            (None, None) => 0.0,
        }
    }
}

/// Most points of a joint design.
pub const MAX_POINTS: u64 = 4096;

/// Most seeds per point.
pub const MAX_SEEDS: usize = 16;

fn default_samples() -> u64 {
    100
}

/// One unknown of the rig: the study value it is, the values to try and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Unknown {
    /// Dotted path of the study value (as in a case's `set:`).
    pub path: String,
    /// What it is, in words.
    pub what: String,
    /// Unit of the shown values.
    #[serde(default)]
    pub unit: String,
    /// Shown value = value × scale (e.g. 1000 for m → mm).
    #[serde(default = "one")]
    pub scale: f64,
    /// Values tried (the study's own value is the baseline and need not be listed).
    pub values: Vec<Scalar>,
    /// The plausible range, in words.
    pub bounds: String,
    /// Why that range.
    pub why: String,
    /// Why the study's own value was chosen (written after looking at the calibration).
    #[serde(default)]
    pub choice: String,
}

fn one() -> f64 {
    1.0
}

/// Most variants a calibration may run (each is a full study run).
pub const MAX_VARIANTS: usize = 200;
