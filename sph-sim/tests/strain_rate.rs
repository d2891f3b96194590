//! The shear rate of `sph_solvers::strain_rate` on particle sets prepared by the pipeline:
//! exact for linear velocity fields in the bulk and at container walls (whose mirror images
//! carry the wall's velocity), and convergent for the quadratic Poiseuille profile, in the
//! bulk at second order and next to the walls at first order (the no-slip image is the odd
//! extension of the velocity, which is linear at the wall only).

#![allow(clippy::needless_range_loop)] // parallel arrays of one particle set

mod common;

use common::{prepared, set_velocity};

use sph_kernels::math::Matrix;
use sph_sim::scene::{Boundary, MovingFace, Scene};
use sph_sim::{Material, Real, Simulation, Vector};
use sph_solvers::WallFriction;
use sph_solvers::strain_rate::{compute_shear_rates, shear_rate_of, velocity_gradient};

fn shear_rates(sim: &mut Simulation) -> Vec<Real> {
    let n = sim.fluid().len();
    let mut out = vec![0.0; n];
    let parts = sim.world_mut().parts();
    compute_shear_rates(parts.fluid, &parts.ctx, WallFriction::NoSlip, &mut out);
    out
}

/// A channel of width `width` between container faces at `y = 0` and `y = width` (the upper
/// one moving at `lid`), periodic in x and z, `n` particles across, at an offset from the
/// origin and with box sizes that are not whole multiples of the spacing.
fn channel(n: usize, width: Real, lid: [Real; 3]) -> (Scene, Real) {
    let dx = width / n as Real;
    let origin = [0.13 * width, -0.41 * width, 0.07 * width];
    let max = [
        origin[0] + 6.3 * dx,
        origin[1] + width,
        origin[2] + 4.2 * dx,
    ];
    let scene = Scene::builder("shear-channel")
        .particle_radius(0.5 * dx)
        .gravity([0.0; 3])
        .periodic(origin, max, [true, false, true])
        .material(Material::newtonian("fluid", 1000.0, 1.0e-3))
        .fluid_box("fluid", origin, max)
        .boundary(Boundary::Container {
            min: origin,
            max,
            open: Vec::new(),
            moving: vec![MovingFace {
                face: "y_max".into(),
                velocity: lid,
            }],
        })
        .end_time(1.0)
        .build()
        .expect("valid scene");
    (scene, origin[1])
}

/// Pure shear `u = g0 (y - y0)` between a resting floor and a lid at `g0 width`: the mirror
/// images extend the field linearly, so every particle, the wall rows included, has the exact
/// shear rate.
#[test]
fn linear_shear_is_exact_at_the_walls_and_in_the_bulk() {
    let (width, g0) = (0.0137, 2.7);
    for n in [10, 17] {
        let (scene, y0) = channel(n, width, [g0 * width, 0.0, 0.0]);
        let mut sim = prepared(&scene);
        set_velocity(&mut sim, |x| Vector::new(g0 * (x.y - y0), 0.0, 0.0));
        let rates = shear_rates(&mut sim);
        let worst = rates
            .iter()
            .map(|&g| (g - g0).abs() / g0)
            .fold(0.0, Real::max);
        println!("{n} across: linear shear, largest relative error {worst:.2e}");
        assert!(worst <= 1e-10, "{n} across: relative error {worst}");
    }
}

