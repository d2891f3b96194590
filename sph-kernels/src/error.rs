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
    /// A lattice spacing for the lattice sums that is not positive and finite, or too small
    /// for the support radius.
    #[error(
        "lattice sums: spacing must be positive, finite and at least 1/64 of the support radius \
         {support_radius}, got {spacing}"
    )]
    LatticeSpacing {
        /// The rejected spacing.
        spacing: f64,
        /// The kernel's support radius.
        support_radius: f64,
    },
}
