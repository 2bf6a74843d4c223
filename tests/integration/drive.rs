//! The drive (issue 32): a prescribed harmonic force against the eccentric generator and
//! against the modal frequency response, `drive.at` on a beam, and the drive's bad input.

use crate::support::{Scratch, bad_input, fixture, ok};
use std::f64::consts::PI;
use wearwork::dynamics::params::{Component, DriveParams, HarmonicParams, Params};
use wearwork::dynamics::{self, NoHistory, Options, VecHistory};
use wearwork::study::{self, DELAUNE2000};

/// The small fixture with its `drive:` block replaced by `drive` (YAML lines, indented).
fn small_with_drive(drive: &str) -> String {
    let s = fixture("small.yaml");
    let text = std::fs::read_to_string(&s).unwrap();
    let (head, rest) = text.split_once("drive:\n").unwrap();
    let (_, tail) = rest.split_once("time:\n").unwrap();
    format!("{head}drive:\n{drive}time:\n{tail}")
}

/// `text` written as `name` in the test's scratch folder (removed with it).
fn write(t: &Scratch, name: &str, text: &str) -> String {
    std::fs::write(t.join(name), text).unwrap();
    t.at(name)
}

/// (1) A harmonic force set to the generator's force gives the generator's W̄ on the same
/// samples, bit for bit. β = 0 (each sample's β drawn is set to 0) makes the generator's
/// force F_x = A_u cos ωt, F_y = A_v sin ωt = |A_v| cos(ωt + 90°) (A_v < 0 for m2 > m1):
/// phases at whole quadrants, whose sine and cosine are exact, so the harmonic force's
/// matrix is the generator's entry for entry and every operation after it the same.
/// Samples of both paper cases, at twelve points of each variable's range; W̄, contact
/// fraction and impacts compared by their bits.
#[test]
fn a_harmonic_force_equal_to_the_generators_gives_the_same_samples() {
    let l = study::load_str(DELAUNE2000, "delaune2000.yaml").unwrap();
    let mut compared = 0;
    for case in ["case1", "case2"] {
        let rc = l.case(case, &[]).unwrap();
        for k in 0..6 {
            let u = (k as f64 + 0.5) / 6.0;
            let values: Vec<f64> = rc
                .vars
                .iter()
                .enumerate()
                .map(|(j, v)| v.dist.quantile((u + 0.37 * j as f64).fract()))
                .collect();
            let mut p: Params = rc.params(&values).unwrap();
            p.time.t_end = 3.0;
            p.time.t_avg = 1.0;
            p.drive.eccentric_mut().unwrap().beta_rad = 0.0;
            let e = p.drive.eccentric().unwrap().clone();
            let (au, av) = e.amplitudes();
            assert!(au > 0.0 && av < 0.0, "m2 > m1 in the paper's cases");
            let mut h = p.clone();
            h.drive = DriveParams::Harmonic(HarmonicParams {
                f_hz: e.f_hz,
                fx: Component {
                    amplitude_n: au,
                    phase_rad: 0f64.to_radians(),
                },
                fy: Component {
                    amplitude_n: -av,
                    phase_rad: 90f64.to_radians(),
                },
                harmonics: Vec::new(),
            });
            let a = dynamics::simulate(&p, &Options::default(), &mut NoHistory).unwrap();
            let b = dynamics::simulate(&h, &Options::default(), &mut NoHistory).unwrap();
            let (a, b) = (&a.outputs, &b.outputs);
            assert!(
                a.contact_fraction > 0.0,
                "{case}: the tube reaches the support"
            );
            assert_eq!(
                (
                    a.wbar_w.to_bits(),
                    a.contact_fraction.to_bits(),
                    a.impacts_per_cycle.to_bits()
                ),
                (
                    b.wbar_w.to_bits(),
                    b.contact_fraction.to_bits(),
                    b.impacts_per_cycle.to_bits()
                ),
                "{case} sample {k}: W̄ {} W (generator) against {} W (harmonic)",
                a.wbar_w,
                b.wbar_w
            );
            compared += 1;
        }
    }
    assert_eq!(compared, 12);
}

/// A beam with a prescribed force at `drive.at` and a gap no motion reaches.
const BEAM: &str = "rig:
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
";

fn beam_study(drive: &str, gap: &str) -> String {
    let text = small_with_drive(drive);
    let (_, rest) = text.split_once("support:\n").unwrap();
    let rest = rest.replace("gap: 0.925e-3", &format!("gap: {gap}"));
    // one variable that does not change a motion without contact
    let (rest, _) = rest.split_once("    random:\n").unwrap();
    format!(
        "name: beam_shaker\n{BEAM}support:\n{rest}    random:\n      mu: {{uniform: {{min: 0.19, max: 0.21}}}}\n"
    )
}

