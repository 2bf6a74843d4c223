//! The force-orbit figure: a periodic force's path (F_x, F_y) over one period, equal
//! scales on both axes (a harmonic drive's ellipse, or its multi-harmonic figure).

use plotters::prelude::*;

use super::axis::{Axis, Margins, build_chart, data_range, ok, pad_range};
use super::legend::{Entry, Header, Sym};
use super::style::{K, OI_BLUE, ORBIT_SIZE, stroke};
use super::svg::{dedup_pixels, no_data, render, runs};

/// The force path (`fx`, `fy`) (N) over one period, with the origin, equal scales
/// (400×400).
pub fn force_orbit_figure(fx: &[f64], fy: &[f64], title: &str) -> String {
    let (w, h) = (ORBIT_SIZE, ORBIT_SIZE);
    let path = runs(
        fx.iter()
            .zip(fy)
            .map(|(&a, &b)| (ok(a) && ok(b)).then_some((a, b))),
    );
    // equal scales: a square range around the origin holding the path
    let reach = path
        .iter()
        .flatten()
        .map(|p| p.0.abs().max(p.1.abs()))
        .fold(0.0, f64::max);
    let r = data_range(path.iter().flatten().map(|p| p.0.abs().max(p.1.abs())));
    if r.is_none() || reach <= 0.0 {
        return no_data(w, h, title);
    }
    let (lo, hi) = pad_range((-reach, reach), 0.05);
    let xa = Axis::linear(lo, hi, 5, "drive force F_x (N)");
    let ya = Axis::linear(lo, hi, 5, "drive force F_y (N)");
    let header = Header::new(
        title,
        vec![Entry::new(Sym::Line(OI_BLUE), "over one period")],
        w,
    );
    let body_h = h - header.height.min(h - 100 * K);
    render(w, h, title.trim(), |root| {
        header.draw(root, w)?;
        let (_, body) = root.split_vertically(h - body_h);
        let mut chart = build_chart(&body, &xa, &ya, Margins::for_axes(&xa), ya.y_area())?;
        for run in &path {
            let pts = dedup_pixels(&chart, run);
            chart.draw_series(LineSeries::new(pts, stroke(OI_BLUE, 1.0, 2)))?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::figures::testutil::{check, has_text, is_no_data};

    #[test]
    fn force_orbit_typical_and_edges() {
        let n = 256;
        let (fx, fy): (Vec<f64>, Vec<f64>) = (0..=n)
            .map(|i| {
                let t = std::f64::consts::TAU * i as f64 / n as f64;
                (3.0 * t.cos(), 1.5 * (t + 0.4).cos())
            })
            .unzip();
        let svg = force_orbit_figure(&fx, &fy, "Drive force over one period");
        check(&svg);
        assert!(has_text(&svg, "drive force F_x (N)"));
        assert!(is_no_data(&force_orbit_figure(&[0.0], &[0.0], "")));
        assert!(is_no_data(&force_orbit_figure(&[f64::NAN], &[1.0], "")));
    }
}
