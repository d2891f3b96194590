//! The scene's settling phase (`settle`, `sph_sim::scene::SettleConfig`): the run starts at
//! `t = 0` from the settled positions at rest, the same on every build, with the materials'
//! own viscosity; a checkpoint of a settled run resumes without settling again; bad settings
//! are refused with the field named. (That the settled tanks stay at rest is
//! `tests/hydrostatic.rs`.)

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
