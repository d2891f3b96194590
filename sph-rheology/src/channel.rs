//! Steady, fully developed flow of any viscosity model in a plane channel: the reference
//! solutions of the rheology validation cases (VALIDATION.md sections 3c and 3d).
//!
//! The channel has no-slip walls at `y = -b` and `y = +b` and is driven along `x` by a body
//! force per unit mass `F` (m/s^2; a pressure gradient `G` is `F = G / rho`). In steady flow
//! the momentum balance fixes the kinematic shear stress whatever the rheology,
//!
//! ```text
//! nu(g) g = |F| |y|,        g = |du/dy|
//! ```
//!
//! (Bird, Stewart & Lightfoot, *Transport Phenomena*, 2nd ed., 2002, section 2.3 and ch. 8), so
//! the shear rate at each `y` is the root of that equation ([`shear_rate_at_stress`]) and no
//! slip gives the velocity and the flow rate per unit depth
//!
//! ```text
//! u(y) = sign(F) int_{|y|}^{b} g(F s) ds,        Q = int_{-b}^{b} u dy = 2 sign(F) int_0^b s g(F s) ds
//! ```
//!
//! (the second form of `Q` by parts, as `u(b) = 0`). [`SteadyChannel`] evaluates them by
//! adaptive Gauss-Legendre quadrature; the closed forms of the Newtonian, power-law and
//! Bingham channels check it and serve the tests of other crates.
//!
//! All quantities are kinematic: viscosities in m^2/s, stresses and yield stresses in m^2/s^2
//! (stress over density), consistencies in m^2 s^(n-2).

use crate::{Real, RheologyError, ViscosityModel};

/// The shear rate `g >= 0` (1/s) at which `model` carries the kinematic shear stress
/// `|stress|` (m^2/s^2): the root of `nu(g) g = |stress|`.
///
/// `stress = 0` gives 0 exactly. The root lies between `|stress| / max` and `|stress| / min`
/// with the model's [`bounds`](ViscosityModel::bounds), since `min g <= nu(g) g <= max g`; the
/// stress curve `nu(g) g` is sampled from the lower end at geometric steps of `2^(1/8)` until
/// it first reaches `|stress|`, and the last step is bisected on the floating-point numbers
/// themselves (at most 64 halvings) down to two neighbouring values, of which the upper is
/// returned: the result is exact to one unit in the last place.
///
/// For the built-in models `nu(g) g` increases with `g`, and the root is unique, except for
/// the thinning Cross law with `|n| > 1` and a large ratio of its plateaus (the project's
/// `n = 10` fluid), the Carreau law with `n < 0` and tables that fall faster than `1/g`. There a stress can be
/// carried at several shear rates, and the result is the smallest of them (the branch a fluid
/// sheared from rest follows), provided the stress curve does not rise above `|stress|` and
/// fall back within one sampling step. A model whose stress never reaches `|stress|` (bounds
/// that do not hold, NaN values) gives `+inf`; a NaN stress gives NaN.
///
/// Cost: about 27 viscosity evaluations per decade between `|stress| / max` and the root, and
/// at most 64 for the bisection; loose bounds (a cap far above the viscosities met) make the
/// scan longer.
pub fn shear_rate_at_stress(model: &dyn ViscosityModel, stress: Real) -> Real {
    let target = stress.abs();
    if target == 0.0 || target.is_nan() {
        return target;
    }
    if target == Real::INFINITY {
        return Real::INFINITY;
    }
    let reaches = |g: Real| model.viscosity(g) * g >= target;
    let bounds = model.bounds();
    let lowest = (target / bounds.max).max(Real::MIN_POSITIVE);
    let highest = (target / bounds.min).min(Real::MAX);
    // 2^(1/8).
    let step: Real = 1.090_507_732_665_257_7;
    // Invariant: the stress at `below` is under the target (0 at rest).
    let mut below = 0.0;
    let mut g = lowest;
    while !reaches(g) {
        if g == Real::MAX {
            return Real::INFINITY;
        }
        below = g;
        g = if g < highest {
            (g * step).min(highest)
        } else {
            // Only for a model whose bounds do not hold.
            (g * 2.0).min(Real::MAX)
        };
    }
    bisect_ulps(below, g, reaches)
}

