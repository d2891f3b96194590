//! Divergence-free SPH (Bender & Koschier 2015, 2017).

use rayon::prelude::*;
use sph_kernels::math::{Real, Vector, consts::PI};

use super::{
    PressureSolver, SolveReport, boundary_force, check_finite, fit, ghost_body_pressure,
    reorder_state,
};
use crate::parallel::{CHUNK, deterministic_sum, fill_pairs};
use crate::{FluidParticles, SavedState, SolverError, StateError, StepContext};

/// Fraction of the previous step's pressure the constant-density solve starts from. The warm
/// start acts as memory (an integral term) in the loop between pressure and density: with the
/// full previous pressure, a correction that pushed particles apart in one step is applied again
/// in the next, and a tank at rest rings at the amplitude of the density tolerance (0.1 m/s in
/// the closed hydrostatic tank); half of it forgets such corrections within a few steps.
const WARM_START: Real = 0.5;

/// Parameters of [`Dfsph`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DfsphParams {
    /// Average density error at which the constant-density solver stops, as a fraction of the
    /// rest density (0.0001 = 0.01%). The pressure a solve leaves is accurate to about
    /// `rho0 tolerance (dx / dt)^2` (ARCHITECTURE.md, "DFSPH tolerances, minimum iterations and
    /// warm start").
    pub density_tolerance: Real,
    /// Average `Drho/Dt` at which the divergence-free solver stops, as a fraction of
    /// `rho0 / dt` (0.001 = 0.1%).
    pub divergence_tolerance: Real,
    /// Iterations of the constant-density solver: at least this many. The default 0 stops as
    /// soon as the average error is within tolerance; a forced iteration drags on shear flows
    /// (ARCHITECTURE.md, "DFSPH tolerances, minimum iterations and warm start").
    pub min_density_iterations: usize,
    /// Iterations of the constant-density solver: at most this many.
    pub max_density_iterations: usize,
    /// Iterations of the divergence-free solver: at least this many. The default 0 stops when
    /// the average rate is within tolerance, for the reason given at `min_density_iterations`.
    pub min_divergence_iterations: usize,
    /// Iterations of the divergence-free solver: at most this many.
    pub max_divergence_iterations: usize,
    /// Whether the divergence-free solver runs (Bender & Koschier's algorithm has it; on by
    /// default).
    pub divergence_solve: bool,
    /// Whether the constant-density solve starts from half the previous step's pressure (the
    /// divergence-free solve always starts from zero; ARCHITECTURE.md says why).
    pub warm_start: bool,
    /// Particles with fewer neighbours (fluid, images and boundary) than this fraction of a full
    /// neighbourhood (`4/3 pi h^3 / V_i`) are left out of the divergence-free solve: at the free
    /// surface a particle deficiency makes a zero divergence the wrong target.
    pub divergence_neighbor_fraction: Real,
    /// Relaxation factor `omega` of the projected Jacobi updates
    /// `kappa_i <- max(0, kappa_i + omega alpha_i r_i / dt^2)`. The iteration converges for
    /// `omega < 2 / lambda_max`, `lambda_max` the largest eigenvalue of the diagonally scaled
    /// pressure operator (`sph_kernels::LatticeSums::pressure_eigenvalue`); scenes set
    /// `1.4 / lambda_max`, and the default 0.5 is the cubic spline's at `h = 2 dx`
    /// (ARCHITECTURE.md, "DFSPH relaxation").
    pub relaxation: Real,
    /// Factor from the solver's pressure to the pressure it reports: `M` of
    /// `sph_kernels::LatticeSums::gradient_normalization`. The SPH pressure force of a linear
    /// pressure field is `M` times its exact gradient on the particle lattice (0.950 for
    /// Wendland C2 and 1.020 for the cubic spline at `h = 2 dx`), so the solver balances the
    /// fluid's weight with `1 / M` of the physical pressure; velocities do not depend on this
    /// factor, only the pressures in `FluidParticles::pressure` do.
    pub pressure_scale: Real,
    /// Whether the fluid fills a domain it cannot leave (every axis periodic or walled at both
    /// ends, no free surface). The constraints are then two-sided, `rho_i + dt R_i = rho0_i`
    /// and `R_i = 0`, with their mean taken out (it cannot be corrected: the fluid's volume is
    /// fixed), so that expansion is corrected as well as compression, as a sealed box or a
    /// periodic flow needs. The pressure level is free there; each solve sets its least
    /// pressure to `background` (see there). Elsewhere the pressure is clamped at zero and only
    /// compression is corrected, which lets a free surface open up.
    pub enclosed: bool,
    /// Background `kappa_b = p_b / rho0` (m^2/s^2) under the least pressure of an enclosed
    /// fluid's constant-density solve (0 for none; unused unless `enclosed`). The solve's
    /// forces carry `p_b` everywhere, which acts only where the particles are unevenly spaced
    /// and gives the particle arrangement a stiffness that a region at zero pressure lacks: a
    /// sealed, filled tank under gravity whose least pressure is zero (under the lid) grows a
    /// mode there from round-off, which `p_b = rho0 |g| h` removes (ARCHITECTURE.md, "The
    /// pressure level of a sealed tank"). Reported pressures are measured from it: their
    /// least is zero.
    pub background: Real,
}

