//! The random drive (issue 32, `drive: {random: …}`): every lane kernel bit for bit against
//! the scalar reference with a random force; with a gap no motion reaches, the response's
//! rms against the modal closed form √(∫ |H|² S df); the force the kernel applied against
//! its target rms; the x–y coherence; the drive's bad input at `check`.

use crate::support::{Scratch, bad_input, fixture, ok};
use std::f64::consts::PI;
use wearwork::dynamics::params::{
    ContactParams, DriveParams, FrictionParams, OtherSupport, Params, Psd, RandomKey, RandomParams,
    RandomSpec, Shape, TimeParams,
};
use wearwork::dynamics::random_force::RandomForce;
use wearwork::dynamics::{self, NoHistory, Options, VecHistory};
use wearwork::dynamics::{FrictionModel, Regimes};
use wearwork::rig::{ModalBasis, Mode};
use wearwork::study::{self, DELAUNE2000};

fn band(lo_hz: f64, hi_hz: f64, rms_n: f64) -> Psd {
    Psd::Band {
        lo_hz,
        hi_hz,
        rms_n,
    }
}

fn random(spec: RandomSpec, sample: u64) -> DriveParams {
    DriveParams::Random(RandomParams {
        spec,
        key: RandomKey {
            seed: 42,
            case: 7,
            sample,
            realisation: 0,
        },
    })
}

fn paper_case(name: &str) -> Params {
    let s = study::load_str(DELAUNE2000, "delaune2000.yaml").unwrap();
    s.case(name, &[]).unwrap().nominal_params()
}

/// Every lane kernel gives, bit for bit, what the scalar reference gives each sample
/// alone with a random drive: on the ring (the one-support kernel) and on flat bars with
/// a second support (the multi-support kernel), random and eccentric samples mixed in one
/// batch (groups split where the drive's grid changes), x and y coherent in some; the
/// histories (the drive force the kernel applied among them) too. A realisation is a pure
/// function of its key: the same key gives the same run, another sample index another.
#[test]
fn random_drive_lanes_are_bit_identical_on_any_rig() {
    let base = {
        let mut p = paper_case("case1");
        p.time.t_end = 0.4;
        p.time.t_avg = 0.2;
        p
    };
    let mut ps = Vec::new();
    for i in 0..20u64 {
        let mut p = base.clone();
        p.friction.mu_d = 0.15 + 0.01 * i as f64;
        p.friction.mu_s = p.friction.mu_d;
        if i % 7 != 3 {
            p.drive = random(
                RandomSpec {
                    x: Some(band(5.0, 60.0, 3.0 + 0.2 * i as f64)),
                    y: (i % 4 != 1)
                        .then(|| Psd::Table(vec![(5.0, 0.1), (20.0, 0.1), (60.0, 0.01)])),
                    lines: 32,
                    coherence: if i % 3 == 0 { 0.7 } else { 0.0 },
                },
                i,
            );
        }
        if i >= 10 {
            p.contact.shape = Shape::FlatBars { angle_rad: 0.4 };
            p.others.push(OtherSupport {
                name: "guide".into(),
                phi: p.basis.modes.iter().map(|m| 0.5 * m.phi_contact).collect(),
                contact: p.contact.clone(),
                friction: p.friction.clone(),
            });
        }
        ps.push(p);
    }
    let single: Vec<_> = ps
        .iter()
        .map(|p| dynamics::simulate(p, &Options::default(), &mut NoHistory))
        .collect();
    assert!(single.iter().all(Result::is_ok), "{single:?}");
    // the key is the realisation: the same key the same run, another sample another
    let again = dynamics::simulate(&ps[0], &Options::default(), &mut NoHistory);
    assert_eq!(again, single[0]);
    let mut other = ps[0].clone();
    other.drive.set_sample(99);
    let moved = dynamics::simulate(&other, &Options::default(), &mut NoHistory).unwrap();
    assert_ne!(
        moved.outputs.wbar_w,
        single[0].as_ref().unwrap().outputs.wbar_w
    );
    let refs: Vec<&Params> = ps.iter().collect();
    for kernel in dynamics::LaneKernel::ALL {
        if !kernel.available() {
            eprintln!("SKIPPED: {} is not available here", kernel.name());
            continue;
        }
        let batch = dynamics::simulate_batch_on(kernel, &refs);
        for (i, (b, s)) in batch.iter().zip(&single).enumerate() {
            assert_eq!(b, s, "sample {i} on {}", kernel.name());
        }
    }
    // histories, the drive force among them: side by side as alone
    let hist = |p: &Params| VecHistory::new(p, 0.1, 0.4, 2000);
    let alone: Vec<VecHistory> = ps
        .iter()
        .map(|p| {
            let mut h = hist(p);
            dynamics::simulate(p, &Options::default(), &mut h).unwrap();
            h
        })
        .collect();
    for widest in [
        dynamics::Isa::Sse2,
        dynamics::Isa::Avx2,
        dynamics::Isa::Avx512,
    ] {
        let mut hs: Vec<VecHistory> = ps.iter().map(hist).collect();
        dynamics::simulate_batch_history(widest, &refs, &mut hs);
        for (i, (a, b)) in alone.iter().zip(&hs).enumerate() {
            assert_eq!(a.rows, b.rows, "history of sample {i} up to {widest:?}");
        }
    }
    assert!(alone[0].rows.iter().any(|r| r.fd.0 != 0.0 && r.fd.1 != 0.0));
}

