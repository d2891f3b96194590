//! Monaghan's artificial viscosity.

use rayon::prelude::*;
use sph_kernels::math::{Real, Vector};

use super::WallFriction;
use crate::parallel::CHUNK;
use crate::{FluidParticles, ForceReport, NonPressureForce, SolverError, StepContext};

/// Monaghan's (1992) artificial viscosity, the numerical dissipation of classical WCSPH codes
/// (SPHysics, PySPH, DualSPHysics), for any pressure solver:
/// `a_i += sum_j m_j alpha c h mu_ij / rho_ij grad W_ij` with
/// `mu_ij = (v_ij . x_ij) / (|x_ij|^2 + eta^2)` for approaching pairs (`v_ij . x_ij < 0`) and
/// zero otherwise, `rho_ij = (rho_i + rho_j) / 2`, `h` the smoothing length (half the support
/// radius), `c` a speed of sound and `eta^2 = 0.01 h^2`. Mirror images of fluid particles across
/// container faces take part with their mirrored velocity (the wall's kinematics: they damp
/// the approach to a face); boundary particles of obstacles with the wall volume `V_b` in place
/// of `m_j / rho_ij`, with no-slip walls only.
///
/// On approaching pairs it is the Laplacian viscosity of
/// [`ExplicitViscosity`](super::ExplicitViscosity) with `nu = alpha c h / (2 (d + 2))`
/// (d = 3); it leaves separating pairs alone, so it damps
/// compression and wall impact rather than shear. It adds to a physical viscosity solver rather
/// than replacing it.
#[derive(Debug, Clone)]
pub struct ArtificialViscosity {
    /// Dimensionless coefficient `alpha` (0.01 to 0.1 customary).
    pub alpha: Real,
    /// Speed of sound `c` (m/s); for WCSPH the equation of state's.
    pub speed_of_sound: Real,
    /// Wall coupling.
    pub wall: WallFriction,
    /// Viscous CFL factor `c2` in `dt <= c2 r^2 / (8 nu)` with the equivalent `nu` above.
    pub cfl: Real,
    /// Support radius of the last call (0 before the first), for the time-step bound.
    support: Real,
}

impl ArtificialViscosity {
    /// `alpha` and `c` must be positive and finite; no-slip walls, `cfl = 0.4`.
    pub fn new(alpha: Real, speed_of_sound: Real) -> Result<Self, SolverError> {
        crate::error::require_positive("artificial viscosity alpha", alpha)?;
        crate::error::require_positive("artificial viscosity speed of sound", speed_of_sound)?;
        Ok(Self {
            alpha,
            speed_of_sound,
            wall: WallFriction::NoSlip,
            cfl: 0.4,
            support: 0.0,
        })
    }

    /// The Laplacian viscosity that acts like this term on approaching pairs, for support radius
    /// `support` (m^2/s).
    pub fn equivalent_viscosity(&self, support: Real) -> Real {
        self.alpha * self.speed_of_sound * 0.5 * support / (2.0 * (3.0 + 2.0))
    }
}

impl NonPressureForce for ArtificialViscosity {
    fn name(&self) -> &'static str {
        "artificial"
    }

    fn reads(&self) -> Vec<&str> {
        vec!["position", "velocity", "mass", "density"]
    }

    fn add_acceleration(
        &mut self,
        fluid: &mut FluidParticles,
        ctx: &StepContext,
    ) -> Result<ForceReport, SolverError> {
        let nb = ctx.neighborhood;
        self.support = nb.support_radius;
        let h = 0.5 * nb.support_radius;
        let eta2 = 0.01 * h * h;
        let coefficient = self.alpha * self.speed_of_sound * h;
        let no_slip = self.wall == WallFriction::NoSlip;
        let ghosts = &nb.ghosts;
        let (x, v, m, rho) = (
            &fluid.position,
            &fluid.velocity,
            &fluid.mass,
            &fluid.density,
        );
        let (vb, vol) = (&ctx.boundary.velocity, &ctx.boundary.volume);
        fluid
            .acceleration
            .par_iter_mut()
            .with_min_len(CHUNK)
            .enumerate()
            .for_each(|(i, a)| {
                let (vi, rhoi) = (v[i], rho[i]);
                let mut sum = Vector::ZERO;
                ctx.fluid_pairs(i, x, |p| {
                    let (j, xij) = (p.index, p.separation);
                    let vx = (vi - v[j]).dot(xij);
                    if vx < 0.0 {
                        let mu = vx / (xij.length_squared() + eta2);
                        sum += (2.0 * m[j] / (rhoi + rho[j]) * mu) * p.grad;
                    }
                });
                ctx.ghost_pairs(i, x, |p, s| {
                    let xig = p.separation;
                    let vx = (vi - ghosts.mirror(p.index, v[s])).dot(xig);
                    if vx < 0.0 {
                        let mu = vx / (xig.length_squared() + eta2);
                        sum += (2.0 * m[s] / (rhoi + rho[s]) * mu) * p.grad;
                    }
                });
                if no_slip {
                    ctx.boundary_pairs(i, x, |p| {
                        let xib = p.separation;
                        let vx = (vi - vb[p.index]).dot(xib);
                        if vx < 0.0 {
                            let mu = vx / (xib.length_squared() + eta2);
                            sum += (vol[p.index] * mu) * p.grad;
                        }
                    });
                }
                *a += coefficient * sum;
            });
        Ok(ForceReport::default())
    }

    fn max_time_step(&self, _fluid: &FluidParticles, particle_radius: Real) -> Option<Real> {
        // Before the first call the support is not known yet: assume the customary 4 r.
        let support = if self.support > 0.0 {
            self.support
        } else {
            4.0 * particle_radius
        };
        let nu = self.equivalent_viscosity(support);
        Some(self.cfl * particle_radius * particle_radius / (8.0 * nu))
    }
}
