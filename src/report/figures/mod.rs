//! Report figures: pure functions that turn plain data into inline SVG strings.
//!
//! Every public `*_figure` function takes slices and returns one complete,
//! self-contained `<svg>…</svg>` document as a `String`, ready to be pasted
//! into the HTML report.
//!
//! * **Pure and deterministic**: no I/O, no clock, no hashing order; the same
//!   input gives the same bytes.
//! * **Never panics**: an input without any usable value gives a figure with a
//!   centred "no data" note; NaN, ±inf and magnitudes above 1e300 are skipped
//!   (lines are broken at such points, bars are left out). Mismatched slice
//!   lengths are cut to the shortest. As a last resort the drawing runs under
//!   `catch_unwind` and a failure gives a "figure could not be drawn" note.
//! * **Text without font files**: plotters is built without its `ttf`
//!   feature, so it uses its "naive" font module: text extents are only
//!   estimated and every label becomes an SVG `<text>` element that the
//!   browser renders with its own `sans-serif` font. No font is read. Layout
//!   that depends on text width (legends, label areas) is computed here with
//!   a conservative estimate of 0.6 em per character. Font sizes are ≥ 17 px
//!   in the 640 px wide coordinate system (readable where the report shows it shrunk).
//! * **Scales on a phone**: after rendering, the root tag written by plotters
//!   (`<svg width="W" height="H" viewBox="0 0 W H" …>`) is replaced by
//!   `<svg xmlns=… viewBox="0 0 W H" width="100%" preserveAspectRatio="xMidYMid meet"
//!   style="max-width:Wpx;height:auto" font-family="sans-serif" role="img" aria-label="…">`
//!   followed by a `<title>`: no fixed height, the browser derives it from the
//!   viewBox, and the figure shrinks with the column but never grows beyond its
//!   design width.
//! * **Colours**: the Okabe–Ito colour-blind-safe palette. Motion regimes have
//!   fixed colours (see [`regime_colour`]): no contact grey, impacting blue,
//!   impact–sliding vermillion, rubbing bluish green, sticking reddish purple,
//!   none black.
//! * **Sizes**: 640×400 (orbit 400×400; the bar chart grows in height with the
//!   number of variables).
//!
//! One module per concern, one per figure kind:
//!
//! * `style`: drawing resolution, sizes, font sizes, palette, regime colours, styles;
//! * `axis`: data ranges, ticks and labels, the chart frame;
//! * `legend`: title and legend above the plot;
//! * `bands`: lines with markers and shaded (lo, hi) bands (convergence, drift), and
//!   the padded linear axes of the drift and scatter figures;
//! * `svg`: rendering, the root tag, note figures, escaping, path thinning;
//! * `overlay` (two runs' pdfs of one case, `wearwork compare`),
//! * `features` (a case's samples in the plane of the two motion features that separate
//!   its regime labels best, the regime thresholds drawn as lines),
//! * `spectrum` (PSDs on log-log axes: a random drive's target against its generated
//!   force), `force_orbit` (a harmonic drive's (F_x, F_y) over one period),
//! * `pdf`, `scatter`, `orbit`, `series`, `bars`, `convergence`, `drift` (statistics
//!   against test hours), `map` (value and verdict
//!   maps), `calibration` (score against an unknown): the figures;
//! * `xmlcheck`: the well-formedness checker `is_well_formed` (test support: compiled only
//!   into the tests, the library's and the integration tests').

mod axis;
mod bands;
mod bars;
mod calibration;
mod convergence;
mod drift;
mod features;
mod force_history;
mod force_orbit;
mod legend;
mod map;
mod orbit;
mod overlay;
mod pdf;
mod scatter;
mod series;
mod spectrum;
mod style;
mod svg;
#[cfg(test)]
mod testutil;
// test support, not shipped: also compiled into the integration tests (tests/integration/support.rs)
#[cfg(test)]
pub(crate) mod xmlcheck;

pub use bars::bars_figure;
pub use calibration::calibration_figure;
pub use convergence::{convergence_figure, convergence_figure_of};
pub use drift::drift_figure;
pub use features::{FeaturesFigure, best_pair, features_figure, features_figure_of};
pub use force_history::force_history_figure;
pub use force_orbit::force_orbit_figure;
pub use map::{map_figure, map_figure_marked, verdict_map_figure};
pub use orbit::{orbit_figure, orbit_figure_of, support_outline};
pub use overlay::{OverlayCurve, overlay_figure};
pub use pdf::{PdfData, pdf_figure, pdf_figure_with};
pub use scatter::scatter_figure;
pub use series::series_figure;
pub use spectrum::{SpectrumCurve, spectrum_figure};
pub use style::{regime_colour, regime_label};

