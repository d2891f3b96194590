//! Statistics a stage adds to `stats.csv`: columns it names in `Stage::statistics`, one per
//! material here, written after the built-in columns in pipeline order, with NaN where a step
//! recorded nothing.

// `x as f64` is a no-op in double precision but a conversion under the `f32` feature.
#![allow(clippy::unnecessary_cast)]

use sph_sim::stages::Advection;
use sph_sim::{
    Material, Observer, Real, Recorder, Scene, SimError, Simulation, Stage, StepStats, World,
};

/// Records the mean speed of each material's particles after `advect`, and the count of its
/// particles on odd steps only.
struct MaterialSpeeds {
    materials: Vec<String>,
}

impl MaterialSpeeds {
    const NAME: &'static str = "material-speeds";

    fn speed_column(material: &str) -> String {
        format!("mean_speed_{material}")
    }

    fn count_column(material: &str) -> String {
        format!("odd_step_particles_{material}")
    }
}

impl Stage for MaterialSpeeds {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn statistics(&self) -> Vec<String> {
        let mut columns: Vec<String> = self
            .materials
            .iter()
            .map(|m| Self::speed_column(m))
            .collect();
        columns.extend(self.materials.iter().map(|m| Self::count_column(m)));
        columns
    }

    fn run(&mut self, world: &mut World, stats: &mut StepStats) -> Result<(), SimError> {
        let f = &world.fluid;
        for (k, name) in self.materials.iter().enumerate() {
            let speeds: Vec<Real> = (0..f.len())
                .filter(|&i| f.material[i] as usize == k)
                .map(|i| f.velocity[i].length())
                .collect();
            let mean = speeds.iter().sum::<Real>() / speeds.len() as Real;
            stats.record(&Self::speed_column(name), mean as f64);
            if world.clock.step % 2 == 1 {
                stats.record(&Self::count_column(name), speeds.len() as f64);
            }
        }
        Ok(())
    }
}

fn two_blocks() -> Scene {
    Scene::builder("two-blocks")
        .particle_radius(0.01)
        .material(Material::newtonian("water", 1000.0, 1.0e-6))
        .material(Material::newtonian("oil", 900.0, 1.0e-4))
        .fluid_box("water", [0.02, 0.02, 0.02], [0.14, 0.12, 0.1])
        .fluid_box("oil", [0.18, 0.02, 0.02], [0.3, 0.12, 0.1])
        .container([0.0; 3], [0.32, 0.3, 0.12])
        .end_time(0.03)
        .fps(100.0)
        .build()
        .expect("valid scene")
}

#[test]
fn a_stage_adds_its_columns_to_stats_csv() {
    let scene = two_blocks();
    let mut sim = Simulation::new(&scene).expect("valid scene");
    let materials: Vec<String> = scene.materials.iter().map(|m| m.name.clone()).collect();
    sim.pipeline_mut()
        .insert_after(
            Advection::NAME,
            Box::new(MaterialSpeeds {
                materials: materials.clone(),
            }),
        )
        .expect("advect is there");
    assert_eq!(
        sim.pipeline().statistics(),
        [
            "mean_speed_water",
            "mean_speed_oil",
            "odd_step_particles_water",
            "odd_step_particles_oil"
        ]
    );

    let dir = std::env::temp_dir().join(format!("sph_statistics_test_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let recorder = Recorder::create(&dir, &sim, false).expect("output folder");
    // The same means, computed outside the stage after every step.
    struct Both {
        recorder: Recorder,
        expected: Vec<[f64; 2]>,
        counts: [f64; 2],
    }
    impl Observer for Both {
        fn on_step(&mut self, sim: &Simulation, stats: &StepStats) -> Result<(), SimError> {
            self.recorder.on_step(sim, stats)?;
            let f = sim.fluid();
            let mut row = [0.0; 2];
            for (k, mean) in row.iter_mut().enumerate() {
                let (sum, n) = (0..f.len())
                    .filter(|&i| f.material[i] as usize == k)
                    .fold((0.0, 0usize), |(s, n), i| {
                        (s + f.velocity[i].length(), n + 1)
                    });
                *mean = (sum / n as Real) as f64;
                self.counts[k] = n as f64;
            }
            self.expected.push(row);
            Ok(())
        }
    }
    let mut both = Both {
        recorder,
        expected: Vec::new(),
        counts: [0.0; 2],
    };
    sim.run(scene.end_time, &mut both).expect("stable");
    drop(both.recorder);

    let table = sph_io::read_csv(dir.join("stats.csv")).expect("stats.csv");
    let builtin = StepStats::COLUMNS.len();
    assert_eq!(&table.names[..builtin], StepStats::COLUMNS.as_slice());
    assert_eq!(
        &table.names[builtin..],
        sim.pipeline().statistics().as_slice()
    );
    assert_eq!(table.len(), both.expected.len());
    assert!(table.len() >= 4, "{} steps", table.len());
    let column = |name: &str| &table.columns[table.names.iter().position(|n| n == name).unwrap()];
    for (k, material) in materials.iter().enumerate() {
        let speeds = column(&format!("mean_speed_{material}"));
        let counts = column(&format!("odd_step_particles_{material}"));
        for (row, expected) in both.expected.iter().enumerate() {
            assert_eq!(speeds[row], expected[k], "{material}, row {row}");
            let step = table.columns[0][row] as u64;
            if step % 2 == 1 {
                assert_eq!(counts[row], both.counts[k], "{material}, step {step}");
            } else {
                assert!(
                    counts[row].is_nan(),
                    "{material}, step {step}: {}",
                    counts[row]
                );
            }
        }
        assert!(speeds.iter().any(|&s| s > 0.0), "{material} falls");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_scene_without_such_stages_keeps_its_header() {
    let sim = Simulation::new(&two_blocks()).expect("valid scene");
    assert!(sim.pipeline().statistics().is_empty());
    assert_eq!(
        StepStats::columns(sim.tracked_materials(), &sim.pipeline().statistics()),
        StepStats::COLUMNS.map(String::from).to_vec()
    );
}
