//! `wearwork run` and `wearwork merge`: determinism across threads and shards, resume
//! after a crash (test hook and a real SIGKILL), damaged journals, refused resumes, input
//! errors, failed samples and silent progress output.
//!
//! Fixtures: `tests/fixtures/small.yaml` (2 s per sample, a few ms of CPU) and
//! `tests/fixtures/failing.yaml` (a copy where about half of the samples diverge).
//! Every test writes into its own folder under the system temporary folder, named by the
//! process id and the test name, removed when the test ends.

use crate::support::{
    FIXTURES, SamplesCsv, Scratch, StudyVariant, assert_same_run, bad_input_limited, command,
    computed, crashed, csv_path, data_rows, indices, ok_silent, read, read_json, small, wearwork,
};
use std::fs;
use std::path::Path;
use std::process::Stdio;
use std::time::{Duration, Instant};

/// (1) The thread count changes nothing, for each design; `--set sampling.design=…` is
/// accepted and really selects the design.
#[test]
fn threads_do_not_change_results() {
    let t = Scratch::new("threads");
    let s = small();
    let mut csvs = Vec::new();
    for design in ["mc", "sobol", "lhs"] {
        let set = format!("sampling.design={design}");
        let one = t.at(&format!("{design}-1"));
        let two = t.at(&format!("{design}-2"));
        for (dir, threads) in [(&one, "1"), (&two, "2")] {
            let o = ok_silent(&[
                "run",
                &s,
                "--samples",
                "48",
                "--threads",
                threads,
                "--set",
                &set,
                "--out",
                dir,
            ]);
            assert_eq!(computed(&o), 48, "{}", o.describe());
        }
        assert_same_run(&one, &two);
        let id = read_json(Path::new(&one).join("c1/run.json"));
        assert_eq!(id["design"], design, "run.json: {id}");
        assert_eq!(id["overrides"], serde_json::json!([set]), "run.json: {id}");
        let summary = read_json(Path::new(&one).join("summary.json"));
        assert_eq!(summary["cases"][0]["design"], design);
        assert_eq!(summary["cases"][0]["done"], 48);
        assert_eq!(indices(&csv_path(&one)), (0..48).collect::<Vec<u64>>());
        csvs.push(read(csv_path(&one)));
    }
    // the three designs give three different sets of inputs
    assert_ne!(csvs[0], csvs[1], "sobol gave the MC samples");
    assert_ne!(csvs[0], csvs[2], "lhs gave the MC samples");
    assert_ne!(csvs[1], csvs[2], "lhs gave the Sobol samples");
}

/// Cases overlap on the pool (the next case starts when a worker would wait for the
/// other's last batch), so a short case after a long one can finish first: the summary
/// still lists the cases in the study's order, with their own counts, the same on 1 and 2
/// threads, and each case's samples.csv is its own.
#[test]
fn a_short_case_after_a_long_one_keeps_the_case_order() {
    let t = Scratch::new("overlap");
    let study = StudyVariant::small()
        .edit(
            "cases:\n",
            "cases:\n  - name: long\n    set:\n      sampling.samples: 80\n    random:\n      f: {uniform: {min: 15.65, max: 16.15}}\n  - name: short\n    set:\n      sampling.samples: 1\n    random:\n      f: {uniform: {min: 15.65, max: 16.15}}\n",
        )
        .write(&t, "overlap.yaml");
    let mut summaries = Vec::new();
    for threads in ["1", "2"] {
        let out = t.at(&format!("out-{threads}"));
        ok_silent(&["run", &study, "--threads", threads, "--out", &out]);
        let summary = read_json(Path::new(&out).join("summary.json"));
        let names: Vec<&str> = summary["cases"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c["name"].as_str().unwrap())
            .collect();
        assert_eq!(names, ["long", "short", "c1"], "{threads} threads");
        let done: Vec<u64> = summary["cases"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c["done"].as_u64().unwrap())
            .collect();
        assert_eq!(done[..2], [80, 1], "{threads} threads");
        for (case, n) in [("long", 80), ("short", 1)] {
            let csv = Path::new(&out).join(case).join("samples.csv");
            assert_eq!(indices(&csv), (0..n).collect::<Vec<u64>>(), "{case}");
        }
        summaries.push(read(Path::new(&out).join("summary.json")));
    }
    assert_eq!(summaries[0], summaries[1]);
}

