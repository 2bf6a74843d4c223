//! The report's study tables and per-case statistics: every value as run, in the run
//! folder's units (docs/RUN-FOLDER.md, "Units"); a case without a successful sample
//! shows one sentence instead of statistics; a pdf's peaks are peaks, not modes; a sweep
//! map rings only the cases inside its grid.

use crate::support::{Scratch, StudyVariant, figure_with, fixture_path, read, svg_texts, wearwork};

/// Runs `study` (written into `t` as `name`) with `args`; the page (minijinja writes `/`
/// as `&#x2f;`, decoded here) and the process's success.
fn run_study(t: &Scratch, name: &str, study: &StudyVariant, args: &[&str]) -> (String, bool) {
    let file = t.join(name);
    study.write_to(&file);
    let out = t.join("out");
    let mut all = vec![
        "run",
        file.to_str().unwrap(),
        "--threads",
        "2",
        "--out",
        out.to_str().unwrap(),
    ];
    all.extend_from_slice(args);
    let o = wearwork(&all);
    assert!(!o.stderr.contains("panicked"), "{}", o.stderr);
    let html = read(out.join("index.html")).replace("&#x2f;", "/");
    (html, o.status.success())
}

/// The cells of the table row whose first cell is `name` (tags removed).
fn row(html: &str, name: &str) -> Vec<String> {
    let at = html
        .find(&format!("<td class=\"l\">{name}</td>"))
        .unwrap_or_else(|| panic!("no row {name}"));
    let start = html[..at].rfind("<tr>").unwrap();
    let end = at + html[at..].find("</tr>").unwrap();
    html[start..end]
        .split("<td")
        .skip(1)
        .map(|c| {
            let c = &c[c.find('>').unwrap() + 1..];
            c.trim_end_matches("</td>").to_string()
        })
        .collect()
}

/// Two cases: `set_gap` sets the gap and β with its `set:` and draws f; `draws` draws
/// K_c, r, g and x. The fixed-parameter table lists the gap, β and the offsets as run
/// (each case's value where they differ) and says "random" where a case draws the value
/// instead of showing its nominal; the random-variable table gives every value in the
/// folder's units (mm for lengths, N/m for K_c), unit column filled.
#[test]
fn tables_show_every_value_as_run_in_the_folders_units() {
    let t = Scratch::new("tables-as-run");
    let study = StudyVariant::small().cases(
        "  - name: set_gap
    set:
      support.gap: 0.6e-3
      drive.beta_deg: 30.0
    random:
      f: {uniform: {min: 15.65, max: 16.15}}
  - name: draws
    random:
      support.kc: {uniform: {min: 2.0e6, max: 3.0e6}}
      drive.r: {uniform: {min: 0.024, max: 0.026}}
      g: {uniform: {min: 5.5e-4, max: 6.5e-4}}
      x: {uniform: {min: 0.0, max: 0.1e-3}}
",
    );
    let (html, ok) = run_study(
        &t,
        "two.yaml",
        &study,
        &[
            "--samples",
            "4",
            "--set",
            "time.t_end=1.0",
            "--set",
            "time.t_avg=0.5",
        ],
    );
    assert!(ok);
    let random = "random (see Random variables)";
    let fixed = |name: &str| row(&html, name)[2].clone();
    // set: in one case, the study's in the other; drawn: "random", not the nominal
    assert_eq!(
        fixed("diametral gap g"),
        format!("set_gap: 0.6 mm; draws: {random}")
    );
    assert_eq!(fixed("generator angle β"), "set_gap: 30°; draws: 45°");
    assert_eq!(
        fixed("impact stiffness K_c"),
        format!("set_gap: 2.400e6 N/m; draws: {random}")
    );
    assert_eq!(
        fixed("gyration radius r"),
        format!("set_gap: 20 mm; draws: {random}")
    );
    assert_eq!(
        fixed("support offset x"),
        format!("set_gap: 0 mm; draws: {random}")
    );
    assert_eq!(fixed("support offset y"), "0 mm");
    assert_eq!(
        fixed("drive frequency f"),
        format!("set_gap: {random}; draws: 15.9 Hz")
    );
    for (name, value) in [
        ("friction coefficient μ", "0.2"),
        ("eccentric mass m1", "0.008 kg"),
        ("eccentric mass m2", "0.016 kg"),
    ] {
        assert_eq!(fixed(name), value, "{name}");
    }
    // the random variables in the folder's units: (variable, unit, set_gap, draws)
    for (name, unit, a, b) in [
        ("f", "Hz", "uniform [15.65, 16.15]", "15.9 (fixed)"),
        ("g", "mm", "0.6 (fixed)", "uniform [0.55, 0.65]"),
        ("x", "mm", "0 (fixed)", "uniform [0, 0.1]"),
        ("drive.r", "mm", "20 (fixed)", "uniform [24, 26]"),
        ("support.kc", "N/m", "2.400e6 (fixed)", "uniform [2e6, 3e6]"),
        ("m1", "kg", "0.008 (fixed)", "0.008 (fixed)"),
    ] {
        assert_eq!(row(&html, name), [name, unit, a, b], "row {name}");
    }
    // no length left in metres anywhere in the study's tables
    let study_part = &html[html.find("id=\"study\"").unwrap()..html.find("id=\"case-").unwrap()];
    assert!(
        !study_part.contains("<td class=\"l\">m</td>"),
        "a unit in m"
    );
    assert!(
        !study_part.contains("5.5e-4"),
        "a length in m: {study_part}"
    );
}

