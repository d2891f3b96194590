//! The `time-step` stage: the step size of the CFL condition and the solvers' bounds.

use sph_kernels::math::Real;
use sph_solvers::{SavedState, StateError, parallel};

use super::{Access, Field, Stage, solver_failed};
use crate::{SimError, StepStats, World};

/// Chooses the step size from the predicted speeds and the solvers' bounds (MODEL.md section 7)
/// and, for iterative pressure solvers, from their iteration count: the step shrinks by 20%
/// after a step that needed more than [`TimeStepSelection::MAX_ITERATIONS`] iterations and
/// grows by at most 10% per step otherwise (as the iteration-steered CFL of SPlisHSPlasH), since
/// a step that compresses the fluid by much more than the tolerance costs many iterations and
/// makes the correction violent.
#[derive(Default)]
pub struct TimeStepSelection {
    /// The step chosen last, before it was shortened to land on a frame.
    chosen: Real,
}

impl TimeStepSelection {
    /// Stage name.
    pub const NAME: &'static str = "time-step";
    /// Pressure iterations above which the next step shrinks.
    pub const MAX_ITERATIONS: usize = 20;
    /// Pressure iterations below which the next step may grow.
    pub const MIN_ITERATIONS: usize = 5;
}

impl Stage for TimeStepSelection {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn access(&self) -> Option<Access> {
        Some(Access::new(
            &[
                Field::Velocity,
                Field::Acceleration,
                Field::Viscosity,
                Field::TimeStep,
            ],
            &[Field::TimeStep],
        ))
    }

    fn save_state(&self) -> SavedState {
        SavedState::new().with("chosen", vec![self.chosen])
    }

    fn restore_state(&mut self, mut state: SavedState) -> Result<(), StateError> {
        self.chosen = state.take_number("chosen")?;
        state.finish()
    }

    fn run(&mut self, world: &mut World, stats: &mut StepStats) -> Result<(), SimError> {
        let f = &world.fluid;
        let dt_prev = if self.chosen > 0.0 {
            self.chosen
        } else {
            world.clock.dt
        };
        let v_max = parallel::max_of(f.len(), |i| {
            (f.velocity[i] + dt_prev * f.acceleration[i]).length()
        });
        let r = world.params.particle_radius;
        let bounds = std::iter::once(world.pressure.max_time_step(r))
            .chain(sph_solvers::force_time_step_bounds(&world.forces, f, r));
        let steer = match world.params.time_stepping {
            sph_solvers::TimeStepping::Adaptive { .. } if world.clock.step > 1 => {
                let it = world.clock.last_pressure_iterations;
                if it > Self::MAX_ITERATIONS {
                    Some(0.8 * dt_prev)
                } else if it < Self::MIN_ITERATIONS {
                    Some(1.1 * dt_prev)
                } else {
                    Some(dt_prev)
                }
            }
            sph_solvers::TimeStepping::Adaptive { .. } => Some(dt_prev),
            _ => None,
        };
        let pressure_bound = world.pressure.max_time_step(r);
        world.clock.dt = world
            .params
            .time_stepping
            .select(v_max, r, bounds.chain([steer]))
            .map_err(solver_failed(world.clock.step, world.clock.time))?;
        world.clock.flow_dt = world
            .params
            .time_stepping
            .select(v_max, r, [pressure_bound, steer])
            .unwrap_or(world.clock.dt)
            .max(world.clock.dt);
        self.chosen = world.clock.dt;
        // Land on the next frame or the end of the run rather than step past it (adaptive
        // stepping only; a fixed step stays fixed). A remainder below 1% of the step is merged
        // into the step before, so no sliver steps arise. The flow's own step is shortened in
        // the same ratio: a step shortened to land is not one that a viscous bound made
        // shorter, and the constant-density solve removes the same share of the density error
        // present in it as in the steps around it (ARCHITECTURE.md, "Removing a density error
        // over the flow's step").
        if let (sph_solvers::TimeStepping::Adaptive { .. }, Some(stop)) =
            (world.params.time_stepping, world.clock.next_stop)
        {
            let remaining = stop - world.clock.time;
            let clock = &mut world.clock;
            let landed = landing(clock.dt, remaining);
            if landed != clock.dt && clock.dt > 0.0 {
                // The ratio first: exactly 1 when no viscous bound binds.
                let ratio = clock.flow_dt / clock.dt;
                clock.dt = landed;
                clock.flow_dt = ratio * landed;
            }
        }
        stats.dt = world.clock.dt;
        Ok(())
    }
}

/// The step `dt` made to land on a stop `remaining` ahead: the whole remainder when it is
/// within 1% of a step (up to 1% longer than `dt`, so that no sliver step follows), half of it
/// when it is within two steps, `dt` itself otherwise.
fn landing(dt: Real, remaining: Real) -> Real {
    if remaining > 0.0 && remaining < 1.01 * dt {
        remaining
    } else if remaining > 0.0 && remaining < 2.0 * dt {
        0.5 * remaining
    } else {
        dt
    }
}

#[cfg(test)]
mod tests {
    use super::landing;

    #[test]
    fn a_step_lands_on_the_stop_without_leaving_a_sliver() {
        let dt = 1e-3;
        // Within 1% of a step: the whole remainder, even a little longer than the step.
        assert_eq!(landing(dt, 1.005e-3), 1.005e-3);
        assert_eq!(landing(dt, 0.4e-3), 0.4e-3);
        // Within two steps: half of it, so that the next step lands with the same length.
        assert_eq!(landing(dt, 1.5e-3), 0.75e-3);
        // Further, or already there: the step itself.
        assert_eq!(landing(dt, 2.0e-3), dt);
        assert_eq!(landing(dt, 0.0), dt);
    }
}
