//! Errors of the simulation facade, composed from the errors of the layers below.

use thiserror::Error;

/// A scene that cannot be simulated: names where it came from, the JSON path of the offending
/// value and the reason.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{origin}: {path}: {reason}")]
pub struct SceneError {
    /// The scene file, or `built-in scene <name>`, or `scene <name>` for builder scenes.
    pub origin: String,
    /// JSON path of the offending value, e.g. `fluids[0].shape.max`.
    pub path: String,
    /// What is wrong with it.
    pub reason: String,
}

/// A simulation that went unstable: names the step, the simulated time and a particle id.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("simulation unstable at step {step}, t = {time:.6} s, particle id {particle}: {reason}")]
pub struct InstabilityError {
    /// Step number (the step that failed, counting from 1).
    pub step: u64,
    /// Simulated time at the start of the failing step (s).
    pub time: f64,
    /// Stable id of the offending particle.
    pub particle: u32,
    /// What happened.
    pub reason: String,
}

/// Everything that can stop a simulation.
#[derive(Debug, Error)]
pub enum SimError {
    /// The scene is invalid.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The simulation went unstable.
    #[error(transparent)]
    Unstable(#[from] InstabilityError),
    /// A solver failed (stable ids and parameters named in the message).
    #[error("solver failed at step {step}, t = {time:.6} s: {source}")]
    Solver {
        /// Step number.
        step: u64,
        /// Simulated time (s).
        time: f64,
        /// The solver error.
        #[source]
        source: sph_solvers::SolverError,
    },
    /// The neighbour search failed.
    #[error("neighbour search failed at step {step}: {source}")]
    Neighbors {
        /// Step number.
        step: u64,
        /// The search error.
        #[source]
        source: sph_neighbors::NeighborError,
    },
    /// Boundary sampling failed.
    #[error(transparent)]
    Boundary(#[from] sph_boundary::BoundaryError),
    /// Writing output failed.
    #[error(transparent)]
    Io(#[from] sph_io::IoError),
    /// A checkpoint cannot be read, or belongs to another scene.
    #[error(transparent)]
    Checkpoint(#[from] crate::CheckpointError),
    /// A user stage or callback failed.
    #[error("{0}")]
    Other(String),
}
