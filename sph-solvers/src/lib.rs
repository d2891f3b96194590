//! SPH solvers: pressure (WCSPH, DFSPH), non-pressure forces (explicit and artificial
//! viscosity), the velocity gradient and shear rate, density summation, time-step control and
//! the transport-velocity shift, over structure-of-arrays fluid storage.
//!
//! Solvers are trait objects ([`PressureSolver`], [`NonPressureForce`]) chosen once per scene;
//! inside them every neighbour loop reads kernel values precomputed per pair in the
//! [`Neighborhood`], so the hot loops are monomorphic and inline. Code of its own loops over a
//! particle's neighbours with [`StepContext::fluid_pairs`] (and the ghost and boundary
//! variants), which hand over the index, the minimum-image separation and the kernel of each
//! pair.
//!
//! ```
//! use sph_boundary::BoundaryParticles;
//! use sph_kernels::{Kernel, WendlandC2, math::{Real, Vector, vector}};
//! use sph_neighbors::{Periodicity, self_neighbors};
//! use sph_solvers::{FluidParticles, Neighborhood, StepContext, compute_density};
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! // A 4 x 4 x 4 block of water, spacing 0.02 m, in a box periodic along x.
//! let (dx, rho0) = (0.02, 1000.0);
//! let mut fluid = FluidParticles::default();
//! for k in 0..64u32 {
//!     let x = vector((k % 4) as Real, (k / 4 % 4) as Real, (k / 16) as Real) * dx;
//!     fluid.push(k, 0, x, Vector::ZERO, rho0 * dx * dx * dx, rho0, 1e-6);
//! }
//! let periodicity = Periodicity::new(Vector::splat(-0.01), Vector::splat(0.07), [true, false, false])?;
//! let kernel = WendlandC2::new(2.0 * dx)?;
//! let mut neighborhood = Neighborhood {
//!     periodicity,
//!     fluid: self_neighbors(&fluid.position, kernel.support_radius(), &periodicity)?,
//!     ..Neighborhood::default()
//! };
//! neighborhood.evaluate_kernel(&kernel, &fluid.position, &[]);
//! let boundary = BoundaryParticles::default();
//! let ctx = StepContext {
//!     neighborhood: &neighborhood,
//!     boundary: &boundary,
//!     dt: 1e-3,
//!     flow_dt: 1e-3,
//!     body_force: vector(0.0, -9.81, 0.0),
//!     velocity_gradients: None,
//! };
//! compute_density(&mut fluid, &ctx);
//! assert!(fluid.density.iter().all(|&rho| rho > 0.0));
//!
//! // Particle 0 sits at x = 0; across the periodic face its neighbour at x = 0.06 is 0.02 away.
//! let mut nearest = Real::MAX;
//! ctx.fluid_pairs(0, &fluid.position, |pair| {
//!     assert!(pair.distance() < kernel.support_radius());
//!     if pair.index == 3 {
//!         nearest = pair.separation.x;
//!     }
//! });
//! assert!((nearest - dx).abs() < 1e-12);
//! # Ok(())
//! # }
//! ```
#![warn(missing_docs)]
#![forbid(unsafe_code)]
// `x as f64` is a no-op in double precision but a conversion under the `f32` feature.
#![allow(clippy::unnecessary_cast)]

mod context;
mod density;
mod error;
mod field;
mod fluid;
mod force;
mod neighborhood;
pub mod parallel;
mod pressure;
mod saved_state;
pub mod strain_rate;
mod timestep;
mod transport;
mod viscosity;

pub use context::{NeighborPair, StepContext};
pub use density::compute_density;
pub use error::SolverError;
pub use field::{
    Column, ColumnMut, ExtraField, ExtraValue, FieldKey, FieldValue, FieldVisitor, FieldVisitorMut,
    ScalarField, TensorField, VectorField,
};
pub use fluid::{FluidParticle, FluidParticles};
pub use force::{ForceReport, NonPressureForce, apply_non_pressure_forces, force_time_step_bounds};
pub use neighborhood::{Neighborhood, PairKernel};
pub use pressure::{Dfsph, DfsphParams, PressureSolver, SolveReport, Wcsph, WcsphParams};
pub use saved_state::{SavedState, StateError};
pub use timestep::TimeStepping;
pub use transport::TransportVelocity;
pub use viscosity::{
    ArtificialViscosity, ExplicitViscosity, PairMean, StressViscosity, WallFriction,
};
