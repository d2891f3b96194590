//! The `density` stage: SPH density summation.

use sph_kernels::math::Real;
use sph_solvers::{compute_density, parallel};

use super::{Access, Field, Stage};
use crate::{SimError, StepStats, World};

/// SPH density summation with the boundary contribution, and the density-error statistics.
pub struct DensitySummation;

impl DensitySummation {
    /// Stage name.
    pub const NAME: &'static str = "density";
}

impl Stage for DensitySummation {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn access(&self) -> Option<Access> {
        Some(Access::new(
            &[
                Field::Mass,
                Field::RestDensity,
                Field::NeighborLists,
                Field::KernelCache,
            ],
            &[Field::Density],
        ))
    }

    fn run(&mut self, world: &mut World, stats: &mut StepStats) -> Result<(), SimError> {
        let parts = world.parts();
        compute_density(parts.fluid, &parts.ctx);
        let f = &world.fluid;
        let n = f.len();
        let compression = |i: usize| (f.density[i] / f.rest_density[i] - 1.0).max(0.0);
        stats.mean_density_error = parallel::deterministic_sum(n, compression) / n.max(1) as Real;
        stats.max_density_error = parallel::max_of(n, compression);
        Ok(())
    }
}
