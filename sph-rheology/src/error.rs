//! The error type of the crate.

use crate::Real;
use thiserror::Error;

/// Why a viscosity model, a scene's rheology or a channel reference could not be built.
///
/// Every variant names the model (as spelled in the scene's `"model"` tag) and the field (as
/// spelled in the scene's JSON), so that a message can be traced back to the line of the scene
/// that caused it. Values are those given to the constructor: for a configuration in dynamic
/// units the values of the configuration itself, before the division by the density.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum RheologyError {
    /// A parameter is out of its admissible range (not finite, not positive, inconsistent with
    /// another parameter).
    #[error("{model}: field `{field}`: {value} {reason}")]
    InvalidParameter {
        /// The model, e.g. `"cross"`.
        model: &'static str,
        /// The field, e.g. `"viscosity_zero"`.
        field: &'static str,
        /// The offending value.
        value: Real,
        /// Why it is rejected, phrased to follow the value, e.g. `"is not finite"`.
        reason: &'static str,
    },
    /// An optional parameter is required by the values of the others (a viscosity cap for a
    /// law that grows without bound, a floor for one that falls to zero).
    #[error("{model}: field `{field}` is required {reason}")]
    MissingParameter {
        /// The model.
        model: &'static str,
        /// The missing field.
        field: &'static str,
        /// When and why it is required, e.g. `"when n > 1: ..."`.
        reason: &'static str,
    },
    /// A point of a measured viscosity table is invalid or out of order.
    #[error("tabulated: field `points`: point {index} ({shear_rate}, {viscosity}) {reason}")]
    InvalidPoint {
        /// Index of the point in the table, from 0.
        index: usize,
        /// Its shear rate, 1/s.
        shear_rate: Real,
        /// Its viscosity (in the units of the table).
        viscosity: Real,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// A viscosity table without points.
    #[error("tabulated: field `points`: the table is empty (at least one point is needed)")]
    EmptyTable,
    /// The density that converts dynamic to kinematic values is not finite and positive.
    #[error("density {value} kg/m^3 {reason}: dynamic rheology values cannot be converted")]
    InvalidDensity {
        /// The density given.
        value: Real,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// A parameter of a steady channel-flow reference is invalid.
    #[error("channel: `{field}`: {value} {reason}")]
    InvalidChannel {
        /// The parameter, e.g. `"half_width"`.
        field: &'static str,
        /// The offending value.
        value: Real,
        /// Why it is rejected.
        reason: &'static str,
    },
}

/// Checks on single parameters, shared by the model constructors.
pub(crate) struct Check {
    /// The model whose parameters are checked.
    pub model: &'static str,
}

impl Check {
    fn invalid(&self, field: &'static str, value: Real, reason: &'static str) -> RheologyError {
        RheologyError::InvalidParameter {
            model: self.model,
            field,
            value,
            reason,
        }
    }

    /// A finite value of any sign.
    pub fn finite(&self, field: &'static str, value: Real) -> Result<Real, RheologyError> {
        if value.is_finite() {
            Ok(value)
        } else {
            Err(self.invalid(field, value, "is not finite"))
        }
    }

    /// A finite value `> 0`.
    pub fn positive(&self, field: &'static str, value: Real) -> Result<Real, RheologyError> {
        self.finite(field, value)?;
        if value > 0.0 {
            Ok(value)
        } else {
            Err(self.invalid(field, value, "is not positive"))
        }
    }

    /// A finite value `>= 0`.
    pub fn non_negative(&self, field: &'static str, value: Real) -> Result<Real, RheologyError> {
        self.finite(field, value)?;
        if value >= 0.0 {
            Ok(value)
        } else {
            Err(self.invalid(field, value, "is negative"))
        }
    }

    /// An error for `field` with the given reason.
    pub fn reject(&self, field: &'static str, value: Real, reason: &'static str) -> RheologyError {
        self.invalid(field, value, reason)
    }

    /// A missing optional field.
    pub fn missing(&self, field: &'static str, reason: &'static str) -> RheologyError {
        RheologyError::MissingParameter {
            model: self.model,
            field,
            reason,
        }
    }
}