/// Any linear field (shear, extension and rotation mixed) in a fully periodic block: the
/// corrected gradient reproduces the whole velocity gradient, so the shear rate is exact and
/// a rigid rotation has none.
#[test]
fn general_linear_fields_are_exact_in_the_bulk() {
    let l = 0.083;
    let scene = Scene::builder("periodic-block")
        .particle_radius(0.0021)
        .gravity([0.0; 3])
        .periodic([0.0; 3], [l, 0.9 * l, 1.1 * l], [true, true, true])
        .material(Material::newtonian("fluid", 1000.0, 1.0e-3))
        .fluid_box("fluid", [0.0; 3], [l, 0.9 * l, 1.1 * l])
        .end_time(1.0)
        .build()
        .expect("valid scene");
    let mut sim = prepared(&scene);
    let c = Vector::new(0.5 * l, 0.45 * l, 0.55 * l);
    let gradient = [
        Vector::new(0.4, -1.3, 0.2),
        Vector::new(0.9, 0.1, -0.7),
        Vector::new(-0.2, 0.6, -0.5),
    ];
    // v_a = sum_b G[a][b] (x - c)_b, G with columns d/dx_b: the exact strain rate.
    let g = shear_rate_of(&Matrix::from_cols(
        Vector::new(gradient[0].x, gradient[1].x, gradient[2].x),
        Vector::new(gradient[0].y, gradient[1].y, gradient[2].y),
        Vector::new(gradient[0].z, gradient[1].z, gradient[2].z),
    ));
    let f = sim.fluid();
    let lengths = Vector::new(l, 0.9 * l, 1.1 * l);
    let h = scene.support_radius();
    let inside: Vec<usize> = (0..f.len())
        .filter(|&i| {
            let d = f.position[i] - c;
            (0..3).all(|k| d[k].abs() < 0.5 * lengths[k] - h)
        })
        .collect();
    set_velocity(&mut sim, |x| {
        let d = x - c;
        Vector::new(gradient[0].dot(d), gradient[1].dot(d), gradient[2].dot(d))
    });
    let rates = shear_rates(&mut sim);
    let worst = inside
        .iter()
        .map(|&i| (rates[i] - g).abs() / g)
        .fold(0.0, Real::max);
    println!(
        "general linear field: largest relative error {worst:.2e} over {} particles",
        inside.len()
    );
    assert!(inside.len() > 100);
    assert!(worst <= 1e-10, "relative error {worst}");
    // A rigid rotation has no strain.
    let omega = Vector::new(0.3, -1.1, 0.8);
    set_velocity(&mut sim, |x| omega.cross(x - c));
    let rates = shear_rates(&mut sim);
    let worst = inside.iter().map(|&i| rates[i]).fold(0.0, Real::max);
    assert!(
        worst <= 1e-10 * omega.length(),
        "rotation: shear rate {worst}"
    );
}

/// The Poiseuille profile `u = 4 U y (L - y) / L^2`, `|du/dy| = 4 U |L - 2y| / L^2`: the error
/// in the rows farther than a support radius from the walls, and in the rows next to them, at
/// 20 and 40 particles across: exact in the bulk (the neighbourhood is symmetric), first order
/// next to the walls.
#[test]
fn quadratic_profile_converges_in_the_bulk_and_at_the_walls() {
    let (width, u) = (0.00731, 0.013);
    let mut errors = Vec::new();
    for n in [20, 40] {
        let (scene, y0) = channel(n, width, [0.0; 3]);
        let h = scene.support_radius();
        let mut sim = prepared(&scene);
        let profile = |y: Real| 4.0 * u * y * (width - y) / (width * width);
        set_velocity(&mut sim, |x| Vector::new(profile(x.y - y0), 0.0, 0.0));
        let rates = shear_rates(&mut sim);
        let wall_rate = 4.0 * u / width;
        let f = sim.fluid();
        let (mut bulk, mut wall): (Real, Real) = (0.0, 0.0);
        for i in 0..f.len() {
            let y = f.position[i].y - y0;
            let exact = 4.0 * u * (width - 2.0 * y).abs() / (width * width);
            let e = (rates[i] - exact).abs() / wall_rate;
            if y > h && y < width - h {
                bulk = bulk.max(e);
            } else {
                wall = wall.max(e);
            }
        }
        // The gradient itself (not only its magnitude) on one wall row particle.
        let i = (0..f.len())
            .min_by(|&a, &b| f.position[a].y.total_cmp(&f.position[b].y))
            .expect("particles");
        let parts = sim.world_mut().parts();
        let j = velocity_gradient(parts.fluid, &parts.ctx, WallFriction::NoSlip, i);
        println!(
            "{n} across: shear rate error / wall rate: bulk {bulk:.2e}, wall rows {wall:.2e}; \
             first row du/dy {:.4e} (exact {:.4e})",
            j.col(0).y,
            4.0 * u * (width - 2.0 * (parts.fluid.position[i].y - y0)) / (width * width)
        );
        errors.push((bulk, wall));
    }
    let (b20, w20) = errors[0];
    let (b40, w40) = errors[1];
    println!("observed order at the wall rows: {:.2}", (w20 / w40).log2());
    // Bulk: a symmetric neighbourhood cancels the quadratic term up to round-off; walls: first
    // order, within 2% of the wall rate at 20 across (1.25% measured).
    assert!(b20 <= 1e-10 && b40 <= 1e-10, "bulk error {b20}, {b40}");
    assert!(w20 <= 0.02, "wall-row error {w20} at 20 across");
    assert!(w40 <= 0.6 * w20, "wall-row error must fall: {w20} -> {w40}");
}
