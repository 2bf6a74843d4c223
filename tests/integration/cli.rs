//! CLI and study-file tests: the `wearwork` binary run as a user runs it.
//!
//! Fixture: `tests/fixtures/small.yaml` (a small valid study, 2 tabulated modes, 2 s per
//! sample). The bad studies have their own module, `bad_studies.rs`.

use crate::support::{
    FIXTURES, Out, Scratch, StudyVariant, bad_input, close, number_after, ok, read, small,
    stdout_json, study, wearwork,
};
use serde_json::Value;
use std::path::Path;

fn num(v: &Value, path: &str) -> f64 {
    let mut cur = v;
    for k in path.split('.') {
        cur = &cur[k];
    }
    cur.as_f64()
        .unwrap_or_else(|| panic!("`{path}` is not a number in {v:#}"))
}

// ---------------------------------------------------------------------------------------
// check on valid studies

/// `check` output: a header line, then exactly one line per case, each with its stability
/// limit and followed by the preview of its nominal sample (contact, regime, W̄; one line
/// more, saying so, when it never touches the support; then the drive's force amplitude),
/// and no plausibility warning.
fn assert_check_report(o: &Out, study_name: &str, cases: &[&str]) {
    assert!(!o.stderr.contains("warning: "), "{}", o.describe());
    let all: Vec<&str> = o.stdout.lines().collect();
    let mut lines = vec![all[0]];
    let mut rest = all[1..].iter().copied();
    while let Some(case_line) = rest.next() {
        if case_line.starts_with("labelling rules in force") {
            // the rules in force follow the cases (study::regime_rules::text)
            break;
        }
        lines.push(case_line);
        let preview = rest
            .next()
            .unwrap_or_else(|| panic!("no preview: {}", o.describe()));
        let contact = number_after(preview, "    nominal sample: contact ")
            .unwrap_or_else(|| panic!("no nominal-sample preview: `{preview}`"));
        let wbar = number_after(preview, " W̄ ")
            .unwrap_or_else(|| panic!("no W̄ in the preview `{preview}`"));
        assert!(
            (0.0..=100.0).contains(&contact)
                && preview.contains(" % of the time, ")
                && wbar >= 0.0
                && preview.ends_with(" mW"),
            "`{preview}`"
        );
        if contact == 0.0 {
            let never = rest.next().unwrap_or_default();
            assert!(
                never.starts_with("    the nominal sample never touches the support: the gap (radial clearance g/2 = "),
                "`{never}` after `{preview}`"
            );
        }
        // the drive's force amplitude (issue 32)
        let drive = rest.next().unwrap_or_default();
        assert!(
            drive.starts_with("    drive: ") && drive.contains(" N"),
            "`{drive}` after `{preview}`"
        );
    }
    assert_eq!(lines.len(), 1 + cases.len(), "{}", o.describe());
    assert!(
        lines[0].contains(&format!("study `{study_name}` is valid"))
            && lines[0].contains(&format!("{} case(s)", cases.len())),
        "{}",
        o.describe()
    );
    for (line, case) in lines[1..].iter().zip(cases) {
        assert!(
            line.trim_start().starts_with(&format!("{case}:")),
            "expected a line for `{case}`: {}",
            o.describe()
        );
        let limit = number_after(line, "stability limit ")
            .unwrap_or_else(|| panic!("no stability limit in `{line}`"));
        let dt = number_after(line, "dt ").unwrap_or_else(|| panic!("no dt in `{line}`"));
        assert!(
            limit.is_finite() && limit > 0.0 && dt <= limit,
            "dt {dt} and limit {limit} in `{line}`"
        );
    }
}

#[test]
fn check_embedded_paper_study() {
    let o = ok(&["check"]);
    assert_check_report(&o, "delaune2000", &["case1", "case2"]);
    assert!(o.stdout.contains("6 modes"), "{}", o.describe());
}

#[test]
fn check_paper_study_file() {
    let file = study("delaune2000.yaml");
    let o = ok(&["check", &file]);
    assert!(
        o.stdout.starts_with(&format!("{file}: ")),
        "{}",
        o.describe()
    );
    assert_check_report(&o, "delaune2000", &["case1", "case2"]);
    // the embedded study is the same file
    let embedded = ok(&["check"]);
    assert_eq!(
        o.stdout.lines().skip(1).collect::<Vec<_>>(),
        embedded.stdout.lines().skip(1).collect::<Vec<_>>()
    );
}

#[test]
fn check_rig_beam_study_file() {
    let o = ok(&["check", &study("rig_beam.yaml")]);
    assert_check_report(&o, "rig_beam", &["case1", "case2"]);
    assert!(o.stdout.contains("6 modes"), "{}", o.describe());
}

#[test]
fn check_small_fixture() {
    let o = ok(&["check", &small()]);
    assert_check_report(&o, "small", &["c1"]);
    assert!(
        o.stdout.contains("2 modes") && o.stdout.contains("random: f, g"),
        "{}",
        o.describe()
    );
}

// ---------------------------------------------------------------------------------------
// a missing study file (the corpus of bad studies: bad_studies.rs)

#[test]
fn missing_study_file_is_bad_input() {
    let o = bad_input(&["check", &format!("{FIXTURES}/no_such_study.yaml")]);
    assert!(
        o.stderr.contains("cannot read study file") && o.stderr.contains("no_such_study.yaml"),
        "{}",
        o.describe()
    );
}

// ---------------------------------------------------------------------------------------
// modes

