//! The convergence figure: statistics with (lo, hi) bands against a log₂ sample count.

use plotters::prelude::*;

use super::Band;
use super::axis::{Axis, Margins, build_chart, data_range, ok, pad_range, superscript};
use super::legend::{Entry, Header, Sym};
use super::style::{FIG_H, FIG_W, K, SERIES_PALETTE, fill, stroke};
use super::svg::{no_data, render, runs};

/// Convergence against sample count: for each statistic a line with markers
/// and a shaded (lo, hi) band. The x axis is logarithmic (base 2): ticks at
/// powers of two, labelled with the plain count. Counts ≤ 0 are skipped; a
/// band is left out where lo or hi is not finite.
pub fn convergence_figure(bands: &[Band], y_label: &str) -> String {
    let aria = format!(
        "Convergence of {} with the number of samples",
        y_label.trim()
    );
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
            let lx = |k: usize| {
                let n = b.n[k];
                (ok(n) && n > 0.0).then(|| n.log2())
            };
            let line = runs((0..len).map(|k| {
                let v = b.value[k];
                lx(k).filter(|_| ok(v)).map(|x| (x, v))
            }));
            let blen = b.n.len().min(b.lo.len()).min(b.hi.len());
            let band = runs((0..blen).map(|k| {
                let (lo, hi) = (b.lo[k], b.hi[k]);
                lx(k)
                    .filter(|_| ok(lo) && ok(hi))
                    .map(|x| (x, lo.min(hi), lo.max(hi)))
            }));
            Prepared {
                label: b.label.trim().to_string(),
                colour: SERIES_PALETTE[i % SERIES_PALETTE.len()],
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
    // log2 axis: pad by 0.3 decade-of-two, ticks at integer exponents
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
    let xa = Axis {
        lo: x0,
        hi: x1,
        ticks,
        labels,
        desc: "number of samples N (log scale)".to_string(),
    };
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
        for p in &prepared {
            for run in &p.band {
                let mut poly: Vec<(f64, f64)> = run.iter().map(|q| (q.0, q.2)).collect();
                poly.extend(run.iter().rev().map(|q| (q.0, q.1)));
                if run.len() == 1 {
                    let q = run[0];
                    chart.draw_series(std::iter::once(PathElement::new(
                        vec![(q.0, q.1), (q.0, q.2)],
                        stroke(p.colour, 0.5, 3),
                    )))?;
                } else {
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
