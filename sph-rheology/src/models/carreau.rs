//! The Bird-Carreau-Yasuda model.

use crate::error::Check;
use crate::numerics::softplus;
use crate::{Real, RheologyError, Trend, ViscosityBounds, ViscosityModel};

/// The Carreau-Yasuda model (Bird, Armstrong & Hassager, *Dynamics of Polymeric Liquids*
/// vol. 1, 1987; Yasuda, Armstrong & Cohen, *Rheol. Acta* 20, 1981), MODEL.md section 3.3:
///
/// ```text
/// nu(g) = min(nu_max, nu_inf + (nu_0 - nu_inf) (1 + (K g)^a)^((n - 1)/a))
/// ```
///
/// with `a = 2` for the Bird-Carreau law (OpenFOAM's `BirdCarreau`: `nu0`, `nuInf`, `k`, `n`,
/// `a`). `n < 1` thins from `nu_0` to `nu_inf`; `n = 1` (or `K = 0`, or `nu_0 = nu_inf`) is
/// exactly Newtonian with `nu_0`; `n > 1` thickens without bound, so the cap `nu_max` is then
/// required, and `nu_inf <= nu_0` too (otherwise the viscosity would become negative). The cap
/// is optional for `n <= 1`. The classic Carreau law has `nu_inf = 0`; here `nu_inf` must be
/// positive (a small value stands in for zero), so that the viscosity stays positive.
///
/// Evaluation: `(1 + (K g)^a)^((n-1)/a) = exp((n-1)/a softplus(a (ln K + ln g)))`, with the
/// overflow-free softplus `ln(1 + e^y)`, so no power of `K g` is formed; large exponents
/// saturate at the plateau or the cap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarreauModel {
    viscosity_zero: Real,
    viscosity_infinity: Real,
    k: Real,
    n: Real,
    a: Real,
    viscosity_max: Option<Real>,
    ln_k: Real,
    exponent: Real,
    constant: Option<Real>,
    bounds: ViscosityBounds,
}

impl CarreauModel {
    /// The model's name, the `"model"` tag of its configuration.
    pub const NAME: &'static str = "carreau";

    /// Yasuda's exponent of the Bird-Carreau law, the default of `a`.
    pub const DEFAULT_A: Real = 2.0;

