//! SPH solvers: pressure (WCSPH, DFSPH), explicit viscosity, the velocity gradient and shear
//! rate, density summation and time-step control, over structure-of-arrays fluid storage.
//!
//! Solvers are trait objects ([`PressureSolver`], [`ViscositySolver`]) chosen once per scene;
//! inside them every neighbour loop reads kernel values precomputed per pair in the
//! [`Neighborhood`], so the hot loops are monomorphic and inline.
#![warn(missing_docs)]
// `x as f64` is a no-op in double precision but a conversion under the `f32` feature.
#![allow(clippy::unnecessary_cast)]

mod context;
mod density;
mod error;
mod fluid;
mod neighborhood;
pub mod parallel;
mod pressure;
mod saved_state;
pub mod strain_rate;
mod timestep;
mod viscosity;

pub use context::StepContext;
pub use density::compute_density;
pub use error::SolverError;
pub use fluid::{FluidParticles, ScalarField};
pub use neighborhood::{Neighborhood, PairKernel};
pub use pressure::{Dfsph, DfsphParams, PressureSolver, SolveReport, Wcsph, WcsphParams};
pub use saved_state::{SavedState, StateError};
pub use timestep::TimeStepping;
pub use viscosity::{
    ArtificialViscosity, ExplicitViscosity, PairMean, ViscosityReport, ViscositySolver,
    WallFriction,
};
