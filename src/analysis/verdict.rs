//! Dispersion, representative samples and the suitable / unsuitable verdict.
//!
//! The verdict encodes the paper's reasoning (§2.3, §3.5): a test is suitable when the pdf
//! of W̄ is "well centred around a mean value" — one mode, one type of motion, a limited
//! spread — and unsuitable when "several ranges of wear work rate" can exist.

pub mod motion;
mod representatives;
mod robustness;
mod rows;
mod stability;

pub use rows::Rows;

pub use motion::{MotionColumns, MotionFeature, MotionGroups, motion_groups};
pub use representatives::{Representative, Role, representatives};
pub use robustness::{Move, RuleSetting, settings as rule_settings};
pub use stability::resample_verdict;

use super::RegimeShares;
use super::limits_text::{self, Kind};
use super::nullable;
use super::pdf::Fallback;
use super::stats::quantile;
use crate::dynamics::Regime;
use serde::{Deserialize, Serialize};
use std::fmt;

/// Spread of W̄ (same unit as the data). A value that is not a finite number is written
/// null in summary.json and read back as NaN ([`nullable`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Dispersion {
    /// Number of finite values.
    pub n: usize,
    /// Smallest value.
    #[serde(deserialize_with = "nullable::f64")]
    pub min: f64,
    /// Largest value.
    #[serde(deserialize_with = "nullable::f64")]
    pub max: f64,
    /// Mean.
    #[serde(deserialize_with = "nullable::f64")]
    pub mean: f64,
    /// Standard deviation (divisor n − 1).
    #[serde(deserialize_with = "nullable::f64")]
    pub sd: f64,
    /// Coefficient of variation sd / mean.
    #[serde(deserialize_with = "nullable::f64")]
    pub cv: f64,
    /// max / min (the paper: "the ratio between the extreme values is about 3.5").
    #[serde(deserialize_with = "nullable::f64")]
    pub extremes_ratio: f64,
    /// 5 % quantile (type 7).
    #[serde(deserialize_with = "nullable::f64")]
    pub q05: f64,
    /// 25 % quantile (type 7).
    #[serde(deserialize_with = "nullable::f64")]
    pub q25: f64,
    /// Median (type 7).
    #[serde(deserialize_with = "nullable::f64")]
    pub q50: f64,
    /// 75 % quantile (type 7).
    #[serde(deserialize_with = "nullable::f64")]
    pub q75: f64,
    /// 95 % quantile (type 7).
    #[serde(deserialize_with = "nullable::f64")]
    pub q95: f64,
    /// q95 / q05: a spread measure that ignores the single extremes.
    #[serde(deserialize_with = "nullable::f64")]
    pub q95_q05: f64,
}

/// Dispersion of the finite values of `data` (index order for the sums).
pub fn dispersion(data: &[f64]) -> Dispersion {
    let v: Vec<f64> = data.iter().copied().filter(|x| x.is_finite()).collect();
    let n = v.len();
    if n == 0 {
        return Dispersion {
            n,
            min: f64::NAN,
            max: f64::NAN,
            mean: f64::NAN,
            sd: f64::NAN,
            cv: f64::NAN,
            extremes_ratio: f64::NAN,
            q05: f64::NAN,
            q25: f64::NAN,
            q50: f64::NAN,
            q75: f64::NAN,
            q95: f64::NAN,
            q95_q05: f64::NAN,
        };
    }
    let mean = super::stats::mean(&v);
    let sd = super::stats::sd(&v, mean);
    let mut s = v.clone();
    s.sort_by(f64::total_cmp);
    let ratio = |a: f64, b: f64| if b > 0.0 { a / b } else { f64::INFINITY };
    let q = |p| quantile(&s, p);
    Dispersion {
        n,
        min: s[0],
        max: s[n - 1],
        mean,
        sd,
        cv: ratio(sd, mean),
        extremes_ratio: ratio(s[n - 1], s[0]),
        q05: q(0.05),
        q25: q(0.25),
        q50: q(0.5),
        q75: q(0.75),
        q95: q(0.95),
        q95_q05: ratio(q(0.95), q(0.05)),
    }
}

/// Verdict rules (study `analysis.verdict`), defaults from the paper's reasoning.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VerdictRules {
    /// At most this many modes in the pdf of W̄.
    #[serde(default = "default_max_modes")]
    pub max_modes: usize,
    /// The most frequent motion regime covers at least this fraction of the samples. A
    /// description of the labels only when the samples' motion features are known: the
    /// rule `motion_groups` decides then, with `1 −` this as the smallest group of samples
    /// a second regime needs; deciding for samples without them.
    #[serde(default = "default_dominant")]
    pub min_dominant_regime: f64,
    /// Family-wise level of the motion rule `motion_groups`: separated groups of motions
    /// are confirmed when a motion feature's dip-test p-value is below this / m (m: the
    /// features that vary). Default 0.05.
    #[serde(default = "default_motion_alpha")]
    pub motion_dip_alpha: f64,
    /// max/min of W̄ at most this.
    #[serde(default = "default_extremes")]
    pub max_extremes_ratio: f64,
    /// Fewer successful samples than this: the verdict is `inconclusive` (default 30).
    #[serde(default = "default_min_samples")]
    pub min_samples: usize,
    /// The verdict is `inconclusive` when the cheap rules, recomputed on bootstrap
    /// resamples, give another verdict in more than this share of them (default 0.1).
    #[serde(default = "default_max_flip_share")]
    pub max_flip_share: f64,
}

fn default_max_modes() -> usize {
    1
}
fn default_dominant() -> f64 {
    0.95
}
fn default_motion_alpha() -> f64 {
    MOTION_DIP_ALPHA
}
fn default_extremes() -> f64 {
    5.0
}
fn default_min_samples() -> usize {
    MIN_SAMPLES
}
fn default_max_flip_share() -> f64 {
    MAX_FLIP_SHARE
}

