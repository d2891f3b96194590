//! A contact sheet: several frames side by side in one picture, each with its time, and one
//! colour bar for all.

use crate::camera::Camera;
use crate::image::{GLYPH_SIZE, Image};
use crate::picture::{
    BACKGROUND, BAR_PANEL, CAPTION, Particles, Style, TEXT, draw_caption_and_bar, draw_particles,
};

/// Columns and rows of a sheet of `n` tiles: as square a grid as fits.
pub fn grid(n: usize) -> (usize, usize) {
    let n = n.max(1);
    let columns = (n as f64).sqrt().ceil() as usize;
    (columns, n.div_ceil(columns))
}

/// Draws `tiles` (particles and caption, e.g. the time) in a grid, left to right and top to
/// bottom, under `title`, with the colour bar of `style` at the right. The picture is
/// `style.width` x `style.height` pixels; every tile uses the same camera fit.
pub fn render_sheet(tiles: &[(Particles<'_>, String)], style: &Style, title: &str) -> Image {
    let mut image = Image::new(style.width, style.height, BACKGROUND);
    let (columns, rows) = grid(tiles.len());
    let grid_w = style.width.saturating_sub(BAR_PANEL);
    let grid_h = style.height.saturating_sub(CAPTION);
    let tile_w = (grid_w / columns as u32).max(1);
    let tile_h = (grid_h / rows as u32).max(1);
    let label_h = GLYPH_SIZE + 6;
    let view_h = tile_h.saturating_sub(label_h).max(1);
    let camera = Camera::fit(style.projection, &style.bounds, tile_w, view_h);
    for (k, (particles, caption)) in tiles.iter().enumerate() {
        let left = i64::from(tile_w) * (k % columns) as i64;
        let top = i64::from(CAPTION) + i64::from(tile_h) * (k / columns) as i64;
        draw_particles(
            &mut image,
            (left, top + i64::from(label_h), tile_w, view_h),
            &camera,
            particles,
            &style.scale,
        );
        image.text(left + 4, top + 3, caption, 1, TEXT);
        image.stroke_rect(
            left,
            top,
            i64::from(tile_w),
            i64::from(tile_h),
            [70, 72, 80],
        );
    }
    draw_caption_and_bar(&mut image, title, grid_w, style);
    image
}

#[cfg(test)]
mod tests {
    use super::grid;

    #[test]
    fn grids_hold_their_tiles() {
        assert_eq!(grid(1), (1, 1));
        assert_eq!(grid(6), (3, 2));
        assert_eq!(grid(9), (3, 3));
        assert_eq!(grid(10), (4, 3));
    }
}
