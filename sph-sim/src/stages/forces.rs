//! The `forces` stage: gravity and the non-pressure forces (viscosity, user forces).

use super::{Access, Field, Stage, solver_failed};
use crate::{SimError, StepStats, World};

/// Non-pressure accelerations: gravity (body force), then every force of `world.forces` in
/// order (for viscous scenes the explicit viscosity, the artificial viscosity where the scene
/// has one, then the forces of user code).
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
        let fail = solver_failed(world.clock.step, world.clock.time);
        let parts = world.parts();
        sph_solvers::apply_non_pressure_forces(parts.forces, parts.fluid, &parts.ctx).map_err(fail)
    }
}