/// Default of `analysis.verdict.min_samples`.
pub const MIN_SAMPLES: usize = 30;
/// Default of `analysis.verdict.motion_dip_alpha`.
pub const MOTION_DIP_ALPHA: f64 = 0.05;
/// Default of `analysis.verdict.max_flip_share`.
pub const MAX_FLIP_SHARE: f64 = 0.1;
/// An unstable verdict suggests this many times the current sample count (the bootstrap
/// spread of a statistic shrinks as 1/√n: four times the samples halve it).
pub const SETTLE_FACTOR: usize = 4;
/// Rule `peaks_unconfirmed`: Hartigan's dip test confirms several peaks when its p-value is
/// below this level (5 %).
pub const PEAKS_DIP_ALPHA: f64 = 0.05;
/// Rule `peaks_unconfirmed`: Sarle's bimodality coefficient confirms several peaks when it
/// is at least this (5/9 ≈ 0.555, its value for a uniform distribution, as Pfister et al.
/// 2013 write it; a normal distribution gives 1/3).
pub const PEAKS_BC_BIMODAL: f64 = 0.555;

impl Default for VerdictRules {
    fn default() -> Self {
        VerdictRules {
            max_modes: default_max_modes(),
            min_dominant_regime: default_dominant(),
            motion_dip_alpha: default_motion_alpha(),
            max_extremes_ratio: default_extremes(),
            min_samples: default_min_samples(),
            max_flip_share: default_max_flip_share(),
        }
    }
}

/// The verdict on a case (`verdict` in summary.json: its snake_case name).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// The test is suitable: one peak, one type of motion, a limited spread.
    Suitable,
    /// The test is unsuitable (several regimes or a wide spread of W̄).
    Unsuitable,
    /// The verdict is not stable under resampling, rests on too few samples, or on peaks
    /// that neither test confirms.
    Inconclusive,
    /// Nothing to judge: every sample failed, no sample touches the support, W̄ = 0 for
    /// all, or an analytic model.
    NoVerdict,
}

impl Verdict {
    /// Every verdict, in the order the report's tables count them.
    pub const ALL: [Verdict; 4] = [
        Verdict::Suitable,
        Verdict::Unsuitable,
        Verdict::Inconclusive,
        Verdict::NoVerdict,
    ];

    /// The snake_case name (summary.json, the report's CSS classes).
    pub const fn as_str(self) -> &'static str {
        match self {
            Verdict::Suitable => "suitable",
            Verdict::Unsuitable => "unsuitable",
            Verdict::Inconclusive => "inconclusive",
            Verdict::NoVerdict => "no_verdict",
        }
    }

    /// The verdict as people read it ("no verdict").
    pub const fn words(self) -> &'static str {
        match self {
            Verdict::NoVerdict => "no verdict",
            v => v.as_str(),
        }
    }

    /// The verdict of a name ([`Verdict::as_str`]), None for any other text.
    pub fn parse(name: &str) -> Option<Verdict> {
        Verdict::ALL.into_iter().find(|v| v.as_str() == name)
    }

    /// Suitable or unsuitable: a verdict on the test (not one withheld).
    pub fn is_conclusive(self) -> bool {
        matches!(self, Verdict::Suitable | Verdict::Unsuitable)
    }
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A rule behind a verdict (`reasons[].rule` in summary.json: its snake_case name).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Rule {
    /// At most `max_modes` peaks in the pdf of W̄.
    Modes,
    /// The most frequent regime covers at least `min_dominant_regime` of the samples.
    DominantRegime,
    /// max/min of W̄ at most `max_extremes_ratio`.
    ExtremesRatio,
    /// With more peaks than `max_modes`: whether Hartigan's dip test or the bimodality
    /// coefficient confirms them (value the dip test's p-value, threshold
    /// [`PEAKS_DIP_ALPHA`], the coefficient in the text).
    PeaksUnconfirmed,
    /// No sample succeeded (no verdict).
    Samples,
    /// An analytic test function, not a wear test (no verdict).
    Model,
    /// No sample touches the support (no verdict).
    Contact,
    /// W̄ = 0 for every sample (no verdict).
    WbarZero,
    /// Fewer successful samples than `min_samples` (inconclusive).
    MinSamples,
    /// The share of bootstrap resamples giving another verdict.
    Stability,
    /// Whether the samples form separated groups in their motion features (value the
    /// smallest dip-test p-value, threshold the Bonferroni level α / m).
    MotionGroups,
    /// Whether the verdict holds with every rule parameter moved by ±20 % (shares ±2
    /// points) one at a time (value the flip value of the first parameter that flips it,
    /// 0 when none does).
    Robustness,
}

/// One rule's outcome, kept so that the report can say why in words.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RuleOutcome {
    /// The rule.
    pub rule: Rule,
    /// The case's value of the measure.
    #[serde(deserialize_with = "nullable::f64")]
    pub value: f64,
    /// The rule's threshold.
    #[serde(deserialize_with = "nullable::f64")]
    pub threshold: f64,
    /// Whether the rule holds.
    pub pass: bool,
    /// The outcome in words.
    pub text: String,
}

/// The verdict on a case and the rules behind it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Decision {
    /// The verdict.
    pub verdict: Verdict,
    /// Each rule's outcome (the deciding ones first when the verdict is withheld).
    pub reasons: Vec<RuleOutcome>,
    /// The rule parameters the verdict rests on, their values and where they come from
    /// (filled by the analysis; empty from [`verdict`] and [`decide`] alone).
    pub settings: Vec<RuleSetting>,
}

impl Decision {
    /// The reason a sentence about the verdict names: the first failing one, else the
    /// first (every rule passes).
    pub fn first_reason(&self) -> Option<&RuleOutcome> {
        self.reasons
            .iter()
            .find(|r| !r.pass)
            .or(self.reasons.first())
    }
}

/// The regimes of `shares` in the order the report lists them ([`Regime::ALL`]), with
/// their names as the words write them (`impact-sliding`).
fn listed(shares: &RegimeShares) -> Vec<(Regime, f64)> {
    Regime::ALL
        .into_iter()
        .filter_map(|r| shares.get(&r).map(|f| (r, *f)))
        .collect()
}

