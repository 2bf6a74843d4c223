//! A measured force history replayed (`drive.measured`, issue 32): a record that samples
//! a harmonic force gives the harmonic force's response, once and repeated; every lane
//! kernel replays it bit for bit as the scalar reference; a drawn scale; a changed file
//! is another run; the record's bad input at its key.

use crate::support::{Scratch, bad_input, ok, read_json, wearwork};
use std::f64::consts::PI;
use wearwork::dynamics::params::Params;
use wearwork::dynamics::{self, NoHistory, Options, VecHistory};
use wearwork::study;

/// A scratch folder of this test process (removed when the test ends).
fn dir(name: &str) -> Scratch {
    Scratch::new(&format!("replay-{name}"))
}

/// The harmonic force of the check: f = 9 Hz, 3 N at 20° along x, 1.5 N at −70° along y,
/// and its third harmonic (0.8 N at 45°, 0.4 N at 0°).
const F_HZ: f64 = 9.0;
const XS: [(f64, f64, f64); 2] = [(1.0, 3.0, 20.0), (3.0, 0.8, 45.0)];
const YS: [(f64, f64, f64); 2] = [(1.0, 1.5, -70.0), (3.0, 0.4, 0.0)];

fn harmonic_force(t: f64, terms: &[(f64, f64, f64)]) -> f64 {
    terms
        .iter()
        .map(|&(h, a, ph)| a * (2.0 * PI * h * F_HZ * t + ph.to_radians()).cos())
        .sum()
}

/// The record of that force at `per_period` rows a period, for `periods` periods (the last
/// row one interval before the end: not a repeat of the first).
fn record(per_period: usize, periods: usize) -> String {
    let dt = 1.0 / (F_HZ * per_period as f64);
    let mut o =
        String::from("# the harmonic force of tests/integration/replay.rs\nt_s,fx_n,fy_n\n");
    for i in 0..per_period * periods {
        let t = i as f64 * dt;
        o.push_str(&format!(
            "{t:.17e},{:.17e},{:.17e}\n",
            harmonic_force(t, &XS),
            harmonic_force(t, &YS)
        ));
    }
    o
}

const BEAM: &str = "name: beam_replay
rig:
  normalisation: contact
  basis:
    beam:
      n_modes: 3
      xi: [0.03, 0.02, 0.02]
      model:
        segments:
          - {length: 0.551, d_outer: 13.8e-3, d_inner: 9.5e-3, e: 2.14e11, rho: 8440.0, elements: 24}
        bodies:
          - {at: 0.551, mass: 1.51, inertia: 1.58e-3, offset: 0.0295}
        contact_at: 0.404
        drive_at: {body: 0}
support:
  kc: 2.4e6
  gap: GAP
friction:
  model: stick_slip
  mu: 0.2
drive:
DRIVE  at: 0.3
time:
  dt: 3.0e-5
  t_end: TEND
  t_avg: 1.0
cases:
  - name: c1
    names: {s: drive.measured.scale}
    random:
      mu: {uniform: {min: 0.19, max: 0.21}}
";

fn beam(drive: &str, gap: &str, t_end: f64) -> String {
    let text = BEAM
        .replace("DRIVE", drive)
        .replace("GAP", gap)
        .replace("TEND", &t_end.to_string());
    if drive.contains("measured") {
        text
    } else {
        text.replace("\n    names: {s: drive.measured.scale}", "")
    }
}

const HARMONIC: &str = "  harmonic:
    f_hz: 9.0
    fx: {amplitude_n: 3.0, phase_deg: 20.0}
    fy: {amplitude_n: 1.5, phase_deg: -70.0}
    harmonics:
      - {order: 3, fx: {amplitude_n: 0.8, phase_deg: 45.0}, fy: {amplitude_n: 0.4}}
";

/// The nominal parameters of a study written into `d` as `name`.
fn nominal(d: &std::path::Path, name: &str, text: &str) -> Params {
    let f = d.join(name);
    std::fs::write(&f, text).unwrap();
    let l = study::load_str(text, &f.to_string_lossy()).unwrap();
    l.case("c1", &[]).unwrap().nominal_params()
}

