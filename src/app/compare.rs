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
//! **The gate** ([`crate::analysis::compare::gate`]): the tests form one family, each
//! held at `--level / tests` (Bonferroni); something moved — exit code 1 — when a test is
//! significant at that level, a case's verdict changed, or an expectation's confident
//! outcome changed. Exit 0 otherwise. Bad input (not a run folder, a shard, no case in
//! common, `--out` a run folder) is exit 2. The page (`index.html`) and `compare.json`
//! are written before the exit code is returned.

use super::AppError;
use super::args::CompareArgs;
use super::error::json_text;
use crate::analysis::compare::{Compared, Comparison, RunInfo, Side, compare_case, gate};
use crate::report::compare::{render_comparison, text_summary};
use crate::runner::{self, RunResult};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// `wearwork compare`: compare, write the page and compare.json, print the summary; exit
/// 1 when something moved.
pub fn execute(args: &CompareArgs, out: &mut impl Write) -> Result<ExitCode, AppError> {
    let dir = args
        .output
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
/// family-wise `level` ([`crate::analysis::compare::gate`]). Err (exit 2) when they have
/// no case in common.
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
    let side = |c: &'_ runner::CaseResult| -> (String, u64) {
        (c.id.design.as_str().to_string(), c.id.seed)
    };
    let mut cases = Vec::new();
    for ca in &a.cases {
        let Some(cb) = b.cases.iter().find(|c| c.id.case == ca.id.case) else {
            continue;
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
    let compared = Compared {
        a: run_info("A", dir_a, a),
        b: run_info("B", dir_b, b),
        cases,
        only_in_a: na.iter().filter(|n| !nb.contains(n)).cloned().collect(),
        only_in_b: nb.iter().filter(|n| !na.contains(n)).cloned().collect(),
        study_diff: crate::study::diff::diff(&a.study, &b.study),
        expectations: (
            a.summary.expectations.as_ref(),
            b.summary.expectations.as_ref(),
        ),
        rig: a.cases.iter().any(|c| c.id.model.is_wear_rate()),
    };
    Ok(gate(compared, level))
}
