//! Shear-dependent viscosity in the pipeline: which stages a scene assembles, the validation of
//! the material's rheology, the time step, what a run writes, and momentum conservation with a
//! viscosity that varies per particle.

#![allow(clippy::needless_range_loop)] // parallel arrays of one particle set

use sph_rheology::{CrossConfig, PowerLawConfig, RheologyConfig, Units};
use sph_sim::scene::{Scene, ViscosityOperator};
use sph_sim::stages::{NonPressureForces, PressureStart, Rheology, StrainRate};
use sph_sim::{Material, Real, Recorder, Simulation, Vector};

fn cross(n: Real) -> RheologyConfig {
    cross_between(0.02, 0.002, 1.0, n)
}

fn cross_between(zero: Real, infinity: Real, k: Real, n: Real) -> RheologyConfig {
    RheologyConfig::Cross(CrossConfig {
        units: Units::Kinematic,
        viscosity_zero: zero,
        viscosity_infinity: infinity,
        k,
        n,
    })
}

fn tank(materials: Vec<Material>) -> Scene {
    let mut b = Scene::builder("tank").particle_radius(0.02);
    let names: Vec<String> = materials.iter().map(|m| m.name.clone()).collect();
    for m in materials {
        b = b.material(m);
    }
    for (k, name) in names.iter().enumerate() {
        let x = 0.3 * k as Real;
        b = b.fluid_box(name, [x, 0.0, 0.0], [x + 0.24, 0.24, 0.24]);
    }
    b.container([0.0; 3], [0.3 * names.len() as Real + 0.3, 0.6, 0.24])
        .end_time(0.05)
        .fps(100.0)
        .build()
        .expect("valid scene")
}

#[test]
fn newtonian_scenes_assemble_no_rheology_stages() {
    let sim = Simulation::new(&tank(vec![Material::water()])).expect("valid");
    let names = sim.stage_names();
    assert!(!names.contains(&StrainRate::NAME), "{names:?}");
    assert!(!names.contains(&Rheology::NAME), "{names:?}");
    assert!(sim.tracked_materials().is_empty());
    // A constant viscosity keeps the Laplacian, the most accurate operator for it.
    assert_eq!(sim.world().forces[0].name(), "explicit");
    // A model at its exact Newtonian limit is a constant viscosity too.
    let sim = Simulation::new(&tank(vec![Material::non_newtonian(
        "c",
        1000.0,
        cross(0.0),
    )]))
    .expect("valid");
    assert!(!sim.stage_names().contains(&Rheology::NAME));
    let nu = sim.fluid().viscosity[0];
    assert!(
        (nu - 0.011).abs() < 1e-15,
        "Cross with n = 0: (nu_0 + nu_inf) / 2, got {nu}"
    );
}

#[test]
fn shear_dependent_scenes_compute_viscosity_after_the_divergence_solve() {
    let scene = tank(vec![
        Material::water(),
        Material::non_newtonian("paint", 1200.0, cross(0.8)),
    ]);
    let sim = Simulation::new(&scene).expect("valid");
    let names = sim.stage_names();
    let at = |name: &str| names.iter().position(|n| *n == name).expect(name);
    assert!(at(PressureStart::NAME) < at(StrainRate::NAME), "{names:?}");
    assert_eq!(at(StrainRate::NAME) + 1, at(Rheology::NAME), "{names:?}");
    assert!(
        at(Rheology::NAME) < at(NonPressureForces::NAME),
        "{names:?}"
    );
    assert_eq!(sim.tracked_materials(), ["water", "paint"]);
    // A viscosity that varies per particle gets the operator that conserves angular momentum,
    // unless the scene names one.
    assert_eq!(sim.world().forces[0].name(), "stress");
    let mut laplacian = scene.clone();
    laplacian.viscosity.operator = ViscosityOperator::Laplacian;
    let sim_l = Simulation::new(&laplacian).expect("valid");
    assert_eq!(sim_l.world().forces[0].name(), "explicit");
    // Particles start at their model's viscosity at rest.
    let f = sim.fluid();
    let paint = (0..f.len()).find(|&i| f.material[i] == 1).expect("paint");
    assert_eq!(f.viscosity[paint], 0.02);
}

