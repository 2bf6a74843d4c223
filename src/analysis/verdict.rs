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
    /// Inputs (name, value in the variable's display unit: lengths in mm, …).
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
            .map(|(k, p)| {
                let at = super::digits::fixed_or_scientific(p.x, 4);
                (format!("mode {} (peak at {at})", k + 1), p.x)
            })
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
fn default_extremes() -> f64 {
    5.0
}
fn default_min_samples() -> usize {
    MIN_SAMPLES
}
fn default_max_flip_share() -> f64 {
    MAX_FLIP_SHARE
}

/// Serialised verdict words (`verdict` in summary.json): the test is suitable.
pub const SUITABLE: &str = "suitable";
/// The test is unsuitable (several regimes or a wide spread of W̄).
pub const UNSUITABLE: &str = "unsuitable";
/// The verdict is not stable under resampling, or rests on too few samples.
pub const INCONCLUSIVE: &str = "inconclusive";
/// Nothing to judge: every sample failed, no sample touches the support, or W̄ = 0 for all.
pub const NO_VERDICT: &str = "no_verdict";
/// Default of `analysis.verdict.min_samples`.
pub const MIN_SAMPLES: usize = 30;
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

/// The verdict word as people read it (`no_verdict` → "no verdict").
pub fn verdict_words(v: &str) -> String {
    v.replace('_', " ")
}

impl Default for VerdictRules {
    fn default() -> Self {
        VerdictRules {
            max_modes: default_max_modes(),
            min_dominant_regime: default_dominant(),
            max_extremes_ratio: default_extremes(),
            min_samples: default_min_samples(),
            max_flip_share: default_max_flip_share(),
        }
    }
}

/// One rule's outcome, kept so that the report can say why in words.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RuleOutcome {
    /// Rule name: `modes`, `dominant_regime` or `extremes_ratio`; `peaks_unconfirmed`
    /// (with more peaks than `max_modes`: whether Hartigan's dip test or the bimodality
    /// coefficient confirms them; value the dip test's p-value, threshold
    /// [`PEAKS_DIP_ALPHA`], the coefficient in the text); for the outcomes that
    /// say no, `samples` (none succeeded), `contact` (none touches the support),
    /// `wbar_zero` (W̄ = 0 for all), `min_samples` (too few) or `stability` (the share of
    /// bootstrap resamples giving another verdict).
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
    /// [`SUITABLE`], [`UNSUITABLE`], [`INCONCLUSIVE`] or [`NO_VERDICT`].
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
        text: if extremes_ratio.is_finite() {
            format!(
                "the largest W̄ is {} times the smallest ({} {})",
                super::digits::fixed_or_scientific(extremes_ratio, 1),
                if extremes_ratio <= rules.max_extremes_ratio {
                    "at most"
                } else {
                    "more than"
                },
                rules.max_extremes_ratio
            )
        } else {
            format!(
                "the smallest W̄ is 0 (or not positive), so the spread max/min is unbounded (more than {})",
                rules.max_extremes_ratio
            )
        },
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
    /// The KDE's bandwidth rule as [`super::pdf::Kde::method`] names it (a fallback such
    /// as "silverman (isj found no root)" is said in the `peaks_unconfirmed` reason).
    pub bandwidth_method: &'a str,
    /// The dip test's p-value of a resample (same size as the sample; against the null of
    /// resampled uniform samples, simulated once, [`super::modes::DipNull::resampled`]).
    pub resample_dip_p: &'a DipTest<'a>,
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

/// "silverman (isj found no root)" → Some("isj found no root"): the bandwidth rule fell
/// back to Silverman's; None for a rule used as asked.
fn bandwidth_fallback(method: &str) -> Option<&str> {
    let rest = method.strip_prefix("silverman (")?;
    rest.find(')').map(|e| &rest[..e])
}

