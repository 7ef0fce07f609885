//! The PNG figures' drawing backend: plotters' bitmap drawing with its slow paths replaced.
//!
//! plotters outlines and rasterizes every glyph of every text it draws, blends every pixel of
//! the glyph's box, covered or not, allocates a vector per scan line when it fills a polygon
//! (every line wider than a pixel is one), and blends a pixel through a library call for the
//! floor of its weight. [`Raster`] keeps each rasterized glyph (per character and size, on the
//! drawing thread) with its covered pixels only, fills polygons with the same scan lines into
//! reused vectors, and blends with the same integer weights, so that the pixels are the same
//! as plotters' bitmap backend draws; rectangles, axis-parallel lines and images go to that
//! backend unchanged.

use std::cell::RefCell;
use std::collections::HashMap;
use std::sync::OnceLock;

use ab_glyph::{Font, FontRef, ScaleFont};
use plotters::backend::BitMapBackend;
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    rasterizer, BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend,
    DrawingErrorKind, FontStyle,
};

use super::style::FAMILY;

/// Bytes per RGB pixel.
const PIXEL: usize = 3;

/// A bitmap of RGB pixels that plotters draws into.
pub(super) struct Raster<'a> {
    pixels: &'a mut [u8],
    size: (u32, u32),
    /// The colour of every pixel until something is drawn: a figure's first fill of the
    /// whole image with it is then already done.
    uniform: Option<(u8, u8, u8)>,
}

impl<'a> Raster<'a> {
    /// Draws into `pixels`, `size.1` rows of `size.0` RGB pixels, all set to `background`.
    pub(super) fn with_background(
        pixels: &'a mut [u8],
        size: (u32, u32),
        background: (u8, u8, u8),
    ) -> Self {
        debug_assert_eq!(pixels.len(), size.0 as usize * size.1 as usize * PIXEL);
        let (r, g, b) = background;
        if r == g && g == b {
            pixels.fill(r);
        } else {
            for pixel in pixels.chunks_exact_mut(PIXEL) {
                pixel.copy_from_slice(&[r, g, b]);
            }
        }
        Raster {
            pixels,
            size,
            uniform: Some(background),
        }
    }

    /// plotters' RGB pixel: set from an alpha of 255/256 on, else blended with weight
    /// `⌊256 α⌋ / 256` (the cast truncates, which is the floor of a positive weight); nothing
    /// outside the image. Always inlined: text and polygon edges are drawn pixel by pixel.
    #[inline(always)]
    fn paint(&mut self, x: i32, y: i32, color: BackendColor) {
        let (w, h) = self.size;
        if x < 0 || y < 0 || x as u32 >= w || y as u32 >= h {
            return;
        }
        self.uniform = None;
        let base = (y as usize * w as usize + x as usize) * PIXEL;
        let (r, g, b) = color.rgb;
        let pixel = &mut self.pixels[base..base + PIXEL];
        if color.alpha >= 1.0 - 1.0 / 256.0 {
            pixel.copy_from_slice(&[r, g, b]);
        } else if color.alpha > 0.0 {
            let a = (color.alpha * 256.0) as u64;
            for (prev, new) in pixel.iter_mut().zip([r, g, b]) {
                blend(prev, new, a);
            }
        }
    }

    /// plotters' bitmap backend on the same pixels, for the shapes it fills directly.
    fn bitmap(&mut self) -> BitMapBackend<'_> {
        self.uniform = None;
        BitMapBackend::with_buffer(self.pixels, self.size)
    }
}

type Failure = DrawingErrorKind<<BitMapBackend<'static> as DrawingBackend>::ErrorType>;

/// A glyph as plotters places it: its vertical offset from the text's top and its covered
/// pixels `(x, y, coverage)` in the order plotters draws them.
struct Glyph {
    y_shift: i32,
    pixels: Vec<(i32, i32, f32)>,
}

thread_local! {
    /// Rasterized glyphs by (character, size bits); `None` for a glyph without outline.
    static GLYPHS: RefCell<HashMap<(char, u32), Option<Glyph>>> = RefCell::new(HashMap::new());
}

/// The figures' font (the same DejaVu Sans that is registered with plotters), or `None` when
/// it does not parse (then plotters' own text drawing reports it).
fn font() -> Option<&'static FontRef<'static>> {
    static FONT: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    FONT.get_or_init(|| FontRef::try_from_slice(dejavu::sans::regular()).ok())
        .as_ref()
}