    /// The Carreau-Yasuda law with the plateaus `viscosity_zero` (`nu_0`) and
    /// `viscosity_infinity` (`nu_inf`), m^2/s, finite and `> 0`; the time constant `k` (`K`,
    /// s, `>= 0`), the power-law index `n` (finite), Yasuda's exponent `a` (`> 0`) and the cap
    /// `viscosity_max` (m^2/s, `> 0`; required when `n > 1`).
    pub fn new(
        viscosity_zero: Real,
        viscosity_infinity: Real,
        k: Real,
        n: Real,
        a: Real,
        viscosity_max: Option<Real>,
    ) -> Result<Self, RheologyError> {
        let check = Check { model: Self::NAME };
        check.positive("viscosity_zero", viscosity_zero)?;
        check.positive("viscosity_infinity", viscosity_infinity)?;
        check.non_negative("k", k)?;
        check.finite("n", n)?;
        check.positive("a", a)?;
        if let Some(cap) = viscosity_max {
            check.positive("viscosity_max", cap)?;
        }
        if n > 1.0 {
            if viscosity_max.is_none() {
                return Err(check.missing(
                    "viscosity_max",
                    "when n > 1: the viscosity then grows without bound with the shear rate",
                ));
            }
            if viscosity_infinity > viscosity_zero {
                return Err(check.reject(
                    "viscosity_infinity",
                    viscosity_infinity,
                    "exceeds viscosity_zero while n > 1: the viscosity would turn negative",
                ));
            }
        }
        let cap = viscosity_max.unwrap_or(Real::INFINITY);
        let constant = (n == 1.0 || k == 0.0 || viscosity_zero == viscosity_infinity)
            .then(|| viscosity_zero.min(cap));
        let bounds = match constant {
            Some(nu) => ViscosityBounds::constant(nu),
            None if n < 1.0 => ViscosityBounds {
                min: viscosity_zero.min(viscosity_infinity).min(cap),
                max: viscosity_zero.max(viscosity_infinity).min(cap),
            },
            None => ViscosityBounds {
                min: viscosity_zero.min(cap),
                max: cap,
            },
        };
        Ok(Self {
            viscosity_zero,
            viscosity_infinity,
            k,
            n,
            a,
            viscosity_max,
            ln_k: k.ln(),
            exponent: (n - 1.0) / a,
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

    /// The power-law index `n`.
    pub fn n(&self) -> Real {
        self.n
    }

    /// Yasuda's exponent `a`.
    pub fn a(&self) -> Real {
        self.a
    }

    /// The cap `nu_max`, m^2/s, if one was given.
    pub fn viscosity_max(&self) -> Option<Real> {
        self.viscosity_max
    }
}

impl ViscosityModel for CarreauModel {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn viscosity(&self, shear_rate: Real) -> Real {
        let g = match super::shear_rate_magnitude(shear_rate, self.constant) {
            Ok(g) => g,
            Err(value) => return value,
        };
        let f = (self.exponent * softplus(self.a * (self.ln_k + g.ln()))).exp();
        let nu = if f == 1.0 {
            self.viscosity_zero
        } else if f == 0.0 {
            self.viscosity_infinity
        } else {
            // For n > 1, f may be +inf: nu_0 > nu_inf there, so nu = +inf and the cap applies.
            self.viscosity_infinity + (self.viscosity_zero - self.viscosity_infinity) * f
        };
        self.bounds.clamp(nu)
    }

    fn bounds(&self) -> ViscosityBounds {
        self.bounds
    }

    fn trend(&self) -> Trend {
        if self.constant.is_some() {
            return Trend::Constant;
        }
        // The factor f falls with g for n < 1 and rises for n > 1.
        let sign =
            (self.n - 1.0).signum() * (self.viscosity_zero - self.viscosity_infinity).signum();
        Trend::monotone(self.bounds, sign)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn values_at_hand_computed_points() {
        // Bird-Carreau, n = 0.5: at K g = 1 the factor is 2^(-1/4).
        let m = CarreauModel::new(1.0, 1e-3, 1.0, 0.5, 2.0, None).unwrap();
        assert_eq!(m.viscosity(0.0), 1.0);
        let expected = 1e-3 + (1.0 - 1e-3) * (2.0 as Real).powf(-0.25);
        assert_relative_eq!(m.viscosity(1.0), expected, max_relative = 1e-14);
        // K g = 3, a = 1, n = 0: factor 1 / 4.
        let m = CarreauModel::new(2.0, 0.4, 0.5, 0.0, 1.0, None).unwrap();
        assert_relative_eq!(m.viscosity(6.0), 0.4 + 1.6 / 4.0, max_relative = 1e-14);
        assert_eq!(m.trend(), Trend::Thinning);
        // Thickening, n = 3, a = 2: factor 1 + (K g)^2 = 5 at K g = 2.
        let m = CarreauModel::new(1.0, 0.5, 1.0, 3.0, 2.0, Some(100.0)).unwrap();
        assert_relative_eq!(m.viscosity(2.0), 0.5 + 0.5 * 5.0, max_relative = 1e-14);
        assert_eq!(m.viscosity(1e12), 100.0);
        assert_eq!(
            m.bounds(),
            ViscosityBounds {
                min: 1.0,
                max: 100.0
            }
        );
        assert_eq!(m.trend(), Trend::Thickening);
    }

    #[test]
    fn newtonian_limit_is_exact() {
        let m = CarreauModel::new(0.3, 0.1, 7.0, 1.0, 2.0, None).unwrap();
        for g in [0.0, 1.0, 1e12, Real::INFINITY] {
            assert_eq!(m.viscosity(g), 0.3);
        }
        assert!(m.is_newtonian());
    }

    #[test]
    fn thickening_needs_a_cap_and_ordered_plateaus() {
        let e = CarreauModel::new(1.0, 0.1, 1.0, 1.5, 2.0, None).unwrap_err();
        assert!(matches!(
            e,
            RheologyError::MissingParameter {
                field: "viscosity_max",
                ..
            }
        ));
        assert!(
            e.to_string()
                .starts_with("carreau: field `viscosity_max` is required when n > 1")
        );
        let e = CarreauModel::new(0.1, 1.0, 1.0, 1.5, 2.0, Some(10.0)).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("carreau: field `viscosity_infinity`: 1 exceeds")
        );
        let e = CarreauModel::new(1.0, 0.1, 1.0, 0.5, 0.0, None).unwrap_err();
        assert_eq!(e.to_string(), "carreau: field `a`: 0 is not positive");
    }
}
