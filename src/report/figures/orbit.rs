//! The orbit figure: the tube trajectory inside the support's outline (the clearance
//! circle of a ring, the two lines of flat bars, the polygon of lands), equal scales.

use plotters::prelude::*;

use crate::dynamics::params::Shape;

use super::axis::{Axis, Margins, build_chart, data_range, merge, ok, pad_range};
use super::legend::{Entry, Header, Sym};
use super::style::{K, KI, OI_BLUE, OI_VERMILLION, ORBIT_SIZE, stroke};
use super::svg::{dedup_pixels, no_data, render, runs};

/// Tube orbit inside the clearance circle: the trajectory (ux, uy) in mm and
/// the circle of radius `clearance_mm` centred at (cx_mm, cy_mm), with equal
/// scales on both axes (400×400). A non-finite or non-positive clearance, or
/// a non-finite centre, leaves the circle out.
pub fn orbit_figure(
    ux_mm: &[f64],
    uy_mm: &[f64],
    cx_mm: f64,
    cy_mm: f64,
    clearance_mm: f64,
    title: &str,
) -> String {
    orbit_figure_of(
        ux_mm,
        uy_mm,
        (cx_mm, cy_mm),
        clearance_mm,
        Shape::Ring,
        title,
    )
}

/// The outline of a support centred at `c` (mm) whose faces the tube's centre line
/// reaches at `clearance` (mm), as polylines (docs/MODEL.md §2.3): a ring's circle of
/// radius c (361 points); flat bars' two lines r·n = c and r·(−n) = c, each drawn
/// across the orbit's extent along the bars (`reach`: the orbit's largest distance
/// from the centre, mm); lands' closed polygon of N faces r·n_k = c (inscribed radius
/// c, the corners between faces k and k+1 at c / cos(π/N)). The normals are
/// [`Shape::normals`]'s.
pub fn support_outline(
    shape: &Shape,
    (cx, cy): (f64, f64),
    clearance: f64,
    reach: f64,
) -> Vec<Vec<(f64, f64)>> {
    let c = clearance;
    match *shape {
        Shape::Ring => vec![
            (0..=360)
                .map(|k| {
                    let a = (k as f64).to_radians();
                    (cx + c * a.cos(), cy + c * a.sin())
                })
                .collect(),
        ],
        Shape::FlatBars { .. } => {
            // along each bar: its tangent t = (−n_y, n_x), as far as the orbit goes
            let half = reach.max(2.0 * c) * 1.1;
            shape
                .normals()
                .into_iter()
                .map(|(nx, ny)| {
                    let (px, py) = (cx + c * nx, cy + c * ny);
                    vec![
                        (px + half * ny, py - half * nx),
                        (px - half * ny, py + half * nx),
                    ]
                })
                .collect()
        }
        Shape::Lands { n, .. } => {
            let normals = shape.normals();
            let corner = c / (std::f64::consts::PI / n as f64).cos();
            // the corner between land k and land k+1 lies on their bisector
            let mut poly: Vec<(f64, f64)> = (0..n)
                .map(|k| {
                    let (a, b) = (normals[k], normals[(k + 1) % n]);
                    let (bx, by) = (a.0 + b.0, a.1 + b.1);
                    let l = bx.hypot(by);
                    (cx + corner * bx / l, cy + corner * by / l)
                })
                .collect();
            poly.push(poly[0]);
            vec![poly]
        }
    }
}

/// The legend's words for a support's outline.
fn outline_words(shape: &Shape) -> String {
    match *shape {
        Shape::Ring => "clearance circle".to_string(),
        Shape::FlatBars { .. } => "flat bars (at c = g/2 each side)".to_string(),
        Shape::Lands { n, .. } => format!("{n} lands (inscribed radius c = g/2)"),
    }
}

