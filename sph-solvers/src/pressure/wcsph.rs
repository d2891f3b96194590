//! Weakly compressible SPH (Becker & Teschner 2007) with the Tait equation of state.

use rayon::prelude::*;
use sph_kernels::math::{Real, Vector};

use super::{PressureSolver, SolveReport, boundary_force, check_finite, ghost_body_pressure};
use crate::parallel::CHUNK;
use crate::{FluidParticles, SolverError, StepContext};

/// Parameters of [`Wcsph`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WcsphParams {
    /// Numerical speed of sound `c_s` (m/s), about ten times the largest expected flow speed.
    pub speed_of_sound: Real,
    /// Tait exponent (7 for water).
    pub exponent: Real,
    /// Acoustic CFL factor: `dt <= cfl * 2r / c_s`.
    pub acoustic_cfl: Real,
    /// `M` of `sph_kernels::LatticeSums::gradient_normalization`: the pressure force is
    /// divided by it, so that a linear pressure field on the particle lattice exerts exactly
    /// its gradient and a fluid at rest takes the hydrostatic pressure (1 = the plain SPH
    /// force).
    pub gradient_normalization: Real,
    /// Whether the pressure is clamped at zero (a free surface). Off in a domain the fluid
    /// fills (see `DfsphParams::enclosed`), where only pressure differences act: the state
    /// equation's pressures are then shifted so that the least is zero, the fluid's pressure
    /// level being free there (a uniform background pressure, which keeps the fluid out of
    /// tension).
    pub clamp: bool,
    /// With `clamp` off: whether the pressures are shifted so that the least is zero (on by
    /// default). Off when a [`crate::TransportVelocity`] shift keeps the particles evenly
    /// spread instead: the shift does so without acting on the velocities, where a uniform
    /// pressure in the momentum equation damps the flow wherever the spacing is uneven.
    pub lift_to_zero: bool,
    /// With `clamp` off and `lift_to_zero` on: a background `kappa_b = p_b / rho0` (m^2/s^2)
    /// added to every pressure in the force, `p_i + rho0_i kappa_b`, and not to the pressures
    /// reported (see `DfsphParams::background`; 0 for none).
    pub background: Real,
}

impl Default for WcsphParams {
    fn default() -> Self {
        Self {
            speed_of_sound: 30.0,
            exponent: 7.0,
            acoustic_cfl: 0.4,
            gradient_normalization: 1.0,
            clamp: true,
            lift_to_zero: true,
            background: 0.0,
        }
    }
}

/// WCSPH: `p_i = rho0 c_s^2 / 7 ((rho_i / rho0)^7 - 1)`, clamped at zero (MODEL.md section 6),
/// and with `k = p / rho^2`
///
/// `a_i = - sum_j m_j (k_i + k_j) grad W_ij - sum_g m_s (k_i + k_s + b_g) grad W_ig
///        - sum_b psi_b 2 k_i grad W_ib`:
///
/// fluid neighbours `j`; mirror images `g` of particles `s` across container faces, whose
/// pressure is their source's plus the hydrostatic difference `b_g` (see `ghost_body_pressure`);
/// boundary particles `b` of obstacles, whose pressure is mirrored from the fluid particle
/// (`p_b = p_i`, Akinci et al. 2012), so that a uniform pressure exerts no force next to them.
#[derive(Debug, Clone)]
pub struct Wcsph {
    params: WcsphParams,
    /// `p_i / rho_i^2` of the step.
    p_over_rho2: Vec<Real>,
    /// Hydrostatic part of the mirror images' pressure coefficients.
    ghost_body: Vec<Real>,
    boundary_force: Vector,
}

