//! A hybrid basis whose measured modes give frequencies and damping but no modal masses
//! (issue 31 point 8; `src/rig/hybrid.rs`, docs/MODEL.md §5.4): each such mode takes the
//! beam model's modal mass and shape, the measured f and ξ; the modal tables say which
//! number is measured and which computed; `check` warns when the beam's frequency is more
//! than 10 % from the measured one. The study is `studies/rig_hybrid.yaml`, shortened.

use crate::support::{Scratch, StudyVariant, bad_input, ok, read, stdout_json, study};
use std::path::Path;
use wearwork::rig::beam::{BeamMode, BeamSpec, Normalisation, solve};
use wearwork::study::schema::Basis;

/// The measured table of studies/rig_hybrid.yaml (f, m, ξ).
const MEASURED: [(f64, f64, f64); 6] = [
    (11.1, 0.83, 0.0037),
    (96.0, 0.45, 0.0142),
    (239.0, 0.25, 0.015),
    (500.0, 0.22, 0.015),
    (1010.0, 0.17, 0.015),
    (1780.0, 0.16, 0.015),
];

/// The measured list as studies/rig_hybrid.yaml writes it.
const MEASURED_TEXT: &str = "        - {f_hz: 11.1, m_kg: 0.83, xi: 0.0037}
        - {f_hz: 96.0, m_kg: 0.45, xi: 0.0142}
        - {f_hz: 239.0, m_kg: 0.25, xi: 0.015}
        - {f_hz: 500.0, m_kg: 0.22, xi: 0.015}
        - {f_hz: 1010.0, m_kg: 0.17, xi: 0.015}
        - {f_hz: 1780.0, m_kg: 0.16, xi: 0.015}
";

/// A measured list of frequencies `f` (written as Rust prints them, `{:?}`), the measured
/// damping and no `m_kg`.
fn measured_lines(f: &[f64; 6]) -> String {
    MEASURED
        .iter()
        .zip(f)
        .map(|((_, _, xi), f)| format!("        - {{f_hz: {f:?}, xi: {xi}}}\n"))
        .collect()
}

/// rig_hybrid.yaml with 1 s per sample (t_avg 0.5 s).
fn short() -> StudyVariant {
    StudyVariant::of(study("rig_hybrid.yaml")).edits(&[
        ("t_end: 16.0 ", "t_end: 1.0 "),
        ("t_avg: 7.0 ", "t_avg: 0.5 "),
    ])
}

/// rig_hybrid.yaml (shortened) with the measured frequencies `f` and no modal mass.
fn without_masses(f: &[f64; 6]) -> StudyVariant {
    short().edit(MEASURED_TEXT, &measured_lines(f))
}

/// The beam model of rig_hybrid.yaml and its six modes under `norm`, solved here with
/// the beam functions (not through the hybrid basis).
fn beam_modes(norm: Normalisation) -> Vec<BeamMode> {
    let text = read(study("rig_hybrid.yaml"));
    let s = wearwork::study::load_str(&text, "rig_hybrid.yaml").unwrap();
    let Basis::Hybrid(h) = &s.study.rig.basis else {
        panic!("rig_hybrid.yaml has a hybrid basis")
    };
    let model: BeamSpec = h.model.clone();
    solve(&model, 6, norm).unwrap()
}