#[test]
fn modes_json_paper_table1() {
    let o = ok(&["modes", &study("delaune2000.yaml"), "--json"]);
    let v = stdout_json(&o);
    let modes = v.as_array().expect("a JSON array");
    assert_eq!(modes.len(), 6);
    let f = [11.1, 96.0, 239.0, 500.0, 1010.0, 1780.0];
    let m = [0.83, 0.45, 0.25, 0.22, 0.17, 0.16];
    let k = [4.04e3, 1.64e5, 5.64e5, 2.16e6, 6.85e6, 2.00e7];
    let xi = [0.0037, 0.0142, 0.015, 0.015, 0.015, 0.015];
    let phi_drive = [1.075, -0.07989, -0.1319, -0.09568, 0.06687, 0.05068];
    let phi_contact = [0.4553, 0.9927, 0.8530, 0.5421, 0.6707, 0.8348];
    let mut keys = vec![
        "beam_f_hz",
        "f_hz",
        "k_n_per_m",
        "m_kg",
        "phi_contact",
        "phi_drive",
        "source",
        "xi",
    ];
    keys.sort();
    for (i, mode) in modes.iter().enumerate() {
        let obj = mode.as_object().expect("each mode is an object");
        let mut got: Vec<&str> = obj.keys().map(|s| s.as_str()).collect();
        got.sort();
        assert_eq!(got, keys, "keys of mode {i}");
        assert_eq!(num(mode, "f_hz"), f[i], "f of mode {i}");
        assert_eq!(num(mode, "m_kg"), m[i], "m of mode {i}");
        // the paper study's k is m (2π f)² from Table 1's f and m: Table 1's k within 1 %
        assert!(
            close(num(mode, "k_n_per_m"), k[i], 0.01 * k[i]),
            "k of mode {i}"
        );
        assert_eq!(num(mode, "xi"), xi[i], "xi of mode {i}");
        // φ from the fitted beam model under max |φ| = 1 (support at 320 mm), to 4 digits
        assert!(
            close(num(mode, "phi_contact"), phi_contact[i], 5e-4),
            "phi_contact of mode {i}: {}",
            num(mode, "phi_contact")
        );
        assert!(
            close(
                num(mode, "phi_drive"),
                phi_drive[i],
                5e-4 * phi_drive[i].abs()
            ),
            "phi_drive of mode {i}: {}",
            num(mode, "phi_drive")
        );
    }
}

/// `modes --fit`: the study's beam model and the best fit against the measured table,
/// per normalisation side by side; the numbers agree with the JSON and with `modes` of a
/// beam basis (the same model's frequencies); a study without a fit, or with a tabulated
/// basis, is refused with exit 2.
#[test]
fn modes_fit_compares_both_readings() {
    let t = Scratch::new("modes-fit");
    let fit = StudyVariant::of(study("rig_hybrid.yaml")).edit(
        "      measured:\n",
        "      fit:\n        normalisations: [contact, max_abs]\n        starts: 3\n        unknowns:\n          - {path: bodies.0.mass, min: 0.3, max: 3.0, why: the generator is not weighed}\n          - {path: bodies.0.inertia, min: 1.0e-4, max: 1.0e-2, why: nor its inertia}\n      measured:\n",
    );
    let p = fit.write(&t, "fit.yaml");
    let o = ok(&["modes", &p, "--fit"]);
    for want in [
        "the study's model as written:",
        "best fit under each normalisation:",
        "| contact",
        "| max_abs",
        "bodies.0.mass",
        "the generator is not weighed",
    ] {
        assert!(o.stdout.contains(want), "no `{want}`: {}", o.describe());
    }
    // the study's model: 6 rows, mode 1 of the 1.51 kg generator at 7.88 Hz in both groups
    let lines: Vec<&str> = o.stdout.lines().collect();
    let h = lines
        .iter()
        .position(|l| l.trim_start().starts_with("mode "))
        .unwrap();
    let row1: Vec<&str> = lines[h + 1].split_whitespace().collect();
    assert_eq!(row1[0], "1", "{row1:?}");
    assert_eq!(row1[1], "11.10");
    assert_eq!(row1[2], "0.830");
    let j = stdout_json(&ok(&["modes", &p, "--fit", "--json"]));
    let cur = &j["current"];
    assert_eq!(cur.as_array().unwrap().len(), 2);
    let f1 = cur[0]["rows"][0]["f_model"].as_f64().unwrap();
    assert!(close(f1, 7.88, 0.01), "f1 {f1}");
    assert_eq!(row1[4], format!("{f1:.2}"));
    assert_eq!(cur[1]["rows"][0]["f_model"].as_f64().unwrap(), f1);
    // the beam basis of the same model gives the same f1
    let beam = stdout_json(&ok(&["modes", &study("rig_beam.yaml"), "--json"]));
    assert!(close(beam[0]["f_hz"].as_f64().unwrap(), f1, 1e-9 * f1));
    // each fit is no worse than the study's values under the same normalisation, and stays
    // inside its bounds
    for (c, f) in cur
        .as_array()
        .unwrap()
        .iter()
        .zip(j["fits"].as_array().unwrap())
    {
        let (rc, rf) = (
            c["rms"].as_f64().unwrap(),
            f["evaluation"]["rms"].as_f64().unwrap(),
        );
        assert!(
            rf <= rc * (1.0 + 1e-9),
            "fit {rf} worse than the study {rc}"
        );
        for u in f["unknowns"].as_array().unwrap() {
            let v = u["value"].as_f64().unwrap();
            assert!(v >= u["min"].as_f64().unwrap() && v <= u["max"].as_f64().unwrap());
        }
    }
    // Table 1 read as max |φ| = 1 fits the beam better than as φ_contact = 1
    let rms = |i: usize| j["fits"][i]["evaluation"]["rms"].as_f64().unwrap();
    assert!(rms(1) < rms(0), "max_abs {} contact {}", rms(1), rms(0));

    let o = bad_input(&["modes", &study("rig_hybrid.yaml"), "--fit"]);
    assert!(
        o.stderr.contains("declares no fit") && o.stderr.contains("`rig.basis.hybrid`"),
        "{}",
        o.describe()
    );
    let o = bad_input(&["modes", &small(), "--fit"]);
    assert!(o.stderr.contains("tabulated basis"), "{}", o.describe());
}

#[test]
fn modes_rig_beam_text_compares_with_measured() {
    let o = ok(&["modes", &study("rig_beam.yaml")]);
    let lines: Vec<&str> = o.stdout.lines().collect();
    let header = lines
        .iter()
        .position(|l| l.trim_start().starts_with("mode"))
        .unwrap_or_else(|| panic!("no table header: {}", o.describe()));
    assert!(lines[header].contains("measured f"), "{}", o.describe());
    let rows: Vec<Vec<&str>> = lines[header + 1..]
        .iter()
        .map(|l| l.split_whitespace().collect())
        .filter(|r: &Vec<&str>| !r.is_empty())
        .collect();
    assert_eq!(rows.len(), 6, "{}", o.describe());
    let measured = [11.1, 96.0, 239.0, 500.0, 1010.0, 1780.0];
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r[0], (i + 1).to_string(), "row {i}: {r:?}");
        // mode, f, m, k, xi, phi contact, phi drive, measured f, Δf, measured m, source
        assert_eq!(r.len(), 11, "row {i}: {r:?}");
        assert_eq!(r[10], "computed", "row {i}: {r:?}");
        let f: f64 = r[1].parse().unwrap();
        let fm: f64 = r[7].parse().unwrap();
        let df: f64 = r[8].parse().unwrap();
        assert_eq!(fm, measured[i], "row {i}: {r:?}");
        assert!(
            close(df, 100.0 * (f - fm) / fm, 0.1),
            "row {i}: Δf {df} % for f {f} and measured {fm}"
        );
        assert_eq!(r[5].parse::<f64>().unwrap(), 1.0, "contact normalisation");
    }
}

