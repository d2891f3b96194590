//! Periodic domains: minimum-image separations and wrapping.

use sph_kernels::math::{Real, Vector};

use crate::NeighborError;

/// Which axes of the domain are periodic, and the periodic box.
///
/// On a periodic axis a pair's separation is the minimum image: `d - L round(d / L)`. On the
/// other axes it is the plain difference. [`Periodicity::none`] (the default) has no periodic
/// axis and costs nothing in the hot loops beyond one predictable branch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Periodicity {
    min: Vector,
    length: Vector,
    inv_length: Vector,
    periodic: [bool; 3],
    any: bool,
}

impl Default for Periodicity {
    fn default() -> Self {
        Self::none()
    }
}

impl Periodicity {
    /// No periodic axis.
    pub const fn none() -> Self {
        Self {
            min: Vector::ZERO,
            length: Vector::ZERO,
            inv_length: Vector::ZERO,
            periodic: [false; 3],
            any: false,
        }
    }

    /// Periodic along the axes flagged in `periodic`, over `[min, max)` on those axes (the bounds
    /// of the other axes are ignored).
    pub fn new(min: Vector, max: Vector, periodic: [bool; 3]) -> Result<Self, NeighborError> {
        let mut length = Vector::ZERO;
        let mut inv_length = Vector::ZERO;
        for axis in 0..3 {
            if !periodic[axis] {
                continue;
            }
            let (lo, hi) = (min[axis], max[axis]);
            let l = hi - lo;
            if !(lo.is_finite() && hi.is_finite() && l > 0.0) {
                return Err(NeighborError::InvalidPeriod {
                    axis,
                    min: lo as f64,
                    max: hi as f64,
                });
            }
            length[axis] = l;
            inv_length[axis] = 1.0 / l;
        }
        Ok(Self {
            min,
            length,
            inv_length,
            periodic,
            any: periodic.iter().any(|&p| p),
        })
    }

    /// Whether any axis is periodic.
    #[inline(always)]
    pub fn is_periodic(&self) -> bool {
        self.any
    }

    /// Whether `axis` (0, 1, 2) is periodic.
    #[inline(always)]
    pub fn is_axis_periodic(&self, axis: usize) -> bool {
        self.periodic[axis]
    }

    /// `1 / L` along each axis (zero on non-periodic axes), the factor
    /// [`Self::minimum_image`] scales a separation by.
    #[inline(always)]
    pub fn inv_length(&self) -> Vector {
        self.inv_length
    }

    /// Flags of the periodic axes.
    pub fn axes(&self) -> [bool; 3] {
        self.periodic
    }

    /// Lower corner of the periodic box (meaningful on periodic axes only).
    pub fn min(&self) -> Vector {
        self.min
    }

    /// Period along each axis (zero on non-periodic axes).
    pub fn length(&self) -> Vector {
        self.length
    }

    /// Minimum-image separation `a - b`.
    #[inline(always)]
    pub fn separation(&self, a: Vector, b: Vector) -> Vector {
        let d = a - b;
        if !self.any {
            return d;
        }
        self.minimum_image(d)
    }

    /// The minimum image of a separation vector.
    #[inline(always)]
    pub fn minimum_image(&self, d: Vector) -> Vector {
        if !self.any {
            return d;
        }
        // inv_length is zero on non-periodic axes, so the correction vanishes there.
        let s = d * self.inv_length;
        // Separations of wrapped positions are less than a period (|s| < 1): there the nearest
        // integer is -1, 0 or 1 by two comparisons, which equals `round` (halves away from
        // zero) up to |s| < 1.5 and compiles to a few instructions. `round` is a library call
        // on x86-64's baseline (no SSE4.1), where it took a fifth of a periodic scene's step.
        let k = if s.abs().max_element() < 1.5 {
            let half = Vector::splat(0.5);
            Vector::select(s.cmpge(half), Vector::ONE, Vector::ZERO)
                - Vector::select(s.cmple(-half), Vector::ONE, Vector::ZERO)
        } else {
            rounded(s)
        };
        d - self.length * k
    }

