//! Viscosity solvers: the [`ViscositySolver`] trait and the explicit Laplacian solver.

use rayon::prelude::*;
use sph_kernels::math::{Real, Vector};

use crate::parallel::CHUNK;
use crate::{FluidParticles, SavedState, SolverError, StateError, StepContext};

/// Outcome of one viscosity solver call.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ViscosityReport {
    /// Iterations (0 for explicit solvers).
    pub iterations: usize,
    /// Final residual of iterative solvers (0 for explicit ones).
    pub error: Real,
}

/// A viscosity solver. It reads the per-particle kinematic viscosity `fluid.viscosity` (filled by
/// the material, later by rheology and temperature models) and is called at one of two places of
/// the step:
///
/// - explicit solvers implement [`ViscositySolver::add_acceleration`], called with the other
///   non-pressure forces before the time step is chosen;
/// - implicit solvers implement [`ViscositySolver::correct_velocity`], called on the predicted
///   velocities before the constant-density solve.
pub trait ViscositySolver: Send {
    /// Short name for statistics and logs.
    fn name(&self) -> &'static str;

    /// Adds the viscous acceleration to `fluid.acceleration`.
    fn add_acceleration(
        &mut self,
        _fluid: &mut FluidParticles,
        _ctx: &StepContext,
    ) -> Result<ViscosityReport, SolverError> {
        Ok(ViscosityReport::default())
    }

    /// Corrects the predicted velocities (implicit solvers).
    fn correct_velocity(
        &mut self,
        _fluid: &mut FluidParticles,
        _ctx: &StepContext,
    ) -> Result<ViscosityReport, SolverError> {
        Ok(ViscosityReport::default())
    }

    /// Largest stable time step for the current viscosities, if the solver limits it.
    fn max_time_step(&self, fluid: &FluidParticles, particle_radius: Real) -> Option<Real>;

    /// Reorders per-particle state the solver keeps between steps: new index `k` takes old
    /// particle `perm[k]` (see `FluidParticles::permute`). Solvers without such state keep the
    /// default, which does nothing.
    fn reorder(&mut self, _perm: &[u32]) {}

    /// The state the solver carries from one step into the next (an implicit solver's warm
    /// start), for a checkpoint; the default saves nothing. What is recomputed in every call
    /// before it is read (the explicit solver's largest diagonal) is not state.
    fn save_state(&self) -> SavedState {
        SavedState::new()
    }

    /// Restores what [`ViscositySolver::save_state`] returned, for `particles` fluid particles
    /// in the order they had when it was saved. The default accepts only an empty state.
    fn restore_state(&mut self, state: SavedState, _particles: usize) -> Result<(), StateError> {
        state.finish()
    }
}

/// How fluid particles rub against walls.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WallFriction {
    /// No-slip: the velocity field is extended across container faces by the no-slip image
    /// `2 v_wall - v` of each mirrored particle, which puts the wall velocity exactly at the
    /// face; boundary particles of obstacles take part at their wall velocity.
    NoSlip,
    /// Free slip: container faces see the mirror image of the velocity (tangential components
    /// kept), which exerts no shear stress; no viscous coupling to obstacles.
    Slip,
}

/// How the pair viscosity `nu_ij` is formed from `nu_i` and `nu_j`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PairMean {
    /// `(nu_i + nu_j) / 2`.
    Arithmetic,
    /// `2 nu_i nu_j / (nu_i + nu_j)`.
    Harmonic,
}

