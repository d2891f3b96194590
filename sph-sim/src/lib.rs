//! The simulation facade: scenes, a pipeline of pluggable stages, and recording.
//!
//! A [`Scene`] (JSON or [`SceneBuilder`]) becomes a [`Simulation`]: particles and boundary
//! particles in structure-of-arrays storage, boxed solvers, and a [`Pipeline`] of [`Stage`]s
//! assembled from what the scene needs. See `ARCHITECTURE.md` for the data flow of one step,
//! and [`Stage`] for what each stage writes and where a stage of your own goes.
//!
//! This crate is the one dependency a program needs: the crates below it are re-exported as
//! modules ([`kernels`], [`neighbors`], [`boundary`], [`solvers`], [`rheology`], [`io`]), and the
//! types a custom stage, viscosity model or pressure solver implements or uses are re-exported
//! at the root. The `examples/` folder of this crate has one of each.
//!
//! ```
//! use sph_sim::stages::NonPressureForces;
//! use sph_sim::{Access, Field, Material, Scene, SimError, Simulation, Stage, StepStats, World};
//!
//! /// A user stage: a steady push along x, added after the built-in forces.
//! struct Push;
//!
//! impl Push {
//!     const NAME: &'static str = "push";
//! }
//!
//! impl Stage for Push {
//!     fn name(&self) -> &'static str {
//!         Self::NAME
//!     }
//!     fn access(&self) -> Option<Access> {
//!         Some(Access::new(&[Field::Acceleration], &[Field::Acceleration]))
//!     }
//!     fn run(&mut self, world: &mut World, _stats: &mut StepStats) -> Result<(), SimError> {
//!         world.fluid.acceleration.iter_mut().for_each(|a| a.x += 1.0);
//!         Ok(())
//!     }
//! }
//!
//! # fn main() -> Result<(), SimError> {
//! let scene = Scene::builder("tiny")
//!     .particle_radius(0.05)
//!     .material(Material::water())
//!     .fluid_box("water", [0.0, 0.0, 0.0], [0.3, 0.3, 0.3])
//!     .container([0.0, 0.0, 0.0], [0.6, 0.4, 0.3])
//!     .end_time(0.01)
//!     .build()?;
//! let mut sim = Simulation::new(&scene)?;
//! sim.pipeline_mut().insert_after(NonPressureForces::NAME, Box::new(Push))?;
//! assert!(sim.pipeline_mut().insert_after("forcez", Box::new(Push)).is_err());
//! // Before `forces` nothing has written the accelerations yet: refused, naming both.
//! let err = sim.pipeline_mut().insert_before(NonPressureForces::NAME, Box::new(Push));
//! assert!(err.unwrap_err().to_string().contains("`push` reads `acceleration`"));
//! sim.step()?;
//! assert!(sim.fluid().velocity.iter().all(|v| v.x > 0.0));
//! # Ok(())
//! # }
//! ```
#![warn(missing_docs)]
#![forbid(unsafe_code)]
// `x as f64` is a no-op in double precision but a conversion under the `f32` feature.
#![allow(clippy::unnecessary_cast)]

pub mod analytic;
mod builder;
pub mod checkpoint;
mod error;
pub mod recording;
pub mod scene;
pub mod scenes;
mod setup;
mod simulation;
pub mod sizing;
pub mod stages;
mod stats;
pub mod taylor_green;
mod world;

pub use builder::SceneBuilder;
pub use checkpoint::{Checkpoint, CheckpointError};
pub use error::{
    BoxedError, InstabilityError, PipelineEditError, PipelineError, SceneCause, SceneError,
    SimError, UnknownStage,
};
pub use recording::{FrameFormat, Recorder};
pub use scene::{Material, Scene};
pub use simulation::{Observer, Simulation};
pub use sizing::SceneSize;
pub use stages::{Access, Field, Pipeline, PipelineBuilder, Stage};
pub use stats::{MaterialStats, RunSummary, StepStats};
pub use world::{Clock, StepParameters, World, WorldParts};

/// Boundary handling (`sph-boundary`): mirror walls, boundary particles, samplers.
pub use sph_boundary as boundary;
/// File formats (`sph-io`): PLY frames, CSV, JSON.
pub use sph_io as io;
/// Kernels and precision (`sph-kernels`).
pub use sph_kernels as kernels;
/// Neighbour search (`sph-neighbors`): grids, CSR lists, periodic domains.
pub use sph_neighbors as neighbors;
/// Viscosity models of generalised-Newtonian fluids (`sph-rheology`).
pub use sph_rheology as rheology;
/// Pressure and viscosity solvers and the particle storage (`sph-solvers`).
pub use sph_solvers as solvers;

// What a custom stage, viscosity model or pressure solver needs, at the root.
#[doc(inline)]
pub use sph_kernels::math::{Real, Vector};
#[doc(inline)]
pub use sph_kernels::{Kernel, KernelChoice};
#[doc(inline)]
pub use sph_rheology::{Trend, ViscosityBounds, ViscosityModel};
#[doc(inline)]
pub use sph_solvers::{
    FluidParticles, ForceReport, NeighborPair, Neighborhood, NonPressureForce, PressureSolver,
    SolveReport, SolverError, StepContext,
};

// The crate names of the previous release (`sph_sim::sph_solvers::...`).
#[doc(hidden)]
pub use sph_rheology;
#[doc(hidden)]
pub use sph_solvers;
