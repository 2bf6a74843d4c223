//! The scatter figure: a response against one variable, points coloured by motion regime.

use std::collections::{BTreeMap, BTreeSet};

use plotters::prelude::*;

use plotters::style::text_anchor::{HPos, VPos};

use super::axis::{Margins, build_chart, data_range, ok, plot_rect};
use super::bands::linear_axes;
use super::legend::{Entry, Header, Sym};
use super::style::{
    EXTRA_REGIME_COLOURS, FIG_H, FIG_W, INK, K, KI, MARK_PX, REGIMES, regime_key, regime_label,
    solid, stroke, text_style,
};
use super::svg::{clean_label, dots, no_data, render};

/// A regime group of the scatter figure: legend text, colour, points.
type Group = (String, RGBColor, Vec<(f64, f64)>);

/// W̄ against one variable, points coloured by motion regime (paper Fig. 10).
/// The legend lists only the regimes that have at least one drawn point, with
/// their point counts. Missing regime entries count as `none`.
pub fn scatter_figure(
    x: &[f64],
    y: &[f64],
    regime: &[String],
    x_label: &str,
    y_label: &str,
) -> String {
    let aria = format!(
        "{} versus {}, coloured by motion regime",
        y_label.trim(),
        x_label.trim()
    );
    regime_scatter(x, y, regime, x_label, y_label, &aria, &[])
}

/// The points of `x`, `y` grouped by regime: canonical regimes first, then unknown names
/// in sorted order (missing entries count as `none`).
fn groups(x: &[f64], y: &[f64], regime: &[String]) -> Vec<Group> {
    let n = x.len().min(y.len());
    let mut by_key: BTreeMap<String, (String, Vec<(f64, f64)>)> = BTreeMap::new();
    for i in 0..n {
        if !(ok(x[i]) && ok(y[i])) {
            continue;
        }
        let raw = regime.get(i).map(String::as_str).unwrap_or("none");
        let key = regime_key(raw);
        let key = if key.is_empty() {
            "none".to_string()
        } else {
            key
        };
        by_key
            .entry(key)
            .or_insert_with(|| (clean_label(&regime_label(raw)), Vec::new()))
            .1
            .push((x[i], y[i]));
    }
    let mut groups: Vec<Group> = Vec::new();
    for (key, _, colour) in REGIMES {
        if let Some((label, pts)) = by_key.remove(key) {
            groups.push((label, colour, pts));
        }
    }
    for (i, (_, (label, pts))) in by_key.into_iter().enumerate() {
        let label = if label.is_empty() {
            "unnamed".to_string()
        } else {
            label
        };
        groups.push((
            label,
            EXTRA_REGIME_COLOURS[i % EXTRA_REGIME_COLOURS.len()],
            pts,
        ));
    }
    groups
}

/// Points coloured by regime, with straight lines (`lines`: thresholds) across the plot;
/// the axes cover the points and every line's value. What [`scatter_figure`] and the
/// motion-feature figure draw.
pub(super) fn regime_scatter(
    x: &[f64],
    y: &[f64],
    regime: &[String],
    x_label: &str,
    y_label: &str,
    aria: &str,
    lines: &[Line],
) -> String {
    let groups = groups(x, y, regime);
    if groups.is_empty() {
        return no_data(FIG_W, FIG_H, aria);
    }
    let drawn: Vec<&Line> = lines.iter().filter(|l| ok(l.value)).collect();
    let on = |vertical: bool| {
        drawn
            .iter()
            .filter(move |l| l.vertical == vertical)
            .map(|l| l.value)
    };
    let xr = data_range(
        groups
            .iter()
            .flat_map(|g| g.2.iter().map(|p| p.0))
            .chain(on(true)),
    );
    let yr = data_range(
        groups
            .iter()
            .flat_map(|g| g.2.iter().map(|p| p.1))
            .chain(on(false)),
    );
    let (Some(xr), Some(yr)) = (xr, yr) else {
        return no_data(FIG_W, FIG_H, aria);
    };
    let (xa, ya) = linear_axes(xr, yr, x_label, y_label);
    let entries = groups
        .iter()
        .map(|(label, c, pts)| Entry::new(Sym::Dot(*c), format!("{label} ({})", pts.len())))
        .collect();
    let header = Header::new("", entries, FIG_W);

    let svg = render(FIG_W, FIG_H, aria, |root| {
        header.draw(root, FIG_W)?;
        let (_, body) = root.split_vertically(header.height);
        let mut chart = build_chart(&body, &xa, &ya, Margins::for_axes(&xa), ya.y_area())?;
        for (_, c, pts) in &groups {
            // one circle per occupied pixel (identical circles add nothing)
            let mut seen = BTreeSet::new();
            let pts: Vec<(f64, f64)> = pts
                .iter()
                .copied()
                .filter(|p| seen.insert(chart.backend_coord(p)))
                .collect();
            chart.draw_series(
                pts.into_iter()
                    .map(|p| Circle::new(p, 3 * K, solid(*c, 0.8))),
            )?;
        }
        let (px0, py0, px1, py1) = plot_rect(&chart);
        for l in &drawn {
            let (a, b) = if l.vertical {
                let x = chart.backend_coord(&(l.value, ya.lo)).0;
                ((x, py0), (x, py1))
            } else {
                let y = chart.backend_coord(&(xa.lo, l.value)).1;
                ((px0, y), (px1, y))
            };
            root.draw(&PathElement::new(vec![a, b], stroke(INK, 1.0, 1)))?;
            // a vertical line's name at its top right, a horizontal one's above its right end
            let (style, at) = if l.vertical {
                (
                    text_style(MARK_PX, INK, HPos::Left, VPos::Top),
                    (a.0 + 3 * KI, py0 + 2 * KI),
                )
            } else {
                (
                    text_style(MARK_PX, INK, HPos::Right, VPos::Bottom),
                    (px1 - 3 * KI, a.1 - 2 * KI),
                )
            };
            root.draw(&Text::new(clean_label(&l.name), at, style))?;
        }
        Ok(())
    });
    // the points as round-capped dots: the same picture, a tenth of the printed bytes
    dots(&svg)
}

