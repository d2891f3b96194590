//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::collections::HashMap;

use sph_kernels::math::{Real, Vector};

/// Deterministic pseudo-random numbers (SplitMix64).
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> Real {
        ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64) as Real
    }

    /// Uniform in [a, b).
    pub fn range(&mut self, a: Real, b: Real) -> Real {
        a + (b - a) * self.unit()
    }

    /// Uniform direction on the unit sphere.
    pub fn direction(&mut self) -> Vector {
        let z = self.range(-1.0, 1.0);
        let phi = self.range(0.0, std::f64::consts::TAU as Real);
        let r = (1.0 - z * z).max(0.0).sqrt();
        Vector::new(r * phi.cos(), r * phi.sin(), z)
    }
}

/// A uniform grid over points for nearest-point queries.
pub struct PointGrid<'a> {
    points: &'a [Vector],
    cell: Real,
    cells: HashMap<[i64; 3], Vec<usize>>,
}

impl<'a> PointGrid<'a> {
    pub fn new(points: &'a [Vector], cell: Real) -> Self {
        let mut cells: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
        for (i, &p) in points.iter().enumerate() {
            cells.entry(key(p, cell)).or_default().push(i);
        }
        Self {
            points,
            cell,
            cells,
        }
    }

    /// Distance from `q` to the nearest point other than `skip`, searching rings of cells
    /// outward (exact).
    pub fn nearest(&self, q: Vector, skip: Option<usize>) -> Real {
        let c = key(q, self.cell);
        let mut best = Real::INFINITY;
        for ring in 0i64..64 {
            // Any point in ring `ring` or further is at least `(ring - 1) cell` away.
            if ring > 0 && best <= (ring - 1) as Real * self.cell {
                break;
            }
            for dx in -ring..=ring {
                for dy in -ring..=ring {
                    for dz in -ring..=ring {
                        if dx.abs().max(dy.abs()).max(dz.abs()) != ring {
                            continue;
                        }
                        if let Some(list) = self.cells.get(&[c[0] + dx, c[1] + dy, c[2] + dz]) {
                            for &j in list {
                                if Some(j) != skip {
                                    best = best.min((self.points[j] - q).length());
                                }
                            }
                        }
                    }
                }
            }
        }
        best
    }

    /// Nearest-neighbour distance of every point.
    pub fn nearest_neighbor_distances(&self) -> Vec<Real> {
        (0..self.points.len())
            .map(|i| self.nearest(self.points[i], Some(i)))
            .collect()
    }
}

fn key(p: Vector, cell: Real) -> [i64; 3] {
    (p / cell).floor().to_array().map(|c| c as i64)
}

pub fn min(values: &[Real]) -> Real {
    values.iter().copied().fold(Real::INFINITY, Real::min)
}

pub fn max(values: &[Real]) -> Real {
    values.iter().copied().fold(Real::NEG_INFINITY, Real::max)
}

pub fn mean(values: &[Real]) -> Real {
    values.iter().sum::<Real>() / values.len() as Real
}

/// Whether every normal has unit length.
pub fn all_unit(normals: &[Vector]) -> bool {
    normals.iter().all(|n| (n.length() - 1.0).abs() < 1.0e-5)
}

/// Whether the workspace is built in single precision (feature `sph-kernels/f32`).
pub const F32: bool = Real::EPSILON > 1.0e-10;

/// A tolerance meant for double precision, widened to what single precision resolves.
pub fn tol(t: Real) -> Real {
    if F32 { t.max(2.0e-4) } else { t }
}

/// The library's rounding tolerance for lattice line counts.
pub const ROUNDING: Real = if 1024.0 * Real::EPSILON > 1.0e-6 {
    1024.0 * Real::EPSILON
} else {
    1.0e-6
};
