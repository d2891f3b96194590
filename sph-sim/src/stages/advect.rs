//! The `advect` stage: positions moved by the velocities.

use sph_solvers::parallel;

use super::{Access, Field, Stage};
use crate::{SimError, StepStats, World};

/// `x += dt v`, wrapped into the periodic box.
pub struct Advection;

impl Advection {
    /// Stage name.
    pub const NAME: &'static str = "advect";
}

impl Stage for Advection {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn access(&self) -> Option<Access> {
        Some(Access::new(
            &[Field::Position, Field::Velocity, Field::TimeStep],
            &[Field::Position],
        ))
    }

    fn run(&mut self, world: &mut World, _stats: &mut StepStats) -> Result<(), SimError> {
        use rayon::prelude::*;
        let dt = world.clock.dt;
        let per = world.neighborhood.periodicity;
        let vel = &world.fluid.velocity;
        world
            .fluid
            .position
            .par_iter_mut()
            .zip(vel.par_iter())
            .with_min_len(parallel::CHUNK)
            .for_each(|(x, v)| *x = per.wrap(*x + dt * *v));
        Ok(())
    }
}
