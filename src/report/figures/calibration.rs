//! The calibration figure: the score of every point of a joint calibration against one of
//! its unknowns, the chosen point ringed.

use plotters::prelude::*;

use super::axis::{Axis, Margins, build_chart, data_range, ok, pad_range};
use super::legend::{Entry, Header, Sym};
use super::style::{FIG_H, FIG_W, K, OI_BLUE, OI_VERMILLION, fill, solid, stroke};
use super::svg::{no_data, render};

/// Score against one unknown: one dot per point (`x[i]`, `score[i]`), the point `chosen`
/// ringed. A discrete unknown gives `categories` (its values in order): `x[i]` is then the
/// index of the point's value, and the ticks are the values' names.
pub fn calibration_figure(
    x: &[f64],
    score: &[f64],
    chosen: Option<usize>,
    categories: Option<&[String]>,
    x_label: &str,
    y_label: &str,
) -> String {
    let aria = format!(
        "{} of every calibration point against {}, the chosen point ringed",
        y_label.trim(),
        x_label.trim()
    );
    let n = x.len().min(score.len());
    let pts: Vec<(usize, (f64, f64))> = (0..n)
        .filter(|&i| ok(x[i]) && ok(score[i]))
        .map(|i| (i, (x[i], score[i])))
        .collect();
    if pts.is_empty() {
        return no_data(FIG_W, FIG_H, &aria);
    }
    let xr = match categories {
        Some(c) if !c.is_empty() => Some((0.0, (c.len() - 1) as f64)),
        _ => data_range(pts.iter().map(|p| p.1.0)),
    };
    // scores are counts: the axis starts at 0 and shows whole numbers around the data
    let yr = data_range(pts.iter().map(|p| p.1.1).chain([0.0]));
    let (Some(xr), Some(yr)) = (xr, yr) else {
        return no_data(FIG_W, FIG_H, &aria);
    };
    let (x0, x1) = match categories {
        Some(_) => (xr.0 - 0.5, xr.1 + 0.5),
        None => pad_range(xr, 0.04),
    };
    let (y0, y1) = (yr.0 - 0.5, yr.1 + 0.5);
    let mut xa = Axis::linear(x0, x1, 6, x_label);
    if let Some(c) = categories {
        xa.ticks = (0..c.len()).map(|i| i as f64).collect();
        xa.labels = c.to_vec();
    }
    let mut ya = Axis::linear(y0, y1, 5, y_label);
    let whole: Vec<(f64, String)> = ya
        .ticks
        .iter()
        .zip(&ya.labels)
        .filter(|(t, _)| t.fract() == 0.0)
        .map(|(t, _)| (*t, format!("{t:.0}")))
        .collect();
    if !whole.is_empty() {
        ya.ticks = whole.iter().map(|w| w.0).collect();
        ya.labels = whole.into_iter().map(|w| w.1).collect();
    }
    let chosen_pt = chosen.and_then(|c| pts.iter().find(|p| p.0 == c).map(|p| p.1));
    let mut entries = vec![Entry::new(
        Sym::Dot(OI_BLUE),
        format!("point ({})", pts.len()),
    )];
    if chosen_pt.is_some() {
        entries.push(Entry::new(Sym::Dot(OI_VERMILLION), "chosen point"));
    }
    let header = Header::new("", entries, FIG_W);
    render(FIG_W, FIG_H, &aria, |root| {
        header.draw(root, FIG_W)?;
        let (_, body) = root.split_vertically(header.height);
        let mut chart = build_chart(&body, &xa, &ya, Margins::for_axes(&xa), ya.y_area())?;
        chart.draw_series(
            pts.iter()
                .map(|p| Circle::new(p.1, 4 * K, solid(OI_BLUE, 0.6))),
        )?;
        if let Some(p) = chosen_pt {
            chart.draw_series([
                Circle::new(p, 5 * K, fill(OI_VERMILLION, 1.0)),
                Circle::new(p, 9 * K, stroke(OI_VERMILLION, 1.0, 2 * K)),
            ])?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::figures::testutil::{check, has_text, is_no_data};

    #[test]
    fn continuous_and_discrete() {
        let x = [0.1, 0.5, 0.9, 0.3];
        let y = [3.0, 5.0, 4.0, 5.0];
        let svg = calibration_figure(&x, &y, Some(1), None, "r [mm]", "rows reproduced");
        check(&svg);
        assert!(has_text(&svg, "r [mm]") && has_text(&svg, "chosen point"));
        assert!(svg.contains("#D55E00"));
        assert_eq!(
            svg,
            calibration_figure(&x, &y, Some(1), None, "r [mm]", "rows reproduced")
        );
        let cats = ["stick_slip".to_string(), "regularized".to_string()];
        let svg = calibration_figure(
            &[0.0, 1.0, 1.0],
            &[2.0, 1.0, 2.0],
            None,
            Some(&cats),
            "friction law",
            "rows",
        );
        check(&svg);
        assert!(has_text(&svg, "stick_slip") && has_text(&svg, "regularized"));
        assert!(!has_text(&svg, "chosen point"));
    }

    #[test]
    fn no_usable_point() {
        let svg = calibration_figure(&[f64::NAN], &[1.0], Some(0), None, "a", "b");
        check(&svg);
        assert!(is_no_data(&svg));
        assert!(is_no_data(&calibration_figure(
            &[],
            &[],
            None,
            None,
            "a",
            "b"
        )));
    }
}
