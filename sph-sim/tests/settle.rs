//! The scene's settling phase (`settle`, `sph_sim::scene::SettleConfig`): the run starts at
//! `t = 0` from the settled positions at rest, the same on every build, with the materials'
//! own viscosity; a checkpoint of a settled run resumes without settling again; a packing
//! (velocities set to zero after every step) does set them to zero and evens a jittered
//! periodic fluid; bad settings are refused with the field named. (That the settled tanks stay
//! at rest is `tests/hydrostatic.rs`.)

use sph_sim::scene::{Scene, SettleConfig};
use sph_sim::{Real, Simulation, Vector, scenes};

/// A small free-surface tank (5 x 10 x 5 particles) settled for 0.3 s at a lower viscosity.
fn settled_tank() -> Scene {
    let mut scene = scenes::hydrostatic(0.02, 0.4);
    scene.settle = Some(SettleConfig {
        viscosity: Some(0.001),
        ..SettleConfig::new(0.3)
    });
    scene
}

fn positions_by_id(sim: &Simulation) -> Vec<Vector> {
    let f = sim.fluid();
    let mut by_id = vec![Vector::ZERO; f.len()];
    for i in 0..f.len() {
        by_id[f.id[i] as usize] = f.position[i];
    }
    by_id
}

#[test]
fn a_settled_run_starts_at_rest_at_time_zero_the_same_on_every_build() {
    let scene = settled_tank();
    let sim = Simulation::new(&scene).unwrap();
    assert_eq!(sim.time(), 0.0);
    assert_eq!(sim.steps(), 0);
    assert!(sim.fluid().velocity.iter().all(|v| *v == Vector::ZERO));
    assert!(sim.fluid().viscosity.iter().all(|&nu| nu == 0.01));
    // Gravity is at full strength from the first step of the run.
    assert_eq!(sim.world().params.gravity_ramp, 0.0);

    let mut lattice = scene.clone();
    lattice.settle = None;
    let start = positions_by_id(&Simulation::new(&lattice).unwrap());
    let settled = positions_by_id(&sim);
    let moved = start
        .iter()
        .zip(&settled)
        .map(|(a, b)| (*a - *b).length())
        .fold(0.0, Real::max);
    assert!(
        moved > 1e-4 * scene.spacing(),
        "the particles did not move: {moved}"
    );

    let again = positions_by_id(&Simulation::new(&scene).unwrap());
    assert_eq!(settled, again, "two builds settle differently");
}

#[test]
fn a_settled_run_resumes_from_its_checkpoint_bit_for_bit() {
    let scene = settled_tank();
    let mut sim = Simulation::new(&scene).unwrap();
    for _ in 0..5 {
        sim.step().unwrap();
    }
    let checkpoint = sim.checkpoint();
    for _ in 0..5 {
        sim.step().unwrap();
    }
    let mut resumed = Simulation::from_checkpoint(&scene, checkpoint).unwrap();
    assert_eq!(resumed.steps(), 5);
    for _ in 0..5 {
        resumed.step().unwrap();
    }
    assert_eq!(positions_by_id(&sim), positions_by_id(&resumed));
    assert_eq!(sim.time(), resumed.time());
}

#[test]
fn bad_settings_are_refused_with_the_field_named() {
    type Spoil = fn(&mut SettleConfig);
    let cases: [(&str, Spoil); 5] = [
        ("settle.duration", |s| s.duration = 0.0),
        ("settle.duration", |s| s.duration = Real::NAN),
        ("settle.damping_time", |s| s.damping_time = -1.0),
        ("settle.jitter", |s| s.jitter = 0.3),
        ("settle.viscosity", |s| s.viscosity = Some(0.0)),
    ];
    for (field, spoil) in cases {
        let mut scene = settled_tank();
        spoil(scene.settle.as_mut().unwrap());
        let message = match Simulation::new(&scene) {
            Err(e) => e.to_string(),
            Ok(_) => panic!("{field}: accepted"),
        };
        assert!(message.contains(field), "{field}: {message}");
    }
}

/// Speed of sound of the packing scenes (m/s).
const SOUND: Real = 1.0;