/// (2) Three shards, merged (in any order), give the unsharded run's files; each shard holds
/// exactly its own indices. LHS too (its design depends on the total sample count).
#[test]
fn shards_merge_into_the_unsharded_run() {
    let t = Scratch::new("shards");
    let s = small();
    for design in ["mc", "sobol", "lhs", "saltelli"] {
        let set = format!("sampling.design={design}");
        // a Saltelli run of 30 base points has 30·(d + 2) = 120 rows (d = 2 variables)
        let rows: u64 = if design == "saltelli" { 120 } else { 30 };
        let whole = t.at(&format!("{design}-whole"));
        ok_silent(&[
            "run",
            &s,
            "--samples",
            "30",
            "--threads",
            "2",
            "--set",
            &set,
            "--out",
            &whole,
        ]);
        let shards: Vec<String> = (0..3)
            .map(|i| t.at(&format!("{design}-shard{i}")))
            .collect();
        for (i, dir) in shards.iter().enumerate() {
            let shard = format!("{i}/3");
            let threads = if i == 1 { "1" } else { "2" };
            let o = ok_silent(&[
                "run",
                &s,
                "--samples",
                "30",
                "--threads",
                threads,
                "--set",
                &set,
                "--shard",
                &shard,
                "--out",
                dir,
            ]);
            assert_eq!(computed(&o), rows / 3, "{}", o.describe());
            let want: Vec<u64> = (0..rows).filter(|k| k % 3 == i as u64).collect();
            assert_eq!(indices(&csv_path(dir)), want, "shard {shard}");
            let id = read_json(Path::new(dir).join("c1/run.json"));
            assert_eq!(
                id["shard"],
                serde_json::json!({"index": i, "count": 3}),
                "{id}"
            );
            let summary = read_json(Path::new(dir).join("summary.json"));
            assert_eq!(summary["cases"][0]["done"], rows / 3, "{summary}");
            assert_eq!(summary["cases"][0]["samples"], rows, "{summary}");
        }
        let merged = t.at(&format!("{design}-merged"));
        ok_silent(&[
            "merge", &shards[0], &shards[1], &shards[2], "--out", &merged,
        ]);
        assert_same_run(&whole, &merged);
        let reordered = t.at(&format!("{design}-merged-201"));
        ok_silent(&[
            "merge", &shards[2], &shards[0], &shards[1], "--out", &reordered,
        ]);
        assert_same_run(&whole, &reordered);
        // a shard missing: refused
        let o = bad_input_limited(&[
            "merge",
            &shards[0],
            &shards[2],
            "--out",
            &t.at(&format!("{design}-partial")),
        ]);
        assert!(o.stderr.contains("missing"), "{}", o.describe());
    }
}

/// (3) Crash after the 7th row (test hook): the rows are kept, a plain rerun is refused, the
/// resume computes only the missing samples and ends with the uninterrupted run's files.
#[test]
fn resume_after_abort_hook() {
    let t = Scratch::new("abort");
    let s = small();
    let (dir, reference) = (t.at("crashed"), t.at("reference"));
    let args = [
        "run",
        &s,
        "--samples",
        "40",
        "--threads",
        "2",
        "--out",
        &dir,
    ];
    crashed(&args, 7);
    let saved = data_rows(&csv_path(&dir)).len() as u64;
    assert!((7..40).contains(&saved), "{saved} rows saved");
    assert!(!Path::new(&dir).join("summary.json").exists());

    let before = read(csv_path(&dir));
    let o = bad_input_limited(&args);
    assert!(o.stderr.contains("--resume"), "{}", o.describe());
    assert_eq!(
        read(csv_path(&dir)),
        before,
        "the refused run changed samples.csv"
    );

    let mut resume = args.to_vec();
    resume.push("--resume");
    let o = ok_silent(&resume);
    assert_eq!(computed(&o), 40 - saved, "{}", o.describe());
    ok_silent(&[
        "run",
        &s,
        "--samples",
        "40",
        "--threads",
        "1",
        "--out",
        &reference,
    ]);
    assert_same_run(&dir, &reference);

    // resuming a finished run computes nothing and changes nothing
    let o = ok_silent(&resume);
    assert_eq!(computed(&o), 0, "{}", o.describe());
    assert_same_run(&dir, &reference);
}

