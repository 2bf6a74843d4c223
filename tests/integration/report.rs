//! The HTML report: structure, figures, escaping, re-rendering, custom templates.

use crate::support::{
    Scratch, StudyVariant, chromium, figure_with, fixture_path as fixture, is_well_formed, read,
    svg_texts, svgs, wearwork,
};
use std::path::{Path, PathBuf};
use std::process::Command;

fn run(study: &Path, out: &Path) -> String {
    run_samples(study, out, 24)
}

/// `run` of `samples` samples per case on 2 threads into `out`: the page.
fn run_samples(study: &Path, out: &Path, samples: u64) -> String {
    let o = wearwork(&[
        "run",
        study.to_str().unwrap(),
        "--samples",
        &samples.to_string(),
        "--threads",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", o.stderr);
    read(out.join("index.html"))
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
    for bad in ["../custom_templates", "/etc", "a/../../b"] {
        let f = dir.join("s.yaml");
        StudyVariant::of(fixture("report/custom.yaml"))
            .edit_all(
                "templates: custom_templates",
                &format!("templates: \"{bad}\""),
            )
            .write_to(&f);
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
    let Some(browser) = chromium("browser_renders_the_report") else {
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
    // (no "published" section: the fixture has no expectations, and an empty section is
    // not printed)
    for id in ["study", "case-c1", "provenance"] {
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
        html.contains("<th>φ drive</th><th>source</th></tr>"),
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
    // in mm, the unit of the run folder
    assert!(g.contains("0.9 (fixed)"), "{g}");
}

/// What the injected script found in one window width: (inner width of the window the
/// report was laid out in, texts measured, texts in the page, min, median, the smallest).
struct TextSizes {
    width: f64,
    count: usize,
    total: usize,
    min: f64,
    median: f64,
    smallest: String,
}

/// Lays the report out in a window `width` CSS px wide in headless Chromium and measures
/// each SVG `<text>`'s rendered font size: its computed font size (user units) × the scale
/// of its `getScreenCTM()` (√|det|, so that rotated axis labels count alike) — the em size
/// in CSS px as drawn, independent of which glyphs the label has (a bounding box would make
/// "0.00" look smaller than "W̄ (mW)" at the same size). The page itself has no script: a
/// separate measuring page holds the report in an `<iframe srcdoc>` exactly `width` px wide
/// (Chromium's window is never narrower than 500 px, so a phone is an iframe; the script
/// reports the iframe's own `innerWidth`, checked by the caller) and a script that writes
/// the result into its DOM, read back with `--dump-dom`.
fn text_sizes(browser: &Path, html: &str, dir: &Path, width: u32) -> TextSizes {
    const SCRIPT: &str = r#"<script>
addEventListener('load', function () {
  var f = document.getElementById('report'), d = f.contentDocument, w = f.contentWindow;
  var all = d.querySelectorAll('svg text'), rows = [], total = 0;
  all.forEach(function (t) {
    if (!t.textContent.trim()) return;
    total += 1;
    var m = t.getScreenCTM();
    if (!m) return;
    var px = parseFloat(w.getComputedStyle(t).fontSize) * Math.sqrt(Math.abs(m.a * m.d - m.b * m.c));
    rows.push([px, t.textContent.trim() + ' (in: ' + t.ownerSVGElement.getAttribute('aria-label') + ')']);
  });
  rows.sort(function (a, b) { return a[0] - b[0]; });
  var o = document.createElement('pre');
  o.id = 'sizes';
  o.textContent = 'width=' + w.innerWidth + ';count=' + rows.length + ';total=' + total +
    ';min=' + (rows.length ? rows[0][0] : -1) + ';median=' + (rows.length ? rows[rows.length >> 1][0] : -1) +
    ';smallest=' + rows.slice(0, 5).map(function (r) { return r[0].toFixed(2) + ' px ' + r[1]; }).join(' | ');
  document.body.appendChild(o);
});
</script>"#;
    let srcdoc = html.replace('&', "&amp;").replace('"', "&quot;");
    let page = format!(
        "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><style>body{{margin:0}} iframe{{border:0;display:block}}</style></head>\
         <body><iframe id=\"report\" style=\"width:{width}px;height:20000px\" srcdoc=\"{srcdoc}\"></iframe>{SCRIPT}</body></html>"
    );
    let file = dir.join(format!("measure-{width}.html"));
    std::fs::write(&file, page).unwrap();
    let o = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
            "--virtual-time-budget=5000",
            "--dump-dom",
        ])
        .arg(format!("--window-size={},20000", width.max(1000) + 40))
        .arg(format!(
            "--user-data-dir={}",
            dir.join("chromium-profile").display()
        ))
        .arg(format!("file://{}", file.display()))
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "chromium failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let dom = String::from_utf8_lossy(&o.stdout);
    let start = dom
        .find("<pre id=\"sizes\">")
        .unwrap_or_else(|| panic!("the measuring script wrote nothing at {width} px"))
        + "<pre id=\"sizes\">".len();
    let line = &dom[start..start + dom[start..].find("</pre>").unwrap()];
    let field = |k: &str| {
        line.split(';')
            .find_map(|kv| kv.strip_prefix(&format!("{k}=")))
            .unwrap_or_else(|| panic!("no {k} in {line}"))
            .to_string()
    };
    let num = |k: &str| field(k).parse::<f64>().unwrap();
    TextSizes {
        width: num("width"),
        count: num("count") as usize,
        total: num("total") as usize,
        min: num("min"),
        median: num("median"),
        smallest: field("smallest"),
    }
}

/// Figure text is readable as rendered: every SVG text of a report (the case figures of
/// the report fixture, and a sweep's maps) is at least 11 px tall in a 1280 px wide window
/// and at least 10 px in a 420 px phone window, measured in headless Chromium (skipped
/// without it, as `browser_renders_the_report`, but never in CI).
#[test]
fn figure_text_is_readable_in_a_browser() {
    let Some(browser) = chromium("figure_text_is_readable_in_a_browser") else {
        return;
    };
    let scratch = Scratch::new("report-text-size");
    let case_report = run(&fixture("report/study.yaml"), &scratch.join("case"));
    let sweep_out = scratch.join("sweep");
    let o = wearwork(&[
        "run",
        &fixture("expect/sweep.yaml").display().to_string(),
        "--threads",
        "2",
        "--out",
        sweep_out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", o.stderr);
    let sweep_report = read(sweep_out.join("index.html"));
    for (name, html) in [("case", &case_report), ("sweep", &sweep_report)] {
        assert!(!html.contains("<script"), "the {name} report has a script");
        let texts: usize = svgs(html)
            .iter()
            .map(|s| svg_texts(s).iter().filter(|t| !t.is_empty()).count())
            .sum();
        for (width, bound) in [(1280, 11.0), (420, 10.0)] {
            let m = text_sizes(&browser, html, &scratch.0, width);
            assert_eq!(
                m.width, width as f64,
                "the {name} report was laid out at {} px",
                m.width
            );
            assert!(m.count > 0, "no figure text measured in the {name} report");
            assert_eq!(
                m.count, m.total,
                "some texts of the {name} report were not rendered"
            );
            assert_eq!(
                m.total, texts,
                "texts the browser found in the {name} report"
            );
            eprintln!(
                "{name} report at {width} px: {} texts, min {:.2} px, median {:.2} px",
                m.count, m.min, m.median
            );
            assert!(
                m.min >= bound,
                "{name} report at {width} px: figure text down to {:.2} px (< {bound} px; median {:.2}): {}",
                m.min,
                m.median,
                m.smallest
            );
        }
    }
}

/// A sweep's verdict map draws each grid point in one of the verdicts' discrete colours
/// with a legend naming exactly the verdicts present (from summary.json), and no
/// continuous colour scale; the median map keeps its colour bar. The captions name the
/// ringed case.
#[test]
fn sweep_verdict_map_is_categorical() {
    let scratch = Scratch::new("report-verdict-map");
    // the tiny sweep with verdict rules loose enough for a verdict from 6 samples, and an
    // extremes ratio that splits the grid: its points' max/min are 1.35, 1.61, 1.40 and
    // 1.75, so at 1.3 two are unsuitable beyond +20 % of the limit and two inconclusive
    // (within 20 % of it, the robustness rule; at 1.5 all four were within 20 %)
    let study = scratch.join("sweep.yaml");
    StudyVariant::of(fixture("expect/sweep.yaml"))
        .edit_all(
            "\ncases:",
            "\nanalysis:\n  verdict: {min_samples: 4, max_flip_share: 1.0, max_extremes_ratio: 1.3}\ncases:",
        )
        .write_to(&study);
    let out = scratch.join("out");
    let o = wearwork(&[
        "run",
        study.to_str().unwrap(),
        "--threads",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", o.stderr);
    let html = read(out.join("index.html"));
    let summary: serde_json::Value = serde_json::from_str(&read(out.join("summary.json"))).unwrap();
    let verdicts: Vec<String> = summary["cases"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["name"].as_str().unwrap().starts_with("fm-"))
        .map(|c| c["verdict"].as_str().unwrap().replace('_', " "))
        .collect();
    assert_eq!(verdicts.len(), 4);
    let kinds: std::collections::BTreeSet<&String> = verdicts.iter().collect();
    assert!(
        kinds.len() >= 2,
        "the premise: several verdicts on the grid, {verdicts:?}"
    );
    let map = figure_with(&html, "Verdict of each grid point over f and m1");
    let texts = svg_texts(map);
    let all = ["suitable", "unsuitable", "inconclusive", "no verdict"];
    for v in all {
        let present = verdicts.iter().any(|x| x == v);
        assert_eq!(
            texts.iter().filter(|t| t.as_str() == v).count(),
            usize::from(present),
            "legend entry `{v}` (grid verdicts {verdicts:?}; texts {texts:?})"
        );
    }
    // each verdict's colour: one swatch in the legend plus one cell per grid point
    for (v, colour) in [
        ("suitable", "#009E73"),
        ("unsuitable", "#D55E00"),
        ("inconclusive", "#F0E442"),
        ("no verdict", "#999999"),
    ] {
        let cells = verdicts.iter().filter(|x| x.as_str() == v).count();
        let expected = if cells > 0 { cells + 1 } else { 0 };
        assert_eq!(
            map.matches(&format!("fill=\"{colour}\"")).count(),
            expected,
            "fills of `{v}`"
        );
    }
    // no continuous scale: no 0–1 colour-bar label, no numeric tick on a bar
    assert!(!map.contains("suitable (1)") && !map.contains("unsuitable (0)"));
    assert!(!html.contains("1 = suitable, 0 = unsuitable"));
    let distinct: std::collections::BTreeSet<&str> = map
        .match_indices("fill=\"#")
        .map(|(i, _)| &map[i + 6..i + 13])
        .collect();
    assert!(
        distinct.len() <= 4 + 3,
        "too many colours for categories: {distinct:?}"
    );
    // the median map is still a continuous map with its colour bar
    let median = figure_with(&html, "Median W̄ of each grid point over f and m1");
    assert!(svg_texts(median).iter().any(|t| t == "median W̄ (mW)"));
    // the ringed case is named in the captions, as it is drawn
    assert_eq!(
        html.matches("; the study’s case base is ringed where its nominal settings fall.")
            .count(),
        2
    );
    assert!(svg_texts(map).iter().any(|t| t == "base"));
}

/// A case whose pdf has two peaks (a fixed narrow bandwidth): the pdf shows the marks A and
/// B only, and its caption and the motions' title name A and B, not C; the bump of the KDE
/// below the 5 % prominence threshold is named, at a local maximum of the saved KDE that is
/// not one of its peaks; a negative S1 is shown as ≈ 0 with its explanation; the
/// sensitivity measures are explained in one line each.
#[test]
fn captions_shoulders_and_sensitivity_words_match_the_case() {
    let t = Scratch::new("report-captions");
    let study = t.0.join("two_peaks.yaml");
    StudyVariant::of(fixture("report/study.yaml"))
        .edit_all(
            "\ncases:",
            // seed 1: two peaks, a shoulder and a negative S1 estimate at 24 samples (the
            // seed was chosen again when the kernel's arithmetic changed to fused
            // multiply-adds: seed 8 gave three peaks then)
            "\nsampling: {seed: 1}\nanalysis:\n  bandwidth: {fixed: 5.0}\n  prominence: 0.05\ncases:",
        )
        .write_to(&study);
    let out = t.0.join("out");
    let html = run(&study, &out);
    let summary: serde_json::Value = serde_json::from_str(&read(out.join("summary.json"))).unwrap();
    let c = &summary["cases"][0];
    assert_eq!(c["modes"], 2, "the premise: two peaks");
    // marks drawn, caption and motions' title agree: A and B
    let pdf = figure_with(&html, "Histogram and kernel density estimate of W̄");
    let marks: Vec<String> = svg_texts(pdf)
        .into_iter()
        .filter(|t| t.len() == 1 && t.chars().all(|c| c.is_ascii_uppercase()))
        .collect();
    assert_eq!(marks, ["A", "B"], "marks on the pdf");
    assert!(
        pdf.contains("; A and B are the samples whose motions are shown below."),
        "{pdf}"
    );
    assert!(html.contains("<h3>Motions of the samples A and B</h3>"));
    assert!(!html.contains("A, B, C") && !html.contains("A, B and C"));
    assert_eq!(html.matches("<h4>").count(), 2);
    // the shoulder: its sentence, at a local maximum of the KDE that is not a counted peak
    let key = "id=\"shoulders-c1\">A shoulder at ";
    let at = html.find(key).expect("no shoulder sentence") + key.len();
    let sentence = &html[at..at + html[at..].find("</p>").unwrap()];
    assert!(
        sentence.contains(" mW, below the 5 % prominence threshold, is not counted as a peak"),
        "{sentence}"
    );
    let x: f64 = sentence[..sentence.find(" mW").unwrap()].parse().unwrap();
    let grid: Vec<f64> = c["kde"]["grid"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let dens: Vec<f64> = c["kde"]["density"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let i = (0..grid.len())
        .min_by(|&a, &b| (grid[a] - x).abs().total_cmp(&(grid[b] - x).abs()))
        .unwrap();
    assert!(
        i > 0 && i + 1 < grid.len() && dens[i] > dens[i - 1] && dens[i] > dens[i + 1],
        "{x} mW is not a local maximum of the KDE"
    );
    for p in c["peaks"].as_array().unwrap() {
        assert!(
            (p["x"].as_f64().unwrap() - x).abs() > 1e-6,
            "the shoulder is a peak"
        );
    }
    // negative S1 estimates: ≈ 0 in the table, explained once; none printed as a number
    let sens = c["sensitivity"].as_array().unwrap();
    let negative: Vec<&str> = sens
        .iter()
        .filter(|v| v["s1"].as_f64().is_some_and(|s| s < 0.0))
        .map(|v| v["variable"].as_str().unwrap())
        .collect();
    assert!(!negative.is_empty(), "the premise: a negative S1 estimate");
    for v in sens {
        let name = v["variable"].as_str().unwrap();
        let s1 = v["s1"].as_f64().unwrap();
        let i = html
            .find(&format!("<tr><td class=\"l\">{name}</td><td>"))
            .unwrap_or_else(|| panic!("no sensitivity row {name}"));
        let row = &html[i..i + html[i..].find("</tr>").unwrap()];
        let cells: Vec<&str> = row
            .split("<td>")
            .skip(1)
            .map(|c| c.trim_end_matches("</td>"))
            .collect();
        assert_eq!(cells[3] == "≈ 0", s1 < 0.0, "S1 of {name} = {s1}: {row}");
        assert!(!cells[3].starts_with('-'), "{row}");
    }
    let note = &html[html
        .find("id=\"negative-indices-c1\"")
        .expect("no explanation")..];
    let note = &note[..note.find("</p>").unwrap()];
    for v in &negative {
        assert!(note.contains(&format!("S1 of {v} = -")), "{note}");
    }
    assert!(note.contains("estimation noise around zero"), "{note}");
    // the sensitivity figure draws no negative bar: the caption says so
    assert!(html.contains("a negative estimate of an index is drawn as 0"));
    // one line per measure
    for term in [
        "<li><b>Spearman ρ</b>: how steadily W̄ rises",
        "<li><b>PRCC (partial rank correlation)</b>: how strongly W̄ rises or falls with this variable once the others are held fixed",
        "<li><b>S1 (first-order Sobol index)</b>: the share of the variance of W̄ that this variable explains on its own",
        "<li><b>ST (total-effect Sobol index)</b>: needs a Saltelli design",
    ] {
        assert!(html.contains(term), "missing `{term}`");
    }
}

/// A case with rubbing samples whose whirl force balance holds says so beside its types
/// of motion, with finite numbers (case 1 of the paper study whirls in every sample); a
/// case without rubbing samples says nothing about it.
#[test]
fn whirl_force_is_shown_beside_the_rubbing_samples() {
    let scratch = Scratch::new("report-whirl");
    let out = scratch.join("out");
    let o = wearwork(&[
        "run",
        // the reading the force balance holds on (docs/MODEL.md §9.13), where case 1 whirls
        &crate::support::study("rig_hybrid.yaml"),
        "--set",
        "drive.r=0.03",
        "--set",
        "regimes.whirl_above=0.98",
        "--set",
        "regimes.whirl_contact_above=0.25",
        "--case",
        "case1",
        "--samples",
        "8",
        "--threads",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", o.stderr);
    let html = read(out.join("index.html"));
    let at = html
        .find("id=\"whirl-case1\"")
        .expect("no whirl paragraph for case 1");
    let p = &html[at..at + html[at..].find("</p>").unwrap()];
    assert!(p.contains("in its 8 rubbing samples"), "{p}");
    assert!(p.contains(" N (median; ") && p.contains("predicts "), "{p}");
    for bad in ["NaN", "inf", "–"] {
        assert!(!p.contains(bad), "`{bad}` in {p}");
    }
    // a case that never touches the support has no rubbing samples: no paragraph
    let out2 = scratch.join("out2");
    let o = wearwork(&[
        "run",
        &crate::support::study("delaune2000.yaml"),
        "--case",
        "case1",
        "--samples",
        "4",
        "--threads",
        "2",
        "--set",
        "drive.r=0.0001",
        "--set",
        "time.t_end=2.0",
        "--set",
        "time.t_avg=1.0",
        "--out",
        out2.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", o.stderr);
    assert!(!read(out2.join("index.html")).contains("id=\"whirl-"));
}

/// A run of more samples than a scatter plot draws: each scatter draws the first 5000
/// samples, and its title says so; the pdf's histogram still counts every sample.
#[test]
fn large_runs_draw_a_stated_part_of_the_samples() {
    let scratch = Scratch::new("report-scatter-thinned");
    let out = scratch.join("out");
    let ishigami = PathBuf::from(crate::support::study("ishigami.yaml"));
    let html = run_samples(&ishigami, &out, 5003);
    let scatters: Vec<&str> = svgs(&html)
        .into_iter()
        .filter(|s| s.contains("versus"))
        .collect();
    assert!(!scatters.is_empty());
    for s in &scatters {
        // one dot per occupied pixel, so at most 5000; the legend counts the drawn ones
        // (a point is a round-capped zero-length path, `figures::svg::dots`)
        let points = s.matches("<circle").count() + s.matches("h0\"").count();
        assert!(points <= 5000, "a scatter plot draws {points} points");
        let texts = svg_texts(s);
        assert!(
            texts.iter().any(|t| t.ends_with("(5000)"))
                && !texts.iter().any(|t| t.contains("5003")),
            "legend: {texts:?}"
        );
    }
    assert!(
        html.contains("y against x1 (the first 5000 of the 5003 samples)"),
        "no scatter title says how many samples it draws"
    );
    // 40 samples: a small run's scatter is whole and says nothing of it
    let small = scratch.join("small");
    let html = run_samples(&ishigami, &small, 40);
    assert!(!html.contains("(the first "));
    // the given-data cases' 40 samples, each drawn (the Saltelli case draws its 80 base runs)
    let legends: Vec<String> = svgs(&html)
        .into_iter()
        .filter(|s| s.contains("versus"))
        .flat_map(svg_texts)
        .filter(|t| t.starts_with("none ("))
        .collect();
    assert!(legends.iter().any(|t| t == "none (40)"), "{legends:?}");
    assert!(
        legends.iter().all(|t| t == "none (40)" || t == "none (80)"),
        "{legends:?}"
    );
}
