//! `time.dt: auto`: the step chosen by a pilot at dt0, 2·dt0, 4·dt0, … (issue 33 point 4).
//! The choice is deterministic (any thread count), follows the stated rule on its own
//! evidence, is what the run runs at (its samples are those of the study with that number
//! written in), is kept by a resumed run and shared by shards; a tolerance of 0 forces dt0;
//! a study with a number is untouched.

use crate::support::*;
use serde_json::Value;
use std::path::Path;

/// small.yaml with `time.dt: auto` and the pilot's settings `dt_auto` (a YAML mapping).
fn auto_study(t: &Scratch, name: &str, dt_auto: &str) -> String {
    StudyVariant::small()
        .edit("  dt: 3.0e-5\n", "  dt: auto\n")
        .edit(
            "  t_avg: 1.0\n",
            &format!("  t_avg: 1.0\n  dt_auto: {dt_auto}\n"),
        )
        .write(t, name)
}

/// `check --dt-check --json` of a `dt: auto` study on `threads` threads: the ladder.
fn ladder(study: &str, threads: &str) -> Value {
    let o = wearwork_env(
        &["check", study, "--dt-check", "--json"],
        &[("RAYON_NUM_THREADS", threads)],
    );
    assert_eq!(o.code, Some(0), "{}", o.describe());
    stdout_json(&o)
}

/// The rule checked on the ladder's own numbers (not its pass flags): the chosen rung and
/// every one below it have, in every case, the smallest's verdict, no more failures and a
/// mean-shift interval within ±tol; the next rung (if piloted) breaks one of them, or the
/// next candidate is above the largest allowed step. Returns (chosen dt, rungs piloted).
fn check_rule(v: &Value, tol: f64) -> (f64, usize) {
    let c = &v["chosen"];
    let rungs = c["ladder"].as_array().expect("a ladder");
    let dt = c["dt"].as_f64().unwrap();
    let max_dt = c["max_dt"].as_f64().unwrap();
    let k = rungs
        .iter()
        .position(|r| r["dt"].as_f64() == Some(dt))
        .expect("the chosen step is a candidate");
    let base = &rungs[0]["cases"];
    let agrees = |r: &Value| {
        r["cases"]
            .as_array()
            .unwrap()
            .iter()
            .zip(base.as_array().unwrap())
            .all(|(x, b)| {
                let within = match (x["shift_pct"].as_f64(), x["interval_pct"].as_array()) {
                    (Some(_), Some(iv)) => {
                        iv[0].as_f64().unwrap() >= -tol && iv[1].as_f64().unwrap() <= tol
                    }
                    _ => false,
                };
                x["verdict"] == b["verdict"] && x["failed"] == b["failed"] && within
            })
    };
    for (i, r) in rungs.iter().enumerate() {
        let expected = agrees(r);
        assert_eq!(r["pass"].as_bool(), Some(expected), "rung {i}: {r}");
        if i <= k {
            assert!(
                expected,
                "rung {i} at or below the chosen one does not agree: {r}"
            );
        }
        // candidates are dt0 · 2^i, within the largest allowed step
        let want = rungs[0]["dt"].as_f64().unwrap() * f64::from(1u32 << i);
        assert_eq!(r["dt"].as_f64(), Some(want), "{r}");
        assert!(want <= max_dt * (1.0 + 1e-12), "{want} above {max_dt}");
    }
    match rungs.get(k + 1) {
        Some(next) => assert!(!agrees(next), "the next rung agrees: {next}"),
        None => assert!(
            2.0 * dt > max_dt,
            "{dt}: a larger candidate was not piloted"
        ),
    }
    (dt, rungs.len())
}

