//! Morton reordering: bijection, determinism, and neighbour sets preserved after relabelling.

// `as Real` casts are no-ops in double precision but needed with the `f32` feature.
#![allow(clippy::unnecessary_cast)]

use proptest::prelude::*;
use sph_kernels::math::{Real, Vector};
use sph_neighbors::{
    NeighborLists, Periodicity, apply_permutation, invert_permutation, morton_permutation,
    self_neighbors, validate_permutation,
};

fn points(max: usize) -> impl Strategy<Value = Vec<Vector>> {
    prop::collection::vec(
        (-1.0 as Real..1.0, -1.0 as Real..1.0, -1.0 as Real..1.0)
            .prop_map(|(x, y, z)| Vector::new(x, y, z)),
        0..max,
    )
}

/// The lists of the reordered set, translated back to old indices.
fn relabel(new_lists: &NeighborLists, perm: &[u32]) -> NeighborLists {
    let n = perm.len();
    let mut old: Vec<Vec<u32>> = vec![Vec::new(); n];
    for k in 0..n {
        old[perm[k] as usize] = new_lists
            .neighbors(k)
            .iter()
            .map(|&j| perm[j as usize])
            .collect();
    }
    NeighborLists::from_nested(&old).sorted()
}

proptest! {
    #[test]
    fn permutation_is_bijection_and_deterministic(p in points(500), cell in 0.01 as Real..0.5) {
        let perm = morton_permutation(&p, cell);
        prop_assert_eq!(perm.len(), p.len());
        prop_assert!(validate_permutation(&perm).is_ok());
        let inv = invert_permutation(&perm).unwrap();
        for (k, &o) in perm.iter().enumerate() {
            prop_assert_eq!(inv[o as usize] as usize, k);
        }
        let single = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        prop_assert_eq!(single.install(|| morton_permutation(&p, cell)), perm);
    }

    #[test]
    fn neighbour_sets_survive_relabelling(p in points(400), radius in 0.05 as Real..0.4) {
        let none = Periodicity::none();
        let before = self_neighbors(&p, radius, &none).unwrap().sorted();
        let perm = morton_permutation(&p, radius);
        let mut q = p.clone();
        let mut scratch = Vec::new();
        apply_permutation(&mut q, &perm, &mut scratch).unwrap();
        for (k, &o) in perm.iter().enumerate() {
            prop_assert_eq!(q[k], p[o as usize]);
        }
        let after = self_neighbors(&q, radius, &none).unwrap();
        prop_assert_eq!(relabel(&after, &perm), before);
    }
}

#[test]
fn cells_are_contiguous_after_reordering() {
    // A lattice in scan order: after reordering, particles of one cell are consecutive.
    let mut p = Vec::new();
    for i in 0..8 {
        for j in 0..8 {
            for k in 0..8 {
                p.push(Vector::new(k as Real, j as Real, i as Real) * 0.25 + Vector::splat(0.1));
            }
        }
    }
    let perm = morton_permutation(&p, 0.5);
    let mut q = p.clone();
    apply_permutation(&mut q, &perm, &mut Vec::new()).unwrap();
    let cell = |x: Vector| (x / 0.5).floor();
    for chunk in q.chunks(8) {
        assert!(chunk.iter().all(|&x| cell(x) == cell(chunk[0])));
    }
    // Z-order: the first 64 particles fill the first 2 x 2 x 2 block of cells.
    assert!(q[..64].iter().all(|x| x.max_element() < 1.0));
}

#[test]
fn ids_follow_their_particles() {
    let p: Vec<Vector> = (0..1000)
        .map(|i| {
            let f = i as Real;
            Vector::new(
                (f * 0.7371).fract(),
                (f * 0.3119).fract(),
                (f * 0.5813).fract(),
            )
        })
        .collect();
    let mut positions = p.clone();
    let mut velocities: Vec<Vector> = p.iter().map(|x| *x * 2.0 + Vector::X).collect();
    let mut ids: Vec<u64> = (0..1000).map(|i| 10_000 + i as u64).collect();
    let mut scratch_v = Vec::new();
    let mut scratch_id = Vec::new();
    // Two reorderings in a row, as a simulation would do every few steps.
    for cell in [0.1, 0.037] {
        let perm = morton_permutation(&positions, cell);
        validate_permutation(&perm).unwrap();
        apply_permutation(&mut positions, &perm, &mut scratch_v).unwrap();
        apply_permutation(&mut velocities, &perm, &mut scratch_v).unwrap();
        apply_permutation(&mut ids, &perm, &mut scratch_id).unwrap();
    }
    assert_ne!(positions, p);
    for k in 0..1000 {
        let original = (ids[k] - 10_000) as usize;
        assert_eq!(positions[k], p[original]);
        assert_eq!(velocities[k], p[original] * 2.0 + Vector::X);
    }
    let mut seen = ids.clone();
    seen.sort_unstable();
    assert_eq!(seen, (10_000..11_000).collect::<Vec<u64>>());
}

#[test]
fn degenerate_inputs() {
    assert!(morton_permutation(&[], 0.1).is_empty());
    let p = [
        Vector::new(1.0, 2.0, 3.0),
        Vector::new(Real::NAN, 0.0, 0.0),
        Vector::ZERO,
    ];
    let perm = morton_permutation(&p, 0.1);
    validate_permutation(&perm).unwrap();
    assert_eq!(perm[2], 1, "non-finite positions sort last");
    assert_eq!(morton_permutation(&p, -1.0), vec![0, 1, 2]);
    assert_eq!(morton_permutation(&p, Real::NAN), vec![0, 1, 2]);
}
