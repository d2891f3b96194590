//! An RGB raster with the few drawing primitives the pictures need, bitmap text, and PNG
//! encoding.

use std::path::Path;

use crate::RenderError;

/// An 8-bit colour.
pub type Rgb = [u8; 3];

/// Width and height in pixels of one glyph of the bitmap font at scale 1.
pub const GLYPH_SIZE: u32 = 8;

/// An RGB image, rows from the top, 3 bytes per pixel.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Image {
    width: u32,
    height: u32,
    data: Vec<u8>,
}

impl Image {
    /// An image of `width` x `height` pixels filled with `background`.
    pub fn new(width: u32, height: u32, background: Rgb) -> Self {
        let n = width as usize * height as usize;
        let mut data = Vec::with_capacity(3 * n);
        for _ in 0..n {
            data.extend_from_slice(&background);
        }
        Self {
            width,
            height,
            data,
        }
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The raw RGB bytes, row by row from the top.
    pub fn data(&self) -> &[u8] {
        &self.data
    }

    fn offset(&self, x: i64, y: i64) -> Option<usize> {
        (x >= 0 && y >= 0 && x < i64::from(self.width) && y < i64::from(self.height))
            .then(|| 3 * (y as usize * self.width as usize + x as usize))
    }

    /// The colour of pixel (`x`, `y`), `None` outside the image.
    pub fn pixel(&self, x: i64, y: i64) -> Option<Rgb> {
        self.offset(x, y)
            .map(|i| [self.data[i], self.data[i + 1], self.data[i + 2]])
    }

    /// Sets pixel (`x`, `y`); pixels outside the image are ignored.
    pub fn set(&mut self, x: i64, y: i64, color: Rgb) {
        if let Some(i) = self.offset(x, y) {
            self.data[i..i + 3].copy_from_slice(&color);
        }
    }

    /// Fills the rectangle of `w` x `h` pixels whose top-left corner is (`x`, `y`).
    pub fn fill_rect(&mut self, x: i64, y: i64, w: i64, h: i64, color: Rgb) {
        for yy in y.max(0)..(y + h).min(i64::from(self.height)) {
            for xx in x.max(0)..(x + w).min(i64::from(self.width)) {
                self.set(xx, yy, color);
            }
        }
    }

    /// The outline of a rectangle, one pixel wide.
    pub fn stroke_rect(&mut self, x: i64, y: i64, w: i64, h: i64, color: Rgb) {
        self.fill_rect(x, y, w, 1, color);
        self.fill_rect(x, y + h - 1, w, 1, color);
        self.fill_rect(x, y, 1, h, color);
        self.fill_rect(x + w - 1, y, 1, h, color);
    }

    /// A straight line from (`x0`, `y0`) to (`x1`, `y1`), `thickness` pixels wide
    /// (Bresenham, thickened by repeating it one pixel down and right).
    pub fn line(&mut self, from: (i64, i64), to: (i64, i64), thickness: i64, color: Rgb) {
        let (mut x, mut y) = from;
        let (dx, dy) = ((to.0 - x).abs(), -(to.1 - y).abs());
        let (sx, sy) = ((to.0 - x).signum(), (to.1 - y).signum());
        let mut err = dx + dy;
        loop {
            self.fill_rect(x, y, thickness, thickness, color);
            if (x, y) == to {
                break;
            }
            let e2 = 2 * err;
            if e2 >= dy {
                err += dy;
                x += sx;
            }
            if e2 <= dx {
                err += dx;
                y += sy;
            }
        }
    }

    /// Writes `text` with the 8x8 bitmap font, each font pixel `scale` pixels wide, its
    /// top-left corner at (`x`, `y`). Characters outside ASCII are drawn as `?`.
    pub fn text(&mut self, x: i64, y: i64, text: &str, scale: u32, color: Rgb) {
        let s = i64::from(scale.max(1));
        for (k, c) in text.chars().enumerate() {
            let code = if c.is_ascii() {
                c as usize
            } else {
                '?' as usize
            };
            let glyph = font8x8::legacy::BASIC_LEGACY[code];
            let left = x + k as i64 * 8 * s;
            for (row, bits) in glyph.iter().enumerate() {
                for col in 0..8 {
                    if bits & (1 << col) != 0 {
                        self.fill_rect(left + col * s, y + row as i64 * s, s, s, color);
                    }
                }
            }
        }
    }

    /// Copies `other` into this image with its top-left corner at (`x`, `y`).
    pub fn blit(&mut self, other: &Image, x: i64, y: i64) {
        for yy in 0..i64::from(other.height) {
            for xx in 0..i64::from(other.width) {
                if let Some(c) = other.pixel(xx, yy) {
                    self.set(x + xx, y + yy, c);
                }
            }
        }
    }

    /// The image as PNG bytes (8-bit RGB). The same image always gives the same bytes.
    ///
    /// # Errors
    ///
    /// [`RenderError::Png`] (naming `path`, the file the bytes are for) when the encoder
    /// refuses the image, e.g. a zero width.
    pub fn encode_png(&self, path: &Path) -> Result<Vec<u8>, RenderError> {
        let err = |e: png::EncodingError| RenderError::Png {
            path: path.to_path_buf(),
            reason: e.to_string(),
        };
        let mut bytes = Vec::new();
        let mut encoder = png::Encoder::new(&mut bytes, self.width, self.height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().map_err(err)?;
        writer.write_image_data(&self.data).map_err(err)?;
        writer.finish().map_err(err)?;
        Ok(bytes)
    }

    /// Writes the image to `path` as PNG, atomically (temporary file and rename), so that a
    /// viewer never reads a half-written picture. The folder must exist.
    ///
    /// # Errors
    ///
    /// [`RenderError::Png`] or [`RenderError::Io`], naming `path`.
    pub fn save_png(&self, path: impl AsRef<Path>) -> Result<(), RenderError> {
        let path = path.as_ref();
        let bytes = self.encode_png(path)?;
        sph_io::write_file_atomic(path, &bytes)?;
        Ok(())
    }
}

/// Width in pixels of `text` in the bitmap font at `scale`.
pub fn text_width(text: &str, scale: u32) -> i64 {
    text.chars().count() as i64 * i64::from(GLYPH_SIZE * scale.max(1))
}

/// A number for a label: plain with up to four significant digits between 0.001 and 99999,
/// otherwise in scientific notation with three.
pub fn format_number(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".into();
    }
    let magnitude = x.abs().log10().floor();
    if (-3.0..5.0).contains(&magnitude) {
        let decimals = (3.0 - magnitude).max(0.0) as usize;
        let s = format!("{x:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{x:.2e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short_and_exact_enough() {
        assert_eq!(format_number(0.0), "0");
        assert_eq!(format_number(1000.0), "1000");
        assert_eq!(format_number(0.125), "0.125");
        assert_eq!(format_number(-2.5), "-2.5");
        assert_eq!(format_number(12345.6), "12346");
        assert_eq!(format_number(1.5e-6), "1.50e-6");
        assert_eq!(format_number(2.0e7), "2.00e7");
    }

    #[test]
    fn text_sets_pixels_inside_its_box_only() {
        let mut img = Image::new(40, 20, [0, 0, 0]);
        img.text(2, 3, "H1", 1, [255, 255, 255]);
        let mut lit = 0;
        for y in 0..20 {
            for x in 0..40 {
                if img.pixel(x, y) == Some([255, 255, 255]) {
                    lit += 1;
                    assert!(
                        (2..18).contains(&x) && (3..11).contains(&y),
                        "pixel {x},{y}"
                    );
                }
            }
        }
        assert!(lit > 10, "{lit} lit pixels");
        assert_eq!(text_width("H1", 2), 32);
    }

    #[test]
    fn lines_reach_both_ends() {
        let mut img = Image::new(20, 20, [0, 0, 0]);
        img.line((1, 2), (17, 11), 1, [9, 9, 9]);
        assert_eq!(img.pixel(1, 2), Some([9, 9, 9]));
        assert_eq!(img.pixel(17, 11), Some([9, 9, 9]));
        assert_eq!(img.pixel(17, 2), Some([0, 0, 0]));
    }
}
