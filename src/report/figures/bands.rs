//! Lines with markers and shaded (lo, hi) bands: what the convergence and drift figures
//! draw, prepared and drawn once here; and the padded linear axes the drift and scatter
//! figures share.

use plotters::prelude::*;

use super::Band;
use super::axis::{Axis, Chart, data_range, ok, pad_range};
use super::style::{K, fill, stroke};
use super::svg::{DynResult, runs};

/// One band of a figure, ready to draw: its label and colour, the runs of its line (x,
/// value) and of its band (x, lo, hi; lo ≤ hi) where the numbers are drawable.
pub(super) struct Banded {
    pub(super) label: String,
    pub(super) colour: RGBColor,
    pub(super) line: Vec<Vec<(f64, f64)>>,
    pub(super) band: Vec<Vec<(f64, f64, f64)>>,
}

impl Banded {
    /// Band `b` in `colour`, its x positions `x(b.n[k])` (None: the point is skipped, the
    /// line and the band broken there); a value, lo or hi that is not drawable is
    /// skipped too.
    pub(super) fn of(b: &Band, colour: RGBColor, x: impl Fn(f64) -> Option<f64>) -> Banded {
        let len = b.n.len().min(b.value.len());
        let line = runs((0..len).map(|k| {
            let v = b.value[k];
            x(b.n[k]).filter(|_| ok(v)).map(|x| (x, v))
        }));
        let blen = b.n.len().min(b.lo.len()).min(b.hi.len());
        let band = runs((0..blen).map(|k| {
            let (lo, hi) = (b.lo[k], b.hi[k]);
            x(b.n[k])
                .filter(|_| ok(lo) && ok(hi))
                .map(|x| (x, lo.min(hi), lo.max(hi)))
        }));
        Banded {
            label: b.label.trim().to_string(),
            colour,
            line,
            band,
        }
    }

    /// Nothing to draw.
    pub(super) fn is_empty(&self) -> bool {
        self.line.is_empty() && self.band.is_empty()
    }
}

/// The x and y ranges of everything the bands draw (None: nothing).
pub(super) fn extent(bands: &[Banded]) -> Option<((f64, f64), (f64, f64))> {
    let xr = data_range(bands.iter().flat_map(|p| {
        p.line
            .iter()
            .flatten()
            .map(|q| q.0)
            .chain(p.band.iter().flatten().map(|q| q.0))
    }));
    let yr = data_range(bands.iter().flat_map(|p| {
        p.line
            .iter()
            .flatten()
            .map(|q| q.1)
            .chain(p.band.iter().flatten().flat_map(|q| [q.1, q.2]))
    }));
    Some((xr?, yr?))
}

/// Linear axes over the ranges `xr`, `yr`, padded 4 % and 6 %, with about 7 and 5 ticks.
pub(super) fn linear_axes(
    xr: (f64, f64),
    yr: (f64, f64),
    x_label: &str,
    y_label: &str,
) -> (Axis, Axis) {
    let (x0, x1) = pad_range(xr, 0.04);
    let (y0, y1) = pad_range(yr, 0.06);
    (
        Axis::linear(x0, x1, 7, x_label),
        Axis::linear(y0, y1, 5, y_label),
    )
}

/// Draw the bands (every band first, shaded; a band of one point as a vertical stroke),
/// then their lines with a marker at each point.
pub(super) fn draw(chart: &mut Chart<'_, '_>, bands: &[Banded]) -> DynResult<()> {
    for p in bands {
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
    for p in bands {
        for run in &p.line {
            chart.draw_series(LineSeries::new(run.clone(), stroke(p.colour, 1.0, 2)))?;
            chart.draw_series(
                run.iter()
                    .map(|&q| Circle::new(q, 3 * K, fill(p.colour, 1.0))),
            )?;
        }
    }
    Ok(())
}
