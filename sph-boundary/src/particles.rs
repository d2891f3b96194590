//! Storage of boundary particles.

use sph_kernels::math::{Real, Vector};
use sph_neighbors::{apply_permutation, validate_permutation};

use crate::BoundaryError;

/// Static boundary particles (Akinci et al. 2012), structure of arrays.
///
/// `volume[b]` is `V_b = 1 / sum_k W_bk` over the boundary neighbours `k` of `b` (itself
/// included), set by [`crate::compute_volumes`]; a fluid of rest density `rho0` sees the boundary
/// particle with mass `psi_b = rho0 V_b` (MODEL.md section 5). `normal[b]` is the unit outward
/// normal of the solid (pointing into the fluid side). `velocity[b]` is the wall velocity seen by
/// the viscosity term (zero for resting walls; a Couette lid moves).
///
/// The four arrays always have the same length when built through the samplers and the methods
/// here; code that fills the public fields directly must keep them so.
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
    /// No particles.
    pub fn new() -> Self {
        Self::default()
    }

    /// No particles, with room for `n`.
    pub fn with_capacity(n: usize) -> Self {
        Self {
            position: Vec::with_capacity(n),
            normal: Vec::with_capacity(n),
            volume: Vec::with_capacity(n),
            velocity: Vec::with_capacity(n),
        }
    }

    /// Number of boundary particles.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Adds a resting particle with volume zero (not yet computed).
    pub fn push(&mut self, position: Vector, normal: Vector) {
        self.position.push(position);
        self.normal.push(normal);
        self.volume.push(0.0);
        self.velocity.push(Vector::ZERO);
    }

    /// Moves every particle of `other` to the end of `self`, keeping their volumes and
    /// velocities. The simulation merges all its boundary objects into one set this way;
    /// volumes should be (re)computed on the merged set, because objects close to each other
    /// are each other's boundary neighbours.
    pub fn append(&mut self, other: &mut BoundaryParticles) {
        self.position.append(&mut other.position);
        self.normal.append(&mut other.normal);
        self.volume.append(&mut other.volume);
        self.velocity.append(&mut other.velocity);
    }

    /// All particles of `parts`, in order (see [`BoundaryParticles::append`]).
    pub fn merge(parts: impl IntoIterator<Item = BoundaryParticles>) -> Self {
        let mut out = BoundaryParticles::new();
        for mut part in parts {
            out.append(&mut part);
        }
        out
    }

    /// Sets the wall velocity of every particle (a moving lid, a conveyor floor).
    pub fn set_velocity(&mut self, velocity: Vector) {
        self.velocity.clear();
        self.velocity.resize(self.position.len(), velocity);
    }

    /// Sets every volume to `volume`.
    ///
    /// For walls sampled on a lattice that continues the fluid lattice (the box container and
    /// plane patches with the fluid spacing), `spacing^3` is the exact volume of each
    /// particle's lattice cell and reproduces the bulk fluid density at the wall exactly, while
    /// the Akinci estimate of [`crate::compute_volumes`] overestimates the volume of the first
    /// wall layer (see the crate documentation).
    pub fn set_uniform_volume(&mut self, volume: Real) {
        self.volume.clear();
        self.volume.resize(self.position.len(), volume);
    }

    /// Moves every particle by `offset`.
    pub fn translate(&mut self, offset: Vector) {
        for p in &mut self.position {
            *p += offset;
        }
    }

    /// Whether the four arrays have the same length.
    pub fn is_consistent(&self) -> bool {
        let n = self.position.len();
        self.normal.len() == n && self.volume.len() == n && self.velocity.len() == n
    }

    /// Reorders every array: new index `k` takes old particle `perm[k]` (the gather of the
    /// fluid fields, [`sph_neighbors::apply_permutation`]). The simulation sorts its static
    /// boundary along a Morton curve once, with `sph_neighbors::morton_permutation`.
    ///
    /// # Errors
    ///
    /// [`BoundaryError::FieldLengths`] when the arrays differ in length,
    /// [`BoundaryError::Permutation`] when `perm` is not a permutation of `0..len()`; nothing
    /// is changed then.
    pub fn permute(&mut self, perm: &[u32]) -> Result<(), BoundaryError> {
        if !self.is_consistent() {
            return Err(BoundaryError::FieldLengths {
                position: self.position.len(),
                normal: self.normal.len(),
                volume: self.volume.len(),
                velocity: self.velocity.len(),
            });
        }
        validate_permutation(perm)?;
        // The lengths are checked by the first gather, before anything moves.
        let mut scratch = Vec::new();
        apply_permutation(&mut self.position, perm, &mut scratch)?;
        apply_permutation(&mut self.normal, perm, &mut scratch)?;
        apply_permutation(&mut self.velocity, perm, &mut scratch)?;
        apply_permutation(&mut self.volume, perm, &mut Vec::new())?;
        Ok(())
    }
}
