//! The time-series figure: one line, broken at non-finite points, thinned when long.

use plotters::prelude::*;

use super::axis::{Axis, Margins, build_chart, data_range, ok, pad_range};
use super::legend::Header;
use super::style::{FIG_H, FIG_W, K, MUTED, OI_BLUE, fill, stroke};
use super::svg::{decimate, no_data, render, runs};

/// A time series, e.g. F_n(t) over a few drive cycles. Non-finite points
/// break the line; long series are thinned to a per-pixel min/max envelope.
pub fn series_figure(t: &[f64], y: &[f64], x_label: &str, y_label: &str, title: &str) -> String {
    let aria = if title.trim().is_empty() {
        format!("{} versus {}", y_label.trim(), x_label.trim())
    } else {
        title.trim().to_string()
    };
    let path = runs(
        t.iter()
            .zip(y)
            .map(|(&a, &b)| (ok(a) && ok(b)).then_some((a, b))),
    );
    let xr = data_range(path.iter().flatten().map(|p| p.0));
    let yr = data_range(path.iter().flatten().map(|p| p.1));
    let (Some(xr), Some(yr)) = (xr, yr) else {
        return no_data(FIG_W, FIG_H, title);
    };
    let (x0, x1) = pad_range(xr, 0.0);
    let (y0, y1) = pad_range(yr, 0.06);
    let xa = Axis::linear(x0, x1, 7, x_label);
    let ya = Axis::linear(y0, y1, 5, y_label);
    let header = Header::new(title, Vec::new(), FIG_W);

    render(FIG_W, FIG_H, &aria, |root| {
        header.draw(root, FIG_W)?;
        let (_, body) = root.split_vertically(header.height);
        let mut chart = build_chart(&body, &xa, &ya, Margins::for_axes(&xa), ya.y_area())?;
        if ya.lo < 0.0 && ya.hi > 0.0 {
            chart.draw_series(LineSeries::new(
                vec![(xa.lo, 0.0), (xa.hi, 0.0)],
                stroke(MUTED, 0.7, 1),
            ))?;
        }
        for run in &path {
            let pts = decimate(&chart, run);
            if pts.len() == 1 {
                chart.draw_series(std::iter::once(Circle::new(
                    pts[0],
                    2 * K,
                    fill(OI_BLUE, 1.0),
                )))?;
            } else {
                chart.draw_series(LineSeries::new(pts, stroke(OI_BLUE, 1.0, 2)))?;
            }
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::figures::testutil::{check, has_text, is_no_data};

    #[test]
    fn series_typical_and_edges() {
        let t: Vec<f64> = (0..20000).map(|i| i as f64 * 1e-4).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|t| {
                (40.0 * t).sin().max(0.0) * 12.0
                    + if (t * 1000.0) as i64 % 97 == 0 {
                        30.0
                    } else {
                        0.0
                    }
            })
            .collect();
        let svg = series_figure(
            &t,
            &y,
            "time t [s]",
            "contact force F_n [N]",
            "Contact force, case B",
        );
        check(&svg);
        assert!(has_text(&svg, "time t [s]"));
        assert!(has_text(&svg, "contact force F_n [N]"));
        assert!(has_text(&svg, "Contact force, case B"));
        assert!(svg.len() < 200_000, "decimated: {} bytes", svg.len());
        assert_eq!(
            svg,
            series_figure(
                &t,
                &y,
                "time t [s]",
                "contact force F_n [N]",
                "Contact force, case B"
            )
        );

        let svg = series_figure(&[], &[], "t [s]", "F [N]", "empty");
        check(&svg);
        assert!(is_no_data(&svg));
        let svg = series_figure(
            &[0.0, 1.0, 2.0, 3.0],
            &[1.0, f64::NAN, 2.0, f64::NEG_INFINITY],
            "t [s]",
            "F [N]",
            "",
        );
        check(&svg);
        assert!(!is_no_data(&svg));
        let svg = series_figure(&[1.0], &[f64::NAN], "t [s]", "F [N]", "");
        assert!(is_no_data(&svg));
        // huge magnitudes are skipped, not overflowed
        let svg = series_figure(
            &[0.0, 1.0, 2.0],
            &[-1e308, 1e308, 1.0],
            "t [s]",
            "F [N]",
            "",
        );
        check(&svg);
    }
}
