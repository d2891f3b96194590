//! The `Pipeline` and its builder: edits by name, the declared-access check at every edit, the
//! step and time on a stage's error, and which stages a scene gets.

// `x as f64` is a no-op in double precision but a conversion under the `f32` feature.
#![allow(clippy::unnecessary_cast)]

use sph_rheology::{CrossConfig, RheologyConfig, Units};
use sph_sim::scene::{Boundary, BoxShape, PressureConfig, Scene};
use sph_sim::stages::{
    Advection, BoundaryCorrection, DensitySummation, KernelEvaluation, NeighborSearch,
    NonPressureForces, PressureSolve, PressureStart, Rheology, StabilityCheck, StrainRate,
    TimeStepSelection, VelocityPrediction,
};
use sph_sim::{
    Access, Field, Material, Pipeline, PipelineBuilder, PipelineEditError, SimError, Simulation,
    Stage, StepStats, World,
};

/// A stage that only declares what it reads and writes.
struct Declared {
    name: &'static str,
    access: Option<Access>,
}

impl Declared {
    fn boxed(name: &'static str, reads: &[Field], writes: &[Field]) -> Box<dyn Stage> {
        Box::new(Declared {
            name,
            access: Some(Access::new(reads, writes)),
        })
    }

    /// A stage that keeps the trait's default: it declares nothing.
    fn undeclared(name: &'static str) -> Box<dyn Stage> {
        Box::new(Undeclared(name))
    }
}

impl Stage for Declared {
    fn name(&self) -> &'static str {
        self.name
    }
    fn access(&self) -> Option<Access> {
        self.access.clone()
    }
    fn run(&mut self, _world: &mut World, _stats: &mut StepStats) -> Result<(), SimError> {
        Ok(())
    }
}

struct Undeclared(&'static str);

impl Stage for Undeclared {
    fn name(&self) -> &'static str {
        self.0
    }
    fn run(&mut self, _world: &mut World, _stats: &mut StepStats) -> Result<(), SimError> {
        Ok(())
    }
}

/// A stage that fails with a message only.
struct Failing;

impl Stage for Failing {
    fn name(&self) -> &'static str {
        "failing"
    }
    fn run(&mut self, _world: &mut World, _stats: &mut StepStats) -> Result<(), SimError> {
        Err(SimError::Other("out of paint".into()))
    }
}

const SHEAR: Field = Field::Scalar(StrainRate::FIELD);

fn cross() -> RheologyConfig {
    RheologyConfig::Cross(CrossConfig {
        units: Units::Kinematic,
        viscosity_zero: 0.02,
        viscosity_infinity: 0.002,
        k: 1.0,
        n: 0.8,
    })
}

/// A block of `material` in a container (`walls`), in a periodic box (no boundary at all), or
/// beside a sphere in a periodic box (an obstacle with the given boundary correction).
fn scene(material: Material, pressure: PressureConfig, boundary: &str, correction: f64) -> Scene {
    let name = material.name.clone();
    let b = Scene::builder("pipeline")
        .particle_radius(0.025)
        .material(material)
        .pressure(pressure)
        .boundary_correction(correction)
        .end_time(0.01);
    let b = match boundary {
        "walls" => b
            .fluid_box(&name, [0.0; 3], [0.2, 0.2, 0.2])
            .container([0.0; 3], [0.4, 0.3, 0.2]),
        "none" => b
            .gravity([0.0; 3])
            .fluid_box(&name, [0.0; 3], [0.3; 3])
            .periodic([0.0; 3], [0.3; 3], [true; 3]),
        _ => b
            .gravity([0.0; 3])
            .fluid_box(&name, [0.12, 0.15, 0.15], [0.2, 0.45, 0.45])
            .periodic([0.0; 3], [0.6; 3], [true; 3])
            .boundary(Boundary::Sphere {
                center: [0.3; 3],
                radius: 0.08,
                layers: 2,
            }),
    };
    let mut scene = b.build().expect("valid scene");
    scene.domain = Some(BoxShape {
        min: [-0.1; 3],
        max: [0.7; 3],
    });
    scene
}

fn solvers() -> [PressureConfig; 2] {
    [PressureConfig::dfsph(), PressureConfig::wcsph(20.0)]
}

