//! Axes: data ranges (finite-value filter, merge, padding), nice ticks and their
//! labels (with a common ×10ⁿ factor), the plotters coordinate that uses exactly
//! those ticks, plot margins, and building the chart frame.

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::style::{DESC_PX, GRID, INK, K, KF, KI, TICK_PX, stroke, text_style, text_w};
use super::svg::{Area, DynResult, clean_label};

/// Values of larger magnitude are treated like NaN (keeps spans finite).
const MAX_ABS: f64 = 1e300;

pub(super) type Coord2 = Cartesian2d<TickRange, TickRange>;
pub(super) type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Coord2>;

pub(super) fn ok(v: f64) -> bool {
    v.is_finite() && v.abs() <= MAX_ABS
}

pub(super) fn data_range(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .into_iter()
        .filter(|v| ok(*v))
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

pub(super) fn merge(a: Option<(f64, f64)>, b: Option<(f64, f64)>) -> Option<(f64, f64)> {
    match (a, b) {
        (Some((a0, a1)), Some((b0, b1))) => Some((a0.min(b0), a1.max(b1))),
        (x, None) => x,
        (None, y) => y,
    }
}

/// Widen a range by `frac` of its span on both sides; a degenerate range
/// (one value, or a span lost in rounding) gets ±5 % of its magnitude, or ±1.
pub(super) fn pad_range((lo, hi): (f64, f64), frac: f64) -> (f64, f64) {
    let span = hi - lo;
    let mag = lo.abs().max(hi.abs());
    if span.partial_cmp(&(mag * 1e-9)) != Some(std::cmp::Ordering::Greater) || span < 1e-280 {
        let half = if mag > 1e-280 { mag * 0.05 } else { 1.0 };
        let c = 0.5 * (lo + hi);
        return (c - half, c + half);
    }
    (lo - span * frac, hi + span * frac)
}

pub(super) fn superscript(n: i32) -> String {
    n.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            _ => '⁹',
        })
        .collect()
}

/// One axis: data range, tick positions with their labels, description.
#[derive(Debug, Clone)]
pub(super) struct Axis {
    pub(super) lo: f64,
    pub(super) hi: f64,
    pub(super) ticks: Vec<f64>,
    pub(super) labels: Vec<String>,
    pub(super) desc: String,
}

impl Axis {
    /// A linear axis over `lo..hi` (lo < hi, both finite) with about
    /// `target` "nice" ticks (1, 2, 2.5, 5 × 10^k). Very large or very small
    /// magnitudes get a common factor "(×10ⁿ)" appended to the description.
    pub(super) fn linear(lo: f64, hi: f64, target: usize, desc: &str) -> Axis {
        let span = hi - lo;
        let raw = span / target.max(1) as f64;
        let mag = 10f64.powf(raw.log10().floor());
        let norm = raw / mag;
        let m = [1.0, 2.0, 2.5, 5.0, 10.0]
            .into_iter()
            .find(|&m| norm <= m * (1.0 + 1e-9))
            .unwrap_or(10.0);
        let step = m * mag;
        let k0 = (lo / step - 1e-9).ceil();
        let k1 = (hi / step + 1e-9).floor();
        let mut ticks = Vec::new();
        let countable = step.is_finite() && step > 0.0 && k0.is_finite() && k1.is_finite();
        if countable && k1 >= k0 && k1 - k0 <= 200.0 {
            for k in (k0 as i64)..=(k1 as i64) {
                let t = k as f64 * step;
                ticks.push(if t == 0.0 { 0.0 } else { t });
            }
        }
        if ticks.is_empty() {
            ticks = vec![lo, hi];
        }
        let big = lo.abs().max(hi.abs());
        let exp = if big >= 1e5 || (big < 1e-3 && big > 0.0) {
            big.log10().floor() as i32
        } else {
            0
        };
        let scale = 10f64.powi(exp);
        let sstep = if step.is_finite() && step > 0.0 {
            step / scale
        } else {
            span / scale
        };
        let decimals = (0..=12)
            .find(|&d| {
                let p = sstep * 10f64.powi(d);
                (p - p.round()).abs() < 1e-6 * p.abs().max(1.0)
            })
            .unwrap_or(12) as usize;
        let labels = ticks
            .iter()
            .map(|t| {
                let mut s = format!("{:.*}", decimals, t / scale);
                if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
                    s.remove(0);
                }
                s
            })
            .collect();
        let desc = clean_label(desc);
        let desc = match (exp, desc.is_empty()) {
            (0, _) => desc,
            (e, true) => format!("×10{}", superscript(e)),
            (e, false) => format!("{desc} (×10{})", superscript(e)),
        };
        Axis {
            lo,
            hi,
            ticks,
            labels,
            desc,
        }
    }

    /// The label of the tick nearest to `v` (plotters hands back our ticks).
    fn label_for(&self, v: f64) -> String {
        let mut best: Option<(f64, &String)> = None;
        for (t, l) in self.ticks.iter().zip(&self.labels) {
            let d = (t - v).abs();
            if best.is_none_or(|(bd, _)| d < bd) {
                best = Some((d, l));
            }
        }
        best.map(|(_, l)| l.clone()).unwrap_or_default()
    }

    pub(super) fn max_label_w(&self) -> f64 {
        self.labels
            .iter()
            .map(|l| text_w(l, TICK_PX))
            .fold(0.0, f64::max)
    }

    /// Width of the label area left of the plot (tick labels + rotated
    /// description), drawing units.
    pub(super) fn y_area(&self) -> u32 {
        let desc = if self.desc.is_empty() {
            0.0
        } else {
            DESC_PX * 1.5 * KF
        };
        (18.0 * KF + self.max_label_w() + desc).ceil() as u32
    }

    /// Height of the label area below the plot, drawing units.
    pub(super) fn x_area(&self) -> u32 {
        let desc = if self.desc.is_empty() {
            0.0
        } else {
            (6.0 + DESC_PX * 1.3) * KF
        };
        ((10.0 + TICK_PX * 1.3) * KF + desc).ceil() as u32
    }
}