impl Default for DfsphParams {
    fn default() -> Self {
        Self {
            density_tolerance: 0.0001,
            divergence_tolerance: 0.001,
            min_density_iterations: 0,
            max_density_iterations: 100,
            min_divergence_iterations: 0,
            max_divergence_iterations: 100,
            divergence_solve: true,
            warm_start: true,
            divergence_neighbor_fraction: 0.6,
            relaxation: 0.5,
            pressure_scale: 1.0,
            enclosed: false,
            background: 0.0,
        }
    }
}

/// The DFSPH pressure solver (MODEL.md section 6).
///
/// Both solvers enforce a constraint on the predicted density of every particle: the
/// constant-density solver `rho_i + dt R_i(v) <= rho0_i`, the divergence-free solver
/// `R_i(v) <= 0`, with the density rate
///
/// `R_i(v) = sum_j m_j (v_i - v_j) . grad W_ij + sum_g m_s (v_i - M_g v_s) . grad W_ig
///         + sum_b psi_b (v_i - v_b) . grad W_ib`
///
/// over fluid neighbours `j`, mirror images `g` of particles `s` across container faces
/// (moving with the mirrored velocity `M_g v_s`) and boundary particles `b` of obstacles
/// (`psi_b = rho0_i V_b`). `R_i` is the exact time derivative of the summed density. The
/// pressure correction is its adjoint,
///
/// `dv_i = -dt (k_i F_i + sum_j m_j k_j grad W_ij + sum_g m_s k_s grad W_ig)`,
/// `F_i = sum_j m_j grad W_ij + sum_g m_s grad W_ig + sum_b psi_b grad W_ib`,
///
/// with `k = p / rho^2`, so each solve is a projection in the kinetic-energy metric: it removes
/// the compression and cannot add energy. Near an obstacle the boundary particle pushes with the
/// fluid particle's own pressure only (the adjoint of its single term in `R_i`). The
/// constant-density solve also applies, once, the hydrostatic part of the images' pressure (see
/// `ghost_body_pressure`), which holds the fluid's weight up at floors.
///
/// Each solve is a projected Jacobi iteration on the total pressure coefficient `kappa_i =
/// p_i / rho_i` (Bender & Koschier's `kappa`, in units independent of the time step), clamped
/// at zero: a particle that is no longer compressed loses its pressure again, so pressure
/// cannot ratchet up in a domain without a free surface.
#[derive(Debug, Clone)]
pub struct Dfsph {
    params: DfsphParams,
    /// `rho_i / (|F_i|^2 + sum |m_j grad W_ij|^2 + sum |m_s grad W_ig|^2 + sum |psi_b grad
    /// W_ib|^2)`.
    alpha: Vec<Real>,
    /// `kappa` of the last constant-density solve (warm start).
    kappa: Vec<Real>,
    /// `kappa^v` of the last divergence-free solve (warm start).
    kappa_v: Vec<Real>,
    /// Increment `delta kappa / rho` of the current iteration.
    increment: Vec<Real>,
    /// Per-particle residual of the current iteration.
    residual: Vec<Real>,
    /// `F_i`: the push of a particle's own pressure.
    grad_sum: Vec<Vector>,
    /// `sum_b psi_b v_b . grad W_ib` (moving obstacles).
    boundary_flux: Vec<Real>,
    /// `m_j grad W_ij` on every fluid pair of the step, aligned with the neighbour lists, when
    /// particles weigh differently; empty when they all weigh the same (`uniform_mass`).
    mass_gradient: Vec<Vector>,
    /// The common particle mass when all fluid particles weigh the same: the loops then read the
    /// kernel gradients directly and scale by it.
    uniform_mass: Option<Real>,
    /// Whether the particle takes part in the divergence-free solve.
    divergence_active: Vec<bool>,
    /// Hydrostatic part of the images' pressure coefficients.
    ghost_body: Vec<Real>,
    /// Total `kappa / rho` of the step (both solves), for the boundary force.
    total: Vec<Real>,
    boundary_force: Vector,
}