#[test]
fn modes_unknown_case_lists_cases() {
    let o = bad_input(&["modes", &study("delaune2000.yaml"), "--case", "nosuch"]);
    assert!(
        o.stderr.contains("`nosuch`") && o.stderr.contains("case1, case2"),
        "{}",
        o.describe()
    );
}

// ---------------------------------------------------------------------------------------
// simulate

fn simulate_json(extra: &[&str]) -> Value {
    let file = small();
    let mut args = vec!["simulate", file.as_str(), "--case", "c1", "--json"];
    args.extend_from_slice(extra);
    stdout_json(&ok(&args))
}

#[test]
fn simulate_json_small_nominal() {
    let v = simulate_json(&[]);
    let obj = v.as_object().expect("one JSON object");
    for k in [
        "wbar_w",
        "contact_fraction",
        "impacts_per_second",
        "fn_max_n",
        "regime",
        "inputs",
    ] {
        assert!(obj.contains_key(k), "no `{k}` in {v:#}");
    }
    let w = num(&v, "wbar_w");
    let cf = num(&v, "contact_fraction");
    assert!(w.is_finite() && w >= 0.0, "wbar_w {w}");
    assert!((0.0..=1.0).contains(&cf), "contact_fraction {cf}");
    assert!(num(&v, "impacts_per_second") >= 0.0);
    assert!(num(&v, "fn_max_n") >= 0.0);
    let regime = v["regime"].as_str().expect("regime is a word");
    assert!(
        [
            "no_contact",
            "impacting",
            "impact_sliding",
            "rubbing",
            "sticking"
        ]
        .contains(&regime),
        "regime {regime}"
    );
    let inputs = &v["inputs"];
    let modes = inputs["basis"]["modes"]
        .as_array()
        .expect("inputs.basis.modes");
    assert_eq!(modes.len(), 2);
    assert_eq!(num(&modes[0], "f_hz"), 11.1);
    assert_eq!(num(&modes[1], "m_kg"), 0.45);
    // random variables at mid-range: g in [0.85, 1.0] mm, f in [15.65, 16.15] Hz
    assert!(
        close(num(inputs, "contact.gap"), 0.925e-3, 1e-12),
        "{inputs:#}"
    );
    assert!(close(num(inputs, "drive.f_hz"), 15.9, 1e-9), "{inputs:#}");
    assert_eq!(num(inputs, "friction.mu_d"), 0.2);
    assert_eq!(inputs["friction"]["model"], "stick_slip");
    assert_eq!(num(inputs, "time.t_end"), 2.0);
}

#[test]
fn simulate_set_random_variables() {
    let v = simulate_json(&["--set", "g=0.9e-3", "--set", "mu=0.25"]);
    let inputs = &v["inputs"];
    assert!(
        close(num(inputs, "contact.gap"), 0.9e-3, 1e-12),
        "{inputs:#}"
    );
    assert_eq!(num(inputs, "friction.mu_d"), 0.25, "{inputs:#}");
    assert_eq!(num(inputs, "friction.mu_s"), 0.25, "{inputs:#}");
    // a dotted path works as well as a variable name
    let v = simulate_json(&["--set", "support.gap=0.95e-3"]);
    assert!(close(num(&v["inputs"], "contact.gap"), 0.95e-3, 1e-12));
}

#[test]
fn simulate_set_friction_model() {
    // v_reg: 2e-3 (not the default 1e-3, so that the override shows)
    let v = simulate_json(&[
        "--set",
        "friction.model=regularized",
        "--set",
        "friction.v_reg=2e-3",
    ]);
    let fr = &v["inputs"]["friction"];
    assert_eq!(fr["model"], "regularized", "{fr:#}");
    assert_eq!(num(fr, "v_reg"), 2e-3, "{fr:#}");
}

#[test]
fn simulate_bad_set_arguments() {
    let file = small();
    let run = |set: &str| bad_input(&["simulate", &file, "--case", "c1", "--set", set]);
    let o = run("nosuch=1");
    assert!(
        o.stderr.contains("--set nosuch=1") && o.stderr.contains("no key `nosuch`"),
        "{}",
        o.describe()
    );
    let o = run("mu");
    assert!(
        o.stderr.contains("--set mu") && o.stderr.contains("NAME=VALUE"),
        "{}",
        o.describe()
    );
    let o = run("friction.model=5");
    assert!(
        o.stderr.contains("`friction.model`") && o.stderr.contains("takes a word"),
        "{}",
        o.describe()
    );
    let o = run("g=abc");
    assert!(
        o.stderr.contains("`support.gap` takes a number"),
        "{}",
        o.describe()
    );
    let o = run("friction=1");
    assert!(o.stderr.contains("is a section"), "{}", o.describe());
    assert!(o.stdout.is_empty(), "{}", o.describe());
}

#[test]
fn simulate_set_value_errors_name_the_command_line() {
    // The value is wrong on the command line, not in the file: the message must say so
    // (and not point at small.yaml line 14, where `model: stick_slip` is fine).
    let file = small();
    let o = bad_input(&[
        "simulate",
        &file,
        "--case",
        "c1",
        "--set",
        "friction.model=viscous",
    ]);
    assert!(
        o.stderr.contains("friction.model") && o.stderr.contains("viscous"),
        "{}",
        o.describe()
    );
    assert!(
        o.stderr.contains("--set"),
        "the error does not mention --set: {}",
        o.describe()
    );
    let o = bad_input(&["simulate", &file, "--case", "c1", "--set", "drive.f_hz=-1"]);
    assert!(
        o.stderr.contains("drive.f_hz") && o.stderr.contains("--set"),
        "the error does not mention --set: {}",
        o.describe()
    );
}

