//! PNG encoding of the figures' RGB pixels: the png crate's stream with the Paeth filter and
//! fast deflate, byte for byte, with the filter skipping what repeats the row above.
//!
//! A figure is mostly blank background and straight lines: most of each row equals the row
//! above it, where the Paeth residual is zero (the predictor picks the pixel above whenever
//! the pixel and its left neighbour both repeat the row above). The png crate filters every
//! byte; [`paeth_filter`] compares blocks and filters only those that differ, and the
//! residuals are the same, so the file is too.

use std::io::{Cursor, Write};

/// Bytes per RGB pixel: the distance of the "left" neighbour in the filter.
const PIXEL: usize = 3;
/// Bytes compared at once; a block that differs from the row above is filtered whole.
const BLOCK: usize = 32;

/// The PNG file of `size.1` rows of `size.0` RGB pixels, as the png crate writes it with
/// `FilterType::Paeth` and `Compression::Fast`.
pub(super) fn encode_rgb(
    pixels: &[u8],
    size: (u32, u32),
    out: impl Write,
) -> Result<(), png::EncodingError> {
    let (row_len, rows) = (size.0 as usize * PIXEL, size.1 as usize);
    let mut encoder = png::Encoder::new(out, size.0, size.1);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header()?;
    if pixels.len() != row_len * rows {
        // The png crate's own check, with its error.
        return writer.write_image_data(pixels);
    }
    let mut compressor = fdeflate::Compressor::new(Cursor::new(Vec::new()))?;
    // Each filtered row starts with its filter type; the row above the first is zeros.
    let mut filtered = vec![0u8; row_len + 1];
    filtered[0] = png::FilterType::Paeth as u8;
    let zeros = vec![0u8; row_len];
    let mut above = zeros.as_slice();
    // Whether `filtered` holds a row of zero residuals, that of a row repeating the one above.
    let mut repeated = false;
    for row in pixels.chunks_exact(row_len.max(1)) {
        if row != above {
            paeth_filter(above, row, &mut filtered[1..]);
            repeated = false;
        } else if !repeated {
            filtered[1..].fill(0);
            repeated = true;
        }
        compressor.write_data(&filtered)?;
        above = row;
    }
    let mut zlib = compressor.finish()?.into_inner();
    // Like the png crate, rows stored unfiltered when deflate does not make them smaller.
    if zlib.len() > fdeflate::StoredOnlyCompressor::<()>::compressed_size(filtered.len() * rows) {
        let mut stored = fdeflate::StoredOnlyCompressor::new(Cursor::new(Vec::new()))?;
        for row in pixels.chunks_exact(row_len.max(1)) {
            stored.write_data(&[png::FilterType::NoFilter as u8])?;
            stored.write_data(row)?;
        }
        zlib = stored.finish()?.into_inner();
    }
    writer.write_chunk(png::chunk::IDAT, &zlib)?;
    writer.finish()
}

/// The Paeth predictor of PNG (ISO/IEC 15948, filter type 4) from the left, upper and
/// upper-left bytes; without branches, so that a block of them vectorizes.
#[inline]
fn paeth(a: u8, b: u8, c: u8) -> u8 {
    let (a16, b16, c16) = (i16::from(a), i16::from(b), i16::from(c));
    let p = a16 + b16 - c16;
    let (pa, pb, pc) = ((p - a16).abs(), (p - b16).abs(), (p - c16).abs());
    let b_or_c = if pb <= pc { b } else { c };
    if pa <= pb && pa <= pc {
        a
    } else {
        b_or_c
    }
}

