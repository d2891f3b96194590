//! The `divergence` stage: the pressure solver's first call of a step.

use super::{Access, Stage, call_pressure_solver, pressure_solver_access};
use crate::{SimError, StepStats, World};

/// First call of the pressure solver in a step, [`sph_solvers::PressureSolver::correct_divergence`]
/// (DFSPH: divergence-free solve; WCSPH: equation of state). Its name is the same for every
/// solver.
pub struct PressureStart;

impl PressureStart {
    /// Stage name.
    pub const NAME: &'static str = "divergence";
}

impl Stage for PressureStart {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn access(&self) -> Option<Access> {
        Some(pressure_solver_access())
    }

    fn run(&mut self, world: &mut World, stats: &mut StepStats) -> Result<(), SimError> {
        let report = call_pressure_solver(world, |p, fluid, ctx| p.correct_divergence(fluid, ctx))?;
        stats.divergence_iterations = report.iterations;
        stats.divergence_solver_error = report.error;
        Ok(())
    }
}
