//! Pressure solvers: the [`PressureSolver`] trait, [`Wcsph`] and [`Dfsph`].

mod dfsph;
mod wcsph;

pub use dfsph::{Dfsph, DfsphParams};
pub use wcsph::{Wcsph, WcsphParams};

use sph_kernels::math::{Real, Vector};

use crate::{FluidParticles, SavedState, SolverError, StateError, StepContext};

/// Outcome of one solver call.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SolveReport {
    /// Iterations run (0 for non-iterative solvers).
    pub iterations: usize,
    /// Final average error the solver measured, as a fraction of the rest density (density
    /// solve) or as a fraction of `rho0 / dt` (divergence solve).
    pub error: Real,
}

/// A pressure solver, called twice per time step by the pipeline.
///
/// 1. [`PressureSolver::correct_divergence`] right after the densities are computed (DFSPH makes
///    the velocity field divergence-free; WCSPH evaluates its equation of state);
/// 2. non-pressure accelerations, time-step selection and velocity prediction
///    `v* = v + dt a` happen outside;
/// 3. [`PressureSolver::correct_density`] on the predicted velocities, before advection (DFSPH
///    enforces the rest density; WCSPH adds its pressure acceleration).
///
/// Solvers keep per-particle state (warm starts) that must follow particle reordering, hence
/// [`PressureSolver::reorder`], and that a checkpoint must hold, hence
/// [`PressureSolver::save_state`] and [`PressureSolver::restore_state`].
pub trait PressureSolver: Send {
    /// Short name for statistics and logs (`"dfsph"`, `"wcsph"`).
    fn name(&self) -> &'static str;

    /// Called after the densities of the step are known, with `ctx.dt` the previous step size.
    fn correct_divergence(
        &mut self,
        fluid: &mut FluidParticles,
        ctx: &StepContext,
    ) -> Result<SolveReport, SolverError>;

    /// Called on predicted velocities with the step's final `ctx.dt`. Leaves in
    /// `fluid.pressure` the pressure applied in this step.
    fn correct_density(
        &mut self,
        fluid: &mut FluidParticles,
        ctx: &StepContext,
    ) -> Result<SolveReport, SolverError>;

    /// Largest time step the solver tolerates (WCSPH: acoustic CFL), given the particle radius.
    fn max_time_step(&self, particle_radius: Real) -> Option<Real>;

    /// Reorders per-particle state: new index `k` takes old index `perm[k]`, the permutation
    /// the particles' fields were just reordered by (gather with
    /// [`sph_neighbors::apply_permutation`], as they are).
    fn reorder(&mut self, perm: &[u32]);

    /// The state the solver carries from one step into the next (warm starts), for a
    /// checkpoint. Solvers without such state keep the default, which saves nothing.
    fn save_state(&self) -> SavedState {
        SavedState::new()
    }

    /// Restores what [`PressureSolver::save_state`] returned, for `particles` fluid particles
    /// in the order they had when it was saved. The default accepts only an empty state.
    fn restore_state(&mut self, state: SavedState, _particles: usize) -> Result<(), StateError> {
        state.finish()
    }

    /// Total pressure force (N) the fluid exerted on the boundary particles in the last step.
    fn boundary_force(&self) -> Vector;
}

/// Resizes per-particle solver state to `n` entries, clearing it if the count changed.
pub(crate) fn fit(v: &mut Vec<Real>, n: usize) {
    if v.len() != n {
        v.clear();
        v.resize(n, 0.0);
    }
}

/// Reorders per-particle solver state by `perm` (see [`PressureSolver::reorder`]) with the
/// gather routine the particle fields use, [`sph_neighbors::apply_permutation`]. State of
/// another length (none yet, before the first solve) is cleared; [`fit`] sizes it again.
pub(crate) fn reorder_state(v: &mut Vec<Real>, perm: &[u32]) {
    if sph_neighbors::apply_permutation(v, perm, &mut Vec::new()).is_err() {
        v.clear();
    }
}

/// First non-finite entry of `values`, reported with the particle's stable id.
pub(crate) fn check_finite(
    quantity: &'static str,
    values: &[Real],
    ids: &[u32],
) -> Result<(), SolverError> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(SolverError::NonFinite {
            quantity,
            id: ids[i],
        }),
    }
}

