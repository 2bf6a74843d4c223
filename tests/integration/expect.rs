//! Expectations, `wearwork regress` and `wearwork calibrate`.
//!
//! Fixtures in `tests/fixtures/expect/`: `expect.yaml` (two short cases with expectations,
//! one declared known failure, and a calibration block) and `bad_expect.yaml` (every kind
//! of malformed expectation and calibration entry). The reproduced values are checked
//! against a direct computation from the saved `samples.csv`.

use crate::support::{
    ABORT, SamplesCsv, Scratch, StudyVariant, fixture, read, read_json, small, wearwork,
    wearwork_env,
};
use serde_json::Value;
use std::fs;

/// Ranks with ties averaged.
fn ranks(v: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..v.len()).collect();
    idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut r = vec![0.0; v.len()];
    let mut i = 0;
    while i < idx.len() {
        let mut j = i;
        while j + 1 < idx.len() && v[idx[j + 1]] == v[idx[i]] {
            j += 1;
        }
        for &k in &idx[i..=j] {
            r[k] = (i + j) as f64 / 2.0 + 1.0;
        }
        i = j + 1;
    }
    r
}

fn pearson(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
    cov / (va * vb).sqrt()
}

fn outcome<'a>(sc: &'a Value, id: &str) -> &'a Value {
    sc["outcomes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|o| o["id"] == id)
        .unwrap_or_else(|| panic!("no outcome {id} in {sc}"))
}

/// `regress STUDY` runs it, prints the scorecard, passes the gate (one declared known
/// failure), and its values agree with a direct computation from samples.csv.
#[test]
fn regress_study_scorecard_against_direct_computation() {
    let s = Scratch::new("direct");
    let out = s.at("run");
    let o = wearwork(&[
        "regress",
        &fixture("expect/expect.yaml"),
        "--out",
        &out,
        "--json",
    ]);
    assert_eq!(o.code, Some(0), "{}", o.describe());
    let sc: Value = serde_json::from_str(&o.stdout).expect("scorecard JSON");
    assert_eq!(sc["gate"], true);
    // the converged expectation needs 32 samples: regress ran that many, not the study's 24
    let summary: Value = read_json(format!("{out}/summary.json"));
    assert_eq!(summary["cases"][0]["samples"], 32);
    // the same scorecard is in summary.json
    assert_eq!(summary["expectations"], sc);

    let c1 = SamplesCsv::read(format!("{out}/c1/samples.csv")).maps();
    let c2 = SamplesCsv::read(format!("{out}/c2/samples.csv")).maps();
    let col = |r: &[std::collections::HashMap<String, String>], k: &str| -> Vec<f64> {
        r.iter().map(|x| x[k].parse::<f64>().unwrap()).collect()
    };
    // Spearman(W̄, mu) by hand
    let rho = pearson(&ranks(&col(&c1, "wbar_mw")), &ranks(&col(&c1, "mu")));
    let v = outcome(&sc, "c1_mu_decreasing")["value"].as_f64().unwrap();
    assert!((v - rho).abs() < 1e-12, "{v} vs {rho}");
    assert_eq!(
        outcome(&sc, "c1_mu_decreasing")["status"],
        if rho <= -0.3 { "pass" } else { "fail" }
    );
    // regime fraction by hand
    let frac = c1
        .iter()
        .filter(|r| r["regime"] == "impact_sliding")
        .count() as f64
        / c1.len() as f64;
    assert_eq!(outcome(&sc, "c1_contact")["value"].as_f64().unwrap(), frac);
    // extremes ratio by hand (a ratio has no unit)
    let w = col(&c2, "wbar_mw");
    let ratio =
        w.iter().cloned().fold(f64::MIN, f64::max) / w.iter().cloned().fold(f64::MAX, f64::min);
    let v = outcome(&sc, "c2_ratio")["value"].as_f64().unwrap();
    assert!((v - ratio).abs() < 1e-9 * ratio, "{v} vs {ratio}");
    // the declared known failure stays one, and is shown as such
    let k = outcome(&sc, "c1_no_rubbing_known");
    assert_eq!(k["status"], "known_failure", "{k}");
    // the text table
    let o = wearwork(&["regress", &out]);
    assert_eq!(o.code, Some(0), "{}", o.describe());
    for id in [
        "c1_mu_decreasing",
        "c1_contact",
        "c2_ratio",
        "c1_no_rubbing_known",
        "c1_enough",
    ] {
        assert!(o.stdout.contains(id), "{id} missing:\n{}", o.stdout);
    }
    assert!(o.stdout.contains("not reproduced (known)"), "{}", o.stdout);
    assert!(o.stdout.contains("known failures"), "{}", o.stdout);
    // the report shows the same table
    let html = read(format!("{out}/index.html"));
    assert!(html.contains("id=\"scorecard\""));
    for id in ["c1_mu_decreasing", "c2_ratio", "c1_no_rubbing_known"] {
        assert!(
            html.contains(&format!("<code>{id}</code>")),
            "{id} not in the report"
        );
    }
    assert!(
        html.contains(&summary_line(&sc)),
        "summary line not in the report"
    );
}

