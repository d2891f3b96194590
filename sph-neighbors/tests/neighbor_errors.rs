//! Typed errors of the grid: bad input is reported, never a panic.

// `as Real` casts are no-ops in double precision but needed with the `f32` feature.
#![allow(clippy::unnecessary_cast)]

use sph_kernels::math::{Real, Vector};
use sph_neighbors::{
    CompactHashGrid, NeighborError, NeighborLists, Periodicity, cross_neighbors, self_neighbors,
};

fn v(x: Real, y: Real, z: Real) -> Vector {
    Vector::new(x, y, z)
}

#[test]
fn non_finite_positions() {
    let none = Periodicity::none();
    for bad in [Real::NAN, Real::INFINITY, Real::NEG_INFINITY] {
        let p = [v(0.0, 0.0, 0.0), v(0.1, bad, 0.0), v(bad, 0.0, 0.0)];
        match CompactHashGrid::build(&p, 0.1, &none) {
            Err(NeighborError::NonFinitePosition { index, .. }) => assert_eq!(index, 1),
            other => panic!("expected NonFinitePosition, got {other:?}"),
        }
        assert!(matches!(
            self_neighbors(&p, 0.1, &none),
            Err(NeighborError::NonFinitePosition { index: 1, .. })
        ));
        // Non-finite query point.
        let good = [v(0.0, 0.0, 0.0)];
        let grid = CompactHashGrid::build(&good, 0.1, &none).unwrap();
        let mut out = NeighborLists::new();
        let q = [v(0.0, 0.0, 0.0), v(0.0, 0.0, bad)];
        assert!(matches!(
            grid.query(&good, &q, 0.1, &mut out),
            Err(NeighborError::NonFinitePosition { index: 1, .. })
        ));
        assert!(matches!(
            cross_neighbors(&q, &good, 0.1, &none),
            Err(NeighborError::NonFinitePosition { index: 1, .. })
        ));
    }
}

#[test]
fn invalid_cell_size_and_radius() {
    let none = Periodicity::none();
    let p = [v(0.0, 0.0, 0.0), v(0.05, 0.0, 0.0)];
    for bad in [0.0, -0.1, Real::NAN, Real::INFINITY, -0.0] {
        assert!(
            matches!(
                CompactHashGrid::build(&p, bad, &none),
                Err(NeighborError::InvalidRadius { .. })
            ),
            "cell {bad}"
        );
        assert!(matches!(
            self_neighbors(&p, bad, &none),
            Err(NeighborError::InvalidRadius { .. })
        ));
        let grid = CompactHashGrid::build(&p, 0.1, &none).unwrap();
        let mut out = NeighborLists::new();
        assert!(
            matches!(
                grid.query_self(&p, bad, &mut out),
                Err(NeighborError::InvalidRadius { .. })
            ),
            "radius {bad}"
        );
        assert!(matches!(
            grid.query(&p, &p, bad, &mut out),
            Err(NeighborError::InvalidRadius { .. })
        ));
    }
}

#[test]
fn radius_exceeds_cell() {
    let p = [v(0.0, 0.0, 0.0)];
    let grid = CompactHashGrid::build(&p, 0.1, &Periodicity::none()).unwrap();
    let mut out = NeighborLists::new();
    assert!(matches!(
        grid.query_self(&p, 0.1000001, &mut out),
        Err(NeighborError::RadiusExceedsCell { .. })
    ));
    assert!(matches!(
        grid.query(&p, &p, 0.2, &mut out),
        Err(NeighborError::RadiusExceedsCell { .. })
    ));
    assert!(grid.query_self(&p, 0.1, &mut out).is_ok());
}

#[test]
fn periodic_length_too_short() {
    let per = Periodicity::new(Vector::ZERO, v(1.0, 0.19, 1.0), [false, true, false]).unwrap();
    match CompactHashGrid::build(&[v(0.0, 0.0, 0.0)], 0.1, &per) {
        Err(NeighborError::PeriodTooShort { axis, .. }) => assert_eq!(axis, 1),
        other => panic!("expected PeriodTooShort, got {other:?}"),
    }
    // Exactly two cells is enough.
    let per = Periodicity::new(Vector::ZERO, v(1.0, 0.2, 1.0), [false, true, false]).unwrap();
    assert!(CompactHashGrid::build(&[v(0.0, 0.0, 0.0)], 0.1, &per).is_ok());
}

#[test]
fn length_mismatch() {
    let p = [v(0.0, 0.0, 0.0), v(0.01, 0.0, 0.0)];
    let grid = CompactHashGrid::build(&p, 0.1, &Periodicity::none()).unwrap();
    let mut out = NeighborLists::new();
    assert!(matches!(
        grid.query_self(&p[..1], 0.1, &mut out),
        Err(NeighborError::LengthMismatch {
            expected: 2,
            got: 1
        })
    ));
    assert!(matches!(
        grid.query(&p[..1], &p, 0.1, &mut out),
        Err(NeighborError::LengthMismatch { .. })
    ));
}

#[test]
fn coordinates_out_of_range() {
    // A set spanning more than 2^21 cells along an axis.
    let p = [v(0.0, 0.0, 0.0), v(0.0, 3.0e6, 0.0)];
    match CompactHashGrid::build(&p, 1.0, &Periodicity::none()) {
        Err(NeighborError::CoordinateOutOfRange { index, .. }) => assert_eq!(index, 1),
        other => panic!("expected CoordinateOutOfRange, got {other:?}"),
    }
    // Far from the origin.
    let p = [v(-1.0e30, 0.0, 0.0)];
    assert!(matches!(
        CompactHashGrid::build(&p, 1.0, &Periodicity::none()),
        Err(NeighborError::CoordinateOutOfRange { index: 0, .. })
    ));
    // After an error, the grid of a failed rebuild is empty and still usable.
    let mut grid = CompactHashGrid::build(&[v(0.0, 0.0, 0.0)], 1.0, &Periodicity::none()).unwrap();
    assert!(grid.rebuild(&p).is_err());
    assert!(grid.is_empty());
    grid.rebuild(&[v(0.0, 0.0, 0.0), v(0.5, 0.0, 0.0)]).unwrap();
    let mut out = NeighborLists::new();
    grid.query_self(&[v(0.0, 0.0, 0.0), v(0.5, 0.0, 0.0)], 1.0, &mut out)
        .unwrap();
    assert_eq!(out.pair_count(), 2);
}

#[test]
fn far_query_points_have_no_neighbours() {
    let p = [v(0.0, 0.0, 0.0)];
    let grid = CompactHashGrid::build(&p, 0.1, &Periodicity::none()).unwrap();
    let mut out = NeighborLists::new();
    let q = [
        v(1.0e30, -1.0e30, 0.0),
        v(Real::MAX, 0.0, 0.0),
        v(0.05, 0.0, 0.0),
    ];
    grid.query(&p, &q, 0.1, &mut out).unwrap();
    assert_eq!(out.count(0), 0);
    assert_eq!(out.count(1), 0);
    assert_eq!(out.neighbors(2), &[0]);
}
