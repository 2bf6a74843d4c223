//! The whole pipeline — design, samples, indices — against analytic Sobol indices, run
//! through the binary on the shipped validation studies. Tolerances from the issue.

use crate::support::{ROOT, Scratch, StudyVariant, read, read_json, wearwork};
use std::path::PathBuf;

fn run_study(study: &str, tag: &str) -> serde_json::Value {
    run_study_with_report(study, tag).0
}

fn run_study_with_report(study: &str, tag: &str) -> (serde_json::Value, String) {
    let scratch = Scratch::new(&format!("analysis-{tag}"));
    let out = scratch.join("out");
    let path = PathBuf::from(ROOT).join(study);
    let o = wearwork(&[
        "run",
        path.to_str().unwrap(),
        "--threads",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", o.stderr);
    let summary = read_json(out.join("summary.json"));
    let html = read(out.join("index.html"));
    (summary, html)
}

fn case<'a>(s: &'a serde_json::Value, name: &str) -> &'a serde_json::Value {
    s["cases"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == name)
        .unwrap()
}

fn index(c: &serde_json::Value, var: usize, key: &str) -> f64 {
    c["sensitivity"][var][key].as_f64().unwrap_or(f64::NAN)
}

/// Ishigami (a = 7, b = 0.1): Saltelli S1 and ST within 0.03 at N = 8192; given-data S1
/// from 4096 Sobol points within 0.05.
#[test]
fn ishigami_indices_end_to_end() {
    let (s, html) = run_study_with_report("studies/ishigami.yaml", "ishigami");
    // the cases that differ only in their design are compared in the report
    assert!(html.contains("id=\"designs\""));
    for label in [
        "saltelli (saltelli)",
        "given_data (sobol)",
        "given_data_mc (mc)",
    ] {
        assert!(
            html.contains(label),
            "no `{label}` in the design comparison"
        );
    }
    let (s1, st) = wearwork::analysis::sensitivity::ishigami_indices(7.0, 0.1);
    let salt = case(&s, "saltelli");
    assert_eq!(salt["done"], 8192 * 5);
    for i in 0..3 {
        let (a, t) = (index(salt, i, "s1_saltelli"), index(salt, i, "st"));
        assert!((a - s1[i]).abs() < 0.03, "S1[{i}] {a} vs {}", s1[i]);
        assert!((t - st[i]).abs() < 0.03, "ST[{i}] {t} vs {}", st[i]);
        let (lo, hi) = (
            salt["sensitivity"][i]["st_ci"][0].as_f64().unwrap(),
            salt["sensitivity"][i]["st_ci"][1].as_f64().unwrap(),
        );
        assert!(
            lo <= t && t <= hi,
            "ST[{i}] interval ({lo}, {hi}) around {t}"
        );
    }
    let given = case(&s, "given_data");
    assert_eq!(given["done"], 4096);
    for (i, exact) in s1.iter().enumerate() {
        let a = index(given, i, "s1");
        assert!(
            (a - exact).abs() < 0.05,
            "given-data S1[{i}] {a} vs {exact}"
        );
    }
}

/// Sobol' G function: Saltelli S1 and ST within 0.02 of the analytic values.
#[test]
fn sobol_g_indices_end_to_end() {
    let s = run_study("studies/sobol_g.yaml", "sobol_g");
    let a = [0.0, 1.0, 4.5, 9.0, 99.0, 99.0];
    let (s1, st) = wearwork::analysis::sensitivity::sobol_g_indices(&a);
    let c = case(&s, "saltelli");
    for i in 0..a.len() {
        let (x, t) = (index(c, i, "s1_saltelli"), index(c, i, "st"));
        assert!((x - s1[i]).abs() < 0.02, "S1[{i}] {x} vs {}", s1[i]);
        assert!((t - st[i]).abs() < 0.02, "ST[{i}] {t} vs {}", st[i]);
    }
}

