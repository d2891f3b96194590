//! Property tests of the compact-hash grid against the brute-force oracle.

// `as Real` casts are no-ops in double precision but needed with the `f32` feature.
#![allow(clippy::unnecessary_cast)]

use proptest::prelude::*;
use sph_kernels::math::{Real, Vector};
use sph_neighbors::oracle::{brute_force_cross, brute_force_self};
use sph_neighbors::{CompactHashGrid, NeighborLists, Periodicity, cross_neighbors, self_neighbors};

fn v(x: Real, y: Real, z: Real) -> Vector {
    Vector::new(x, y, z)
}

fn points(max: usize, lo: Real, hi: Real) -> impl Strategy<Value = Vec<Vector>> {
    prop::collection::vec(
        (lo..hi, lo..hi, lo..hi).prop_map(|(x, y, z)| v(x, y, z)),
        0..max,
    )
}

/// Grid self query, checked against the oracle, plus internal consistency of the lists.
fn check_self(
    positions: &[Vector],
    radius: Real,
    cell: Real,
    per: &Periodicity,
) -> Result<(), TestCaseError> {
    let grid = CompactHashGrid::build(positions, cell, per).unwrap();
    prop_assert_eq!(grid.len(), positions.len());
    let mut out = NeighborLists::new();
    grid.query_self(positions, radius, &mut out).unwrap();
    prop_assert_eq!(out.len(), positions.len());
    let expected = brute_force_self(positions, radius, per);
    prop_assert_eq!(out.sorted(), expected);
    Ok(())
}

fn check_cross(
    queries: &[Vector],
    targets: &[Vector],
    radius: Real,
    cell: Real,
    per: &Periodicity,
) -> Result<(), TestCaseError> {
    let grid = CompactHashGrid::build(targets, cell, per).unwrap();
    let mut out = NeighborLists::new();
    grid.query(targets, queries, radius, &mut out).unwrap();
    prop_assert_eq!(out.len(), queries.len());
    prop_assert_eq!(
        out.sorted(),
        brute_force_cross(queries, targets, radius, per)
    );
    Ok(())
}

