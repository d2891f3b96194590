//! Checkpoints: a run stopped after N steps, written out, restored and run M more steps is bit
//! for bit the run of N + M steps; damaged files and checkpoints of other scenes are refused
//! with errors that name the file and the reason.

use sph_rheology::{CrossConfig, RheologyConfig, Units};
use sph_sim::scene::{Boundary, PressureConfig, Scene};
use sph_sim::sph_solvers::{Column, FieldValue, FieldVisitor, FluidParticles, SavedState};
use sph_sim::stages::{StrainRate, TimeStepSelection};
use sph_sim::{Checkpoint, CheckpointError, Material, SimError, Simulation};

/// Steps before the checkpoint, and after it. With a reorder interval of 5 the checkpoint falls
/// between two Morton reorderings and the steps after it cross two more.
const BEFORE: usize = 12;
const AFTER: usize = 13;

fn cross_paint() -> Material {
    Material::non_newtonian(
        "paint",
        1000.0,
        RheologyConfig::Cross(CrossConfig {
            units: Units::Kinematic,
            viscosity_zero: 0.02,
            viscosity_infinity: 0.002,
            k: 1.0,
            n: 1.0,
        }),
    )
}

/// A block of 280 particles (7 x 8 x 5) falling over in a container, with a sphere obstacle
/// in its way; Morton reordering every 5 steps.
fn dam(material: Material, pressure: PressureConfig) -> Scene {
    let name = material.name.clone();
    let mut scene = Scene::builder("checkpoint-dam")
        .particle_radius(0.02)
        .material(material)
        .fluid_box(&name, [0.0, 0.0, 0.0], [0.28, 0.32, 0.2])
        .container([0.0, 0.0, 0.0], [0.7, 0.5, 0.2])
        .boundary(Boundary::Sphere {
            center: [0.45, 0.06, 0.1],
            radius: 0.05,
            layers: 2,
        })
        .pressure(pressure)
        .end_time(1.0)
        .fps(100.0)
        .build()
        .expect("valid scene");
    scene.reorder_interval = 5;
    scene
}

fn steps(sim: &mut Simulation, n: usize) {
    for _ in 0..n {
        sim.step().expect("stable");
    }
}

/// Every field's name and values as bit patterns, in the order of the field list.
struct Bits(Vec<(String, Vec<u64>)>);

impl FieldVisitor for Bits {
    type Error = std::convert::Infallible;
    fn visit<T: FieldValue>(&mut self, name: &str, values: &[T]) -> Result<(), Self::Error> {
        let bits: Vec<u64> = match T::column(values) {
            Column::U32(v) => v.iter().map(|&x| u64::from(x)).collect(),
            Column::U16(v) => v.iter().map(|&x| u64::from(x)).collect(),
            Column::Real(v) => v.iter().map(|x| x.to_bits()).collect(),
            Column::Vector(v) => v
                .iter()
                .flat_map(|p| p.to_array())
                .map(|x| x.to_bits())
                .collect(),
            Column::Matrix(v) => v
                .iter()
                .flat_map(|m| m.to_cols_array())
                .map(|x| x.to_bits())
                .collect(),
        };
        self.0.push((name.to_string(), bits));
        Ok(())
    }
}

fn bits(f: &FluidParticles) -> Vec<(String, Vec<u64>)> {
    let mut b = Bits(Vec::new());
    let Ok(()) = f.for_each_field(&mut b);
    b.0
}

/// Asserts that two particle sets are the same bit for bit, field by field (every field,
/// built-in and extra, by walking the field list).
fn assert_bitwise_equal(a: &FluidParticles, b: &FluidParticles) {
    assert_eq!(a.id, b.id, "ids (particle order)");
    let (a, b) = (bits(a), bits(b));
    let names = |f: &[(String, Vec<u64>)]| f.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>();
    assert_eq!(names(&a), names(&b), "fields");
    for ((name, x), (_, y)) in a.iter().zip(&b) {
        assert!(x == y, "{name} differs");
    }
}

fn assert_same_state(straight: &Simulation, resumed: &Simulation) {
    assert_eq!(straight.steps(), resumed.steps());
    assert_eq!(straight.time().to_bits(), resumed.time().to_bits(), "time");
    assert_eq!(
        straight.world().clock.dt.to_bits(),
        resumed.world().clock.dt.to_bits(),
        "step size"
    );
    assert_bitwise_equal(straight.fluid(), resumed.fluid());
    // Everything a checkpoint holds, solver and stage states included.
    assert!(
        straight.checkpoint().to_bytes() == resumed.checkpoint().to_bytes(),
        "the solver or stage states differ"
    );
}

