//! Line plots: axes with ticks at round numbers, grid lines, labelled ticks, a legend.

use crate::color::{category, finite_range};
use crate::image::{GLYPH_SIZE, Image, Rgb, text_width};

/// Background of plots.
pub const PLOT_BACKGROUND: Rgb = [255, 255, 255];
/// Colour of axes, ticks and text in plots.
pub const INK: Rgb = [20, 20, 20];
const GRID: Rgb = [225, 225, 225];

/// Room around the plotting area: left (tick labels), right, top (title), bottom (x labels).
const LEFT: i64 = 84;
const RIGHT: i64 = 16;
const TOP: i64 = 28;
const BOTTOM: i64 = 44;
/// The smallest plot that leaves a plotting area.
pub const MIN_PLOT_SIZE: (u32, u32) = (240, 160);

/// One line of a plot.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Its name in the legend.
    pub name: String,
    /// Values; a non-finite value breaks the line.
    pub y: Vec<f64>,
}

/// A plot of several series over one x axis.
#[derive(Debug, Clone, PartialEq)]
pub struct LinePlot {
    /// Title, above the plot.
    pub title: String,
    /// Label of the x axis.
    pub x_label: String,
    /// The x values, shared by all series.
    pub x: Vec<f64>,
    /// The lines.
    pub series: Vec<Series>,
}

/// Round tick positions covering `[lo, hi]`: a step of 1, 2 or 5 times a power of ten giving
/// about `target` intervals. Returns the widened range and the ticks.
pub fn ticks(lo: f64, hi: f64, target: usize) -> ((f64, f64), Vec<f64>) {
    let (lo, hi) = if hi > lo {
        (lo, hi)
    } else {
        let pad = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        (lo - pad, hi + pad)
    };
    let raw = (hi - lo) / target.max(1) as f64;
    let power = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * power)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * power);
    let first = (lo / step).floor();
    let last = (hi / step).ceil();
    let ticks: Vec<f64> = (0..=((last - first) as i64))
        .map(|k| (first + k as f64) * step)
        // Round off the representation error of the multiplication (0.30000000000000004).
        .map(|t| if (t / step).abs() < 1e-9 { 0.0 } else { t })
        .collect();
    ((first * step, last * step), ticks)
}

/// The label of tick `value` on an axis whose ticks are `step` apart: as many decimals as the
/// step needs, or scientific notation for very small steps and very large values.
pub fn tick_label(value: f64, step: f64, largest: f64) -> String {
    if step >= 1e-4 && largest < 1e6 {
        let decimals = (-step.log10()).ceil().max(0.0) as usize;
        format!("{value:.decimals$}")
    } else if value == 0.0 {
        "0".into()
    } else {
        format!("{value:.1e}")
    }
}

/// Labels of `ticks` (evenly spaced).
fn tick_labels(ticks: &[f64]) -> Vec<String> {
    let step = match ticks {
        [a, b, ..] => b - a,
        _ => 1.0,
    };
    let largest = ticks.iter().fold(0.0f64, |m, t| m.max(t.abs()));
    ticks
        .iter()
        .map(|&t| tick_label(t, step, largest))
        .collect()
}

