//! The scorecard: each expectation of a study ([`Expectation`], the `expect:` block)
//! measured on the analysed cases of a run, with its band and outcome.

mod measure;
mod resample;
mod spec;

pub use spec::{Band, Expectation, Measure, Statistic};

/// Bootstrap resamples of a case's samples behind each row's pass probability. With 200,
/// a probability near the 0.9 threshold has a standard error of √(0.9 · 0.1 / 200) ≈ 0.021
/// from the resampling alone, and the probabilities are multiples of 0.005.
pub const RESAMPLES: usize = 200;
/// A row is reproduced only when it passes in at least this share of the resamples.
pub const CONFIDENT_PASS: f64 = 0.9;
/// A row is confidently not reproduced when it passes in fewer than this share of the
/// resamples; between the two it is fragile.
pub const CONFIDENT_FAIL: f64 = 0.1;

use super::stats::mean;
use super::{AnalysisSettings, CaseAnalysis, Samples};
use measure::{
    Measured, band_distance, converged_bands, measure, regime_median, representative_ratio,
    statistic,
};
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
    /// Inside the band, and in at least [`CONFIDENT_PASS`] of the resamples.
    Pass,
    /// Outside the band, and in fewer than [`CONFIDENT_FAIL`] of the resamples inside it: a
    /// regression (or a result never reproduced and not declared so).
    Fail,
    /// Neither confidently reproduced nor confidently not: the row passes in between
    /// [`CONFIDENT_FAIL`] and [`CONFIDENT_PASS`] of the resamples (or its value and its
    /// resamples disagree). Counted apart; it does not fail `wearwork regress`.
    Fragile,
    /// Outside the band, and declared not reproduced (`known_failure`).
    KnownFailure,
    /// Declared not reproduced, but inside the band in at least [`CONFIDENT_PASS`] of the
    /// resamples: the declaration is out of date.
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
            Status::Fragile => "fragile",
            Status::KnownFailure => "not reproduced (known)",
            Status::UnexpectedPass => "reproduced, but marked known failure",
            Status::NotEvaluated => "not evaluated",
        }
    }
    /// Does this outcome let `wearwork regress` pass? (A fragile row does: only a
    /// confident outcome fails the gate.)
    pub fn gate_ok(self) -> bool {
        matches!(self, Status::Pass | Status::KnownFailure | Status::Fragile)
    }
}

/// The outcome of a row from its measured value (`inside` the band or not), its pass
/// probability under resampling (None: the row is not resampled, and its value decides
/// alone) and whether it is a declared known failure: reproduced only when inside with
/// p ≥ [`CONFIDENT_PASS`]; not reproduced only when outside with p < [`CONFIDENT_FAIL`];
/// fragile otherwise (including a value and resamples that disagree). A known failure is
/// an unexpected pass when it would be reproduced, a known failure otherwise.
pub fn status_of(inside: bool, p: Option<f64>, known: bool) -> Status {
    status_of_runs(inside, !inside, p, known)
}

/// [`status_of`] over several runs: `all_inside` / `all_outside` say whether every run's
/// value is inside / outside the band (neither: the runs disagree).
fn status_of_runs(all_inside: bool, all_outside: bool, p: Option<f64>, known: bool) -> Status {
    let pass = all_inside && p.is_none_or(|p| p >= CONFIDENT_PASS);
    let fail = all_outside && p.is_none_or(|p| p < CONFIDENT_FAIL);
    match (known, pass, fail) {
        (true, true, _) => Status::UnexpectedPass,
        (true, false, _) => Status::KnownFailure,
        (false, true, _) => Status::Pass,
        (false, false, true) => Status::Fail,
        (false, false, false) => Status::Fragile,
    }
}

/// A pass probability in words: "passes in 87 % of 200 resamples", "in all 200", "in none
/// of 200".
pub fn confidence_words(p: f64, resamples: usize) -> String {
    if p >= 1.0 {
        format!("passes in all {resamples} resamples")
    } else if p <= 0.0 {
        format!("passes in none of {resamples} resamples")
    } else {
        format!("passes in {} % of {resamples} resamples", percent(p))
    }
}

