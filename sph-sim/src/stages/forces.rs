//! The `forces` stage: gravity and the viscous accelerations.

use super::{Access, Field, Stage, solver_failed};
use crate::{SimError, StepStats, World};

/// Non-pressure accelerations: gravity (body force), for viscous scenes the explicit viscosity
/// solver, and the artificial viscosity where the scene has one.
pub struct NonPressureForces;

impl NonPressureForces {
    /// Stage name.
    pub const NAME: &'static str = "forces";
}

impl Stage for NonPressureForces {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn access(&self) -> Option<Access> {
        Some(Access::new(
            &[
                Field::Velocity,
                Field::Viscosity,
                Field::Density,
                Field::Mass,
                Field::NeighborLists,
                Field::KernelCache,
            ],
            &[Field::Acceleration],
        ))
    }

    fn run(&mut self, world: &mut World, _stats: &mut StepStats) -> Result<(), SimError> {
        let g = world.current_gravity();
        world.fluid.acceleration.iter_mut().for_each(|a| *a = g);
        let fail = solver_failed(world.step, world.time);
        let parts = world.parts();
        for visc in parts.viscosity {
            visc.add_acceleration(parts.fluid, &parts.ctx)
                .map_err(&fail)?;
        }
        Ok(())
    }
}
