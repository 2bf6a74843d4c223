//! The probability-density figure: histogram, KDE curve, rug and labelled marks.

use std::collections::BTreeMap;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::Mark;
use super::axis::{Axis, Margins, build_chart, data_range, merge, ok, pad_range, plot_rect};
use super::legend::{Entry, Header, Sym, dashed_vline};
use super::style::{
    FIG_H, FIG_W, INK, KI, MARK_PX, OI_SKY, OI_VERMILLION, PAPER, bold, fill, stroke, text_style,
    text_w,
};
use super::svg::{clean_label, dedup_pixels, no_data, render, runs};

/// The unit at the end of an axis label, "W̄ [mm³/s]" or "W̄ (mW)", with
/// its bracket pair. A "(…)" only counts when a space (or nothing) precedes
/// it, so "sqrt(x)" has no unit.
fn trailing_unit(label: &str) -> Option<(char, &str, char)> {
    let t = label.trim_end();
    let (open, close) = match t.chars().last()? {
        ']' => ('[', ']'),
        ')' => ('(', ')'),
        _ => return None,
    };
    let body = &t[..t.len() - 1];
    let mut depth = 0usize;
    for (i, c) in body.char_indices().rev() {
        if c == close {
            depth += 1;
        } else if c == open {
            if depth > 0 {
                depth -= 1;
                continue;
            }
            let before = body[..i].chars().last();
            if open == '(' && before.is_some_and(|b| !b.is_whitespace()) {
                return None;
            }
            let unit = body[i + 1..].trim();
            return Some((open, unit, close));
        }
    }
    None
}

/// "probability density [1/(unit)]" from an x label ending in "[unit]" (or
/// "(1/unit)" from one ending in "(unit)").
fn density_label(x_label: &str) -> String {
    match trailing_unit(x_label) {
        Some((o, u, c)) if !(u.is_empty() || u == "-" || u == "1") => {
            if u.contains(['/', ' ', '·', '*']) {
                format!("probability density {o}1/({u}){c}")
            } else {
                format!("probability density {o}1/{u}{c}")
            }
        }
        _ => "probability density (1/unit of x)".to_string(),
    }
}

/// Probability density of W̄ (paper Figs. 6–7): histogram bars (density),
/// KDE curve, rug of the samples, and labelled vertical marks (cases A/B/C).
///
/// `edges` has one more entry than `density` (bar `i` spans
/// `edges[i]..edges[i+1]`); `kde_x`/`kde_y` are paired; the y axis is
/// "probability density [1/(unit of x)]", the unit taken from the last
/// `[...]` in `x_label`.
pub fn pdf_figure(
    edges: &[f64],
    density: &[f64],
    kde_x: &[f64],
    kde_y: &[f64],
    samples: &[f64],
    marks: &[Mark],
    x_label: &str,
) -> String {
    pdf_figure_with(
        edges,
        density,
        kde_x,
        kde_y,
        samples,
        marks,
        "marked values",
        x_label,
    )
}

