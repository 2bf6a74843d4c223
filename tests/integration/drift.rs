//! The wear drift (`drift:`): the analytic gap after N stages of the verification model
//! (a W̄ known in closed form), monotone growth, k = 0 → every stage equals the first, the
//! same bytes for 1 or 2 threads and for a shard split, a resume in the middle of a
//! stage, and the command-line errors.

use crate::support::{ABORT, Scratch, command, output, read, study, wearwork};
use std::fs;
use std::path::Path;

/// A study of the verification model W̄ = a + b · g[mm] (mW), the given k and stages.
fn check_study(a: f64, b: f64, k: &str, stages: u32, samples: u32) -> String {
    format!(
        "name: driftcheck
model:
  drift_check: {{wbar_mw: {a}, per_mm: {b}}}
sampling: {{samples: {samples}, seed: 3}}
wear: {{k: {k}, duration_h: 300}}
drift:
  duration_h: 300
  stages: {stages}
  scar: {{tube_radius: 6.9e-3, contact_width: 5.0e-3, tube_share: 0.4}}
cases:
  - name: c
    random:
      g: {{uniform: {{min: 0.85e-3, max: 1.0e-3}}}}
"
    )
}

/// The per-sample columns of a stage's drift.csv: (index, k, gap0 mm, gap mm).
fn drift_csv(dir: &Path, stage: u32) -> Vec<(u64, f64, f64, f64)> {
    let p = dir.join(format!("drift/c/stage-{stage:02}/drift.csv"));
    read(&p)
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (
                f[0].parse().unwrap(),
                f[1].parse().unwrap(),
                f[5].parse().unwrap(),
                f[7].parse().unwrap(),
            )
        })
        .collect()
}

/// Widening of the diametral gap (m) of a ring scar, computed here independently: the
/// tube's ring π w (R² − (R − h)²) = ρ V and the support bore's π w ((R_b + h)² − R_b²) =
/// (1 − ρ) V, Δg = 2 (h_t + h_s).
fn ring_widening(v: f64, gap0: f64) -> f64 {
    let (r, w, rho) = (6.9e-3, 5.0e-3, 0.4);
    let rb = r + gap0 / 2.0;
    let pi = std::f64::consts::PI;
    let ht = r - (r * r - rho * v / (pi * w)).sqrt();
    let hs = (rb * rb + (1.0 - rho) * v / (pi * w)).sqrt() - rb;
    2.0 * (ht + hs)
}

fn run_ok(args: &[&str]) -> String {
    let o = wearwork(args);
    assert_eq!(o.code, Some(0), "{}", o.describe());
    o.stdout
}

/// A constant W̄ (b = 0): after s stages V = s · k · W̄ · Δt exactly, so the gap of each
/// sample is g0 + Δg(V) in closed form; a W̄ growing with the gap (b > 0): the recursion
/// V_{s+1} = V_s + k (a + b g_s) Δt, iterated here, gives each stage's gap. Tolerance
/// 1e-9 relative (the files hold 17 significant digits). The growth is monotone.
#[test]
fn analytic_gap_after_n_stages() {
    let t = Scratch::new("drift-analytic");
    let dt = 75.0 * 3600.0;
    for (a, b) in [(400.0, 0.0), (100.0, 300.0)] {
        let f = t.join(&format!("s{b}.yaml"));
        fs::write(
            &f,
            check_study(a, b, "{uniform: {min: 1.0e-14, max: 5.0e-14}}", 4, 12),
        )
        .unwrap();
        let out = t.at(&format!("out{b}"));
        run_ok(&["run", f.to_str().unwrap(), "--out", &out, "--threads", "2"]);
        let stage1 = drift_csv(Path::new(&out), 1);
        assert_eq!(stage1.len(), 12);
        let mut prev: Vec<f64> = stage1.iter().map(|r| r.2 * 1e-3).collect();
        for (i, &(_, k, g0_mm, _)) in stage1.iter().enumerate() {
            let g0 = g0_mm * 1e-3;
            let mut v = 0.0;
            let mut g = g0;
            for s in 1..4u32 {
                // W̄ of the stage before, at its gap (mm), in W
                v += k * (a + b * g * 1e3) * 1e-3 * dt;
                g = g0 + ring_widening(v, g0);
                let got = drift_csv(Path::new(&out), s)[i].3 * 1e-3;
                assert!(
                    (got - g).abs() <= 1e-9 * g,
                    "b {b} sample {i} stage {s}: {got} vs {g}"
                );
                if b == 0.0 {
                    let closed = g0 + ring_widening(s as f64 * k * a * 1e-3 * dt, g0);
                    assert!((got - closed).abs() <= 1e-9 * closed);
                }
                assert!(got > prev[i], "the gap grows: {got} after {}", prev[i]);
                prev[i] = got;
            }
        }
        // summary.json: one drift entry, every stage, quantiles in order
        let s: serde_json::Value =
            serde_json::from_str(&read(Path::new(&out).join("summary.json"))).unwrap();
        let d = &s["cases"][0]["drift"];
        let st = d["stage"].as_array().unwrap();
        assert_eq!(st.len(), 4);
        for w in st.windows(2) {
            assert!(w[1]["gap_q50_mm"].as_f64() > w[0]["gap_q50_mm"].as_f64());
            assert!(
                w[1]["growth_q05_mm"].as_f64().unwrap() >= w[0]["growth_q05_mm"].as_f64().unwrap()
            );
        }
        assert!(d["end_gap_q50_mm"].as_f64() > st[3]["gap_q50_mm"].as_f64());
        let html = read(Path::new(&out).join("index.html"));
        assert!(
            html.contains("id=\"drift-table-c\""),
            "the report has the drift table"
        );
        // columns.json describes every key of the drift entry
        let dict: serde_json::Value =
            serde_json::from_str(&read(Path::new(&out).join("columns.json"))).unwrap();
        let names: Vec<&str> = dict["summary.json"]
            .as_array()
            .unwrap()
            .iter()
            .map(|e| e["name"].as_str().unwrap())
            .collect();
        for k in d.as_object().unwrap().keys() {
            // the array of stages is listed as `stage[]`
            let key = if k == "stage" { "stage[]" } else { k.as_str() };
            assert!(
                names.contains(&format!("cases[].drift.{key}").as_str()),
                "{k}"
            );
        }
        for k in st[0].as_object().unwrap().keys() {
            assert!(
                names.contains(&format!("cases[].drift.stage[].{k}").as_str()),
                "{k}"
            );
        }
        assert!(!html.contains("NaN") && !html.contains("inf mm"));
    }
}

