//! The solvers of `sph-solvers` on particle sets prepared by the pipeline: the explicit
//! Laplacian viscosity against the analytic Laplacian and the conservation laws, Monaghan's
//! artificial viscosity against its definition, and the DFSPH divergence-free solver as a
//! projection.

#![allow(clippy::needless_range_loop)] // parallel arrays of one particle set

mod common;

use common::{prepared, set_velocity};

use sph_sim::scene::{PressureConfig, Scene};
use sph_sim::{Material, Real, Simulation, Vector};
use sph_solvers::{
    ArtificialViscosity, ExplicitViscosity, NonPressureForce, StressViscosity, WallFriction,
};

const L: Real = 0.2;
const R: Real = 0.005;

/// A fully periodic cube of side `L` filled on the lattice, without gravity or boundaries.
fn periodic_cube() -> Scene {
    Scene::builder("periodic-cube")
        .particle_radius(R)
        .gravity([0.0, 0.0, 0.0])
        .periodic([0.0, 0.0, 0.0], [L, L, L], [true, true, true])
        .material(Material {
            viscosity: 0.0,
            ..Material::water()
        })
        .fluid_box("water", [0.0, 0.0, 0.0], [L, L, L])
        .end_time(1.0)
        .build()
        .expect("valid scene")
}

/// The viscous operators the tests compare.
#[derive(Clone, Copy)]
enum Operator {
    /// The scene's: Morris's Laplacian normalised on the lattice.
    Normalised,
    /// Morris's Laplacian as published.
    Morris,
    /// The divergence of the stress from corrected velocity gradients.
    Stress,
}

/// Calls `solver.add_acceleration` with accelerations zeroed first, returns them.
fn viscous_acceleration(sim: &mut Simulation, solver: &mut dyn NonPressureForce) -> Vec<Vector> {
    let parts = sim.world_mut().parts();
    parts
        .fluid
        .acceleration
        .iter_mut()
        .for_each(|a| *a = Vector::ZERO);
    solver
        .add_acceleration(parts.fluid, &parts.ctx)
        .expect("viscosity");
    parts.fluid.acceleration.clone()
}

/// Deterministic pseudo-random numbers in [-1, 1).
fn noise(seed: u64) -> impl FnMut() -> Real {
    let mut state = seed;
    move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 11) as Real / (1u64 << 53) as Real) * 2.0 - 1.0
    }
}

/// The explicit solver on the shear flow `u_x = y^2` (`lap u = (2, 0, 0)`, divergence-free)
/// in a free block of fluid sampled at spacing `2 r`, support `ratio * 2r`, the block's edges
/// `stretch` spacings longer than whole multiples (the sampler then stretches the spacing per
/// axis to fill it): the largest relative error of `a / nu` over the particles farther than
/// twice the support from the block's faces (whose neighbours all have full neighbourhoods,
/// hence the rest density; three times for the stress divergence). `operator` selects the operator the scene builds (normalised on
/// the block's lattice), Morris's original one or the stress divergence.
fn quadratic_shear_error(ratio: Real, r: Real, stretch: [Real; 3], operator: Operator) -> Real {
    let dx = 2.0 * r;
    let cells = (8.0 * ratio).ceil() + 6.0;
    let block = stretch.map(|s| (cells + s) * dx);
    let nu = 1.0e-3;
    let mut scene = Scene::builder("free-block")
        .particle_radius(r)
        .gravity([0.0, 0.0, 0.0])
        .material(Material {
            viscosity: nu,
            ..Material::water()
        })
        .fluid_box("water", [0.0, 0.0, 0.0], block)
        .end_time(1.0)
        .build()
        .expect("valid scene");
    scene.support_ratio = ratio;
    let h = scene.support_radius();
    let mut sim = prepared(&scene);
    set_velocity(&mut sim, |x| Vector::new(x.y * x.y, 0.0, 0.0));
    let mut solvers = std::mem::take(&mut sim.world_mut().forces);
    let a = match operator {
        Operator::Normalised => viscous_acceleration(&mut sim, solvers[0].as_mut()),
        Operator::Morris => {
            viscous_acceleration(&mut sim, &mut ExplicitViscosity::new(WallFriction::NoSlip))
        }
        Operator::Stress => {
            viscous_acceleration(&mut sim, &mut StressViscosity::new(WallFriction::NoSlip))
        }
    };
    sim.world_mut().forces = std::mem::take(&mut solvers);
    let f = sim.fluid();
    let exact = Vector::new(2.0 * nu, 0.0, 0.0);
    // The stress divergence reads the gradients of the neighbours, which read the volumes of
    // theirs: three supports from a face, every volume is the rest volume.
    let margin = match operator {
        Operator::Stress => 3.0 * h,
        Operator::Normalised | Operator::Morris => 2.0 * h,
    };
    let mut worst: Real = 0.0;
    let mut checked = 0;
    for i in 0..f.len() {
        let p = f.position[i];
        if (0..3).all(|k| p[k] > margin && p[k] < block[k] - margin) {
            worst = worst.max((a[i] - exact).length() / exact.length());
            checked += 1;
        }
    }
    assert!(checked > 100, "interior particles: {checked}");
    worst
}

