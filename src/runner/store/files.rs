//! The JSON files of a run folder besides the samples: `summary.json` (deterministic: a
//! pure function of the study, the overrides and the samples) and `provenance.json`
//! (where and how the run was made: not deterministic).

mod case_file;

use super::Shard;
use crate::analysis::RegimeShares;
use crate::analysis::VariableSensitivity;
use crate::analysis::convergence::ConvergencePoint;
use crate::analysis::modes::Peak;
use crate::analysis::pdf::{Histogram, Kde};
use crate::analysis::planning::{MeasuredPosition, WearForecast};
use crate::analysis::verdict::{Decision, Dispersion, Role, Verdict};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Per-case result of a run (one entry of `summary.json`). The file writes every key of
/// a case at one level, the counts first, then the analysis' keys in alphabetical order
/// (as the files have always had them; [`case_file`] writes and reads that layout).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(try_from = "case_file::CaseFile")]
pub struct CaseSummary {
    /// The case's name.
    pub name: String,
    /// The sampling design.
    pub design: String,
    /// The sampling seed.
    pub seed: u64,
    /// Samples of the whole run (runs: parameter sets × `realisations`).
    pub samples: u64,
    /// Force realisations per parameter set R (a random drive's
    /// `drive.random.realisations`; 1 for any other drive, and in a file written before
    /// the key: it is written only when R ≥ 2).
    pub realisations: u64,
    /// Samples in this folder (all of them, or a shard's share).
    pub done: u64,
    /// Samples whose simulation failed.
    pub failed: u64,
    /// W̄ statistics in mW (the rig; none for an analytic model).
    pub wbar_mw: Option<WbarStats>,
    /// Fraction of (successful) samples per motion regime.
    pub regimes: RegimeShares,
    /// The verdict and the rules behind it, for a whole run (None for a shard).
    pub decision: Option<Decision>,
    /// The statistics of the case, for a whole run with at least one successful sample.
    pub stats: Option<CaseStats>,
    /// Where the measured test result falls (a case with `measured:`).
    pub measured: Option<MeasuredPosition>,
    /// The wear forecast (a study with `wear:`; without the per-sample volumes).
    pub wear_forecast: Option<WearForecast>,
    /// The wear drift over the planned test (a drift case whose stages are complete).
    pub drift: Option<DriftSummary>,
    /// The samples' batch-means standard error of W̄ against `analysis.batch_se_max_pct`
    /// (the rig, samples saved with the `wbar_se_pct` column).
    pub batch_se: Option<crate::analysis::batch_se::BatchSe>,
    /// A random drive's share of W̄'s variance from the force's realisation (a whole run
    /// of a case with R ≥ 2 realisations per set, or with repeats;
    /// [`crate::analysis::realisation`]).
    pub realisation_share: Option<crate::analysis::realisation::Share>,
}

impl CaseSummary {
    /// The case's verdict (None for a shard).
    pub fn verdict(&self) -> Option<Verdict> {
        self.decision.as_ref().map(|d| d.verdict)
    }
}

/// The statistics of a case as summary.json keeps them ([`crate::analysis::CaseAnalysis`]
/// without its verdict, regimes and figures-only parts; the representatives' inputs by
/// column).
#[derive(Debug, Clone, PartialEq)]
pub struct CaseStats {
    /// Sarle's bimodality coefficient.
    pub bimodality_coefficient: f64,
    /// Statistics of the first n samples with bootstrap bands.
    pub convergence: Vec<ConvergencePoint>,
    /// Hartigan's dip statistic.
    pub dip: f64,
    /// Its simulated p-value.
    pub dip_p_value: f64,
    /// Moments and quantiles of the response.
    pub dispersion: Dispersion,
    /// max / min of the response (∞, written null, when min ≤ 0).
    pub extremes_ratio: f64,
    /// Histogram of the response.
    pub histogram: Histogram,
    /// KDE of the response.
    pub kde: Kde,
    /// Number of modes of the KDE.
    pub modes: usize,
    /// The retained modes, ascending.
    pub peaks: Vec<Peak>,
    /// The samples whose motion the report shows.
    pub representatives: Vec<SavedRepresentative>,
    /// Sensitivity to each random variable (and to e when it varies).
    pub sensitivity: Vec<VariableSensitivity>,
    /// Deepest valley between consecutive modes / lower peak density (None with < 2).
    pub valley_ratio: Option<f64>,
}

impl CaseStats {
    /// The saved statistics of a case's analysis `a`, with its representatives as saved.
    pub fn of(
        a: &crate::analysis::CaseAnalysis,
        representatives: Vec<SavedRepresentative>,
    ) -> Self {
        CaseStats {
            bimodality_coefficient: a.bimodality_coefficient,
            convergence: a.convergence.clone(),
            dip: a.dip,
            dip_p_value: a.dip_p_value,
            dispersion: a.dispersion.clone(),
            extremes_ratio: a.extremes_ratio,
            histogram: a.histogram.clone(),
            kde: a.kde.clone(),
            modes: a.modes,
            peaks: a.peaks.clone(),
            representatives,
            sensitivity: a.sensitivity.clone(),
            valley_ratio: a.valley_ratio,
        }
    }
}

