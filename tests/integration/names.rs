//! A case's own short names (`cases[].names: {gg: supports.guide.gap}`, issue 31 point
//! 2), as a user meets them: the same parameters and samples as the path, the outputs
//! named by the short name, `--set` by it, and each bad declaration refused by `check`
//! at its line and column with exit code 2.

use crate::support::{Scratch, bad_input, ok, study as shipped};
use wearwork::study::{self, Overrides, schema::Scalar};

/// The shipped two-support study (its case names the guide's gap `gg`).
fn two() -> String {
    std::fs::read_to_string(shipped("two_supports.yaml")).unwrap()
}

/// The declared `names:` block of the shipped study's case, and its random line of `gg`.
const NAMES: &str =
    "    names:\n      gg: supports.guide.gap      # the guide's gap (g is the specimen's)\n";
const GG: &str = "      gg:   {uniform: {min: 0.25e-3, max: 0.32e-3}}";

/// The shipped study with the guide's gap drawn by its path `path` instead of `gg`.
fn by_path(path: &str) -> String {
    let t = two();
    assert!(
        t.contains(NAMES) && t.contains(GG),
        "the shipped study changed"
    );
    t.replace(NAMES, "").replace(
        GG,
        &format!("      {path}: {{uniform: {{min: 0.25e-3, max: 0.32e-3}}}}"),
    )
}

fn loaded(text: &str) -> study::LoadedStudy {
    study::load_str(text, "two_supports.yaml").unwrap()
}

/// A short name is its path: the same variable (its path, its place), the same Params at
/// every sample's values, the same nominal case, and `--set gg=…` the same as `--set
/// supports.guide.gap=…` (and as the index form).
#[test]
fn a_short_name_resolves_to_the_same_params_as_its_path() {
    let named = loaded(&two());
    for path in ["supports.guide.gap", "supports[0].gap"] {
        let plain = loaded(&by_path(path));
        let a = named.case("guided", &[]).unwrap();
        let b = plain.case("guided", &[]).unwrap();
        let names: Vec<&str> = a.vars.iter().map(|v| v.name.as_str()).collect();
        assert_eq!(names, ["f", "beta", "mu", "g", "gg"]);
        assert_eq!(a.vars[4].path, "supports.guide.gap");
        assert_eq!(a.vars[4].dist, b.vars[4].dist);
        for u in [0.0, 0.37, 0.999] {
            let values: Vec<f64> = a.vars.iter().map(|v| v.dist.quantile(u)).collect();
            let pa = a.params(&values).unwrap();
            assert_eq!(pa, b.params(&values).unwrap(), "{path} at u = {u}");
            assert_eq!(pa.others[0].contact.gap, values[4]);
        }
        assert_eq!(a.nominal_params(), b.nominal_params());
        assert_eq!(a.value("gg"), b.value(path));
    }
    let at = |name: &str| {
        let sets = [(name.to_string(), Scalar::Number(0.3e-3))];
        let rc = named.case("guided", &sets).unwrap();
        assert_eq!(
            rc.vars[4].dist,
            wearwork::sampling::Distribution::Fixed(0.3e-3)
        );
        rc.nominal_params()
    };
    assert_eq!(at("gg"), at("supports.guide.gap"));
    assert_eq!(at("gg"), at("supports[0].gap"));
    assert_eq!(at("gg").others[0].contact.gap, 0.3e-3);
    // the whole study validated with `--set gg=…`: every case fixed, the study as run
    // writes it `fixed` in its place
    let v = named
        .validate(&Overrides::parse(&["gg=0.3e-3".to_string()]).unwrap())
        .unwrap();
    let run = v.as_run().unwrap();
    assert!(
        run.text.contains("gg:") && run.text.contains("fixed: 0.0003"),
        "{}",
        run.text
    );
}