impl PairMean {
    #[inline(always)]
    fn of(self, a: Real, b: Real) -> Real {
        match self {
            PairMean::Arithmetic => 0.5 * (a + b),
            // Equal viscosities (a Newtonian fluid) give exactly that viscosity.
            PairMean::Harmonic if a == b => a,
            PairMean::Harmonic => {
                let s = a + b;
                if s > 0.0 { 2.0 * a * b / s } else { 0.0 }
            }
        }
    }
}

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
/// stretched per axis to fill its box (`sph_kernels::LatticeSums::laplacian_normalization_axes`); without it the operator is 1.27% too strong with the cubic spline at `h = 2 dx`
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
    /// Largest diagonal `D_i` of the last call (1/s); 0 before the first.
    largest_diagonal: Real,
    /// Largest diagonal per unit viscosity `D_i / nu` of the last call (1/m^2), kept only with a
    /// [`Self::viscosity_ceiling`].
    largest_geometric_diagonal: Real,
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
            largest_diagonal: 0.0,
            largest_geometric_diagonal: 0.0,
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
        self.largest_diagonal
    }
}

impl ViscositySolver for ExplicitViscosity {
    fn name(&self) -> &'static str {
        "explicit"
    }

    fn add_acceleration(
        &mut self,
        fluid: &mut FluidParticles,
        ctx: &StepContext,
    ) -> Result<ViscosityReport, SolverError> {
        let nu = &fluid.viscosity;
        if nu.iter().all(|&v| v == 0.0) {
            self.largest_diagonal = 0.0;
            self.largest_geometric_diagonal = 0.0;
            return Ok(ViscosityReport::default());
        }
        let geometric = self.viscosity_ceiling.is_some();
        let nb = ctx.neighborhood;
        let h = 0.5 * nb.support_radius;
        let eta2 = self.eta_factor * h * h;
        let no_slip = self.wall == WallFriction::NoSlip;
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
                        let image = if no_slip {
                            ghosts.no_slip_image(gh, v[s])
                        } else {
                            ghosts.mirror(gh, v[s])
                        };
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
        let (largest, largest_geometric) = diagonals
            .into_iter()
            .fold((0.0, 0.0), |(a, b): (Real, Real), (c, d)| {
                (a.max(c), b.max(d))
            });
        self.largest_diagonal = largest;
        self.largest_geometric_diagonal = largest_geometric;
        Ok(ViscosityReport::default())
    }

    fn max_time_step(&self, _fluid: &FluidParticles, _particle_radius: Real) -> Option<Real> {
        // Every pair viscosity (arithmetic or harmonic mean) is at most the ceiling, so the
        // diagonal is at most `ceiling * D_i / nu`.
        let diagonal = match self.viscosity_ceiling {
            Some(ceiling) => ceiling * self.largest_geometric_diagonal,
            None => self.largest_diagonal,
        };
        (diagonal > 0.0).then(|| self.cfl * 2.0 / (self.eigenvalue_ratio * diagonal))
    }
}

/// Monaghan's (1992) artificial viscosity, the numerical dissipation of classical WCSPH codes
/// (SPHysics, PySPH, DualSPHysics), for any pressure solver:
/// `a_i += sum_j m_j alpha c h mu_ij / rho_ij grad W_ij` with
/// `mu_ij = (v_ij . x_ij) / (|x_ij|^2 + eta^2)` for approaching pairs (`v_ij . x_ij < 0`) and
/// zero otherwise, `rho_ij = (rho_i + rho_j) / 2`, `h` the smoothing length (half the support
/// radius), `c` a speed of sound and `eta^2 = 0.01 h^2`. Mirror images of fluid particles across
/// container faces take part with their mirrored velocity (the wall's kinematics: they damp
/// the approach to a face); boundary particles of obstacles with the wall volume `V_b` in place
/// of `m_j / rho_ij`, with no-slip walls only.
///
/// On approaching pairs it is the Laplacian viscosity of [`ExplicitViscosity`] with
/// `nu = alpha c h / (2 (d + 2))` (d = 3); it leaves separating pairs alone, so it damps
/// compression and wall impact rather than shear. It adds to a physical viscosity solver rather
/// than replacing it.
#[derive(Debug, Clone)]
pub struct ArtificialViscosity {
    /// Dimensionless coefficient `alpha` (0.01 to 0.1 customary).
    pub alpha: Real,
    /// Speed of sound `c` (m/s); for WCSPH the equation of state's.
    pub speed_of_sound: Real,
    /// Wall coupling.
    pub wall: WallFriction,
    /// Viscous CFL factor `c2` in `dt <= c2 r^2 / (8 nu)` with the equivalent `nu` above.
    pub cfl: Real,
    /// Support radius of the last call (0 before the first), for the time-step bound.
    support: Real,
}

