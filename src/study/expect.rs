//! The `expect:` block of a study: published results, each as a measure of a case's run
//! and an acceptance band written from the source's words (before any calibration).
//!
//! ```yaml
//! expect:
//!   - id: case1_one_peak
//!     case: case1
//!     published: "the pdf of W̄ is centred: one peak"
//!     source: "§3.5, Fig. 6"
//!     measure: modes
//!     band: {min: 1, max: 1}
//!   - id: case2_mu_decreasing
//!     case: case2
//!     published: "W̄ decreases when μ increases"
//!     measure: {spearman: mu}
//!     band: {max: -0.5}
//! ```
//!
//! An expectation the model cannot meet with plausible parameters keeps its band and says
//! so in `known_failure` (the closest value reached and the likely reason): `wearwork
//! regress` then reports it as a known failure instead of failing the gate, and fails the
//! gate if it ever passes (so the note cannot outlive the fact). The band is never moved.
//!
//! Evaluation is in [`crate::analysis::expect`].

use super::error::Diagnostic;
use super::schema::Study;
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
    pub measure: Measure,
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
    RegimeWbarRatio { high: String, low: String },
    /// Number of distinct motion regimes among the representative samples (A, B, C).
    RepresentativeRegimes,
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
        at: usize,
        reference: usize,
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
    Mean,
    Q05,
    Q50,
    Q95,
}

impl Statistic {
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
    #[serde(default)]
    pub min: Option<f64>,
    #[serde(default)]
    pub max: Option<f64>,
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

/// The most samples any expectation needs (what `wearwork regress` runs at least).
pub fn samples_needed(s: &Study) -> usize {
    s.expect
        .iter()
        .map(|e| e.measure.needs_samples())
        .max()
        .unwrap_or(0)
}

/// Structural checks: unique ids, known cases, variables, regimes, consistent bands.
pub fn validate(s: &Study) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let mut ids: Vec<&str> = Vec::new();
    for (i, e) in s.expect.iter().enumerate() {
        let p = format!("expect[{i}]");
        if !super::validate::valid_name(&e.id) {
            out.push(
                Diagnostic::new(&format!("{p}.id"), &format!("bad id {:?}", e.id))
                    .expected("letters, digits, `_` or `-`"),
            );
        }
        if ids.contains(&e.id.as_str()) {
            out.push(
                Diagnostic::new(&format!("{p}.id"), &format!("duplicate id {:?}", e.id))
                    .expected("a unique id per expectation"),
            );
        }
        ids.push(&e.id);
        let Some(case) = s.cases.iter().find(|c| c.name == e.case) else {
            let names: Vec<&str> = s.cases.iter().map(|c| c.name.as_str()).collect();
            out.push(
                Diagnostic::new(&format!("{p}.case"), &format!("no case {:?}", e.case))
                    .expected(&format!("one of: {}", names.join(", "))),
            );
            continue;
        };
        let regime = |out: &mut Vec<Diagnostic>, r: &str| {
            if !crate::analysis::REGIMES.contains(&r) {
                out.push(
                    Diagnostic::new(&format!("{p}.measure"), &format!("unknown regime {r:?}"))
                        .expected(&format!("one of: {}", crate::analysis::REGIMES.join(", "))),
                );
            }
        };
        let variable = |out: &mut Vec<Diagnostic>, v: &str| {
            if v != "e" && !case.random.iter().any(|(k, _)| k == v) {
                let vars: Vec<&str> = case.random.iter().map(|(k, _)| k.as_str()).collect();
                out.push(
                    Diagnostic::new(
                        &format!("{p}.measure"),
                        &format!("case {:?} has no random variable {v:?}", e.case),
                    )
                    .expected(&format!("one of: {}, e", vars.join(", "))),
                );
            }
        };
        match &e.measure {
            Measure::RegimeFraction(r) => regime(&mut out, r),
            Measure::RegimesPresent(v) => {
                if v.is_empty() {
                    out.push(
                        Diagnostic::new(&format!("{p}.measure"), "no regime listed")
                            .expected("a list of regimes"),
                    );
                }
                for r in v {
                    regime(&mut out, r);
                }
            }
            Measure::RegimeWbarRatio { high, low } => {
                regime(&mut out, high);
                regime(&mut out, low);
            }
            Measure::Spearman(v) | Measure::AbsSpearman(v) | Measure::Influence(v) => {
                variable(&mut out, v)
            }
            Measure::Converged { at, reference, .. } if *at < 8 || reference <= at => {
                out.push(
                    Diagnostic::new(
                        &format!("{p}.measure"),
                        &format!(
                            "converged needs 8 ≤ at < reference, got at = {at}, reference = {reference}"
                        ),
                    )
                    .expected("e.g. {converged: {at: 400, reference: 1000}}"),
                );
            }
            _ => {}
        }
        let b = &e.band;
        let bp = format!("{p}.band");
        match (&e.measure, &b.equals) {
            (Measure::Verdict, Some(v)) => {
                if v != "suitable" && v != "unsuitable" || b.min.is_some() || b.max.is_some() {
                    out.push(
                        Diagnostic::new(&bp, &format!("a verdict band is `equals: suitable` or `equals: unsuitable`, got {b:?}"))
                            .expected("{equals: suitable} or {equals: unsuitable}"),
                    );
                }
            }
            (Measure::Verdict, None) => out.push(
                Diagnostic::new(&bp, "a verdict is compared with `equals`")
                    .expected("{equals: suitable} or {equals: unsuitable}"),
            ),
            (_, Some(_)) => out.push(
                Diagnostic::new(&bp, "`equals` is only for the verdict").expected("min and/or max"),
            ),
            (_, None) => {
                if b.min.is_none() && b.max.is_none() {
                    out.push(
                        Diagnostic::new(&bp, "the band has no bound").expected("min and/or max"),
                    );
                }
                for (k, x) in [("min", b.min), ("max", b.max)] {
                    if let Some(x) = x
                        && !x.is_finite()
                    {
                        out.push(
                            Diagnostic::new(
                                &format!("{bp}.{k}"),
                                &format!("must be finite, got {x}"),
                            )
                            .expected("a finite number"),
                        );
                    }
                }
                if let (Some(a), Some(c)) = (b.min, b.max)
                    && a > c
                {
                    out.push(
                        Diagnostic::new(&bp, &format!("min {a} is above max {c}"))
                            .expected("min ≤ max"),
                    );
                }
            }
        }
        if let Some(k) = &e.known_failure
            && k.trim().is_empty()
        {
            out.push(
                Diagnostic::new(&format!("{p}.known_failure"), "is empty")
                    .expected("the closest value reached and the likely reason"),
            );
        }
    }
    out
}
