//! The gate of `wearwork compare` and what it found (compare.json): the tests of every
//! compared case form one family, each held at `level / tests` (Bonferroni: the chance
//! that any test of two runs of one model flags a change is at most `level`). Something
//! moved when a test is significant at that level, a case's verdict changed, or an
//! expectation's confident outcome changed (reproduced, not reproduced, known failure,
//! unexpected pass: the outcomes `regress` gates on; a change to or from "fragile" or
//! "not evaluated" is listed, not counted — one of the runs cannot tell). Peaks and
//! sensitivity ranking changes are listed, not counted (they follow the pdf, which the
//! tests judge, and rank orders of weak variables swap by chance).

use super::CaseComparison;
use crate::analysis::expect::{Scorecard, Status};
use crate::analysis::twosample::bonferroni;
use crate::analysis::words::{num as g, p_text, test_text};
use serde::Serialize;

/// Version of compare.json's layout.
pub const COMPARE_FORMAT: u32 = 1;

/// One of the two runs: where it is and what made it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunInfo {
    /// "A" (the reference, first argument) or "B".
    pub label: String,
    /// The run folder, as given.
    pub dir: String,
    /// The study's name.
    pub study: String,
    /// The program version that wrote it (None: no provenance.json).
    pub version: Option<String>,
    /// Its git commit (None: not recorded, a folder from before it was).
    pub git_commit: Option<String>,
    /// SHA-256 of the study file as given.
    pub study_sha256: String,
    /// SHA-256 of the study as run.
    pub study_as_run_sha256: String,
    /// When it ran (None: not recorded, e.g. a merged folder).
    pub date_utc: Option<String>,
    /// The `--set` overrides as typed.
    pub overrides: Vec<String>,
    /// Per case: "name: N samples, design, seed S".
    pub cases: Vec<String>,
}

/// One row of the table of what changed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Changed {
    /// The case ("" for the whole study).
    pub case: String,
    /// What changed ("verdict", "the distribution of W̄", …).
    pub what: String,
    /// In run A.
    pub a: String,
    /// In run B.
    pub b: String,
    /// The evidence: the test and its p-value against its level, or why it is not tested.
    pub evidence: String,
    /// Whether it counts as moved (sets the exit code 1): a significant test, a verdict or
    /// an expectation outcome that changed. Peaks and sensitivity ranking are reported
    /// without counting.
    pub counts: bool,
}

/// Everything `compare` found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// compare.json's layout ([`COMPARE_FORMAT`]).
    pub format: u32,
    /// Run A (the reference).
    pub a: RunInfo,
    /// Run B.
    pub b: RunInfo,
    /// The family-wise significance level (`--level`).
    pub level: f64,
    /// Tests in the family (every case's W̄ tests and regime tests).
    pub tests: usize,
    /// The level of each test: level / tests (Bonferroni).
    pub test_level: f64,
    /// The response's name and unit on the figure ("W̄ (mW)", or "y").
    pub response: String,
    /// The keys of the studies as run that differ (A → B).
    pub study_diff: Vec<KeyChange>,
    /// Every case present in both runs, in A's order.
    pub cases: Vec<CaseComparison>,
    /// Cases run only in A.
    pub only_in_a: Vec<String>,
    /// Cases run only in B.
    pub only_in_b: Vec<String>,
    /// What changed (significant tests, verdicts, expectations, peaks, rankings).
    pub changes: Vec<Changed>,
    /// True when something counts as moved (exit code 1).
    pub moved: bool,
}

/// How a key of two studies differs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ChangeKind {
    /// The key has a value in both studies, and they differ.
    Changed,
    /// The key has a value only in the new study.
    Added,
    /// The key has a value only in the old study.
    Removed,
}

/// One key of two studies that differs (`study::diff` finds them).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KeyChange {
    /// The dotted path (`friction.mu`, `cases[1].set.drive.m1`).
    pub path: String,
    /// How it differs.
    pub kind: ChangeKind,
    /// The old value, as compact JSON (None when added).
    pub old: Option<String>,
    /// The new value, as compact JSON (None when removed).
    pub new: Option<String>,
}

/// What the gate reads of two runs: each run's identity, every case of both compared
/// ([`super::compare_case`], in A's order), the cases of one run only, the keys of the
/// studies as run that differ, each run's scorecard, and whether the model is the rig (W̄
/// in mW) or an analytic one (y).
pub struct Compared<'a> {
    /// Run A (the reference).
    pub a: RunInfo,
    /// Run B.
    pub b: RunInfo,
    /// Every case present in both runs.
    pub cases: Vec<CaseComparison>,
    /// Cases run only in A.
    pub only_in_a: Vec<String>,
    /// Cases run only in B.
    pub only_in_b: Vec<String>,
    /// The keys of the studies as run that differ (A → B).
    pub study_diff: Vec<KeyChange>,
    /// A's and B's scorecards (studies with an `expect:` block).
    pub expectations: (Option<&'a Scorecard>, Option<&'a Scorecard>),
    /// The rig (W̄ in mW) rather than an analytic model (y).
    pub rig: bool,
}