/// A straight line across a scatter figure at `value` of one axis, named.
#[derive(Debug, Clone, PartialEq)]
pub struct Line {
    /// Its name, written beside it.
    pub name: String,
    /// Where it is, in the axis's units.
    pub value: f64,
    /// Vertical (a value of the x axis) or horizontal (of the y axis).
    pub vertical: bool,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::figures::testutil::{check, has_text, is_no_data, lcg, texts};

    fn scatter_data() -> (Vec<f64>, Vec<f64>, Vec<String>) {
        let mut seed = 3;
        let names = ["impacting", "rubbing", "no_contact"];
        let mut x = Vec::new();
        let mut y = Vec::new();
        let mut r = Vec::new();
        for i in 0..300 {
            x.push(lcg(&mut seed) * 0.2);
            y.push(lcg(&mut seed) * 3e-14);
            r.push(names[i % 3].to_string());
        }
        (x, y, r)
    }

    #[test]
    fn scatter_typical_and_legend() {
        let (x, y, r) = scatter_data();
        let svg = scatter_figure(&x, &y, &r, "clearance [mm]", "W̄ [mm³/s]");
        check(&svg);
        assert!(has_text(&svg, "clearance [mm]"));
        assert!(has_text(&svg, "W̄ [mm³/s] (×10⁻¹⁴)"), "{:?}", texts(&svg));
        for present in ["impacting (100)", "rubbing (100)", "no contact (100)"] {
            assert!(has_text(&svg, present), "missing legend {present}");
        }
        for absent in ["sticking", "impact-sliding", "none"] {
            assert!(
                !texts(&svg).iter().any(|t| t.contains(absent)),
                "legend for absent {absent}"
            );
        }
        // regime colours
        assert!(svg.contains("#0072B2") && svg.contains("#009E73") && svg.contains("#999999"));
        assert!(!svg.contains("#D55E00") && !svg.contains("#CC79A7"));
        assert_eq!(
            svg,
            scatter_figure(&x, &y, &r, "clearance [mm]", "W̄ [mm³/s]")
        );
    }

    #[test]
    fn scatter_edge_cases() {
        let svg = scatter_figure(&[], &[], &[], "a [m]", "b [m]");
        check(&svg);
        assert!(is_no_data(&svg));
        // NaN points are skipped; a regime whose only point is NaN is absent
        let r: Vec<String> = ["sticking", "impact_sliding", "weird_one", "impact-sliding"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let svg = scatter_figure(
            &[f64::NAN, 1.0, 2.0, 3.0],
            &[1.0, 2.0, 3.0, 4.0],
            &r,
            "a [m]",
            "b [m]",
        );
        check(&svg);
        assert!(!svg.contains("sticking"));
        assert!(has_text(&svg, "impact-sliding (2)"));
        assert!(has_text(&svg, "weird one (1)"));
        // missing regimes count as "none"; all points equal
        let svg = scatter_figure(&[1.0, 1.0], &[5.0, 5.0], &[], "a [m]", "b [m]");
        check(&svg);
        assert!(has_text(&svg, "none (2)"));
    }
}
