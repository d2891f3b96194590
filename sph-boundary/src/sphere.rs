//! Spherical obstacles.

use sph_kernels::math::{Real, Vector, consts::PI};

use crate::BoundaryParticles;
use crate::error::{BoundaryError, check_count, check_layers, check_length, check_point};

/// Points of a Fibonacci lattice on the unit sphere: `count` nearly uniform directions.
pub(crate) fn fibonacci_directions(count: usize) -> impl Iterator<Item = Vector> {
    let golden_angle = PI * (3.0 - (5.0 as Real).sqrt());
    let n = count as Real;
    (0..count).map(move |i| {
        let z = 1.0 - (2.0 * i as Real + 1.0) / n;
        let rho = (1.0 - z * z).max(0.0).sqrt();
        let phi = golden_angle * i as Real;
        Vector::new(rho * phi.cos(), rho * phi.sin(), z)
    })
}

/// Particles of a solid sphere: `layers` concentric shells inside its surface, shell `k` at
/// depth `(k + 0.5) spacing` (radius `r_k = radius - (k + 0.5) spacing`), each a Fibonacci
/// lattice of `round(4 pi r_k^2 / spacing^2)` points, so that neighbouring points are about
/// `spacing` apart. Shells that would have no point (radius too small) are left out. Normals
/// point radially outward.
///
/// The half-spacing depth is the convention of all samplers here: a fluid particle whose centre
/// is half a spacing outside the surface is one spacing away from the first layer, as on the
/// fluid lattice.
pub fn sphere(
    center: Vector,
    radius: Real,
    spacing: Real,
    layers: usize,
) -> Result<BoundaryParticles, BoundaryError> {
    check_length("spacing", spacing)?;
    check_length("sphere radius", radius)?;
    check_layers(layers)?;
    check_point("sphere centre", center)?;
    if radius <= 0.5 * spacing {
        return Err(BoundaryError::TooSmall {
            what: "sphere radius",
            value: radius,
            spacing,
            reason: "it must exceed half the spacing",
        });
    }
    check_count(
        "sphere",
        layers.min(1 + (radius / spacing) as usize) as Real * 4.0 * PI * (radius / spacing).powi(2),
    )?;
    let mut out = BoundaryParticles::new();
    for k in 0..layers {
        let r = radius - (k as Real + 0.5) * spacing;
        if r <= 0.0 {
            break;
        }
        let count = (4.0 * PI * r * r / (spacing * spacing)).round() as usize;
        if count == 0 {
            break;
        }
        for d in fibonacci_directions(count) {
            out.push(center + d * r, d);
        }
    }
    if out.is_empty() {
        return Err(BoundaryError::Empty { what: "sphere" });
    }
    Ok(out)
}
