//! Errors of the solvers.

use sph_kernels::math::Real;
use thiserror::Error;

/// What can go wrong inside a solver on valid input: the simulation went unstable or left the
/// range the solver can handle. Each variant names the particle (by stable id) where it applies.
/// Solvers of user code report their own errors as [`SolverError::Custom`].
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum SolverError {
    /// A particle's density or pressure is not finite.
    #[error("non-finite {quantity} at particle id {id}")]
    NonFinite {
        /// Which quantity.
        quantity: &'static str,
        /// Stable id of the particle.
        id: u32,
    },
    /// The adaptive time step fell below the configured minimum.
    #[error("time step {dt:e} s fell below the minimum {min:e} s (max speed {max_speed} m/s)")]
    TimeStepTooSmall {
        /// Time step the criteria asked for.
        dt: f64,
        /// Configured lower bound.
        min: f64,
        /// Largest particle speed.
        max_speed: f64,
    },
    /// Arrays of the fluid state disagree in length.
    #[error("fluid field `{field}` has {len} entries, expected {expected}")]
    FieldLength {
        /// The field.
        field: String,
        /// Its length.
        len: usize,
        /// The particle count.
        expected: usize,
    },
    /// An extra field's name is taken by a built-in field or an extra field of another type.
    #[error("fluid field `{name}` exists already as a {kind} field")]
    FieldName {
        /// The name asked for.
        name: String,
        /// The kind of the field that has it (`built-in`, `scalar`, `vector`, `tensor`).
        kind: &'static str,
    },
    /// A reordering that is not a permutation of the particles.
    #[error("invalid reordering of the fluid particles")]
    Permutation(#[from] sph_neighbors::NeighborError),
    /// An invalid solver parameter.
    #[error("solver parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// A solver of user code failed with an error of its own (see [`SolverError::custom`]).
    #[error("solver `{solver}` failed")]
    Custom {
        /// The solver's name ([`crate::PressureSolver::name`], [`crate::NonPressureForce::name`]).
        solver: &'static str,
        /// The solver's error, with its own causes.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync + 'static>,
    },
}

impl SolverError {
    /// The error `source` of the solver called `solver`, for solvers outside this crate.
    pub fn custom(
        solver: &'static str,
        source: impl Into<Box<dyn std::error::Error + Send + Sync + 'static>>,
    ) -> Self {
        SolverError::Custom {
            solver,
            source: source.into(),
        }
    }
}

/// `Ok` for a finite parameter that is not negative, else [`SolverError::InvalidParameter`].
pub(crate) fn require_non_negative(name: &'static str, value: Real) -> Result<(), SolverError> {
    if value >= 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(SolverError::InvalidParameter {
            name,
            value: value as f64,
            reason: "must be finite and not negative",
        })
    }
}

/// `Ok` for a positive finite parameter, else [`SolverError::InvalidParameter`].
pub(crate) fn require_positive(name: &'static str, value: Real) -> Result<(), SolverError> {
    if value > 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(SolverError::InvalidParameter {
            name,
            value: value as f64,
            reason: "must be positive and finite",
        })
    }
}