/// [`pdf_figure`] with the legend's words for the marks (`representative samples`, …).
#[allow(clippy::too_many_arguments)]
pub fn pdf_figure_with(
    edges: &[f64],
    density: &[f64],
    kde_x: &[f64],
    kde_y: &[f64],
    samples: &[f64],
    marks: &[Mark],
    marks_legend: &str,
    x_label: &str,
) -> String {
    let aria = format!("Probability density of {}", x_label.trim());
    let nb = edges.len().saturating_sub(1).min(density.len());
    let bars: Vec<(f64, f64, f64)> = (0..nb)
        .filter_map(|i| {
            let (a, b, d) = (edges[i], edges[i + 1], density[i]);
            (ok(a) && ok(b) && ok(d) && a != b).then(|| (a.min(b), a.max(b), d.max(0.0)))
        })
        .collect();
    let kde: Vec<Vec<(f64, f64)>> = runs(
        kde_x
            .iter()
            .zip(kde_y)
            .map(|(&x, &y)| (ok(x) && ok(y)).then_some((x, y))),
    );
    let rug: Vec<f64> = samples.iter().copied().filter(|v| ok(*v)).collect();
    let mut marks: Vec<Mark> = marks
        .iter()
        .filter(|m| ok(m.x))
        .map(|m| Mark {
            label: clean_label(m.label.trim()),
            x: m.x,
        })
        .collect();
    marks.sort_by(|a, b| a.x.total_cmp(&b.x));
    if bars.is_empty() && kde.is_empty() && rug.is_empty() {
        return no_data(FIG_W, FIG_H, &aria);
    }

    let xr = [
        data_range(bars.iter().flat_map(|b| [b.0, b.1])),
        data_range(kde.iter().flatten().map(|p| p.0)),
        data_range(rug.iter().copied()),
        data_range(marks.iter().map(|m| m.x)),
    ]
    .into_iter()
    .fold(None, merge)
    .unwrap_or((0.0, 1.0));
    let (x0, x1) = pad_range(xr, 0.03);
    let ymax = data_range(
        bars.iter()
            .map(|b| b.2)
            .chain(kde.iter().flatten().map(|p| p.1)),
    )
    .map(|r| r.1)
    .filter(|m| *m > 0.0)
    .unwrap_or(1.0);
    let headroom = if marks.is_empty() { 1.08 } else { 1.2 };
    let x = Axis::linear(x0, x1, 7, x_label);
    let y = Axis::linear(0.0, ymax * headroom, 5, &density_label(x_label));

    let mut entries = Vec::new();
    if !bars.is_empty() {
        entries.push(Entry::new(Sym::Swatch(OI_SKY, 0.6), "histogram (density)"));
    }
    if !kde.is_empty() {
        entries.push(Entry::new(
            Sym::Line(OI_VERMILLION),
            "smoothed density (KDE)",
        ));
    }
    if !rug.is_empty() {
        entries.push(Entry::new(Sym::Rug, "samples (one tick each)"));
    }
    if !marks.is_empty() {
        entries.push(Entry::new(Sym::Dash, marks_legend));
    }
    let header = Header::new("", entries, FIG_W);

    render(FIG_W, FIG_H, &aria, |root| {
        header.draw(root, FIG_W)?;
        let (_, body) = root.split_vertically(header.height);
        let mut chart = build_chart(&body, &x, &y, Margins::for_axes(&x), y.y_area())?;
        chart.draw_series(
            bars.iter()
                .map(|&(a, b, d)| Rectangle::new([(a, 0.0), (b, d)], fill(OI_SKY, 0.6))),
        )?;
        chart.draw_series(
            bars.iter()
                .map(|&(a, b, d)| Rectangle::new([(a, 0.0), (b, d)], stroke(PAPER, 1.0, 1))),
        )?;
        for run in &kde {
            let pts = dedup_pixels(&chart, run);
            chart.draw_series(LineSeries::new(pts, stroke(OI_VERMILLION, 1.0, 2)))?;
        }
        // rug: one tick per occupied pixel column
        let mut cols: BTreeMap<i32, f64> = BTreeMap::new();
        for &v in &rug {
            cols.entry(chart.backend_coord(&(v, 0.0)).0).or_insert(v);
        }
        let (px0, py0, px1, py1) = plot_rect(&chart);
        let rug_h = ((py1 - py0) / 22).max(5 * KI);
        for (&cx, _) in cols.iter() {
            root.draw(&PathElement::new(
                vec![(cx, py1 - 1), (cx, py1 - 1 - rug_h)],
                stroke(INK, 0.6, 1),
            ))?;
        }
        // marks: dashed line + bold label, staggered when labels would touch
        let mut level_right: Vec<i32> = vec![i32::MIN; 3];
        for mk in &marks {
            let cx = chart.backend_coord(&(mk.x, 0.0)).0;
            dashed_vline(root, cx, py0, py1, INK)?;
            if mk.label.is_empty() {
                continue;
            }
            let tw = text_w(&mk.label, MARK_PX).ceil() as i32;
            let gap = 4 * KI;
            let right_side = cx + gap + tw <= px1;
            let (left, right) = if right_side {
                (cx + gap, cx + gap + tw)
            } else {
                (cx - gap - tw, cx - gap)
            };
            let level = level_right
                .iter()
                .position(|&r| r + gap < left)
                .unwrap_or(0);
            level_right[level] = right;
            let ty = py0 + 3 * KI + level as i32 * (MARK_PX as i32 + 5) * KI;
            let (h, tx) = if right_side {
                (HPos::Left, left)
            } else {
                (HPos::Right, right)
            };
            let st = bold(text_style(MARK_PX, INK, h, VPos::Top));
            root.draw(&Text::new(mk.label.clone(), (tx, ty), st))?;
            let _ = px0;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::figures::testutil::{check, has_text, is_no_data, lcg, texts};

    type PdfData = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<Mark>);

    fn pdf_data() -> PdfData {
        let mut seed = 7;
        let samples: Vec<f64> = (0..400)
            .map(|_| (lcg(&mut seed) + lcg(&mut seed) + lcg(&mut seed)) * 1e-15)
            .collect();
        let edges: Vec<f64> = (0..=20).map(|i| i as f64 * 0.15e-15).collect();
        let mut density = vec![0.0; 20];
        for s in &samples {
            let k = ((s / 0.15e-15) as usize).min(19);
            density[k] += 1.0 / (400.0 * 0.15e-15);
        }
        let kde_x: Vec<f64> = (0..200).map(|i| i as f64 * 0.015e-15).collect();
        let kde_y: Vec<f64> = kde_x
            .iter()
            .map(|x| {
                let z = (x - 1.5e-15) / 0.5e-15;
                (-0.5 * z * z).exp() / (0.5e-15 * (2.0 * std::f64::consts::PI).sqrt())
            })
            .collect();
        let marks = vec![
            Mark {
                label: "A".into(),
                x: 0.8e-15,
            },
            Mark {
                label: "B".into(),
                x: 0.85e-15,
            },
            Mark {
                label: "C".into(),
                x: 2.2e-15,
            },
        ];
        (edges, density, kde_x, kde_y, samples, marks)
    }

    #[test]
    fn pdf_typical() {
        let (e, d, kx, ky, s, m) = pdf_data();
        let svg = pdf_figure(&e, &d, &kx, &ky, &s, &m, "mean wear rate W̄ [mm³/s]");
        check(&svg);
        assert!(
            has_text(&svg, "mean wear rate W̄ [mm³/s] (×10⁻¹⁵)"),
            "{:?}",
            texts(&svg)
        );
        assert!(
            has_text(&svg, "probability density [1/(mm³/s)] (×10¹⁵)"),
            "{:?}",
            texts(&svg)
        );
        for t in [
            "A",
            "B",
            "C",
            "histogram (density)",
            "smoothed density (KDE)",
        ] {
            assert!(has_text(&svg, t), "missing {t}");
        }
        assert_eq!(
            svg,
            pdf_figure(&e, &d, &kx, &ky, &s, &m, "mean wear rate W̄ [mm³/s]")
        );
        assert!(!is_no_data(&svg));
    }

    #[test]
    fn pdf_empty_and_nan() {
        let svg = pdf_figure(&[], &[], &[], &[], &[], &[], "W̄ [mm³/s]");
        check(&svg);
        assert!(is_no_data(&svg));
        let nan = f64::NAN;
        let inf = f64::INFINITY;
        let svg = pdf_figure(
            &[nan, inf],
            &[nan],
            &[nan],
            &[inf],
            &[nan, -inf],
            &[],
            "W̄ [mm³/s]",
        );
        check(&svg);
        assert!(is_no_data(&svg));
        // partly NaN: still drawn, no NaN printed
        let svg = pdf_figure(
            &[0.0, 1.0, nan, 3.0],
            &[0.5, nan, 0.2],
            &[0.0, nan, 2.0, 3.0],
            &[0.1, 0.3, inf, 0.2],
            &[0.5, nan, 2.5],
            &[
                Mark {
                    label: "A".into(),
                    x: nan,
                },
                Mark {
                    label: "B".into(),
                    x: 1.5,
                },
            ],
            "x [mm]",
        );
        check(&svg);
        assert!(!is_no_data(&svg));
        assert!(has_text(&svg, "probability density [1/mm]"));
        assert_eq!(density_label("W̄ (mW)"), "probability density (1/mW)");
        assert_eq!(
            density_label("e = sqrt(x² + y²) (mm)"),
            "probability density (1/mm)"
        );
        assert_eq!(
            density_label("sqrt(x)"),
            "probability density (1/unit of x)"
        );
        assert_eq!(density_label("y"), "probability density (1/unit of x)");
        assert_eq!(
            density_label("ratio [-]"),
            "probability density (1/unit of x)"
        );
        assert_eq!(
            density_label("a [mm (b)]"),
            "probability density [1/(mm (b))]"
        );
        assert!(has_text(&svg, "B"));
        assert!(!has_text(&svg, "A"));
        // a single sample (degenerate range)
        let svg = pdf_figure(&[], &[], &[], &[], &[2.0], &[], "x [-]");
        check(&svg);
        assert!(!is_no_data(&svg));
    }
}