/// A regime's name in words (`impact_sliding` → `impact-sliding`).
pub fn regime_words(r: Regime) -> String {
    r.as_str().replace('_', "-")
}

/// Apply the rules. `regimes`: the fraction of samples in each regime, `modes`: mode
/// count.
pub fn verdict(
    rules: &VerdictRules,
    modes: usize,
    regimes: &RegimeShares,
    extremes_ratio: f64,
) -> Decision {
    verdict_of(rules, modes, regimes, extremes_ratio, Rows::SAMPLES)
}

/// [`verdict`], the regime shares counted in `rows`' words (samples, or runs).
fn verdict_of(
    rules: &VerdictRules,
    modes: usize,
    regimes: &RegimeShares,
    extremes_ratio: f64,
    rows: Rows,
) -> Decision {
    let regimes = listed(regimes);
    let (dom_name, dom) = regimes
        .iter()
        .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.as_str().cmp(a.0.as_str())))
        .map(|(n, f)| (regime_words(*n), *f))
        .unwrap_or_else(|| ("none".into(), 0.0));
    let others: Vec<String> = regimes
        .iter()
        .filter(|(n, f)| *f > 0.0 && regime_words(*n) != dom_name)
        .map(|(n, f)| {
            format!(
                "{} {}",
                limits_text::across(*f, 1.0 - rules.min_dominant_regime, Kind::Share),
                regime_words(*n)
            )
        })
        .collect();
    let r_modes = rule(
        Rule::Modes,
        modes as f64,
        rules.max_modes as f64,
        modes <= rules.max_modes,
        match modes {
            0 => "no pdf could be estimated".into(),
            1 => "the pdf of W̄ has one peak".into(),
            // (an estimate's peaks: whether they are real is the `peaks_unconfirmed`
            // rule's, listed beside this one when there are more than allowed)
            k => format!(
                "the pdf estimate of W̄ has {} peaks (the rule allows at most {})",
                if k == 2 { "two".into() } else { k.to_string() },
                rules.max_modes
            ),
        },
    );
    let r_regime = rule(
        Rule::DominantRegime,
        dom,
        rules.min_dominant_regime,
        dom >= rules.min_dominant_regime,
        if others.is_empty() {
            format!("all {} are {dom_name}", rows.word(2))
        } else {
            format!(
                "{} of {} are {dom_name}, {}",
                limits_text::across(dom, rules.min_dominant_regime, Kind::Share),
                rows.word(2),
                others.join(", ")
            )
        },
    );
    let r_ratio = rule(
        Rule::ExtremesRatio,
        extremes_ratio,
        rules.max_extremes_ratio,
        extremes_ratio <= rules.max_extremes_ratio,
        if extremes_ratio.is_finite() {
            format!(
                "the largest W̄ is {} times the smallest ({} {})",
                limits_text::across(extremes_ratio, rules.max_extremes_ratio, Kind::Ratio),
                if extremes_ratio <= rules.max_extremes_ratio {
                    "at most"
                } else {
                    "more than"
                },
                limits_text::limit(rules.max_extremes_ratio)
            )
        } else {
            format!(
                "the smallest W̄ is 0 (or not positive), so the spread max/min is unbounded (more than {})",
                limits_text::limit(rules.max_extremes_ratio)
            )
        },
    );
    let reasons = vec![r_modes, r_regime, r_ratio];
    Decision {
        verdict: if reasons.iter().all(|r| r.pass) {
            Verdict::Suitable
        } else {
            Verdict::Unsuitable
        },
        reasons,
        settings: Vec::new(),
    }
}

/// What [`decide`] reads besides the full-sample rule values.
pub struct DecideInput<'a> {
    /// The successful samples' response (W̄, mW), index order.
    pub response: &'a [f64],
    /// Their motion regimes (None: a model without regimes).
    pub regimes: Option<&'a [String]>,
    /// Samples of the case that failed to simulate.
    pub failed: usize,
    /// The first failure's message, if any.
    pub first_error: Option<&'a str>,
    /// A random drive's force realisations per parameter set R: with R ≥ 2 each row is a
    /// run (one set, one realisation of the force), and the reasons count runs ([`Rows`]);
    /// 0 or 1: each row is a sample.
    pub runs_per_set: usize,
    /// The range of the gap g (mm, its display unit) over the samples, when it is a random
    /// variable.
    pub gap_range: Option<(f64, f64)>,
    /// Bootstrap resamples for the stability check (0: none).
    pub bootstrap: usize,
    /// The analysis seed.
    pub seed: u64,
    /// Simulated p-value of Hartigan's dip test on the response.
    pub dip_p_value: f64,
    /// Sarle's bimodality coefficient of the response.
    pub bimodality_coefficient: f64,
    /// Why the KDE's bandwidth is Silverman's rather than the rule asked for, if it is
    /// ([`super::pdf::Method::fallback`]: said in the `peaks_unconfirmed` reason).
    pub bandwidth_fallback: Option<Fallback>,
    /// The dip test's p-value of a resample (same size as the sample; against the null of
    /// resampled uniform samples, simulated once, [`super::modes::DipNull::resampled`]).
    pub resample_dip_p: &'a DipTest<'a>,
    /// The motion rule's evidence (None: samples without motion features, whose labels'
    /// dominant share then decides as `min_dominant_regime` says).
    pub motion: Option<&'a MotionGroups>,
    /// The KDE's peak count at a prominence threshold (the same KDE grid; None: the
    /// robustness check does not move the prominence).
    pub modes_at: Option<&'a (dyn Fn(f64) -> usize + Sync)>,
    /// The study's peak-prominence threshold (`analysis.prominence`).
    pub prominence: f64,
}

/// The mode count of a resample: the KDE with the full sample's bandwidth `h` (no new
/// bandwidth selection, which is the costly and noisy part) and its peaks.
pub type ModeCounter<'a> = dyn Fn(&[f64]) -> usize + Sync + 'a;