impl Dfsph {
    /// A solver with the given parameters.
    pub fn new(params: DfsphParams) -> Result<Self, SolverError> {
        let check = crate::error::require_positive;
        check("density_tolerance", params.density_tolerance)?;
        check("divergence_tolerance", params.divergence_tolerance)?;
        if params.max_density_iterations < params.min_density_iterations.max(1) {
            return Err(SolverError::InvalidParameter {
                name: "max_density_iterations",
                value: params.max_density_iterations as f64,
                reason: "must be at least 1 and at least min_density_iterations",
            });
        }
        if params.max_divergence_iterations < params.min_divergence_iterations.max(1) {
            return Err(SolverError::InvalidParameter {
                name: "max_divergence_iterations",
                value: params.max_divergence_iterations as f64,
                reason: "must be at least 1 and at least min_divergence_iterations",
            });
        }
        if !(params.relaxation > 0.0 && params.relaxation <= 1.0) {
            return Err(SolverError::InvalidParameter {
                name: "relaxation",
                value: params.relaxation as f64,
                reason: "must lie in (0, 1]",
            });
        }
        check("pressure_scale", params.pressure_scale)?;
        crate::error::require_non_negative("background", params.background)?;
        if !(0.0..=1.0).contains(&params.divergence_neighbor_fraction) {
            return Err(SolverError::InvalidParameter {
                name: "divergence_neighbor_fraction",
                value: params.divergence_neighbor_fraction as f64,
                reason: "must lie in [0, 1]",
            });
        }
        Ok(Self {
            params,
            alpha: Vec::new(),
            kappa: Vec::new(),
            kappa_v: Vec::new(),
            increment: Vec::new(),
            residual: Vec::new(),
            grad_sum: Vec::new(),
            boundary_flux: Vec::new(),
            divergence_active: Vec::new(),
            mass_gradient: Vec::new(),
            uniform_mass: None,
            ghost_body: Vec::new(),
            total: Vec::new(),
            boundary_force: Vector::ZERO,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &DfsphParams {
        &self.params
    }

    /// The factors `alpha_i` of the current step.
    pub fn alpha(&self) -> &[Real] {
        &self.alpha
    }

    /// Per-step setup: `F_i`, `alpha`, and which particles join the divergence solve.
    fn prepare(&mut self, fluid: &FluidParticles, ctx: &StepContext) {
        let n = fluid.len();
        let first = fluid.mass.first().copied().unwrap_or(0.0);
        self.uniform_mass = fluid.mass.iter().all(|&m| m == first).then_some(first);
        if self.uniform_mass.is_some() {
            self.mass_gradient.clear();
        } else {
            let lists = &ctx.neighborhood.fluid;
            let grad = &ctx.neighborhood.fluid_kernel.grad;
            let (mass, indices, offsets) = (&fluid.mass, lists.indices(), lists.offsets());
            self.mass_gradient.resize(lists.pair_count(), Vector::ZERO);
            fill_pairs(&mut self.mass_gradient, offsets, |_, k| {
                mass[indices[k] as usize] * grad[k]
            });
        }
        fit(&mut self.alpha, n);
        fit(&mut self.kappa, n);
        fit(&mut self.kappa_v, n);
        fit(&mut self.increment, n);
        fit(&mut self.residual, n);
        self.grad_sum.resize(n, Vector::ZERO);
        self.boundary_flux.resize(n, 0.0);
        self.divergence_active.resize(n, false);
        let h = ctx.neighborhood.support_radius;
        let sphere = 4.0 / 3.0 * PI * h * h * h;
        let fraction = self.params.divergence_neighbor_fraction;
        let (mass, rest, rho) = (&fluid.mass, &fluid.rest_density, &fluid.density);
        let (volume, wall_velocity) = (&ctx.boundary.volume, &ctx.boundary.velocity);
        let nb = ctx.neighborhood;
        let (uniform_mass, mass_gradient) = (self.uniform_mass, &self.mass_gradient);
        self.alpha
            .par_iter_mut()
            .zip(self.grad_sum.par_iter_mut())
            .zip(self.boundary_flux.par_iter_mut())
            .zip(self.divergence_active.par_iter_mut())
            .with_min_len(CHUNK)
            .enumerate()
            .for_each(|(i, (((alpha, gsum), flux), active))| {
                let mut sum = Vector::ZERO;
                let mut sum_sq = 0.0;
                let (_, gradients, scale) = pairs_of(uniform_mass, mass_gradient, i, ctx);
                gradients.iter().for_each(|&g| {
                    sum += g;
                    sum_sq += g.length_squared();
                });
                sum *= scale;
                sum_sq *= scale * scale;
                let mut ghosts = 0;
                ctx.for_ghost(i, |_, s, _, g| {
                    let mg = mass[s] * g;
                    sum += mg;
                    sum_sq += mg.length_squared();
                    ghosts += 1;
                });
                let mut b_flux = 0.0;
                ctx.for_boundary(i, |b, _, g| {
                    let pg = rest[i] * volume[b] * g;
                    sum += pg;
                    sum_sq += pg.length_squared();
                    b_flux += pg.dot(wall_velocity[b]);
                });
                let denom = sum.length_squared() + sum_sq;
                *alpha = if denom > Real::MIN_POSITIVE {
                    rho[i] / denom
                } else {
                    0.0
                };
                *gsum = sum;
                *flux = b_flux;
                let count = nb.fluid.count(i)
                    + ghosts
                    + if ctx.with_boundary() {
                        nb.boundary.count(i)
                    } else {
                        0
                    };
                let full = sphere * rest[i] / mass[i];
                *active = count as Real >= fraction * full;
            });
        // The sources' latest pressure (the previous step's solve), in physical units; the result
        // in the solver's units (see `DfsphParams::pressure_scale`).
        let scale = self.params.pressure_scale;
        let (kappa, rho) = (&self.kappa, &fluid.density);
        ghost_body_pressure(
            fluid,
            ctx,
            |s| kappa[s] * scale / rho[s],
            &mut self.ghost_body,
        );
        let inverse = 1.0 / scale;
        self.ghost_body.iter_mut().for_each(|b| *b *= inverse);
    }

    /// The density rate `R_i(v)` (see the type's documentation).
    #[inline(always)]
    fn density_rate(
        &self,
        i: usize,
        velocity: &[Vector],
        mass: &[Real],
        ctx: &StepContext,
    ) -> Real {
        let vi = velocity[i];
        let (neighbors, gradients, scale) = self.fluid_pairs(i, ctx);
        let mut s = 0.0;
        for (&j, &g) in neighbors.iter().zip(gradients) {
            s -= velocity[j as usize].dot(g);
        }
        s *= scale;
        let ghosts = &ctx.neighborhood.ghosts;
        ctx.for_ghost(i, |g, src, _, grad| {
            s -= mass[src] * ghosts.mirror(g, velocity[src]).dot(grad);
        });
        s + vi.dot(self.grad_sum[i]) - self.boundary_flux[i]
    }

    /// The fluid neighbours of `i`, per pair a vector `g_ij` and a factor `s` with
    /// `m_j grad W_ij = s g_ij`: the kernel gradients and the common mass when all particles
    /// weigh the same, else the precomputed `m_j grad W_ij` and 1.
    #[inline(always)]
    fn fluid_pairs<'s>(
        &'s self,
        i: usize,
        ctx: &'s StepContext,
    ) -> (&'s [u32], &'s [Vector], Real) {
        pairs_of(self.uniform_mass, &self.mass_gradient, i, ctx)
    }

    /// `v_i -= dt sum_g m_s b_g grad W_ig`: the hydrostatic part of the images' pressure,
    /// applied once per constant-density solve (it does not depend on the iterations).
    fn apply_image_weight(&self, velocity: &mut [Vector], mass: &[Real], ctx: &StepContext) {
        let (dt, body) = (ctx.dt, &self.ghost_body);
        velocity
            .par_iter_mut()
            .with_min_len(CHUNK)
            .enumerate()
            .for_each(|(i, v)| {
                let mut dv = Vector::ZERO;
                ctx.for_ghost(i, |g, s, _, grad| dv += (mass[s] * body[g]) * grad);
                *v -= dt * dv;
            });
    }

    /// `v_i -= dt (k_i F_i + sum_j m_j k_j grad W_ij + sum_g m_s k_s grad W_ig)` for pressure
    /// coefficients `k`.
    fn apply(&self, velocity: &mut [Vector], mass: &[Real], k: &[Real], ctx: &StepContext) {
        let dt = ctx.dt;
        let gsum = &self.grad_sum;
        velocity
            .par_iter_mut()
            .with_min_len(CHUNK)
            .enumerate()
            .for_each(|(i, v)| {
                let (neighbors, gradients, scale) = self.fluid_pairs(i, ctx);
                let mut fluid_part = Vector::ZERO;
                for (&j, &g) in neighbors.iter().zip(gradients) {
                    fluid_part += k[j as usize] * g;
                }
                let mut dv = k[i] * gsum[i] + scale * fluid_part;
                ctx.for_ghost(i, |_, s, _, grad| dv += (mass[s] * k[s]) * grad);
                *v -= dt * dv;
            });
    }

    /// Projected Jacobi iterations shared by both solvers.
    ///
    /// `source(this, i, fluid)` is the residual of particle `i` for the current velocities
    /// (predicted density minus rest density, or the density rate), `None` for particles left
    /// out (their `kappa` stays zero). `scale = dt^2` (density) or `dt` (divergence) turns a
    /// residual into a `kappa` increment `omega residual alpha / scale`; the total `kappa` is
    /// clamped at zero. The error is the distance from complementarity: a particle's
    /// compression, plus the expansion of a particle that still carries pressure (an
    /// over-pressure a warm start can bring, up to what its own pressure accounts for).
    /// Returns the iterations and the final average residual relative to the rest density.
    #[allow(clippy::too_many_arguments)]
    fn iterate(
        &mut self,
        fluid: &mut FluidParticles,
        ctx: &StepContext,
        kappa: &mut [Real],
        scale: Real,
        target: Real,
        min_iterations: usize,
        max_iterations: usize,
        floor: Real,
        source: impl Fn(&Self, usize, &FluidParticles) -> Option<Real> + Sync,
    ) -> (usize, Real) {
        let n = fluid.len();
        let omega = self.params.relaxation;
        let mut increment = std::mem::take(&mut self.increment);
        let mut iterations = 0;
        let enclosed = self.params.enclosed;
        let error = loop {
            {
                let f = &*fluid;
                let rho = &f.density;
                let mut residual = std::mem::take(&mut self.residual);
                let this = &*self;
                // Raw residuals; NaN marks the particles left out.
                residual
                    .par_iter_mut()
                    .with_min_len(CHUNK)
                    .enumerate()
                    .for_each(|(i, r)| *r = source(this, i, f).unwrap_or(Real::NAN));
                let mean = if enclosed {
                    let r = &residual;
                    let sum = deterministic_sum(n, |i| if r[i].is_nan() { 0.0 } else { r[i] });
                    let count = deterministic_sum(n, |i| if r[i].is_nan() { 0.0 } else { 1.0 });
                    if count > 0.0 { sum / count } else { 0.0 }
                } else {
                    0.0
                };
                residual
                    .par_iter_mut()
                    .zip(increment.par_iter_mut())
                    .zip(kappa.par_iter_mut())
                    .with_min_len(CHUNK)
                    .enumerate()
                    .for_each(|(i, ((r, dk), kappa))| {
                        if r.is_nan() {
                            *dk = -*kappa / rho[i];
                            *kappa = 0.0;
                            *r = 0.0;
                            return;
                        }
                        let e = *r - mean;
                        let step = omega * e * this.alpha[i] / scale;
                        let next = if enclosed {
                            // Two-sided: tension is allowed where nothing can open up.
                            *r = e.abs();
                            *kappa + step
                        } else {
                            // Distance from complementarity: compression, plus the expansion
                            // of a particle that still has pressure, up to what removing that
                            // pressure would undo (`kappa scale / alpha` in density units).
                            let undo = if this.alpha[i] > 0.0 {
                                *kappa * scale / this.alpha[i]
                            } else {
                                0.0
                            };
                            *r = e.max(0.0) + (-e).max(0.0).min(undo);
                            (*kappa + step).max(0.0)
                        };
                        *dk = (next - *kappa) / rho[i];
                        *kappa = next;
                    });
                self.residual = residual;
            }
            let rest = &fluid.rest_density;
            let residual = &self.residual;
            let error = deterministic_sum(n, |i| residual[i] / rest[i]) / n as Real;
            if (error <= target && iterations >= min_iterations) || iterations >= max_iterations {
                // The increments computed with this residual are not applied: undo them.
                let rho = &fluid.density;
                kappa
                    .par_iter_mut()
                    .zip(increment.par_iter())
                    .with_min_len(CHUNK)
                    .enumerate()
                    .for_each(|(i, (kappa, dk))| *kappa -= dk * rho[i]);
                break error;
            }
            self.apply(&mut fluid.velocity, &fluid.mass, &increment, ctx);
            iterations += 1;
        };
        self.increment = increment;
        if enclosed {
            self.lift_to_floor(fluid, ctx, kappa, floor);
        }
        (iterations, error)
    }

    /// Sets the level of an enclosed fluid's pressure, which the two-sided constraints leave
    /// free: a lowest `kappa` below `floor` is lifted to it, so the fluid carries no tension.
    /// (The SPH pressure force turns attractive under tension and clumps particles: a sealed,
    /// filled tank under gravity does so within 0.2 s when its pressure is left around zero
    /// mean.) The uniform lift is applied to the velocities as well; it acts only where the
    /// particles are not evenly spaced, and pushes them towards even spacing.
    fn lift_to_floor(
        &mut self,
        fluid: &mut FluidParticles,
        ctx: &StepContext,
        kappa: &mut [Real],
        floor: Real,
    ) {
        let lowest = kappa
            .par_iter()
            .with_min_len(CHUNK)
            .copied()
            .reduce(|| Real::INFINITY, Real::min)
            - floor;
        if lowest.is_nan() || lowest >= 0.0 {
            return;
        }
        let mut increment = std::mem::take(&mut self.increment);
        let rho = &fluid.density;
        increment
            .par_iter_mut()
            .zip(kappa.par_iter_mut())
            .with_min_len(CHUNK)
            .enumerate()
            .for_each(|(i, (dk, kappa))| {
                *kappa -= lowest;
                *dk = -lowest / rho[i];
            });
        self.apply(&mut fluid.velocity, &fluid.mass, &increment, ctx);
        self.increment = increment;
    }
}

/// See [`Dfsph::fluid_pairs`].
#[inline(always)]
fn pairs_of<'s>(
    uniform_mass: Option<Real>,
    mass_gradient: &'s [Vector],
    i: usize,
    ctx: &'s StepContext,
) -> (&'s [u32], &'s [Vector], Real) {
    let lists = &ctx.neighborhood.fluid;
    match uniform_mass {
        Some(m) => (
            lists.neighbors(i),
            &ctx.neighborhood.fluid_kernel.grad[lists.range(i)],
            m,
        ),
        None => (lists.neighbors(i), &mass_gradient[lists.range(i)], 1.0),
    }
}

impl Dfsph {
    /// Applies the previous step's `kappa` as the starting pressure (zero for particles left
    /// out of the solve). Where it is too strong, the iterations take it back: the error they
    /// measure includes over-pressure.
    fn warm_start(&mut self, fluid: &mut FluidParticles, ctx: &StepContext, divergence: bool) {
        let mut kappa = std::mem::take(if divergence {
            &mut self.kappa_v
        } else {
            &mut self.kappa
        });
        if self.params.warm_start && !divergence {
            let mut k = std::mem::take(&mut self.increment);
            {
                let f = &*fluid;
                k.par_iter_mut()
                    .zip(kappa.par_iter_mut())
                    .with_min_len(CHUNK)
                    .enumerate()
                    .for_each(|(i, (k, kappa))| {
                        *kappa *= WARM_START;
                        *k = *kappa / f.density[i];
                    });
            }
            self.apply(&mut fluid.velocity, &fluid.mass, &k, ctx);
            self.increment = k;
        } else {
            kappa.iter_mut().for_each(|k| *k = 0.0);
        }
        if divergence {
            self.kappa_v = kappa;
        } else {
            self.kappa = kappa;
        }
    }
}

impl PressureSolver for Dfsph {
    fn name(&self) -> &'static str {
        "dfsph"
    }

