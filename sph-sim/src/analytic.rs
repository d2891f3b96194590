//! Reference solutions for the validation cases (`docs/VALIDATION.md`).
//!
//! Everything here is a closed-form or semi-analytic solution of the continuum equations,
//! written as plain functions of [`Real`] so that a test can evaluate the reference at each
//! particle position and time. Nothing in this module depends on SPH: the functions solve
//! the Navier-Stokes or heat equation exactly (or to a stated quadrature accuracy), and their
//! unit tests check them against properties of those equations (boundary conditions, the
//! PDE residual by finite differences, conservation, limits), not against SPH output.
//!
//! All quantities are in SI units: lengths in m, times in s, speeds in m/s, kinematic
//! viscosity and diffusivity in m^2/s, dynamic viscosity in Pa s, densities in kg/m^3,
//! body forces per unit mass in m/s^2, pressure gradients in Pa/m, temperatures in K.
//!
//! | case | functions |
//! |---|---|
//! | Poiseuille start-up, walls at `y = 0, L` | [`poiseuille_velocity`], [`poiseuille_steady`], [`poiseuille_max_speed`] |
//! | Couette start-up, walls at `y = 0, L` | [`couette_velocity`], [`couette_steady`] |
//! | Taylor-Green vortex | [`taylor_green_velocity`], [`taylor_green_pressure`], [`taylor_green_decay_rate`], [`taylor_green_max_speed`], [`taylor_green_mean_kinetic_energy`] |
//! | power-law channel, walls at `y = +-b` | [`power_law_velocity`], [`power_law_flow_rate`], [`power_law_wall_shear_rate`] |
//! | any generalized-Newtonian channel | [`GeneralizedNewtonianChannel`], [`shear_rate_for_stress`] |
//! | heat | [`heat_sine_mode`], [`heat_sine_decay_rate`], [`heat_gaussian`], [`heat_gaussian_content`], [`thermal_effusivity`], [`contact_temperature`] |
//!
//! Two channel conventions appear, as in the literature: the Newtonian start-up flows put the
//! walls at `y = 0` and `y = L` (Morris, Fox & Zhu 1997), the non-Newtonian steady flows at
//! `y = -b` and `y = +b` (Bird, Stewart & Lightfoot). For a channel sampled on `[0, L]`, pass
//! `y - L/2` and `b = L/2` to the latter. The Newtonian functions take the body force per
//! unit mass `F` and the kinematic viscosity `nu`; the non-Newtonian ones take the driving
//! pressure gradient `G = rho F` (Pa/m) and dynamic viscosities (Pa s), because the rheology
//! is a law for the stress.

use sph_kernels::math::{Real, consts::PI};

// ---------------------------------------------------------------------------------------------
// Newtonian start-up flows
// ---------------------------------------------------------------------------------------------

/// Below this dimensionless time `nu t / L^2`, the start-up flows are summed as images
/// (error functions); at and above it, as Fourier modes. Both series need fewer than ten terms
/// on their side of the switch, and they agree to round-off across it (tested).
const IMAGE_SWITCH: Real = 0.03;

/// Steady plane Poiseuille flow: the parabola `u(y) = F / (2 nu) y (L - y)`.
///
/// Fully developed laminar flow between two fixed parallel walls at `y = 0` and `y = L`,
/// driven by a uniform body force `F` per unit mass along `x` (equivalently a pressure
/// gradient `-dp/dx = rho F`). The viscous stress balances the body force,
/// `nu u'' = -F`, with no slip `u(0) = u(L) = 0`.
///
/// * `y`: distance from the lower wall, m, `0 <= y <= L`
/// * `l`: channel width `L`, m
/// * `f`: body force per unit mass `F`, m/s^2
/// * `nu`: kinematic viscosity, m^2/s
///
/// Returns the velocity along `x`, m/s. Reference: Morris, Fox & Zhu (1997), "Modeling low
/// Reynolds number incompressible flows using SPH", J. Comput. Phys. 136, 214-226.
pub fn poiseuille_steady(y: Real, l: Real, f: Real, nu: Real) -> Real {
    f / (2.0 * nu) * y * (l - y)
}

/// Peak (centre-line) speed of steady plane Poiseuille flow, `F L^2 / (8 nu)`, m/s.
///
/// Parameters as in [`poiseuille_steady`]; this is its value at `y = L/2`. For the
/// Morris, Fox & Zhu (1997) case (`L = 1e-3 m`, `F = 2e-4 m/s^2`, `nu = 1e-6 m^2/s`) it is
/// `2.5e-5 m/s`.
pub fn poiseuille_max_speed(l: Real, f: Real, nu: Real) -> Real {
    f * l * l / (8.0 * nu)
}

/// Plane Poiseuille start-up flow: fluid at rest between fixed walls at `y = 0` and `y = L`,
/// a uniform body force `F` per unit mass along `x` switched on at `t = 0`.
///
/// The velocity `u(y, t)` along `x` solves the diffusion equation with a source,
/// `u_t = nu u_yy + F`, with `u(0, t) = u(L, t) = 0` and `u(y, 0) = 0`. Separating the steady
/// parabola from a decaying remainder and expanding the remainder in sine modes gives the
/// solution of Morris, Fox & Zhu (1997, J. Comput. Phys. 136, 214-226):
///
/// ```text
/// u(y, t) = F/(2 nu) y (L - y)
///         - sum_{n>=0} 4 F L^2 / (nu pi^3 (2n+1)^3) sin((2n+1) pi y / L) exp(-(2n+1)^2 pi^2 nu t / L^2)
/// ```
///
/// Only the odd modes appear because the parabola is symmetric about the centre line; mode
/// `k = 2n+1` decays at the rate `k^2 pi^2 nu / L^2`.
///
/// Evaluation. For `nu t / L^2 >= 0.03` the Fourier series is summed until a term's bound
/// `exp(-k^2 pi^2 nu t / L^2) / k^3` drops below `1e-17` of the leading amplitude (fewer
/// than ten terms). At earlier times the Fourier series needs many terms (at `t = 0` its
/// terms fall only as `1/k^3`), so the same solution is summed in its equivalent image
/// form instead (Duhamel's theorem applied to the walls of the slab, Carslaw & Jaeger,
/// *Conduction of Heat in Solids*, 2nd ed., 1959):
///
/// ```text
/// u(y, t) = F t [1 - 4 sum_{m>=0} (-1)^m (i2erfc((m L + y) / (2 sqrt(nu t)))
///                                         + i2erfc(((m+1) L - y) / (2 sqrt(nu t))))]
/// ```
///
/// with `i2erfc(x) = ((1 + 2 x^2) erfc(x) - 2 x exp(-x^2) / sqrt(pi)) / 4`; it converges
/// within a few terms for small times and shows the physics of start-up directly: the core
/// accelerates freely (`u = F t`) and viscous layers of thickness `~ sqrt(nu t)` grow from
/// the walls. The two forms agree to about `3e-15` of the peak speed on both sides of the
/// switch (tested for `0.005 <= nu t / L^2 <= 0.1`); the absolute error is of that order,
/// `~1e-15 F L^2 / nu`, at all times.
///
/// * `y`: distance from the lower wall, m, `0 <= y <= L`
/// * `t`: time since the force was switched on, s; `t <= 0` gives the initial rest state, 0
/// * `l`: channel width `L`, m
/// * `f`: body force per unit mass `F`, m/s^2
/// * `nu`: kinematic viscosity, m^2/s
///
/// Returns the velocity along `x`, m/s.
///
/// ```
/// use sph_sim::analytic::{poiseuille_max_speed, poiseuille_steady, poiseuille_velocity};
///
/// // Morris, Fox & Zhu (1997): L = 1 mm, F = 2e-4 m/s^2, nu = 1e-6 m^2/s.
/// let (l, f, nu) = (1e-3, 2e-4, 1e-6);
/// let u_max = poiseuille_max_speed(l, f, nu);
/// assert!((u_max - 2.5e-5).abs() < 1e-18);
///
/// // At rest when the force is switched on, no slip at the walls at all times.
/// assert_eq!(poiseuille_velocity(0.5 * l, 0.0, l, f, nu), 0.0);
/// assert!(poiseuille_velocity(0.0, 0.1, l, f, nu).abs() < 1e-20);
///
/// // Early on the core accelerates freely: u = F t.
/// let t = 1e-4 * l * l / nu;
/// assert!((poiseuille_velocity(0.5 * l, t, l, f, nu) / (f * t) - 1.0).abs() < 1e-12);
///
/// // Long after, the profile is the steady parabola.
/// let late = 10.0 * l * l / nu;
/// let y = 0.3 * l;
/// let u = poiseuille_velocity(y, late, l, f, nu);
/// assert!((u / poiseuille_steady(y, l, f, nu) - 1.0).abs() < 1e-12);
/// ```
pub fn poiseuille_velocity(y: Real, t: Real, l: Real, f: Real, nu: Real) -> Real {
    if t <= 0.0 {
        return 0.0;
    }
    if nu * t / (l * l) < IMAGE_SWITCH {
        poiseuille_images(y, t, l, f, nu)
    } else {
        poiseuille_fourier(y, t, l, f, nu)
    }
}