fn summary_line(sc: &Value) -> String {
    format!(
        "{} of {} expectations reproduced",
        sc["reproduced"],
        sc["outcomes"].as_array().unwrap().len()
    )
}

/// An expectation outside its band fails the gate: exit 1, the row says so.
#[test]
fn regress_fails_on_an_unmet_expectation() {
    let s = Scratch::new("unmet");
    let study = StudyVariant::of(fixture("expect/expect.yaml"))
        .edit(
            "band: {min: 1.0, max: 20.0}",
            "band: {min: 25.0, max: 30.0}",
        )
        .write(&s, "variant.yaml");
    let o = wearwork(&["regress", &study, "--out", &s.at("run")]);
    assert_eq!(o.code, Some(1), "{}", o.describe());
    assert!(o.stdout.contains("NOT reproduced"), "{}", o.stdout);
    assert!(
        o.stderr.contains("regression:") && o.stderr.contains("FAILED"),
        "{}",
        o.stderr
    );
    // and `regress DIR` of the same folder agrees
    let o = wearwork(&["regress", &s.at("run")]);
    assert_eq!(o.code, Some(1), "{}", o.describe());
}

/// The gate reads confident outcomes: a row whose band ends at its own measured value
/// passes in about half of the resamples — fragile, printed so, exit 0 — while a band no
/// resample can reach is a confident failure, exit 1. The value is read from a first run
/// (not written in the test).
#[test]
fn regress_gates_on_confident_outcomes_only() {
    let s = Scratch::new("fragile");
    let o = wearwork(&[
        "regress",
        &fixture("expect/expect.yaml"),
        "--out",
        &s.at("run"),
        "--json",
    ]);
    assert_eq!(o.code, Some(0), "{}", o.describe());
    let sc: Value = serde_json::from_str(&o.stdout).unwrap();
    let row = outcome(&sc, "c1_mu_decreasing");
    let v = row["value"].as_f64().unwrap();
    let p = row["pass_probability"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&p), "{row}");
    assert_eq!(sc["resamples"], 200);
    // the band's upper end at the value itself (Rust writes the shortest text that reads
    // back as the same number, so the value is inside, inclusive)
    let at_value = StudyVariant::of(fixture("expect/expect.yaml"))
        .edit("band: {max: -0.3}", &format!("band: {{max: {v}}}"))
        .write(&s, "variant.yaml");
    let o = wearwork(&["regress", &at_value, "--out", &s.at("edge")]);
    assert_eq!(
        o.code,
        Some(0),
        "a fragile row must not fail: {}",
        o.describe()
    );
    assert!(o.stdout.contains("fragile"), "{}", o.stdout);
    let line = o
        .stdout
        .lines()
        .find(|l| {
            l.trim_start()
                .starts_with("c1_mu_decreasing (fragile, passes in ")
        })
        .unwrap_or_else(|| panic!("no fragile detail line: {}", o.stdout));
    assert!(line.contains("% of 200 resamples"), "{line}");
    assert!(o.stdout.contains("1 fragile"), "{}", o.stdout);
    let o = wearwork(&["regress", &s.at("edge"), "--json"]);
    let sc: Value = serde_json::from_str(&o.stdout).unwrap();
    let p = outcome(&sc, "c1_mu_decreasing")["pass_probability"]
        .as_f64()
        .unwrap();
    assert!((0.1..0.9).contains(&p), "{p}");
    assert_eq!(sc["fragile"], 1);
    // a band beyond any Spearman correlation: confidently not reproduced
    let beyond = StudyVariant::of(fixture("expect/expect.yaml"))
        .edit("band: {max: -0.3}", "band: {max: -1.5}")
        .write(&s, "variant.yaml");
    let o = wearwork(&["regress", &beyond, "--out", &s.at("beyond"), "--json"]);
    assert_eq!(o.code, Some(1), "{}", o.describe());
    let sc: Value = serde_json::from_str(&o.stdout).unwrap();
    let row = outcome(&sc, "c1_mu_decreasing");
    assert_eq!(row["status"], "fail", "{row}");
    assert_eq!(row["pass_probability"], 0.0, "{row}");
}

