//! Several force realisations per parameter set (issue 32 point 3,
//! `drive.random.realisations`, `drive.random.repeat_sets`): the keys' bad input at
//! `check`; a run of N sets × R realisations (its rows' set and realisation, identical
//! inputs within a set); byte identity across threads and shard + merge, with and without
//! repeats; the variance share near 1 when every parameter is fixed; samples.csv of a
//! study without the keys as before.

use crate::support::{Scratch, StudyVariant, bad_input, ok, read, read_json, study};

/// studies/shaker_random.yaml, short (0.6 s, the mean over the last 0.3 s, 32 lines) and
/// with `more` after `lines:` (e.g. `    realisations: 2\n`).
fn short(more: &str) -> StudyVariant {
    StudyVariant::of(study("shaker_random.yaml")).edits(&[
        (
            "    lines: 128     # cosines per direction (docs/MODEL.md §2.2a)\n",
            &format!("    lines: 32\n{more}"),
        ),
        ("t_end: 12.0", "t_end: 0.6"),
        ("t_avg: 4.0", "t_avg: 0.3"),
    ])
}

fn run(t: &Scratch, file: &str, out: &str, extra: &[&str]) -> String {
    let out = t.at(out);
    let mut args = vec!["run", file, "--out", &out];
    args.extend_from_slice(extra);
    ok(&args);
    out
}

/// `realisations` 0, above 64, not whole, or above 1 with a Saltelli design, and
/// `repeat_sets` 1, above N or beside R > 1, are refused at `check` at their line with a
/// column, exit 2.
#[test]
fn realisations_bad_input_is_refused_at_its_key() {
    let t = Scratch::new("real-bad");
    let cases: &[(&str, &str, &str, &str)] = &[
        (
            "zero",
            "    realisations: 0\n",
            "realisations: 0",
            "0 realisations per parameter set",
        ),
        (
            "too_many",
            "    realisations: 65\n",
            "realisations: 65",
            "a whole number from 1 to 64",
        ),
        (
            "not_whole",
            "    realisations: 1.5\n",
            "realisations: 1.5",
            "realisations",
        ),
        (
            "repeat_one",
            "    repeat_sets: 1\n",
            "repeat_sets: 1",
            "1 parameter sets repeated out of 64",
        ),
        (
            "repeat_above_n",
            "    repeat_sets: 65\n",
            "repeat_sets: 65",
            "65 parameter sets repeated out of 64",
        ),
        (
            "repeat_with_r",
            "    realisations: 2\n    repeat_sets: 4\n",
            "repeat_sets: 4",
            "`repeat_sets` with 2 realisations per set",
        ),
    ];
    let mut problems = Vec::new();
    let mut check = |name: &str, v: StudyVariant, at_line: &str, message: &str| {
        let line = 1 + v.text().lines().position(|l| l.contains(at_line)).unwrap();
        let f = v.write(&t, &format!("{name}.yaml"));
        let o = bad_input(&["check", &f]);
        let head = o.stderr.lines().next().unwrap_or_default().to_string();
        let at = format!("error: {f}:{line}:");
        let col = head.strip_prefix(&at).and_then(|p| p.split(':').next());
        if !(head.starts_with(&at) && head.contains(message))
            || col.is_none_or(|c| c.parse::<u32>().is_err())
        {
            problems.push(format!(
                "{name}: expected `{at}COL:` … `{message}`, got {head}"
            ));
        }
    };
    for (name, more, at_line, message) in cases {
        check(name, short(more), at_line, message);
    }
    check(
        "saltelli",
        short("    realisations: 2\n").edit("  seed: 32\n", "  seed: 32\n  design: saltelli\n"),
        "realisations: 2",
        "with the saltelli design",
    );
    assert!(problems.is_empty(), "{problems:#?}");
}