/// The normalised Morris operator of MODEL.md section 3.4 is exact for quadratic fields on the
/// particle lattice, whatever the support and the scale, and on blocks whose spacing the
/// sampler stretched per axis: here `u_x = y^2` at supports of 2, 2.3 and 3 spacings, particle
/// radii from 0.37 mm to 0.37 m, and edges 0.3 to 0.45 spacings longer than whole multiples.
/// Morris's original operator (no normalisation) is printed beside it: 5.7% off at the default
/// support of two spacings.
#[test]
fn explicit_viscosity_is_exact_on_a_quadratic_shear_flow() {
    for (ratio, r, stretch) in [
        (2.0, 0.005, [0.0; 3]),
        (2.0, 3.7e-4, [0.0; 3]),
        (2.0, 0.37, [0.0; 3]),
        (2.3, 0.0061, [0.0; 3]),
        (3.0, 0.005, [0.0; 3]),
        (2.0, 0.005, [0.3, 0.45, 0.0]),
        (2.0, 0.0013, [0.0, 0.4, 0.35]),
    ] {
        let error = quadratic_shear_error(ratio, r, stretch, Operator::Normalised);
        let original = quadratic_shear_error(ratio, r, stretch, Operator::Morris);
        println!(
            "support {ratio} dx, r = {r} m, stretch {stretch:?}: Laplacian of u_x = y^2, \
             largest relative error {error:.2e} (Morris without normalisation: {original:.4})"
        );
        assert!(
            error <= 1e-9,
            "support {ratio}, r = {r}, stretch {stretch:?}: relative error {error}"
        );
    }
}

/// The stress divergence needs no normalisation: it is exact for quadratic velocity fields on
/// the lattice (the corrected gradient is exact there for linear and, by symmetry, quadratic
/// fields, and the divergence of the linear stress is exact), on the same supports, scales and
/// stretched blocks as the Laplacian above.
#[test]
fn stress_viscosity_is_exact_on_a_quadratic_shear_flow() {
    for (ratio, r, stretch) in [
        (2.0, 0.005, [0.0; 3]),
        (2.0, 0.37, [0.0; 3]),
        (2.3, 0.0061, [0.0; 3]),
        (3.0, 0.005, [0.0; 3]),
        (2.0, 0.0013, [0.0, 0.4, 0.35]),
    ] {
        let error = quadratic_shear_error(ratio, r, stretch, Operator::Stress);
        println!(
            "support {ratio} dx, r = {r} m, stretch {stretch:?}: stress divergence of u_x = y^2, \
             largest relative error {error:.2e}"
        );
        assert!(
            error <= 1e-9,
            "support {ratio}, r = {r}, stretch {stretch:?}: relative error {error}"
        );
    }
}