fn num(v: &serde_json::Value, k: &str) -> f64 {
    v[k].as_f64()
        .unwrap_or_else(|| panic!("no number `{k}` in {v}"))
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Without `m_kg` the study loads, checks and runs; each mode's modal mass is the beam
/// model's (the beam solved here: to 1e-12 relative, the JSON's shortest round-trip
/// printing being exact; and, under `contact`, 1/φc² of the mass-normalised shape to
/// 1e-8, an independent reading of the same number), its shapes the beam's, its f and ξ
/// the measured, k = m (2π f)²; `modes --json` says so per number (`source`), with the
/// beam's own frequency; the report's modal table has the source column.
#[test]
fn measured_frequencies_without_masses_take_the_beams_mass_and_run() {
    let t = Scratch::new("measured-no-mass");
    let f = without_masses(&MEASURED.map(|(f, _, _)| f)).write(&t, "no-mass.yaml");
    let check = ok(&["check", &f]);
    assert!(
        check.stdout.contains("is valid, 2 case(s)")
            && check.stdout.contains("measured f ξ; computed m k φc φd"),
        "{}",
        check.describe()
    );
    let j = stdout_json(&ok(&["modes", &f, "--json"]));
    let modes = j.as_array().expect("a JSON array");
    assert_eq!(modes.len(), 6);
    let contact = beam_modes(Normalisation::Contact);
    let unit = beam_modes(Normalisation::UnitMass);
    for (i, m) in modes.iter().enumerate() {
        let b = &contact[i];
        let (fm, _, xi) = MEASURED[i];
        assert!(
            rel(num(m, "m_kg"), b.m_kg) < 1e-12,
            "mode {i}: {m} vs {}",
            b.m_kg
        );
        let from_unit = 1.0 / (unit[i].phi_contact * unit[i].phi_contact);
        assert!(
            rel(num(m, "m_kg"), from_unit) < 1e-8,
            "mode {i}: {m} vs {from_unit}"
        );
        assert!(
            rel(num(m, "phi_drive"), b.phi_drive) < 1e-12,
            "mode {i}: {m}"
        );
        assert_eq!(num(m, "phi_contact"), 1.0, "contact normalisation");
        assert_eq!(num(m, "f_hz"), fm);
        assert_eq!(num(m, "xi"), xi);
        let w = 2.0 * std::f64::consts::PI * fm;
        assert!(
            rel(num(m, "k_n_per_m"), b.m_kg * w * w) < 1e-12,
            "mode {i}: {m}"
        );
        assert!(rel(num(m, "beam_f_hz"), b.f_hz) < 1e-12, "mode {i}: {m}");
        let src = &m["source"];
        for (k, want) in [
            ("f_hz", "measured"),
            ("xi", "measured"),
            ("m_kg", "computed"),
            ("k_n_per_m", "computed"),
            ("phi_contact", "computed"),
            ("phi_drive", "computed"),
        ] {
            assert_eq!(src[k], want, "mode {i}: {m}");
        }
    }
    let out = t.at("run");
    ok(&["run", &f, "--samples", "2", "--out", &out]);
    let csv = read(Path::new(&out).join("case1/samples.csv"));
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 2, "{csv}");
    assert!(
        rows.iter().all(|r| r.ends_with(',')),
        "a row has an error: {csv}"
    );
    let html = read(Path::new(&out).join("index.html"));
    assert!(
        html.contains("<th>source</th>")
            && html.contains("<td>measured f ξ; computed m k φc φd</td>")
            && html.contains("the modal masses measured where given and the beam model"),
        "the report's modal table does not say where the numbers come from"
    );
}

/// With every `m_kg` given nothing changed: the samples of the shortened rig_hybrid.yaml
/// are byte for byte those of the build before `m_kg` became optional (`run --samples 3`,
/// SHA-256 of each case's samples.csv: pinned at commit 5353190, and again after the
/// kernel's fused multiply-add of issue 33 changed every sample once, equal to that
/// kernel's build without this change), no frequency warning is given
/// (its mode 1 is 29 % from the beam's, but its mass is measured), and `modes --json`
/// says the masses are measured.
#[test]
fn with_measured_masses_the_samples_are_those_of_before() {
    let t = Scratch::new("measured-with-mass");
    let f = short().write(&t, "with-mass.yaml");
    let out = t.at("run");
    ok(&["run", &f, "--samples", "3", "--out", &out]);
    for (case, sha) in [
        (
            "case1",
            "9a1c67b9b7e4f78625e3b8446c8686a3a5c70ec1a2de77c4dc529879a9119fec",
        ),
        (
            "case2",
            "a222fa040075b09268ae1c11ca8d173c928fb7c3d6f66a6ab296ec991e281f26",
        ),
    ] {
        let bytes = std::fs::read(Path::new(&out).join(case).join("samples.csv")).unwrap();
        // (the file without the standard error's column of issue 32, `wbar_se_pct`, added
        // before `regime` since the pin: every other byte as pinned)
        let text = String::from_utf8(bytes).unwrap();
        let k = text
            .lines()
            .next()
            .unwrap()
            .split(',')
            .position(|c| c == "wbar_se_pct")
            .unwrap();
        let before: String = text
            .lines()
            .map(|l| {
                let mut f: Vec<&str> = l.splitn(k + 2, ',').collect();
                f.remove(k);
                f.join(",") + "\n"
            })
            .collect();
        assert_eq!(
            wearwork::runner::store::sha256_hex(before.as_bytes()),
            sha,
            "{case}"
        );
    }
    let check = ok(&["check", &f]);
    assert!(
        !check.stderr.contains("beam_f_off_measured_10pct"),
        "{}",
        check.describe()
    );
    let j = stdout_json(&ok(&["modes", &f, "--json"]));
    for (i, m) in j.as_array().unwrap().iter().enumerate() {
        assert_eq!(num(m, "m_kg"), MEASURED[i].1);
        assert_eq!(m["source"]["m_kg"], "measured");
        assert_eq!(m["source"]["f_hz"], "measured");
    }
    // a tabulated basis' numbers are the table's
    let j = stdout_json(&ok(&["modes", &crate::support::small(), "--json"]));
    assert_eq!(j[0]["source"]["m_kg"], "tabulated", "{j}");
    assert!(j[0].get("beam_f_hz").is_none(), "{j}");
}

