//! The JSON files of a run folder besides the samples: `summary.json` (deterministic: a
//! pure function of the study, the overrides and the samples) and `provenance.json`
//! (where and how the run was made: not deterministic).

use super::Shard;
use serde::{Deserialize, Serialize};

/// Per-case result of a run (one entry of `summary.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseSummary {
    /// The case's name.
    pub name: String,
    /// The sampling design.
    pub design: String,
    /// The sampling seed.
    pub seed: u64,
    /// Samples of the whole run.
    pub samples: u64,
    /// Samples in this folder (all of them, or a shard's share).
    pub done: u64,
    /// Samples whose simulation failed.
    pub failed: u64,
    /// W̄ statistics in mW (the rig; none for an analytic model).
    pub wbar_mw: Option<WbarStats>,
    /// Fraction of (successful) samples per motion regime.
    pub regimes: std::collections::BTreeMap<String, f64>,
    /// The statistics of the case ([`crate::analysis::CaseAnalysis`]: verdict, reasons,
    /// modes, sensitivity, convergence, …), for a whole run (not a single shard).
    #[serde(flatten)]
    pub analysis: serde_json::Map<String, serde_json::Value>,
}

/// Minimum, median, mean and maximum of W̄ (mW).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WbarStats {
    /// Smallest W̄.
    pub min: f64,
    /// Median W̄.
    pub median: f64,
    /// Mean W̄.
    pub mean: f64,
    /// Largest W̄.
    pub max: f64,
}

/// DIR/summary.json (every name and unit in DIR/columns.json).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// The run-folder format ([`super::FORMAT`]; 1 in a file without it).
    #[serde(default = "super::format_1")]
    pub format: u32,
    /// The study's name.
    pub study: String,
    /// SHA-256 of the study file as given (saved as `study-original.yaml`).
    pub study_sha256: String,
    /// SHA-256 of the study as run (`study.yaml`: the file with every override applied).
    #[serde(default)]
    pub study_as_run_sha256: String,
    /// The first case's design.
    pub design: String,
    /// The first case's seed.
    pub seed: u64,
    /// The `--set` overrides as typed.
    pub overrides: Vec<String>,
    /// The shard this folder holds, if any.
    pub shard: Option<Shard>,
    /// Every case of the run.
    pub cases: Vec<CaseSummary>,
    /// The study's expectations measured on this run (studies with an `expect:` block).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub expectations: Option<crate::analysis::expect::Scorecard>,
    /// The study's sweeps (studies with a `sweeps:` block, a whole run): per sweep its
    /// axes and each grid point's verdict and statistics, as the report's sweep section.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sweeps: Vec<SweepSummary>,
}

/// One sweep of a run (an entry of `sweeps` in summary.json).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepSummary {
    /// The sweep's name (its grid points are the cases `<name>-<k>`).
    pub name: String,
    /// The case that runs at every grid point.
    pub case: String,
    /// The swept variables, in the grid's order.
    pub axes: Vec<SweepAxis>,
    /// Every grid point, in the grid's order.
    pub points: Vec<SweepPoint>,
}

/// One swept variable.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepAxis {
    /// Its column name, with its unit (`beta_deg`), as in samples.csv.
    pub name: String,
    /// The variable as the study writes it (`beta`).
    pub variable: String,
    /// Its unit (`°`).
    pub unit: String,
    /// The grid's values, in that unit.
    pub values: Vec<f64>,
}

/// One grid point of a sweep: where it is and what its case found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepPoint {
    /// The grid point's case (its folder, its entry of `cases`).
    pub case: String,
    /// The point's value of each axis, by the axis' name (its unit).
    pub at: serde_json::Map<String, serde_json::Value>,
    /// The case's verdict (`suitable`, `unsuitable`, `inconclusive`, `no_verdict`).
    pub verdict: String,
    /// Peaks of its pdf.
    pub modes: Option<u64>,
    /// Its extremes ratio max/min of the response.
    pub extremes_ratio: Option<f64>,
    /// Its median W̄ (mW); null for an analytic model, or when no sample succeeded.
    pub median_wbar_mw: Option<f64>,
    /// Its samples in the folder.
    pub done: u64,
    /// Its failed samples.
    pub failed: u64,
}