/// A labelled vertical mark on the pdf figure (e.g. cases A, B, C).
#[derive(Debug, Clone)]
pub struct Mark {
    /// Text shown at the mark.
    pub label: String,
    /// Position on the W̄ axis (the figure's data units).
    pub x: f64,
}

/// One statistic of a convergence study: its value and a (lo, hi) band at
/// each sample count `n`.
#[derive(Debug, Clone)]
pub struct Band {
    /// Name of the statistic.
    pub label: String,
    /// Sample counts n.
    pub n: Vec<f64>,
    /// The statistic at each n.
    pub value: Vec<f64>,
    /// Lower end of the band at each n.
    pub lo: Vec<f64>,
    /// Upper end of the band at each n.
    pub hi: Vec<f64>,
}

/// A labelled point on a map (e.g. where a named case falls).
#[derive(Debug, Clone, PartialEq)]
pub struct MapMark {
    /// Text shown at the point.
    pub label: String,
    /// Position along the map's first variable (its unit).
    pub x: f64,
    /// Position along the map's second variable (its unit).
    pub y: f64,
}

#[cfg(test)]
mod tests {
    use super::*;
    use axis::ok;
    use testutil::{lcg, texts};
    use xmlcheck::is_well_formed;

    /// Awkward values: NaN, infinities, huge, subnormal, repeated.
    fn awkward(seed: &mut u64, n: usize) -> Vec<f64> {
        const POOL: [f64; 12] = [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            1e308,
            -1e300,
            1e-310,
            0.0,
            -0.0,
            5.0,
            5.0,
            1e-15,
            -3.5,
        ];
        (0..n)
            .map(|_| {
                let u = lcg(seed);
                if u < 0.5 {
                    POOL[(lcg(seed) * POOL.len() as f64) as usize % POOL.len()]
                } else {
                    (lcg(seed) - 0.5) * 10f64.powi((lcg(seed) * 40.0) as i32 - 20)
                }
            })
            .collect()
    }

    #[test]
    fn fuzz_never_panics_and_stays_well_formed() {
        let mut seed = 11;
        for round in 0..60 {
            let n = (lcg(&mut seed) * 30.0) as usize;
            let a = awkward(&mut seed, n);
            let b = awkward(&mut seed, n + round % 3);
            let c = awkward(&mut seed, n);
            let regimes: Vec<String> = (0..n)
                .map(|i| ["impacting", "", "x", "rubbing"][i % 4].to_string())
                .collect();
            let marks = vec![Mark {
                label: "A".into(),
                x: a.first().copied().unwrap_or(f64::NAN),
            }];
            let band = Band {
                label: "b".into(),
                n: a.iter().map(|v| v.abs()).collect(),
                value: b.clone(),
                lo: c.clone(),
                hi: b.clone(),
            };
            let z: Vec<Vec<f64>> = (0..b.len()).map(|_| awkward(&mut seed, a.len())).collect();
            let mut sorted_a = a.clone();
            sorted_a.retain(|v| ok(*v));
            sorted_a.sort_by(f64::total_cmp);
            sorted_a.dedup();
            let figures = [
                pdf_figure(&a, &b, &c, &b, &a, &marks, "x [m]"),
                scatter_figure(&a, &b, &regimes, "x [m]", "y [m]"),
                orbit_figure(&a, &b, c.first().copied().unwrap_or(0.0), 0.0, 1.0, "o"),
                series_figure(&a, &b, "t [s]", "y [m]", "s"),
                bars_figure(
                    &regimes,
                    &[("a".into(), a.clone()), ("b".into(), b.clone())],
                    "v",
                ),
                convergence_figure(&[band], "v [-]"),
                map_figure(&sorted_a, &sorted_a, &z, "x", "y", "z", "m"),
                verdict_map_figure(
                    &sorted_a,
                    &sorted_a,
                    &z.iter()
                        .map(|r| {
                            r.iter()
                                .map(|v| ["suitable", "no_verdict", "?"][v.to_bits() as usize % 3])
                                .map(String::from)
                                .collect()
                        })
                        .collect::<Vec<_>>(),
                    "x",
                    "y",
                    "v",
                    &[],
                ),
            ];
            for (k, svg) in figures.iter().enumerate() {
                if let Err(e) = is_well_formed(svg) {
                    panic!("round {round}, figure {k}: {e}");
                }
                assert!(!svg.contains("NaN") && !svg.contains("inf\""));
                assert!(
                    !texts(svg).iter().any(|t| t.contains("could not be drawn")),
                    "round {round}, figure {k}"
                );
            }
        }
    }
}
