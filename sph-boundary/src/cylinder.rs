//! Cylindrical obstacles with closed caps.

use sph_kernels::math::{Real, Vector, consts::TAU};

use crate::BoundaryParticles;
use crate::error::{
    BoundaryError, check_count, check_layers, check_length, check_point, unit_direction,
};

/// A solid circular cylinder with flat caps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cylinder {
    /// Centre of the bottom cap.
    pub base: Vector,
    /// Direction from the bottom cap to the top cap; normalised by the sampler.
    pub axis: Vector,
    /// Radius.
    pub radius: Real,
    /// Distance between the caps.
    pub height: Real,
}

/// Points of a ring of `count` points at radius `rho` around `centre` in the plane spanned by
/// `e1`, `e2`, rotated by `phase` (in units of the angular step).
fn ring(
    centre: Vector,
    e1: Vector,
    e2: Vector,
    rho: Real,
    count: usize,
    phase: Real,
) -> impl Iterator<Item = (Vector, Vector)> {
    let step = TAU / count as Real;
    (0..count).map(move |i| {
        let angle = (i as Real + phase) * step;
        let radial = e1 * angle.cos() + e2 * angle.sin();
        (centre + radial * rho, radial)
    })
}

/// Number of points on a circle of radius `rho` at spacing about `spacing` (at least 3).
fn ring_count(rho: Real, spacing: Real) -> usize {
    ((TAU * rho / spacing).round() as usize).max(3)
}

/// Particles of a closed solid cylinder: `layers` nested cylinder surfaces inside it, layer `k`
/// at depth `(k + 0.5) spacing` from the mantle and from both caps (the convention of all
/// samplers here, see [`crate::sphere`]).
///
/// Each layer is a stack of rings on its mantle (ring distance and point distance on a ring
/// about `spacing`, alternate rings staggered by half a step) and concentric rings on each cap
/// down to a centre point. Normals: radial outward on the mantle, `-axis` and `+axis` on the
/// caps, the normalised sum of the two on the rims. Inner layers with a radius below half a
/// spacing or a height below half a spacing are left out; the outer one must exist, so the
/// radius must be at least `spacing` and the height at least `1.5 spacing`.
pub fn cylinder(
    cylinder: &Cylinder,
    spacing: Real,
    layers: usize,
) -> Result<BoundaryParticles, BoundaryError> {
    check_length("spacing", spacing)?;
    check_length("cylinder radius", cylinder.radius)?;
    check_length("cylinder height", cylinder.height)?;
    check_layers(layers)?;
    check_point("cylinder base", cylinder.base)?;
    let axis = unit_direction("cylinder axis", cylinder.axis)?;
    if cylinder.radius < spacing {
        return Err(BoundaryError::TooSmall {
            what: "cylinder radius",
            value: cylinder.radius,
            spacing,
            reason: "it must be at least the spacing",
        });
    }
    if cylinder.height < 1.5 * spacing {
        return Err(BoundaryError::TooSmall {
            what: "cylinder height",
            value: cylinder.height,
            spacing,
            reason: "it must be at least 1.5 spacings",
        });
    }
    let (r, h) = (cylinder.radius / spacing, cylinder.height / spacing);
    check_count(
        "cylinder",
        layers.min(1 + r as usize) as Real * 2.0 * TAU * (r * h + r * r + r + h),
    )?;
    let (e1, e2) = axis.any_orthonormal_pair();
    let mut out = BoundaryParticles::new();
    for k in 0..layers {
        let depth = (k as Real + 0.5) * spacing;
        let r = cylinder.radius - depth;
        let length = cylinder.height - 2.0 * depth;
        if r < 0.5 * spacing || length < 0.5 * spacing {
            break;
        }
        let bottom = cylinder.base + axis * depth;
        // Mantle, rims included.
        let rings = ((length / spacing).round() as usize).max(1);
        let n_theta = ring_count(r, spacing);
        for j in 0..=rings {
            let centre = bottom + axis * (length * j as Real / rings as Real);
            let rim = if j == 0 {
                -axis
            } else if j == rings {
                axis
            } else {
                Vector::ZERO
            };
            let phase = if j % 2 == 0 { 0.0 } else { 0.5 };
            for (p, radial) in ring(centre, e1, e2, r, n_theta, phase) {
                out.push(p, (radial + rim).normalize());
            }
        }
        // Caps, rims excluded.
        let cap_rings = ((r / spacing).round() as usize).max(1);
        let dr = r / cap_rings as Real;
        for (centre, normal) in [(bottom, -axis), (bottom + axis * length, axis)] {
            for m in 1..cap_rings {
                let rho = r - m as Real * dr;
                let phase = if m % 2 == 0 { 0.0 } else { 0.5 };
                for (p, _) in ring(centre, e1, e2, rho, ring_count(rho, spacing), phase) {
                    out.push(p, normal);
                }
            }
            out.push(centre, normal);
        }
    }
    Ok(out)
}
