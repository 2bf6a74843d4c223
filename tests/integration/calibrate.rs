//! `wearwork calibrate` with a joint design, on tests/fixtures/calibrate_g.yaml: Sobol's G
//! function of two variables, whose extremes ratio is (2 + a1) / a1 · (2 + a2) / a2, with two
//! bands that pass together only for a1 in about [0.82, 1.73] when a2 = 99 (the value the
//! block declares the paper's) and [1.03, 2.5] when a2 = 9. The best point is known in
//! advance: both rows, a2 = 99 (no departure), and of those the a1 closest to the study's
//! 2.0. The joint block is also run sharded, at other thread counts, and killed midway:
//! every time the same calibration.json bytes.

use crate::support::{Scratch, command, fixture, ok, read, read_json, wearwork};
use serde_json::Value;
use std::path::Path;
use std::process::Stdio;
use std::time::{Duration, Instant};

fn g() -> String {
    fixture("calibrate_g.yaml")
}

fn calibration(dir: &Path) -> Vec<u8> {
    std::fs::read(dir.join("calibration.json")).expect("calibration.json")
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

#[test]
fn joint_calibration_picks_the_known_best_point() {
    let t = Scratch::new("calibrate-joint-best");
    let out = t.at("out");
    let o = ok(&["calibrate", &g(), "--out", &out, "--threads", "2"]);
    assert!(o.stdout.contains("chosen: point "), "{}", o.describe());
    let c = read_json(t.join("out").join("calibration.json"));
    let j = &c["joint"];
    let points = j["points"].as_array().unwrap();
    assert_eq!(points.len(), 32);
    let chosen = &points[j["chosen"].as_u64().unwrap() as usize];
    let (a1, a2) = (num(&chosen["raw"][0]), num(&chosen["raw"][1]));
    // both rows at both seeds, the paper's a2, inside the band
    assert_eq!(chosen["score"]["rows"], 2, "{chosen}");
    assert_eq!(chosen["score"]["per_seed"], serde_json::json!([2, 2]));
    assert_eq!(a2, 99.0, "{chosen}");
    assert_eq!(chosen["departures"], 0);
    assert!((0.8..=1.75).contains(&a1), "a1 = {a1}");
    // the tie-breaks were exercised: points with a2 = 9 reproduce both rows too (they lose on
    // departures), and other a2 = 99 points reproduce both (they lose on distance)
    let full: Vec<&Value> = points.iter().filter(|p| p["score"]["rows"] == 2).collect();
    assert!(full.iter().any(|p| num(&p["raw"][1]) == 9.0), "{full:?}");
    let rivals: Vec<f64> = full
        .iter()
        .filter(|p| num(&p["raw"][1]) == 99.0 && p["index"] != chosen["index"])
        .map(|p| num(&p["raw"][0]))
        .collect();
    assert!(!rivals.is_empty());
    // the study's a1 is 2.0: the chosen one is the closest of the full-score paper points
    for r in &rivals {
        assert!((a1 - 2.0).abs() < (r - 2.0).abs(), "a1 {a1} against {r}");
    }
    assert!(
        j["decided_by"]
            .as_str()
            .unwrap()
            .starts_with("the distance to the study as written"),
        "{}",
        j["decided_by"]
    );
    // the ranking is the order of the rule
    let rank: Vec<usize> = j["ranking"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap() as usize)
        .collect();
    for w in rank.windows(2) {
        let (p, q) = (&points[w[0]], &points[w[1]]);
        let key = |p: &Value| {
            (
                -p["score"]["rows"].as_i64().unwrap(),
                p["departures"].as_i64().unwrap(),
                num(&p["distance"]),
            )
        };
        assert!(key(p) <= key(q), "{} before {}", p["index"], q["index"]);
    }
    // the page: the rule, one chart per unknown, every point, and the one-at-a-time view
    // (minijinja's HTML escaping writes `/` as `&#x2f;`, which a browser reads as `/`)
    let page = read(t.join("out").join("index.html")).replace("&#x2f;", "/");
    assert!(page.contains("Joint design") && page.contains("One at a time"));
    assert!(
        page.contains(
            "<b>Rule:</b> the most expectations reproduced with confidence over the seeds"
        )
    );
    assert_eq!(chosen["score"]["fragile"], 0, "{chosen}");
    assert_eq!(page.matches("<svg").count(), 2);
    assert!(page.contains(&format!(
        "joint/{:04}/seed-1/index.html",
        chosen["index"].as_u64().unwrap()
    )));
    // each point's runs are ordinary run folders with their reports
    assert!(t.join("out/joint/0000/seed-2/index.html").exists());
    assert!(t.join("out/joint/0031/point.json").exists());
    assert!(t.join("out/baseline/summary.json").exists());
}

/// Two shards (at one thread), then `calibrate` without --shard (at two): the same bytes as
/// one unsharded run; the last call reuses every point.
#[test]
fn a_sharded_joint_calibration_gives_the_same_bytes() {
    let t = Scratch::new("calibrate-joint-shards");
    let whole = t.join("whole");
    let split = t.join("split");
    let (w, s) = (whole.to_str().unwrap(), split.to_str().unwrap());
    ok(&[
        "calibrate",
        &g(),
        "--out",
        w,
        "--threads",
        "2",
        "--only",
        "joint",
    ]);
    for shard in ["0/2", "1/2"] {
        let o = ok(&[
            "calibrate",
            &g(),
            "--out",
            s,
            "--threads",
            "1",
            "--only",
            "joint",
            "--shard",
            shard,
        ]);
        assert!(
            o.stdout.contains("16 of 32 joint points finished"),
            "{}",
            o.describe()
        );
        assert!(!split.join("calibration.json").exists());
        assert!(!split.join("index.html").exists());
    }
    let o = ok(&[
        "calibrate",
        &g(),
        "--out",
        s,
        "--threads",
        "2",
        "--only",
        "joint",
    ]);
    assert_eq!(
        o.stderr.matches("(finished before)").count(),
        32,
        "{}",
        o.describe()
    );
    assert!(
        calibration(&whole) == calibration(&split),
        "calibration.json differs"
    );
}

/// A calibration killed midway (SIGKILL: no chance to tidy up) and run again gives the
/// same calibration.json as one never interrupted.
#[cfg(unix)]
#[test]
fn a_killed_joint_calibration_resumes_to_the_same_bytes() {
    let t = Scratch::new("calibrate-joint-kill");
    let reference = t.join("reference");
    let out = t.join("out");
    let (r, o_) = (reference.to_str().unwrap(), out.to_str().unwrap());
    ok(&["calibrate", &g(), "--out", r, "--only", "joint"]);
    let args = [
        "calibrate",
        g().leak(),
        "--out",
        o_,
        "--only",
        "joint",
        "--threads",
        "1",
    ];
    let mut child = command(&args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let done = |d: &Path| {
        (0..32)
            .filter(|i| d.join(format!("joint/{i:04}/point.json")).exists())
            .count()
    };
    let t0 = Instant::now();
    while done(&out) < 3 {
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "no point finished in 120 s"
        );
        if child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let finished = done(&out);
    eprintln!("killed with {finished} of 32 points finished");
    assert!(!out.join("calibration.json").exists() || finished == 32);
    let o = ok(&[
        "calibrate",
        &g(),
        "--out",
        o_,
        "--only",
        "joint",
        "--threads",
        "2",
    ]);
    assert!(
        o.stderr.matches("(finished before)").count() >= finished.min(3),
        "{}",
        o.describe()
    );
    assert!(
        calibration(&reference) == calibration(&out),
        "calibration.json differs"
    );
}

#[test]
fn calibrate_refuses_a_shard_without_a_joint_design() {
    let t = Scratch::new("calibrate-joint-refused");
    let out = t.at("out");
    let o = wearwork(&[
        "calibrate",
        &fixture("expect/expect.yaml"),
        "--shard",
        "0/2",
        "--out",
        &out,
    ]);
    assert_eq!(o.code, Some(2), "{}", o.describe());
    assert!(o.stderr.contains("has no `calibration"), "{}", o.describe());
    let o = wearwork(&[
        "calibrate",
        &g(),
        "--shard",
        "0/2",
        "--only",
        "oat",
        "--out",
        &out,
    ]);
    assert_eq!(o.code, Some(2), "{}", o.describe());
    assert!(
        o.stderr.contains("--shard distributes the joint points"),
        "{}",
        o.describe()
    );
    let o = wearwork(&["calibrate", &g(), "--shard", "2/2", "--out", &out]);
    assert_eq!(o.code, Some(2), "{}", o.describe());
}
