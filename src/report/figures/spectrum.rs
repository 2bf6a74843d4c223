//! The spectrum figure: power spectral densities on log-log axes (log₁₀ of the values on
//! linear axes, labelled so), e.g. a random drive's target PSD against the Welch estimate
//! of the force generated from it.

use plotters::prelude::*;

use super::axis::{Axis, Margins, build_chart, data_range, merge, ok, pad_range};
use super::legend::{Entry, Header, Sym};
use super::style::{FIG_H, FIG_W, INK, OI_BLUE, OI_VERMILLION, stroke};
use super::svg::{dedup_pixels, no_data, render, runs};

/// One curve of a spectrum figure: its legend text, values at the figure's frequencies,
/// and whether it is a target (drawn dark, thick) or an estimate (coloured, thin).
#[derive(Debug, Clone)]
pub struct SpectrumCurve {
    /// Legend text.
    pub label: String,
    /// S at each frequency (any positive unit; non-positive or non-finite values break
    /// the line).
    pub s: Vec<f64>,
    /// A target (true) or an estimate.
    pub target: bool,
}

/// PSDs `curves` at frequencies `f` (Hz) on log-log axes (640×400).
pub fn spectrum_figure(f: &[f64], curves: &[SpectrumCurve], y_label: &str, title: &str) -> String {
    let log = |v: f64| (ok(v) && v > 0.0).then(|| v.log10());
    let paths: Vec<Vec<Vec<(f64, f64)>>> = curves
        .iter()
        .map(|c| runs(f.iter().zip(&c.s).map(|(&a, &b)| log(a).zip(log(b)))))
        .collect();
    let all = || paths.iter().flatten().flatten();
    let xr = data_range(all().map(|p| p.0));
    let yr = data_range(all().map(|p| p.1));
    let (Some(xr), Some(yr)) = (xr, yr) else {
        return no_data(FIG_W, FIG_H, title);
    };
    let yr = merge(Some(yr), Some((yr.0.min(yr.1 - 1.0), yr.1))).unwrap_or(yr);
    let (x0, x1) = pad_range(xr, 0.02);
    let (y0, y1) = pad_range(yr, 0.06);
    let xa = Axis::linear(x0, x1, 6, "log₁₀ of the frequency f (Hz)");
    let ya = Axis::linear(y0, y1, 5, &format!("log₁₀ of {}", y_label.trim()));
    let colours = [OI_BLUE, OI_VERMILLION];
    let mut k = 0;
    let styles: Vec<_> = curves
        .iter()
        .map(|c| {
            if c.target {
                (INK, 3)
            } else {
                k += 1;
                (colours[(k - 1) % colours.len()], 1)
            }
        })
        .collect();
    let entries = curves
        .iter()
        .zip(&styles)
        .map(|(c, s)| Entry::new(Sym::Line(s.0), c.label.clone()))
        .collect();
    let header = Header::new(title, entries, FIG_W);
    render(FIG_W, FIG_H, title.trim(), |root| {
        header.draw(root, FIG_W)?;
        let (_, body) = root.split_vertically(header.height);
        let mut chart = build_chart(&body, &xa, &ya, Margins::for_axes(&xa), ya.y_area())?;
        // the estimates first, the targets over them
        for pass in [false, true] {
            for ((c, path), s) in curves.iter().zip(&paths).zip(&styles) {
                if c.target != pass {
                    continue;
                }
                for run in path {
                    let pts = dedup_pixels(&chart, run);
                    chart.draw_series(LineSeries::new(pts, stroke(s.0, 1.0, s.1)))?;
                }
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
    fn spectrum_typical_and_edges() {
        let f: Vec<f64> = (1..400).map(|i| i as f64 * 0.25).collect();
        let target = vec![0.02; f.len()];
        let est: Vec<f64> = f
            .iter()
            .map(|x| 0.02 * (1.0 + 0.2 * (x * 3.0).sin()))
            .collect();
        let curves = [
            SpectrumCurve {
                label: "target S_x".into(),
                s: target,
                target: true,
            },
            SpectrumCurve {
                label: "generated F_x (Welch)".into(),
                s: est,
                target: false,
            },
        ];
        let svg = spectrum_figure(&f, &curves, "S (N²/Hz)", "Drive force PSD");
        check(&svg);
        assert!(has_text(&svg, "Drive force PSD"));
        assert!(has_text(&svg, "target S_x"));
        assert_eq!(
            svg,
            spectrum_figure(&f, &curves, "S (N²/Hz)", "Drive force PSD")
        );
        // nothing positive: no data
        let zero = [SpectrumCurve {
            label: "z".into(),
            s: vec![0.0, -1.0, f64::NAN],
            target: true,
        }];
        assert!(is_no_data(&spectrum_figure(
            &[1.0, 2.0, 3.0],
            &zero,
            "S",
            ""
        )));
        assert!(is_no_data(&spectrum_figure(&[], &[], "S", "")));
    }
}