/// The periodic cube at support `ratio` spacings, its particles moved by up to `jitter`
/// spacings (wrapped into the cell), with viscosity `1e-3 m^2/s`: the largest eigenvalue of the
/// stress operator by power iteration over `StressViscosity::largest_diagonal` (the diagonal
/// its time step is bounded with).
fn stress_eigenvalue_ratio(ratio: Real, jitter: Real) -> Real {
    let mut scene = periodic_cube();
    scene.support_ratio = ratio;
    let mut sim = prepared(&scene);
    let mut rnd = noise(11);
    {
        let f = &mut sim.world_mut().fluid;
        for i in 0..f.len() {
            let d = Vector::new(rnd(), rnd(), rnd()) * (jitter * 2.0 * R);
            f.position[i] = (f.position[i] + d).rem_euclid(Vector::splat(L));
            f.velocity[i] = Vector::new(rnd(), rnd(), rnd());
            f.viscosity[i] = 1.0e-3;
        }
    }
    sim.step().expect("prepare the moved particles");
    let mut stress = StressViscosity::new(WallFriction::NoSlip);
    let norm = |sim: &Simulation, v: &[Vector]| {
        let m = &sim.fluid().mass;
        v.iter()
            .zip(m)
            .map(|(v, m)| m * v.length_squared())
            .sum::<Real>()
            .sqrt()
    };
    let mut lambda = 0.0;
    for _ in 0..80 {
        let a = viscous_acceleration(&mut sim, &mut stress);
        let (na, nv) = (norm(&sim, &a), norm(&sim, &sim.fluid().velocity.clone()));
        lambda = na / nv;
        let f = &mut sim.world_mut().fluid;
        for i in 0..f.len() {
            f.velocity[i] = a[i] / na;
        }
    }
    lambda / stress.largest_diagonal()
}

/// The time-step bound of the stress operator holds: its largest eigenvalue, found by power
/// iteration, stays below 0.9 of `StressViscosity::EIGENVALUE_RATIO` times the largest
/// diagonal it is bounded with, on the lattice and on particles jittered by up to half a
/// spacing, at supports of 2 to 3 spacings.
#[test]
fn stress_viscosity_eigenvalues_stay_below_its_time_step_bound() {
    for (ratio, jitter) in [
        (2.0, 0.0),
        (2.0, 0.2),
        (2.0, 0.3),
        (2.0, 0.4),
        (2.0, 0.5),
        (2.5, 0.3),
        (3.0, 0.3),
    ] {
        let found = stress_eigenvalue_ratio(ratio, jitter);
        println!(
            "support {ratio} dx, jitter {jitter} dx: lambda_max / max D_i = {found:.3} \
             (bound {})",
            StressViscosity::EIGENVALUE_RATIO
        );
        assert!(
            found > 0.05 && found <= 0.9 * StressViscosity::EIGENVALUE_RATIO,
            "support {ratio}, jitter {jitter}: ratio {found}"
        );
    }
}

/// Pairwise antisymmetric forces: the total viscous force on a random velocity field vanishes to
/// round-off, for the Laplacian, the stress divergence and the artificial viscosity.
#[test]
fn viscosity_conserves_linear_momentum() {
    let scene = periodic_cube();
    let mut sim = prepared(&scene);
    let mut rnd = noise(7);
    {
        let f = &mut sim.world_mut().fluid;
        for i in 0..f.len() {
            f.velocity[i] = Vector::new(rnd(), rnd(), rnd());
            f.viscosity[i] = 1.0e-3;
        }
    }
    let mut explicit = ExplicitViscosity::new(WallFriction::NoSlip);
    let mut stress = StressViscosity::new(WallFriction::NoSlip);
    let mut artificial = ArtificialViscosity::new(0.1, 20.0).expect("parameters");
    for (name, solver) in [
        ("explicit", &mut explicit as &mut dyn NonPressureForce),
        ("stress", &mut stress),
        ("artificial", &mut artificial),
    ] {
        let a = viscous_acceleration(&mut sim, solver);
        let f = sim.fluid();
        let (mut total, mut scale) = (Vector::ZERO, 0.0);
        for i in 0..f.len() {
            total += f.mass[i] * a[i];
            scale += f.mass[i] * a[i].length();
        }
        println!(
            "{name}: |sum m a| / sum m |a| = {:.2e}",
            total.length() / scale
        );
        assert!(scale > 0.0, "{name}: no force at all");
        assert!(
            total.length() <= 1e-12 * scale,
            "{name}: net force {total} against {scale}"
        );
    }
}

