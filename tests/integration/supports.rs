//! Support shapes and several supports (issue 31), as a user meets them: each bad input
//! refused by `check` with exit 2, its key path, file:line:col and what was wrong; the
//! short names x, y, g the wear specimen's; a support's values by path
//! (`supports.guide.gap`); `modes --json`'s `phi_at`.

use crate::support::{Scratch, bad_input, fixture, ok, study as shipped};
use wearwork::study;

/// One defect: the text replaced (`from` → `to`) in a base study, the key path its error
/// names, the text on the line it must point at, and a fragment of its message.
struct Defect {
    what: &'static str,
    from: &'static str,
    to: &'static str,
    key: &'static str,
    line_of: &'static str,
    message: &'static str,
}

const fn d(
    what: &'static str,
    from: &'static str,
    to: &'static str,
    key: &'static str,
    line_of: &'static str,
    message: &'static str,
) -> Defect {
    Defect {
        what,
        from,
        to,
        key,
        line_of,
        message,
    }
}

/// Defects of `tests/fixtures/two_supports.yaml` (a tabulated basis: a ring guide and a
/// trefoil wear specimen).
const TABULATED: &[Defect] = &[
    d(
        "a shape's key missing",
        "    angle_deg: 90.0\n",
        "",
        "`supports[1].shape`",
        "shape: lands",
        "a `lands` support needs `angle_deg`",
    ),
    d(
        "the number of lands missing",
        "    lands: 3\n",
        "",
        "`supports[1].shape`",
        "shape: lands",
        "a `lands` support needs `lands`",
    ),
    d(
        "N < 3",
        "lands: 3",
        "lands: 2",
        "`supports[1].lands`",
        "lands: 2",
        "2 lands: a broached hole has at least 3",
    ),
    d(
        "a key foreign to the shape (lands on flat bars)",
        "shape: lands",
        "shape: flat_bars",
        "`supports[1].lands`",
        "lands: 3",
        "`lands` is not a key of a `flat_bars` support",
    ),
    d(
        "a key foreign to the shape (an angle on a ring)",
        "    gap: 2.0e-3\n",
        "    gap: 2.0e-3\n    angle_deg: 10.0\n",
        "`supports[0].angle_deg`",
        "angle_deg: 10.0",
        "`angle_deg` is not a key of a ring",
    ),
    d(
        "both support: and supports:",
        "friction:\n",
        "support: {kc: 2.4e6, gap: 1.0e-3}\nfriction:\n",
        "`supports`",
        "  - name: guide",
        "both `support:` and `supports:` are given",
    ),
    d(
        "two supports with one name",
        "name: specimen",
        "name: guide",
        "`supports[1].name`",
        "    gap: 2.0e-3\n  - name: guide",
        "two supports are named `guide`",
    ),
    d(
        "two wear specimens",
        "  - name: guide\n",
        "  - name: guide\n    wear_specimen: true\n",
        "`supports[1].wear_specimen`",
        "  - name: specimen\n    wear_specimen: true",
        "two wear specimens: `guide` and `specimen`",
    ),
    d(
        "no wear specimen",
        "  - name: guide\n    kc: 2.4e6\n    gap: 2.0e-3\n  - name: specimen\n    wear_specimen: true",
        "  - name: guide\n    wear_specimen: false\n    kc: 2.4e6\n    gap: 2.0e-3\n  - name: specimen\n    wear_specimen: false",
        "`supports[0].wear_specimen`",
        "  - name: guide\n    wear_specimen: false",
        "no wear specimen",
    ),
    d(
        "`at` on a tabulated basis",
        "    gap: 2.0e-3\n",
        "    gap: 2.0e-3\n    at: 0.2\n",
        "`supports[0].at`",
        "at: 0.2",
        "a tabulated basis gives each mode's shape at each support",
    ),
    d(
        "a tabulated mode without a support's shape value",
        ", phi_at: {guide: -0.9}",
        "",
        "`rig.basis.tabulated.modes[1]",
        "f_hz: 96.0",
        "mode 2 has no shape value for support `guide`",
    ),
    d(
        "a shape value for a support that is not one",
        "phi_at: {guide: 0.4}",
        "phi_at: {guide: 0.4, guard: 0.1}",
        "`rig.basis.tabulated.modes[0].phi_at.guard`",
        "guard: 0.1",
        "`guard` is not a support of `supports:`",
    ),
    d(
        "the wear specimen's shape value not its phi_contact",
        "phi_at: {guide: 0.4}",
        "phi_at: {guide: 0.4, specimen: 0.5}",
        "`rig.basis.tabulated.modes[0].phi_at.specimen`",
        "specimen: 0.5",
        "is not the mode's phi_contact 1",
    ),
    d(
        "an empty list",
        "supports:\n  - name: guide\n    kc: 2.4e6\n    gap: 2.0e-3\n  - name: specimen\n    wear_specimen: true\n    shape: lands\n    lands: 3\n    angle_deg: 90.0\n    kc: 2.4e6\n    gap: 0.925e-3\n",
        "supports: []\n",
        "`supports`",
        "supports: []",
        "no support: `support:` or `supports:` is required",
    ),
    d(
        "more than 4 supports",
        "  - name: specimen\n",
        "  - {name: a, kc: 1.0e6, gap: 3.0e-3}\n  - {name: b, kc: 1.0e6, gap: 3.0e-3}\n  - {name: c, kc: 1.0e6, gap: 3.0e-3}\n  - name: specimen\n",
        "`supports`",
        "  - name: guide",
        "5 supports: the simulation holds at most 4",
    ),
    d(
        "a name that cannot stand in a path",
        "name: guide",
        "name: guide.1",
        "`supports[0].name`",
        "name: guide.1",
        "`guide.1` cannot name a support",
    ),
];