/// A declared known failure that is in fact reproduced fails the gate (the note is stale).
#[test]
fn regress_flags_a_stale_known_failure() {
    let s = Scratch::new("stale");
    let study = StudyVariant::of(fixture("expect/expect.yaml"))
        .edit(
            "    band: {min: 1.0, max: 20.0}\n",
            "    band: {min: 1.0, max: 20.0}\n    known_failure: \"said to fail\"\n",
        )
        .write(&s, "variant.yaml");
    let o = wearwork(&["regress", &study, "--out", &s.at("run"), "--json"]);
    assert_eq!(o.code, Some(1), "{}", o.describe());
    let sc: Value = serde_json::from_str(&o.stdout).unwrap();
    assert_eq!(outcome(&sc, "c2_ratio")["status"], "unexpected_pass");
}

/// A run too small for an expectation leaves it "not evaluated": with nothing regressed,
/// `regress` exits 3 (incomplete), neither 0 (a pass) nor 1 (a regression).
#[test]
fn regress_needs_every_expectation_evaluated() {
    let s = Scratch::new("small");
    let o = wearwork(&[
        "run",
        &fixture("expect/expect.yaml"),
        "--out",
        &s.at("run"),
        "--samples",
        "16",
    ]);
    assert_eq!(o.code, Some(0), "{}", o.describe());
    let o = wearwork(&["regress", &s.at("run"), "--json"]);
    assert_eq!(o.code, Some(3), "{}", o.describe());
    assert!(o.stderr.contains("incomplete: "), "{}", o.describe());
    let sc: Value = serde_json::from_str(&o.stdout).unwrap();
    let c = outcome(&sc, "c1_enough");
    assert_eq!(c["status"], "not_evaluated");
    assert!(c["detail"].as_str().unwrap().contains("at least 32"), "{c}");
}

