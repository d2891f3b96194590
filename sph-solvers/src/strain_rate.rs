//! The velocity gradient and the shear rate per particle, for shear-dependent viscosity.

use rayon::prelude::*;
use sph_kernels::math::{Matrix, Real, Vector};

use crate::parallel::CHUNK;
use crate::{FluidParticles, StepContext, WallFriction};

/// `a b^T`.
#[inline(always)]
fn outer(a: Vector, b: Vector) -> Matrix {
    Matrix::from_cols(a * b.x, a * b.y, a * b.z)
}

/// Below this determinant the gradient correction matrix of a particle is taken as singular (a
/// particle with few neighbours, at a free surface or isolated) and the uncorrected sum is used.
pub const MIN_CORRECTION_DETERMINANT: Real = 1.0e-3;

/// Velocity gradient with corrected kernel gradients (Bonet & Lok 1999):
///
/// `J_i = L_i^-1 sum_j V_j grad W_ij (v_j - v_i)^T`, `L_i = sum_j V_j grad W_ij (x_j - x_i)^T`
///
/// so that `J_i[b][a] = d v_a / d x_b` is exact for every linear velocity field, at walls as
/// well as in the bulk, whatever the particle arrangement. The sums run over the fluid
/// neighbours (`V_j = m_j / rho_j`), the mirror images of fluid particles across container faces
/// (with the image velocity of `wall`: `2 v_wall - v` for no-slip, the mirrored velocity for
/// slip) and the boundary particles of obstacles (volume `V_b`; at their wall velocity with
/// no-slip walls, at the particle's own velocity with slip walls, so they shape `L_i` without
/// shearing the fluid). Where `det L_i` is below [`MIN_CORRECTION_DETERMINANT`] the uncorrected
/// sum is used.
pub fn velocity_gradient(
    fluid: &FluidParticles,
    ctx: &StepContext,
    wall: WallFriction,
    i: usize,
) -> Matrix {
    corrected_velocity_gradient(fluid, ctx, wall, i).0
}

/// [`velocity_gradient`] with the correction it applied: `(J_i, L_i^-1)`, or `(S_i, I)` where
/// `L_i` is singular. `L_i^-1 grad W_ij` is particle `i`'s corrected kernel gradient, exact for
/// linear fields over the same neighbours (fluid, mirror images, boundary particles), which the
/// stress-divergence viscosity needs for its pair forces.
pub fn corrected_velocity_gradient(
    fluid: &FluidParticles,
    ctx: &StepContext,
    wall: WallFriction,
    i: usize,
) -> (Matrix, Matrix) {
    let nb = ctx.neighborhood;
    let no_slip = wall == WallFriction::NoSlip;
    let (x, v, m, rho) = (
        &fluid.position,
        &fluid.velocity,
        &fluid.mass,
        &fluid.density,
    );
    let vi = v[i];
    let mut l = Matrix::ZERO;
    let mut s = Matrix::ZERO;
    let mut add = |volume: Real, xji: Vector, vji: Vector, g: Vector| {
        let vg = volume * g;
        l += outer(vg, xji);
        s += outer(vg, vji);
    };
    ctx.fluid_pairs(i, x, |p| {
        let j = p.index;
        add(m[j] / rho[j], -p.separation, v[j] - vi, p.grad);
    });
    ctx.ghost_pairs(i, x, |p, src| {
        let image = if no_slip {
            nb.ghosts.no_slip_image(p.index, v[src])
        } else {
            nb.ghosts.mirror(p.index, v[src])
        };
        add(m[src] / rho[src], -p.separation, image - vi, p.grad);
    });
    let (vb, vol) = (&ctx.boundary.velocity, &ctx.boundary.volume);
    ctx.boundary_pairs(i, x, |p| {
        let b = p.index;
        let vbi = if no_slip { vb[b] - vi } else { Vector::ZERO };
        add(vol[b], -p.separation, vbi, p.grad);
    });
    let det = l.determinant();
    if det.is_finite() && det > MIN_CORRECTION_DETERMINANT {
        let b = l.inverse();
        (b * s, b)
    } else {
        (s, Matrix::IDENTITY)
    }
}

/// The shear rate `sqrt(0.5 D:D)` of the strain-rate tensor `D = J + J^T`.
#[inline]
pub fn shear_rate_of(gradient: &Matrix) -> Real {
    let d = *gradient + gradient.transpose();
    let dd = d.x_axis.length_squared() + d.y_axis.length_squared() + d.z_axis.length_squared();
    (0.5 * dd).sqrt()
}

/// Fills `out[i]` with the shear rate of every fluid particle (1/s), from the corrected velocity
/// gradient of [`velocity_gradient`]. Parallel; each value depends only on its own particle's
/// sums, so the result does not depend on the thread count.
pub fn compute_shear_rates(
    fluid: &FluidParticles,
    ctx: &StepContext,
    wall: WallFriction,
    out: &mut [Real],
) {
    out.par_chunks_mut(CHUNK)
        .enumerate()
        .for_each(|(chunk, rates)| {
            for (k, rate) in rates.iter_mut().enumerate() {
                let i = chunk * CHUNK + k;
                *rate = shear_rate_of(&velocity_gradient(fluid, ctx, wall, i));
            }
        });
}