/// k = 0: no wear, so every stage runs the first stage's gaps, and every stage's
/// samples.csv is byte-identical to stage 0's (the rig, a small fixture).
#[test]
fn zero_wear_every_stage_equals_the_first() {
    let t = Scratch::new("drift-k0");
    let base = read(crate::support::small());
    let f = t.join("k0.yaml");
    fs::write(
        &f,
        format!(
            "{base}drift:\n  duration_h: 100\n  stages: 3\n  k: {{fixed: 0.0}}\n  scar: {{tube_radius: 6.9e-3, contact_width: 5.0e-3}}\n"
        ),
    )
    .unwrap();
    let out = t.at("out");
    run_ok(&["run", f.to_str().unwrap(), "--samples", "4", "--out", &out]);
    let s0 = read(Path::new(&out).join("c1/samples.csv"));
    assert_eq!(s0.lines().count(), 5);
    for s in 1..3 {
        let si = read(Path::new(&out).join(format!("drift/c1/stage-{s:02}/c1/samples.csv")));
        assert_eq!(si, s0, "stage {s} differs from stage 0 with k = 0");
    }
}

/// A drift of the rig with a large k (visible widening): 1 thread, 2 threads and a
/// two-shard split then `merge` give the same samples.csv in every stage and the same
/// drift entry in summary.json.
#[test]
fn threads_and_shards_give_the_same_bytes() {
    let t = Scratch::new("drift-shards");
    let base = read(crate::support::small());
    let f = t.join("d.yaml");
    fs::write(
        &f,
        format!(
            "{base}wear: {{k: {{uniform: {{min: 1.0e-13, max: 3.0e-13}}}}, duration_h: 300}}\ndrift:\n  duration_h: 300\n  stages: 3\n  scar: {{shape: flat, tube_radius: 6.9e-3, contact_width: 5.0e-3}}\n"
        ),
    )
    .unwrap();
    let fs_ = f.to_str().unwrap();
    let (one, two) = (t.at("one"), t.at("two"));
    run_ok(&[
        "run",
        fs_,
        "--samples",
        "6",
        "--threads",
        "1",
        "--out",
        &one,
    ]);
    run_ok(&[
        "run",
        fs_,
        "--samples",
        "6",
        "--threads",
        "2",
        "--out",
        &two,
    ]);
    let (s0, s1, m) = (t.at("s0"), t.at("s1"), t.at("merged"));
    run_ok(&["run", fs_, "--samples", "6", "--shard", "0/2", "--out", &s0]);
    run_ok(&["run", fs_, "--samples", "6", "--shard", "1/2", "--out", &s1]);
    run_ok(&["merge", &s0, &s1, "--out", &m]);
    let drift_of = |d: &str| {
        let s: serde_json::Value =
            serde_json::from_str(&read(Path::new(d).join("summary.json"))).unwrap();
        s["cases"][0]["drift"].clone()
    };
    let d1 = drift_of(&one);
    assert!(
        d1["stage"][2]["growth_q50_mm"].as_f64().unwrap() > 0.0,
        "{d1}"
    );
    for other in [&two, &m] {
        for s in 0..3u32 {
            let p = |d: &str| {
                if s == 0 {
                    Path::new(d).join("c1/samples.csv")
                } else {
                    Path::new(d).join(format!("drift/c1/stage-{s:02}/c1/samples.csv"))
                }
            };
            assert_eq!(read(p(&one)), read(p(other)), "stage {s} of {other}");
        }
        assert_eq!(d1, drift_of(other), "{other}");
    }
}