/// The paper study's summary carries the statistics issue's keys for every case.
#[test]
fn summary_has_the_analysis_keys() {
    // the embedded (paper) study: no study file on the command line
    let scratch = Scratch::new("analysis-keys");
    let out = scratch.join("out");
    let o = wearwork(&[
        "run",
        "--samples",
        "24",
        "--set",
        "time.t_end=3",
        "--set",
        "time.t_avg=1.5",
        "--threads",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", o.stderr);
    let s = read_json(out.join("summary.json"));
    for c in s["cases"].as_array().unwrap() {
        for key in [
            "verdict",
            "reasons",
            "modes",
            "bimodality_coefficient",
            "dip_p_value",
            "extremes_ratio",
            "regimes",
            "representatives",
            "sensitivity",
            "convergence",
        ] {
            assert!(c.get(key).is_some(), "case {} lacks `{key}`", c["name"]);
        }
        let v = c["verdict"].as_str().unwrap();
        // 24 samples: fewer than the 30 a verdict needs (analysis.verdict.min_samples)
        assert_eq!(v, "inconclusive");
        let reasons = c["reasons"].as_array().unwrap();
        let rules: Vec<&str> = reasons
            .iter()
            .map(|r| r["rule"].as_str().unwrap())
            .collect();
        // with more peaks than allowed, `peaks_unconfirmed` says whether the dip test or
        // the bimodality coefficient confirms them
        // the motion rule (the samples' motion features) decides; the labels' dominant
        // share is a description after it
        let mut expected = vec![
            "min_samples",
            "modes",
            "motion_groups",
            "dominant_regime",
            "extremes_ratio",
        ];
        if c["modes"].as_u64().unwrap() > 1 {
            expected.push("peaks_unconfirmed");
        }
        assert_eq!(rules, expected);
        assert!(!reasons[0]["pass"].as_bool().unwrap());
        // one entry per random variable, plus e (x and y vary)
        let names: Vec<&str> = c["sensitivity"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x["variable"].as_str().unwrap())
            .collect();
        assert_eq!(names, ["f", "beta", "mu", "x", "y", "g", "e"]);
        let reps = c["representatives"].as_array().unwrap();
        assert!(!reps.is_empty() && reps[0]["label"] == "A");
    }
}

/// An analytic model's study may leave out the rig sections (it does not read them): it
/// checks, runs, and gives the samples of the same study written with them; a study of
/// the rig without one of them is refused with the section's name at the file's first key.
#[test]
fn an_analytic_study_needs_no_rig_sections() {
    let scratch = Scratch::new("analysis-bare");
    let bare = format!("{ROOT}/tests/fixtures/ishigami_bare.yaml");
    let full = format!("{ROOT}/studies/ishigami.yaml");
    let o = wearwork(&["check", &bare]);
    assert!(o.status.success(), "{}", o.stderr);
    let mut csv = Vec::new();
    for (study, tag) in [(&bare, "bare"), (&full, "full")] {
        let out = scratch.join(tag);
        let o = wearwork(&[
            "run",
            study,
            "--case",
            "saltelli",
            "--samples",
            "16",
            "--threads",
            "1",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{tag}: {}", o.stderr);
        csv.push(read(out.join("saltelli").join("samples.csv")));
        let html = read(out.join("index.html"));
        assert!(
            !html.contains("gyration radius"),
            "{tag}: rig parameters in the report"
        );
    }
    assert_eq!(
        csv[0], csv[1],
        "the rig sections changed an analytic sample"
    );
    // the rig needs them: the first missing one is named, at the file's first key
    let rig = scratch.join("rig.yaml");
    StudyVariant::of(&full)
        .edit_all("model: {ishigami: {a: 7.0, b: 0.1}}\n", "")
        .edit_all("support: {kc: 2.4e6, gap: 0.925e-3}\n", "")
        .write_to(&rig);
    let o = wearwork(&["check", rig.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", o.stderr);
    assert!(
        o.stderr
            .contains(":5:1: `support`: missing field `support`"),
        "{}",
        o.stderr
    );
}