/// The dip test's p-value of a resample.
pub type DipTest<'a> = dyn Fn(&[f64]) -> f64 + Sync + 'a;

/// Whether Hartigan's dip test (p below [`PEAKS_DIP_ALPHA`]) or the bimodality coefficient
/// (at least [`PEAKS_BC_BIMODAL`]) finds more than one peak.
pub fn peaks_confirmed(dip_p: f64, bc: f64) -> bool {
    dip_p < PEAKS_DIP_ALPHA || bc >= PEAKS_BC_BIMODAL
}

/// The `peaks_unconfirmed` outcome of a case with `modes` > `max_modes` peaks. `decisive`:
/// the peak count is the only rule that makes the case unsuitable.
fn peaks_outcome(modes: usize, n: usize, input: &DecideInput, decisive: bool) -> RuleOutcome {
    let (p, bc) = (input.dip_p_value, input.bimodality_coefficient);
    let confirmed = peaks_confirmed(p, bc);
    let fallback = input
        .bandwidth_fallback
        .map(|why| {
            format!(
                " (its bandwidth from Silverman's rule, a fallback: {})",
                why.words()
            )
        })
        .unwrap_or_default();
    let text = if confirmed {
        let mut by = Vec::new();
        if p < PEAKS_DIP_ALPHA {
            by.push(format!(
                "Hartigan's dip test rejects a single peak ({}, below {PEAKS_DIP_ALPHA})",
                limits_text::p_value_across(p, PEAKS_DIP_ALPHA)
            ));
        }
        if bc >= PEAKS_BC_BIMODAL {
            by.push(format!(
                "the bimodality coefficient is {} (at least {PEAKS_BC_BIMODAL})",
                limits_text::across(bc, PEAKS_BC_BIMODAL, Kind::Ratio)
            ));
        }
        format!("the peaks are confirmed: {}", by.join(" and "))
    } else {
        let head = format!(
            "the pdf estimate{fallback} has {modes} peaks, but neither Hartigan's dip test ({}) nor the bimodality coefficient ({}, below {PEAKS_BC_BIMODAL}) finds more than one",
            limits_text::p_value_across(p, PEAKS_DIP_ALPHA),
            limits_text::across(bc, PEAKS_BC_BIMODAL, Kind::Ratio)
        );
        if decisive {
            format!(
                "{head}: about {} {} ({SETTLE_FACTOR} × {n}) would settle it",
                SETTLE_FACTOR * n,
                Rows::of(input).word(SETTLE_FACTOR * n)
            )
        } else {
            format!("{head}; the verdict rests on the other rules")
        }
    };
    rule(Rule::PeaksUnconfirmed, p, PEAKS_DIP_ALPHA, confirmed, text)
}

fn rule(rule: Rule, value: f64, threshold: f64, pass: bool, text: String) -> RuleOutcome {
    RuleOutcome {
        rule,
        value,
        threshold,
        pass,
        text,
    }
}

/// The one reason there is nothing to judge, if there is none: no successful sample, an
/// analytic model, no sample touching the support, or W̄ = 0 for every sample.
fn nothing_to_judge(input: &DecideInput) -> Option<RuleOutcome> {
    let n = input.response.len();
    let rows = Rows::of(input);
    if n == 0 {
        let total = input.failed;
        let err = input
            .first_error
            .filter(|e| {
                !e.contains("NaN")
                    && !e
                        .split_whitespace()
                        .any(|w| w.contains("inf") && !w.contains("infinite"))
            })
            .map(|e| format!(" (the first: {e})"))
            .unwrap_or_default();
        return Some(rule(
            Rule::Samples,
            0.0,
            1.0,
            false,
            if total == 0 {
                format!("no {} was run, so there is nothing to judge", rows.word(1))
            } else {
                format!(
                    "every one of the {total} {} failed to simulate, so there is nothing to judge; the failed {} and their errors are in samples.csv{err}",
                    rows.word(total),
                    rows.word(2)
                )
            },
        ));
    }
    let Some(r) = input.regimes else {
        // an analytic test function: no motion, no wear test to judge
        return Some(rule(
            Rule::Model,
            0.0,
            1.0,
            false,
            "the model is an analytic test function, not a wear test: its samples have no type of motion, so no verdict on a test is given; its results are the distribution of y and the sensitivity indices".into(),
        ));
    };
    if !r.is_empty() && r.iter().all(|g| g == Regime::NoContact.as_str()) {
        let gap = match input.gap_range {
            Some((lo, hi)) if lo.is_finite() && hi.is_finite() => {
                if lo == hi {
                    format!(" (g = {lo:.4} mm)")
                } else {
                    format!(" ({lo:.4}–{hi:.4} mm)")
                }
            }
            _ => String::new(),
        };
        return Some(rule(
            Rule::Contact,
            0.0,
            0.0,
            false,
            format!(
                "the tube never touches the support in any of the {n} {}: the gap{gap} is larger than any displacement of the tube (is the gap in metres?)",
                rows.word(n)
            ),
        ));
    }
    stability::all_zero(input.response).then(|| {
        rule(
            Rule::WbarZero,
            0.0,
            0.0,
            false,
            format!(
                "W̄ is 0 in every one of the {n} {}: there is no wear work to judge",
                rows.word(n)
            ),
        )
    })
}

