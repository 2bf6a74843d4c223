//! The HTML report: structure, figures, escaping, re-rendering, custom templates.

use crate::support::is_well_formed;
use crate::support::{Scratch, fixture_path as fixture, read, skipped, wearwork};
use std::path::{Path, PathBuf};
use std::process::Command;

fn run(study: &Path, out: &Path) -> String {
    let o = wearwork(&[
        "run",
        study.to_str().unwrap(),
        "--samples",
        "24",
        "--threads",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", o.stderr);
    read(out.join("index.html"))
}

/// Every `<svg …>…</svg>` element of the page.
fn svgs(html: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut rest = html;
    while let Some(i) = rest.find("<svg") {
        let tail = &rest[i..];
        let j = tail.find("</svg>").expect("an <svg> without </svg>") + "</svg>".len();
        out.push(&tail[..j]);
        rest = &tail[j..];
    }
    out
}

#[test]
fn report_structure_figures_and_escaping() {
    let scratch_structure = Scratch::new("report-structure");
    let out = scratch_structure.join("out");
    let html = run(&fixture("report/study.yaml"), &out);
    // sections, in notebook order
    let ids = [
        "id=\"verdict-c1\"",
        "id=\"study\"",
        "id=\"case-c1\"",
        "id=\"published\"",
        "id=\"provenance\"",
    ];
    let mut last = 0;
    for id in ids {
        let at = html
            .find(id)
            .unwrap_or_else(|| panic!("section {id} missing"));
        assert!(at >= last, "section {id} out of order");
        last = at;
    }
    // figures: pdf, 2 scatter maps (f, g), A/B/C orbit + force, sensitivity bars, convergence
    let figs = svgs(&html);
    let expected = 1 + 2 + 6 + 1 + 1;
    assert!(
        figs.len() >= expected,
        "{} figures, expected {expected}",
        figs.len()
    );
    for (k, svg) in figs.iter().enumerate() {
        is_well_formed(svg).unwrap_or_else(|e| panic!("figure {k} is not well-formed SVG: {e}"));
    }
    // no template syntax left, nothing undefined, no JavaScript, no remote resources
    for bad in [
        "{{",
        "{%",
        "undefined",
        "<script",
        "href=\"javascript",
        "src=\"http",
        "href=\"http",
    ] {
        assert!(!html.contains(bad), "the report contains `{bad}`");
    }
    // study text escaped: the narrative's raw HTML is shown as text, Markdown is rendered
    assert!(html.contains("<strong>small</strong>"));
    assert!(html.contains("&lt;script&gt;"));
    assert!(html.contains("&lt;b&gt;raw&lt;/b&gt;"));
    assert!(html.contains("gyration radius &lt;r&gt;"));
    assert!(html.contains("&lt;i&gt;not italic") && !html.contains("<i>not italic"));
    // the study verbatim (escaped) and its hash
    assert!(html.contains("name: report_demo"));
    let summary = read(out.join("summary.json"));
    let s: serde_json::Value = serde_json::from_str(&summary).unwrap();
    assert!(html.contains(s["study_sha256"].as_str().unwrap()));
    // links to the files beside it, which exist
    // (minijinja's HTML escaping writes `/` as `&#x2f;`, which a browser reads as `/`)
    let decoded = html.replace("&#x2f;", "/");
    for f in ["c1/samples.csv", "summary.json", "study.yaml"] {
        assert!(decoded.contains(&format!("href=\"{f}\"")), "no link to {f}");
        assert!(out.join(f).exists(), "{f} missing");
    }
    // the verdict in the badge is the summary's
    let verdict = s["cases"][0]["verdict"].as_str().unwrap();
    assert!(html.contains(&format!("c1: <span class=\"word\">{verdict}</span>")));
    // print stylesheet and responsive layout
    assert!(html.contains("@media print") && html.contains("name=\"viewport\""));
    std::fs::remove_dir_all(&out).unwrap();
}

/// `wearwork report DIR` gives the same page again from the saved files.
#[test]
fn report_rerenders_identically() {
    let scratch_rerender = Scratch::new("report-rerender");
    let out = scratch_rerender.join("out");
    let first = run(&fixture("report/study.yaml"), &out);
    std::fs::remove_file(out.join("index.html")).unwrap();
    let o = wearwork(&["report", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", o.stderr);
    let again = read(out.join("index.html"));
    assert_eq!(first, again);
    // not a run folder: exit 2 or 1 with a message, never a panic
    let o = wearwork(&["report", fixture("report").to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(!o.stderr.contains("panicked"));
    std::fs::remove_dir_all(&out).unwrap();
}

/// A study's own template folder is used; one outside the study's folder is refused.
#[test]
fn custom_template_and_escaping_paths() {
    let scratch_custom = Scratch::new("report-custom");
    let out = scratch_custom.join("out");
    let html = run(&fixture("report/custom.yaml"), &out);
    assert!(html.contains("CUSTOM TEMPLATE for report_custom"));
    assert!(html.contains("id=\"case-c1\""));
    std::fs::remove_dir_all(&out).unwrap();
    let scratch_escape = Scratch::new("report-escape");
    let dir = scratch_escape.join("out");
    std::fs::create_dir_all(&dir).unwrap();
    let text = read(fixture("report/custom.yaml"));
    for bad in ["../custom_templates", "/etc", "a/../../b"] {
        let f = dir.join("s.yaml");
        std::fs::write(
            &f,
            text.replace(
                "templates: custom_templates",
                &format!("templates: \"{bad}\""),
            ),
        )
        .unwrap();
        let o = wearwork(&["check", f.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{bad}");
        assert!(o.stderr.contains("report.templates"), "{bad}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A template folder that is a symbolic link to a folder outside the study's own folder
/// is refused when the study runs (exit 2), not followed.
#[cfg(unix)]
#[test]
fn template_symlink_outside_is_refused() {
    let scratch_symlink = Scratch::new("report-symlink");
    let root = scratch_symlink.join("out");
    let outside = root.join("outside");
    let study_dir = root.join("study");
    std::fs::create_dir_all(&outside).unwrap();
    std::fs::create_dir_all(&study_dir).unwrap();
    std::fs::copy(
        fixture("report/custom_templates/report.html"),
        outside.join("report.html"),
    )
    .unwrap();
    std::os::unix::fs::symlink(&outside, study_dir.join("custom_templates")).unwrap();
    let study = study_dir.join("s.yaml");
    std::fs::copy(fixture("report/custom.yaml"), &study).unwrap();
    let out = root.join("out");
    let o = wearwork(&[
        "run",
        study.to_str().unwrap(),
        "--samples",
        "4",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", o.stderr);
    assert!(o.stderr.contains("report.templates"));
    assert!(!out.exists(), "the refused run wrote {}", out.display());
    // and `check` finds it too
    let o = wearwork(&["check", study.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(o.stderr.contains("outside the study's folder"));
    std::fs::remove_dir_all(&root).unwrap();
}

/// The chromium binary for the browser test: `WEARWORK_CHROMIUM`, else `chromium` on PATH.
fn chromium() -> Option<PathBuf> {
    if let Ok(p) = std::env::var("WEARWORK_CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    std::env::var_os("PATH").and_then(|paths| {
        std::env::split_paths(&paths)
            .map(|d| d.join("chromium"))
            .find(|p| p.is_file())
    })
}

/// Width and height of a PNG, from its IHDR chunk.
fn png_size(bytes: &[u8]) -> Option<(u32, u32)> {
    if bytes.len() < 24 || &bytes[..8] != b"\x89PNG\r\n\x1a\n" || &bytes[12..16] != b"IHDR" {
        return None;
    }
    let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
    Some((be(&bytes[16..20]), be(&bytes[20..24])))
}

/// The page in headless Chromium (Debian's package; `.ci/run` installs it): loaded from
/// file://, no console messages (there is no script, so any would be an error such as a
/// resource that failed to load), a screenshot PNG of the whole page (the window is made
/// taller than the page; kept under target/tmp as a build artefact), and each verdict in
/// the page as the browser parsed it.
#[test]
fn browser_renders_the_report() {
    let Some(browser) = chromium() else {
        assert!(
            std::env::var_os("CI").is_none(),
            "chromium is missing in CI: .ci/run should have installed it"
        );
        skipped(
            "browser_renders_the_report",
            "no chromium on PATH and WEARWORK_CHROMIUM unset (install Debian's `chromium`)",
        );
        return;
    };
    let scratch_browser = Scratch::new("report-browser");
    let out = scratch_browser.join("out");
    let html = run(&fixture("report/study.yaml"), &out);
    let page = format!("file://{}", out.join("index.html").display());
    let profile = out.join("chromium-profile");
    let shot = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("report-screenshot.png");
    let _ = std::fs::remove_file(&shot);
    let common = |extra: &[&str]| {
        let mut c = Command::new(&browser);
        c.args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
            "--enable-logging=stderr",
            "--v=0",
        ]);
        c.arg(format!("--user-data-dir={}", profile.display()));
        c.args(extra);
        c.arg(&page);
        c.output().unwrap()
    };
    let window = "--window-size=1280,16000";
    let o = common(&[window, &format!("--screenshot={}", shot.display())]);
    assert!(
        o.status.success(),
        "chromium failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let log = String::from_utf8_lossy(&o.stderr);
    let console: Vec<&str> = log
        .lines()
        .filter(|l| {
            l.contains(":CONSOLE")
                || l.contains("Failed to load resource")
                || l.contains("Uncaught")
        })
        .collect();
    assert!(console.is_empty(), "console messages: {console:#?}");
    let png = std::fs::read(&shot).expect("no screenshot was written");
    assert_eq!(png_size(&png), Some((1280, 16000)), "screenshot size");
    // the DOM as Chromium parsed it holds every verdict and every section
    let o = common(&[window, "--dump-dom"]);
    assert!(o.status.success());
    let dom = String::from_utf8_lossy(&o.stdout);
    let summary: serde_json::Value = serde_json::from_str(&read(out.join("summary.json"))).unwrap();
    for c in summary["cases"].as_array().unwrap() {
        let line = format!(
            "{}: <span class=\"word\">{}</span>",
            c["name"].as_str().unwrap(),
            c["verdict"].as_str().unwrap()
        );
        assert!(dom.contains(&line), "the page does not show `{line}`");
    }
    for id in ["study", "case-c1", "published", "provenance"] {
        assert!(
            dom.contains(&format!("id=\"{id}\"")),
            "section {id} missing in the DOM"
        );
    }
    assert!(dom.matches("<svg").count() == html.matches("<svg").count());
    std::fs::remove_dir_all(&out).unwrap();
}

/// A study of another rig (a lab's own three-mode tube, no `reference:`) gets a report about
/// that rig only: neutral titles and captions, no published columns, no paper's values.
#[test]
fn report_of_another_rig_cites_no_paper() {
    let scratch = Scratch::new("report-other-rig");
    let out = scratch.join("out");
    let o = wearwork(&[
        "run",
        &fixture("report/other_rig.yaml").display().to_string(),
        "--samples",
        "8",
        "--threads",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", o.stderr);
    let html = read(out.join("index.html"));
    for bad in ["paper", "Paper", "Table 1", "Table 2", "Fig.", "Figs."] {
        assert!(
            !html.contains(bad),
            "the report of another rig says `{bad}`"
        );
    }
    // none of the paper's Table 1 values, as the report prints a table cell (f, m, k)
    for bad in [
        "11.1", "96", "239.0", "500.0", "1010.0", "1780.0", "0.83", "0.45", "4.040e3", "1.640e5",
        "5.640e5", "2.160e6", "6.850e6", "2.000e7",
    ] {
        let cell = format!("<td>{bad}</td>");
        assert!(
            !html.contains(&cell),
            "the report of another rig prints `{cell}`"
        );
    }
    assert!(!html.contains("11.1 Hz") && !html.contains("96 Hz") && !html.contains("239 Hz"));
    // the study's own modes, and only its own columns
    for own in ["<td>14.2</td>", "<td>87.5</td>", "<td>305.0</td>"] {
        assert!(html.contains(own), "the modal table lacks `{own}`");
    }
    assert!(
        html.contains("<th>φ drive</th></tr>"),
        "extra columns beside the basis"
    );
    // neutral titles and captions
    for neutral in [
        "<h3>Random variables</h3>",
        "<h3>Assumptions</h3>",
        "W̄ against f, one point per sample, coloured by type of motion.",
        "Tube orbit at the support, inside the clearance circle.",
        "Statistics of the first n samples with 90 % bootstrap bands.",
    ] {
        assert!(html.contains(neutral), "the report lacks `{neutral}`");
    }
}

/// The paper study declares its `reference:`: Table 1 beside the basis, the layout of
/// Table 2, and the paper's figure numbers in the captions (a short run: 4 samples of 1 s).
#[test]
fn report_of_the_paper_study_cites_its_reference() {
    let scratch = Scratch::new("report-paper-reference");
    let out = scratch.join("out");
    let o = wearwork(&[
        "run",
        &crate::support::study("delaune2000.yaml"),
        "--samples",
        "4",
        "--threads",
        "2",
        "--set",
        "time.t_end=1.0",
        "--set",
        "time.t_avg=0.5",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", o.stderr);
    let html = read(out.join("index.html"));
    for cited in [
        "Beside it, Table 1 of Delaune, de Langre &amp; Phalippou (2000) (modal characteristics in water).",
        "<th>Table 1 f (Hz)</th><th>Table 1 m (kg)</th><th>Table 1 k (N/m)</th><th>Table 1 ξ (%)</th>",
        "<h3>Random variables (in the layout of Table 2 of Delaune, de Langre &amp; Phalippou (2000))</h3>",
        "<h3>Assumptions not settled by Delaune, de Langre &amp; Phalippou (2000)</h3>",
        "(as in Figs. 6–7 of Delaune, de Langre &amp; Phalippou (2000))",
        "coloured by type of motion (as in Fig. 10 of Delaune, de Langre &amp; Phalippou (2000)).",
        "inside the clearance circle (as in Fig. 9 of Delaune, de Langre &amp; Phalippou (2000)).",
        "(Delaune, de Langre &amp; Phalippou (2000): 400 samples were sufficient (§3.4)).",
    ] {
        assert!(
            html.contains(cited),
            "the paper study's report lacks `{cited}`"
        );
    }
    // Table 1 as published, row by row beside the basis (the basis' own f, m, ξ are
    // Table 1's too: a hybrid basis; its k is m (2π f)²)
    for (f, k, xi) in [
        ("11.1", "4.040e3", "0.37"),
        ("96", "1.640e5", "1.42"),
        ("239.0", "5.640e5", "1.50"),
        ("500.0", "2.160e6", "1.50"),
        ("1010.0", "6.850e6", "1.50"),
        ("1780.0", "2.000e7", "1.50"),
    ] {
        let cells = format!("<td>{f}</td><td>");
        assert!(html.contains(&cells), "no Table 1 row with f = {f}");
        assert!(
            html.contains(&format!("<td>{k}</td><td>{xi}</td></tr>")),
            "no Table 1 row ending k = {k}, ξ = {xi} %"
        );
    }
}

/// The report's tables show the values the run used: command-line overrides
/// (`--set drive.r=…`, `--set friction.model=…`), a random variable fixed with `--set`
/// (its row says "(fixed)"), and a case's own `set:` (each case's value when they differ).
#[test]
fn the_tables_show_the_values_as_run() {
    let t = Scratch::new("report-as-run");
    let small = read(Path::new(&crate::support::small()));
    let study = t.0.join("two.yaml");
    std::fs::write(
        &study,
        small + "  - name: c2\n    set:\n      drive.r: 0.03\n    random:\n      f: {uniform: {min: 15.65, max: 16.15}}\n",
    )
    .unwrap();
    let out = t.0.join("out");
    let o = wearwork(&[
        "run",
        study.to_str().unwrap(),
        "--samples",
        "4",
        "--set",
        "friction.model=regularized",
        "--set",
        "time.t_end=1.5",
        "--set",
        "g=0.9e-3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", o.stderr);
    let html = read(out.join("index.html"));
    let row = |name: &str| {
        let i = html
            .find(&format!(">{name}</td>"))
            .unwrap_or_else(|| panic!("no row {name}"));
        let rest = &html[i..];
        rest[..rest.find("</tr>").unwrap()].to_string()
    };
    assert!(row("law").contains("regularized"), "{}", row("law"));
    assert!(
        row("simulated time").contains("1.5 s"),
        "{}",
        row("simulated time")
    );
    // c1 runs the study's r, c2 its own
    let r = row("gyration radius r");
    assert!(r.contains("c1: 20 mm") && r.contains("c2: 30 mm"), "{r}");
    // g: random in the file, fixed on the command line, in both cases
    let g = row("g");
    assert_eq!(g.matches("(fixed)").count(), 2, "{g}");
    assert!(g.contains("9.000e-4"), "{g}");
}
