//! The [`Simulation`]: a world, a pipeline and a clock.

use std::path::Path;
use std::sync::Arc;

use sph_kernels::math::{Real, Vector};
use sph_rheology::ViscosityModel;
use sph_solvers::{FluidParticles, Neighborhood, NonPressureForce};

use crate::scene::Scene;
use crate::stages::{Pipeline, PipelineBuilder};
use crate::world::{Clock, StepParameters};
use crate::{Checkpoint, RunSummary, SimError, StepStats, World};

/// Receives the steps and frames of a run (see [`Simulation::run`]).
pub trait Observer {
    /// After every step.
    fn on_step(&mut self, _sim: &Simulation, _stats: &StepStats) -> Result<(), SimError> {
        Ok(())
    }
    /// At every frame time (frame 0 is the initial state).
    fn on_frame(&mut self, _sim: &Simulation, _frame: usize) -> Result<(), SimError> {
        Ok(())
    }
    /// Asked after each step and its frames: `true` ends the run there, before `end_time`
    /// (an interrupted run keeps every frame and step it completed).
    fn stop_requested(&mut self) -> bool {
        false
    }
}

/// An SPH simulation built from a [`Scene`].
pub struct Simulation {
    world: World,
    pipeline: Pipeline,
    scene: Scene,
    last: StepStats,
    next_frame: usize,
    tracked_materials: Vec<String>,
}

impl Simulation {
    /// Builds the simulation of a scene (validated first).
    pub fn new(scene: &Scene) -> Result<Self, SimError> {
        Self::with_origin(scene, &format!("scene {}", scene.name))
    }

    /// Like [`Simulation::new`], naming `origin` (a file, a built-in scene) in scene errors.
    pub fn with_origin(scene: &Scene, origin: &str) -> Result<Self, SimError> {
        Self::build(scene, origin, &[], true)
    }

    /// Like [`Simulation::new`], with viscosity models of the caller's: each `(material,
    /// model)` pair replaces the `viscosity` or `rheology` of the scene's material of that name.
    /// The strain-rate and rheology stages and the viscous time-step bound then use the model
    /// as they use the built-in ones (the bound from [`ViscosityModel::bounds`]).
    ///
    /// Fails with a [`SceneError`](crate::SceneError) for a material the scene does not have
    /// or for bounds that are not finite with `0 < min <= max`.
    pub fn with_viscosity_models(
        scene: &Scene,
        models: &[(&str, Arc<dyn ViscosityModel>)],
    ) -> Result<Self, SimError> {
        Self::build(scene, &format!("scene {}", scene.name), models, true)
    }

    /// The simulation of `scene`, settled first (its `settle`) when `settle` is set.
    fn build(
        scene: &Scene,
        origin: &str,
        models: &[(&str, Arc<dyn ViscosityModel>)],
        settle: bool,
    ) -> Result<Self, SimError> {
        let built = crate::setup::build(scene, origin, models)?;
        let h = scene.support_radius();
        let mut neighborhood = Neighborhood {
            support_radius: h,
            periodicity: built.periodicity,
            ..Neighborhood::default()
        };
        neighborhood.fluid = sph_neighbors::NeighborLists::new();
        let rheology = built.rheology;
        let transport = built.transport;
        let world = World {
            fluid: built.fluid,
            boundary: built.boundary,
            walls: built.walls,
            neighborhood,
            pressure: built.pressure,
            forces: built.viscosity,
            params: StepParameters {
                time_stepping: built.time_stepping,
                gravity: crate::setup::v(scene.gravity),
                gravity_ramp: scene.gravity_ramp,
                particle_radius: scene.particle_radius,
                kernel: scene.kernel,
                domain: built.domain,
                max_speed: built.max_speed,
            },
            clock: Clock {
                dt: built.initial_dt,
                flow_dt: built.initial_dt,
                ..Clock::default()
            },
            velocity_gradients: Default::default(),
        };
        let tracked_materials = match rheology {
            Some(_) => scene.materials.iter().map(|m| m.name.clone()).collect(),
            None => Vec::new(),
        };
        let pipeline = PipelineBuilder::new(scene, &world)
            .rheology(rheology)
            .transport(transport)
            .build()?;
        let mut sim = Self {
            world,
            pipeline,
            scene: scene.clone(),
            last: StepStats::default(),
            next_frame: 0,
            tracked_materials,
        };
        if let Some(config) = scene.settle {
            if settle {
                sim.settle(&config)?;
            }
            // Gravity is at full strength in the settled state.
            sim.world.params.gravity_ramp = 0.0;
        }
        Ok(sim)
    }

