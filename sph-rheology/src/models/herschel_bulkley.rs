//! The Herschel-Bulkley model with Papanastasiou's regularisation.

use super::power_law::ordered_bounds;
use crate::error::Check;
use crate::numerics::relaxation;
use crate::{Real, RheologyError, Trend, ViscosityBounds, ViscosityModel};

/// A Herschel-Bulkley viscoplastic fluid (Herschel & Bulkley, *Kolloid-Z.* 39, 1926), its yield
/// stress regularised after Papanastasiou (*J. Rheol.* 31, 1987):
///
/// ```text
/// nu(g) = clamp((tau_y / g)(1 - e^(-m g)) + k g^(n-1), nu_min, nu_max)
/// ```
///
/// with `tau_y` the kinematic yield stress (stress over density, m^2/s^2), `m` the
/// regularisation time (s; the larger, the closer to the ideal yield stress), `k` the
/// kinematic consistency (m^2 s^(n-2)) and `n > 0` the flow index; `n = 1` is the
/// (regularised) Bingham plastic, `tau_y = 0` the power law. The yield term tends to `tau_y m`
/// at rest. The cap `nu_max` is required (for `n < 1` the power-law term is infinite at rest,
/// and a large `m` makes the yield term stiff). The floor `nu_min` is required when `n != 1`,
/// where the power-law term vanishes (at high shear rates for `n < 1`, at rest for `n > 1`),
/// and optional for `n = 1`, where the viscosity never falls below `k`.
///
/// OpenFOAM's `HerschelBulkley` uses the same law with the yield term `tau_0 / g` cut at
/// `nu0` instead of Papanastasiou's exponential.
///
/// Evaluation: the yield term is `tau_y m (1 - e^(-x)) / x` with `x = m g`, computed with
/// `expm1` (no `0 / 0` at rest, full accuracy for small `x`); the power-law term as in
/// [`PowerLaw`](crate::PowerLaw). Bounds: for `n = 1` the exact `[k, tau_y m + k]` (clamped);
/// otherwise `[nu_min, nu_max]`, which for `n > 1` with a yield stress only encloses the range
/// (its minimum lies in between, where the two terms cross).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HerschelBulkley {
    yield_stress: Real,
    regularisation: Real,
    consistency: Real,
    n: Real,
    viscosity_min: Option<Real>,
    viscosity_max: Real,
    /// `tau_y m`, the yield term at rest.
    rest_yield_viscosity: Real,
    ln_k: Real,
    bounds: ViscosityBounds,
}

impl HerschelBulkley {
    /// The model's name, the `"model"` tag of its configuration.
    pub const NAME: &'static str = "herschel-bulkley";

    /// The regularised Herschel-Bulkley law with the kinematic yield stress `yield_stress`
    /// (`tau_y`, m^2/s^2, `>= 0`), the regularisation time `regularisation` (`m`, s, `> 0`), the
    /// kinematic consistency `consistency` (`k`, m^2 s^(n-2), `> 0`), the flow index `n`
    /// (`> 0`), the floor `viscosity_min` (m^2/s, `> 0`, required when `n != 1`) and the cap
    /// `viscosity_max` (m^2/s, `>=` the floor).
    pub fn new(
        yield_stress: Real,
        regularisation: Real,
        consistency: Real,
        n: Real,
        viscosity_min: Option<Real>,
        viscosity_max: Real,
    ) -> Result<Self, RheologyError> {
        let check = Check { model: Self::NAME };
        check.non_negative("yield_stress", yield_stress)?;
        check.positive("regularisation", regularisation)?;
        check.positive("consistency", consistency)?;
        check.positive("n", n)?;
        let range = match viscosity_min {
            Some(floor) => ordered_bounds(&check, floor, viscosity_max)?,
            None if n != 1.0 => {
                return Err(check.missing(
                    "viscosity_min",
                    "when n != 1: the power-law term k g^(n-1) then vanishes \
                     (at high shear rates for n < 1, at rest for n > 1)",
                ));
            }
            None => ViscosityBounds {
                min: 0.0,
                max: check.positive("viscosity_max", viscosity_max)?,
            },
        };
        let rest_yield_viscosity = yield_stress * regularisation;
        if !rest_yield_viscosity.is_finite() {
            return Err(check.reject(
                "regularisation",
                regularisation,
                "times yield_stress (the viscosity at rest) is not finite",
            ));
        }
        let bounds = if n == 1.0 {
            ViscosityBounds {
                min: range.clamp(consistency),
                max: range.clamp(rest_yield_viscosity + consistency),
            }
        } else {
            range
        };
        Ok(Self {
            yield_stress,
            regularisation,
            consistency,
            n,
            viscosity_min,
            viscosity_max,
            rest_yield_viscosity,
            ln_k: consistency.ln(),
            bounds,
        })
    }

