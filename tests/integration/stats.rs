//! The statistics of a run computed once, on the thread pool, and `check --dt-check`.

use crate::support::*;
use serde_json::Value;

/// The whirl check of a fresh run reads the predictions made beside the simulation; a
/// saved folder's report (`report DIR`) computes them again from each sample's
/// parameters: the two pages are the same, byte for byte, and both have the whirl
/// check (case 1 of the paper study rubs at 0.2 s). With 1 and 2 threads: the same page.
#[test]
fn run_and_saved_folder_give_the_same_statistics_and_whirl_check() {
    let t = Scratch::new("stats-whirl");
    let mut pages = Vec::new();
    for threads in ["1", "2"] {
        let dir = t.at(&format!("t{threads}"));
        // (stderr has the plausibility warnings of a 0.2-s run)
        ok(&[
            "run",
            "--case",
            "case1",
            "--samples",
            "12",
            "--threads",
            threads,
            "--set",
            "time.t_end=0.2",
            "--set",
            "time.t_avg=0.1",
            "--out",
            &dir,
        ]);
        let page = read(format!("{dir}/index.html"));
        assert!(
            page.contains("rubbing samples") && page.contains("whirl"),
            "no whirl check in the page"
        );
        let summary = read(format!("{dir}/summary.json"));
        std::fs::remove_file(format!("{dir}/index.html")).unwrap();
        let o = wearwork(&["report", &dir]);
        assert_eq!(o.code, Some(0), "{}", o.describe());
        assert_eq!(
            page,
            read(format!("{dir}/index.html")),
            "report DIR differs"
        );
        pages.push((page, summary));
    }
    assert!(
        pages[0].1 == pages[1].1,
        "summary.json differs between 1 and 2 threads"
    );
}

/// `check --dt-check` on an analytic model: the check does not apply, exit 0.
#[test]
fn dt_check_does_not_apply_to_an_analytic_model() {
    let o = ok(&["check", &study("ishigami.yaml"), "--dt-check"]);
    assert!(
        o.stdout
            .contains("does not apply: an analytic model has no time step"),
        "{}",
        o.stdout
    );
    let o = ok(&["check", &study("ishigami.yaml"), "--dt-check", "--json"]);
    let v: Value = serde_json::from_str(&o.stdout).expect("JSON");
    assert_eq!(v["cases"][0]["applies"], false);
}

/// `check --dt-check` on a small rig study: the same 8 samples at dt and dt/2, the mean
/// and quantile shifts finite and not all 0 (the kernel's result depends on the step),
/// each inside its interval, words for each; the text says the same; bad options exit 2.
#[test]
fn dt_check_measures_the_shift_of_a_rig_study() {
    let o = ok(&[
        "check",
        &small(),
        "--dt-check",
        "--dt-samples",
        "8",
        "--json",
    ]);
    let v: Value = serde_json::from_str(&o.stdout).expect("JSON");
    let c = &v["cases"][0];
    assert_eq!(c["case"], "c1");
    assert_eq!(c["applies"], true);
    assert_eq!(c["samples"], 8);
    assert_eq!(c["dt_s"], 3.0e-5);
    let check = &c["check"];
    assert_eq!(check["pairs"], 8, "{}", o.stdout);
    let shifts = check["shifts"].as_array().expect("shifts");
    assert_eq!(shifts.len(), 4);
    let mut nonzero = false;
    for s in shifts {
        let d = s["shift_pct"].as_f64().expect("a finite shift");
        let (lo, hi) = (
            s["interval_pct"][0].as_f64().unwrap(),
            s["interval_pct"][1].as_f64().unwrap(),
        );
        assert!(d.is_finite() && lo <= hi, "{s}");
        nonzero |= d != 0.0;
    }
    assert!(nonzero, "every shift is exactly 0: {}", o.stdout);
    let words = c["conclusions"].as_array().unwrap();
    assert_eq!(words.len(), 5, "{}", o.stdout);
    assert!(words[0].as_str().unwrap().starts_with("the mean moves"));
    // the text: the check's lines, then the step check
    let t = ok(&["check", &small(), "--dt-check", "--dt-samples", "8"]);
    assert!(t.stdout.contains("is valid"), "{}", t.stdout);
    assert!(
        t.stdout.contains("step check: 8 samples per case"),
        "{}",
        t.stdout
    );
    assert!(
        t.stdout.contains(words[0].as_str().unwrap()),
        "{}",
        t.stdout
    );
    assert!(!t.stdout.contains("NaN") && !t.stdout.contains("inf "));
    // the bottom line: last, the verdict first, then the mean shift; the same in the JSON
    let b = &v["bottom_line"];
    assert_eq!(b["applies"], true);
    assert!(b["verdict_same"].is_boolean(), "{b}");
    assert_eq!(
        b["scorecard_rows"],
        Value::Null,
        "small.yaml has no expect:"
    );
    assert_eq!(b["mean_shifts"][0]["case"], "c1");
    let line = b["text"].as_str().unwrap();
    assert!(line.starts_with("bottom line: the verdict "), "{line}");
    assert!(line.contains("on the 8 pilot samples per case"), "{line}");
    assert!(line.contains("c1: W̄'s mean moves "), "{line}");
    assert_eq!(t.stdout.lines().last(), Some(line), "{}", t.stdout);
    bad_input(&["check", &small(), "--dt-check", "--dt-samples", "1"]);
    bad_input(&["check", &small(), "--json"]);
    bad_input(&["check", &small(), "--dt-samples", "8"]);
}

/// `bench --large N`: the large-M row with its times, peak memory and pass/fail.
#[test]
fn bench_large_reports_the_tail_after_the_last_sample() {
    let o = ok(&[
        "bench",
        &small(),
        "--quick",
        "--kernel-only",
        "--large",
        "64",
        "--json",
    ]);
    let b: Value = serde_json::from_str(&o.stdout).expect("JSON");
    let l = &b["large"];
    assert_eq!(l["samples"], 64, "{}", o.stdout);
    assert_eq!(l["case"], "c1");
    for k in ["run_s", "statistics_s", "report_s", "after_last_sample_s"] {
        let x = l[k].as_f64().unwrap_or(f64::NAN);
        assert!(x > 0.0 && x.is_finite(), "{k} = {}", l[k]);
    }
    let sum = l["statistics_s"].as_f64().unwrap() + l["report_s"].as_f64().unwrap();
    assert!((sum - l["after_last_sample_s"].as_f64().unwrap()).abs() < 1e-9);
    assert!(l["run_s"].as_f64().unwrap() >= l["statistics_s"].as_f64().unwrap());
    assert!(l["pass"].is_boolean());
}