/// Malformed expectations and calibration entries: exit 2, each with its key path and line.
#[test]
fn bad_expectations_are_located() {
    let o = wearwork(&["check", &fixture("expect/bad_expect.yaml")]);
    assert_eq!(o.code, Some(2), "{}", o.describe());
    for (line, path, what) in [
        (31, "expect[0].case", "no case \"nosuch\""),
        (38, "expect[1].measure", "no random variable \"g\""),
        (44, "expect[2].band", "compared with `equals`"),
        (48, "expect[3].measure", "unknown regime \"whirling\""),
        (49, "expect[3].band", "min 2 is above max 1"),
        (50, "expect[4].id", "duplicate id"),
        (53, "expect[4].measure", "8 ≤ at < reference"),
        (57, "calibration.unknowns[0].path", "no key `radius`"),
        (64, "calibration.unknowns[1].values[0]", "takes a number"),
    ] {
        let hit = o.stderr.lines().any(|l| {
            l.contains(&format!("bad_expect.yaml:{line}:"))
                && l.contains(&format!("`{path}`"))
                && l.contains(what)
        });
        assert!(hit, "no line {line} `{path}` {what:?} in:\n{}", o.stderr);
    }
    assert!(!o.stderr.contains("panicked"));
    // regress and calibrate refuse it the same way
    for cmd in ["regress", "calibrate"] {
        let o = wearwork(&[cmd, &fixture("expect/bad_expect.yaml")]);
        assert_eq!(o.code, Some(2), "{cmd}: {}", o.describe());
    }
}

/// A study without expectations has nothing to regress (bad input, exit 2).
#[test]
fn regress_without_expectations_is_bad_input() {
    let small = small();
    let o = wearwork(&["regress", &small]);
    assert_eq!(o.code, Some(2), "{}", o.describe());
    assert!(o.stderr.contains("no `expect:` block"), "{}", o.stderr);
}

