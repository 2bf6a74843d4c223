//! Checks shared by the figure unit tests: well-formedness and finite numbers, the
//! attributes and texts of an SVG, a small deterministic random generator.

use super::svg::xml_escape;
use super::xmlcheck::is_well_formed;

/// Common checks for every rendered figure.
pub(super) fn check(svg: &str) {
    if let Err(e) = is_well_formed(svg) {
        panic!("not well formed: {e}\n{svg}");
    }
    assert!(svg.starts_with("<svg "), "starts with <svg");
    let root = &svg[..svg.find('>').unwrap()];
    assert!(root.contains("viewBox=\"0 0 "), "viewBox in {root}");
    assert!(root.contains("width=\"100%\""), "width 100% in {root}");
    assert!(!root.contains(" height="), "no fixed height in {root}");
    assert!(!svg.contains("NaN"), "NaN printed");
    assert!(!svg.contains("inf\""), "inf printed");
    // every number in a numeric attribute is finite
    for (key, value) in attributes(svg) {
        if matches!(
            key,
            "x" | "y"
                | "x1"
                | "y1"
                | "x2"
                | "y2"
                | "cx"
                | "cy"
                | "r"
                | "width"
                | "height"
                | "opacity"
                | "font-size"
                | "stroke-width"
        ) && value != "100%"
        {
            let v: f64 = value.parse().unwrap_or_else(|_| panic!("{key}={value}"));
            assert!(v.is_finite(), "{key}={value}");
        }
        if key == "points" {
            for p in value.split([' ', ',']).filter(|p| !p.is_empty()) {
                let v: f64 = p.parse().unwrap_or_else(|_| panic!("points {p}"));
                assert!(v.is_finite());
            }
        }
    }
}

/// (key, value) of every attribute (crude, fine for our own output).
pub(super) fn attributes(svg: &str) -> Vec<(&str, &str)> {
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(eq) = rest.find("=\"") {
        let key_start = rest[..eq].rfind([' ', '\n']).map_or(0, |p| p + 1);
        let key = &rest[key_start..eq];
        let after = &rest[eq + 2..];
        let Some(end) = after.find('"') else { break };
        out.push((key, &after[..end]));
        rest = &after[end + 1..];
    }
    out
}

/// Texts of all `<text>` elements, trimmed.
pub(super) fn texts(svg: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(p) = rest.find("<text") {
        let after = &rest[p..];
        let open_end = after.find('>').unwrap();
        let close = after.find("</text>").unwrap();
        out.push(after[open_end + 1..close].trim().to_string());
        rest = &after[close..];
    }
    out
}

pub(super) fn has_text(svg: &str, t: &str) -> bool {
    let esc = xml_escape(t);
    texts(svg).iter().any(|x| x == &esc)
}

pub(super) fn is_no_data(svg: &str) -> bool {
    texts(svg).iter().any(|t| t == "no data")
}

pub(super) fn lcg(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (*seed >> 11) as f64 / (1u64 << 53) as f64
}
