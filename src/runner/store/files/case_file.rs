//! The layout of a case in summary.json: its counts (`name` … `regimes`, with
//! `realisations` after `samples` only where a set has R ≥ 2 runs) in that order,
//! then the analysis' keys in alphabetical order, each object inside them with its keys in
//! alphabetical order too — the layout the file has had since the analysis was a generic
//! map; [`CaseSummary`] is written in it and read back from it, byte for byte.

use super::{CaseStats, CaseSummary, DriftSummary, SavedRepresentative, WbarStats};
use crate::analysis::convergence::ConvergencePoint;
use crate::analysis::modes::Peak;
use crate::analysis::pdf::{Histogram, Kde};
use crate::analysis::planning::{MeasuredPosition, WearForecast};
use crate::analysis::verdict::{Decision, Dispersion, RuleOutcome, Verdict};
use crate::analysis::{RegimeShares, VariableSensitivity, nullable};
use serde::ser::{Error as _, SerializeMap};
use serde::{Deserialize, Serialize, Serializer};

/// A value written with the keys of every object in it in alphabetical order (through
/// `serde_json::Value`, whose maps are sorted).
struct Sorted<'a, T>(&'a T);

impl<T: Serialize> Serialize for Sorted<'_, T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        serde_json::to_value(self.0)
            .map_err(S::Error::custom)?
            .serialize(s)
    }
}

impl Serialize for CaseSummary {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(None)?;
        m.serialize_entry("name", &self.name)?;
        m.serialize_entry("design", &self.design)?;
        m.serialize_entry("seed", &self.seed)?;
        m.serialize_entry("samples", &self.samples)?;
        if self.realisations > 1 {
            m.serialize_entry("realisations", &self.realisations)?;
        }
        m.serialize_entry("done", &self.done)?;
        m.serialize_entry("failed", &self.failed)?;
        m.serialize_entry("wbar_mw", &self.wbar_mw)?;
        m.serialize_entry("regimes", &self.regimes)?;
        // the analysis' keys, alphabetically
        if let Some(x) = &self.batch_se {
            m.serialize_entry("batch_se", &Sorted(x))?;
        }
        let (st, d) = (self.stats.as_ref(), self.decision.as_ref());
        if let Some(st) = st {
            m.serialize_entry("bimodality_coefficient", &st.bimodality_coefficient)?;
            m.serialize_entry("convergence", &Sorted(&st.convergence))?;
            m.serialize_entry("dip", &st.dip)?;
            m.serialize_entry("dip_p_value", &st.dip_p_value)?;
            m.serialize_entry("dispersion", &Sorted(&st.dispersion))?;
        }
        if let Some(x) = &self.drift {
            m.serialize_entry("drift", &Sorted(x))?;
        }
        if let Some(st) = st {
            m.serialize_entry("extremes_ratio", &st.extremes_ratio)?;
            m.serialize_entry("histogram", &Sorted(&st.histogram))?;
            m.serialize_entry("kde", &Sorted(&st.kde))?;
        }
        if let Some(x) = &self.measured {
            m.serialize_entry("measured", &Sorted(x))?;
        }
        if let Some(st) = st {
            m.serialize_entry("modes", &st.modes)?;
            m.serialize_entry("peaks", &Sorted(&st.peaks))?;
        }
        if let Some(x) = &self.realisation_share {
            m.serialize_entry("realisation_share", &Sorted(x))?;
        }
        if let Some(d) = d {
            m.serialize_entry("reasons", &Sorted(&d.reasons))?;
        }
        if let Some(st) = st {
            m.serialize_entry("representatives", &Sorted(&st.representatives))?;
            m.serialize_entry("sensitivity", &Sorted(&st.sensitivity))?;
            m.serialize_entry("valley_ratio", &st.valley_ratio)?;
        }
        if let Some(d) = d {
            m.serialize_entry("verdict", &d.verdict)?;
        }
        if let Some(x) = &self.wear_forecast {
            m.serialize_entry("wear_forecast", &Sorted(x))?;
        }
        m.end()
    }
}