/// The contact point's motion over the last two periods.
fn tail(p: &Params) -> VecHistory {
    let from = p.time.t_end - 2.0 / F_HZ;
    let mut h = VecHistory::new(p, from, p.time.t_end, 10_000_000);
    dynamics::simulate(p, &Options::default(), &mut h).unwrap();
    h
}

/// (4, last check) A record that samples the harmonic force (200 rows a period) replays
/// to the harmonic force's response: with a gap no motion reaches, the contact point's
/// motion over the last two periods after 8 s, repeated (one period) and once (the whole
/// run), deviates from the harmonic drive's by less than 0.5 % of its largest value
/// (measured: 8.2e-5 of it, from the linear interpolation between rows);
/// a period one row short (P = the span, the default's wrong convention) drifts by far
/// more than that. A scale s = 0.5 halves the motion (the system is linear without
/// contact) within 1e-12.
#[test]
fn a_record_of_a_harmonic_force_replays_to_its_response() {
    let d = dir("response");
    let t_end = 8.0 + 2.0 / F_HZ;
    std::fs::write(d.join("one_period.csv"), record(200, 1)).unwrap();
    std::fs::write(
        d.join("whole_run.csv"),
        record(200, (t_end * F_HZ).ceil() as usize + 1),
    )
    .unwrap();
    let harm = nominal(d.path(), "harmonic.yaml", &beam(HARMONIC, "0.5", t_end));
    let reference = tail(&harm);
    assert!(reference.rows.iter().all(|r| r.f_n == 0.0), "no contact");
    let peak = reference
        .rows
        .iter()
        .map(|r| r.ux.abs().max(r.uy.abs()))
        .fold(0.0, f64::max);
    assert!(peak > 1e-6, "a response to compare: {peak:e} m");
    let deviation = |h: &VecHistory, scale: f64| {
        assert_eq!(h.rows.len(), reference.rows.len());
        h.rows
            .iter()
            .zip(&reference.rows)
            .map(|(a, b)| (a.ux - scale * b.ux).abs().max((a.uy - scale * b.uy).abs()))
            .fold(0.0, f64::max)
            / peak
    };
    let measured = |extra: &str| format!("  measured:\n    file: {extra}\n");
    for (name, drive) in [
        ("repeated", measured("one_period.csv\n    repeat: true")),
        ("once", measured("whole_run.csv")),
    ] {
        let p = nominal(
            d.path(),
            &format!("{name}.yaml"),
            &beam(&drive, "0.5", t_end),
        );
        let m = p.drive.measured().expect("a measured drive");
        assert!(
            (m.mean_hz - F_HZ).abs() < 0.02 * F_HZ,
            "{name}: {}",
            m.mean_hz
        );
        let dev = deviation(&tail(&p), 1.0);
        eprintln!("replayed {name}: largest deviation {dev:.3e} of the peak");
        assert!(dev < 5e-3, "{name}: {dev:e}");
    }
    // the wrong period (the span, one interval short): the replay runs 0.5 % fast
    let p = nominal(
        d.path(),
        "short_period.yaml",
        &beam(
            &measured("one_period.csv\n    repeat: true\n    period_s: 0.11055555555555556"),
            "0.5",
            t_end,
        ),
    );
    let dev = deviation(&tail(&p), 1.0);
    eprintln!("replayed with the span as its period: deviation {dev:.3e} of the peak");
    assert!(dev > 2e-2, "a wrong period is seen: {dev:e}");
    // the scale, drawn by its short name
    let text = beam(&measured("one_period.csv\n    repeat: true"), "0.5", t_end);
    let f = d.join("scaled.yaml");
    std::fs::write(&f, &text).unwrap();
    let l = study::load_str(&text, &f.to_string_lossy()).unwrap();
    let rc = l
        .case("c1", &[("s".into(), study::schema::Scalar::Number(0.5))])
        .unwrap();
    let p = rc.nominal_params();
    assert_eq!(p.drive.measured().unwrap().scale, 0.5);
    let half = tail(&p);
    let full = tail(&nominal(d.path(), "full.yaml", &text));
    let worst = half
        .rows
        .iter()
        .zip(&full.rows)
        .map(|(a, b)| (a.ux - 0.5 * b.ux).abs().max((a.uy - 0.5 * b.uy).abs()))
        .fold(0.0, f64::max);
    assert!(worst < 1e-12 * peak, "{worst:e}");
}