impl ArtificialViscosity {
    /// `alpha` and `c` must be positive and finite; no-slip walls, `cfl = 0.4`.
    pub fn new(alpha: Real, speed_of_sound: Real) -> Result<Self, SolverError> {
        crate::error::require_positive("artificial viscosity alpha", alpha)?;
        crate::error::require_positive("artificial viscosity speed of sound", speed_of_sound)?;
        Ok(Self {
            alpha,
            speed_of_sound,
            wall: WallFriction::NoSlip,
            cfl: 0.4,
            support: 0.0,
        })
    }

    /// The Laplacian viscosity that acts like this term on approaching pairs, for support radius
    /// `support` (m^2/s).
    pub fn equivalent_viscosity(&self, support: Real) -> Real {
        self.alpha * self.speed_of_sound * 0.5 * support / (2.0 * (3.0 + 2.0))
    }
}

impl ViscositySolver for ArtificialViscosity {
    fn name(&self) -> &'static str {
        "artificial"
    }

    fn add_acceleration(
        &mut self,
        fluid: &mut FluidParticles,
        ctx: &StepContext,
    ) -> Result<ViscosityReport, SolverError> {
        let nb = ctx.neighborhood;
        self.support = nb.support_radius;
        let h = 0.5 * nb.support_radius;
        let eta2 = 0.01 * h * h;
        let coefficient = self.alpha * self.speed_of_sound * h;
        let no_slip = self.wall == WallFriction::NoSlip;
        let ghosts = &nb.ghosts;
        let (x, v, m, rho) = (
            &fluid.position,
            &fluid.velocity,
            &fluid.mass,
            &fluid.density,
        );
        let (vb, vol) = (&ctx.boundary.velocity, &ctx.boundary.volume);
        fluid
            .acceleration
            .par_iter_mut()
            .with_min_len(CHUNK)
            .enumerate()
            .for_each(|(i, a)| {
                let (vi, rhoi) = (v[i], rho[i]);
                let mut sum = Vector::ZERO;
                ctx.fluid_pairs(i, x, |p| {
                    let (j, xij) = (p.index, p.separation);
                    let vx = (vi - v[j]).dot(xij);
                    if vx < 0.0 {
                        let mu = vx / (xij.length_squared() + eta2);
                        sum += (2.0 * m[j] / (rhoi + rho[j]) * mu) * p.grad;
                    }
                });
                ctx.ghost_pairs(i, x, |p, s| {
                    let xig = p.separation;
                    let vx = (vi - ghosts.mirror(p.index, v[s])).dot(xig);
                    if vx < 0.0 {
                        let mu = vx / (xig.length_squared() + eta2);
                        sum += (2.0 * m[s] / (rhoi + rho[s]) * mu) * p.grad;
                    }
                });
                if no_slip {
                    ctx.boundary_pairs(i, x, |p| {
                        let xib = p.separation;
                        let vx = (vi - vb[p.index]).dot(xib);
                        if vx < 0.0 {
                            let mu = vx / (xib.length_squared() + eta2);
                            sum += (vol[p.index] * mu) * p.grad;
                        }
                    });
                }
                *a += coefficient * sum;
            });
        Ok(ViscosityReport::default())
    }

    fn max_time_step(&self, _fluid: &FluidParticles, particle_radius: Real) -> Option<Real> {
        // Before the first call the support is not known yet: assume the customary 4 r.
        let support = if self.support > 0.0 {
            self.support
        } else {
            4.0 * particle_radius
        };
        let nu = self.equivalent_viscosity(support);
        Some(self.cfl * particle_radius * particle_radius / (8.0 * nu))
    }
}