fn mode(f_hz: f64, m_kg: f64, xi: f64, phi_drive: f64) -> Mode {
    let w = 2.0 * PI * f_hz;
    Mode {
        f_hz,
        m_kg,
        k_n_per_m: m_kg * w * w,
        xi,
        phi_contact: 1.0,
        phi_drive,
    }
}

/// A model of `modes` against a ring no motion reaches (gap 1 m), driven by `drive`.
fn free_model(modes: Vec<Mode>, drive: DriveParams, dt: f64, t_end: f64) -> Params {
    Params {
        basis: ModalBasis { modes },
        contact: ContactParams {
            kc: 1e6,
            cc: 0.0,
            gap: 1.0,
            x0: 0.0,
            y0: 0.0,
            shape: Shape::Ring,
        },
        friction: FrictionParams {
            model: FrictionModel::StickSlip,
            mu_d: 0.2,
            mu_s: 0.2,
            k_t: 5e5,
            c_t: 100.0,
            v_stick: 1e-4,
            v_reg: 1e-3,
        },
        drive,
        time: TimeParams {
            dt,
            t_end,
            t_avg: 0.0,
        },
        regimes: Regimes::default(),
        others: Vec::new(),
    }
}

/// ∫ |H(f)|² S df over the band [lo, hi] of the flat PSD S = rms²/(hi − lo), with
/// H(f) = Σ_n φc_n φd_n / (m_n (ω_n² − ω² + 2i ξ_n ω_n ω)) (the contact point's
/// receptance to a force at the drive point), by the midpoint rule on 200 000 bins.
fn response_variance(modes: &[Mode], lo: f64, hi: f64, rms: f64) -> f64 {
    let s = rms * rms / (hi - lo);
    let n = 200_000;
    let df = (hi - lo) / n as f64;
    (0..n)
        .map(|i| {
            let om = 2.0 * PI * (lo + (i as f64 + 0.5) * df);
            let (mut re, mut im) = (0.0, 0.0);
            for m in modes {
                let wn = 2.0 * PI * m.f_hz;
                let (a, b) = (wn * wn - om * om, 2.0 * m.xi * wn * om);
                let d = m.m_kg * (a * a + b * b);
                re += m.phi_contact * m.phi_drive * a / d;
                im -= m.phi_contact * m.phi_drive * b / d;
            }
            (re * re + im * im) * s * df
        })
        .sum()
}

