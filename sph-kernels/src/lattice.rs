//! Sums of a kernel over a simple cubic particle lattice.
//!
//! Discrete SPH operators are exact for polynomial fields only up to the quadrature error of the
//! kernel on the particle arrangement. On the simple cubic lattice that scenes start from, these
//! sums are exact numbers of the kernel and the support ratio alone (independent of the scale):
//! the constants here normalise the viscosity operator and bound its explicit time step.

use crate::math::{Real, Vector};
use crate::{Kernel, KernelError};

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
    /// `sum_j spacing^3 W_ij` over the lattice, the particle itself included: the density of
    /// the lattice at one particle of mass `rho0 spacing^3` per cell, in units of the rest
    /// density. Simulations divide their masses by it, so that the lattice starts exactly at
    /// rest density; the other sums here use those calibrated volumes `V = spacing^3 / shepard`.
    pub shepard: Real,
    /// `C = 3 / sum_j V (-x_ij . grad W_ij) |x_ij|^2 / (|x_ij|^2 + eta^2)`: the factor that
    /// makes the Morris operator exact for quadratic fields on the lattice (`lap (x^2/2 +
    /// y^2/2 + z^2/2) = 3`). By the cubic symmetry of the lattice the second moment is
    /// isotropic, so one scalar corrects every quadratic field.
    pub laplacian_normalization: Real,
    /// `M = sum_j V (-x_ij . grad W_ij) / 3`: on the lattice, the SPH gradient
    /// `sum_j V_j (f_j - f_i) grad W_ij` of a linear field is `M` times the exact gradient (and so
    /// is the symmetric pressure force of a linear pressure field). A pressure solver that
    /// balances a force with this operator finds `1 / M` of the physical pressure.
    pub gradient_normalization: Real,
    /// `sum_j K_j` of the normalised operator (1/m^2): its diagonal.
    pub laplacian_diagonal: Real,
    /// Largest eigenvalue of the normalised operator on the lattice (1/m^2): the maximum over
    /// wave vectors `q` of `sum_j K_j (1 - cos(q . x_j))`. Explicit (forward Euler) viscosity
    /// with kinematic viscosity `nu` is stable for `dt <= 2 / (nu laplacian_eigenvalue)`.
    pub laplacian_eigenvalue: Real,
    /// Largest eigenvalue of the SPH pressure operator scaled by its diagonal (`D^-1 A` of the
    /// DFSPH pressure solve, diagonal `|sum_j grad W_ij|^2 + sum_j |grad W_ij|^2`): the maximum
    /// over wave vectors `q` of `|sum_j sin(q . x_j) grad W(x_j)|^2 / sum_j |grad W(x_j)|^2`.
    /// A Jacobi iteration with relaxation `omega` converges on the lattice for
    /// `omega < 2 / pressure_eigenvalue`.
    pub pressure_eigenvalue: Real,
}

impl LatticeSums {
    /// The sums of `kernel` on a lattice of spacing `spacing`, with the viscosity regulariser
    /// `eta^2 = eta_factor (h/2)^2` (`h` the support radius).
    ///
    /// # Panics
    ///
    /// Where [`LatticeSums::try_new`] returns an error: a spacing that is not positive and
    /// finite, or more than [`LatticeSums::MAX_REACH`] spacings in the support radius.
    pub fn new<K: Kernel>(kernel: &K, spacing: Real, eta_factor: Real) -> Self {
        match Self::try_new(kernel, spacing, eta_factor) {
            Ok(sums) => sums,
            Err(e) => panic!("{e}"),
        }
    }

    /// Most lattice spacings the support radius may span in [`LatticeSums::try_new`] (the sums
    /// visit `(2 reach + 1)^3` lattice points).
    pub const MAX_REACH: Real = 64.0;

    /// [`LatticeSums::new`], refusing a spacing that is not positive and finite, or so small
    /// against the support radius (more than [`LatticeSums::MAX_REACH`] spacings) that the
    /// sums would not finish, with [`KernelError::LatticeSpacing`].
    // `x as f64` is a no-op in double precision but a conversion under the `f32` feature.
    #[allow(clippy::unnecessary_cast)]
    pub fn try_new<K: Kernel>(
        kernel: &K,
        spacing: Real,
        eta_factor: Real,
    ) -> Result<Self, KernelError> {
        let h = kernel.support_radius();
        if !(spacing.is_finite() && spacing > 0.0 && h / spacing <= Self::MAX_REACH) {
            return Err(KernelError::LatticeSpacing {
                spacing: spacing as f64,
                support_radius: h as f64,
            });
        }
        Ok(Self::sums(kernel, spacing, eta_factor))
    }