/// (2) With a gap no motion reaches, the steady response of the contact point to a
/// prescribed force at `drive.at` is the modal frequency response
/// u_d(t) = Re Σ_h H(hω) X_h,d e^{ihωt}, H(ω) = Σ_n φc_n φd_n / (m_n (ω_n² − ω² + 2iξ_n ω_n ω)),
/// X = A e^{iφ}: two harmonics (f and 3f) in x and y with different phases, compared
/// point by point over the last two periods after 8 s (transients e^{−ξ ω_1 t} < e^{−9}
/// of the start): the largest deviation within 0.1 % of the response's largest value
/// (measured: below 1e-5). φd is the beam's shape at `at` (`rig::beam::solve_at`), not at
/// the model's `drive_at`, and the modes are the model's own, bit for bit.
#[test]
fn the_steady_response_to_a_harmonic_force_is_the_frequency_response() {
    let drive = "  harmonic:
    f_hz: 9.0
    fx: {amplitude_n: 3.0, phase_deg: 20.0}
    fy: {amplitude_n: 1.5, phase_deg: -70.0}
    harmonics:
      - {order: 3, fx: {amplitude_n: 0.8, phase_deg: 45.0}, fy: {amplitude_n: 0.4}}
  at: 0.3
";
    let text = beam_study(drive, "0.5");
    let l = study::load_str(&text, "beam.yaml").unwrap();
    let rc = l.case("c1", &[]).unwrap();
    let mut p = rc.nominal_params();
    assert_eq!((p.drive.f_hz(), p.contact.gap), (9.0, 0.5));
    // the shapes at 0.3 m: the beam's own solve, bit for bit; the modes unchanged
    let study::schema::Basis::Beam(b) = &rc.study.rig.basis else {
        panic!("a beam basis")
    };
    let (modes, at) = wearwork::rig::beam::solve_at(
        &b.model,
        3,
        wearwork::rig::beam::Normalisation::Contact,
        &[0.3],
    )
    .unwrap();
    for (n, m) in p.basis.modes.iter().enumerate() {
        assert_eq!(m.phi_drive.to_bits(), at[0][n].to_bits(), "mode {n}");
        assert_eq!(m.f_hz.to_bits(), modes[n].f_hz.to_bits());
        assert_ne!(
            m.phi_drive, modes[n].phi_drive,
            "φd at 0.3 m, not at the body"
        );
    }
    p.time.t_end = 8.0 + 2.0 / 9.0;
    p.time.t_avg = 4.0;
    let from = p.time.t_end - 2.0 / 9.0;
    let mut h = VecHistory::new(&p, from, p.time.t_end, 10_000_000);
    dynamics::simulate(&p, &Options::default(), &mut h).unwrap();
    assert!(h.rows.len() > 1000);
    assert!(h.rows.iter().all(|r| r.f_n == 0.0), "no contact");
    let w = 2.0 * PI * 9.0;
    let frf = |om: f64| -> (f64, f64) {
        let (mut re, mut im) = (0.0, 0.0);
        for m in &p.basis.modes {
            let wn = 2.0 * PI * m.f_hz;
            let (a, b) = (wn * wn - om * om, 2.0 * m.xi * wn * om);
            let d = m.m_kg * (a * a + b * b);
            re += m.phi_contact * m.phi_drive * a / d;
            im -= m.phi_contact * m.phi_drive * b / d;
        }
        (re, im)
    };
    // Re(H X e^{iθ}) = A (Hr cos(θ + φ) − Hi sin(θ + φ))
    let resp = |t: f64, terms: &[(f64, f64, f64)]| -> f64 {
        terms
            .iter()
            .map(|&(order, a, phase)| {
                let (hr, hi) = frf(order * w);
                let th = order * w * t + phase.to_radians();
                a * (hr * th.cos() - hi * th.sin())
            })
            .sum()
    };
    let xs = [(1.0, 3.0, 20.0), (3.0, 0.8, 45.0)];
    let ys = [(1.0, 1.5, -70.0), (3.0, 0.4, 0.0)];
    let (mut worst, mut peak) = (0.0f64, 0.0f64);
    for r in &h.rows {
        let (ex, ey) = (resp(r.t, &xs), resp(r.t, &ys));
        worst = worst.max((r.ux - ex).abs()).max((r.uy - ey).abs());
        peak = peak.max(ex.abs()).max(ey.abs());
    }
    eprintln!(
        "harmonic response: largest deviation {:.3e} of the peak {peak:.3e} m",
        worst / peak
    );
    assert!(peak > 1e-6, "a response to measure: {peak:e} m");
    assert!(
        worst < 1e-3 * peak,
        "deviation {worst:e} m against peak {peak:e} m"
    );
}

