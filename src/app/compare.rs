//! `wearwork compare DIR_A DIR_B`: what moved between two runs (a regression check after
//! a model change, a new modal test, a new program version).
//!
//! For every case present in both runs (sections of the report; sweep grid points are not
//! compared): the two-sample tests of W̄ (Kolmogorov–Smirnov; when the runs share their
//! inputs sample by sample — same design, seed and inputs, checked — also the Wilcoxon
//! signed-rank test of the paired differences), the shifts of the 5/50/95 % quantiles
//! and of the mean with 95 % bootstrap intervals (independent, and paired when paired),
//! each regime's share with its test (McNemar when paired, two-proportion z otherwise),
//! the verdicts, peaks and sensitivity rankings; for the runs: the keys of the studies as
//! run that differ, the program versions and commits, the expectation rows whose
//! outcome changed.
//!
//! **The gate.** The tests form one family: every W̄ test and every regime test of every
//! compared case; each is held at `--level / tests` (Bonferroni: the chance that any test
//! of two runs of one model flags a change is at most `--level`). Something moved — exit
//! code 1 — when a test is significant at that level, a case's verdict changed, or an
//! expectation's confident outcome changed (reproduced, not reproduced, known failure,
//! unexpected pass: the outcomes `regress` gates on; a change to or from "fragile" or
//! "not evaluated" is listed, not counted — one of the runs cannot tell). Exit 0
//! otherwise. Peaks and sensitivity ranking changes
//! are listed, not counted (they follow the pdf, which the tests judge, and rank orders
//! of weak variables swap by chance). Bad input (not a run folder, a shard, no case in
//! common, `--out` a run folder) is exit 2. The page (`index.html`) and `compare.json`
//! are written before the exit code is returned.

