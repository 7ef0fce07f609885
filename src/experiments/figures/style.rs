//! Shared styling: the font, text sizes, colours, markers and the legend.

use std::cell::Cell;

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axes::MARGIN;
use super::{Drawn, Root};

thread_local! {
    /// Backend pixels per figure pixel while a figure is drawn. plotters' backends take whole
    /// pixels, so an SVG is drawn at `SVG_SCALE` and shown at the figure's size by its
    /// `viewBox`: its coordinates then have a tenth of a pixel's precision.
    static SCALE: Cell<i32> = const { Cell::new(1) };
}

/// Backend pixels per figure pixel in an SVG.
pub(super) const SVG_SCALE: i32 = 10;

/// Runs `draw` with `scale` backend pixels per figure pixel.
pub(super) fn scaled<T>(scale: i32, draw: impl FnOnce() -> T) -> T {
    let before = SCALE.with(|s| s.replace(scale));
    let result = draw();
    SCALE.with(|s| s.set(before));
    result
}

/// A length in figure pixels, in backend pixels.
pub(super) fn px(v: i32) -> i32 {
    v * SCALE.with(Cell::get)
}

/// [`px`] for the unsigned sizes of plotters' layout.
pub(super) fn upx(v: u32) -> u32 {
    v * SCALE.with(Cell::get) as u32
}

/// [`px`] for text sizes and distances.
pub(super) fn fpx(v: f64) -> f64 {
    v * SCALE.with(Cell::get) as f64
}

/// The one font family, registered from the embedded DejaVu Sans.
pub(super) const FAMILY: &str = "sans-serif";
/// Text sizes (plotters units; DejaVu's em is about 0.86 of this).
pub(super) const TICK_TEXT: f64 = 24.0;
pub(super) const LABEL_TEXT: f64 = 26.0;
const LEGEND_TEXT: f64 = 24.0;
/// Marker half-size (px).
pub(super) const MARKER: i32 = 7;
/// Line widths (px).
pub(super) const LINE: u32 = 3;
pub(super) const THIN: u32 = 2;
/// Fill of regions without data.
pub(super) const EMPTY: RGBColor = RGBColor(215, 215, 215);
pub(super) const GRID: RGBColor = RGBColor(200, 200, 200);
pub(super) const MINOR_GRID: RGBColor = RGBColor(235, 235, 235);

pub(super) fn text(size: f64) -> TextStyle<'static> {
    (FAMILY, fpx(size)).into_font().color(&BLACK)
}

pub(super) fn anchored(size: f64, h: HPos, v: VPos) -> TextStyle<'static> {
    text(size).pos(Pos::new(h, v))
}

#[derive(Clone, Copy, PartialEq)]
pub(super) enum Shape {
    Circle,
    Square,
    Triangle,
    Diamond,
    Down,
}

/// Colour and marker of one map, the same in every figure.
#[derive(Clone, Copy)]
pub(super) struct Look {
    pub(super) color: RGBColor,
    pub(super) shape: Shape,
}

/// The grey marker of the legend entries that name a statistic (mean, maximum), not a map.
pub(super) const STATISTIC: Look = Look {
    color: RGBColor(90, 90, 90),
    shape: Shape::Circle,
};

pub(super) const TRUTH: Look = Look {
    color: BLACK,
    shape: Shape::Circle,
};

/// Okabe & Ito's colour-blind-safe palette (without its yellow, too light on white).
pub(super) const COLORS: [RGBColor; 6] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
];
pub(super) const SHAPES: [Shape; 5] = [
    Shape::Square,
    Shape::Triangle,
    Shape::Diamond,
    Shape::Down,
    Shape::Circle,
];

/// Method keys in the study's order; a method's look follows from its position.
pub(super) struct Palette(pub(super) Vec<String>);

impl Palette {
    pub(super) fn look(&self, key: &str) -> Look {
        let i = self.0.iter().position(|k| k == key).unwrap_or(self.0.len());
        Look {
            color: COLORS[i % COLORS.len()],
            shape: SHAPES[i % SHAPES.len()],
        }
    }
}

pub(super) fn stroke(color: RGBColor, width: u32) -> ShapeStyle {
    ShapeStyle {
        color: color.to_rgba(),
        filled: false,
        stroke_width: upx(width),
    }
}