#[test]
fn simulate_is_deterministic() {
    let file = small();
    let args = [
        "simulate",
        file.as_str(),
        "--case",
        "c1",
        "--json",
        "--set",
        "mu=0.25",
    ];
    let a = ok(&args);
    let b = ok(&args);
    assert!(!a.stdout.is_empty());
    assert_eq!(a.stdout, b.stdout);
    // and the text output too
    let a = ok(&args[..4]);
    let b = ok(&args[..4]);
    assert_eq!(a.stdout, b.stdout);
    assert!(a.stdout.contains("case `c1`"), "{}", a.describe());
}

/// Parse a history CSV: header and rows of 7 fields.
fn read_history(path: &Path) -> (String, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).expect("history file written");
    let mut lines = text.lines();
    let header = lines.next().expect("a header line").to_string();
    let rows = lines
        .map(|l| {
            let r: Vec<f64> = l
                .split(',')
                .map(|x| x.parse().unwrap_or_else(|_| panic!("bad field in `{l}`")))
                .collect();
            assert_eq!(r.len(), 9, "`{l}`");
            r
        })
        .collect();
    (header, rows)
}

/// Times increase and lie in the averaging window [t_avg, t_end] = [1, 2] s of small.yaml
/// (to half a step: times are multiples of dt = 3e-5 s, t_avg / dt is rounded).
fn assert_history_rows(rows: &[Vec<f64>], most: usize) {
    let (t_avg, t_end, dt) = (1.0, 2.0, 3.0e-5);
    assert!(
        !rows.is_empty() && rows.len() <= most,
        "{} rows",
        rows.len()
    );
    for w in rows.windows(2) {
        assert!(
            w[1][0] > w[0][0],
            "times not increasing: {} then {}",
            w[0][0],
            w[1][0]
        );
    }
    let (first, last) = (rows[0][0], rows[rows.len() - 1][0]);
    assert!(first >= t_avg - 0.5 * dt, "first time {first}");
    assert!(last <= t_end + 1e-9, "last time {last}");
    // the rows span the window, not a part of it
    let step = (last - first) / (rows.len() - 1).max(1) as f64;
    assert!(
        first < t_avg + step + dt && last > t_end - step - dt,
        "window {first} to {last}, step {step}"
    );
    for r in rows {
        assert!(r.iter().all(|x| x.is_finite()), "{r:?}");
        assert!([0.0, 1.0, 2.0].contains(&r[6]), "state {}", r[6]);
        assert!(r[3] >= 0.0, "F_n {}", r[3]);
    }
    assert!(
        rows.iter().any(|r| r[3] > 0.0),
        "the nominal sample of small.yaml impacts"
    );
}

#[test]
fn simulate_history_csv() {
    let dir = Scratch::new("simulate_history_csv");
    let csv = dir.path().join("history.csv");
    let csv_s = csv.to_str().unwrap();
    let file = small();
    let o = ok(&[
        "simulate",
        &file,
        "--case",
        "c1",
        "--json",
        "--history",
        csv_s,
    ]);
    // the history does not change what is printed
    let plain = ok(&["simulate", &file, "--case", "c1", "--json"]);
    assert_eq!(o.stdout, plain.stdout);
    let (header, rows) = read_history(&csv);
    assert_eq!(
        header,
        "t_s,u_x_m,u_y_m,f_n_n,f_t_n,v_t_m_s,state,fd_x_n,fd_y_n"
    );
    // the drive force: the generator's F_x = A_u cos β cos ωt − A_v sin β sin ωt at
    // f = 15.9 Hz, β = 45°, α ω² r (m1 ± m2) (small.yaml's nominal sample)
    let w = 2.0 * std::f64::consts::PI * 15.9;
    let (au, av) = (0.7 * w * w * 0.02 * 24e-3, 0.7 * w * w * 0.02 * (-8e-3));
    let s45 = std::f64::consts::FRAC_1_SQRT_2;
    for r in rows.iter().step_by(997) {
        let (c, s) = ((w * r[0]).cos(), (w * r[0]).sin());
        let (fx, fy) = (s45 * (au * c - av * s), s45 * (au * c + av * s));
        assert!(
            (r[7] - fx).abs() < 1e-4 * au && (r[8] - fy).abs() < 1e-4 * au,
            "t {}: fd ({}, {}) against ({fx}, {fy})",
            r[0],
            r[7],
            r[8]
        );
    }
    // 1 s at dt = 3e-5 s is 33 334 steps: decimated to at most 20 000 rows, by 2
    assert_history_rows(&rows, 20_000);
    assert!(rows.len() > 10_000, "{} rows", rows.len());

    let o = ok(&[
        "simulate",
        &file,
        "--case",
        "c1",
        "--history",
        csv_s,
        "--history-rows",
        "500",
    ]);
    assert!(o.stdout.contains("case `c1`"));
    let (_, rows) = read_history(&csv);
    assert_history_rows(&rows, 500);
    assert!(rows.len() >= 400, "{} rows", rows.len());
}

#[test]
fn simulate_unknown_case_lists_cases() {
    let o = bad_input(&["simulate", &small(), "--case", "nosuch"]);
    assert!(
        o.stderr.contains("no case named `nosuch`") && o.stderr.contains("the cases are: c1"),
        "{}",
        o.describe()
    );
    let o = bad_input(&["simulate", &study("delaune2000.yaml"), "--case", "nosuch"]);
    assert!(o.stderr.contains("case1, case2"), "{}", o.describe());
    assert!(o.stdout.is_empty());
}

