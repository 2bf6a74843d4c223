//! `wearwork compare A B`: a run against itself and against a re-run moves nothing
//! (exit 0); a run with μ changed moves W̄ with the sign the samples have (checked on the
//! two samples.csv files here), its tests are significant (exit 1) and the study diff
//! lists exactly that key; runs with other seeds are compared unpaired; bad input is
//! exit 2 with a message naming what is wrong.

use crate::support::*;
use serde_json::Value;
use std::path::Path;

/// Run tests/fixtures/small.yaml with 40 samples into `out`, with extra arguments.
fn run_small(out: &str, extra: &[&str]) {
    let s = small();
    let mut args = vec!["run", s.as_str(), "--samples", "40", "--out", out];
    args.extend_from_slice(extra);
    ok(&args);
}

/// The W̄ column (mW) of a case's samples.csv, by sample index.
fn wbar(dir: &str, case: &str) -> Vec<(u64, f64)> {
    SamplesCsv::of(dir, case).indexed("wbar_mw")
}

fn check_page(dir: &str) -> String {
    let html = read(Path::new(dir).join("index.html"));
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(
        !html.contains("NaN") && !html.contains("inf "),
        "NaN in the page"
    );
    let figures = svgs(&html);
    assert!(!figures.is_empty(), "no figure");
    for f in figures {
        is_well_formed(f).unwrap();
    }
    html
}

#[test]
fn a_run_compared_with_itself_or_a_rerun_moves_nothing() {
    let t = Scratch::new("compare-self");
    let (a, a2) = (t.at("a"), t.at("a2"));
    run_small(&a, &[]);
    run_small(&a2, &["--threads", "1"]);
    for (other, out) in [(&a, t.at("self")), (&a2, t.at("rerun"))] {
        let o = ok(&["compare", &a, other, "--out", &out]);
        assert!(
            o.stdout.contains("study as run: identical"),
            "{}",
            o.describe()
        );
        assert!(o.stdout.contains("changed: nothing"), "{}", o.describe());
        assert!(
            o.stdout.contains("Nothing moved at level 0.01"),
            "{}",
            o.describe()
        );
        let j = read_json(Path::new(&out).join("compare.json"));
        assert_eq!(j["moved"], false);
        assert_eq!(j["study_diff"], Value::Array(vec![]));
        assert_eq!(j["changes"], Value::Array(vec![]));
        let c = &j["cases"][0];
        assert_eq!(c["pairing"]["paired"], true, "{c}");
        assert_eq!(c["ks"]["statistic"], 0.0);
        assert_eq!(c["ks"]["p_value"], 1.0);
        assert_eq!(c["paired_test"]["p_value"], 1.0);
        for s in c["paired_shifts"].as_array().unwrap() {
            assert_eq!(s["shift"], 0.0, "{s}");
        }
        let html = check_page(&out);
        assert!(html.contains("Nothing moved at level 0.01"));
        assert!(html.contains("The two studies as run are identical"));
    }
}

#[test]
fn mu_shifted_moves_wbar_with_its_sign_and_lists_the_key() {
    let t = Scratch::new("compare-mu");
    let (a, b, out) = (t.at("a"), t.at("b"), t.at("cmp"));
    run_small(&a, &[]);
    run_small(&b, &["--set", "friction.mu=0.3"]);
    let o = wearwork(&["compare", &a, &b, "--out", &out]);
    assert_eq!(o.code, Some(1), "{}", o.describe());
    assert!(
        o.stdout.contains("friction.mu: 0.2 → 0.3"),
        "{}",
        o.describe()
    );
    assert!(o.stdout.contains("Something moved"), "{}", o.describe());
    let j = read_json(Path::new(&out).join("compare.json"));
    assert_eq!(j["moved"], true);
    // exactly the key that was changed
    let diff = j["study_diff"].as_array().unwrap();
    assert_eq!(diff.len(), 1, "{diff:?}");
    assert_eq!(diff[0]["path"], "friction.mu");
    assert_eq!(diff[0]["kind"], "changed");
    assert_eq!(
        (diff[0]["old"].as_str(), diff[0]["new"].as_str()),
        (Some("0.2"), Some("0.3"))
    );
    // the sign and size of the shift, computed here from the two samples.csv files
    let (wa, wb) = (wbar(&a, "c1"), wbar(&b, "c1"));
    assert_eq!(wa.len(), 40);
    let ids: Vec<u64> = wa.iter().map(|x| x.0).collect();
    assert_eq!(ids, wb.iter().map(|x| x.0).collect::<Vec<_>>());
    let mean = |w: &[(u64, f64)]| w.iter().map(|x| x.1).sum::<f64>() / w.len() as f64;
    let shift = mean(&wb) - mean(&wa);
    assert!(
        shift.abs() > 1.0,
        "μ 0.2 → 0.3 should move W̄ by more than 1 mW: {shift}"
    );
    let c = &j["cases"][0];
    assert_eq!(c["pairing"]["paired"], true, "{c}");
    let level = j["test_level"].as_f64().unwrap();
    assert!((level - 0.01 / j["tests"].as_f64().unwrap()).abs() < 1e-15);
    assert!(c["ks"]["p_value"].as_f64().unwrap() < level, "{c}");
    assert!(c["paired_test"]["p_value"].as_f64().unwrap() < level, "{c}");
    for key in ["shifts", "paired_shifts"] {
        let m = c[key]
            .as_array()
            .unwrap()
            .iter()
            .find(|s| s["statistic"] == "mean")
            .unwrap();
        let got = m["shift"].as_f64().unwrap();
        assert!(
            (got - shift).abs() <= 1e-9 * shift.abs(),
            "{key}: {got} vs {shift}"
        );
        // the interval holds the estimate and has the same sign: the shift is real
        let (lo, hi) = (m["lo"].as_f64().unwrap(), m["hi"].as_f64().unwrap());
        assert!(lo <= got && got <= hi, "{m}");
        assert!(lo * shift > 0.0 && hi * shift > 0.0, "{m}");
    }
    // the changes that count: the W̄ tests
    let counted: Vec<&Value> = j["changes"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|x| x["counts"] == true)
        .collect();
    assert!(
        counted.iter().any(|x| x["what"] == "the distribution of W̄"),
        "{counted:?}"
    );
    assert!(
        counted.iter().any(|x| x["what"] == "W̄ sample by sample"),
        "{counted:?}"
    );
    let html = check_page(&out);
    assert!(html.contains("<code>friction.mu</code>"));
    assert!(html.contains("Something moved"));
    // --json prints compare.json
    let o = wearwork(&["compare", &a, &b, "--out", &out, "--json"]);
    assert_eq!(o.code, Some(1), "{}", o.describe());
    assert_eq!(stdout_json(&o), j);
}

