//! The explicit Laplacian viscosity of Morris, normalised on the particle lattice, and its
//! stability bound.

use rayon::prelude::*;
use sph_kernels::math::{Real, Vector};

use super::{DiagonalBound, PairMean, WallFriction};
use crate::parallel::CHUNK;
use crate::{FluidParticles, ForceReport, NonPressureForce, SolverError, StepContext};

/// Explicit viscosity with the Laplacian of Morris, Fox & Zhu (1997), per velocity component:
///
/// `a_i += C sum_j 2 nu_ij (m_j / rho_ij) (-x_ij . grad W_ij) / (|x_ij|^2 + eta^2) (v_j - v_i)`
///
/// over fluid neighbours `j` (`rho_ij = (rho_i + rho_j) / 2`, `nu_ij` the [`PairMean`]), over
/// the mirror images of fluid particles across container faces (with the image's velocity of
/// the [`WallFriction`]), and over boundary particles of obstacles (volume `V_b`, wall velocity
/// `v_b`, the fluid particle's viscosity; no-slip only). `eta^2 = eta_factor (h/2)^2`.
///
/// `C` (`normalization`) makes the operator exact for quadratic velocity fields on the particle
/// lattice. It has one component per axis: each pair coefficient is multiplied by
/// `(C_x x_ij^2 + C_y y_ij^2 + C_z z_ij^2) / |x_ij|^2`, which is `C` itself when the components
/// are equal (a cubic lattice) and corrects the anisotropy of a block whose spacing was
/// stretched per axis to fill its box (`sph_kernels::LatticeSums::laplacian_normalization_axes`);
/// without it the operator is 1.27% too strong with the cubic spline at `h = 2 dx`
/// (see `sph_kernels::LatticeSums`), which would fail a 1% Poiseuille profile at any
/// resolution. The pair terms are symmetric, so linear momentum is conserved exactly; the pair
/// force is along `v_ij`, not `x_ij`, so angular momentum is conserved only as far as the
/// neighbourhood is symmetric (exactly on a lattice). The thesis's form
/// `2(d+2) sum_j nu V_j (v_ij . x_ij) / (|x_ij|^2 + eta^2) grad W_ij` conserves angular momentum
/// but relies on an isotropy its 4th moments do not have on a small support: it is 29% weak in
/// shear at `h = 2 dx`.
///
/// Explicit integration is stable for `dt <= 2 / lambda_max`, `lambda_max` the largest
/// eigenvalue of the operator (with the viscosities). Each call records the largest diagonal
/// `D_i = sum of the coefficients of v_i` over the particles; `lambda_max` is estimated as
/// `eigenvalue_ratio * max_i D_i`, the ratio of the lattice (`LatticeSums::
/// laplacian_eigenvalue_ratio`, 1.37 for the cubic spline at `h = 2 dx`; between 1 and 2 for
/// any such operator by Gershgorin's theorem, so 2 is always safe).
#[derive(Debug, Clone)]
pub struct ExplicitViscosity {
    /// Wall coupling.
    pub wall: WallFriction,
    /// Pair mean of the viscosity.
    pub mean: PairMean,
    /// `eta^2 = eta_factor (h/2)^2` regularises the denominator (0.01).
    pub eta_factor: Real,
    /// The normalisation `C` per axis (all 1 = Morris's operator as published).
    pub normalization: Vector,
    /// `lambda_max / max_i D_i` assumed by the time-step bound (2 = Gershgorin's bound).
    pub eigenvalue_ratio: Real,
    /// Fraction of the stability limit `2 / lambda_max` the time step may use.
    pub cfl: Real,
    /// The largest viscosity any particle can reach (m^2/s), for fluids whose viscosity changes
    /// during the run (rheology, temperature). When set, the time step is bounded with this
    /// viscosity on the current geometry, not with the current viscosities, so that a particle
    /// whose viscosity rises in the next step cannot exceed the stability limit. `None`: the
    /// current viscosities (they are constant in time).
    pub viscosity_ceiling: Option<Real>,
    /// Largest diagonal `D_i` of the last call, with unit viscosity too; 0 before the first.
    bound: DiagonalBound,
}

impl ExplicitViscosity {
    /// Morris's operator as published (`C = 1`), Gershgorin's time-step bound (ratio 2),
    /// harmonic mean, `eta_factor = 0.01`, `cfl = 0.8`.
    pub fn new(wall: WallFriction) -> Self {
        Self {
            wall,
            mean: PairMean::Harmonic,
            eta_factor: 0.01,
            normalization: Vector::ONE,
            eigenvalue_ratio: 2.0,
            cfl: 0.8,
            viscosity_ceiling: None,
            bound: DiagonalBound::default(),
        }
    }

    /// The operator normalised for `kernel` on a lattice of spacing `spacing`, with the
    /// lattice's eigenvalue ratio for the time-step bound.
    pub fn for_kernel<K: sph_kernels::Kernel>(
        wall: WallFriction,
        kernel: &K,
        spacing: Real,
    ) -> Self {
        let mut s = Self::new(wall);
        let sums = sph_kernels::LatticeSums::new(kernel, spacing, s.eta_factor);
        s.normalization = Vector::splat(sums.laplacian_normalization);
        s.eigenvalue_ratio = sums.laplacian_eigenvalue_ratio();
        s
    }

