//! The grouped horizontal bar figure (sensitivity indices per variable).

use plotters::prelude::*;

use super::axis::{Axis, Margins, build_chart, data_range, ok, pad_range};
use super::legend::{Entry, Header, Sym};
use super::style::{FIG_H, FIG_W, INK, K, SERIES_PALETTE, fill, stroke};
use super::svg::{clean_label, no_data, render};

/// Grouped horizontal bars: one group per variable (top to bottom in the given
/// order), one bar per index kind in `series` (e.g. |Spearman|, |PRCC|, S1,
/// ST), coloured from the Okabe–Ito palette with a legend. `y_label` names the
/// value axis (drawn horizontally). NaN values leave their bar out. The height
/// grows with the number of bars (at least 400 px).
pub fn bars_figure(groups: &[String], series: &[(String, Vec<f64>)], y_label: &str) -> String {
    let aria = format!("{} by variable", y_label.trim());
    let g = groups.len();
    let s = series.len();
    let value = |si: usize, gi: usize| series[si].1.get(gi).copied().filter(|v| ok(*v));
    let vr = data_range((0..s).flat_map(|si| (0..g).filter_map(move |gi| value(si, gi))));
    let Some(vr) = vr else {
        return no_data(FIG_W, FIG_H, &aria);
    };
    let (v0, v1) = (vr.0.min(0.0), vr.1.max(0.0));
    let (v0, v1) = if v1 - v0 > 0.0 {
        let span = v1 - v0;
        (
            if v0 < 0.0 { v0 - 0.04 * span } else { 0.0 },
            if v1 > 0.0 { v1 + 0.04 * span } else { 0.0 },
        )
    } else {
        pad_range((v0, v1), 0.0)
    };
    let xa = Axis::linear(v0, v1, 6, y_label);

    // category axis: group i sits at y = g - 1 - i (first group on top)
    let names: Vec<String> = groups
        .iter()
        .map(|n| {
            let n = clean_label(n.trim());
            if n.chars().count() > 28 {
                let mut t: String = n.chars().take(27).collect();
                t.push('…');
                t
            } else {
                n
            }
        })
        .collect();
    let ya = Axis {
        lo: -0.5,
        hi: g as f64 - 0.5,
        ticks: (0..g).map(|i| (g - 1 - i) as f64).collect(),
        labels: names,
        desc: String::new(),
    };

    let entries: Vec<Entry> = series
        .iter()
        .enumerate()
        .map(|(i, (name, _))| {
            Entry::new(
                Sym::Swatch(SERIES_PALETTE[i % SERIES_PALETTE.len()], 0.9),
                name.trim(),
            )
        })
        .collect();
    let header = Header::new("", if s > 1 { entries } else { Vec::new() }, FIG_W);
    let bar_px: u32 = if s >= 4 { 11 * K } else { 14 * K };
    let group_px = s.max(1) as u32 * bar_px + 12 * K;
    let m = Margins::for_axes(&xa);
    let h = (header.height + m.top + m.bottom + xa.x_area() + g as u32 * group_px).max(FIG_H);
    let y_area = ya.y_area().min(FIG_W * 45 / 100);

    render(FIG_W, h, &aria, |root| {
        header.draw(root, FIG_W)?;
        let (_, body) = root.split_vertically(header.height);
        let mut chart = build_chart(&body, &xa, &ya, m, y_area)?;
        // a bar occupies 80 % of its group's height, split among the series
        let slot = 0.8 / s.max(1) as f64;
        for si in 0..s {
            let c = SERIES_PALETTE[si % SERIES_PALETTE.len()];
            let rects: Vec<_> = (0..g)
                .filter_map(|gi| {
                    let v = value(si, gi)?;
                    let yc = (g - 1 - gi) as f64;
                    let top = yc + 0.4 - si as f64 * slot;
                    let bottom = top - slot * 0.92;
                    Some(Rectangle::new([(0.0, top), (v, bottom)], fill(c, 0.9)))
                })
                .collect();
            chart.draw_series(rects)?;
        }
        if xa.lo < 0.0 {
            chart.draw_series(LineSeries::new(
                vec![(0.0, ya.lo), (0.0, ya.hi)],
                stroke(INK, 1.0, 1),
            ))?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::figures::testutil::{check, has_text, is_no_data};

    #[test]
    fn bars_typical_and_edges() {
        let groups: Vec<String> = [
            "clearance_mm",
            "preload_N",
            "frequency_Hz",
            "damping ratio ζ",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        let series = vec![
            ("|Spearman|".to_string(), vec![0.8, 0.3, 0.1, 0.05]),
            ("|PRCC|".to_string(), vec![0.9, 0.4, f64::NAN, 0.1]),
            ("S1".to_string(), vec![0.6, 0.2, 0.05, 0.0]),
            ("ST".to_string(), vec![0.7, 0.25, 0.08]),
        ];
        let svg = bars_figure(&groups, &series, "sensitivity index [-]");
        check(&svg);
        assert!(has_text(&svg, "sensitivity index [-]"));
        for g in &groups {
            assert!(has_text(&svg, g), "group {g}");
        }
        for (s, _) in &series {
            assert!(has_text(&svg, s), "legend {s}");
        }
        assert_eq!(svg, bars_figure(&groups, &series, "sensitivity index [-]"));

        // signed values
        let svg = bars_figure(
            &groups[..2],
            &[("rho".to_string(), vec![-0.5, 0.7])],
            "Spearman ρ [-]",
        );
        check(&svg);
        assert!(!is_no_data(&svg));

        let svg = bars_figure(&[], &[], "index [-]");
        check(&svg);
        assert!(is_no_data(&svg));
        let svg = bars_figure(
            &groups,
            &[("S1".to_string(), vec![f64::NAN; 4])],
            "index [-]",
        );
        check(&svg);
        assert!(is_no_data(&svg));
        // many groups: figure grows
        let many: Vec<String> = (0..30).map(|i| format!("variable_{i}")).collect();
        let vals: Vec<f64> = (0..30).map(|i| i as f64 / 30.0).collect();
        let svg = bars_figure(
            &many,
            &[("ST".into(), vals.clone()), ("S1".into(), vals)],
            "index [-]",
        );
        check(&svg);
        assert!(!svg.contains("viewBox=\"0 0 1280 800\""));
    }
}
