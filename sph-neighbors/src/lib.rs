//! Neighbour search for SPH: a uniform grid with compact hashing, CSR neighbour lists, periodic
//! domains (minimum image) and Morton reordering.
#![warn(missing_docs)]

mod error;
mod lists;
pub mod oracle;
mod periodic;

pub use error::{NeighborError, check_finite};
pub use lists::NeighborLists;
pub use periodic::Periodicity;
