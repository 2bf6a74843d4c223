//! The probability-density figure: histogram, KDE curve, rug and labelled marks.

use std::collections::BTreeMap;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::Mark;
use super::axis::{Axis, Margins, build_chart, data_range, merge, ok, pad_range, plot_rect};
use super::legend::{Entry, Header, Sym, dashed_vline};
use super::style::{
    FIG_H, FIG_W, INK, KI, MARK_PX, OI_SKY, OI_VERMILLION, PAPER, bold, solid, solid_stroke,
    stroke, text_style, text_w,
};
use super::svg::{Area, DynResult, clean_label, dedup_pixels, no_data, render, runs};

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

/// What a pdf figure draws: a histogram (`edges` has one more entry than `density`: bar
/// `i` spans `edges[i]..edges[i+1]`), a KDE curve (`grid` and `kde` paired) and the
/// samples' rug.
#[derive(Debug, Clone, Copy)]
pub struct PdfData<'a> {
    /// Histogram bin edges.
    pub edges: &'a [f64],
    /// Histogram density per bin.
    pub density: &'a [f64],
    /// KDE grid.
    pub grid: &'a [f64],
    /// KDE density at each grid point.
    pub kde: &'a [f64],
    /// The samples (one rug tick each).
    pub samples: &'a [f64],
    /// The legend's words for the ticks: what a tick is ("samples (one tick each)").
    pub rug: &'a str,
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
    let data = PdfData {
        edges,
        density,
        grid: kde_x,
        kde: kde_y,
        samples,
        rug: "samples (one tick each)",
    };
    pdf_figure_with(&data, marks, "marked values", x_label)
}

/// The drawable parts of a pdf figure: finite bars, KDE runs, rug values and marks
/// (labels cleaned, ascending x).
struct Prepared {
    bars: Vec<(f64, f64, f64)>,
    kde: Vec<Vec<(f64, f64)>>,
    rug: Vec<f64>,
    marks: Vec<Mark>,
}

impl Prepared {
    fn of(d: &PdfData, marks: &[Mark]) -> Prepared {
        let nb = d.edges.len().saturating_sub(1).min(d.density.len());
        let bars = (0..nb)
            .filter_map(|i| {
                let (a, b, v) = (d.edges[i], d.edges[i + 1], d.density[i]);
                (ok(a) && ok(b) && ok(v) && a != b).then(|| (a.min(b), a.max(b), v.max(0.0)))
            })
            .collect();
        let kde = runs(
            d.grid
                .iter()
                .zip(d.kde)
                .map(|(&x, &y)| (ok(x) && ok(y)).then_some((x, y))),
        );
        let mut marks: Vec<Mark> = marks
            .iter()
            .filter(|m| ok(m.x))
            .map(|m| Mark {
                label: clean_label(m.label.trim()),
                x: m.x,
            })
            .collect();
        marks.sort_by(|a, b| a.x.total_cmp(&b.x));
        Prepared {
            bars,
            kde,
            rug: d.samples.iter().copied().filter(|v| ok(*v)).collect(),
            marks,
        }
    }

    /// The axes: x over everything drawn (padded 3 %), y from 0 to the highest bar or
    /// curve with headroom for the marks' labels.
    fn axes(&self, x_label: &str) -> (Axis, Axis) {
        let xr = [
            data_range(self.bars.iter().flat_map(|b| [b.0, b.1])),
            data_range(self.kde.iter().flatten().map(|p| p.0)),
            data_range(self.rug.iter().copied()),
            data_range(self.marks.iter().map(|m| m.x)),
        ]
        .into_iter()
        .fold(None, merge)
        .unwrap_or((0.0, 1.0));
        let (x0, x1) = pad_range(xr, 0.03);
        let ymax = data_range(
            self.bars
                .iter()
                .map(|b| b.2)
                .chain(self.kde.iter().flatten().map(|p| p.1)),
        )
        .map(|r| r.1)
        .filter(|m| *m > 0.0)
        .unwrap_or(1.0);
        let headroom = if self.marks.is_empty() { 1.08 } else { 1.2 };
        (
            Axis::linear(x0, x1, 7, x_label),
            Axis::linear(0.0, ymax * headroom, 5, &density_label(x_label)),
        )
    }