/// Every sample of `dead` fails (r = 25 m): one sentence instead of statistics, no
/// figure or table drawn from no data. `few` has two successful samples of four: its
/// table gives no dip and no bimodality coefficient, and says why.
#[test]
fn a_case_without_successful_samples_has_no_statistics() {
    let t = Scratch::new("tables-failed");
    let study = StudyVariant::of(fixture_path("failing.yaml")).cases(
        "  - name: dead
    set:
      drive.r: 25.0
    random:
      f: {uniform: {min: 15.65, max: 16.15}}
  - name: few
    random:
      f: {uniform: {min: 15.65, max: 16.15}}
      drive.r: {uniform: {min: 0.001, max: 0.02}}
plausibility:
  silence: [kc_outside_1e4_1e9]
",
    );
    let (html, ok) = run_study(&t, "failing.yaml", &study, &["--samples", "4"]);
    assert!(
        !ok,
        "a case whose every sample failed is an error of the run"
    );
    let section = |name: &str| {
        let at = html.find(&format!("<section id=\"case-{name}\">")).unwrap();
        &html[at..at + html[at..].find("</section>").unwrap()]
    };
    let dead = section("dead");
    assert!(
        dead.contains(
            "No sample of this case simulated (4 of 4 failed): there are no statistics; the errors are in <a href=\"dead/samples.csv\">dead/samples.csv</a>."
        ),
        "{dead}"
    );
    for absent in [
        "<svg",
        "<table",
        "peaks of the pdf",
        "Hartigan",
        "bimodality",
        "What drives",
        "Were there enough samples",
        "NaN",
        " inf",
        "inf<",
    ] {
        assert!(
            !dead.contains(absent),
            "`{absent}` in the failed case: {dead}"
        );
    }
    let few = section("few");
    assert!(few.contains("<th class=\"l\">samples used</th><td class=\"l\">2</td>"));
    assert!(few.contains(
        "<th class=\"l\">bimodality coefficient (&gt; 0.555: bimodal)</th><td class=\"l\">– (needs at least 4 successful samples; this case has 2)</td>"
    ), "{few}");
    assert!(few.contains(
        "<th class=\"l\">Hartigan&#x27;s dip (p-value)</th><td class=\"l\">– (needs at least 3 successful samples; this case has 2)</td>"
    ), "{few}");
    assert!(!few.contains("No sample of this case simulated"));
}