/// The samples drawn under the short name are the path's, byte for byte; only the
/// column's name differs (`gg_mm` for `supports.guide.gap_mm`); the report's table of
/// random variables says what `gg` stands for, the case's columns.json gives its unit
/// and path, and a resumed folder reads its columns back.
#[test]
fn the_csv_column_is_named_by_the_short_name() {
    let t = Scratch::new("short-names");
    let run = |text: &str, name: &str| {
        let file = t.at(&format!("{name}.yaml"));
        std::fs::write(&file, text).unwrap();
        let out = t.at(name);
        let args = [
            "run",
            &file,
            "--samples",
            "3",
            "--threads",
            "2",
            "--out",
            &out,
        ];
        ok(&args);
        // resumed: the saved columns read back, nothing computed again
        let again = [&args[..], &["--resume"]].concat();
        let r = ok(&again);
        assert!(
            r.stdout.contains("0 samples computed") || r.stderr.contains("0 samples computed"),
            "{}",
            r.describe()
        );
        out
    };
    let named = run(&two(), "named");
    let plain = run(&by_path("supports.guide.gap"), "plain");
    let csv = |d: &str| std::fs::read_to_string(format!("{d}/guided/samples.csv")).unwrap();
    let (a, b) = (csv(&named), csv(&plain));
    let (ha, ra) = a.split_once('\n').unwrap();
    let (hb, rb) = b.split_once('\n').unwrap();
    assert_eq!(ra, rb, "the drawn values differ");
    assert!(ha.starts_with("index,f_hz,beta_deg,mu,g_mm,gg_mm,"), "{ha}");
    assert_eq!(ha.replace(",gg_mm,", ",supports.guide.gap_mm,"), hb);
    let page = std::fs::read_to_string(format!("{named}/index.html")).unwrap();
    assert!(page.contains("gg = supports.guide.gap"), "no legend of gg");
    assert!(
        page.contains("versus gg (mm)"),
        "the scatter is not labelled gg"
    );
    assert!(!page.contains("supports.guide.gap (mm)"));
    let cols: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(format!("{named}/guided/columns.json")).unwrap(),
    )
    .unwrap();
    let gg = cols["samples.csv"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == "gg_mm")
        .expect("a gg_mm column");
    assert_eq!(gg["unit"], "mm");
    assert!(
        gg["meaning"]
            .as_str()
            .unwrap()
            .contains("supports.guide.gap")
    );
}

/// `--set gg=…` when two cases declare `gg` for different values: refused, naming both;
/// when one case declares it, it is the path in every case.
#[test]
fn an_ambiguous_short_name_on_the_command_line_is_refused() {
    let t = Scratch::new("short-names-set");
    let second = "  - name: other\n    names: {gg: supports.specimen.gap}\n    random:\n      gg: {uniform: {min: 0.85e-3, max: 1.0e-3}}\n";
    let file = t.at("two.yaml");
    std::fs::write(&file, format!("{}\n{second}", two().trim_end())).unwrap();
    let o = ok(&["check", &file]);
    // check's line of each case says what its short name stands for
    for (case, path) in [
        ("guided", "supports.guide.gap"),
        ("other", "supports.specimen.gap"),
    ] {
        let line = o
            .stdout
            .lines()
            .find(|l| l.trim_start().starts_with(&format!("{case}:")));
        assert!(
            line.is_some_and(|l| l.ends_with(&format!(" gg = {path}"))),
            "{case}: {}",
            o.describe()
        );
    }
    let o = bad_input(&["check", &file, "--set", "gg=0.3e-3"]);
    assert!(
        o.stderr.contains("--set gg=0.0003")
            && o.stderr.contains("`supports.guide.gap` in case `guided`")
            && o.stderr.contains("`supports.specimen.gap` in case `other`"),
        "{}",
        o.describe()
    );
    // the same value under two spellings is not ambiguous
    let same = "  - name: other\n    names: {gg: 'supports[0].gap'}\n";
    std::fs::write(&file, format!("{}\n{same}", two().trim_end())).unwrap();
    let o = ok(&["check", &file, "--set", "gg=0.3e-3"]);
    assert!(o.stderr.contains("short_name_not_used"), "{}", o.describe());
}