#[test]
fn the_viscous_step_is_sized_for_the_largest_viscosity_the_model_reaches() {
    // A thickening fluid starts at its lower plateau; the step must already fit the upper one.
    // Viscous enough that the viscous bound, not the CFL step, sets the first step.
    let thick = tank(vec![Material::non_newtonian(
        "thick",
        1000.0,
        cross_between(2.0, 0.2, 1.0, -2.0),
    )]);
    // The Newtonian references with the operator the Cross fluid gets (the stress divergence).
    let with_stress = |mut scene: Scene| {
        scene.viscosity.operator = ViscosityOperator::Stress;
        scene
    };
    let newtonian_high = with_stress(tank(vec![Material::newtonian("thick", 1000.0, 2.0)]));
    let newtonian_low = with_stress(tank(vec![Material::newtonian("thick", 1000.0, 0.2)]));
    let dt = |scene: &Scene| {
        let mut sim = Simulation::new(scene).expect("valid");
        sim.step().expect("step").dt
    };
    let (a, b, c) = (dt(&thick), dt(&newtonian_high), dt(&newtonian_low));
    println!(
        "first step: thickening Cross {a:.4e} s, Newtonian at its upper plateau {b:.4e} s, at \
         its lower plateau {c:.4e} s"
    );
    assert!(c > 2.0 * b, "the viscous bound must bind: {c} against {b}");
    assert!(a <= b * (1.0 + 1e-9), "{a} against {b}");
}

#[test]
fn rheology_errors_name_the_material_and_the_field() {
    let mut scene = tank(vec![Material::non_newtonian("paint", 1000.0, cross(0.8))]);
    scene.materials[0].viscosity = 0.1;
    let err = Simulation::new(&scene).err().expect("refused").to_string();
    assert!(err.contains("materials[0].viscosity"), "{err}");
    assert!(err.contains("not both"), "{err}");
    scene.materials[0].viscosity = 0.0;
    scene.materials[0].rheology = Some(RheologyConfig::PowerLaw(PowerLawConfig {
        units: Units::Dynamic,
        consistency: -1.0,
        n: 0.5,
        viscosity_min: 1e-3,
        viscosity_max: 1.0,
    }));
    let err = Simulation::new(&scene).err().expect("refused").to_string();
    assert!(err.contains("materials[0].rheology"), "{err}");
    assert!(err.contains("consistency"), "{err}");
    // From JSON: a missing unit is refused with the path.
    let json = r#"{"name": "m", "particle_radius": 0.02,
        "materials": [{"name": "paint", "density": 1000,
                       "rheology": {"model": "cross", "viscosity_zero": 1, "viscosity_infinity": 0.1, "k": 1, "n": 1}}],
        "fluids": [{"material": "paint", "shape": {"type": "box", "min": [0,0,0], "max": [0.2,0.2,0.2]}}],
        "end_time": 0.1}"#;
    let err = Scene::from_json_str(json, "paint.json")
        .expect_err("refused")
        .to_string();
    assert!(err.contains("paint.json"), "{err}");
    assert!(err.contains("units"), "{err}");
}