/// R = 2: run s is set s / 2 and realisation s % 2 (the `set` and `realisation` columns
/// after `index`), both runs of a set have the same inputs and (their force differing)
/// another W̄; the summary has the ANOVA's share and the report its section and its
/// count "N parameter sets × R force realisations = M runs".
#[test]
fn realisations_rows_map_sets_and_share_inputs() {
    let t = Scratch::new("real-rows");
    let f = short("    realisations: 2\n").write(&t, "r2.yaml");
    let out = t.at("o");
    let o = ok(&["run", &f, "--out", &out, "--samples", "5", "--threads", "2"]);
    // the console counts runs, of sets × realisations
    assert!(
        o.stdout
            .contains("shaker: 10 of 10 runs (5 parameter sets × 2 force realisations,")
            && o.stdout.contains("10 runs computed in"),
        "{}",
        o.stdout
    );
    let csv = read(format!("{out}/shaker/samples.csv"));
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(&header[..4], &["index", "set", "realisation", "frms"]);
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 10);
    let w = header.iter().position(|h| *h == "wbar_mw").unwrap();
    for (s, r) in rows.iter().enumerate() {
        assert_eq!(r[0], s.to_string());
        assert_eq!(r[1], (s / 2).to_string(), "row {s}");
        assert_eq!(r[2], (s % 2).to_string(), "row {s}");
    }
    for pair in rows.chunks(2) {
        assert_eq!(pair[0][3..w - 1], pair[1][3..w - 1], "inputs of a set");
        assert_ne!(pair[0][w], pair[1][w], "W̄ of two realisations");
    }
    let sum = read_json(format!("{out}/summary.json"));
    let share = &sum["cases"][0]["realisation_share"];
    assert_eq!(share["method"], "anova", "{share}");
    assert_eq!(share["sets"], 5);
    assert_eq!(share["realisations"], 2);
    assert_eq!(sum["cases"][0]["samples"], 10);
    let s = share["share"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&s), "{share}");
    // the verdict counts runs, and says what to run in parameter sets (10 of the 30 runs
    // the verdict needs: 15 sets of 2)
    let why = sum["cases"][0]["reasons"][0]["text"].as_str().unwrap();
    assert!(
        why.contains("only 10 successful runs, fewer than the 30")
            && why.contains("run at least 15 parameter sets (2 runs each)"),
        "{why}"
    );
    let html = read(format!("{out}/index.html"));
    assert!(html.contains("only 10 successful runs"));
    assert!(html.contains("Where the spread of W̄ comes from"));
    assert!(html.contains("5 parameter sets × 2 force realisations = 10 runs"));
    assert!(html.contains("estimated from 5 parameter sets × 2 realisations"));
    assert!(!html.contains("NaN") && !html.contains("inf %"));
    // the rest of the page calls its rows runs too: the captions, the statistics, the
    // convergence part, the labelling rules and the verdict's rules
    for words in [
        "each run as a tick on the axis",
        "one point per run, coloured by type of motion",
        "representative runs",
        "runs (one tick each)",
        "<th class=\"l\">runs used</th>",
        "Were there enough runs?",
        "Statistics of the first n runs",
        "number of runs (log scale)",
        "Runs by ",
        "they name each run's motion from its features",
        "fewest successful runs a verdict needs",
        "estimated from the runs themselves",
        "the runs' motions do not form separated groups",
        "the force generated for run 0 (parameter set 0, realisation 0)",
        "(every input and output of every run)",
    ] {
        assert!(html.contains(words), "{words}");
    }
    // the representatives' headings name each run with its set and realisation (R = 2)
    let heads: Vec<&str> = html
        .split("<h4>")
        .skip(1)
        .filter_map(|h| h.split("</h4>").next())
        .filter(|h| h.contains("W̄ = "))
        .collect();
    assert!(!heads.is_empty(), "no representative's heading");
    for h in heads {
        let run = h.split(": run ").nth(1).unwrap_or_else(|| panic!("{h}"));
        let n: u64 = run.split(' ').next().unwrap().parse().unwrap();
        assert!(
            run.contains(&format!("(parameter set {}, realisation {})", n / 2, n % 2)),
            "{h}"
        );
    }
    for words in [
        "each sample as a tick",
        "one point per sample",
        "samples used",
        "Were there enough samples?",
        "number of samples N",
        "each sample's motion",
        "fewest successful samples",
        "from the samples themselves",
        "the samples' motions",
        "generated for sample 0",
        "Samples by ",
        "of every sample)",
    ] {
        assert!(!html.contains(words), "{words}");
    }
}