/// One bad declaration: the text replaced in the shipped study, the key path and a
/// fragment of the message of its error, and the text on the line it must point at.
struct Defect {
    from: &'static str,
    to: &'static str,
    key: &'static str,
    message: &'static str,
    line_of: &'static str,
}

const DEFECTS: &[Defect] = &[
    Defect {
        from: "      gg: supports.guide.gap",
        to: "      g: supports.guide.gap",
        key: "`cases[0].names.g`",
        message: "`g` is a built-in short name",
        line_of: "      g: supports.guide.gap",
    },
    Defect {
        from: "      gg: supports.guide.gap",
        to: "      gg: supports.guide.gap\n      g2: supports[0].gap",
        key: "`cases[0].names.g2`",
        message: "is already named `gg` in this case",
        line_of: "      g2: supports[0].gap",
    },
    Defect {
        from: "      gg: supports.guide.gap",
        to: "      gg: supports.guide.gap\n      g-2: supports.guide.kc",
        key: "`cases[0].names.g-2`",
        message: "`g-2` is not a short name",
        line_of: "      g-2:",
    },
    Defect {
        from: "      gg: supports.guide.gap",
        to: "      gg: supports.guid.gap",
        key: "`cases[0].names.gg`",
        message: "`gg` stands for `supports.guid.gap`",
        line_of: "      gg: supports.guid.gap",
    },
    Defect {
        from: "      gg: supports.guide.gap",
        to: "      gg: supports.guide.gap\n      gs: supports.guide.shape",
        key: "`cases[0].names.gs`",
        message: "`gs` stands for `supports.guide.shape`",
        line_of: "      gs:",
    },
    Defect {
        from: GG,
        to: "      gg:   {uniform: {min: 0.25e-3, max: 0.32e-3}}\n      supports.guide.gap: {uniform: {min: 0.25e-3, max: 0.32e-3}}",
        key: "`cases[0].random.supports.guide.gap`",
        message: "`supports.guide.gap` is already drawn by random variable `gg`",
        line_of: "      supports.guide.gap: {uniform",
    },
    Defect {
        from: GG,
        to: "      gg:   {uniform: {min: 0.25e-3, max: 0.32e-3}}\n      supports[0].gap: {uniform: {min: 0.25e-3, max: 0.32e-3}}",
        key: "`cases[0].random.supports[0].gap`",
        message: "already drawn by random variable `gg`",
        line_of: "      supports[0].gap: {uniform",
    },
    Defect {
        from: "    random:\n      f: ",
        to: "    set:\n      gg: 0.3e-3\n    random:\n      f: ",
        key: "`cases[0].set.gg`",
        message: "is set here and also drawn by random variable `gg`",
        line_of: "      gg: 0.3e-3",
    },
];

/// The 1-based line of the last line of `marker`'s first occurrence in `text`.
fn line_of(text: &str, marker: &str) -> usize {
    let at = text
        .find(marker)
        .unwrap_or_else(|| panic!("`{marker}` not in the study"));
    text[..at].matches('\n').count() + marker.matches('\n').count() + 1
}