    /// `p` moved into `[min, min + L)` along every periodic axis.
    #[inline]
    pub fn wrap(&self, p: Vector) -> Vector {
        if !self.any {
            return p;
        }
        let mut q = p;
        for axis in 0..3 {
            if self.periodic[axis] {
                let l = self.length[axis];
                let mut x = euclidean_remainder(p[axis] - self.min[axis], l);
                // The remainder may round up to exactly l for tiny negative inputs.
                if x >= l {
                    x -= l;
                }
                q[axis] = self.min[axis] + x;
            }
        }
        q
    }

    /// Smallest period, or infinity without periodic axes.
    pub fn shortest_period(&self) -> Real {
        (0..3)
            .filter(|&a| self.periodic[a])
            .map(|a| self.length[a])
            .fold(Real::INFINITY, Real::min)
    }
}

/// `x.rem_euclid(l)` for `l > 0`, bit for bit, without the library's `fmod` for the offsets a
/// step can leave a particle at: within the period, or less than one period outside it. There
/// the remainder is `x`, `x - l` (exact: `l <= x < 2 l`) or `x + l` (the sum `rem_euclid`
/// itself forms for a negative remainder). `fmod` is a library call on x86-64, and wrapping the
/// particles after each step and the points the grid keys took about 2% of a periodic channel's
/// instructions.
#[inline(always)]
fn euclidean_remainder(x: Real, l: Real) -> Real {
    if (0.0..l).contains(&x) {
        x
    } else if x >= l && x < 2.0 * l {
        x - l
    } else if x < 0.0 && x > -l {
        x + l
    } else {
        x.rem_euclid(l)
    }
}

/// `s.round()`, kept out of line: the rounding intrinsic may be executed speculatively, so
/// inlined into [`Periodicity::minimum_image`] the compiler evaluates it, a library call on
/// x86-64's baseline, for every separation, not only the rare one of more than a period and a
/// half.
#[cold]
#[inline(never)]
fn rounded(s: Vector) -> Vector {
    s.round()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The remainder's fast paths are `rem_euclid`'s bits, at the edges of the period, one
    /// period out, several periods out, at signed zeros and at non-finite inputs.
    #[test]
    fn euclidean_remainder_is_rem_euclid() {
        for &l in &[0.7, 0.2, 1.0e-4, 3.0, 1.61] {
            let mut xs = vec![3.5 * l, -7.25 * l, -1.0e-300];
            xs.extend([Real::NAN, Real::INFINITY, Real::NEG_INFINITY]);
            // A value and the two whose bits are next to its own (one step either way in
            // magnitude; below zero's, a NaN).
            let around = |x: Real| {
                let b = x.to_bits();
                [
                    x,
                    Real::from_bits(b.wrapping_add(1)),
                    Real::from_bits(b.wrapping_sub(1)),
                ]
            };
            for k in -4000..=4000 {
                xs.extend(around(k as Real * l / 997.0));
            }
            for edge in [l, -l, 2.0 * l, -2.0 * l, 0.0, -0.0] {
                xs.extend(around(edge));
            }
            for x in xs {
                let (got, want) = (euclidean_remainder(x, l), x.rem_euclid(l));
                assert!(
                    got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
                    "x = {x:e}, l = {l}: {got:e} against {want:e}"
                );
            }
        }
    }

    /// The comparisons and the out-of-line fallback both give `d - L round(d / L)`, from
    /// separations within a period to several periods away, halves included.
    #[test]
    fn minimum_image_is_the_rounded_image_at_any_distance() {
        let periodicity = Periodicity::new(
            Vector::new(-0.3, 0.0, 0.0),
            Vector::new(0.7, 2.0, 0.5),
            [true, false, true],
        )
        .unwrap();
        let length = periodicity.length();
        for k in -400..=400 {
            let s = k as Real / 80.0;
            let d = Vector::new(s * length.x, 3.0 * s, -s * length.z);
            let expected = Vector::new(
                d.x - length.x * (d.x / length.x).round(),
                d.y,
                d.z - length.z * (d.z / length.z).round(),
            );
            assert_eq!(periodicity.minimum_image(d), expected, "s = {s}");
        }
    }
}