/// A representative sample as summary.json gives it: its inputs by column name
/// (`{"f_hz": 15.9, "g_mm": 0.93}`), its response named for what it is (`wbar_mw` for the
/// rig, `y` for an analytic model).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SavedRepresentative {
    /// Its sample index.
    pub index: u64,
    /// Its inputs, by column name, in their display units.
    #[serde(deserialize_with = "crate::analysis::nullable::map")]
    pub inputs: BTreeMap<String, f64>,
    /// A, B, C, …
    pub label: String,
    /// Its motion regime ("" for an analytic model).
    pub regime: String,
    /// Why this sample.
    pub role: Role,
    /// Its W̄ (mW; the rig).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::analysis::nullable::some"
    )]
    pub wbar_mw: Option<f64>,
    /// Its response (an analytic model).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::analysis::nullable::some"
    )]
    pub y: Option<f64>,
}

/// One stage of a case's drift, as summary.json gives it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DriftStage {
    /// Stage number (0: the new-specimen gap).
    pub stage: u32,
    /// Test hours at the start of the stage (the gaps it runs with).
    pub start_h: f64,
    /// Test hours at its end.
    pub end_h: f64,
    /// Samples of the stage.
    pub samples: u64,
    /// Samples whose simulation failed in this stage.
    pub failed: u64,
    /// Diametral gap the stage runs with (mm): 5, 50, 95 % quantiles over the samples.
    pub gap_q05_mm: f64,
    /// Median gap (mm).
    pub gap_q50_mm: f64,
    /// 95 % quantile of the gap (mm).
    pub gap_q95_mm: f64,
    /// Widening of the gap since the new specimens (mm): 5, 50, 95 % quantiles.
    pub growth_q05_mm: f64,
    /// Median widening (mm).
    pub growth_q50_mm: f64,
    /// 95 % quantile of the widening (mm).
    pub growth_q95_mm: f64,
    /// W̄ of the successful samples (mW): 5, 50, 95 % quantiles (absent without any).
    pub wbar_q05_mw: Option<f64>,
    /// Median W̄ (mW).
    pub wbar_q50_mw: Option<f64>,
    /// 95 % quantile of W̄ (mW).
    pub wbar_q95_mw: Option<f64>,
    /// Fraction of the successful samples per regime (empty for the verification model).
    pub regimes: RegimeShares,
    /// Fraction of the samples successful here and at stage 0 whose regime differs from
    /// their own at stage 0.
    pub changed_regime: f64,
    /// The stage's verdict.
    pub verdict: Verdict,
}

/// A case's wear drift, as summary.json gives it (`cases[].drift`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DriftSummary {
    /// Planned test duration (h).
    pub duration_h: f64,
    /// Number of stages.
    pub stages: u32,
    /// Duration of a stage (h).
    pub stage_h: f64,
    /// The wear coefficient, as given (Pa⁻¹).
    pub k: String,
    /// The scar model in words.
    pub scar: String,
    /// The stages, in order.
    pub stage: Vec<DriftStage>,
    /// The gap at the end of the test (after the last stage's wear), mm: 5, 50, 95 %.
    pub end_gap_q05_mm: f64,
    /// Median gap at the end of the test (mm).
    pub end_gap_q50_mm: f64,
    /// 95 % quantile of the gap at the end of the test (mm).
    pub end_gap_q95_mm: f64,
    /// Samples whose gap stopped widening at a failed stage (counted once each).
    pub samples_with_failures: u64,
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