/// The comparison of two runs at the family-wise `level`: what changed and whether
/// something moved.
pub fn gate(c: Compared, level: f64) -> Comparison {
    let tests: usize = c.cases.iter().map(|k| k.tests().len()).sum();
    let test_level = bonferroni(level, tests);
    let unit = if c.rig { " mW" } else { "" };
    let mut changes = Vec::new();
    for k in &c.cases {
        changes.extend(case_changes(k, test_level, unit));
    }
    changes.extend(expectation_changes(c.expectations.0, c.expectations.1));
    let moved = changes.iter().any(|x| x.counts);
    Comparison {
        format: COMPARE_FORMAT,
        a: c.a,
        b: c.b,
        level,
        tests,
        test_level,
        response: if c.rig { "W̄ (mW)".into() } else { "y".into() },
        study_diff: c.study_diff,
        cases: c.cases,
        only_in_a: c.only_in_a,
        only_in_b: c.only_in_b,
        changes,
        moved,
    }
}

/// The rows of "what changed" of one case.
fn case_changes(c: &CaseComparison, test_level: f64, unit: &str) -> Vec<Changed> {
    let mut v = Vec::new();
    let median = c.shifts.iter().find(|s| s.statistic == "q50");
    let row = |what: String, a: String, b: String, evidence: String, counts: bool| Changed {
        case: c.case.clone(),
        what,
        a,
        b,
        evidence,
        counts,
    };
    for (what, t) in c.tests() {
        if t.p_value >= test_level {
            continue;
        }
        let (a, b) = match c
            .regimes
            .iter()
            .find(|r| what.ends_with(&r.regime.replace('_', " ")))
        {
            Some(r) if what.starts_with("the share of") => (
                format!("{} %", g(100.0 * r.a)),
                format!("{} %", g(100.0 * r.b)),
            ),
            _ => match median {
                Some(m) => (
                    format!("median {}{unit}", g(m.a)),
                    format!("median {}{unit}", g(m.b)),
                ),
                None => ("–".into(), "–".into()),
            },
        };
        v.push(row(
            what,
            a,
            b,
            format!(
                "{}, below the test level {}",
                test_text(t),
                p_text(test_level)
            ),
            true,
        ));
    }
    if c.verdict.0 != c.verdict.1 {
        v.push(row(
            "verdict".into(),
            c.verdict.0.words().to_string(),
            c.verdict.1.words().to_string(),
            "each run's verdict rules on its own samples".into(),
            true,
        ));
    }
    if c.modes.0 != c.modes.1 {
        v.push(row(
            "peaks of the pdf".into(),
            c.modes.0.to_string(),
            c.modes.1.to_string(),
            "the KDE's modes above the prominence threshold".into(),
            false,
        ));
    }
    if c.ranking.0 != c.ranking.1 {
        v.push(row(
            "sensitivity ranking".into(),
            c.ranking.0.join(" > "),
            c.ranking.1.join(" > "),
            "variables by decreasing |Spearman ρ|".into(),
            false,
        ));
    }
    v
}

/// Whether an expectation's outcome is a confident one (the outcomes `regress` gates on):
/// not fragile, and evaluated.
fn confident(s: Status) -> bool {
    !matches!(s, Status::Fragile | Status::NotEvaluated)
}

