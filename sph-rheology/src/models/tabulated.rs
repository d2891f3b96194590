//! Measured viscosity curves.

use crate::{Real, RheologyError, Trend, ViscosityBounds, ViscosityModel};

/// A viscosity curve measured on a rheometer: points `(g_i, nu_i)`, interpolated linearly in
/// `ln g`-`ln nu` (a power law between neighbouring points, the natural reading of a flow
/// curve plotted on log-log axes) and constant beyond the table (the first viscosity below the first shear
/// rate, the last viscosity above the last one).
///
/// The shear rates must be finite, positive and strictly increasing, the viscosities finite
/// and positive; one point gives a Newtonian fluid. The bounds are the smallest and largest
/// tabulated viscosities, and the trend follows from the points: thinning if the viscosities
/// never increase, thickening if they never decrease. OpenFOAM's `strainRateFunction` plays
/// the same role with a `Function1` of the shear rate (interpolated linearly).
///
/// Between two points the interpolated value is kept within their two viscosities, and a
/// tabulated shear rate returns its viscosity exactly.
#[derive(Debug, Clone, PartialEq)]
pub struct Tabulated {
    points: Vec<(Real, Real)>,
    ln_shear_rates: Vec<Real>,
    ln_viscosities: Vec<Real>,
    bounds: ViscosityBounds,
    trend: Trend,
}

impl Tabulated {
    /// The model's name, the `"model"` tag of its configuration.
    pub const NAME: &'static str = "tabulated";

    /// The curve through `points`, each `(shear rate in 1/s, kinematic viscosity in m^2/s)`.
    pub fn new(points: &[(Real, Real)]) -> Result<Self, RheologyError> {
        if points.is_empty() {
            return Err(RheologyError::EmptyTable);
        }
        let invalid = |index: usize, (shear_rate, viscosity): (Real, Real), reason| {
            RheologyError::InvalidPoint {
                index,
                shear_rate,
                viscosity,
                reason,
            }
        };
        for (i, &(g, nu)) in points.iter().enumerate() {
            if !(g.is_finite() && g > 0.0) {
                return Err(invalid(
                    i,
                    (g, nu),
                    "has a shear rate that is not finite and positive",
                ));
            }
            if !(nu.is_finite() && nu > 0.0) {
                return Err(invalid(
                    i,
                    (g, nu),
                    "has a viscosity that is not finite and positive",
                ));
            }
            if i > 0 && g <= points[i - 1].0 {
                return Err(invalid(
                    i,
                    (g, nu),
                    "does not follow the previous point: shear rates must increase strictly",
                ));
            }
        }
        let (mut min, mut max) = (Real::INFINITY, 0.0 as Real);
        for &(_, nu) in points {
            min = min.min(nu);
            max = max.max(nu);
        }
        let bounds = ViscosityBounds { min, max };
        let rises = points.windows(2).any(|w| w[1].1 > w[0].1);
        let falls = points.windows(2).any(|w| w[1].1 < w[0].1);
        let trend = match (rises, falls) {
            (false, false) => Trend::Constant,
            (false, true) => Trend::Thinning,
            (true, false) => Trend::Thickening,
            (true, true) => Trend::Mixed,
        };
        Ok(Self {
            points: points.to_vec(),
            ln_shear_rates: points.iter().map(|p| p.0.ln()).collect(),
            ln_viscosities: points.iter().map(|p| p.1.ln()).collect(),
            bounds,
            trend,
        })
    }

    /// The table, `(shear rate in 1/s, kinematic viscosity in m^2/s)` per point.
    pub fn points(&self) -> &[(Real, Real)] {
        &self.points
    }
}

impl ViscosityModel for Tabulated {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn viscosity(&self, shear_rate: Real) -> Real {
        let g = match super::shear_rate_magnitude(shear_rate, None) {
            Ok(g) => g,
            Err(value) => return value,
        };
        let (first, last) = (self.points[0], self.points[self.points.len() - 1]);
        if g <= first.0 {
            return first.1;
        }
        if g >= last.0 {
            return last.1;
        }
        // first.0 < g < last.0: the segment i with g_i <= g < g_(i+1) exists.
        let i = self.points.partition_point(|p| p.0 <= g) - 1;
        let (lo, hi) = (self.points[i], self.points[i + 1]);
        if g == lo.0 {
            return lo.1;
        }
        let span = self.ln_shear_rates[i + 1] - self.ln_shear_rates[i];
        if span <= 0.0 {
            // Neighbouring shear rates so close that their logarithms round to one value.
            return lo.1;
        }
        let t = (g.ln() - self.ln_shear_rates[i]) / span;
        let ln_nu =
            self.ln_viscosities[i] + t * (self.ln_viscosities[i + 1] - self.ln_viscosities[i]);
        let segment = ViscosityBounds {
            min: lo.1.min(hi.1),
            max: lo.1.max(hi.1),
        };
        segment.clamp(ln_nu.exp())
    }

    fn bounds(&self) -> ViscosityBounds {
        self.bounds
    }

    fn trend(&self) -> Trend {
        self.trend
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn log_log_interpolation() {
        let m = Tabulated::new(&[(0.1, 20.0), (1.0, 8.0), (10.0, 2.0)]).unwrap();
        assert_eq!(m.viscosity(0.0), 20.0);
        assert_eq!(m.viscosity(0.1), 20.0);
        assert_eq!(m.viscosity(1.0), 8.0);
        assert_eq!(m.viscosity(10.0), 2.0);
        assert_eq!(m.viscosity(1e12), 2.0);
        // Geometric midpoints give geometric means.
        assert_relative_eq!(
            m.viscosity((0.1 as Real).sqrt()),
            (160.0 as Real).sqrt(),
            max_relative = 1e-14
        );
        assert_relative_eq!(
            m.viscosity((10.0 as Real).sqrt()),
            4.0,
            max_relative = 1e-14
        );
        assert_eq!(
            m.bounds(),
            ViscosityBounds {
                min: 2.0,
                max: 20.0
            }
        );
        assert_eq!(m.trend(), Trend::Thinning);
        let one = Tabulated::new(&[(5.0, 0.1)]).unwrap();
        assert!(one.is_newtonian());
        assert_eq!(one.viscosity(1.0), 0.1);
    }

    #[test]
    fn bad_tables_are_rejected() {
        assert_eq!(Tabulated::new(&[]).unwrap_err(), RheologyError::EmptyTable);
        let e = Tabulated::new(&[(1.0, 2.0), (1.0, 3.0)]).unwrap_err();
        assert!(matches!(e, RheologyError::InvalidPoint { index: 1, .. }));
        assert!(
            e.to_string()
                .starts_with("tabulated: field `points`: point 1 (1, 3) does not follow")
        );
        let e = Tabulated::new(&[(0.0, 2.0)]).unwrap_err();
        assert!(matches!(e, RheologyError::InvalidPoint { index: 0, .. }));
        let e = Tabulated::new(&[(1.0, 2.0), (2.0, -3.0)]).unwrap_err();
        assert!(
            e.to_string()
                .contains("viscosity that is not finite and positive")
        );
    }
}