/// `bench --quick` on a tiny study: every number it promises is there and positive (no
/// timing is asserted: the machine may be busy).
#[test]
fn bench_quick_reports_every_number() {
    let study = format!("{FIXTURES}/small.yaml");
    let o = ok(&["bench", &study, "--quick", "--samples", "4", "--json"]);
    let b: Value = serde_json::from_str(&o.stdout).expect("bench --json is JSON");
    let positive = |v: &Value, what: &str| {
        let x = v.as_f64().unwrap_or(f64::NAN);
        assert!(x > 0.0, "{what} = {v} in {}", o.stdout);
    };
    let kernel = b["kernel"].as_array().expect("kernel lines");
    assert!(kernel.len() >= 2, "{}", o.stdout);
    for k in kernel {
        positive(&k["ns_per_step"], "ns_per_step");
        positive(&k["ms_per_sample"], "ms_per_sample");
        positive(&k["steps"], "steps");
    }
    assert!(kernel.iter().any(|k| k["samples"].as_u64() > Some(1)));
    positive(&b["kernel_samples_per_s"], "kernel_samples_per_s");
    let runs = b["study_runs"].as_array().expect("study runs");
    // with AVX-512, a third run: 2 threads on AVX2 only (as on a processor without it)
    let avx512 = wearwork::dynamics::LaneKernel::Avx512.available();
    assert_eq!(runs.len(), if avx512 { 3 } else { 2 }, "{}", o.stdout);
    for (r, threads) in runs.iter().zip([1, 2, 2]) {
        assert_eq!(r["threads"], threads);
        positive(&r["wall_s"], "wall_s");
        positive(&r["samples_per_s"], "samples_per_s");
        assert_eq!(r["samples"], 4);
        // where the run's time went: its parts are within its wall time
        let part = |k: &str| r[k].as_f64().unwrap_or_else(|| panic!("no {k} in {r}"));
        positive(&r["samples_s"], "samples_s");
        let parts = part("start_s") + part("samples_s") + part("tail_s") + part("report_s");
        assert!(parts <= part("wall_s") * 1.05 + 0.05, "{r}");
    }
    let best = wearwork::dynamics::LaneKernel::best().name();
    assert_eq!(runs[0]["lanes"], best);
    assert_eq!(runs[1]["lanes"], best);
    if avx512 {
        assert_eq!(runs[2]["lanes"], "AVX2 (2×4 lanes)");
    } else {
        eprintln!("SKIPPED: bench's AVX2-only run needs a processor with AVX-512");
    }
    positive(&b["parallel_efficiency"], "parallel_efficiency");
    positive(&b["ceiling"]["efficiency"], "ceiling.efficiency");
    positive(&b["efficiency_of_ceiling"], "efficiency_of_ceiling");
    // a row per kernel path this processor runs (the scalar reference with and without
    // the FMA instruction, each vector kernel), for each case
    let paths: Vec<&str> = wearwork::dynamics::LaneKernel::ALL
        .into_iter()
        .filter(|k| k.available())
        .map(|k| k.name())
        .collect();
    let isas: Vec<&str> = wearwork::dynamics::Isa::ALL
        .into_iter()
        .filter(|i| i.available())
        .map(|i| i.key())
        .collect();
    assert_eq!(b["machine"]["paths"], serde_json::json!(isas));
    assert_eq!(b["machine"]["fma"], wearwork::dynamics::has_fma());
    for p in &paths {
        let rows = kernel
            .iter()
            .filter(|k| k["what"].as_str().is_some_and(|w| w.ends_with(p)))
            .count();
        assert_eq!(rows, 1, "one row of {p} (one case) in {}", o.stdout);
    }
    positive(&b["peak_rss_mb"], "peak_rss_mb");
    positive(&b["machine"]["cores"], "cores");
    // the floor: the counted operations, and per instruction set this processor runs the
    // machine's rate, the floor (the operations over rate × lanes) and the measured batch
    // row of that kernel
    let floor = &b["floor"];
    let rows = floor["rows"].as_array().expect("floor rows");
    // a row per vector instruction set run here (the scalar reference has none)
    assert_eq!(
        rows.len(),
        isas.iter().filter(|&&i| i != "scalar").count(),
        "{floor}"
    );
    for r in rows {
        let mult = r["ops"]["fma"].as_f64().unwrap() + r["ops"]["mul"].as_f64().unwrap();
        assert!(mult > 0.0, "{floor}");
        let rate = r["fma_per_ns"].as_f64().unwrap();
        let lanes = r["vector_lanes"].as_f64().unwrap();
        let fl = r["floor_ns"].as_f64().unwrap();
        assert!(
            rate > 0.0 && (fl - mult / (rate * lanes)).abs() <= 1e-12 * fl,
            "{r}"
        );
        let name = r["kernel"].as_str().unwrap();
        let row = kernel
            .iter()
            .find(|k| k["kernel"] == name)
            .unwrap_or_else(|| panic!("no batch row of {name}"));
        assert_eq!(r["measured_ns"], row["ns_per_step"], "{r}");
    }
    // the dip test's time (a bench row since it left the unit tests), with its p-value
    let dip = &b["analysis"][0];
    assert!(
        dip["what"].as_str().is_some_and(|w| w.contains("dip")),
        "{dip}"
    );
    positive(&dip["ms"], "dip ms");
    let p = dip["value"].as_f64().expect("dip p-value");
    assert!((0.0..=1.0).contains(&p), "dip p-value {p}");
    // the text form names the same numbers
    let t = ok(&[
        "bench",
        &study,
        "--quick",
        "--samples",
        "2",
        "--kernel-only",
    ]);
    for what in [
        "ns per step per sample",
        "samples per second",
        "floor: ",
        "× the floor",
        "dip test p-value",
        "peak RSS",
    ] {
        assert!(t.stdout.contains(what), "{what}: {}", t.stdout);
    }
}

/// `bench --kernel ISA` runs the whole table on one kernel path: the kernel rows of that
/// instruction set only (the single-sample rows only for `scalar`), the study runs on its
/// fastest kernel; a path this processor lacks is refused with
/// exit 2 and what it needs; a name that is no path is a usage error (exit 2).
#[test]
fn bench_kernel_forces_one_path_for_the_whole_table() {
    use wearwork::dynamics::{Isa, LaneKernel};
    let study = format!("{FIXTURES}/small.yaml");
    for isa in Isa::ALL {
        let args = [
            "bench",
            &study,
            "--quick",
            "--samples",
            "2",
            "--json",
            "--kernel",
            isa.key(),
        ];
        if !isa.available() {
            let o = wearwork(&args);
            assert_eq!(o.code, Some(2), "{}", o.describe());
            assert!(
                o.stderr.contains(&format!("--kernel {}", isa.key()))
                    && o.stderr.contains(isa.needs()),
                "{}",
                o.describe()
            );
            eprintln!(
                "SKIPPED: {} is refused here (no {})",
                isa.key(),
                isa.needs()
            );
            continue;
        }
        let o = ok(&args);
        let b: Value = serde_json::from_str(&o.stdout).expect("bench --json is JSON");
        assert_eq!(b["machine"]["forced"], isa.key());
        let names: Vec<&str> = LaneKernel::ALL
            .into_iter()
            .filter(|k| k.isa() == isa && k.available())
            .map(|k| k.name())
            .collect();
        let rows = b["kernel"].as_array().unwrap();
        assert!(!rows.is_empty());
        for r in rows {
            let what = r["what"].as_str().unwrap();
            let alone = !what.contains(", ");
            assert!(
                names.iter().any(|n| what.ends_with(n)) || (alone && isa == Isa::Scalar),
                "{what} is not a {} row",
                isa.key()
            );
        }
        let best = LaneKernel::best_for(isa);
        let runs = b["study_runs"].as_array().unwrap();
        assert_eq!(runs.len(), 2, "{}", o.stdout);
        for r in runs {
            assert_eq!(r["lanes"], best.name());
        }
    }
    let o = wearwork(&["bench", &study, "--kernel", "avx9"]);
    assert_eq!(o.code, Some(2), "{}", o.describe());
}