/// Rigid rotation has no strain: the Laplacian and the stress divergence leave it alone (Galilean invariance
/// plus angular momentum conservation), away from the periodic seams.
#[test]
fn explicit_viscosity_leaves_rigid_motion_alone() {
    let scene = periodic_cube();
    let mut sim = prepared(&scene);
    let c = Vector::splat(0.5 * L);
    let omega = Vector::new(0.3, -0.2, 0.5);
    set_velocity(&mut sim, |x| {
        Vector::new(0.1, 0.2, -0.3) + omega.cross(x - c)
    });
    sim.world_mut()
        .fluid
        .viscosity
        .iter_mut()
        .for_each(|v| *v = 1.0e-2);
    for (name, solver) in [
        (
            "Laplacian",
            &mut ExplicitViscosity::new(WallFriction::NoSlip) as &mut dyn NonPressureForce,
        ),
        ("stress", &mut StressViscosity::new(WallFriction::NoSlip)),
    ] {
        let a = viscous_acceleration(&mut sim, solver);
        let f = sim.fluid();
        let h = scene.support_radius();
        let mut worst: Real = 0.0;
        for i in 0..f.len() {
            let p = f.position[i];
            if (p - c).abs().max_element() < 0.5 * L - 1.5 * h {
                worst = worst.max(a[i].length());
            }
        }
        println!("{name}, rigid rotation: largest viscous acceleration {worst:.2e} m/s^2");
        // The scale of a real viscous acceleration: nu |omega| / r.
        assert!(
            worst <= 1e-9 * 1.0e-2 * omega.length() / R,
            "{name}: {worst}"
        );
    }
}

/// Monaghan's term acts on approaching pairs only: zero in uniform expansion; in uniform
/// compression, where every pair approaches, it equals the Laplacian viscosity with
/// `nu = alpha c h / 10` (the discrete forms differ only in `m_j / rho_ij` against `m_j / rho_j`,
/// which agree on a uniform lattice).
#[test]
fn artificial_viscosity_acts_on_approaching_pairs_only() {
    let scene = periodic_cube();
    let mut sim = prepared(&scene);
    let mut artificial = ArtificialViscosity::new(0.1, 20.0).expect("parameters");
    let nu = artificial.equivalent_viscosity(scene.support_radius());
    // Expansion about each particle's own position is uniform in the pair velocities
    // v_ij = s x_ij; use it through a velocity field that is linear away from the seams.
    let c = Vector::splat(0.5 * L);
    let h = scene.support_radius();
    let interior = |p: Vector| (p - c).abs().max_element() < 0.5 * L - 1.5 * h;
    for (rate, expect_zero) in [(1.0, true), (-1.0, false)] {
        set_velocity(&mut sim, |x| rate * (x - c));
        let a_art = viscous_acceleration(&mut sim, &mut artificial);
        sim.world_mut()
            .fluid
            .viscosity
            .iter_mut()
            .for_each(|v| *v = nu);
        let a_lap =
            viscous_acceleration(&mut sim, &mut ExplicitViscosity::new(WallFriction::NoSlip));
        sim.world_mut()
            .fluid
            .viscosity
            .iter_mut()
            .for_each(|v| *v = 0.0);
        let f = sim.fluid();
        let mut checked = 0;
        for i in (0..f.len()).filter(|&i| interior(f.position[i])) {
            checked += 1;
            if expect_zero {
                assert_eq!(a_art[i], Vector::ZERO, "expansion at particle {i}");
            } else {
                let diff = (a_art[i] - a_lap[i]).length();
                assert!(
                    diff <= 1e-9 * (1.0 + a_lap[i].length()),
                    "compression at particle {i}: artificial {} Laplacian {}",
                    a_art[i],
                    a_lap[i]
                );
            }
        }
        assert!(checked > 1000, "interior particles checked: {checked}");
    }
}

