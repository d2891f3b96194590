//! Numerically stable building blocks of the viscosity laws: each stays finite and accurate
//! where the textbook expression overflows, underflows or divides zero by zero.

use crate::Real;

/// The logistic weight `1 / (1 + e^x)`, monotonically decreasing from 1 at `x = -inf` to 0 at
/// `x = +inf`.
///
/// With `x = n ln(K g)` it is the Cross weight `1 / (1 + (K g)^n)`. `e^x` may overflow to
/// `+inf`, which gives exactly 0 (the true value is then below `1e-308`); no input other than
/// NaN gives NaN.
#[inline]
pub fn logistic_weight(x: Real) -> Real {
    1.0 / (1.0 + x.exp())
}

/// `ln(1 + e^y)` (the softplus function) without overflow: `y + ln(1 + e^-y)` for `y > 0`.
///
/// With `y = a ln(K g)` it is `ln(1 + (K g)^a)`, the logarithm of the Carreau-Yasuda base.
/// Exact limits: 0 at `y = -inf`, `+inf` at `y = +inf`.
#[inline]
pub fn softplus(y: Real) -> Real {
    if y > 0.0 {
        y + (-y).exp().ln_1p()
    } else {
        y.exp().ln_1p()
    }
}

/// `(1 - e^-x) / x` for `x >= 0`, with its limit 1 at `x = 0` and 0 at `x = +inf`.
///
/// The Papanastasiou factor: `(tau_y / g) (1 - e^(-m g)) = tau_y m relaxation(m g)`.
/// `expm1` keeps full relative accuracy for small `x`, where `1 - e^-x` would cancel.
#[inline]
pub fn relaxation(x: Real) -> Real {
    if x == 0.0 { 1.0 } else { -(-x).exp_m1() / x }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn logistic_weight_limits_and_symmetry() {
        assert_eq!(logistic_weight(Real::NEG_INFINITY), 1.0);
        assert_eq!(logistic_weight(Real::INFINITY), 0.0);
        assert_eq!(logistic_weight(0.0), 0.5);
        assert_eq!(logistic_weight(1e4), 0.0);
        for x in [-30.0, -3.0, -0.1, 0.1, 2.0, 40.0] {
            let sum = logistic_weight(x) + logistic_weight(-x);
            assert!((sum - 1.0).abs() < 4.0 * Real::EPSILON, "x = {x}");
        }
        // Deep in the tail the weight keeps its relative accuracy.
        let w = logistic_weight(700.0);
        assert!((w / (-700.0 as Real).exp() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn softplus_matches_the_direct_form_and_does_not_overflow() {
        for y in [-1.0, 0.0, 0.5, 3.0, 30.0] {
            let direct = (1.0 + (y as Real).exp()).ln();
            assert!((softplus(y) - direct).abs() <= 4.0 * Real::EPSILON * direct);
        }
        // Where 1 + e^y rounds to 1, softplus keeps e^y.
        let tail = (-40.0 as Real).exp();
        assert!((softplus(-40.0) / tail - 1.0).abs() < 1e-15);
        assert_eq!(softplus(1e6), 1e6);
        assert_eq!(softplus(Real::INFINITY), Real::INFINITY);
        assert_eq!(softplus(Real::NEG_INFINITY), 0.0);
    }

    #[test]
    fn relaxation_is_smooth_through_zero() {
        assert_eq!(relaxation(0.0), 1.0);
        assert_eq!(relaxation(Real::INFINITY), 0.0);
        // Series 1 - x/2 + x^2/6 - x^3/24 near 0.
        for x in [1e-300, 1e-12, 1e-6, 1e-3] {
            let series = 1.0 - x / 2.0 + x * x / 6.0 - x * x * x / 24.0;
            assert!((relaxation(x) - series).abs() < 1e-14, "x = {x}");
        }
        assert!((relaxation(2.0) - (1.0 - (-2.0 as Real).exp()) / 2.0).abs() < 1e-16);
    }
}
