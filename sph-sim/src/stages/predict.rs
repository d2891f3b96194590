//! The `predict` stage: velocities advanced by the accelerations.

use sph_solvers::parallel;

use super::{Access, Field, Stage, solver_failed};
use crate::{SimError, StepStats, World};

/// `v* = v + dt a`, then the implicit viscosity correction if the solver has one.
pub struct VelocityPrediction;

impl VelocityPrediction {
    /// Stage name.
    pub const NAME: &'static str = "predict";
}

impl Stage for VelocityPrediction {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn access(&self) -> Option<Access> {
        Some(Access::new(
            &[
                Field::Velocity,
                Field::Acceleration,
                Field::Viscosity,
                Field::Density,
                Field::Mass,
                Field::NeighborLists,
                Field::KernelCache,
                Field::TimeStep,
            ],
            &[Field::Velocity],
        ))
    }

    fn run(&mut self, world: &mut World, _stats: &mut StepStats) -> Result<(), SimError> {
        use rayon::prelude::*;
        let dt = world.clock.dt;
        let acc = &world.fluid.acceleration;
        world
            .fluid
            .velocity
            .par_iter_mut()
            .zip(acc.par_iter())
            .with_min_len(parallel::CHUNK)
            .for_each(|(v, a)| *v += dt * *a);
        let fail = solver_failed(world.clock.step, world.clock.time);
        let parts = world.parts();
        for force in parts.forces {
            force
                .correct_velocity(parts.fluid, &parts.ctx)
                .map_err(&fail)?;
        }
        Ok(())
    }
}