    fn sums<K: Kernel>(kernel: &K, spacing: Real, eta_factor: Real) -> Self {
        let h = kernel.support_radius();
        let reach = (h / spacing).ceil() as i32;
        let shepard = Self::shepard_sum(kernel, Vector::splat(spacing));
        // Particle volumes as the simulation calibrates them: the lattice at the rest density.
        let volume = spacing * spacing * spacing / shepard;
        let smoothing = 0.5 * h;
        let eta2 = eta_factor * smoothing * smoothing;
        let mut second_moment = 0.0;
        let mut first_moment = 0.0;
        // Offsets and raw coefficients of the neighbours, and the kernel gradients.
        let mut neighbours: Vec<(Vector, Real)> = Vec::new();
        let mut gradients: Vec<(Vector, Vector)> = Vec::new();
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
                    let g = kernel.gradient(x);
                    let xg = -x.dot(g);
                    first_moment += volume * xg;
                    second_moment += volume * xg * r2 / (r2 + eta2);
                    neighbours.push((x, 2.0 * volume * xg / (r2 + eta2)));
                    gradients.push((x, g));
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
        let mut pressure: Real = 0.0;
        let diagonal_pressure: Real = gradients.iter().map(|(_, g)| g.length_squared()).sum();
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
                    let push: Vector = gradients
                        .iter()
                        .map(|&(x, g)| q.dot(x).sin() * g)
                        .fold(Vector::ZERO, |a, b| a + b);
                    if diagonal_pressure > 0.0 {
                        pressure = pressure.max(push.length_squared() / diagonal_pressure);
                    }
                }
            }
        }
        Self {
            spacing,
            shepard,
            laplacian_normalization: normalization,
            gradient_normalization: first_moment / 3.0,
            laplacian_diagonal: diagonal,
            laplacian_eigenvalue: eigenvalue,
            pressure_eigenvalue: pressure,
        }
    }

    /// `sum_j V W_ij` over a rectangular lattice of spacings `spacing` (one per axis), the
    /// particle itself included: the density of that lattice in units of the rest density.
    pub fn shepard_sum<K: Kernel>(kernel: &K, spacing: Vector) -> Real {
        Self::shepard_sum_with_basis(kernel, spacing, &[Vector::ZERO])
    }

    /// `sum_j V W_ij` over a lattice of cells `spacing` with `basis` particles per cell (at
    /// fractions of the cell), for a particle at the first basis point; `V` is the cell volume
    /// over the number of basis points.
    pub fn shepard_sum_with_basis<K: Kernel>(
        kernel: &K,
        spacing: Vector,
        basis: &[Vector],
    ) -> Real {
        let volume = spacing.x * spacing.y * spacing.z / basis.len() as Real;
        let mut sum = 0.0;
        lattice_offsets(kernel.support_radius(), spacing, basis, |x| {
            sum += kernel.value(x.length())
        });
        volume * sum
    }

    /// The per-axis normalisation `c` of the direction-weighted Morris operator on a lattice of
    /// cells `spacing` with `basis` particles per cell (see [`Self::shepard_sum_with_basis`]),
    /// with the volumes calibrated to the rest density. Each pair coefficient is multiplied by
    /// `(c_x x_ij^2 + c_y y_ij^2 + c_z z_ij^2) / |x_ij|^2`, and `c` solves
    ///
    /// `sum_b Q_ab c_b = 1`,   `Q_ab = sum_j V (-x_j . grad W_j) x_ja^2 (x_jb^2 / |x_j|^2) /
    /// (|x_j|^2 + eta^2)`,
    ///
    /// which makes the operator exact for every quadratic field on that lattice: the second
    /// difference along each axis gets weight one. On a cubic lattice `c` has three equal
    /// components, `laplacian_normalization` of [`Self::new`] for the simple cubic one; on a
    /// block whose spacing was stretched per axis to fill a box it corrects the anisotropy.
    pub fn laplacian_normalization_axes<K: Kernel>(
        kernel: &K,
        spacing: Vector,
        basis: &[Vector],
        eta_factor: Real,
    ) -> Vector {
        let h = kernel.support_radius();
        let shepard = Self::shepard_sum_with_basis(kernel, spacing, basis);
        let volume = spacing.x * spacing.y * spacing.z / basis.len().max(1) as Real / shepard;
        let smoothing = 0.5 * h;
        let eta2 = eta_factor * smoothing * smoothing;
        let mut q = [[0.0 as Real; 3]; 3];
        lattice_offsets(h, spacing, basis, |x| {
            let r2 = x.length_squared();
            if r2 == 0.0 || r2 >= h * h {
                return;
            }
            let weight = volume * (-x.dot(kernel.gradient(x))) / (r2 + eta2);
            let sq = x * x;
            for (a, row) in q.iter_mut().enumerate() {
                for (c, entry) in row.iter_mut().enumerate() {
                    *entry += weight * sq[a] * sq[c] / r2;
                }
            }
        });
        let matrix = crate::math::Matrix::from_cols(
            Vector::new(q[0][0], q[1][0], q[2][0]),
            Vector::new(q[0][1], q[1][1], q[2][1]),
            Vector::new(q[0][2], q[1][2], q[2][2]),
        );
        if matrix.determinant().abs() > 0.0 {
            matrix.inverse() * Vector::ONE
        } else {
            Vector::ZERO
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

/// Calls `f` with the offset from the first basis point to every particle of a lattice of
/// cells `spacing` with `basis` particles per cell, within one cell beyond `reach` (the first
/// basis point itself included).
fn lattice_offsets(reach: Real, spacing: Vector, basis: &[Vector], mut f: impl FnMut(Vector)) {
    let cells = |s: Real| (reach / s).ceil() as i32 + 1;
    let (rx, ry, rz) = (cells(spacing.x), cells(spacing.y), cells(spacing.z));
    let origin = basis.first().copied().unwrap_or(Vector::ZERO);
    for i in -rx..=rx {
        for j in -ry..=ry {
            for k in -rz..=rz {
                for b in basis {
                    f((Vector::new(i as Real, j as Real, k as Real) + *b - origin) * spacing);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{CubicSpline, WendlandC2};

    #[test]
    fn cubic_spline_at_the_default_support() {
        let s = LatticeSums::new(&CubicSpline::new(2.0).unwrap(), 1.0, 0.01);
        assert!((s.shepard - 0.999_972_466).abs() < 1e-8, "{}", s.shepard);
        // Without normalisation the Morris operator is 1.27% strong here (lattice sum of the
        // second moment 3.038237 against 3, with the calibrated volumes 1 / 0.999972).
        assert!(
            (1.0 / s.laplacian_normalization - 3.038_237 / 3.0 / s.shepard).abs() < 1e-6,
            "{}",
            s.laplacian_normalization
        );
        let ratio = s.laplacian_eigenvalue_ratio();
        assert!(ratio > 1.0 && ratio < 2.0, "{ratio}");
        // 2 / lambda_max in units of spacing^2 / nu.
        let dt = 2.0 / s.laplacian_eigenvalue;
        assert!((dt - 0.3340 * 1.0127).abs() < 2e-3, "{dt}");
        // The eigenvalue of the DFSPH pressure operator on a periodic 12^3 lattice, computed
        // from its assembled matrix: 2.814.
        assert!(
            (s.pressure_eigenvalue - 2.814).abs() < 2e-3,
            "{}",
            s.pressure_eigenvalue
        );
    }

    #[test]
    fn per_axis_normalisation_reduces_to_the_scalar_one_on_the_cubic_lattice() {
        for kernel in [
            CubicSpline::new(2.0).unwrap(),
            CubicSpline::new(2.6).unwrap(),
        ] {
            let s = LatticeSums::new(&kernel, 1.0, 0.01);
            let c = LatticeSums::laplacian_normalization_axes(
                &kernel,
                Vector::ONE,
                &[Vector::ZERO],
                0.01,
            );
            for a in 0..3 {
                assert!(
                    (c[a] - s.laplacian_normalization).abs() < 1e-12,
                    "{c} {s:?}"
                );
            }
        }
        // A stretched lattice: the axis with the wider spacing gets the larger weight.
        let kernel = WendlandC2::new(2.0).unwrap();
        let c = LatticeSums::laplacian_normalization_axes(
            &kernel,
            Vector::new(1.05, 1.0, 1.0),
            &[Vector::ZERO],
            0.01,
        );
        assert!((c.y - c.z).abs() < 1e-12 && (c.x - c.y).abs() > 1e-3, "{c}");
    }

    #[test]
    fn sums_scale_with_the_spacing() {
        let a = LatticeSums::new(&CubicSpline::new(2.0).unwrap(), 1.0, 0.01);
        let b = LatticeSums::new(&CubicSpline::new(0.02).unwrap(), 0.01, 0.01);
        assert!((a.shepard - b.shepard).abs() < 1e-12);
        assert!((a.laplacian_normalization - b.laplacian_normalization).abs() < 1e-12);
        // The eigenvalue scales like 1 / spacing^2.
        assert!(
            (a.laplacian_eigenvalue * 1e4 - b.laplacian_eigenvalue).abs()
                < 1e-9 * b.laplacian_eigenvalue
        );
        let w = LatticeSums::new(&WendlandC2::new(2.6).unwrap(), 1.0, 0.01);
        assert!((w.shepard - 1.0095).abs() < 1e-3, "{}", w.shepard);
    }
}