impl Wcsph {
    /// A solver with the given parameters.
    pub fn new(params: WcsphParams) -> Result<Self, SolverError> {
        let positive = crate::error::require_positive;
        positive("speed_of_sound", params.speed_of_sound)?;
        positive("exponent", params.exponent)?;
        positive("acoustic_cfl", params.acoustic_cfl)?;
        positive("gradient_normalization", params.gradient_normalization)?;
        crate::error::require_non_negative("background", params.background)?;
        Ok(Self {
            params,
            p_over_rho2: Vec::new(),
            ghost_body: Vec::new(),
            boundary_force: Vector::ZERO,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &WcsphParams {
        &self.params
    }
}

impl PressureSolver for Wcsph {
    fn name(&self) -> &'static str {
        "wcsph"
    }

    fn correct_divergence(
        &mut self,
        fluid: &mut FluidParticles,
        _ctx: &StepContext,
    ) -> Result<SolveReport, SolverError> {
        let c2 = self.params.speed_of_sound * self.params.speed_of_sound;
        let gamma = self.params.exponent;
        let (density, rest) = (&fluid.density, &fluid.rest_density);
        let clamp = self.params.clamp;
        fluid
            .pressure
            .par_iter_mut()
            .with_min_len(CHUNK)
            .enumerate()
            .for_each(|(i, p)| {
                let b = rest[i] * c2 / gamma;
                let p_eos = b * ((density[i] / rest[i]).powf(gamma) - 1.0);
                *p = if clamp { p_eos.max(0.0) } else { p_eos };
            });
        check_finite("pressure", &fluid.pressure, &fluid.id)?;
        if !self.params.clamp && self.params.lift_to_zero {
            let lowest = fluid
                .pressure
                .par_iter()
                .with_min_len(CHUNK)
                .copied()
                .reduce(|| Real::INFINITY, Real::min);
            if lowest < 0.0 {
                fluid
                    .pressure
                    .par_iter_mut()
                    .with_min_len(CHUNK)
                    .for_each(|p| *p -= lowest);
            }
        }
        super::fit(&mut self.p_over_rho2, fluid.len());
        let background = if !self.params.clamp && self.params.lift_to_zero {
            self.params.background
        } else {
            0.0
        };
        let (p, rho) = (&fluid.pressure, &fluid.density);
        self.p_over_rho2
            .par_iter_mut()
            .with_min_len(CHUNK)
            .enumerate()
            .for_each(|(i, k)| *k = (p[i] + rest[i] * background) / (rho[i] * rho[i]));
        Ok(SolveReport::default())
    }

    fn correct_density(
        &mut self,
        fluid: &mut FluidParticles,
        ctx: &StepContext,
    ) -> Result<SolveReport, SolverError> {
        let dt = ctx.dt / self.params.gradient_normalization;
        let k = &self.p_over_rho2;
        ghost_body_pressure(fluid, ctx, |s| k[s], &mut self.ghost_body);
        let body = &self.ghost_body;
        let (mass, rest, volume) = (&fluid.mass, &fluid.rest_density, &ctx.boundary.volume);
        fluid
            .velocity
            .par_iter_mut()
            .with_min_len(CHUNK)
            .enumerate()
            .for_each(|(i, v)| {
                let mut a = Vector::ZERO;
                ctx.for_fluid(i, |j, _, g| a -= mass[j] * (k[i] + k[j]) * g);
                ctx.for_ghost(i, |gh, s, _, g| a -= mass[s] * (k[i] + k[s] + body[gh]) * g);
                let mut gb = Vector::ZERO;
                ctx.for_boundary(i, |b, _, g| gb += volume[b] * g);
                // Boundary pressure mirrored from the fluid particle: k_i + k_b = 2 k_i.
                a -= 2.0 * rest[i] * k[i] * gb;
                *v += dt * a;
            });
        self.boundary_force =
            boundary_force(fluid, ctx, k, Some(body), 2.0) / self.params.gradient_normalization;
        Ok(SolveReport::default())
    }

    fn max_time_step(&self, particle_radius: Real) -> Option<Real> {
        Some(self.params.acoustic_cfl * 2.0 * particle_radius / self.params.speed_of_sound)
    }

    fn reorder(&mut self, _perm: &[u32]) {
        // No state carried across steps.
    }

    fn boundary_force(&self) -> Vector {
        self.boundary_force
    }
}