/// A marker centred at the pixel `at`: filled, or white inside a coloured outline.
pub(super) fn marker<DB: DrawingBackend>(
    root: &Root<DB>,
    at: (i32, i32),
    look: Look,
    filled: bool,
) -> Drawn<DB> {
    let inside = if filled {
        look.color.filled()
    } else {
        WHITE.filled()
    };
    let edge = stroke(look.color, THIN);
    if look.shape == Shape::Circle {
        root.draw(&Circle::new(at, px(MARKER), inside))?;
        return root.draw(&Circle::new(at, px(MARKER), edge));
    }
    let (x, y, r) = (at.0, at.1, px(MARKER));
    let (one, two) = (px(1), px(2));
    let mut corners = match look.shape {
        Shape::Square => vec![
            (x - r, y - r),
            (x + r, y - r),
            (x + r, y + r),
            (x - r, y + r),
        ],
        Shape::Triangle => vec![(x, y - r - one), (x + r + one, y + r), (x - r - one, y + r)],
        Shape::Down => vec![(x, y + r + one), (x + r + one, y - r), (x - r - one, y - r)],
        _ => vec![
            (x, y - r - two),
            (x + r + one, y),
            (x, y + r + two),
            (x - r - one, y),
        ],
    };
    root.draw(&Polygon::new(corners.clone(), inside))?;
    corners.push(corners[0]);
    root.draw(&PathElement::new(corners, edge))
}

/// Writes `title` centred across the top of `root` and returns the area below.
pub(super) fn titled<DB: DrawingBackend>(root: &Root<DB>, title: &str) -> Drawn<DB, Root<DB>> {
    let (width, _) = root.dim_in_pixel();
    // A long title (a stride's condition) gets smaller type rather than running off the edges.
    let mut size = LABEL_TEXT;
    while size > 14.0 && root.estimate_text_size(title, &text(size))?.0 + 2 * upx(MARGIN) > width {
        size -= 1.0;
    }
    let style = anchored(size, HPos::Center, VPos::Top);
    root.draw(&Text::new(title, (width as i32 / 2, px(12)), style))?;
    Ok(root.split_vertically(px(16) + fpx(LABEL_TEXT) as i32).1)
}

/// A sample of a line style in a legend.
pub(super) enum Swatch {
    /// A line, with the map's marker on it or not.
    Line(Look, bool),
    /// A marker alone, filled or hollow.
    Marker(Look, bool),
    /// A filled block.
    Block(RGBAColor),
}

pub(super) const SWATCH: i32 = 44;
pub(super) const LEGEND_ROW: i32 = 36;
pub(super) const LEGEND_GAP: i32 = 30;

/// Draws `entries` in centred rows across the top of `root` and returns the area below, so
/// that no legend ever covers data.
pub(super) fn legend<DB: DrawingBackend>(
    root: &Root<DB>,
    entries: &[(Swatch, String)],
) -> Drawn<DB, Root<DB>> {
    if entries.is_empty() {
        return Ok(root.clone());
    }
    let style = anchored(LEGEND_TEXT, HPos::Left, VPos::Center);
    let (width, _) = root.dim_in_pixel();
    let available = width as i32 - 2 * upx(MARGIN) as i32;
    let (sample, row_height, gap) = (px(SWATCH), px(LEGEND_ROW), px(LEGEND_GAP));
    let mut rows: Vec<Vec<(usize, i32)>> = vec![Vec::new()];
    let mut used = 0;
    for (i, (_, label)) in entries.iter().enumerate() {
        let w = sample + px(8) + root.estimate_text_size(label, &style)?.0 as i32;
        if used > 0 && used + gap + w > available {
            rows.push(Vec::new());
            used = 0;
        }
        used += if used == 0 { w } else { gap + w };
        rows.last_mut().expect("one row at least").push((i, w));
    }
    let height = rows.len() as i32 * row_height + px(12);
    for (r, row) in rows.iter().enumerate() {
        let widths: i32 = row.iter().map(|(_, w)| w).sum();
        let total = widths + gap * (row.len() as i32 - 1);
        let mut x = (width as i32 - total) / 2;
        let y = px(10) + r as i32 * row_height + row_height / 2;
        for &(i, w) in row {
            let (swatch, label) = &entries[i];
            let mid = (x + sample / 2, y);
            match *swatch {
                Swatch::Line(look, with_marker) => {
                    let line = vec![(x, y), (x + sample, y)];
                    root.draw(&PathElement::new(line, stroke(look.color, LINE)))?;
                    if with_marker {
                        marker(root, mid, look, true)?;
                    }
                }
                Swatch::Marker(look, filled) => marker(root, mid, look, filled)?,
                Swatch::Block(color) => root.draw(&Rectangle::new(
                    [(x + px(4), y - px(11)), (x + sample - px(4), y + px(11))],
                    color.filled(),
                ))?,
            }
            root.draw(&Text::new(
                label.as_str(),
                (x + sample + px(8), y),
                style.clone(),
            ))?;
            x += w + gap;
        }
    }
    Ok(root.split_vertically(height).1)
}
