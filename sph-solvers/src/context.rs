//! What a solver reads besides the fluid itself.

use sph_boundary::BoundaryParticles;
use sph_kernels::math::{Real, Vector};

use crate::Neighborhood;
use crate::strain_rate::VelocityGradients;

/// One neighbour of a fluid particle `i`, as the pair loops [`StepContext::fluid_pairs`],
/// [`StepContext::ghost_pairs`] and [`StepContext::boundary_pairs`] hand it over.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NeighborPair {
    /// Index of the neighbour in its own set (fluid particles, ghosts or boundary particles).
    pub index: usize,
    /// `x_i - x_j`, on periodic axes the minimum image (the separation the kernel was
    /// evaluated at).
    pub separation: Vector,
    /// `W(x_i - x_j)`.
    pub w: Real,
    /// `grad W(x_i - x_j)` with respect to `x_i`.
    pub grad: Vector,
}

impl NeighborPair {
    /// `|x_i - x_j|`.
    #[inline(always)]
    pub fn distance(&self) -> Real {
        self.separation.length()
    }
}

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
    /// bounds, without the viscous bound (a step shortened to land on a frame is shortened
    /// here in the same ratio). Equal to `dt` unless an explicit viscosity forces a shorter step; the density
    /// solver spreads the removal of an accumulated density error over this time (see
    /// `DfsphParams`).
    pub flow_dt: Real,
    /// Body force per unit mass acting in the step (gravity, m/s^2).
    pub body_force: Vector,
    /// The corrected velocity gradients of the current velocities, where an earlier part of
    /// the step computed them (the `strain-rate` stage of a scene with shear-dependent
    /// viscosity); `None` otherwise, and a solver that needs them computes its own.
    pub velocity_gradients: Option<&'a VelocityGradients>,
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

    /// Calls `f` with every fluid neighbour of fluid particle `i`, `positions` being the fluid
    /// positions the neighbourhood was built from. The separation is the one the kernel was
    /// evaluated at, computed here rather than by each caller; loops that do not need it use
    /// [`StepContext::for_fluid`].
    #[inline(always)]
    pub fn fluid_pairs(&self, i: usize, positions: &[Vector], mut f: impl FnMut(NeighborPair)) {
        let per = self.neighborhood.periodicity;
        let xi = positions[i];
        self.for_fluid(i, |j, w, grad| {
            f(NeighborPair {
                index: j,
                separation: per.separation(xi, positions[j]),
                w,
                grad,
            })
        });
    }

    /// Calls `f(pair, s)` with every ghost neighbour of fluid particle `i` (`pair.index` the
    /// ghost, `s` its source particle); `positions` are the fluid positions.
    #[inline(always)]
    pub fn ghost_pairs(
        &self,
        i: usize,
        positions: &[Vector],
        mut f: impl FnMut(NeighborPair, usize),
    ) {
        let per = self.neighborhood.periodicity;
        let xi = positions[i];
        let ghosts = &self.neighborhood.ghosts.position;
        self.for_ghost(i, |g, s, w, grad| {
            let pair = NeighborPair {
                index: g,
                separation: per.separation(xi, ghosts[g]),
                w,
                grad,
            };
            f(pair, s)
        });
    }

    /// Calls `f` with every boundary neighbour of fluid particle `i`; `positions` are the
    /// fluid positions.
    #[inline(always)]
    pub fn boundary_pairs(&self, i: usize, positions: &[Vector], mut f: impl FnMut(NeighborPair)) {
        let per = self.neighborhood.periodicity;
        let xi = positions[i];
        let xb = &self.boundary.position;
        self.for_boundary(i, |b, w, grad| {
            f(NeighborPair {
                index: b,
                separation: per.separation(xi, xb[b]),
                w,
                grad,
            })
        });
    }
}