/// A linear f64 coordinate whose tick marks are exactly our own ticks (no
/// light grid lines), formatted by the mesh's label formatter.
pub(super) struct TickRange {
    lo: f64,
    hi: f64,
    ticks: Vec<f64>,
}

impl TickRange {
    fn of(a: &Axis) -> TickRange {
        TickRange {
            lo: a.lo,
            hi: a.hi,
            ticks: a.ticks.clone(),
        }
    }
}

impl Ranged for TickRange {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let span = self.hi - self.lo;
        let len = limit.1 - limit.0;
        if span.is_nan() || span <= 0.0 || len == 0 || !v.is_finite() {
            return limit.0 + len / 2;
        }
        let f = ((*v - self.lo) / span).clamp(-4.0, 5.0);
        if len > 0 {
            limit.0 + (len as f64 * f + 1e-3).floor() as i32
        } else {
            limit.0 + (len as f64 * f - 1e-3).ceil() as i32
        }
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.lo..self.hi
    }
}

/// Margins around the plot inside the body area (drawing units).
#[derive(Debug, Clone, Copy)]
pub(super) struct Margins {
    pub(super) top: u32,
    pub(super) right: u32,
    pub(super) bottom: u32,
    pub(super) left: u32,
}

impl Margins {
    pub(super) fn for_axes(x: &Axis) -> Margins {
        let last = x.labels.last().map(|l| text_w(l, TICK_PX)).unwrap_or(0.0);
        Margins {
            top: 12 * K,
            right: (last * 0.5 + 8.0 * KF).max(22.0 * KF).ceil() as u32,
            bottom: 6 * K,
            left: 6 * K,
        }
    }
}

/// Build the chart on `area` and draw its frame: axes, ticks, grid, labels.
pub(super) fn build_chart<'a, 'b>(
    area: &'a Area<'b>,
    x: &Axis,
    y: &Axis,
    m: Margins,
    y_area: u32,
) -> DynResult<Chart<'a, 'b>> {
    let mut chart = ChartBuilder::on(area)
        .margin_top(m.top)
        .margin_right(m.right)
        .margin_bottom(m.bottom)
        .margin_left(m.left)
        .x_label_area_size(x.x_area())
        .y_label_area_size(y_area)
        .build_cartesian_2d(TickRange::of(x), TickRange::of(y))?;
    let xf = |v: &f64| x.label_for(*v);
    let yf = |v: &f64| y.label_for(*v);
    let mut mesh = chart.configure_mesh();
    mesh.x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .label_style(text_style(TICK_PX, INK, HPos::Center, VPos::Top))
        .axis_desc_style(text_style(DESC_PX, INK, HPos::Center, VPos::Top))
        .bold_line_style(stroke(GRID, 1.0, 1))
        .light_line_style(stroke(GRID, 0.0, 1))
        .axis_style(stroke(INK, 1.0, 1))
        .set_all_tick_mark_size(5 * KI);
    if !x.desc.is_empty() {
        mesh.x_desc(x.desc.clone());
    }
    if !y.desc.is_empty() {
        mesh.y_desc(y.desc.clone());
    }
    mesh.draw()?;
    Ok(chart)
}

pub(super) fn plot_rect(chart: &Chart<'_, '_>) -> (i32, i32, i32, i32) {
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    (xr.start, yr.start, xr.end, yr.end)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_axis() {
        let a = Axis::linear(0.0, 1.0, 5, "x");
        assert_eq!(a.labels, ["0.0", "0.2", "0.4", "0.6", "0.8", "1.0"]);
        let a = Axis::linear(-1.0, 1.0, 4, "x");
        assert!(a.labels.contains(&"0.0".to_string()) && !a.labels.iter().any(|l| l == "-0.0"));
        let a = Axis::linear(0.0, 2e5, 4, "F [N]");
        assert_eq!(a.desc, "F [N] (×10⁵)");
        let a = Axis::linear(1e-16, 1e-15, 4, "");
        assert_eq!(a.desc, "×10⁻¹⁵");
    }
}
