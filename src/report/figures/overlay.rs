//! The comparison figure of `wearwork compare`: the pdfs (KDE curves) of one case in two
//! runs overlaid on one axis, each run's median as a dashed line in its colour.

use plotters::prelude::*;

use super::axis::{Axis, Margins, build_chart, data_range, merge, ok, pad_range, plot_rect};
use super::legend::{Entry, Header, Sym, dashed_vline};
use super::style::{FIG_H, FIG_W, OI_BLUE, OI_VERMILLION, stroke};
use super::svg::{dedup_pixels, no_data, render, runs};

/// One run's curve on the overlay figure.
#[derive(Debug, Clone, Copy)]
pub struct OverlayCurve<'a> {
    /// The legend's words for the run ("A: reports/x").
    pub label: &'a str,
    /// KDE grid (the figure's x unit).
    pub x: &'a [f64],
    /// Density at each grid point.
    pub y: &'a [f64],
    /// The run's median (dashed line), if finite.
    pub median: f64,
}

/// The pdfs of two runs overlaid: A in blue, B in vermillion; the y axis is the density in
/// 1/(unit of `x_label`). Non-finite points break a curve; both empty gives "no data".
pub fn overlay_figure(a: OverlayCurve, b: OverlayCurve, x_label: &str) -> String {
    let aria = format!("Probability density of {} in two runs", x_label.trim());
    let curve = |c: &OverlayCurve| -> Vec<Vec<(f64, f64)>> {
        runs(
            c.x.iter()
                .zip(c.y)
                .map(|(&x, &y)| (ok(x) && ok(y)).then_some((x, y.max(0.0)))),
        )
    };
    let (ca, cb) = (curve(&a), curve(&b));
    if ca.is_empty() && cb.is_empty() {
        return no_data(FIG_W, FIG_H, &aria);
    }
    let medians: Vec<(f64, RGBColor)> = [(a.median, OI_BLUE), (b.median, OI_VERMILLION)]
        .into_iter()
        .filter(|(m, _)| ok(*m))
        .collect();
    let xr = [
        data_range(ca.iter().flatten().map(|p| p.0)),
        data_range(cb.iter().flatten().map(|p| p.0)),
        data_range(medians.iter().map(|m| m.0)),
    ]
    .into_iter()
    .fold(None, merge)
    .unwrap_or((0.0, 1.0));
    let (x0, x1) = pad_range(xr, 0.03);
    let ymax = data_range(ca.iter().chain(&cb).flatten().map(|p| p.1))
        .map(|r| r.1)
        .filter(|m| *m > 0.0)
        .unwrap_or(1.0);
    let unit = x_label
        .rsplit_once('(')
        .and_then(|(_, u)| u.strip_suffix(')'))
        .filter(|u| !u.is_empty());
    let y_label = match unit {
        Some(u) => format!("probability density (1/{u})"),
        None => "probability density (1/unit of x)".to_string(),
    };
    let xa = Axis::linear(x0, x1, 7, x_label);
    let ya = Axis::linear(0.0, ymax * 1.1, 5, &y_label);
    let mut entries = Vec::new();
    if !ca.is_empty() {
        entries.push(Entry::new(Sym::Line(OI_BLUE), a.label));
    }
    if !cb.is_empty() {
        entries.push(Entry::new(Sym::Line(OI_VERMILLION), b.label));
    }
    if !medians.is_empty() {
        entries.push(Entry::new(Sym::Dash, "median of each run"));
    }
    let header = Header::new("", entries, FIG_W);
    render(FIG_W, FIG_H, &aria, |root| {
        header.draw(root, FIG_W)?;
        let (_, body) = root.split_vertically(header.height);
        let mut chart = build_chart(&body, &xa, &ya, Margins::for_axes(&xa), ya.y_area())?;
        for (c, colour) in [(&ca, OI_BLUE), (&cb, OI_VERMILLION)] {
            for run in c.iter() {
                let pts = dedup_pixels(&chart, run);
                chart.draw_series(LineSeries::new(pts, stroke(colour, 1.0, 2)))?;
            }
        }
        let (_, py0, _, py1) = plot_rect(&chart);
        for (m, colour) in &medians {
            let cx = chart.backend_coord(&(*m, 0.0)).0;
            dashed_vline(root, cx, py0, py1, *colour)?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::figures::testutil::{check, has_text, is_no_data};

    #[test]
    fn overlay_typical_and_edges() {
        let x: Vec<f64> = (0..200).map(|i| i as f64 * 0.1).collect();
        let ya: Vec<f64> = x.iter().map(|v| (-(v - 8.0) * (v - 8.0)).exp()).collect();
        let yb: Vec<f64> = x.iter().map(|v| (-(v - 11.0) * (v - 11.0)).exp()).collect();
        let a = OverlayCurve {
            label: "A: reports/one",
            x: &x,
            y: &ya,
            median: 8.0,
        };
        let b = OverlayCurve {
            label: "B: reports/two",
            x: &x,
            y: &yb,
            median: 11.0,
        };
        let svg = overlay_figure(a, b, "W̄ (mW)");
        check(&svg);
        for t in [
            "A: reports/one",
            "B: reports/two",
            "median of each run",
            "W̄ (mW)",
        ] {
            assert!(has_text(&svg, t), "missing {t}");
        }
        assert!(has_text(&svg, "probability density (1/mW)"));
        assert_eq!(svg, overlay_figure(a, b, "W̄ (mW)"));
        let empty = OverlayCurve {
            label: "A",
            x: &[],
            y: &[],
            median: f64::NAN,
        };
        let svg = overlay_figure(empty, empty, "W̄ (mW)");
        check(&svg);
        assert!(is_no_data(&svg));
        // one run only, NaN inside: drawn, no NaN printed
        let yn: Vec<f64> = ya
            .iter()
            .enumerate()
            .map(|(i, v)| if i == 50 { f64::NAN } else { *v })
            .collect();
        let one = OverlayCurve {
            label: "A",
            x: &x,
            y: &yn,
            median: f64::INFINITY,
        };
        let svg = overlay_figure(one, empty, "x");
        check(&svg);
        assert!(!is_no_data(&svg) && !svg.contains("NaN"));
        assert!(has_text(&svg, "probability density (1/unit of x)"));
    }
}