/// The verdict with its outcomes that say no.
///
/// * **no verdict** ([`Verdict::NoVerdict`]): no successful sample; or every sample's regime is
///   `no_contact`; or W̄ = 0 for every sample. One reason, in words.
/// * **inconclusive** ([`Verdict::Inconclusive`]): fewer than `rules.min_samples` successful
///   samples; or the verdict, recomputed on `input.bootstrap` resamples (with replacement,
///   stream `verdict-bootstrap`/b of the analysis seed, collected in order then counted:
///   [`stability`]), differs from the full-sample one in more than `rules.max_flip_share` of them; the
///   reason states the share and suggests [`SETTLE_FACTOR`] × the current count.
///   Only the cheap deciding rules are recomputed on a resample: the mode count of a KDE
///   with the full sample's bandwidth (`count_modes`), the dominant regime's share,
///   max/min, and — when the peak count alone would make the resample unsuitable — the
///   `peaks_unconfirmed` rule with the resample's bimodality coefficient and dip p-value
///   (`input.resample_dip_p`, against a null of resampled uniform samples, simulated once:
///   the repeated values of a resample raise its dip). A resample is counted as
///   unsuitable when these rules make it so (peaks that neither test confirms do not), as
///   suitable otherwise. The bandwidth is not selected again per resample: ISJ is the
///   costly part, and on a resample (with its repeated values, which look like fine
///   structure) it selects smaller bandwidths and so more spurious peaks, not fewer; the
///   confirmation by the two tests is what keeps over-fitted peaks from deciding.
/// * **inconclusive** by the rule `peaks_unconfirmed`: the pdf estimate has more than
///   `rules.max_modes` peaks, the peak count is the only rule that makes the case
///   unsuitable (the dominant regime and max/min pass), and neither Hartigan's dip test
///   (p < [`PEAKS_DIP_ALPHA`]) nor the bimodality coefficient (≥ [`PEAKS_BC_BIMODAL`])
///   finds more than one peak: a KDE over-fitted to few samples (or a too-small bandwidth)
///   is not evidence of several ranges of W̄. The reason says both tests' values, a
///   fallback of the bandwidth rule, and suggests [`SETTLE_FACTOR`] × the current count;
///   no bootstrap is run. With more peaks than allowed, a `peaks_unconfirmed` outcome is
///   listed in every case (passing when a test confirms them).
/// * otherwise suitable / unsuitable by [`verdict`], unchanged; a `stability` reason
///   (passing) is added.
pub fn decide(
    rules: &VerdictRules,
    modes: usize,
    regimes: &RegimeShares,
    extremes_ratio: f64,
    input: &DecideInput,
    count_modes: &ModeCounter,
) -> Decision {
    if let Some(r) = nothing_to_judge(input) {
        return Decision {
            verdict: Verdict::NoVerdict,
            reasons: vec![r],
            settings: Vec::new(),
        };
    }
    let n = input.response.len();
    let mut v = verdict_of(rules, modes, regimes, extremes_ratio, Rows::of(input));
    if let Some(g) = input.motion {
        with_motion_rule(&mut v, g, regimes, rules);
    }
    let mut unconfirmed = false;
    if modes > rules.max_modes {
        let decisive = v.reasons.iter().all(|r| r.pass || r.rule == Rule::Modes);
        let r = peaks_outcome(modes, n, input, decisive);
        unconfirmed = decisive && !r.pass;
        v.reasons.push(r);
    }
    if n < rules.min_samples {
        v.reasons.insert(
            0,
            rule(
                Rule::MinSamples,
                n as f64,
                rules.min_samples as f64,
                false,
                format!(
                    "only {n} successful {}, fewer than the {} the verdict needs (analysis.verdict.min_samples): run {} to settle it",
                    Rows::of(input).word(n),
                    rules.min_samples,
                    Rows::of(input).at_least(rules.min_samples + input.failed)
                ),
            ),
        );
        v.verdict = Verdict::Inconclusive;
        return v;
    }
    if unconfirmed {
        let r = v
            .reasons
            .pop()
            .unwrap_or_else(|| unreachable!("pushed above"));
        v.reasons.insert(0, r);
        v.verdict = Verdict::Inconclusive;
        return v;
    }
    if input.bootstrap > 0 {
        v = stability::check(rules, input, count_modes, v);
    }
    if v.verdict.is_conclusive() {
        v = robustness::check(rules, modes, regimes, extremes_ratio, input, v);
    }
    v
}