/// Invalid parameters are rejected with the parameter's name.
#[test]
fn artificial_viscosity_rejects_bad_parameters() {
    for (alpha, c) in [(0.0, 10.0), (-0.1, 10.0), (0.1, 0.0), (Real::NAN, 10.0)] {
        let e = ArtificialViscosity::new(alpha, c).expect_err("invalid");
        assert!(e.to_string().contains("artificial viscosity"), "{e}");
    }
}

/// The divergence-free solver on a random velocity field in a periodic box: it brings the mean
/// compression rate below its tolerance and, being a projection, does not add kinetic energy.
#[test]
fn divergence_free_solver_removes_compression_without_adding_energy() {
    let mut scene = periodic_cube();
    if let PressureConfig::Dfsph {
        divergence_solve,
        max_divergence_iterations,
        ..
    } = &mut scene.pressure
    {
        *divergence_solve = true;
        *max_divergence_iterations = 500;
    }
    let mut sim = prepared(&scene);
    let mut rnd = noise(11);
    set_velocity(&mut sim, |_| 0.05 * Vector::new(rnd(), rnd(), rnd()));
    sim.world_mut().clock.dt = 1.0e-3;
    let energy = |sim: &Simulation| {
        let f = sim.fluid();
        (0..f.len())
            .map(|i| 0.5 * f.mass[i] * f.velocity[i].length_squared())
            .sum::<Real>()
    };
    let before = energy(&sim);
    let report = {
        let parts = sim.world_mut().parts();
        parts
            .pressure
            .correct_divergence(parts.fluid, &parts.ctx)
            .expect("divergence solve")
    };
    let after = energy(&sim);
    println!(
        "divergence solve: {} iterations, final error {:.2e}, kinetic energy {before:.4e} -> {after:.4e}",
        report.iterations, report.error
    );
    assert!(report.iterations >= 1 && report.iterations < 500);
    assert!(report.error <= 1e-3, "final error {}", report.error);
    assert!(after < before, "kinetic energy {before} -> {after}");
}

/// The artificial viscosity configured in a scene runs in the `forces` stage and dissipates: a
/// small dam break carries less kinetic energy after 0.2 s with it than without it.
#[test]
fn artificial_viscosity_from_the_scene_dissipates() {
    let energy_after = |alpha: Option<Real>| {
        let mut scene = Scene::builder("tiny-dam")
            .particle_radius(0.025)
            .material(Material {
                viscosity: 0.0,
                ..Material::water()
            })
            .fluid_box("water", [0.0, 0.0, 0.0], [0.2, 0.4, 0.2])
            .container([0.0, 0.0, 0.0], [0.6, 0.5, 0.2])
            .end_time(0.2)
            .build()
            .expect("valid scene");
        scene.viscosity.artificial = alpha.map(|alpha| sph_sim::scene::ArtificialViscosityConfig {
            alpha,
            speed_of_sound: None,
        });
        let mut sim = Simulation::new(&scene).expect("valid scene");
        let has_artificial = sim.world().forces.iter().any(|v| v.name() == "artificial");
        assert_eq!(has_artificial, alpha.is_some());
        while sim.time() < scene.end_time {
            sim.step().expect("stable");
        }
        sim.last_stats().kinetic_energy
    };
    let (without, with) = (energy_after(None), energy_after(Some(0.1)));
    println!("kinetic energy after 0.2 s: {without:.4} J without, {with:.4} J with alpha = 0.1");
    assert!(with < without, "{with} J with against {without} J without");
}
