//! Dispersion, representative samples and the suitable / unsuitable verdict.
//!
//! The verdict encodes the paper's reasoning (§2.3, §3.5): a test is suitable when the pdf
//! of W̄ is "well centred around a mean value" — one mode, one type of motion, a limited
//! spread — and unsuitable when "several ranges of wear work rate" can exist.

use super::modes::ModeAnalysis;
use super::pdf::quantile;
use serde::{Deserialize, Serialize};

/// Spread of W̄ (same unit as the data).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Dispersion {
    /// Number of finite values.
    pub n: usize,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
    /// Mean.
    pub mean: f64,
    /// Standard deviation (divisor n − 1).
    pub sd: f64,
    /// Coefficient of variation sd / mean.
    pub cv: f64,
    /// max / min (the paper: "the ratio between the extreme values is about 3.5").
    pub extremes_ratio: f64,
    /// 5 % quantile (type 7).
    pub q05: f64,
    /// 25 % quantile (type 7).
    pub q25: f64,
    /// Median (type 7).
    pub q50: f64,
    /// 75 % quantile (type 7).
    pub q75: f64,
    /// 95 % quantile (type 7).
    pub q95: f64,
    /// q95 / q05: a spread measure that ignores the single extremes.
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
    let mean = v.iter().sum::<f64>() / n as f64;
    let var = if n > 1 {
        v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64
    } else {
        0.0
    };
    let mut s = v.clone();
    s.sort_by(f64::total_cmp);
    let ratio = |a: f64, b: f64| if b > 0.0 { a / b } else { f64::INFINITY };
    let q = |p| quantile(&s, p);
    Dispersion {
        n,
        min: s[0],
        max: s[n - 1],
        mean,
        sd: var.sqrt(),
        cv: ratio(var.sqrt(), mean),
        extremes_ratio: ratio(s[n - 1], s[0]),
        q05: q(0.05),
        q25: q(0.25),
        q50: q(0.5),
        q75: q(0.75),
        q95: q(0.95),
        q95_q05: ratio(q(0.95), q(0.05)),
    }
}

/// A sample whose motion the report shows (the paper's points A, B, C).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Representative {
    /// Label in ascending W̄ order: "A", "B", "C", …
    pub label: String,
    /// Why this sample: "low W̄ (5 % quantile)", "mode 2 (peak at 140 mW)", …
    pub role: String,
    /// Sample index in the run.
    pub index: u64,
    /// Its W̄ (the response unit: mW for the rig).
    pub wbar: f64,
    /// Its motion regime name.
    pub regime: String,
    /// Inputs (name, value in the variable's unit).
    pub inputs: Vec<(String, f64)>,
}

/// Positions (in `wbar`) of the representatives: the samples nearest to the 5 %, 50 % and
/// 95 % quantiles (low, middle, high W̄; quantiles rather than the extremes so that one
/// outlier does not stand for a whole tail), or, when the pdf has several modes, the
/// sample nearest to each peak. Labels A, B, C, … in ascending W̄.
pub fn representatives(wbar: &[f64], modes: &ModeAnalysis) -> Vec<(String, String, usize)> {
    let finite: Vec<usize> = (0..wbar.len()).filter(|&i| wbar[i].is_finite()).collect();
    if finite.is_empty() {
        return Vec::new();
    }
    let nearest = |target: f64| {
        finite
            .iter()
            .copied()
            .min_by(|&a, &b| {
                (wbar[a] - target)
                    .abs()
                    .total_cmp(&(wbar[b] - target).abs())
                    .then(a.cmp(&b))
            })
            .unwrap_or(0)
    };
    let targets: Vec<(String, f64)> = if modes.count >= 2 {
        modes
            .peaks
            .iter()
            .enumerate()
            .map(|(k, p)| (format!("mode {} (peak at {:.4})", k + 1, p.x), p.x))
            .collect()
    } else {
        let mut s: Vec<f64> = finite.iter().map(|&i| wbar[i]).collect();
        s.sort_by(f64::total_cmp);
        vec![
            ("low W̄ (5 % quantile)".to_string(), quantile(&s, 0.05)),
            ("middle W̄ (median)".to_string(), quantile(&s, 0.5)),
            ("high W̄ (95 % quantile)".to_string(), quantile(&s, 0.95)),
        ]
    };
    targets
        .into_iter()
        .enumerate()
        .map(|(k, (role, t))| {
            (
                ((b'A' + (k % 26) as u8) as char).to_string(),
                role,
                nearest(t),
            )
        })
        .collect()
}

/// Verdict rules (study `analysis.verdict`), defaults from the paper's reasoning.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VerdictRules {
    /// At most this many modes in the pdf of W̄.
    #[serde(default = "default_max_modes")]
    pub max_modes: usize,
    /// The most frequent motion regime covers at least this fraction of the samples.
    #[serde(default = "default_dominant")]
    pub min_dominant_regime: f64,
    /// max/min of W̄ at most this.
    #[serde(default = "default_extremes")]
    pub max_extremes_ratio: f64,
}