/// Bisects `[lo, hi]` (`0 <= lo < hi`, `!reaches(lo)`, `reaches(hi)`) on the bit patterns of
/// the floats, which are ordered like the values for non-negative numbers: at most 64 steps to
/// neighbouring floats. Returns the upper end.
fn bisect_ulps(mut lo: Real, mut hi: Real, reaches: impl Fn(Real) -> bool) -> Real {
    loop {
        let (a, b) = (lo.to_bits(), hi.to_bits());
        if b - a <= 1 {
            return hi;
        }
        let mid = Real::from_bits(a + (b - a) / 2);
        if reaches(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
}

/// Number of Gauss-Legendre points per panel.
const GAUSS_POINTS: usize = 8;

/// Relative tolerance of the quadratures, against the scale of the integral over the channel.
const RELATIVE_TOLERANCE: Real = 1e-13;

/// Deepest panel halving (panels of `2^-40` of the first ones).
const MAX_DEPTH: u32 = 40;

/// Panels of the first pass over the half channel.
const INITIAL_PANELS: usize = 16;

/// Steady flow of a viscosity model in the plane channel of the module documentation: walls
/// at `y = +-b`, body force `F` along `x`.
///
/// Quadrature: 8-point Gauss-Legendre panels (nodes by Newton's method on the Legendre
/// polynomial), each halved until the halves change its integral by less than `1e-13` of the
/// centre-line speed (pro rata to its length), at most 40 times. That handles the weak
/// singularity of `g(F s)` at the centre line (a power law with `n > 1`), the kinks where a
/// cap or floor takes over and the steep transition at the edge of a regularised plug. The
/// tests find the closed-form Newtonian and power-law velocities, flow rates and wall shear
/// rates to `1e-10` relative or better.
///
/// ```
/// use sph_rheology::{channel::{SteadyChannel, power_law_velocity}, PowerLaw};
///
/// let fluid = PowerLaw::new(0.5, 0.5, 1e-9, 1e9).unwrap(); // k in m^2 s^(n-2)
/// let channel = SteadyChannel::new(&fluid, 0.01, 100.0).unwrap(); // b = 1 cm, F = 100 m/s^2
/// let exact = power_law_velocity(0.004, 0.01, 100.0, 0.5, 0.5);
/// assert!((channel.velocity(0.004) / exact - 1.0).abs() < 1e-10);
/// assert_eq!(channel.velocity(0.01), 0.0);
/// ```
#[derive(Debug, Clone, Copy)]
pub struct SteadyChannel<'a> {
    model: &'a dyn ViscosityModel,
    half_width: Real,
    body_force: Real,
    /// Gauss-Legendre nodes and weights on `[-1, 1]`.
    rule: [(Real, Real); GAUSS_POINTS],
    /// Absolute tolerance of a velocity integral over the half channel, m/s.
    velocity_tolerance: Real,
}

impl<'a> SteadyChannel<'a> {
    /// The channel of half-width `half_width` (`b`, m, finite and `> 0`) driven by the body
    /// force `body_force` (`F`, m/s^2, finite; its sign is the direction of the flow), filled
    /// with `model`.
    pub fn new(
        model: &'a dyn ViscosityModel,
        half_width: Real,
        body_force: Real,
    ) -> Result<Self, RheologyError> {
        if !(half_width.is_finite() && half_width > 0.0) {
            return Err(RheologyError::InvalidChannel {
                field: "half_width",
                value: half_width,
                reason: "is not finite and positive",
            });
        }
        if !body_force.is_finite() {
            return Err(RheologyError::InvalidChannel {
                field: "body_force",
                value: body_force,
                reason: "is not finite",
            });
        }
        let mut channel = Self {
            model,
            half_width,
            body_force,
            rule: gauss_legendre(),
            velocity_tolerance: 0.0,
        };
        // Scale of the centre-line speed from a fixed composite rule, for the tolerance.
        let h = half_width / INITIAL_PANELS as Real;
        let scale: Real = (0..INITIAL_PANELS)
            .map(|i| {
                let a = i as Real * h;
                channel.panel(&|s| channel.shear_rate(s), a, a + h).abs()
            })
            .sum();
        channel.velocity_tolerance = RELATIVE_TOLERANCE * scale;
        Ok(channel)
    }

    /// The half-width `b`, m.
    pub fn half_width(&self) -> Real {
        self.half_width
    }

    /// The body force `F`, m/s^2.
    pub fn body_force(&self) -> Real {
        self.body_force
    }

    /// The kinematic shear-stress magnitude `|F| |y|` at `y` (m from the centre line),
    /// m^2/s^2.
    pub fn shear_stress(&self, y: Real) -> Real {
        self.body_force.abs() * y.abs()
    }

    /// The shear-rate magnitude `|du/dy|` at `y`, 1/s: 0 on the centre line, largest at the
    /// walls.
    pub fn shear_rate(&self, y: Real) -> Real {
        shear_rate_at_stress(self.model, self.shear_stress(y))
    }

    /// The shear rate at the walls, `g(F b)`, 1/s.
    pub fn wall_shear_rate(&self) -> Real {
        self.shear_rate(self.half_width)
    }

    /// The velocity along `x` at `y` (m from the centre line), m/s; 0 at and beyond the walls,
    /// NaN for a NaN `y`.
    pub fn velocity(&self, y: Real) -> Real {
        let ya = y.abs();
        if ya.is_nan() {
            return Real::NAN;
        }
        if ya >= self.half_width {
            return 0.0;
        }
        let u = self.integrate(
            &|s| self.shear_rate(s),
            ya,
            self.half_width,
            self.velocity_tolerance,
        );
        u * self.direction()
    }

    /// The centre-line (largest) speed, m/s, signed like `F`.
    pub fn max_velocity(&self) -> Real {
        self.velocity(0.0)
    }

    /// The velocity at each of `ys`, m/s: the same values as [`velocity`](Self::velocity),
    /// integrated once from the wall inwards through the sorted distances instead of once per
    /// point.
    pub fn profile(&self, ys: &[Real]) -> Vec<Real> {
        let mut order: Vec<usize> = (0..ys.len()).collect();
        let distance = |i: usize| ys[i].abs().min(self.half_width);
        order.sort_by(|&i, &j| distance(j).total_cmp(&distance(i)));
        let mut out = vec![0.0; ys.len()];
        let (mut from, mut u) = (self.half_width, 0.0);
        for i in order {
            let to = distance(i);
            if to.is_nan() {
                out[i] = Real::NAN;
                continue;
            }
            u += self.integrate(&|s| self.shear_rate(s), to, from, self.velocity_tolerance);
            from = to;
            out[i] = u * self.direction();
        }
        out
    }

    /// The flow rate per unit depth, `int_{-b}^{b} u dy`, m^2/s, signed like `F`.
    pub fn flow_rate(&self) -> Real {
        let q = self.integrate(
            &|s| s * self.shear_rate(s),
            0.0,
            self.half_width,
            self.velocity_tolerance * self.half_width,
        );
        2.0 * q * self.direction()
    }

    fn direction(&self) -> Real {
        if self.body_force < 0.0 { -1.0 } else { 1.0 }
    }

    /// Gauss-Legendre on one panel.
    fn panel(&self, f: &dyn Fn(Real) -> Real, a: Real, b: Real) -> Real {
        let (c, h) = (0.5 * (a + b), 0.5 * (b - a));
        h * self
            .rule
            .iter()
            .map(|&(x, w)| w * f(c + h * x))
            .sum::<Real>()
    }

    /// `int_a^b f` (`a <= b`) to the absolute tolerance `tol` for the whole half channel,
    /// shared out pro rata to the panels' lengths.
    fn integrate(&self, f: &dyn Fn(Real) -> Real, a: Real, b: Real, tol: Real) -> Real {
        if a >= b {
            return 0.0;
        }
        // The first panels are those of the whole half channel that the interval overlaps, so
        // that short intervals start with one panel.
        let panels = ((b - a) / self.half_width * INITIAL_PANELS as Real).ceil();
        let panels = (panels as usize).clamp(1, INITIAL_PANELS);
        let h = (b - a) / panels as Real;
        let panel_tol = tol * h / self.half_width;
        (0..panels)
            .map(|i| {
                let lo = a + i as Real * h;
                let hi = if i + 1 == panels { b } else { lo + h };
                self.refine(f, lo, hi, self.panel(f, lo, hi), panel_tol, 0)
            })
            .sum()
    }

    fn refine(
        &self,
        f: &dyn Fn(Real) -> Real,
        a: Real,
        b: Real,
        whole: Real,
        tol: Real,
        depth: u32,
    ) -> Real {
        let m = 0.5 * (a + b);
        let (left, right) = (self.panel(f, a, m), self.panel(f, m, b));
        let halves = left + right;
        let roundoff = 32.0 * Real::EPSILON * (left.abs() + right.abs());
        if (halves - whole).abs() <= tol.max(roundoff) || depth >= MAX_DEPTH || !(a < m && m < b) {
            return halves;
        }
        self.refine(f, a, m, left, 0.5 * tol, depth + 1)
            + self.refine(f, m, b, right, 0.5 * tol, depth + 1)
    }
}

/// Gauss-Legendre nodes and weights on `[-1, 1]`: the roots of `P_8` by Newton's method from
/// the usual cosine guesses, and `w = 2 / ((1 - x^2) P_8'(x)^2)`.
fn gauss_legendre() -> [(Real, Real); GAUSS_POINTS] {
    let n = GAUSS_POINTS;
    let mut rule = [(0.0, 0.0); GAUSS_POINTS];
    for (i, node) in rule.iter_mut().enumerate() {
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos() as Real;
        for _ in 0..100 {
            let (p, dp) = legendre(n, x);
            let dx = p / dp;
            x -= dx;
            if dx.abs() <= 2.0 * Real::EPSILON {
                break;
            }
        }
        let (_, dp) = legendre(n, x);
        *node = (x, 2.0 / ((1.0 - x * x) * dp * dp));
    }
    rule
}

/// `P_n(x)` and `P_n'(x)` by the three-term recurrence (`|x| < 1`).
fn legendre(n: usize, x: Real) -> (Real, Real) {
    let (mut p0, mut p1) = (1.0 as Real, x);
    for k in 2..=n {
        let k = k as Real;
        let p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
    }
    (p1, n as Real * (x * p1 - p0) / (x * x - 1.0))
}

/// Newtonian Poiseuille flow in the channel: `u(y) = F (b^2 - y^2) / (2 nu)`, m/s (0 beyond the
/// walls), for the half-width `half_width` (m), the body force `body_force` (m/s^2) and the
/// kinematic viscosity `viscosity` (m^2/s).
pub fn poiseuille_velocity(y: Real, half_width: Real, body_force: Real, viscosity: Real) -> Real {
    let ya = y.abs().min(half_width);
    body_force * (half_width * half_width - ya * ya) / (2.0 * viscosity)
}

/// Power-law channel flow, `nu = k g^(n-1)` without bounds (Bird, Stewart & Lightfoot 2002,
/// example 8.3-1, in kinematic form):
///
/// ```text
/// u(y) = n/(n+1) (F/k)^(1/n) (b^((n+1)/n) - |y|^((n+1)/n))
/// ```
///
/// m/s (0 beyond the walls), for the kinematic consistency `consistency` (`k`, m^2 s^(n-2)) and
/// the flow index `n > 0`; a negative `F` reverses the flow.
pub fn power_law_velocity(
    y: Real,
    half_width: Real,
    body_force: Real,
    consistency: Real,
    n: Real,
) -> Real {
    let e = (n + 1.0) / n;
    let ya = y.abs().min(half_width);
    body_force.signum() * n / (n + 1.0)
        * (body_force.abs() / consistency).powf(1.0 / n)
        * (half_width.powf(e) - ya.powf(e))
}

/// Flow rate per unit depth of the power-law channel of [`power_law_velocity`]:
/// `Q = 2n/(2n+1) (F/k)^(1/n) b^((2n+1)/n)`, m^2/s.
pub fn power_law_flow_rate(half_width: Real, body_force: Real, consistency: Real, n: Real) -> Real {
    body_force.signum() * 2.0 * n / (2.0 * n + 1.0)
        * (body_force.abs() / consistency).powf(1.0 / n)
        * half_width.powf((2.0 * n + 1.0) / n)
}

/// Wall shear rate of the power-law channel of [`power_law_velocity`]: the wall stress
/// `|F| b` through the inverse law, `(|F| b / k)^(1/n)`, 1/s.
pub fn power_law_wall_shear_rate(
    half_width: Real,
    body_force: Real,
    consistency: Real,
    n: Real,
) -> Real {
    (body_force.abs() * half_width / consistency).powf(1.0 / n)
}

/// Half-width of the unsheared plug of a Bingham plastic in the channel, `y0 = tau_y / |F|`,
/// m, for the kinematic yield stress `yield_stress` (m^2/s^2): the stress `|F| |y|` stays below
/// the yield stress for `|y| < y0`. When `y0 >= b` the fluid does not flow.
pub fn bingham_plug_half_width(yield_stress: Real, body_force: Real) -> Real {
    yield_stress / body_force.abs()
}

/// Velocity of an ideal Bingham plastic (`nu g = tau_y + nu_p g` beyond the yield stress) in the
/// channel, m/s:
///
/// ```text
/// u(y) = F / (2 nu_p) ((b - y0)^2 - (|y| - y0)^2)     for y0 <= |y| <= b
/// u(y) = F / (2 nu_p) (b - y0)^2                      in the plug |y| < y0
/// ```
///
/// with `y0` from [`bingham_plug_half_width`] (0 everywhere when `y0 >= b`). Derivation:
/// beyond the plug `g = (|F| s - tau_y) / nu_p = |F| (s - y0) / nu_p`, integrated from the
/// wall; the plug moves with the speed at its edge.
pub fn bingham_velocity(
    y: Real,
    half_width: Real,
    body_force: Real,
    yield_stress: Real,
    plastic_viscosity: Real,
) -> Real {
    let y0 = bingham_plug_half_width(yield_stress, body_force);
    if y0 >= half_width {
        return 0.0;
    }
    let ya = y.abs().clamp(y0, half_width);
    let (outer, inner) = (half_width - y0, ya - y0);
    body_force / (2.0 * plastic_viscosity) * (outer * outer - inner * inner)
}

/// Flow rate per unit depth of the Bingham channel of [`bingham_velocity`],
/// `Q = F (b - y0)^2 (2b + y0) / (3 nu_p)`, m^2/s: the plug's `2 y0 u(y0)` plus the two sheared
/// layers' `2 F (b - y0)^3 / (3 nu_p)`.
pub fn bingham_flow_rate(
    half_width: Real,
    body_force: Real,
    yield_stress: Real,
    plastic_viscosity: Real,
) -> Real {
    let y0 = bingham_plug_half_width(yield_stress, body_force);
    if y0 >= half_width {
        return 0.0;
    }
    let outer = half_width - y0;
    body_force * outer * outer * (2.0 * half_width + y0) / (3.0 * plastic_viscosity)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{CrossModel, Newtonian};

    #[test]
    fn gauss_legendre_integrates_polynomials_exactly() {
        let rule = gauss_legendre();
        for k in 0..(2 * GAUSS_POINTS) {
            let sum: Real = rule.iter().map(|&(x, w)| w * x.powi(k as i32)).sum();
            let exact = if k % 2 == 0 {
                2.0 / (k as Real + 1.0)
            } else {
                0.0
            };
            assert!((sum - exact).abs() < 1e-15, "x^{k}: {sum} vs {exact}");
        }
        assert!(rule.iter().all(|&(x, w)| x.abs() < 1.0 && w > 0.0));
    }

    #[test]
    fn shear_rate_of_a_newtonian_fluid_is_stress_over_viscosity() {
        let water = Newtonian::new(1e-6).unwrap();
        assert_eq!(shear_rate_at_stress(&water, 0.0), 0.0);
        for stress in [1e-300, 1e-9, 2e-6, 1.0, 1e30] {
            let g = shear_rate_at_stress(&water, stress);
            assert!(
                (g * 1e-6 / stress - 1.0).abs() < 4.0 * Real::EPSILON,
                "{stress}"
            );
            assert_eq!(shear_rate_at_stress(&water, -stress), g);
        }
        assert!(shear_rate_at_stress(&water, Real::NAN).is_nan());
    }

    #[test]
    fn non_monotone_stress_takes_the_lowest_branch() {
        // Cross n = 10: nu g falls between K g ~ 0.85 and ~ 1.3 (x = K g).
        let cross = CrossModel::new(25.0, 10.0, 5.0, 10.0).unwrap();
        let stress = |g: Real| cross.viscosity(g) * g;
        let peak = stress(0.8 / 5.0);
        assert!(stress(1.0 / 5.0) < peak, "the stress curve is not monotone");
        let target = 0.99 * peak;
        let g = shear_rate_at_stress(&cross, target);
        assert!(g < 0.8 / 5.0);
        assert!((stress(g) / target - 1.0).abs() < 1e-14);
    }

    #[test]
    fn invalid_channels_are_errors() {
        let water = Newtonian::new(1e-6).unwrap();
        let e = SteadyChannel::new(&water, 0.0, 1.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "channel: `half_width`: 0 is not finite and positive"
        );
        assert!(SteadyChannel::new(&water, 1.0, Real::NAN).is_err());
    }

    #[test]
    fn bingham_closed_forms_are_consistent() {
        let (b, f, tau, nu) = (1.0, 2.0, 0.6, 0.5);
        let y0 = bingham_plug_half_width(tau, f);
        assert_eq!(y0, 0.3);
        assert_eq!(bingham_velocity(b, b, f, tau, nu), 0.0);
        assert_eq!(
            bingham_velocity(0.0, b, f, tau, nu),
            bingham_velocity(y0, b, f, tau, nu)
        );
        // No yield stress: Poiseuille.
        for y in [0.0, 0.3, 0.9] {
            let p = poiseuille_velocity(y, b, f, nu);
            assert!((bingham_velocity(y, b, f, 0.0, nu) - p).abs() < 1e-15);
        }
        // Flow rate: Simpson on the (piecewise quadratic) profile.
        let n = 3000;
        let h = 2.0 * b / n as Real;
        let q: Real = (0..=n)
            .map(|i| {
                let w = if i == 0 || i == n {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                w * bingham_velocity(-b + i as Real * h, b, f, tau, nu)
            })
            .sum::<Real>()
            * h
            / 3.0;
        assert!((q / bingham_flow_rate(b, f, tau, nu) - 1.0).abs() < 1e-9);
        assert_eq!(bingham_velocity(0.0, b, 0.5, tau, nu), 0.0);
    }
}
