//! The Ostwald-de Waele power law.

use crate::error::Check;
use crate::{Real, RheologyError, Trend, ViscosityBounds, ViscosityModel};

/// The power law (Ostwald-de Waele) within viscosity bounds:
///
/// ```text
/// nu(g) = max(nu_min, min(nu_max, k g^(n-1)))
/// ```
///
/// with `k` the kinematic consistency (m^2 s^(n-2)) and `n > 0` the flow index: `n < 1` thins,
/// `n > 1` thickens, `n = 1` is Newtonian with `k` (limited to the bounds). The bounds, both
/// required, are where the law is cut off: without them the viscosity would be infinite
/// (`n < 1`) or zero (`n > 1`) at rest, and they define its value at `g = 0`. This is
/// OpenFOAM's `powerLaw` (`k`, `n`, `nuMin`, `nuMax`).
///
/// Evaluation: `exp(ln k + (n-1) ln g)`, which neither overflows for large exponents (an
/// infinite result is cut to `nu_max`) nor forms `0 * inf` (`n = 1` is evaluated apart).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PowerLaw {
    consistency: Real,
    n: Real,
    ln_k: Real,
    bounds: ViscosityBounds,
}

impl PowerLaw {
    /// The model's name, the `"model"` tag of its configuration.
    pub const NAME: &'static str = "power-law";

    /// The power law with the kinematic consistency `consistency` (`k`, m^2 s^(n-2), `> 0`),
    /// the flow index `n` (`> 0`) and the viscosity bounds `viscosity_min <= viscosity_max`
    /// (m^2/s, `> 0`).
    pub fn new(
        consistency: Real,
        n: Real,
        viscosity_min: Real,
        viscosity_max: Real,
    ) -> Result<Self, RheologyError> {
        let check = Check { model: Self::NAME };
        check.positive("consistency", consistency)?;
        check.positive("n", n)?;
        let bounds = ordered_bounds(&check, viscosity_min, viscosity_max)?;
        let bounds = if n == 1.0 {
            ViscosityBounds::constant(bounds.clamp(consistency))
        } else {
            bounds
        };
        Ok(Self {
            consistency,
            n,
            ln_k: consistency.ln(),
            bounds,
        })
    }

    /// The kinematic consistency `k`, m^2 s^(n-2).
    pub fn consistency(&self) -> Real {
        self.consistency
    }

    /// The flow index `n`.
    pub fn n(&self) -> Real {
        self.n
    }
}

/// Checks `viscosity_min` and `viscosity_max` (finite, positive, in order).
pub(crate) fn ordered_bounds(
    check: &Check,
    viscosity_min: Real,
    viscosity_max: Real,
) -> Result<ViscosityBounds, RheologyError> {
    check.positive("viscosity_min", viscosity_min)?;
    check.positive("viscosity_max", viscosity_max)?;
    if viscosity_max < viscosity_min {
        return Err(check.reject("viscosity_max", viscosity_max, "is below viscosity_min"));
    }
    Ok(ViscosityBounds {
        min: viscosity_min,
        max: viscosity_max,
    })
}

impl ViscosityModel for PowerLaw {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn viscosity(&self, shear_rate: Real) -> Real {
        let g = match super::shear_rate_magnitude(shear_rate, self.bounds.constant_value()) {
            Ok(g) => g,
            Err(value) => return value,
        };
        self.bounds
            .clamp((self.ln_k + (self.n - 1.0) * g.ln()).exp())
    }

    fn bounds(&self) -> ViscosityBounds {
        self.bounds
    }

    fn trend(&self) -> Trend {
        Trend::monotone(self.bounds, self.n - 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn values_at_hand_computed_points() {
        let thin = PowerLaw::new(0.5, 0.5, 1e-3, 10.0).unwrap();
        assert_relative_eq!(thin.viscosity(4.0), 0.25, max_relative = 1e-14);
        assert_relative_eq!(thin.viscosity(0.01), 5.0, max_relative = 1e-14);
        assert_eq!(thin.viscosity(0.0), 10.0);
        assert_eq!(thin.viscosity(1e12), 1e-3);
        assert_eq!(thin.trend(), Trend::Thinning);
        let thick = PowerLaw::new(0.5, 1.5, 1e-3, 10.0).unwrap();
        assert_relative_eq!(thick.viscosity(4.0), 1.0, max_relative = 1e-14);
        assert_eq!(thick.viscosity(0.0), 1e-3);
        assert_eq!(thick.viscosity(1e12), 10.0);
        assert_eq!(thick.trend(), Trend::Thickening);
    }

    #[test]
    fn newtonian_index_is_exact_within_bounds() {
        let m = PowerLaw::new(0.3, 1.0, 1e-3, 10.0).unwrap();
        let clipped = PowerLaw::new(30.0, 1.0, 1e-3, 10.0).unwrap();
        for g in [0.0, 1.0, 1e12] {
            assert_eq!(m.viscosity(g), 0.3);
            assert_eq!(clipped.viscosity(g), 10.0);
        }
        assert!(m.is_newtonian());
    }

    #[test]
    fn bounds_must_be_ordered() {
        let e = PowerLaw::new(0.5, 0.5, 1.0, 0.5).unwrap_err();
        assert_eq!(
            e.to_string(),
            "power-law: field `viscosity_max`: 0.5 is below viscosity_min"
        );
        let e = PowerLaw::new(0.5, -0.5, 1.0, 2.0).unwrap_err();
        assert_eq!(e.to_string(), "power-law: field `n`: -0.5 is not positive");
    }
}