/// `wearwork STUDY [options]` (no command) is `wearwork run STUDY [options]`, as the
/// synopsis `wearwork [run] [STUDY]` says: the same samples, the same report sections.
#[test]
fn a_study_without_a_command_is_run() {
    let t = Scratch::new("default-command");
    let study = small();
    let (a, b) = (t.at("plain"), t.at("run"));
    let plain = wearwork(&[&study, "--samples", "3", "--case", "c1", "--out", &a]);
    assert_eq!(plain.code, Some(0), "{}", plain.describe());
    let run = wearwork(&["run", &study, "--samples", "3", "--case", "c1", "--out", &b]);
    assert_eq!(run.code, Some(0), "{}", run.describe());
    let csv = |d: &str| read(std::path::Path::new(d).join("c1").join("samples.csv"));
    assert_eq!(csv(&a), csv(&b));
    // options before the study work too
    let c = t.at("options-first");
    let o = wearwork(&["--samples", "3", "--out", &c, &study]);
    assert_eq!(o.code, Some(0), "{}", o.describe());
    assert_eq!(csv(&c), csv(&b));
}

// ---------------------------------------------------------------------------------------
// init: a commented starting study

/// `init --basis B` writes a commented study (ASSUMPTION markers, units) that `check`
/// accepts without a warning, whose nominal sample touches the support, and that runs.
#[test]
fn init_writes_a_study_that_checks_and_runs_for_every_basis() {
    let t = Scratch::new("init-every-basis");
    for basis in ["tabulated", "beam", "hybrid"] {
        let file = t.at(&format!("{basis}.yaml"));
        let o = ok(&["init", "--basis", basis, "--out", &file]);
        assert!(o.stdout.contains(&file), "{}", o.describe());
        let text = read(&file);
        assert!(text.contains(&format!("    {basis}:\n")), "{basis}: {text}");
        assert!(text.matches("ASSUMPTION").count() >= 3, "{basis}: {text}");
        assert!(text.contains("(N/m)") && text.contains("(Hz)"), "{basis}");
        let check = ok(&["check", &file]);
        assert_check_report(&check, "my_study", &["setting1"]);
        let contact = number_after(&check.stdout, "nominal sample: contact ").unwrap();
        assert!(contact > 5.0, "{basis}: {}", check.describe());
        let run_dir = t.at(&format!("run-{basis}"));
        let run = ok(&[
            "run",
            &file,
            "--samples",
            "2",
            "--threads",
            "1",
            "--out",
            &run_dir,
        ]);
        assert!(!run.stderr.contains("warning: "), "{}", run.describe());
        let csv = read(Path::new(&run_dir).join("setting1").join("samples.csv"));
        assert_eq!(csv.lines().count(), 3, "{basis}: header + 2 rows\n{csv}");
        assert!(Path::new(&run_dir).join("index.html").is_file(), "{basis}");
    }
    // without --basis: tabulated; without --out: study.yaml in the working folder
    let mut cmd = crate::support::command(&["init"]);
    cmd.current_dir(t.path());
    let o = crate::support::output(&mut cmd);
    assert_eq!(o.code, Some(0), "{}", o.describe());
    assert_eq!(read(t.join("study.yaml")), read(t.join("tabulated.yaml")));
}

/// An existing file is never replaced without --force (exit 2, the file untouched); with
/// --force it is; a folder is refused.
#[test]
fn init_refuses_to_overwrite_without_force() {
    let t = Scratch::new("init-overwrite");
    let file = t.at("mine.yaml");
    std::fs::write(&file, "my own study\n").unwrap();
    let o = bad_input(&["init", "--out", &file]);
    assert!(
        o.stderr.contains(&file) && o.stderr.contains("exists") && o.stderr.contains("--force"),
        "{}",
        o.describe()
    );
    assert_eq!(read(&file), "my own study\n");
    let o = bad_input(&["init", "--basis", "beam", "--out", &t.at("")]);
    assert!(o.stderr.contains("is a folder"), "{}", o.describe());
    ok(&["init", "--basis", "beam", "--out", &file, "--force"]);
    assert!(read(&file).contains("    beam:\n"));
}

#[test]
fn init_bad_basis_is_bad_input() {
    let o = bad_input(&["init", "--basis", "table"]);
    assert!(
        o.stderr.contains("'table'") && o.stderr.contains("tabulated, beam, hybrid"),
        "{}",
        o.describe()
    );
}

// ---------------------------------------------------------------------------------------
// help text and bad command-line values in every command

/// The subcommands `wearwork help` lists (without `help` itself).
fn subcommands() -> Vec<String> {
    let o = ok(&["help"]);
    let mut names = Vec::new();
    let mut inside = false;
    for line in o.stdout.lines() {
        if line == "Commands:" {
            inside = true;
        } else if inside && !line.starts_with("  ") {
            break;
        } else if inside {
            let (name, about) = line.trim().split_once(' ').unwrap_or((line.trim(), ""));
            assert!(
                !about.trim().is_empty(),
                "command `{name}` has no help: {line}"
            );
            if name != "help" {
                names.push(name.to_string());
            }
        }
    }
    names
}

