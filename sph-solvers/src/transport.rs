//! The transport-velocity shift of Adami, Hu & Adams (2013): particles are carried by a
//! velocity that differs from the momentum velocity by the acceleration of a uniform background
//! pressure, which pushes them towards even spacing without acting on the flow.

use rayon::prelude::*;

use sph_kernels::math::{Real, Vector};

use crate::context::StepContext;
use crate::error::{SolverError, require_positive};
use crate::fluid::FluidParticles;
use crate::parallel::CHUNK;

/// Moves each fluid particle by `dt^2 a_b,i`, the acceleration of a uniform background pressure
/// `p_b` over one step,
///
/// `a_b,i = -(p_b / m_i) sum_j (V_i^2 + V_j^2) grad W_ij`, with `V = m / rho`,
///
/// so that the particles travel with `v + dt a_b` while the momentum equation sees no background
/// pressure. On an evenly spaced set of particles the sum vanishes; where particles bunch up
/// it pushes them apart. It replaces the uniform lift of an enclosed fluid's pressure, which
/// would act on the velocities and damp the flow wherever the spacing is uneven (Adami et al.
/// 2013; measured on the Taylor-Green vortex in ARCHITECTURE.md).
///
/// Only fluid neighbours take part: the shift is meant for a fluid that fills a periodic domain,
/// where no wall or free surface breaks the sum.
#[derive(Debug, Clone)]
pub struct TransportVelocity {
    background_pressure: Real,
    shift: Vec<Vector>,
}

impl TransportVelocity {
    /// A shift with background pressure `p_b` (Pa), finite and positive.
    pub fn new(background_pressure: Real) -> Result<Self, SolverError> {
        require_positive("background_pressure", background_pressure)?;
        Ok(Self {
            background_pressure,
            shift: Vec::new(),
        })
    }

    /// The background pressure `p_b` (Pa).
    pub fn background_pressure(&self) -> Real {
        self.background_pressure
    }

    /// Shifts the positions of `fluid` by one step's `dt^2 a_b`, wrapped into the periodic box.
    /// The neighbourhood of `ctx` must be the one of the current positions.
    pub fn shift(&mut self, fluid: &mut FluidParticles, ctx: &StepContext) {
        let factor = -ctx.dt * ctx.dt * self.background_pressure;
        let n = fluid.len();
        self.shift.clear();
        self.shift.resize(n, Vector::ZERO);
        {
            let f = &*fluid;
            self.shift
                .par_iter_mut()
                .with_min_len(CHUNK)
                .enumerate()
                .for_each(|(i, shift)| {
                    let vi = f.mass[i] / f.density[i];
                    let mut sum = Vector::ZERO;
                    ctx.for_fluid(i, |j, _, grad| {
                        let vj = f.mass[j] / f.density[j];
                        sum += (vi * vi + vj * vj) * grad;
                    });
                    *shift = factor / f.mass[i] * sum;
                });
        }
        let per = ctx.neighborhood.periodicity;
        fluid
            .position
            .par_iter_mut()
            .zip(self.shift.par_iter())
            .with_min_len(CHUNK)
            .for_each(|(x, d)| *x = per.wrap(*x + *d));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Neighborhood;
    use sph_boundary::BoundaryParticles;
    use sph_kernels::math::vector;
    use sph_kernels::{Kernel, WendlandC2};
    use sph_neighbors::{Periodicity, self_neighbors};

    /// A periodic 6 x 6 x 6 lattice of water at spacing `dx`, particle 0 moved by `offset`,
    /// shifted once; returns the positions before and after.
    fn shifted(offset: Vector) -> (Vec<Vector>, Vec<Vector>) {
        let (dx, rho0) = (0.1, 1000.0);
        let mut fluid = FluidParticles::default();
        for k in 0..216u32 {
            let x = vector((k % 6) as Real, (k / 6 % 6) as Real, (k / 36) as Real) * dx;
            fluid.push(k, 0, x, Vector::ZERO, rho0 * dx * dx * dx, rho0, 0.0);
        }
        fluid.position[0] += offset;
        let periodicity =
            Periodicity::new(Vector::splat(-0.05), Vector::splat(0.55), [true; 3]).unwrap();
        let kernel = WendlandC2::new(2.0 * dx).unwrap();
        let mut neighborhood = Neighborhood {
            periodicity,
            fluid: self_neighbors(&fluid.position, kernel.support_radius(), &periodicity).unwrap(),
            ..Neighborhood::default()
        };
        neighborhood.evaluate_kernel(&kernel, &fluid.position, &[]);
        let boundary = BoundaryParticles::default();
        let ctx = StepContext {
            neighborhood: &neighborhood,
            boundary: &boundary,
            dt: 1e-3,
            flow_dt: 1e-3,
            body_force: Vector::ZERO,
            velocity_gradients: None,
        };
        crate::compute_density(&mut fluid, &ctx);
        let before = fluid.position.clone();
        TransportVelocity::new(1.0e5)
            .unwrap()
            .shift(&mut fluid, &ctx);
        (before, fluid.position)
    }

    #[test]
    fn an_even_lattice_stays_and_a_displaced_particle_is_pushed_back() {
        let (before, after) = shifted(Vector::ZERO);
        let moved = before
            .iter()
            .zip(&after)
            .map(|(a, b)| (*a - *b).length())
            .fold(0.0, Real::max);
        assert!(moved < 1e-15, "an even lattice moved by {moved}");
        // Particle 0 moved towards its +x neighbour is pushed back along -x, and that
        // neighbour away along +x.
        let (before, after) = shifted(vector(0.02, 0.0, 0.0));
        let d0 = after[0] - before[0];
        let d1 = after[1] - before[1];
        assert!(d0.x < 0.0 && d1.x > 0.0, "{d0} {d1}");
        assert!(d0.y.abs() < 1e-15 && d0.z.abs() < 1e-15, "{d0}");
    }

    #[test]
    fn the_background_pressure_must_be_positive() {
        for p in [0.0, -1.0, Real::NAN, Real::INFINITY] {
            assert!(TransportVelocity::new(p).is_err(), "{p}");
        }
    }
}
