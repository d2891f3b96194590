//! What the viscosity methods share: how walls take part ([`WallFriction`], the velocity a
//! mirror image of a fluid particle carries) and how a pair's viscosity is formed from its two
//! particles' ([`PairMean`]).

use sph_boundary::Ghosts;
use sph_kernels::math::{Real, Vector};

/// How fluid particles rub against walls.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WallFriction {
    /// No-slip: the velocity field is extended across container faces by the no-slip image
    /// `2 v_wall - v` of each mirrored particle, which puts the wall velocity exactly at the
    /// face; boundary particles of obstacles take part at their wall velocity.
    NoSlip,
    /// Free slip: container faces see the mirror image of the velocity (tangential components
    /// kept), which exerts no shear stress; no viscous coupling to obstacles.
    Slip,
}

impl WallFriction {
    /// The velocity the mirror image `ghost` of a fluid particle moving at `v` carries into a
    /// viscous term: the no-slip image `2 v_wall - v` or the mirror image of `v`.
    #[inline(always)]
    pub fn image_velocity(self, ghosts: &Ghosts, ghost: usize, v: Vector) -> Vector {
        match self {
            WallFriction::NoSlip => ghosts.no_slip_image(ghost, v),
            WallFriction::Slip => ghosts.mirror(ghost, v),
        }
    }
}

/// How the pair viscosity `nu_ij` is formed from `nu_i` and `nu_j`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PairMean {
    /// `(nu_i + nu_j) / 2`.
    Arithmetic,
    /// `2 nu_i nu_j / (nu_i + nu_j)`.
    Harmonic,
}

impl PairMean {
    /// The pair viscosity of viscosities `a` and `b`.
    #[inline(always)]
    pub(crate) fn of(self, a: Real, b: Real) -> Real {
        match self {
            PairMean::Arithmetic => 0.5 * (a + b),
            // Equal viscosities (a Newtonian fluid) give exactly that viscosity.
            PairMean::Harmonic if a == b => a,
            PairMean::Harmonic => {
                let s = a + b;
                if s > 0.0 { 2.0 * a * b / s } else { 0.0 }
            }
        }
    }
}

/// The largest diagonal of an explicit viscous operator over the particles of its last call,
/// and the time step it bounds (MODEL.md section 3.6).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct DiagonalBound {
    /// Largest diagonal (1/s).
    pub(crate) largest: Real,
    /// Largest diagonal per unit viscosity (1/m^2), kept for a viscosity ceiling.
    pub(crate) largest_geometric: Real,
}

impl DiagonalBound {
    /// The largest of the per-chunk maxima `(diagonal, diagonal per unit viscosity)`.
    pub(crate) fn of(chunks: impl IntoIterator<Item = (Real, Real)>) -> Self {
        let (largest, largest_geometric) = chunks
            .into_iter()
            .fold((0.0, 0.0), |(a, b): (Real, Real), (c, d)| {
                (a.max(c), b.max(d))
            });
        Self {
            largest,
            largest_geometric,
        }
    }

    /// `cfl * 2 / (ratio * D)`: `D` the largest diagonal or, with a viscosity `ceiling`, the
    /// ceiling times the largest diagonal per unit viscosity (every pair viscosity is at most
    /// the ceiling, so the diagonal is at most that). `None` without a diagonal.
    pub(crate) fn time_step(&self, ceiling: Option<Real>, cfl: Real, ratio: Real) -> Option<Real> {
        let diagonal = match ceiling {
            Some(ceiling) => ceiling * self.largest_geometric,
            None => self.largest,
        };
        (diagonal > 0.0).then(|| cfl * 2.0 / (ratio * diagonal))
    }
}
