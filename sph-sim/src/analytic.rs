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
//! | heat | [`heat_sine_mode`], [`heat_sine_decay_rate`], [`heat_gaussian`], [`heat_gaussian_content`], [`thermal_effusivity`], [`contact_temperature`] |
//!
//! The steady channel flows of generalised-Newtonian fluids (power law, Cross, Bingham, ...)
//! are solved for any `sph_rheology::ViscosityModel` by `sph_rheology::channel`, next to the
//! laws themselves.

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