/// (3) With a gap no motion reaches, the contact point's response to a flat random force
/// has the rms √(∫ |H|² S df) within 3 % (issue 32), for a one-mode and a two-mode model
/// (modes near the band's top, where the force's interpolation between coarse times loses
/// most: without the gain divided out the one-mode rms is about 4 % low; with a PSD off
/// by a factor 2, 29 %): the mean square over x and y and 4 samples (each its own
/// realisation), 160 s each after 2 s of transient (e^{−ξωt} < e^{−20}); and the drive
/// force the kernel applied (the history's `fd`) has the target rms within 2 % (without
/// the gain divided out it is about 3 % low). Prints the measured errors.
#[test]
fn random_response_rms_is_the_modal_closed_form() {
    let (lo, hi, rms) = (60.0, 100.0, 2.0);
    // dt 1e-4 s: M = 12 fine steps per coarse step, f h = 0.12 at the band's top
    let dt = 1e-4;
    let (t0, t_end) = (2.0, 162.0);
    let models = [
        ("one mode", vec![mode(95.0, 0.5, 0.02, 1.0)]),
        (
            "two modes",
            vec![mode(70.0, 0.8, 0.03, -0.6), mode(95.0, 0.5, 0.02, 1.0)],
        ),
    ];
    let mut problems = Vec::new();
    for (name, modes) in models {
        let want = response_variance(&modes, lo, hi, rms);
        let ps: Vec<Params> = (0..4)
            .map(|k| {
                let spec = RandomSpec {
                    x: Some(band(lo, hi, rms)),
                    y: Some(band(lo, hi, rms)),
                    lines: 512,
                    coherence: 0.0,
                };
                free_model(modes.clone(), random(spec, k), dt, t_end)
            })
            .collect();
        let refs: Vec<&Params> = ps.iter().collect();
        let mut hs: Vec<VecHistory> = ps
            .iter()
            .map(|p| VecHistory::new(p, t0, t_end, 400_000))
            .collect();
        let runs = dynamics::simulate_batch_history(dynamics::Isa::Avx512, &refs, &mut hs);
        assert!(runs.iter().all(Result::is_ok));
        let (mut ms, mut fs, mut n) = (0.0, 0.0, 0usize);
        for h in &hs {
            assert!(h.rows.len() > 100_000, "{} rows", h.rows.len());
            assert!(h.rows.iter().all(|r| r.f_n == 0.0), "no contact");
            for r in &h.rows {
                ms += r.ux * r.ux + r.uy * r.uy;
                fs += r.fd.0 * r.fd.0 + r.fd.1 * r.fd.1;
                n += 2;
            }
        }
        let got = (ms / n as f64).sqrt();
        let err = got / want.sqrt() - 1.0;
        let ferr = (fs / n as f64).sqrt() / rms - 1.0;
        eprintln!(
            "{name}: response rms {got:.4e} m against √(∫|H|²S df) = {:.4e} m: error {:+.2} %; drive force rms error {:+.2} %",
            want.sqrt(),
            100.0 * err,
            100.0 * ferr
        );
        if err.abs() > 0.03 {
            problems.push(format!("{name}: response rms error {err:+.4}"));
        }
        if ferr.abs() > 0.02 {
            problems.push(format!("{name}: force rms error {ferr:+.4}"));
        }
    }
    assert!(problems.is_empty(), "{problems:?}");
}

/// The x–y coherence (issue 32 point 1): with equal PSDs the correlation coefficient of
/// F_x and F_y is γ (the closed form of the construction, whose coherence is γ² at every
/// frequency), within 0.03 over 200 s, for γ = 0.3 and 0.8; y keeps its rms (2 %); γ = 1
/// makes y the x force itself; a Welch cross-spectrum's coherence per octave γ² within
/// 0.08. Prints the measured values.
#[test]
fn coherence_is_gamma_squared() {
    use wearwork::analysis::spectrum::welch;
    let dt = 1e-3;
    let n = (200.0 / dt) as usize;
    for gamma in [0.3, 0.8, 1.0] {
        let spec = RandomSpec {
            x: Some(band(2.0, 64.0, 1.5)),
            y: Some(band(2.0, 64.0, 0.5)),
            lines: 256,
            coherence: gamma,
        };
        let h = RandomForce::new(&spec, dt, 3, 1).history(n);
        let (sx, sy, sxy) = h.iter().fold((0.0, 0.0, 0.0), |(a, b, c), p| {
            (a + p.0 * p.0, b + p.1 * p.1, c + p.0 * p.1)
        });
        let rho = sxy / (sx * sy).sqrt();
        let yerr = (sy / n as f64).sqrt() / 0.5 - 1.0;
        eprintln!(
            "γ = {gamma}: correlation {rho:.4} (error {:+.4}), y rms error {:+.2} %",
            rho - gamma,
            100.0 * yerr
        );
        assert!((rho - gamma).abs() < 0.03, "γ = {gamma}: correlation {rho}");
        assert!(yerr.abs() < 0.02, "γ = {gamma}: y rms {yerr}");
        if gamma == 1.0 {
            assert!(h.iter().all(|p| (p.1 - p.0 / 3.0).abs() < 1e-12));
        }
        // magnitude-squared coherence from Welch estimates: |S_xy|² / (S_xx S_yy), S_xy
        // from the PSDs of x + y and x − y (S_{x±y} = S_xx + S_yy ± 2 Re S_xy; the
        // construction's cross-spectrum is real)
        let fs = 1.0 / dt;
        let seg = 1 << 12;
        let xs: Vec<f64> = h.iter().map(|p| p.0).collect();
        let ys: Vec<f64> = h.iter().map(|p| p.1).collect();
        let sum: Vec<f64> = h.iter().map(|p| p.0 + p.1).collect();
        let dif: Vec<f64> = h.iter().map(|p| p.0 - p.1).collect();
        let (fr, pxx) = welch(&xs, fs, seg).unwrap();
        let (_, pyy) = welch(&ys, fs, seg).unwrap();
        let (_, pp) = welch(&sum, fs, seg).unwrap();
        let (_, pm) = welch(&dif, fs, seg).unwrap();
        let mut lo = 4.0;
        while lo * 2.0 <= 64.0 {
            let (mut a, mut b, mut c) = (0.0, 0.0, 0.0);
            for i in (0..fr.len()).filter(|&i| fr[i] >= lo && fr[i] < 2.0 * lo) {
                a += pxx[i];
                b += pyy[i];
                c += 0.25 * (pp[i] - pm[i]);
            }
            let coh = c * c / (a * b);
            eprintln!("  octave {lo}–{} Hz: coherence {coh:.4}", 2.0 * lo);
            assert!(
                (coh - gamma * gamma).abs() < 0.08,
                "γ = {gamma}, octave {lo}: {coh}"
            );
            lo *= 2.0;
        }
    }
}

