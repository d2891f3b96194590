//! Errors of the samplers and the OBJ reader.

use std::path::PathBuf;

use sph_kernels::math::{Real, Vector};
use thiserror::Error;

/// What can go wrong when sampling boundaries or reading a mesh.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum BoundaryError {
    /// A length (spacing, radius, height, extent) that is not a positive finite number.
    #[error("{what} must be a positive finite number, got {value}")]
    InvalidLength {
        /// Which parameter.
        what: &'static str,
        /// The value given.
        value: Real,
    },
    /// A point or direction with a non-finite coordinate, or a direction of zero length.
    #[error("{what} must be a finite non-zero vector, got ({x}, {y}, {z})")]
    InvalidVector {
        /// Which parameter.
        what: &'static str,
        /// x coordinate.
        x: Real,
        /// y coordinate.
        y: Real,
        /// z coordinate.
        z: Real,
    },
    /// Two directions that must not be parallel are (nearly) parallel.
    #[error("{what}")]
    ParallelDirections {
        /// Which parameters.
        what: &'static str,
    },
    /// A box whose corners are not finite or not strictly increasing on every axis.
    #[error("box [{min:?}, {max:?}] is not finite with min < max on every axis")]
    InvalidBox {
        /// Lower corner.
        min: [Real; 3],
        /// Upper corner.
        max: [Real; 3],
    },
    /// `layers == 0`.
    #[error("the number of layers must be at least 1")]
    ZeroLayers,
    /// A body too small to carry one layer of particles at the requested spacing.
    #[error("{what} {value} is too small for spacing {spacing}: {reason}")]
    TooSmall {
        /// Which parameter.
        what: &'static str,
        /// The value given.
        value: Real,
        /// The spacing given.
        spacing: Real,
        /// What it must satisfy.
        reason: &'static str,
    },
    /// The sampling would produce more particles than 32-bit neighbour indices can address.
    #[error("the {what} sampling would produce about {estimate} particles, more than 2^32")]
    TooManyParticles {
        /// Which sampler.
        what: &'static str,
        /// Estimated particle count.
        estimate: Real,
    },
    /// The arrays of a [`crate::BoundaryParticles`] differ in length.
    #[error(
        "boundary particle arrays differ in length: {position} positions, {normal} normals, \
         {volume} volumes, {velocity} velocities"
    )]
    FieldLengths {
        /// Positions.
        position: usize,
        /// Normals.
        normal: usize,
        /// Volumes.
        volume: usize,
        /// Velocities.
        velocity: usize,
    },
    /// A reordering that is not a permutation of the boundary particles.
    #[error("invalid reordering of the boundary particles")]
    Permutation(#[from] sph_neighbors::NeighborError),
    /// The sampler produced no particle (for example a box with every wall switched off).
    #[error("the {what} sampling produced no particles")]
    Empty {
        /// Which sampler.
        what: &'static str,
    },
    /// An OBJ file could not be read.
    #[error("cannot read OBJ file {}: {error}", .path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error, part of the message (not a separate cause, so that a printed chain
        /// of causes names it once).
        error: std::io::Error,
    },
    /// A malformed line of an OBJ file.
    #[error("{}:{line}: {problem}", .path.display())]
    ObjSyntax {
        /// The file (`<string>` for text parsed from memory).
        path: PathBuf,
        /// Line number, starting at 1.
        line: usize,
        /// What is wrong with the line.
        problem: ObjProblem,
    },
    /// A mesh that cannot bound a solid: fewer than 4 vertices, no faces, or zero enclosed volume
    /// (so its orientation is undefined).
    #[error("{}: degenerate mesh: {reason}", .path.display())]
    DegenerateMesh {
        /// The file (`<string>` for text parsed from memory or a mesh built in code).
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
}

/// What is wrong with one line of an OBJ file.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ObjProblem {
    /// A token that should be a number is not one.
    #[error("cannot parse `{token}` as a number")]
    UnparsableNumber {
        /// The token.
        token: String,
    },
    /// A vertex line with fewer than three coordinates.
    #[error("a vertex needs three coordinates, got {count}")]
    MissingCoordinates {
        /// Coordinates found.
        count: usize,
    },
    /// A NaN or infinite vertex coordinate.
    #[error("vertex coordinate `{token}` is not finite")]
    NonFiniteCoordinate {
        /// The token.
        token: String,
    },
    /// A face with fewer than three vertices.
    #[error("a face needs at least three vertices, got {count}")]
    FaceTooShort {
        /// Vertices found.
        count: usize,
    },
    /// A face vertex reference that is not of the form `i`, `i/j`, `i//k` or `i/j/k`.
    #[error("cannot parse face vertex `{token}`")]
    BadFaceVertex {
        /// The token.
        token: String,
    },
    /// Vertex index 0 (OBJ indices start at 1; negative ones count back from the last vertex).
    #[error("vertex index 0 is invalid (OBJ indices start at 1)")]
    ZeroIndex,
    /// A vertex index beyond the vertices defined.
    #[error("vertex index {index} is out of range: {vertex_count} vertices defined")]
    IndexOutOfRange {
        /// The index as written in the file.
        index: i64,
        /// Number of vertices it may refer to.
        vertex_count: usize,
    },
}

/// Relative tolerance for round-off in lattice arithmetic: `1e-6` in double precision, about
/// `1.2e-4` in single precision.
pub(crate) const ROUNDING: Real = if 1024.0 * Real::EPSILON > 1.0e-6 {
    1024.0 * Real::EPSILON
} else {
    1.0e-6
};

/// Checks that a length is positive and finite.
pub(crate) fn check_length(what: &'static str, value: Real) -> Result<(), BoundaryError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(BoundaryError::InvalidLength { what, value })
    }
}

/// Checks that a point is finite.
pub(crate) fn check_point(what: &'static str, p: Vector) -> Result<(), BoundaryError> {
    if p.is_finite() {
        Ok(())
    } else {
        Err(invalid_vector(what, p))
    }
}

/// The unit vector along `d`, or an error if `d` is not finite or (nearly) zero.
pub(crate) fn unit_direction(what: &'static str, d: Vector) -> Result<Vector, BoundaryError> {
    let len = d.length();
    if d.is_finite() && len.is_finite() && len > Real::MIN_POSITIVE.sqrt() {
        Ok(d / len)
    } else {
        Err(invalid_vector(what, d))
    }
}

pub(crate) fn invalid_vector(what: &'static str, p: Vector) -> BoundaryError {
    BoundaryError::InvalidVector {
        what,
        x: p.x,
        y: p.y,
        z: p.z,
    }
}

/// Checks that an estimated particle count fits 32-bit indices.
pub(crate) fn check_count(what: &'static str, estimate: Real) -> Result<(), BoundaryError> {
    if estimate.is_finite() && estimate < u32::MAX as Real {
        Ok(())
    } else {
        Err(BoundaryError::TooManyParticles { what, estimate })
    }
}

/// Checks that the layer count is positive.
pub(crate) fn check_layers(layers: usize) -> Result<(), BoundaryError> {
    if layers == 0 {
        Err(BoundaryError::ZeroLayers)
    } else {
        Ok(())
    }
}
