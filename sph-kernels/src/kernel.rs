//! The [`Kernel`] trait and its implementations.

use crate::KernelError;
use crate::math::{Real, Vector, consts::PI};

/// `Ok(h)` for a positive finite support radius, else the error naming the kernel.
// `h as f64` is a no-op in double precision but a conversion under the `f32` feature.
#[allow(clippy::unnecessary_cast)]
fn checked_support(kernel: &'static str, h: Real) -> Result<Real, KernelError> {
    if h > 0.0 && h.is_finite() {
        Ok(h)
    } else {
        Err(KernelError::SupportRadius {
            kernel,
            value: h as f64,
        })
    }
}

/// Distances below this (relative to the support radius) have a zero gradient: the kernel is
/// flat at the origin and the direction `x / |x|` is undefined there.
const GRADIENT_EPSILON: Real = 1.0e-9;

/// A radially symmetric 3D smoothing kernel with compact support.
///
/// Implementations are small `Copy` values holding their precomputed constants, so that solvers
/// take them as generic parameters (`K: Kernel`) and the per-pair evaluation inlines into the hot
/// loops: dynamic dispatch per stage, static dispatch per neighbour pair.
///
/// `x` is always the separation `x_i - x_j`; [`Kernel::gradient`] is the gradient of `W(x_i -
/// x_j)` with respect to `x_i`.
pub trait Kernel: Copy + Send + Sync + std::fmt::Debug + 'static {
    /// Smallest ratio `support radius / particle spacing` the project accepts for the kernel
    /// (`sph-sim` rejects smaller ones). Particle masses are calibrated so that the starting
    /// lattice has exactly the rest density, so what limits the support is how much the
    /// kernel's density sum depends on the particle arrangement (simple cubic, body-centred and
    /// face-centred lattices at the same number density), and, for a fluid under load, whether
    /// the lattice is stable (see the implementations).
    const MIN_SUPPORT_RATIO: Real;

    /// Support radius `h`: the kernel and its gradient are zero for `r >= h`.
    fn support_radius(&self) -> Real;

    /// `W(r)` for a distance `r >= 0`.
    fn value(&self, r: Real) -> Real;

    /// `dW/dr` for a distance `r >= 0`.
    fn derivative(&self, r: Real) -> Real;

    /// `W(|x|)`.
    #[inline(always)]
    fn value_at(&self, x: Vector) -> Real {
        self.value(x.length())
    }

    /// `grad W(x) = dW/dr (x / |x|)`, zero at the origin and outside the support.
    #[inline(always)]
    fn gradient(&self, x: Vector) -> Vector {
        self.value_and_gradient(x).1
    }

    /// Value and gradient at once, sharing the square root.
    #[inline(always)]
    fn value_and_gradient(&self, x: Vector) -> (Real, Vector) {
        let r = x.length();
        let h = self.support_radius();
        if r >= h {
            return (0.0, Vector::ZERO);
        }
        let w = self.value(r);
        if r <= GRADIENT_EPSILON * h {
            return (w, Vector::ZERO);
        }
        (w, x * (self.derivative(r) / r))
    }

    /// `W(0)`, the self contribution to sums such as the density.
    #[inline(always)]
    fn self_value(&self) -> Real {
        self.value(0.0)
    }
}

/// The cubic spline of `MODEL.md` section 2 (T 2-11), written with the support radius `h`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CubicSpline {
    h: Real,
    inv_h: Real,
    /// `8 / (pi h^3)`.
    sigma: Real,
}

impl CubicSpline {
    /// A cubic spline of support radius `h`; a radius that is not positive and finite is
    /// rejected (in every build profile).
    pub fn new(h: Real) -> Result<Self, KernelError> {
        let h = checked_support(KernelChoice::CubicSpline.name(), h)?;
        Ok(Self {
            h,
            inv_h: 1.0 / h,
            sigma: 8.0 / (PI * h * h * h),
        })
    }
}

impl Kernel for CubicSpline {
    /// `h = 2 dx` (the customary `h = 4r`): the density sums of cubic, body-centred and
    /// face-centred lattices agree within 0.25%. Under compression the simple cubic lattice is
    /// linearly unstable with this kernel at every support (ARCHITECTURE.md has the analysis),
    /// so a fluid at rest under load rearranges; [`WendlandC2`] does not.
    const MIN_SUPPORT_RATIO: Real = 2.0;

    #[inline(always)]
    fn support_radius(&self) -> Real {
        self.h
    }

    #[inline(always)]
    fn value(&self, r: Real) -> Real {
        let q = r * self.inv_h;
        if q <= 0.5 {
            self.sigma * (6.0 * (q * q * q - q * q) + 1.0)
        } else if q <= 1.0 {
            let a = 1.0 - q;
            self.sigma * 2.0 * a * a * a
        } else {
            0.0
        }
    }