/// The small fixture with its drive replaced by `drive` (YAML lines under `drive:`), the
/// frequency variable (a random force has no `f`) left out.
fn small_random(drive: &str) -> String {
    let text = std::fs::read_to_string(fixture("small.yaml")).unwrap();
    let (head, rest) = text.split_once("drive:\n").unwrap();
    let (_, tail) = rest.split_once("time:\n").unwrap();
    let tail = tail.replace("      f: {uniform: {min: 15.65, max: 16.15}}\n", "");
    format!("{head}drive:\n{drive}time:\n{tail}")
}

/// `text` written as `name` in the test's scratch folder (removed with it).
fn write(t: &Scratch, name: &str, text: &str) -> String {
    std::fs::write(t.join(name), text).unwrap();
    t.at(name)
}

/// (6) A random drive's bad input, at `check`, with file:line:col (the line of the value
/// at fault: a section's, its first key's) and exit 2.
#[test]
fn bad_random_drives_are_refused_at_their_key() {
    let r = |x: &str| format!("  random:\n    x: {x}\n");
    let band = "{band_hz: [5.0, 60.0], rms_n: 2.0}";
    // (name, drive, the text of the line at fault, the message)
    let cases: Vec<(&str, String, &str, &str)> = vec![
        (
            "negative_rms",
            r("{band_hz: [5.0, 60.0], rms_n: -2.0}"),
            "rms_n: -2.0",
            "`drive.random.x.rms_n`: must be zero or positive",
        ),
        (
            "negative_psd",
            "  random:\n    x:\n      psd:\n        - [5.0, 0.1]\n        - [60.0, -0.01]\n".into(),
            "[60.0, -0.01]",
            "`drive.random.x.psd[1][1]`: the PSD must be above 0 N²/Hz",
        ),
        (
            "band_lo_above_hi",
            r("{band_hz: [60.0, 5.0], rms_n: 2.0}"),
            "band_hz: [60.0, 5.0]",
            "`drive.random.x.band_hz[1]`: the band's upper edge 5 Hz is not above its lower edge 60 Hz",
        ),
        (
            "band_lo_zero",
            r("{band_hz: [0.0, 60.0], rms_n: 2.0}"),
            "band_hz: [0.0, 60.0]",
            "`drive.random.x.band_hz[0]`: the band's lower edge must be above 0 Hz",
        ),
        (
            "band_above_the_grid",
            r("{band_hz: [5.0, 5000.0], rms_n: 2.0}"),
            "band_hz: [5.0, 5000.0]",
            "the spectrum reaches 5000 Hz, above 1/(8 dt) = 4166.666667 Hz",
        ),
        (
            "table_above_nyquist",
            "  random:\n    y:\n      psd: [[5.0, 0.1], [20000.0, 0.1]]\n".into(),
            "psd: [[5.0, 0.1], [20000.0, 0.1]]",
            "the Nyquist frequency 1/(2 dt) is 16666.66667 Hz",
        ),
        (
            "table_not_increasing",
            "  random:\n    x:\n      psd:\n        - [5.0, 0.1]\n        - [4.0, 0.1]\n".into(),
            "[4.0, 0.1]",
            "`drive.random.x.psd[1][0]`: the frequencies must increase: 4 Hz after 5 Hz",
        ),
        (
            "table_one_point",
            r("{psd: [[5.0, 0.1]]}"),
            "psd: [[5.0, 0.1]]",
            "`drive.random.x.psd`: a PSD table needs at least 2 points, got 1",
        ),
        (
            "coherence_above_one",
            format!("{}    y: {band}\n    coherence: 1.5\n", r(band)),
            "coherence: 1.5",
            "`drive.random.coherence`: must be a fraction in [0, 1], got 1.5",
        ),
        (
            "coherence_negative",
            format!("{}    y: {band}\n    coherence: -0.1\n", r(band)),
            "coherence: -0.1",
            "`drive.random.coherence`: must be a fraction in [0, 1]",
        ),
        (
            "coherence_over_other_bands",
            format!(
                "{}    y: {{band_hz: [5.0, 80.0], rms_n: 1.0}}\n    coherence: 0.5\n",
                r(band)
            ),
            "coherence: 0.5",
            "a coherence needs x and y over the same frequencies",
        ),
        (
            "eccentric_key_beside_random",
            format!("  m1: 8.0e-3\n{}", r(band)),
            "m1: 8.0e-3",
            "`drive.m1` is a key of the flat eccentric form; with `drive.random`",
        ),
        (
            "harmonic_and_random",
            format!(
                "  harmonic: {{f_hz: 15.9, fx: {{amplitude_n: 1.0}}}}\n{}",
                r(band)
            ),
            "x: {band_hz",
            "`drive` has both `harmonic` and `random`",
        ),
        (
            "band_and_table",
            r("{band_hz: [5.0, 60.0], rms_n: 2.0, psd: [[5.0, 0.1], [60.0, 0.1]]}"),
            "psd: [[5.0, 0.1], [60.0, 0.1]]",
            "a direction has both a flat band (`band_hz`) and a table (`psd`)",
        ),
        (
            "unknown_key",
            r("{band_hz: [5.0, 60.0], rms: 2.0}"),
            "rms: 2.0",
            "unknown field `rms`",
        ),
        (
            "no_direction",
            "  random:\n    lines: 64\n".into(),
            "lines: 64",
            "`drive.random` has no force",
        ),
        (
            "zero_lines",
            format!("{}    lines: 0\n", r(band)),
            "lines: 0",
            "`drive.random.lines`: 0 lines per direction",
        ),
    ];
    let mut problems = Vec::new();
    let t = Scratch::new("drive-random-bad");
    for (name, drive, at_line, message) in &cases {
        let text = small_random(drive);
        let line = 1 + text
            .lines()
            .position(|l| l.contains(at_line))
            .unwrap_or_else(|| panic!("{name}: no line `{at_line}`"));
        let f = write(&t, &format!("{name}.yaml"), &text);
        let o = bad_input(&["check", &f]);
        let head = o.stderr.lines().next().unwrap_or_default().to_string();
        let at = format!("error: {f}:{line}:");
        if !(head.starts_with(&at) && head.contains(message)) {
            problems.push(format!("{name}: expected `{at}` … `{message}`, got {head}"));
        }
        let pos = head.strip_prefix(&at).unwrap_or_default();
        if pos
            .split(':')
            .next()
            .is_none_or(|c| c.parse::<u32>().is_err())
        {
            problems.push(format!("{name}: no column in {head}"));
        }
    }
    assert!(problems.is_empty(), "\n{}", problems.join("\n"));
}