/// The same choice on 1 and 2 threads; the rule holds on the evidence; a tolerance of 0
/// (sabotage) forces dt0 while a loose one goes further up the ladder; `check` without
/// --dt-check says the step is chosen at run time.
#[test]
fn the_choice_is_deterministic_follows_the_rule_and_a_zero_tolerance_forces_dt0() {
    let t = Scratch::new("dt-auto-rule");
    let strict = auto_study(&t, "strict.yaml", "{samples: 16}");
    let a = ladder(&strict, "1");
    assert_eq!(
        a,
        ladder(&strict, "2"),
        "the ladder differs between 1 and 2 threads"
    );
    let (dt_strict, _) = check_rule(&a, 1.0);
    let zero = auto_study(&t, "zero.yaml", "{samples: 16, tolerance_pct: 0}");
    let z = ladder(&zero, "2");
    let (dt_zero, n_zero) = check_rule(&z, 0.0);
    let dt0 = z["chosen"]["ladder"][0]["dt"].as_f64().unwrap();
    assert_eq!(dt_zero, dt0, "a tolerance of 0 must force dt0");
    assert_eq!(
        n_zero, 2,
        "the pilot stops at the first candidate that does not agree"
    );
    let loose = auto_study(&t, "loose.yaml", "{samples: 16, tolerance_pct: 60}");
    let (dt_loose, _) = check_rule(&ladder(&loose, "2"), 60.0);
    assert!(dt_loose > dt0, "a tolerance of 60 % keeps dt0 ({dt_loose})");
    assert!(dt_strict <= dt_loose);
    // dt0's default: the largest allowed step halved 3 times
    let max_dt = z["chosen"]["max_dt"].as_f64().unwrap();
    assert!((dt0 * 8.0 / max_dt - 1.0).abs() < 1e-12, "{dt0} {max_dt}");
    // the text: the ladder and the choice; check alone: chosen at run time
    let o = ok(&["check", &zero, "--dt-check"]);
    assert!(o.stdout.contains("within ±0 %"), "{}", o.stdout);
    assert!(
        o.stdout.contains(&format!("Chosen: dt = {dt0:.3e} s")),
        "{}",
        o.stdout
    );
    let o = ok(&["check", &zero]);
    assert!(
        o.stdout.contains("time step: `auto`, chosen at run time"),
        "{}",
        o.stdout
    );
    bad_input(&["check", &zero, "--dt-check", "--dt-samples", "8"]);
}

/// A run of a `dt: auto` study runs at the chosen step: its samples are those of the
/// study with that number written in; the study as run shows the number (and the record),
/// summary.json and provenance.json carry it, the report has the section.
#[test]
fn a_run_runs_at_the_chosen_step_and_records_it() {
    let t = Scratch::new("dt-auto-run");
    let s = auto_study(&t, "loose.yaml", "{samples: 16, tolerance_pct: 60}");
    let dir = t.at("auto");
    ok_silent(&[
        "run",
        &s,
        "--samples",
        "20",
        "--threads",
        "2",
        "--out",
        &dir,
    ]);
    let summary = read_json(Path::new(&dir).join("summary.json"));
    let dt = summary["dt_chosen"]["dt"]
        .as_f64()
        .expect("summary.json's dt_chosen.dt");
    let want = check_rule(&ladder(&s, "2"), 60.0).0;
    assert_eq!(dt, want, "the run chose another step than check --dt-check");
    let as_run = read(Path::new(&dir).join("study.yaml"));
    assert!(
        !as_run.contains("auto"),
        "study.yaml as run still says auto:\n{as_run}"
    );
    let line = as_run
        .lines()
        .find(|l| l.starts_with("  dt: "))
        .expect("time.dt in the study as run");
    assert_eq!(
        line.trim_start_matches("  dt: ").parse::<f64>().unwrap(),
        dt
    );
    assert!(as_run.contains("  dt_chosen:\n"), "{as_run}");
    let prov = read_json(Path::new(&dir).join("provenance.json"));
    assert_eq!(prov["dt_auto"]["dt_s"].as_f64(), Some(dt), "{prov}");
    assert!(prov["dt_auto"]["pilot_wall_s"].as_f64().is_some(), "{prov}");
    let page = read(Path::new(&dir).join("index.html"));
    assert!(
        page.contains("Time step chosen automatically"),
        "no section"
    );
    assert!(page.contains("within ±60 %"), "no tolerance in words");
    assert!(
        page.contains(&format!("{dt:.3e} (chosen)")),
        "no chosen row"
    );
    // the same samples as the study with the number written in
    let fixed = StudyVariant::small()
        .edit("  dt: 3.0e-5\n", &format!("  dt: {dt:e}\n"))
        .write(&t, "fixed.yaml");
    let fdir = t.at("fixed");
    ok_silent(&[
        "run",
        &fixed,
        "--samples",
        "20",
        "--threads",
        "1",
        "--out",
        &fdir,
    ]);
    assert_eq!(
        read(csv_path(&dir)),
        read(csv_path(&fdir)),
        "the auto run's samples are not those at its chosen step"
    );
    // the study as run, run again: the same samples, no pilot
    let again = t.at("again");
    let as_run_path = Path::new(&dir).join("study.yaml").display().to_string();
    ok_silent(&["run", &as_run_path, "--samples", "20", "--out", &again]);
    assert_eq!(read(csv_path(&dir)), read(csv_path(&again)));
    assert!(
        read_json(Path::new(&again).join("provenance.json"))["dt_auto"]["pilot_wall_s"].is_null()
    );
}