/// A pdf with two peaks: its representatives are "peak 1 (at … mW)", "peak 2 (…)", at
/// the peaks' positions in summary.json, never "mode"; the legend names the marks as the
/// representative samples; axis labels put units in parentheses.
#[test]
fn the_pdfs_peaks_are_peaks_with_their_unit() {
    let t = Scratch::new("tables-peaks");
    let study = StudyVariant::of(fixture_path("report/study.yaml")).edit_all(
        "\ncases:",
        // seed 1: two peaks at 24 samples (chosen when the kernel's arithmetic changed to
        // fused multiply-adds: the fixture's own seed gives one peak since)
        "\nsampling: {seed: 1}\nanalysis:\n  bandwidth: {fixed: 5.0}\n  prominence: 0.05\ncases:",
    );
    let (html, ok) = run_study(&t, "two_peaks.yaml", &study, &["--samples", "24"]);
    assert!(ok);
    let summary: serde_json::Value =
        serde_json::from_str(&read(t.join("out").join("summary.json"))).unwrap();
    let peaks = summary["cases"][0]["peaks"].as_array().unwrap();
    assert_eq!(peaks.len(), 2, "the premise: two peaks");
    for (k, label) in ["A", "B"].iter().enumerate() {
        let x = peaks[k]["x"].as_f64().unwrap();
        let head = format!("<h4>{label} — peak {} (at ", k + 1);
        let at = html.find(&head).unwrap_or_else(|| panic!("no `{head}`")) + head.len();
        let shown = &html[at..at + html[at..].find(" mW)").expect("the peak's unit")];
        let v: f64 = shown.parse().unwrap();
        assert!(
            (v - x).abs() <= 1e-3 * x.abs().max(1.0),
            "{shown} against {x}"
        );
    }
    assert!(!html.contains("— mode ") && !html.contains("(peak at"));
    assert!(html.contains("<th class=\"l\">peaks of the pdf</th>"));
    let pdf = figure_with(&html, "Histogram and kernel density estimate of W̄");
    let texts = svg_texts(pdf);
    assert!(
        texts.iter().any(|t| t == "representative samples"),
        "{texts:?}"
    );
    assert!(!html.contains("marked cases"));
    // one style of unit on the axes: parentheses
    for svg_unit in ["[mm]", "[N]", "[s]", "[mW]", "[Hz]"] {
        assert!(!html.contains(svg_unit), "an axis label with {svg_unit}");
    }
    assert!(html.contains("horizontal displacement u_x (mm)"));
}

/// A sweep over f and g: its table and the maps' axes give g in mm; a case whose
/// nominal lies outside the grid is not ringed, and the captions say which and why.
#[test]
fn sweep_maps_ring_only_cases_inside_the_grid() {
    let t = Scratch::new("tables-sweep");
    let study = StudyVariant::small().cases(
        "  - name: base
    random:
      f: {uniform: {min: 15.65, max: 16.15}}
  - name: near_res
    set:
      drive.f_hz: 18.3
    random:
      mu: {uniform: {min: 0.15, max: 0.3}}
sweeps:
  - name: fg
    case: base
    samples: 3
    grid:
      f: [15.0, 15.9]
      g: [0.85e-3, 0.925e-3]
",
    );
    let (html, ok) = run_study(
        &t,
        "sweep.yaml",
        &study,
        &[
            "--samples",
            "3",
            "--set",
            "time.t_end=1.0",
            "--set",
            "time.t_avg=0.5",
        ],
    );
    assert!(ok);
    let tail = "; the study’s case base is ringed where its nominal settings fall; near_res lies outside the grid (f = 18.3 Hz) and is not ringed.";
    assert_eq!(html.matches(tail).count(), 2, "the captions");
    for caption in [
        "Verdict of each grid point over f and g",
        "Median W̄ of each grid point over f and g",
    ] {
        let texts = svg_texts(figure_with(&html, caption));
        assert!(texts.iter().any(|t| t == "base"), "{texts:?}");
        assert!(!texts.iter().any(|t| t == "near_res"), "{texts:?}");
        assert!(texts.iter().any(|t| t == "g (mm)"), "{texts:?}");
        assert!(texts.iter().any(|t| t == "f, centre (Hz)"), "{texts:?}");
        assert!(!texts.iter().any(|t| t.contains("(m)")), "{texts:?}");
    }
    let table = &html[html.find("id=\"sweep-table-fg\"").unwrap()..];
    let table = &table[..table.find("</table>").unwrap()];
    assert!(table.contains("<th>f (Hz)</th><th>g (mm)</th>"), "{table}");
    assert!(table.contains("<td>15</td><td>0.85</td>"), "{table}");
    assert!(table.contains("<td>15.9</td><td>0.925</td>"), "{table}");
}