/// The `peaks_unconfirmed` outcome of a case with `modes` > `max_modes` peaks. `decisive`:
/// the peak count is the only rule that makes the case unsuitable.
fn peaks_outcome(modes: usize, n: usize, input: &DecideInput, decisive: bool) -> RuleOutcome {
    let (p, bc) = (input.dip_p_value, input.bimodality_coefficient);
    let confirmed = peaks_confirmed(p, bc);
    let fallback = bandwidth_fallback(input.bandwidth_method)
        .map(|why| format!(" (its bandwidth from Silverman's rule, a fallback: {why})"))
        .unwrap_or_default();
    let text = if confirmed {
        let mut by = Vec::new();
        if p < PEAKS_DIP_ALPHA {
            by.push(format!(
                "Hartigan's dip test rejects a single peak (p = {p:.3}, below {PEAKS_DIP_ALPHA})"
            ));
        }
        if bc >= PEAKS_BC_BIMODAL {
            by.push(format!(
                "the bimodality coefficient is {bc:.2} (at least {PEAKS_BC_BIMODAL})"
            ));
        }
        format!("the peaks are confirmed: {}", by.join(" and "))
    } else {
        let head = format!(
            "the pdf estimate{fallback} has {modes} peaks, but neither Hartigan's dip test (p = {p:.2}) nor the bimodality coefficient ({bc:.2}, below {PEAKS_BC_BIMODAL}) finds more than one"
        );
        if decisive {
            format!(
                "{head}: about {} samples ({SETTLE_FACTOR} × {n}) would settle it",
                SETTLE_FACTOR * n
            )
        } else {
            format!("{head}; the verdict rests on the other rules")
        }
    };
    rule("peaks_unconfirmed", p, PEAKS_DIP_ALPHA, confirmed, text)
}

fn rule(rule: &str, value: f64, threshold: f64, pass: bool, text: String) -> RuleOutcome {
    RuleOutcome {
        rule: rule.into(),
        value,
        threshold,
        pass,
        text,
    }
}

/// The verdict with its outcomes that say no.
///
/// * **no verdict** ([`NO_VERDICT`]): no successful sample; or every sample's regime is
///   `no_contact`; or W̄ = 0 for every sample. One reason, in words.
/// * **inconclusive** ([`INCONCLUSIVE`]): fewer than `rules.min_samples` successful
///   samples; or the verdict, recomputed on `input.bootstrap` resamples (with replacement,
///   stream `verdict-bootstrap`/b of the analysis seed, collected in order then counted),
///   differs from the full-sample one in more than `rules.max_flip_share` of them; the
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
    regimes: &[(String, f64)],
    extremes_ratio: f64,
    input: &DecideInput,
    count_modes: &ModeCounter,
) -> Verdict {
    let n = input.response.len();
    let no = |r: RuleOutcome| Verdict {
        verdict: NO_VERDICT.into(),
        reasons: vec![r],
    };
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
        return no(rule(
            "samples",
            0.0,
            1.0,
            false,
            if total == 0 {
                "no sample was run, so there is nothing to judge".into()
            } else {
                format!(
                    "every one of the {total} samples failed to simulate, so there is nothing to judge; the failed samples and their errors are in samples.csv{err}"
                )
            },
        ));
    }
    if input.regimes.is_none() {
        // an analytic test function: no motion, no wear test to judge
        return no(rule(
            "model",
            0.0,
            1.0,
            false,
            "the model is an analytic test function, not a wear test: its samples have no type of motion, so no verdict on a test is given; its results are the distribution of y and the sensitivity indices".into(),
        ));
    }
    if let Some(r) = input.regimes
        && !r.is_empty()
        && r.iter().all(|g| g == "no_contact")
    {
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
        return no(rule(
            "contact",
            0.0,
            0.0,
            false,
            format!(
                "the tube never touches the support in any of the {n} samples: the gap{gap} is larger than any displacement of the tube (is the gap in metres?)"
            ),
        ));
    }
    if input.response.iter().all(|w| *w == 0.0) {
        return no(rule(
            "wbar_zero",
            0.0,
            0.0,
            false,
            format!("W̄ is 0 in every one of the {n} samples: there is no wear work to judge"),
        ));
    }
    let mut v = verdict(rules, modes, regimes, extremes_ratio);
    let mut unconfirmed = false;
    if modes > rules.max_modes {
        let decisive = v.reasons.iter().all(|r| r.pass || r.rule == "modes");
        let r = peaks_outcome(modes, n, input, decisive);
        unconfirmed = decisive && !r.pass;
        v.reasons.push(r);
    }
    if n < rules.min_samples {
        v.reasons.insert(
            0,
            rule(
                "min_samples",
                n as f64,
                rules.min_samples as f64,
                false,
                format!(
                    "only {n} successful sample{}, fewer than the {} the verdict needs (analysis.verdict.min_samples): run at least {} samples to settle it",
                    if n == 1 { "" } else { "s" },
                    rules.min_samples,
                    rules.min_samples + input.failed
                ),
            ),
        );
        v.verdict = INCONCLUSIVE.into();
        return v;
    }
    if unconfirmed {
        let r = v
            .reasons
            .pop()
            .unwrap_or_else(|| unreachable!("pushed above"));
        v.reasons.insert(0, r);
        v.verdict = INCONCLUSIVE.into();
        return v;
    }
    if input.bootstrap == 0 {
        return v;
    }
    let full_suitable = v.verdict == SUITABLE;
    // each sample's regime as a small number, so that a resample counts its regimes in
    // an array, not a map of names (the same counts)
    let regime_ids = input.regimes.map(regime_ids);
    // the response's value groups, once: a resample's sorted values by counting
    let groups = super::resample::Groups::new(input.response);
    use rayon::prelude::*;
    // each resample on its own stream, on the thread pool, collected in order
    let words: Vec<bool> = (0..input.bootstrap as u64)
        .into_par_iter()
        .map(|b| {
            let mut rng = crate::rng::stream(input.seed, "verdict-bootstrap", b);
            let pick: Vec<usize> = (0..n)
                .map(|_| ((crate::rng::open01(&mut rng) * n as f64) as usize).min(n - 1))
                .collect();
            !resample_unsuitable(
                rules,
                input,
                regime_ids.as_ref(),
                groups.as_ref(),
                &pick,
                count_modes,
            )
        })
        .collect();
    let flips = words.iter().filter(|s| **s != full_suitable).count();
    let share = flips as f64 / words.len() as f64;
    let other = if full_suitable {
        "say unsuitable"
    } else {
        "are not unsuitable by the same rules"
    };
    if share > rules.max_flip_share {
        v.reasons.insert(
            0,
            rule(
                "stability",
                share,
                rules.max_flip_share,
                false,
                format!(
                    "the verdict is not stable: the {n} samples say {}, but {:.0} % of {} bootstrap resamples of them {other} (more than {:.0} %); at least {} samples ({SETTLE_FACTOR} × {n}, which halves the sampling noise) should settle it",
                    v.verdict,
                    100.0 * share,
                    words.len(),
                    100.0 * rules.max_flip_share,
                    SETTLE_FACTOR * n
                ),
            ),
        );
        v.verdict = INCONCLUSIVE.into();
    } else {
        v.reasons.push(rule(
            "stability",
            share,
            rules.max_flip_share,
            true,
            format!(
                "the verdict holds in {:.0} % of {} bootstrap resamples",
                100.0 * (1.0 - share),
                words.len()
            ),
        ));
    }
    v
}