/// A run that dies in the middle of stage 1 (stage 0 run with `--stage 0`, then stage 1
/// aborted after 5 of its 10 rows) keeps its finished work; `run --resume` completes it,
/// and every stage and the drift entry are those of an uninterrupted run.
#[test]
fn resume_in_the_middle_of_a_stage() {
    let t = Scratch::new("drift-resume");
    let f = t.join("s.yaml");
    fs::write(&f, check_study(200.0, 500.0, "{fixed: 4.0e-14}", 3, 10)).unwrap();
    let fs_ = f.to_str().unwrap();
    let (full, cut) = (t.at("full"), t.at("cut"));
    run_ok(&["run", fs_, "--out", &full, "--threads", "1"]);
    run_ok(&["run", fs_, "--out", &cut, "--threads", "1", "--stage", "0"]);
    let args = ["run", fs_, "--out", &cut, "--threads", "1", "--stage", "1"];
    let o = output(command(&args).env(ABORT, "5"));
    crate::support::assert_crashed(&o, &args, 5);
    let journal = read(Path::new(&cut).join("drift/c/stage-01/c/samples.csv"));
    assert!(
        journal.lines().count() > 1,
        "rows of stage 1 were saved: {journal}"
    );
    assert!(!Path::new(&cut).join("drift/c/stage-02").exists());
    // without --resume the interrupted stage is refused (exit 2), nothing lost
    let o = wearwork(&["run", fs_, "--out", &cut, "--threads", "1"]);
    assert_eq!(o.code, Some(2), "{}", o.describe());
    run_ok(&["run", fs_, "--out", &cut, "--threads", "1", "--resume"]);
    for rel in [
        "c/samples.csv",
        "drift/c/stage-01/c/samples.csv",
        "drift/c/stage-01/drift.csv",
        "drift/c/stage-02/c/samples.csv",
        "drift/c/stage-02/drift.csv",
    ] {
        assert_eq!(
            read(Path::new(&full).join(rel)),
            read(Path::new(&cut).join(rel)),
            "{rel}"
        );
    }
    let drift_of = |d: &str| {
        let s: serde_json::Value =
            serde_json::from_str(&read(Path::new(d).join("summary.json"))).unwrap();
        s["cases"][0]["drift"].clone()
    };
    assert_eq!(drift_of(&full), drift_of(&cut));
}

/// `--stage` runs one stage after the one before is complete, and refuses (exit 2) a
/// stage out of range or a stage whose predecessor was not run.
#[test]
fn one_stage_at_a_time() {
    let t = Scratch::new("drift-stage");
    let f = t.join("s.yaml");
    fs::write(&f, check_study(300.0, 0.0, "{fixed: 4.0e-14}", 3, 5)).unwrap();
    let fs_ = f.to_str().unwrap();
    let out = t.at("out");
    // stage 1 before stage 0: refused, says which
    let o = wearwork(&["run", fs_, "--out", &out, "--stage", "1"]);
    assert_eq!(o.code, Some(2), "{}", o.describe());
    assert!(
        o.stderr.contains("stage 0") && !o.stderr.contains("panicked"),
        "{}",
        o.describe()
    );
    let o = wearwork(&["run", fs_, "--out", &out, "--stage", "3"]);
    assert_eq!(o.code, Some(2), "{}", o.describe());
    assert!(o.stderr.contains("0 to 2"), "{}", o.describe());
    let whole = t.at("whole");
    run_ok(&["run", fs_, "--out", &whole]);
    // stage 0 (the ordinary run), then each stage: the whole run's files
    let first = run_ok(&["run", fs_, "--out", &out, "--stage", "0"]);
    assert!(!first.contains("drift stage 1"), "{first}");
    run_ok(&["run", fs_, "--out", &out, "--stage", "1"]);
    let last = run_ok(&["run", fs_, "--out", &out, "--stage", "2"]);
    assert!(last.contains("every stage is complete"), "{last}");
    for rel in [
        "c/samples.csv",
        "drift/c/stage-02/c/samples.csv",
        "summary.json",
    ] {
        let strip = |t: String| t.replace(&whole, "").replace(&out, "");
        assert_eq!(
            strip(read(Path::new(&out).join(rel))),
            strip(read(Path::new(&whole).join(rel))),
            "{rel}"
        );
    }
}

