//! Akinci boundary volumes.

use rayon::prelude::*;
use sph_kernels::Kernel;
use sph_neighbors::parallel::CHUNK;
use sph_neighbors::{NeighborLists, Periodicity};

use crate::BoundaryParticles;

/// Sets the Akinci et al. (2012) volume of every boundary particle,
/// `V_b = 1 / (W(0) + sum_k W(x_b - x_k))`, the sum over the boundary neighbours `k` of `b`
/// (`boundary_neighbors`, self lists of the boundary positions within the kernel support that
/// exclude `b` itself, minimum image on periodic axes). A fluid of rest density `rho0` then sees
/// the mass `psi_b = rho0 V_b` (MODEL.md section 5).
///
/// Recompute after merging boundary objects: particles of one object are boundary neighbours
/// of the others. The volume is the inverse number density of the boundary particles, exact
/// inside a uniformly sampled solid; at the surface facing the fluid the kernel support is only
/// partly filled with boundary particles, so the surface layer's volume is overestimated (by
/// 18 % for two or more lattice layers and by 43 % for a single layer with the cubic spline at
/// `h = 2 spacing`), and fluid resting on such a wall is denser than in the bulk; see the crate
/// documentation. Parallel and deterministic.
///
/// # Panics
///
/// If `boundary_neighbors` does not have one list per boundary particle or names a particle
/// that does not exist.
pub fn compute_volumes<K: Kernel>(
    boundary: &mut BoundaryParticles,
    kernel: &K,
    boundary_neighbors: &NeighborLists,
    periodicity: &Periodicity,
) {
    let n = boundary.len();
    assert_eq!(
        boundary_neighbors.len(),
        n,
        "compute_volumes: one neighbour list per boundary particle is needed"
    );
    let positions = &boundary.position;
    boundary.volume.resize(n, 0.0);
    let w0 = kernel.self_value();
    boundary
        .volume
        .par_iter_mut()
        .with_min_len(CHUNK)
        .enumerate()
        .for_each(|(b, v)| {
            let xb = positions[b];
            let sum = boundary_neighbors
                .neighbors(b)
                .iter()
                .map(|&k| kernel.value(periodicity.separation(xb, positions[k as usize]).length()))
                .sum::<sph_kernels::math::Real>();
            *v = 1.0 / (w0 + sum);
        });
}