/// The verdict of a bootstrap resample by the rules [`decide`] applies, without the
/// stability check of its own (a bootstrap inside the bootstrap): [`NO_VERDICT`] when every
/// resampled regime is `no_contact` or every W̄ is 0; [`INCONCLUSIVE`] with fewer than
/// `rules.min_samples` values, or when more peaks than allowed are the only rule that
/// fails and neither the resample's dip test (`dip_p`, against the null of resampled
/// uniform samples) nor its bimodality coefficient confirms them; otherwise
/// [`UNSUITABLE`] when max/min, the dominant regime's share or the (confirmed) peaks fail,
/// [`SUITABLE`] when they pass. `y`: the resampled W̄; `regimes`: their regimes (None: a
/// model without regimes, which has no verdict); `modes`: the resample's peak count (a
/// KDE with the full sample's bandwidth, [`super::resample_modes`]); `dip_p` is called only
/// when the peaks decide.
pub fn resample_verdict(
    rules: &VerdictRules,
    y: &[f64],
    regimes: Option<&[&str]>,
    modes: usize,
    dip_p: &dyn Fn(&[f64]) -> f64,
) -> &'static str {
    let Some(r) = regimes else {
        return NO_VERDICT;
    };
    if y.is_empty()
        || (!r.is_empty() && r.iter().all(|g| *g == "no_contact"))
        || y.iter().all(|w| *w == 0.0)
    {
        return NO_VERDICT;
    }
    if y.len() < rules.min_samples {
        return INCONCLUSIVE;
    }
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for w in y.iter().filter(|w| w.is_finite()) {
        lo = lo.min(*w);
        hi = hi.max(*w);
    }
    let ratio = if lo > 0.0 { hi / lo } else { f64::INFINITY };
    if ratio.is_nan() || ratio > rules.max_extremes_ratio {
        return UNSUITABLE;
    }
    let mut counts: std::collections::BTreeMap<&str, usize> = Default::default();
    for g in r {
        *counts.entry(g).or_default() += 1;
    }
    let dom = counts.values().copied().max().unwrap_or(0) as f64 / r.len().max(1) as f64;
    if dom < rules.min_dominant_regime {
        return UNSUITABLE;
    }
    if modes > rules.max_modes {
        return if peaks_confirmed(dip_p(y), super::modes::bimodality_coefficient(y)) {
            UNSUITABLE
        } else {
            INCONCLUSIVE
        };
    }
    SUITABLE
}

