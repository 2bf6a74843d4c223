//! The shipped studies: the paper's data are entered as published, and the hand-written
//! assumptions agree with where they come from.

use wearwork::study::schema::{Basis, Distribution};
use wearwork::study::{self, DELAUNE2000, build_basis};

fn load(path: &str) -> study::LoadedStudy {
    let full = format!("{}/{path}", env!("CARGO_MANIFEST_DIR"));
    study::load_file(std::path::Path::new(&full)).unwrap()
}

/// Table 1 (modal data in water) as published.
#[test]
fn paper_table_1() {
    let s = study::load_str(DELAUNE2000, "delaune2000.yaml").unwrap();
    let Basis::Tabulated(t) = &s.study.rig.basis else {
        panic!("the paper study uses Table 1 directly")
    };
    let table = [
        (11.1, 0.83, 4.04e3, 0.0037),
        (96.0, 0.45, 1.64e5, 0.0142),
        (239.0, 0.25, 5.64e5, 0.015),
        (500.0, 0.22, 2.16e6, 0.015),
        (1010.0, 0.17, 6.85e6, 0.015),
        (1780.0, 0.16, 2.00e7, 0.015),
    ];
    assert_eq!(t.modes.len(), 6);
    for (m, (f, mass, k, xi)) in t.modes.iter().zip(table) {
        assert_eq!((m.f_hz, m.m_kg, m.k_n_per_m, m.xi), (f, mass, Some(k), xi));
        assert_eq!(m.phi_contact, 1.0);
    }
    assert_eq!(s.study.support.kc, 2.4e6);
    assert_eq!(s.study.drive.alpha, 0.7);
    assert_eq!(
        (s.study.time.dt, s.study.time.t_end, s.study.time.t_avg),
        (3e-5, 16.0, 7.0)
    );
}

/// Table 2 (random variables of cases 1 and 2) as published.
#[test]
fn paper_table_2() {
    let s = study::load_str(DELAUNE2000, "delaune2000.yaml").unwrap();
    let expect = [
        ("case1", 8e-3, 16e-3, (15.65, 16.15), (35.0, 55.0)),
        ("case2", 5e-3, 10e-3, (14.65, 15.15), (-10.0, 10.0)),
    ];
    for (name, m1, m2, f, beta) in expect {
        let rc = s.case(name, &[]).unwrap();
        assert_eq!((rc.study.drive.m1, rc.study.drive.m2), (m1, m2), "{name}");
        let range = |v: &str| match rc.vars.iter().find(|r| r.name == v).map(|r| &r.dist) {
            Some(Distribution::Uniform(b)) => (b.min, b.max),
            other => panic!("{name}: {v} is {other:?}"),
        };
        assert_eq!(range("f"), f);
        assert_eq!(range("beta"), beta);
        assert_eq!(range("mu"), (0.15, 0.30));
        assert_eq!(range("x"), (-0.045e-3, 0.045e-3));
        assert_eq!(range("y"), (-0.045e-3, 0.045e-3));
        assert_eq!(range("g"), (0.85e-3, 1.0e-3));
        assert_eq!(rc.vars.len(), 6);
    }
}

/// The paper study's phi_drive values are the hybrid basis's, rounded to 4 digits; the
/// hybrid basis's frequencies, masses and damping are Table 1's.
#[test]
fn paper_phi_drive_comes_from_the_hybrid_basis() {
    let paper = study::load_str(DELAUNE2000, "delaune2000.yaml").unwrap();
    let hybrid = load("studies/rig_hybrid.yaml");
    let a = build_basis(&paper.study).unwrap();
    let b = build_basis(&hybrid.study).unwrap();
    for (i, (p, h)) in a.modes.iter().zip(&b.modes).enumerate() {
        assert!(
            (p.phi_drive - h.phi_drive).abs() <= 5e-4 * h.phi_drive.abs(),
            "mode {}: {} vs {}",
            i + 1,
            p.phi_drive,
            h.phi_drive
        );
        assert_eq!((p.f_hz, p.m_kg, p.xi), (h.f_hz, h.m_kg, h.xi));
        assert_eq!(h.phi_contact, 1.0);
    }
}

/// The beam reading of the rig gives the order of Table 1 (MODEL.md §3: near 8, 97, 198,
/// 540, 1100, 1880 Hz), and its shapes are those the hybrid basis uses.
#[test]
fn beam_reading_of_the_rig() {
    let beam = load("studies/rig_beam.yaml");
    let hybrid = load("studies/rig_hybrid.yaml");
    let a = build_basis(&beam.study).unwrap();
    let b = build_basis(&hybrid.study).unwrap();
    let near = [8.0, 97.0, 198.0, 540.0, 1100.0, 1880.0];
    for ((m, h), f) in a.modes.iter().zip(&b.modes).zip(near) {
        assert!(
            (m.f_hz - f).abs() < 0.05 * f,
            "{} Hz vs near {f} Hz",
            m.f_hz
        );
        assert!((m.phi_drive - h.phi_drive).abs() < 1e-12);
    }
}

/// Every shipped study validates.
#[test]
fn shipped_studies_validate() {
    for f in [
        "studies/delaune2000.yaml",
        "studies/rig_beam.yaml",
        "studies/rig_hybrid.yaml",
    ] {
        let s = load(f);
        let cases = s.validate().unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(!cases.is_empty());
        for c in cases {
            assert!(c.dt <= c.dt_limit, "{f} {}", c.name);
        }
    }
}