/// The same run on 1 and 2 threads, and as two shards merged, gives the same samples.csv,
/// summary.json (the share among it) and, with one realisation per set, repeats.csv
/// (made by the merge as by the whole run).
#[test]
fn realisations_are_byte_identical_across_threads_and_shards() {
    let t = Scratch::new("real-bytes");
    for (tag, more) in [
        ("r2", "    realisations: 2\n"),
        ("k", "    repeat_sets: 3\n"),
    ] {
        let f = short(more).write(&t, &format!("{tag}.yaml"));
        let n = ["--samples", "4"];
        let one = run(
            &t,
            &f,
            &format!("{tag}-1"),
            &[&n[..], &["--threads", "1"]].concat(),
        );
        let two = run(
            &t,
            &f,
            &format!("{tag}-2"),
            &[&n[..], &["--threads", "2"]].concat(),
        );
        let s0 = run(
            &t,
            &f,
            &format!("{tag}-s0"),
            &[&n[..], &["--shard", "0/2"]].concat(),
        );
        let s1 = run(
            &t,
            &f,
            &format!("{tag}-s1"),
            &[&n[..], &["--shard", "1/2"]].concat(),
        );
        if tag == "r2" {
            // a shard has no variance share (it needs the whole run) and still counts runs
            let o = ok(&[
                "run",
                &f,
                "--out",
                &t.at("r2-s0-again"),
                "--samples",
                "4",
                "--shard",
                "0/2",
            ]);
            assert!(
                o.stdout
                    .contains("4 of 8 runs (4 parameter sets × 2 force realisations"),
                "{}",
                o.stdout
            );
            assert!(o.stdout.contains("4 runs computed"), "{}", o.stdout);
        }
        let merged = t.at(&format!("{tag}-m"));
        ok(&["merge", &s0, &s1, "--out", &merged]);
        let mut files = vec!["shaker/samples.csv", "summary.json", "shaker/columns.json"];
        // the dictionary names repeats.csv's columns where the case has one
        let dict = read(format!("{one}/shaker/columns.json"));
        assert_eq!(
            dict.contains("\"repeats.csv\""),
            tag == "k",
            "{tag}: {dict}"
        );
        if tag == "k" {
            files.push("shaker/repeats.csv");
            assert!(!std::path::Path::new(&format!("{s0}/shaker/repeats.csv")).exists());
        }
        for file in files {
            let a = read(format!("{one}/{file}"));
            assert_eq!(a, read(format!("{two}/{file}")), "{tag}: {file}, threads");
            assert_eq!(a, read(format!("{merged}/{file}")), "{tag}: {file}, merge");
        }
        let sum = read_json(format!("{one}/summary.json"));
        let method = if tag == "k" { "repeats" } else { "anova" };
        assert_eq!(sum["cases"][0]["realisation_share"]["method"], method);
    }
}