#[test]
fn a_run_writes_viscosity_shear_rate_and_material() {
    let scene = tank(vec![
        Material::water(),
        Material::non_newtonian("paint", 1200.0, cross(0.8)),
    ]);
    let dir = std::env::temp_dir().join(format!("sph-rheology-run-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut sim = Simulation::new(&scene).expect("valid");
    let mut rec = Recorder::create(&dir, &sim, true).expect("recorder");
    sim.run(scene.end_time, &mut rec).expect("run");
    let csv = sph_io::read_csv(dir.join("stats.csv")).expect("stats");
    for column in [
        "mean_viscosity_water",
        "mean_shear_rate_water",
        "mean_viscosity_paint",
        "mean_shear_rate_paint",
    ] {
        let values = csv
            .column(column)
            .unwrap_or_else(|| panic!("column {column}"));
        assert!(values.iter().all(|v| v.is_finite()), "{column}");
    }
    let water = csv.column("mean_viscosity_water").expect("column");
    assert!(
        water.iter().all(|&v| (v - 1e-6).abs() < 1e-18),
        "water stays Newtonian"
    );
    let paint = csv.column("mean_viscosity_paint").expect("column");
    assert!(paint.iter().all(|&v| (0.002..=0.02).contains(&v)));
    let frame = sph_io::read_ply(Recorder::frame_path(&dir, 2)).expect("frame");
    let viscosity = frame.column("viscosity").expect("viscosity");
    let rate = frame.column("shear_rate").expect("shear_rate");
    let material = frame.column("material").expect("material");
    assert_eq!(viscosity.len(), sim.fluid().len());
    assert!(rate.iter().any(|&g| g > 0.0), "the fluid is sheared");
    assert!(material.contains(&0.0) && material.contains(&1.0));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A free blob (no walls, no gravity) with a random velocity field and a Cross fluid, so that
/// the viscosity varies per particle and in time: the viscous and pressure forces are pairwise
/// antisymmetric, so the total momentum stays constant to round-off over the steps.
/// With the scene's operator (the stress divergence, chosen for a shear-dependent viscosity) the
/// angular momentum is conserved to round-off as well. With the normalised Morris Laplacian it
/// is only printed: its pair force is along `v_ij`, not `x_ij`, so it is conserved only as far
/// as the neighbourhoods are symmetric (ARCHITECTURE.md, "The viscosity operator").
#[test]
fn a_free_blob_with_varying_viscosity_keeps_its_momentum() {
    for operator in [ViscosityOperator::Laplacian, ViscosityOperator::Auto] {
        free_blob(operator);
    }
}

fn free_blob(operator: ViscosityOperator) {
    let mut scene = Scene::builder("blob")
        .particle_radius(0.01)
        .gravity([0.0; 3])
        .material(Material::non_newtonian(
            "paint",
            1000.0,
            cross_between(0.02, 0.002, 30.0, 1.0),
        ))
        .fluid_box("paint", [0.0; 3], [0.2, 0.16, 0.18])
        .end_time(1.0)
        .build()
        .expect("valid");
    scene.viscosity.operator = operator;
    let mut sim = Simulation::new(&scene).expect("valid");
    let mut state: u64 = 12345;
    let mut rnd = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 11) as Real / (1u64 << 53) as Real) * 2.0 - 1.0
    };
    {
        let f = &mut sim.world_mut().fluid;
        for i in 0..f.len() {
            f.velocity[i] = 0.05 * Vector::new(rnd(), rnd(), rnd());
        }
    }
    let totals = |sim: &Simulation| {
        let f = sim.fluid();
        let (mut p, mut l, mut scale) = (Vector::ZERO, Vector::ZERO, 0.0);
        for i in 0..f.len() {
            p += f.mass[i] * f.velocity[i];
            l += f.mass[i] * f.position[i].cross(f.velocity[i]);
            scale += f.mass[i] * f.velocity[i].length();
        }
        (p, l, scale)
    };
    let (p0, l0, scale) = totals(&sim);
    for _ in 0..20 {
        sim.step().expect("stable");
    }
    let (p1, l1, _) = totals(&sim);
    let spread = {
        let f = sim.fluid();
        let (lo, hi) = f
            .viscosity
            .iter()
            .fold((Real::MAX, Real::MIN), |(a, b), &v| (a.min(v), b.max(v)));
        hi / lo
    };
    let kinetic = |sim: &Simulation| sim.fluid().kinetic_energy();
    println!(
        "free blob, {operator:?}, 20 steps, viscosity spread x{spread:.2}: |dP| / sum m|v| = \
         {:.2e}, |dL| / (sum m|v| * 0.1 m) = {:.2e}, kinetic energy {:.3e} J",
        (p1 - p0).length() / scale,
        (l1 - l0).length() / (scale * 0.1),
        kinetic(&sim)
    );
    assert!(
        spread > 1.5,
        "the viscosity must vary per particle: x{spread}"
    );
    assert!(
        (p1 - p0).length() <= 1e-12 * scale,
        "{operator:?}: momentum {p0} -> {p1}"
    );
    if operator != ViscosityOperator::Laplacian {
        assert!(
            (l1 - l0).length() <= 1e-12 * scale * 0.1,
            "{operator:?}: angular momentum {l0} -> {l1}"
        );
    }
}
