//! Colour maps: a continuous map for scalar fields and a palette for categories (materials,
//! plot series).

use crate::image::Rgb;

/// Colour of a value that is not a number.
pub const NAN_COLOR: Rgb = [128, 128, 128];

/// Stops of the continuous map, from the low end (deep blue) through teal and yellow to red.
const STOPS: [(f64, Rgb); 5] = [
    (0.0, [40, 30, 130]),
    (0.25, [30, 110, 180]),
    (0.5, [50, 175, 125]),
    (0.75, [235, 200, 55]),
    (1.0, [205, 45, 35]),
];

/// Distinct colours for categories, cycled.
const PALETTE: [Rgb; 8] = [
    [230, 120, 30],
    [40, 120, 210],
    [60, 170, 70],
    [200, 50, 60],
    [140, 90, 190],
    [20, 170, 170],
    [190, 160, 30],
    [120, 120, 120],
];

/// The colour of `t` in [0, 1] on the continuous map (`t` outside is taken at the nearer end,
/// NaN is [`NAN_COLOR`]).
pub fn continuous(t: f64) -> Rgb {
    if t.is_nan() {
        return NAN_COLOR;
    }
    let t = t.clamp(0.0, 1.0);
    let upper = STOPS
        .iter()
        .position(|&(s, _)| s >= t)
        .unwrap_or(STOPS.len() - 1);
    if upper == 0 {
        return STOPS[0].1;
    }
    let (t0, c0) = STOPS[upper - 1];
    let (t1, c1) = STOPS[upper];
    let w = (t - t0) / (t1 - t0);
    let mix = |a: u8, b: u8| (f64::from(a) + w * (f64::from(b) - f64::from(a))).round() as u8;
    [mix(c0[0], c1[0]), mix(c0[1], c1[1]), mix(c0[2], c1[2])]
}

/// The colour of category `k` (cycles after eight).
pub fn category(k: usize) -> Rgb {
    PALETTE[k % PALETTE.len()]
}

/// How values become colours in one picture or sequence.
#[derive(Debug, Clone, PartialEq)]
pub enum ColorScale {
    /// A continuous range: `min` at the low end of the map, `max` at the high end.
    Continuous {
        /// Value drawn in the lowest colour.
        min: f64,
        /// Value drawn in the highest colour.
        max: f64,
    },
    /// Integer categories `0, 1, ...` (materials), each with its own colour and label.
    Categories {
        /// Label of each category, in order.
        names: Vec<String>,
    },
}

impl ColorScale {
    /// A continuous scale over the finite values of `values` (0 to 1 when there is none).
    pub fn spanning<'a>(values: impl IntoIterator<Item = &'a f64>) -> Self {
        let (min, max) = finite_range(values).unwrap_or((0.0, 1.0));
        ColorScale::Continuous { min, max }
    }

    /// The colour of `value`.
    pub fn color(&self, value: f64) -> Rgb {
        match self {
            ColorScale::Continuous { min, max } => {
                if value.is_nan() {
                    NAN_COLOR
                } else if max > min {
                    continuous((value - min) / (max - min))
                } else {
                    continuous(0.5)
                }
            }
            ColorScale::Categories { .. } => {
                if value.is_finite() && value >= 0.0 {
                    category(value.round() as usize)
                } else {
                    NAN_COLOR
                }
            }
        }
    }
}

/// The least and the largest finite value, `None` when there is no finite value.
pub fn finite_range<'a>(values: impl IntoIterator<Item = &'a f64>) -> Option<(f64, f64)> {
    values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold(None, |acc, &v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((f64::min(lo, v), f64::max(hi, v))),
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_map_runs_from_its_first_to_its_last_stop() {
        assert_eq!(continuous(0.0), STOPS[0].1);
        assert_eq!(continuous(1.0), STOPS[4].1);
        assert_eq!(continuous(0.5), STOPS[2].1);
        assert_eq!(continuous(-3.0), STOPS[0].1);
        assert_eq!(continuous(f64::NAN), NAN_COLOR);
        let mid = continuous(0.125);
        assert!(mid != STOPS[0].1 && mid != STOPS[1].1);
    }

    #[test]
    fn scales_map_their_ends() {
        let scale = ColorScale::spanning(&[2.0, f64::NAN, 4.0, 3.0]);
        assert_eq!(scale, ColorScale::Continuous { min: 2.0, max: 4.0 });
        assert_eq!(scale.color(2.0), continuous(0.0));
        assert_eq!(scale.color(4.0), continuous(1.0));
        let materials = ColorScale::Categories {
            names: vec!["a".into(), "b".into()],
        };
        assert_eq!(materials.color(1.0), category(1));
        assert_ne!(category(0), category(1));
    }
}
