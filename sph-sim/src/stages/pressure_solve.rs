//! The `pressure` stage: the pressure solver's second call of a step.

use super::{Access, Stage, call_pressure_solver, pressure_solver_access};
use crate::{SimError, StepStats, World};

/// Second call of the pressure solver (DFSPH: constant-density solve; WCSPH: pressure
/// acceleration).
pub struct PressureSolve;

impl PressureSolve {
    /// Stage name.
    pub const NAME: &'static str = "pressure";
}

impl Stage for PressureSolve {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn access(&self) -> Option<Access> {
        Some(pressure_solver_access())
    }

    fn run(&mut self, world: &mut World, stats: &mut StepStats) -> Result<(), SimError> {
        let report = call_pressure_solver(world, |p, fluid, ctx| p.correct_density(fluid, ctx))?;
        stats.pressure_iterations = report.iterations;
        stats.pressure_solver_error = report.error;
        stats.boundary_force = world.pressure.boundary_force();
        Ok(())
    }
}
