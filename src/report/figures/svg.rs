//! The SVG frame: rendering with plotters (under `catch_unwind`), the root tag that
//! replaces plotters' one, note / "no data" figures, font-size tidying, text escaping
//! and cleaning, and the thinning of paths (runs of valid points, pixel dedup,
//! per-column decimation).

use std::error::Error;
use std::fmt::Write as _;
use std::panic::{AssertUnwindSafe, catch_unwind};

use plotters::coord::Shift;
use plotters::prelude::*;

use super::axis::Chart;
use super::style::{K, KF, NOTE_PX, PAPER, TITLE_PX};

pub(super) type DynResult<T> = Result<T, Box<dyn Error>>;
pub(super) type Area<'b> = DrawingArea<SVGBackend<'b>, Shift>;

pub(super) fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '&' => out.push_str("&amp;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c if (c as u32) < 0x20 && c != '\t' && c != '\n' && c != '\r' => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// Remove control characters that XML forbids from a user label.
pub(super) fn clean_label(s: &str) -> String {
    s.chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect()
}

/// Split a sequence of optional points into runs of valid points.
pub(super) fn runs<T: Copy>(points: impl IntoIterator<Item = Option<T>>) -> Vec<Vec<T>> {
    let mut out = Vec::new();
    let mut cur = Vec::new();
    for p in points {
        match p {
            Some(p) => cur.push(p),
            None => {
                if !cur.is_empty() {
                    out.push(std::mem::take(&mut cur));
                }
            }
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// The root tag that replaces plotters' one (see the module docs); `w`, `h`
/// in drawing units.
fn root_tag(w: u32, h: u32, aria: &str) -> String {
    let a = xml_escape(&clean_label(aria));
    let css_w = w / K;
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {w} {h}\" width=\"100%\" \
         preserveAspectRatio=\"xMidYMid meet\" style=\"max-width:{css_w}px;height:auto\" \
         font-family=\"sans-serif\" role=\"img\" aria-label=\"{a}\">\n<title>{a}</title>\n"
    )
}

/// A figure holding only a centred note (empty input, failure).
fn note_svg(w: u32, h: u32, title: &str, note: &str) -> String {
    let title = clean_label(title.trim());
    let aria = if title.is_empty() {
        note.to_string()
    } else {
        format!("{title}: {note}")
    };
    let mut s = root_tag(w, h, &aria);
    let _ = writeln!(
        s,
        "<rect x=\"0\" y=\"0\" width=\"{w}\" height=\"{h}\" fill=\"#FFFFFF\" stroke=\"#DDDDDD\"/>"
    );
    if !title.is_empty() {
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-family=\"sans-serif\" \
             font-size=\"{}\" font-weight=\"bold\" fill=\"#222222\">{}</text>",
            w / 2,
            (TITLE_PX * 1.6 * KF) as u32,
            TITLE_PX * KF,
            xml_escape(&title)
        );
    }
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" dominant-baseline=\"middle\" \
         font-family=\"sans-serif\" font-size=\"{}\" fill=\"#555555\">{}</text>",
        w / 2,
        h / 2,
        NOTE_PX * KF,
        xml_escape(note)
    );
    s.push_str("</svg>\n");
    s
}

pub(super) fn no_data(w: u32, h: u32, title: &str) -> String {
    note_svg(w, h, title, "no data")
}

/// Render with plotters into a string, then rewrite the root tag. Any error
/// or panic inside `draw` gives a note figure instead.
pub(super) fn render<F>(w: u32, h: u32, aria: &str, draw: F) -> String
where
    F: FnOnce(&Area<'_>) -> DynResult<()>,
{
    let result = catch_unwind(AssertUnwindSafe(|| -> DynResult<String> {
        let mut buf = String::new();
        {
            let root = SVGBackend::with_string(&mut buf, (w, h)).into_drawing_area();
            root.fill(&PAPER)?;
            draw(&root)?;
            root.present()?;
        }
        Ok(buf)
    }));
    let raw = match result {
        Ok(Ok(raw)) => raw,
        _ => return note_svg(w, h, aria, "figure could not be drawn"),
    };
    match (raw.starts_with("<svg"), raw.find('>')) {
        (true, Some(end)) => {
            let mut out = root_tag(w, h, aria);
            out.push_str(&tidy_font_sizes(raw[end + 1..].trim_start_matches('\n')));
            out
        }
        _ => note_svg(w, h, aria, "figure could not be drawn"),
    }
}

/// Rewrite each opaque filled circle without a stroke (a scatter point: `<circle cx="X"
/// cy="Y" r="R" opacity="1" fill="#C" stroke="none" …/>`, as plotters writes it) as a
/// zero-length path with a round cap of width 2R: `<path d="MX Yh0" stroke="#C"
/// stroke-width="2R" stroke-linecap="round" fill="none"/>`. It draws the same dot on
/// screen and in print, where a printed PDF (Chromium's) writes a circle as 16 Bézier
/// segments (about 700 bytes) and the dot as one line (SVG 2 and PDF 1.7 §8.5.3.2 paint
/// a degenerate subpath with round caps as a filled circle). Other elements are kept.
pub(super) fn dots(svg: &str) -> String {
    const KEY: &str = "<circle ";
    let mut out = String::with_capacity(svg.len() / 2);
    let mut rest = svg;
    while let Some(p) = rest.find(KEY) {
        out.push_str(&rest[..p]);
        let tail = &rest[p..];
        let Some(end) = tail.find("/>") else { break };
        let el = &tail[..end + 2];
        match dot(el) {
            Some(d) => out.push_str(&d),
            None => out.push_str(el),
        }
        rest = &tail[end + 2..];
    }
    out.push_str(rest);
    out
}

/// One circle element as a round-capped dot (None: not an opaque point without stroke).
fn dot(el: &str) -> Option<String> {
    let attr = |name: &str| -> Option<&str> {
        let key = format!(" {name}=\"");
        let at = el.find(&key)? + key.len();
        let len = el[at..].find('"')?;
        Some(&el[at..at + len])
    };
    if attr("opacity")? != "1" || attr("stroke")? != "none" {
        return None;
    }
    let (cx, cy, r, fill) = (attr("cx")?, attr("cy")?, attr("r")?, attr("fill")?);
    let r: f64 = r.parse().ok().filter(|r: &f64| r.is_finite() && *r > 0.0)?;
    Some(format!(
        "<path d=\"M{cx} {cy}h0\" stroke=\"{fill}\" stroke-width=\"{}\" stroke-linecap=\"round\" fill=\"none\"/>",
        2.0 * r
    ))
}

/// Round the `font-size` values plotters writes (`size / 1.24`, e.g.
/// `26.000000000000004`) to two decimals.
fn tidy_font_sizes(svg: &str) -> String {
    const KEY: &str = "font-size=\"";
    let mut out = String::with_capacity(svg.len());
    let mut rest = svg;
    while let Some(p) = rest.find(KEY) {
        let (head, tail) = rest.split_at(p + KEY.len());
        out.push_str(head);
        let end = tail.find('"').unwrap_or(tail.len());
        let num = &tail[..end];
        match num.parse::<f64>() {
            Ok(v) if v.is_finite() => {
                let _ = write!(out, "{}", (v * 100.0).round() / 100.0);
            }
            _ => out.push_str(num),
        }
        rest = &tail[end..];
    }
    out.push_str(rest);
    out
}

/// Keep the points of a path that fall on a new pixel (consecutive duplicates
/// in pixel space are dropped; the last point is always kept).
pub(super) fn dedup_pixels(chart: &Chart<'_, '_>, pts: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(pts.len().min(4096));
    let mut last_px = None;
    for (i, p) in pts.iter().enumerate() {
        let px = chart.backend_coord(p);
        if last_px != Some(px) || i + 1 == pts.len() {
            if i + 1 == pts.len() && last_px == Some(px) {
                out.pop();
            }
            out.push(*p);
            last_px = Some(px);
        }
    }
    out
}

/// For a run with non-decreasing x and many more points than pixel columns,
/// keep per column the first, lowest, highest and last point (the drawn
/// envelope stays the same). Other runs only lose duplicate pixels.
pub(super) fn decimate(chart: &Chart<'_, '_>, pts: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let monotone = pts.windows(2).all(|w| w[0].0 <= w[1].0);
    if !monotone || pts.len() < 2048 {
        return dedup_pixels(chart, pts);
    }
    let mut out = Vec::new();
    let mut i = 0;
    while i < pts.len() {
        let col = chart.backend_coord(&pts[i]).0;
        let mut j = i;
        let (mut lo, mut hi) = (i, i);
        while j < pts.len() && chart.backend_coord(&pts[j]).0 == col {
            if pts[j].1 < pts[lo].1 {
                lo = j;
            }
            if pts[j].1 > pts[hi].1 {
                hi = j;
            }
            j += 1;
        }
        let mut keep = [i, lo, hi, j - 1];
        keep.sort_unstable();
        let mut prev = None;
        for k in keep {
            if prev != Some(k) {
                out.push(pts[k]);
                prev = Some(k);
            }
        }
        i = j;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::figures::series_figure;
    use crate::report::figures::testutil::{check, has_text, is_no_data};

    #[test]
    fn labels_are_escaped() {
        let svg = series_figure(
            &[0.0, 1.0],
            &[0.0, 1.0],
            "a < b & \"c\"",
            "y [m]",
            "<script>",
        );
        check(&svg);
        assert!(!svg.contains("<script>"));
        assert!(has_text(&svg, "a < b & \"c\""));
    }

    #[test]
    fn font_sizes_are_tidy() {
        assert_eq!(
            tidy_font_sizes(
                "<text font-size=\"26.000000000000004\">a</text><text font-size=\"x\">"
            ),
            "<text font-size=\"26\">a</text><text font-size=\"x\">"
        );
        let svg = series_figure(&[0.0, 1.0], &[0.0, 1.0], "t [s]", "y [m]", "T");
        assert!(svg.contains("font-size=\"34\""), "{svg}");
        assert!(!svg.contains("0000000"));
    }

    /// A scatter point becomes a round-capped dot of the same centre, diameter and colour;
    /// a translucent or stroked circle is kept.
    #[test]
    fn opaque_points_become_dots() {
        let svg = "<g><circle cx=\"267\" cy=\"209\" r=\"6\" opacity=\"1\" fill=\"#DD7E33\" stroke=\"none\" stroke-width=\"2\"/>\
                   <circle cx=\"1\" cy=\"2\" r=\"10\" opacity=\"0.85\" fill=\"#D55E00\" stroke=\"none\" stroke-width=\"2\"/>\
                   <circle cx=\"1\" cy=\"2\" r=\"10\" opacity=\"1\" fill=\"none\" stroke=\"#000000\" stroke-width=\"2\"/></g>";
        let out = dots(svg);
        assert!(out.starts_with("<g><path d=\"M267 209h0\" stroke=\"#DD7E33\" stroke-width=\"12\" stroke-linecap=\"round\" fill=\"none\"/>"), "{out}");
        assert_eq!(out.matches("<circle").count(), 2);
        crate::report::figures::xmlcheck::is_well_formed(&format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\">{out}</svg>"
        ))
        .unwrap();
    }

    #[test]
    fn note_svg_is_well_formed() {
        let s = note_svg(640, 400, "A & B <c>", "no data");
        check(&s);
        assert!(is_no_data(&s));
    }
}
