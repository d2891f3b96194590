//! Density of lattice fluid resting on a multi-layer box floor (VALIDATION.md section 1): the
//! fluid lattice at spacing `2r` above a floor of 1, 2 or 3 layers, periodic sideways, `h = 4r`,
//! `m = rho0 (2r)^3`, `rho_i = sum_j m_j W_ij + sum_b rho0 V_b W_ib`.
//!
//! Run with `--nocapture` to see the table of measured densities.

mod common;

use common::tol;
use sph_boundary::{BoundaryParticles, Walls, box_container, compute_volumes};
use sph_kernels::math::{Aabb, Real, Vector, vector};
use sph_kernels::{CubicSpline, Kernel, WendlandC2};
use sph_neighbors::Periodicity;
use sph_neighbors::oracle::{brute_force_cross, brute_force_self};

const RHO0: Real = 1000.0;
const R: Real = 0.01;
const SPACING: Real = 2.0 * R;
const H: Real = 4.0 * R;
/// Periodic cells per side; fluid layers.
const NXY: usize = 6;
const NZ: usize = 6;

enum Volumes {
    Akinci,
    Lattice,
}

struct Measured {
    /// Mean `rho / rho0` of each fluid layer from the floor up.
    layers: Vec<Real>,
    /// Mean `V / spacing^3` of the first wall layer (the one touching the fluid).
    first_wall_volume: Real,
}

fn measure<K: Kernel>(kernel: K, wall_layers: usize, volumes: Volumes) -> Measured {
    measure_with(kernel, wall_layers, volumes, SPACING, 0.0)
}

/// `measure` with the wall sampled at `wall_spacing` and moved down by `offset`.
fn measure_with<K: Kernel>(
    kernel: K,
    wall_layers: usize,
    volumes: Volumes,
    wall_spacing: Real,
    offset: Real,
) -> Measured {
    let side = NXY as Real * SPACING;
    let inner = Aabb::new(Vector::ZERO, vector(side, side, NZ as Real * SPACING));
    let periodicity = Periodicity::new(Vector::ZERO, vector(side, side, 1.0), [true, true, false])
        .expect("valid period");
    let mut walls = Walls::NONE;
    walls.min[2] = true;
    let mut boundary: BoundaryParticles =
        box_container(inner, wall_spacing, wall_layers, walls).expect("floor");
    boundary.translate(vector(0.0, 0.0, -offset));
    match volumes {
        Volumes::Akinci => {
            let bb = brute_force_self(&boundary.position, H, &periodicity);
            compute_volumes(&mut boundary, &kernel, &bb, &periodicity);
        }
        Volumes::Lattice => boundary.set_uniform_volume(SPACING * SPACING * SPACING),
    }
    let mut fluid = Vec::new();
    for i in 0..NXY {
        for j in 0..NXY {
            for k in 0..NZ {
                fluid.push(
                    inner.min + vector(i as Real + 0.5, j as Real + 0.5, k as Real + 0.5) * SPACING,
                );
            }
        }
    }
    let mass = RHO0 * SPACING * SPACING * SPACING;
    let ff = brute_force_self(&fluid, H, &periodicity);
    let fb = brute_force_cross(&fluid, &boundary.position, H, &periodicity);
    let mut sums = [0.0; NZ];
    let mut counts = [0usize; NZ];
    for (i, &x) in fluid.iter().enumerate() {
        let mut rho = mass * kernel.self_value();
        for &j in ff.neighbors(i) {
            rho += mass * kernel.value(periodicity.separation(x, fluid[j as usize]).length());
        }
        for &b in fb.neighbors(i) {
            let b = b as usize;
            rho += RHO0
                * boundary.volume[b]
                * kernel.value(periodicity.separation(x, boundary.position[b]).length());
        }
        let layer = ((x.z - inner.min.z) / SPACING).floor() as usize;
        sums[layer] += rho / RHO0;
        counts[layer] += 1;
    }
    let first: Vec<Real> = boundary
        .position
        .iter()
        .zip(&boundary.volume)
        .filter(|(p, _)| (p.z - (inner.min.z - 0.5 * wall_spacing - offset)).abs() < tol(1.0e-6))
        .map(|(_, &v)| v / (wall_spacing * wall_spacing * wall_spacing))
        .collect();
    Measured {
        layers: sums
            .iter()
            .zip(&counts)
            .map(|(s, &c)| s / c as Real)
            .collect(),
        first_wall_volume: first.iter().sum::<Real>() / first.len() as Real,
    }
}

fn table<K: Kernel>(name: &str, kernel: K) -> Vec<(usize, Measured)> {
    let rows: Vec<(usize, Measured)> = (1..=3)
        .map(|l| (l, measure(kernel, l, Volumes::Akinci)))
        .collect();
    for (l, m) in &rows {
        println!(
            "{name}: Akinci volumes, {l} layer(s): first wall layer V/dx^3 = {:.4}, fluid layers \
             rho/rho0 = {:.4} {:.4} {:.4} (bulk)",
            m.first_wall_volume, m.layers[0], m.layers[1], m.layers[2]
        );
    }
    let lattice = measure(kernel, 2, Volumes::Lattice);
    println!(
        "{name}: lattice volumes dx^3, 2 layers: fluid layers rho/rho0 = {:.4} {:.4} {:.4}",
        lattice.layers[0], lattice.layers[1], lattice.layers[2]
    );
    rows
}

