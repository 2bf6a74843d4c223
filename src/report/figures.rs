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
//!   a conservative estimate of 0.6 em per character. Font sizes are ≥ 13 px
//!   in the 640 px wide coordinate system.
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

use std::collections::{BTreeMap, BTreeSet};
use std::error::Error;
use std::fmt::Write as _;
use std::panic::{AssertUnwindSafe, catch_unwind};

use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

// ---------------------------------------------------------------------------
// Public types
// ---------------------------------------------------------------------------

/// A labelled vertical mark on the pdf figure (e.g. cases A, B, C).
#[derive(Debug, Clone)]
pub struct Mark {
    pub label: String,
    pub x: f64,
}

/// One statistic of a convergence study: its value and a (lo, hi) band at
/// each sample count `n`.
#[derive(Debug, Clone)]
pub struct Band {
    pub label: String,
    pub n: Vec<f64>,
    pub value: Vec<f64>,
    pub lo: Vec<f64>,
    pub hi: Vec<f64>,
}

// ---------------------------------------------------------------------------
// Layout constants and palette
// ---------------------------------------------------------------------------

/// Drawing resolution factor. plotters' SVG backend writes integer
/// coordinates, so every figure is drawn at K× its nominal CSS size (thin
/// lines and orbits stay smooth); the viewBox is in these drawing units and
/// the CSS `max-width` is the nominal size. All lengths below marked
/// "drawing units" are K× CSS px; font sizes (`*_PX`) are nominal CSS px.
const K: u32 = 2;
const KF: f64 = K as f64;
const KI: i32 = K as i32;

/// Figure sizes in drawing units (nominal 640×400 and 400×400 CSS px).
const FIG_W: u32 = 640 * K;
const FIG_H: u32 = 400 * K;
const ORBIT_SIZE: u32 = 400 * K;

/// Rendered font sizes in nominal CSS px (at the figure's design width).
const TICK_PX: f64 = 13.0;
const DESC_PX: f64 = 15.0;
const TITLE_PX: f64 = 16.0;
const LEGEND_PX: f64 = 13.0;
const MARK_PX: f64 = 14.0;
const NOTE_PX: f64 = 17.0;

/// Values of larger magnitude are treated like NaN (keeps spans finite).
const MAX_ABS: f64 = 1e300;

const OI_BLACK: RGBColor = RGBColor(0x00, 0x00, 0x00);
const OI_ORANGE: RGBColor = RGBColor(0xE6, 0x9F, 0x00);
const OI_SKY: RGBColor = RGBColor(0x56, 0xB4, 0xE9);
const OI_GREEN: RGBColor = RGBColor(0x00, 0x9E, 0x73);
const OI_YELLOW: RGBColor = RGBColor(0xF0, 0xE4, 0x42);
const OI_BLUE: RGBColor = RGBColor(0x00, 0x72, 0xB2);
const OI_VERMILLION: RGBColor = RGBColor(0xD5, 0x5E, 0x00);
const OI_PURPLE: RGBColor = RGBColor(0xCC, 0x79, 0xA7);
const OI_GREY: RGBColor = RGBColor(0x99, 0x99, 0x99);
const GRID: RGBColor = RGBColor(0xDD, 0xDD, 0xDD);
const INK: RGBColor = RGBColor(0x22, 0x22, 0x22);
const MUTED: RGBColor = RGBColor(0x55, 0x55, 0x55);
const PAPER: RGBColor = RGBColor(0xFF, 0xFF, 0xFF);

/// Colours for several series (bars, convergence): Okabe–Ito without yellow,
/// which has too little contrast on white.
const SERIES_PALETTE: [RGBColor; 7] = [
    OI_BLUE,
    OI_ORANGE,
    OI_GREEN,
    OI_PURPLE,
    OI_SKY,
    OI_VERMILLION,
    OI_BLACK,
];

/// The motion regimes in legend order: (key, legend text, colour).
const REGIMES: [(&str, &str, RGBColor); 6] = [
    ("no_contact", "no contact", OI_GREY),
    ("impacting", "impacting", OI_BLUE),
    ("impact_sliding", "impact-sliding", OI_VERMILLION),
    ("rubbing", "rubbing", OI_GREEN),
    ("sticking", "sticking", OI_PURPLE),
    ("none", "none", OI_BLACK),
];

/// Colours for regime names outside [`REGIMES`], in sorted-name order.
const EXTRA_REGIME_COLOURS: [RGBColor; 3] = [OI_ORANGE, OI_SKY, OI_YELLOW];

fn hex(c: RGBColor) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

/// Normalised regime key: trimmed, lower case, `-` and spaces become `_`.
fn regime_key(name: &str) -> String {
    name.trim()
        .to_lowercase()
        .chars()
        .map(|c| if c == '-' || c == ' ' { '_' } else { c })
        .collect()
}

/// The fixed colour (`#RRGGBB`) of a known motion regime (`no_contact`,
/// `impacting`, `impact_sliding`, `rubbing`, `sticking`, `none`; case,
/// `-` and spaces are forgiven), for use in HTML tables next to the figures.
pub fn regime_colour(regime: &str) -> Option<String> {
    let key = regime_key(regime);
    REGIMES.iter().find(|r| r.0 == key).map(|r| hex(r.2))
}

/// The human-readable legend text of a regime (`no_contact` → `no contact`,
/// `impact_sliding` → `impact-sliding`; unknown names: `_` → space).
pub fn regime_label(regime: &str) -> String {
    let key = regime_key(regime);
    match REGIMES.iter().find(|r| r.0 == key) {
        Some(r) => r.1.to_string(),
        None => regime.trim().replace('_', " "),
    }
}

// ---------------------------------------------------------------------------
// Small helpers: numbers, text, styles
// ---------------------------------------------------------------------------

type DynResult<T> = Result<T, Box<dyn Error>>;
type Area<'b> = DrawingArea<SVGBackend<'b>, Shift>;
type Coord2 = Cartesian2d<TickRange, TickRange>;
type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Coord2>;

fn ok(v: f64) -> bool {
    v.is_finite() && v.abs() <= MAX_ABS
}