/// Every parameter fixed: all of W̄'s spread is the force's. With R = 4 realisations of
/// 6 sets the ANOVA's share is above 0.8; the repeats' (K = N = 32; W̄ over 0.3 s is
/// heavy-tailed, so the ratio of two variance estimates is noisy) above 0.6; both
/// intervals reach 1.
#[test]
fn realisations_share_is_near_one_with_fixed_parameters() {
    let t = Scratch::new("real-fixed");
    let fixed = [
        "--set", "frms=2.5", "--set", "mu=0.2", "--set", "x=0", "--set", "g=0.9e-3",
    ];
    for (tag, more, n) in [
        ("anova", "    realisations: 4\n", "6"),
        ("repeats", "    repeat_sets: 32\n", "32"),
    ] {
        let f = short(more).write(&t, &format!("{tag}.yaml"));
        let out = run(&t, &f, tag, &[&fixed[..], &["--samples", n]].concat());
        let sum = read_json(format!("{out}/summary.json"));
        let share = &sum["cases"][0]["realisation_share"];
        assert_eq!(share["method"], tag, "{share}");
        let s = share["share"].as_f64().unwrap();
        let least = if tag == "anova" { 0.8 } else { 0.6 };
        assert!(s > least, "{tag}: {share}");
        let hi = share["interval"][1].as_f64().unwrap();
        assert!(hi > 0.99, "{tag}: {share}");
    }
}

/// A study without the keys writes samples.csv and run.json as before them: the SHA-256
/// of tests/fixtures/shaker_random_43823fa.yaml (studies/shaker_random.yaml as it was at
/// 43823fa, byte for byte: its SHA-256 is in run.json) at 4 samples, 0.6 s, computed by
/// main at 43823fa (before `realisations`); its repeats go to repeats.csv, not samples.csv. A repeats.csv that
/// holds every repeat is read, not simulated again, on `--resume`; a missing one is made
/// again with the same bytes.
#[test]
fn realisations_leave_samples_csv_of_one_realisation_unchanged() {
    let t = Scratch::new("real-golden");
    let out = t.at("o");
    let args = [
        "run",
        "tests/fixtures/shaker_random_43823fa.yaml",
        "--samples",
        "4",
        "--set",
        "time.t_end=0.6",
        "--set",
        "time.t_avg=0.3",
        "--out",
        &out,
    ];
    let o = ok(&args);
    // one realisation per set: samples, its repeats apart (the repeats' estimate is of 2
    // runs per repeated set, and it does not make the case's rows runs)
    assert!(
        o.stdout.contains("shaker: 4 of 4 samples (")
            && o.stdout.contains("4 samples computed in")
            && !o.stdout.contains(" runs"),
        "{}",
        o.stdout
    );
    let html = read(format!("{out}/index.html"));
    assert!(
        html.contains("against the spread of all 4 samples") && !html.contains("all 4 runs"),
        "the repeats' sentence"
    );
    let sha =
        |p: &str| wearwork::runner::store::sha256_hex(read(format!("{out}/shaker/{p}")).as_bytes());
    assert_eq!(
        sha("samples.csv"),
        "38b2654cd21188eaf27c349db0b4a030884a666679ce7164701a35a0c4fdfb4f"
    );
    assert_eq!(
        sha("run.json"),
        "0c8aa3ed44b632d4b8806f66d375e7c2ca91f30caa065425192a8f5f824a3618"
    );
    let rep = format!("{out}/shaker/repeats.csv");
    let text = read(&rep);
    assert!(text.starts_with("index,realisation,frms,"), "{text}");
    assert_eq!(text.lines().count(), 1 + 4, "K = min(16, N) = 4 repeats");
    // the case's data dictionary names every column of repeats.csv, in order
    let dict: serde_json::Value =
        serde_json::from_str(&read(format!("{out}/shaker/columns.json"))).unwrap();
    let names: Vec<&str> = dict["repeats.csv"]
        .as_array()
        .expect("repeats.csv in columns.json")
        .iter()
        .map(|e| e["name"].as_str().unwrap())
        .collect();
    assert_eq!(names.join(","), text.lines().next().unwrap());
    // kept on --resume (a changed W̄ stays: read, not simulated again)
    let w = text
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .nth(7)
        .unwrap()
        .to_string();
    let tampered = text.replacen(&w, "1.5", 1);
    std::fs::write(&rep, &tampered).unwrap();
    ok(&[&args[..], &["--resume"]].concat());
    assert_eq!(read(&rep), tampered);
    std::fs::remove_file(&rep).unwrap();
    ok(&[&args[..], &["--resume"]].concat());
    assert_eq!(read(&rep), text);
}