/// The built-in stages in order, with the optional ones where asked.
fn expected(rheology: bool, correction: bool) -> Vec<&'static str> {
    let mut names = vec![
        NeighborSearch::NAME,
        KernelEvaluation::NAME,
        DensitySummation::NAME,
        PressureStart::NAME,
    ];
    if rheology {
        names.extend([StrainRate::NAME, Rheology::NAME]);
    }
    names.extend([
        NonPressureForces::NAME,
        TimeStepSelection::NAME,
        VelocityPrediction::NAME,
        PressureSolve::NAME,
        Advection::NAME,
    ]);
    if correction {
        names.push(BoundaryCorrection::NAME);
    }
    names.push(StabilityCheck::NAME);
    names
}

#[test]
fn a_scene_gets_the_stages_it_needs_for_either_solver() {
    let fluids = [
        (Material::newtonian("syrup", 1000.0, 0.01), false),
        (Material::non_newtonian("paint", 1000.0, cross()), true),
    ];
    // (boundary, boundary correction, whether the scene gets the correction stage)
    let boundaries = [
        ("walls", 0.25, true),
        ("walls", 0.0, true),
        ("none", 0.25, false),
        ("sphere", 0.25, true),
        ("sphere", 0.0, false),
    ];
    for pressure in solvers() {
        for (material, rheology) in &fluids {
            for (boundary, fraction, correction) in boundaries {
                let s = scene(material.clone(), pressure.clone(), boundary, fraction);
                let case = format!(
                    "{} {} {boundary} {fraction}",
                    pressure.kind(),
                    material.name
                );
                let sim = Simulation::new(&s).expect(&case);
                assert_eq!(sim.stage_names(), expected(*rheology, correction), "{case}");
                // The builder on its own, from the scene and the world.
                let models = sim
                    .stage_names()
                    .contains(&Rheology::NAME)
                    .then(|| vec![None]);
                let built = PipelineBuilder::new(&s, sim.world())
                    .rheology(models)
                    .build()
                    .expect(&case);
                assert_eq!(built.names(), sim.stage_names(), "{case}");
                assert_eq!(built.check(), Ok(()), "{case}");
                let declared = built.access();
                assert!(declared.iter().all(|(_, a)| a.is_some()), "{case}");
            }
        }
    }
}

#[test]
fn the_pressure_stages_have_one_name_for_both_solvers() {
    for pressure in solvers() {
        let kind = pressure.kind();
        let s = scene(Material::water(), pressure, "walls", 0.25);
        let mut sim = Simulation::new(&s).expect("valid");
        // Addressed by the stage's type: the same for DFSPH and WCSPH.
        sim.pipeline_mut()
            .insert_after(
                PressureStart::NAME,
                Declared::boxed("after-divergence", &[Field::Density], &[]),
            )
            .unwrap_or_else(|e| panic!("{kind}: {e}"));
        let names = sim.stage_names();
        assert_eq!(names[4], "after-divergence", "{kind}: {names:?}");
        assert!(sim.pipeline_mut().contains(PressureSolve::NAME), "{kind}");
        sim.step().unwrap_or_else(|e| panic!("{kind}: {e}"));
    }
}

fn water_in_a_tank() -> Simulation {
    Simulation::new(&scene(
        Material::water(),
        PressureConfig::dfsph(),
        "walls",
        0.25,
    ))
    .expect("valid")
}

#[test]
fn an_insertion_that_reads_what_no_earlier_stage_writes_is_refused() {
    let mut sim = water_in_a_tank();
    let before = sim.stage_names();
    let err = sim
        .pipeline_mut()
        .insert_before(
            DensitySummation::NAME,
            Declared::boxed("early", &[Field::Velocity, Field::Density], &[]),
        )
        .expect_err("density is not summed yet");
    assert_eq!(sim.stage_names(), before, "nothing inserted");
    let PipelineEditError::Access(access) = &err.error else {
        panic!("unexpected error {err:?}");
    };
    assert_eq!((access.stage, access.field), ("early", Field::Density));
    assert_eq!(access.stages[2..4], ["early", DensitySummation::NAME]);
    let text = err.to_string();
    assert!(
        text.contains("stage `early` reads `density`, which no stage before it writes"),
        "{text}"
    );
    // The refused stage comes back and goes in after the writer.
    let stage = err.into_stage();
    sim.pipeline_mut()
        .insert_after(DensitySummation::NAME, stage)
        .expect("after density");
    assert_eq!(sim.stage_names()[3], "early");
    sim.step().expect("runs");
}