/// The hydrostatic part of the pressure coefficient of every mirror image:
/// `b_g = max(g . (x_g - x_s) / rho0_s, -k_s)`, the pressure difference of a resting fluid
/// between the image and its source, in units of `p / rho^2`. Added to the image's mirrored
/// coefficient `k_s`, it continues the fluid's pressure gradient across the face: below a floor
/// the image is under more pressure, so the first fluid layer is held up by the same gradient as
/// the bulk; above a lid that the fluid presses against it is under less, down to zero and never
/// below, so a lid never pulls (`k_s` is `pressure(s)`, the source's latest coefficient). Fills
/// `out` (one entry per ghost).
pub(crate) fn ghost_body_pressure(
    fluid: &FluidParticles,
    ctx: &StepContext,
    pressure: impl Fn(usize) -> Real + Sync,
    out: &mut Vec<Real>,
) {
    use rayon::prelude::*;
    let ghosts = &ctx.neighborhood.ghosts;
    out.clear();
    out.resize(ghosts.len(), 0.0);
    let g = ctx.body_force;
    if g == Vector::ZERO {
        return;
    }
    let per = ctx.neighborhood.periodicity;
    let (x, rest) = (&fluid.position, &fluid.rest_density);
    out.par_iter_mut()
        .with_min_len(crate::parallel::CHUNK)
        .enumerate()
        .for_each(|(k, b)| {
            let s = ghosts.source[k] as usize;
            let difference = g.dot(per.separation(ghosts.position[k], x[s])) / rest[s];
            *b = difference.max(-pressure(s).max(0.0));
        });
}

/// The pressure force (N) the fluid exerts on all walls: minus the wall part of the fluid's
/// pressure acceleration, for pressure coefficients `k_i = p_i / rho_i^2`:
/// `sum_i m_i [sum_g m_s (k_i + k_s + b_g) grad W_ig + c k_i sum_b rho0_i V_b grad W_ib]`,
/// with `b_g` the hydrostatic part of the image's coefficient (`body`, one per ghost, or none)
/// and `c` the weight of the boundary particles' own pressure (`akinci_factor`: 2 for a
/// pressure mirrored from the fluid particle, 1 for the constraint-consistent DFSPH coupling).
pub(crate) fn boundary_force(
    fluid: &FluidParticles,
    ctx: &StepContext,
    k: &[Real],
    body: Option<&[Real]>,
    akinci_factor: Real,
) -> Vector {
    use rayon::prelude::*;
    let nb = ctx.neighborhood;
    if !ctx.with_boundary() && !nb.with_ghosts() {
        return Vector::ZERO;
    }
    let (volume, mass, rest) = (&ctx.boundary.volume, &fluid.mass, &fluid.rest_density);
    let n = fluid.len();
    let chunk = crate::parallel::CHUNK;
    let parts: Vec<Vector> = (0..n.div_ceil(chunk))
        .into_par_iter()
        .map(|c| {
            let mut f = Vector::ZERO;
            for i in c * chunk..((c + 1) * chunk).min(n) {
                let mut fi = Vector::ZERO;
                ctx.for_ghost(i, |g, s, _, grad| {
                    let b = body.map_or(0.0, |b| b[g]);
                    fi += (mass[s] * (k[i] + k[s] + b)) * grad;
                });
                let mut gb = Vector::ZERO;
                ctx.for_boundary(i, |b, _, grad| gb += volume[b] * grad);
                fi += (akinci_factor * k[i] * rest[i]) * gb;
                f += mass[i] * fi;
            }
            f
        })
        .collect();
    parts.into_iter().fold(Vector::ZERO, |a, b| a + b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solver_state_follows_the_particles_or_is_cleared() {
        let mut state = vec![10.0, 11.0, 12.0, 13.0];
        reorder_state(&mut state, &[2, 0, 3, 1]);
        assert_eq!(state, vec![12.0, 10.0, 13.0, 11.0]);
        // No state yet (before the first solve), or state of another particle count.
        let mut empty: Vec<Real> = Vec::new();
        reorder_state(&mut empty, &[1, 0]);
        assert!(empty.is_empty());
        reorder_state(&mut state, &[1, 0]);
        assert!(state.is_empty());
    }

    #[test]
    fn the_background_pressure_must_be_finite_and_not_negative() {
        for background in [0.0, 0.39, 1.0e3] {
            assert!(
                Dfsph::new(DfsphParams {
                    background,
                    ..DfsphParams::default()
                })
                .is_ok()
            );
            assert!(
                Wcsph::new(WcsphParams {
                    background,
                    ..WcsphParams::default()
                })
                .is_ok()
            );
        }
        for background in [-1e-9, Real::NAN, Real::INFINITY] {
            let refused = |e: SolverError| {
                matches!(
                    e,
                    SolverError::InvalidParameter {
                        name: "background",
                        ..
                    }
                )
            };
            let dfsph = Dfsph::new(DfsphParams {
                background,
                ..DfsphParams::default()
            });
            assert!(dfsph.is_err_and(refused), "{background}");
            let wcsph = Wcsph::new(WcsphParams {
                background,
                ..WcsphParams::default()
            });
            assert!(wcsph.is_err_and(refused), "{background}");
        }
    }
}