/// Fourier form of [`poiseuille_velocity`], for `t > 0`.
fn poiseuille_fourier(y: Real, t: Real, l: Real, f: Real, nu: Real) -> Real {
    let amplitude = 4.0 * f * l * l / (nu * PI * PI * PI);
    let s = PI * PI * nu * t / (l * l);
    let mut sum = 0.0;
    for n in 0..MAX_SERIES_TERMS {
        let k = (2 * n + 1) as Real;
        let decay = (-k * k * s).exp() / (k * k * k);
        sum += decay * (k * PI * y / l).sin();
        if decay < 1e-17 {
            break;
        }
    }
    poiseuille_steady(y, l, f, nu) - amplitude * sum
}

/// Image (error-function) form of [`poiseuille_velocity`], for `t > 0`.
fn poiseuille_images(y: Real, t: Real, l: Real, f: Real, nu: Real) -> Real {
    let scale = 2.0 * (nu * t).sqrt();
    let mut sum = 0.0;
    for m in 0..MAX_SERIES_TERMS {
        let mr = m as Real;
        let a = (mr * l + y) / scale;
        let b = ((mr + 1.0) * l - y) / scale;
        let pair = i2erfc(a) + i2erfc(b);
        sum += if m % 2 == 0 { pair } else { -pair };
        // Every later argument is at least (m + 1) L / scale; i2erfc(10) ~ 1e-47.
        if (mr + 1.0) * l / scale > 10.0 {
            break;
        }
    }
    f * t * (1.0 - 4.0 * sum)
}

/// Steady plane Couette flow: the linear profile `u(y) = v0 y / L`, m/s.
///
/// Wall at `y = 0` at rest, wall at `y = L` sliding at `v0` along `x`, no body force, no
/// slip. `y` and `l` in m, `v0` in m/s. It is the `t -> infinity` limit of
/// [`couette_velocity`].
pub fn couette_steady(y: Real, l: Real, v0: Real) -> Real {
    v0 * y / l
}

/// Plane Couette start-up flow: fluid at rest between walls at `y = 0` and `y = L`; at
/// `t = 0` the upper wall starts to slide at `v0` along `x` while the lower one stays at rest.
///
/// The velocity solves `u_t = nu u_yy` with `u(0, t) = 0`, `u(L, t) = v0` and `u(y, 0) = 0`;
/// the solution (Morris, Fox & Zhu 1997, J. Comput. Phys. 136, 214-226) is the linear steady
/// profile plus decaying sine modes,
///
/// ```text
/// u(y, t) = v0 y / L + sum_{n>=1} 2 v0 / (n pi) (-1)^n sin(n pi y / L) exp(-nu n^2 pi^2 t / L^2)
/// ```
///
/// At `t = 0` the series is the sine series of `-v0 y / L`, whose terms fall only as `1/n`:
/// it converges slowly and non-uniformly, with a Gibbs overshoot at the moving wall where the
/// initial data jump from 0 to `v0`. Summing it at small `t` would need `~ L / sqrt(nu t)`
/// terms and loses accuracy near `y = L`. This function therefore
///
/// * returns the initial state exactly for `t <= 0`: 0 in the fluid, `v0` at `y >= L`;
/// * sums the Fourier series for `nu t / L^2 >= 0.03`, until a term's bound
///   `exp(-n^2 pi^2 nu t / L^2) / n` is below `1e-17` (fewer than ten terms);
/// * for earlier times sums the equivalent method-of-images solution (Carslaw & Jaeger,
///   *Conduction of Heat in Solids*, 2nd ed., 1959): a sum of Stokes first-problem layers
///   reflected between the walls,
///   `u = v0 sum_{m>=0} [erfc(((2m+1) L - y) / (2 sqrt(nu t))) - erfc(((2m+1) L + y) / (2 sqrt(nu t)))]`,
///   which converges within a few terms at small times.
///
/// The result is accurate to about `1e-15 v0` (absolute) for every `t > 0`; the two forms
/// agree to better than `1e-15 v0` on both sides of the switch (tested for
/// `0.005 <= nu t / L^2 <= 0.1`).
///
/// * `y`: distance from the resting wall, m, `0 <= y <= L`
/// * `t`: time since the wall started, s
/// * `l`: channel width `L`, m
/// * `v0`: speed of the moving wall, m/s
/// * `nu`: kinematic viscosity, m^2/s
///
/// Returns the velocity along `x`, m/s.
pub fn couette_velocity(y: Real, t: Real, l: Real, v0: Real, nu: Real) -> Real {
    if t <= 0.0 {
        return if y >= l { v0 } else { 0.0 };
    }
    if nu * t / (l * l) < IMAGE_SWITCH {
        couette_images(y, t, l, v0, nu)
    } else {
        couette_fourier(y, t, l, v0, nu)
    }
}

/// Fourier form of [`couette_velocity`], for `t > 0`.
fn couette_fourier(y: Real, t: Real, l: Real, v0: Real, nu: Real) -> Real {
    let s = PI * PI * nu * t / (l * l);
    let mut sum = 0.0;
    for n in 1..=MAX_SERIES_TERMS {
        let nr = n as Real;
        let decay = (-nr * nr * s).exp() / nr;
        let sign = if n % 2 == 0 { 1.0 } else { -1.0 };
        sum += sign * decay * (nr * PI * y / l).sin();
        if decay < 1e-17 {
            break;
        }
    }
    couette_steady(y, l, v0) + 2.0 * v0 / PI * sum
}

/// Image (error-function) form of [`couette_velocity`], for `t > 0`.
fn couette_images(y: Real, t: Real, l: Real, v0: Real, nu: Real) -> Real {
    let scale = 2.0 * (nu * t).sqrt();
    let mut sum = 0.0;
    for m in 0..MAX_SERIES_TERMS {
        let odd = (2 * m + 1) as Real * l;
        sum += erfc((odd - y) / scale) - erfc((odd + y) / scale);
        // Every later argument is at least (2m + 2) L / scale; erfc(10) ~ 2e-45.
        if (odd + l) / scale > 10.0 {
            break;
        }
    }
    v0 * sum
}

/// A cap on the terms of every series here; never reached for `t > 0` with the image/Fourier
/// switch at `nu t / L^2 = 0.03` (both sides need fewer than ten terms).
const MAX_SERIES_TERMS: usize = 10_000;

// ---------------------------------------------------------------------------------------------
// Taylor-Green vortex
// ---------------------------------------------------------------------------------------------

/// Decay rate of the 2D Taylor-Green vortex, `8 pi^2 nu / L^2`, 1/s: every velocity
/// component, hence `max |v|`, decays as `exp(-rate t)`.
///
/// In the notation of VALIDATION.md the velocity carries the factor `e^{b t}` with
/// `b = -8 pi^2 nu / L^2 = -rate`. The vortex is an exact eigenfunction of the Laplacian,
/// `lap v = -2 (2 pi / L)^2 v`, so viscosity damps it at `nu` times that eigenvalue; the
/// kinetic energy decays at twice the rate. `l` is the side of the periodic cell (m), `nu`
/// the kinematic viscosity (m^2/s). Reference: Taylor & Green (1937), Proc. R. Soc. Lond. A
/// 158, 499-521.
pub fn taylor_green_decay_rate(l: Real, nu: Real) -> Real {
    8.0 * PI * PI * nu / (l * l)
}

/// Velocity of the 2D Taylor-Green vortex on a periodic square cell of side `L`, m/s.
///
/// ```text
/// u = -U e^{b t} cos(2 pi x / L) sin(2 pi y / L)
/// v =  U e^{b t} sin(2 pi x / L) cos(2 pi y / L)
/// w =  0,            b = -8 pi^2 nu / L^2
/// ```
///
/// An exact solution of the incompressible Navier-Stokes equations (Taylor & Green 1937,
/// Proc. R. Soc. Lond. A 158, 499-521) in the x-y plane, uniform in z (so it holds in a
/// periodic slab of any thickness). It is divergence-free, `L`-periodic in x and y, and
/// consists of four counter-rotating vortices per cell with their centres at multiples of
/// `L/2`; the nonlinear term is a pure gradient and is balanced by the pressure
/// ([`taylor_green_pressure`]), so the flow keeps its shape and decays by viscosity alone.
///
/// * `x`, `y`: position, m (any values; the field is periodic)
/// * `t`: time, s
/// * `l`: side `L` of the periodic cell, m
/// * `u0`: initial velocity amplitude `U`, m/s (the initial `max |v|`)
/// * `nu`: kinematic viscosity, m^2/s
///
/// Returns `[u, v, w]`, m/s.
pub fn taylor_green_velocity(x: Real, y: Real, t: Real, l: Real, u0: Real, nu: Real) -> [Real; 3] {
    let k = 2.0 * PI / l;
    let a = u0 * (-taylor_green_decay_rate(l, nu) * t).exp();
    let (sx, cx) = (k * x).sin_cos();
    let (sy, cy) = (k * y).sin_cos();
    [-a * cx * sy, a * sx * cy, 0.0]
}

