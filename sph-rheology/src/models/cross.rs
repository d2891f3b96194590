//! The Cross model.

use crate::error::Check;
use crate::numerics::logistic_weight;
use crate::{Real, RheologyError, Trend, ViscosityBounds, ViscosityModel};

/// The Cross model, in the project's sign convention (MODEL.md section 3.2):
///
/// ```text
/// nu(g) = nu_inf + (nu_0 - nu_inf) / (1 + (K g)^n)
/// ```
///
/// (Cross, *J. Colloid Sci.* 20, 1965; OpenFOAM's `CrossPowerLaw` with `m = K`). The sign of
/// `n` selects the behaviour: for `n > 0` the viscosity goes from `nu_0` at rest to `nu_inf`
/// at high shear (shear-thinning when `nu_0 > nu_inf`), for `n < 0` from `nu_inf` at rest to
/// `nu_0` at high shear (shear-thickening when `nu_0 > nu_inf`). The exact Newtonian limits
/// are `n = 0`, which gives `(nu_0 + nu_inf) / 2` (as `x^0 = 1`, also for `K = 0`), and
/// `K = 0` with `n != 0`, which gives `nu_0` (the project's convention; for `n < 0` it is the
/// value without the `(K g)^n` term, not the limit `K -> 0` of the formula).
///
/// Evaluation: `1 / (1 + (K g)^n) = 1 / (1 + e^x)` with `x = n (ln K + ln g)`, so `(K g)^n`
/// is never formed. The weight is exact at `g = 0` (`x = -inf` or `+inf`), tends to 0 without
/// overflow for any `|n|` (`e^x = inf` gives 0), and never divides by zero.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrossModel {
    viscosity_zero: Real,
    viscosity_infinity: Real,
    k: Real,
    n: Real,
    ln_k: Real,
    /// The value of an exact Newtonian limit, if the parameters give one.
    constant: Option<Real>,
    bounds: ViscosityBounds,
}

impl CrossModel {
    /// The model's name, the `"model"` tag of its configuration.
    pub const NAME: &'static str = "cross";

    /// The Cross law with the plateau viscosities `viscosity_zero` (`nu_0`) and
    /// `viscosity_infinity` (`nu_inf`), m^2/s, finite and `> 0`; the time constant `k` (`K`, s,
    /// finite and `>= 0`) and the exponent `n` (finite, any sign).
    pub fn new(
        viscosity_zero: Real,
        viscosity_infinity: Real,
        k: Real,
        n: Real,
    ) -> Result<Self, RheologyError> {
        let check = Check { model: Self::NAME };
        check.positive("viscosity_zero", viscosity_zero)?;
        check.positive("viscosity_infinity", viscosity_infinity)?;
        check.non_negative("k", k)?;
        check.finite("n", n)?;
        let constant = if n == 0.0 {
            // Halving is exact, so this is `(nu_0 + nu_inf) / 2` rounded once, without overflow.
            Some(0.5 * viscosity_zero + 0.5 * viscosity_infinity)
        } else if k == 0.0 || viscosity_zero == viscosity_infinity {
            Some(viscosity_zero)
        } else {
            None
        };
        let bounds = match constant {
            Some(nu) => ViscosityBounds::constant(nu),
            None => ViscosityBounds {
                min: viscosity_zero.min(viscosity_infinity),
                max: viscosity_zero.max(viscosity_infinity),
            },
        };
        Ok(Self {
            viscosity_zero,
            viscosity_infinity,
            k,
            n,
            ln_k: k.ln(),
            constant,
            bounds,
        })
    }

    /// `nu_0`, m^2/s.
    pub fn viscosity_zero(&self) -> Real {
        self.viscosity_zero
    }

    /// `nu_inf`, m^2/s.
    pub fn viscosity_infinity(&self) -> Real {
        self.viscosity_infinity
    }

    /// The time constant `K`, s.
    pub fn k(&self) -> Real {
        self.k
    }

    /// The exponent `n`.
    pub fn n(&self) -> Real {
        self.n
    }
}

