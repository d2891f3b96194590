//! The viscous force as the divergence of the stress `2 mu D`, built from corrected velocity
//! gradients, in the pair form that conserves linear and angular momentum (Bonet & Lok 1999).

use rayon::prelude::*;
use sph_kernels::math::{Matrix, Real, Vector};

use super::{DiagonalBound, WallFriction};
use crate::parallel::CHUNK;
use crate::strain_rate::{MIN_CORRECTION_DETERMINANT, VelocityGradients};
use crate::{FluidParticles, ForceReport, NonPressureForce, SolverError, StepContext};

/// Explicit viscosity as the divergence of the viscous stress:
///
/// `a_i += (1 / rho_i) sum_j V_j (P_i + P_j) grad W_ij + a_i^hg`, `P_i = tau_i B_i`,
/// `tau_i = mu_i (G_i + G_i^T)`, `mu_i = rho_i nu_i`,
///
/// where `G_i` is the corrected velocity gradient of [`crate::strain_rate`] and `B_i = L_i^-1`
/// the correction it applied (so `B_i grad W_ij` is exact for linear fields). Each pair's forces
/// on `i` and `j` are opposite (linear momentum), and because `sum_j V_j B_i grad W_ij x_ji^T`
/// is the identity and `tau_i` is symmetric, the torques of the pairs cancel too: angular
/// momentum is conserved to round-off however the viscosity varies from particle to particle,
/// which the Laplacian of [`super::ExplicitViscosity`] does only on a symmetric lattice. On a
/// lattice the operator is exact for quadratic velocity fields without any normalisation.
///
/// **Hourglass stabilisation.** A field that alternates from one particle row to the next has
/// no corrected gradient, so the stress divergence does not see it; in a channel the body force
/// feeds such a mode and it grows. `a_i^hg` damps what the gradients do not explain: with
/// `r_ij = v_ij - (G_i + G_j) x_ij / 2` (zero for linear and quadratic fields),
///
/// `a_i^hg = 2 (d + 2) beta sum_j nu_ij (m_j / rho_ij) (r_ij . x_ij) / (|x_ij|^2 + eta^2) grad W_ij`
///
/// over fluid neighbours (`nu_ij` the arithmetic mean, `rho_ij` the mean density,
/// `beta` = [`Self::stabilization`]): the central form of the Laplacian applied to that residual.
/// Its pair forces lie along `x_ij`, so it conserves both momenta as well.
///
/// Walls:
/// - beyond a no-slip face (mirror images of fluid particles) and at boundary particles of
///   obstacles, the stress is the fluid's, extended linearly from particle `i`:
///   `tau_i + (x_b - x_i) . grad tau_i`, with `grad tau_i` the corrected gradient over the
///   fluid neighbours alone (exact for a linear stress field, as in Poiseuille flow), times
///   `B_i`. The wall enters through the velocity gradient, whose images carry the wall velocity.
///   Reflecting the source's stress instead (an even extension, with a kink at the face) leaves
///   the Poiseuille profile 8% off at 20 particles across;
/// - across a slip face the image carries the reflected stress `M tau_src M` of its source
///   (`M` the reflection), whose shear vanishes at the face; slip walls take no part at
///   obstacles.
///
/// Angular momentum is exact where `L_i` can be inverted (see
/// [`crate::strain_rate::MIN_CORRECTION_DETERMINANT`]) and no wall acts.
///
/// Time step: the operator's largest eigenvalue is bounded by `eigenvalue_ratio` times the
/// largest `a_i D_i + 2 (d + 2) beta E_i`, where `D_i = sum_j 2 max(nu_i, nu_j) k_ij` is the
/// diagonal of Morris's Laplacian on the same particles (images and boundary particles
/// included), `k_ij = (m_j / rho_ij) (-x_ij . grad W_ij) / (|x_ij|^2 + eta^2)`,
/// `a_i = max(1, |B_i|_F / sqrt(3))` the amplification of the correction and
/// `E_i = sum_j nu_ij k_ij` the stabilisation's diagonal, and the step is
/// `cfl * 2 / (eigenvalue_ratio * max_i (a_i D_i + 2 (d + 2) beta E_i))`.
#[derive(Debug, Clone)]
pub struct StressViscosity {
    /// Wall coupling.
    pub wall: WallFriction,
    /// `lambda_max / max_i (a_i D_i + 2 (d + 2) beta E_i)` assumed by the time-step bound.
    pub eigenvalue_ratio: Real,
    /// `eta^2 = eta_factor (h/2)^2` regularises the denominator of `D_i` (0.01).
    pub eta_factor: Real,
    /// Strength `beta` of the hourglass stabilisation (see the type's documentation); 0 turns
    /// it off.
    pub stabilization: Real,
    /// Fraction of the stability limit `2 / lambda_max` the time step may use.
    pub cfl: Real,
    /// The largest viscosity any particle can reach (m^2/s), as for
    /// [`super::ExplicitViscosity::viscosity_ceiling`].
    pub viscosity_ceiling: Option<Real>,
    /// The corrected velocity gradients `G_i` and corrections `B_i` of the last call that
    /// summed them itself (no earlier stage of its step had).
    gradients: VelocityGradients,
    /// Per particle of the last call: `P_i = tau_i B_i`.
    product: Vec<Matrix>,
    /// Largest diagonal of the last call, with unit viscosity too.
    bound: DiagonalBound,
}