/// Pressure of the 2D Taylor-Green vortex, Pa, relative to its spatial mean:
///
/// ```text
/// p = -rho U^2 e^{2 b t} / 4 (cos(4 pi x / L) + cos(4 pi y / L))
/// ```
///
/// Derivation (from the momentum equation, with `k = 2 pi / L` and `E = e^{b t}`): for the
/// velocity of [`taylor_green_velocity`], `u_t = nu lap u` holds exactly, so the pressure must
/// balance the convective term alone, `grad p / rho = -(v . grad) v`. Here
/// `u u_x + v u_y = -U^2 E^2 k sin(k x) cos(k x) = -(U^2 E^2 k / 2) sin(2 k x)` and
/// likewise `u v_x + v v_y = -(U^2 E^2 k / 2) sin(2 k y)`, hence
/// `p_x = rho U^2 E^2 (k/2) sin(2 k x)` and `p = -rho U^2 E^2 / 4 cos(2 k x) + f(y)`, and the
/// same in y. The sign is negative: the pressure has its minimum `-rho U^2 E^2 / 2` at the
/// vortex centres (e.g. the origin, where the flow rotates rigidly) and its maximum
/// `+rho U^2 E^2 / 2` at the stagnation points `(L/4, L/4)` (this is checked by the
/// momentum-equation residual in the tests). The pressure decays at twice the rate of the
/// velocity. An additive constant is free in incompressible flow; this one has zero mean.
///
/// Parameters as in [`taylor_green_velocity`], plus the density `rho`, kg/m^3. Reference:
/// Taylor & Green (1937), Proc. R. Soc. Lond. A 158, 499-521.
pub fn taylor_green_pressure(
    x: Real,
    y: Real,
    t: Real,
    l: Real,
    u0: Real,
    nu: Real,
    rho: Real,
) -> Real {
    let k2 = 4.0 * PI / l;
    let a2 = u0 * u0 * (-2.0 * taylor_green_decay_rate(l, nu) * t).exp();
    -0.25 * rho * a2 * ((k2 * x).cos() + (k2 * y).cos())
}

/// Largest speed of the 2D Taylor-Green vortex at time `t`, `U exp(-8 pi^2 nu t / L^2)`,
/// m/s (reached where `|u|` or `|v|` is largest, e.g. on the cell edges between vortices).
///
/// Parameters as in [`taylor_green_velocity`]. The measured decay of `max |v|` is compared
/// with [`taylor_green_decay_rate`].
pub fn taylor_green_max_speed(t: Real, l: Real, u0: Real, nu: Real) -> Real {
    u0 * (-taylor_green_decay_rate(l, nu) * t).exp()
}

/// Mean kinetic energy per unit volume of the 2D Taylor-Green vortex,
/// `rho U^2 exp(-16 pi^2 nu t / L^2) / 4`, J/m^3.
///
/// The mean of `cos^2 sin^2` over the cell is `1/4`, for each of the two components, so
/// `<|v|^2> / 2 = U^2 E^2 / 4`. Parameters as in [`taylor_green_pressure`].
pub fn taylor_green_mean_kinetic_energy(t: Real, l: Real, u0: Real, nu: Real, rho: Real) -> Real {
    let a = taylor_green_max_speed(t, l, u0, nu);
    0.25 * rho * a * a
}

// ---------------------------------------------------------------------------------------------
// Non-Newtonian steady channel flow
// ---------------------------------------------------------------------------------------------

/// `sign(a) |a|^p`, so that the channel solutions keep the direction of the driving force.
fn signed_pow(a: Real, p: Real) -> Real {
    if a < 0.0 { -(-a).powf(p) } else { a.powf(p) }
}

/// Steady velocity of a power-law fluid in a plane channel with walls at `y = -b` and
/// `y = +b`, m/s.
///
/// The fluid obeys `tau = K |gamma_dot|^(n-1) gamma_dot` (shear-thinning for `n < 1`,
/// Newtonian with viscosity `K` for `n = 1`, shear-thickening for `n > 1`). The flow is
/// driven by a uniform pressure gradient or body force `G = -dp/dx = rho F` along `x`. The
/// momentum balance of fully developed flow fixes the shear stress whatever the rheology,
/// `tau(y) = -G y`; inverting the power law and integrating with no slip at the walls gives
///
/// ```text
/// u(y) = n / (n+1) (G / K)^(1/n) (b^((n+1)/n) - |y|^((n+1)/n))
/// ```
///
/// (Bird, Stewart & Lightfoot, *Transport Phenomena*, 2nd ed., 2002; Bird, Armstrong &
/// Hassager, *Dynamics of Polymeric Liquids*, vol. 1, 1987). For `n = 1` it is the Newtonian
/// parabola `G / (2 K) (b^2 - y^2)`.
///
/// * `y`: distance from the centre line, m, `|y| <= b` (values beyond the walls give 0)
/// * `b`: half-width of the channel, m
/// * `g`: driving pressure gradient `G = rho F`, Pa/m; a negative `G` drives the flow
///   towards `-x`
/// * `k`: consistency `K`, Pa s^n
/// * `n`: flow index, dimensionless, `n > 0`
pub fn power_law_velocity(y: Real, b: Real, g: Real, k: Real, n: Real) -> Real {
    let e = (n + 1.0) / n;
    let ya = y.abs().min(b);
    n / (n + 1.0) * signed_pow(g / k, 1.0 / n) * (b.powf(e) - ya.powf(e))
}

/// Flow rate per unit width (along z) of the power-law channel of [`power_law_velocity`],
/// m^2/s:
///
/// ```text
/// Q = int_{-b}^{b} u dy = 2 n / (2n + 1) (G / K)^(1/n) b^((2n+1)/n)
/// ```
///
/// (for `n = 1`, `2 G b^3 / (3 K)`). Parameters as in [`power_law_velocity`].
pub fn power_law_flow_rate(b: Real, g: Real, k: Real, n: Real) -> Real {
    2.0 * n / (2.0 * n + 1.0) * signed_pow(g / k, 1.0 / n) * b.powf((2.0 * n + 1.0) / n)
}

/// Shear rate at the walls of the power-law channel of [`power_law_velocity`],
/// `|du/dy|(b) = (|G| b / K)^(1/n)`, 1/s: the wall stress `|G| b` inverted through the
/// power law. Parameters as in [`power_law_velocity`].
pub fn power_law_wall_shear_rate(b: Real, g: Real, k: Real, n: Real) -> Real {
    (g.abs() * b / k).powf(1.0 / n)
}