/// Runs `scene` BEFORE + AFTER steps straight, and BEFORE steps, checkpoint through bytes,
/// restore, AFTER steps; checks both agree and returns the resumed simulation's checkpoint
/// (taken right after the restore) for further checks.
fn straight_versus_resumed(scene: &Scene) -> Checkpoint {
    let mut straight = Simulation::new(scene).expect("valid");
    steps(&mut straight, BEFORE + AFTER);

    let mut first = Simulation::new(scene).expect("valid");
    steps(&mut first, BEFORE);
    let bytes = first.checkpoint().to_bytes();
    drop(first);
    let checkpoint = Checkpoint::from_bytes(&bytes, "test bytes").expect("readable");
    assert_eq!(checkpoint.step(), BEFORE as u64);
    let mut resumed = Simulation::from_checkpoint(scene, checkpoint.clone()).expect("restores");
    assert!(resumed.checkpoint().to_bytes() == bytes, "restore is exact");
    steps(&mut resumed, AFTER);
    assert_same_state(&straight, &resumed);
    checkpoint
}

#[test]
fn dfsph_viscous_fluid_in_a_container_resumes_bitwise() {
    let scene = dam(
        Material::newtonian("syrup", 1000.0, 0.01),
        PressureConfig::dfsph(),
    );
    let checkpoint = straight_versus_resumed(&scene);

    // The saved state matters: the same restore without the pressure solver's warm start
    // takes another step.
    let n = scene_particles(&scene);
    let mut cold = Simulation::from_checkpoint(&scene, checkpoint.clone()).expect("restores");
    cold.world_mut()
        .pressure
        .restore_state(
            SavedState::new()
                .with("kappa", vec![])
                .with("kappa_v", vec![]),
            n,
        )
        .expect("an empty warm start is a valid state");
    let mut warm = Simulation::from_checkpoint(&scene, checkpoint).expect("restores");
    steps(&mut cold, 1);
    steps(&mut warm, 1);
    assert_ne!(
        cold.fluid().velocity,
        warm.fluid().velocity,
        "the warm start changes the next step"
    );
}

fn scene_particles(scene: &Scene) -> usize {
    Simulation::new(scene).expect("valid").fluid().len()
}

#[test]
fn wcsph_resumes_bitwise() {
    let scene = dam(
        Material::newtonian("water", 1000.0, 1e-4),
        PressureConfig::wcsph(30.0),
    );
    straight_versus_resumed(&scene);
}

#[test]
fn cross_fluid_resumes_bitwise_with_its_shear_rate_field() {
    let scene = dam(cross_paint(), PressureConfig::dfsph());
    let checkpoint = straight_versus_resumed(&scene);
    let sim = Simulation::from_checkpoint(&scene, checkpoint).expect("restores");
    assert!(
        sim.fluid().scalar(StrainRate::FIELD).is_some(),
        "the shear rate is part of the particles' state"
    );
}

