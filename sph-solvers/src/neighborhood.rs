//! Neighbour lists of one time step together with the kernel evaluated on every pair.

use rayon::prelude::*;
use sph_boundary::Ghosts;
use sph_kernels::Kernel;
use sph_kernels::math::{Real, Vector};
use sph_neighbors::{NeighborLists, Periodicity};

use crate::parallel::{CHUNK, split_pairs_by_blocks};

/// Kernel values and gradients on every pair of a [`NeighborLists`], aligned with its flat index
/// array: pair `k` in `lists.range(i)` has `w[k] = W(x_i - x_j)` and `grad[k] = grad W(x_i -
/// x_j)` (with the minimum-image separation).
#[derive(Debug, Clone, Default)]
pub struct PairKernel {
    /// Kernel values.
    pub w: Vec<Real>,
    /// Kernel gradients with respect to `x_i`.
    pub grad: Vec<Vector>,
}

impl PairKernel {
    /// Evaluates the kernel on every pair (`queries[i]`, `targets[j]`), in parallel.
    pub fn evaluate<K: Kernel>(
        &mut self,
        kernel: &K,
        lists: &NeighborLists,
        queries: &[Vector],
        targets: &[Vector],
        periodicity: &Periodicity,
    ) {
        let pairs = lists.pair_count();
        self.w.resize(pairs, 0.0);
        self.grad.resize(pairs, Vector::ZERO);
        let w_blocks = split_pairs_by_blocks(&mut self.w, lists.offsets());
        let g_blocks = split_pairs_by_blocks(&mut self.grad, lists.offsets());
        w_blocks
            .into_par_iter()
            .zip(g_blocks)
            .enumerate()
            .for_each(|(block, (w, g))| {
                let first = block * CHUNK;
                let last = ((block + 1) * CHUNK).min(lists.len());
                let base = lists.offsets()[first] as usize;
                for (i, &xi) in queries.iter().enumerate().take(last).skip(first) {
                    for (k, &j) in lists.range(i).zip(lists.neighbors(i)) {
                        let x = periodicity.separation(xi, targets[j as usize]);
                        let (wv, gv) = kernel.value_and_gradient(x);
                        w[k - base] = wv;
                        g[k - base] = gv;
                    }
                }
            });
    }

    /// Heap bytes held.
    pub fn heap_bytes(&self) -> usize {
        self.w.capacity() * std::mem::size_of::<Real>()
            + self.grad.capacity() * std::mem::size_of::<Vector>()
    }
}

/// Everything the solvers need to know about who interacts with whom in the current step.
///
/// Filled by the neighbour-search stage of the pipeline; read by every solver. Fluid particles
/// interact with three kinds of neighbours: other fluid particles, the mirror images of fluid
/// particles across container faces (`ghosts`, rebuilt every step), and boundary particles of
/// obstacles (`boundary`, static). The ghost and boundary parts are empty in scenes without
/// them.
#[derive(Debug, Clone, Default)]
pub struct Neighborhood {
    /// Support radius `h` of the kernel.
    pub support_radius: Real,
    /// `W(0)`, the self contribution to densities.
    pub self_weight: Real,
    /// Periodic axes of the domain.
    pub periodicity: Periodicity,
    /// Fluid neighbours of each fluid particle (itself excluded).
    pub fluid: NeighborLists,
    /// Kernel on the fluid-fluid pairs.
    pub fluid_kernel: PairKernel,
    /// Boundary neighbours of each fluid particle.
    pub boundary: NeighborLists,
    /// Kernel on the fluid-boundary pairs.
    pub boundary_kernel: PairKernel,
    /// Mirror images of the fluid particles near container faces.
    pub ghosts: Ghosts,
    /// Ghost neighbours of each fluid particle (its own images included).
    pub ghost: NeighborLists,
    /// Kernel on the fluid-ghost pairs.
    pub ghost_kernel: PairKernel,
}

impl Neighborhood {
    /// Re-evaluates the kernel on the current lists (call after the lists were rebuilt).
    pub fn evaluate_kernel<K: Kernel>(
        &mut self,
        kernel: &K,
        fluid_positions: &[Vector],
        boundary_positions: &[Vector],
    ) {
        self.support_radius = kernel.support_radius();
        self.self_weight = kernel.self_value();
        self.fluid_kernel.evaluate(
            kernel,
            &self.fluid,
            fluid_positions,
            fluid_positions,
            &self.periodicity,
        );
        if self.boundary.pair_count() > 0 || !boundary_positions.is_empty() {
            self.boundary_kernel.evaluate(
                kernel,
                &self.boundary,
                fluid_positions,
                boundary_positions,
                &self.periodicity,
            );
        }
        if !self.ghosts.is_empty() {
            self.ghost_kernel.evaluate(
                kernel,
                &self.ghost,
                fluid_positions,
                &self.ghosts.position,
                &self.periodicity,
            );
        }
    }

    /// Whether the step has ghost pairs (a scene with containers and fluid near their faces).
    #[inline(always)]
    pub fn with_ghosts(&self) -> bool {
        !self.ghosts.is_empty() && !self.ghost.is_empty()
    }

    /// Heap bytes held by lists and kernel caches.
    pub fn heap_bytes(&self) -> usize {
        self.fluid.heap_bytes()
            + self.boundary.heap_bytes()
            + self.ghost.heap_bytes()
            + self.fluid_kernel.heap_bytes()
            + self.boundary_kernel.heap_bytes()
            + self.ghost_kernel.heap_bytes()
            + self.ghosts.heap_bytes()
    }
}
