//! One picture of particles: shaded discs in depth order, a colour bar with its range and a
//! caption with the time.

use crate::RenderError;
use crate::camera::{Bounds, Camera, Projection};
use crate::color::ColorScale;
use crate::image::{GLYPH_SIZE, Image, Rgb, format_number};

/// Background of particle pictures.
pub const BACKGROUND: Rgb = [24, 26, 32];
/// Colour of the caption and of the colour bar's labels.
pub const TEXT: Rgb = [235, 235, 235];
/// Width in pixels of the panel at the right that holds the colour bar and its labels.
pub const BAR_PANEL: u32 = 104;
/// Height in pixels of the caption strip at the top.
pub const CAPTION: u32 = 20;
/// The smallest picture that leaves room for the panel and the caption.
pub const MIN_SIZE: (u32, u32) = (BAR_PANEL + 96, CAPTION + 80);
/// The largest width or height accepted.
pub const MAX_SIZE: u32 = 8192;

/// Light direction (towards the light) in screen coordinates: right, up, towards the viewer.
pub(crate) const LIGHT: [f64; 3] = [-0.40, 0.50, 0.768_114_574_786_860_8];
pub(crate) const AMBIENT: f64 = 0.30;
pub(crate) const DIFFUSE: f64 = 0.70;

/// The particles of one frame as the renderer takes them: positions and one value per
/// particle, both cheap to provide from a PLY frame and from a running simulation.
#[derive(Debug, Clone, Copy)]
pub struct Particles<'a> {
    /// Positions (m).
    pub positions: &'a [[f64; 3]],
    /// The value each particle is coloured by (same length as `positions`).
    pub values: &'a [f64],
    /// Radius of every particle (m).
    pub radius: f64,
}

/// What one picture shows and how.
#[derive(Debug, Clone, PartialEq)]
pub struct Style {
    /// The projection.
    pub projection: Projection,
    /// The region to frame (fixed over a sequence, so that the view does not jump).
    pub bounds: Bounds,
    /// How values become colours (fixed over a sequence, so that colours do not flicker).
    pub scale: ColorScale,
    /// What the colours mean, e.g. `speed (m/s)`; written above the colour bar.
    pub label: String,
    /// Picture width in pixels.
    pub width: u32,
    /// Picture height in pixels.
    pub height: u32,
}

/// Checks a picture size against [`MIN_SIZE`] and [`MAX_SIZE`].
///
/// # Errors
///
/// [`RenderError::InvalidOption`] naming `--width` or `--height`.
pub fn check_size(width: u32, height: u32, min: (u32, u32)) -> Result<(), RenderError> {
    for (option, value, least) in [("--width", width, min.0), ("--height", height, min.1)] {
        if value < least || value > MAX_SIZE {
            return Err(RenderError::InvalidOption {
                option,
                reason: format!("{value} pixels is outside the range {least} to {MAX_SIZE}"),
            });
        }
    }
    Ok(())
}

/// The brightness of a sphere impostor at the offset (`dx`, `dy`) from its centre, in units
/// of its radius (`dy` pointing up): ambient plus Lambert's diffuse term.
pub fn sphere_shade(dx: f64, dy: f64) -> f64 {
    let d2 = dx * dx + dy * dy;
    let nz = (1.0 - d2).max(0.0).sqrt();
    let lambert = dx * LIGHT[0] + dy * LIGHT[1] + nz * LIGHT[2];
    AMBIENT + DIFFUSE * lambert.max(0.0)
}

/// `color` scaled by the brightness `shade` (0 to 1).
pub fn shaded(color: Rgb, shade: f64) -> Rgb {
    color.map(|c| (f64::from(c) * shade).round().clamp(0.0, 255.0) as u8)
}

/// Draws the particles as shaded discs into the viewport of `width` x `height` pixels at
/// (`left`, `top`) of `image`, farthest first, each coloured by `scale`. Particles with a
/// non-finite position are left out; ties in depth are drawn in particle order.
pub fn draw_particles(
    image: &mut Image,
    (left, top, width, height): (i64, i64, u32, u32),
    camera: &Camera,
    particles: &Particles<'_>,
    scale: &ColorScale,
) {
    let mut discs: Vec<(f64, usize, f64, f64, f64)> = particles
        .positions
        .iter()
        .enumerate()
        .filter_map(|(i, p)| {
            let q = camera.project(*p)?;
            let r = (particles.radius * q.pixels_per_metre).max(0.75);
            Some((q.depth, i, q.x, q.y, r))
        })
        .collect();
    discs.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
    let (right, bottom) = (left + i64::from(width), top + i64::from(height));
    for (_, i, cx, cy, r) in discs {
        let base = scale.color(particles.values.get(i).copied().unwrap_or(f64::NAN));
        let x0 = ((cx - r).floor() as i64).max(0);
        let x1 = ((cx + r).ceil() as i64).min(i64::from(width) - 1);
        let y0 = ((cy - r).floor() as i64).max(0);
        let y1 = ((cy + r).ceil() as i64).min(i64::from(height) - 1);
        for y in y0..=y1 {
            for x in x0..=x1 {
                let dx = (x as f64 + 0.5 - cx) / r;
                let dy = (cy - (y as f64 + 0.5)) / r;
                if dx * dx + dy * dy <= 1.0 {
                    let (px, py) = (left + x, top + y);
                    if px < right && py < bottom {
                        image.set(px, py, shaded(base, sphere_shade(dx, dy)));
                    }
                }
            }
        }
    }
}