/// With the exact lattice-cell volume the wall completes the kernel support exactly as fluid
/// would: the first fluid layer has the bulk density, for every kernel and layer count.
#[test]
fn lattice_volumes_reproduce_the_bulk_density() {
    for layers in 1..=3 {
        let c = measure(
            CubicSpline::new(H).expect("valid support radius"),
            layers,
            Volumes::Lattice,
        );
        let w = measure(
            WendlandC2::new(H).expect("valid support radius"),
            layers,
            Volumes::Lattice,
        );
        for m in [&c, &w] {
            let bulk = m.layers[2];
            // Even one layer suffices: at h = 2 dx the second wall layer is out of reach.
            assert!(
                (m.layers[0] / bulk - 1.0).abs() < tol(1.0e-9),
                "layers {layers}: {:?}",
                m.layers
            );
        }
        // Cubic spline: within 2 % of rho0 (in fact 3e-5).
        assert!((c.layers[0] - 1.0).abs() < 0.02, "{:?}", c.layers);
        assert!((c.layers[2] - 1.0).abs() < tol(1.0e-3), "{:?}", c.layers);
    }
}

/// The measured behaviour of Akinci volumes (see the crate documentation): the first wall layer
/// gets a larger volume than its lattice cell, so the first fluid layer is too dense; a second
/// layer halves the excess, a third changes nothing at h = 2 dx.
#[test]
fn akinci_volumes_overestimate_the_density_at_the_wall() {
    let cubic = table(
        "cubic spline",
        CubicSpline::new(H).expect("valid support radius"),
    );
    let wendland = table(
        "Wendland C2",
        WendlandC2::new(H).expect("valid support radius"),
    );
    for rows in [&cubic, &wendland] {
        for (_, m) in rows.iter() {
            assert!(m.layers[0] > m.layers[2], "{:?}", m.layers);
            // Layers beyond the first do not see the wall at all.
            assert!(
                (m.layers[1] - m.layers[2]).abs() < tol(1.0e-9),
                "{:?}",
                m.layers
            );
        }
        let (r1, r2, r3) = (&rows[0].1, &rows[1].1, &rows[2].1);
        assert!(r1.layers[0] > r2.layers[0]);
        assert!((r2.layers[0] - r3.layers[0]).abs() < tol(1.0e-9));
        assert!((r2.first_wall_volume - r3.first_wall_volume).abs() < tol(1.0e-9));
    }
    // Cubic spline, the values documented in lib.rs.
    let c: Vec<Real> = cubic.iter().map(|(_, m)| m.layers[0]).collect();
    assert!((c[0] - 1.0640).abs() < 5.0e-4, "{c:?}");
    assert!((c[1] - 1.0264).abs() < 5.0e-4, "{c:?}");
    assert!((cubic[0].1.first_wall_volume - 1.427).abs() < tol(1.0e-3));
    assert!((cubic[1].1.first_wall_volume - 1.176).abs() < tol(1.0e-3));
    // Wendland C2: bulk lattice density 3.4 % above rho0 at h = 2 dx, wall excess on top.
    let w: Vec<Real> = wendland.iter().map(|(_, m)| m.layers[0]).collect();
    assert!((wendland[0].1.layers[2] - 1.0338).abs() < 5.0e-4);
    assert!((w[0] - 1.0703).abs() < 5.0e-4, "{w:?}");
    assert!(((w[1] - 1.0) - 0.0471).abs() < 5.0e-4, "{w:?}"); // 1.0471
}

/// How the first-layer density with Akinci volumes reacts to other samplings (printed for the
/// report; no choice is a principled fix): moving the wall away from the fluid by a fraction of
/// a spacing, or sampling it twice as finely.
#[test]
fn akinci_density_sensitivity_to_the_sampling() {
    for (name, kernel) in [("cubic spline", 0), ("Wendland C2", 1)] {
        let run = |layers, spacing, offset| {
            if kernel == 0 {
                measure_with(
                    CubicSpline::new(H).expect("valid support radius"),
                    layers,
                    Volumes::Akinci,
                    spacing,
                    offset,
                )
            } else {
                measure_with(
                    WendlandC2::new(H).expect("valid support radius"),
                    layers,
                    Volumes::Akinci,
                    spacing,
                    offset,
                )
            }
        };
        let mut previous = Real::INFINITY;
        for offset in [0.0, 0.05, 0.1, 0.25] {
            let m = run(2, SPACING, offset * SPACING);
            println!(
                "{name}: 2 layers moved {offset} dx away: first fluid layer rho/rho0 = {:.4}",
                m.layers[0]
            );
            assert!(m.layers[0] < previous);
            previous = m.layers[0];
        }
        // Twice as fine: with the solid surface where the fluid's ends (offset 0), and with
        // the first layer in the plane of the coarse one, one dx below the fluid (a gap of
        // dx/4 between the solid and the fluid region).
        for (layers, offset) in [(2, 0.0), (4, 0.0), (2, 0.25), (4, 0.25)] {
            let m = run(layers, 0.5 * SPACING, offset * SPACING);
            println!(
                "{name}: {layers} layers at dx/2, moved {offset} dx away: first wall layer \
                 V/(dx/2)^3 = {:.4}, first fluid layer rho/rho0 = {:.4}",
                m.first_wall_volume, m.layers[0]
            );
            assert!(m.layers[0].is_finite());
        }
    }
}