fn data_range(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .into_iter()
        .filter(|v| ok(*v))
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

fn merge(a: Option<(f64, f64)>, b: Option<(f64, f64)>) -> Option<(f64, f64)> {
    match (a, b) {
        (Some((a0, a1)), Some((b0, b1))) => Some((a0.min(b0), a1.max(b1))),
        (x, None) => x,
        (None, y) => y,
    }
}

/// Widen a range by `frac` of its span on both sides; a degenerate range
/// (one value, or a span lost in rounding) gets ±5 % of its magnitude, or ±1.
fn pad_range((lo, hi): (f64, f64), frac: f64) -> (f64, f64) {
    let span = hi - lo;
    let mag = lo.abs().max(hi.abs());
    if span.partial_cmp(&(mag * 1e-9)) != Some(std::cmp::Ordering::Greater) || span < 1e-280 {
        let half = if mag > 1e-280 { mag * 0.05 } else { 1.0 };
        let c = 0.5 * (lo + hi);
        return (c - half, c + half);
    }
    (lo - span * frac, hi + span * frac)
}

/// Estimated rendered width of a text (0.6 em per character), drawing units.
fn text_w(s: &str, px: f64) -> f64 {
    s.chars().count() as f64 * 0.6 * px * KF
}

fn superscript(n: i32) -> String {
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

/// A text style of `px` nominal CSS pixels (the SVG backend writes
/// `font-size = size / 1.24`, so the size given to plotters is `px * 1.24`,
/// times K for the drawing resolution).
fn text_style(px: f64, color: RGBColor, h: HPos, v: VPos) -> TextStyle<'static> {
    TextStyle {
        font: FontDesc::new(FontFamily::SansSerif, px * 1.24 * KF, FontStyle::Normal),
        color: color.to_backend_color(),
        pos: Pos::new(h, v),
    }
}

fn bold(style: TextStyle<'static>) -> TextStyle<'static> {
    TextStyle {
        font: style.font.style(FontStyle::Bold),
        ..style
    }
}

/// An outline style; `width` in CSS px.
fn stroke(c: RGBColor, alpha: f64, width: u32) -> ShapeStyle {
    ShapeStyle {
        color: c.mix(alpha),
        filled: false,
        stroke_width: width * K,
    }
}

fn fill(c: RGBColor, alpha: f64) -> ShapeStyle {
    ShapeStyle {
        color: c.mix(alpha),
        filled: true,
        stroke_width: K,
    }
}

fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '&' => out.push_str("&amp;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c if (c as u32) < 0x20 && c != '\t' && c != '\n' && c != '\r' => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// Remove control characters that XML forbids from a user label.
fn clean_label(s: &str) -> String {
    s.chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect()
}

/// Split a sequence of optional points into runs of valid points.
fn runs<T: Copy>(points: impl IntoIterator<Item = Option<T>>) -> Vec<Vec<T>> {
    let mut out = Vec::new();
    let mut cur = Vec::new();
    for p in points {
        match p {
            Some(p) => cur.push(p),
            None => {
                if !cur.is_empty() {
                    out.push(std::mem::take(&mut cur));
                }
            }
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

// ---------------------------------------------------------------------------
// Axes
// ---------------------------------------------------------------------------

/// One axis: data range, tick positions with their labels, description.
#[derive(Debug, Clone)]
struct Axis {
    lo: f64,
    hi: f64,
    ticks: Vec<f64>,
    labels: Vec<String>,
    desc: String,
}

impl Axis {
    /// A linear axis over `lo..hi` (lo < hi, both finite) with about
    /// `target` "nice" ticks (1, 2, 2.5, 5 × 10^k). Very large or very small
    /// magnitudes get a common factor "(×10ⁿ)" appended to the description.
    fn linear(lo: f64, hi: f64, target: usize, desc: &str) -> Axis {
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

    fn max_label_w(&self) -> f64 {
        self.labels
            .iter()
            .map(|l| text_w(l, TICK_PX))
            .fold(0.0, f64::max)
    }

    /// Width of the label area left of the plot (tick labels + rotated
    /// description), drawing units.
    fn y_area(&self) -> u32 {
        let desc = if self.desc.is_empty() {
            0.0
        } else {
            DESC_PX * 1.5 * KF
        };
        (18.0 * KF + self.max_label_w() + desc).ceil() as u32
    }

    /// Height of the label area below the plot, drawing units.
    fn x_area(&self) -> u32 {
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
struct TickRange {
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
struct Margins {
    top: u32,
    right: u32,
    bottom: u32,
    left: u32,
}

impl Margins {
    fn for_axes(x: &Axis) -> Margins {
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
fn build_chart<'a, 'b>(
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

fn plot_rect(chart: &Chart<'_, '_>) -> (i32, i32, i32, i32) {
    let (xr, yr) = chart.plotting_area().get_pixel_range();
    (xr.start, yr.start, xr.end, yr.end)
}

// ---------------------------------------------------------------------------
// Header: title and legend
// ---------------------------------------------------------------------------

#[derive(Debug, Clone, Copy)]
enum Sym {
    Swatch(RGBColor, f64),
    Line(RGBColor),
    Dot(RGBColor),
    Band(RGBColor),
    Rug,
    Dash,
    Circle(RGBColor),
}

#[derive(Debug, Clone)]
struct Entry {
    sym: Sym,
    text: String,
}

impl Entry {
    fn new(sym: Sym, text: impl Into<String>) -> Entry {
        Entry {
            sym,
            text: clean_label(&text.into()),
        }
    }
    /// Width of the entry including the gap after it, drawing units.
    fn width(&self) -> f64 {
        (22.0 + 6.0 + 16.0) * KF + text_w(&self.text, LEGEND_PX)
    }
}

/// Height of one legend row, drawing units.
const ROW_H: i32 = 22 * KI;

/// Title and legend above the plot.
struct Header {
    title: String,
    entries: Vec<Entry>,
    rows: Vec<Vec<usize>>,
    title_h: u32,
    height: u32,
}

impl Header {
    fn new(title: &str, entries: Vec<Entry>, w: u32) -> Header {
        let title = clean_label(title.trim());
        let avail = w as f64 - 20.0 * KF;
        let mut rows: Vec<Vec<usize>> = Vec::new();
        let mut used = f64::INFINITY;
        for (i, e) in entries.iter().enumerate() {
            let ew = e.width();
            if used + ew > avail || rows.is_empty() {
                rows.push(vec![i]);
                used = ew;
            } else if let Some(r) = rows.last_mut() {
                r.push(i);
                used += ew;
            }
        }
        let title_h = if title.is_empty() {
            0
        } else {
            (TITLE_PX * 2.0 * KF).ceil() as u32
        };
        let legend_h = if rows.is_empty() {
            0
        } else {
            rows.len() as u32 * ROW_H as u32 + 6 * K
        };
        let height = 6 * K + title_h + legend_h;
        Header {
            title,
            entries,
            rows,
            title_h,
            height,
        }
    }

    fn draw(&self, root: &Area<'_>, w: u32) -> DynResult<()> {
        if !self.title.is_empty() {
            let st = bold(text_style(TITLE_PX, INK, HPos::Center, VPos::Top));
            root.draw(&Text::new(self.title.clone(), (w as i32 / 2, 8 * KI), st))?;
        }
        for (r, row) in self.rows.iter().enumerate() {
            let row_w: f64 = row.iter().map(|&i| self.entries[i].width()).sum::<f64>() - 16.0 * KF;
            let mut x = ((w as f64 - row_w) / 2.0).max(4.0 * KF).round() as i32;
            let cy = 6 * KI + self.title_h as i32 + r as i32 * ROW_H + ROW_H / 2;
            for &i in row {
                let e = &self.entries[i];
                draw_symbol(root, e.sym, x, cy)?;
                let st = text_style(LEGEND_PX, INK, HPos::Left, VPos::Center);
                root.draw(&Text::new(e.text.clone(), (x + 28 * KI, cy), st))?;
                x += e.width().round() as i32;
            }
        }
        Ok(())
    }
}

/// A legend symbol 22 CSS px wide starting at `x`, centred on `cy`.
fn draw_symbol(root: &Area<'_>, sym: Sym, x: i32, cy: i32) -> DynResult<()> {
    let k = KI;
    match sym {
        Sym::Swatch(c, a) => {
            root.draw(&Rectangle::new(
                [(x, cy - 6 * k), (x + 22 * k, cy + 6 * k)],
                fill(c, a),
            ))?;
        }
        Sym::Line(c) => {
            root.draw(&PathElement::new(
                vec![(x, cy), (x + 22 * k, cy)],
                stroke(c, 1.0, 2),
            ))?;
        }
        Sym::Dot(c) => {
            root.draw(&Circle::new((x + 11 * k, cy), 5 * K, fill(c, 0.85)))?;
        }
        Sym::Circle(c) => {
            root.draw(&Circle::new((x + 11 * k, cy), 6 * K, stroke(c, 1.0, 2)))?;
        }
        Sym::Band(c) => {
            root.draw(&Rectangle::new(
                [(x, cy - 7 * k), (x + 22 * k, cy + 7 * k)],
                fill(c, 0.22),
            ))?;
            root.draw(&PathElement::new(
                vec![(x, cy), (x + 22 * k, cy)],
                stroke(c, 1.0, 2),
            ))?;
        }
        Sym::Rug => {
            for dx in [4, 9, 11, 17] {
                root.draw(&PathElement::new(
                    vec![(x + dx * k, cy - 6 * k), (x + dx * k, cy + 6 * k)],
                    stroke(INK, 0.6, 1),
                ))?;
            }
        }
        Sym::Dash => {
            dashed_vline(root, x + 11 * k, cy - 8 * k, cy + 8 * k, INK)?;
        }
    }
    Ok(())
}

/// A vertical dashed line in drawing units (dashes of 5 CSS px, gaps of 4).
fn dashed_vline(root: &Area<'_>, x: i32, y0: i32, y1: i32, c: RGBColor) -> DynResult<()> {
    let mut y = y0;
    while y < y1 {
        let e = (y + 5 * KI).min(y1);
        root.draw(&PathElement::new(vec![(x, y), (x, e)], stroke(c, 0.85, 2)))?;
        y += 9 * KI;
    }
    Ok(())
}

// ---------------------------------------------------------------------------
// Rendering frame: backend, post-processing, fallbacks
// ---------------------------------------------------------------------------

/// The root tag that replaces plotters' one (see the module docs); `w`, `h`
/// in drawing units.
fn root_tag(w: u32, h: u32, aria: &str) -> String {
    let a = xml_escape(&clean_label(aria));
    let css_w = w / K;
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {w} {h}\" width=\"100%\" \
         preserveAspectRatio=\"xMidYMid meet\" style=\"max-width:{css_w}px;height:auto\" \
         font-family=\"sans-serif\" role=\"img\" aria-label=\"{a}\">\n<title>{a}</title>\n"
    )
}

/// A figure holding only a centred note (empty input, failure).
fn note_svg(w: u32, h: u32, title: &str, note: &str) -> String {
    let title = clean_label(title.trim());
    let aria = if title.is_empty() {
        note.to_string()
    } else {
        format!("{title}: {note}")
    };
    let mut s = root_tag(w, h, &aria);
    let _ = writeln!(
        s,
        "<rect x=\"0\" y=\"0\" width=\"{w}\" height=\"{h}\" fill=\"#FFFFFF\" stroke=\"#DDDDDD\"/>"
    );
    if !title.is_empty() {
        let _ = writeln!(
            s,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-family=\"sans-serif\" \
             font-size=\"{}\" font-weight=\"bold\" fill=\"#222222\">{}</text>",
            w / 2,
            (TITLE_PX * 1.6 * KF) as u32,
            TITLE_PX * KF,
            xml_escape(&title)
        );
    }
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" dominant-baseline=\"middle\" \
         font-family=\"sans-serif\" font-size=\"{}\" fill=\"#555555\">{}</text>",
        w / 2,
        h / 2,
        NOTE_PX * KF,
        xml_escape(note)
    );
    s.push_str("</svg>\n");
    s
}

fn no_data(w: u32, h: u32, title: &str) -> String {
    note_svg(w, h, title, "no data")
}

/// Render with plotters into a string, then rewrite the root tag. Any error
/// or panic inside `draw` gives a note figure instead.
fn render<F>(w: u32, h: u32, aria: &str, draw: F) -> String
where
    F: FnOnce(&Area<'_>) -> DynResult<()>,
{
    let result = catch_unwind(AssertUnwindSafe(|| -> DynResult<String> {
        let mut buf = String::new();
        {
            let root = SVGBackend::with_string(&mut buf, (w, h)).into_drawing_area();
            root.fill(&PAPER)?;
            draw(&root)?;
            root.present()?;
        }
        Ok(buf)
    }));
    let raw = match result {
        Ok(Ok(raw)) => raw,
        _ => return note_svg(w, h, aria, "figure could not be drawn"),
    };
    match (raw.starts_with("<svg"), raw.find('>')) {
        (true, Some(end)) => {
            let mut out = root_tag(w, h, aria);
            out.push_str(&tidy_font_sizes(raw[end + 1..].trim_start_matches('\n')));
            out
        }
        _ => note_svg(w, h, aria, "figure could not be drawn"),
    }
}

/// Round the `font-size` values plotters writes (`size / 1.24`, e.g.
/// `26.000000000000004`) to two decimals.
fn tidy_font_sizes(svg: &str) -> String {
    const KEY: &str = "font-size=\"";
    let mut out = String::with_capacity(svg.len());
    let mut rest = svg;
    while let Some(p) = rest.find(KEY) {
        let (head, tail) = rest.split_at(p + KEY.len());
        out.push_str(head);
        let end = tail.find('"').unwrap_or(tail.len());
        let num = &tail[..end];
        match num.parse::<f64>() {
            Ok(v) if v.is_finite() => {
                let _ = write!(out, "{}", (v * 100.0).round() / 100.0);
            }
            _ => out.push_str(num),
        }
        rest = &tail[end..];
    }
    out.push_str(rest);
    out
}

/// Keep the points of a path that fall on a new pixel (consecutive duplicates
/// in pixel space are dropped; the last point is always kept).
fn dedup_pixels(chart: &Chart<'_, '_>, pts: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(pts.len().min(4096));
    let mut last_px = None;
    for (i, p) in pts.iter().enumerate() {
        let px = chart.backend_coord(p);
        if last_px != Some(px) || i + 1 == pts.len() {
            if i + 1 == pts.len() && last_px == Some(px) {
                out.pop();
            }
            out.push(*p);
            last_px = Some(px);
        }
    }
    out
}

/// For a run with non-decreasing x and many more points than pixel columns,
/// keep per column the first, lowest, highest and last point (the drawn
/// envelope stays the same). Other runs only lose duplicate pixels.
fn decimate(chart: &Chart<'_, '_>, pts: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let monotone = pts.windows(2).all(|w| w[0].0 <= w[1].0);
    if !monotone || pts.len() < 2048 {
        return dedup_pixels(chart, pts);
    }
    let mut out = Vec::new();
    let mut i = 0;
    while i < pts.len() {
        let col = chart.backend_coord(&pts[i]).0;
        let mut j = i;
        let (mut lo, mut hi) = (i, i);
        while j < pts.len() && chart.backend_coord(&pts[j]).0 == col {
            if pts[j].1 < pts[lo].1 {
                lo = j;
            }
            if pts[j].1 > pts[hi].1 {
                hi = j;
            }
            j += 1;
        }
        let mut keep = [i, lo, hi, j - 1];
        keep.sort_unstable();
        let mut prev = None;
        for k in keep {
            if prev != Some(k) {
                out.push(pts[k]);
                prev = Some(k);
            }
        }
        i = j;
    }
    out
}

// ---------------------------------------------------------------------------
// pdf figure
// ---------------------------------------------------------------------------

/// The unit at the end of an axis label, "W̄ [mm³/s]" or "W̄ (mW)", with
/// its bracket pair. A "(…)" only counts when a space (or nothing) precedes
/// it, so "sqrt(x)" has no unit.
fn trailing_unit(label: &str) -> Option<(char, &str, char)> {
    let t = label.trim_end();
    let (open, close) = match t.chars().last()? {
        ']' => ('[', ']'),
        ')' => ('(', ')'),
        _ => return None,
    };
    let body = &t[..t.len() - 1];
    let mut depth = 0usize;
    for (i, c) in body.char_indices().rev() {
        if c == close {
            depth += 1;
        } else if c == open {
            if depth > 0 {
                depth -= 1;
                continue;
            }
            let before = body[..i].chars().last();
            if open == '(' && before.is_some_and(|b| !b.is_whitespace()) {
                return None;
            }
            let unit = body[i + 1..].trim();
            return Some((open, unit, close));
        }
    }
    None
}

/// "probability density [1/(unit)]" from an x label ending in "[unit]" (or
/// "(1/unit)" from one ending in "(unit)").
fn density_label(x_label: &str) -> String {
    match trailing_unit(x_label) {
        Some((o, u, c)) if !(u.is_empty() || u == "-" || u == "1") => {
            if u.contains(['/', ' ', '·', '*']) {
                format!("probability density {o}1/({u}){c}")
            } else {
                format!("probability density {o}1/{u}{c}")
            }
        }
        _ => "probability density (1/unit of x)".to_string(),
    }
}

/// Probability density of W̄ (paper Figs. 6–7): histogram bars (density),
/// KDE curve, rug of the samples, and labelled vertical marks (cases A/B/C).
///
/// `edges` has one more entry than `density` (bar `i` spans
/// `edges[i]..edges[i+1]`); `kde_x`/`kde_y` are paired; the y axis is
/// "probability density [1/(unit of x)]", the unit taken from the last
/// `[...]` in `x_label`.
pub fn pdf_figure(
    edges: &[f64],
    density: &[f64],
    kde_x: &[f64],
    kde_y: &[f64],
    samples: &[f64],
    marks: &[Mark],
    x_label: &str,
) -> String {
    let aria = format!("Probability density of {}", x_label.trim());
    let nb = edges.len().saturating_sub(1).min(density.len());
    let bars: Vec<(f64, f64, f64)> = (0..nb)
        .filter_map(|i| {
            let (a, b, d) = (edges[i], edges[i + 1], density[i]);
            (ok(a) && ok(b) && ok(d) && a != b).then(|| (a.min(b), a.max(b), d.max(0.0)))
        })
        .collect();
    let kde: Vec<Vec<(f64, f64)>> = runs(
        kde_x
            .iter()
            .zip(kde_y)
            .map(|(&x, &y)| (ok(x) && ok(y)).then_some((x, y))),
    );
    let rug: Vec<f64> = samples.iter().copied().filter(|v| ok(*v)).collect();
    let mut marks: Vec<Mark> = marks
        .iter()
        .filter(|m| ok(m.x))
        .map(|m| Mark {
            label: clean_label(m.label.trim()),
            x: m.x,
        })
        .collect();
    marks.sort_by(|a, b| a.x.total_cmp(&b.x));
    if bars.is_empty() && kde.is_empty() && rug.is_empty() {
        return no_data(FIG_W, FIG_H, &aria);
    }

    let xr = [
        data_range(bars.iter().flat_map(|b| [b.0, b.1])),
        data_range(kde.iter().flatten().map(|p| p.0)),
        data_range(rug.iter().copied()),
        data_range(marks.iter().map(|m| m.x)),
    ]
    .into_iter()
    .fold(None, merge)
    .unwrap_or((0.0, 1.0));
    let (x0, x1) = pad_range(xr, 0.03);
    let ymax = data_range(
        bars.iter()
            .map(|b| b.2)
            .chain(kde.iter().flatten().map(|p| p.1)),
    )
    .map(|r| r.1)
    .filter(|m| *m > 0.0)
    .unwrap_or(1.0);
    let headroom = if marks.is_empty() { 1.08 } else { 1.2 };
    let x = Axis::linear(x0, x1, 7, x_label);
    let y = Axis::linear(0.0, ymax * headroom, 5, &density_label(x_label));

    let mut entries = Vec::new();
    if !bars.is_empty() {
        entries.push(Entry::new(Sym::Swatch(OI_SKY, 0.6), "histogram (density)"));
    }
    if !kde.is_empty() {
        entries.push(Entry::new(
            Sym::Line(OI_VERMILLION),
            "smoothed density (KDE)",
        ));
    }
    if !rug.is_empty() {
        entries.push(Entry::new(Sym::Rug, "samples (one tick each)"));
    }
    if !marks.is_empty() {
        entries.push(Entry::new(Sym::Dash, "marked cases"));
    }
    let header = Header::new("", entries, FIG_W);

    render(FIG_W, FIG_H, &aria, |root| {
        header.draw(root, FIG_W)?;
        let (_, body) = root.split_vertically(header.height);
        let mut chart = build_chart(&body, &x, &y, Margins::for_axes(&x), y.y_area())?;
        chart.draw_series(
            bars.iter()
                .map(|&(a, b, d)| Rectangle::new([(a, 0.0), (b, d)], fill(OI_SKY, 0.6))),
        )?;
        chart.draw_series(
            bars.iter()
                .map(|&(a, b, d)| Rectangle::new([(a, 0.0), (b, d)], stroke(PAPER, 1.0, 1))),
        )?;
        for run in &kde {
            let pts = dedup_pixels(&chart, run);
            chart.draw_series(LineSeries::new(pts, stroke(OI_VERMILLION, 1.0, 2)))?;
        }
        // rug: one tick per occupied pixel column
        let mut cols: BTreeMap<i32, f64> = BTreeMap::new();
        for &v in &rug {
            cols.entry(chart.backend_coord(&(v, 0.0)).0).or_insert(v);
        }
        let (px0, py0, px1, py1) = plot_rect(&chart);
        let rug_h = ((py1 - py0) / 22).max(5 * KI);
        for (&cx, _) in cols.iter() {
            root.draw(&PathElement::new(
                vec![(cx, py1 - 1), (cx, py1 - 1 - rug_h)],
                stroke(INK, 0.6, 1),
            ))?;
        }
        // marks: dashed line + bold label, staggered when labels would touch
        let mut level_right: Vec<i32> = vec![i32::MIN; 3];
        for mk in &marks {
            let cx = chart.backend_coord(&(mk.x, 0.0)).0;
            dashed_vline(root, cx, py0, py1, INK)?;
            if mk.label.is_empty() {
                continue;
            }
            let tw = text_w(&mk.label, MARK_PX).ceil() as i32;
            let gap = 4 * KI;
            let right_side = cx + gap + tw <= px1;
            let (left, right) = if right_side {
                (cx + gap, cx + gap + tw)
            } else {
                (cx - gap - tw, cx - gap)
            };
            let level = level_right
                .iter()
                .position(|&r| r + gap < left)
                .unwrap_or(0);
            level_right[level] = right;
            let ty = py0 + 3 * KI + level as i32 * (MARK_PX as i32 + 5) * KI;
            let (h, tx) = if right_side {
                (HPos::Left, left)
            } else {
                (HPos::Right, right)
            };
            let st = bold(text_style(MARK_PX, INK, h, VPos::Top));
            root.draw(&Text::new(mk.label.clone(), (tx, ty), st))?;
            let _ = px0;
        }
        Ok(())
    })
}

// ---------------------------------------------------------------------------
// scatter figure
// ---------------------------------------------------------------------------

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
    if by_key.is_empty() {
        return no_data(FIG_W, FIG_H, &aria);
    }
    // groups in canonical order, then unknown names in sorted order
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
    let xr = data_range(groups.iter().flat_map(|g| g.2.iter().map(|p| p.0)));
    let yr = data_range(groups.iter().flat_map(|g| g.2.iter().map(|p| p.1)));
    let (Some(xr), Some(yr)) = (xr, yr) else {
        return no_data(FIG_W, FIG_H, &aria);
    };
    let (x0, x1) = pad_range(xr, 0.04);
    let (y0, y1) = pad_range(yr, 0.06);
    let xa = Axis::linear(x0, x1, 7, x_label);
    let ya = Axis::linear(y0, y1, 5, y_label);
    let entries = groups
        .iter()
        .map(|(label, c, pts)| Entry::new(Sym::Dot(*c), format!("{label} ({})", pts.len())))
        .collect();
    let header = Header::new("", entries, FIG_W);

    render(FIG_W, FIG_H, &aria, |root| {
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
                    .map(|p| Circle::new(p, 3 * K, fill(*c, 0.8))),
            )?;
        }
        Ok(())
    })
}

// ---------------------------------------------------------------------------
// orbit figure
// ---------------------------------------------------------------------------

/// Tube orbit inside the clearance circle: the trajectory (ux, uy) in mm and
/// the circle of radius `clearance_mm` centred at (cx_mm, cy_mm), with equal
/// scales on both axes (400×400). A non-finite or non-positive clearance, or
/// a non-finite centre, leaves the circle out.
pub fn orbit_figure(
    ux_mm: &[f64],
    uy_mm: &[f64],
    cx_mm: f64,
    cy_mm: f64,
    clearance_mm: f64,
    title: &str,
) -> String {
    let (w, h) = (ORBIT_SIZE, ORBIT_SIZE);
    let aria = if title.trim().is_empty() {
        "Tube orbit inside the clearance circle".to_string()
    } else {
        title.trim().to_string()
    };
    let path = runs(
        ux_mm
            .iter()
            .zip(uy_mm)
            .map(|(&x, &y)| (ok(x) && ok(y)).then_some((x, y))),
    );
    if path.is_empty() {
        return no_data(w, h, title);
    }
    let circle: Option<Vec<(f64, f64)>> =
        (ok(cx_mm) && ok(cy_mm) && ok(clearance_mm) && clearance_mm > 0.0).then(|| {
            (0..=360)
                .map(|k| {
                    let a = (k as f64).to_radians();
                    (
                        cx_mm + clearance_mm * a.cos(),
                        cy_mm + clearance_mm * a.sin(),
                    )
                })
                .collect()
        });
    let xr = merge(
        data_range(path.iter().flatten().map(|p| p.0)),
        circle
            .as_ref()
            .and_then(|c| data_range(c.iter().map(|p| p.0))),
    );
    let yr = merge(
        data_range(path.iter().flatten().map(|p| p.1)),
        circle
            .as_ref()
            .and_then(|c| data_range(c.iter().map(|p| p.1))),
    );
    let (Some(xr), Some(yr)) = (xr, yr) else {
        return no_data(w, h, title);
    };
    let (xr, yr) = (pad_range(xr, 0.05), pad_range(yr, 0.05));

    let mut entries = vec![Entry::new(Sym::Line(OI_BLUE), "tube orbit")];
    if circle.is_some() {
        entries.push(Entry::new(Sym::Circle(OI_VERMILLION), "clearance circle"));
    }
    let header = Header::new(title, entries, w);
    let body_h = h - header.height.min(h - 100 * K);
    let x_desc = "horizontal displacement u_x [mm]";
    let y_desc = "vertical displacement u_y [mm]";

    // Equal scales: widen the shorter range so that mm per pixel is the same on
    // both axes. The y label area depends on the tick labels, which depend on
    // the range, so settle it in two passes (the area never shrinks).
    let equalise = |y_area: u32| {
        let probe_x = Axis::linear(xr.0, xr.1, 5, x_desc);
        let m = Margins::for_axes(&probe_x);
        let pw = w.saturating_sub(m.left + m.right + y_area).max(10 * K) as f64;
        let ph = body_h
            .saturating_sub(m.top + m.bottom + probe_x.x_area())
            .max(10 * K) as f64;
        let scale = ((xr.1 - xr.0) / pw).max((yr.1 - yr.0) / ph);
        let (cx, cy) = (0.5 * (xr.0 + xr.1), 0.5 * (yr.0 + yr.1));
        let (hx, hy) = (0.5 * scale * pw, 0.5 * scale * ph);
        let xa = Axis::linear(cx - hx, cx + hx, 5, x_desc);
        let ya = Axis::linear(cy - hy, cy + hy, 5, y_desc);
        let m2 = Margins::for_axes(&xa);
        (xa, ya, m2, m)
    };
    let mut y_area = 60 * K;
    let (mut xa, mut ya, mut m2, mut m) = equalise(y_area);
    for _ in 0..2 {
        if ya.y_area() > y_area || m2.right != m.right {
            y_area = y_area.max(ya.y_area());
            (xa, ya, m2, m) = equalise(y_area);
        }
    }
    let _ = m2;

    render(w, h, &aria, |root| {
        header.draw(root, w)?;
        let (_, body) = root.split_vertically(h - body_h);
        let mut chart = build_chart(&body, &xa, &ya, m, y_area)?;
        if let Some(c) = &circle {
            chart.draw_series(LineSeries::new(c.clone(), stroke(OI_VERMILLION, 1.0, 2)))?;
            // centre cross
            let (px, py) = chart.backend_coord(&(cx_mm, cy_mm));
            let d = 5 * KI;
            for (a, b) in [((px - d, py), (px + d, py)), ((px, py - d), (px, py + d))] {
                root.draw(&PathElement::new(vec![a, b], stroke(OI_VERMILLION, 1.0, 1)))?;
            }
        }
        for run in &path {
            let pts = dedup_pixels(&chart, run);
            chart.draw_series(LineSeries::new(pts, stroke(OI_BLUE, 0.85, 1)))?;
        }
        Ok(())
    })
}

// ---------------------------------------------------------------------------
// time series figure
// ---------------------------------------------------------------------------

/// A time series, e.g. F_n(t) over a few drive cycles. Non-finite points
/// break the line; long series are thinned to a per-pixel min/max envelope.
pub fn series_figure(t: &[f64], y: &[f64], x_label: &str, y_label: &str, title: &str) -> String {
    let aria = if title.trim().is_empty() {
        format!("{} versus {}", y_label.trim(), x_label.trim())
    } else {
        title.trim().to_string()
    };
    let path = runs(
        t.iter()
            .zip(y)
            .map(|(&a, &b)| (ok(a) && ok(b)).then_some((a, b))),
    );
    let xr = data_range(path.iter().flatten().map(|p| p.0));
    let yr = data_range(path.iter().flatten().map(|p| p.1));
    let (Some(xr), Some(yr)) = (xr, yr) else {
        return no_data(FIG_W, FIG_H, title);
    };
    let (x0, x1) = pad_range(xr, 0.0);
    let (y0, y1) = pad_range(yr, 0.06);
    let xa = Axis::linear(x0, x1, 7, x_label);
    let ya = Axis::linear(y0, y1, 5, y_label);
    let header = Header::new(title, Vec::new(), FIG_W);

    render(FIG_W, FIG_H, &aria, |root| {
        header.draw(root, FIG_W)?;
        let (_, body) = root.split_vertically(header.height);
        let mut chart = build_chart(&body, &xa, &ya, Margins::for_axes(&xa), ya.y_area())?;
        if ya.lo < 0.0 && ya.hi > 0.0 {
            chart.draw_series(LineSeries::new(
                vec![(xa.lo, 0.0), (xa.hi, 0.0)],
                stroke(MUTED, 0.7, 1),
            ))?;
        }
        for run in &path {
            let pts = decimate(&chart, run);
            if pts.len() == 1 {
                chart.draw_series(std::iter::once(Circle::new(
                    pts[0],
                    2 * K,
                    fill(OI_BLUE, 1.0),
                )))?;
            } else {
                chart.draw_series(LineSeries::new(pts, stroke(OI_BLUE, 1.0, 2)))?;
            }
        }
        Ok(())
    })
}

// ---------------------------------------------------------------------------
// grouped bars
// ---------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------
// convergence figure
// ---------------------------------------------------------------------------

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

// ---------------------------------------------------------------------------
// 2-D map
// ---------------------------------------------------------------------------

/// Viridis-like sequential colour map (colour-blind safe), `t` in 0..=1.
fn viridis(t: f64) -> RGBColor {
    const ANCHORS: [(u8, u8, u8); 9] = [
        (0x44, 0x01, 0x54),
        (0x47, 0x2D, 0x7B),
        (0x3B, 0x52, 0x8B),
        (0x2C, 0x72, 0x8E),
        (0x21, 0x91, 0x8C),
        (0x28, 0xAE, 0x80),
        (0x5E, 0xC9, 0x62),
        (0xAD, 0xDC, 0x30),
        (0xFD, 0xE7, 0x25),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let f = t * (ANCHORS.len() - 1) as f64;
    let i = (f.floor() as usize).min(ANCHORS.len() - 2);
    let u = f - i as f64;
    let (a, b) = (ANCHORS[i], ANCHORS[i + 1]);
    let mix = |p: u8, q: u8| (p as f64 + (q as f64 - p as f64) * u).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Cell edges from cell centres (midpoints; the outer edges mirror the first
/// and last half-gaps). `None` unless the centres are finite and strictly
/// increasing.
fn cell_edges(c: &[f64]) -> Option<Vec<f64>> {
    if c.is_empty() || !c.iter().all(|v| ok(*v)) || !c.windows(2).all(|w| w[0] < w[1]) {
        return None;
    }
    if c.len() == 1 {
        let half = if c[0] != 0.0 { c[0].abs() * 0.05 } else { 0.5 };
        return Some(vec![c[0] - half, c[0] + half]);
    }
    let mut e = Vec::with_capacity(c.len() + 1);
    e.push(c[0] - 0.5 * (c[1] - c[0]));
    for w in c.windows(2) {
        e.push(0.5 * (w[0] + w[1]));
    }
    let n = c.len();
    e.push(c[n - 1] + 0.5 * (c[n - 1] - c[n - 2]));
    Some(e)
}

/// A 2-D map of a value over two axes (e.g. a suitability map): `x` and `y`
/// are cell centres (finite, strictly increasing), `z[j][i]` is the value at
/// (`x[i]`, `y[j]`). Cells with a non-finite value are left blank. A vertical
/// colour bar (viridis) labelled `z_label` sits on the right.
pub fn map_figure(
    x: &[f64],
    y: &[f64],
    z: &[Vec<f64>],
    x_label: &str,
    y_label: &str,
    z_label: &str,
    title: &str,
) -> String {
    map_figure_marked(x, y, z, x_label, y_label, z_label, title, &[], None)
}

/// A labelled point on a map (e.g. where a named case falls).
#[derive(Debug, Clone, PartialEq)]
pub struct MapMark {
    pub label: String,
    pub x: f64,
    pub y: f64,
}

/// [`map_figure`] with labelled points drawn on top (a ring and a bold label; points
/// outside the map's cells are drawn at its edge).
#[allow(clippy::too_many_arguments)]
pub fn map_figure_marked(
    x: &[f64],
    y: &[f64],
    z: &[Vec<f64>],
    x_label: &str,
    y_label: &str,
    z_label: &str,
    title: &str,
    marks: &[MapMark],
    z_range: Option<(f64, f64)>,
) -> String {
    let aria = if title.trim().is_empty() {
        format!(
            "Map of {} over {} and {}",
            z_label.trim(),
            x_label.trim(),
            y_label.trim()
        )
    } else {
        title.trim().to_string()
    };
    let (Some(xe), Some(ye)) = (cell_edges(x), cell_edges(y)) else {
        return no_data(FIG_W, FIG_H, title);
    };
    let cells: Vec<(usize, usize, f64)> = (0..y.len())
        .flat_map(|j| (0..x.len()).map(move |i| (i, j)))
        .filter_map(|(i, j)| {
            let v = z.get(j)?.get(i).copied()?;
            ok(v).then_some((i, j, v))
        })
        .collect();
    let Some(zr) = data_range(cells.iter().map(|c| c.2)) else {
        return no_data(FIG_W, FIG_H, title);
    };
    let (z0, z1) = match z_range {
        Some((a, b)) if a.is_finite() && b.is_finite() && b > a => (a.min(zr.0), b.max(zr.1)),
        _ if zr.1 > zr.0 => zr,
        _ => pad_range(zr, 0.0),
    };
    let za = Axis::linear(z0, z1, 5, z_label);
    let xa = Axis::linear(xe[0], xe[xe.len() - 1], 6, x_label);
    let ya = Axis::linear(ye[0], ye[ye.len() - 1], 5, y_label);
    let header = Header::new(title, Vec::new(), FIG_W);
    // room on the right for the colour bar, its tick labels and its label
    let bar_room = ((14.0 + 18.0 + 8.0 + 10.0 + DESC_PX * 1.5) * KF + za.max_label_w()).ceil();
    let mut m = Margins::for_axes(&xa);
    m.right = m.right.max(bar_room as u32 + 6 * K);

    render(FIG_W, FIG_H, &aria, |root| {
        header.draw(root, FIG_W)?;
        let (_, body) = root.split_vertically(header.height);
        let chart = build_chart(&body, &xa, &ya, m, ya.y_area())?;
        // cells in drawing units, each one unit larger to the right and top
        // so that neighbours overlap (no anti-aliasing seams between cells)
        for &(i, j, v) in &cells {
            let t = (v - z0) / (z1 - z0);
            let (ax, ay) = chart.backend_coord(&(xe[i], ye[j]));
            let (bx, by) = chart.backend_coord(&(xe[i + 1], ye[j + 1]));
            let (l, r) = (ax.min(bx), ax.max(bx) + 1);
            let (t0, b0) = (ay.min(by) - 1, ay.max(by));
            root.draw(&Rectangle::new([(l, t0), (r, b0)], fill(viridis(t), 1.0)))?;
        }
        let (lo_x, hi_x) = (xe[0], xe[xe.len() - 1]);
        let (lo_y, hi_y) = (ye[0], ye[ye.len() - 1]);
        for mk in marks.iter().filter(|m| ok(m.x) && ok(m.y)) {
            let p = (mk.x.clamp(lo_x, hi_x), mk.y.clamp(lo_y, hi_y));
            let (cx, cy) = chart.backend_coord(&p);
            root.draw(&Circle::new((cx, cy), 7 * KI, stroke(PAPER, 1.0, 4)))?;
            root.draw(&Circle::new((cx, cy), 7 * KI, stroke(INK, 1.0, 2)))?;
            let label = clean_label(mk.label.trim());
            if !label.is_empty() {
                // a white plate behind the label, readable on any cell colour
                let tw = text_w(&label, MARK_PX).ceil() as i32;
                let th = (MARK_PX * 1.3 * KF) as i32;
                let x0 = cx + 10 * KI;
                root.draw(&Rectangle::new(
                    [(x0 - 2 * KI, cy - th / 2), (x0 + tw + 2 * KI, cy + th / 2)],
                    fill(PAPER, 0.85),
                ))?;
                let st = bold(text_style(MARK_PX, INK, HPos::Left, VPos::Center));
                root.draw(&Text::new(label, (x0, cy), st))?;
            }
        }
        // colour bar
        let (_, py0, px1, py1) = plot_rect(&chart);
        let bx = px1 + 14 * KI;
        let bw = 18 * KI;
        let steps = 48;
        let hpx = (py1 - py0).max(1) as f64;
        for k in 0..steps {
            let a = py1 - (hpx * k as f64 / steps as f64).round() as i32;
            let b = py1 - (hpx * (k + 1) as f64 / steps as f64).round() as i32;
            let t = (k as f64 + 0.5) / steps as f64;
            root.draw(&Rectangle::new(
                [(bx, b - 1), (bx + bw, a)],
                fill(viridis(t), 1.0),
            ))?;
        }
        root.draw(&Rectangle::new(
            [(bx, py0), (bx + bw, py1)],
            stroke(INK, 1.0, 1),
        ))?;
        for (t, l) in za.ticks.iter().zip(&za.labels) {
            let f = (t - z0) / (z1 - z0);
            if !(-1e-9..=1.0 + 1e-9).contains(&f) {
                continue;
            }
            let ty = py1 - (hpx * f).round() as i32;
            root.draw(&PathElement::new(
                vec![(bx + bw, ty), (bx + bw + 5 * KI, ty)],
                stroke(INK, 1.0, 1),
            ))?;
            let st = text_style(TICK_PX, INK, HPos::Left, VPos::Center);
            root.draw(&Text::new(l.clone(), (bx + bw + 8 * KI, ty), st))?;
        }
        if !za.desc.is_empty() {
            let lx = bx + bw + 8 * KI + za.max_label_w().ceil() as i32 + 6 * KI;
            let st = text_style(DESC_PX, INK, HPos::Center, VPos::Top);
            let st = TextStyle {
                font: st.font.transform(FontTransform::Rotate90),
                ..st
            };
            root.draw(&Text::new(
                za.desc.clone(),
                (lx + (DESC_PX * 1.2 * KF) as i32, (py0 + py1) / 2),
                st,
            ))?;
        }
        Ok(())
    })
}

// ---------------------------------------------------------------------------
// well-formedness checker
// ---------------------------------------------------------------------------

fn is_name_start(b: u8) -> bool {
    b.is_ascii_alphabetic() || b == b'_' || b == b':'
}

fn is_name_char(b: u8) -> bool {
    b.is_ascii_alphanumeric() || matches!(b, b'_' | b':' | b'-' | b'.')
}

/// Check an entity reference starting at `s[i] == '&'`; returns its length.
fn entity_len(s: &str, i: usize) -> Result<usize, String> {
    let rest = &s[i..];
    let end = rest
        .find(';')
        .filter(|&e| e <= 12)
        .ok_or_else(|| format!("bare '&' at byte {i}"))?;
    let name = &rest[1..end];
    let valid = matches!(name, "lt" | "gt" | "amp" | "quot" | "apos")
        || name
            .strip_prefix("#x")
            .is_some_and(|h| !h.is_empty() && h.chars().all(|c| c.is_ascii_hexdigit()))
        || name
            .strip_prefix('#')
            .is_some_and(|d| !d.is_empty() && d.chars().all(|c| c.is_ascii_digit()));
    if valid {
        Ok(end + 1)
    } else {
        Err(format!("unknown entity '&{name};' at byte {i}"))
    }
}

/// Words (runs of ASCII letters) in `s`.
fn words(s: &str) -> impl Iterator<Item = &str> {
    s.split(|c: char| !c.is_ascii_alphabetic())
        .filter(|w| !w.is_empty())
}

/// A tiny XML well-formedness check for the SVG strings of this module (and
/// for other tests to reuse):
///
/// * after optional leading whitespace and an optional `<?xml …?>`
///   declaration, the document is a single `<svg>` root element, with only
///   whitespace or comments after it;
/// * tags open and close in order (`</x>` matches the innermost open `<x>`),
///   `<x/>` is self-closing, names are XML names, comments / CDATA /
///   processing instructions are skipped;
/// * attributes are `name="value"` or `name='value'`, unique per element,
///   without `<` in the value;
/// * `&` only starts a known entity (`&lt;` `&gt;` `&amp;` `&quot;` `&apos;`
///   `&#N;` `&#xH;`);
/// * no attribute value contains a word `NaN`, `inf` or `infinity` (any
///   case), and no text contains the words `NaN` or `inf` — what Rust prints
///   for non-finite numbers.
pub fn is_well_formed(svg: &str) -> Result<(), String> {
    let mut s = svg.trim_start();
    if s.starts_with("<?xml") {
        let end = s.find("?>").ok_or("unterminated XML declaration")?;
        s = s[end + 2..].trim_start();
    }
    let offset = svg.len() - s.len();
    let b = s.as_bytes();
    let at = |i: usize| offset + i;
    if !s.starts_with("<svg")
        || !b
            .get(4)
            .is_none_or(|&c| c.is_ascii_whitespace() || c == b'>' || c == b'/')
    {
        return Err("the root element is not <svg>".to_string());
    }
    let mut stack: Vec<&str> = Vec::new();
    let mut root_done = false;
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'<' => {
                let rest = &s[i..];
                if let Some(body) = rest.strip_prefix("<!--") {
                    let end = body
                        .find("-->")
                        .ok_or_else(|| format!("unterminated comment at byte {}", at(i)))?;
                    i += 4 + end + 3;
                    continue;
                }
                if root_done {
                    return Err(format!("content after the root element at byte {}", at(i)));
                }
                if rest.starts_with("<![CDATA[") {
                    if stack.is_empty() {
                        return Err(format!("CDATA outside the root at byte {}", at(i)));
                    }
                    let end = rest
                        .find("]]>")
                        .ok_or_else(|| format!("unterminated CDATA at byte {}", at(i)))?;
                    i += end + 3;
                    continue;
                }
                if rest.starts_with("<?") {
                    let end = rest.find("?>").ok_or_else(|| {
                        format!("unterminated processing instruction at byte {}", at(i))
                    })?;
                    i += end + 2;
                    continue;
                }
                if rest.starts_with("<!") {
                    return Err(format!("unexpected '<!' (DOCTYPE?) at byte {}", at(i)));
                }
                if rest.starts_with("</") {
                    let mut j = i + 2;
                    let start = j;
                    while j < b.len() && is_name_char(b[j]) {
                        j += 1;
                    }
                    let name = &s[start..j];
                    while j < b.len() && b[j].is_ascii_whitespace() {
                        j += 1;
                    }
                    if j >= b.len() || b[j] != b'>' {
                        return Err(format!("malformed closing tag at byte {}", at(i)));
                    }
                    match stack.pop() {
                        Some(open) if open == name => {}
                        Some(open) => {
                            return Err(format!("</{name}> at byte {} closes <{open}>", at(i)));
                        }
                        None => return Err(format!("stray </{name}> at byte {}", at(i))),
                    }
                    if stack.is_empty() {
                        root_done = true;
                    }
                    i = j + 1;
                    continue;
                }
                // opening or self-closing tag
                let mut j = i + 1;
                if j >= b.len() || !is_name_start(b[j]) {
                    return Err(format!("bad tag name at byte {}", at(i)));
                }
                let start = j;
                while j < b.len() && is_name_char(b[j]) {
                    j += 1;
                }
                let name = &s[start..j];
                let mut attrs: Vec<&str> = Vec::new();
                loop {
                    let ws_start = j;
                    while j < b.len() && b[j].is_ascii_whitespace() {
                        j += 1;
                    }
                    if j >= b.len() {
                        return Err(format!("unterminated tag <{name}> at byte {}", at(i)));
                    }
                    if b[j] == b'>' {
                        stack.push(name);
                        j += 1;
                        break;
                    }
                    if b[j] == b'/' {
                        if b.get(j + 1) != Some(&b'>') {
                            return Err(format!("bad '/' in <{name}> at byte {}", at(j)));
                        }
                        if stack.is_empty() {
                            root_done = true;
                        }
                        j += 2;
                        break;
                    }
                    if j == ws_start {
                        return Err(format!(
                            "missing space before attribute in <{name}> at byte {}",
                            at(j)
                        ));
                    }
                    if !is_name_start(b[j]) {
                        return Err(format!("bad attribute name in <{name}> at byte {}", at(j)));
                    }
                    let a0 = j;
                    while j < b.len() && is_name_char(b[j]) {
                        j += 1;
                    }
                    let attr = &s[a0..j];
                    if attrs.contains(&attr) {
                        return Err(format!(
                            "duplicate attribute '{attr}' in <{name}> at byte {}",
                            at(a0)
                        ));
                    }
                    attrs.push(attr);
                    while j < b.len() && b[j].is_ascii_whitespace() {
                        j += 1;
                    }
                    if b.get(j) != Some(&b'=') {
                        return Err(format!(
                            "attribute '{attr}' in <{name}> has no value (byte {})",
                            at(j)
                        ));
                    }
                    j += 1;
                    while j < b.len() && b[j].is_ascii_whitespace() {
                        j += 1;
                    }
                    let q = match b.get(j) {
                        Some(&q) if q == b'"' || q == b'\'' => q,
                        _ => {
                            return Err(format!(
                                "attribute '{attr}' in <{name}> is not quoted (byte {})",
                                at(j)
                            ));
                        }
                    };
                    let v0 = j + 1;
                    let len = s[v0..].find(q as char).ok_or_else(|| {
                        format!("unterminated value of '{attr}' at byte {}", at(j))
                    })?;
                    let value = &s[v0..v0 + len];
                    if value.contains('<') {
                        return Err(format!("'<' in the value of '{attr}' at byte {}", at(v0)));
                    }
                    let mut k = 0;
                    while let Some(p) = value[k..].find('&') {
                        k += p;
                        k += entity_len(value, k).map_err(|e| format!("in '{attr}': {e}"))?;
                    }
                    if let Some(w) = words(value).find(|w| {
                        let w = w.to_ascii_lowercase();
                        w == "nan" || w == "inf" || w == "infinity"
                    }) {
                        return Err(format!(
                            "'{w}' in the value of '{attr}' in <{name}> at byte {}",
                            at(v0)
                        ));
                    }
                    j = v0 + len + 1;
                }
                i = j;
            }
            b'&' => {
                if stack.is_empty() {
                    return Err(format!("text outside the root at byte {}", at(i)));
                }
                i += entity_len(s, i).map_err(|e| format!("{e} (offset {offset})"))?;
            }
            c => {
                if stack.is_empty() && !c.is_ascii_whitespace() {
                    return Err(format!("text outside the root at byte {}", at(i)));
                }
                // scan a run of text up to the next markup character
                let end = s[i..].find(['<', '&']).map_or(s.len(), |e| i + e);
                let text = &s[i..end];
                if let Some(w) = words(text).find(|w| *w == "NaN" || *w == "inf") {
                    return Err(format!("'{w}' in text at byte {}", at(i)));
                }
                i = end;
            }
        }
    }
    if let Some(open) = stack.last() {
        return Err(format!("<{open}> is never closed"));
    }
    if !root_done {
        return Err("the root element is never closed".to_string());
    }
    Ok(())
}

// ---------------------------------------------------------------------------
// tests
// ---------------------------------------------------------------------------

#[cfg(test)]
mod tests {
    use super::*;

    /// Common checks for every rendered figure.
    fn check(svg: &str) {
        if let Err(e) = is_well_formed(svg) {
            panic!("not well formed: {e}\n{svg}");
        }
        assert!(svg.starts_with("<svg "), "starts with <svg");
        let root = &svg[..svg.find('>').unwrap()];
        assert!(root.contains("viewBox=\"0 0 "), "viewBox in {root}");
        assert!(root.contains("width=\"100%\""), "width 100% in {root}");
        assert!(!root.contains(" height="), "no fixed height in {root}");
        assert!(!svg.contains("NaN"), "NaN printed");
        assert!(!svg.contains("inf\""), "inf printed");
        // every number in a numeric attribute is finite
        for (key, value) in attributes(svg) {
            if matches!(
                key,
                "x" | "y"
                    | "x1"
                    | "y1"
                    | "x2"
                    | "y2"
                    | "cx"
                    | "cy"
                    | "r"
                    | "width"
                    | "height"
                    | "opacity"
                    | "font-size"
                    | "stroke-width"
            ) && value != "100%"
            {
                let v: f64 = value.parse().unwrap_or_else(|_| panic!("{key}={value}"));
                assert!(v.is_finite(), "{key}={value}");
            }
            if key == "points" {
                for p in value.split([' ', ',']).filter(|p| !p.is_empty()) {
                    let v: f64 = p.parse().unwrap_or_else(|_| panic!("points {p}"));
                    assert!(v.is_finite());
                }
            }
        }
    }

    /// (key, value) of every attribute (crude, fine for our own output).
    fn attributes(svg: &str) -> Vec<(&str, &str)> {
        let mut out = Vec::new();
        let mut rest = svg;
        while let Some(eq) = rest.find("=\"") {
            let key_start = rest[..eq].rfind([' ', '\n']).map_or(0, |p| p + 1);
            let key = &rest[key_start..eq];
            let after = &rest[eq + 2..];
            let Some(end) = after.find('"') else { break };
            out.push((key, &after[..end]));
            rest = &after[end + 1..];
        }
        out
    }

    /// Texts of all `<text>` elements, trimmed.
    fn texts(svg: &str) -> Vec<String> {
        let mut out = Vec::new();
        let mut rest = svg;
        while let Some(p) = rest.find("<text") {
            let after = &rest[p..];
            let open_end = after.find('>').unwrap();
            let close = after.find("</text>").unwrap();
            out.push(after[open_end + 1..close].trim().to_string());
            rest = &after[close..];
        }
        out
    }

    fn has_text(svg: &str, t: &str) -> bool {
        let esc = xml_escape(t);
        texts(svg).iter().any(|x| x == &esc)
    }

    fn is_no_data(svg: &str) -> bool {
        texts(svg).iter().any(|t| t == "no data")
    }

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*seed >> 11) as f64 / (1u64 << 53) as f64
    }

    type PdfData = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, Vec<Mark>);

    fn pdf_data() -> PdfData {
        let mut seed = 7;
        let samples: Vec<f64> = (0..400)
            .map(|_| (lcg(&mut seed) + lcg(&mut seed) + lcg(&mut seed)) * 1e-15)
            .collect();
        let edges: Vec<f64> = (0..=20).map(|i| i as f64 * 0.15e-15).collect();
        let mut density = vec![0.0; 20];
        for s in &samples {
            let k = ((s / 0.15e-15) as usize).min(19);
            density[k] += 1.0 / (400.0 * 0.15e-15);
        }
        let kde_x: Vec<f64> = (0..200).map(|i| i as f64 * 0.015e-15).collect();
        let kde_y: Vec<f64> = kde_x
            .iter()
            .map(|x| {
                let z = (x - 1.5e-15) / 0.5e-15;
                (-0.5 * z * z).exp() / (0.5e-15 * (2.0 * std::f64::consts::PI).sqrt())
            })
            .collect();
        let marks = vec![
            Mark {
                label: "A".into(),
                x: 0.8e-15,
            },
            Mark {
                label: "B".into(),
                x: 0.85e-15,
            },
            Mark {
                label: "C".into(),
                x: 2.2e-15,
            },
        ];
        (edges, density, kde_x, kde_y, samples, marks)
    }

    #[test]
    fn pdf_typical() {
        let (e, d, kx, ky, s, m) = pdf_data();
        let svg = pdf_figure(&e, &d, &kx, &ky, &s, &m, "mean wear rate W̄ [mm³/s]");
        check(&svg);
        assert!(
            has_text(&svg, "mean wear rate W̄ [mm³/s] (×10⁻¹⁵)"),
            "{:?}",
            texts(&svg)
        );
        assert!(
            has_text(&svg, "probability density [1/(mm³/s)] (×10¹⁵)"),
            "{:?}",
            texts(&svg)
        );
        for t in [
            "A",
            "B",
            "C",
            "histogram (density)",
            "smoothed density (KDE)",
        ] {
            assert!(has_text(&svg, t), "missing {t}");
        }
        assert_eq!(
            svg,
            pdf_figure(&e, &d, &kx, &ky, &s, &m, "mean wear rate W̄ [mm³/s]")
        );
        assert!(!is_no_data(&svg));
    }

    #[test]
    fn pdf_empty_and_nan() {
        let svg = pdf_figure(&[], &[], &[], &[], &[], &[], "W̄ [mm³/s]");
        check(&svg);
        assert!(is_no_data(&svg));
        let nan = f64::NAN;
        let inf = f64::INFINITY;
        let svg = pdf_figure(
            &[nan, inf],
            &[nan],
            &[nan],
            &[inf],
            &[nan, -inf],
            &[],
            "W̄ [mm³/s]",
        );
        check(&svg);
        assert!(is_no_data(&svg));
        // partly NaN: still drawn, no NaN printed
        let svg = pdf_figure(
            &[0.0, 1.0, nan, 3.0],
            &[0.5, nan, 0.2],
            &[0.0, nan, 2.0, 3.0],
            &[0.1, 0.3, inf, 0.2],
            &[0.5, nan, 2.5],
            &[
                Mark {
                    label: "A".into(),
                    x: nan,
                },
                Mark {
                    label: "B".into(),
                    x: 1.5,
                },
            ],
            "x [mm]",
        );
        check(&svg);
        assert!(!is_no_data(&svg));
        assert!(has_text(&svg, "probability density [1/mm]"));
        assert_eq!(density_label("W̄ (mW)"), "probability density (1/mW)");
        assert_eq!(
            density_label("e = sqrt(x² + y²) (mm)"),
            "probability density (1/mm)"
        );
        assert_eq!(
            density_label("sqrt(x)"),
            "probability density (1/unit of x)"
        );
        assert_eq!(density_label("y"), "probability density (1/unit of x)");
        assert_eq!(
            density_label("ratio [-]"),
            "probability density (1/unit of x)"
        );
        assert_eq!(
            density_label("a [mm (b)]"),
            "probability density [1/(mm (b))]"
        );
        assert!(has_text(&svg, "B"));
        assert!(!has_text(&svg, "A"));
        // a single sample (degenerate range)
        let svg = pdf_figure(&[], &[], &[], &[], &[2.0], &[], "x [-]");
        check(&svg);
        assert!(!is_no_data(&svg));
    }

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

    #[test]
    fn regime_helpers() {
        assert_eq!(regime_colour("rubbing").as_deref(), Some("#009E73"));
        assert_eq!(regime_colour("Impact-Sliding").as_deref(), Some("#D55E00"));
        assert_eq!(regime_colour("no_contact").as_deref(), Some("#999999"));
        assert_eq!(regime_colour("sticking").as_deref(), Some("#CC79A7"));
        assert_eq!(regime_colour("impacting").as_deref(), Some("#0072B2"));
        assert_eq!(regime_colour("none").as_deref(), Some("#000000"));
        assert_eq!(regime_colour("other"), None);
        assert_eq!(regime_label("no_contact"), "no contact");
    }

    fn orbit_data() -> (Vec<f64>, Vec<f64>) {
        let n = 3000;
        let ux = (0..n)
            .map(|i| {
                let t = i as f64 * 0.01;
                0.15 + 0.3 * (t * 3.0).cos() * (0.2 * t).sin()
            })
            .collect();
        let uy = (0..n)
            .map(|i| {
                let t = i as f64 * 0.01;
                -0.05 + 0.1 * (t * 3.0).sin()
            })
            .collect();
        (ux, uy)
    }

    /// Bounding box (w, h) of the polyline with the most points.
    fn longest_polyline_bbox(svg: &str) -> (f64, f64) {
        let mut best: Vec<(f64, f64)> = Vec::new();
        for (k, v) in attributes(svg) {
            if k == "points" {
                let pts: Vec<(f64, f64)> = v
                    .split(' ')
                    .filter(|p| !p.is_empty())
                    .map(|p| {
                        let (a, b) = p.split_once(',').unwrap();
                        (a.parse().unwrap(), b.parse().unwrap())
                    })
                    .collect();
                if pts.len() > best.len() {
                    best = pts;
                }
            }
        }
        let (x0, x1) = best
            .iter()
            .fold((f64::MAX, f64::MIN), |a, p| (a.0.min(p.0), a.1.max(p.0)));
        let (y0, y1) = best
            .iter()
            .fold((f64::MAX, f64::MIN), |a, p| (a.0.min(p.1), a.1.max(p.1)));
        (x1 - x0, y1 - y0)
    }

    #[test]
    fn orbit_typical_equal_scale() {
        let (ux, uy) = orbit_data();
        let svg = orbit_figure(&ux, &uy, 0.1, 0.0, 0.5, "Orbit, case A");
        check(&svg);
        assert!(svg.contains("viewBox=\"0 0 800 800\""));
        assert!(svg.contains("max-width:400px;"));
        assert!(has_text(&svg, "horizontal displacement u_x [mm]"));
        assert!(has_text(&svg, "vertical displacement u_y [mm]"));
        assert!(has_text(&svg, "Orbit, case A"));
        assert!(has_text(&svg, "tube orbit") && has_text(&svg, "clearance circle"));
        // the circle (361 points, longest polyline after pixel dedup of the
        // orbit? not necessarily) — check it directly: draw only a circle
        let svg2 = orbit_figure(&[0.1], &[0.0], 0.1, 0.0, 0.5, "");
        check(&svg2);
        let (w, h) = longest_polyline_bbox(&svg2);
        assert!((w - h).abs() <= 3.0, "circle bbox {w}×{h}");
        assert_eq!(svg, orbit_figure(&ux, &uy, 0.1, 0.0, 0.5, "Orbit, case A"));
    }

    #[test]
    fn orbit_edge_cases() {
        let svg = orbit_figure(&[], &[], 0.0, 0.0, 1.0, "Orbit");
        check(&svg);
        assert!(is_no_data(&svg));
        assert!(has_text(&svg, "Orbit"));
        let nan = f64::NAN;
        let svg = orbit_figure(
            &[0.0, nan, 0.2, 0.3],
            &[0.0, 0.1, nan, 0.3],
            nan,
            0.0,
            1.0,
            "",
        );
        check(&svg);
        assert!(!has_text(&svg, "clearance circle"));
        assert!(has_text(&svg, "tube orbit"));
        let svg = orbit_figure(&[0.0, 0.2], &[0.0, 0.1], 0.0, 0.0, -1.0, "t");
        check(&svg);
        // a wide, flat orbit with a tiny clearance keeps equal scales
        let ux: Vec<f64> = (0..100).map(|i| i as f64 * 10.0).collect();
        let uy = vec![0.0; 100];
        let svg = orbit_figure(&ux, &uy, 500.0, 0.0, 1e-3, "");
        check(&svg);
    }

    #[test]
    fn series_typical_and_edges() {
        let t: Vec<f64> = (0..20000).map(|i| i as f64 * 1e-4).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|t| {
                (40.0 * t).sin().max(0.0) * 12.0
                    + if (t * 1000.0) as i64 % 97 == 0 {
                        30.0
                    } else {
                        0.0
                    }
            })
            .collect();
        let svg = series_figure(
            &t,
            &y,
            "time t [s]",
            "contact force F_n [N]",
            "Contact force, case B",
        );
        check(&svg);
        assert!(has_text(&svg, "time t [s]"));
        assert!(has_text(&svg, "contact force F_n [N]"));
        assert!(has_text(&svg, "Contact force, case B"));
        assert!(svg.len() < 200_000, "decimated: {} bytes", svg.len());
        assert_eq!(
            svg,
            series_figure(
                &t,
                &y,
                "time t [s]",
                "contact force F_n [N]",
                "Contact force, case B"
            )
        );

        let svg = series_figure(&[], &[], "t [s]", "F [N]", "empty");
        check(&svg);
        assert!(is_no_data(&svg));
        let svg = series_figure(
            &[0.0, 1.0, 2.0, 3.0],
            &[1.0, f64::NAN, 2.0, f64::NEG_INFINITY],
            "t [s]",
            "F [N]",
            "",
        );
        check(&svg);
        assert!(!is_no_data(&svg));
        let svg = series_figure(&[1.0], &[f64::NAN], "t [s]", "F [N]", "");
        assert!(is_no_data(&svg));
        // huge magnitudes are skipped, not overflowed
        let svg = series_figure(
            &[0.0, 1.0, 2.0],
            &[-1e308, 1e308, 1.0],
            "t [s]",
            "F [N]",
            "",
        );
        check(&svg);
    }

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

    #[test]
    fn map_typical_and_edges() {
        let x: Vec<f64> = (0..20).map(|i| 0.05 + i as f64 * 0.01).collect();
        let y: Vec<f64> = (0..15).map(|j| 10.0 + j as f64 * 5.0).collect();
        let z: Vec<Vec<f64>> = y
            .iter()
            .map(|yy| {
                x.iter()
                    .map(|xx| {
                        if *xx > 0.2 && *yy > 60.0 {
                            f64::NAN
                        } else {
                            xx * yy
                        }
                    })
                    .collect()
            })
            .collect();
        let svg = map_figure(
            &x,
            &y,
            &z,
            "clearance [mm]",
            "preload [N]",
            "W̄ [mm³/s]",
            "Suitability",
        );
        check(&svg);
        for t in ["clearance [mm]", "preload [N]", "W̄ [mm³/s]", "Suitability"] {
            assert!(has_text(&svg, t), "missing {t}: {:?}", texts(&svg));
        }
        assert_eq!(
            svg,
            map_figure(
                &x,
                &y,
                &z,
                "clearance [mm]",
                "preload [N]",
                "W̄ [mm³/s]",
                "Suitability"
            )
        );
        let svg = map_figure(&[], &[], &[], "a", "b", "c", "");
        check(&svg);
        assert!(is_no_data(&svg));
        let svg = map_figure(&[1.0, 0.0], &[1.0], &[vec![1.0, 2.0]], "a", "b", "c", "");
        assert!(is_no_data(&svg));
        let svg = map_figure(&[1.0], &[1.0], &[vec![3.0]], "a", "b", "c", "");
        check(&svg);
        assert!(!is_no_data(&svg));
    }

    #[test]
    fn labels_are_escaped() {
        let svg = series_figure(
            &[0.0, 1.0],
            &[0.0, 1.0],
            "a < b & \"c\"",
            "y [m]",
            "<script>",
        );
        check(&svg);
        assert!(!svg.contains("<script>"));
        assert!(has_text(&svg, "a < b & \"c\""));
    }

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

    #[test]
    fn well_formed_checker() {
        let good = [
            "<svg xmlns=\"http://www.w3.org/2000/svg\"><g id='a'><rect x=\"1\"/></g></svg>",
            "  <?xml version=\"1.0\"?>\n<svg>\n<text x=\"1\">a &lt; b &amp; c &#215; &#x3bc;</text>\n</svg>\n",
            "<svg/>",
            "<svg><!-- a comment with <tags> --><style><![CDATA[ a > b & c ]]></style></svg><!-- tail -->",
            "<svg aria-label=\"information infinite\"><text>influence</text></svg>",
        ];
        for g in good {
            assert_eq!(is_well_formed(g), Ok(()), "{g}");
        }
        let bad = [
            ("", "root"),
            ("<div></div>", "root"),
            ("<svgx></svgx>", "root"),
            ("<svg><g></svg>", "closes"),
            ("<svg><rect></svg>", "closes"),
            ("<svg><g></g>", "never closed"),
            ("<svg></svg></g>", "after the root"),
            ("<svg></svg><svg></svg>", "after the root"),
            ("<svg a=1></svg>", "not quoted"),
            ("<svg a=\"1></svg>", "unterminated"),
            ("<svg a=\"1\" a=\"2\"></svg>", "duplicate"),
            ("<svg a=\"1\"b=\"2\"></svg>", "missing space"),
            ("<svg a></svg>", "no value"),
            ("<svg x=\"NaN\"></svg>", "NaN"),
            ("<svg><rect width=\"inf\"/></svg>", "inf"),
            ("<svg><polyline points=\"1,2 -inf,3\"/></svg>", "inf"),
            ("<svg><text>NaN</text></svg>", "NaN"),
            ("<svg><text>a & b</text></svg>", "&"),
            ("<svg><text>&nbsp;</text></svg>", "entity"),
            ("<svg><1a/></svg>", "tag name"),
            ("<svg><rect / ></svg>", "'/'"),
            ("<svg", "unterminated"),
            ("<svg><!-- open </svg>", "comment"),
            ("text<svg></svg>", "root"),
        ];
        for (b, why) in bad {
            match is_well_formed(b) {
                Ok(()) => panic!("accepted {b:?}"),
                Err(e) => assert!(e.contains(why), "{b:?}: {e} (expected '{why}')"),
            }
        }
    }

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

    #[test]
    fn font_sizes_are_tidy() {
        assert_eq!(
            tidy_font_sizes(
                "<text font-size=\"26.000000000000004\">a</text><text font-size=\"x\">"
            ),
            "<text font-size=\"26\">a</text><text font-size=\"x\">"
        );
        let svg = series_figure(&[0.0, 1.0], &[0.0, 1.0], "t [s]", "y [m]", "T");
        assert!(svg.contains("font-size=\"26\""), "{svg}");
        assert!(!svg.contains("0000000"));
    }

    #[test]
    fn note_svg_is_well_formed() {
        let s = note_svg(640, 400, "A & B <c>", "no data");
        check(&s);
        assert!(is_no_data(&s));
    }
}
