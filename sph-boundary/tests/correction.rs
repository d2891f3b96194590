//! Position correction against penetration (MODEL.md section 5).

mod common;

use common::{Rng, tol};
use proptest::prelude::*;
use sph_boundary::{
    BoundaryParticles, Walls, box_container, correct_positions, correct_positions_and_velocities,
};
use sph_kernels::math::{Aabb, Real, Vector, vector};
use sph_neighbors::Periodicity;
use sph_neighbors::oracle::brute_force_cross;

const S: Real = 0.02;
const H: Real = 2.0 * S;
const SIDE: Real = 6.0 * S;

/// A periodic floor of three layers under the box [0, SIDE]^2 x [0, SIDE].
fn floor() -> (BoundaryParticles, Periodicity) {
    let mut walls = Walls::NONE;
    walls.min[2] = true;
    let inner = Aabb::new(Vector::ZERO, vector(SIDE, SIDE, SIDE));
    let b = box_container(inner, S, 3, walls).unwrap();
    let p = Periodicity::new(Vector::ZERO, vector(SIDE, SIDE, 1.0), [true, true, false]).unwrap();
    (b, p)
}

fn min_distance(x: Vector, b: &BoundaryParticles, p: &Periodicity) -> Real {
    b.position
        .iter()
        .map(|&y| p.separation(x, y).length())
        .fold(Real::INFINITY, Real::min)
}

/// Neighbour lists with a margin: the correction may move a particle by more than a spacing.
fn lists(x: &[Vector], b: &BoundaryParticles, p: &Periodicity) -> sph_neighbors::NeighborLists {
    brute_force_cross(x, &b.position, 1.5 * H, p)
}

#[test]
fn particle_on_a_wall_particle_goes_to_the_first_fluid_layer() {
    let (b, p) = floor();
    let start = vector(2.5 * S, 3.5 * S, -0.5 * S); // exactly on a layer-0 particle
    let mut x = vec![start];
    let l = lists(&x, &b, &p);
    let n = correct_positions(&mut x, &l, &b, H, &p);
    assert_eq!(n, 1);
    assert!(
        (x[0] - vector(2.5 * S, 3.5 * S, 0.5 * S)).length() < tol(1e-12),
        "{:?}",
        x[0]
    );
}

#[test]
fn particles_away_from_the_wall_are_not_moved() {
    let (b, p) = floor();
    let mut rng = Rng::new(1);
    // At least half a spacing above the face, hence at least 0.5 h from every wall particle;
    // the fluid lattice's first layer sits exactly at 0.5 h.
    let mut x: Vec<Vector> = (0..300)
        .map(|_| {
            vector(
                rng.range(0.0, SIDE),
                rng.range(0.0, SIDE),
                rng.range(0.5 * S, SIDE),
            )
        })
        .collect();
    for i in 0..6 {
        for j in 0..6 {
            x.push(vector(
                (i as Real + 0.5) * S,
                (j as Real + 0.5) * S,
                0.5 * S,
            ));
        }
    }
    let before = x.clone();
    let l = lists(&x, &b, &p);
    let n = correct_positions(&mut x, &l, &b, H, &p);
    assert_eq!(n, 0);
    assert_eq!(x, before);
}

#[test]
fn penetrated_particles_are_put_back_on_the_fluid_side() {
    let (b, p) = floor();
    let mut rng = Rng::new(2);
    // From between the second and third wall layers up to just above the face.
    let mut x: Vec<Vector> = (0..400)
        .map(|_| {
            vector(
                rng.range(0.0, SIDE),
                rng.range(0.0, SIDE),
                rng.range(-2.0 * S, 0.45 * S),
            )
        })
        .collect();
    let too_close = x
        .iter()
        .filter(|&&y| min_distance(y, &b, &p) < 0.5 * H * (1.0 - tol(1e-4)))
        .count();
    let before = x.clone();
    let l = lists(&x, &b, &p);
    let n = correct_positions(&mut x, &l, &b, H, &p);
    assert_eq!(n, too_close);
    for (x0, x1) in before.iter().zip(&x) {
        let d = min_distance(*x1, &b, &p);
        assert!(d > 0.5 * H * 0.99, "{x0:?} -> {x1:?}: {}", d / H);
        assert!(x1.z > 0.0, "{x0:?} -> {x1:?} is not on the fluid side");
        assert!(x1.z >= x0.z);
        // Straight up: the floor's normals are all +z.
        assert!((x1.x - x0.x).abs() < tol(1e-12) && (x1.y - x0.y).abs() < tol(1e-12));
    }
    // Deterministic.
    let mut again = before.clone();
    assert_eq!(correct_positions(&mut again, &l, &b, H, &p), n);
    assert_eq!(again, x);
}

