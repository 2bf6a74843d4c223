//! What an expectation of a study (`expect:` in a study file) is: the measure of a case's
//! run and its acceptance band. Checked against the study in `study::expect`, evaluated in
//! [`super`].

use serde::{Deserialize, Serialize};

/// One published result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Expectation {
    /// Short unique name (letters, digits, `_`, `-`).
    pub id: String,
    /// The case it is measured on.
    pub case: String,
    /// The published result, in the source's words (with its value where it gives one).
    pub published: String,
    /// Where in the source (section, figure).
    #[serde(default)]
    pub source: String,
    /// What is measured on the case's run.
    pub measure: Measure,
    /// The acceptance band of the measured value.
    pub band: Band,
    /// Set when the expectation is known not to be reproduced: the closest value reached
    /// and the likely reason. Shown in the report; the band is not changed.
    #[serde(default)]
    pub known_failure: Option<String>,
}

/// What is measured on a case's run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Measure {
    /// Number of peaks of the pdf of W̄ (KDE, topographic prominence).
    Modes,
    /// max / min of W̄.
    ExtremesRatio,
    /// Deepest valley between two peaks / lower peak density (0 = empty valley). With
    /// fewer than two peaks there is no valley: the value is 1 (no separation at all).
    ValleyRatio,
    /// Fraction of samples in the most frequent motion regime.
    DominantRegime,
    /// Fraction of samples in one regime.
    RegimeFraction(String),
    /// The smallest of the fractions of the listed regimes ("all of them present").
    RegimesPresent(Vec<String>),
    /// Median W̄ of the samples in regime `high` / median W̄ of those in regime `low`.
    RegimeWbarRatio {
        /// Regime whose median W̄ is the numerator.
        high: String,
        /// Regime whose median W̄ is the denominator.
        low: String,
    },
    /// Number of distinct motion regimes among the representative samples (A, B, C).
    RepresentativeRegimes,
    /// W̄ of the highest representative sample / W̄ of the lowest (the paper's C / A): the
    /// representatives as the report shows them ([`crate::analysis::verdict::representatives`]:
    /// the samples nearest to the 5 %, 50 % and 95 % quantiles, or to each peak of a
    /// multimodal pdf, so B / A with two peaks).
    RepresentativeRatio,
    /// The verdict, `suitable` or `unsuitable` (band: `equals`).
    Verdict,
    /// Spearman rank correlation of W̄ with a variable (`e` for the eccentricity).
    Spearman(String),
    /// |Spearman| of W̄ with a variable.
    AbsSpearman(String),
    /// The larger of |Spearman| and the first-order index S1 (given data) of a variable.
    Influence(String),
    /// "`at` samples were enough": the statistics of the first `at` samples (index order)
    /// against the 95 % bootstrap band of the same statistics over a run of `reference`
    /// samples. The value is the largest |statistic(at) − statistic(reference)| / (half
    /// width of the band on that side): ≤ 1 means inside every band. Needs a run of at
    /// least `reference` samples (`wearwork regress` runs that many).
    Converged {
        /// Samples whose statistics are tested.
        at: usize,
        /// Samples of the reference run the bands come from.
        reference: usize,
        /// Statistics compared; default 5 %, 50 % and 95 % quantiles.
        #[serde(default = "default_statistics")]
        statistics: Vec<Statistic>,
    },
}

fn default_statistics() -> Vec<Statistic> {
    vec![Statistic::Q05, Statistic::Q50, Statistic::Q95]
}

/// A statistic of W̄.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Statistic {
    /// The mean.
    Mean,
    /// The 5 % quantile.
    Q05,
    /// The median.
    Q50,
    /// The 95 % quantile.
    Q95,
}

impl Statistic {
    /// The statistic in words ("mean", "median", …).
    pub fn name(self) -> &'static str {
        match self {
            Statistic::Mean => "mean",
            Statistic::Q05 => "5 % quantile",
            Statistic::Q50 => "median",
            Statistic::Q95 => "95 % quantile",
        }
    }
}

/// Acceptance band: `min` and/or `max` (inclusive) for a number, `equals` for the verdict.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Band {
    /// Smallest accepted value (inclusive), if any.
    #[serde(default)]
    pub min: Option<f64>,
    /// Largest accepted value (inclusive), if any.
    #[serde(default)]
    pub max: Option<f64>,
    /// Required verdict text (`suitable` or `unsuitable`), for the `verdict` measure.
    #[serde(default)]
    pub equals: Option<String>,
}

impl Band {
    /// "2.5 ≤ x ≤ 5", "≤ −0.5", "= suitable".
    pub fn text(&self) -> String {
        if let Some(e) = &self.equals {
            return format!("= {e}");
        }
        let f = |x: f64| {
            let s = format!("{x}");
            s.replace('-', "−")
        };
        match (self.min, self.max) {
            (Some(a), Some(b)) if a == b => format!("= {}", f(a)),
            (Some(a), Some(b)) => format!("{} ≤ x ≤ {}", f(a), f(b)),
            (Some(a), None) => format!("≥ {}", f(a)),
            (None, Some(b)) => format!("≤ {}", f(b)),
            (None, None) => "any".into(),
        }
    }

    /// Whether `x` is finite and inside [`min`, `max`] (an absent bound does not limit).
    pub fn contains(&self, x: f64) -> bool {
        x.is_finite() && self.min.is_none_or(|a| x >= a) && self.max.is_none_or(|b| x <= b)
    }
}

impl Measure {
    /// Plain words for the report.
    pub fn text(&self) -> String {
        match self {
            Measure::Modes => "number of peaks of the pdf of W̄".into(),
            Measure::ExtremesRatio => "max / min of W̄".into(),
            Measure::ValleyRatio => "deepest valley / lower peak density".into(),
            Measure::DominantRegime => "fraction of samples in the most frequent regime".into(),
            Measure::RegimeFraction(r) => format!("fraction of samples {}", r.replace('_', "-")),
            Measure::RegimesPresent(v) => format!(
                "smallest fraction among {}",
                v.iter()
                    .map(|r| r.replace('_', "-"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            Measure::RegimeWbarRatio { high, low } => format!(
                "median W̄ {} / median W̄ {}",
                high.replace('_', "-"),
                low.replace('_', "-")
            ),
            Measure::RepresentativeRegimes => "distinct regimes among A, B, C".into(),
            Measure::RepresentativeRatio => {
                "W̄ of the highest representative / W̄ of the lowest (C / A)".into()
            }
            Measure::Verdict => "verdict".into(),
            Measure::Spearman(v) => format!("Spearman(W̄, {v})"),
            Measure::AbsSpearman(v) => format!("|Spearman(W̄, {v})|"),
            Measure::Influence(v) => format!("max(|Spearman|, S1) of {v}"),
            Measure::Converged { at, reference, .. } => format!(
                "statistics of the first {at} samples vs the 95 % band of {reference} (worst distance / half-width)"
            ),
        }
    }

    /// Samples this measure needs in the run (0: any).
    pub fn needs_samples(&self) -> usize {
        match self {
            Measure::Converged { reference, .. } => *reference,
            _ => 0,
        }
    }
}