/// (4) A real SIGKILL while the samples are being written, then `--resume`.
#[test]
fn resume_after_sigkill() {
    let t = Scratch::new("sigkill");
    let s = small();
    let dir = t.at("killed");
    let csv = csv_path(&dir);
    let mut samples = 200u64;
    let saved = loop {
        let _ = fs::remove_dir_all(&dir);
        let n = samples.to_string();
        let mut child = command(&["run", &s, "--samples", &n, "--threads", "1", "--out", &dir])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("cannot start wearwork");
        let t0 = Instant::now();
        let mut exited = false;
        loop {
            if child.try_wait().expect("try_wait").is_some() {
                exited = true;
                break;
            }
            if fs::read(&csv).is_ok_and(|b| b.iter().filter(|&&c| c == b'\n').count() > 5) {
                break;
            }
            if t0.elapsed() > Duration::from_secs(20) {
                let _ = child.kill();
                let _ = child.wait();
                panic!("no 5 rows in {} after 20 s", csv.display());
            }
            std::thread::sleep(Duration::from_millis(2));
        }
        if !exited {
            child.kill().expect("cannot kill wearwork");
            let status = child.wait().expect("wait");
            assert!(!status.success(), "{status}");
        }
        let saved = data_rows(&csv).len() as u64;
        // really interrupted: some samples missing and no summary written
        if !exited && saved < samples && !Path::new(&dir).join("summary.json").exists() {
            break saved;
        }
        samples *= 2;
        assert!(
            samples <= 6400,
            "the run always finished before it could be killed"
        );
    };
    assert!(saved >= 5, "{saved} rows");
    let n = samples.to_string();
    let o = ok_silent(&[
        "run",
        &s,
        "--samples",
        &n,
        "--threads",
        "2",
        "--out",
        &dir,
        "--resume",
    ]);
    assert_eq!(computed(&o), samples - saved, "{}", o.describe());
    let reference = t.at("reference");
    ok_silent(&[
        "run",
        &s,
        "--samples",
        &n,
        "--threads",
        "2",
        "--out",
        &reference,
    ]);
    assert_same_run(&dir, &reference);
}

/// (5a) A last line cut short (an interrupted write) is dropped and its sample runs again.
#[test]
fn resume_drops_a_cut_last_line() {
    let t = Scratch::new("cut");
    let s = small();
    let dir = t.at("cut");
    let args = [
        "run",
        &s,
        "--samples",
        "30",
        "--threads",
        "1",
        "--out",
        &dir,
    ];
    crashed(&args, 7);
    let csv = csv_path(&dir);
    let bytes = fs::read(&csv).unwrap();
    assert_eq!(bytes.last(), Some(&b'\n'));
    let body = &bytes[..bytes.len() - 1];
    let last_start = body.iter().rposition(|&c| c == b'\n').unwrap() + 1;
    let cut = last_start + (bytes.len() - last_start) / 2;
    fs::write(&csv, &bytes[..cut]).unwrap();
    let saved = data_rows(&csv).len() as u64;
    assert_eq!(saved, 6, "7 rows, the last one cut");

    let o = ok_silent(&[
        "run",
        &s,
        "--samples",
        "30",
        "--threads",
        "2",
        "--out",
        &dir,
        "--resume",
    ]);
    assert_eq!(computed(&o), 30 - saved, "{}", o.describe());
    let reference = t.at("reference");
    ok_silent(&[
        "run",
        &s,
        "--samples",
        "30",
        "--threads",
        "2",
        "--out",
        &reference,
    ]);
    assert_same_run(&dir, &reference);
}

/// (5b) A damaged line that is not the last one is refused with its line number, and the
/// file is left as it is.
#[test]
fn resume_refuses_a_corrupt_middle_line() {
    let t = Scratch::new("corrupt");
    let s = small();
    let dir = t.at("corrupt");
    let args = [
        "run",
        &s,
        "--samples",
        "30",
        "--threads",
        "1",
        "--out",
        &dir,
    ];
    crashed(&args, 7);
    let csv = csv_path(&dir);
    let text = read(&csv);
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let mut fields: Vec<&str> = lines[2].split(',').collect();
    fields[1] = "abc"; // the input `f` of the second data row (line 3)
    lines[2] = fields.join(",");
    let damaged = lines.join("\n") + "\n";
    fs::write(&csv, &damaged).unwrap();

    let mut resume = args.to_vec();
    resume.push("--resume");
    let o = bad_input_limited(&resume);
    assert!(o.stderr.contains("samples.csv:3:"), "{}", o.describe());
    assert!(o.stderr.contains("abc"), "{}", o.describe());
    assert_eq!(
        read(&csv),
        damaged,
        "the refused resume changed samples.csv"
    );
}