/// A case of summary.json as it reads: every key of the analysis optional, checked
/// together when it becomes a [`CaseSummary`] (the statistics all or none).
#[derive(Deserialize)]
pub(super) struct CaseFile {
    name: String,
    design: String,
    seed: u64,
    samples: u64,
    #[serde(default = "one")]
    realisations: u64,
    done: u64,
    failed: u64,
    wbar_mw: Option<WbarStats>,
    regimes: RegimeShares,
    verdict: Option<Verdict>,
    reasons: Option<Vec<RuleOutcome>>,
    #[serde(default, deserialize_with = "nullable::some")]
    bimodality_coefficient: Option<f64>,
    convergence: Option<Vec<ConvergencePoint>>,
    #[serde(default, deserialize_with = "nullable::some")]
    dip: Option<f64>,
    #[serde(default, deserialize_with = "nullable::some")]
    dip_p_value: Option<f64>,
    dispersion: Option<Dispersion>,
    #[serde(default, deserialize_with = "nullable::some")]
    extremes_ratio: Option<f64>,
    histogram: Option<Histogram>,
    kde: Option<Kde>,
    modes: Option<usize>,
    peaks: Option<Vec<Peak>>,
    representatives: Option<Vec<SavedRepresentative>>,
    sensitivity: Option<Vec<VariableSensitivity>>,
    valley_ratio: Option<f64>,
    measured: Option<MeasuredPosition>,
    wear_forecast: Option<WearForecast>,
    drift: Option<DriftSummary>,
    batch_se: Option<crate::analysis::batch_se::BatchSe>,
    realisation_share: Option<crate::analysis::realisation::Share>,
}

/// R of a file written before `realisations` (or of R = 1, which is not written).
fn one() -> u64 {
    1
}

impl TryFrom<CaseFile> for CaseSummary {
    type Error = String;
    fn try_from(f: CaseFile) -> Result<CaseSummary, String> {
        let case = f.name.clone();
        let decision = match (f.verdict, f.reasons) {
            (Some(verdict), Some(reasons)) => Some(Decision {
                verdict,
                reasons,
                settings: Vec::new(),
            }),
            (None, None) => None,
            (Some(_), None) => return Err(format!("case `{case}`: a `verdict` without `reasons`")),
            (None, Some(_)) => return Err(format!("case `{case}`: `reasons` without a `verdict`")),
        };
        let stats = match f.modes {
            Some(modes) => {
                let need = |what: &str| format!("case `{case}`: `modes` without `{what}`");
                Some(CaseStats {
                    bimodality_coefficient: f
                        .bimodality_coefficient
                        .ok_or_else(|| need("bimodality_coefficient"))?,
                    convergence: f.convergence.ok_or_else(|| need("convergence"))?,
                    dip: f.dip.ok_or_else(|| need("dip"))?,
                    dip_p_value: f.dip_p_value.ok_or_else(|| need("dip_p_value"))?,
                    dispersion: f.dispersion.ok_or_else(|| need("dispersion"))?,
                    extremes_ratio: f.extremes_ratio.ok_or_else(|| need("extremes_ratio"))?,
                    histogram: f.histogram.ok_or_else(|| need("histogram"))?,
                    kde: f.kde.ok_or_else(|| need("kde"))?,
                    modes,
                    peaks: f.peaks.ok_or_else(|| need("peaks"))?,
                    representatives: f.representatives.ok_or_else(|| need("representatives"))?,
                    sensitivity: f.sensitivity.ok_or_else(|| need("sensitivity"))?,
                    valley_ratio: f.valley_ratio,
                })
            }
            None if f.kde.is_some() || f.dispersion.is_some() || f.peaks.is_some() => {
                return Err(format!("case `{case}`: statistics without `modes`"));
            }
            None => None,
        };
        Ok(CaseSummary {
            name: f.name,
            design: f.design,
            seed: f.seed,
            samples: f.samples,
            realisations: f.realisations,
            done: f.done,
            failed: f.failed,
            wbar_mw: f.wbar_mw,
            regimes: f.regimes,
            decision,
            stats,
            measured: f.measured,
            wear_forecast: f.wear_forecast,
            drift: f.drift,
            batch_se: f.batch_se,
            realisation_share: f.realisation_share,
        })
    }
}

/// A sweep point's verdict: the case's, or `not run` (None) for a point whose case is not
/// in the run.
pub mod not_run {
    use crate::analysis::verdict::Verdict;
    use serde::{Deserialize, Deserializer, Serializer};

    /// The text of a point without a case.
    pub const NOT_RUN: &str = "not run";

    /// `verdict` as its name, None as [`NOT_RUN`].
    pub fn serialize<S: Serializer>(v: &Option<Verdict>, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(v.map_or(NOT_RUN, Verdict::as_str))
    }

    /// A verdict's name, or [`NOT_RUN`].
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Verdict>, D::Error> {
        let s = String::deserialize(d)?;
        if s == NOT_RUN {
            return Ok(None);
        }
        Verdict::parse(&s).map(Some).ok_or_else(|| {
            serde::de::Error::custom(format!(
                "unknown verdict {s:?}, expected one of: suitable, unsuitable, inconclusive, no_verdict, {NOT_RUN}"
            ))
        })
    }
}
