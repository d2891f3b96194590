//! Akinci volumes.

mod common;

use common::tol;
use sph_boundary::{BoundaryParticles, Walls, box_container, compute_volumes, sphere};
use sph_kernels::math::{Aabb, Real, Vector, vector};
use sph_kernels::{CubicSpline, Kernel, WendlandC2};
use sph_neighbors::Periodicity;
use sph_neighbors::oracle::brute_force_self;

#[test]
fn isolated_particle_has_the_inverse_self_value() {
    let mut b = BoundaryParticles::new();
    b.push(Vector::ZERO, Vector::Z);
    b.push(vector(10.0, 0.0, 0.0), Vector::Z);
    let k = CubicSpline::new(0.1).expect("valid support radius");
    let lists = brute_force_self(&b.position, 0.1, &Periodicity::none());
    compute_volumes(&mut b, &k, &lists, &Periodicity::none());
    for v in &b.volume {
        assert!((v * k.self_value() - 1.0).abs() < tol(1e-12));
    }
}

fn lattice_sum<K: Kernel>(k: &K, s: Real) -> Real {
    let mut sum = 0.0;
    for i in -4i32..=4 {
        for j in -4i32..=4 {
            for l in -4i32..=4 {
                sum += k.value((vector(i as Real, j as Real, l as Real) * s).length());
            }
        }
    }
    sum
}

/// Inside a thick periodic slab the volume is the inverse lattice number density, and the
/// same for every particle of a layer (periodic images are counted).
fn check_thick_wall<K: Kernel>(k: K) {
    let s = 0.02;
    let h = k.support_radius();
    let side = 6.0 * s;
    let periodicity =
        Periodicity::new(Vector::ZERO, vector(side, side, 1.0), [true, true, false]).unwrap();
    let mut walls = Walls::NONE;
    walls.min[2] = true;
    let inner = Aabb::new(Vector::ZERO, vector(side, side, side));
    let mut b = box_container(inner, s, 5, walls).unwrap();
    let lists = brute_force_self(&b.position, h, &periodicity);
    compute_volumes(&mut b, &k, &lists, &periodicity);
    let sum = lattice_sum(&k, s);
    for (p, v) in b.position.iter().zip(&b.volume) {
        let depth = -p.z;
        if depth > 1.5 * s && depth < 3.5 * s {
            // Layers 2 and 3 of 5: full support on both sides.
            assert!(
                (v * sum - 1.0).abs() < tol(1e-9),
                "{k:?}: {v} vs {}",
                1.0 / sum
            );
        }
    }
    // Translation invariance along the periodic axes: one value per layer.
    for layer in 0..5 {
        let depth = (layer as Real + 0.5) * s;
        let values: Vec<Real> = b
            .position
            .iter()
            .zip(&b.volume)
            .filter(|(p, _)| (p.z + depth).abs() < tol(1e-9))
            .map(|(_, &v)| v)
            .collect();
        assert_eq!(values.len(), 36);
        assert!(
            values
                .iter()
                .all(|v| (v / values[0] - 1.0).abs() < tol(1e-9))
        );
    }
}

#[test]
fn interior_of_a_thick_wall_gets_the_lattice_volume() {
    check_thick_wall(CubicSpline::new(0.04).expect("valid support radius"));
    check_thick_wall(WendlandC2::new(0.04).expect("valid support radius"));
}

#[test]
fn volumes_are_positive_finite_and_deterministic() {
    let s = 0.05;
    let b0 = sphere(vector(0.1, 0.2, 0.3), 0.3, s, 2).unwrap();
    let k = WendlandC2::new(2.0 * s).expect("valid support radius");
    let lists = brute_force_self(&b0.position, 2.0 * s, &Periodicity::none());
    let mut a = b0.clone();
    let mut b = b0.clone();
    compute_volumes(&mut a, &k, &lists, &Periodicity::none());
    compute_volumes(&mut b, &k, &lists, &Periodicity::none());
    assert_eq!(a.volume, b.volume);
    assert!(a.volume.iter().all(|v| v.is_finite() && *v > 0.0));
    // Bounded by the isolated-particle value.
    assert!(a.volume.iter().all(|v| *v < 1.0 / k.self_value()));
}
