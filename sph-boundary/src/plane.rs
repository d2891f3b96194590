//! Rectangular wall patches.

use sph_kernels::math::{Real, Vector};

use crate::BoundaryParticles;
use crate::error::{
    BoundaryError, check_count, check_layers, check_length, check_point, unit_direction,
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
/// `(k + 0.5) spacing`, each a square lattice of spacing `spacing` centred on the patch centre.
///
/// Each side gets `max(1, round(size / spacing))` lattice lines, so a side that is a multiple of
/// the spacing is sampled at `-size/2 + (i + 0.5) spacing` exactly like a fluid lattice of the
/// same spacing; otherwise the lattice overhangs or falls short of the rectangle's edge by at
/// most a quarter spacing. All normals equal the patch normal. Ordered by layer, then `u`, then
/// `v`.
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
    let lines = |size: Real| (size / spacing).round().max(1.0);
    check_count(
        "plane patch",
        layers as Real * lines(patch.size[0]) * lines(patch.size[1]),
    )?;
    let count = |size: Real| ((size / spacing).round() as usize).max(1);
    let (nu, nv) = (count(patch.size[0]), count(patch.size[1]));
    let mut out = BoundaryParticles::with_capacity(layers * nu * nv);
    for k in 0..layers {
        let depth = (k as Real + 0.5) * spacing;
        for i in 0..nu {
            let a = (i as Real - 0.5 * (nu - 1) as Real) * spacing;
            for j in 0..nv {
                let b = (j as Real - 0.5 * (nv - 1) as Real) * spacing;
                out.push(patch.center + u * a + v * b - n * depth, n);
            }
        }
    }
    Ok(out)
}