/// A run interrupted after 7 rows and resumed keeps the step the folder records (no pilot
/// again) and ends with the uninterrupted run's files; two shards merged give them too.
#[test]
fn resume_and_shards_agree_on_the_chosen_step() {
    let t = Scratch::new("dt-auto-resume");
    let s = auto_study(&t, "loose.yaml", "{samples: 16, tolerance_pct: 60}");
    let whole = t.at("whole");
    let args = |dir: &str| -> Vec<String> {
        ["run", &s, "--samples", "24", "--threads", "2", "--out", dir]
            .iter()
            .map(|x| x.to_string())
            .collect()
    };
    let w = args(&whole);
    ok_silent(&w.iter().map(String::as_str).collect::<Vec<_>>());
    let cut = t.at("cut");
    let c = args(&cut);
    let c: Vec<&str> = c.iter().map(String::as_str).collect();
    crashed(&c, 7);
    let mut resume = c.clone();
    resume.push("--resume");
    ok_silent(&resume);
    assert_same_run(&whole, &cut);
    let prov = read_json(Path::new(&cut).join("provenance.json"));
    assert!(
        prov["dt_auto"]["pilot_wall_s"].is_null(),
        "the resumed run piloted again: {prov}"
    );
    let shards: Vec<String> = (0..2).map(|i| t.at(&format!("shard{i}"))).collect();
    for (i, d) in shards.iter().enumerate() {
        let sh = format!("{i}/2");
        ok_silent(&["run", &s, "--samples", "24", "--shard", &sh, "--out", d]);
    }
    let merged = t.at("merged");
    ok_silent(&["merge", &shards[0], &shards[1], "--out", &merged]);
    assert_same_run(&whole, &merged);
    assert_eq!(
        read(Path::new(&whole).join("study.yaml")),
        read(Path::new(&merged).join("study.yaml"))
    );
}

/// A study with a number: no pilot, no record anywhere, no section, and `check` says
/// nothing of an automatic step.
#[test]
fn a_study_with_a_number_is_untouched() {
    let t = Scratch::new("dt-auto-none");
    let dir = t.at("run");
    ok_silent(&["run", &small(), "--samples", "8", "--out", &dir]);
    let as_run = read(Path::new(&dir).join("study.yaml"));
    assert!(as_run.contains("  dt: 0.00003\n"), "{as_run}");
    assert!(!as_run.contains("dt_chosen") && !as_run.contains("dt_auto"));
    let summary = read(Path::new(&dir).join("summary.json"));
    assert!(!summary.contains("dt_chosen"));
    assert!(!read(Path::new(&dir).join("provenance.json")).contains("dt_auto"));
    assert!(!read(Path::new(&dir).join("index.html")).contains("Time step chosen automatically"));
    let o = ok(&["check", &small()]);
    assert!(!o.stdout.contains("time step: `auto`"), "{}", o.stdout);
}