/// A study of each drive form loads and checks; the flat form and `eccentric:` give the
/// same parameters; the short name `f` draws the frequency of either drive.
#[test]
fn the_drive_forms_load_and_f_draws_either_frequency() {
    let flat = study::load_str(&small_with_drive(
        "  m1: 8.0e-3\n  m2: 16.0e-3\n  r: 0.02\n  alpha: 0.7\n  beta_deg: 45.0\n  f_hz: 15.9\n",
    ), "a.yaml")
    .unwrap();
    let tagged = study::load_str(&small_with_drive(
        "  eccentric: {m1: 8.0e-3, m2: 16.0e-3, r: 0.02, alpha: 0.7, beta_deg: 45.0, f_hz: 15.9}\n",
    ), "b.yaml")
    .unwrap();
    let (a, b) = (
        flat.case("c1", &[]).unwrap(),
        tagged.case("c1", &[]).unwrap(),
    );
    let v = [15.8, 0.9e-3];
    assert_eq!(a.params(&v).unwrap(), b.params(&v).unwrap());
    let harmonic = study::load_str(&small_with_drive(
        "  harmonic:\n    f_hz: 15.9\n    fx: {amplitude_n: 2.0}\n    fy: {amplitude_n: 1.0, phase_deg: 90.0}\n",
    ), "c.yaml")
    .unwrap();
    let c = harmonic.case("c1", &[]).unwrap();
    let p = c.params(&v).unwrap();
    assert_eq!(p.drive.f_hz(), 15.8, "`f` sets drive.harmonic.f_hz");
    let DriveParams::Harmonic(h) = &p.drive else {
        panic!("a harmonic drive")
    };
    assert_eq!(
        (h.fx.amplitude_n, h.fy.phase_rad),
        (2.0, 90f64.to_radians())
    );
    // and a path into the harmonic drive as a random variable
    let text = small_with_drive("  harmonic:\n    f_hz: 15.9\n    fx: {amplitude_n: 2.0}\n")
        .replace(
            "      f: {uniform: {min: 15.65, max: 16.15}}",
            "      drive.harmonic.fx.amplitude_n: {uniform: {min: 1.0, max: 3.0}}",
        );
    let l = study::load_str(&text, "d.yaml").unwrap();
    let rc = l.case("c1", &[]).unwrap();
    let p = rc.params(&[2.5, 0.9e-3]).unwrap();
    let DriveParams::Harmonic(h) = &p.drive else {
        panic!("a harmonic drive")
    };
    assert_eq!(h.fx.amplitude_n, 2.5);
    let t = Scratch::new("drive-harmonic-ok");
    let f = write(&t, "harmonic_ok.yaml", &text);
    ok(&["check", &f]);
}

