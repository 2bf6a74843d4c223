//! The header above a plot: title and legend rows (entries, their symbols, layout),
//! plus the dashed vertical line shared by the legend and the pdf marks.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, VPos};

use super::style::{INK, K, KF, KI, LEGEND_PX, TITLE_PX, bold, fill, stroke, text_style, text_w};
use super::svg::{Area, DynResult, clean_label};

#[derive(Debug, Clone, Copy)]
pub(super) enum Sym {
    Swatch(RGBColor, f64),
    Line(RGBColor),
    Dot(RGBColor),
    Band(RGBColor),
    Rug,
    Dash,
    Circle(RGBColor),
}

#[derive(Debug, Clone)]
pub(super) struct Entry {
    sym: Sym,
    text: String,
}

impl Entry {
    pub(super) fn new(sym: Sym, text: impl Into<String>) -> Entry {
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
pub(super) struct Header {
    title: String,
    entries: Vec<Entry>,
    rows: Vec<Vec<usize>>,
    title_h: u32,
    pub(super) height: u32,
}

impl Header {
    pub(super) fn new(title: &str, entries: Vec<Entry>, w: u32) -> Header {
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

    pub(super) fn draw(&self, root: &Area<'_>, w: u32) -> DynResult<()> {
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
pub(super) fn dashed_vline(
    root: &Area<'_>,
    x: i32,
    y0: i32,
    y1: i32,
    c: RGBColor,
) -> DynResult<()> {
    let mut y = y0;
    while y < y1 {
        let e = (y + 5 * KI).min(y1);
        root.draw(&PathElement::new(vec![(x, y), (x, e)], stroke(c, 0.85, 2)))?;
        y += 9 * KI;
    }
    Ok(())
}