#[test]
fn runs_with_other_seeds_are_compared_unpaired() {
    let t = Scratch::new("compare-seed");
    let (a, b, out) = (t.at("a"), t.at("b"), t.at("cmp"));
    run_small(&a, &[]);
    run_small(&b, &["--set", "sampling.seed=5"]);
    let o = wearwork(&["compare", &a, &b, "--out", &out, "--level", "0.05"]);
    assert!(matches!(o.code, Some(0 | 1)), "{}", o.describe());
    let j = read_json(Path::new(&out).join("compare.json"));
    let diff = j["study_diff"].as_array().unwrap();
    assert_eq!(diff.len(), 1, "{diff:?}");
    assert_eq!(diff[0]["path"], "sampling.seed");
    let c = &j["cases"][0];
    assert_eq!(c["pairing"]["paired"], false);
    assert_eq!(c["pairing"]["reason"], "the seeds differ (0 and 5)");
    assert_eq!(c["paired_test"], Value::Null);
    assert_eq!(c["paired_shifts"], Value::Array(vec![]));
    assert_eq!(j["level"], 0.05);
    assert!(
        o.stdout.contains("not paired (the seeds differ (0 and 5))"),
        "{}",
        o.describe()
    );
}

#[test]
fn bad_input_is_exit_2_with_its_reason() {
    let t = Scratch::new("compare-bad");
    let (a, shard, other) = (t.at("a"), t.at("shard"), t.at("other"));
    run_small(&a, &[]);
    let s = small();
    ok(&[
        "run",
        &s,
        "--samples",
        "8",
        "--shard",
        "0/2",
        "--out",
        &shard,
    ]);
    // the same study with its case renamed: no case in common
    let renamed = StudyVariant::small()
        .edit_all("- name: c1", "- name: c9")
        .write(&t, "renamed.yaml");
    ok(&["run", &renamed, "--samples", "8", "--out", &other]);
    let empty = t.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let empty = empty.display().to_string();
    let out = t.at("cmp");
    for (args, fragment) in [
        (
            vec!["compare", &a, &empty, "--out", &out],
            "is not a wearwork run folder",
        ),
        (
            vec!["compare", &shard, &a, "--out", &out],
            "holds one shard of a run",
        ),
        (
            vec!["compare", &a, &other, "--out", &out],
            "have no case in common",
        ),
        (vec!["compare", &a, &a, "--out", &a], "is a run folder"),
        (
            vec!["compare", &a, &a, "--level", "0", "--out", &out],
            "--level",
        ),
        (
            vec!["compare", &a, &a, "--samples", "3"],
            "unexpected argument '--samples'",
        ),
    ] {
        let o = bad_input(&args);
        assert!(o.stderr.contains(fragment), "{args:?}: {}", o.describe());
        assert_eq!(o.stdout, "", "{args:?}");
    }
    assert!(!Path::new(&out).exists(), "bad input wrote {out}");
    // the run folder given as --out is untouched: its own report is still there
    assert!(read(Path::new(&a).join("index.html")).contains("small"));
}