/// Every lane kernel replays the record, bit for bit, as the scalar reference gives each
/// sample alone, with contact (a gap the motion reaches) and a scale per sample.
#[test]
fn lanes_replay_bit_for_bit() {
    let d = dir("lanes");
    std::fs::write(d.join("one_period.csv"), record(150, 1)).unwrap();
    let text = beam(
        "  measured:\n    file: one_period.csv\n    repeat: true\n    scale: 40.0\n",
        "0.2e-3",
        1.3,
    );
    let base = nominal(d.path(), "lanes.yaml", &text);
    let ps: Vec<Params> = (0..19)
        .map(|i| {
            let mut p = base.clone();
            if let dynamics::params::DriveParams::Measured(m) = &mut p.drive {
                m.scale = 30.0 + 2.0 * i as f64;
            }
            p.friction.mu_d = 0.15 + 0.01 * i as f64;
            p.friction.mu_s = p.friction.mu_d;
            p
        })
        .collect();
    let single: Vec<_> = ps
        .iter()
        .map(|p| dynamics::simulate(p, &Options::default(), &mut NoHistory))
        .collect();
    let touched = single
        .iter()
        .filter(|r| r.as_ref().is_ok_and(|r| r.outputs.contact_fraction > 0.0))
        .count();
    assert!(touched > 10, "the tube reaches the support: {touched}");
    for kernel in dynamics::LaneKernel::ALL {
        if !kernel.available() {
            eprintln!("SKIPPED: {} is not available here", kernel.name());
            continue;
        }
        let refs: Vec<&Params> = ps.iter().collect();
        let batch = dynamics::simulate_batch_on(kernel, &refs);
        for (i, (b, s)) in batch.iter().zip(&single).enumerate() {
            assert_eq!(b, s, "sample {i} on {}", kernel.name());
        }
    }
}

/// A run records the history's SHA-256 (run.json, provenance.json) and keeps a copy in
/// `inputs/` that `report DIR` reads; `check` previews it; resuming after the file changed is refused, naming the input files.
#[test]
fn a_changed_record_is_another_run() {
    let d = dir("identity");
    std::fs::write(d.join("one_period.csv"), record(150, 1)).unwrap();
    let text = beam(
        "  measured:\n    file: one_period.csv\n    repeat: true\n",
        "0.925e-3",
        1.2,
    );
    let f = d.join("study.yaml");
    std::fs::write(&f, text).unwrap();
    let f = f.to_string_lossy().into_owned();
    let c = ok(&["check", &f]);
    assert!(
        c.stdout
            .contains("drive: the measured force history `one_period.csv` (150 rows"),
        "{}",
        c.stdout
    );
    let out = d.join("run").to_string_lossy().into_owned();
    ok(&["run", &f, "--samples", "4", "--out", &out]);
    let run = read_json(d.join("run/c1/run.json"));
    let sha = run["inputs"][0]["sha256"].as_str().unwrap().to_string();
    assert_eq!(sha.len(), 64);
    assert_eq!(run["inputs"][0]["file"], "one_period.csv");
    let prov = read_json(d.join("run/provenance.json"));
    assert_eq!(prov["inputs"][0]["sha256"], sha.as_str());
    // the folder keeps a copy, which its own study reads: `report DIR` renders again
    assert_eq!(
        std::fs::read(d.join("run/inputs/one_period.csv")).unwrap(),
        std::fs::read(d.join("one_period.csv")).unwrap()
    );
    ok(&["report", &out]);
    // the report draws the record as it is replayed (one period), in the study's words
    let html = std::fs::read_to_string(d.join("run/index.html")).unwrap();
    assert!(html.contains("Measured drive force"), "the history figure");
    assert!(
        html.contains("The measured force history (150 rows), interpolated as the simulation replays it and multiplied by the nominal scale 1, over one replay period ("),
        "the history caption"
    );
    assert!(!html.contains("eccentric mass"), "no generator words");
    // the record changed: a resume is another run's
    std::fs::write(d.join("one_period.csv"), record(151, 1)).unwrap();
    let o = wearwork(&["run", &f, "--samples", "4", "--out", &out, "--resume"]);
    assert_ne!(o.code, Some(0), "{}", o.stderr);
    assert!(o.stderr.contains("input files differ"), "{}", o.stderr);
}