/// (6) A resume is refused when the saved samples belong to another run: the study file
/// changed, another sample count, another design. The saved work stays usable.
#[test]
fn resume_refuses_another_run() {
    let t = Scratch::new("other-run");
    let study = t.at("study.yaml");
    fs::copy(small(), &study).unwrap();
    let dir = t.at("out");
    let args = [
        "run",
        &study,
        "--samples",
        "30",
        "--threads",
        "1",
        "--out",
        &dir,
        "--resume",
    ];
    crashed(&args[..8], 5);
    let csv_before = read(csv_path(&dir));

    // another sample count
    let o = bad_input_limited(&[
        "run",
        &study,
        "--samples",
        "31",
        "--threads",
        "1",
        "--out",
        &dir,
        "--resume",
    ]);
    assert!(o.stderr.contains("sample count"), "{}", o.describe());
    assert!(o.stderr.contains("31"), "{}", o.describe());
    // another design
    let o = bad_input_limited(&[
        "run",
        &study,
        "--samples",
        "30",
        "--threads",
        "1",
        "--set",
        "sampling.design=lhs",
        "--out",
        &dir,
        "--resume",
    ]);
    assert!(o.stderr.contains("design"), "{}", o.describe());
    assert_eq!(read(csv_path(&dir)), csv_before);

    // the study file edited (its description): refused, then accepted once restored
    let original = read(Path::new(&study));
    let edited = StudyVariant::of(&study)
        .edit("name: small\n", "name: small\ndescription: edited copy\n")
        .text()
        .to_string();
    assert_ne!(edited, original);
    fs::write(&study, &edited).unwrap();
    ok_silent(&["check", &study]);
    let o = bad_input_limited(&args);
    assert!(
        o.stderr.contains("SHA-256") || o.stderr.contains("another run"),
        "{}",
        o.describe()
    );
    assert_eq!(read(csv_path(&dir)), csv_before);

    fs::write(&study, &original).unwrap();
    let saved = data_rows(&csv_path(&dir)).len() as u64;
    let o = ok_silent(&args);
    assert_eq!(computed(&o), 30 - saved, "{}", o.describe());
    let reference = t.at("reference");
    ok_silent(&[
        "run",
        &study,
        "--samples",
        "30",
        "--threads",
        "2",
        "--out",
        &reference,
    ]);
    assert_same_run(&dir, &reference);
}

/// (7a) Bad command-line values: exit 2, a message naming the value, nothing written.
#[test]
fn bad_run_arguments_exit_2() {
    let t = Scratch::new("bad-args");
    let s = small();
    let cases: [(&[&str], &str); 7] = [
        (&["--samples", "0"], "--samples 0"),
        (&["--samples", "100000000000"], "--samples 100000000000"),
        (
            &["--set", "sampling.design=sobol", "--samples", "70000"],
            "2^16",
        ),
        (&["--shard", "3/2"], "--shard 3/2"),
        (&["--shard", "0/0"], "--shard 0/0"),
        (&["--shard", "x"], "--shard x"),
        (&["--threads", "0"], "--threads 0"),
    ];
    for (k, (extra, needle)) in cases.iter().enumerate() {
        let dir = t.at(&format!("out{k}"));
        let mut args = vec!["run", s.as_str(), "--out", dir.as_str()];
        if !extra.contains(&"--threads") {
            args.extend(["--threads", "1"]);
        }
        args.extend(extra.iter());
        let o = bad_input_limited(&args);
        assert!(
            o.stderr.contains(needle),
            "wearwork {args:?}: {}",
            o.describe()
        );
        assert!(!Path::new(&dir).exists(), "wearwork {args:?} created {dir}");
    }
}