/// The expectation rows whose outcome differs (matched by id and case); rows in one run
/// only are listed, not counted.
fn expectation_changes(a: Option<&Scorecard>, b: Option<&Scorecard>) -> Vec<Changed> {
    let (Some(sa), Some(sb)) = (a, b) else {
        let only = |s: Option<&Scorecard>| s.map(|s| s.outcomes.len()).unwrap_or(0);
        return match (only(a), only(b)) {
            (0, 0) => Vec::new(),
            (x, y) => vec![Changed {
                case: String::new(),
                what: "expectations".into(),
                a: format!("{x} rows"),
                b: format!("{y} rows"),
                evidence: "only one of the studies has an `expect:` block".into(),
                counts: false,
            }],
        };
    };
    let mut v = Vec::new();
    for oa in &sa.outcomes {
        match sb
            .outcomes
            .iter()
            .find(|o| o.id == oa.id && o.case == oa.case)
        {
            Some(ob) if ob.status != oa.status => {
                let counts = confident(oa.status) && confident(ob.status);
                v.push(Changed {
                    case: oa.case.clone(),
                    what: format!("expectation `{}` ({})", oa.id, oa.measure),
                    a: format!("{}: {}", oa.status.label(), oa.reproduced),
                    b: format!("{}: {}", ob.status.label(), ob.reproduced),
                    evidence: format!(
                        "band {}; {} → {}{}",
                        oa.band,
                        oa.confidence,
                        ob.confidence,
                        if counts {
                            ""
                        } else {
                            "; a fragile or unevaluated outcome is not a confident change"
                        }
                    ),
                    counts,
                })
            }
            Some(_) => {}
            None => v.push(Changed {
                case: oa.case.clone(),
                what: format!("expectation `{}`", oa.id),
                a: oa.status.label().into(),
                b: "not in B's study".into(),
                evidence: "the row is in A's study only".into(),
                counts: false,
            }),
        }
    }
    for ob in &sb.outcomes {
        if !sa
            .outcomes
            .iter()
            .any(|o| o.id == ob.id && o.case == ob.case)
        {
            v.push(Changed {
                case: ob.case.clone(),
                what: format!("expectation `{}`", ob.id),
                a: "not in A's study".into(),
                b: ob.status.label().into(),
                evidence: "the row is in B's study only".into(),
                counts: false,
            });
        }
    }
    v
}

#[cfg(test)]
mod tests {
    use super::super::{Side, compare_case};
    use super::*;
    use crate::analysis::{AnalysisSettings, Samples, analyse};

    /// Samples of one variable `x` with responses `y`, every one rubbing.
    fn samples(x: &[f64], y: &[f64]) -> Samples {
        Samples {
            index: (0..x.len() as u64).collect(),
            names: vec!["x".into()],
            inputs: vec![x.to_vec()],
            e: None,
            response: y.to_vec(),
            regimes: Some(vec!["rubbing".into(); x.len()]),
            failed: 0,
            first_error: None,
            motion: Vec::new(),
            runs_per_set: 0,
        }
    }

    #[test]
    fn a_verdict_change_counts_and_a_peak_change_is_reported() {
        let st = AnalysisSettings {
            bootstrap: 50,
            dip_simulations: 50,
            ..Default::default()
        };
        let x: Vec<f64> = (0..120).map(|i| (i as f64 * 0.618_034).fract()).collect();
        // A: one narrow peak; B: the same inputs, two far-apart peaks (x < 0.5 low, else high)
        let ya: Vec<f64> = x.iter().map(|v| 100.0 + v).collect();
        let yb: Vec<f64> = x
            .iter()
            .map(|v| if *v < 0.5 { 50.0 + v } else { 400.0 + v })
            .collect();
        let (sa, sb) = (samples(&x, &ya), samples(&x, &yb));
        let (aa, ab) = (analyse(&st, &sa, None), analyse(&st, &sb, None));
        assert_ne!(aa.verdict, ab.verdict);
        let side = |s, a| Side {
            samples: s,
            analysis: a,
            design: "mc",
            seed: 1,
        };
        let c = compare_case("k", side(&sa, &aa), side(&sb, &ab), 0);
        assert!(c.pairing.paired, "{:?}", c.pairing);
        assert_eq!(c.pairing.shared, 120);
        let rows = case_changes(&c, 0.01, " mW");
        let what: Vec<(&str, bool)> = rows.iter().map(|r| (r.what.as_str(), r.counts)).collect();
        assert!(what.contains(&("verdict", true)), "{what:?}");
        assert!(what.contains(&("the distribution of W̄", true)), "{what:?}");
        assert!(what.contains(&("peaks of the pdf", false)), "{what:?}");
        // the regime did not change: McNemar with no discordant pair, not listed
        assert!(
            !what.iter().any(|w| w.0.starts_with("the share")),
            "{what:?}"
        );
        // another seed: not paired, no paired test
        let other = Side {
            seed: 2,
            ..side(&sb, &ab)
        };
        let u = compare_case("k", side(&sa, &aa), other, 0);
        assert!(!u.pairing.paired && u.paired_test.is_none());
        assert_eq!(u.pairing.reason, "the seeds differ (1 and 2)");
        // one input changed: not paired, and the reason names it
        let mut moved = sb.clone();
        moved.inputs[0][7] += 1.0;
        let p = compare_case("k", side(&sa, &aa), side(&moved, &ab), 0);
        assert!(!p.pairing.paired);
        assert!(
            p.pairing
                .reason
                .starts_with("the inputs differ: sample 7 has x"),
            "{}",
            p.pairing.reason
        );
    }
}
