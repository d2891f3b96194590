//! Brute-force O(n^2) neighbour search: the test oracle for the grid, never used in production.

use sph_kernels::math::{Real, Vector};

use crate::{NeighborLists, Periodicity};

/// All `j != i` of `positions` within `radius` of each `i` (`|x_i - x_j| < radius`, minimum
/// image on periodic axes), each list ascending.
pub fn brute_force_self(
    positions: &[Vector],
    radius: Real,
    periodicity: &Periodicity,
) -> NeighborLists {
    let r2 = radius * radius;
    let lists: Vec<Vec<u32>> = (0..positions.len())
        .map(|i| {
            (0..positions.len())
                .filter(|&j| {
                    j != i
                        && periodicity
                            .separation(positions[i], positions[j])
                            .length_squared()
                            < r2
                })
                .map(|j| j as u32)
                .collect()
        })
        .collect();
    NeighborLists::from_nested(&lists)
}

/// All `j` of `targets` within `radius` of each query point, each list ascending.
pub fn brute_force_cross(
    queries: &[Vector],
    targets: &[Vector],
    radius: Real,
    periodicity: &Periodicity,
) -> NeighborLists {
    let r2 = radius * radius;
    let lists: Vec<Vec<u32>> = queries
        .iter()
        .map(|&q| {
            (0..targets.len())
                .filter(|&j| periodicity.separation(q, targets[j]).length_squared() < r2)
                .map(|j| j as u32)
                .collect()
        })
        .collect();
    NeighborLists::from_nested(&lists)
}
