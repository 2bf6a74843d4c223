//! The scorecard: each expectation of a study ([`Expectation`], the `expect:` block)
//! measured on the analysed cases of a run, with its band and outcome.

mod spec;

pub use spec::{Band, Expectation, Measure, Statistic};

use super::pdf::quantile;
use super::{AnalysisSettings, CaseAnalysis, Samples};
use crate::rng::stream;
use rand_chacha::rand_core::Rng;
use serde::{Deserialize, Serialize};

/// One analysed case of a run, as the scorecard reads it.
pub struct CaseData<'a> {
    /// Case name.
    pub name: &'a str,
    /// The case's successful samples.
    pub samples: &'a Samples,
    /// The case's analysis.
    pub analysis: &'a CaseAnalysis,
    /// The analysis settings the case was analysed with.
    pub settings: &'a AnalysisSettings,
}

/// Outcome of one expectation on a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Inside the band.
    Pass,
    /// Outside the band: a regression (or a result never reproduced and not declared so).
    Fail,
    /// Outside the band, and declared not reproduced (`known_failure`).
    KnownFailure,
    /// Declared not reproduced, but inside the band: the declaration is out of date.
    UnexpectedPass,
    /// Could not be measured on this run (case not run, too few samples).
    NotEvaluated,
}

impl Status {
    /// The outcome in words, as the scorecard prints it ("reproduced", "NOT reproduced", …).
    pub fn label(self) -> &'static str {
        match self {
            Status::Pass => "reproduced",
            Status::Fail => "NOT reproduced",
            Status::KnownFailure => "not reproduced (known)",
            Status::UnexpectedPass => "reproduced, but marked known failure",
            Status::NotEvaluated => "not evaluated",
        }
    }
    /// Does this outcome let `wearwork regress` pass?
    pub fn gate_ok(self) -> bool {
        matches!(self, Status::Pass | Status::KnownFailure)
    }
}

/// One row of the scorecard.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    /// The expectation's `id`.
    pub id: String,
    /// The case it is measured on.
    pub case: String,
    /// The published result, in the source's words.
    pub published: String,
    /// Where in the source (section, figure).
    pub source: String,
    /// What was measured, in words.
    pub measure: String,
    /// The band, as text ("2.5 ≤ x ≤ 5").
    pub band: String,
    /// The reproduced value (None: a verdict, or not measurable).
    pub value: Option<f64>,
    /// The reproduced value as shown.
    pub reproduced: String,
    /// The outcome.
    pub status: Status,
    /// How the value was obtained, or why it could not be.
    pub detail: String,
    /// The declared reason the result is not reproduced (`known_failure`), if any.
    pub known_failure: Option<String>,
}

/// Every expectation's outcome, and whether the whole passes the regression gate.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Scorecard {
    /// One outcome per expectation, in the study's order.
    pub outcomes: Vec<Outcome>,
    /// How many outcomes are [`Status::Pass`].
    pub reproduced: usize,
    /// How many outcomes are [`Status::Fail`].
    pub failed: usize,
    /// How many outcomes are [`Status::KnownFailure`].
    pub known_failures: usize,
    /// How many outcomes are [`Status::UnexpectedPass`].
    pub unexpected_passes: usize,
    /// How many outcomes are [`Status::NotEvaluated`].
    pub not_evaluated: usize,
    /// True when every outcome is reproduced or a declared known failure.
    pub gate: bool,
}

impl Scorecard {
    /// One line: how many expectations were reproduced, and the counts of the other outcomes.
    pub fn summary_line(&self) -> String {
        let mut s = format!(
            "{} of {} expectations reproduced",
            self.reproduced,
            self.outcomes.len()
        );
        for (n, what) in [
            (self.known_failures, "known failures"),
            (self.failed, "FAILED"),
            (
                self.unexpected_passes,
                "marked known failure but reproduced",
            ),
            (self.not_evaluated, "not evaluated"),
        ] {
            if n > 0 {
                s.push_str(&format!(", {n} {what}"));
            }
        }
        s
    }
}