/// The arguments and options of a help text without a description.
fn undescribed(help: &str) -> Vec<String> {
    let lines: Vec<&str> = help.lines().collect();
    let mut bad = Vec::new();
    let mut inside = false;
    for (i, line) in lines.iter().enumerate() {
        if *line == "Options:" || *line == "Arguments:" {
            inside = true;
            continue;
        }
        if !line.starts_with(' ') {
            inside = false;
        }
        let entry = line.trim_start();
        let indent = line.len() - entry.len();
        if !inside || indent > 6 || !(entry.starts_with('-') || entry.starts_with(['[', '<'])) {
            continue;
        }
        // "  --name <V>   description" (short help) or the description on the next line,
        // indented deeper (long help)
        let same_line = entry
            .split_once("  ")
            .is_some_and(|(_, d)| !d.trim().is_empty());
        let next_line = lines
            .get(i + 1)
            .is_some_and(|n| n.len() - n.trim_start().len() > indent + 2 && !n.trim().is_empty());
        if !same_line && !next_line {
            bad.push(entry.to_string());
        }
    }
    bad
}

#[test]
fn every_argument_and_option_of_every_command_has_help() {
    let commands = subcommands();
    for c in [
        "run",
        "merge",
        "report",
        "regress",
        "calibrate",
        "bench",
        "check",
        "modes",
    ] {
        assert!(commands.iter().any(|n| n == c), "`{c}` not in {commands:?}");
    }
    assert!(commands.iter().any(|n| n == "init"), "{commands:?}");
    assert!(commands.iter().any(|n| n == "simulate"), "{commands:?}");
    let mut problems = Vec::new();
    let top = ok(&["--help"]);
    problems.extend(
        undescribed(&top.stdout)
            .into_iter()
            .map(|e| format!("wearwork: {e}")),
    );
    for c in &commands {
        let o = ok(&["help", c]);
        let entries = o.stdout.matches("\n  ").count();
        assert!(
            o.stdout.contains("Options:") && entries > 2,
            "{}",
            o.describe()
        );
        problems.extend(
            undescribed(&o.stdout)
                .into_iter()
                .map(|e| format!("{c}: {e}")),
        );
    }
    // the parser itself: an option without a description is found
    assert_eq!(
        undescribed("Options:\n      --bare <X>\n  -h, --help  Print help\n"),
        vec!["--bare <X>".to_string()]
    );
    assert!(
        problems.is_empty(),
        "without help:\n{}",
        problems.join("\n")
    );
}

/// One bad command-line value per command: exit 2, no panic, nothing on stdout, and the
/// message names the value or the option.
#[test]
fn a_bad_command_line_value_is_exit_2_in_every_command() {
    let s = small();
    let t = Scratch::new("bad-cli-values");
    let out = t.at("out");
    let cases: Vec<(&str, Vec<&str>, &str)> = vec![
        (
            "run",
            vec!["run", &s, "--shard", "5/2", "--out", &out],
            "--shard 5/2",
        ),
        (
            "merge",
            vec!["merge", &out, "--out", &out, "--threads", "0"],
            "--threads",
        ),
        ("report", vec!["report", &out, "--timeout", "two"], "'two'"),
        ("regress", vec!["regress", "--samples", "many"], "'many'"),
        ("calibrate", vec!["calibrate", "--samples", "-1"], "-1"),
        (
            "bench",
            vec!["bench", "--kernel-seconds", "0"],
            "--kernel-seconds",
        ),
        (
            "check",
            vec!["check", &s, "--set", "nope=1"],
            "--set nope=1",
        ),
        ("modes", vec!["modes", &s, "--case", "nosuch"], "nosuch"),
        (
            "simulate",
            vec!["simulate", &s, "--case", "c1", "--history-from", "nan"],
            "--history-from",
        ),
        ("init", vec!["init", "--basis", "table"], "'table'"),
        (
            "compare",
            vec!["compare", &out, &out, "--level", "1.5"],
            "--level",
        ),
        (
            "sign",
            vec!["sign", &out, "--role", "prepared"],
            "--name <NAME>",
        ),
        (
            "verify",
            vec!["verify", &out, "--threads", "2"],
            "--threads",
        ),
        ("keygen", vec!["keygen"], "needs --out FILE"),
    ];
    let covered: Vec<&str> = cases.iter().map(|c| c.0).collect();
    for c in subcommands() {
        assert!(
            covered.contains(&c.as_str()),
            "no bad value tried for `{c}`"
        );
    }
    for (_, args, fragment) in &cases {
        let o = bad_input(args);
        assert!(o.stderr.contains(fragment), "{args:?}: {}", o.describe());
    }
    assert!(!Path::new(&out).exists(), "a bad command line wrote {out}");
}

/// The longest run of digits in `text`.
fn longest_digits(text: &str) -> usize {
    text.split(|c: char| !c.is_ascii_digit())
        .map(str::len)
        .max()
        .unwrap_or(0)
}

/// Issue 28, finding 17: bad `--set` values are exit 2 with short numbers (`1e308`, not
/// 309 digits), an angle out of range is refused, `--set cases[0]…` says why it cannot be
/// set (not "the list has 0 entries" for a study with one case), and a list index out of
/// range counts its entries in words that agree ("1 entry").
#[test]
fn bad_set_values_have_short_numbers_and_their_reason() {
    let s = small();
    let t = Scratch::new("bad-set-messages");
    let out = t.at("out");
    for (set, want) in [
        ("time.t_end=1e308", "1e308"),
        ("time.t_avg=1e300", "the averaging window starts at 1e300 s"),
        (
            "drive.beta_deg=1e300",
            "must be an angle from −360 to 360 degrees, got 1e300",
        ),
        ("drive.beta_deg=-400", "got -400"),
        ("beta=720", "got 720"),
        (
            "cases[0].random.f.uniform.min=15.7",
            "`cases` cannot be set from the command line",
        ),
        (
            "cases.0.name=x",
            "`cases` cannot be set from the command line",
        ),
        (
            "rig.basis.tabulated.modes[2].f_hz=1",
            "index 2 is out of range (the list has 2 entries)",
        ),
    ] {
        let o = bad_input(&["run", &s, "--samples", "4", "--set", set, "--out", &out]);
        assert!(
            o.stderr.contains(want),
            "--set {set}: expected `{want}`: {}",
            o.describe()
        );
        assert!(
            longest_digits(&o.stderr) < 20,
            "--set {set}: a number of {} digits: {}",
            longest_digits(&o.stderr),
            o.describe()
        );
        assert!(!o.stderr.contains("0 entries"), "{}", o.describe());
    }
    // a list of one entry, in words that agree
    let one = StudyVariant::of(&s)
        .edit_all(
            "        - {f_hz: 96.0, m_kg: 0.45, xi: 0.0142, phi_contact: 1.0, phi_drive: -0.03}\n",
            "",
        )
        .write(&t, "one.yaml");
    let o = bad_input(&[
        "run",
        &one,
        "--set",
        "rig.basis.tabulated.modes[1].f_hz=1",
        "--out",
        &out,
    ]);
    assert!(
        o.stderr.contains("(the list has 1 entry)"),
        "{}",
        o.describe()
    );
    assert!(!Path::new(&out).exists(), "a bad --set wrote {out}");
}

