//! Sums of a kernel over a simple cubic particle lattice.
//!
//! Discrete SPH operators are exact for polynomial fields only up to the quadrature error of the
//! kernel on the particle arrangement. On the simple cubic lattice that scenes start from, these
//! sums are exact numbers of the kernel and the support ratio alone (independent of the scale):
//! the constants here normalise the viscosity operator and bound its explicit time step.

use crate::Kernel;
use crate::math::{Real, Vector};

/// The kernel summed over the neighbours of one particle of an infinite simple cubic lattice.
///
/// The viscosity operator these constants belong to is the Laplacian of Morris, Fox & Zhu
/// (1997), applied to each velocity component:
///
/// `(lap v)_i = C sum_j 2 V_j (-x_ij . grad W_ij) / (|x_ij|^2 + eta^2) (v_j - v_i)`
///
/// with `V_j = spacing^3` on the lattice and `eta^2 = eta_factor (h/2)^2`. Every coefficient
/// `K_j = 2 C V_j (-x_ij . grad W_ij) / (|x_ij|^2 + eta^2)` is non-negative for a kernel that
/// falls off monotonically, so the operator is a weighted graph Laplacian.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LatticeSums {
    /// Particle spacing the sums were taken at.
    pub spacing: Real,
    /// `sum_j V_j W_ij` over the lattice, the particle itself included: the density of the
    /// lattice in units of the rest density.
    pub shepard: Real,
    /// `C = 3 / sum_j V_j (-x_ij . grad W_ij) |x_ij|^2 / (|x_ij|^2 + eta^2)`: the factor that
    /// makes the Morris operator exact for quadratic fields on the lattice (`lap (x^2/2 +
    /// y^2/2 + z^2/2) = 3`). By the cubic symmetry of the lattice the second moment is
    /// isotropic, so one scalar corrects every quadratic field.
    pub laplacian_normalization: Real,
    /// `sum_j K_j` of the normalised operator (1/m^2): its diagonal.
    pub laplacian_diagonal: Real,
    /// Largest eigenvalue of the normalised operator on the lattice (1/m^2): the maximum over
    /// wave vectors `q` of `sum_j K_j (1 - cos(q . x_j))`. Explicit (forward Euler) viscosity
    /// with kinematic viscosity `nu` is stable for `dt <= 2 / (nu laplacian_eigenvalue)`.
    pub laplacian_eigenvalue: Real,
}

impl LatticeSums {
    /// The sums of `kernel` on a lattice of spacing `spacing`, with the viscosity regulariser
    /// `eta^2 = eta_factor (h/2)^2` (`h` the support radius).
    pub fn new<K: Kernel>(kernel: &K, spacing: Real, eta_factor: Real) -> Self {
        let h = kernel.support_radius();
        let reach = (h / spacing).ceil() as i32;
        let volume = spacing * spacing * spacing;
        let smoothing = 0.5 * h;
        let eta2 = eta_factor * smoothing * smoothing;
        let mut shepard = volume * kernel.self_value();
        let mut second_moment = 0.0;
        // Offsets and raw coefficients of the neighbours.
        let mut neighbours: Vec<(Vector, Real)> = Vec::new();
        for i in -reach..=reach {
            for j in -reach..=reach {
                for k in -reach..=reach {
                    if i == 0 && j == 0 && k == 0 {
                        continue;
                    }
                    let x = Vector::new(i as Real, j as Real, k as Real) * spacing;
                    let r2 = x.length_squared();
                    if r2 >= h * h {
                        continue;
                    }
                    let (w, g) = kernel.value_and_gradient(x);
                    shepard += volume * w;
                    let xg = -x.dot(g);
                    second_moment += volume * xg * r2 / (r2 + eta2);
                    neighbours.push((x, 2.0 * volume * xg / (r2 + eta2)));
                }
            }
        }
        let normalization = if second_moment > 0.0 {
            3.0 / second_moment
        } else {
            0.0
        };
        let diagonal: Real = neighbours.iter().map(|&(_, k)| k).sum::<Real>() * normalization;
        // The symbol is even in every component of q and periodic with period 2 pi / spacing,
        // so the maximum lies in [0, pi / spacing]^3; a grid that includes the corners and the
        // midpoints of the edges finds it for the smooth symbols of SPH kernels.
        const STEPS: usize = 16;
        let mut eigenvalue: Real = 0.0;
        for a in 0..=STEPS {
            for b in 0..=a {
                for c in 0..=b {
                    let q = Vector::new(a as Real, b as Real, c as Real)
                        * (crate::math::consts::PI / (STEPS as Real * spacing));
                    let lambda: Real = neighbours
                        .iter()
                        .map(|&(x, k)| k * (1.0 - q.dot(x).cos()))
                        .sum();
                    eigenvalue = eigenvalue.max(lambda * normalization);
                }
            }
        }
        Self {
            spacing,
            shepard,
            laplacian_normalization: normalization,
            laplacian_diagonal: diagonal,
            laplacian_eigenvalue: eigenvalue,
        }
    }

    /// `laplacian_eigenvalue / laplacian_diagonal`: how much the largest eigenvalue of the
    /// viscosity operator exceeds its diagonal on the lattice (between 1 and 2 for any graph
    /// Laplacian). Multiplied by a particle's actual diagonal it estimates the operator's
    /// largest eigenvalue on any particle arrangement.
    pub fn laplacian_eigenvalue_ratio(&self) -> Real {
        if self.laplacian_diagonal > 0.0 {
            self.laplacian_eigenvalue / self.laplacian_diagonal
        } else {
            1.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{CubicSpline, WendlandC2};

    #[test]
    fn cubic_spline_at_the_default_support() {
        let s = LatticeSums::new(&CubicSpline::new(2.0), 1.0, 0.01);
        assert!((s.shepard - 0.999_972_466).abs() < 1e-8, "{}", s.shepard);
        // Without normalisation the Morris operator is 1.27% strong here.
        assert!(
            (1.0 / s.laplacian_normalization - 3.038_237 / 3.0).abs() < 1e-6,
            "{}",
            s.laplacian_normalization
        );
        let ratio = s.laplacian_eigenvalue_ratio();
        assert!(ratio > 1.0 && ratio < 2.0, "{ratio}");
        // 2 / lambda_max in units of spacing^2 / nu.
        let dt = 2.0 / s.laplacian_eigenvalue;
        assert!((dt - 0.3340 * 1.0127).abs() < 2e-3, "{dt}");
    }

    #[test]
    fn sums_scale_with_the_spacing() {
        let a = LatticeSums::new(&CubicSpline::new(2.0), 1.0, 0.01);
        let b = LatticeSums::new(&CubicSpline::new(0.02), 0.01, 0.01);
        assert!((a.shepard - b.shepard).abs() < 1e-12);
        assert!((a.laplacian_normalization - b.laplacian_normalization).abs() < 1e-12);
        // The eigenvalue scales like 1 / spacing^2.
        assert!((a.laplacian_eigenvalue * 1e4 - b.laplacian_eigenvalue).abs() < 1e-9 * b.laplacian_eigenvalue);
        let w = LatticeSums::new(&WendlandC2::new(2.6), 1.0, 0.01);
        assert!((w.shepard - 1.0095).abs() < 1e-3, "{}", w.shepard);
    }
}