/// Periodicity over `[min, min + len)` on the flagged axes.
fn periodic_box(min: Vector, len: Vector, axes: [bool; 3]) -> Periodicity {
    Periodicity::new(min, min + len, axes).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn random_sets(p in points(300, -1.0, 1.0), radius in 0.02 as Real..0.6, extra in 1.0 as Real..2.0) {
        check_self(&p, radius, radius, &Periodicity::none())?;
        check_self(&p, radius, radius * extra, &Periodicity::none())?;
    }

    #[test]
    fn tiny_sets(p in points(3, -0.1, 0.1), radius in 0.01 as Real..0.2) {
        check_self(&p, radius, radius, &Periodicity::none())?;
    }

    #[test]
    fn all_in_one_cell(p in points(60, 0.0, 0.999), cell in 0.1 as Real..2.0, frac in 0.1 as Real..1.0) {
        let p: Vec<Vector> = p.iter().map(|x| *x * cell).collect();
        let grid = CompactHashGrid::build(&p, cell, &Periodicity::none()).unwrap();
        prop_assert!(grid.occupied_cells() <= 1);
        check_self(&p, cell * frac, cell, &Periodicity::none())?;
    }

    #[test]
    fn on_faces_and_corners(
        cells in prop::collection::vec((-4i32..4, -4i32..4, -4i32..4, 0u8..4), 0..150),
        cell in prop::sample::select(vec![0.05 as Real, 0.1, 0.025, 1.0, 0.3, 1.0 / 3.0]),
    ) {
        // Coordinates that are exact multiples of the cell size, some at half cells.
        let p: Vec<Vector> = cells
            .iter()
            .map(|&(i, j, k, h)| {
                let half = if h == 0 { 0.5 } else { 0.0 };
                v(i as Real * cell, (j as Real + half) * cell, k as Real * cell)
            })
            .collect();
        check_self(&p, cell, cell, &Periodicity::none())?;
        check_self(&p, cell * 0.5, cell, &Periodicity::none())?;
        check_cross(&p, &p, cell, cell, &Periodicity::none())?;
    }

    #[test]
    fn negative_and_large(p in points(150, -0.5, 0.5), offset in prop::sample::select(vec![-1.0e6 as Real, 1.0e6, -12345.678, 3.0e5]), radius in 0.05 as Real..0.3) {
        // Single precision resolves only 2^23 cells from the origin: stay 100 times closer.
        let offset = if std::mem::size_of::<Real>() == 4 { offset * 0.01 } else { offset };
        let p: Vec<Vector> = p.iter().map(|x| *x + v(offset, -offset, offset * 0.5)).collect();
        check_self(&p, radius, radius, &Periodicity::none())?;
    }

    #[test]
    fn periodic_wrap(
        p in points(200, -1.0, 2.0),
        axes in prop::array::uniform3(any::<bool>()),
        len in prop::array::uniform3(2.0 as Real..5.5),
        radius in 0.05 as Real..0.4,
        min in prop::array::uniform3(-0.5 as Real..0.5),
    ) {
        // Box lengths between 2 and 5.5 cells: includes axes with 2 cells, where the stencil's
        // -1 and +1 cells coincide. Points lie up to one box length outside the box.
        let per = periodic_box(v(min[0], min[1], min[2]), v(len[0], len[1], len[2]) * radius, axes);
        let l = per.length();
        let p: Vec<Vector> = p.iter().map(|x| v(min[0], min[1], min[2]) + *x * l.max(Vector::splat(radius * 3.0))).collect();
        check_self(&p, radius, radius, &per)?;
        check_self(&p, radius * 0.7, radius, &per)?;
        check_cross(&p[..p.len() / 2], &p[p.len() / 2..], radius, radius, &per)?;
        // The same points wrapped into the box, as a simulation keeps them: the grid then
        // takes each stencil cell's periodic image for all its candidates. Queries stay
        // unwrapped.
        let wrapped: Vec<Vector> = p.iter().map(|x| per.wrap(*x)).collect();
        check_self(&wrapped, radius, radius, &per)?;
        check_self(&wrapped, radius * 0.7, radius, &per)?;
        check_cross(&p[..p.len() / 2], &wrapped[p.len() / 2..], radius, radius, &per)?;
    }

    #[test]
    fn periodic_lattice_on_faces(
        n in prop::array::uniform3(2usize..6),
        axes in prop::array::uniform3(any::<bool>()),
        cell in prop::sample::select(vec![0.05 as Real, 0.1, 1.0]),
    ) {
        let len = v(n[0] as Real, n[1] as Real, n[2] as Real) * cell;
        let per = periodic_box(Vector::ZERO, len, axes);
        let mut p = Vec::new();
        for i in 0..2 * n[0] {
            for j in 0..2 * n[1] {
                for k in 0..2 * n[2] {
                    p.push(v(i as Real, j as Real, k as Real) * (cell * 0.5));
                }
            }
        }
        check_self(&p, cell, cell, &per)?;
    }

    #[test]
    fn cross_query(q in points(150, -1.5, 1.5), t in points(150, -1.0, 1.0), radius in 0.05 as Real..0.5, extra in 1.0 as Real..1.5) {
        check_cross(&q, &t, radius, radius * extra, &Periodicity::none())?;
        let conv = cross_neighbors(&q, &t, radius, &Periodicity::none()).unwrap();
        prop_assert_eq!(conv.sorted(), brute_force_cross(&q, &t, radius, &Periodicity::none()));
    }

    #[test]
    fn thread_count_independent(p in points(2000, -1.0, 1.0), radius in 0.05 as Real..0.2) {
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| {
                let grid = CompactHashGrid::build(&p, radius, &Periodicity::none()).unwrap();
                let mut own = NeighborLists::new();
                grid.query_self(&p, radius, &mut own).unwrap();
                let mut cross = NeighborLists::new();
                grid.query(&p, &p[..p.len() / 3], radius, &mut cross).unwrap();
                (grid.sorted_indices().to_vec(), own, cross)
            })
        };
        let one = run(1);
        let two = run(2);
        let three = run(3);
        prop_assert_eq!(&one, &two);
        prop_assert_eq!(&one, &three);
    }

    #[test]
    fn rebuild_matches_fresh(a in points(300, -1.0, 1.0), b in points(300, -2.0, 0.5), radius in 0.05 as Real..0.4) {
        let per = Periodicity::none();
        let mut grid = CompactHashGrid::build(&a, radius, &per).unwrap();
        let mut out = NeighborLists::new();
        grid.query_self(&a, radius, &mut out).unwrap();
        grid.rebuild(&b).unwrap();
        grid.query_self(&b, radius, &mut out).unwrap();
        let fresh = self_neighbors(&b, radius, &per).unwrap();
        prop_assert_eq!(&out, &fresh);
        prop_assert_eq!(out.sorted(), brute_force_self(&b, radius, &per));
    }
}

#[test]
fn empty_sets() {
    let per = Periodicity::none();
    let grid = CompactHashGrid::build(&[], 0.1, &per).unwrap();
    assert!(grid.is_empty());
    assert_eq!(grid.occupied_cells(), 0);
    let mut out = NeighborLists::new();
    grid.query_self(&[], 0.1, &mut out).unwrap();
    assert_eq!(out.len(), 0);
    assert_eq!(out.pair_count(), 0);
    let q = [v(0.0, 0.0, 0.0), v(1.0, 2.0, 3.0)];
    grid.query(&[], &q, 0.1, &mut out).unwrap();
    assert_eq!(out.len(), 2);
    assert_eq!(out.pair_count(), 0);
    let grid = CompactHashGrid::build(&q, 0.1, &per).unwrap();
    grid.query(&q, &[], 0.1, &mut out).unwrap();
    assert_eq!(out.len(), 0);
    let periodic = Periodicity::new(Vector::ZERO, Vector::ONE, [true; 3]).unwrap();
    assert_eq!(self_neighbors(&[], 0.1, &periodic).unwrap().len(), 0);
}

