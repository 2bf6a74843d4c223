//! Figure style: drawing resolution, figure and font sizes, the Okabe–Ito palette,
//! the motion-regime colours and legend texts, and the text, stroke and fill styles.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Drawing resolution factor. plotters' SVG backend writes integer
/// coordinates, so every figure is drawn at K× its nominal CSS size (thin
/// lines and orbits stay smooth); the viewBox is in these drawing units and
/// the CSS `max-width` is the nominal size. All lengths below marked
/// "drawing units" are K× CSS px; font sizes (`*_PX`) are nominal CSS px.
pub(super) const K: u32 = 2;
pub(super) const KF: f64 = K as f64;
pub(super) const KI: i32 = K as i32;

/// Figure sizes in drawing units (nominal 640×400 and 400×400 CSS px).
pub(super) const FIG_W: u32 = 640 * K;
pub(super) const FIG_H: u32 = 400 * K;
pub(super) const ORBIT_SIZE: u32 = 400 * K;

/// Font sizes in nominal CSS px (at the figure's design width). The report's layout
/// (templates/report.html) never shows a 640 px figure narrower than 400 px on a 420 px
/// phone, nor narrower than 440 px in a 1280 px window, so the smallest text here, 17 px,
/// is rendered at ≥ 10.6 px and ≥ 11.7 px there (tests/integration/report.rs measures it in
/// a browser).
pub(super) const TICK_PX: f64 = 17.0;
pub(super) const DESC_PX: f64 = 18.0;
pub(super) const TITLE_PX: f64 = 19.0;
pub(super) const LEGEND_PX: f64 = 17.0;
pub(super) const MARK_PX: f64 = 17.0;
pub(super) const NOTE_PX: f64 = 19.0;

const OI_BLACK: RGBColor = RGBColor(0x00, 0x00, 0x00);
const OI_ORANGE: RGBColor = RGBColor(0xE6, 0x9F, 0x00);
pub(super) const OI_SKY: RGBColor = RGBColor(0x56, 0xB4, 0xE9);
const OI_GREEN: RGBColor = RGBColor(0x00, 0x9E, 0x73);
const OI_YELLOW: RGBColor = RGBColor(0xF0, 0xE4, 0x42);
pub(super) const OI_BLUE: RGBColor = RGBColor(0x00, 0x72, 0xB2);
pub(super) const OI_VERMILLION: RGBColor = RGBColor(0xD5, 0x5E, 0x00);
const OI_PURPLE: RGBColor = RGBColor(0xCC, 0x79, 0xA7);
const OI_GREY: RGBColor = RGBColor(0x99, 0x99, 0x99);
pub(super) const GRID: RGBColor = RGBColor(0xDD, 0xDD, 0xDD);
pub(super) const INK: RGBColor = RGBColor(0x22, 0x22, 0x22);
pub(super) const MUTED: RGBColor = RGBColor(0x55, 0x55, 0x55);
pub(super) const PAPER: RGBColor = RGBColor(0xFF, 0xFF, 0xFF);

/// Colours for several series (bars, convergence): Okabe–Ito without yellow,
/// which has too little contrast on white.
pub(super) const SERIES_PALETTE: [RGBColor; 7] = [
    OI_BLUE,
    OI_ORANGE,
    OI_GREEN,
    OI_PURPLE,
    OI_SKY,
    OI_VERMILLION,
    OI_BLACK,
];

/// The motion regimes in legend order: (key, legend text, colour).
pub(super) const REGIMES: [(&str, &str, RGBColor); 6] = [
    ("no_contact", "no contact", OI_GREY),
    ("impacting", "impacting", OI_BLUE),
    ("impact_sliding", "impact-sliding", OI_VERMILLION),
    ("rubbing", "rubbing", OI_GREEN),
    ("sticking", "sticking", OI_PURPLE),
    ("none", "none", OI_BLACK),
];

/// The verdicts of a case in legend order: (key, legend text, colour); Okabe–Ito colours
/// that stay apart in the common colour-vision deficiencies and in grey print
/// (bluish green and vermillion differ in lightness too).
pub(super) const VERDICTS: [(&str, &str, RGBColor); 4] = [
    ("suitable", "suitable", OI_GREEN),
    ("unsuitable", "unsuitable", OI_VERMILLION),
    ("inconclusive", "inconclusive", OI_YELLOW),
    ("no_verdict", "no verdict", OI_GREY),
];

/// Colours for regime names outside [`REGIMES`], in sorted-name order.
pub(super) const EXTRA_REGIME_COLOURS: [RGBColor; 3] = [OI_ORANGE, OI_SKY, OI_YELLOW];

fn hex(c: RGBColor) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

/// Normalised regime key: trimmed, lower case, `-` and spaces become `_`.
pub(super) fn regime_key(name: &str) -> String {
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

/// Estimated rendered width of a text (0.6 em per character), drawing units.
pub(super) fn text_w(s: &str, px: f64) -> f64 {
    s.chars().count() as f64 * 0.6 * px * KF
}

/// A text style of `px` nominal CSS pixels (the SVG backend writes
/// `font-size = size / 1.24`, so the size given to plotters is `px * 1.24`,
/// times K for the drawing resolution).
pub(super) fn text_style(px: f64, color: RGBColor, h: HPos, v: VPos) -> TextStyle<'static> {
    TextStyle {
        font: FontDesc::new(FontFamily::SansSerif, px * 1.24 * KF, FontStyle::Normal),
        color: color.to_backend_color(),
        pos: Pos::new(h, v),
    }
}

pub(super) fn bold(style: TextStyle<'static>) -> TextStyle<'static> {
    TextStyle {
        font: style.font.style(FontStyle::Bold),
        ..style
    }
}

/// An outline style; `width` in CSS px.
pub(super) fn stroke(c: RGBColor, alpha: f64, width: u32) -> ShapeStyle {
    ShapeStyle {
        color: c.mix(alpha),
        filled: false,
        stroke_width: width * K,
    }
}

/// `c` at opacity `alpha` over the white paper, as an opaque colour. Many small marks
/// (scatter points, histogram bars, rug ticks) are drawn with it instead of a translucent
/// colour: a printer's PDF (Chromium's) turns every translucent SVG element into a
/// transparency group of its own, about 400 bytes each, which made 6 400 scatter points
/// 2.5 MB of the paper study's printed report.
pub(super) fn on_paper(c: RGBColor, alpha: f64) -> RGBColor {
    let a = alpha.clamp(0.0, 1.0);
    let mix = |v: u8, p: u8| (a * f64::from(v) + (1.0 - a) * f64::from(p)).round() as u8;
    RGBColor(mix(c.0, PAPER.0), mix(c.1, PAPER.1), mix(c.2, PAPER.2))
}

/// An opaque filled style of `c` at opacity `alpha` over the paper ([`on_paper`]).
pub(super) fn solid(c: RGBColor, alpha: f64) -> ShapeStyle {
    fill(on_paper(c, alpha), 1.0)
}

/// An opaque stroke of `c` at opacity `alpha` over the paper ([`on_paper`]).
pub(super) fn solid_stroke(c: RGBColor, alpha: f64, width: u32) -> ShapeStyle {
    stroke(on_paper(c, alpha), 1.0, width)
}

pub(super) fn fill(c: RGBColor, alpha: f64) -> ShapeStyle {
    ShapeStyle {
        color: c.mix(alpha),
        filled: true,
        stroke_width: K,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
}
