//! The wear-drift figure: statistics against test hours, each a line with markers and an
//! optional shaded (lo, hi) band (e.g. the W̄ median in its 5–95 % band, the gap
//! quantiles, the regime fractions, one line per regime in its fixed colour).

use plotters::prelude::*;

use super::Band;
use super::axis::{Axis, Margins, build_chart, data_range, ok, pad_range};
use super::legend::{Entry, Header, Sym};
use super::style::{FIG_H, FIG_W, K, REGIMES, SERIES_PALETTE, fill, regime_key, stroke};
use super::svg::{no_data, render, runs};

/// Statistics against test hours (`Band::n` holds the hours): for each band a line with
/// markers and, where lo and hi are finite, a shaded band. `regime[i]`, when given, names
/// the motion regime whose fixed colour band i takes (otherwise the series palette).
/// Non-finite values are skipped (the line is broken there).
pub fn drift_figure(
    bands: &[Band],
    regime: &[Option<&str>],
    x_label: &str,
    y_label: &str,
    title: &str,
) -> String {
    let aria = if title.trim().is_empty() {
        format!("{} versus {}", y_label.trim(), x_label.trim())
    } else {
        title.trim().to_string()
    };
    struct Prepared {
        label: String,
        colour: RGBColor,
        line: Vec<Vec<(f64, f64)>>,
        band: Vec<Vec<(f64, f64, f64)>>,
    }
    let prepared: Vec<Prepared> = bands
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let len = b.n.len().min(b.value.len());
            let line = runs((0..len).map(|k| {
                let (x, v) = (b.n[k], b.value[k]);
                (ok(x) && ok(v)).then_some((x, v))
            }));
            let blen = b.n.len().min(b.lo.len()).min(b.hi.len());
            let band = runs((0..blen).map(|k| {
                let (x, lo, hi) = (b.n[k], b.lo[k], b.hi[k]);
                (ok(x) && ok(lo) && ok(hi)).then(|| (x, lo.min(hi), lo.max(hi)))
            }));
            let colour = regime
                .get(i)
                .copied()
                .flatten()
                .and_then(|r| REGIMES.iter().find(|g| g.0 == regime_key(r)).map(|g| g.2))
                .unwrap_or(SERIES_PALETTE[i % SERIES_PALETTE.len()]);
            Prepared {
                label: b.label.trim().to_string(),
                colour,
                line,
                band,
            }
        })
        .filter(|p| !p.line.is_empty() || !p.band.is_empty())
        .collect();
    let xr = data_range(prepared.iter().flat_map(|p| {
        p.line
            .iter()
            .flatten()
            .map(|q| q.0)
            .chain(p.band.iter().flatten().map(|q| q.0))
    }));
    let yr = data_range(prepared.iter().flat_map(|p| {
        p.line
            .iter()
            .flatten()
            .map(|q| q.1)
            .chain(p.band.iter().flatten().flat_map(|q| [q.1, q.2]))
    }));
    let (Some(xr), Some(yr)) = (xr, yr) else {
        return no_data(FIG_W, FIG_H, &aria);
    };
    let (x0, x1) = pad_range(xr, 0.04);
    let (y0, y1) = pad_range(yr, 0.06);
    let xa = Axis::linear(x0, x1, 7, x_label);
    let ya = Axis::linear(y0, y1, 5, y_label);
    let entries = prepared
        .iter()
        .map(|p| {
            let sym = if p.band.is_empty() {
                Sym::Line(p.colour)
            } else {
                Sym::Band(p.colour)
            };
            Entry::new(sym, p.label.clone())
        })
        .collect();
    let header = Header::new(title, entries, FIG_W);
    render(FIG_W, FIG_H, &aria, |root| {
        header.draw(root, FIG_W)?;
        let (_, body) = root.split_vertically(header.height);
        let mut chart = build_chart(&body, &xa, &ya, Margins::for_axes(&xa), ya.y_area())?;
        for p in &prepared {
            for run in &p.band {
                if run.len() == 1 {
                    let q = run[0];
                    chart.draw_series(std::iter::once(PathElement::new(
                        vec![(q.0, q.1), (q.0, q.2)],
                        stroke(p.colour, 0.5, 3),
                    )))?;
                } else {
                    let mut poly: Vec<(f64, f64)> = run.iter().map(|q| (q.0, q.2)).collect();
                    poly.extend(run.iter().rev().map(|q| (q.0, q.1)));
                    chart.draw_series(std::iter::once(Polygon::new(poly, fill(p.colour, 0.22))))?;
                }
            }
        }
        for p in &prepared {
            for run in &p.line {
                chart.draw_series(LineSeries::new(run.clone(), stroke(p.colour, 1.0, 2)))?;
                chart.draw_series(
                    run.iter()
                        .map(|&q| Circle::new(q, 3 * K, fill(p.colour, 1.0))),
                )?;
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
    fn drift_figure_typical_and_edges() {
        let b = Band {
            label: "median W̄".into(),
            n: vec![0.0, 75.0, 150.0, 225.0],
            value: vec![100.0, 110.0, f64::NAN, 130.0],
            lo: vec![80.0, 90.0, 95.0, 100.0],
            hi: vec![120.0, 130.0, 140.0, f64::INFINITY],
        };
        let r = Band {
            label: "impacting".into(),
            n: vec![0.0, 75.0],
            value: vec![0.5, 0.6],
            lo: vec![],
            hi: vec![],
        };
        let svg = drift_figure(
            &[b.clone(), r.clone()],
            &[None, Some("impacting")],
            "test hours [h]",
            "W̄ [mW]",
            "W̄ against test hours",
        );
        check(&svg);
        assert!(has_text(&svg, "test hours [h]"));
        assert!(has_text(&svg, "impacting"));
        let again = drift_figure(
            &[b.clone(), r.clone()],
            &[None, Some("impacting")],
            "test hours [h]",
            "W̄ [mW]",
            "W̄ against test hours",
        );
        assert_eq!(svg, again, "deterministic");
        assert!(!is_no_data(&drift_figure(&[b], &[None], "h", "y", "")));
        let empty = drift_figure(&[], &[], "h", "y", "none");
        check(&empty);
        assert!(is_no_data(&empty));
    }
}