/// The labels' shares in words ("80 % rubbing, 20 % impact-sliding"), largest first.
fn label_words(regimes: &RegimeShares) -> String {
    let mut l: Vec<(Regime, f64)> = listed(regimes)
        .into_iter()
        .filter(|(_, f)| *f > 0.0)
        .collect();
    l.sort_by(|a, b| b.1.total_cmp(&a.1));
    l.iter()
        .map(|(r, f)| {
            format!(
                "{} {}",
                limits_text::across(*f, 0.5, Kind::Share),
                regime_words(*r)
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The motion rule in place of the labels' share: `motion_groups` decides (listed
/// second, after the peaks), `dominant_regime` stays as a description that passes.
fn with_motion_rule(
    v: &mut Decision,
    g: &MotionGroups,
    regimes: &RegimeShares,
    rules: &VerdictRules,
) {
    if let Some(d) = v
        .reasons
        .iter_mut()
        .find(|r| r.rule == Rule::DominantRegime)
    {
        let side = if d.value >= rules.min_dominant_regime {
            "at least"
        } else {
            "below"
        };
        d.text = format!(
            "{} ({side} the {} of min_dominant_regime: labels, a description that does not decide; the rule motion_groups decides, with 1 − min_dominant_regime = {} as the smallest group a second regime needs)",
            d.text,
            limits_text::share_limit(rules.min_dominant_regime),
            limits_text::share_limit(1.0 - rules.min_dominant_regime)
        );
        d.pass = true;
    }
    v.reasons.insert(
        1.min(v.reasons.len()),
        motion::outcome(g, &label_words(regimes)),
    );
    v.verdict = if v.reasons.iter().all(|r| r.pass) {
        Verdict::Suitable
    } else {
        Verdict::Unsuitable
    };
}

#[cfg(test)]
mod tests {
    use super::super::{modes, pdf};
    use super::*;

    fn reg(v: &[(&str, f64)]) -> RegimeShares {
        v.iter()
            .map(|(n, f)| (Regime::parse(n).expect("a regime"), *f))
            .collect()
    }

    /// The verdict, a rule and a representative's role are written as the files have
    /// always had them, and read back as themselves.
    #[test]
    fn typed_results_are_written_in_their_old_words() {
        for v in Verdict::ALL {
            let text = serde_json::to_string(&v).unwrap();
            assert_eq!(text, format!("\"{}\"", v.as_str()));
            assert_eq!(serde_json::from_str::<Verdict>(&text).unwrap(), v);
            assert_eq!(Verdict::parse(v.as_str()), Some(v));
        }
        assert_eq!(Verdict::NoVerdict.words(), "no verdict");
        assert_eq!(
            serde_json::to_string(&Rule::PeaksUnconfirmed).unwrap(),
            "\"peaks_unconfirmed\""
        );
        for (role, text) in [
            (Role::Quantile(0.05), "low W̄ (5 % quantile)"),
            (Role::Quantile(0.5), "middle W̄ (median)"),
            (Role::Quantile(0.95), "high W̄ (95 % quantile)"),
            (
                Role::Peak { k: 2, x: 140.5371 },
                "mode 2 (peak at 140.5371)",
            ),
        ] {
            assert_eq!(role.to_string(), text);
            assert_eq!(text.parse::<Role>(), Ok(role));
        }
        // a peak's x is written to 4 decimals
        let r = Role::Peak {
            k: 1,
            x: 1.23456789,
        };
        assert_eq!(r.to_string(), "mode 1 (peak at 1.2346)");
        assert!("mode two (peak at 1)".parse::<Role>().is_err());
        assert!("the best one".parse::<Role>().is_err());
    }

    #[test]
    fn paper_case_1_like_is_suitable() {
        let v = verdict(
            &VerdictRules::default(),
            1,
            &reg(&[("impact_sliding", 1.0)]),
            3.5,
        );
        assert_eq!(v.verdict, Verdict::Suitable);
        assert!(v.reasons.iter().all(|r| r.pass));
    }

    #[test]
    fn each_rule_alone_makes_it_unsuitable() {
        let r = VerdictRules::default();
        let one = reg(&[("impact_sliding", 1.0)]);
        assert_eq!(verdict(&r, 2, &one, 3.0).verdict, Verdict::Unsuitable);
        let mixed = reg(&[("impact_sliding", 0.69), ("rubbing", 0.31)]);
        let v = verdict(&r, 1, &mixed, 3.0);
        assert_eq!(v.verdict, Verdict::Unsuitable);
        assert!(
            v.reasons[1].text.contains("31 % rubbing"),
            "{}",
            v.reasons[1].text
        );
        assert_eq!(verdict(&r, 1, &one, 11.0).verdict, Verdict::Unsuitable);
        // thresholds are inclusive
        assert_eq!(
            verdict(&r, 1, &reg(&[("impacting", 0.95), ("rubbing", 0.05)]), 5.0).verdict,
            Verdict::Suitable
        );
    }

    #[test]
    fn dispersion_of_known_values() {
        let d = dispersion(&[1.0, 2.0, 3.0, 4.0, f64::NAN]);
        assert_eq!(d.n, 4);
        assert_eq!(d.extremes_ratio, 4.0);
        assert_eq!(d.mean, 2.5);
        assert!((d.sd - (5.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert_eq!(d.q50, 2.5);
    }

    /// n points of a two-group sample (deterministic normal quantiles): a share `w` of
    /// them around 100 + `d`, the rest around 100, each with sd 5.
    pub(super) fn two_groups(n: usize, d: f64, w: f64) -> Vec<f64> {
        let k = (w * n as f64).round() as usize;
        let q = |i: usize, m: usize| {
            // a crude normal quantile: the logistic approximation, enough for a test
            let p = (i as f64 + 0.5) / m as f64;
            (p / (1.0 - p)).ln() / 1.702
        };
        let mut y: Vec<f64> = (0..n - k).map(|i| 100.0 + 5.0 * q(i, n - k)).collect();
        y.extend((0..k).map(|i| 100.0 + d + 5.0 * q(i, k)));
        y
    }

    fn run(y: &[f64], bootstrap: usize) -> Decision {
        run_with(
            y,
            bootstrap,
            4.0,
            &vec!["impact_sliding".to_string(); y.len()],
        )
    }

    /// `decide` as `analyse` calls it: a KDE of fixed bandwidth `h`, the dip test's null
    /// simulated once (200 simulations), the regimes' shares from `regimes`.
    fn run_with(y: &[f64], bootstrap: usize, h: f64, regimes: &[String]) -> Decision {
        run_method(y, bootstrap, h, regimes, None)
    }

    fn run_method(
        y: &[f64],
        bootstrap: usize,
        h: f64,
        regimes: &[String],
        fallback: Option<Fallback>,
    ) -> Decision {
        let count =
            |r: &[f64]| modes::kde_modes(&pdf::kde(r, pdf::Bandwidth::Fixed(h), 512), 0.05).count;
        let mut shares = RegimeShares::new();
        for r in regimes {
            *shares
                .entry(Regime::parse(r).expect("a regime"))
                .or_default() += 1.0;
        }
        for f in shares.values_mut() {
            *f /= regimes.len() as f64;
        }
        let d = dispersion(y);
        let null = modes::DipNull::new(y.len(), 200, 7);
        let rnull = modes::DipNull::resampled(y.len(), 200, 7);
        let rdip_p = |r: &[f64]| rnull.p_value(modes::dip(r));
        let dip_p = |r: &[f64]| null.p_value(modes::dip(r));
        decide(
            &VerdictRules::default(),
            count(y),
            &shares,
            d.extremes_ratio,
            &DecideInput {
                response: y,
                regimes: Some(regimes),
                failed: 0,
                first_error: None,
                runs_per_set: 0,
                gap_range: None,
                bootstrap,
                seed: 7,
                dip_p_value: dip_p(y),
                bimodality_coefficient: modes::bimodality_coefficient(y),
                bandwidth_fallback: fallback,
                resample_dip_p: &rdip_p,
                motion: None,
                modes_at: None,
                prominence: 0.05,
            },
            &count,
        )
    }

    fn no_nan_inf(v: &Decision) {
        for r in &v.reasons {
            assert!(
                !r.text.contains("NaN") && !r.text.contains("inf"),
                "{}",
                r.text
            );
        }
    }

    #[test]
    fn a_clear_unimodal_sample_is_stable_and_suitable() {
        let y = two_groups(200, 0.0, 0.5);
        let v = run(&y, 200);
        assert_eq!(v.verdict, Verdict::Suitable, "{v:?}");
        let s = v
            .reasons
            .iter()
            .find(|r| r.rule == Rule::Stability)
            .unwrap();
        assert!(s.pass && s.value <= 0.1, "{s:?}");
        no_nan_inf(&v);
    }

    #[test]
    fn a_borderline_bimodal_sample_is_inconclusive_with_its_flip_share() {
        let y = two_groups(60, BORDER, 0.3);
        let v = run(&y, 200);
        let s = v
            .reasons
            .iter()
            .find(|r| r.rule == Rule::Stability)
            .unwrap();
        assert_eq!(v.verdict, Verdict::Inconclusive, "{v:?}");
        assert!(!s.pass && s.value > 0.1 && s.value < 0.9, "{s:?}");
        assert!(
            s.text.contains("bootstrap resamples") && s.text.contains("at least 240 samples"),
            "{}",
            s.text
        );
        // deterministic
        assert_eq!(v, run(&y, 200));
        no_nan_inf(&v);
    }

    /// A shift of 3.6 sd with 30 % in the second group: at 60 samples one KDE peak, but 20 %
    /// of the resamples show a second one that the dip test or the bimodality coefficient of
    /// the resample confirms (at 3.2 sd, 16.0, only 8 % did once the `peaks_unconfirmed`
    /// rule applied to the resamples too).
    const BORDER: f64 = 18.0;

    /// n values of N(100, 5²) from a seeded stream.
    pub(super) fn normal(n: usize, seed: u64) -> Vec<f64> {
        let mut rng = crate::rng::stream(seed, "test-normal", 0);
        (0..n)
            .map(|_| {
                100.0
                    + 5.0
                        * crate::sampling::distributions::norm_quantile(crate::rng::open01(
                            &mut rng,
                        ))
            })
            .collect()
    }

    pub(super) fn sliding(n: usize) -> Vec<String> {
        vec!["impact_sliding".to_string(); n]
    }

    fn reason(v: &Decision, rule: Rule) -> &RuleOutcome {
        v.reasons
            .iter()
            .find(|r| r.rule == rule)
            .unwrap_or_else(|| panic!("no `{rule:?}` in {v:?}"))
    }

    #[test]
    fn unconfirmed_peaks_of_an_overfitted_kde_are_inconclusive_in_words() {
        // one normal, a bandwidth far too small for 40 values: a KDE with many peaks
        let y = normal(40, 3);
        let v = run_with(&y, 200, 0.3, &sliding(40));
        let m = reason(&v, Rule::Modes);
        assert!(!m.pass && m.value >= 3.0, "{m:?}");
        assert_eq!(v.verdict, Verdict::Inconclusive, "{v:?}");
        let r = &v.reasons[0];
        assert_eq!(r.rule, Rule::PeaksUnconfirmed);
        assert!(!r.pass && r.value >= PEAKS_DIP_ALPHA, "{r:?}");
        let k = m.value as usize;
        let bc = modes::bimodality_coefficient(&y);
        assert!(bc < PEAKS_BC_BIMODAL, "{bc}");
        assert!(
            r.text.starts_with(&format!(
                "the pdf estimate has {k} peaks, but neither Hartigan's dip test ({}) nor the bimodality coefficient ({}, below 0.555) finds more than one: about 160 samples (4 × 40) would settle it",
                limits_text::p_value_across(r.value, PEAKS_DIP_ALPHA),
                limits_text::across(bc, PEAKS_BC_BIMODAL, Kind::Ratio)
            )),
            "{}",
            r.text
        );
        // no bootstrap: the verdict is not a definite one to test
        assert!(v.reasons.iter().all(|r| r.rule != Rule::Stability), "{v:?}");
        // the same sample with a sensible bandwidth: one peak, suitable
        assert_eq!(
            run_with(&y, 200, 3.0, &sliding(40)).verdict,
            Verdict::Suitable
        );
        // deterministic
        assert_eq!(v, run_with(&y, 200, 0.3, &sliding(40)));
        no_nan_inf(&v);
    }

    #[test]
    fn a_bandwidth_fallback_is_said_in_the_reason() {
        let y = normal(40, 3);
        let v = run_method(&y, 0, 0.3, &sliding(40), Some(Fallback::IsjNoRoot));
        assert_eq!(v.verdict, Verdict::Inconclusive);
        assert!(
            v.reasons[0].text.starts_with(
                "the pdf estimate (its bandwidth from Silverman's rule, a fallback: isj found no root) has "
            ),
            "{}",
            v.reasons[0].text
        );
    }

    #[test]
    fn clearly_bimodal_peaks_are_confirmed_and_unsuitable() {
        let y = two_groups(200, 40.0, 0.5);
        let v = run(&y, 200);
        assert_eq!(v.verdict, Verdict::Unsuitable, "{v:?}");
        let r = reason(&v, Rule::PeaksUnconfirmed);
        assert!(r.pass && r.value < PEAKS_DIP_ALPHA, "{r:?}");
        assert!(
            r.text
                .starts_with("the peaks are confirmed: Hartigan's dip test rejects"),
            "{}",
            r.text
        );
        let s = reason(&v, Rule::Stability);
        assert!(s.pass, "{s:?}");
        no_nan_inf(&v);
    }

    #[test]
    fn mixed_regimes_stay_unsuitable_whatever_the_peaks() {
        // the over-fitted KDE of the first test, but 30 % of the samples rub
        let y = normal(40, 3);
        let mut regimes = sliding(40);
        for r in regimes.iter_mut().take(12) {
            *r = "rubbing".into();
        }
        let v = run_with(&y, 200, 0.3, &regimes);
        assert_eq!(v.verdict, Verdict::Unsuitable, "{v:?}");
        assert!(!reason(&v, Rule::DominantRegime).pass);
        let r = reason(&v, Rule::PeaksUnconfirmed);
        assert!(!r.pass, "{r:?}");
        assert!(
            r.text.ends_with("; the verdict rests on the other rules"),
            "{}",
            r.text
        );
        no_nan_inf(&v);
    }

    #[test]
    fn too_few_samples_is_inconclusive() {
        let y = two_groups(4, 0.0, 0.5);
        let v = run(&y, 100);
        assert_eq!(v.verdict, Verdict::Inconclusive);
        assert_eq!(v.reasons[0].rule, Rule::MinSamples);
        assert!(
            v.reasons[0]
                .text
                .contains("only 4 successful samples, fewer than the 30"),
            "{}",
            v.reasons[0].text
        );
    }

    #[test]
    fn a_random_drive_of_several_realisations_counts_runs() {
        // R = 2 force realisations per parameter set: each row is a run, and every reason
        // that counts rows says runs (and what to run in parameter sets); R = 1 says samples
        let rules = VerdictRules::default();
        let count = |_: &[f64]| 1;
        let dip_p = |_: &[f64]| 1.0;
        let y = two_groups(4, 0.0, 0.5);
        let regimes = vec!["impact_sliding".to_string(); 4];
        let base = DecideInput {
            response: &y,
            regimes: Some(&regimes),
            failed: 3,
            first_error: None,
            runs_per_set: 2,
            gap_range: None,
            bootstrap: 0,
            seed: 0,
            dip_p_value: 1.0,
            bimodality_coefficient: 0.0,
            bandwidth_fallback: None,
            resample_dip_p: &dip_p,
            motion: None,
            modes_at: None,
            prominence: 0.05,
        };
        let shares = reg(&[("impact_sliding", 0.75), ("rubbing", 0.25)]);
        let v = decide(&rules, 1, &shares, 2.0, &base, &count);
        assert_eq!(v.verdict, Verdict::Inconclusive);
        let t = &v.reasons[0].text;
        assert!(
            t.contains("only 4 successful runs, fewer than the 30")
                && t.contains("run at least 17 parameter sets (2 runs each)"),
            "{t}"
        );
        let d = reason(&v, Rule::DominantRegime);
        assert!(d.text.contains(" of runs are impact"), "{}", d.text);
        let one = decide(
            &rules,
            1,
            &shares,
            2.0,
            &DecideInput {
                runs_per_set: 1,
                ..base
            },
            &count,
        );
        let t = &one.reasons[0].text;
        assert!(
            t.contains("only 4 successful samples") && t.contains("at least 33 samples"),
            "{t}"
        );
        assert!(
            reason(&one, Rule::DominantRegime)
                .text
                .contains(" of samples are ")
        );
        let none = decide(
            &rules,
            0,
            &reg(&[]),
            f64::NAN,
            &DecideInput {
                response: &[],
                ..base
            },
            &count,
        );
        assert!(
            none.reasons[0]
                .text
                .contains("every one of the 3 runs failed")
                && none.reasons[0]
                    .text
                    .contains("the failed runs and their errors"),
            "{}",
            none.reasons[0].text
        );
    }

    #[test]
    fn nothing_to_judge_is_no_verdict_in_words() {
        let rules = VerdictRules::default();
        let count = |_: &[f64]| 1;
        let dip_p = |_: &[f64]| 1.0;
        let base = DecideInput {
            response: &[],
            regimes: None,
            failed: 8,
            first_error: Some("sample 0: simulation diverged at t = 0.0006 s"),
            runs_per_set: 0,
            gap_range: None,
            bootstrap: 10,
            seed: 0,
            dip_p_value: 1.0,
            bimodality_coefficient: 0.0,
            bandwidth_fallback: None,
            resample_dip_p: &dip_p,
            motion: None,
            modes_at: None,
            prominence: 0.05,
        };
        let v = decide(&rules, 0, &reg(&[]), f64::NAN, &base, &count);
        assert_eq!(v.verdict, Verdict::NoVerdict);
        assert!(
            v.reasons[0]
                .text
                .contains("every one of the 8 samples failed"),
            "{}",
            v.reasons[0].text
        );
        let zeros = [0.0; 5];
        let nc = vec!["no_contact".to_string(); 5];
        let v = decide(
            &rules,
            1,
            &reg(&[("no_contact", 1.0)]),
            f64::INFINITY,
            &DecideInput {
                response: &zeros,
                regimes: Some(&nc),
                gap_range: Some((1.1, 1.3)),
                failed: 0,
                ..base
            },
            &count,
        );
        assert_eq!(v.verdict, Verdict::NoVerdict);
        assert!(
            v.reasons[0].text.contains("never touches the support"),
            "{}",
            v.reasons[0].text
        );
        let stuck = vec!["sticking".to_string(); 5];
        let v = decide(
            &rules,
            1,
            &reg(&[("sticking", 1.0)]),
            f64::INFINITY,
            &DecideInput {
                response: &zeros,
                regimes: Some(&stuck),
                failed: 0,
                ..base
            },
            &count,
        );
        assert_eq!(v.verdict, Verdict::NoVerdict);
        assert_eq!(v.reasons[0].rule, Rule::WbarZero);
        // an analytic model (no regimes): no verdict on a wear test, whatever its values
        let v = decide(
            &rules,
            1,
            &reg(&[]),
            f64::INFINITY,
            &DecideInput {
                response: &zeros,
                regimes: None,
                failed: 0,
                ..base
            },
            &count,
        );
        assert_eq!(v.verdict, Verdict::NoVerdict);
        assert_eq!(v.reasons[0].rule, Rule::Model);
        assert!(v.reasons[0].text.contains("analytic test function"));
        for v in [
            verdict(&rules, 1, &reg(&[]), f64::INFINITY),
            verdict(&rules, 1, &reg(&[]), f64::NAN),
        ] {
            no_nan_inf(&v);
        }
    }
}