/// Defects of `studies/two_supports.yaml` (a beam basis: a guide at 0.2 m and the wear
/// specimen at the beam's contact_at, 0.404 m).
const BEAM: &[Defect] = &[
    d(
        "`at` outside the beam",
        "at: 0.200",
        "at: 0.700",
        "`supports[0].at`",
        "at: 0.700",
        "support `guide` at 0.7 m is outside the beam",
    ),
    d(
        "two supports at one point",
        "at: 0.200",
        "at: 0.404",
        "`supports[1].at`",
        "    wear_specimen: true\n    at: 0.404",
        "supports `guide` and `specimen` stand at one point",
    ),
    d(
        "the wear specimen's `at` contradicting the beam's contact_at",
        "    wear_specimen: true\n    at: 0.404",
        "    wear_specimen: true\n    at: 0.41",
        "`supports[1].at`",
        "at: 0.41",
        "the wear specimen `specimen` is at 0.41 m, but the beam's contact_at is 0.404 m",
    ),
    d(
        "a support besides the wear specimen without `at`",
        "    at: 0.200\n",
        "",
        "`supports[0]`",
        "  - name: guide",
        "support `guide` needs `at`",
    ),
];

/// The 1-based line of the last line of `marker`'s first occurrence in `text`.
fn line_of(text: &str, marker: &str) -> usize {
    let at = text
        .find(marker)
        .unwrap_or_else(|| panic!("`{marker}` not in the study"));
    text[..at].matches('\n').count() + marker.matches('\n').count() + 1
}

fn refused(base: &str, defects: &[Defect], t: &Scratch) {
    let text = std::fs::read_to_string(base).unwrap();
    for (i, d) in defects.iter().enumerate() {
        assert!(
            text.contains(d.from),
            "{}: `{}` not in {base}",
            d.what,
            d.from
        );
        let bad = text.replacen(d.from, d.to, 1);
        let file = t.at(&format!("defect{i}.yaml"));
        std::fs::write(&file, &bad).unwrap();
        let o = bad_input(&["check", &file]);
        let line = line_of(&bad, d.line_of);
        let at = format!("defect{i}.yaml:{line}:");
        let hit = o
            .stderr
            .lines()
            .find(|l| l.contains(d.message))
            .unwrap_or_else(|| panic!("{}: no `{}` in\n{}", d.what, d.message, o.stderr));
        assert!(
            hit.contains(&at) && hit.contains(d.key),
            "{}: expected {at} and {} in `{hit}`",
            d.what,
            d.key
        );
    }
}

#[test]
fn bad_supports_of_a_tabulated_basis_are_refused_at_their_line() {
    let t = Scratch::new("supports_tabulated");
    refused(&fixture("two_supports.yaml"), TABULATED, &t);
}

#[test]
fn bad_supports_of_a_beam_basis_are_refused_at_their_line() {
    let t = Scratch::new("supports_beam");
    refused(&shipped("two_supports.yaml"), BEAM, &t);
}