    /// The kinematic yield stress `tau_y`, m^2/s^2.
    pub fn yield_stress(&self) -> Real {
        self.yield_stress
    }

    /// The regularisation time `m`, s.
    pub fn regularisation(&self) -> Real {
        self.regularisation
    }

    /// The kinematic consistency `k`, m^2 s^(n-2).
    pub fn consistency(&self) -> Real {
        self.consistency
    }

    /// The flow index `n`.
    pub fn n(&self) -> Real {
        self.n
    }

    /// The floor `nu_min`, m^2/s, if one was given.
    pub fn viscosity_min(&self) -> Option<Real> {
        self.viscosity_min
    }

    /// The cap `nu_max`, m^2/s.
    pub fn viscosity_max(&self) -> Real {
        self.viscosity_max
    }
}

impl ViscosityModel for HerschelBulkley {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn viscosity(&self, shear_rate: Real) -> Real {
        let g = match super::shear_rate_magnitude(shear_rate, self.bounds.constant_value()) {
            Ok(g) => g,
            Err(value) => return value,
        };
        let yield_term = self.rest_yield_viscosity * relaxation(self.regularisation * g);
        let power_term = if self.n == 1.0 {
            self.consistency
        } else {
            // +inf at rest for n < 1; the sum is then cut to the cap.
            (self.ln_k + (self.n - 1.0) * g.ln()).exp()
        };
        self.bounds.clamp(yield_term + power_term)
    }

    fn bounds(&self) -> ViscosityBounds {
        self.bounds
    }

    fn trend(&self) -> Trend {
        let has_yield = self.yield_stress > 0.0;
        if self.bounds.min == self.bounds.max {
            Trend::Constant
        } else if self.n < 1.0 || (self.n == 1.0 && has_yield) {
            Trend::Thinning
        } else if self.n > 1.0 && !has_yield {
            Trend::Thickening
        } else if self.n > 1.0 {
            // The yield term falls, the power-law term rises.
            Trend::Mixed
        } else {
            Trend::Constant
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn bingham_values() {
        let m = HerschelBulkley::new(2.0, 100.0, 0.5, 1.0, None, 1e3).unwrap();
        assert_eq!(m.viscosity(0.0), 200.5);
        assert_relative_eq!(m.viscosity(1e-20), 200.5, max_relative = 1e-15);
        assert_relative_eq!(m.viscosity(1.0), 2.5, max_relative = 1e-15);
        let expected = 2.0 / 0.01 * (1.0 - (-1.0 as Real).exp()) + 0.5;
        assert_relative_eq!(m.viscosity(0.01), expected, max_relative = 1e-14);
        assert_eq!(
            m.bounds(),
            ViscosityBounds {
                min: 0.5,
                max: 200.5
            }
        );
        assert_eq!(m.trend(), Trend::Thinning);
    }

    #[test]
    fn herschel_bulkley_values() {
        let m = HerschelBulkley::new(1.0, 1e3, 0.5, 0.5, Some(1e-4), 50.0).unwrap();
        assert_eq!(m.viscosity(0.0), 50.0);
        assert_relative_eq!(m.viscosity(4.0), 0.25 + 0.25, max_relative = 1e-14);
        assert_eq!(m.viscosity(1e12), 1e-4);
        let thick = HerschelBulkley::new(1.0, 10.0, 0.5, 2.0, Some(1e-3), 50.0).unwrap();
        assert_eq!(thick.viscosity(0.0), 10.0);
        assert_eq!(thick.trend(), Trend::Mixed);
    }

    #[test]
    fn newtonian_limit_is_exact() {
        let m = HerschelBulkley::new(0.0, 100.0, 0.5, 1.0, None, 1e3).unwrap();
        for g in [0.0, 1.0, 1e12] {
            assert_eq!(m.viscosity(g), 0.5);
        }
        assert!(m.is_newtonian());
    }

    #[test]
    fn required_bounds() {
        let e = HerschelBulkley::new(1.0, 10.0, 0.5, 0.5, None, 50.0).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("herschel-bulkley: field `viscosity_min` is required when n != 1")
        );
        let e = HerschelBulkley::new(1.0, 10.0, 0.5, 1.0, None, -50.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "herschel-bulkley: field `viscosity_max`: -50 is not positive"
        );
    }
}
