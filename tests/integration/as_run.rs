//! The study as run (issue 15, point 4): a run folder's `study.yaml` is the study with every
//! command-line override applied, the file as given is kept beside it as
//! `study-original.yaml`, both are hashed in summary.json, and the report says what was
//! overridden.

use crate::support::{SamplesCsv, Scratch, fixture, read, read_json, small, wearwork};
use sha2::{Digest, Sha256};
use std::path::Path;

fn sha(p: &Path) -> String {
    let d = Sha256::digest(std::fs::read(p).unwrap());
    d.iter().map(|b| format!("{b:02x}")).collect()
}

/// A run with overrides of a study value (`drive.r`), of the friction law and of a random
/// variable (`g`, fixed); then the saved study as run, run again with NO override, gives
/// the same samples byte for byte: it is the study that was run, not a description of it.
#[test]
fn the_saved_study_is_the_study_as_run() {
    let t = Scratch::new("as-run");
    let out = t.join("out");
    let sets = [
        "--set",
        "drive.r=0.025",
        "--set",
        "friction.model=regularized",
        "--set",
        "g=0.9e-3",
    ];
    let mut args = vec!["run", "--samples", "4", "--out", out.to_str().unwrap()];
    let study_file = small();
    args.insert(1, &study_file);
    args.extend(sets);
    let o = wearwork(&args);
    assert!(o.status.success(), "{}", o.describe());

    // the file as given, byte for byte, beside the study as run
    assert_eq!(
        std::fs::read(out.join("study-original.yaml")).unwrap(),
        std::fs::read(&study_file).unwrap()
    );
    let as_run = read(out.join("study.yaml"));
    assert!(as_run.starts_with("# The study as run: small.yaml with --set drive.r=0.025"));
    let doc: serde_yaml::Value = serde_yaml::from_str(&as_run).unwrap();
    assert_eq!(doc["drive"]["r"].as_f64(), Some(0.025));
    assert_eq!(doc["friction"]["model"].as_str(), Some("regularized"));
    assert_eq!(doc["support"]["gap"].as_f64(), Some(0.9e-3));
    // g is fixed in its place (so f draws the same values as without the override); f
    // still is drawn
    for c in doc["cases"].as_sequence().unwrap() {
        assert_eq!(c["random"]["g"]["fixed"].as_f64(), Some(0.9e-3), "{c:?}");
        assert!(c["random"]["f"].get("uniform").is_some(), "{c:?}");
    }

    // both hashed, each of its own file
    let summary = read_json(out.join("summary.json"));
    assert_eq!(
        summary["study_sha256"].as_str().unwrap(),
        sha(&out.join("study-original.yaml"))
    );
    assert_eq!(
        summary["study_as_run_sha256"].as_str().unwrap(),
        sha(&out.join("study.yaml"))
    );
    assert_ne!(summary["study_sha256"], summary["study_as_run_sha256"]);

    // the report says what was overridden, and links both files
    let html = read(out.join("index.html"));
    let header = &html[..html.find("id=\"study\"").unwrap()];
    assert!(
        header.contains("Run with command-line overrides:")
            && header.contains("drive.r=0.025 friction.model=regularized g=0.9e-3"),
        "the header does not list the overrides"
    );
    assert!(html.contains("href=\"study-original.yaml\"") && html.contains("href=\"study.yaml\""));
    assert!(html.contains(summary["study_as_run_sha256"].as_str().unwrap()));

    // the study as run is a valid study, and run with no override it is the same run
    let again = t.join("again");
    let o = wearwork(&[
        "run",
        out.join("study.yaml").to_str().unwrap(),
        "--samples",
        "4",
        "--out",
        again.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", o.describe());
    assert_eq!(
        read(out.join("c1/samples.csv")),
        read(again.join("c1/samples.csv")),
        "the study as run, run without overrides, gives other samples"
    );
    // a re-rendered report is the run's report (the report reads the study as run)
    let first = read(out.join("index.html"));
    let o = wearwork(&["report", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", o.describe());
    assert_eq!(first, read(out.join("index.html")));
}

/// Without overrides the header says nothing of them and the study as run says so.
#[test]
fn a_run_without_overrides_says_so() {
    let t = Scratch::new("as-run-none");
    let out = t.join("out");
    let study_file = small();
    let o = wearwork(&[
        "run",
        &study_file,
        "--samples",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", o.describe());
    let as_run = read(out.join("study.yaml"));
    assert!(as_run.starts_with("# The study as run: small.yaml with no command-line override"));
    let html = read(out.join("index.html"));
    assert!(!html.contains("Run with command-line overrides"));
}

/// Shards of a run with overrides merge into a folder with both files and both hashes.
#[test]
fn a_merged_run_keeps_both_studies() {
    let t = Scratch::new("as-run-merge");
    let study_file = small();
    let mut dirs = Vec::new();
    for i in 0..2 {
        let d = t.join(&format!("s{i}"));
        let shard = format!("{i}/2");
        let o = wearwork(&[
            "run",
            &study_file,
            "--samples",
            "4",
            "--shard",
            &shard,
            "--set",
            "drive.r=0.025",
            "--out",
            d.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", o.describe());
        dirs.push(d);
    }
    let merged = t.join("merged");
    let o = wearwork(&[
        "merge",
        dirs[0].to_str().unwrap(),
        dirs[1].to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", o.describe());
    assert_eq!(
        read(merged.join("study.yaml")),
        read(dirs[0].join("study.yaml"))
    );
    assert_eq!(
        std::fs::read(merged.join("study-original.yaml")).unwrap(),
        std::fs::read(&study_file).unwrap()
    );
    let s = read_json(merged.join("summary.json"));
    assert_eq!(
        s["study_as_run_sha256"].as_str().unwrap(),
        sha(&merged.join("study.yaml"))
    );
    let html = read(merged.join("index.html"));
    assert!(html.contains("Run with command-line overrides:"));
}

/// Fixing a sweep's axis on the command line would make every grid point the same point:
/// refused before anything runs, naming the sweep.
#[test]
fn fixing_a_sweep_axis_is_refused() {
    let t = Scratch::new("as-run-sweep");
    let out = t.join("out");
    let o = wearwork(&[
        "run",
        &fixture("expect/sweep.yaml"),
        "--samples",
        "2",
        "--set",
        "m1=6e-3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.code, Some(2), "{}", o.describe());
    assert!(
        o.stderr
            .contains("error: --set m1=0.006: `m1` is an axis of sweep `fm`"),
        "{}",
        o.stderr
    );
    assert!(!out.join("study.yaml").exists());
}

/// A random variable fixed on the command line keeps its design dimension: the other
/// variables draw the same values, sample by sample, as in the run without the override
/// (the two runs compare pairwise), and the fixed column holds the value.
#[test]
fn fixing_a_variable_leaves_the_other_draws_alone() {
    let t = Scratch::new("as-run-paired");
    let study_file = small();
    let column = |dir: &Path, name: &str| -> Vec<String> {
        let csv = SamplesCsv::of(dir, "c1");
        csv.column(name).into_iter().map(String::from).collect()
    };
    let plain = t.join("plain");
    let fixed = t.join("fixed");
    for (dir, extra) in [(&plain, None), (&fixed, Some("g=0.9e-3"))] {
        let mut args = vec![
            "run",
            study_file.as_str(),
            "--samples",
            "4",
            "--out",
            dir.to_str().unwrap(),
        ];
        if let Some(s) = extra {
            args.extend(["--set", s]);
        }
        let o = wearwork(&args);
        assert!(o.status.success(), "{}", o.describe());
    }
    assert_eq!(column(&plain, "f_hz"), column(&fixed, "f_hz"));
    let g = column(&fixed, "g_mm");
    assert_eq!(g.len(), 4);
    assert!(
        g.iter().all(|x| x.parse::<f64>().unwrap() == 0.9e-3 * 1e3),
        "{g:?}"
    );
    assert_ne!(column(&plain, "g_mm"), g);
}
