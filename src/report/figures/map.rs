//! The 2-D map figures: a value over two variables (cells coloured with a viridis-like map,
//! a colour bar) and a verdict over two variables (cells in one of the verdicts' discrete
//! colours, a legend naming each colour shown), both with labelled points.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::MapMark;
use super::axis::Chart;
use super::axis::{Axis, Margins, build_chart, data_range, ok, pad_range, plot_rect};
use super::legend::{Entry, Header, Sym};
use super::style::{
    DESC_PX, FIG_H, FIG_W, INK, K, KF, KI, MARK_PX, PAPER, TICK_PX, VERDICTS, bold, fill, stroke,
    text_style, text_w,
};
use super::svg::{Area, DynResult, clean_label, no_data, render};

/// Viridis-like sequential colour map (colour-blind safe), `t` in 0..=1.
fn viridis(t: f64) -> RGBColor {
    const ANCHORS: [(u8, u8, u8); 9] = [
        (0x44, 0x01, 0x54),
        (0x47, 0x2D, 0x7B),
        (0x3B, 0x52, 0x8B),
        (0x2C, 0x72, 0x8E),
        (0x21, 0x91, 0x8C),
        (0x28, 0xAE, 0x80),
        (0x5E, 0xC9, 0x62),
        (0xAD, 0xDC, 0x30),
        (0xFD, 0xE7, 0x25),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let f = t * (ANCHORS.len() - 1) as f64;
    let i = (f.floor() as usize).min(ANCHORS.len() - 2);
    let u = f - i as f64;
    let (a, b) = (ANCHORS[i], ANCHORS[i + 1]);
    let mix = |p: u8, q: u8| (p as f64 + (q as f64 - p as f64) * u).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Cell edges from cell centres (midpoints; the outer edges mirror the first
/// and last half-gaps). `None` unless the centres are finite and strictly
/// increasing.
fn cell_edges(c: &[f64]) -> Option<Vec<f64>> {
    if c.is_empty() || !c.iter().all(|v| ok(*v)) || !c.windows(2).all(|w| w[0] < w[1]) {
        return None;
    }
    if c.len() == 1 {
        let half = if c[0] != 0.0 { c[0].abs() * 0.05 } else { 0.5 };
        return Some(vec![c[0] - half, c[0] + half]);
    }
    let mut e = Vec::with_capacity(c.len() + 1);
    e.push(c[0] - 0.5 * (c[1] - c[0]));
    for w in c.windows(2) {
        e.push(0.5 * (w[0] + w[1]));
    }
    let n = c.len();
    e.push(c[n - 1] + 0.5 * (c[n - 1] - c[n - 2]));
    Some(e)
}

/// A 2-D map of a value over two axes (e.g. a suitability map): `x` and `y`
/// are cell centres (finite, strictly increasing), `z[j][i]` is the value at
/// (`x[i]`, `y[j]`). Cells with a non-finite value are left blank. A vertical
/// colour bar (viridis) labelled `z_label` sits on the right.
pub fn map_figure(
    x: &[f64],
    y: &[f64],
    z: &[Vec<f64>],
    x_label: &str,
    y_label: &str,
    z_label: &str,
    title: &str,
) -> String {
    map_figure_marked(x, y, z, x_label, y_label, z_label, title, &[], None)
}

/// [`map_figure`] with labelled points drawn on top (a ring and a bold label; points
/// outside the map's cells are drawn at its edge).
#[allow(clippy::too_many_arguments)]
pub fn map_figure_marked(
    x: &[f64],
    y: &[f64],
    z: &[Vec<f64>],
    x_label: &str,
    y_label: &str,
    z_label: &str,
    title: &str,
    marks: &[MapMark],
    z_range: Option<(f64, f64)>,
) -> String {
    let aria = if title.trim().is_empty() {
        format!(
            "Map of {} over {} and {}",
            z_label.trim(),
            x_label.trim(),
            y_label.trim()
        )
    } else {
        title.trim().to_string()
    };
    let (Some(xe), Some(ye)) = (cell_edges(x), cell_edges(y)) else {
        return no_data(FIG_W, FIG_H, title);
    };
    let cells: Vec<(usize, usize, f64)> = (0..y.len())
        .flat_map(|j| (0..x.len()).map(move |i| (i, j)))
        .filter_map(|(i, j)| {
            let v = z.get(j)?.get(i).copied()?;
            ok(v).then_some((i, j, v))
        })
        .collect();
    let Some(zr) = data_range(cells.iter().map(|c| c.2)) else {
        return no_data(FIG_W, FIG_H, title);
    };
    let (z0, z1) = match z_range {
        Some((a, b)) if a.is_finite() && b.is_finite() && b > a => (a.min(zr.0), b.max(zr.1)),
        _ if zr.1 > zr.0 => zr,
        _ => pad_range(zr, 0.0),
    };
    let za = Axis::linear(z0, z1, 5, z_label);
    let xa = Axis::linear(xe[0], xe[xe.len() - 1], 6, x_label);
    let ya = Axis::linear(ye[0], ye[ye.len() - 1], 5, y_label);
    let header = Header::new(title, Vec::new(), FIG_W);
    // room on the right for the colour bar, its tick labels and its label
    let bar_room = ((14.0 + 18.0 + 8.0 + 10.0 + DESC_PX * 1.5) * KF + za.max_label_w()).ceil();
    let mut m = Margins::for_axes(&xa);
    m.right = m.right.max(bar_room as u32 + 6 * K);

    render(FIG_W, FIG_H, &aria, |root| {
        header.draw(root, FIG_W)?;
        let (_, body) = root.split_vertically(header.height);
        let chart = build_chart(&body, &xa, &ya, m, ya.y_area())?;
        for &(i, j, v) in &cells {
            let t = (v - z0) / (z1 - z0);
            draw_cell(
                root,
                &chart,
                (xe[i], ye[j]),
                (xe[i + 1], ye[j + 1]),
                viridis(t),
            )?;
        }
        draw_marks(root, &chart, marks, &xe, &ye)?;
        // colour bar
        let (_, py0, px1, py1) = plot_rect(&chart);
        let bx = px1 + 14 * KI;
        let bw = 18 * KI;
        let steps = 48;
        let hpx = (py1 - py0).max(1) as f64;
        for k in 0..steps {
            let a = py1 - (hpx * k as f64 / steps as f64).round() as i32;
            let b = py1 - (hpx * (k + 1) as f64 / steps as f64).round() as i32;
            let t = (k as f64 + 0.5) / steps as f64;
            root.draw(&Rectangle::new(
                [(bx, b - 1), (bx + bw, a)],
                fill(viridis(t), 1.0),
            ))?;
        }
        root.draw(&Rectangle::new(
            [(bx, py0), (bx + bw, py1)],
            stroke(INK, 1.0, 1),
        ))?;
        for (t, l) in za.ticks.iter().zip(&za.labels) {
            let f = (t - z0) / (z1 - z0);
            if !(-1e-9..=1.0 + 1e-9).contains(&f) {
                continue;
            }
            let ty = py1 - (hpx * f).round() as i32;
            root.draw(&PathElement::new(
                vec![(bx + bw, ty), (bx + bw + 5 * KI, ty)],
                stroke(INK, 1.0, 1),
            ))?;
            let st = text_style(TICK_PX, INK, HPos::Left, VPos::Center);
            root.draw(&Text::new(l.clone(), (bx + bw + 8 * KI, ty), st))?;
        }
        if !za.desc.is_empty() {
            let lx = bx + bw + 8 * KI + za.max_label_w().ceil() as i32 + 6 * KI;
            let st = text_style(DESC_PX, INK, HPos::Center, VPos::Top);
            let st = TextStyle {
                font: st.font.transform(FontTransform::Rotate90),
                ..st
            };
            root.draw(&Text::new(
                za.desc.clone(),
                (lx + (DESC_PX * 1.2 * KF) as i32, (py0 + py1) / 2),
                st,
            ))?;
        }
        Ok(())
    })
}

/// The labelled points of a map (a ring and a bold label on a white plate; points outside
/// the map's cells are drawn at its edge). `xe`, `ye`: the cells' edges.
fn draw_marks(
    root: &Area<'_>,
    chart: &Chart<'_, '_>,
    marks: &[MapMark],
    xe: &[f64],
    ye: &[f64],
) -> DynResult<()> {
    let (lo_x, hi_x) = (xe[0], xe[xe.len() - 1]);
    let (lo_y, hi_y) = (ye[0], ye[ye.len() - 1]);
    for mk in marks.iter().filter(|m| ok(m.x) && ok(m.y)) {
        let p = (mk.x.clamp(lo_x, hi_x), mk.y.clamp(lo_y, hi_y));
        let (cx, cy) = chart.backend_coord(&p);
        root.draw(&Circle::new((cx, cy), 7 * KI, stroke(PAPER, 1.0, 4)))?;
        root.draw(&Circle::new((cx, cy), 7 * KI, stroke(INK, 1.0, 2)))?;
        let label = clean_label(mk.label.trim());
        if !label.is_empty() {
            // a white plate behind the label, readable on any cell colour
            let tw = text_w(&label, MARK_PX).ceil() as i32;
            let th = (MARK_PX * 1.3 * KF) as i32;
            let x0 = cx + 10 * KI;
            root.draw(&Rectangle::new(
                [(x0 - 2 * KI, cy - th / 2), (x0 + tw + 2 * KI, cy + th / 2)],
                fill(PAPER, 0.85),
            ))?;
            let st = bold(text_style(MARK_PX, INK, HPos::Left, VPos::Center));
            root.draw(&Text::new(label, (x0, cy), st))?;
        }
    }
    Ok(())
}

/// One cell of a map, in drawing units: each one unit larger to the right and top so that
/// neighbours overlap (no anti-aliasing seams between cells).
fn draw_cell(
    root: &Area<'_>,
    chart: &Chart<'_, '_>,
    (x0, y0): (f64, f64),
    (x1, y1): (f64, f64),
    c: RGBColor,
) -> DynResult<()> {
    let (ax, ay) = chart.backend_coord(&(x0, y0));
    let (bx, by) = chart.backend_coord(&(x1, y1));
    let (l, r) = (ax.min(bx), ax.max(bx) + 1);
    let (t0, b0) = (ay.min(by) - 1, ay.max(by));
    root.draw(&Rectangle::new([(l, t0), (r, b0)], fill(c, 1.0)))?;
    Ok(())
}

/// A map of verdicts over two variables (e.g. a sweep's suitability map): `x` and `y` are
/// cell centres (finite, strictly increasing), `verdicts[j][i]` the verdict at (`x[i]`,
/// `y[j]`): `suitable`, `unsuitable`, `inconclusive` or `no_verdict` (case and `-`/space
/// forgiven). Each cell is drawn in its verdict's colour (Okabe–Ito: bluish green,
/// vermillion, yellow, grey) — discrete categories, no continuous scale; a cell with any
/// other text (or none, e.g. a grid point not run) is left blank. The legend above the plot
/// names each verdict that the map shows, and only those, in that order.
#[allow(clippy::too_many_arguments)]
pub fn verdict_map_figure(
    x: &[f64],
    y: &[f64],
    verdicts: &[Vec<String>],
    x_label: &str,
    y_label: &str,
    title: &str,
    marks: &[MapMark],
) -> String {
    let aria = if title.trim().is_empty() {
        format!("Verdict over {} and {}", x_label.trim(), y_label.trim())
    } else {
        title.trim().to_string()
    };
    let (Some(xe), Some(ye)) = (cell_edges(x), cell_edges(y)) else {
        return no_data(FIG_W, FIG_H, title);
    };
    let key = |v: &str| v.trim().to_lowercase().replace(['-', ' '], "_");
    let cells: Vec<(usize, usize, usize)> = (0..y.len())
        .flat_map(|j| (0..x.len()).map(move |i| (i, j)))
        .filter_map(|(i, j)| {
            let v = key(verdicts.get(j)?.get(i)?);
            let k = VERDICTS.iter().position(|c| c.0 == v)?;
            Some((i, j, k))
        })
        .collect();
    if cells.is_empty() {
        return no_data(FIG_W, FIG_H, title);
    }
    let entries: Vec<Entry> = VERDICTS
        .iter()
        .enumerate()
        .filter(|(k, _)| cells.iter().any(|c| c.2 == *k))
        .map(|(_, c)| Entry::new(Sym::Swatch(c.2, 1.0), c.1))
        .collect();
    let xa = Axis::linear(xe[0], xe[xe.len() - 1], 6, x_label);
    let ya = Axis::linear(ye[0], ye[ye.len() - 1], 5, y_label);
    let header = Header::new(title, entries, FIG_W);
    let m = Margins::for_axes(&xa);
    render(FIG_W, FIG_H, &aria, |root| {
        header.draw(root, FIG_W)?;
        let (_, body) = root.split_vertically(header.height);
        let chart = build_chart(&body, &xa, &ya, m, ya.y_area())?;
        for &(i, j, k) in &cells {
            let c = VERDICTS[k].2;
            draw_cell(root, &chart, (xe[i], ye[j]), (xe[i + 1], ye[j + 1]), c)?;
        }
        draw_marks(root, &chart, marks, &xe, &ye)?;
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::figures::testutil::{check, has_text, is_no_data, texts};

    #[test]
    fn map_typical_and_edges() {
        let x: Vec<f64> = (0..20).map(|i| 0.05 + i as f64 * 0.01).collect();
        let y: Vec<f64> = (0..15).map(|j| 10.0 + j as f64 * 5.0).collect();
        let z: Vec<Vec<f64>> = y
            .iter()
            .map(|yy| {
                x.iter()
                    .map(|xx| {
                        if *xx > 0.2 && *yy > 60.0 {
                            f64::NAN
                        } else {
                            xx * yy
                        }
                    })
                    .collect()
            })
            .collect();
        let svg = map_figure(
            &x,
            &y,
            &z,
            "clearance [mm]",
            "preload [N]",
            "W̄ [mm³/s]",
            "Suitability",
        );
        check(&svg);
        for t in ["clearance [mm]", "preload [N]", "W̄ [mm³/s]", "Suitability"] {
            assert!(has_text(&svg, t), "missing {t}: {:?}", texts(&svg));
        }
        assert_eq!(
            svg,
            map_figure(
                &x,
                &y,
                &z,
                "clearance [mm]",
                "preload [N]",
                "W̄ [mm³/s]",
                "Suitability"
            )
        );
        let svg = map_figure(&[], &[], &[], "a", "b", "c", "");
        check(&svg);
        assert!(is_no_data(&svg));
        let svg = map_figure(&[1.0, 0.0], &[1.0], &[vec![1.0, 2.0]], "a", "b", "c", "");
        assert!(is_no_data(&svg));
        let svg = map_figure(&[1.0], &[1.0], &[vec![3.0]], "a", "b", "c", "");
        check(&svg);
        assert!(!is_no_data(&svg));
    }

    #[test]
    fn verdict_map_has_discrete_labelled_colours() {
        let x = [1.0, 2.0, 3.0];
        let y = [10.0, 20.0];
        let v = |s: &[&str]| s.iter().map(|t| t.to_string()).collect::<Vec<_>>();
        let verdicts = vec![
            v(&["suitable", "unsuitable", "suitable"]),
            v(&["inconclusive", "not run", "Unsuitable"]),
        ];
        let marks = [MapMark {
            label: "c1".into(),
            x: 2.0,
            y: 10.0,
        }];
        let svg = verdict_map_figure(&x, &y, &verdicts, "f (Hz)", "m1 (kg)", "", &marks);
        check(&svg);
        // the legend names the verdicts shown, and only those
        for t in [
            "suitable",
            "unsuitable",
            "inconclusive",
            "f (Hz)",
            "m1 (kg)",
            "c1",
        ] {
            assert!(has_text(&svg, t), "missing {t}: {:?}", texts(&svg));
        }
        assert!(!has_text(&svg, "no verdict"), "{:?}", texts(&svg));
        assert!(!has_text(&svg, "not run"));
        // cells in the verdicts' colours, no colour bar (no viridis colour anywhere)
        let fill_count = |c: &str| svg.matches(&format!("fill=\"{c}\"")).count();
        assert_eq!(
            fill_count("#009E73"),
            2 + 1,
            "suitable: 2 cells + the legend swatch"
        );
        assert_eq!(fill_count("#D55E00"), 2 + 1);
        assert_eq!(fill_count("#F0E442"), 1 + 1);
        assert_eq!(fill_count("#999999"), 0);
        for viridis_anchor in ["#440154", "#21918C", "#FDE725"] {
            assert!(!svg.contains(viridis_anchor));
        }
        assert_eq!(
            svg,
            verdict_map_figure(&x, &y, &verdicts, "f (Hz)", "m1 (kg)", "", &marks)
        );
        // nothing to draw
        let none = vec![v(&["?", "", "x"]), v(&["", "", ""])];
        assert!(is_no_data(&verdict_map_figure(
            &x,
            &y,
            &none,
            "a",
            "b",
            "",
            &[]
        )));
        assert!(is_no_data(&verdict_map_figure(
            &[],
            &[],
            &[],
            "a",
            "b",
            "",
            &[]
        )));
    }
}
