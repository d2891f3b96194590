//! Rectangular wall patches.

use sph_kernels::math::{Real, Vector};

use crate::BoundaryParticles;
use crate::error::{
    BoundaryError, ROUNDING, check_count, check_layers, check_length, check_point, unit_direction,
};

/// A rectangle in space: the surface of a solid lying behind it (on the side opposite to
/// `normal`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanePatch {
    /// Centre of the rectangle.
    pub center: Vector,
    /// Outward normal of the solid (pointing to the fluid side); normalised by the sampler.
    pub normal: Vector,
    /// Direction of the first side; its component along `normal` is removed by the sampler.
    pub u_axis: Vector,
    /// Lengths of the sides along `u_axis` and along `normal x u_axis`.
    pub size: [Real; 2],
}

/// Particles of a wall patch: `layers` layers behind the surface, layer `k` at depth
/// `(k + 0.5) spacing`, each a rectangular lattice that covers exactly the patch's rectangle.
///
/// A side of length `size` gets `n = ceil(size / spacing)` lattice lines (at least one) at the
/// in-plane spacing `size / n`, at `-size/2 + (i + 0.5) size / n` from the centre: the cells of
/// width `size / n` around the lines tile the side, so no point of the rectangle is more than
/// half a spacing (along each side) from a line, and no cell overhangs the rectangle's edge.
/// The in-plane spacing is at most `spacing`, and at least `spacing / 2` on a side longer than
/// one spacing; a side that is a multiple of the spacing (up to round-off) is sampled at
/// `spacing` exactly, like a fluid lattice of the same spacing. Otherwise the particle cell is
/// `(size_u / n_u) (size_v / n_v) spacing`, smaller than `spacing^3`. All normals equal the
/// patch normal. Ordered by layer, then `u`, then `v`.
pub fn plane_patch(
    patch: &PlanePatch,
    spacing: Real,
    layers: usize,
) -> Result<BoundaryParticles, BoundaryError> {
    check_length("spacing", spacing)?;
    check_layers(layers)?;
    check_point("plane centre", patch.center)?;
    check_length("plane size along u", patch.size[0])?;
    check_length("plane size along v", patch.size[1])?;
    let n = unit_direction("plane normal", patch.normal)?;
    let u_raw = unit_direction("plane u axis", patch.u_axis)?;
    let u_tangent = u_raw - n * n.dot(u_raw);
    if u_tangent.length() < 1.0e-3 {
        return Err(BoundaryError::ParallelDirections {
            what: "plane u axis is parallel to the plane normal",
        });
    }
    let u = u_tangent.normalize();
    let v = n.cross(u);
    let [(nu, du), (nv, dv)] = patch.size.map(|size| side_lattice(size, spacing));
    check_count("plane patch", layers as Real * nu * nv)?;
    let (nu, nv) = (nu as usize, nv as usize);
    let mut out = BoundaryParticles::with_capacity(layers * nu * nv);
    for k in 0..layers {
        let depth = (k as Real + 0.5) * spacing;
        for i in 0..nu {
            let a = (i as Real - 0.5 * (nu - 1) as Real) * du;
            for j in 0..nv {
                let b = (j as Real - 0.5 * (nv - 1) as Real) * dv;
                out.push(patch.center + u * a + v * b - n * depth, n);
            }
        }
    }
    Ok(out)
}

/// The number of lattice lines on a side of length `size` (a float, so that absurd sizes can be
/// refused before allocating) and their spacing: `n = ceil(size / spacing)` lines (at least
/// one) at `size / n`, or at `spacing` itself when `size` is a multiple of it up to round-off
/// (so that such sides reproduce the fluid lattice bit for bit).
fn side_lattice(size: Real, spacing: Real) -> (Real, Real) {
    let cells = size / spacing;
    // The tolerance keeps multiples of the spacing exact despite round-off.
    let n = (cells - ROUNDING).ceil().max(1.0);
    if (cells - n).abs() <= ROUNDING {
        (n, spacing)
    } else {
        (n, size / n)
    }
}
