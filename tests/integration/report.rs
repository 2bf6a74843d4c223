//! The HTML report: structure, figures, escaping, re-rendering, custom templates.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use wearwork::report::figures::is_well_formed;

fn fixture(p: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(p)
}

fn tmp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("wearwork-report-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn wearwork(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_wearwork"))
        .args(args)
        .output()
        .unwrap()
}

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
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::read_to_string(out.join("index.html")).unwrap()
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
    let out = tmp("structure");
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
    let summary = std::fs::read_to_string(out.join("summary.json")).unwrap();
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
    let out = tmp("rerender");
    let first = run(&fixture("report/study.yaml"), &out);
    std::fs::remove_file(out.join("index.html")).unwrap();
    let o = wearwork(&["report", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let again = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert_eq!(first, again);
    // not a run folder: exit 2 or 1 with a message, never a panic
    let o = wearwork(&["report", fixture("report").to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(!String::from_utf8_lossy(&o.stderr).contains("panicked"));
    std::fs::remove_dir_all(&out).unwrap();
}

/// A study's own template folder is used; one outside the study's folder is refused.
#[test]
fn custom_template_and_escaping_paths() {
    let out = tmp("custom");
    let html = run(&fixture("report/custom.yaml"), &out);
    assert!(html.contains("CUSTOM TEMPLATE for report_custom"));
    assert!(html.contains("id=\"case-c1\""));
    std::fs::remove_dir_all(&out).unwrap();
    let dir = tmp("escape");
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(fixture("report/custom.yaml")).unwrap();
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
        assert!(
            String::from_utf8_lossy(&o.stderr).contains("report.templates"),
            "{bad}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