    #[inline(always)]
    fn derivative(&self, r: Real) -> Real {
        let q = r * self.inv_h;
        let s = self.sigma * self.inv_h;
        if q <= 0.5 {
            s * 6.0 * q * (3.0 * q - 2.0)
        } else if q <= 1.0 {
            let a = 1.0 - q;
            -s * 6.0 * a * a
        } else {
            0.0
        }
    }
}

/// Wendland's C2 kernel in 3D, `W = 21/(2 pi h^3) (1 - q)^4 (1 + 4q)` (Wendland 1995; Dehnen &
/// Aly 2012 for its use in SPH), the default kernel: its Fourier transform is positive, and a
/// simple cubic lattice of particles under uniform compression is linearly stable with it for
/// supports between 1.92 and 2.12 spacings (with the cubic spline it is unstable at every
/// support), so a fluid at rest under its own weight stays on its lattice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WendlandC2 {
    h: Real,
    inv_h: Real,
    /// `21 / (2 pi h^3)`.
    sigma: Real,
}

impl WendlandC2 {
    /// A Wendland C2 kernel of support radius `h`; a radius that is not positive and finite
    /// is rejected (in every build profile).
    pub fn new(h: Real) -> Result<Self, KernelError> {
        let h = checked_support(KernelChoice::WendlandC2.name(), h)?;
        Ok(Self {
            h,
            inv_h: 1.0 / h,
            sigma: 21.0 / (2.0 * PI * h * h * h),
        })
    }
}

impl Kernel for WendlandC2 {
    /// `h = 2 dx`, inside the support window in which the compressed simple cubic lattice is
    /// stable (1.92 to 2.12 spacings); the density sums of cubic, body-centred and face-centred
    /// lattices agree within 0.6% there. (The lattice sum itself is 1.034, which the mass
    /// calibration of the particles absorbs.)
    const MIN_SUPPORT_RATIO: Real = 2.0;

    #[inline(always)]
    fn support_radius(&self) -> Real {
        self.h
    }

    #[inline(always)]
    fn value(&self, r: Real) -> Real {
        let q = r * self.inv_h;
        if q >= 1.0 {
            return 0.0;
        }
        let a = 1.0 - q;
        let a2 = a * a;
        self.sigma * a2 * a2 * (1.0 + 4.0 * q)
    }

    #[inline(always)]
    fn derivative(&self, r: Real) -> Real {
        let q = r * self.inv_h;
        if q >= 1.0 {
            return 0.0;
        }
        let a = 1.0 - q;
        -20.0 * self.sigma * self.inv_h * q * a * a * a
    }
}

/// Which kernel a scene uses; turned into a concrete kernel once per stage by
/// [`KernelChoice::visit`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum KernelChoice {
    /// [`CubicSpline`] (MODEL.md section 2).
    CubicSpline,
    /// [`WendlandC2`], the default.
    #[default]
    WendlandC2,
}

/// Code that is generic over the kernel, run by [`KernelChoice::visit`] with the concrete type.
pub trait KernelVisitor {
    /// What the visit returns.
    type Output;
    /// Runs with the concrete kernel.
    fn visit<K: Kernel>(self, kernel: K) -> Self::Output;
}

impl KernelChoice {
    /// Builds the chosen kernel with support radius `h` and hands it to `visitor`: one dynamic
    /// branch, then statically dispatched code. Fails, without calling `visitor`, when `h` is
    /// not a valid support radius.
    pub fn visit<V: KernelVisitor>(self, h: Real, visitor: V) -> Result<V::Output, KernelError> {
        Ok(match self {
            KernelChoice::CubicSpline => visitor.visit(CubicSpline::new(h)?),
            KernelChoice::WendlandC2 => visitor.visit(WendlandC2::new(h)?),
        })
    }

    /// Every kernel, for tests and benchmarks that run over all of them.
    pub const ALL: [KernelChoice; 2] = [KernelChoice::CubicSpline, KernelChoice::WendlandC2];

    /// [`Kernel::MIN_SUPPORT_RATIO`] of the chosen kernel.
    pub fn min_support_ratio(self) -> Real {
        match self {
            KernelChoice::CubicSpline => CubicSpline::MIN_SUPPORT_RATIO,
            KernelChoice::WendlandC2 => WendlandC2::MIN_SUPPORT_RATIO,
        }
    }

    /// The name used in scene files.
    pub fn name(self) -> &'static str {
        match self {
            KernelChoice::CubicSpline => "cubic-spline",
            KernelChoice::WendlandC2 => "wendland-c2",
        }
    }
}