/// Draws `plot` into a `width` x `height` picture.
pub fn render_plot(plot: &LinePlot, width: u32, height: u32) -> Image {
    let mut image = Image::new(width, height, PLOT_BACKGROUND);
    let (w, h) = (i64::from(width), i64::from(height));
    let (area_w, area_h) = ((w - LEFT - RIGHT).max(1), (h - TOP - BOTTOM).max(1));
    let glyph = i64::from(GLYPH_SIZE);
    image.text((w - text_width(&plot.title, 1)) / 2, 8, &plot.title, 1, INK);

    let (x_lo, x_hi) = finite_range(&plot.x).unwrap_or((0.0, 1.0));
    let y_all = plot.series.iter().flat_map(|s| s.y.iter());
    let (y_lo, y_hi) = finite_range(y_all).unwrap_or((0.0, 1.0));
    let ((x0, x1), x_ticks) = ticks(x_lo, x_hi, (area_w / 90).max(2) as usize);
    let ((y0, y1), y_ticks) = ticks(y_lo, y_hi, (area_h / 50).max(2) as usize);
    let to_px = |x: f64, y: f64| {
        let px = LEFT as f64 + (x - x0) / (x1 - x0) * (area_w - 1) as f64;
        let py = (TOP + area_h - 1) as f64 - (y - y0) / (y1 - y0) * (area_h - 1) as f64;
        (px.round() as i64, py.round() as i64)
    };

    for (&t, label) in x_ticks.iter().zip(tick_labels(&x_ticks)) {
        let (px, _) = to_px(t, y0);
        image.fill_rect(px, TOP, 1, area_h, GRID);
        image.fill_rect(px, TOP + area_h, 1, 5, INK);
        image.text(
            px - text_width(&label, 1) / 2,
            TOP + area_h + 8,
            &label,
            1,
            INK,
        );
    }
    for (&t, label) in y_ticks.iter().zip(tick_labels(&y_ticks)) {
        let (_, py) = to_px(x0, t);
        image.fill_rect(LEFT, py, area_w, 1, GRID);
        image.fill_rect(LEFT - 5, py, 5, 1, INK);
        image.text(
            LEFT - 8 - text_width(&label, 1),
            py - glyph / 2,
            &label,
            1,
            INK,
        );
    }
    image.stroke_rect(LEFT, TOP, area_w, area_h, INK);
    let x_label_width = text_width(&plot.x_label, 1);
    image.text(
        LEFT + (area_w - x_label_width) / 2,
        h - glyph - 6,
        &plot.x_label,
        1,
        INK,
    );

    for (k, series) in plot.series.iter().enumerate() {
        let color = category(k);
        let mut previous: Option<(i64, i64)> = None;
        for (&x, &y) in plot.x.iter().zip(&series.y) {
            if !(x.is_finite() && y.is_finite()) {
                previous = None;
                continue;
            }
            let p = to_px(x, y);
            match previous {
                Some(q) if q != p => image.line(q, p, 2, color),
                Some(_) => {}
                None => image.fill_rect(p.0, p.1, 2, 2, color),
            }
            previous = Some(p);
        }
    }

    // The legend, in the top right corner of the plotting area.
    let longest = plot
        .series
        .iter()
        .map(|s| text_width(&s.name, 1))
        .max()
        .unwrap_or(0);
    let box_w = longest + 34;
    let box_h = 8 + 14 * plot.series.len() as i64;
    let (bx, by) = (LEFT + area_w - box_w - 6, TOP + 6);
    if !plot.series.is_empty() {
        image.fill_rect(bx, by, box_w, box_h, PLOT_BACKGROUND);
        image.stroke_rect(bx, by, box_w, box_h, INK);
        for (k, series) in plot.series.iter().enumerate() {
            let y = by + 5 + 14 * k as i64;
            image.fill_rect(bx + 6, y + 3, 18, 3, category(k));
            image.text(bx + 28, y, &series.name, 1, INK);
        }
    }
    image
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_cover_the_range() {
        let ((lo, hi), t) = ticks(0.0, 2.0, 4);
        assert_eq!((lo, hi), (0.0, 2.0));
        assert_eq!(t, vec![0.0, 0.5, 1.0, 1.5, 2.0]);
        let ((lo, hi), t) = ticks(0.013, 0.087, 5);
        assert!(lo <= 0.013 && hi >= 0.087);
        assert!(t.len() >= 4 && t.len() <= 10, "{t:?}");
        let ((lo, hi), _) = ticks(5.0, 5.0, 5);
        assert!(lo < 5.0 && hi > 5.0);
    }

    #[test]
    fn tick_labels_share_the_decimals_of_their_step() {
        assert_eq!(
            tick_labels(&[0.0, 0.0005, 0.001]),
            ["0.0000", "0.0005", "0.0010"]
        );
        assert_eq!(tick_labels(&[0.0, 5.0, 10.0]), ["0", "5", "10"]);
        assert_eq!(tick_labels(&[0.0, 0.2, 0.4]), ["0.0", "0.2", "0.4"]);
        assert_eq!(tick_labels(&[0.0, 2e-6, 4e-6]), ["0", "2.0e-6", "4.0e-6"]);
    }
}