#[test]
fn single_particle_and_pair() {
    let per = Periodicity::none();
    let one = self_neighbors(&[v(0.3, -0.2, 7.0)], 0.1, &per).unwrap();
    assert_eq!(one.len(), 1);
    assert_eq!(one.count(0), 0);
    let two = self_neighbors(&[v(0.0, 0.0, 0.0), v(0.0999, 0.0, 0.0)], 0.1, &per).unwrap();
    assert_eq!(two.neighbors(0), &[1]);
    assert_eq!(two.neighbors(1), &[0]);
    // Exactly at the radius: not a neighbour (strict inequality).
    let far = self_neighbors(&[v(0.0, 0.0, 0.0), v(0.5, 0.0, 0.0)], 0.5, &per).unwrap();
    assert_eq!(far.pair_count(), 0);
}

#[test]
fn coincident_particles() {
    let p = vec![v(0.1, 0.1, 0.1); 5];
    let lists = self_neighbors(&p, 0.1, &Periodicity::none()).unwrap();
    for i in 0..5 {
        let expected: Vec<u32> = (0..5).filter(|&j| j != i).collect();
        assert_eq!(lists.neighbors(i as usize), expected.as_slice());
    }
}

#[test]
fn periodic_wrap_around_each_axis() {
    for axis in 0..3 {
        let mut flags = [false; 3];
        flags[axis] = true;
        let per = Periodicity::new(Vector::ZERO, Vector::ONE, flags).unwrap();
        let mut a = Vector::splat(0.5);
        let mut b = Vector::splat(0.5);
        a[axis] = 0.01;
        b[axis] = 0.98;
        let lists = self_neighbors(&[a, b], 0.05, &per).unwrap();
        assert_eq!(lists.neighbors(0), &[1], "axis {axis}");
        assert_eq!(lists.neighbors(1), &[0], "axis {axis}");
        let plain = self_neighbors(&[a, b], 0.05, &Periodicity::none()).unwrap();
        assert_eq!(plain.pair_count(), 0);
    }
}

#[test]
fn list_order_is_documented_order() {
    // Within one cell, neighbours come in increasing index order.
    let p: Vec<Vector> = (0..10)
        .map(|i| v(0.001 * i as Real, 0.0, 0.0))
        .rev()
        .collect();
    let lists = self_neighbors(&p, 0.5, &Periodicity::none()).unwrap();
    for i in 0..10 {
        let l = lists.neighbors(i);
        assert!(l.windows(2).all(|w| w[0] < w[1]));
    }
}

#[test]
fn output_reuse_across_sizes() {
    let per = Periodicity::none();
    let big: Vec<Vector> = (0..1000)
        .map(|i| v((i % 10) as Real, ((i / 10) % 10) as Real, (i / 100) as Real) * 0.05)
        .collect();
    let small = &big[..10];
    let mut grid = CompactHashGrid::build(&big, 0.06, &per).unwrap();
    let mut out = NeighborLists::new();
    grid.query_self(&big, 0.06, &mut out).unwrap();
    assert_eq!(out.sorted(), brute_force_self(&big, 0.06, &per));
    grid.rebuild(small).unwrap();
    grid.query_self(small, 0.06, &mut out).unwrap();
    assert_eq!(out.sorted(), brute_force_self(small, 0.06, &per));
    assert!(grid.heap_bytes() > 0);
    let before = out.clone();
    grid.release_scratch();
    grid.query_self(small, 0.06, &mut out).unwrap();
    assert_eq!(out, before);
}

/// `min..max` points spread over the unit cube.
fn unit_cube_points(min: usize, max: usize) -> impl Strategy<Value = Vec<Vector>> {
    prop::collection::vec(
        (0.0 as Real..1.0, 0.0 as Real..1.0, 0.0 as Real..1.0).prop_map(|(x, y, z)| v(x, y, z)),
        min..max,
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 8, ..ProptestConfig::default() })]

    /// Sets of several self-query work chunks (about a thousand particles each), whose lists the
    /// query assembles from several chunk buffers into the CSR arrays, in random and in Morton
    /// order, in boxes with and without periodic axes; the exact lists (not only their sets)
    /// are the same on 1 and 3 threads.
    #[test]
    fn many_chunks_against_oracle(
        p in unit_cube_points(1500, 2500),
        axes in prop::array::uniform3(any::<bool>()),
        cells in prop::array::uniform3(3usize..9),
        radius in 0.05 as Real..0.2,
        morton in any::<bool>(),
    ) {
        let len = v(cells[0] as Real, cells[1] as Real, cells[2] as Real) * radius;
        let per = periodic_box(Vector::ZERO, len, axes);
        let mut p: Vec<Vector> = p.iter().map(|x| *x * len).collect();
        if morton {
            let perm = sph_neighbors::morton_permutation(&p, radius);
            sph_neighbors::apply_permutation(&mut p, &perm, &mut Vec::new()).unwrap();
        }
        check_self(&p, radius, radius, &per)?;
        check_cross(&p[..p.len() / 3], &p, radius, radius, &per)?;
        let lists = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| self_neighbors(&p, radius, &per).unwrap())
        };
        prop_assert_eq!(lists(1), lists(3));
    }
}