    /// The operator normalised for `kernel` on the lattice the fluid was sampled on: cells of
    /// `spacing` (per axis) with `basis` particles each (see
    /// `sph_kernels::LatticeSums::shepard_sum_with_basis`). The time-step ratio is the simple
    /// cubic lattice's at the mean spacing.
    pub fn for_lattice<K: sph_kernels::Kernel>(
        wall: WallFriction,
        kernel: &K,
        spacing: Vector,
        basis: &[Vector],
    ) -> Self {
        let cell = (spacing.x * spacing.y * spacing.z / basis.len().max(1) as Real).cbrt();
        let mut s = Self::for_kernel(wall, kernel, cell);
        s.normalization = sph_kernels::LatticeSums::laplacian_normalization_axes(
            kernel,
            spacing,
            basis,
            s.eta_factor,
        );
        s
    }

    /// Largest diagonal `D_i` of the last call (1/s).
    pub fn largest_diagonal(&self) -> Real {
        self.bound.largest
    }
}

impl NonPressureForce for ExplicitViscosity {
    fn name(&self) -> &'static str {
        "explicit"
    }

    fn reads(&self) -> Vec<&str> {
        vec!["position", "velocity", "mass", "density", "viscosity"]
    }

    fn add_acceleration(
        &mut self,
        fluid: &mut FluidParticles,
        ctx: &StepContext,
    ) -> Result<ForceReport, SolverError> {
        let nu = &fluid.viscosity;
        if nu.iter().all(|&v| v == 0.0) {
            self.bound = DiagonalBound::default();
            return Ok(ForceReport::default());
        }
        let geometric = self.viscosity_ceiling.is_some();
        let nb = ctx.neighborhood;
        let h = 0.5 * nb.support_radius;
        let eta2 = self.eta_factor * h * h;
        let wall = self.wall;
        let no_slip = wall == WallFriction::NoSlip;
        let mean = self.mean;
        let per = nb.periodicity;
        let c = 2.0 * self.normalization;
        let isotropic = c.x == c.y && c.y == c.z;
        // The direction weight of a pair (`2 C` on a cubic lattice).
        let weight = move |x: Vector, r2: Real| {
            if isotropic || r2 == 0.0 {
                c.x
            } else {
                (c * x * x).element_sum() / r2
            }
        };
        let (x, v, m, rho) = (
            &fluid.position,
            &fluid.velocity,
            &fluid.mass,
            &fluid.density,
        );
        let (xb, vb, vol) = (
            &ctx.boundary.position,
            &ctx.boundary.velocity,
            &ctx.boundary.volume,
        );
        let ghosts = &nb.ghosts;
        let diagonals: Vec<(Real, Real)> = fluid
            .acceleration
            .par_chunks_mut(CHUNK)
            .enumerate()
            .map(|(chunk, acc)| {
                let mut largest: Real = 0.0;
                let mut largest_geometric: Real = 0.0;
                for (k, a) in acc.iter_mut().enumerate() {
                    let i = chunk * CHUNK + k;
                    let (xi, vi, nui, rhoi) = (x[i], v[i], nu[i], rho[i]);
                    let mut sum = Vector::ZERO;
                    let mut diagonal = 0.0;
                    // The diagonal with unit viscosity, for the time-step bound of a ceiling.
                    let mut unit_diagonal = 0.0;
                    ctx.for_fluid(i, |j, _, g| {
                        let xij = per.separation(xi, x[j]);
                        let r2 = xij.length_squared();
                        let kij = weight(xij, r2)
                            * mean.of(nui, nu[j])
                            * (2.0 * m[j] / (rhoi + rho[j]))
                            * (-xij.dot(g))
                            / (r2 + eta2);
                        sum += kij * (v[j] - vi);
                        diagonal += kij;
                        if geometric {
                            unit_diagonal +=
                                weight(xij, r2) * (2.0 * m[j] / (rhoi + rho[j])) * (-xij.dot(g))
                                    / (r2 + eta2);
                        }
                    });
                    ctx.for_ghost(i, |gh, s, _, g| {
                        let xig = per.separation(xi, ghosts.position[gh]);
                        let r2 = xig.length_squared();
                        let kig = weight(xig, r2)
                            * mean.of(nui, nu[s])
                            * (2.0 * m[s] / (rhoi + rho[s]))
                            * (-xig.dot(g))
                            / (r2 + eta2);
                        let image = wall.image_velocity(ghosts, gh, v[s]);
                        sum += kig * (image - vi);
                        // The particle's own image moves against it: twice the coefficient.
                        let twice = if s == i { 2.0 } else { 1.0 };
                        diagonal += if s == i { 2.0 * kig } else { kig };
                        if geometric {
                            unit_diagonal += twice
                                * weight(xig, r2)
                                * (2.0 * m[s] / (rhoi + rho[s]))
                                * (-xig.dot(g))
                                / (r2 + eta2);
                        }
                    });
                    if no_slip {
                        ctx.for_boundary(i, |b, _, g| {
                            let xib = per.separation(xi, xb[b]);
                            let r2 = xib.length_squared();
                            let kib = weight(xib, r2) * nui * vol[b] * (-xib.dot(g)) / (r2 + eta2);
                            sum += kib * (vb[b] - vi);
                            diagonal += kib;
                            if geometric {
                                unit_diagonal +=
                                    weight(xib, r2) * vol[b] * (-xib.dot(g)) / (r2 + eta2);
                            }
                        });
                    }
                    *a += sum;
                    largest = largest.max(diagonal);
                    largest_geometric = largest_geometric.max(unit_diagonal);
                }
                (largest, largest_geometric)
            })
            .collect();
        self.bound = DiagonalBound::of(diagonals);
        Ok(ForceReport::default())
    }

    fn max_time_step(&self, _fluid: &FluidParticles, _particle_radius: Real) -> Option<Real> {
        self.bound
            .time_step(self.viscosity_ceiling, self.cfl, self.eigenvalue_ratio)
    }
}
