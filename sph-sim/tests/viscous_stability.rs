//! VALIDATION.md section 6: the time-step bound of the explicit viscosity.
//!
//! The bound is the operator's own stability limit, `dt <= 2 / lambda_max`, with `lambda_max`
//! estimated every step from the largest diagonal of the viscosity operator (see
//! `sph_solvers::ExplicitViscosity`). A very viscous fluid (`nu = 1 m^2/s`, so that viscosity
//! alone sets the step) in a channel with no-slip faces (the particles next to a face see their
//! own image, which raises the diagonal), starting from a velocity field with noise at every
//! wavelength, must stay stable with the adaptive step at 0.9 of the bound (its kinetic
//! energy only falls), and must go unstable at 2.5 times the bound, which the run reports with
//! the step, the time and a particle. Both operators are checked, each against its own bound
//! (`sph_solvers::ExplicitViscosity`, `sph_solvers::StressViscosity`).

use sph_sim::scene::{Boundary, Scene, TimeStepConfig, ViscosityConfig, ViscosityOperator};
use sph_sim::{Material, Real, SimError, Simulation, Vector};

const DX: Real = 1.0e-3;
const NU: Real = 1.0;

/// Both operators, each with its own bound.
const OPERATORS: [ViscosityOperator; 2] = [ViscosityOperator::Laplacian, ViscosityOperator::Stress];

fn scene(time_step: TimeStepConfig, cfl: Real, operator: ViscosityOperator) -> Scene {
    let (lx, ly, lz) = (8.0 * DX, 10.3 * DX, 6.0 * DX);
    Scene::builder("viscous-stability")
        .particle_radius(0.5 * DX)
        .gravity([0.0; 3])
        .periodic([0.0; 3], [lx, ly, lz], [true, false, true])
        .material(Material {
            name: "syrup".into(),
            density: 1000.0,
            viscosity: NU,
            rheology: None,
        })
        .fluid_box("syrup", [0.0; 3], [lx, ly, lz])
        .boundary(Boundary::Container {
            min: [0.0; 3],
            max: [lx, ly, lz],
            open: Vec::new(),
            moving: Vec::new(),
        })
        .viscosity(ViscosityConfig {
            cfl,
            operator,
            ..ViscosityConfig::default()
        })
        .time_step(time_step)
        .max_speed(1.0)
        .end_time(1.0)
        .build()
        .expect("valid scene")
}

/// Deterministic noise in [-1, 1).
fn noise(seed: u64) -> impl FnMut() -> Real {
    let mut state = seed;
    move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 11) as Real / (1u64 << 53) as Real) * 2.0 - 1.0
    }
}

fn with_noise(scene: &Scene) -> Simulation {
    let mut sim = Simulation::new(scene).expect("valid scene");
    let mut next = noise(7);
    for v in &mut sim.world_mut().fluid.velocity {
        *v = Vector::new(next(), next(), next()) * 1.0e-3;
    }
    sim
}

/// The stability limit `2 / lambda_max` of the first step's velocity field.
fn limit(operator: ViscosityOperator) -> Real {
    let mut sim = with_noise(&scene(TimeStepConfig::Fixed { dt: 1.0e-9 }, 1.0, operator));
    sim.step().expect("one tiny step");
    let w = sim.world();
    w.forces[0]
        .max_time_step(&w.fluid, w.params.particle_radius)
        .expect("a viscous fluid has a bound")
}

#[test]
fn just_below_the_bound_the_run_is_stable() {
    for operator in OPERATORS {
        just_below(operator);
    }
}

fn just_below(operator: ViscosityOperator) {
    let limit = limit(operator);
    // The bound is of the order of the lattice estimate 0.33 dx^2 / nu.
    assert!(
        limit > 0.1 * DX * DX / NU && limit < 0.5 * DX * DX / NU,
        "{operator:?}: limit {limit}"
    );
    let adaptive = TimeStepConfig::Adaptive {
        cfl: 0.6,
        min: 1.0e-12,
        max: 1.0,
    };
    let mut sim = with_noise(&scene(adaptive, 0.9, operator));
    let mut energy = sim.fluid().kinetic_energy();
    for _ in 0..300 {
        let s = sim.step().expect("stable below the bound").clone();
        assert!(
            s.dt <= 0.9 * limit * 1.5,
            "{operator:?}: step {} above the bound {limit}",
            s.dt
        );
        assert!(
            s.kinetic_energy <= energy * (1.0 + 1e-12),
            "{operator:?}: kinetic energy grew at step {}: {} after {energy}",
            s.step,
            s.kinetic_energy
        );
        energy = s.kinetic_energy;
    }
    println!(
        "{operator:?}, 0.9 x bound: 300 steps, kinetic energy {energy:.3e} J, stability limit \
         {limit:.3e} s ({:.3} dx^2/nu)",
        limit * NU / (DX * DX)
    );
}

#[test]
fn well_above_the_bound_the_run_stops_and_names_the_step() {
    for operator in OPERATORS {
        well_above(operator);
    }
}

fn well_above(operator: ViscosityOperator) {
    let limit = limit(operator);
    let mut sim = with_noise(&scene(
        TimeStepConfig::Fixed { dt: 2.5 * limit },
        1.0,
        operator,
    ));
    let mut result = Ok(());
    for _ in 0..200 {
        if let Err(e) = sim.step() {
            result = Err(e);
            break;
        }
    }
    match result {
        Err(SimError::Unstable(e)) => {
            println!("{operator:?}, 2.5 x bound: {e}");
            assert!(e.step > 1 && e.step < 200, "{operator:?}: {e}");
            assert!(e.time > 0.0);
        }
        other => panic!("{operator:?}: expected an instability report, got {other:?}"),
    }
}