/// A one-support study's shape keys, checked as a list's are.
#[test]
fn a_one_support_shape_without_its_angle_is_refused() {
    let t = Scratch::new("support_shape");
    let text = std::fs::read_to_string(fixture("small.yaml")).unwrap();
    let bad = text.replacen("  kc: 2.4e6\n", "  shape: flat_bars\n  kc: 2.4e6\n", 1);
    let file = t.at("bars.yaml");
    std::fs::write(&file, &bad).unwrap();
    let o = bad_input(&["check", &file]);
    let line = line_of(&bad, "shape: flat_bars");
    assert!(
        o.stderr.contains(&format!("bars.yaml:{line}:"))
            && o.stderr.contains("`support.shape`")
            && o.stderr.contains("a `flat_bars` support needs `angle_deg`"),
        "{}",
        o.describe()
    );
    let good = bad.replacen(
        "  shape: flat_bars\n",
        "  shape: flat_bars\n  angle_deg: 30\n",
        1,
    );
    std::fs::write(&file, &good).unwrap();
    ok(&["check", &file]);
}

fn loaded(path: &str) -> study::LoadedStudy {
    study::load_file(std::path::Path::new(path)).unwrap()
}

/// The short names x, y, g are the wear specimen's in a `supports:` study; a support's
/// own value by path (`supports.guide.gap`, also on the command line); the others in
/// `Params::others` with their shape values, the wear specimen's shape in radians.
#[test]
fn short_names_are_the_wear_specimens_and_paths_name_a_support() {
    let s = loaded(&fixture("two_supports.yaml"));
    let rc = s.case("c1", &[]).unwrap();
    let g = rc.vars.iter().position(|v| v.name == "g").unwrap();
    let mut values: Vec<f64> = rc.vars.iter().map(|v| v.dist.nominal()).collect();
    values[g] = 0.9e-3;
    let p = rc.params(&values).unwrap();
    assert_eq!(p.contact.gap, 0.9e-3);
    assert_eq!(
        p.contact.shape,
        wearwork::dynamics::params::Shape::Lands {
            n: 3,
            angle_rad: 90f64.to_radians()
        }
    );
    assert_eq!(p.others.len(), 1);
    assert_eq!(p.others[0].name, "guide");
    assert_eq!(p.others[0].contact.gap, 2.0e-3);
    assert_eq!(p.others[0].phi, vec![0.4, -0.9]);
    assert_eq!(rc.value("g"), Some(0.925e-3));
    // a support's value by path, on the command line
    let sets = [(
        "supports.guide.gap".to_string(),
        study::schema::Scalar::Number(1.5e-3),
    )];
    let rc = s.case("c1", &sets).unwrap();
    assert_eq!(rc.nominal_params().others[0].contact.gap, 1.5e-3);
    assert_eq!(rc.value("supports.guide.gap"), Some(1.5e-3));
    let sets = [(
        "supports.guard.gap".to_string(),
        study::schema::Scalar::Number(1.5e-3),
    )];
    let e = s.case("c1", &sets).unwrap_err().to_string();
    assert!(
        e.contains("no entry named `guard`") && e.contains("guide, specimen"),
        "{e}"
    );
}

/// A random variable by path draws the named support's value, sample by sample; the
/// beam study's guide gets its shape from the beam at its `at`.
#[test]
fn a_random_variable_by_path_sets_that_support() {
    let s = loaded(&shipped("two_supports.yaml"));
    let rc = s.case("guided", &[]).unwrap();
    let k = rc
        .vars
        .iter()
        .position(|v| v.path == "supports.guide.gap")
        .unwrap();
    let mut values: Vec<f64> = rc.vars.iter().map(|v| v.dist.nominal()).collect();
    values[k] = 1.33e-3;
    let p = rc.params(&values).unwrap();
    assert_eq!(p.others[0].contact.gap, 1.33e-3);
    assert_eq!(p.contact.gap, 0.925e-3);
    // the guide nearer the clamp moves less than the wear specimen in the first mode
    let phi1 = p.others[0].phi[0];
    assert!(phi1 > 0.0 && phi1 < 1.0, "{phi1}");
    assert!(p.basis.modes.iter().all(|m| m.phi_contact == 1.0));
}

/// `modes --json` gives each mode's shape at each support by name, the wear specimen's
/// its `phi_contact`; the table a column per support.
#[test]
fn modes_gives_the_shape_at_each_support() {
    let f = fixture("two_supports.yaml");
    let o = ok(&["modes", &f, "--json"]);
    let v: serde_json::Value = serde_json::from_str(&o.stdout).unwrap();
    assert_eq!(v[0]["phi_at"]["guide"], 0.4);
    assert_eq!(v[1]["phi_at"]["guide"], -0.9);
    assert_eq!(v[1]["phi_at"]["specimen"], v[1]["phi_contact"]);
    let o = ok(&["modes", &f]);
    assert!(
        o.stdout.contains("φ guide") && o.stdout.contains("φ specimen"),
        "{}",
        o.stdout
    );
    assert!(o.stdout.contains("-0.90000"), "{}", o.stdout);
    // a one-support study has no phi_at
    let o = ok(&["modes", &fixture("small.yaml"), "--json"]);
    assert!(!o.stdout.contains("phi_at"), "{}", o.stdout);
}