impl StressViscosity {
    /// Largest eigenvalue over the largest diagonal `a_i D_i + 2 (d + 2) beta E_i` assumed by
    /// default. Measured by power iteration at the default stabilisation (`cargo test -p sph-sim
    /// --test solvers stress`): 0.39 on the cubic lattice at a support of 2 spacings, 0.47 to
    /// 0.59 on particles jittered by 0.2 to 0.5 spacings, 0.38 and 0.32 at supports of 2.5 and
    /// 3 spacings; the test keeps it below 0.9 of this value. Without the amplification `a_i`
    /// the ratio grows with the disorder (to 2.0 at a jitter of 0.5 spacings, without the
    /// stabilisation). On the lattice the step is then about that of the Laplacian's bound.
    pub const EIGENVALUE_RATIO: Real = 0.7;

    /// Default strength of the hourglass stabilisation. In a probe of the Poiseuille channel at
    /// 20 particles across (WCSPH), without it the alternating row mode grows by about half
    /// every quarter of a viscous time from one viscous time on (profile error 0.36% at 1 s,
    /// 5.9% at 3 s); with 0.1 the error stays at 0.34% to 3 s, with 0.2 at 0.34-0.35% to 6 s.
    /// 0.2 leaves a margin for disordered particles; larger values shorten the step.
    pub const STABILIZATION: Real = 0.2;

    /// The operator with wall coupling `wall`, [`Self::EIGENVALUE_RATIO`], `eta_factor = 0.01`,
    /// `cfl = 0.8`.
    pub fn new(wall: WallFriction) -> Self {
        Self {
            wall,
            eigenvalue_ratio: Self::EIGENVALUE_RATIO,
            stabilization: Self::STABILIZATION,
            eta_factor: 0.01,
            cfl: 0.8,
            viscosity_ceiling: None,
            gradients: VelocityGradients::default(),
            product: Vec::new(),
            bound: DiagonalBound::default(),
        }
    }

    /// Largest `a_i D_i + 2 (d + 2) beta E_i` of the last call (1/s), the diagonal the time
    /// step is bounded with.
    pub fn largest_diagonal(&self) -> Real {
        self.bound.largest
    }
}

/// `|B|_F / sqrt(3)`: 1 for the identity.
#[inline(always)]
fn frobenius(b: &Matrix) -> Real {
    ((b.x_axis.length_squared() + b.y_axis.length_squared() + b.z_axis.length_squared()) / 3.0)
        .sqrt()
}

/// The stress of a fluid particle and its gradient over its fluid neighbours, to extend the
/// stress field across a wall.
struct StressExtension {
    stress: Matrix,
    /// `d tau / d x_c` for `c` = 0, 1, 2.
    gradient: [Matrix; 3],
}

