//! Errors of the neighbour search.

use thiserror::Error;

/// What can go wrong when building or querying a neighbour grid.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum NeighborError {
    /// A position has a NaN or infinite coordinate.
    #[error("particle {index} has a non-finite position ({x}, {y}, {z})")]
    NonFinitePosition {
        /// Index of the particle in the input slice.
        index: usize,
        /// x coordinate.
        x: f64,
        /// y coordinate.
        y: f64,
        /// z coordinate.
        z: f64,
    },
    /// A search radius or cell size that is not a positive finite number.
    #[error("{what} must be a positive finite number, got {value}")]
    InvalidRadius {
        /// Which parameter.
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// The query radius exceeds the grid's cell size, so the 27-cell stencil would miss pairs.
    #[error("query radius {radius} exceeds the grid cell size {cell_size}")]
    RadiusExceedsCell {
        /// Query radius.
        radius: f64,
        /// Cell size of the grid.
        cell_size: f64,
    },
    /// A periodic axis with bounds that are not finite or not increasing.
    #[error("periodic axis {axis} has invalid bounds [{min}, {max})")]
    InvalidPeriod {
        /// Axis index (0 = x).
        axis: usize,
        /// Lower bound.
        min: f64,
        /// Upper bound.
        max: f64,
    },
    /// A periodic axis shorter than twice the search radius: the minimum image is ambiguous.
    #[error("periodic axis {axis} has length {length}, shorter than twice the radius {radius}")]
    PeriodTooShort {
        /// Axis index (0 = x).
        axis: usize,
        /// Period.
        length: f64,
        /// Search radius.
        radius: f64,
    },
    /// A coordinate so large that its grid cell index does not fit the hash key.
    #[error(
        "particle {index} lies too far from the origin for cell size {cell_size} (coordinate {coordinate})"
    )]
    CoordinateOutOfRange {
        /// Index of the particle.
        index: usize,
        /// The offending coordinate.
        coordinate: f64,
        /// Cell size of the grid.
        cell_size: f64,
    },
    /// More particles than 32-bit neighbour indices can address.
    #[error("{count} particles exceed the 32-bit index limit")]
    TooManyParticles {
        /// Number of particles.
        count: usize,
    },
    /// More (query, neighbour) pairs than the 32-bit CSR offsets can address.
    #[error("{count} neighbour pairs exceed the 32-bit offset limit")]
    TooManyPairs {
        /// Number of pairs found.
        count: u64,
    },
    /// A position slice whose length differs from the set the grid was built from.
    #[error("expected {expected} positions (the grid's particle count), got {got}")]
    LengthMismatch {
        /// Number of particles the grid holds.
        expected: usize,
        /// Length of the slice given.
        got: usize,
    },
    /// A permutation that is not a bijection of `0..len`.
    #[error("permutation of length {len} is not a bijection: {reason}")]
    InvalidPermutation {
        /// Length of the permutation.
        len: usize,
        /// What is wrong.
        reason: String,
    },
}

/// Checks that every position is finite, naming the first offender.
pub fn check_finite(positions: &[sph_kernels::math::Vector]) -> Result<(), NeighborError> {
    match positions.iter().position(|p| !p.is_finite()) {
        None => Ok(()),
        Some(index) => {
            let p = positions[index];
            Err(NeighborError::NonFinitePosition {
                index,
                x: p.x as f64,
                y: p.y as f64,
                z: p.z as f64,
            })
        }
    }
}