impl Summary {
    /// The bytes of `path` (a summary.json: pretty JSON, trailing newline), checked to read
    /// back: a statistic that is not a finite number (JSON has none: serde writes null)
    /// would make a summary wearwork cannot read, so it is refused with the line and
    /// column where it would be, and nothing is written.
    pub fn json(&self, path: &std::path::Path) -> Result<Vec<u8>, super::StoreError> {
        let bytes = super::json_bytes("summary.json", self)?;
        if let Err(e) = serde_json::from_slice::<Summary>(&bytes) {
            return Err(super::json_error(
                path,
                "the summary of these samples would not read back (a statistic that is not a finite number: are the saved values absurdly large?); nothing was written",
                &e,
            ));
        }
        Ok(bytes)
    }
}

/// DIR/provenance.json: how this folder was made (fields in alphabetical order, as the
/// file has always had them).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// When the run started its last invocation (`YYYY-MM-DD HH:MM:SS UTC`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub date_utc: Option<String>,
    /// The git commit of the program that wrote the folder (`git rev-parse HEAD` at build
    /// time, "unknown" outside a repository); absent in folders written before it was
    /// recorded (`wearwork compare` names both runs' commits).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub git_commit: Option<String>,
    /// The shard folders a merged folder was made from.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub merged_from: Option<Vec<String>>,
    /// Always `wearwork`.
    pub program: String,
    /// Whether the last invocation resumed saved work.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub resumed: Option<bool>,
    /// Samples computed by the last invocation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub samples_computed: Option<u64>,
    /// Worker threads.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub threads: Option<usize>,
    /// The program's version.
    pub version: String,
    /// Wall time of the last invocation (s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_time_s: Option<f64>,
    /// Every invocation that wrote this folder's samples, oldest first (a run interrupted
    /// and resumed has several); absent in files written before it existed.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub invocations: Vec<Invocation>,
    /// A merged folder: each shard's own provenance, in the order merged.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub shards: Vec<ShardProvenance>,
}

/// One invocation of `run` on a folder.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Invocation {
    /// When it started (`YYYY-MM-DD HH:MM:SS UTC`).
    pub date_utc: String,
    /// Worker threads.
    pub threads: usize,
    /// Its wall time (s).
    pub wall_time_s: f64,
    /// Samples it computed.
    pub samples_computed: u64,
    /// Whether it resumed saved work.
    pub resumed: bool,
}

/// A shard folder merged into this one.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ShardProvenance {
    /// The shard's folder, as given to `merge`.
    pub dir: String,
    /// Its invocations (none when its provenance.json was missing or unreadable).
    #[serde(default)]
    pub invocations: Vec<Invocation>,
}

impl Provenance {
    /// The invocations of this folder: the recorded list, or (a file from before the list
    /// existed) the one its fields describe.
    pub fn all_invocations(&self) -> Vec<Invocation> {
        if !self.invocations.is_empty() {
            return self.invocations.clone();
        }
        match (&self.date_utc, self.threads, self.wall_time_s) {
            (Some(d), Some(t), Some(w)) => vec![Invocation {
                date_utc: d.clone(),
                threads: t,
                wall_time_s: w,
                samples_computed: self.samples_computed.unwrap_or(0),
                resumed: self.resumed.unwrap_or(false),
            }],
            _ => Vec::new(),
        }
    }
}

impl Provenance {
    /// The provenance.json bytes.
    pub fn json(&self) -> Result<Vec<u8>, super::StoreError> {
        super::json_bytes("provenance.json", self)
    }
}

/// The current UTC time as `YYYY-MM-DD HH:MM:SS UTC` (civil-from-days, H. Hinnant's
/// algorithm; no time-zone database needed).
pub fn utc_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs() as i64)
        .unwrap_or(0);
    utc_string(secs)
}

/// Seconds since 1970-01-01 UTC as `YYYY-MM-DD HH:MM:SS UTC`.
pub fn utc_string(secs: i64) -> String {
    let days = secs.div_euclid(86_400);
    let rem = secs.rem_euclid(86_400);
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + if m <= 2 { 1 } else { 0 };
    format!(
        "{y:04}-{m:02}-{d:02} {:02}:{:02}:{:02} UTC",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_dates() {
        assert_eq!(utc_string(0), "1970-01-01 00:00:00 UTC");
        assert_eq!(utc_string(951_782_400), "2000-02-29 00:00:00 UTC");
        assert_eq!(utc_string(1_796_979_600), "2026-12-11 09:00:00 UTC");
    }
}