/// The record's bad input, at `check`, at its key's line and column, exit 2: the file
/// missing, outside the study's folder, unsorted, with NaN, with a wrong header, shorter
/// than the run when not repeated; a period shorter than the record, a period without
/// `repeat`, a negative scale, a second drive form beside it.
#[test]
fn bad_records_are_refused_at_their_key() {
    let d = dir("bad");
    let good = record(100, 1);
    let files = [
        ("ok.csv", good.clone()),
        (
            "unsorted.csv",
            "t_s,fx_n,fy_n\n0,1,1\n0.2,1,1\n0.1,1,1\n".to_string(),
        ),
        ("nan.csv", "t_s,fx_n,fy_n\n0,1,1\n0.1,nan,1\n".to_string()),
        ("header.csv", "time,fx,fy\n0,1,1\n0.1,1,1\n".to_string()),
    ];
    for (n, t) in &files {
        std::fs::write(d.join(n), t).unwrap();
    }
    let m = |body: &str| format!("  measured:\n{body}");
    let cases = [
        (
            "missing",
            m("    file: nowhere.csv\n"),
            "`drive.measured.file`: `nowhere.csv`: cannot open",
        ),
        (
            "outside",
            m("    file: ../ok.csv\n"),
            "is not a relative path inside the study's folder",
        ),
        (
            "unsorted",
            m("    file: unsorted.csv\n    repeat: true\n"),
            "`unsorted.csv` line 4: t_s = 0.1 is not after",
        ),
        (
            "nan",
            m("    file: nan.csv\n    repeat: true\n"),
            "`nan.csv` line 3, column `fx_n`: `nan` is not a finite number",
        ),
        (
            "header",
            m("    file: header.csv\n    repeat: true\n"),
            "`header.csv` line 1: the header is `time,fx,fy`",
        ),
        (
            "short",
            m("    file: ok.csv\n"),
            "shorter than the run (`time.t_end` = 1.2 s",
        ),
        (
            "period",
            m("    file: ok.csv\n    repeat: true\n    period_s: 0.05\n"),
            "`drive.measured.period_s`: the replay period 0.05 s is shorter than the record",
        ),
        (
            "period_once",
            m("    file: ok.csv\n    period_s: 0.2\n"),
            "`drive.measured.period_s`: a replay period is given but `repeat` is false",
        ),
        (
            "negative_scale",
            m("    file: ok.csv\n    repeat: true\n    scale: -1.0\n"),
            "`drive.measured.scale`: must be zero or positive",
        ),
        (
            "two_forms",
            format!(
                "{}{}",
                m("    file: ok.csv\n    repeat: true\n"),
                "  harmonic: {f_hz: 9.0, fx: {amplitude_n: 1.0}}\n"
            ),
            "`drive` has both `harmonic` and `measured`",
        ),
    ];
    let mut problems = Vec::new();
    for (name, drive, message) in &cases {
        let f = d.join(&format!("{name}.yaml"));
        std::fs::write(&f, beam(drive, "0.925e-3", 1.2)).unwrap();
        let f = f.to_string_lossy().into_owned();
        let o = bad_input(&["check", &f]);
        let head = o.stderr.lines().next().unwrap_or_default().to_string();
        let pos = head
            .strip_prefix(&format!("error: {f}:"))
            .unwrap_or_default();
        let mut nums = pos.split(':');
        let located = nums.next().is_some_and(|x| x.parse::<u32>().is_ok())
            && nums.next().is_some_and(|x| x.parse::<u32>().is_ok());
        if !(located && head.contains(message)) {
            problems.push(format!(
                "{name}: expected line:col and `{message}`, got {head}"
            ));
        }
    }
    assert!(problems.is_empty(), "\n{}", problems.join("\n"));
}