    fn correct_divergence(
        &mut self,
        fluid: &mut FluidParticles,
        ctx: &StepContext,
    ) -> Result<SolveReport, SolverError> {
        check_finite("density", &fluid.density, &fluid.id)?;
        self.prepare(fluid, ctx);
        let n = fluid.len();
        if !self.params.divergence_solve || n == 0 {
            self.kappa_v.iter_mut().for_each(|k| *k = 0.0);
            return Ok(SolveReport::default());
        }
        let dt = ctx.dt;
        let source = |this: &Self, i: usize, f: &FluidParticles| {
            this.divergence_active[i].then(|| this.density_rate(i, &f.velocity, &f.mass, ctx))
        };
        self.warm_start(fluid, ctx, true);
        let mut kappa_v = std::mem::take(&mut self.kappa_v);
        let (iterations, error) = self.iterate(
            fluid,
            ctx,
            &mut kappa_v,
            dt,
            self.params.divergence_tolerance / dt,
            self.params.min_divergence_iterations,
            self.params.max_divergence_iterations,
            0.0,
            source,
        );
        self.kappa_v = kappa_v;
        Ok(SolveReport {
            iterations,
            error: error * dt,
        })
    }

    fn correct_density(
        &mut self,
        fluid: &mut FluidParticles,
        ctx: &StepContext,
    ) -> Result<SolveReport, SolverError> {
        let n = fluid.len();
        if n == 0 {
            return Ok(SolveReport::default());
        }
        let dt = ctx.dt;
        if ctx.neighborhood.with_ghosts() {
            self.apply_image_weight(&mut fluid.velocity, &fluid.mass, ctx);
        }
        // The density error already present is removed over the flow's own step, not over a
        // step that a viscous bound made shorter: removing it within one short step would move
        // the particles at (error) h / dt, which grows without bound as dt shrinks.
        let relax = (dt / ctx.flow_dt.max(dt)).min(1.0);
        let source = move |this: &Self, i: usize, f: &FluidParticles| {
            let rate = this.density_rate(i, &f.velocity, &f.mass, ctx);
            Some(if relax < 1.0 {
                relax * (f.density[i] - f.rest_density[i]) + dt * rate
            } else {
                f.density[i] + dt * rate - f.rest_density[i]
            })
        };
        self.warm_start(fluid, ctx, false);
        // The least pressure of an enclosed fluid is lifted to the background, and reported
        // pressures are measured from it.
        let background = if self.params.enclosed {
            self.params.background
        } else {
            0.0
        };
        let mut kappa = std::mem::take(&mut self.kappa);
        let (iterations, error) = self.iterate(
            fluid,
            ctx,
            &mut kappa,
            dt * dt,
            self.params.density_tolerance,
            self.params.min_density_iterations,
            self.params.max_density_iterations,
            background,
            source,
        );
        self.kappa = kappa;
        // Pressure applied in this step by the constant-density solve: p_i = kappa_i rho_i, in
        // physical units, measured from the background of an enclosed fluid.
        let (rho, scale) = (&fluid.density, self.params.pressure_scale);
        fluid
            .pressure
            .par_iter_mut()
            .zip(self.kappa.par_iter())
            .with_min_len(CHUNK)
            .enumerate()
            .for_each(|(i, (p, kappa))| *p = (kappa - background) * rho[i] * scale);
        check_finite("pressure", &fluid.pressure, &fluid.id)?;
        // The wall force of the step: both solves' coefficients and the images' hydrostatic part.
        let with_v = self.params.divergence_solve && self.kappa_v.len() == n;
        let mut total = std::mem::take(&mut self.total);
        total.clear();
        total.resize(n, 0.0);
        let (kappa, kappa_v) = (&self.kappa, &self.kappa_v);
        total
            .par_iter_mut()
            .with_min_len(CHUNK)
            .enumerate()
            .for_each(|(i, t)| {
                *t = (kappa[i] + if with_v { kappa_v[i] } else { 0.0 }) / rho[i];
            });
        self.boundary_force = boundary_force(fluid, ctx, &total, Some(&self.ghost_body), 1.0);
        self.total = total;
        Ok(SolveReport { iterations, error })
    }

    fn max_time_step(&self, _particle_radius: Real) -> Option<Real> {
        None
    }

    fn reorder(&mut self, perm: &[u32]) {
        reorder_state(&mut self.kappa, perm);
        reorder_state(&mut self.kappa_v, perm);
    }

    /// The two warm starts; everything else is recomputed in every step before it is read.
    fn save_state(&self) -> SavedState {
        SavedState::new()
            .with("kappa", self.kappa.clone())
            .with("kappa_v", self.kappa_v.clone())
    }

    fn restore_state(&mut self, mut state: SavedState, particles: usize) -> Result<(), StateError> {
        self.kappa = state.take_per_particle("kappa", particles)?;
        self.kappa_v = state.take_per_particle("kappa_v", particles)?;
        state.finish()
    }

    fn boundary_force(&self) -> Vector {
        self.boundary_force
    }
}
