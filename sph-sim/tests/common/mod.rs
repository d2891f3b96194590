//! Helpers shared by the integration tests that call solvers on prepared particle sets.

use sph_sim::scene::Scene;
use sph_sim::stages::{DensitySummation, KernelEvaluation, NeighborSearch};
use sph_sim::{Simulation, Vector};

/// A simulation whose pipeline only searches neighbours, evaluates kernels and sums densities:
/// one `step()` prepares the neighbourhood of the current positions without moving anything.
pub fn prepared(scene: &Scene) -> Simulation {
    let mut sim = Simulation::new(scene).expect("valid scene");
    let kept = [
        NeighborSearch::NAME,
        KernelEvaluation::NAME,
        DensitySummation::NAME,
    ];
    // From the last stage back, so that no stage loses the writer of what it reads.
    for name in sim.stage_names().into_iter().rev() {
        if !kept.contains(&name) {
            sim.pipeline_mut().remove(name).expect("a listed stage");
        }
    }
    sim.step().expect("prepare");
    sim
}

/// Sets every fluid particle's velocity to `field(position)`.
pub fn set_velocity(sim: &mut Simulation, mut field: impl FnMut(Vector) -> Vector) {
    let f = &mut sim.world_mut().fluid;
    for i in 0..f.len() {
        f.velocity[i] = field(f.position[i]);
    }
}
