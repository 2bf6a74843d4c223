//! What `wearwork calibrate` computed: the one-at-a-time variants and the joint design,
//! scored (`OUT/calibration.json`, and what the report layer's calibration page shows).
//! The app's calibrate command computes these; the report renders them.

use crate::analysis::expect::Scorecard;
use crate::runner::Shard;
use serde::Serialize;

/// One run of a calibration (the baseline, or one unknown at one value) and its scorecard.
#[derive(Debug, Clone, Serialize)]
pub struct Variant {
    /// Folder name under the calibration folder.
    pub dir: String,
    /// `path=value`, or empty for the baseline.
    pub set: String,
    /// Every expectation measured on this variant's run.
    pub scorecard: Scorecard,
}

/// One unknown of the calibration and the variants run for it.
#[derive(Debug, Clone, Serialize)]
pub struct UnknownResult {
    /// Dotted path of the study value.
    pub path: String,
    /// What it is, in words.
    pub what: String,
    /// Unit of the shown values.
    pub unit: String,
    /// The plausible range, in words.
    pub bounds: String,
    /// Why that range.
    pub why: String,
    /// Why the study's own value was chosen.
    pub choice: String,
    /// The study's value, shown.
    pub baseline: String,
    /// Values in the order tried, the baseline among them (sorted when numeric).
    pub values: Vec<String>,
    /// Index into `values` of the baseline.
    pub baseline_index: usize,
    /// One variant per value (the baseline's is the baseline run).
    pub variants: Vec<Variant>,
}

/// Everything a calibration ran (`OUT/calibration.json`).
#[derive(Debug, Clone, Serialize)]
pub struct CalibrationResult {
    /// Study name.
    pub study: String,
    /// Samples per case and variant.
    pub samples: u64,
    /// Sampling seed, the same for every variant (common random numbers).
    pub seed: u64,
    /// The study as written (None with `--only joint`).
    pub baseline: Option<Variant>,
    /// One entry per unknown of the `calibration:` block (none with `--only joint`).
    pub unknowns: Vec<UnknownResult>,
    /// The joint design (None without a `joint:` block, with `--only oat`, or for a shard).
    pub joint: Option<JointResult>,
    /// The shard computed, if any (nothing is written but its points).
    #[serde(skip)]
    pub shard: Option<Shard>,
    /// Joint points this shard finished.
    #[serde(skip)]
    pub shard_points: usize,
    /// Joint points of the design.
    #[serde(skip)]
    pub joint_points: usize,
}

/// The score of one point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Score {
    /// Expectations reproduced with confidence over the point's seeds (what the choice
    /// maximises): inside the band at every seed, and inside in at least 90 % of the
    /// bootstrap resamples on average over the seeds ([`combine_seeds`](crate::analysis::expect::combine_seeds)).
    pub rows: usize,
    /// Expectations that are fragile over the seeds (the seeds disagree, or the resamples
    /// pass between 10 % and 90 % of the time): counted apart, never as reproduced.
    pub fragile: usize,
    /// Expectations in all.
    pub of: usize,
    /// Expectations reproduced with confidence at each seed alone, in the seeds' order.
    pub per_seed: Vec<usize>,
}

/// One unknown of the joint design, as the result shows it.
#[derive(Debug, Clone, Serialize)]
pub struct JointUnknownResult {
    /// Dotted path of the study value.
    pub path: String,
    /// What it is, in words.
    pub what: String,
    /// Unit of the shown values.
    pub unit: String,
    /// The range (`min to max`, shown) or the values.
    pub range: String,
    /// A discrete unknown's values, shown (empty for a continuous one).
    pub values: Vec<String>,
    /// Shown value = value × scale.
    pub scale: f64,
    /// The paper's value, shown, with its tolerance ("" when the paper states none).
    pub paper: String,
    /// Why that range.
    pub why: String,
    /// The study's own value, shown.
    pub study: String,
}

/// One point of the joint design and its score.
#[derive(Debug, Clone, Serialize)]
pub struct PointResult {
    /// Index in the design.
    pub index: usize,
    /// Its folder under the calibration folder (`joint/0007`).
    pub dir: String,
    /// Its overrides, `path=value`.
    pub set: Vec<String>,
    /// Each unknown's value, shown (× scale).
    pub values: Vec<String>,
    /// Each unknown's value in the study's unit (a number, or the text of a discrete one).
    pub raw: Vec<serde_json::Value>,
    /// Whether each value departs from the paper's.
    pub departs: Vec<bool>,
    /// How many values depart from the paper's.
    pub departures: usize,
    /// Distance to the study as written (see [`distance`]).
    pub distance: f64,
    /// The point's score.
    pub score: Score,
    /// One scorecard per seed.
    pub scorecards: Vec<Scorecard>,
}

/// The joint design's part of `calibration.json`.
#[derive(Debug, Clone, Serialize)]
pub struct JointResult {
    /// Seed of the Sobol design of the points.
    pub design_seed: u64,
    /// The sampling seeds of every point.
    pub seeds: Vec<u64>,
    /// Samples per case, point and seed.
    pub samples: u64,
    /// The unknowns, in the block's order.
    pub unknowns: Vec<JointUnknownResult>,
    /// Every point, in index order.
    pub points: Vec<PointResult>,
    /// Indices of the points, best first.
    pub ranking: Vec<usize>,
    /// The chosen point (the first of `ranking`).
    pub chosen: usize,
    /// The rule that chose it, in words.
    pub rule: String,
    /// What set the chosen point apart from the next one, in words.
    pub decided_by: String,
}
