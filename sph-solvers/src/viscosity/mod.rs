//! Viscosity methods, each a [`crate::NonPressureForce`]: the explicit, lattice-normalised
//! Laplacian of Morris ([`ExplicitViscosity`]), the divergence of the viscous stress from
//! corrected velocity gradients ([`StressViscosity`]) and Monaghan's artificial viscosity
//! ([`ArtificialViscosity`]), with the wall coupling and pair mean they share.
//!
//! They read the per-particle kinematic viscosity `fluid.viscosity` (filled by the material,
//! later by rheology and temperature models).

mod artificial;
mod coupling;
mod explicit;
mod stress;

pub use artificial::ArtificialViscosity;
use coupling::DiagonalBound;
pub use coupling::{PairMean, WallFriction};
pub use explicit::ExplicitViscosity;
pub use stress::StressViscosity;