/// Bad input of the drive, at `check`, with file:line:col and exit 2.
#[test]
fn bad_drives_are_refused_at_their_key() {
    let h =
        |extra: &str| format!("  harmonic:\n    f_hz: 15.9\n    fx: {{amplitude_n: 2.0}}\n{extra}");
    let cases: Vec<(&str, String, &str, &str)> = vec![
        (
            "negative_amplitude",
            small_with_drive("  harmonic:\n    f_hz: 15.9\n    fx: {amplitude_n: -2.0}\n"),
            ":19:",
            "`drive.harmonic.fx.amplitude_n`: must be zero or positive",
        ),
        (
            "order_zero",
            small_with_drive(&h(
                "    harmonics:\n      - {order: 0, fx: {amplitude_n: 0.1}}\n",
            )),
            ":21:",
            "`drive.harmonic.harmonics[0].order`: order 0 is not a further harmonic",
        ),
        (
            "order_twice",
            small_with_drive(&h(
                "    harmonics:\n      - {order: 2, fx: {amplitude_n: 0.1}}\n      - {order: 2, fy: {amplitude_n: 0.1}}\n",
            )),
            ":22:",
            "order 2 is given twice",
        ),
        (
            "above_nyquist",
            small_with_drive(&h(
                "    harmonics:\n      - {order: 1100, fx: {amplitude_n: 0.1}}\n",
            )),
            ":21:",
            "at or above the Nyquist frequency 1/(2 dt) = 16666.66667 Hz",
        ),
        (
            "eccentric_key_in_harmonic",
            small_with_drive(&h("    beta_deg: 45.0\n")),
            ":20:",
            "unknown field `beta_deg`",
        ),
        (
            "harmonic_key_in_eccentric",
            small_with_drive(
                "  eccentric: {m1: 8.0e-3, m2: 16.0e-3, r: 0.02, alpha: 0.7, beta_deg: 45.0, f_hz: 15.9, fx: {amplitude_n: 1.0}}\n",
            ),
            ":17:",
            "unknown field `fx`",
        ),
        (
            "flat_and_harmonic",
            small_with_drive(&format!("  m1: 8.0e-3\n{}", h(""))),
            ":17:",
            "`drive.m1` is a key of the flat eccentric form",
        ),
        (
            "unknown_drive",
            small_with_drive("  shaker: {f_hz: 15.9}\n"),
            ":17:",
            "unknown field `shaker`",
        ),
        (
            "at_outside_the_beam",
            beam_study(&h("  at: 0.7\n"), "0.925e-3"),
            ":",
            "`drive.at`: 0.7 m is not on the beam, which runs from the clamp (0) to 0.551 m",
        ),
        (
            "at_on_a_tabulated_basis",
            small_with_drive(&h("  at: 0.3\n")),
            ":20:",
            "`drive.at`: a tabulated basis gives the modes' shape at the drive point itself",
        ),
        (
            "at_for_the_generator",
            beam_study(
                "  eccentric: {m1: 8.0e-3, m2: 16.0e-3, r: 0.02, alpha: 0.7, beta_deg: 45.0, f_hz: 15.9}\n  at: 0.3\n",
                "0.925e-3",
            ),
            ":",
            "`drive.at`: the eccentric-mass generator acts where the beam model places it",
        ),
    ];
    let mut problems = Vec::new();
    let t = Scratch::new("drive-bad");
    for (name, text, line, message) in &cases {
        let f = write(&t, &format!("{name}.yaml"), text);
        let o = bad_input(&["check", &f]);
        let head = o.stderr.lines().next().unwrap_or_default().to_string();
        let at = format!("error: {f}{line}");
        if !(head.starts_with(&at) && head.contains(message)) {
            problems.push(format!("{name}: expected `{at}` … `{message}`, got {head}"));
        }
        // a line and a column, always
        let pos = head
            .strip_prefix(&format!("error: {f}:"))
            .unwrap_or_default();
        let mut nums = pos.split(':');
        let (l, c) = (nums.next(), nums.next());
        if !(l.is_some_and(|x| x.parse::<u32>().is_ok())
            && c.is_some_and(|x| x.parse::<u32>().is_ok()))
        {
            problems.push(format!("{name}: no line:column in {head}"));
        }
    }
    assert!(problems.is_empty(), "\n{}", problems.join("\n"));
}

/// The report of a shaker-driven study speaks of its prescribed force, never of eccentric
/// masses; `check` previews the force's amplitude.
#[test]
fn a_harmonic_study_reports_its_force() {
    let text = small_with_drive(
        "  harmonic:\n    f_hz: 15.9\n    fx: {amplitude_n: 4.0}\n    fy: {amplitude_n: 2.0, phase_deg: 90.0}\n",
    )
    .replace("name: small", "name: shaker_small");
    let t = Scratch::new("drive-shaker-small");
    let f = write(&t, "shaker_small.yaml", &text);
    let o = ok(&["check", &f]);
    assert!(
        o.stdout.contains(
            "    drive: a prescribed harmonic force at f = 15.9 Hz, amplitudes F_x 4 N, F_y 2 N, at most 4.472 N"
        ),
        "{}",
        o.stdout
    );
    let dir = std::path::Path::new(&f)
        .parent()
        .unwrap()
        .join("shaker_run");
    let _ = std::fs::remove_dir_all(&dir);
    let out = dir.to_string_lossy().into_owned();
    ok(&["run", &f, "--samples", "4", "--out", &out]);
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    assert!(html.contains("a prescribed harmonic force (a shaker)"));
    assert!(html.contains("force amplitude F_x"));
    assert!(
        !html.to_lowercase().contains("eccentric"),
        "the report names eccentric masses"
    );
    // nor lists the generator's masses among its random variables
    for m in ["m1", "m2"] {
        assert!(
            !html.contains(&format!("<tr><td class=\"l\">{m}</td>")),
            "a {m} row in the random variables"
        );
    }
}
