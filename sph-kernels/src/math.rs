//! Precision of the whole project, fixed in one place.
//!
//! Every crate of the workspace uses [`Real`] for scalars and [`Vector`] for 3D vectors; no
//! function is generic over the float type. The default is double precision; the `f32`
//! feature switches the whole workspace to single precision (used only to measure the
//! trade-off, see `ARCHITECTURE.md`).

#[cfg(not(feature = "f32"))]
mod precision {
    /// Scalar type of the simulation.
    pub type Real = f64;
    /// 3D vector of [`Real`].
    pub type Vector = glam::DVec3;
    /// 3x3 matrix of [`Real`].
    pub type Matrix = glam::DMat3;
    /// Mathematical constants at [`Real`] precision.
    pub use std::f64::consts;
}

#[cfg(feature = "f32")]
mod precision {
    /// Scalar type of the simulation.
    pub type Real = f32;
    /// 3D vector of [`Real`].
    pub type Vector = glam::Vec3;
    /// 3x3 matrix of [`Real`].
    pub type Matrix = glam::Mat3;
    /// Mathematical constants at [`Real`] precision.
    pub use std::f32::consts;
}

pub use precision::{Matrix, Real, Vector, consts};

/// Builds a [`Vector`] from components.
#[inline(always)]
pub const fn vector(x: Real, y: Real, z: Real) -> Vector {
    Vector::new(x, y, z)
}

/// Axis-aligned box, used for domains, fluid blocks and containers.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Aabb {
    /// Lower corner.
    pub min: Vector,
    /// Upper corner.
    pub max: Vector,
}

impl Aabb {
    /// A box from its two corners (not reordered).
    pub const fn new(min: Vector, max: Vector) -> Self {
        Self { min, max }
    }

    /// Edge lengths.
    pub fn size(&self) -> Vector {
        self.max - self.min
    }

    /// Whether `p` lies inside or on the faces.
    pub fn contains(&self, p: Vector) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }

    /// Whether both corners are finite and `min < max` on every axis.
    pub fn is_valid(&self) -> bool {
        self.min.is_finite() && self.max.is_finite() && self.min.cmplt(self.max).all()
    }

    /// Whether the two boxes overlap with positive volume.
    pub fn overlaps(&self, other: &Aabb) -> bool {
        self.min.cmplt(other.max).all() && other.min.cmplt(self.max).all()
    }

    /// The box grown by `margin` on every side.
    pub fn expanded(&self, margin: Real) -> Aabb {
        Aabb::new(
            self.min - Vector::splat(margin),
            self.max + Vector::splat(margin),
        )
    }

    /// Smallest box holding every point; `None` for an empty slice.
    pub fn from_points(points: &[Vector]) -> Option<Aabb> {
        let first = *points.first()?;
        let (min, max) = points
            .iter()
            .fold((first, first), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
        Some(Aabb::new(min, max))
    }
}