/// The corrected velocity gradients of every fluid particle at one set of velocities, with the
/// corrections they applied ([`corrected_velocity_gradient`]), kept so that a step computes
/// them once: the `strain-rate` stage fills them for the shear rates, and
/// [`crate::StressViscosity`] reads them through [`StepContext::velocity_gradients`] instead
/// of summing them again. Empty until [`Self::compute`]; [`Self::clear`] marks them stale.
#[derive(Debug, Clone, Default)]
pub struct VelocityGradients {
    /// The wall condition they were computed with (`None`: empty).
    wall: Option<WallFriction>,
    /// `G_i = J_i^T`, the transpose of [`velocity_gradient`]'s `J_i`:
    /// `G_i[a][b] = d v_a / d x_b`.
    gradient: Vec<Matrix>,
    /// `L_i^-1`, or the identity where `L_i` is singular.
    correction: Vec<Matrix>,
}

impl VelocityGradients {
    /// Computes the gradients of every fluid particle of `fluid` with wall friction `wall`.
    /// Parallel; each value depends only on its own particle's sums, so the result does not
    /// depend on the thread count.
    pub fn compute(&mut self, fluid: &FluidParticles, ctx: &StepContext, wall: WallFriction) {
        let n = fluid.len();
        self.gradient.resize(n, Matrix::ZERO);
        self.correction.resize(n, Matrix::ZERO);
        self.gradient
            .par_chunks_mut(CHUNK)
            .zip(self.correction.par_chunks_mut(CHUNK))
            .enumerate()
            .for_each(|(chunk, (gs, bs))| {
                for (k, (g, b)) in gs.iter_mut().zip(bs).enumerate() {
                    let (j, correction) =
                        corrected_velocity_gradient(fluid, ctx, wall, chunk * CHUNK + k);
                    (*g, *b) = (j.transpose(), correction);
                }
            });
        self.wall = Some(wall);
    }

    /// Marks the gradients stale (empty); their storage is kept for the next
    /// [`Self::compute`].
    pub fn clear(&mut self) {
        self.wall = None;
    }

    /// Whether no gradients are held.
    pub fn is_empty(&self) -> bool {
        self.wall.is_none()
    }

    /// `(G_i, L_i^-1)` of every particle (`G_i[a][b] = d v_a / d x_b`, the transpose of
    /// [`velocity_gradient`]), if they were computed for `particles` particles with wall
    /// friction `wall`.
    pub fn get(&self, wall: WallFriction, particles: usize) -> Option<(&[Matrix], &[Matrix])> {
        (self.wall == Some(wall) && self.gradient.len() == particles)
            .then_some((&self.gradient[..], &self.correction[..]))
    }

    /// `(G_i, L_i^-1)` of every particle as last computed (empty slices before the first
    /// [`Self::compute`]).
    pub(crate) fn arrays(&self) -> (&[Matrix], &[Matrix]) {
        (&self.gradient, &self.correction)
    }

    /// Fills `out[i]` with the shear rate of particle `i` (1/s), the same values as
    /// [`compute_shear_rates`] (`D = G + G^T` is the same sum as `J + J^T`). Nothing is
    /// written while the gradients are empty.
    pub fn shear_rates(&self, out: &mut [Real]) {
        if self.is_empty() {
            return;
        }
        out.par_iter_mut()
            .zip(self.gradient.par_iter())
            .with_min_len(CHUNK)
            .for_each(|(rate, g)| *rate = shear_rate_of(g));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn simple_shear_has_its_rate() {
        // u = g y: D has two entries g, sqrt(0.5 * 2 g^2) = g.
        let g = 3.5;
        let j = Matrix::from_cols(Vector::ZERO, Vector::new(g, 0.0, 0.0), Vector::ZERO);
        // Either orientation of the gradient gives the same symmetric D.
        assert!((shear_rate_of(&j) - g).abs() < 1e-12);
        assert!((shear_rate_of(&j.transpose()) - g).abs() < 1e-12);
    }

    #[test]
    fn rigid_rotation_has_no_shear() {
        let w = Vector::new(0.3, -1.2, 0.7);
        // J = skew(w) is antisymmetric: D = 0.
        let j = Matrix::from_cols(
            Vector::new(0.0, w.z, -w.y),
            Vector::new(-w.z, 0.0, w.x),
            Vector::new(w.y, -w.x, 0.0),
        );
        assert!(shear_rate_of(&j) < 1e-15);
    }

    #[test]
    fn uniaxial_extension_has_the_invariant_rate() {
        // v = e (x, -y/2, -z/2): D = diag(2e, -e, -e), sqrt(0.5 (4 + 1 + 1) e^2) = sqrt(3) e.
        let e = 0.8;
        let j = Matrix::from_diagonal(Vector::new(e, -0.5 * e, -0.5 * e));
        assert!((shear_rate_of(&j) - 3.0_f64.sqrt() as Real * e).abs() < 1e-12);
    }
}