fn default_max_modes() -> usize {
    1
}
fn default_dominant() -> f64 {
    0.95
}
fn default_extremes() -> f64 {
    5.0
}

impl Default for VerdictRules {
    fn default() -> Self {
        VerdictRules {
            max_modes: default_max_modes(),
            min_dominant_regime: default_dominant(),
            max_extremes_ratio: default_extremes(),
        }
    }
}

/// One rule's outcome, kept so that the report can say why in words.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RuleOutcome {
    /// Rule name: `modes`, `dominant_regime` or `extremes_ratio`.
    pub rule: String,
    /// The case's value of the measure.
    pub value: f64,
    /// The rule's threshold.
    pub threshold: f64,
    /// Whether the rule holds.
    pub pass: bool,
    /// The outcome in words.
    pub text: String,
}

/// The verdict on a case and the rules behind it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Verdict {
    /// "suitable" or "unsuitable".
    pub verdict: String,
    /// Each rule's outcome.
    pub reasons: Vec<RuleOutcome>,
}

/// Apply the rules. `regimes`: (name, fraction of samples), `modes`: mode count.
pub fn verdict(
    rules: &VerdictRules,
    modes: usize,
    regimes: &[(String, f64)],
    extremes_ratio: f64,
) -> Verdict {
    let (dom_name, dom) = regimes
        .iter()
        .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.cmp(&a.0)))
        .map(|(n, f)| (n.replace('_', "-"), *f))
        .unwrap_or_else(|| ("none".into(), 0.0));
    let others: Vec<String> = regimes
        .iter()
        .filter(|(n, f)| *f > 0.0 && n.replace('_', "-") != dom_name)
        .map(|(n, f)| format!("{:.0} % {}", 100.0 * f, n.replace('_', "-")))
        .collect();
    let r_modes = RuleOutcome {
        rule: "modes".into(),
        value: modes as f64,
        threshold: rules.max_modes as f64,
        pass: modes <= rules.max_modes,
        text: match modes {
            0 => "no pdf could be estimated".into(),
            1 => "the pdf of W̄ has one peak".into(),
            2 => "the pdf of W̄ has two separate peaks".into(),
            k => format!("the pdf of W̄ has {k} separate peaks"),
        },
    };
    let r_regime = RuleOutcome {
        rule: "dominant_regime".into(),
        value: dom,
        threshold: rules.min_dominant_regime,
        pass: dom >= rules.min_dominant_regime,
        text: if others.is_empty() {
            format!("all samples are {dom_name}")
        } else {
            format!(
                "{:.0} % of samples are {dom_name}, {}",
                100.0 * dom,
                others.join(", ")
            )
        },
    };
    let r_ratio = RuleOutcome {
        rule: "extremes_ratio".into(),
        value: extremes_ratio,
        threshold: rules.max_extremes_ratio,
        pass: extremes_ratio <= rules.max_extremes_ratio,
        text: format!(
            "the largest W̄ is {:.1} times the smallest ({} {})",
            extremes_ratio,
            if extremes_ratio <= rules.max_extremes_ratio {
                "at most"
            } else {
                "more than"
            },
            rules.max_extremes_ratio
        ),
    };
    let reasons = vec![r_modes, r_regime, r_ratio];
    Verdict {
        verdict: if reasons.iter().all(|r| r.pass) {
            "suitable"
        } else {
            "unsuitable"
        }
        .into(),
        reasons,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reg(v: &[(&str, f64)]) -> Vec<(String, f64)> {
        v.iter().map(|(n, f)| (n.to_string(), *f)).collect()
    }

    #[test]
    fn paper_case_1_like_is_suitable() {
        let v = verdict(
            &VerdictRules::default(),
            1,
            &reg(&[("impact_sliding", 1.0)]),
            3.5,
        );
        assert_eq!(v.verdict, "suitable");
        assert!(v.reasons.iter().all(|r| r.pass));
    }

    #[test]
    fn each_rule_alone_makes_it_unsuitable() {
        let r = VerdictRules::default();
        let one = reg(&[("impact_sliding", 1.0)]);
        assert_eq!(verdict(&r, 2, &one, 3.0).verdict, "unsuitable");
        let mixed = reg(&[("impact_sliding", 0.69), ("rubbing", 0.31)]);
        let v = verdict(&r, 1, &mixed, 3.0);
        assert_eq!(v.verdict, "unsuitable");
        assert!(
            v.reasons[1].text.contains("31 % rubbing"),
            "{}",
            v.reasons[1].text
        );
        assert_eq!(verdict(&r, 1, &one, 11.0).verdict, "unsuitable");
        // thresholds are inclusive
        assert_eq!(
            verdict(&r, 1, &reg(&[("impacting", 0.95), ("rubbing", 0.05)]), 5.0).verdict,
            "suitable"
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
}