impl ViscosityModel for CrossModel {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn viscosity(&self, shear_rate: Real) -> Real {
        let g = match super::shear_rate_magnitude(shear_rate, self.constant) {
            Ok(g) => g,
            Err(value) => return value,
        };
        let s = logistic_weight(self.n * (self.ln_k + g.ln()));
        // The plateaus are returned as given; in between, the affine map of the weight is
        // monotone in it, and the clamp removes any overshoot of the last bit.
        let nu = if s == 1.0 {
            self.viscosity_zero
        } else if s == 0.0 {
            self.viscosity_infinity
        } else {
            self.viscosity_infinity + (self.viscosity_zero - self.viscosity_infinity) * s
        };
        self.bounds.clamp(nu)
    }

    fn bounds(&self) -> ViscosityBounds {
        self.bounds
    }

    fn trend(&self) -> Trend {
        // The weight falls with g for n > 0; nu follows it when nu_0 > nu_inf.
        let sign = -self.n.signum() * (self.viscosity_zero - self.viscosity_infinity).signum();
        if self.constant.is_some() {
            Trend::Constant
        } else {
            Trend::monotone(self.bounds, sign)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn project_thinning_and_thickening_fluids() {
        let thin = CrossModel::new(25.0, 10.0, 5.0, 10.0).unwrap();
        let thick = CrossModel::new(25.0, 10.0, 5.0, -10.0).unwrap();
        assert_eq!(thin.viscosity(0.0), 25.0);
        assert_eq!(thick.viscosity(0.0), 10.0);
        // K g = 1: halfway.
        assert_relative_eq!(thin.viscosity(0.2), 17.5, max_relative = 1e-14);
        assert_relative_eq!(thick.viscosity(0.2), 17.5, max_relative = 1e-14);
        // K g = 2: (K g)^10 = 1024.
        assert_relative_eq!(
            thin.viscosity(0.4),
            10.0 + 15.0 / 1025.0,
            max_relative = 1e-14
        );
        assert_relative_eq!(
            thick.viscosity(0.4),
            10.0 + 15.0 * 1024.0 / 1025.0,
            max_relative = 1e-14
        );
        assert_eq!(thin.viscosity(1e12), 10.0);
        assert_eq!(thick.viscosity(1e12), 25.0);
        assert_eq!(thin.trend(), Trend::Thinning);
        assert_eq!(thick.trend(), Trend::Thickening);
        assert_eq!(
            thin.bounds(),
            ViscosityBounds {
                min: 10.0,
                max: 25.0
            }
        );
    }

    #[test]
    fn newtonian_limits_are_exact() {
        let n0 = CrossModel::new(25.0, 10.0, 5.0, 0.0).unwrap();
        let k0 = CrossModel::new(25.0, 10.0, 0.0, -3.0).unwrap();
        for g in [0.0, 1e-300, 0.2, 1e12, Real::INFINITY] {
            assert_eq!(n0.viscosity(g), 17.5);
            assert_eq!(k0.viscosity(g), 25.0);
        }
        assert!(n0.is_newtonian() && k0.is_newtonian());
        assert_eq!(n0.trend(), Trend::Constant);
    }

    #[test]
    fn extreme_exponents_stay_finite() {
        for n in [-1000.0, 1000.0] {
            let m = CrossModel::new(25.0, 10.0, 5.0, n).unwrap();
            for g in [
                0.0,
                1e-300,
                0.19,
                0.2,
                0.21,
                1e12,
                Real::MAX,
                Real::INFINITY,
            ] {
                let nu = m.viscosity(g);
                assert!(
                    nu.is_finite() && (10.0..=25.0).contains(&nu),
                    "n {n}, g {g}: {nu}"
                );
            }
        }
    }

    #[test]
    fn errors_name_the_field() {
        let e = CrossModel::new(25.0, 10.0, 5.0, Real::INFINITY).unwrap_err();
        assert_eq!(e.to_string(), "cross: field `n`: inf is not finite");
        let e = CrossModel::new(25.0, -1.0, 5.0, 1.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "cross: field `viscosity_infinity`: -1 is not positive"
        );
        let e = CrossModel::new(25.0, 1.0, Real::NAN, 1.0).unwrap_err();
        assert_eq!(e.to_string(), "cross: field `k`: NaN is not finite");
    }
}
