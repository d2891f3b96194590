//! Storage of boundary particles.

use sph_kernels::math::{Real, Vector};

/// Static boundary particles (Akinci et al. 2012), structure of arrays.
///
/// `volume[b]` is `V_b = 1 / sum_k W_bk` over the boundary neighbours `k` of `b` (itself
/// included); a fluid of rest density `rho0` sees the boundary particle with mass
/// `psi_b = rho0 V_b` (MODEL.md section 5). `normal[b]` is the unit outward normal of the solid
/// (pointing into the fluid side). `velocity[b]` is the wall velocity seen by the viscosity term
/// (zero for resting walls; a Couette lid moves).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BoundaryParticles {
    /// Positions.
    pub position: Vec<Vector>,
    /// Unit outward normals of the solid.
    pub normal: Vec<Vector>,
    /// Volumes `V_b`; zero until computed.
    pub volume: Vec<Real>,
    /// Wall velocities.
    pub velocity: Vec<Vector>,
}

impl BoundaryParticles {
    /// Number of boundary particles.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }
}
