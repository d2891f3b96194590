//! Fields of the particles at the vertices of a surface, interpolated with the scene's kernel.
//!
//! Each vertex takes the linear fit of its neighbours' values weighted by the kernel (moving
//! least squares of first order): the kernel-weighted mean of the neighbours, moved from
//! their weighted centroid to the vertex along the weighted least-squares gradient. A linear
//! field is reproduced exactly, also at the surface, where a vertex sees its neighbours on one
//! side only and the plain weighted mean (Shepard) would return the value half a support
//! inside the fluid. Where the neighbours do not span three dimensions (fewer than four, or a
//! sheet one particle thick) the gradient is undetermined and the weighted mean is taken; a
//! vertex with no particle within the support (splashsurf's kernel reaches exactly as far, so
//! this is round-off) takes the value of the nearest particle. The particles weigh the same
//! (their volumes differ by the density error, a fraction of a percent).

use rayon::prelude::*;
use sph_kernels::math::{Real, Vector};
use sph_kernels::{Kernel, KernelChoice, KernelVisitor};
use sph_neighbors::{NeighborLists, Periodicity, cross_neighbors};

use crate::SurfaceError;
use crate::geometry::{dot, norm, sub};

/// Below this ratio of `det C` to `(tr C / 3)^3` (1 for neighbours spread evenly in every
/// direction, 0 for neighbours in a plane) the gradient is not fitted.
const MIN_SPREAD: f64 = 1e-3;

/// `values[f][v]`: field `f` of `fields` interpolated to vertex `v`.
///
/// # Errors
///
/// [`SurfaceError::BadSetting`] when `support_radius` is not valid for `kernel`;
/// [`SurfaceError::BadParticles`] when the neighbour search refuses the points (non-finite
/// coordinates, a domain too wide for its grid).
pub fn interpolate_fields(
    origin: &str,
    vertices: &[[f64; 3]],
    positions: &[[f64; 3]],
    fields: &[&[f64]],
    kernel: KernelChoice,
    support_radius: f64,
) -> Result<Vec<Vec<f64>>, SurfaceError> {
    if fields.is_empty() || vertices.is_empty() {
        return Ok(vec![Vec::new(); fields.len()]);
    }
    let to_vector = |p: &[f64; 3]| Vector::new(p[0] as Real, p[1] as Real, p[2] as Real);
    let targets: Vec<Vector> = positions.iter().map(to_vector).collect();
    let queries: Vec<Vector> = vertices.iter().map(to_vector).collect();
    let lists = cross_neighbors(
        &queries,
        &targets,
        support_radius as Real,
        &Periodicity::none(),
    )
    .map_err(|e| SurfaceError::BadParticles {
        origin: origin.to_string(),
        reason: format!("cannot search the particles near the surface: {e}"),
    })?;
    let visitor = PerVertex {
        vertices,
        positions,
        fields,
        lists: &lists,
    };
    let per_vertex =
        kernel
            .visit(support_radius as Real, visitor)
            .map_err(|e| SurfaceError::BadSetting {
                origin: origin.to_string(),
                setting: "support radius",
                reason: e.to_string(),
            })?;
    // Transposed: one vector per field.
    let mut out = vec![Vec::with_capacity(vertices.len()); fields.len()];
    for values in per_vertex {
        for (column, value) in out.iter_mut().zip(values) {
            column.push(value);
        }
    }
    Ok(out)
}

/// The interpolation of every field at every vertex, generic over the kernel.
struct PerVertex<'a> {
    vertices: &'a [[f64; 3]],
    positions: &'a [[f64; 3]],
    fields: &'a [&'a [f64]],
    lists: &'a NeighborLists,
}

impl KernelVisitor for PerVertex<'_> {
    type Output = Vec<Vec<f64>>;

    fn visit<K: Kernel>(self, kernel: K) -> Self::Output {
        (0..self.vertices.len())
            .into_par_iter()
            .map(|v| self.at_vertex(&kernel, v))
            .collect()
    }
}

