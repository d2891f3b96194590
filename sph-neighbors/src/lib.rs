//! Neighbour search for SPH: a uniform grid with compact hashing, CSR neighbour lists, periodic
//! domains (minimum image) and Morton reordering.
//!
//! - [`CompactHashGrid`]: the production search (see the [`grid`] module for its design).
//!   [`self_neighbors`] and [`cross_neighbors`] are one-shot conveniences.
//! - [`NeighborLists`]: the CSR result, one list per query particle.
//! - [`Periodicity`]: periodic axes and the minimum image.
//! - [`morton`]: z-order reordering of particle arrays for memory locality.
//! - [`oracle`]: brute-force reference, for tests only.
//! - [`parallel`]: the grain of the parallel loops over particles.
//!
//! ```
//! use sph_kernels::math::{Real, Vector, vector};
//! use sph_neighbors::{CompactHashGrid, NeighborLists, Periodicity};
//!
//! # fn main() -> Result<(), sph_neighbors::NeighborError> {
//! // Ten particles in a row, 0.1 apart, in a domain periodic along x over [0, 1).
//! let positions: Vec<Vector> = (0..10).map(|i| vector(0.05 + 0.1 * i as Real, 0.0, 0.0)).collect();
//! let periodic = Periodicity::new(Vector::ZERO, Vector::splat(1.0), [true, false, false])?;
//! let radius = 0.15;
//! let grid = CompactHashGrid::build(&positions, radius, &periodic)?;
//! let mut lists = NeighborLists::new();
//! grid.query_self(&positions, radius, &mut lists)?;
//! // The first particle's neighbours: the second and, across the periodic face, the last.
//! let mut first: Vec<u32> = lists.neighbors(0).to_vec();
//! first.sort();
//! assert_eq!(first, [1, 9]);
//! // The minimum image of `x_0 - x_9` is +0.1 along x, not -0.9.
//! let d = periodic.separation(positions[0], positions[9]);
//! assert!((d.x - 0.1).abs() < 1e-12);
//! # Ok(())
//! # }
//! ```
#![warn(missing_docs)]
// All `unsafe` code is in `grid::csr_fill`, which allows it; the compiler refuses it elsewhere.
#![deny(unsafe_code)]
// Casts between `Real` and `f64` are no-ops in double precision but needed with the `f32`
// feature of `sph-kernels`.
#![allow(clippy::unnecessary_cast)]

mod error;
pub mod grid;
mod lists;
pub mod morton;
pub mod oracle;
pub mod parallel;
mod periodic;

pub use error::{NeighborError, check_finite};
pub use grid::{CompactHashGrid, cross_neighbors, self_neighbors};
pub use lists::NeighborLists;
pub use morton::{apply_permutation, invert_permutation, morton_permutation, validate_permutation};
pub use periodic::Periodicity;
