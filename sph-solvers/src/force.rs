//! Non-pressure forces: the [`NonPressureForce`] trait that viscosity, and later surface
//! tension, buoyancy or a force of user code, implement, and [`apply_non_pressure_forces`],
//! which the step's `forces` stage calls.

use sph_kernels::math::Real;

use crate::{FluidParticles, SavedState, SolverError, StateError, StepContext};

/// Outcome of one call of a non-pressure force.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ForceReport {
    /// Iterations (0 for explicit forces).
    pub iterations: usize,
    /// Final residual of iterative solves (0 for explicit ones).
    pub error: Real,
}

/// A force other than pressure, per unit mass, acting on the fluid particles. The step calls
/// it at one of two places:
///
/// - explicit forces implement [`NonPressureForce::add_acceleration`]: after gravity has been
///   written into `fluid.acceleration`, every force of the list adds its acceleration, in the
///   list's order, before the time step is chosen;
/// - implicit forces (an implicit viscosity) implement [`NonPressureForce::correct_velocity`],
///   called on the predicted velocities before the constant-density solve.
///
/// The time step is the smallest of the flow's bound and every force's
/// [`NonPressureForce::max_time_step`]. A force that keeps per-particle state between steps
/// reorders it in [`NonPressureForce::reorder`] and puts it into checkpoints with
/// [`NonPressureForce::save_state`] and [`NonPressureForce::restore_state`].
pub trait NonPressureForce: Send {
    /// Short name for statistics, logs and checkpoints.
    fn name(&self) -> &'static str;

    /// The per-particle fields the force reads, by the name of their [`FluidParticles`] field
    /// (`position`, `velocity`, `mass`, `density`, `viscosity`, ...) or of their
    /// [`crate::ScalarField`] (`temperature`, ...). Every force writes `acceleration` (explicit)
    /// or `velocity` (implicit) only.
    fn reads(&self) -> Vec<&str>;

    /// Adds the force's acceleration to `fluid.acceleration`.
    fn add_acceleration(
        &mut self,
        _fluid: &mut FluidParticles,
        _ctx: &StepContext,
    ) -> Result<ForceReport, SolverError> {
        Ok(ForceReport::default())
    }

    /// Corrects the predicted velocities (implicit forces).
    fn correct_velocity(
        &mut self,
        _fluid: &mut FluidParticles,
        _ctx: &StepContext,
    ) -> Result<ForceReport, SolverError> {
        Ok(ForceReport::default())
    }

    /// Largest stable time step (s) for the current state, if the force limits it; read after
    /// [`NonPressureForce::add_acceleration`] of the same step. The default sets no bound.
    fn max_time_step(&self, _fluid: &FluidParticles, _particle_radius: Real) -> Option<Real> {
        None
    }

    /// Reorders per-particle state the force keeps between steps: new index `k` takes old
    /// particle `perm[k]` (see `FluidParticles::permute`). Forces without such state keep the
    /// default, which does nothing.
    fn reorder(&mut self, _perm: &[u32]) {}

    /// The state the force carries from one step into the next (an implicit solver's warm
    /// start), for a checkpoint; the default saves nothing. What is recomputed in every call
    /// before it is read (the explicit viscosity's largest diagonal) is not state.
    fn save_state(&self) -> SavedState {
        SavedState::new()
    }

    /// Restores what [`NonPressureForce::save_state`] returned, for `particles` fluid particles
    /// in the order they had when it was saved. The default accepts only an empty state.
    fn restore_state(&mut self, state: SavedState, _particles: usize) -> Result<(), StateError> {
        state.finish()
    }
}

/// Writes the body force `ctx.body_force` into every `fluid.acceleration`, then adds the
/// acceleration of every force of `forces` in order (the step's `forces` stage). Stops at the
/// first force that fails.
pub fn apply_non_pressure_forces(
    forces: &mut [Box<dyn NonPressureForce>],
    fluid: &mut FluidParticles,
    ctx: &StepContext,
) -> Result<(), SolverError> {
    let g = ctx.body_force;
    fluid.acceleration.iter_mut().for_each(|a| *a = g);
    for force in forces {
        force.add_acceleration(fluid, ctx)?;
    }
    Ok(())
}

/// The time-step bound of each force of `forces` (see [`NonPressureForce::max_time_step`]), in
/// the list's order, for `TimeStepping::select`.
pub fn force_time_step_bounds<'a>(
    forces: &'a [Box<dyn NonPressureForce>],
    fluid: &'a FluidParticles,
    particle_radius: Real,
) -> impl Iterator<Item = Option<Real>> + 'a {
    forces
        .iter()
        .map(move |f| f.max_time_step(fluid, particle_radius))
}
