//! A stage of your own: a uniform push that drives the fluid of a periodic box.
//!
//! The push is inserted after the built-in `forces` stage, which overwrites the accelerations
//! with gravity and the viscosity, and adds to them (see the contract on `sph_sim::Stage`). It
//! declares that it reads and writes the accelerations, so that the pipeline refuses it before
//! `forces`, where nothing has written them yet. In a box that is periodic along every axis the
//! pressure forces cancel in pairs, so the mean velocity grows exactly as `a t`.
//!
//! `cargo run --release -p sph-sim --example custom_stage`

use sph_sim::stages::NonPressureForces;
use sph_sim::{
    Access, Field, Material, Real, Scene, SimError, Simulation, Stage, StepStats, Vector, World,
};

/// Adds `acceleration` (m/s^2) to every fluid particle.
pub struct Push {
    /// The acceleration added.
    pub acceleration: Vector,
}

impl Push {
    /// Stage name.
    pub const NAME: &'static str = "push";
}

impl Stage for Push {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn access(&self) -> Option<Access> {
        Some(Access::new(&[Field::Acceleration], &[Field::Acceleration]))
    }

    fn run(&mut self, world: &mut World, _stats: &mut StepStats) -> Result<(), SimError> {
        for a in &mut world.fluid.acceleration {
            *a += self.acceleration;
        }
        Ok(())
    }
}

/// What a run measured.
pub struct Outcome {
    /// Simulated time (s).
    pub time: Real,
    /// Mass-weighted mean velocity of the fluid (m/s).
    pub mean_velocity: Vector,
    /// The push's acceleration (m/s^2).
    pub acceleration: Vector,
}

/// A weightless, fully periodic box of water: 6 x 6 x 6 particles.
pub fn scene() -> Result<Scene, SimError> {
    let side = 0.3;
    Ok(Scene::builder("pushed-box")
        .particle_radius(0.025)
        .gravity([0.0, 0.0, 0.0])
        .material(Material::water())
        .fluid_box("water", [0.0; 3], [side; 3])
        .periodic([0.0; 3], [side; 3], [true; 3])
        .end_time(0.05)
        .build()?)
}

/// Runs the scene with the push placed after the stage `after` ([`NonPressureForces::NAME`] is
/// the right place).
pub fn run_with_push_after(after: &str) -> Result<Outcome, SimError> {
    let scene = scene()?;
    let acceleration = Vector::new(2.0, 0.0, 0.0);
    let mut sim = Simulation::new(&scene)?;
    sim.pipeline_mut()
        .insert_after(after, Box::new(Push { acceleration }))?;
    sim.run_until(scene.end_time, |_, _| Ok(()))?;
    let f = sim.fluid();
    let momentum: Vector = (0..f.len()).map(|i| f.mass[i] * f.velocity[i]).sum();
    Ok(Outcome {
        time: sim.time(),
        mean_velocity: momentum / sim.fluid_mass(),
        acceleration,
    })
}

/// The example: the push after the built-in forces.
pub fn run() -> Result<Outcome, SimError> {
    run_with_push_after(NonPressureForces::NAME)
}

fn main() -> Result<(), SimError> {
    let out = run()?;
    println!(
        "after {:.3} s the mean velocity is {:.6} m/s (a t = {:.6} m/s)",
        out.time,
        out.mean_velocity.x,
        out.acceleration.x * out.time
    );
    Ok(())
}
