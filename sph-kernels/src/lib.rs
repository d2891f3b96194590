//! SPH smoothing kernels and the precision aliases shared by the whole workspace.
//!
//! ```
//! use sph_kernels::{CubicSpline, Kernel, math::vector};
//! let w = CubicSpline::new(0.1);
//! assert!(w.value(0.0) > w.value(0.05));
//! assert_eq!(w.value(0.1), 0.0);
//! let g = w.gradient(vector(0.03, 0.0, 0.0));
//! assert!(g.x < 0.0); // the kernel falls off away from the centre
//! ```
#![warn(missing_docs)]

mod kernel;
mod lattice;
pub mod math;

pub use kernel::{CubicSpline, Kernel, KernelChoice, KernelVisitor, WendlandC2};
pub use lattice::LatticeSums;
