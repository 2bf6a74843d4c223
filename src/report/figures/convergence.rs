//! The convergence figure: statistics with (lo, hi) bands against a log₂ sample count.

use super::Band;
use super::axis::{Axis, Margins, build_chart, ok, pad_range, superscript};
use super::bands::{Banded, draw, extent};
use super::legend::{Entry, Header, Sym};
use super::style::{FIG_H, FIG_W, SERIES_PALETTE};
use super::svg::{no_data, render};

/// Convergence against sample count: for each statistic a line with markers
/// and a shaded (lo, hi) band. The x axis is logarithmic (base 2): ticks at
/// powers of two, labelled with the plain count. Counts ≤ 0 are skipped; a
/// band is left out where lo or hi is not finite. The count is the number of rows
/// (what a row is in words, plural: `samples`, or `runs` of a random drive's several
/// realisations per set).
pub fn convergence_figure(bands: &[Band], y_label: &str) -> String {
    convergence_figure_of(bands, y_label, "samples")
}

/// [`convergence_figure`] counting `rows` ("samples", "runs").
pub fn convergence_figure_of(bands: &[Band], y_label: &str, rows: &str) -> String {
    let aria = format!(
        "Convergence of {} with the number of {rows}",
        y_label.trim()
    );
    let log2 = |n: f64| (ok(n) && n > 0.0).then(|| n.log2());
    let prepared: Vec<Banded> = bands
        .iter()
        .enumerate()
        .map(|(i, b)| Banded::of(b, SERIES_PALETTE[i % SERIES_PALETTE.len()], log2))
        .filter(|p| !p.is_empty())
        .collect();
    let Some((xr, yr)) = extent(&prepared) else {
        return no_data(FIG_W, FIG_H, &aria);
    };
    let xa = log2_axis(xr, rows);
    let (y0, y1) = pad_range(yr, 0.06);
    let ya = Axis::linear(y0, y1, 5, y_label);
    let entries = prepared
        .iter()
        .map(|p| {
            let label = if p.label.is_empty() {
                "estimate".to_string()
            } else {
                p.label.clone()
            };
            Entry::new(Sym::Band(p.colour), label)
        })
        .collect();
    let header = Header::new("", entries, FIG_W);
    render(FIG_W, FIG_H, &aria, |root| {
        header.draw(root, FIG_W)?;
        let (_, body) = root.split_vertically(header.height);
        let mut chart = build_chart(&body, &xa, &ya, Margins::for_axes(&xa), ya.y_area())?;
        draw(&mut chart, &prepared)
    })
}

/// The log₂ axis of a sample count over the exponents `xr`: padded by 0.3, ticks at
/// integer exponents (at most about 8), labelled with the plain count.
fn log2_axis(xr: (f64, f64), rows: &str) -> Axis {
    let (x0, x1) = (xr.0 - 0.3, xr.1 + 0.3);
    let k0 = x0.ceil() as i64;
    let k1 = x1.floor() as i64;
    let every = ((k1 - k0 + 1) as f64 / 8.0).ceil().max(1.0) as i64;
    let ticks: Vec<f64> = (k0..=k1)
        .filter(|k| (k - k0) % every == 0)
        .map(|k| k as f64)
        .collect();
    let labels = ticks
        .iter()
        .map(|&k| {
            let v = 2f64.powf(k);
            if (0.0..=52.0).contains(&k) {
                format!("{}", v as u64)
            } else {
                format!("2{}", superscript(k as i32))
            }
        })
        .collect();
    Axis {
        lo: x0,
        hi: x1,
        ticks,
        labels,
        // (N is the sample count; runs are N sets × R realisations: no symbol)
        desc: if rows == "samples" {
            "number of samples N (log scale)".to_string()
        } else {
            format!("number of {rows} (log scale)")
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::figures::testutil::{check, has_text, is_no_data};

    #[test]
    fn convergence_typical_and_edges() {
        let n: Vec<f64> = (6..=14).map(|k| 2f64.powi(k)).collect();
        let value: Vec<f64> = n.iter().map(|n| 1.0 + 1.0 / n.sqrt()).collect();
        let lo: Vec<f64> = n
            .iter()
            .zip(&value)
            .map(|(n, v)| v - 2.0 / n.sqrt())
            .collect();
        let hi: Vec<f64> = n
            .iter()
            .zip(&value)
            .map(|(n, v)| v + 2.0 / n.sqrt())
            .collect();
        let bands = vec![
            Band {
                label: "mean W̄".into(),
                n: n.clone(),
                value: value.clone(),
                lo: lo.clone(),
                hi: hi.clone(),
            },
            Band {
                label: "95th percentile".into(),
                n: n.clone(),
                value: value.iter().map(|v| v * 1.5).collect(),
                lo: lo.iter().map(|v| v * 1.5).collect(),
                hi: {
                    let mut h: Vec<f64> = hi.iter().map(|v| v * 1.5).collect();
                    h[3] = f64::NAN;
                    h
                },
            },
        ];
        let svg = convergence_figure(&bands, "statistic / final value [-]");
        check(&svg);
        assert!(has_text(&svg, "number of samples N (log scale)"));
        assert!(has_text(&svg, "statistic / final value [-]"));
        assert!(has_text(&svg, "mean W̄") && has_text(&svg, "95th percentile"));
        assert!(has_text(&svg, "1024") && has_text(&svg, "64"));
        assert_eq!(
            svg,
            convergence_figure(&bands, "statistic / final value [-]")
        );

        let svg = convergence_figure(&[], "x [-]");
        check(&svg);
        assert!(is_no_data(&svg));
        let bad = Band {
            label: "bad".into(),
            n: vec![0.0, -1.0, f64::NAN],
            value: vec![1.0, 2.0, 3.0],
            lo: vec![],
            hi: vec![],
        };
        let svg = convergence_figure(&[bad], "x [-]");
        check(&svg);
        assert!(is_no_data(&svg));
        let one = Band {
            label: "one".into(),
            n: vec![100.0],
            value: vec![2.0],
            lo: vec![1.5],
            hi: vec![2.5],
        };
        let svg = convergence_figure(&[one], "x [-]");
        check(&svg);
        assert!(!is_no_data(&svg));
    }
}