/// `init --support flat_bars|lands|two` writes, for every basis, a study that `check`
/// accepts without a warning, of that support (its shape, or a guide and the wear
/// specimen with the guide's shape values), that runs.
#[test]
fn init_writes_a_study_of_each_support() {
    let t = Scratch::new("init-supports");
    for basis in ["tabulated", "beam", "hybrid"] {
        for (support, shape) in [
            ("flat_bars", "flat_bars"),
            ("lands", "lands"),
            ("two", "ring"),
        ] {
            let file = t.at(&format!("{basis}-{support}.yaml"));
            ok(&[
                "init",
                "--basis",
                basis,
                "--support",
                support,
                "--out",
                &file,
            ]);
            let check = ok(&["check", &file]);
            assert_eq!(check.stderr, "", "{basis} {support}: {}", check.describe());
            let s = loaded(&file);
            let rc = s.case("setting1", &[]).unwrap();
            let p = rc.nominal_params();
            assert_eq!(p.contact.shape.key(), shape, "{basis} {support}");
            if support == "two" {
                assert_eq!(s.study.specimen_index(), Some(1));
                assert_eq!(p.others.len(), 1);
                assert_eq!(p.others[0].name, "guide");
                // the guide at 0.2 m moves less than the specimen at 0.404 m in mode 1
                let phi = p.others[0].phi[0];
                assert!((phi - 0.317).abs() < 1e-3, "{basis}: {phi}");
            } else {
                assert!(p.others.is_empty());
            }
            let out = t.at(&format!("run-{basis}-{support}"));
            ok(&[
                "run",
                &file,
                "--samples",
                "2",
                "--threads",
                "1",
                "--out",
                &out,
            ]);
        }
    }
}

/// Each shipped study of issue 31 runs from the repository at a few samples to a verdict
/// line (inconclusive below 30 samples), its samples.csv has a column set per support
/// for the two-support rig, and its report speaks of its own rig only.
#[test]
fn shipped_rig_studies_run_at_a_few_samples() {
    let t = Scratch::new("shipped-rigs");
    for (name, supports) in [
        ("avb_flat_bars", &[][..]),
        ("trefoil", &[][..]),
        ("two_supports", &["specimen", "guide"][..]),
        // issue 32: a random shaker drive on flat bars
        ("shaker_random", &[][..]),
    ] {
        let out = t.at(&format!("run-{name}"));
        let r = ok(&[
            "run",
            &format!("studies/{name}.yaml"),
            "--samples",
            "4",
            "--threads",
            "2",
            "--out",
            &out,
        ]);
        assert!(r.stdout.contains("verdict:"), "{name}: {}", r.describe());
        let csv = std::fs::read_dir(&out)
            .unwrap()
            .filter_map(|e| e.ok())
            .map(|e| e.path().join("samples.csv"))
            .find(|p| p.exists())
            .expect("a case's samples.csv");
        let header = std::fs::read_to_string(&csv).unwrap();
        let header = header.lines().next().unwrap();
        for s in supports {
            for col in [
                "wbar_mw_",
                "contact_fraction_",
                "impacts_per_cycle_",
                "regime_",
            ] {
                assert!(header.contains(&format!("{col}{s}")), "{name}: {header}");
            }
        }
        if supports.is_empty() {
            assert!(!header.contains("wbar_mw_"), "{name}: {header}");
        }
        let page = std::fs::read_to_string(format!("{out}/index.html")).unwrap();
        // the modal table has the shape at each support
        for s in supports.iter().skip(1) {
            assert!(
                page.contains(&format!("<th>φ {s}</th>")),
                "{name}: no φ {s} column"
            );
        }
        // (the method is cited once, in the header; the paper's cases are not there — the
        // study file shown in the report may cite the paper's tables as its sources)
        assert_eq!(page.matches("Delaune").count(), 1, "{name}");
        for foreign in ["case1", "case2", "Fig. 8", "Figure 8"] {
            assert!(
                !page.contains(foreign),
                "{name}'s report speaks of {foreign}"
            );
        }
    }
}
