//! The wear-drift figure: statistics against test hours, each a line with markers and an
//! optional shaded (lo, hi) band (e.g. the W̄ median in its 5–95 % band, the gap
//! quantiles, the regime fractions, one line per regime in its fixed colour).

use super::Band;
use super::axis::{Margins, build_chart, ok};
use super::bands::{Banded, draw, extent, linear_axes};
use super::legend::{Entry, Header, Sym};
use super::style::{FIG_H, FIG_W, REGIMES, SERIES_PALETTE, regime_key};
use super::svg::{no_data, render};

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
    let prepared: Vec<Banded> = bands
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let colour = regime
                .get(i)
                .copied()
                .flatten()
                .and_then(|r| REGIMES.iter().find(|g| g.0 == regime_key(r)).map(|g| g.2))
                .unwrap_or(SERIES_PALETTE[i % SERIES_PALETTE.len()]);
            Banded::of(b, colour, |x| ok(x).then_some(x))
        })
        .filter(|p| !p.is_empty())
        .collect();
    let Some((xr, yr)) = extent(&prepared) else {
        return no_data(FIG_W, FIG_H, &aria);
    };
    let (xa, ya) = linear_axes(xr, yr, x_label, y_label);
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
        draw(&mut chart, &prepared)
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