    /// The scene's settling phase (see [`crate::scene::SettleConfig`]): the lattice jittered,
    /// then the scene's steps with damped velocities for `duration`, then the clock back at
    /// zero and the particles at rest. The solvers keep their state of the last step.
    fn settle(&mut self, config: &crate::scene::SettleConfig) -> Result<(), SimError> {
        let spacing = 2.0 * self.world.params.particle_radius;
        let amplitude = 2.0 * config.jitter * spacing;
        let periodicity = self.world.neighborhood.periodicity;
        // A fixed sequence (a linear congruential generator), uniform in [-0.5, 0.5).
        let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut uniform = move || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as Real / (1u64 << 53) as Real - 0.5
        };
        // Displacements across gravity: they seed the sideways give of the lattice's top layer
        // without compressing its columns.
        let down = self.world.params.gravity.normalize_or_zero();
        let fluid = &mut self.world.fluid;
        for x in &mut fluid.position {
            let d = Vector::new(uniform(), uniform(), uniform());
            *x = periodicity.wrap(*x + amplitude * (d - d.dot(down) * down));
        }
        // The materials' own viscosities, by particle id, to restore afterwards.
        let own = config.viscosity.map(|nu| {
            let mut by_id = vec![0.0; fluid.len()];
            for (i, v) in fluid.viscosity.iter_mut().enumerate() {
                by_id[fluid.id[i] as usize] = *v;
                *v = nu;
            }
            by_id
        });
        // As in `run`: a step that lands within round-off of the end is the last one, so
        // that no sliver step follows it.
        let end = config.duration * (1.0 - 1e-12);
        while self.world.clock.time < end {
            self.world.clock.next_stop = Some(config.duration);
            let result = self.step().map(|stats| stats.dt);
            self.world.clock.next_stop = None;
            let dt = result?;
            let velocity = &mut self.world.fluid.velocity;
            if config.damping_time > 0.0 {
                let damping = (-dt / config.damping_time).exp();
                velocity.iter_mut().for_each(|v| *v *= damping);
            } else {
                // A packing: the particles move only within each step.
                velocity.fill(Vector::ZERO);
            }
        }
        let fluid = &mut self.world.fluid;
        fluid.velocity.fill(Vector::ZERO);
        if let Some(own) = own {
            for (i, v) in fluid.viscosity.iter_mut().enumerate() {
                *v = own[fluid.id[i] as usize];
            }
        }
        self.world.clock.time = 0.0;
        self.world.clock.step = 0;
        self.last = StepStats::default();
        Ok(())
    }

    /// The state between two steps, from which [`Simulation::from_checkpoint`] continues the
    /// run bit for bit.
    pub fn checkpoint(&self) -> Checkpoint {
        Checkpoint::capture(&self.scene, &self.world, &self.pipeline, self.next_frame)
    }

    /// Writes [`Simulation::checkpoint`] to `path` atomically (see [`Checkpoint::write`]).
    pub fn write_checkpoint(&self, path: &Path) -> Result<(), SimError> {
        Ok(self.checkpoint().write(path)?)
    }

    /// The simulation of `scene` in the state of `checkpoint`, which must have been taken of
    /// the same scene (only `end_time` may differ). Its next steps and frames are those the
    /// checkpointed run would have made.
    pub fn from_checkpoint(scene: &Scene, checkpoint: Checkpoint) -> Result<Self, SimError> {
        // The checkpoint holds the settled state: the scene is not settled again.
        let mut sim = Self::build(scene, &format!("scene {}", scene.name), &[], false)?;
        sim.restore(checkpoint)?;
        Ok(sim)
    }

    /// Puts this simulation into the state of `checkpoint`, which must have been taken of this
    /// simulation's scene (only `end_time` may differ). On error the simulation may be left
    /// partly restored: build it anew before running it.
    pub fn restore(&mut self, checkpoint: Checkpoint) -> Result<(), SimError> {
        self.next_frame = checkpoint.restore(&self.scene, &mut self.world, &mut self.pipeline)?;
        Ok(())
    }

    /// [`Simulation::from_checkpoint`] with the checkpoint file at `path`.
    pub fn resume(scene: &Scene, path: &Path) -> Result<Self, SimError> {
        Self::from_checkpoint(scene, Checkpoint::read(path)?)
    }

    /// The frame the next frame time will write (1 after the initial frame 0).
    pub fn next_frame(&self) -> usize {
        self.next_frame
    }

    /// Names of the materials whose mean viscosity and shear rate each step records
    /// ([`StepStats::materials`], columns of `stats.csv`): every material of a scene with a
    /// shear-dependent viscosity, none otherwise.
    pub fn tracked_materials(&self) -> &[String] {
        &self.tracked_materials
    }

    /// Advances by one time step.
    pub fn step(&mut self) -> Result<&StepStats, SimError> {
        let start = std::time::Instant::now();
        self.world.clock.step += 1;
        let mut stats = StepStats {
            step: self.world.clock.step,
            ..StepStats::default()
        };
        // The stages run on a worker of the rayon pool (the caller's, when it is one), so that
        // their parallel loops fork from inside the pool instead of each being handed to it
        // from outside and waited for (ARCHITECTURE.md, `sph-neighbors`' `parallel`).
        let (pipeline, world) = (&mut self.pipeline, &mut self.world);
        let outcome = rayon::scope(|_| pipeline.run(world, &mut stats));
        if let Err(e) = outcome {
            self.world.clock.step -= 1;
            return Err(e);
        }
        self.world.clock.time += self.world.clock.dt;
        self.world.clock.last_pressure_iterations = stats.pressure_iterations;
        stats.time = self.world.clock.time;
        stats.dt = self.world.clock.dt;
        stats.wall_seconds = start.elapsed().as_secs_f64();
        self.last = stats;
        Ok(&self.last)
    }

    /// Runs until `end_time`, reporting steps and frames (at the scene's frame rate) to
    /// `observer`, or until the observer asks to stop ([`Observer::stop_requested`]; the run
    /// then ends after a whole step, at [`Simulation::time`]). Frames continue their numbering
    /// across calls.
    pub fn run(
        &mut self,
        end_time: Real,
        observer: &mut dyn Observer,
    ) -> Result<RunSummary, SimError> {
        let mut summary = RunSummary::default();
        let frame_dt = 1.0 / self.scene.fps;
        let tolerance = 1e-9 * frame_dt;
        // `next_frame` moves on before the observer sees a frame, so that a checkpoint written
        // there resumes after it.
        if self.next_frame == 0 {
            self.next_frame = 1;
            observer.on_frame(self, 0)?;
        }
        while self.world.clock.time < end_time - tolerance {
            self.world.clock.next_stop = Some(end_time.min(self.next_frame as Real * frame_dt));
            let result = self.step().map(|_| ());
            self.world.clock.next_stop = None;
            result?;
            summary.add(&self.last);
            observer.on_step(self, &self.last)?;
            while self.world.clock.time >= self.next_frame as Real * frame_dt - tolerance {
                self.next_frame += 1;
                observer.on_frame(self, self.next_frame - 1)?;
            }
            if observer.stop_requested() {
                break;
            }
        }
        Ok(summary)
    }

    /// Runs until `end_time`, calling `on_frame(sim, frame)` at every frame.
    pub fn run_until(
        &mut self,
        end_time: Real,
        on_frame: impl FnMut(&Simulation, usize) -> Result<(), SimError>,
    ) -> Result<RunSummary, SimError> {
        struct Frames<F>(F);
        impl<F: FnMut(&Simulation, usize) -> Result<(), SimError>> Observer for Frames<F> {
            fn on_frame(&mut self, sim: &Simulation, frame: usize) -> Result<(), SimError> {
                (self.0)(sim, frame)
            }
        }
        self.run(end_time, &mut Frames(on_frame))
    }

    /// Simulated time (s).
    pub fn time(&self) -> Real {
        self.world.clock.time
    }

    /// Steps completed.
    pub fn steps(&self) -> u64 {
        self.world.clock.step
    }

    /// Statistics of the last step.
    pub fn last_stats(&self) -> &StepStats {
        &self.last
    }

    /// The scene this simulation was built from.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// Fluid particles.
    pub fn fluid(&self) -> &FluidParticles {
        &self.world.fluid
    }

    /// The world (particles, solvers, neighbourhood).
    pub fn world(&self) -> &World {
        &self.world
    }

    /// Mutable world, for user code between steps.
    pub fn world_mut(&mut self) -> &mut World {
        &mut self.world
    }

    /// Adds a non-pressure force of user code after the scene's own (the viscosity): the
    /// `forces` stage adds its acceleration after theirs in every step, and the `time-step`
    /// stage honours its [`NonPressureForce::max_time_step`]. Checkpoints record the forces
    /// by name, so a run restored with [`Simulation::restore`] needs the same forces added
    /// before.
    pub fn add_force(&mut self, force: impl NonPressureForce + 'static) {
        self.world.forces.push(Box::new(force));
    }

    /// The pipeline: its stages and what each reads and writes ([`Pipeline::access`]).
    pub fn pipeline(&self) -> &Pipeline {
        &self.pipeline
    }

    /// The pipeline, to insert, replace or remove stages.
    pub fn pipeline_mut(&mut self) -> &mut Pipeline {
        &mut self.pipeline
    }

    /// Names of the pipeline's stages in order.
    pub fn stage_names(&self) -> Vec<&'static str> {
        self.pipeline.names()
    }

    /// Total fluid mass (kg).
    pub fn fluid_mass(&self) -> Real {
        self.world.fluid.mass.iter().sum()
    }

    /// Gravity (m/s^2).
    pub fn gravity(&self) -> Vector {
        self.world.params.gravity
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Material;

    /// Asks to stop once it has seen `stop_after` steps.
    struct StopAfter {
        stop_after: u64,
        steps: u64,
        frames: usize,
    }

    impl Observer for StopAfter {
        fn on_step(&mut self, _sim: &Simulation, _stats: &StepStats) -> Result<(), SimError> {
            self.steps += 1;
            Ok(())
        }
        fn on_frame(&mut self, _sim: &Simulation, _frame: usize) -> Result<(), SimError> {
            self.frames += 1;
            Ok(())
        }
        fn stop_requested(&mut self) -> bool {
            self.steps >= self.stop_after
        }
    }

    #[test]
    fn a_stop_request_ends_the_run_after_a_whole_step() {
        let scene = Scene::builder("stop")
            .particle_radius(0.02)
            .material(Material::water())
            .fluid_box("water", [0.0, 0.0, 0.0], [0.2, 0.2, 0.2])
            .container([0.0, 0.0, 0.0], [0.4, 0.4, 0.2])
            .end_time(1.0)
            .build()
            .unwrap();
        let mut sim = Simulation::new(&scene).unwrap();
        let mut observer = StopAfter {
            stop_after: 3,
            steps: 0,
            frames: 0,
        };
        let summary = sim.run(1.0, &mut observer).unwrap();
        assert_eq!((summary.steps, sim.steps(), observer.steps), (3, 3, 3));
        assert!(sim.time() > 0.0 && sim.time() < 0.1, "t = {}", sim.time());
        assert_eq!(observer.frames, 1, "the initial frame");
    }
}