// ---------------------------------------------------------------------------------------
// docs/STUDY.md, the schema reference

const STUDY_DOC: &str = include_str!("../../docs/STUDY.md");

/// The schema path a key's documentation is under: a type used at several paths (a
/// distribution, a beam model, a measured mode) is documented once, at its first path in
/// sorted order; elsewhere only the key that holds it has a row.
fn documented_at(shape: &wearwork::study::shape::Shape, path: &str) -> String {
    use wearwork::study::shape::Kind;
    let name_of = |k: &Kind| match k {
        Kind::Struct { name, .. } | Kind::Enum { name, .. } => Some(*name),
        _ => None,
    };
    let canonical = |name: &str| {
        shape
            .nodes()
            .iter()
            .filter(|n| name_of(&n.kind) == Some(name))
            .map(|n| n.path.clone())
            .min()
    };
    let mut p = path.to_string();
    loop {
        let holder = shape.nodes().iter().find(|n| {
            p.len() > n.path.len()
                && p.starts_with(&n.path)
                && p[n.path.len()..].starts_with(['.', '['])
                && name_of(&n.kind)
                    .and_then(canonical)
                    .is_some_and(|c| c != n.path)
        });
        match holder {
            Some(n) => {
                let c = canonical(name_of(&n.kind).unwrap()).unwrap();
                p = format!("{c}{}", &p[n.path.len()..]);
            }
            None => return p,
        }
    }
}

/// Every key the program reads (walked from the schema's own serde derive, so no list to
/// keep in step) has its row in docs/STUDY.md, `required` in its default column exactly
/// when the program requires it, and every word of a choice is listed in its row.
#[test]
fn the_study_reference_documents_every_key() {
    use wearwork::study::shape::{self, Kind};
    let shape = shape::of::<wearwork::study::Study>();
    assert!(shape.nodes().len() > 150, "{} keys", shape.nodes().len());
    let row = |path: &str| {
        STUDY_DOC
            .lines()
            .find(|l| l.starts_with(&format!("| `{path}` |")))
            .map(|l| l.split('|').map(str::trim).collect::<Vec<_>>())
    };
    let mut problems = Vec::new();
    for n in shape.nodes() {
        if n.path.is_empty() || n.path.ends_with("[]") || n.path.ends_with(".NAME") {
            continue; // the study itself, an entry of a list or of a free mapping
        }
        let at = documented_at(shape, &n.path);
        if at != n.path && shape.get(&at).is_none() {
            problems.push(format!("`{}` maps to no key ({at})", n.path));
            continue;
        }
        let Some(cells) = row(&at) else {
            problems.push(format!("`{at}`: no row `| `{at}` | …`"));
            continue;
        };
        // | key | type | unit | default | meaning |
        if cells.len() != 7 || cells[5].is_empty() {
            problems.push(format!(
                "`{at}`: a row is | key | type | unit | default | meaning |"
            ));
            continue;
        }
        let (parent, key) = match at.rfind('.') {
            Some(i) => (&at[..i], &at[i + 1..]),
            None => ("", at.as_str()),
        };
        if let Some(Kind::Struct { fields, .. }) = shape.get(parent).map(|p| &p.kind)
            && let Some((_, required)) = fields.iter().find(|(f, _)| *f == key)
        {
            let says = cells[4].starts_with("required");
            if says != *required {
                problems.push(format!(
                    "`{at}`: the program has it {}, the reference says `{}`",
                    if *required { "required" } else { "optional" },
                    cells[4]
                ));
            }
        }
        if let Kind::Enum { variants, .. } = &n.kind {
            for (v, unit) in variants {
                // where the enum's type is documented (a distribution: under cases)
                let vp = documented_at(shape, &format!("{}.{v}", n.path));
                let base = vp.strip_suffix(&format!(".{v}")).unwrap_or(&at);
                let words = row(base).unwrap_or_default().join("|");
                let listed = words.contains(&format!("`{v}`")) || (!*unit && row(&vp).is_some());
                if !listed {
                    problems.push(format!("`{at}`: the choice `{v}` is not in its row"));
                }
            }
        }
    }
    // and no row of a key the program does not read
    for line in STUDY_DOC.lines().filter(|l| l.starts_with("| `")) {
        let key = line[3..].split('`').next().unwrap_or_default();
        if shape.get(key).is_none() {
            problems.push(format!("row `{key}`: the program reads no such key"));
        }
    }
    assert!(
        problems.is_empty(),
        "docs/STUDY.md:\n{}",
        problems.join("\n")
    );
}

/// The complete example of docs/STUDY.md is a study `check` accepts, with a tabulated basis,
/// every top-level section of the schema, and a nominal sample that touches the support.
#[test]
fn the_study_reference_example_passes_check() {
    use wearwork::study::shape::{self, Kind};
    let start = STUDY_DOC
        .find("```yaml\n# wearwork study: a complete example")
        .expect("the complete example in docs/STUDY.md");
    let body = &STUDY_DOC[start + "```yaml\n".len()..];
    let example = &body[..body.find("```").expect("the end of the example")];
    let t = Scratch::new("study-doc-example");
    let file = t.at("example.yaml");
    std::fs::write(&file, example).unwrap();
    let o = ok(&["check", &file]);
    assert!(!o.stderr.contains("warning: "), "{}", o.describe());
    let contact = number_after(&o.stdout, "nominal sample: contact ").unwrap();
    assert!(contact > 0.0, "{}", o.describe());
    assert!(example.contains("    tabulated:\n"));
    let Some(Kind::Struct { fields, .. }) = shape::of::<wearwork::study::Study>()
        .get("")
        .map(|n| &n.kind)
    else {
        panic!("the study is a mapping");
    };
    // `support:` and `supports:` exclude each other: the example has the first
    for (key, _) in fields.iter().filter(|(k, _)| *k != "supports") {
        assert!(
            example.lines().any(|l| l.starts_with(&format!("{key}:"))),
            "the example has no `{key}:` section"
        );
    }
}
