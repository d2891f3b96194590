//! Neighbour search for SPH: a uniform grid with compact hashing, CSR neighbour lists, periodic
//! domains (minimum image) and Morton reordering.
//!
//! - [`CompactHashGrid`]: the production search (see the [`grid`] module for its design).
//!   [`self_neighbors`] and [`cross_neighbors`] are one-shot conveniences.
//! - [`NeighborLists`]: the CSR result, one list per query particle.
//! - [`Periodicity`]: periodic axes and the minimum image.
//! - [`morton`]: z-order reordering of particle arrays for memory locality.
//! - [`oracle`]: brute-force reference, for tests only.
#![warn(missing_docs)]
// Casts between `Real` and `f64` are no-ops in double precision but needed with the `f32`
// feature of `sph-kernels`.
#![allow(clippy::unnecessary_cast)]

mod error;
pub mod grid;
mod lists;
pub mod morton;
pub mod oracle;
mod periodic;

pub use error::{NeighborError, check_finite};
pub use grid::{CompactHashGrid, cross_neighbors, self_neighbors};
pub use lists::NeighborLists;
pub use morton::{apply_permutation, invert_permutation, morton_permutation, validate_permutation};
pub use periodic::Periodicity;
