//! The Casson model with an exponential regularisation.

use crate::error::Check;
use crate::numerics::relaxation;
use crate::{Real, RheologyError, Trend, ViscosityBounds, ViscosityModel};

/// A Casson fluid (N. Casson, in *Rheology of Disperse Systems*, Pergamon, 1959), the classic
/// law for molten chocolate (the IOCCC's standard method of 1973) and for blood:
/// `sqrt(tau) = sqrt(tau_y) + sqrt(nu_p g)` beyond the yield stress, that is
/// `nu = (sqrt(tau_y / g) + sqrt(nu_p))^2`. Papanastasiou's exponential (*J. Rheol.* 31, 1987)
/// regularises the square-root yield term, in the form listed for Casson fluids by Mitsoulis
/// (*Rheology Reviews* 2007):
///
/// ```text
/// nu(g) = min(nu_max, (sqrt(tau_y / g) (1 - e^(-sqrt(m g))) + sqrt(nu_p))^2)
/// ```
///
/// with `tau_y` the kinematic yield stress (m^2/s^2), `nu_p` the plastic (high-shear)
/// viscosity (m^2/s) and `m` the regularisation time (s). The regularised yield term tends to
/// `sqrt(tau_y m)` at rest, so `nu(0) = (sqrt(tau_y m) + sqrt(nu_p))^2`; it falls towards
/// `nu_p` as the shear rate grows: the law always thins, and `tau_y = 0` is Newtonian with
/// `nu_p`. The cap `nu_max` is required (as in OpenFOAM's `Casson`, which cuts the
/// unregularised law to `[nuMin, nuMax]` instead).
///
/// Evaluation: `sqrt(tau_y / g) (1 - e^(-s)) = sqrt(tau_y m) (1 - e^(-s)) / s` with
/// `s = sqrt(m g)`, through `expm1` (no `0 / 0` at rest).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Casson {
    yield_stress: Real,
    plastic_viscosity: Real,
    regularisation: Real,
    viscosity_max: Real,
    sqrt_rest_yield: Real,
    sqrt_plastic: Real,
    sqrt_regularisation: Real,
    bounds: ViscosityBounds,
}

impl Casson {
    /// The model's name, the `"model"` tag of its configuration.
    pub const NAME: &'static str = "casson";

    /// The regularised Casson law with the kinematic yield stress `yield_stress` (`tau_y`,
    /// m^2/s^2, `>= 0`), the plastic viscosity `plastic_viscosity` (`nu_p`, m^2/s, `> 0`), the
    /// regularisation time `regularisation` (`m`, s, `> 0`) and the cap `viscosity_max`
    /// (m^2/s, `> 0`).
    pub fn new(
        yield_stress: Real,
        plastic_viscosity: Real,
        regularisation: Real,
        viscosity_max: Real,
    ) -> Result<Self, RheologyError> {
        let check = Check { model: Self::NAME };
        check.non_negative("yield_stress", yield_stress)?;
        check.positive("plastic_viscosity", plastic_viscosity)?;
        check.positive("regularisation", regularisation)?;
        check.positive("viscosity_max", viscosity_max)?;
        let sqrt_rest_yield = yield_stress.sqrt() * regularisation.sqrt();
        let sqrt_plastic = plastic_viscosity.sqrt();
        let at_rest = (sqrt_rest_yield + sqrt_plastic).powi(2);
        let bounds = if yield_stress == 0.0 {
            ViscosityBounds::constant(plastic_viscosity.min(viscosity_max))
        } else {
            ViscosityBounds {
                min: plastic_viscosity.min(viscosity_max),
                max: at_rest.min(viscosity_max),
            }
        };
        Ok(Self {
            yield_stress,
            plastic_viscosity,
            regularisation,
            viscosity_max,
            sqrt_rest_yield,
            sqrt_plastic,
            sqrt_regularisation: regularisation.sqrt(),
            bounds,
        })
    }

    /// The kinematic yield stress `tau_y`, m^2/s^2.
    pub fn yield_stress(&self) -> Real {
        self.yield_stress
    }

    /// The plastic viscosity `nu_p`, m^2/s.
    pub fn plastic_viscosity(&self) -> Real {
        self.plastic_viscosity
    }

    /// The regularisation time `m`, s.
    pub fn regularisation(&self) -> Real {
        self.regularisation
    }

    /// The cap `nu_max`, m^2/s.
    pub fn viscosity_max(&self) -> Real {
        self.viscosity_max
    }
}

impl ViscosityModel for Casson {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn viscosity(&self, shear_rate: Real) -> Real {
        let g = match super::shear_rate_magnitude(shear_rate, self.bounds.constant_value()) {
            Ok(g) => g,
            Err(value) => return value,
        };
        let s = self.sqrt_regularisation * g.sqrt();
        let root = self.sqrt_rest_yield * relaxation(s) + self.sqrt_plastic;
        self.bounds.clamp(root * root)
    }

    fn bounds(&self) -> ViscosityBounds {
        self.bounds
    }

    fn trend(&self) -> Trend {
        Trend::monotone(self.bounds, -1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn values_at_hand_computed_points() {
        let m = Casson::new(4.0, 1.0, 1e6, 1e9).unwrap();
        // sqrt(tau_y m) = 2000: nu(0) = 2001^2.
        assert_eq!(m.viscosity(0.0), 4_004_001.0);
        // g = 1: sqrt(m g) = 1000, e^-1000 vanishes: (2 + 1)^2.
        assert_relative_eq!(m.viscosity(1.0), 9.0, max_relative = 1e-15);
        // g = 1e-6: s = 1, yield term 2000 (1 - 1/e).
        let expected = (2000.0 * (1.0 - (-1.0 as Real).exp()) + 1.0).powi(2);
        assert_relative_eq!(m.viscosity(1e-6), expected, max_relative = 1e-14);
        assert_eq!(
            m.bounds(),
            ViscosityBounds {
                min: 1.0,
                max: 4_004_001.0
            }
        );
        assert_eq!(m.trend(), Trend::Thinning);
        let capped = Casson::new(4.0, 1.0, 1e6, 100.0).unwrap();
        assert_eq!(capped.viscosity(0.0), 100.0);
    }

    #[test]
    fn no_yield_stress_is_newtonian() {
        let m = Casson::new(0.0, 0.3, 10.0, 100.0).unwrap();
        assert_eq!(m.viscosity(0.0), 0.3);
        assert_eq!(m.viscosity(1e12), 0.3);
        assert!(m.is_newtonian());
        assert_eq!(m.trend(), Trend::Constant);
    }

    #[test]
    fn errors_name_the_field() {
        let e = Casson::new(-1.0, 0.3, 10.0, 100.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "casson: field `yield_stress`: -1 is negative"
        );
        let e = Casson::new(1.0, 0.3, 10.0, Real::NAN).unwrap_err();
        assert_eq!(
            e.to_string(),
            "casson: field `viscosity_max`: NaN is not finite"
        );
    }
}
