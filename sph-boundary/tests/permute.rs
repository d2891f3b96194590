//! `BoundaryParticles::permute` moves all four arrays, and refuses what is not a permutation.

use sph_boundary::{BoundaryError, BoundaryParticles};
use sph_kernels::math::{Real, Vector};
use sph_neighbors::invert_permutation;

const N: u32 = 9;

/// Particles `order`, every array's value depending on the particle.
fn particles(order: &[u32]) -> BoundaryParticles {
    let mut b = BoundaryParticles::new();
    for &k in order {
        let x = k as Real;
        b.push(Vector::new(x, 1.0, -x), Vector::new(0.0, x, 1.0));
    }
    for (i, &k) in order.iter().enumerate() {
        let x = k as Real;
        b.volume[i] = 1e-6 * (x + 1.0);
        b.velocity[i] = Vector::new(x * x, 0.0, 2.0);
    }
    b
}

fn shuffle() -> Vec<u32> {
    (0..N).map(|k| (4 * k + 5) % N).collect()
}

#[test]
fn permute_moves_every_array() {
    let perm = shuffle();
    let mut b = particles(&(0..N).collect::<Vec<_>>());
    b.permute(&perm).expect("a permutation");
    assert_eq!(b, particles(&perm));
    let inverse = invert_permutation(&perm).expect("a permutation");
    b.permute(&inverse).expect("a permutation");
    assert_eq!(b, particles(&(0..N).collect::<Vec<_>>()));
}

#[test]
fn permute_refuses_bad_input_and_changes_nothing() {
    let b = particles(&(0..N).collect::<Vec<_>>());
    let mut repeated: Vec<u32> = (0..N).collect();
    repeated[0] = 1;
    let short: Vec<u32> = (0..N - 1).collect();
    for perm in [repeated, short] {
        let mut c = b.clone();
        let e = c.permute(&perm).expect_err("not a permutation");
        assert!(matches!(e, BoundaryError::Permutation(_)), "{e}");
        assert_eq!(c, b);
    }
    let mut uneven = b.clone();
    uneven.volume.pop();
    let before = uneven.clone();
    let e = uneven.permute(&shuffle()).expect_err("uneven arrays");
    assert!(e.to_string().contains("8 volumes"), "{e}");
    assert_eq!(uneven, before);
}
