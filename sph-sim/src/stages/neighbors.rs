//! The `neighbors` stage: neighbour search, ghosts and the Morton reordering.

use sph_neighbors::{CompactHashGrid, morton_permutation};

use super::{Access, Field, Stage, solver_failed};
use crate::{SimError, StepStats, World};

/// Rebuilds the fluid grid and finds fluid-fluid neighbours, the mirror images of the fluid
/// across container faces and their fluid neighbours, and the fluid-boundary neighbours; every
/// `reorder_interval` steps it first sorts the particles along a Morton curve. Its grids are
/// caches, rebuilt from the positions in every step, and the reordering follows the step
/// number: the stage has no state to save.
pub struct NeighborSearch {
    reorder_interval: u32,
    fluid_grid: Option<CompactHashGrid>,
    boundary_grid: Option<CompactHashGrid>,
    ghost_grid: Option<CompactHashGrid>,
}

impl NeighborSearch {
    /// Stage name.
    pub const NAME: &'static str = "neighbors";
    /// A search; `reorder_interval = 0` never reorders.
    pub fn new(reorder_interval: u32) -> Self {
        Self {
            reorder_interval,
            fluid_grid: None,
            boundary_grid: None,
            ghost_grid: None,
        }
    }
}

impl Stage for NeighborSearch {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn access(&self) -> Option<Access> {
        Some(Access::new(&[Field::Position], &[Field::NeighborLists]))
    }

    fn run(&mut self, world: &mut World, _stats: &mut StepStats) -> Result<(), SimError> {
        let h = world.neighborhood.support_radius;
        let step = world.clock.step;
        let nerr = |source| SimError::Neighbors { step, source };
        if self.reorder_interval > 0 && (step - 1).is_multiple_of(self.reorder_interval as u64) {
            let perm = morton_permutation(&world.fluid.position, h);
            world
                .reorder_fluid(&perm)
                .map_err(solver_failed(step, world.clock.time))?;
        }
        let periodicity = world.neighborhood.periodicity;
        match &mut self.fluid_grid {
            Some(g) => g.rebuild(&world.fluid.position).map_err(nerr)?,
            None => {
                self.fluid_grid = Some(
                    CompactHashGrid::build(&world.fluid.position, h, &periodicity).map_err(nerr)?,
                )
            }
        }
        let grid = self.fluid_grid.as_ref().expect("built above");
        grid.query_self(&world.fluid.position, h, &mut world.neighborhood.fluid)
            .map_err(nerr)?;
        if !world.walls.is_empty() {
            let nb = &mut world.neighborhood;
            world
                .walls
                .generate(&world.fluid.position, h, &mut nb.ghosts);
            match &mut self.ghost_grid {
                Some(g) => g.rebuild(&nb.ghosts.position).map_err(nerr)?,
                None => {
                    self.ghost_grid = Some(
                        CompactHashGrid::build(&nb.ghosts.position, h, &periodicity)
                            .map_err(nerr)?,
                    )
                }
            }
            let ggrid = self.ghost_grid.as_ref().expect("built above");
            ggrid
                .query(&nb.ghosts.position, &world.fluid.position, h, &mut nb.ghost)
                .map_err(nerr)?;
        }
        if !world.boundary.is_empty() {
            if self.boundary_grid.is_none() {
                self.boundary_grid = Some(
                    CompactHashGrid::build(&world.boundary.position, h, &periodicity)
                        .map_err(nerr)?,
                );
            }
            let bgrid = self.boundary_grid.as_ref().expect("built above");
            bgrid
                .query(
                    &world.boundary.position,
                    &world.fluid.position,
                    h,
                    &mut world.neighborhood.boundary,
                )
                .map_err(nerr)?;
        }
        Ok(())
    }
}