#[test]
fn inputs_of_the_step_need_no_writer() {
    let mut pipeline = Pipeline::new();
    for field in Field::STEP_INPUTS {
        pipeline
            .push(Declared::boxed("reader", &[*field], &[]))
            .unwrap_or_else(|e| panic!("{field}: {e}"));
    }
    for field in [
        Field::Acceleration,
        Field::Density,
        Field::Pressure,
        Field::NeighborLists,
        Field::KernelCache,
        SHEAR,
    ] {
        assert!(!field.is_step_input());
        let err = pipeline
            .push(Declared::boxed("reader", &[field], &[]))
            .expect_err("no writer");
        assert!(
            matches!(&err.error, PipelineEditError::Access(a) if a.field == field),
            "{err}"
        );
        pipeline
            .push(Declared::boxed("writer", &[], &[field]))
            .expect("writes only");
        pipeline
            .push(Declared::boxed("reader", &[field], &[]))
            .expect("written before");
    }
}

#[test]
fn a_replacement_or_removal_that_leaves_a_read_unwritten_is_refused() {
    let s = scene(
        Material::non_newtonian("paint", 1000.0, cross()),
        PressureConfig::dfsph(),
        "walls",
        0.25,
    );
    let mut sim = Simulation::new(&s).expect("valid");
    let before = sim.stage_names();
    // The rheology stage reads the shear rate that only the strain-rate stage writes.
    let err = sim
        .pipeline_mut()
        .remove(StrainRate::NAME)
        .map(|_| ())
        .expect_err("rheology needs it");
    assert_eq!(sim.stage_names(), before, "nothing removed");
    let PipelineEditError::Access(access) = &err else {
        panic!("unexpected error {err:?}");
    };
    assert_eq!((access.stage, access.field), (Rheology::NAME, SHEAR));
    let text = err.to_string();
    assert!(
        text.contains("`rheology` reads `shear_rate`"),
        "names both: {text}"
    );

    let err = sim
        .pipeline_mut()
        .replace(
            StrainRate::NAME,
            Declared::boxed("no-shear", &[Field::Velocity], &[]),
        )
        .map(|_| ())
        .expect_err("rheology needs the shear rate");
    assert_eq!(sim.stage_names(), before, "the old stage stays");
    assert!(
        matches!(&err.error, PipelineEditError::Access(a) if a.stage == Rheology::NAME),
        "{err}"
    );
    // A replacement that writes the field is fine, and so is a removal in the right order.
    let old = sim
        .pipeline_mut()
        .replace(
            StrainRate::NAME,
            Declared::boxed("shear", &[Field::Velocity], &[SHEAR]),
        )
        .expect("writes the shear rate");
    assert_eq!(old.name(), StrainRate::NAME);
    sim.pipeline_mut()
        .remove(Rheology::NAME)
        .expect("nothing reads viscosity that only rheology writes");
    sim.pipeline_mut()
        .remove("shear")
        .expect("nothing reads the shear rate now");
    assert_eq!(
        sim.stage_names(),
        expected(false, true),
        "the Newtonian pipeline"
    );
}

#[test]
fn undeclared_stages_are_not_checked_nor_the_reads_after_them() {
    let mut pipeline = Pipeline::new();
    pipeline
        .push(Declared::undeclared("mystery"))
        .expect("unchecked");
    // The mystery stage may write anything, so a read after it passes.
    pipeline
        .push(Declared::boxed("reader", &[Field::Pressure], &[]))
        .expect("may be written by mystery");
    assert_eq!(pipeline.access()[0], ("mystery", None));
    // Removing the mystery stage leaves the read without a writer.
    let err = pipeline.remove("mystery").map(|_| ()).expect_err("refused");
    assert!(matches!(err, PipelineEditError::Access(a) if a.stage == "reader"));
    // Existing user code: a stage without a declaration goes anywhere in a scene's pipeline.
    let mut sim = water_in_a_tank();
    sim.pipeline_mut()
        .insert_before(NeighborSearch::NAME, Declared::undeclared("first"))
        .expect("unchecked");
    sim.step().expect("runs");
}