/// Water filling a periodic box of `size` at spacing `dx`, WCSPH with `SOUND`, the Wendland
/// kernel at `support` spacings, a body force `gravity`, and a packing of `duration` from the
/// lattice jittered by `jitter` spacings.
fn packed_water(
    dx: Real,
    size: [Real; 3],
    support: Real,
    gravity: [Real; 3],
    duration: Real,
    jitter: Real,
) -> Scene {
    let mut scene = Scene::builder("packing")
        .particle_radius(0.5 * dx)
        .kernel(sph_kernels::KernelChoice::WendlandC2, support)
        .gravity(gravity)
        .periodic([0.0; 3], size, [true; 3])
        .material(sph_sim::Material::newtonian("water", 1000.0, 1.0e-6))
        .fluid_box("water", [0.0; 3], size)
        .end_time(1.0)
        .max_speed(SOUND)
        .settle(SettleConfig {
            duration,
            damping_time: 0.0,
            jitter,
            viscosity: None,
        })
        .build()
        .unwrap();
    scene.pressure = sph_sim::scene::PressureConfig::wcsph(SOUND);
    scene
}

/// The spread (standard deviation over the mean) of the summed densities of a periodic cell of
/// water, 12 particles a side and 6 thick, without gravity, carried by WCSPH with the transport
/// velocity, after a packing (`damping_time` 0) that lasts `crossings` times the time sound
/// takes to cross a spacing.
fn density_spread_after_packing(crossings: Real) -> Real {
    use sph_sim::scene::{PressureConfig, TransportVelocityConfig};
    let (n, dx) = (12, 1.0e-4);
    let size = [n as Real * dx, n as Real * dx, 6.0 * dx];
    let mut scene = packed_water(dx, size, 3.0, [0.0; 3], crossings * dx / SOUND, 0.05);
    if let PressureConfig::Wcsph {
        transport_velocity, ..
    } = &mut scene.pressure
    {
        *transport_velocity = Some(TransportVelocityConfig::default());
    }
    let sim = Simulation::new(&scene).unwrap();
    assert!(sim.fluid().velocity.iter().all(|v| *v == Vector::ZERO));
    let rho = &sim.fluid().density;
    let mean = rho.iter().sum::<Real>() / rho.len() as Real;
    let var = rho.iter().map(|r| (r - mean).powi(2)).sum::<Real>() / rho.len() as Real;
    var.sqrt() / mean
}

#[test]
fn a_packing_with_the_velocities_held_at_zero_evens_a_jittered_periodic_fluid() {
    // One crossing is about two steps: the jittered lattice, nearly as it was drawn.
    let jittered = density_spread_after_packing(1.0);
    let packed = density_spread_after_packing(120.0);
    println!("density spread: jittered {jittered:.3e}, packed {packed:.3e}");
    assert!(
        packed < 0.5 * jittered,
        "the packing did not even the spacing: {jittered:e} -> {packed:e}"
    );
}

#[test]
fn a_packing_sets_the_velocities_to_zero_after_every_step() {
    // A fully periodic lattice under a body force along x, not jittered: the pressure pushes
    // no particle, so each step moves every particle by `dt^2 g` when the velocities are set
    // to zero after it, in all `T dt_max g` at most, against `g T^2 / 2` in free fall.
    let (dx, g, duration) = (1.0e-4, 1.0, 0.01);
    let size = [8.0 * dx; 3];
    let scene = packed_water(dx, size, 2.0, [g, 0.0, 0.0], duration, 0.0);
    let mut lattice = scene.clone();
    lattice.settle = None;
    let before = positions_by_id(&Simulation::new(&lattice).unwrap());
    let packed = Simulation::new(&scene).unwrap();
    let after = positions_by_id(&packed);
    let periodicity = packed.world().neighborhood.periodicity;
    let mean_shift = before
        .iter()
        .zip(&after)
        .map(|(&a, &b)| periodicity.separation(b, a).x)
        .sum::<Real>()
        / before.len() as Real;
    let free_fall = 0.5 * g * duration * duration;
    println!("mean shift along the force {mean_shift:e} m, free fall {free_fall:e} m");
    assert!(mean_shift > 0.0, "the force did not move the particles");
    assert!(
        mean_shift < 0.05 * free_fall,
        "the velocities were kept: {mean_shift:e} against free fall {free_fall:e}"
    );
}
