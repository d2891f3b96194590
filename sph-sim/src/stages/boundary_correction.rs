//! The `boundary-correction` stage: the safety net at container faces and obstacles.

use sph_kernels::math::Real;

use super::{Access, Field, Stage};
use crate::{SimError, StepStats, World};

/// Keeps the fluid out of the walls: puts back inside every particle that crossed a container
/// face (or came closer to it than a tenth of the particle radius), and applies the position
/// correction of MODEL.md section 5 against obstacles with the threshold distance
/// `fraction * h` (MODEL.md uses `0.5 h`; 0 switches it off).
pub struct BoundaryCorrection {
    /// Threshold against obstacles, as a fraction of the support radius.
    pub fraction: Real,
}

impl BoundaryCorrection {
    /// Stage name.
    pub const NAME: &'static str = "boundary-correction";
}

impl Stage for BoundaryCorrection {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn access(&self) -> Option<Access> {
        Some(Access::new(
            &[Field::Position, Field::Velocity, Field::NeighborLists],
            &[Field::Position, Field::Velocity],
        ))
    }

    fn run(&mut self, world: &mut World, stats: &mut StepStats) -> Result<(), SimError> {
        let h = world.neighborhood.support_radius;
        let mut moved = 0;
        if !world.walls.is_empty() {
            moved += world.walls.keep_inside(
                &mut world.fluid.position,
                &mut world.fluid.velocity,
                0.1 * world.params.particle_radius,
                h,
            );
        }
        if self.fraction > 0.0 && world.neighborhood.boundary.len() == world.fluid.len() {
            // The routine corrects within half of the length it is given.
            let length = 2.0 * self.fraction * h;
            moved += sph_boundary::correct_positions_and_velocities(
                &mut world.fluid.position,
                &mut world.fluid.velocity,
                &world.neighborhood.boundary,
                &world.boundary,
                length,
                &world.neighborhood.periodicity,
            );
        }
        stats.position_corrections = moved;
        Ok(())
    }
}