/// `t = 0.250 s`, or `frame K` when the time is not known.
pub fn time_label(time: Option<f64>, frame: usize) -> String {
    match time {
        Some(t) => format!("t = {t:.3} s"),
        None => format!("frame {frame}"),
    }
}

/// The colour bar in the panel whose top-left corner is (`left`, `top`), `height` pixels
/// high: the label, then the map from `max` (top) to `min` (bottom) with both values, or a
/// swatch per category.
pub fn draw_color_bar(image: &mut Image, left: i64, top: i64, height: i64, style: &Style) {
    let glyph = i64::from(GLYPH_SIZE);
    // The label, split into words on lines that fit the panel.
    let mut y = top + 4;
    let columns = ((BAR_PANEL as i64 - 8) / glyph).max(1) as usize;
    let mut line = String::new();
    for word in style.label.split_whitespace() {
        if !line.is_empty() && line.len() + 1 + word.len() > columns {
            image.text(left + 4, y, &line, 1, TEXT);
            y += glyph + 2;
            line.clear();
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        image.text(left + 4, y, &line, 1, TEXT);
        y += glyph + 2;
    }
    let bar_top = y + glyph + 6;
    let bar_bottom = top + height - glyph - 10;
    let bar_left = left + 8;
    match &style.scale {
        ColorScale::Continuous { min, max } => {
            image.text(left + 4, bar_top - glyph - 3, &format_number(*max), 1, TEXT);
            image.text(left + 4, bar_bottom + 4, &format_number(*min), 1, TEXT);
            let span = (bar_bottom - bar_top).max(1);
            for yy in bar_top..bar_bottom {
                let t = (bar_bottom - 1 - yy) as f64 / (span - 1).max(1) as f64;
                image.fill_rect(bar_left, yy, 20, 1, crate::color::continuous(t));
            }
        }
        ColorScale::Categories { names } => {
            let mut yy = bar_top;
            for (k, name) in names.iter().enumerate() {
                if yy + 12 > top + height - 4 {
                    break;
                }
                image.fill_rect(bar_left, yy, 12, 12, crate::color::category(k));
                let room = ((BAR_PANEL as i64 - 32) / glyph).max(1) as usize;
                let name: String = name.chars().take(room).collect();
                image.text(bar_left + 16, yy + 2, &name, 1, TEXT);
                yy += 18;
            }
        }
    }
}

/// Writes `caption` at the top left and draws the colour bar panel of `style` from
/// `panel_left` to the right edge: what every picture of particles has around them.
pub fn draw_caption_and_bar(image: &mut Image, caption: &str, panel_left: u32, style: &Style) {
    image.text(6, 6, caption, 1, TEXT);
    draw_color_bar(
        image,
        i64::from(panel_left),
        0,
        i64::from(style.height),
        style,
    );
}

/// A whole picture: particles, colour bar panel, and `caption` (the time) at the top left.
pub fn render_frame(particles: &Particles<'_>, style: &Style, caption: &str) -> Image {
    render_view(style, caption, |image, viewport, camera| {
        draw_particles(image, viewport, camera, particles, &style.scale);
    })
}

/// A picture of `style`'s size with its caption and colour bar panel, whose viewport (left of
/// the panel, below the caption) `draw` fills, given the viewport `(left, top, width,
/// height)` and the camera fitted to it.
pub fn render_view(
    style: &Style,
    caption: &str,
    draw: impl FnOnce(&mut Image, (i64, i64, u32, u32), &Camera),
) -> Image {
    let mut image = Image::new(style.width, style.height, BACKGROUND);
    let view_w = style.width.saturating_sub(BAR_PANEL).max(1);
    let view_h = style.height.saturating_sub(CAPTION).max(1);
    let camera = Camera::fit(style.projection, &style.bounds, view_w, view_h);
    draw(&mut image, (0, i64::from(CAPTION), view_w, view_h), &camera);
    draw_caption_and_bar(&mut image, caption, view_w, style);
    image
}