impl StressExtension {
    /// At fluid particle `i`: `d tau / d x_c = sum_j V_j (tau_j - tau_i) (B_f grad W_ij)_c` over
    /// the fluid neighbours, `B_f` the correction of those neighbours alone (exact for a
    /// linear stress field on the one-sided neighbourhood of a wall); zero where it is
    /// singular.
    fn at(
        i: usize,
        x: &[Vector],
        m: &[Real],
        rho: &[Real],
        nu: &[Real],
        grad_v: &[Matrix],
        ctx: &StepContext,
    ) -> Self {
        let tau = |k: usize| stress(rho[k] * nu[k], &grad_v[k]);
        let ti = tau(i);
        let mut l = Matrix::ZERO;
        let mut sums = [Matrix::ZERO; 3];
        ctx.fluid_pairs(i, x, |p| {
            let j = p.index;
            let vg = (m[j] / rho[j]) * p.grad;
            // `V_j grad W_ij x_ji^T`.
            let xji = -p.separation;
            l += Matrix::from_cols(vg * xji.x, vg * xji.y, vg * xji.z);
            let dt = tau(j) - ti;
            for (c, sum) in sums.iter_mut().enumerate() {
                *sum += vg[c] * dt;
            }
        });
        let det = l.determinant();
        let gradient = if det.is_finite() && det > MIN_CORRECTION_DETERMINANT {
            // Corrected gradient: (B_f g)_c = sum_e B_f[c][e] g_e.
            let b = l.inverse();
            let mut out = [Matrix::ZERO; 3];
            for (c, o) in out.iter_mut().enumerate() {
                for (e, sum) in sums.iter().enumerate() {
                    *o += b.col(e)[c] * *sum;
                }
            }
            out
        } else {
            [Matrix::ZERO; 3]
        };
        Self {
            stress: ti,
            gradient,
        }
    }

    /// The extended stress at offset `d` from the particle.
    #[inline(always)]
    fn at_offset(&self, d: Vector) -> Matrix {
        self.stress + d.x * self.gradient[0] + d.y * self.gradient[1] + d.z * self.gradient[2]
    }
}

/// The symmetric stress `mu (G + G^T)`.
#[inline(always)]
fn stress(mu: Real, g: &Matrix) -> Matrix {
    mu * (*g + g.transpose())
}