/// The shipped drift study: valid, its rig sections those of the paper study, and a small
/// run of one case (2 samples, 1 s simulated) gives the drift section and a summary entry
/// per stage.
#[test]
fn shipped_drift_study_runs() {
    let t = Scratch::new("drift-study");
    let out = t.at("out");
    let stdout = run_ok(&[
        "run",
        &study("drift.yaml"),
        "--case",
        "case1",
        "--samples",
        "2",
        "--set",
        "time.t_end=1.0",
        "--set",
        "time.t_avg=0.5",
        "--out",
        &out,
    ]);
    assert!(stdout.contains("drift stage 3 of case `case1`"), "{stdout}");
    let s: serde_json::Value =
        serde_json::from_str(&read(Path::new(&out).join("summary.json"))).unwrap();
    assert_eq!(s["cases"][0]["drift"]["stage"].as_array().unwrap().len(), 4);
    let html = read(Path::new(&out).join("index.html"));
    assert!(html.contains("Wear drift over the planned test: case case1"));
    let o = wearwork(&["check", &study("drift.yaml")]);
    assert_eq!(o.code, Some(0), "{}", o.describe());
    assert!(
        o.stdout.contains("drift: 300 h in 4 stage(s) of 75 h"),
        "{}",
        o.stdout
    );
    // the rig sections are the paper study's
    let load = |n: &str| wearwork::study::load_file(Path::new(&study(n))).unwrap();
    let (d, p) = (load("drift.yaml"), load("delaune2000.yaml"));
    let json = |s: &wearwork::study::Study| {
        let v = serde_json::to_value(s).unwrap();
        ["rig", "support", "friction", "drive", "time", "regimes"].map(|k| v[k].clone())
    };
    assert_eq!(json(&d.study), json(&p.study));
    let cases = |s: &wearwork::study::Study| serde_json::to_value(&s.cases).unwrap();
    assert_eq!(cases(&d.study), cases(&p.study));
}

/// One verdict over the planned test (issue 30): the signed small study with a drift whose
/// wear coefficient opens the gap past any contact after the first stage says "suitable
/// for the first 100 h, then no verdict" on the title page, in the verdict box and in
/// `run`'s summary; the same study without wear says "suitable for the whole planned
/// 500 h".
#[test]
fn the_verdict_over_the_planned_test() {
    let t = Scratch::new("drift-verdict");
    let base =
        read(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/signoff/study.yaml"));
    let go = |name: &str, drift: &str| {
        let f = t.join(&format!("{name}.yaml"));
        fs::write(&f, format!("{base}{drift}")).unwrap();
        let out = t.at(name);
        let stdout = run_ok(&["run", f.to_str().unwrap(), "--samples", "40", "--out", &out]);
        (stdout, read(Path::new(&out).join("index.html")))
    };
    let scar = "  scar: {tube_radius: 6.9e-3, contact_width: 5.0e-3}\n";
    let (stdout, html) = go(
        "wearing",
        &format!("drift:\n  duration_h: 400\n  stages: 4\n  k: {{fixed: 1.0e-10}}\n{scar}"),
    );
    let sentence = "suitable for the first 100 h, then no verdict";
    assert!(
        stdout.contains(&format!("    over the planned test: {sentence}\n")),
        "{stdout}"
    );
    assert!(
        html.contains(&format!(
            "<li class=\"inconclusive\"><b>c1</b>: <span class=\"word\">inconclusive</span> — over the planned test: {sentence}; with the new specimens: suitable"
        )),
        "title page"
    );
    assert!(
        html.contains(&format!(
            "id=\"over-test-c1\">Over the planned test: <b>{sentence}</b>"
        )),
        "verdict box"
    );
    let (stdout, html) = go(
        "unworn",
        &format!("drift:\n  duration_h: 500\n  stages: 2\n  k: {{fixed: 0.0}}\n{scar}"),
    );
    let sentence = "suitable for the whole planned 500 h";
    assert!(
        stdout.contains(&format!("    over the planned test: {sentence}\n")),
        "{stdout}"
    );
    assert!(
        html.contains(&format!(
            "<li class=\"suitable\"><b>c1</b>: <span class=\"word\">suitable</span> — over the planned test: {sentence};"
        )),
        "title page"
    );
    assert!(html.contains(&format!("<b>{sentence}</b>")), "verdict box");
}