/// A number as the scorecard shows it (4 significant digits, integers as integers).
pub fn show(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    let a = x.abs();
    let s = if x.fract() == 0.0 && a < 1e6 || a >= 1000.0 {
        format!("{x:.0}")
    } else if a >= 100.0 {
        format!("{x:.1}")
    } else if a >= 10.0 {
        format!("{x:.2}")
    } else if a >= 0.001 {
        format!("{x:.3}")
    } else {
        format!("{x:.3e}")
    };
    s.replace('-', "−")
}

fn median_of(mut v: Vec<f64>) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    Some(quantile(&v, 0.5))
}

fn statistic(sorted: &[f64], s: Statistic) -> f64 {
    match s {
        Statistic::Mean => sorted.iter().sum::<f64>() / sorted.len() as f64,
        Statistic::Q05 => quantile(sorted, 0.05),
        Statistic::Q50 => quantile(sorted, 0.5),
        Statistic::Q95 => quantile(sorted, 0.95),
    }
}

/// The measured value of one expectation: Ok((value, shown, detail)) or Err((status,
/// detail)) when it cannot be measured.
type Measured = Result<(Option<f64>, String, String), (Status, String)>;

fn measure(e: &Expectation, c: &CaseData) -> Measured {
    let a = c.analysis;
    let s = c.samples;
    let num = |x: f64, detail: String| Ok((Some(x), show(x), detail));
    let sens = |v: &str| {
        a.sensitivity.iter().find(|x| x.variable == v).ok_or((
            Status::NotEvaluated,
            format!("no sensitivity for {v:?} in this run"),
        ))
    };
    let regime_fraction = |r: &str| a.regimes.get(r).copied().unwrap_or(0.0);
    match &e.measure {
        Measure::Modes => num(
            a.modes as f64,
            format!(
                "peaks at {}",
                a.peaks
                    .iter()
                    .map(|p| format!("{} mW", show(p.x)))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        ),
        Measure::ExtremesRatio => num(
            a.extremes_ratio,
            format!(
                "min {} mW, max {} mW",
                show(a.dispersion.min),
                show(a.dispersion.max)
            ),
        ),
        Measure::ValleyRatio => match a.valley_ratio {
            Some(v) => num(v, format!("between the peaks, {} peaks", a.modes)),
            None => num(1.0, "one peak: no valley".into()),
        },
        Measure::DominantRegime => {
            let (name, f) = a
                .regimes
                .iter()
                .max_by(|x, y| x.1.total_cmp(y.1))
                .map(|(n, f)| (n.clone(), *f))
                .unwrap_or_default();
            num(
                f,
                format!("{} is the most frequent", name.replace('_', "-")),
            )
        }
        Measure::RegimeFraction(r) => num(regime_fraction(r), String::new()),
        Measure::RegimesPresent(v) => {
            let parts: Vec<String> = v
                .iter()
                .map(|r| {
                    format!(
                        "{} {} %",
                        r.replace('_', "-"),
                        show(100.0 * regime_fraction(r))
                    )
                })
                .collect();
            let m = v
                .iter()
                .map(|r| regime_fraction(r))
                .fold(f64::INFINITY, f64::min);
            num(m, parts.join(", "))
        }
        Measure::RegimeWbarRatio { high, low } => {
            let Some(regimes) = &s.regimes else {
                return Err((Status::NotEvaluated, "no motion regimes in this run".into()));
            };
            let of = |r: &str| {
                median_of(
                    s.response
                        .iter()
                        .zip(regimes)
                        .filter(|(_, g)| *g == r)
                        .map(|(w, _)| *w)
                        .collect(),
                )
            };
            match (of(high), of(low)) {
                (Some(h), Some(l)) => num(
                    h / l,
                    format!(
                        "median W̄ {} {} mW, {} {} mW",
                        high.replace('_', "-"),
                        show(h),
                        low.replace('_', "-"),
                        show(l)
                    ),
                ),
                (h, l) => {
                    let missing: Vec<String> = [(high, h), (low, l)]
                        .iter()
                        .filter(|(_, m)| m.is_none())
                        .map(|(r, _)| r.replace('_', "-"))
                        .collect();
                    Ok((
                        None,
                        "—".into(),
                        format!("no sample is {}", missing.join(" or ")),
                    ))
                }
            }
        }
        Measure::RepresentativeRegimes => {
            let mut r: Vec<&str> = a
                .representatives
                .iter()
                .map(|x| x.regime.as_str())
                .collect();
            let detail = a
                .representatives
                .iter()
                .map(|x| format!("{}: {}", x.label, x.regime.replace('_', "-")))
                .collect::<Vec<_>>()
                .join(", ");
            r.sort();
            r.dedup();
            num(r.len() as f64, detail)
        }
        Measure::Verdict => Ok((
            None,
            a.verdict.clone(),
            a.reasons
                .iter()
                .map(|r| r.text.clone())
                .collect::<Vec<_>>()
                .join("; "),
        )),
        Measure::Spearman(v) => {
            let x = sens(v)?;
            num(
                x.spearman,
                format!(
                    "95 % CI [{}, {}]",
                    show(x.spearman_ci.0),
                    show(x.spearman_ci.1)
                ),
            )
        }
        Measure::AbsSpearman(v) => {
            let x = sens(v)?;
            num(x.spearman.abs(), format!("Spearman {}", show(x.spearman)))
        }
        Measure::Influence(v) => {
            let x = sens(v)?;
            let s1 = if x.s1.is_finite() { x.s1 } else { 0.0 };
            num(
                x.spearman.abs().max(s1),
                format!("Spearman {}, S1 {}", show(x.spearman), show(x.s1)),
            )
        }
        Measure::Converged {
            at,
            reference,
            statistics,
        } => {
            let y = &s.response;
            if y.len() < *reference {
                return Err((
                    Status::NotEvaluated,
                    format!(
                        "needs a run of at least {reference} samples, this one has {} (`wearwork regress` runs {reference})",
                        y.len()
                    ),
                ));
            }
            let mut all = y.clone();
            all.sort_by(f64::total_cmp);
            let mut pre = y[..*at].to_vec();
            pre.sort_by(f64::total_cmp);
            let n = all.len();
            let nb = c.settings.bootstrap.max(200);
            let mut boot: Vec<Vec<f64>> = vec![Vec::with_capacity(nb); statistics.len()];
            let mut rng = stream(c.settings.seed, "expect-converged", 0);
            let mut buf = Vec::with_capacity(n);
            for _ in 0..nb {
                buf.clear();
                for _ in 0..n {
                    buf.push(y[(rng.next_u64() % n as u64) as usize]);
                }
                buf.sort_by(f64::total_cmp);
                for (k, st) in statistics.iter().enumerate() {
                    boot[k].push(statistic(&buf, *st));
                }
            }
            let mut worst: f64 = 0.0;
            let mut parts = Vec::new();
            for (k, st) in statistics.iter().enumerate() {
                boot[k].sort_by(f64::total_cmp);
                let (lo, hi) = (quantile(&boot[k], 0.025), quantile(&boot[k], 0.975));
                let r = statistic(&all, *st);
                let v = statistic(&pre, *st);
                let d = if v >= r {
                    if hi > r {
                        (v - r) / (hi - r)
                    } else if v > r {
                        f64::INFINITY
                    } else {
                        0.0
                    }
                } else if r > lo {
                    (r - v) / (r - lo)
                } else {
                    f64::INFINITY
                };
                worst = worst.max(d);
                parts.push(format!(
                    "{} {} mW vs {} mW [{}, {}]",
                    st.name(),
                    show(v),
                    show(r),
                    show(lo),
                    show(hi)
                ));
            }
            num(
                worst,
                format!("first {at} vs all {n}: {}", parts.join("; ")),
            )
        }
    }
}

/// Measure every expectation on the cases of a run.
pub fn evaluate(expect: &[Expectation], cases: &[CaseData]) -> Scorecard {
    let mut sc = Scorecard::default();
    for e in expect {
        let m = match cases.iter().find(|c| c.name == e.case) {
            Some(c) => measure(e, c),
            None => Err((
                Status::NotEvaluated,
                format!("case {:?} is not in this run", e.case),
            )),
        };
        let (value, reproduced, detail, status) = match m {
            Ok((value, shown, detail)) => {
                let inside = match (&e.measure, &e.band.equals) {
                    (Measure::Verdict, Some(want)) => &shown == want,
                    _ => value.is_some_and(|v| e.band.contains(v)),
                };
                let status = match (inside, e.known_failure.is_some()) {
                    (true, false) => Status::Pass,
                    (true, true) => Status::UnexpectedPass,
                    (false, false) => Status::Fail,
                    (false, true) => Status::KnownFailure,
                };
                (value, shown, detail, status)
            }
            Err((status, detail)) => (None, "—".into(), detail, status),
        };
        match status {
            Status::Pass => sc.reproduced += 1,
            Status::Fail => sc.failed += 1,
            Status::KnownFailure => sc.known_failures += 1,
            Status::UnexpectedPass => sc.unexpected_passes += 1,
            Status::NotEvaluated => sc.not_evaluated += 1,
        }
        sc.outcomes.push(Outcome {
            id: e.id.clone(),
            case: e.case.clone(),
            published: e.published.clone(),
            source: e.source.clone(),
            measure: e.measure.text(),
            band: e.band.text(),
            value,
            reproduced,
            status,
            detail,
            known_failure: e.known_failure.clone(),
        });
    }
    sc.gate = sc.outcomes.iter().all(|o| o.status.gate_ok());
    sc
}

/// The scorecard as a text table (what `wearwork regress` prints).
pub fn text_table(sc: &Scorecard) -> String {
    let rows: Vec<[String; 6]> = sc
        .outcomes
        .iter()
        .map(|o| {
            [
                o.id.clone(),
                o.case.clone(),
                o.published.clone(),
                o.reproduced.clone(),
                o.band.clone(),
                o.status.label().to_string(),
            ]
        })
        .collect();
    let head = [
        "expectation",
        "case",
        "published",
        "reproduced",
        "band",
        "outcome",
    ];
    let width = |k: usize| {
        rows.iter()
            .map(|r| r[k].chars().count())
            .chain([head[k].chars().count()])
            .max()
            .unwrap_or(0)
            .min(if k == 2 { 48 } else { 40 })
    };
    let w: Vec<usize> = (0..6).map(width).collect();
    let cell = |s: &str, k: usize| {
        let n = s.chars().count();
        if n > w[k] {
            let t: String = s.chars().take(w[k] - 1).collect();
            format!("{t}…")
        } else {
            format!("{s}{}", " ".repeat(w[k] - n))
        }
    };
    let mut out = String::new();
    let line = |r: &[&str]| {
        r.iter()
            .enumerate()
            .map(|(k, s)| cell(s, k))
            .collect::<Vec<_>>()
            .join("  ")
            .trim_end()
            .to_string()
    };
    out.push_str(&line(&head));
    out.push('\n');
    for r in &rows {
        let v: Vec<&str> = r.iter().map(|s| s.as_str()).collect();
        out.push_str(&line(&v));
        out.push('\n');
    }
    for o in &sc.outcomes {
        if !o.status.gate_ok() || o.status == Status::KnownFailure {
            out.push_str(&format!("  {} ({}): {}", o.id, o.status.label(), o.detail));
            if let Some(k) = &o.known_failure {
                out.push_str(&format!("; known: {k}"));
            }
            out.push('\n');
        }
    }
    out.push_str(&sc.summary_line());
    out.push('\n');
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn analysed(y: Vec<f64>, regimes: Vec<&str>, x: Vec<f64>) -> (Samples, CaseAnalysis) {
        let n = y.len();
        let s = Samples {
            index: (0..n as u64).collect(),
            names: vec!["mu".into()],
            inputs: vec![x],
            e: None,
            response: y,
            regimes: Some(regimes.into_iter().map(String::from).collect()),
            failed: 0,
            first_error: None,
        };
        let a = super::super::analyse(&AnalysisSettings::default(), &s, None);
        (s, a)
    }

    fn exp(measure: Measure, band: Band) -> Expectation {
        Expectation {
            id: "t".into(),
            case: "c".into(),
            published: "p".into(),
            source: String::new(),
            measure,
            band,
            known_failure: None,
        }
    }

    fn band(min: Option<f64>, max: Option<f64>) -> Band {
        Band {
            min,
            max,
            equals: None,
        }
    }

    fn run(e: &[Expectation], s: &Samples, a: &CaseAnalysis) -> Scorecard {
        let st = AnalysisSettings::default();
        evaluate(
            e,
            &[CaseData {
                name: "c",
                samples: s,
                analysis: a,
                settings: &st,
            }],
        )
    }

    /// Two groups: 60 impact-sliding samples near 10 mW, 40 rubbing near 110 mW; W̄
    /// decreasing with x.
    fn two_groups() -> (Samples, CaseAnalysis) {
        let mut y = Vec::new();
        let mut r = Vec::new();
        let mut x = Vec::new();
        for i in 0..100 {
            let t = (i as f64 + 0.5) / 100.0;
            if i < 40 {
                y.push(105.0 + 10.0 * (1.0 - t / 0.4));
                r.push("rubbing");
            } else {
                y.push(8.0 + 4.0 * (1.0 - t));
                r.push("impact_sliding");
            }
            x.push(t);
        }
        analysed(y, r, x)
    }

    #[test]
    fn regime_ratio_and_presence_against_direct_computation() {
        let (s, a) = two_groups();
        // medians computed by hand: rubbing i = 0..40 → 105 + 10 (1 − t/0.4), median at
        // t = 0.2 → 110; impact-sliding i = 40..100 → 8 + 4 (1 − t), median t = 0.7 → 9.2
        let e = [
            exp(
                Measure::RegimeWbarRatio {
                    high: "rubbing".into(),
                    low: "impact_sliding".into(),
                },
                band(Some(7.0), Some(16.0)),
            ),
            exp(
                Measure::RegimesPresent(vec!["rubbing".into(), "impact_sliding".into()]),
                band(Some(0.05), None),
            ),
            exp(Measure::DominantRegime, band(Some(0.95), None)),
            exp(Measure::Modes, band(Some(2.0), None)),
            exp(Measure::Spearman("mu".into()), band(None, Some(-0.5))),
        ];
        let sc = run(&e, &s, &a);
        let o = &sc.outcomes;
        assert!(
            (o[0].value.unwrap() - 110.0 / 9.2).abs() < 1e-9,
            "{:?}",
            o[0]
        );
        assert_eq!(o[0].status, Status::Pass);
        assert!((o[1].value.unwrap() - 0.4).abs() < 1e-12);
        assert_eq!(o[1].status, Status::Pass);
        assert!((o[2].value.unwrap() - 0.6).abs() < 1e-12);
        assert_eq!(o[2].status, Status::Fail);
        assert_eq!(o[3].value, Some(2.0));
        assert_eq!(o[3].status, Status::Pass);
        assert!(o[4].value.unwrap() < -0.8);
        assert_eq!(o[4].status, Status::Pass);
        assert!(!sc.gate);
        assert_eq!((sc.reproduced, sc.failed), (4, 1));
    }

    #[test]
    fn absent_regime_fails_rather_than_passes() {
        let (s, a) = two_groups();
        let e = [exp(
            Measure::RegimeWbarRatio {
                high: "sticking".into(),
                low: "impact_sliding".into(),
            },
            band(Some(0.0), None),
        )];
        let sc = run(&e, &s, &a);
        assert_eq!(sc.outcomes[0].status, Status::Fail);
        assert!(sc.outcomes[0].detail.contains("sticking"));
    }

    #[test]
    fn known_failure_and_unexpected_pass() {
        let (s, a) = two_groups();
        let mut fail = exp(Measure::Modes, band(Some(1.0), Some(1.0)));
        fail.known_failure = Some("two peaks at best".into());
        let mut pass = exp(Measure::Modes, band(Some(2.0), Some(2.0)));
        pass.known_failure = Some("stale".into());
        let sc = run(std::slice::from_ref(&fail), &s, &a);
        assert_eq!(sc.outcomes[0].status, Status::KnownFailure);
        assert!(sc.gate, "a declared known failure does not fail the gate");
        let sc = run(&[fail, pass], &s, &a);
        assert_eq!(sc.outcomes[1].status, Status::UnexpectedPass);
        assert!(!sc.gate, "a known failure that passes must be noticed");
    }

    #[test]
    fn verdict_and_missing_case() {
        let (s, a) = two_groups();
        let mut v = exp(
            Measure::Verdict,
            Band {
                equals: Some("unsuitable".into()),
                ..Default::default()
            },
        );
        let sc = run(std::slice::from_ref(&v), &s, &a);
        assert_eq!(sc.outcomes[0].reproduced, "unsuitable");
        assert_eq!(sc.outcomes[0].status, Status::Pass);
        v.case = "other".into();
        let sc = run(&[v], &s, &a);
        assert_eq!(sc.outcomes[0].status, Status::NotEvaluated);
        assert!(!sc.gate);
    }

    /// The converged measure: a prefix of an i.i.d. sample lies inside the band; a prefix
    /// shifted away from the rest does not; too short a run is not evaluated.
    #[test]
    fn converged_prefix_against_reference_band() {
        let n = 1000;
        let mut rng = stream(7, "test", 0);
        let y: Vec<f64> = (0..n)
            .map(|_| 100.0 + 20.0 * ((rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64))
            .collect();
        let e = [exp(
            Measure::Converged {
                at: 400,
                reference: 1000,
                statistics: vec![Statistic::Mean, Statistic::Q50],
            },
            band(None, Some(1.0)),
        )];
        let r = vec!["impact_sliding"; n];
        let (s, a) = analysed(y.clone(), r.clone(), (0..n).map(|i| i as f64).collect());
        let sc = run(&e, &s, &a);
        let v = sc.outcomes[0].value.unwrap();
        // direct: |mean(400) − mean(1000)| against the bootstrap half-width ≈ 1.96 σ/√n
        let m4 = y[..400].iter().sum::<f64>() / 400.0;
        let m10 = y.iter().sum::<f64>() / 1000.0;
        let sd = (y.iter().map(|x| (x - m10).powi(2)).sum::<f64>() / 999.0).sqrt();
        let approx = (m4 - m10).abs() / (1.96 * sd / (1000f64).sqrt());
        assert!(v >= approx * 0.8, "worst {v} vs mean alone {approx}");
        let mut shifted = y.clone();
        for w in shifted[..400].iter_mut() {
            *w += 5.0;
        }
        let (s2, a2) = analysed(shifted, r.clone(), (0..n).map(|i| i as f64).collect());
        let sc2 = run(&e, &s2, &a2);
        assert_eq!(
            sc2.outcomes[0].status,
            Status::Fail,
            "{:?}",
            sc2.outcomes[0]
        );
        let (s3, a3) = analysed(
            y[..600].to_vec(),
            r[..600].to_vec(),
            (0..600).map(|i| i as f64).collect(),
        );
        let sc3 = run(&e, &s3, &a3);
        assert_eq!(sc3.outcomes[0].status, Status::NotEvaluated);
    }

    #[test]
    fn shown_numbers() {
        assert_eq!(show(2.0), "2");
        assert_eq!(show(-0.8612), "−0.861");
        assert_eq!(show(183.23), "183.2");
        assert_eq!(show(11.04), "11.04");
    }
}