#[test]
fn file_checkpoint_resumes_frames_where_they_stopped() {
    let scene = dam(
        Material::newtonian("syrup", 1000.0, 0.01),
        PressureConfig::dfsph(),
    );
    let frames = |sim: &mut Simulation, end: sph_sim::Real| {
        let mut seen = Vec::new();
        sim.run_until(end, |s, frame| {
            seen.push((frame, s.time().to_bits(), s.steps()));
            Ok(())
        })
        .expect("stable");
        seen
    };
    let mut straight = Simulation::new(&scene).expect("valid");
    let all = frames(&mut straight, 0.04);

    let dir = std::env::temp_dir().join(format!("sph_checkpoint_test_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("checkpoint.bin");
    let mut first = Simulation::new(&scene).expect("valid");
    let mut seen = frames(&mut first, 0.02);
    first.write_checkpoint(&path).expect("written");
    assert_eq!(first.next_frame(), 3);
    let mut resumed = Simulation::resume(&scene, &path).expect("resumes");
    seen.extend(frames(&mut resumed, 0.04));
    assert_eq!(seen, all, "frames, their times and steps");
    assert_same_state(&straight, &resumed);

    // The last step before the checkpoint was shortened to land on frame 2; the time-step
    // stage's memory of the step it chose is what lets the next step grow back from it.
    let mut fresh = Simulation::resume(&scene, &path).expect("resumes");
    fresh
        .pipeline_mut()
        .replace(
            TimeStepSelection::NAME,
            Box::new(TimeStepSelection::default()),
        )
        .expect("has the stage");
    let mut restored = Simulation::resume(&scene, &path).expect("resumes");
    std::fs::remove_dir_all(&dir).unwrap();
    steps(&mut fresh, 1);
    steps(&mut restored, 1);
    assert_ne!(
        fresh.world().clock.dt.to_bits(),
        restored.world().clock.dt.to_bits(),
        "the time-step stage's memory changes the next step"
    );
}

fn checkpoint_bytes() -> (Scene, Vec<u8>) {
    let scene = dam(
        Material::newtonian("syrup", 1000.0, 0.01),
        PressureConfig::dfsph(),
    );
    let mut sim = Simulation::new(&scene).expect("valid");
    steps(&mut sim, 3);
    (scene, sim.checkpoint().to_bytes())
}

fn read_error(bytes: &[u8]) -> CheckpointError {
    Checkpoint::from_bytes(bytes, "run/checkpoint.bin").expect_err("refused")
}

#[test]
fn truncated_damaged_and_foreign_files_are_refused() {
    let (_, bytes) = checkpoint_bytes();
    for cut in [0, 5, 10, 20, bytes.len() / 2, bytes.len() - 1] {
        let e = read_error(&bytes[..cut]);
        let text = e.to_string();
        assert!(text.starts_with("run/checkpoint.bin: "), "{text}");
        if cut < Checkpoint::MAGIC.len() {
            assert!(
                matches!(e, CheckpointError::NotACheckpoint { .. }),
                "{text}"
            );
        } else {
            assert!(matches!(e, CheckpointError::Truncated { .. }), "{text}");
            assert!(text.contains("truncated"), "{text}");
        }
    }

    let mut magic = bytes.clone();
    magic[0] = b'X';
    let e = read_error(&magic);
    assert!(matches!(e, CheckpointError::NotACheckpoint { .. }), "{e}");
    assert!(e.to_string().contains("not a checkpoint file"), "{e}");
    let e = read_error(b"ply\nformat binary_little_endian 1.0\n");
    assert!(matches!(e, CheckpointError::NotACheckpoint { .. }), "{e}");

    let mut version = bytes.clone();
    version[8..12].copy_from_slice(&7u32.to_le_bytes());
    let e = read_error(&version);
    assert_eq!(
        e.to_string(),
        "run/checkpoint.bin: checkpoint format version 7, but this build reads version 2"
    );

    let mut width = bytes.clone();
    width[12] = 2;
    assert!(matches!(
        read_error(&width),
        CheckpointError::Precision { found: 2, .. }
    ));

    let mut damaged = bytes.clone();
    let middle = bytes.len() / 2;
    damaged[middle] ^= 0x10;
    let e = read_error(&damaged);
    assert!(matches!(e, CheckpointError::Damaged { .. }), "{e}");

    let mut longer = bytes.clone();
    longer.push(0);
    assert!(matches!(
        read_error(&longer),
        CheckpointError::Invalid { .. }
    ));

    // An unreadable file names its path.
    let missing = std::path::Path::new("no/such/folder/checkpoint.bin");
    let e = Checkpoint::read(missing).expect_err("no file");
    assert!(
        e.to_string().contains("no/such/folder/checkpoint.bin"),
        "{e}"
    );
}

#[test]
fn a_checkpoint_of_another_scene_is_refused_naming_the_field() {
    let (scene, bytes) = checkpoint_bytes();
    let checkpoint = Checkpoint::from_bytes(&bytes, "run/checkpoint.bin").expect("readable");

    let mut other = scene.clone();
    other.materials[0].viscosity = 0.02;
    let e = match Simulation::from_checkpoint(&other, checkpoint.clone()) {
        Err(SimError::Checkpoint(e)) => e,
        Err(e) => panic!("unexpected error {e}"),
        Ok(_) => panic!("a checkpoint of another scene was accepted"),
    };
    assert!(matches!(e, CheckpointError::OtherScene { .. }), "{e}");
    assert_eq!(
        e.to_string(),
        "run/checkpoint.bin: the checkpoint belongs to another scene: materials[0].viscosity: \
         0.01 in the checkpoint, 0.02 here"
    );

    let mut renamed = scene.clone();
    renamed.name = "another".into();
    let e = checkpoint.check_scene(&renamed).expect_err("refused");
    assert!(
        e.to_string()
            .contains("name: \"checkpoint-dam\" in the checkpoint"),
        "{e}"
    );

    // The end time may differ: a resumed run goes on further.
    let mut longer = scene.clone();
    longer.end_time = 5.0;
    let sim = Simulation::from_checkpoint(&longer, checkpoint).expect("same scene");
    assert_eq!(sim.steps(), 3);
}

/// A force of user code without state or effect, known by its name.
struct Drift;

impl sph_sim::NonPressureForce for Drift {
    fn name(&self) -> &'static str {
        "drift"
    }

    fn reads(&self) -> Vec<&str> {
        Vec::new()
    }
}

#[test]
fn a_checkpoint_restores_only_into_the_same_list_of_forces() {
    let (scene, bytes) = checkpoint_bytes();
    let checkpoint = Checkpoint::from_bytes(&bytes, "run/checkpoint.bin").expect("readable");

    let mut with_drift = Simulation::new(&scene).expect("valid");
    with_drift.add_force(Drift);
    let e = with_drift
        .restore(checkpoint.clone())
        .expect_err("the checkpoint has no drift");
    assert!(
        e.to_string().contains(
            "the non-pressure forces: [explicit] in the checkpoint, [explicit, drift] here"
        ),
        "{e}"
    );

    // A checkpoint with the force restores where it is added again.
    let mut sim = Simulation::new(&scene).expect("valid");
    sim.add_force(Drift);
    steps(&mut sim, 2);
    let saved = sim.checkpoint();
    let mut resumed = Simulation::new(&scene).expect("valid");
    resumed.add_force(Drift);
    resumed.restore(saved).expect("the same forces");
    assert_eq!(resumed.steps(), 2);
}

#[test]
fn extra_vector_and_tensor_fields_are_saved_with_the_particles() {
    use sph_sim::kernels::math::Matrix;
    let (scene, _) = checkpoint_bytes();
    let mut sim = Simulation::new(&scene).expect("valid");
    steps(&mut sim, 2);
    let fluid = &mut sim.world_mut().fluid;
    let normal = fluid
        .insert_field("normal", sph_sim::Vector::ZERO)
        .expect("new name");
    let strain = fluid
        .insert_field("strain_rate_tensor", Matrix::ZERO)
        .expect("new name");
    let ids: Vec<u32> = fluid.id.clone();
    for (i, &id) in ids.iter().enumerate() {
        let x = id as sph_sim::Real;
        fluid.field_mut(normal).expect("key")[i] = sph_sim::Vector::new(x, -x, 0.5);
        let m = &mut fluid.field_mut(strain).expect("key")[i];
        m.x_axis.x = x;
        m.z_axis.y = -2.0 * x;
    }
    let saved: FluidParticles = sim.fluid().clone();
    let bytes = sim.checkpoint().to_bytes();
    let checkpoint = Checkpoint::from_bytes(&bytes, "test bytes").expect("readable");
    let restored = Simulation::from_checkpoint(&scene, checkpoint).expect("restores");
    assert_eq!(restored.fluid().vectors.len(), 1);
    assert_eq!(restored.fluid().tensors.len(), 1);
    assert_bitwise_equal(&saved, restored.fluid());
    assert!(
        restored.checkpoint().to_bytes() == bytes,
        "restore is exact"
    );
}

#[test]
fn reordering_the_world_moves_the_warm_starts_with_the_particles() {
    let (scene, _) = checkpoint_bytes();
    let mut sim = Simulation::new(&scene).expect("valid");
    steps(&mut sim, 3);
    let world = sim.world_mut();
    let n = world.fluid.len() as u32;
    let perm: Vec<u32> = (0..n).rev().collect();
    let ids = world.fluid.id.clone();
    let before = world.pressure.save_state();
    world.reorder_fluid(&perm).expect("a permutation");
    let after = world.pressure.save_state();
    let moved: Vec<u32> = perm.iter().map(|&p| ids[p as usize]).collect();
    assert_eq!(world.fluid.id, moved);
    // DFSPH's two warm starts, one value per particle, follow the same order.
    assert_eq!(before.entries().len(), 2);
    for ((name, old), (_, new)) in before.entries().iter().zip(after.entries()) {
        assert_eq!(old.len(), n as usize, "{name}");
        assert!(
            old.iter().any(|&x| x != 0.0),
            "{name} is all zero: the test would not see it"
        );
        let expected: Vec<u64> = perm.iter().map(|&p| old[p as usize].to_bits()).collect();
        let got: Vec<u64> = new.iter().map(|x| x.to_bits()).collect();
        assert!(got == expected, "{name} did not follow the particles");
    }
    // Not a permutation (too short, or an entry twice): refused, and nothing moves.
    let snapshot = world.fluid.clone();
    let state = world.pressure.save_state();
    let mut twice = perm.clone();
    twice[0] = twice[1];
    for bad in [&perm[1..], &twice[..]] {
        assert!(world.reorder_fluid(bad).is_err());
        assert_eq!(world.fluid, snapshot);
        assert_eq!(world.pressure.save_state(), state);
    }
}
