//! Akinci boundary particles: samplers, volumes, normals and position correction.
#![warn(missing_docs)]

mod particles;

pub use particles::BoundaryParticles;