    /// The legend: one entry per part drawn.
    fn entries(&self, marks_legend: &str, rug_legend: &str) -> Vec<Entry> {
        let mut entries = Vec::new();
        if !self.bars.is_empty() {
            entries.push(Entry::new(Sym::Swatch(OI_SKY, 0.6), "histogram (density)"));
        }
        if !self.kde.is_empty() {
            entries.push(Entry::new(
                Sym::Line(OI_VERMILLION),
                "smoothed density (KDE)",
            ));
        }
        if !self.rug.is_empty() {
            entries.push(Entry::new(Sym::Rug, rug_legend));
        }
        if !self.marks.is_empty() {
            entries.push(Entry::new(Sym::Dash, marks_legend));
        }
        entries
    }
}

/// [`pdf_figure`] with the legend's words for the marks (`representative samples`, …).
pub fn pdf_figure_with(
    data: &PdfData,
    marks: &[Mark],
    marks_legend: &str,
    x_label: &str,
) -> String {
    let aria = format!("Probability density of {}", x_label.trim());
    let p = Prepared::of(data, marks);
    if p.bars.is_empty() && p.kde.is_empty() && p.rug.is_empty() {
        return no_data(FIG_W, FIG_H, &aria);
    }
    let (x, y) = p.axes(x_label);
    let header = Header::new("", p.entries(marks_legend, data.rug), FIG_W);
    render(FIG_W, FIG_H, &aria, |root| {
        header.draw(root, FIG_W)?;
        let (_, body) = root.split_vertically(header.height);
        let mut chart = build_chart(&body, &x, &y, Margins::for_axes(&x), y.y_area())?;
        chart.draw_series(
            p.bars
                .iter()
                .map(|&(a, b, d)| Rectangle::new([(a, 0.0), (b, d)], solid(OI_SKY, 0.6))),
        )?;
        chart.draw_series(
            p.bars
                .iter()
                .map(|&(a, b, d)| Rectangle::new([(a, 0.0), (b, d)], stroke(PAPER, 1.0, 1))),
        )?;
        for run in &p.kde {
            let pts = dedup_pixels(&chart, run);
            chart.draw_series(LineSeries::new(pts, stroke(OI_VERMILLION, 1.0, 2)))?;
        }
        // rug: one tick per occupied pixel column
        let mut cols: BTreeMap<i32, f64> = BTreeMap::new();
        for &v in &p.rug {
            cols.entry(chart.backend_coord(&(v, 0.0)).0).or_insert(v);
        }
        let (_, py0, _, py1) = plot_rect(&chart);
        let rug_h = ((py1 - py0) / 22).max(5 * KI);
        for (&cx, _) in cols.iter() {
            root.draw(&PathElement::new(
                vec![(cx, py1 - 1), (cx, py1 - 1 - rug_h)],
                solid_stroke(INK, 0.6, 1),
            ))?;
        }
        let xs: Vec<i32> = p
            .marks
            .iter()
            .map(|mk| chart.backend_coord(&(mk.x, 0.0)).0)
            .collect();
        draw_marks(root, &p.marks, &xs, plot_rect(&chart))
    })
}

/// The marks: a dashed line at each (`xs`: their pixel columns) and its bold label,
/// staggered on up to three levels when labels would touch, on the side of the line
/// where it fits in the plot (`rect`: its pixels, left, top, right, bottom).
fn draw_marks(
    root: &Area<'_>,
    marks: &[Mark],
    xs: &[i32],
    rect: (i32, i32, i32, i32),
) -> DynResult<()> {
    let (_, py0, px1, py1) = rect;
    let mut level_right: Vec<i32> = vec![i32::MIN; 3];
    for (mk, &cx) in marks.iter().zip(xs) {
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
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::figures::testutil::{check, has_text, is_no_data, lcg, texts};

    type Data = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<Mark>);

    fn pdf_data() -> Data {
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