/// `init --drive measured` writes a study that replays an example record it writes beside
/// it (one period of an elliptic force at the study's drive frequency, the scale drawn
/// instead of the frequency) for every basis: the study checks, its replay period is the
/// frequency's, it runs, and its report draws the record; an existing record is never
/// replaced without `--force` (exit 2, untouched; the study not written either).
#[test]
fn init_writes_a_replayed_study_and_its_record() {
    let t = Scratch::new("replay-init");
    for basis in ["tabulated", "beam", "hybrid"] {
        let sub = t.join(basis);
        std::fs::create_dir_all(&sub).unwrap();
        let file = sub.join("s.yaml").to_string_lossy().into_owned();
        let o = ok(&[
            "init", "--drive", "measured", "--basis", basis, "--out", &file,
        ]);
        assert!(o.stdout.contains("drive_force.csv"), "{}", o.stdout);
        let text = std::fs::read_to_string(&file).unwrap();
        assert!(
            text.contains("  measured:\n    ") && !text.contains("m1:"),
            "{text}"
        );
        assert!(text.contains("drive.measured.scale: {uniform"), "{text}");
        assert!(!text.contains("beta: {uniform") && !text.contains("f:    {uniform"));
        let record = std::fs::read_to_string(sub.join("drive_force.csv")).unwrap();
        assert_eq!(record.lines().filter(|l| !l.starts_with('#')).count(), 201);
        // the record's frequency, as its comment states it (the template's drive frequency)
        let f: f64 = record
            .split("elliptic force at ")
            .nth(1)
            .and_then(|r| r.split(" Hz").next())
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("{record}"));
        let want = if basis == "beam" { 11.29 } else { 15.9 };
        assert_eq!(f, want, "{basis}");
        let c = ok(&["check", &file]);
        let every = c
            .stdout
            .split("replayed every ")
            .nth(1)
            .and_then(|r| r.split(" s").next())
            .unwrap_or_else(|| panic!("{}", c.stdout));
        let period: f64 = every.parse().unwrap();
        assert!(
            ((period * f) - 1.0).abs() < 1e-3,
            "{basis}: period {period} s at {f} Hz"
        );
        assert!(c.stdout.contains("mean frequency"), "{}", c.stdout);
        let run = sub.join("run").to_string_lossy().into_owned();
        ok(&[
            "run",
            &file,
            "--samples",
            "2",
            "--threads",
            "1",
            "--out",
            &run,
        ]);
        let html = std::fs::read_to_string(sub.join("run/index.html")).unwrap();
        assert!(html.contains("Measured drive force"), "{basis}");
    }
    // the record exists: refused, nothing written; replaced with --force
    let file = t
        .join("tabulated/again.yaml")
        .to_string_lossy()
        .into_owned();
    std::fs::write(t.join("tabulated/drive_force.csv"), "mine\n").unwrap();
    let o = bad_input(&["init", "--drive", "measured", "--out", &file]);
    assert!(
        o.stderr.contains("drive_force.csv exists") && o.stderr.contains("--force"),
        "{}",
        o.stderr
    );
    assert!(!std::path::Path::new(&file).exists());
    assert_eq!(
        std::fs::read_to_string(t.join("tabulated/drive_force.csv")).unwrap(),
        "mine\n"
    );
    ok(&["init", "--drive", "measured", "--out", &file, "--force"]);
    assert!(
        std::fs::read_to_string(t.join("tabulated/drive_force.csv"))
            .unwrap()
            .contains("t_s,fx_n,fy_n")
    );
}
