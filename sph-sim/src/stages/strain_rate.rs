//! The `strain-rate` stage: the shear rate of every particle.

use super::{Access, Field, Stage};
use crate::{SimError, StepStats, World};

/// The shear rate of every fluid particle, into the field [`StrainRate::FIELD`]: the corrected
/// velocity gradient over fluid, mirror and boundary neighbours (walls at their velocity shear
/// the fluid), `gamma_dot = sqrt(0.5 D:D)` with `D = grad v + grad v^T`
/// (`sph_solvers::strain_rate`). Assembled only for scenes with a shear-dependent viscosity,
/// after the divergence-free solve, so that the viscosity follows the corrected velocities.
pub struct StrainRate {
    wall: sph_solvers::WallFriction,
}

impl StrainRate {
    /// Stage name.
    pub const NAME: &'static str = "strain-rate";
    /// Name of the per-particle field it writes (1/s), also the PLY property.
    pub const FIELD: &'static str = "shear_rate";

    /// The stage for walls with friction `wall` (the viscosity's wall condition).
    pub fn new(wall: sph_solvers::WallFriction) -> Self {
        Self { wall }
    }
}

impl Stage for StrainRate {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn access(&self) -> Option<Access> {
        Some(Access::new(
            &[
                Field::Velocity,
                Field::Density,
                Field::Mass,
                Field::NeighborLists,
                Field::KernelCache,
            ],
            &[Field::Scalar(Self::FIELD), Field::VelocityGradient],
        ))
    }

    fn run(&mut self, world: &mut World, _stats: &mut StepStats) -> Result<(), SimError> {
        let mut rates = std::mem::take(world.fluid.scalar_mut_or_insert(Self::FIELD, 0.0));
        rates.resize(world.fluid.len(), 0.0);
        // Kept in the world for the rest of the step: the stress viscosity reads them instead
        // of summing them again.
        let mut gradients = std::mem::take(&mut world.velocity_gradients);
        {
            let parts = world.parts();
            gradients.compute(parts.fluid, &parts.ctx, self.wall);
        }
        gradients.shear_rates(&mut rates);
        world.velocity_gradients = gradients;
        *world.fluid.scalar_mut_or_insert(Self::FIELD, 0.0) = rates;
        Ok(())
    }
}