/// The time step a pilot chose, in provenance.json.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DtAutoProvenance {
    /// The step run (s).
    pub dt_s: f64,
    /// The pilot's wall time in this invocation (s); None when the choice recorded in the
    /// folder's study as run was kept (a resumed run, a later stage).
    pub pilot_wall_s: Option<f64>,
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
    /// The step a pilot chose and its evidence (a `time.dt: auto` study: its study as
    /// run's `time.dt_chosen`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dt_chosen: Option<crate::study::schema::DtChosen>,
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
    pub at: BTreeMap<String, f64>,
    /// The case's verdict (None: the point's case is not in the run, written `not run`).
    #[serde(with = "case_file::not_run")]
    pub verdict: Option<Verdict>,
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
    /// The files the run read besides the study (a measured drive's force history), each
    /// with its SHA-256, once each, in the cases' order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub inputs: Vec<super::InputFile>,
    /// A `time.dt: auto` study: the step run (s) and the pilot's wall time (s) in this
    /// invocation (None: the choice the folder's study as run records was kept).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dt_auto: Option<DtAutoProvenance>,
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

    /// A case of an analysis with the numbers JSON cannot hold (∞, NaN), and a case
    /// without statistics, written and read back: the same bytes again, every null a NaN,
    /// the keys in the file's alphabetical order after the counts.
    #[test]
    fn a_case_with_non_finite_statistics_reads_back_byte_for_byte() {
        use crate::analysis::{AnalysisSettings, Samples, analyse};
        let y: Vec<f64> = (0..40)
            .map(|i| if i < 3 { 0.0 } else { 1.0 + i as f64 })
            .collect();
        let s = Samples {
            index: (0..40).collect(),
            names: vec!["c".into()],
            // a constant input: its Spearman ρ and PRCC are NaN
            inputs: vec![vec![2.0; 40]],
            e: None,
            response: y,
            regimes: Some(vec!["rubbing".into(); 40]),
            ..Default::default()
        };
        let st = AnalysisSettings {
            bootstrap: 20,
            dip_simulations: 20,
            ..Default::default()
        };
        let a = analyse(&st, &s, None);
        assert!(a.extremes_ratio.is_infinite() && a.sensitivity[0].spearman.is_nan());
        let stats = CaseStats::of(&a, Vec::new());
        let case = |name: &str, stats: Option<CaseStats>| CaseSummary {
            name: name.into(),
            design: "mc".into(),
            seed: 1,
            samples: 40,
            realisations: 1,
            done: 40,
            failed: 0,
            wbar_mw: None,
            regimes: a.regimes.clone(),
            decision: Some(Decision {
                verdict: a.verdict,
                reasons: a.reasons.clone(),
                settings: Vec::new(),
            }),
            stats,
            measured: None,
            wear_forecast: None,
            drift: None,
            batch_se: None,
            realisation_share: None,
        };
        let mut cases = vec![case("with", Some(stats)), case("without", None)];
        // (R = 4 realisations per set: written; R = 1 is not, as before the key)
        cases[1].realisations = 4;
        let text = serde_json::to_string_pretty(&cases).unwrap();
        assert_eq!(text.matches("\"realisations\"").count(), 1, "{text}");
        assert!(
            text.contains("\"samples\": 40,\n    \"realisations\": 4,"),
            "{text}"
        );
        assert!(text.contains("\"extremes_ratio\": null"), "{text}");
        let back: Vec<CaseSummary> = serde_json::from_str(&text).unwrap();
        assert_eq!(serde_json::to_string_pretty(&back).unwrap(), text);
        let st = back[0].stats.as_ref().unwrap();
        assert!(st.extremes_ratio.is_nan() && st.sensitivity[0].spearman.is_nan());
        assert!(back[1].stats.is_none());
        assert_eq!((back[0].realisations, back[1].realisations), (1, 4));
        assert_eq!(back[1].verdict(), Some(a.verdict));
        // the keys after the counts are in alphabetical order, as the file always had
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        let keys: Vec<&String> = v[0].as_object().unwrap().keys().collect();
        let at = keys.iter().position(|k| *k == "regimes").unwrap();
        let rest: Vec<&String> = keys[at + 1..].to_vec();
        let mut sorted = rest.clone();
        sorted.sort();
        assert_eq!(rest, sorted);
        // statistics without all their keys, or reasons without a verdict: refused
        let mut broken = v.clone();
        broken[0].as_object_mut().unwrap().remove("kde");
        let e = serde_json::from_value::<Vec<CaseSummary>>(broken).unwrap_err();
        assert!(e.to_string().contains("`modes` without `kde`"), "{e}");
        let mut broken = v;
        broken[1].as_object_mut().unwrap().remove("verdict");
        let e = serde_json::from_value::<Vec<CaseSummary>>(broken).unwrap_err();
        assert!(
            e.to_string().contains("`reasons` without a `verdict`"),
            "{e}"
        );
    }

    /// A sweep point whose case did not run says `not run`, and reads back as no verdict.
    #[test]
    fn a_sweep_point_not_run_round_trips() {
        let p = SweepPoint {
            case: "s-0".into(),
            at: [("f_hz".to_string(), 15.0)].into_iter().collect(),
            verdict: None,
            modes: None,
            extremes_ratio: None,
            median_wbar_mw: None,
            done: 0,
            failed: 0,
        };
        let text = serde_json::to_string(&p).unwrap();
        assert!(text.contains("\"verdict\":\"not run\""), "{text}");
        assert_eq!(serde_json::from_str::<SweepPoint>(&text).unwrap(), p);
        let bad = text.replace("not run", "fine");
        assert!(serde_json::from_str::<SweepPoint>(&bad).is_err());
    }

    #[test]
    fn known_dates() {
        assert_eq!(utc_string(0), "1970-01-01 00:00:00 UTC");
        assert_eq!(utc_string(951_782_400), "2000-02-29 00:00:00 UTC");
        assert_eq!(utc_string(1_796_979_600), "2026-12-11 09:00:00 UTC");
    }
}