/// (7b) Shards of two different studies (another name, or the same name with another text)
/// are not merged.
#[test]
fn merge_refuses_shards_of_different_studies() {
    let t = Scratch::new("merge-studies");
    let s = small();
    let renamed = StudyVariant::small()
        .edit("name: small\n", "name: small_b\n")
        .write(&t, "renamed.yaml");
    let described = StudyVariant::small()
        .edit("name: small\n", "name: small\ndescription: another\n")
        .write(&t, "described.yaml");

    let a0 = t.at("a0");
    ok_silent(&[
        "run",
        &s,
        "--samples",
        "6",
        "--threads",
        "1",
        "--shard",
        "0/2",
        "--out",
        &a0,
    ]);
    for (study, name, needle) in [
        (&renamed, "renamed", "the study differs"),
        (&described, "described", "SHA-256 differs"),
    ] {
        let b1 = t.at(&format!("{name}1"));
        ok_silent(&[
            "run",
            study,
            "--samples",
            "6",
            "--threads",
            "1",
            "--shard",
            "1/2",
            "--out",
            &b1,
        ]);
        let merged = t.at(&format!("merged-{name}"));
        let o = bad_input_limited(&["merge", &a0, &b1, "--out", &merged]);
        assert!(o.stderr.contains(needle), "{}", o.describe());
        assert!(!Path::new(&merged).join("summary.json").exists());
    }
}

/// (8) Failed samples are recorded (empty outputs, quoted error), the run goes on and the
/// summary counts them; W̄ statistics come from the successful samples only. A resume
/// reads the failed rows back unchanged.
#[test]
fn failed_samples_are_recorded() {
    let t = Scratch::new("failing");
    let f = format!("{FIXTURES}/failing.yaml");
    ok_silent(&["check", &f]);
    let dir = t.at("out");
    let o = ok_silent(&[
        "run",
        &f,
        "--samples",
        "40",
        "--threads",
        "2",
        "--out",
        &dir,
    ]);
    assert_eq!(computed(&o), 40);

    let summary = read_json(Path::new(&dir).join("summary.json"));
    let case = &summary["cases"][0];
    let failed = case["failed"].as_u64().expect("failed");
    assert!(
        failed > 0 && failed < 40,
        "failed = {failed}: tune tests/fixtures/failing.yaml"
    );
    assert_eq!(case["done"], 40);

    let csv = SamplesCsv::read(csv_path(&dir));
    let (w, err) = (csv.col("wbar_mw"), csv.col("error"));
    assert_eq!(err, csv.header.len() - 1);
    let mut n_failed = 0;
    let mut wbar = Vec::new();
    for fields in &csv.rows {
        let line = fields.join(",");
        if fields[err].is_empty() {
            wbar.push(fields[w].parse::<f64>().expect("wbar_mw"));
        } else {
            n_failed += 1;
            assert_eq!(fields[w], "", "{line}");
            assert!(
                fields[err].starts_with('"') && fields[err].ends_with('"'),
                "{line}"
            );
            assert!(fields[err].contains("diverged"), "{line}");
        }
    }
    assert_eq!(n_failed, failed, "summary.json and samples.csv disagree");
    let min = wbar.iter().copied().fold(f64::INFINITY, f64::min);
    let max = wbar.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(case["wbar_mw"]["min"].as_f64(), Some(min), "{case}");
    assert_eq!(case["wbar_mw"]["max"].as_f64(), Some(max), "{case}");

    // crash, resume: the failed rows survive the journal
    let again = t.at("resumed");
    let args = [
        "run",
        &f,
        "--samples",
        "40",
        "--threads",
        "2",
        "--out",
        &again,
    ];
    crashed(&args, 12);
    let mut resume = args.to_vec();
    resume.push("--resume");
    ok_silent(&resume);
    assert_same_run(&dir, &again);
}