/// A random drive's values by path and by a case's short name: `drive.random.x.rms_n`
/// drawn, its short name declared, the sample's realisation its own (another index,
/// another force; the same index, the same), and `check` accepts the study.
#[test]
fn a_random_drive_value_draws_by_path_and_short_name() {
    let drive = "  random:\n    x: {band_hz: [5.0, 60.0], rms_n: 2.0}\n    y: {psd: [[5.0, 0.05], [60.0, 0.005]]}\n    coherence: 0.4\n";
    let text = small_random(drive).replace(
        "      g: {uniform: {min: 0.85e-3, max: 1.0e-3}}\n",
        "      g: {uniform: {min: 0.85e-3, max: 1.0e-3}}\n      fx_rms: {uniform: {min: 1.0, max: 3.0}}\n      drive.random.y.psd[1][1]: {uniform: {min: 0.001, max: 0.01}}\n    names:\n      fx_rms: drive.random.x.rms_n\n",
    );
    let l = study::load_str(&text, "r.yaml").unwrap();
    let rc = l.case("c1", &[]).unwrap();
    let p = rc.params(&[0.9e-3, 2.5, 0.004]).unwrap();
    let DriveParams::Random(r) = &p.drive else {
        panic!("a random drive")
    };
    assert_eq!(r.spec.x, Some(band(5.0, 60.0, 2.5)));
    assert_eq!(r.spec.y, Some(Psd::Table(vec![(5.0, 0.05), (60.0, 0.004)])));
    assert_eq!(r.spec.coherence, 0.4);
    assert_eq!(r.spec.lines, 128, "the default lines");
    assert_eq!(r.key.seed, rc.study.sampling.seed);
    assert_ne!(r.key.case, 0, "the case's key");
    let t = Scratch::new("drive-random-ok");
    let f = write(&t, "random_ok.yaml", &text);
    ok(&["check", &f]);
    // `check` previews the force per direction
    let o = ok(&["check", &f]);
    assert!(
        o.stdout
            .contains("drive: a random force, F_x 2 N rms flat over 5–60 Hz"),
        "{}",
        o.stdout
    );
}

