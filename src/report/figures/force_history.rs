//! The force-history figure: a measured drive force's two components F_x(t) and F_y(t)
//! on one time axis (a replayed record over one period, or over the record's span), each
//! line broken at non-finite points and thinned when long.

use plotters::prelude::*;

use super::axis::{Axis, Margins, build_chart, data_range, ok, pad_range};
use super::legend::{Entry, Header, Sym};
use super::style::{FIG_H, FIG_W, MUTED, OI_BLUE, OI_VERMILLION, stroke};
use super::svg::{decimate, no_data, render, runs};

/// F_x(t) and F_y(t) (N) at the times `t` (s), one line each (blue and vermillion), with
/// the zero line.
pub fn force_history_figure(t: &[f64], fx: &[f64], fy: &[f64], title: &str) -> String {
    let path = |y: &[f64]| {
        runs(
            t.iter()
                .zip(y)
                .map(|(&a, &b)| (ok(a) && ok(b)).then_some((a, b))),
        )
    };
    let (px, py) = (path(fx), path(fy));
    let all = || px.iter().chain(&py).flatten();
    let (Some(xr), Some(yr)) = (
        data_range(all().map(|p| p.0)),
        data_range(all().map(|p| p.1)),
    ) else {
        return no_data(FIG_W, FIG_H, title);
    };
    let (x0, x1) = pad_range(xr, 0.0);
    let (y0, y1) = pad_range(yr, 0.06);
    let xa = Axis::linear(x0, x1, 7, "time t (s)");
    let ya = Axis::linear(y0, y1, 5, "drive force (N)");
    let header = Header::new(
        title,
        vec![
            Entry::new(Sym::Line(OI_BLUE), "F_x"),
            Entry::new(Sym::Line(OI_VERMILLION), "F_y"),
        ],
        FIG_W,
    );
    let aria = if title.trim().is_empty() {
        "drive force F_x and F_y versus time".to_string()
    } else {
        title.trim().to_string()
    };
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
        for (runs, colour) in [(&px, OI_BLUE), (&py, OI_VERMILLION)] {
            for run in runs {
                let pts = decimate(&chart, run);
                chart.draw_series(LineSeries::new(pts, stroke(colour, 1.0, 2)))?;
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
    fn force_history_typical_and_edges() {
        let t: Vec<f64> = (0..5000).map(|i| i as f64 * 1e-4).collect();
        let fx: Vec<f64> = t.iter().map(|t| 3.0 * (60.0 * t).cos()).collect();
        let fy: Vec<f64> = t.iter().map(|t| 2.0 * (60.0 * t).sin()).collect();
        let svg = force_history_figure(&t, &fx, &fy, "Measured drive force");
        check(&svg);
        for s in [
            "Measured drive force",
            "F_x",
            "F_y",
            "time t (s)",
            "drive force (N)",
        ] {
            assert!(has_text(&svg, s), "{s}");
        }
        assert_eq!(
            svg,
            force_history_figure(&t, &fx, &fy, "Measured drive force")
        );
        // both colours are drawn
        assert!(svg.contains("#0072B2") || svg.contains("#0072b2"));
        assert!(svg.contains("#D55E00") || svg.contains("#d55e00"));

        let svg = force_history_figure(&[], &[], &[], "empty");
        check(&svg);
        assert!(is_no_data(&svg));
        let nan = [f64::NAN, f64::NAN];
        let svg = force_history_figure(&[0.0, 1.0], &nan, &nan, "all NaN");
        assert!(is_no_data(&svg));
        // one component alone is drawn
        let svg = force_history_figure(&[0.0, 1.0, 2.0], &[1.0, -1.0, 1.0], &nan, "x only");
        check(&svg);
        assert!(!is_no_data(&svg));
    }
}