#[test]
fn the_pipeline_prints_what_each_stage_reads_and_writes() {
    let mut sim = water_in_a_tank();
    sim.pipeline_mut()
        .insert_after(NonPressureForces::NAME, Declared::undeclared("push"))
        .expect("unchecked");
    let text = sim.pipeline().to_string();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), sim.stage_names().len(), "{text}");
    assert_eq!(lines[0], "neighbors: reads position; writes neighbor_lists");
    assert!(lines.contains(&"push: (undeclared)"), "{text}");
    assert!(
        lines.contains(&"stability: reads position, velocity, mass; writes -"),
        "{text}"
    );
    let declared = sim.pipeline().access();
    let (_, forces) = declared
        .iter()
        .find(|(name, _)| *name == NonPressureForces::NAME)
        .expect("forces");
    assert_eq!(
        forces.as_ref().map(|a| a.writes.clone()),
        Some(vec![Field::Acceleration])
    );
}

#[test]
fn a_stage_error_names_the_stage_the_step_and_the_time_once() {
    let mut sim = water_in_a_tank();
    sim.step().expect("first step");
    let time = sim.time();
    sim.pipeline_mut()
        .insert_after(Advection::NAME, Box::new(Failing))
        .expect("inserted");
    let err = sim.step().map(|_| ()).expect_err("fails");
    let SimError::Stage {
        stage,
        step,
        time: t,
        ..
    } = &err
    else {
        panic!("unexpected error {err:?}");
    };
    assert_eq!((*stage, *step, *t), ("failing", 2, time as f64));
    let first = err.to_string();
    assert_eq!(
        first,
        format!("stage `failing` failed at step 2, t = {time:.6} s")
    );
    let cause = std::error::Error::source(&err)
        .expect("the stage's error")
        .to_string();
    assert_eq!(cause, "out of paint");
}

/// A force of user code that records whether the step's velocity gradients reach it.
struct SeesGradients(std::sync::Arc<std::sync::Mutex<Vec<bool>>>);

impl sph_solvers::NonPressureForce for SeesGradients {
    fn name(&self) -> &'static str {
        "sees-gradients"
    }
    fn reads(&self) -> Vec<&str> {
        Vec::new()
    }
    fn add_acceleration(
        &mut self,
        fluid: &mut sph_solvers::FluidParticles,
        ctx: &sph_solvers::StepContext,
    ) -> Result<sph_solvers::ForceReport, sph_solvers::SolverError> {
        let fresh = ctx
            .velocity_gradients
            .and_then(|g| g.get(sph_solvers::WallFriction::NoSlip, fluid.len()))
            .is_some();
        self.0.lock().expect("not poisoned").push(fresh);
        Ok(sph_solvers::ForceReport::default())
    }
    fn max_time_step(
        &self,
        _: &sph_solvers::FluidParticles,
        _: sph_sim::Real,
    ) -> Option<sph_sim::Real> {
        None
    }
}

/// The `strain-rate` stage's velocity gradients reach the forces of the same step (the stress
/// viscosity reads them instead of summing them again), and are dropped by the first stage
/// after it that changes the velocities, so that no force reads stale ones; a step ends
/// without them. A Newtonian scene has no strain-rate stage and no gradients.
#[test]
fn the_strain_rate_stage_s_gradients_reach_the_forces_until_the_velocities_change() {
    let seen = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
    let take = || std::mem::take(&mut *seen.lock().expect("not poisoned"));
    let mut sim = Simulation::new(&scene(
        Material::non_newtonian("paint", 1000.0, cross()),
        PressureConfig::dfsph(),
        "walls",
        0.25,
    ))
    .expect("valid");
    sim.add_force(SeesGradients(seen.clone()));
    sim.step().expect("step");
    assert_eq!(take(), [true]);
    assert!(sim.world().velocity_gradients.is_empty());
    // A stage between the rheology and the forces that declares a write of the velocities.
    sim.pipeline_mut()
        .insert_after(
            Rheology::NAME,
            Declared::boxed("stir", &[], &[Field::Velocity]),
        )
        .expect("checked");
    sim.step().expect("step");
    assert_eq!(take(), [false]);
    // One that declares nothing may have written anything.
    sim.pipeline_mut()
        .replace("stir", Declared::undeclared("stir"))
        .expect("unchecked");
    sim.step().expect("step");
    assert_eq!(take(), [false]);
    // One that writes only the viscosity leaves them.
    sim.pipeline_mut()
        .replace("stir", Declared::boxed("thicken", &[], &[Field::Viscosity]))
        .expect("checked");
    sim.step().expect("step");
    assert_eq!(take(), [true]);
    let mut water = water_in_a_tank();
    water.add_force(SeesGradients(seen.clone()));
    water.step().expect("step");
    assert_eq!(take(), [false]);
}