/// The warning: mode 1 measured 15 % above the beam's frequency (the other modes at the
/// beam's) warns once, at mode 1's `f_hz` with its line and column, naming both
/// frequencies and `modes --fit`; 5 % above does not warn.
#[test]
fn a_beam_frequency_far_from_the_measured_one_warns() {
    let t = Scratch::new("measured-warn");
    let beam = beam_modes(Normalisation::Contact);
    let at = |ratio: f64| {
        let mut f: [f64; 6] = std::array::from_fn(|i| beam[i].f_hz);
        f[0] *= ratio;
        let p = without_masses(&f).write(&t, &format!("r{ratio}.yaml"));
        let o = ok(&["check", &p]);
        (p, o)
    };
    let f0 = 1.15 * beam[0].f_hz;
    let (p, o) = at(1.15);
    let w: Vec<&str> = o
        .stderr
        .lines()
        .filter(|l| l.contains("beam_f_off_measured_10pct"))
        .collect();
    assert_eq!(w.len(), 1, "{}", o.describe());
    let line = read(&p)
        .lines()
        .position(|l| l.contains(&format!("f_hz: {:?},", f0)))
        .unwrap()
        + 1;
    let want = format!(
        "warning: {p}:{line}:12: `rig.basis.hybrid.measured[0].f_hz`: case `case1`: mode 1: measured 9.07 Hz, the beam model gives 7.88 Hz (-13 %, more than 10 %)"
    );
    assert!(w[0].starts_with(&want), "{}\nwanted {want}", w[0]);
    assert!(w[0].contains("wearwork modes --fit"), "{}", w[0]);
    let (_, o) = at(1.05);
    assert!(
        !o.stderr.contains("beam_f_off_measured_10pct"),
        "{}",
        o.describe()
    );
}

/// A measured mass that is given must still be a positive finite number: refused at its
/// key, line and column, exit 2; the damping ratio stays required.
#[test]
fn a_bad_measured_mass_is_still_refused_at_its_line() {
    let t = Scratch::new("measured-bad");
    for (bad, what) in [
        ("0.0", "0"),
        ("-0.83", "-0.83"),
        (".nan", "NaN"),
        (".inf", "inf"),
    ] {
        let p = short()
            .edit(
                "{f_hz: 11.1, m_kg: 0.83,",
                &format!("{{f_hz: 11.1, m_kg: {bad},"),
            )
            .write(&t, "bad.yaml");
        let o = bad_input(&["check", &p]);
        assert!(
            o.stderr.contains(&format!("{p}:34:"))
                && o.stderr.contains("`rig.basis.hybrid.measured[0].m_kg`")
                && o.stderr.contains("must be a positive number"),
            "m_kg {bad} ({what}): {}",
            o.describe()
        );
    }
    let p = short()
        .edit("{f_hz: 11.1, m_kg: 0.83, xi: 0.0037}", "{f_hz: 11.1}")
        .write(&t, "no-xi.yaml");
    let o = bad_input(&["check", &p]);
    assert!(
        o.stderr.contains("`rig.basis.hybrid.measured[0]`") && o.stderr.contains("no xi given"),
        "{}",
        o.describe()
    );
}
