//! The shipped studies: the paper's data are entered as published, and the hand-written
//! assumptions agree with where they come from.

use crate::support::ROOT;
use wearwork::sampling::Distribution;
use wearwork::study::schema::Basis;
use wearwork::study::{self, DELAUNE2000, build_basis};

fn load(path: &str) -> study::LoadedStudy {
    let full = format!("{ROOT}/{path}");
    study::load_file(std::path::Path::new(&full)).unwrap()
}

/// Table 1 (modal data in water) as published: the paper study's basis has the table's
/// frequencies, masses and damping, and its stiffnesses k = m (2π f)² agree with the
/// table's k within 1 %.
#[test]
fn paper_table_1() {
    let s = study::load_str(DELAUNE2000, "delaune2000.yaml").unwrap();
    let Basis::Hybrid(h) = &s.study.rig.basis else {
        panic!("the paper study uses Table 1 with beam shapes (hybrid basis)")
    };
    let table = [
        (11.1, 0.83, 4.04e3, 0.0037),
        (96.0, 0.45, 1.64e5, 0.0142),
        (239.0, 0.25, 5.64e5, 0.015),
        (500.0, 0.22, 2.16e6, 0.015),
        (1010.0, 0.17, 6.85e6, 0.015),
        (1780.0, 0.16, 2.00e7, 0.015),
    ];
    assert_eq!(h.measured.len(), 6);
    let basis = build_basis(&s.study).unwrap();
    for ((m, b), (f, mass, k, xi)) in h.measured.iter().zip(&basis.modes).zip(table) {
        assert_eq!((m.f_hz, m.m_kg, m.xi), (f, Some(mass), Some(xi)));
        assert_eq!((b.f_hz, b.m_kg, b.xi), (f, mass, xi));
        assert!(
            (b.k_n_per_m - k).abs() <= 0.01 * k,
            "{} vs {k}",
            b.k_n_per_m
        );
        // max |φ| = 1 along the tube: the support sees at most the largest displacement
        assert!(
            b.phi_contact > 0.0 && b.phi_contact <= 1.0 + 1e-12,
            "{}",
            b.phi_contact
        );
    }
    // the study's `reference:` holds Table 1 as printed (the report shows it beside the basis)
    let r = s
        .study
        .reference
        .as_ref()
        .expect("the paper study declares its reference");
    let t = r.modal_table.as_ref().expect("Table 1 in the reference");
    assert_eq!(t.name, "Table 1");
    let printed: Vec<(f64, f64, f64, f64)> = t
        .modes
        .iter()
        .map(|m| (m.f_hz, m.m_kg, m.k_n_per_m.unwrap(), m.xi))
        .collect();
    assert_eq!(printed, table);
    assert_eq!(r.variables_table.as_deref(), Some("Table 2"));
    // K_c: the joint calibration's point, 2.423e6 N/m, within the design's tolerance
    // (1e5 N/m, `calibration.joint`) of the paper's 2.4e6 "including ovalisation"
    assert!(
        (s.study.specimen().kc - 2.4e6).abs() <= 1e5,
        "{}",
        s.study.specimen().kc
    );
    assert_eq!(s.study.drive.eccentric().unwrap().alpha, 0.7);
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
        assert_eq!(
            (
                rc.study.drive.eccentric().unwrap().m1,
                rc.study.drive.eccentric().unwrap().m2
            ),
            (m1, m2),
            "{name}"
        );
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

/// The paper study's rig is the beam of studies/rig_hybrid.yaml (same geometry, bodies and
/// measured modes) with the values `modes --fit` fitted to Table 1 under max |φ| = 1 and
/// the calibrated support position: with those values and that normalisation the two bases
/// are identical.
#[test]
fn paper_rig_is_the_fitted_hybrid_reading() {
    let paper = study::load_str(DELAUNE2000, "delaune2000.yaml").unwrap();
    let hybrid = load("studies/rig_hybrid.yaml");
    let (Basis::Hybrid(p), Basis::Hybrid(h)) = (&paper.study.rig.basis, &hybrid.study.rig.basis)
    else {
        panic!("both are hybrid bases")
    };
    assert_eq!(hybrid.study.rig.normalisation.as_str(), "contact");
    assert_eq!(paper.study.rig.normalisation.as_str(), "max_abs");
    let mut fitted = h.clone();
    fitted.model.contact_at = p.model.contact_at;
    fitted.model.root_k_rot = p.model.root_k_rot;
    fitted.model.segments[0].added_mass_per_length = p.model.segments[0].added_mass_per_length;
    fitted.model.bodies[0].mass = p.model.bodies[0].mass;
    fitted.model.bodies[0].inertia = p.model.bodies[0].inertia;
    fitted.model.bodies[0].k_rot = p.model.bodies[0].k_rot;
    // the paper study's `fit:` block is a diagnostic (`modes --fit`), not part of the basis
    assert!(p.fit.is_some() && h.fit.is_none());
    fitted.fit = p.fit.clone();
    assert_eq!(format!("{p:?}"), format!("{fitted:?}"));
    let mut same = hybrid.study.clone();
    same.rig.basis = Basis::Hybrid(fitted);
    same.rig.normalisation = paper.study.rig.normalisation;
    let a = build_basis(&paper.study).unwrap();
    let b = build_basis(&same).unwrap();
    for (x, y) in a.modes.iter().zip(&b.modes) {
        assert_eq!((x.phi_drive, x.phi_contact), (y.phi_drive, y.phi_contact));
        assert_eq!((x.f_hz, x.m_kg, x.xi), (y.f_hz, y.m_kg, y.xi));
    }
}

/// The beam reading of the rig gives the order of Table 1 (docs/MODEL.md §6: near 8, 97, 198,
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
        "studies/sweep_beta_f.yaml",
        "studies/avb_flat_bars.yaml",
        "studies/trefoil.yaml",
        "studies/two_supports.yaml",
        "studies/shaker_random.yaml",
    ] {
        let s = load(f);
        let cases = s
            .validate(&study::Overrides::none())
            .unwrap_or_else(|e| panic!("{f}: {e}"))
            .summaries();
        assert!(!cases.is_empty());
        for c in cases {
            assert!(c.dt <= c.dt_limit, "{f} {}", c.name);
        }
    }
}