impl NonPressureForce for StressViscosity {
    fn name(&self) -> &'static str {
        "stress"
    }

    fn reads(&self) -> Vec<&str> {
        vec!["position", "velocity", "mass", "density", "viscosity"]
    }

    fn add_acceleration(
        &mut self,
        fluid: &mut FluidParticles,
        ctx: &StepContext,
    ) -> Result<ForceReport, SolverError> {
        let n = fluid.len();
        if fluid.viscosity.iter().all(|&v| v == 0.0) {
            self.bound = DiagonalBound::default();
            return Ok(ForceReport::default());
        }
        let wall = self.wall;
        // The gradients of this step's velocities, where the strain-rate stage has already
        // summed them with the same wall condition (the same values as summing them here).
        let (grad_v, corr) = match ctx.velocity_gradients.and_then(|g| g.get(wall, n)) {
            Some(arrays) => arrays,
            None => {
                self.gradients.compute(fluid, ctx, wall);
                self.gradients.arrays()
            }
        };
        self.product.resize(n, Matrix::ZERO);
        {
            let (rho, nu) = (&fluid.density, &fluid.viscosity);
            self.product
                .par_iter_mut()
                .with_min_len(CHUNK)
                .enumerate()
                .for_each(|(i, p)| *p = stress(rho[i] * nu[i], &grad_v[i]) * corr[i]);
        }
        let geometric = self.viscosity_ceiling.is_some();
        let nb = ctx.neighborhood;
        let h = 0.5 * nb.support_radius;
        let eta2 = self.eta_factor * h * h;
        let no_slip = wall == WallFriction::NoSlip;
        let per = nb.periodicity;
        let ghosts = &nb.ghosts;
        let (x, m, rho, nu) = (
            &fluid.position,
            &fluid.mass,
            &fluid.density,
            &fluid.viscosity,
        );
        let (xb, vol) = (&ctx.boundary.position, &ctx.boundary.volume);
        let v = &fluid.velocity;
        let beta = self.stabilization;
        let prod = &self.product;
        let diagonals: Vec<(Real, Real)> = fluid
            .acceleration
            .par_chunks_mut(CHUNK)
            .enumerate()
            .map(|(chunk, acc)| {
                let mut largest: Real = 0.0;
                let mut largest_geometric: Real = 0.0;
                for (k, a) in acc.iter_mut().enumerate() {
                    let i = chunk * CHUNK + k;
                    let (xi, rhoi, nui, pi) = (x[i], rho[i], nu[i], prod[i]);
                    let mut sum = Vector::ZERO;
                    let mut diagonal = 0.0;
                    let mut unit_diagonal = 0.0;
                    let mut stab = Vector::ZERO;
                    let mut stab_diagonal = 0.0;
                    let mut unit_stab_diagonal = 0.0;
                    ctx.for_fluid(i, |j, _, g| {
                        sum += (m[j] / rho[j]) * ((pi + prod[j]) * g);
                        let xij = per.separation(xi, x[j]);
                        let vij = (2.0 * m[j] / (rhoi + rho[j])) / (xij.length_squared() + eta2);
                        let nuij = 0.5 * (nui + nu[j]);
                        if beta > 0.0 {
                            // The part of v_ij that the mean gradient does not explain.
                            let r = (v[i] - v[j]) - 0.5 * ((grad_v[i] + grad_v[j]) * xij);
                            stab += (nuij * vij * r.dot(xij)) * g;
                        }
                        let kij = vij * (-xij.dot(g));
                        diagonal += 2.0 * nui.max(nu[j]) * kij;
                        stab_diagonal += nuij * kij;
                        unit_diagonal += 2.0 * kij;
                        unit_stab_diagonal += kij;
                    });
                    // The stress beyond a no-slip wall: the fluid's stress extended linearly
                    // from particle `i`, with its gradient over the fluid neighbours.
                    let mut extension: Option<StressExtension> = None;
                    let mut extended = |d: Vector| {
                        extension
                            .get_or_insert_with(|| {
                                StressExtension::at(i, x, m, rho, nu, grad_v, ctx)
                            })
                            .at_offset(d)
                            * corr[i]
                    };
                    ctx.for_ghost(i, |gh, s, _, g| {
                        let xig = per.separation(xi, ghosts.position[gh]);
                        let pg = if no_slip {
                            extended(-xig)
                        } else {
                            let mirror = Matrix::from_diagonal(ghosts.mirror(gh, Vector::ONE));
                            mirror * prod[s] * mirror
                        };
                        sum += (m[s] / rho[s]) * ((pi + pg) * g);
                        let twice = if s == i { 2.0 } else { 1.0 };
                        let kig = twice * 2.0 * (2.0 * m[s] / (rhoi + rho[s])) * (-xig.dot(g))
                            / (xig.length_squared() + eta2);
                        diagonal += nui.max(nu[s]) * kig;
                        unit_diagonal += kig;
                    });
                    if no_slip {
                        ctx.for_boundary(i, |b, _, g| {
                            let xib = per.separation(xi, xb[b]);
                            sum += vol[b] * ((pi + extended(-xib)) * g);
                            let kib = 2.0 * vol[b] * (-xib.dot(g)) / (xib.length_squared() + eta2);
                            diagonal += nui * kib;
                            unit_diagonal += kib;
                        });
                    }
                    *a += sum / rhoi + (2.0 * (3.0 + 2.0) * beta) * stab;
                    // Where the correction amplifies gradients (disordered or sparse
                    // neighbours), the eigenvalues grow with it.
                    let amplification = frobenius(&corr[i]).max(1.0);
                    let diagonal = diagonal * amplification + 10.0 * beta * stab_diagonal;
                    let unit_diagonal =
                        unit_diagonal * amplification + 10.0 * beta * unit_stab_diagonal;
                    largest = largest.max(diagonal);
                    if geometric {
                        largest_geometric = largest_geometric.max(unit_diagonal);
                    }
                }
                (largest, largest_geometric)
            })
            .collect();
        self.bound = DiagonalBound::of(diagonals);
        Ok(ForceReport::default())
    }

    fn max_time_step(&self, _fluid: &FluidParticles, _particle_radius: Real) -> Option<Real> {
        self.bound
            .time_step(self.viscosity_ceiling, self.cfl, self.eigenvalue_ratio)
    }
}
