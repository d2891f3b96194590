//! The simulation facade: scenes, a pipeline of pluggable stages, and recording.
//!
//! A [`Scene`] (JSON or [`SceneBuilder`]) becomes a [`Simulation`]: particles and boundary
//! particles in structure-of-arrays storage, boxed solvers, and a [`Pipeline`] of [`Stage`]s
//! assembled from what the scene needs. See `ARCHITECTURE.md` for the data flow of one step.
#![warn(missing_docs)]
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
mod world;

pub use builder::SceneBuilder;
pub use checkpoint::{Checkpoint, CheckpointError};
pub use error::{InstabilityError, SceneError, SimError};
pub use recording::{FrameFormat, Recorder};
pub use scene::{Material, Scene};
pub use simulation::{Observer, Simulation};
pub use sizing::SceneSize;
pub use stages::{Pipeline, Stage};
pub use stats::{MaterialStats, RunSummary, StepStats};
pub use world::{World, WorldParts};

pub use sph_kernels::math::{Real, Vector};
pub use sph_rheology;
pub use sph_solvers;