/// (9) No progress output when stderr is not a terminal.
#[test]
fn progress_is_silent_without_a_terminal() {
    let t = Scratch::new("progress");
    let dir = t.at("out");
    let o = wearwork(&[
        "run",
        &small(),
        "--samples",
        "24",
        "--threads",
        "2",
        "--out",
        &dir,
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", o.describe());
    assert_eq!(o.stderr, "", "stderr of a successful run: {}", o.describe());
    assert!(o.stdout.contains("24 samples computed"), "{}", o.describe());
}

/// A run never writes over the finished samples of another study or another shard (a
/// typo in `--out`): refused with exit 2 before anything is written, naming the folder and
/// what it holds; the same study run again into its own folder still replaces it.
#[test]
fn a_run_never_overwrites_another_studys_or_shards_samples() {
    let t = Scratch::new("occupied");
    let dir = t.at("out");
    let base = ["--samples", "8", "--threads", "1", "--out", &dir];
    let run = |study: &str, extra: &[&str]| {
        let mut a = vec!["run", study];
        a.extend(base);
        a.extend(extra);
        a.into_iter().map(String::from).collect::<Vec<_>>()
    };
    let small = small();
    let a = run(&small, &[]);
    ok_silent(&a.iter().map(|s| s.as_str()).collect::<Vec<_>>());
    let before = read(csv_path(&dir));
    let summary_before = read(Path::new(&dir).join("summary.json"));

    // another study (same case name): refused, nothing written
    let other = StudyVariant::small()
        .edit("name: small", "name: other_study")
        .write(&t, "other.yaml");
    let b = run(&other, &[]);
    let o = bad_input_limited(&b.iter().map(|s| s.as_str()).collect::<Vec<_>>());
    assert!(
        o.stderr.contains("holds a run of another study") && o.stderr.contains("other_study"),
        "{}",
        o.describe()
    );
    // a shard into the unsharded run's folder: refused
    let c = run(&small, &["--shard", "1/2"]);
    let o = bad_input_limited(&c.iter().map(|s| s.as_str()).collect::<Vec<_>>());
    assert!(
        o.stderr
            .contains("holds a finished run of study `small`, unsharded (this run: shard 1/2)"),
        "{}",
        o.describe()
    );
    assert_eq!(
        read(csv_path(&dir)),
        before,
        "a refused run wrote samples.csv"
    );
    assert_eq!(read(Path::new(&dir).join("summary.json")), summary_before);
    // the same study again: replaced, byte-identical
    ok_silent(&a.iter().map(|s| s.as_str()).collect::<Vec<_>>());
    assert_eq!(read(csv_path(&dir)), before);
}

/// A resumed run says so: provenance.json lists both invocations (the crashed one and the
/// resume) and the report's provenance has a run-history line with their total wall
/// time; a merged folder lists its shards and their invocations.
#[test]
fn resumed_and_merged_runs_say_how_they_were_made() {
    let t = Scratch::new("history");
    let study = small();
    let dir = t.at("out");
    let args = [
        "run",
        &study,
        "--samples",
        "12",
        "--threads",
        "1",
        "--out",
        &dir,
        "--resume",
    ];
    crashed(&args[..8], 5);
    let o = ok_silent(&args);
    assert_eq!(computed(&o), 12 - 5, "{}", o.describe());
    let p = read_json(Path::new(&dir).join("provenance.json"));
    let inv = p["invocations"].as_array().expect("invocations");
    assert_eq!(inv.len(), 1, "the crashed run wrote no provenance: {p}");
    let html = read(Path::new(&dir).join("index.html"));
    assert!(
        html.contains("resumed: ") && html.contains("7 samples computed"),
        "the report does not say the run was resumed"
    );
    // a second resume of the finished run: two recorded invocations
    ok_silent(&args);
    let p = read_json(Path::new(&dir).join("provenance.json"));
    let inv = p["invocations"].as_array().expect("invocations");
    assert_eq!(inv.len(), 2, "{p}");
    assert_eq!(inv[0]["samples_computed"], 7);
    assert_eq!(inv[1]["samples_computed"], 0);
    assert_eq!(inv[1]["resumed"], true);
    let html = read(Path::new(&dir).join("index.html"));
    assert!(
        html.contains("2 invocations (interrupted and resumed)"),
        "no run history in the report"
    );
    // merged: the shards and their invocations
    let shards: Vec<String> = (0..2).map(|i| t.at(&format!("s{i}"))).collect();
    for (i, s) in shards.iter().enumerate() {
        let shard = format!("{i}/2");
        ok_silent(&[
            "run",
            &study,
            "--samples",
            "12",
            "--threads",
            "1",
            "--shard",
            &shard,
            "--out",
            s,
        ]);
    }
    let merged = t.at("merged");
    let o = wearwork(&["merge", &shards[0], &shards[1], "--out", &merged]);
    assert!(o.status.success(), "{}", o.describe());
    let p = read_json(Path::new(&merged).join("provenance.json"));
    assert_eq!(p["shards"].as_array().map(|a| a.len()), Some(2), "{p}");
    let html = read(Path::new(&merged).join("index.html"));
    assert!(
        html.contains("merged from 2 shards"),
        "no shard list in the report"
    );
}

/// Every lane kernel forced through the run's options (`RunOptions::kernel`, what
/// `bench --kernel` sets; the default picks the fastest) gives the same run byte for byte:
/// samples, summaries, and the representatives' motions, which are simulated again on
/// the same instruction set.
#[test]
fn forced_kernel_paths_give_byte_identical_runs() {
    use wearwork::dynamics::LaneKernel;
    use wearwork::runner::{self, RunOptions};
    let t = Scratch::new("forced-kernels");
    let study = wearwork::study::load_file(Path::new(&small()))
        .expect("the small study")
        .validate(&wearwork::study::Overrides::none())
        .expect("it validates");
    let mut first: Option<(String, Vec<Vec<u64>>)> = None;
    let mut compared = 0;
    for kernel in std::iter::once(None).chain(LaneKernel::ALL.map(Some)) {
        if let Some(k) = kernel
            && !k.available()
        {
            eprintln!(
                "SKIPPED: this processor has no {} for the {} kernel",
                k.isa().needs(),
                k.name()
            );
            continue;
        }
        let out = t.at(&format!("{kernel:?}"));
        let opts = RunOptions {
            samples: Some(12),
            threads: Some(2),
            out: Some(std::path::PathBuf::from(&out)),
            kernel,
            ..Default::default()
        };
        let cases = runner::prepare(&study, &opts).expect("the small study plans");
        let want = kernel.unwrap_or_else(LaneKernel::best);
        assert!(cases.iter().all(|c| c.kernel == want), "{kernel:?}");
        let r = runner::run(&study, &opts).expect("the small study runs");
        let motions: Vec<Vec<u64>> = r
            .cases
            .iter()
            .flat_map(|c| &c.traces)
            .map(|tr| {
                let m = tr.motion.as_ref().expect("a representative's motion");
                [&m.t, &m.ux, &m.uy, &m.f_n]
                    .into_iter()
                    .flatten()
                    .map(|x| x.to_bits())
                    .collect()
            })
            .collect();
        assert!(!motions.is_empty() && motions.iter().all(|m| !m.is_empty()));
        match &first {
            None => first = Some((out, motions)),
            Some((dir, m0)) => {
                assert_same_run(dir, &out);
                assert!(m0 == &motions, "the motions on {kernel:?} differ");
                compared += 1;
            }
        }
    }
    assert!(compared >= 1);
}

/// A finished case's statistics run while the next case simulates (the pool's workers take
/// them before their next batch): with two cases, the first case's are done before the
/// last sample is in (`RunTiming::analysed_early`). Before, they were handed to the pool
/// from outside (a thread of their own) and waited until it had no batch left.
#[test]
fn a_finished_case_is_analysed_while_the_next_one_simulates() {
    use wearwork::runner::{self, RunOptions};
    use wearwork::study::schema::Scalar;
    let t = Scratch::new("analysed-early");
    let text = read(Path::new(&small()))
        + "  - name: c2\n    set:\n      sampling.seed: 7\n    random:\n      mu: {uniform: {min: 0.15, max: 0.3}}\n";
    // eight-second samples: the second case simulates long after the first's last row
    let overrides = wearwork::study::Overrides::new(
        vec![("time.t_end".into(), Scalar::Number(8.0))],
        vec!["time.t_end=8".into()],
    );
    let study = wearwork::study::load_str(&text, "two.yaml")
        .expect("two cases")
        .validate(&overrides)
        .expect("it validates");
    let opts = RunOptions {
        samples: Some(240),
        threads: Some(2),
        out: Some(std::path::PathBuf::from(t.at("out"))),
        ..Default::default()
    };
    let r = runner::run(&study, &opts).expect("the run");
    assert_eq!(r.timing.analysed_early, 1, "{:?}", r.timing);
}