/// [`orbit_figure`] against a support of any shape ([`support_outline`]): the orbit
/// (ux, uy) in mm and the support centred at `centre_mm` whose faces the tube reaches at
/// `clearance_mm`. A non-finite or non-positive clearance, or a non-finite centre, leaves
/// the outline out.
pub fn orbit_figure_of(
    ux_mm: &[f64],
    uy_mm: &[f64],
    centre_mm: (f64, f64),
    clearance_mm: f64,
    shape: Shape,
    title: &str,
) -> String {
    let (cx_mm, cy_mm) = centre_mm;
    let (w, h) = (ORBIT_SIZE, ORBIT_SIZE);
    let aria = if title.trim().is_empty() {
        "Tube orbit inside the clearance circle".to_string()
    } else {
        title.trim().to_string()
    };
    let path = runs(
        ux_mm
            .iter()
            .zip(uy_mm)
            .map(|(&x, &y)| (ok(x) && ok(y)).then_some((x, y))),
    );
    if path.is_empty() {
        return no_data(w, h, title);
    }
    let reach = path
        .iter()
        .flatten()
        .map(|p| (p.0 - cx_mm).hypot(p.1 - cy_mm))
        .filter(|d| d.is_finite())
        .fold(0.0, f64::max);
    let circle: Option<Vec<Vec<(f64, f64)>>> =
        (ok(cx_mm) && ok(cy_mm) && ok(clearance_mm) && clearance_mm > 0.0)
            .then(|| support_outline(&shape, (cx_mm, cy_mm), clearance_mm, reach));
    let xr = merge(
        data_range(path.iter().flatten().map(|p| p.0)),
        circle
            .as_ref()
            .and_then(|c| data_range(c.iter().flatten().map(|p| p.0))),
    );
    let yr = merge(
        data_range(path.iter().flatten().map(|p| p.1)),
        circle
            .as_ref()
            .and_then(|c| data_range(c.iter().flatten().map(|p| p.1))),
    );
    let (Some(xr), Some(yr)) = (xr, yr) else {
        return no_data(w, h, title);
    };
    let (xr, yr) = (pad_range(xr, 0.05), pad_range(yr, 0.05));

    let mut entries = vec![Entry::new(Sym::Line(OI_BLUE), "tube orbit")];
    if circle.is_some() {
        let sym = if shape == Shape::Ring {
            Sym::Circle(OI_VERMILLION)
        } else {
            Sym::Line(OI_VERMILLION)
        };
        entries.push(Entry::new(sym, outline_words(&shape)));
    }
    let header = Header::new(title, entries, w);
    let body_h = h - header.height.min(h - 100 * K);
    let x_desc = "horizontal displacement u_x (mm)";
    let y_desc = "vertical displacement u_y (mm)";

    // Equal scales: widen the shorter range so that mm per pixel is the same on
    // both axes. The y label area depends on the tick labels, which depend on
    // the range, so settle it in two passes (the area never shrinks).
    let equalise = |y_area: u32| {
        let probe_x = Axis::linear(xr.0, xr.1, 5, x_desc);
        let m = Margins::for_axes(&probe_x);
        let pw = w.saturating_sub(m.left + m.right + y_area).max(10 * K) as f64;
        let ph = body_h
            .saturating_sub(m.top + m.bottom + probe_x.x_area())
            .max(10 * K) as f64;
        let scale = ((xr.1 - xr.0) / pw).max((yr.1 - yr.0) / ph);
        let (cx, cy) = (0.5 * (xr.0 + xr.1), 0.5 * (yr.0 + yr.1));
        let (hx, hy) = (0.5 * scale * pw, 0.5 * scale * ph);
        let xa = Axis::linear(cx - hx, cx + hx, 5, x_desc);
        let ya = Axis::linear(cy - hy, cy + hy, 5, y_desc);
        let m2 = Margins::for_axes(&xa);
        (xa, ya, m2, m)
    };
    let mut y_area = 60 * K;
    let (mut xa, mut ya, mut m2, mut m) = equalise(y_area);
    for _ in 0..2 {
        if ya.y_area() > y_area || m2.right != m.right {
            y_area = y_area.max(ya.y_area());
            (xa, ya, m2, m) = equalise(y_area);
        }
    }
    let _ = m2;

    render(w, h, &aria, |root| {
        header.draw(root, w)?;
        let (_, body) = root.split_vertically(h - body_h);
        let mut chart = build_chart(&body, &xa, &ya, m, y_area)?;
        if let Some(lines) = &circle {
            for c in lines {
                chart.draw_series(LineSeries::new(c.clone(), stroke(OI_VERMILLION, 1.0, 2)))?;
            }
            // centre cross
            let (px, py) = chart.backend_coord(&(cx_mm, cy_mm));
            let d = 5 * KI;
            for (a, b) in [((px - d, py), (px + d, py)), ((px, py - d), (px, py + d))] {
                root.draw(&PathElement::new(vec![a, b], stroke(OI_VERMILLION, 1.0, 1)))?;
            }
        }
        for run in &path {
            let pts = dedup_pixels(&chart, run);
            chart.draw_series(LineSeries::new(pts, stroke(OI_BLUE, 0.85, 1)))?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::figures::testutil::{attributes, check, has_text, is_no_data};

    fn orbit_data() -> (Vec<f64>, Vec<f64>) {
        let n = 3000;
        let ux = (0..n)
            .map(|i| {
                let t = i as f64 * 0.01;
                0.15 + 0.3 * (t * 3.0).cos() * (0.2 * t).sin()
            })
            .collect();
        let uy = (0..n)
            .map(|i| {
                let t = i as f64 * 0.01;
                -0.05 + 0.1 * (t * 3.0).sin()
            })
            .collect();
        (ux, uy)
    }

    /// Bounding box (w, h) of the polyline with the most points.
    fn longest_polyline_bbox(svg: &str) -> (f64, f64) {
        let mut best: Vec<(f64, f64)> = Vec::new();
        for (k, v) in attributes(svg) {
            if k == "points" {
                let pts: Vec<(f64, f64)> = v
                    .split(' ')
                    .filter(|p| !p.is_empty())
                    .map(|p| {
                        let (a, b) = p.split_once(',').unwrap();
                        (a.parse().unwrap(), b.parse().unwrap())
                    })
                    .collect();
                if pts.len() > best.len() {
                    best = pts;
                }
            }
        }
        let (x0, x1) = best
            .iter()
            .fold((f64::MAX, f64::MIN), |a, p| (a.0.min(p.0), a.1.max(p.0)));
        let (y0, y1) = best
            .iter()
            .fold((f64::MAX, f64::MIN), |a, p| (a.0.min(p.1), a.1.max(p.1)));
        (x1 - x0, y1 - y0)
    }

    #[test]
    fn orbit_typical_equal_scale() {
        let (ux, uy) = orbit_data();
        let svg = orbit_figure(&ux, &uy, 0.1, 0.0, 0.5, "Orbit, case A");
        check(&svg);
        assert!(svg.contains("viewBox=\"0 0 800 800\""));
        assert!(svg.contains("max-width:400px;"));
        assert!(has_text(&svg, "horizontal displacement u_x (mm)"));
        assert!(has_text(&svg, "vertical displacement u_y (mm)"));
        assert!(has_text(&svg, "Orbit, case A"));
        assert!(has_text(&svg, "tube orbit") && has_text(&svg, "clearance circle"));
        // the circle (361 points, longest polyline after pixel dedup of the
        // orbit? not necessarily) — check it directly: draw only a circle
        let svg2 = orbit_figure(&[0.1], &[0.0], 0.1, 0.0, 0.5, "");
        check(&svg2);
        let (w, h) = longest_polyline_bbox(&svg2);
        assert!((w - h).abs() <= 3.0, "circle bbox {w}×{h}");
        assert_eq!(svg, orbit_figure(&ux, &uy, 0.1, 0.0, 0.5, "Orbit, case A"));
    }

    #[test]
    fn orbit_edge_cases() {
        let svg = orbit_figure(&[], &[], 0.0, 0.0, 1.0, "Orbit");
        check(&svg);
        assert!(is_no_data(&svg));
        assert!(has_text(&svg, "Orbit"));
        let nan = f64::NAN;
        let svg = orbit_figure(
            &[0.0, nan, 0.2, 0.3],
            &[0.0, 0.1, nan, 0.3],
            nan,
            0.0,
            1.0,
            "",
        );
        check(&svg);
        assert!(!has_text(&svg, "clearance circle"));
        assert!(has_text(&svg, "tube orbit"));
        let svg = orbit_figure(&[0.0, 0.2], &[0.0, 0.1], 0.0, 0.0, -1.0, "t");
        check(&svg);
        // a wide, flat orbit with a tiny clearance keeps equal scales
        let ux: Vec<f64> = (0..100).map(|i| i as f64 * 10.0).collect();
        let uy = vec![0.0; 100];
        let svg = orbit_figure(&ux, &uy, 500.0, 0.0, 1e-3, "");
        check(&svg);
    }

    /// Flat bars are two parallel lines at distance c on either side of the centre,
    /// along the bars' length (perpendicular to their normal); lands are a closed polygon
    /// of N faces, each at distance c from the centre; a ring stays its circle.
    #[test]
    fn the_outline_is_the_supports_shape() {
        let c = 0.5;
        let centre = (0.1, -0.2);
        let th = 30f64.to_radians();
        let bars = support_outline(&Shape::FlatBars { angle_rad: th }, centre, c, 2.0);
        assert_eq!(bars.len(), 2);
        let n = (th.cos(), th.sin());
        for (line, sign) in bars.iter().zip([1.0, -1.0]) {
            assert_eq!(line.len(), 2);
            for p in line {
                let d = (p.0 - centre.0) * n.0 + (p.1 - centre.1) * n.1;
                assert!((d - sign * c).abs() < 1e-12, "{d}");
            }
            // as long as the orbit's reach, both ways
            let len = (line[0].0 - line[1].0).hypot(line[0].1 - line[1].1);
            assert!(len >= 4.0, "{len}");
        }
        for k in [3usize, 4, 7] {
            let shape = Shape::Lands {
                n: k,
                angle_rad: th,
            };
            let poly = &support_outline(&shape, centre, c, 2.0)[0];
            assert_eq!(poly.len(), k + 1);
            assert_eq!(poly[0], poly[k], "closed");
            // each side j lies on face r·n_j = c (the corners of lands j−1, j and j, j+1)
            for (j, nj) in shape.normals().iter().enumerate() {
                for p in [poly[(j + k - 1) % k], poly[j]] {
                    let d = (p.0 - centre.0) * nj.0 + (p.1 - centre.1) * nj.1;
                    assert!((d - c).abs() < 1e-12, "land {j} of {k}: {d}");
                }
            }
        }
        let ring = &support_outline(&Shape::Ring, centre, c, 2.0)[0];
        assert_eq!(ring.len(), 361);
        assert!(
            ring.iter()
                .all(|p| ((p.0 - centre.0).hypot(p.1 - centre.1) - c).abs() < 1e-12)
        );
    }

    /// The figure draws the shape it is given and names it; a ring's figure is the
    /// historical one.
    #[test]
    fn the_figure_draws_bars_and_lands() {
        let (ux, uy) = orbit_data();
        let ring = orbit_figure_of(&ux, &uy, (0.1, 0.0), 0.5, Shape::Ring, "o");
        assert_eq!(ring, orbit_figure(&ux, &uy, 0.1, 0.0, 0.5, "o"));
        let bars = orbit_figure_of(
            &ux,
            &uy,
            (0.1, 0.0),
            0.5,
            Shape::FlatBars { angle_rad: 0.0 },
            "o",
        );
        check(&bars);
        assert!(
            has_text(&bars, "flat bars (at c = g/2 each side)"),
            "{bars}"
        );
        assert!(!has_text(&bars, "clearance circle"));
        let polylines = |svg: &str| {
            attributes(svg)
                .into_iter()
                .filter(|(k, v)| {
                    *k == "points" && v.split(' ').filter(|p| !p.is_empty()).count() == 2
                })
                .count()
        };
        // (the centre cross is two segments in both figures)
        assert_eq!(
            polylines(&bars),
            polylines(&ring) + 2,
            "two bars, one segment each"
        );
        let lands = orbit_figure_of(
            &ux,
            &uy,
            (0.1, 0.0),
            0.5,
            Shape::Lands {
                n: 3,
                angle_rad: 0.0,
            },
            "o",
        );
        check(&lands);
        assert!(has_text(&lands, "3 lands (inscribed radius c = g/2)"));
        let four = attributes(&lands)
            .into_iter()
            .any(|(k, v)| k == "points" && v.split(' ').filter(|p| !p.is_empty()).count() == 4);
        assert!(four, "a closed triangle of 4 points");
    }
}