/// The drive force every kernel applies is, step by step and bit for bit, the generator
/// run alone ([`RandomForce::history`]), across more than
/// 1024 coarse steps (an exact recomputation of the phases), coherent y lines included,
/// on a one-support and a two-face (flat bars) rig.
#[test]
fn the_kernels_apply_the_generators_force_step_by_step() {
    let spec = RandomSpec {
        x: Some(band(5.0, 40.0, 2.0)),
        y: Some(band(5.0, 40.0, 1.0)),
        lines: 16,
        coherence: 0.6,
    };
    let (dt, t_end) = (1e-4, 3.5);
    let modes = vec![mode(12.0, 0.5, 0.02, 1.0), mode(31.0, 0.4, 0.02, -0.7)];
    let mut p = free_model(modes, random(spec.clone(), 3), dt, t_end);
    let key = match &p.drive {
        DriveParams::Random(r) => r.key,
        _ => unreachable!(),
    };
    let force = RandomForce::of(&spec, dt, &key);
    assert!(spec.coarse_every(dt) > 1, "a coarse grid");
    let n = (t_end / dt).round() as usize;
    assert!(
        n / spec.coarse_every(dt) > 1100,
        "past an exact recomputation"
    );
    let want = force.history(n + 1);
    for bars in [false, true] {
        if bars {
            p.contact.shape = Shape::FlatBars { angle_rad: 0.3 };
        }
        let mut h = VecHistory::new(&p, 0.0, t_end, 10_000_000);
        dynamics::simulate(&p, &Options::default(), &mut h).unwrap();
        assert!(h.rows.len() + 10 > n, "{} rows", h.rows.len());
        for r in &h.rows {
            let k = (r.t / dt).round() as usize;
            assert_eq!(r.fd, want[k], "bars {bars}: step {k}");
        }
        // the lane kernels, 4 samples side by side (their own realisations)
        let ps: Vec<Params> = (0..4)
            .map(|i| {
                let mut q = p.clone();
                q.drive = random(spec.clone(), 3 + i);
                q
            })
            .collect();
        let refs: Vec<&Params> = ps.iter().collect();
        for widest in [
            dynamics::Isa::Sse2,
            dynamics::Isa::Avx2,
            dynamics::Isa::Avx512,
        ] {
            let mut hs: Vec<VecHistory> = ps
                .iter()
                .map(|q| VecHistory::new(q, 0.0, t_end, 10_000_000))
                .collect();
            dynamics::simulate_batch_history(widest, &refs, &mut hs);
            assert_eq!(hs[0].rows, h.rows, "bars {bars}: sample 0 up to {widest:?}");
        }
    }
}