impl PerVertex<'_> {
    /// Every field at vertex `v`.
    fn at_vertex<K: Kernel>(&self, kernel: &K, v: usize) -> Vec<f64> {
        let x = self.vertices[v];
        let neighbours = self.lists.neighbors(v);
        let offsets: Vec<[f64; 3]> = neighbours
            .iter()
            .map(|&j| sub(self.positions[j as usize], x))
            .collect();
        let weights: Vec<f64> = offsets
            .iter()
            .map(|d| real(kernel.value(norm(*d) as Real)))
            .collect();
        let total: f64 = weights.iter().sum();
        if total.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            let nearest = self.nearest(x);
            return self.fields.iter().map(|f| f[nearest]).collect();
        }
        // Weighted centroid of the neighbours, relative to the vertex.
        let mut centroid = [0.0; 3];
        for (d, w) in offsets.iter().zip(&weights) {
            for k in 0..3 {
                centroid[k] += w * d[k] / total;
            }
        }
        // Weighted covariance of the neighbours about their centroid.
        let mut cov = [[0.0; 3]; 3];
        for (d, w) in offsets.iter().zip(&weights) {
            let e = sub(*d, centroid);
            for a in 0..3 {
                for b in 0..3 {
                    cov[a][b] += w * e[a] * e[b];
                }
            }
        }
        let inverse = (neighbours.len() >= 4)
            .then(|| inverse_if_spread(&cov))
            .flatten();
        self.fields
            .iter()
            .map(|f| {
                let mean: f64 = neighbours
                    .iter()
                    .zip(&weights)
                    .map(|(&j, w)| w * f[j as usize])
                    .sum::<f64>()
                    / total;
                let Some(inv) = &inverse else {
                    return mean;
                };
                // Least-squares gradient `C^-1 sum w (f_j - mean) (x_j - centroid)`.
                let mut moment = [0.0; 3];
                for ((&j, d), w) in neighbours.iter().zip(&offsets).zip(&weights) {
                    let e = sub(*d, centroid);
                    let df = w * (f[j as usize] - mean);
                    for k in 0..3 {
                        moment[k] += df * e[k];
                    }
                }
                let gradient = [0, 1, 2].map(|a| (0..3).map(|b| inv[a][b] * moment[b]).sum());
                // The vertex lies at `-centroid` from the centroid.
                mean - dot(gradient, centroid)
            })
            .collect()
    }

    /// The particle nearest to `x` (the first of equals), by a scan of all.
    fn nearest(&self, x: [f64; 3]) -> usize {
        let mut best = (f64::INFINITY, 0);
        for (j, p) in self.positions.iter().enumerate() {
            let d = norm(sub(*p, x));
            if d < best.0 {
                best = (d, j);
            }
        }
        best.1
    }
}

/// The inverse of the symmetric 3x3 matrix `c` when its points spread in three dimensions.
fn inverse_if_spread(c: &[[f64; 3]; 3]) -> Option<[[f64; 3]; 3]> {
    let cof = |a: usize, b: usize| {
        let (a1, a2) = ((a + 1) % 3, (a + 2) % 3);
        let (b1, b2) = ((b + 1) % 3, (b + 2) % 3);
        c[a1][b1] * c[a2][b2] - c[a1][b2] * c[a2][b1]
    };
    let det = c[0][0] * cof(0, 0) + c[0][1] * cof(0, 1) + c[0][2] * cof(0, 2);
    let trace = (c[0][0] + c[1][1] + c[2][2]) / 3.0;
    let spread = det / (trace * trace * trace);
    if trace.is_nan() || trace <= 0.0 || spread.is_nan() || spread <= MIN_SPREAD {
        return None;
    }
    // The inverse is the transposed cofactor matrix over the determinant (symmetric here).
    Some([0, 1, 2].map(|a| [0, 1, 2].map(|b| cof(b, a) / det)))
}

/// A kernel value as `f64` (`Real` is `f64`, or `f32` with sph-kernels' `f32` feature).
#[allow(clippy::unnecessary_cast)]
fn real(x: Real) -> f64 {
    x as f64
}