/// Calls `draw(x, y, coverage)` for every covered pixel of `text` at `size`, relative to the
/// text's origin: plotters' layout (kerning, whole-pixel glyph offsets), glyphs from the cache.
fn each_text_pixel(
    font: &FontRef<'static>,
    size: f64,
    text: &str,
    mut draw: impl FnMut(i32, i32, f32),
) {
    let scaled = font.as_scaled(size as f32);
    let scale = scaled.scale();
    GLYPHS.with(|cache| {
        let mut cache = cache.borrow_mut();
        let mut x_shift = 0f32;
        let mut prev = None;
        for c in text.chars() {
            let id = scaled.glyph_id(c);
            if let Some(prev) = prev {
                x_shift += scaled.kern(prev, id);
            }
            prev = Some(id);
            let glyph = cache
                .entry((c, (size as f32).to_bits()))
                .or_insert_with(|| {
                    scaled.outline_glyph(id.with_scale(scale)).map(|q| {
                        let mut pixels = Vec::new();
                        q.draw(|x, y, coverage| {
                            // An uncovered pixel blends with alpha 0: nothing to draw.
                            if coverage > 0.0 {
                                pixels.push((x as i32, y as i32, coverage));
                            }
                        });
                        Glyph {
                            y_shift: ((size as f32) / 2.0 + q.px_bounds().min.y) as i32,
                            pixels,
                        }
                    })
                });
            if let Some(glyph) = glyph {
                let x = x_shift as i32;
                for &(gx, gy, coverage) in &glyph.pixels {
                    draw(gx + x, gy + glyph.y_shift, coverage);
                }
            }
            x_shift += scaled.h_advance(id);
        }
    })
}

/// plotters' blend of one channel with weight `a / 256`.
fn blend(prev: &mut u8, new: u8, a: u64) {
    if new > *prev {
        *prev += (u64::from(new - *prev) * a / 256) as u8
    } else {
        *prev -= (u64::from(*prev - new) * a / 256) as u8
    }
}

/// An edge of a polygon on plotters' scan lines: `epoch` of `total_epoch` lines done, its
/// position across them going from `slave_begin` to `slave_end`.
#[derive(Clone, Copy)]
struct Edge {
    epoch: u32,
    total_epoch: u32,
    slave_begin: i32,
    slave_end: i32,
}

impl Edge {
    /// The edge from `from` to `to` (`from.0 <= to.0`, as `fill_polygon` orders them) swept
    /// along x; `None` when it is parallel to the sweep.
    fn sweep(from: BackendCoord, to: BackendCoord) -> Option<Edge> {
        if from.0 == to.0 {
            return None;
        }
        Some(Edge {
            epoch: 0,
            total_epoch: (to.0 - from.0) as u32,
            slave_begin: from.1,
            slave_end: to.1,
        })
    }

    fn master_pos(&self) -> i32 {
        (self.total_epoch - self.epoch) as i32
    }

    fn slave_pos(&self) -> f64 {
        f64::from(self.slave_begin)
            + (i64::from(self.slave_end - self.slave_begin) * i64::from(self.epoch)) as f64
                / f64::from(self.total_epoch)
    }
}

/// Whether the polygon is a rectangle with sides parallel to the axes: four vertices, each
/// side changing one coordinate (so no vertex repeats and the sides do not cross).
fn is_axis_parallel_rectangle(vertices: &[BackendCoord]) -> bool {
    vertices.len() == 4
        && (0..4).all(|i| {
            let (a, b) = (vertices[i], vertices[(i + 1) % 4]);
            (a.0 == b.0) != (a.1 == b.1)
        })
}

