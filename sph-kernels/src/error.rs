//! The error type of the crate.

/// A kernel parameter that cannot give a kernel.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum KernelError {
    /// The support radius is zero, negative, infinite or NaN.
    #[error("{kernel} kernel: support radius must be positive and finite, got {value}")]
    SupportRadius {
        /// The kernel's scene name (`cubic-spline`, `wendland-c2`).
        kernel: &'static str,
        /// The rejected radius.
        value: f64,
    },
}