/// Each regime name of `r` as its rank among the distinct names, and their number.
fn regime_ids(r: &[String]) -> (Vec<usize>, usize) {
    let mut names: Vec<&str> = r.iter().map(String::as_str).collect();
    names.sort_unstable();
    names.dedup();
    let ids = r
        .iter()
        .map(|g| names.binary_search(&g.as_str()).unwrap_or(0))
        .collect();
    (ids, names.len())
}

/// Whether the cheap rules call the resample `pick` (positions in the sample) unsuitable
/// (more peaks than allowed count only when the dip test or the bimodality coefficient
/// of the resample confirms them).
fn resample_unsuitable(
    rules: &VerdictRules,
    input: &DecideInput,
    regime_ids: Option<&(Vec<usize>, usize)>,
    groups: Option<&super::resample::Groups>,
    pick: &[usize],
    count_modes: &ModeCounter,
) -> bool {
    let y: Vec<f64> = pick.iter().map(|&i| input.response[i]).collect();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for w in y.iter().filter(|w| w.is_finite()) {
        lo = lo.min(*w);
        hi = hi.max(*w);
    }
    let ratio = if lo > 0.0 { hi / lo } else { f64::INFINITY };
    if ratio.is_nan() || ratio > rules.max_extremes_ratio {
        return true;
    }
    if let Some((ids, kinds)) = regime_ids {
        let mut counts = vec![0usize; *kinds];
        for &i in pick {
            counts[ids[i]] += 1;
        }
        let dom = counts.iter().copied().max().unwrap_or(0) as f64 / pick.len() as f64;
        if dom < rules.min_dominant_regime {
            return true;
        }
    }
    // the peak count and the dip sort the values (neither depends on their order): given
    // them sorted by counting, they sort nothing; the bimodality coefficient's sums take
    // the resample in draw order, as before
    let sorted = groups.map(|g| {
        let (mut counts, mut out) = (Vec::new(), Vec::new());
        g.sorted(pick, &mut counts, &mut out);
        out
    });
    let ordered = sorted.as_deref().unwrap_or(&y);
    count_modes(ordered) > rules.max_modes
        && peaks_confirmed(
            (input.resample_dip_p)(ordered),
            super::modes::bimodality_coefficient(&y),
        )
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

#[cfg(test)]
mod decide_tests {
    use super::super::{modes, pdf};
    use super::*;

    /// n points of a two-group sample (deterministic normal quantiles): a share `w` of
    /// them around 100 + `d`, the rest around 100, each with sd 5.
    fn two_groups(n: usize, d: f64, w: f64) -> Vec<f64> {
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

    fn run(y: &[f64], bootstrap: usize) -> Verdict {
        run_with(
            y,
            bootstrap,
            4.0,
            &vec!["impact_sliding".to_string(); y.len()],
        )
    }

    /// `decide` as `analyse` calls it: a KDE of fixed bandwidth `h`, the dip test's null
    /// simulated once (200 simulations), the regimes' shares from `regimes`.
    fn run_with(y: &[f64], bootstrap: usize, h: f64, regimes: &[String]) -> Verdict {
        let method = format!("fixed {h}");
        run_method(y, bootstrap, h, regimes, &method)
    }

    fn run_method(
        y: &[f64],
        bootstrap: usize,
        h: f64,
        regimes: &[String],
        method: &str,
    ) -> Verdict {
        let count =
            |r: &[f64]| modes::kde_modes(&pdf::kde(r, pdf::Bandwidth::Fixed(h), 512), 0.05).count;
        let mut shares: std::collections::BTreeMap<String, f64> = Default::default();
        for r in regimes {
            *shares.entry(r.clone()).or_default() += 1.0;
        }
        let shares: Vec<(String, f64)> = shares
            .into_iter()
            .map(|(k, c)| (k, c / regimes.len() as f64))
            .collect();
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
                gap_range: None,
                bootstrap,
                seed: 7,
                dip_p_value: dip_p(y),
                bimodality_coefficient: modes::bimodality_coefficient(y),
                bandwidth_method: method,
                resample_dip_p: &rdip_p,
            },
            &count,
        )
    }

    fn no_nan_inf(v: &Verdict) {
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
        assert_eq!(v.verdict, SUITABLE, "{v:?}");
        let s = v.reasons.iter().find(|r| r.rule == "stability").unwrap();
        assert!(s.pass && s.value <= 0.1, "{s:?}");
        no_nan_inf(&v);
    }

    #[test]
    fn a_borderline_bimodal_sample_is_inconclusive_with_its_flip_share() {
        let y = two_groups(60, BORDER, 0.3);
        let v = run(&y, 200);
        let s = v.reasons.iter().find(|r| r.rule == "stability").unwrap();
        assert_eq!(v.verdict, INCONCLUSIVE, "{v:?}");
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
    fn normal(n: usize, seed: u64) -> Vec<f64> {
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

    fn sliding(n: usize) -> Vec<String> {
        vec!["impact_sliding".to_string(); n]
    }

    fn reason<'v>(v: &'v Verdict, rule: &str) -> &'v RuleOutcome {
        v.reasons
            .iter()
            .find(|r| r.rule == rule)
            .unwrap_or_else(|| panic!("no `{rule}` in {v:?}"))
    }

    #[test]
    fn unconfirmed_peaks_of_an_overfitted_kde_are_inconclusive_in_words() {
        // one normal, a bandwidth far too small for 40 values: a KDE with many peaks
        let y = normal(40, 3);
        let v = run_with(&y, 200, 0.3, &sliding(40));
        let m = reason(&v, "modes");
        assert!(!m.pass && m.value >= 3.0, "{m:?}");
        assert_eq!(v.verdict, INCONCLUSIVE, "{v:?}");
        let r = &v.reasons[0];
        assert_eq!(r.rule, "peaks_unconfirmed");
        assert!(!r.pass && r.value >= PEAKS_DIP_ALPHA, "{r:?}");
        let k = m.value as usize;
        let bc = modes::bimodality_coefficient(&y);
        assert!(bc < PEAKS_BC_BIMODAL, "{bc}");
        assert!(
            r.text.starts_with(&format!(
                "the pdf estimate has {k} peaks, but neither Hartigan's dip test (p = {:.2}) nor the bimodality coefficient ({bc:.2}, below 0.555) finds more than one: about 160 samples (4 × 40) would settle it",
                r.value
            )),
            "{}",
            r.text
        );
        // no bootstrap: the verdict is not a definite one to test
        assert!(v.reasons.iter().all(|r| r.rule != "stability"), "{v:?}");
        // the same sample with a sensible bandwidth: one peak, suitable
        assert_eq!(run_with(&y, 200, 3.0, &sliding(40)).verdict, SUITABLE);
        // deterministic
        assert_eq!(v, run_with(&y, 200, 0.3, &sliding(40)));
        no_nan_inf(&v);
    }

    #[test]
    fn a_bandwidth_fallback_is_said_in_the_reason() {
        let y = normal(40, 3);
        let v = run_method(
            &y,
            0,
            0.3,
            &sliding(40),
            "silverman (isj found no root), reflected at 0",
        );
        assert_eq!(v.verdict, INCONCLUSIVE);
        assert!(
            v.reasons[0].text.starts_with(
                "the pdf estimate (its bandwidth from Silverman's rule, a fallback: isj found no root) has "
            ),
            "{}",
            v.reasons[0].text
        );
        assert_eq!(bandwidth_fallback("isj, reflected at 0"), None);
        assert_eq!(bandwidth_fallback("silverman"), None);
    }

    #[test]
    fn clearly_bimodal_peaks_are_confirmed_and_unsuitable() {
        let y = two_groups(200, 40.0, 0.5);
        let v = run(&y, 200);
        assert_eq!(v.verdict, UNSUITABLE, "{v:?}");
        let r = reason(&v, "peaks_unconfirmed");
        assert!(r.pass && r.value < PEAKS_DIP_ALPHA, "{r:?}");
        assert!(
            r.text
                .starts_with("the peaks are confirmed: Hartigan's dip test rejects"),
            "{}",
            r.text
        );
        let s = reason(&v, "stability");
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
        assert_eq!(v.verdict, UNSUITABLE, "{v:?}");
        assert!(!reason(&v, "dominant_regime").pass);
        let r = reason(&v, "peaks_unconfirmed");
        assert!(!r.pass, "{r:?}");
        assert!(
            r.text.ends_with("; the verdict rests on the other rules"),
            "{}",
            r.text
        );
        no_nan_inf(&v);
    }

    #[test]
    fn a_resample_with_unconfirmed_peaks_is_not_unsuitable() {
        let rules = VerdictRules::default();
        let many = |_: &[f64]| 5;
        let y = normal(100, 4);
        let b = two_groups(100, 40.0, 0.5);
        let regimes = sliding(100);
        let null = modes::DipNull::new(100, 200, 1);
        let dip_p = |r: &[f64]| null.p_value(modes::dip(r));
        let pick: Vec<usize> = (0..100).collect();
        for (data, unsuitable) in [(&y, false), (&b, true)] {
            let input = DecideInput {
                response: data,
                regimes: Some(&regimes),
                failed: 0,
                first_error: None,
                gap_range: None,
                bootstrap: 0,
                seed: 0,
                dip_p_value: 1.0,
                bimodality_coefficient: 0.0,
                bandwidth_method: "isj",
                resample_dip_p: &dip_p,
            };
            // sorted by counting or not, the same answer
            let groups = crate::analysis::resample::Groups::new(data);
            assert!(groups.is_some());
            for g in [None, groups.as_ref()] {
                assert_eq!(
                    resample_unsuitable(
                        &rules,
                        &input,
                        Some(&regime_ids(&regimes)),
                        g,
                        &pick,
                        &many
                    ),
                    unsuitable
                );
            }
        }
    }

    #[test]
    fn too_few_samples_is_inconclusive() {
        let y = two_groups(4, 0.0, 0.5);
        let v = run(&y, 100);
        assert_eq!(v.verdict, INCONCLUSIVE);
        assert_eq!(v.reasons[0].rule, "min_samples");
        assert!(
            v.reasons[0]
                .text
                .contains("only 4 successful samples, fewer than the 30"),
            "{}",
            v.reasons[0].text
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
            gap_range: None,
            bootstrap: 10,
            seed: 0,
            dip_p_value: 1.0,
            bimodality_coefficient: 0.0,
            bandwidth_method: "isj",
            resample_dip_p: &dip_p,
        };
        let v = decide(&rules, 0, &[], f64::NAN, &base, &count);
        assert_eq!(v.verdict, NO_VERDICT);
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
            &[("no_contact".into(), 1.0)],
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
        assert_eq!(v.verdict, NO_VERDICT);
        assert!(
            v.reasons[0].text.contains("never touches the support"),
            "{}",
            v.reasons[0].text
        );
        let stuck = vec!["sticking".to_string(); 5];
        let v = decide(
            &rules,
            1,
            &[("sticking".into(), 1.0)],
            f64::INFINITY,
            &DecideInput {
                response: &zeros,
                regimes: Some(&stuck),
                failed: 0,
                ..base
            },
            &count,
        );
        assert_eq!(v.verdict, NO_VERDICT);
        assert_eq!(v.reasons[0].rule, "wbar_zero");
        // an analytic model (no regimes): no verdict on a wear test, whatever its values
        let v = decide(
            &rules,
            1,
            &[],
            f64::INFINITY,
            &DecideInput {
                response: &zeros,
                regimes: None,
                failed: 0,
                ..base
            },
            &count,
        );
        assert_eq!(v.verdict, NO_VERDICT);
        assert_eq!(v.reasons[0].rule, "model");
        assert!(v.reasons[0].text.contains("analytic test function"));
        for v in [
            verdict(&rules, 1, &[], f64::INFINITY),
            verdict(&rules, 1, &[], f64::NAN),
        ] {
            no_nan_inf(&v);
        }
    }
}
