//! SPH smoothing kernels and the precision aliases shared by the whole workspace.
//!
//! A kernel is built from its support radius `h`, which is checked: a radius that is not
//! positive and finite is an error, not a panic. [`KernelChoice`] is the runtime choice of a
//! scene, turned into a statically dispatched kernel by a [`KernelVisitor`].
//!
//! ```
//! use sph_kernels::{CubicSpline, Kernel, KernelChoice, KernelVisitor, WendlandC2, math::vector};
//!
//! # fn main() -> Result<(), sph_kernels::KernelError> {
//! let w = CubicSpline::new(0.1)?;
//! assert!(w.value(0.0) > w.value(0.05));
//! assert_eq!(w.value(0.1), 0.0);
//! let g = w.gradient(vector(0.03, 0.0, 0.0));
//! assert!(g.x < 0.0); // the kernel falls off away from the centre
//!
//! // Bad radii are rejected in every build profile.
//! assert!(WendlandC2::new(-0.1).is_err());
//!
//! // Code generic over the kernel, run with the kernel a scene names.
//! struct SelfWeight;
//! impl KernelVisitor for SelfWeight {
//!     type Output = f64;
//!     fn visit<K: Kernel>(self, kernel: K) -> f64 {
//!         kernel.self_value() as f64
//!     }
//! }
//! let w0 = KernelChoice::WendlandC2.visit(0.1, SelfWeight)?;
//! assert!(w0 > 0.0);
//! # Ok(())
//! # }
//! ```
#![warn(missing_docs)]
#![forbid(unsafe_code)]

mod error;
mod kernel;
mod lattice;
pub mod math;

pub use error::KernelError;
pub use kernel::{CubicSpline, Kernel, KernelChoice, KernelVisitor, WendlandC2};
pub use lattice::LatticeSums;