/// The sweep study around the paper's settings uses the paper study's rig, support,
/// friction, drive, time step and regimes, and its cases' ranges (a copy kept in step).
#[test]
fn sweep_study_is_the_paper_rig() {
    let paper = study::load_str(DELAUNE2000, "delaune2000.yaml").unwrap();
    let sweep = load("studies/sweep_beta_f.yaml");
    let (p, s) = (&paper.study, &sweep.study);
    // the paper study's `fit:` block is a diagnostic (`modes --fit`), not part of the rig
    let mut rig = p.rig.clone();
    if let Basis::Hybrid(h) = &mut rig.basis {
        h.fit = None;
    }
    for (what, a, b) in [
        (
            "rig",
            serde_json::to_string(&rig).unwrap(),
            serde_json::to_string(&s.rig).unwrap(),
        ),
        (
            "support",
            serde_json::to_string(&p.support).unwrap(),
            serde_json::to_string(&s.support).unwrap(),
        ),
        (
            "friction",
            serde_json::to_string(&p.friction).unwrap(),
            serde_json::to_string(&s.friction).unwrap(),
        ),
        (
            "drive",
            serde_json::to_string(&p.drive).unwrap(),
            serde_json::to_string(&s.drive).unwrap(),
        ),
        (
            "time",
            serde_json::to_string(&p.time).unwrap(),
            serde_json::to_string(&s.time).unwrap(),
        ),
        (
            "regimes",
            serde_json::to_string(&p.regimes).unwrap(),
            serde_json::to_string(&s.regimes).unwrap(),
        ),
    ] {
        assert_eq!(a, b, "{what} differs from the paper study");
    }
    for name in ["case1", "case2"] {
        let a = paper.study.cases.iter().find(|c| c.name == name).unwrap();
        let b = sweep.study.cases.iter().find(|c| c.name == name).unwrap();
        assert_eq!(
            format!("{:?}", a.random),
            format!("{:?}", b.random),
            "{name}"
        );
    }
    assert_eq!(sweep.study.sweeps[0].points().len(), 12);
}

/// The support shapes and the list of supports (issue 31) leave every existing study's
/// kernel parameters as they were: the paper study's, the beam and hybrid studies' and
/// the small fixture's Params (nominal, and at two points of each case's design) are
/// byte for byte those of main before issue 31 (`tests/fixtures/params_before_issue31.json`,
/// written by this test at commit 41c5f43 with `WEARWORK_WRITE_PARAMS_FIXTURE=1`): the
/// new fields at their defaults (a ring, no other support).
#[test]
fn existing_studies_resolve_to_the_same_params() {
    let mut all = Vec::new();
    for f in [
        "studies/delaune2000.yaml",
        "studies/rig_beam.yaml",
        "studies/rig_hybrid.yaml",
        "tests/fixtures/small.yaml",
    ] {
        let s = load(f);
        for case in &s.study.cases {
            let rc = s.case(&case.name, &[]).unwrap();
            all.push(serde_json::to_value(rc.nominal_params()).unwrap());
            for u in [0.1, 0.7] {
                let values: Vec<f64> = rc.vars.iter().map(|v| v.dist.quantile(u)).collect();
                all.push(serde_json::to_value(rc.params(&values).unwrap()).unwrap());
            }
        }
    }
    let text = serde_json::to_string_pretty(&all).unwrap();
    let path = format!("{ROOT}/tests/fixtures/params_before_issue31.json");
    if std::env::var_os("WEARWORK_WRITE_PARAMS_FIXTURE").is_some() {
        std::fs::write(&path, &text).unwrap();
    }
    let before = std::fs::read_to_string(&path).unwrap();
    assert!(text == before, "the resolved Params changed");
    for p in &all {
        assert_eq!(p["contact"]["shape"], serde_json::json!("ring"));
        assert_eq!(p["others"], serde_json::json!([]));
    }
}
