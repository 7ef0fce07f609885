//! The PNG figures' drawing backend: plotters' bitmap backend with each glyph rasterized once.
//!
//! plotters outlines and rasterizes every glyph of every text it draws, and blends every pixel
//! of the glyph's box, covered or not. [`Raster`] keeps each rasterized glyph (per character
//! and size, on the drawing thread) with its covered pixels only, and places and blends them
//! as plotters does, so the pixels are the same; everything but text goes to the bitmap
//! backend unchanged.

use std::cell::RefCell;
use std::collections::HashMap;
use std::sync::OnceLock;

use ab_glyph::{Font, FontRef, ScaleFont};
use plotters::backend::BitMapBackend;
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
    FontStyle,
};

use super::style::FAMILY;

/// A bitmap backend whose text in the figures' font comes from a glyph cache.
pub(super) struct Raster<'a> {
    bitmap: BitMapBackend<'a>,
}

impl<'a> Raster<'a> {
    /// Draws into `pixels`, RGB rows of `size.0` pixels.
    pub(super) fn with_buffer(pixels: &'a mut [u8], size: (u32, u32)) -> Self {
        Raster {
            bitmap: BitMapBackend::with_buffer(pixels, size),
        }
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
fn each_text_pixel<E>(
    font: &FontRef<'static>,
    size: f64,
    text: &str,
    mut draw: impl FnMut(i32, i32, f32) -> Result<(), E>,
) -> Result<(), E> {
    let scaled = font.as_scaled(size as f32);
    GLYPHS.with(|cache| {
        let mut cache = cache.borrow_mut();
        let mut x_shift = 0f32;
        let mut prev = None;
        for c in text.chars() {
            if let Some(pc) = prev {
                x_shift += scaled.kern(scaled.glyph_id(pc), scaled.glyph_id(c));
            }
            prev = Some(c);
            let glyph = cache
                .entry((c, (size as f32).to_bits()))
                .or_insert_with(|| {
                    scaled.outline_glyph(scaled.scaled_glyph(c)).map(|q| {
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
                    draw(gx + x, gy + glyph.y_shift, coverage)?;
                }
            }
            x_shift += scaled.h_advance(scaled.glyph_id(c));
        }
        Ok(())
    })
}

impl DrawingBackend for Raster<'_> {
    type ErrorType = <BitMapBackend<'static> as DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.bitmap.get_size()
    }

    fn ensure_prepared(&mut self) -> Result<(), Failure> {
        self.bitmap.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), Failure> {
        self.bitmap.present()
    }

    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> Result<(), Failure> {
        self.bitmap.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), Failure> {
        self.bitmap.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), Failure> {
        self.bitmap.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), Failure> {
        self.bitmap.blit_bitmap(pos, size, src)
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
        let (w, h) = self.get_size();
        let bitmap = &mut self.bitmap;
        let mut pixel = |x: i32, y: i32, color: BackendColor| {
            let (x, y) = transform.transform(x + dx - min_x, y + dy - min_y);
            let (x, y) = (pos.0 + x, pos.1 + y);
            if x >= 0 && x < w as i32 && y >= 0 && y < h as i32 {
                bitmap.draw_pixel((x, y), color)
            } else {
                Ok(())
            }
        };
        match font() {
            Some(font)
                if style.family().as_str() == FAMILY
                    && matches!(style.style(), FontStyle::Normal) =>
            {
                each_text_pixel(font, style.size(), text, |x, y, coverage| {
                    pixel(x, y, color.mix(coverage as f64))
                })
            }
            _ => match style.draw(text, (0, 0), pixel) {
                Ok(drawn) => drawn,
                Err(e) => Err(DrawingErrorKind::FontError(Box::new(e))),
            },
        }
    }
}