impl DrawingBackend for Raster<'_> {
    type ErrorType = <BitMapBackend<'static> as DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.size
    }

    fn ensure_prepared(&mut self) -> Result<(), Failure> {
        Ok(())
    }

    fn present(&mut self) -> Result<(), Failure> {
        Ok(())
    }

    fn draw_pixel(&mut self, (x, y): BackendCoord, color: BackendColor) -> Result<(), Failure> {
        self.paint(x, y, color);
        Ok(())
    }

    /// Axis-parallel lines one pixel wide through the bitmap backend's fills, the others
    /// through plotters' line rasterizer, as the bitmap backend does.
    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), Failure> {
        if (from.0 == to.0 || from.1 == to.1) && style.stroke_width() == 1 {
            return self.bitmap().draw_line(from, to, style);
        }
        rasterizer::draw_line(self, from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), Failure> {
        let color = style.color();
        let (w, h) = (self.size.0 as i32, self.size.1 as i32);
        let (low, high) = (
            (
                upper_left.0.min(bottom_right.0),
                upper_left.1.min(bottom_right.1),
            ),
            (
                upper_left.0.max(bottom_right.0),
                upper_left.1.max(bottom_right.1),
            ),
        );
        // The bitmap backend's fill covers [low, high) and sets the pixels when opaque.
        let covers_all = low.0 <= 0 && low.1 <= 0 && high.0 >= w && high.1 >= h;
        if fill && covers_all && color.alpha >= 1.0 && self.uniform == Some(color.rgb) {
            return Ok(());
        }
        self.bitmap()
            .draw_rect(upper_left, bottom_right, style, fill)
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), Failure> {
        self.bitmap().blit_bitmap(pos, size, src)
    }

    /// plotters' polygon fill: scan lines across the polygon's longer extent, each span
    /// filled between its pair of edges and the two end pixels blended by their coverage.
    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vertices: I,
        style: &S,
    ) -> Result<(), Failure> {
        let vertices: Vec<BackendCoord> = vertices.into_iter().collect();
        let (Some(&first), Some(&last)) = (vertices.first(), vertices.last()) else {
            return Ok(());
        };
        let (mut x_span, mut y_span) = ((first.0, first.0), (first.1, first.1));
        for &(x, y) in &vertices[1..] {
            x_span = (x_span.0.min(x), x_span.1.max(x));
            y_span = (y_span.0.min(y), y_span.1.max(y));
        }
        if x_span.0 == x_span.1 || y_span.0 == y_span.1 {
            return self.draw_line((x_span.0, y_span.0), (x_span.1, y_span.1), style);
        }
        // Sweeping along y is sweeping along x with the coordinates swapped.
        let horizontal = x_span.1 - x_span.0 > y_span.1 - y_span.0;
        let color = style.color();
        if color.alpha >= 1.0 && is_axis_parallel_rectangle(&vertices) {
            // A thick axis-parallel line: the sweep sets every pixel of each span across it
            // but not the span at its far end (unless it is one pixel across), which is one
            // opaque fill.
            let (sweep, across) = if horizontal {
                (&mut x_span, y_span)
            } else {
                (&mut y_span, x_span)
            };
            if across.1 - across.0 > 1 {
                sweep.1 -= 1;
            }
            return self.bitmap().draw_rect(
                (x_span.0, y_span.0),
                (x_span.1 + 1, y_span.1 + 1),
                &color,
                true,
            );
        }
        let oriented = |(x, y): BackendCoord| if horizontal { (x, y) } else { (y, x) };
        let mut edges: Vec<(BackendCoord, BackendCoord)> = vertices
            .windows(2)
            .map(|w| (oriented(w[0]), oriented(w[1])))
            .collect();
        edges.push((oriented(last), oriented(first)));
        edges.sort_by_key(|((a, _), (b, _))| *a.min(b));
        for edge in &mut edges {
            if (edge.0).0 > (edge.1).0 {
                std::mem::swap(&mut edge.0, &mut edge.1);
            }
        }
        let (low, high) = if horizontal { x_span } else { y_span };
        let mut next = 0;
        // The active edges with their positions on the current scan line, computed once a
        // line rather than at every comparison of the sort.
        let mut active: Vec<(f64, Edge)> = Vec::new();
        for sweep_line in low..=high {
            active.retain_mut(|(_, e)| {
                let going = e.master_pos() > 0;
                if going {
                    e.epoch += 1;
                }
                going
            });
            while let Some(&(from, to)) = edges.get(next) {
                if from.0 > sweep_line {
                    break;
                }
                active.extend(Edge::sweep(from, to).map(|e| (0.0, e)));
                next += 1;
            }
            for (pos, e) in &mut active {
                *pos = e.slave_pos();
            }
            active.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap_or(std::cmp::Ordering::Equal));
            let (mut first, mut second) = (None, None);
            for &edge in &active {
                if first.is_none() {
                    first = Some(edge);
                } else if second.is_none() {
                    second = Some(edge);
                }
                let (Some((from, a)), Some((to, b))) = (first, second) else {
                    continue;
                };
                if a.master_pos() == 0 && b.master_pos() != 0 {
                    (first, second) = (second, None);
                    continue;
                }
                if a.master_pos() != 0 && b.master_pos() == 0 {
                    second = None;
                    continue;
                }
                (first, second) = (None, None);
                if a.master_pos() == 0 && b.master_pos() == 0 && to - from > 1.0 {
                    continue;
                }
                let at = |across: i32| oriented((sweep_line, across));
                self.draw_line(at(from.ceil() as i32), at(to.floor() as i32), &color)?;
                // An end weighed by zero or less draws nothing.
                let near = from.ceil() - from;
                if near > 0.0 {
                    self.draw_pixel(at(from.floor() as i32), color.mix(near))?;
                }
                // plotters weighs the far end of a span across y by `⌊to⌋ − to ≤ 0`: nothing
                // to draw.
                let far = to - to.floor();
                if horizontal && far > 0.0 {
                    self.draw_pixel(at(to.ceil() as i32), color.mix(far))?;
                }
            }
        }
        Ok(())
    }

    /// plotters' default text drawing (anchor, rotation, clipping to the image), with the
    /// glyphs of the figures' font from the cache.
    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), Failure> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let ((min_x, min_y), (max_x, max_y)) = style
            .layout_box(text)
            .map_err(|e| DrawingErrorKind::FontError(Box::new(e)))?;
        let (width, height) = (max_x - min_x, max_y - min_y);
        let dx = match style.anchor().h_pos {
            HPos::Left => 0,
            HPos::Right => -width,
            HPos::Center => -width / 2,
        };
        let dy = match style.anchor().v_pos {
            VPos::Top => 0,
            VPos::Center => -height / 2,
            VPos::Bottom => -height,
        };
        let transform = style.transform();
        let mut pixel = |x: i32, y: i32, color: BackendColor| {
            let (x, y) = transform.transform(x + dx - min_x, y + dy - min_y);
            self.paint(pos.0 + x, pos.1 + y, color);
        };
        match font() {
            Some(font)
                if style.family().as_str() == FAMILY
                    && matches!(style.style(), FontStyle::Normal) =>
            {
                each_text_pixel(font, style.size(), text, |x, y, coverage| {
                    pixel(x, y, color.mix(coverage as f64))
                });
                Ok(())
            }
            _ => match style.draw(text, (0, 0), |x, y, color| {
                pixel(x, y, color);
                Ok::<(), Failure>(())
            }) {
                Ok(drawn) => drawn,
                Err(e) => Err(DrawingErrorKind::FontError(Box::new(e))),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use plotters::prelude::*;

    use super::*;

    /// Thick axis-parallel lines and rectangles (which the sweep fills whole) from one pixel
    /// across to several, opaque and translucent, also over the image's edges, on a background
    /// painted over: the same pixels as plotters' bitmap backend.
    #[test]
    fn axis_parallel_rectangles_have_the_pixels_of_plotters_bitmap_backend() {
        const SIZE: (u32, u32) = (60, 40);
        fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, plotters::coord::Shift>) {
            root.fill(&WHITE).unwrap();
            root.fill(&RGBColor(200, 220, 240)).unwrap();
            for width in 1..=5 {
                let w = width as i32;
                for color in [RED.to_rgba(), BLUE.mix(0.5)] {
                    let style = ShapeStyle::from(color).stroke_width(width);
                    let lines = [
                        vec![(3, 4 * w), (50, 4 * w)],
                        vec![(8 * w, 2), (8 * w, 30)],
                        vec![(-5, 38), (70, 38)],
                        vec![(58, -3), (58, 45)],
                    ];
                    for points in lines {
                        root.draw(&PathElement::new(points, style)).unwrap();
                    }
                    let (x, y) = (6 * w, 20);
                    for corners in [
                        vec![(x, y), (x + w, y), (x + w, y + 9), (x, y + 9)],
                        vec![
                            (x, y + 12),
                            (x + 9, y + 12),
                            (x + 9, y + 12 + w),
                            (x, y + 12 + w),
                        ],
                    ] {
                        root.draw(&Polygon::new(corners, color.filled())).unwrap();
                    }
                }
            }
        }
        let mut plotters = vec![0u8; SIZE.0 as usize * SIZE.1 as usize * PIXEL];
        draw(&BitMapBackend::with_buffer(&mut plotters, SIZE).into_drawing_area());
        let mut ours = vec![0u8; plotters.len()];
        draw(&Raster::with_background(&mut ours, SIZE, WHITE.rgb()).into_drawing_area());
        assert!(plotters.contains(&200), "the background fill is missing");
        let differ = plotters.iter().zip(&ours).filter(|(a, b)| a != b).count();
        assert_eq!(differ, 0, "bytes that differ");
    }
}