/// The Paeth residuals of `row` below `above` (rows of equal length, at least one pixel:
/// [`encode_rgb`]'s are, the png crate refusing a zero width before any row is filtered) into
/// `out`.
fn paeth_filter(above: &[u8], row: &[u8], out: &mut [u8]) {
    let len = row.len();
    let residual = |i: usize| {
        let (a, c) = if i >= PIXEL {
            (row[i - PIXEL], above[i - PIXEL])
        } else {
            (0, 0)
        };
        row[i].wrapping_sub(paeth(a, above[i], c))
    };
    for i in 0..PIXEL {
        out[i] = residual(i);
    }
    // Blocks after the first pixel, with their left (a), upper (b) and upper-left (c) bytes.
    // A block equal to the row above whose left neighbours are too (the previous block was
    // equal, or it follows the first pixel, equal to the one above) has zero residuals.
    let (x, _) = row[PIXEL..].as_chunks::<BLOCK>();
    let (a, _) = row.as_chunks::<BLOCK>();
    let (b, _) = above[PIXEL..].as_chunks::<BLOCK>();
    let (c, _) = above.as_chunks::<BLOCK>();
    let (o, _) = out[PIXEL..].as_chunks_mut::<BLOCK>();
    let mut left_equal = row[..PIXEL] == above[..PIXEL];
    for ((((o, x), a), b), c) in o.iter_mut().zip(x).zip(a).zip(b).zip(c) {
        let equal = x == b;
        if equal && left_equal {
            *o = [0; BLOCK];
        } else {
            for i in 0..BLOCK {
                o[i] = x[i].wrapping_sub(paeth(a[i], b[i], c[i]));
            }
        }
        left_equal = equal;
    }
    for i in PIXEL + x.len() * BLOCK..len {
        out[i] = residual(i);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An image with what figures have: blank rows, rows repeating the one above, a line
    /// crossing them, a change right at a block's first bytes, and noise; widths that do and
    /// do not fill whole blocks.
    fn image(width: usize, height: usize) -> Vec<u8> {
        let row_len = width * PIXEL;
        let mut pixels = vec![255u8; row_len * height];
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        for (y, row) in pixels.chunks_exact_mut(row_len).enumerate() {
            match y % 7 {
                1 => row[(y * 5) % row_len] = 0,
                2 => row[(PIXEL + BLOCK) % row_len] = 17,
                3 => {
                    for v in row.iter_mut() {
                        state = state.wrapping_mul(6364136223846793005).wrapping_add(1);
                        *v = (state >> 56) as u8;
                    }
                }
                4 => row[..PIXEL].copy_from_slice(&[1, 2, 3]),
                _ => {}
            }
        }
        pixels
    }

    fn with_png_crate(pixels: &[u8], size: (u32, u32)) -> Vec<u8> {
        let mut out = Vec::new();
        let mut encoder = png::Encoder::new(&mut out, size.0, size.1);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_compression(png::Compression::Fast);
        encoder.set_filter(png::FilterType::Paeth);
        let mut writer = encoder.write_header().unwrap();
        writer.write_image_data(pixels).unwrap();
        writer.finish().unwrap();
        out
    }

    #[test]
    fn the_file_is_the_png_crates_paeth_fast_file() {
        for (width, height) in [(1, 1), (1, 3), (2, 2), (12, 9), (40, 30), (1000, 20)] {
            let size = (width as u32, height as u32);
            let pixels = image(width, height);
            let mut ours = Vec::new();
            encode_rgb(&pixels, size, &mut ours).unwrap();
            assert!(ours == with_png_crate(&pixels, size), "{width}×{height}");
            let mut reader = png::Decoder::new(ours.as_slice()).read_info().unwrap();
            let mut decoded = vec![0; reader.output_buffer_size()];
            reader.next_frame(&mut decoded).unwrap();
            assert!(
                decoded == pixels,
                "{width}×{height} decodes to other pixels"
            );
        }
    }

    #[test]
    fn a_shorter_row_filters_to_the_first_residuals_of_the_longer() {
        // Each residual depends only on the bytes at and before it, so every length from one
        // pixel on, ending inside a block or between blocks, gives a prefix of the full row's
        // residuals (which the file test checks against the png crate).
        let pixels = image(40, 8);
        let row_len = 40 * PIXEL;
        for (above, row) in pixels
            .chunks_exact(row_len)
            .zip(pixels.chunks_exact(row_len).skip(1))
        {
            let mut full = vec![0; row_len];
            paeth_filter(above, row, &mut full);
            for len in PIXEL..row_len {
                let mut out = vec![0; len];
                paeth_filter(&above[..len], &row[..len], &mut out);
                assert_eq!(out, full[..len], "a row of {len} bytes");
            }
        }
    }

    #[test]
    fn an_image_without_width_is_the_png_crates_error_before_any_row_is_filtered() {
        // Rows of zero bytes, shorter than the pixel the filter starts with.
        let err = encode_rgb(&[], (0, 2), Vec::new()).unwrap_err();
        assert!(err.to_string().contains("Zero width"), "{err}");
    }

    #[test]
    fn a_buffer_of_the_wrong_size_is_the_png_crates_error() {
        let err = encode_rgb(&[0; 10], (2, 2), Vec::new()).unwrap_err();
        assert!(matches!(err, png::EncodingError::Parameter(_)), "{err}");
    }
}
