//! The pair loops of `StepContext` hand over the minimum-image separation in a periodic box.

use sph_boundary::BoundaryParticles;
use sph_kernels::math::{Real, Vector, vector};
use sph_kernels::{Kernel, WendlandC2};
use sph_neighbors::{Periodicity, self_neighbors};
use sph_solvers::{Neighborhood, StepContext};

/// The shortest of the 27 periodic images of `xi - xj` in the box of side lengths `l`.
fn shortest_image(xi: Vector, xj: Vector, l: Vector) -> Vector {
    let mut best = xi - xj;
    for a in -1..=1 {
        for b in -1..=1 {
            for c in -1..=1 {
                let d = xi - xj + vector(a as Real * l.x, b as Real * l.y, c as Real * l.z);
                if d.length() < best.length() {
                    best = d;
                }
            }
        }
    }
    best
}

#[test]
fn fluid_pairs_carry_the_minimum_image_separation() {
    let (min, max) = (vector(-0.3, 0.0, 0.1), vector(0.5, 0.6, 0.7));
    let periodicity = Periodicity::new(min, max, [true, true, true]).expect("valid box");
    let h: Real = 0.15;
    // A jittered lattice filling the box, so that many pairs straddle the faces.
    let mut positions = Vec::new();
    let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut jitter = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1);
        ((state >> 11) as Real / (1u64 << 53) as Real - 0.5) * 0.04
    };
    for i in 0..8 {
        for j in 0..6 {
            for k in 0..6 {
                let p = min + vector(i as Real + 0.5, j as Real + 0.5, k as Real + 0.5) * 0.1;
                positions.push(periodicity.wrap(p + vector(jitter(), jitter(), jitter())));
            }
        }
    }
    let kernel = WendlandC2::new(h).expect("valid support radius");
    let mut neighborhood = Neighborhood {
        periodicity,
        fluid: self_neighbors(&positions, h, &periodicity).expect("search"),
        ..Neighborhood::default()
    };
    neighborhood.evaluate_kernel(&kernel, &positions, &[]);
    let boundary = BoundaryParticles::default();
    let ctx = StepContext {
        neighborhood: &neighborhood,
        boundary: &boundary,
        dt: 1e-3,
        flow_dt: 1e-3,
        body_force: Vector::ZERO,
        velocity_gradients: None,
    };
    let length = max - min;
    let (mut pairs, mut across) = (0, 0);
    for i in 0..positions.len() {
        let mut seen = Vec::new();
        ctx.fluid_pairs(i, &positions, |pair| {
            let expected = shortest_image(positions[i], positions[pair.index], length);
            assert!(
                (pair.separation - expected).length() < 1e-12,
                "pair ({i}, {}): {} against {expected}",
                pair.index,
                pair.separation
            );
            assert!((pair.distance() - expected.length()).abs() < 1e-12);
            assert!(pair.distance() < h);
            // The kernel values handed over are those of this separation.
            let (w, g) = kernel.value_and_gradient(expected);
            assert!((pair.w - w).abs() <= 1e-12 * w.abs().max(1.0));
            assert!((pair.grad - g).length() <= 1e-9 * g.length().max(1.0));
            if (positions[i] - positions[pair.index]).length() > h {
                across += 1;
            }
            pairs += 1;
            seen.push(pair.index);
        });
        // The same neighbours, in the same order, as the plain loop.
        let mut plain = Vec::new();
        ctx.for_fluid(i, |j, _, _| plain.push(j));
        assert_eq!(seen, plain);
    }
    assert!(pairs > 1000, "pairs checked: {pairs}");
    assert!(across > 100, "pairs across a periodic face: {across}");
}
