//! The `kernel` stage: kernel values and gradients per neighbour pair.

use sph_kernels::math::Vector;
use sph_kernels::{Kernel, KernelChoice, KernelVisitor};
use sph_solvers::Neighborhood;

use super::{Access, Field, Stage};
use crate::{SimError, StepStats, World};

/// Evaluates the kernel value and gradient on every fluid-fluid and fluid-boundary pair of the
/// step's neighbour lists: the one place where the kernel is monomorphised; every later stage
/// reads the per-pair cache.
pub struct KernelEvaluation {
    kernel: KernelChoice,
}

impl KernelEvaluation {
    /// Stage name.
    pub const NAME: &'static str = "kernel";
    /// Evaluation of the given kernel.
    pub fn new(kernel: KernelChoice) -> Self {
        Self { kernel }
    }
}

struct EvaluateKernel<'a> {
    neighborhood: &'a mut Neighborhood,
    fluid: &'a [Vector],
    boundary: &'a [Vector],
}

impl KernelVisitor for EvaluateKernel<'_> {
    type Output = ();
    fn visit<K: Kernel>(self, kernel: K) {
        self.neighborhood
            .evaluate_kernel(&kernel, self.fluid, self.boundary);
    }
}

impl Stage for KernelEvaluation {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn access(&self) -> Option<Access> {
        Some(Access::new(
            &[Field::Position, Field::NeighborLists],
            &[Field::KernelCache],
        ))
    }

    fn run(&mut self, world: &mut World, _stats: &mut StepStats) -> Result<(), SimError> {
        let h = world.neighborhood.support_radius;
        self.kernel
            .visit(
                h,
                EvaluateKernel {
                    neighborhood: &mut world.neighborhood,
                    fluid: &world.fluid.position,
                    boundary: &world.boundary.position,
                },
            )
            .map_err(|e| SimError::stage(self.name(), e))
    }
}