use super::AppError;
use super::args::CompareArgs;
use super::error::json_text;
use crate::analysis::compare::{CaseComparison, Side, compare_case};
use crate::analysis::twosample::bonferroni;
use crate::report::compare::{
    COMPARE_FORMAT, Changed, Comparison, RunInfo, num as g, p_text, render_comparison, test_text,
    text_summary,
};
use crate::runner::{self, RunResult};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// `wearwork compare`: compare, write the page and compare.json, print the summary; exit
/// 1 when something moved.
pub fn execute(args: &CompareArgs, out: &mut impl Write) -> Result<ExitCode, AppError> {
    args.shared.only("compare", &["--out"])?;
    let dir = args
        .shared
        .out
        .clone()
        .unwrap_or_else(|| default_out(&args.a, &args.b));
    check_out(&dir, &args.a, &args.b)?;
    let ra = runner::open(&args.a)?;
    let rb = runner::open(&args.b)?;
    let cmp = compare(
        &ra,
        &rb,
        &args.a.display().to_string(),
        &args.b.display().to_string(),
        args.level,
    )?;
    std::fs::create_dir_all(&dir).map_err(|source| AppError::WriteFile {
        what: "comparison folder",
        path: dir.clone(),
        source,
    })?;
    let json = json_text("the comparison", &cmp)?;
    let html = render_comparison(&cmp)?;
    // compare.json first: it is what marks the folder as a comparison wearwork wrote
    runner::store::write_atomic(&dir.join(COMPARE_JSON), json.as_bytes())?;
    runner::store::write_atomic(&dir.join("index.html"), html.as_bytes())?;
    if args.json {
        out.write_all(json.as_bytes())?;
    } else {
        out.write_all(text_summary(&cmp).as_bytes())?;
        writeln!(out, "page: {}", dir.join("index.html").display())?;
    }
    out.flush()?;
    Ok(if cmp.moved {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

/// The comparison's data beside its page.
const COMPARE_JSON: &str = "compare.json";

/// The comparison's `--out` before anything is read or written (exit 2): not a file, not a
/// run folder, not one of the compared folders nor inside one, and holding nothing but a
/// comparison wearwork wrote (its index.html and compare.json; the page is taken as
/// wearwork's only beside a compare.json that reads as one).
fn check_out(dir: &Path, a: &Path, b: &Path) -> Result<(), AppError> {
    use runner::outdir;
    outdir::refuse_not_folder(dir)?;
    if dir.join("summary.json").exists() || dir.join("study.yaml").exists() {
        return Err(AppError::Usage(format!(
            "--out {} is a run folder: the comparison would replace its report; choose another folder",
            dir.display()
        )));
    }
    outdir::refuse_inside_inputs(dir, &[a, b], "compared run folder")?;
    let marked = outdir::is_json_with(&dir.join(COMPARE_JSON), &["format", "a", "b", "moved"]);
    let strangers = outdir::strangers_of(dir, &["index.html", COMPARE_JSON], marked, &|_, _| false);
    Ok(outdir::refuse_strangers(dir, &strangers, "a comparison")?)
}

/// `reports/compare-<A's folder name>-<B's folder name>/`.
fn default_out(a: &Path, b: &Path) -> PathBuf {
    let name = |p: &Path, fallback: &str| {
        std::fs::canonicalize(p)
            .ok()
            .and_then(|c| c.file_name().map(|n| n.to_string_lossy().into_owned()))
            .unwrap_or_else(|| fallback.to_string())
    };
    PathBuf::from("reports").join(format!("compare-{}-{}", name(a, "a"), name(b, "b")))
}

fn run_info(label: &str, dir: &str, r: &RunResult) -> RunInfo {
    let p = r.provenance.as_ref();
    RunInfo {
        label: label.into(),
        dir: dir.into(),
        study: r.summary.study.clone(),
        version: p.map(|p| p.version.clone()),
        git_commit: p.and_then(|p| p.git_commit.clone()),
        study_sha256: r.summary.study_sha256.clone(),
        study_as_run_sha256: r.summary.study_as_run_sha256.clone(),
        date_utc: p.and_then(|p| p.date_utc.clone()),
        overrides: r.summary.overrides.clone(),
        cases: r
            .summary
            .cases
            .iter()
            .map(|c| {
                format!(
                    "{}: {} samples, design {}, seed {}",
                    c.name, c.done, c.design, c.seed
                )
            })
            .collect(),
    }
}

/// The comparison of two opened runs (`dir_a`, `dir_b` as given, for the words) at the
/// family-wise `level`. Err (exit 2) when they have no case in common.
pub fn compare(
    a: &RunResult,
    b: &RunResult,
    dir_a: &str,
    dir_b: &str,
    level: f64,
) -> Result<Comparison, AppError> {
    let names =
        |r: &RunResult| -> Vec<String> { r.cases.iter().map(|c| c.id.case.clone()).collect() };
    let (na, nb) = (names(a), names(b));
    let mut cases = Vec::new();
    for ca in &a.cases {
        let Some(cb) = b.cases.iter().find(|c| c.id.case == ca.id.case) else {
            continue;
        };
        let side = |c: &'_ runner::CaseResult| -> (String, u64) {
            (c.id.design.as_str().to_string(), c.id.seed)
        };
        let (da, db) = (side(ca), side(cb));
        cases.push(compare_case(
            &ca.id.case,
            Side {
                samples: &ca.analysed.samples,
                analysis: &ca.analysed.analysis,
                design: &da.0,
                seed: da.1,
            },
            Side {
                samples: &cb.analysed.samples,
                analysis: &cb.analysed.analysis,
                design: &db.0,
                seed: db.1,
            },
            ca.id.analysis.seed,
        ));
    }
    if cases.is_empty() {
        let list = |v: &[String]| {
            if v.is_empty() {
                "none".to_string()
            } else {
                v.join(", ")
            }
        };
        return Err(AppError::Unusable(format!(
            "{dir_a} and {dir_b} have no case in common ({dir_a}: {}; {dir_b}: {}): nothing to compare",
            list(&na),
            list(&nb)
        )));
    }
    let only_in_a = na.iter().filter(|n| !nb.contains(n)).cloned().collect();
    let only_in_b = nb.iter().filter(|n| !na.contains(n)).cloned().collect();
    let tests: usize = cases.iter().map(|c| c.tests().len()).sum();
    let test_level = bonferroni(level, tests);
    let rig = a.cases.iter().any(|c| c.id.model.is_wear_rate());
    let unit = if rig { " mW" } else { "" };
    let mut changes = Vec::new();
    for c in &cases {
        changes.extend(case_changes(c, test_level, unit));
    }
    changes.extend(expectation_changes(a, b));
    let moved = changes.iter().any(|c| c.counts);
    Ok(Comparison {
        format: COMPARE_FORMAT,
        a: run_info("A", dir_a, a),
        b: run_info("B", dir_b, b),
        level,
        tests,
        test_level,
        response: if rig { "W̄ (mW)".into() } else { "y".into() },
        study_diff: crate::study::diff::diff(&a.study, &b.study),
        cases,
        only_in_a,
        only_in_b,
        changes,
        moved,
    })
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
            crate::analysis::verdict::verdict_words(&c.verdict.0),
            crate::analysis::verdict::verdict_words(&c.verdict.1),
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
fn confident(s: crate::analysis::expect::Status) -> bool {
    use crate::analysis::expect::Status;
    !matches!(s, Status::Fragile | Status::NotEvaluated)
}

/// The expectation rows whose outcome differs (matched by id and case); rows in one run
/// only are listed, not counted.
fn expectation_changes(a: &RunResult, b: &RunResult) -> Vec<Changed> {
    let (Some(sa), Some(sb)) = (&a.summary.expectations, &b.summary.expectations) else {
        let only = |s: &Option<crate::analysis::expect::Scorecard>| {
            s.as_ref().map(|s| s.outcomes.len()).unwrap_or(0)
        };
        return match (only(&a.summary.expectations), only(&b.summary.expectations)) {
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
        assert_ne!(aa.verdict, ab.verdict, "{} {}", aa.verdict, ab.verdict);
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