/// 100 p with one decimal only where it has one (87, 89.5), never rounded across a
/// threshold.
fn percent(p: f64) -> String {
    let t = (1000.0 * p).round() / 10.0;
    if t.fract() == 0.0 {
        format!("{t:.0}")
    } else {
        format!("{t:.1}")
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
    /// Whether the measured value is inside the band (of every run, for a combined card).
    #[serde(default)]
    pub inside: bool,
    /// Share of the bootstrap resamples of the case's samples in which the row passes
    /// (None: not resampled, [`Outcome::confidence`] says why); for a combined card the
    /// mean over the runs.
    #[serde(default)]
    pub pass_probability: Option<f64>,
    /// The pass probability in words ("passes in 87 % of 200 resamples"), or why the row has
    /// none.
    #[serde(default)]
    pub confidence: String,
    /// A combined card's ([`combine_seeds`]) pass probability of each run, in the runs'
    /// order; empty for one run.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub per_seed: Vec<Option<f64>>,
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
    /// How many outcomes are [`Status::Fragile`].
    #[serde(default)]
    pub fragile: usize,
    /// How many outcomes are [`Status::KnownFailure`].
    pub known_failures: usize,
    /// How many outcomes are [`Status::UnexpectedPass`].
    pub unexpected_passes: usize,
    /// How many outcomes are [`Status::NotEvaluated`].
    pub not_evaluated: usize,
    /// True when no outcome is confidently lost: every one is reproduced, fragile or a
    /// declared known failure.
    pub gate: bool,
    /// Bootstrap resamples per case behind the pass probabilities ([`RESAMPLES`]).
    #[serde(default)]
    pub resamples: usize,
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
            (self.fragile, "fragile"),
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

/// Measure every expectation on the cases of a run, each with its pass probability over
/// [`RESAMPLES`] bootstrap resamples of its case's samples ([`resample`]).
pub fn evaluate(expect: &[Expectation], cases: &[CaseData]) -> Scorecard {
    evaluate_with(expect, cases, RESAMPLES)
}

/// [`evaluate`] with `resamples` bootstrap resamples per case (0: no pass probability).
pub fn evaluate_with(expect: &[Expectation], cases: &[CaseData], resamples: usize) -> Scorecard {
    let measured: Vec<Measured> = expect
        .iter()
        .map(|e| match cases.iter().find(|c| c.name == e.case) {
            Some(c) => measure(e, c),
            None => Err((
                Status::NotEvaluated,
                format!("case {:?} is not in this run", e.case),
            )),
        })
        .collect();
    // the pass probabilities, one case at a time (its resamples shared by its rows)
    let mut probability: Vec<Option<Result<f64, String>>> = vec![None; expect.len()];
    for c in cases {
        let rows: Vec<usize> = (0..expect.len())
            .filter(|&i| expect[i].case == c.name && measured[i].is_ok())
            .collect();
        if rows.is_empty() || resamples == 0 {
            continue;
        }
        let es: Vec<&Expectation> = rows.iter().map(|&i| &expect[i]).collect();
        for (i, p) in rows.iter().zip(resample::probabilities(&es, c, resamples)) {
            probability[*i] = Some(p);
        }
    }
    let mut sc = Scorecard {
        resamples,
        ..Default::default()
    };
    for ((e, m), p) in expect.iter().zip(measured).zip(probability) {
        let (value, reproduced, detail, inside, status, p, confidence) = match m {
            Ok((value, shown, detail)) => {
                let inside = match (&e.measure, &e.band.equals) {
                    (Measure::Verdict, Some(want)) => &shown == want,
                    _ => value.is_some_and(|v| e.band.contains(v)),
                };
                let (p, confidence) = match p {
                    Some(Ok(p)) => (Some(p), confidence_words(p, resamples)),
                    Some(Err(why)) => (None, format!("no pass probability: {why}")),
                    None => (None, "no pass probability: no resamples".into()),
                };
                let status = status_of(inside, p, e.known_failure.is_some());
                (value, shown, detail, inside, status, p, confidence)
            }
            Err((status, detail)) => (
                None,
                "—".into(),
                detail,
                false,
                status,
                None,
                "not measured, so not resampled".into(),
            ),
        };
        sc.outcomes.push(Outcome {
            id: e.id.clone(),
            case: e.case.clone(),
            published: e.published.clone(),
            source: e.source.clone(),
            measure: match cases.iter().find(|c| c.name == e.case) {
                // an analytic model's response is y, not W̄
                Some(c) if c.samples.regimes.is_none() => e.measure.text().replace("W̄", "y"),
                _ => e.measure.text(),
            },
            band: e.band.text(),
            value,
            reproduced,
            status,
            detail,
            known_failure: e.known_failure.clone(),
            inside,
            pass_probability: p,
            confidence,
            per_seed: Vec::new(),
        });
    }
    tally(&mut sc);
    sc
}

/// The counts and the gate of a scorecard from its outcomes.
fn tally(sc: &mut Scorecard) {
    let count = |s: Status| sc.outcomes.iter().filter(|o| o.status == s).count();
    sc.reproduced = count(Status::Pass);
    sc.failed = count(Status::Fail);
    sc.fragile = count(Status::Fragile);
    sc.known_failures = count(Status::KnownFailure);
    sc.unexpected_passes = count(Status::UnexpectedPass);
    sc.not_evaluated = count(Status::NotEvaluated);
    sc.gate = sc.outcomes.iter().all(|o| o.status.gate_ok());
}

/// One calibration point over several seeds: the scorecards of the same study run with
/// different seeds (same expectations, in the same order) combined into one. Each row's
/// pass probability is the mean of the runs' probabilities (every run resampled the same
/// number of times, so it is the share of all their resamples that pass), the runs' own
/// values kept in [`Outcome::per_seed`]; its value is the mean of the runs' values, its
/// shown value and detail those of each run ("run 1: …; run 2: …"). The status follows
/// [`status_of`] over the runs: reproduced only when every run's value is inside the band
/// and the mean probability is at least [`CONFIDENT_PASS`], not reproduced only when every
/// run's value is outside and the mean is below [`CONFIDENT_FAIL`], fragile otherwise; a
/// row not evaluated in some run is not evaluated, and a row without a probability in
/// some run has none (its values decide). Rows are those of the first card; one missing
/// from another card is not evaluated. No card: an empty scorecard.
pub fn combine_seeds(cards: &[Scorecard]) -> Scorecard {
    let Some(first) = cards.first() else {
        return Scorecard::default();
    };
    let mut sc = Scorecard {
        resamples: first.resamples,
        ..Default::default()
    };
    let runs = cards.len();
    for o in &first.outcomes {
        let rows: Vec<Option<&Outcome>> = cards
            .iter()
            .map(|c| c.outcomes.iter().find(|x| x.id == o.id))
            .collect();
        let per_seed: Vec<Option<f64>> = rows
            .iter()
            .map(|r| r.and_then(|r| r.pass_probability))
            .collect();
        let evaluated = rows
            .iter()
            .all(|r| r.is_some_and(|r| r.status != Status::NotEvaluated));
        let p = per_seed
            .iter()
            .copied()
            .collect::<Option<Vec<f64>>>()
            .map(|v| mean(&v));
        let values: Option<Vec<f64>> = rows.iter().map(|r| r.and_then(|r| r.value)).collect();
        let each = |f: &dyn Fn(&Outcome) -> String| {
            rows.iter()
                .map(|r| r.map_or_else(|| "—".to_string(), f))
                .collect::<Vec<_>>()
        };
        let all_inside = rows.iter().all(|r| r.is_some_and(|r| r.inside));
        let all_outside = rows.iter().all(|r| r.is_some_and(|r| !r.inside));
        let status = if evaluated {
            status_of_runs(all_inside, all_outside, p, o.known_failure.is_some())
        } else {
            Status::NotEvaluated
        };
        let confidence = match p {
            Some(p) => format!(
                "{} on average over {runs} runs ({})",
                confidence_words(p, sc.resamples),
                per_seed
                    .iter()
                    .map(|q| q.map_or("—".into(), |q| format!("{} %", percent(q))))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            None => format!(
                "no pass probability in every run: {}",
                each(&|r: &Outcome| r.confidence.clone()).join("; ")
            ),
        };
        sc.outcomes.push(Outcome {
            value: values.map(|v| mean(&v)),
            reproduced: each(&|r: &Outcome| r.reproduced.clone()).join(" / "),
            status,
            detail: each(&|r: &Outcome| r.detail.clone())
                .iter()
                .enumerate()
                .map(|(k, d)| format!("run {}: {d}", k + 1))
                .collect::<Vec<_>>()
                .join("; "),
            inside: all_inside,
            pass_probability: p,
            confidence,
            per_seed,
            ..o.clone()
        });
    }
    tally(&mut sc);
    sc
}

/// The scorecard as a text table (what `wearwork regress` prints): each row with its
/// outcome and the share of resamples in which it passes; below it, the rows that are not
/// plainly reproduced (fragile, not reproduced, known failures …) with their detail.
pub fn text_table(sc: &Scorecard) -> String {
    let rows: Vec<[String; 7]> = sc
        .outcomes
        .iter()
        .map(|o| {
            [
                o.id.clone(),
                o.case.clone(),
                o.published.clone(),
                o.reproduced.clone(),
                o.band.clone(),
                o.pass_probability
                    .map_or_else(|| "—".to_string(), |p| format!("{} %", percent(p))),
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
        "passes",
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
    let w: Vec<usize> = (0..head.len()).map(width).collect();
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
    out.push_str(&format!(
        "passes: the share of {} bootstrap resamples of the case's samples in which the row is inside its band (— : not resampled); reproduced needs ≥ {} %, not reproduced < {} %, fragile in between\n",
        sc.resamples,
        percent(CONFIDENT_PASS),
        percent(CONFIDENT_FAIL)
    ));
    for o in &sc.outcomes {
        if o.status != Status::Pass {
            out.push_str(&format!(
                "  {} ({}, {}): {}",
                o.id,
                o.status.label(),
                o.confidence,
                o.detail
            ));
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
    use crate::rng::stream;
    use rand_chacha::rand_core::Rng;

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
            motion: Vec::new(),
            runs_per_set: 0,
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
        // 60 % impact-sliding: a resample's share K/100 is at most 0.8 unless K > 80, which
        // Binomial(100, 0.6) all but never gives: confidently reproduced
        let mut pass = exp(Measure::DominantRegime, band(None, Some(0.8)));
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

    fn run_with(e: &[Expectation], s: &Samples, a: &CaseAnalysis, b: usize) -> Scorecard {
        let st = AnalysisSettings::default();
        evaluate_with(
            e,
            &[CaseData {
                name: "c",
                samples: s,
                analysis: a,
                settings: &st,
            }],
            b,
        )
    }

    /// Regimes: `k` rubbing samples then impact-sliding ones, n in all; W̄ increasing.
    fn regime_mix(n: usize, k: usize) -> (Samples, CaseAnalysis) {
        let y: Vec<f64> = (0..n).map(|i| 100.0 + i as f64 / n as f64).collect();
        let r: Vec<&str> = (0..n)
            .map(|i| if i < k { "rubbing" } else { "impact_sliding" })
            .collect();
        analysed(y, r, (0..n).map(|i| i as f64).collect())
    }

    /// P(K ≥ k) for K ~ Binomial(n, q), summed exactly in logs.
    fn binomial_tail(n: u64, q: f64, k: u64) -> f64 {
        let ln_fact = |m: u64| (1..=m).map(|i| (i as f64).ln()).sum::<f64>();
        (k..=n)
            .map(|j| {
                (ln_fact(n) - ln_fact(j) - ln_fact(n - j)
                    + j as f64 * q.ln()
                    + (n - j) as f64 * (1.0 - q).ln())
                .exp()
            })
            .sum()
    }

    /// The dominant regime's share of a resample is K/n with K ~ Binomial(n, 0.95) (each of
    /// the n draws is impact-sliding with probability 95/100), so "share ≥ 0.95" passes with
    /// probability P(K ≥ 95), computed exactly; the bootstrap estimate over B = 4000
    /// resamples must lie within 4 standard errors √(p(1 − p)/B) ≈ 0.031 of it.
    #[test]
    fn pass_probability_of_a_share_is_the_binomial_tail() {
        let (s, a) = regime_mix(100, 5);
        let e = [exp(Measure::DominantRegime, band(Some(0.95), None))];
        let b = 4000;
        let sc = run_with(&e, &s, &a, b);
        let o = &sc.outcomes[0];
        assert!(o.inside);
        let p = o.pass_probability.unwrap();
        let exact = binomial_tail(100, 0.95, 95);
        let se = (exact * (1.0 - exact) / b as f64).sqrt();
        assert!(
            (p - exact).abs() < 4.0 * se,
            "bootstrap {p} vs exact {exact} (se {se})"
        );
        assert!((0.55..0.7).contains(&exact), "{exact}");
        // inside the band, but passing in about 62 % of resamples: fragile, not reproduced
        assert_eq!(o.status, Status::Fragile);
        assert_eq!((sc.fragile, sc.reproduced), (1, 0));
        assert!(sc.gate, "a fragile row does not fail the gate");
        assert!(
            sc.summary_line().contains("1 fragile"),
            "{}",
            sc.summary_line()
        );
        assert_eq!(sc.resamples, b);
    }

    /// Exactly computable: every sample impact-sliding gives share 1 in every resample
    /// (p = 1); no sample rubbing gives a rubbing share of 0 in every resample (p = 0); one
    /// sample of 10 rubbing appears in a resample with probability 1 − 0.9¹⁰.
    #[test]
    fn pass_probabilities_that_are_exact() {
        let (s, a) = regime_mix(50, 0);
        let e = [
            exp(Measure::DominantRegime, band(Some(0.95), None)),
            exp(
                Measure::RegimeFraction("rubbing".into()),
                band(Some(0.05), None),
            ),
            exp(Measure::ExtremesRatio, band(None, Some(5.0))),
        ];
        let sc = run(&e, &s, &a);
        let o = &sc.outcomes;
        assert_eq!(o[0].pass_probability, Some(1.0));
        assert_eq!(o[0].status, Status::Pass);
        assert_eq!(o[0].confidence, "passes in all 200 resamples");
        assert_eq!(o[1].pass_probability, Some(0.0));
        assert_eq!(o[1].status, Status::Fail);
        assert_eq!(o[1].confidence, "passes in none of 200 resamples");
        // extremes: no probability, judged on the value
        assert_eq!(o[2].pass_probability, None);
        assert!(
            o[2].confidence.contains("never above"),
            "{}",
            o[2].confidence
        );
        assert_eq!(o[2].status, Status::Pass);
        let (s, a) = regime_mix(10, 1);
        let e = [exp(
            Measure::RegimeFraction("rubbing".into()),
            band(Some(0.1), None),
        )];
        let b = 4000;
        let p = run_with(&e, &s, &a, b).outcomes[0]
            .pass_probability
            .unwrap();
        let exact = 1.0 - 0.9f64.powi(10);
        let se = (exact * (1.0 - exact) / b as f64).sqrt();
        assert!((p - exact).abs() < 4.0 * se, "{p} vs {exact}");
    }

    #[test]
    fn status_thresholds() {
        use Status::*;
        let s = |inside, p, known| status_of(inside, p, known);
        assert_eq!(s(true, Some(0.9), false), Pass);
        assert_eq!(s(true, Some(0.895), false), Fragile);
        assert_eq!(s(false, Some(0.1), false), Fragile);
        assert_eq!(s(false, Some(0.095), false), Fail);
        assert_eq!(s(false, Some(0.0), false), Fail);
        // value and resamples disagree: fragile either way
        assert_eq!(s(true, Some(0.05), false), Fragile);
        assert_eq!(s(false, Some(0.95), false), Fragile);
        // no probability: the value decides
        assert_eq!(s(true, None, false), Pass);
        assert_eq!(s(false, None, false), Fail);
        // known failures: an unexpected pass only when confidently reproduced
        assert_eq!(s(true, Some(0.9), true), UnexpectedPass);
        assert_eq!(s(true, Some(0.5), true), KnownFailure);
        assert_eq!(s(false, Some(0.95), true), KnownFailure);
        assert_eq!(s(false, Some(0.0), true), KnownFailure);
        assert_eq!(s(true, None, true), UnexpectedPass);
        assert!(Fragile.gate_ok() && !Fail.gate_ok() && !UnexpectedPass.gate_ok());
        assert_eq!(
            confidence_words(0.875, 200),
            "passes in 87.5 % of 200 resamples"
        );
        assert_eq!(
            confidence_words(0.87, 200),
            "passes in 87 % of 200 resamples"
        );
    }

    /// The same scorecard, to the byte, with 1 and 3 threads (the resamples of every kind
    /// of row: peaks, verdict, representatives, ranks, converged).
    #[test]
    fn probabilities_are_identical_across_thread_counts() {
        let (s, a) = two_groups();
        let e = [
            exp(Measure::Modes, band(Some(2.0), None)),
            exp(Measure::ValleyRatio, band(None, Some(0.1))),
            exp(Measure::RepresentativeRegimes, band(Some(2.0), None)),
            exp(Measure::RepresentativeRatio, band(Some(7.0), Some(16.0))),
            exp(
                Measure::Verdict,
                Band {
                    equals: Some("unsuitable".into()),
                    ..Default::default()
                },
            ),
            exp(Measure::Spearman("mu".into()), band(None, Some(-0.5))),
            exp(Measure::Influence("mu".into()), band(Some(0.3), None)),
            exp(
                Measure::RegimeWbarRatio {
                    high: "rubbing".into(),
                    low: "impact_sliding".into(),
                },
                band(Some(7.0), Some(16.0)),
            ),
        ];
        let card = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| serde_json::to_string(&run(&e, &s, &a)).unwrap())
        };
        let one = card(1);
        assert_eq!(one, card(3));
        let sc: Scorecard = serde_json::from_str(&one).unwrap();
        assert!(
            sc.outcomes.iter().all(|o| o.pass_probability.is_some()),
            "{one}"
        );
        // two well separated groups: two peaks, both regimes among A, B, unsuitable, in
        // every resample
        for k in [0, 2, 4, 5] {
            assert_eq!(
                sc.outcomes[k].pass_probability,
                Some(1.0),
                "{:?}",
                sc.outcomes[k]
            );
        }
    }

    /// W̄(C) / W̄(A) on a unimodal sample: A and C are the samples nearest to the 5 % and
    /// 95 % quantiles, found here directly from the sorted values.
    #[test]
    fn representative_ratio_against_direct_quantiles() {
        use crate::sampling::distributions::norm_quantile;
        let n = 201;
        // a normal sample written by its quantiles, in a scrambled index order
        let mut y: Vec<f64> = (0..n)
            .map(|i| 150.0 + 12.0 * norm_quantile((i as f64 + 0.5) / n as f64))
            .collect();
        let perm: Vec<usize> = (0..n).map(|i| (i * 37) % n).collect();
        y = perm.iter().map(|&i| y[i]).collect();
        let (s, a) = analysed(
            y.clone(),
            vec!["impact_sliding"; n],
            (0..n).map(|i| i as f64).collect(),
        );
        assert_eq!(a.modes, 1);
        let mut sorted = y.clone();
        sorted.sort_by(f64::total_cmp);
        // type-7 quantiles: h = (n − 1) p = 10 and 190 exactly, so the order statistics
        let (qa, qc) = (sorted[10], sorted[190]);
        let e = [exp(
            Measure::RepresentativeRatio,
            band(Some(1.2), Some(2.0)),
        )];
        let o = &run(&e, &s, &a).outcomes[0];
        assert!((o.value.unwrap() - qc / qa).abs() < 1e-12, "{:?}", o);
        assert!(
            o.detail.starts_with("C ") && o.detail.contains("high W̄ (95 % quantile)"),
            "{}",
            o.detail
        );
        // two peaks: one representative per peak, the ratio is B / A
        let (s, a) = two_groups();
        assert_eq!(a.representatives.len(), 2);
        let o = &run(&e, &s, &a).outcomes[0];
        let want = a.representatives[1].wbar / a.representatives[0].wbar;
        assert!((o.value.unwrap() - want).abs() < 1e-12);
        assert!(
            o.detail.starts_with("B ") && o.detail.contains("/ A "),
            "{}",
            o.detail
        );
    }

    /// Combining seeds: the mean of the per-seed probabilities, each kept; statuses over
    /// the runs.
    #[test]
    fn combined_seeds() {
        let (s, a) = regime_mix(100, 5);
        let (s2, a2) = regime_mix(100, 0);
        let mut e = [
            exp(Measure::DominantRegime, band(Some(0.95), None)),
            exp(Measure::ExtremesRatio, band(None, Some(5.0))),
        ];
        e[1].id = "t2".into();
        let c1 = run(&e, &s, &a);
        let c2 = run(&e, &s2, &a2);
        let c = combine_seeds(&[c1.clone(), c2.clone()]);
        let (p1, p2) = (
            c1.outcomes[0].pass_probability.unwrap(),
            c2.outcomes[0].pass_probability.unwrap(),
        );
        assert_eq!(c.outcomes[0].per_seed, vec![Some(p1), Some(p2)]);
        assert_eq!(c.outcomes[0].pass_probability, Some((p1 + p2) / 2.0));
        assert_eq!(
            c.outcomes[0].status,
            status_of(true, Some((p1 + p2) / 2.0), false)
        );
        assert!(
            c.outcomes[0].confidence.contains("2 runs"),
            "{}",
            c.outcomes[0].confidence
        );
        assert_eq!(c.outcomes[1].pass_probability, None);
        assert_eq!(c.outcomes[1].status, Status::Pass);
        assert_eq!(c.outcomes.len(), 2);
        assert_eq!(
            combine_seeds(std::slice::from_ref(&c2)).outcomes[0].status,
            Status::Pass
        );
        assert_eq!(combine_seeds(&[]), Scorecard::default());
    }

    #[test]
    fn shown_numbers() {
        assert_eq!(show(2.0), "2");
        assert_eq!(show(-0.8612), "−0.861");
        assert_eq!(show(183.23), "183.2");
        assert_eq!(show(11.04), "11.04");
    }
}