/// The shear rate `g >= 0` at which a generalized-Newtonian fluid carries the shear stress
/// magnitude `|stress|`: the root of `viscosity(g) g = |stress|`, 1/s.
///
/// `viscosity` is the dynamic viscosity law `mu(gamma_dot)`, Pa s, of the shear-rate
/// magnitude; it must be positive and finite for `g > 0`, and the stress `mu(g) g` must
/// increase strictly with `g` (true of every physically admissible generalized-Newtonian
/// law: power law, Cross, Carreau(-Yasuda), regularised Bingham or Herschel-Bulkley).
/// `stress` in Pa.
///
/// Method: bisection, which needs no derivative and cannot leave the bracket. The bracket is
/// found from the guess `|stress| / mu(1 s^-1)` (exact for a Newtonian fluid) by doubling or
/// halving until it encloses the root, then halved until its ends are adjacent floating-point
/// numbers, so the result is exact to about one ulp of the shear rate. `stress = 0` gives 0
/// exactly. If the stress stays above `|stress|` all the way down to the smallest positive
/// shear rate (a yield stress: a Bingham-type law `mu = mu_p + tau_y / g` with
/// `|stress| <= tau_y`), the fluid does not shear and the result is 0 (a plug).
///
/// # Panics
///
/// If `mu(g) g` never reaches `|stress|` as `g` grows to infinity (a law whose stress is
/// bounded, or one that returns NaN).
pub fn shear_rate_for_stress(viscosity: impl Fn(Real) -> Real, stress: Real) -> Real {
    let target = stress.abs();
    if target == 0.0 {
        return 0.0;
    }
    let tau = |g: Real| viscosity(g) * g;
    let mu1 = viscosity(1.0);
    let mut guess = target / mu1;
    if !(guess.is_finite() && guess > 0.0) {
        guess = 1.0;
    }
    // False for NaN too, so that a failing law ends in the panic below.
    let reaches = |g: Real| tau(g) >= target;
    let (mut lo, mut hi);
    if !reaches(guess) {
        lo = guess;
        hi = 2.0 * guess;
        while !reaches(hi) {
            lo = hi;
            hi *= 2.0;
            assert!(
                hi.is_finite(),
                "shear_rate_for_stress: the stress mu(g) g never reaches {target} Pa"
            );
        }
    } else {
        hi = guess;
        lo = 0.5 * guess;
        while tau(lo) > target {
            hi = lo;
            lo *= 0.5;
            if lo < Real::MIN_POSITIVE {
                return 0.0;
            }
        }
    }
    // Invariant: tau(lo) <= target <= tau(hi), hi <= 2 lo: about 53 halvings in f64.
    for _ in 0..256 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if tau(mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Steady, fully developed flow of any generalized-Newtonian fluid in a plane channel with
/// walls at `y = -b` and `y = +b`, driven by a uniform pressure gradient `G = rho F` along
/// `x`: the semi-analytic reference for the Cross and Carreau cases of VALIDATION.md
/// section 3.
///
/// The momentum balance alone fixes the shear stress, `|tau(y)| = |G| |y|`, whatever the
/// rheology (Bird, Stewart & Lightfoot, *Transport Phenomena*, 2nd ed., 2002, ch. 8). With the
/// viscosity law `mu(gamma_dot)` (dynamic viscosity, Pa s), the shear-rate magnitude at `y` is
/// the root of `mu(g) g = |G| |y|` ([`shear_rate_for_stress`], bisection; `g(0) = 0` on the
/// centre line). No slip at the walls then gives
///
/// ```text
/// u(y) = sign(G) int_{|y|}^{b} g(s) ds,        Q = int_{-b}^{b} u dy = 2 sign(G) int_0^b s g(s) ds
/// ```
///
/// (the flow rate by parts, since `u(b) = 0` and `u' = -g` for `y > 0`), and the wall shear
/// rate `g(b)`.
///
/// Quadrature: adaptive Gauss-Legendre (5 points per panel, 8 initial panels, a panel is
/// split until halving it changes its integral by less than `1e-12` of the integral's
/// magnitude, pro rata to the panel's length). It is robust to the weak singularities at
/// the centre line (for a power law with `n > 1`, `g ~ s^(1/n)`). Measured against the
/// closed-form power-law solutions (`n = 0.3, 0.5, 1, 1.5`) and Newtonian Poiseuille flow,
/// the velocity agrees to a few `1e-15` of the centre-line speed, the flow rate and wall
/// shear rate to a few `1e-15` relative (the tests require `1e-9`). Each velocity costs a
/// few hundred shear-rate solves of ~60 viscosity calls each: about 0.25 ms in an optimised
/// build.
///
/// ```
/// use sph_sim::analytic::{GeneralizedNewtonianChannel, power_law_velocity};
///
/// // Carreau fluid: mu0 = 1 Pa s, mu_inf = 1e-3 Pa s, lambda = 1 s, n = 0.5.
/// let carreau = |g: f64| 1e-3 + (1.0 - 1e-3) * (1.0 + g * g).powf(-0.25);
/// let channel = GeneralizedNewtonianChannel::new(0.01, 5e3, carreau);
/// assert!(channel.velocity(0.01).abs() < 1e-15);
/// assert!(channel.velocity(0.0) > channel.velocity(0.005));
///
/// // A power law through the solver reproduces the closed form.
/// let (k, n) = (0.5, 0.5);
/// let pl = GeneralizedNewtonianChannel::new(0.01, 100.0, move |g: f64| k * g.powf(n - 1.0));
/// let exact = power_law_velocity(0.004, 0.01, 100.0, k, n);
/// assert!((pl.velocity(0.004) / exact - 1.0).abs() < 1e-9);
/// ```
#[derive(Debug, Clone, Copy)]
pub struct GeneralizedNewtonianChannel<M> {
    half_width: Real,
    pressure_gradient: Real,
    viscosity: M,
}

/// Relative tolerance of the channel quadratures.
const CHANNEL_QUADRATURE_TOL: Real = 1e-12;

impl<M: Fn(Real) -> Real> GeneralizedNewtonianChannel<M> {
    /// The channel of half-width `b` (m, walls at `y = +-b`), driven by the pressure gradient
    /// `G = rho F` (Pa/m, positive for flow along `+x`), filled with a fluid of dynamic
    /// viscosity `viscosity(gamma_dot)` (Pa s; requirements in [`shear_rate_for_stress`]).
    ///
    /// # Panics
    ///
    /// If `b` is not positive and finite, or `G` is not finite.
    pub fn new(half_width: Real, pressure_gradient: Real, viscosity: M) -> Self {
        assert!(
            half_width > 0.0 && half_width.is_finite(),
            "channel half-width must be positive, got {half_width}"
        );
        assert!(
            pressure_gradient.is_finite(),
            "pressure gradient must be finite, got {pressure_gradient}"
        );
        Self {
            half_width,
            pressure_gradient,
            viscosity,
        }
    }

    /// Half-width `b` of the channel, m.
    pub fn half_width(&self) -> Real {
        self.half_width
    }

    /// Driving pressure gradient `G`, Pa/m.
    pub fn pressure_gradient(&self) -> Real {
        self.pressure_gradient
    }

    /// The viscosity law, `mu(gamma_dot)` in Pa s.
    pub fn viscosity(&self, shear_rate: Real) -> Real {
        (self.viscosity)(shear_rate)
    }

    /// Shear-stress magnitude at `y`, `|G| |y|`, Pa.
    pub fn shear_stress(&self, y: Real) -> Real {
        self.pressure_gradient.abs() * y.abs()
    }

    /// Shear-rate magnitude `|du/dy|` at `y` (m from the centre line), 1/s: 0 on the centre
    /// line, largest at the walls.
    pub fn shear_rate(&self, y: Real) -> Real {
        shear_rate_for_stress(&self.viscosity, self.shear_stress(y))
    }

    /// Shear rate at the walls, `g(b)`, 1/s.
    pub fn wall_shear_rate(&self) -> Real {
        self.shear_rate(self.half_width)
    }

    /// Velocity along `x` at `y` (m from the centre line), m/s; 0 at and beyond the walls.
    pub fn velocity(&self, y: Real) -> Real {
        let ya = y.abs();
        if ya >= self.half_width {
            return 0.0;
        }
        let u = integrate(
            &|s| self.shear_rate(s),
            ya,
            self.half_width,
            CHANNEL_QUADRATURE_TOL,
        );
        if self.pressure_gradient < 0.0 { -u } else { u }
    }

    /// Centre-line (largest) velocity, m/s.
    pub fn max_velocity(&self) -> Real {
        self.velocity(0.0)
    }

    /// Flow rate per unit width (along z), `int_{-b}^{b} u dy`, m^2/s.
    pub fn flow_rate(&self) -> Real {
        let q = 2.0
            * integrate(
                &|s| s * self.shear_rate(s),
                0.0,
                self.half_width,
                CHANNEL_QUADRATURE_TOL,
            );
        if self.pressure_gradient < 0.0 { -q } else { q }
    }
}

/// Gauss-Legendre nodes and weights on `[-1, 1]`, 5 points (exact for degree 9).
const GL5: [(Real, Real); 5] = [
    (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
    (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.0, 0.568_888_888_888_888_9),
    (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.906_179_845_938_664, 0.236_926_885_056_189_1),
];

fn gauss5(f: &impl Fn(Real) -> Real, a: Real, b: Real) -> Real {
    let (c, h) = (0.5 * (a + b), 0.5 * (b - a));
    h * GL5.iter().map(|&(x, w)| w * f(c + h * x)).sum::<Real>()
}

/// `int_a^b f` by adaptive Gauss-Legendre: 8 panels, each split until halving it changes its
/// integral by less than `rel_tol` times the total magnitude, pro rata to its length.
fn integrate(f: &impl Fn(Real) -> Real, a: Real, b: Real, rel_tol: Real) -> Real {
    const PANELS: usize = 8;
    if a == b {
        return 0.0;
    }
    let h = (b - a) / PANELS as Real;
    let mut coarse = [0.0; PANELS];
    for (i, c) in coarse.iter_mut().enumerate() {
        *c = gauss5(f, a + i as Real * h, a + (i + 1) as Real * h);
    }
    let scale: Real = coarse.iter().map(|c| c.abs()).sum();
    if scale == 0.0 {
        return 0.0;
    }
    let tol = rel_tol * scale / PANELS as Real;
    coarse
        .iter()
        .enumerate()
        .map(|(i, &c)| {
            let lo = a + i as Real * h;
            let hi = if i + 1 == PANELS {
                b
            } else {
                a + (i + 1) as Real * h
            };
            refine(f, lo, hi, c, tol, 0)
        })
        .sum()
}

fn refine(f: &impl Fn(Real) -> Real, a: Real, b: Real, whole: Real, tol: Real, depth: u32) -> Real {
    const MAX_DEPTH: u32 = 48;
    let m = 0.5 * (a + b);
    let left = gauss5(f, a, m);
    let right = gauss5(f, m, b);
    let sum = left + right;
    let err = (sum - whole).abs();
    let roundoff = 64.0 * Real::EPSILON * (left.abs() + right.abs());
    if err <= tol.max(roundoff) || depth >= MAX_DEPTH || m <= a || m >= b {
        return sum;
    }
    refine(f, a, m, left, 0.5 * tol, depth + 1) + refine(f, m, b, right, 0.5 * tol, depth + 1)
}

// ---------------------------------------------------------------------------------------------
// Heat conduction
// ---------------------------------------------------------------------------------------------

/// Decay rate of the periodic sine mode of [`heat_sine_mode`], `4 pi^2 alpha / L^2`, 1/s:
/// the amplitude falls as `exp(-rate t)`. `l` in m, `alpha = k / (rho c)` in m^2/s.
pub fn heat_sine_decay_rate(l: Real, alpha: Real) -> Real {
    4.0 * PI * PI * alpha / (l * l)
}

/// Temperature of a decaying sine mode of wavelength `L` in a periodic domain, K:
///
/// ```text
/// T(x, t) = T0 + A sin(2 pi x / L) exp(-4 pi^2 alpha t / L^2)
/// ```
///
/// An exact solution of the heat equation `T_t = alpha T_xx` (uniform in y and z) with
/// constant diffusivity `alpha = k / (rho c)`: the sine is an eigenfunction of the second
/// derivative with eigenvalue `-(2 pi / L)^2`, so the mode keeps its shape and its amplitude
/// decays exponentially (Carslaw & Jaeger, *Conduction of Heat in Solids*, 2nd ed., 1959).
/// The mean temperature `T0` is conserved.
///
/// * `x`: position along the mode, m
/// * `t`: time, s
/// * `l`: wavelength `L` (the period of the domain), m
/// * `t0`: mean temperature `T0`, K
/// * `a`: initial amplitude `A`, K
/// * `alpha`: thermal diffusivity, m^2/s
pub fn heat_sine_mode(x: Real, t: Real, l: Real, t0: Real, a: Real, alpha: Real) -> Real {
    t0 + a * (2.0 * PI * x / l).sin() * (-heat_sine_decay_rate(l, alpha) * t).exp()
}

/// Temperature of a spreading Gaussian hot spot in an infinite 3D medium, K:
///
/// ```text
/// T(r, t) = T0 + A (s0^2 / (s0^2 + 2 alpha t))^(3/2) exp(-r^2 / (2 (s0^2 + 2 alpha t)))
/// ```
///
/// The initial Gaussian of standard deviation `s0` (per axis) and peak excess `A` evolves
/// under `T_t = alpha lap T` into a Gaussian whose variance grows as `s0^2 + 2 alpha t`; the
/// amplitude falls so that the heat content `int (T - T0) dV = A (2 pi)^(3/2) s0^3`
/// ([`heat_gaussian_content`]) stays constant. This is the heat kernel convolved with the
/// initial data (Carslaw & Jaeger, *Conduction of Heat in Solids*, 2nd ed., 1959). In a
/// finite or periodic domain it holds while the tails at the domain's edge are negligible.
///
/// * `r`: distance from the centre of the spot, m
/// * `t`: time, s
/// * `t0`: far-field temperature `T0`, K
/// * `a`: initial peak excess temperature `A`, K
/// * `s0`: initial standard deviation, m
/// * `alpha`: thermal diffusivity, m^2/s
pub fn heat_gaussian(r: Real, t: Real, t0: Real, a: Real, s0: Real, alpha: Real) -> Real {
    let var = s0 * s0 + 2.0 * alpha * t;
    t0 + a * (s0 * s0 / var).powf(1.5) * (-r * r / (2.0 * var)).exp()
}

/// Heat content of the Gaussian of [`heat_gaussian`], `int (T - T0) dV = A (2 pi)^(3/2) s0^3`,
/// K m^3 (multiply by `rho c` for joules); independent of time. `a` in K, `s0` in m.
pub fn heat_gaussian_content(a: Real, s0: Real) -> Real {
    a * (2.0 * PI).powf(1.5) * s0 * s0 * s0
}

/// Thermal effusivity `e = sqrt(k rho c)`, W s^(1/2) / (m^2 K): how strongly a material
/// imposes its temperature on another one it touches.
///
/// * `k`: thermal conductivity, W/(m K)
/// * `rho`: density, kg/m^3
/// * `c`: specific heat capacity, J/(kg K)
pub fn thermal_effusivity(k: Real, rho: Real, c: Real) -> Real {
    (k * rho * c).sqrt()
}

/// Interface temperature of two semi-infinite blocks, initially uniform at `T1` and `T2`,
/// brought into perfect thermal contact at `t = 0`, K:
///
/// ```text
/// Tc = (e1 T1 + e2 T2) / (e1 + e2),      e = sqrt(k rho c)
/// ```
///
/// Each block's temperature is an error-function profile about the interface,
/// `T = Tc + (Ti - Tc) erf(|x| / (2 sqrt(alpha_i t)))`; the interface value is constant in
/// time and follows from continuity of the heat flux, `k1 (T1 - Tc) / sqrt(pi alpha1 t) =
/// k2 (Tc - T2) / sqrt(pi alpha2 t)`, with `k / sqrt(alpha) = sqrt(k rho c) = e`. It is the
/// effusivity-weighted mean, not the conductivity-weighted one (Carslaw & Jaeger,
/// *Conduction of Heat in Solids*, 2nd ed., 1959; Incropera & DeWitt, *Fundamentals of Heat
/// and Mass Transfer*). Valid while neither block is heated through, i.e. while
/// `sqrt(alpha t)` is small compared with each block's thickness.
///
/// * `e1`, `e2`: effusivities ([`thermal_effusivity`]), W s^(1/2) / (m^2 K)
/// * `t1`, `t2`: initial temperatures of the blocks, K
pub fn contact_temperature(e1: Real, t1: Real, e2: Real, t2: Real) -> Real {
    (e1 * t1 + e2 * t2) / (e1 + e2)
}

// ---------------------------------------------------------------------------------------------
// Special functions
// ---------------------------------------------------------------------------------------------

/// Complementary error function, absolute error below `2e-16`, relative below `1e-14` for
/// `x >= 1.5`.
///
/// For `|x| < 1.5`, `1 - erf(x)` with the all-positive series
/// `erf(x) = 2/sqrt(pi) exp(-x^2) sum_n 2^n x^(2n+1) / (1 3 5 ... (2n+1))` (no cancellation);
/// beyond, Laplace's continued fraction
/// `erfc(x) = exp(-x^2)/sqrt(pi) / (x + (1/2)/(x + 1/(x + (3/2)/(x + ...))))`, evaluated from the
/// bottom at a fixed depth.
fn erfc(x: Real) -> Real {
    if x < 0.0 {
        return 2.0 - erfc(-x);
    }
    let x2 = x * x;
    if x < 1.5 {
        let mut term = x;
        let mut sum = x;
        for n in 1..200 {
            term *= 2.0 * x2 / (2 * n + 1) as Real;
            sum += term;
            if term <= 0.25 * Real::EPSILON * sum {
                break;
            }
        }
        1.0 - 2.0 / PI.sqrt() * (-x2).exp() * sum
    } else {
        let mut f = x;
        for k in (1..=120).rev() {
            f = x + 0.5 * k as Real / f;
        }
        (-x2).exp() / PI.sqrt() / f
    }
}

/// Second repeated integral of the complementary error function,
/// `i2erfc(x) = int_x^inf int_s^inf erfc = ((1 + 2 x^2) erfc(x) - 2 x exp(-x^2) / sqrt(pi)) / 4`.
fn i2erfc(x: Real) -> Real {
    0.25 * ((1.0 + 2.0 * x * x) * erfc(x) - 2.0 * x * (-x * x).exp() / PI.sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Relative difference, against `scale`.
    fn rel(a: Real, b: Real, scale: Real) -> Real {
        (a - b).abs() / scale
    }

    /// Central first derivative.
    fn d1(f: impl Fn(Real) -> Real, x: Real, h: Real) -> Real {
        (f(x + h) - f(x - h)) / (2.0 * h)
    }

    /// Central first derivative, fourth order.
    fn d1_fourth_order(f: impl Fn(Real) -> Real, x: Real, h: Real) -> Real {
        (8.0 * (f(x + h) - f(x - h)) - (f(x + 2.0 * h) - f(x - 2.0 * h))) / (12.0 * h)
    }

    /// Central second derivative.
    fn d2(f: impl Fn(Real) -> Real, x: Real, h: Real) -> Real {
        (f(x + h) - 2.0 * f(x) + f(x - h)) / (h * h)
    }

    /// Composite Simpson rule on `n` (even) panels: an independent quadrature.
    fn simpson(f: impl Fn(Real) -> Real, a: Real, b: Real, n: usize) -> Real {
        assert_eq!(n % 2, 0);
        let h = (b - a) / n as Real;
        let mut s = f(a) + f(b);
        for i in 1..n {
            let w = if i % 2 == 1 { 4.0 } else { 2.0 };
            s += w * f(a + i as Real * h);
        }
        s * h / 3.0
    }

    // Morris, Fox & Zhu (1997) channel.
    const L: Real = 1e-3;
    const F: Real = 2e-4;
    const NU: Real = 1e-6;
    const T_VISC: Real = L * L / NU;

    #[test]
    fn erfc_matches_reference_values() {
        // Python's math.erfc (libm), correct to about one ulp.
        let cases = [
            (0.0, 1.0),
            (0.1, 0.8875370839817152),
            (0.5, 0.4795001221869535),
            (1.0, 0.15729920705028513),
            (1.5, 0.033894853524689274),
            (2.0, 0.004677734981047265),
            (2.4, 0.0006885138966450789),
            (2.5, 0.0004069520174449589),
            (2.6, 0.00023603441652934908),
            (3.0, 2.2090496998585438e-05),
            (4.0, 1.541725790028002e-08),
            (5.0, 1.5374597944280351e-12),
            (6.0, 2.1519736712498916e-17),
            (10.0, 2.088487583762545e-45),
        ];
        for (x, want) in cases {
            let got = erfc(x);
            assert!((got - want).abs() < 2e-16, "erfc({x}) = {got}, want {want}");
            if x >= 1.5 {
                assert!(
                    rel(got, want, want) < 1e-14,
                    "erfc({x}) = {got}, want {want}"
                );
            }
            assert!((erfc(-x) - (2.0 - want)).abs() < 4e-16);
        }
        // i2erfc: value 1/4 at 0, and its second derivative is erfc.
        assert!((i2erfc(0.0) - 0.25).abs() < 1e-16);
        for x in [0.3, 1.0, 2.0, 2.7] {
            let h = 1e-4;
            assert!(rel(d2(i2erfc, x, h), erfc(x), erfc(x)) < 1e-6, "x = {x}");
        }
    }

    #[test]
    fn poiseuille_steady_and_peak() {
        assert_eq!(poiseuille_steady(0.0, L, F, NU), 0.0);
        assert!(poiseuille_steady(L, L, F, NU).abs() < 1e-20);
        let peak = poiseuille_max_speed(L, F, NU);
        assert!(rel(peak, 2.5e-5, 2.5e-5) < 1e-14);
        assert!(rel(poiseuille_steady(0.5 * L, L, F, NU), peak, peak) < 1e-14);
        // nu u'' = -F.
        for y in [0.1 * L, 0.5 * L, 0.8 * L] {
            let u2 = d2(|y| poiseuille_steady(y, L, F, NU), y, 1e-3 * L);
            assert!(rel(NU * u2, -F, F) < 1e-8);
        }
    }

    #[test]
    fn poiseuille_initial_and_boundary_conditions() {
        let peak = poiseuille_max_speed(L, F, NU);
        for i in 0..=10 {
            let y = i as Real / 10.0 * L;
            assert_eq!(poiseuille_velocity(y, 0.0, L, F, NU), 0.0);
        }
        for tau in [1e-9, 1e-6, 1e-3, 0.0225, 0.03, 0.045, 0.1125, 1.0, 5.0] {
            let t = tau * T_VISC;
            assert!(
                poiseuille_velocity(0.0, t, L, F, NU).abs() < 1e-14 * peak,
                "tau {tau}"
            );
            assert!(
                poiseuille_velocity(L, t, L, F, NU).abs() < 1e-14 * peak,
                "tau {tau}"
            );
            // Symmetric about the centre line.
            let a = poiseuille_velocity(0.2 * L, t, L, F, NU);
            let b = poiseuille_velocity(0.8 * L, t, L, F, NU);
            assert!((a - b).abs() < 1e-14 * peak, "tau {tau}");
        }
        // Tiny times: the core accelerates freely, u = F t.
        for tau in [1e-12, 1e-8, 1e-4] {
            let t = tau * T_VISC;
            let u = poiseuille_velocity(0.5 * L, t, L, F, NU);
            assert!(rel(u, F * t, F * t) < 1e-12, "tau {tau}: {u} vs {}", F * t);
        }
    }

    #[test]
    fn poiseuille_reaches_steady_state() {
        let peak = poiseuille_max_speed(L, F, NU);
        for i in 0..=20 {
            let y = i as Real / 20.0 * L;
            let u = poiseuille_velocity(y, 10.0 * T_VISC, L, F, NU);
            assert!((u - poiseuille_steady(y, L, F, NU)).abs() < 1e-15 * peak);
        }
        // The slowest mode: u_steady - u = amplitude sin(pi y/L) exp(-pi^2 tau) at late times.
        let tau = 1.0;
        let gap = poiseuille_steady(0.5 * L, L, F, NU)
            - poiseuille_velocity(0.5 * L, tau * T_VISC, L, F, NU);
        let mode = 4.0 * F * L * L / (NU * PI.powi(3)) * (-PI * PI * tau).exp();
        assert!(rel(gap, mode, mode) < 1e-8);
    }

    #[test]
    fn poiseuille_satisfies_momentum_equation() {
        // u_t - nu u_yy - F = 0 in the interior, on both sides of the image/Fourier switch.
        for tau in [1e-4, 3e-3, 0.0225, 0.045, 0.1125, 1.0] {
            let t = tau * T_VISC;
            let ht = 1e-3 * t;
            // Resolve the wall layer of thickness sqrt(nu t).
            let delta = (NU * t).sqrt().min(L);
            for frac in [0.3, 1.0, 3.0] {
                let y = (frac * delta).min(0.5 * L);
                let hy = 1e-3 * delta;
                let ut = d1(|s| poiseuille_velocity(y, s, L, F, NU), t, ht);
                let uyy = d2(|s| poiseuille_velocity(s, t, L, F, NU), y, hy);
                let residual = ut - NU * uyy - F;
                assert!(
                    residual.abs() < 1e-5 * F,
                    "tau {tau}, y {y}: residual {residual:e} (u_t {ut:e}, nu u_yy {:e})",
                    NU * uyy
                );
            }
        }
    }

    #[test]
    fn poiseuille_image_and_fourier_forms_agree() {
        let peak = poiseuille_max_speed(L, F, NU);
        for tau in [0.005, 0.01, 0.02, 0.03, 0.05, 0.1] {
            let t = tau * T_VISC;
            for i in 0..=20 {
                let y = i as Real / 20.0 * L;
                let a = poiseuille_images(y, t, L, F, NU);
                let b = poiseuille_fourier(y, t, L, F, NU);
                assert!(
                    (a - b).abs() < 1e-14 * peak,
                    "tau {tau}, y {y}: {a:e} vs {b:e}"
                );
            }
        }
    }

    const V0: Real = 1e-5;

    #[test]
    fn couette_boundary_initial_and_steady() {
        assert_eq!(couette_velocity(0.5 * L, 0.0, L, V0, NU), 0.0);
        assert_eq!(couette_velocity(L, 0.0, L, V0, NU), V0);
        for tau in [1e-10, 1e-6, 1e-3, 0.02, 0.03, 0.1, 1.0] {
            let t = tau * T_VISC;
            assert!(
                couette_velocity(0.0, t, L, V0, NU).abs() < 1e-15 * V0,
                "tau {tau}"
            );
            assert!(
                rel(couette_velocity(L, t, L, V0, NU), V0, V0) < 1e-15,
                "tau {tau}"
            );
            // Monotone profile between the walls.
            let mut last = 0.0;
            for i in 1..=50 {
                let u = couette_velocity(i as Real / 50.0 * L, t, L, V0, NU);
                assert!(u >= last - 1e-16 * V0, "tau {tau}");
                last = u;
            }
        }
        for i in 0..=20 {
            let y = i as Real / 20.0 * L;
            let u = couette_velocity(y, 10.0 * T_VISC, L, V0, NU);
            assert!((u - couette_steady(y, L, V0)).abs() < 1e-15 * V0);
        }
        // Early on, a Stokes layer near the moving wall: u = v0 erfc((L - y) / (2 sqrt(nu t))).
        let t = 1e-4 * T_VISC;
        for d in [0.0, 0.005 * L, 0.02 * L, 0.05 * L] {
            let want = V0 * erfc(d / (2.0 * (NU * t).sqrt()));
            assert!((couette_velocity(L - d, t, L, V0, NU) - want).abs() < 1e-15 * V0);
        }
    }

    #[test]
    fn couette_satisfies_diffusion_equation() {
        for tau in [1e-4, 3e-3, 0.0225, 0.045, 0.2, 1.0] {
            let t = tau * T_VISC;
            let ht = 1e-3 * t;
            let delta = (NU * t).sqrt().min(L);
            for frac in [0.3, 1.0, 2.0] {
                let y = L - (frac * delta).min(0.5 * L);
                let hy = 1e-3 * delta;
                let ut = d1(|s| couette_velocity(y, s, L, V0, NU), t, ht);
                let uyy = d2(|s| couette_velocity(s, t, L, V0, NU), y, hy);
                // Scale of each term: v0 / t for the start-up layer, v0 nu / L^2 later.
                let scale = V0 / t.min(T_VISC);
                assert!(
                    (ut - NU * uyy).abs() < 1e-5 * scale,
                    "tau {tau}, y {y}: u_t {ut:e}, nu u_yy {:e}",
                    NU * uyy
                );
            }
        }
    }

    #[test]
    fn couette_image_and_fourier_forms_agree() {
        for tau in [0.005, 0.01, 0.02, 0.03, 0.05, 0.1] {
            let t = tau * T_VISC;
            for i in 0..=20 {
                let y = i as Real / 20.0 * L;
                let a = couette_images(y, t, L, V0, NU);
                let b = couette_fourier(y, t, L, V0, NU);
                assert!(
                    (a - b).abs() < 1e-14 * V0,
                    "tau {tau}, y {y}: {a:e} vs {b:e}"
                );
            }
        }
    }

    #[test]
    fn taylor_green_is_divergence_free_and_periodic() {
        let (l, u0, nu) = (0.5, 0.2, 1e-3);
        let h = 1e-5 * l;
        for &(x, y) in &[(0.03, 0.11), (0.2, 0.4), (0.37, 0.05), (0.125, 0.125)] {
            for t in [0.0, 1.0, 5.0] {
                let ux = d1(|s| taylor_green_velocity(s, y, t, l, u0, nu)[0], x, h);
                let vy = d1(|s| taylor_green_velocity(x, s, t, l, u0, nu)[1], y, h);
                assert!((ux + vy).abs() < 1e-8 * u0 / l, "div at ({x}, {y}, {t})");
                let v = taylor_green_velocity(x, y, t, l, u0, nu);
                let shifted = taylor_green_velocity(x + l, y - 2.0 * l, t, l, u0, nu);
                for c in 0..3 {
                    assert!((v[c] - shifted[c]).abs() < 1e-14);
                }
                assert_eq!(v[2], 0.0);
            }
        }
    }

    #[test]
    fn taylor_green_satisfies_navier_stokes() {
        // u_t + (v . grad) u + grad p / rho - nu lap u = 0, both components, with the
        // pressure of `taylor_green_pressure` (this fixes its sign and factor).
        let (l, u0, nu, rho) = (1.0, 1.0, 0.01, 1000.0);
        let h = 1e-4 * l;
        let ht = 1e-4;
        let scale = u0 * u0 * 2.0 * PI / l;
        for &(x, y) in &[
            (0.03, 0.11),
            (0.2, 0.4),
            (0.37, 0.05),
            (0.61, 0.83),
            (0.9, 0.3),
        ] {
            for t in [0.0, 0.5, 2.0] {
                let vel = |x: Real, y: Real, t: Real| taylor_green_velocity(x, y, t, l, u0, nu);
                let p = |x: Real, y: Real| taylor_green_pressure(x, y, t, l, u0, nu, rho);
                let v = vel(x, y, t);
                for c in 0..2 {
                    let dt = d1(|s| vel(x, y, s)[c], t, ht);
                    let dx = d1(|s| vel(s, y, t)[c], x, h);
                    let dy = d1(|s| vel(x, s, t)[c], y, h);
                    let lap = d2(|s| vel(s, y, t)[c], x, h) + d2(|s| vel(x, s, t)[c], y, h);
                    let grad_p = if c == 0 {
                        d1(|s| p(s, y), x, h)
                    } else {
                        d1(|s| p(x, s), y, h)
                    };
                    let residual = dt + v[0] * dx + v[1] * dy + grad_p / rho - nu * lap;
                    assert!(
                        residual.abs() < 1e-6 * scale,
                        "component {c} at ({x}, {y}, {t}): residual {residual:e}"
                    );
                }
            }
        }
        // Low pressure in the vortex centre, high at the stagnation points.
        assert!(taylor_green_pressure(0.0, 0.0, 0.0, l, u0, nu, rho) < 0.0);
        assert!(taylor_green_pressure(0.25, 0.25, 0.0, l, u0, nu, rho) > 0.0);
    }

    #[test]
    fn taylor_green_decay_and_energy() {
        let (l, u0, nu, rho) = (1.0, 1.0, 0.01, 1000.0);
        let rate = taylor_green_decay_rate(l, nu);
        assert!(rel(rate, 8.0 * PI * PI * 0.01, rate) < 1e-15);
        let n = 64;
        for t in [0.0, 0.7, 3.0] {
            // max |v| on a lattice that contains the maxima, and the mean kinetic energy.
            let mut vmax: Real = 0.0;
            let mut energy = 0.0;
            for i in 0..n {
                for j in 0..n {
                    let (x, y) = (i as Real / n as Real * l, j as Real / n as Real * l);
                    let v = taylor_green_velocity(x, y, t, l, u0, nu);
                    let s2 = v[0] * v[0] + v[1] * v[1];
                    vmax = vmax.max(s2.sqrt());
                    energy += 0.5 * rho * s2;
                }
            }
            energy /= (n * n) as Real;
            let want = taylor_green_max_speed(t, l, u0, nu);
            assert!(rel(vmax, want, want) < 1e-12, "t {t}: {vmax} vs {want}");
            let e = taylor_green_mean_kinetic_energy(t, l, u0, nu, rho);
            assert!(rel(energy, e, e) < 1e-12);
        }
        // The amplitude decays at `rate`: d ln(max|v|) / dt.
        let t = 1.0;
        let slope = d1(|s| taylor_green_max_speed(s, l, u0, nu).ln(), t, 1e-4);
        assert!(rel(-slope, rate, rate) < 1e-8);
    }

    #[test]
    fn power_law_momentum_balance_and_walls() {
        let (b, g, k) = (0.01, 200.0, 0.3);
        for n in [0.5, 1.0, 1.5] {
            let u = |y: Real| power_law_velocity(y, b, g, k, n);
            assert!(u(b).abs() < 1e-16 && u(-b).abs() < 1e-16);
            assert_eq!(u(0.3 * b), u(-0.3 * b));
            // tau = K |u'|^(n-1) u' must equal -G y.
            for y in [0.1 * b, 0.4 * b, 0.9 * b, -0.6 * b] {
                let du = d1(u, y, 1e-5 * b);
                let tau = k * du.abs().powf(n - 1.0) * du;
                assert!(rel(tau, -g * y, g * y.abs()) < 1e-7, "n {n}, y {y}");
                let rate = du.abs();
                if y == 0.9 * b {
                    let wall = d1(u, b - 1e-4 * b, 1e-5 * b).abs();
                    let want = power_law_wall_shear_rate(b, g, k, n);
                    assert!(rel(wall, want, want) < 1e-3, "n {n}: {wall} vs {want}");
                    assert!(rate < want);
                }
            }
        }
        // Reversed drive reverses the flow.
        assert_eq!(
            power_law_velocity(0.002, b, -g, k, 0.5),
            -power_law_velocity(0.002, b, g, k, 0.5)
        );
    }

    #[test]
    fn power_law_flow_rate_matches_quadrature() {
        let (b, g, k) = (0.01, 200.0, 0.3);
        for n in [0.5, 1.0, 1.5] {
            let half = simpson(|y| power_law_velocity(y, b, g, k, n), 0.0, b, 20_000);
            let q = power_law_flow_rate(b, g, k, n);
            assert!(
                rel(2.0 * half, q, q) < 1e-10,
                "n {n}: {} vs {q}",
                2.0 * half
            );
        }
    }

    #[test]
    fn power_law_newtonian_limit_is_poiseuille() {
        // n = 1, K = rho nu: the parabola of `poiseuille_steady` on [0, 2b].
        let rho = 1000.0;
        let (b, k, g) = (0.5 * L, rho * NU, rho * F);
        for i in 0..=10 {
            let y = i as Real / 10.0 * L;
            let want = poiseuille_steady(y, L, F, NU);
            let got = power_law_velocity(y - b, b, g, k, 1.0);
            assert!((got - want).abs() < 1e-14 * poiseuille_max_speed(L, F, NU));
        }
        let q = power_law_flow_rate(b, g, k, 1.0);
        let want = F * L.powi(3) / (12.0 * NU);
        assert!(rel(q, want, want) < 1e-13);
    }

    #[test]
    fn shear_rate_solver_inverts_the_stress() {
        let carreau = |g: Real| 0.01 + (2.0 - 0.01) * (1.0 + (0.5 * g).powi(2)).powf(-0.3);
        for stress in [1e-6, 1e-2, 1.0, 37.0, 1e4] {
            let g = shear_rate_for_stress(carreau, stress);
            assert!(
                rel(carreau(g) * g, stress, stress) < 1e-14,
                "stress {stress}"
            );
            assert_eq!(shear_rate_for_stress(carreau, -stress), g);
        }
        assert_eq!(shear_rate_for_stress(carreau, 0.0), 0.0);
        // Newtonian: exact.
        let g = shear_rate_for_stress(|_| 1e-3, 2.0);
        assert!(rel(g, 2e3, 2e3) < 1e-15);
        // Power law with a singular viscosity at zero shear rate.
        let g = shear_rate_for_stress(|g: Real| 0.4 * g.powf(-0.5), 3.0);
        assert!(rel(g, (3.0 / 0.4 as Real).powi(2), 56.25) < 1e-14);
        // Unregularised Bingham: plug below the yield stress, mu_p g + tau_y above.
        let bingham = |g: Real| 0.1 + 5.0 / g;
        assert_eq!(shear_rate_for_stress(bingham, 4.0), 0.0);
        assert!(rel(shear_rate_for_stress(bingham, 6.0), 10.0, 10.0) < 1e-13);
    }

    #[test]
    #[should_panic(expected = "never reaches")]
    fn shear_rate_solver_rejects_bounded_stress() {
        // tau = g / (1 + g) < 1 Pa for every shear rate.
        shear_rate_for_stress(|g: Real| 1.0 / (1.0 + g), 2.0);
    }

    #[test]
    fn generalized_newtonian_solver_matches_power_law() {
        let (b, g) = (0.01, 200.0);
        for (k, n) in [(0.3, 0.5), (0.3, 1.0), (0.3, 1.5), (2.0, 0.3)] {
            let channel =
                GeneralizedNewtonianChannel::new(b, g, move |s: Real| k * s.powf(n - 1.0));
            let umax = power_law_velocity(0.0, b, g, k, n);
            for i in 0..=20 {
                let y = -b + i as Real / 10.0 * b;
                let want = power_law_velocity(y, b, g, k, n);
                let got = channel.velocity(y);
                let tol = 1e-9 * want.abs().max(1e-6 * umax);
                assert!(
                    (got - want).abs() <= tol,
                    "n {n}, y {y}: {got:e} vs {want:e}"
                );
            }
            let q = power_law_flow_rate(b, g, k, n);
            assert!(rel(channel.flow_rate(), q, q) < 1e-9, "n {n}");
            let wall = power_law_wall_shear_rate(b, g, k, n);
            assert!(rel(channel.wall_shear_rate(), wall, wall) < 1e-12, "n {n}");
            assert!(rel(channel.max_velocity(), umax, umax) < 1e-9, "n {n}");
        }
    }

    #[test]
    fn generalized_newtonian_solver_matches_poiseuille() {
        let rho = 1000.0;
        let channel = GeneralizedNewtonianChannel::new(0.5 * L, rho * F, |_| rho * NU);
        let peak = poiseuille_max_speed(L, F, NU);
        for i in 0..=20 {
            let y = i as Real / 20.0 * L;
            let want = poiseuille_steady(y, L, F, NU);
            let got = channel.velocity(y - 0.5 * L);
            assert!(
                (got - want).abs() < 1e-12 * peak,
                "y {y}: {got:e} vs {want:e}"
            );
        }
        let q = F * L.powi(3) / (12.0 * NU);
        assert!(rel(channel.flow_rate(), q, q) < 1e-12);
        assert!(rel(channel.max_velocity(), peak, peak) < 1e-12);
        // Reversed drive.
        let back = GeneralizedNewtonianChannel::new(0.5 * L, -rho * F, |_| rho * NU);
        assert!(rel(back.velocity(0.1 * L), -channel.velocity(0.1 * L), peak) < 1e-15);
        assert!(rel(back.flow_rate(), -q, q) < 1e-15);
    }

    #[test]
    fn generalized_newtonian_solver_carreau_properties() {
        // Carreau fluid across its transition: mu0 = 1 Pa s, mu_inf = 1e-3 Pa s, lambda = 1 s,
        // n = 0.4; G b = 50 Pa gives a wall shear rate of order 1e3 1/s.
        let (mu0, mu_inf, lambda, n) = (1.0, 1e-3, 1.0, 0.4);
        let carreau =
            |g: Real| mu_inf + (mu0 - mu_inf) * (1.0 + (lambda * g).powi(2)).powf(0.5 * (n - 1.0));
        let (b, g) = (0.01, 5e3);
        let ch = GeneralizedNewtonianChannel::new(b, g, carreau);
        assert!(ch.velocity(b).abs() < 1e-15);
        assert_eq!(ch.velocity(0.4 * b), ch.velocity(-0.4 * b));
        let wall = ch.wall_shear_rate();
        assert!(
            lambda * wall > 10.0 && carreau(0.0) == mu0,
            "wall shear rate {wall}"
        );
        // Momentum balance: mu(|u'|) |u'| = G |y|, and u' has the sign of -y.
        for y in [0.05 * b, 0.3 * b, 0.7 * b, 0.95 * b] {
            let du = d1_fourth_order(|s| ch.velocity(s), y, 1e-3 * b);
            assert!(du < 0.0);
            let stress = carreau(du.abs()) * du.abs();
            assert!(
                rel(stress, g * y, g * y) < 1e-6,
                "y {y}: {stress} vs {}",
                g * y
            );
            assert!(rel(du.abs(), ch.shear_rate(y), ch.shear_rate(y)) < 1e-6);
        }
        // The flow rate against Simpson's rule on the computed profile.
        let direct = 2.0 * simpson(|y| ch.velocity(y), 0.0, b, 400);
        let q = ch.flow_rate();
        assert!(rel(direct, q, q) < 1e-8, "{direct:e} vs {q:e}");
    }

    #[test]
    fn heat_sine_mode_solves_heat_equation() {
        let (l, t0, a, alpha) = (0.2, 300.0, 5.0, 1.4e-7);
        let rate = heat_sine_decay_rate(l, alpha);
        let t_scale = 1.0 / rate;
        for t in [1e-3 * t_scale, 0.3 * t_scale, 2.0 * t_scale] {
            for x in [0.01, 0.07, 0.13] {
                // T_t = alpha T_xx.
                let tt = d1(|s| heat_sine_mode(x, s, l, t0, a, alpha), t, 1e-4 * t_scale);
                let txx = d2(|s| heat_sine_mode(s, t, l, t0, a, alpha), x, 1e-4 * l);
                let scale = a * rate;
                assert!((tt - alpha * txx).abs() < 1e-6 * scale, "x {x}, t {t}");
                // Periodic in x, mean T0 (antisymmetric about x = 0).
                let v = heat_sine_mode(x, t, l, t0, a, alpha);
                assert!((heat_sine_mode(x + l, t, l, t0, a, alpha) - v).abs() < 1e-11);
                assert!((heat_sine_mode(-x, t, l, t0, a, alpha) - t0 + (v - t0)).abs() < 1e-11);
            }
        }
        let amp = heat_sine_mode(0.25 * l, 1.5 * t_scale, l, t0, a, alpha) - t0;
        assert!(rel(amp, a * (-1.5 as Real).exp(), a) < 1e-14);
    }

    #[test]
    fn heat_gaussian_solves_heat_equation_and_conserves_heat() {
        let (t0, a, s0, alpha) = (293.0, 40.0, 0.02, 1e-5);
        let t_scale = s0 * s0 / alpha;
        let temp = |x: Real, y: Real, z: Real, t: Real| {
            heat_gaussian((x * x + y * y + z * z).sqrt(), t, t0, a, s0, alpha)
        };
        for t in [0.1 * t_scale, t_scale, 5.0 * t_scale] {
            for &(x, y, z) in &[(0.0, 0.0, 0.0), (0.01, 0.005, -0.02), (0.03, 0.02, 0.01)] {
                let h = 1e-3 * s0;
                let tt = d1(|s| temp(x, y, z, s), t, 1e-4 * t);
                let lap = d2(|s| temp(s, y, z, t), x, h)
                    + d2(|s| temp(x, s, z, t), y, h)
                    + d2(|s| temp(x, y, s, t), z, h);
                let scale = a / t_scale;
                assert!(
                    (tt - alpha * lap).abs() < 1e-5 * scale,
                    "({x}, {y}, {z}) t {t}"
                );
            }
        }
        assert_eq!(heat_gaussian(0.0, 0.0, t0, a, s0, alpha), t0 + a);
        let content = heat_gaussian_content(a, s0);
        for t in [0.0, t_scale, 10.0 * t_scale] {
            let sigma = (s0 * s0 + 2.0 * alpha * t).sqrt();
            let direct = simpson(
                |r| 4.0 * PI * r * r * (heat_gaussian(r, t, t0, a, s0, alpha) - t0),
                0.0,
                14.0 * sigma,
                4000,
            );
            assert!(
                rel(direct, content, content) < 1e-10,
                "t {t}: {direct} vs {content}"
            );
        }
    }

    #[test]
    fn contact_temperature_matches_finite_volume_model() {
        // Two 1D blocks (cell-centred finite volumes, harmonic-mean conductivity at the faces,
        // insulated far ends), run until the diffusion lengths are many cells but small
        // against the blocks; the interface temperature is then the self-similar one.
        let (k1, rho1, c1, t1) = (2.0, 2000.0, 1000.0, 400.0); // alpha 1e-6, e 2000
        let (k2, rho2, c2, t2) = (0.5, 1000.0, 2000.0, 300.0); // alpha 2.5e-7, e 1000
        let e1 = thermal_effusivity(k1, rho1, c1);
        let e2 = thermal_effusivity(k2, rho2, c2);
        assert!(rel(e1, 2000.0, 2000.0) < 1e-15 && rel(e2, 1000.0, 1000.0) < 1e-15);
        let tc = contact_temperature(e1, t1, e2, t2);
        // Flux balance of the erf profiles: k1 (T1 - Tc) / sqrt(alpha1) = k2 (Tc - T2) / sqrt(alpha2).
        let (a1, a2) = (k1 / (rho1 * c1), k2 / (rho2 * c2));
        let lhs = k1 * (t1 - tc) / a1.sqrt();
        let rhs = k2 * (tc - t2) / a2.sqrt();
        assert!(rel(lhs, rhs, lhs) < 1e-14);

        let n = 300;
        let dx = 1e-4;
        let mut temp: Vec<Real> = (0..2 * n).map(|i| if i < n { t1 } else { t2 }).collect();
        let k = |i: usize| if i < n { k1 } else { k2 };
        let cap = |i: usize| if i < n { rho1 * c1 } else { rho2 * c2 };
        let dt = 0.25 * dx * dx / a1;
        // sqrt(alpha1 t) = 50 dx (a sixth of a block), sqrt(alpha2 t) = 25 dx.
        let steps = ((50.0 * dx).powi(2) / a1 / dt) as usize;
        let mut flux = vec![0.0; 2 * n + 1];
        let interface = |temp: &[Real]| (k1 * temp[n - 1] + k2 * temp[n]) / (k1 + k2);
        let mut halfway = 0.0;
        for step in 0..steps {
            for f in 1..2 * n {
                let kf = 2.0 * k(f - 1) * k(f) / (k(f - 1) + k(f));
                flux[f] = -kf * (temp[f] - temp[f - 1]) / dx;
            }
            for (i, ti) in temp.iter_mut().enumerate() {
                *ti += dt / (cap(i) * dx) * (flux[i] - flux[i + 1]);
            }
            if step == steps / 4 {
                halfway = interface(&temp);
            }
        }
        let end = interface(&temp);
        let span = t1 - t2;
        assert!((end - tc).abs() < 2e-3 * span, "interface {end} vs {tc}");
        assert!(
            (halfway - tc).abs() < 2e-3 * span,
            "interface {halfway} vs {tc}"
        );
        // The conductivity-weighted mean (380 K) is clearly excluded.
        assert!((end - (k1 * t1 + k2 * t2) / (k1 + k2)).abs() > 5e-2 * span);
    }
}