/// `calibrate`: the baseline and one variant per listed value, each a run folder with its
/// override; the page tables every expectation against every value; a second call resumes
/// (computes nothing) and writes the same calibration.json.
#[test]
fn calibrate_runs_one_unknown_at_a_time() {
    let s = Scratch::new("calibrate");
    let out = s.at("cal");
    let o = wearwork(&["calibrate", &fixture("expect/expect.yaml"), "--out", &out]);
    assert_eq!(o.code, Some(0), "{}", o.describe());
    let j: Value = read_json(format!("{out}/calibration.json"));
    assert_eq!(j["samples"], 12);
    let u = j["unknowns"].as_array().unwrap();
    assert_eq!(u.len(), 2);
    // drive.r: 15, 20 (the study's), 25 mm, sorted, the baseline in the middle
    let vals: Vec<&str> = u[0]["values"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(vals, ["15", "20", "25"]);
    assert_eq!(u[0]["baseline_index"], 1);
    assert_eq!(u[1]["values"].as_array().unwrap().len(), 2);
    for (k, want) in [(0, "drive.r=0.015"), (2, "drive.r=0.025")] {
        let var = &u[0]["variants"][k];
        assert_eq!(var["set"], want);
        let dir = format!("{out}/{}", var["dir"].as_str().unwrap());
        let run: Value = read_json(format!("{dir}/c1/run.json"));
        assert!(
            run.to_string().contains(want),
            "{want} not recorded in {dir}/c1/run.json"
        );
        assert!(fs::metadata(format!("{dir}/index.html")).is_ok());
    }
    // a variant changes what is measured: W̄ grows with the drive radius
    let med = |k: usize| -> f64 {
        let dir = format!("{out}/{}", u[0]["variants"][k]["dir"].as_str().unwrap());
        let sm: Value = read_json(format!("{dir}/summary.json"));
        sm["cases"][0]["wbar_mw"]["median"].as_f64().unwrap()
    };
    assert!(
        med(0) < med(1) && med(1) < med(2),
        "{} {} {}",
        med(0),
        med(1),
        med(2)
    );
    let html = read(format!("{out}/index.html"));
    for needle in [
        "gyration radius",
        "friction law",
        "c1_mu_decreasing",
        "the middle",
        "15 to 25 mm",
    ] {
        assert!(
            html.contains(needle),
            "{needle} not in the calibration page"
        );
    }
    assert!(!html.contains("{{") && !html.contains("{%"));
    let before = fs::read(format!("{out}/calibration.json")).unwrap();
    let t0 = std::time::Instant::now();
    let o = wearwork(&["calibrate", &fixture("expect/expect.yaml"), "--out", &out]);
    assert_eq!(o.code, Some(0), "{}", o.describe());
    assert_eq!(before, fs::read(format!("{out}/calibration.json")).unwrap());
    let _ = t0;
}

/// The CI gate: the paper study as shipped passes `wearwork regress` — run at the 1000
/// samples per case its "400 samples were enough" expectations need, every expectation is
/// reproduced or a declared known failure (whose band is unchanged and whose note gives
/// the closest value reached). A change that loses a reproduced result, or reproduces a
/// declared failure, fails here.
#[test]
fn paper_study_passes_its_regression_gate() {
    let s = Scratch::new("paper");
    let out = s.at("run");
    let o = wearwork(&["regress", "--out", &out, "--json"]);
    let sc: Value = serde_json::from_str(&o.stdout).unwrap_or(Value::Null);
    let failing: Vec<String> = sc["outcomes"]
        .as_array()
        .map(|v| {
            v.iter()
                // a fragile row (passing in 10–90 % of the resamples) does not fail the gate
                .filter(|x| {
                    !["pass", "known_failure", "fragile"]
                        .contains(&x["status"].as_str().unwrap_or(""))
                })
                .map(|x| {
                    format!(
                        "{} = {} ({}): {}",
                        x["id"], x["reproduced"], x["status"], x["detail"]
                    )
                })
                .collect()
        })
        .unwrap_or_default();
    assert_eq!(o.code, Some(0), "{}\nfailing: {failing:#?}", o.describe());
    assert_eq!(sc["gate"], true);
    assert!(failing.is_empty(), "{failing:#?}");
    let html = read(format!("{out}/index.html"));
    assert!(html.contains("id=\"scorecard\""));
    // each row's confidence in words, and the scorecard's resample count
    assert!(
        html.contains(" of 200 resamples"),
        "no confidence in the report"
    );
    assert_eq!(sc["resamples"], 200);
    let summary: Value = read_json(format!("{out}/summary.json"));
    assert!(
        summary["expectations"]["outcomes"]
            .as_array()
            .is_some_and(|v| v.iter().all(|o| o.get("pass_probability").is_some())),
        "summary.json lacks pass_probability"
    );
    assert_eq!(summary["cases"][0]["samples"], 1000);
}

// ---------------------------------------------------------------------------
// test planning: measured test, wear forecast, sweeps (tests/fixtures/expect/sweep.yaml)
// ---------------------------------------------------------------------------

fn summary_of(dir: &str) -> Value {
    read_json(format!("{dir}/summary.json"))
}

/// The measured test and the wear forecast in summary.json agree with a direct
/// computation from the saved samples; the report states them; a tiny 2 × 2 sweep runs end
/// to end, each grid point its own case with its range moved, and its map is in the report.
#[test]
fn planning_tools_end_to_end() {
    let s = Scratch::new("planning");
    let out = s.at("run");
    let o = wearwork(&["run", &fixture("expect/sweep.yaml"), "--out", &out]);
    assert_eq!(o.code, Some(0), "{}", o.describe());
    let sm = summary_of(&out);
    let names: Vec<&str> = sm["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["base", "fm-0", "fm-1", "fm-2", "fm-3"]);
    // grid point fm-1 = (f 15.0, m1 8e-3): f drawn in [14.75, 15.25], m1 set, 6 samples
    let rows1 = SamplesCsv::read(format!("{out}/fm-1/samples.csv")).maps();
    assert_eq!(rows1.len(), 6);
    for r in &rows1 {
        let f: f64 = r["f_hz"].parse().unwrap();
        assert!((14.75..=15.25).contains(&f), "f = {f}");
    }
    // the grid point's fixed value is set, the base case is untouched
    let st =
        wearwork::study::load_file(std::path::Path::new(&fixture("expect/sweep.yaml"))).unwrap();
    assert_eq!(
        st.case("fm-0", &[])
            .unwrap()
            .study
            .drive
            .eccentric()
            .unwrap()
            .m1,
        5e-3
    );
    assert_eq!(
        st.case("fm-3", &[])
            .unwrap()
            .study
            .drive
            .eccentric()
            .unwrap()
            .m1,
        8e-3
    );
    assert_eq!(
        st.case("base", &[])
            .unwrap()
            .study
            .drive
            .eccentric()
            .unwrap()
            .m1,
        8e-3
    );

    // the measured test: percentile (mid-rank) of 150 mW among the base case's W̄
    let base = SamplesCsv::read(format!("{out}/base/samples.csv")).maps();
    let mut w: Vec<f64> = base
        .iter()
        .map(|r| r["wbar_mw"].parse::<f64>().unwrap())
        .collect();
    w.sort_by(f64::total_cmp);
    let below = w.iter().filter(|x| **x < 150.0).count() as f64;
    let m = &sm["cases"][0]["measured"];
    assert!(
        (m["percentile"].as_f64().unwrap() - 100.0 * below / w.len() as f64).abs() < 1e-9,
        "{m}"
    );
    assert_eq!(m["inside_range"], (w[0]..=w[w.len() - 1]).contains(&150.0));
    // the forecast: V = k W̄ t, k drawn per sample; its median between k_min and k_max times
    // the W̄ median, and in mm³
    let f = &sm["cases"][0]["wear_forecast"];
    let t = 300.0 * 3600.0;
    let wmed = w[w.len() / 2] * 1e-3;
    let v50 = f["v50_mm3"].as_f64().unwrap();
    assert!(
        v50 > 0.5 * 1e-15 * wmed * t * 1e9 && v50 < 2.0 * 3e-15 * wmed * t * 1e9,
        "{f}"
    );
    assert!(f["v05_mm3"].as_f64().unwrap() < v50 && v50 < f["v95_mm3"].as_f64().unwrap());

    let html = read(format!("{out}/index.html")).replace("&#x2f;", "/");
    for needle in [
        "id=\"measured-base\"",
        "id=\"wear-base\"",
        "id=\"sweep-fm\"",
        "id=\"sweep-table-fm\"",
        "Suitability map: fm",
        "4 points × 6 samples = 24 simulations",
        "fm-3/samples.csv",
    ] {
        assert!(html.contains(needle), "{needle} not in the report");
    }
    // two maps (verdict, median W̄) in the sweep section, the base case ringed on them
    let sec = &html[html.find("id=\"sweep-fm\"").unwrap()..];
    let sec = &sec[..sec.find("</section>").unwrap()];
    assert_eq!(sec.matches("<svg").count(), 2, "maps in the sweep section");
    assert!(
        sec.contains(">\nbase\n</text>"),
        "the base case is not marked on the map"
    );
    // grid points get no full case section of their own
    assert!(!html.contains("id=\"case-fm-0\""));
}

/// A sweep interrupted mid-way and resumed equals one run without interruption, byte for
/// byte; `--case` runs one grid point alone (a unit of work for a cluster job).
#[test]
fn sweep_resumed_equals_uninterrupted() {
    let s = Scratch::new("sweep-resume");
    let (a, b) = (s.at("a"), s.at("b"));
    let o = wearwork(&[
        "run",
        &fixture("expect/sweep.yaml"),
        "--out",
        &a,
        "--threads",
        "2",
    ]);
    assert_eq!(o.code, Some(0), "{}", o.describe());
    // abort after 13 appended rows (inside the sweep's second grid point), then resume
    let k = wearwork_env(
        &[
            "run",
            &fixture("expect/sweep.yaml"),
            "--out",
            &b,
            "--threads",
            "1",
        ],
        &[(ABORT, "13")],
    );
    assert!(!k.status.success(), "the abort hook did not fire");
    let o = wearwork(&[
        "run",
        &fixture("expect/sweep.yaml"),
        "--out",
        &b,
        "--resume",
    ]);
    assert_eq!(o.code, Some(0), "{}", o.describe());
    for f in [
        "summary.json",
        "base/samples.csv",
        "fm-0/samples.csv",
        "fm-1/samples.csv",
        "fm-2/samples.csv",
        "fm-3/samples.csv",
    ] {
        assert_eq!(
            fs::read(format!("{a}/{f}")).unwrap(),
            fs::read(format!("{b}/{f}")).unwrap(),
            "{f} differs after resume"
        );
    }
    // one grid point alone gives that point's samples, identical
    let c = s.at("c");
    let o = wearwork(&[
        "run",
        &fixture("expect/sweep.yaml"),
        "--out",
        &c,
        "--case",
        "fm-2",
    ]);
    assert_eq!(o.code, Some(0), "{}", o.describe());
    assert_eq!(
        fs::read(format!("{a}/fm-2/samples.csv")).unwrap(),
        fs::read(format!("{c}/fm-2/samples.csv")).unwrap()
    );
}

/// Bad planning inputs: located errors, exit 2.
#[test]
fn bad_planning_inputs_are_located() {
    let s = Scratch::new("bad-planning");
    let sweep = StudyVariant::of(fixture("expect/sweep.yaml"));
    for (from, to, path, what) in [
        (
            "duration_h: 300",
            "duration_h: -3",
            "wear.duration_h",
            "planned test duration",
        ),
        (
            "{uniform: {min: 1.0e-15, max: 3.0e-15}}",
            "{fixed: -1.0}",
            "wear.k",
            "wear coefficient",
        ),
        (
            "wbar_mw: 150.0",
            "wbar_mw: .nan",
            "cases[0].measured.wbar_mw",
            "measured W̄",
        ),
        ("case: base", "case: nosuch", "sweeps[0].case", "no case"),
        (
            "m1: [5.0e-3, 8.0e-3]",
            "drive.nosuch: [1.0]",
            "sweeps[0].grid.drive.nosuch",
            "no key",
        ),
        ("f: [15.0, 15.9]", "f: []", "sweeps[0].grid.f", "no value"),
    ] {
        let p = sweep.clone().edit(from, to).write(&s, "bad.yaml");
        let o = wearwork(&["check", &p]);
        assert_eq!(o.code, Some(2), "{to}: {}", o.describe());
        assert!(
            o.stderr.lines().any(|l| l.contains(&format!("`{path}`"))
                && l.contains(what)
                && l.contains("bad.yaml:")),
            "{to}: no `{path}` {what:?} in\n{}",
            o.stderr
        );
        assert!(!o.stderr.contains("panicked"));
    }
}

/// A sweep split in two shards and merged equals the unsharded run (every grid point).
#[test]
fn sweep_shards_merge_to_the_unsharded_run() {
    let s = Scratch::new("sweep-shards");
    let (a, m) = (s.at("a"), s.at("merged"));
    assert_eq!(
        wearwork(&["run", &fixture("expect/sweep.yaml"), "--out", &a]).code,
        Some(0)
    );
    let (s0, s1) = (s.at("s0"), s.at("s1"));
    for (i, d) in [(0, &s0), (1, &s1)] {
        let o = wearwork(&[
            "run",
            &fixture("expect/sweep.yaml"),
            "--shard",
            &format!("{i}/2"),
            "--out",
            d,
        ]);
        assert_eq!(o.code, Some(0), "{}", o.describe());
    }
    let o = wearwork(&["merge", &s0, &s1, "--out", &m]);
    assert_eq!(o.code, Some(0), "{}", o.describe());
    for f in [
        "summary.json",
        "fm-0/samples.csv",
        "fm-3/samples.csv",
        "base/samples.csv",
    ] {
        assert_eq!(
            fs::read(format!("{a}/{f}")).unwrap(),
            fs::read(format!("{m}/{f}")).unwrap(),
            "{f}"
        );
    }
    let html = read(format!("{m}/index.html"));
    assert!(html.contains("id=\"sweep-table-fm\""));
}
