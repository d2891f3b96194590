//! The `stability` stage: stops a run that went unstable.

use sph_solvers::parallel;

use super::{Access, Field, Stage};
use crate::{InstabilityError, SimError, StepStats, World};

/// Stops the run when a particle has a non-finite state, moves faster than the scene's bound, or
/// leaves the domain. Reports the first offender in particle order by its stable id.
pub struct StabilityCheck;

impl StabilityCheck {
    /// Stage name.
    pub const NAME: &'static str = "stability";
}

impl Stage for StabilityCheck {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn access(&self) -> Option<Access> {
        Some(Access::new(
            &[Field::Position, Field::Velocity, Field::Mass],
            &[],
        ))
    }

    fn run(&mut self, world: &mut World, stats: &mut StepStats) -> Result<(), SimError> {
        use rayon::prelude::*;
        let f = &world.fluid;
        let limit = world.params.max_speed;
        let per = world.neighborhood.periodicity;
        let domain = world.params.domain;
        let problem = (0..f.len())
            .into_par_iter()
            .with_min_len(parallel::CHUNK)
            .find_first(|&i| {
                let (x, v) = (f.position[i], f.velocity[i]);
                !x.is_finite()
                    || !v.is_finite()
                    || v.length() > limit
                    || domain.is_some_and(|d| {
                        (0..3).any(|a| {
                            !per.is_axis_periodic(a) && (x[a] < d.min[a] || x[a] > d.max[a])
                        })
                    })
            });
        if let Some(i) = problem {
            let (x, v) = (f.position[i], f.velocity[i]);
            let reason = if !x.is_finite() || !v.is_finite() {
                format!("non-finite state (position {x}, velocity {v})")
            } else if v.length() > limit {
                format!(
                    "speed {:.4} m/s exceeds the bound {limit:.4} m/s",
                    v.length()
                )
            } else {
                format!("left the domain at {x}")
            };
            return Err(InstabilityError {
                step: world.clock.step,
                time: world.clock.time as f64,
                particle: f.id[i],
                reason,
            }
            .into());
        }
        stats.max_speed = f.max_speed();
        stats.kinetic_energy = f.kinetic_energy();
        Ok(())
    }
}