#[test]
fn corner_penetration_of_a_closed_box_ends_inside() {
    let inner = Aabb::new(Vector::ZERO, vector(0.2, 0.2, 0.2));
    let b = box_container(inner, S, 3, Walls::ALL).unwrap();
    let p = Periodicity::none();
    let mut rng = Rng::new(3);
    let mut x: Vec<Vector> = (0..200)
        .map(|_| {
            let c = vector(
                rng.range(-1.5, 0.4),
                rng.range(-1.5, 0.4),
                rng.range(-1.5, 0.4),
            );
            c * S
        })
        .collect();
    // And near the opposite corner.
    x.extend((0..200).map(|_| {
        inner.max
            - vector(
                rng.range(-1.5, 0.4),
                rng.range(-1.5, 0.4),
                rng.range(-1.5, 0.4),
            ) * S
    }));
    let l = lists(&x, &b, &p);
    let n = correct_positions(&mut x, &l, &b, H, &p);
    assert!(n > 300);
    for y in &x {
        assert!(inner.contains(*y), "{y:?} left the box");
        assert!(min_distance(*y, &b, &p) > 0.5 * H * 0.99, "{y:?}");
    }
}

#[test]
fn velocities_lose_their_component_into_the_wall() {
    let (mut b, p) = floor();
    let mut x = vec![
        vector(2.5 * S, 2.5 * S, 0.0),      // too close, moving in
        vector(3.3 * S, 1.2 * S, -0.2 * S), // too close, moving away
        vector(1.5 * S, 1.5 * S, 2.0 * S),  // far
    ];
    let mut v = vec![
        vector(1.0, 0.5, -2.0),
        vector(1.0, 0.0, 0.5),
        vector(0.0, 0.0, -3.0),
    ];
    let l = lists(&x, &b, &p);
    let n = correct_positions_and_velocities(&mut x, &mut v, &l, &b, H, &p);
    assert_eq!(n, 2);
    assert_eq!(v[0], vector(1.0, 0.5, 0.0));
    assert_eq!(v[1], vector(1.0, 0.0, 0.5));
    assert_eq!(v[2], vector(0.0, 0.0, -3.0));
    // Relative to a moving wall (a floor moving up at 1 m/s): the particle keeps the wall's
    // normal velocity.
    b.set_velocity(vector(0.0, 0.0, 1.0));
    let mut x = vec![vector(2.5 * S, 2.5 * S, 0.0)];
    let mut v = vec![vector(0.2, 0.0, 0.5)];
    let l = lists(&x, &b, &p);
    correct_positions_and_velocities(&mut x, &mut v, &l, &b, H, &p);
    assert!(
        (v[0] - vector(0.2, 0.0, 1.0)).length() < tol(1e-12),
        "{:?}",
        v[0]
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Whatever the depth of penetration into the three-layer floor, the particle ends at least
    /// ~0.5 h from the wall on the fluid side, and a particle that was not too close stays.
    #[test]
    fn correction_invariants(
        fx in 0.0f64..1.0, fy in 0.0f64..1.0, depth in -2.2f64..2.0,
    ) {
        let (b, p) = floor();
        let start = vector(fx as Real * SIDE, fy as Real * SIDE, depth as Real * S);
        let was_close = min_distance(start, &b, &p) < 0.5 * H * (1.0 - tol(1e-4));
        let mut x = vec![start];
        let l = lists(&x, &b, &p);
        let n = correct_positions(&mut x, &l, &b, H, &p);
        prop_assert_eq!(n, was_close as usize);
        if was_close {
            prop_assert!(min_distance(x[0], &b, &p) > 0.5 * H * 0.99);
            prop_assert!(x[0].z > 0.0);
        } else {
            prop_assert_eq!(x[0], start);
        }
    }
}
