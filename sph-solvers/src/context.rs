//! What a solver reads besides the fluid itself.

use sph_boundary::BoundaryParticles;
use sph_kernels::math::{Real, Vector};

use crate::Neighborhood;

/// Read-only inputs of a solver call in one time step.
#[derive(Debug, Clone, Copy)]
pub struct StepContext<'a> {
    /// Neighbour lists and kernel caches of the step.
    pub neighborhood: &'a Neighborhood,
    /// Boundary particles (possibly none).
    pub boundary: &'a BoundaryParticles,
    /// Time step size of the step (s).
    pub dt: Real,
    /// The step the flow alone would allow (s): the CFL condition and the pressure solver's
    /// bounds, without the viscous bound. Equal to `dt` unless an explicit viscosity forces a
    /// shorter step; the density solver spreads the removal of an accumulated density error
    /// over this time (see `DfsphParams`).
    pub flow_dt: Real,
    /// Body force per unit mass acting in the step (gravity, m/s^2).
    pub body_force: Vector,
}

impl<'a> StepContext<'a> {
    /// Whether fluid particle `i`'s boundary neighbours are available (scenes without boundaries
    /// have no boundary lists at all).
    #[inline(always)]
    pub fn with_boundary(&self) -> bool {
        !self.boundary.is_empty() && !self.neighborhood.boundary.is_empty()
    }

    /// Calls `f(b, w_ib, grad W_ib)` for every boundary neighbour `b` of fluid particle `i`.
    #[inline(always)]
    pub fn for_boundary(&self, i: usize, mut f: impl FnMut(usize, Real, Vector)) {
        if !self.with_boundary() {
            return;
        }
        let nb = &self.neighborhood;
        let range = nb.boundary.range(i);
        let w = &nb.boundary_kernel.w[range.clone()];
        let g = &nb.boundary_kernel.grad[range];
        for ((&b, &wv), &gv) in nb.boundary.neighbors(i).iter().zip(w).zip(g) {
            f(b as usize, wv, gv);
        }
    }

    /// Calls `f(g, s, w_ig, grad W_ig)` for every ghost neighbour `g` of fluid particle `i`,
    /// with `s` the ghost's source particle (see [`sph_boundary::Ghosts`]).
    #[inline(always)]
    pub fn for_ghost(&self, i: usize, mut f: impl FnMut(usize, usize, Real, Vector)) {
        let nb = &self.neighborhood;
        if !nb.with_ghosts() {
            return;
        }
        let range = nb.ghost.range(i);
        let w = &nb.ghost_kernel.w[range.clone()];
        let g = &nb.ghost_kernel.grad[range];
        let source = &nb.ghosts.source;
        for ((&k, &wv), &gv) in nb.ghost.neighbors(i).iter().zip(w).zip(g) {
            f(k as usize, source[k as usize] as usize, wv, gv);
        }
    }

    /// Calls `f(j, w_ij, grad W_ij)` for every fluid neighbour `j` of fluid particle `i`.
    #[inline(always)]
    pub fn for_fluid(&self, i: usize, mut f: impl FnMut(usize, Real, Vector)) {
        let nb = &self.neighborhood;
        let range = nb.fluid.range(i);
        let w = &nb.fluid_kernel.w[range.clone()];
        let g = &nb.fluid_kernel.grad[range];
        for ((&j, &wv), &gv) in nb.fluid.neighbors(i).iter().zip(w).zip(g) {
            f(j as usize, wv, gv);
        }
    }
}