#[test]
fn bad_short_names_are_refused_at_their_line() {
    let t = Scratch::new("short-names-bad");
    let text = two();
    for (i, d) in DEFECTS.iter().enumerate() {
        assert!(text.contains(d.from), "`{}` not in the study", d.from);
        let bad = text.replacen(d.from, d.to, 1);
        let file = t.at(&format!("defect{i}.yaml"));
        std::fs::write(&file, &bad).unwrap();
        let o = bad_input(&["check", &file]);
        let at = format!("defect{i}.yaml:{}:", line_of(&bad, d.line_of));
        let hit = o
            .stderr
            .lines()
            .find(|l| l.contains(d.message))
            .unwrap_or_else(|| panic!("no `{}` in\n{}", d.message, o.stderr));
        assert!(
            hit.contains(&at) && hit.contains(d.key),
            "expected {at} and {} in `{hit}`",
            d.key
        );
    }
    // declared and never used: a located warning, not an error
    let unused = text.replacen(
        "      gg: supports.guide.gap",
        "      gg: supports.guide.gap\n      kk: supports.guide.kc",
        1,
    );
    let file = t.at("unused.yaml");
    std::fs::write(&file, &unused).unwrap();
    let o = ok(&["check", &file]);
    let line = line_of(&unused, "      kk:");
    assert!(
        o.stderr.contains(&format!("unused.yaml:{line}:"))
            && o.stderr.contains("`cases[0].names.kk`")
            && o.stderr.contains("short_name_not_used"),
        "{}",
        o.describe()
    );
}

/// A sweep's axis by the case's short name: its range moved around each point (the
/// variable kept, not set beside it), the axis in the sweep's table in mm.
#[test]
fn a_sweep_axis_may_be_a_short_name() {
    let text = format!(
        "{}\nsweeps:\n  - name: guide_map\n    case: guided\n    samples: 2\n    grid:\n      gg: [0.3e-3, 0.4e-3]\n",
        two().trim_end()
    );
    let l = loaded(&text);
    let v = l.validate(&Overrides::none()).unwrap();
    let p = v.resolved("guide_map-1").unwrap();
    let gg = p.vars.iter().find(|v| v.name == "gg").unwrap();
    assert_eq!(gg.path, "supports.guide.gap");
    assert!((gg.dist.nominal() - 0.4e-3).abs() < 1e-15, "{:?}", gg.dist);
    // fixing the axis from the command line is refused, by its short name or its path
    for k in ["gg", "supports[0].gap"] {
        let e = l
            .validate(&Overrides::parse(&[format!("{k}=0.3e-3")]).unwrap())
            .unwrap_err()
            .to_string();
        assert!(e.contains("is an axis of sweep `guide_map`"), "{k}: {e}");
    }
}

/// A short name for a harmonic drive's value, and the frequency drawn by its form's path
/// beside `f`: one value under two names is refused at its line (the drive's two
/// spellings, `drive.harmonic.f_hz` and `drive.f_hz`, are one path), a short name of a
/// drive value is the value (`--set ax=4.5` fixes it, check previews the force).
#[test]
fn a_drive_value_has_one_path_under_every_name() {
    let t = Scratch::new("short-names-drive");
    let base = t.at("h.yaml");
    ok(&[
        "init", "--drive", "harmonic", "--basis", "beam", "--out", &base,
    ]);
    let s = std::fs::read_to_string(&base).unwrap();
    assert!(s.contains("    random:\n"), "the template changed");
    let named = s.replacen(
        "    random:\n",
        "    names:\n      ax: drive.harmonic.fx.amplitude_n\n    random:\n      ax: {uniform: {min: 3.0, max: 5.0}}\n",
        1,
    );
    let a = t.at("a.yaml");
    std::fs::write(&a, &named).unwrap();
    let o = ok(&["check", &a, "--set", "ax=4.5"]);
    assert!(
        o.stdout.contains("ax = drive.harmonic.fx.amplitude_n") && o.stdout.contains("F_x 4.5 N"),
        "{}",
        o.describe()
    );
    let twice = s.replacen(
        "    random:\n",
        "    random:\n      drive.harmonic.f_hz: {uniform: {min: 11.0, max: 11.5}}\n",
        1,
    );
    let b = t.at("b.yaml");
    std::fs::write(&b, &twice).unwrap();
    let o = bad_input(&["check", &b]);
    assert!(
        o.stderr.contains(
            "`f` sets `drive.f_hz`, already set by random variable `drive.harmonic.f_hz`"
        ),
        "{}",
        o.describe()
    );
}
