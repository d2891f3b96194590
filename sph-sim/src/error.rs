//! Errors of the simulation facade, composed from the errors of the layers below.

use thiserror::Error;

/// A scene that cannot be simulated: names where it came from, the JSON path of the offending
/// value and the reason.
///
/// Where a lower crate refused the value (a solver parameter, a rheology, a boundary sampler,
/// the neighbour search), its typed error is kept as [`SceneError::source`] and
/// [`std::error::Error::source`]: the message of the scene error says what the scene asked for,
/// the source says why the lower crate refused it.
#[derive(Debug, Error)]
#[error("{origin}: {path}: {reason}")]
pub struct SceneError {
    /// The scene file, or `built-in scene <name>`, or `scene <name>` for builder scenes.
    pub origin: String,
    /// JSON path of the offending value, e.g. `fluids[0].shape.max`.
    pub path: String,
    /// What is wrong with it, at the level of the scene.
    pub reason: String,
    /// The error of the lower crate that refused the value, where there is one (boxed, so
    /// that a `Result` of a scene error stays small).
    #[source]
    pub source: Option<Box<SceneCause>>,
}

impl SceneError {
    /// An error of the scene itself, without a cause below it.
    pub fn new(
        origin: impl Into<String>,
        path: impl Into<String>,
        reason: impl Into<String>,
    ) -> Self {
        Self {
            origin: origin.into(),
            path: path.into(),
            reason: reason.into(),
            source: None,
        }
    }

    /// The same error, caused by `source`.
    pub fn caused_by(mut self, source: impl Into<SceneCause>) -> Self {
        self.source = Some(Box::new(source.into()));
        self
    }
}

/// The error of a lower crate that refused a value of a scene, the source of a [`SceneError`].
/// Its message is the lower crate's.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum SceneCause {
    /// The kernel cannot be built at the scene's support radius.
    #[error(transparent)]
    Kernel(#[from] sph_kernels::KernelError),
    /// The neighbour search refused the periodic domain or the particles.
    #[error(transparent)]
    Neighbors(#[from] sph_neighbors::NeighborError),
    /// A container or an obstacle cannot be built or sampled, or a mesh cannot be read.
    #[error(transparent)]
    Boundary(#[from] sph_boundary::BoundaryError),
    /// A solver refused a parameter.
    #[error(transparent)]
    Solver(#[from] sph_solvers::SolverError),
    /// A material's rheology is invalid.
    #[error(transparent)]
    Rheology(#[from] sph_rheology::RheologyError),
    /// The scene file cannot be read.
    #[error(transparent)]
    Io(#[from] sph_io::IoError),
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

/// An edit of the [`crate::Pipeline`] named a stage the pipeline does not have.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownStage {
    /// The name that was looked for.
    pub missing: String,
    /// The stages the pipeline has, in order.
    pub present: Vec<&'static str>,
    /// The stage that was to be inserted or put in place, if the edit was one of those.
    pub rejected: Option<&'static str>,
}

impl std::fmt::Display for UnknownStage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if let Some(stage) = self.rejected {
            write!(f, "cannot add stage `{stage}`: ")?;
        }
        write!(
            f,
            "the pipeline has no stage `{}` (its stages: {})",
            self.missing,
            self.present.join(", ")
        )
    }
}

impl std::error::Error for UnknownStage {}

/// An edit of the [`crate::Pipeline`] that was refused: it named a stage the pipeline does not
/// have, or it would leave a stage reading a field that no earlier stage writes.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum PipelineEditError {
    /// The edit named a stage the pipeline does not have.
    #[error(transparent)]
    UnknownStage(#[from] UnknownStage),
    /// After the edit a stage would read a field that nothing provides.
    #[error(transparent)]
    Access(#[from] crate::stages::AccessError),
}

/// A rejected insertion or replacement of a stage: what went wrong, and the stage itself, handed
/// back ([`PipelineError::into_stage`]). Converts into [`SimError::Pipeline`] (without the
/// stage).
pub struct PipelineError {
    /// What went wrong.
    pub error: PipelineEditError,
    stage: Box<dyn crate::Stage>,
}

impl PipelineError {
    pub(crate) fn new(error: PipelineEditError, stage: Box<dyn crate::Stage>) -> Self {
        Self { error, stage }
    }

    /// The stage that was not added.
    pub fn into_stage(self) -> Box<dyn crate::Stage> {
        self.stage
    }
}

/// Shows the stage by its name, so that stages need not implement `Debug`.
impl std::fmt::Debug for PipelineError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PipelineError")
            .field("error", &self.error)
            .field("stage", &self.stage.name())
            .finish()
    }
}

impl std::fmt::Display for PipelineError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.error.fmt(f)
    }
}

impl std::error::Error for PipelineError {}

impl From<PipelineError> for SimError {
    fn from(error: PipelineError) -> Self {
        SimError::Pipeline(error.error)
    }
}

impl From<UnknownStage> for SimError {
    fn from(error: UnknownStage) -> Self {
        SimError::Pipeline(error.into())
    }
}

/// A boxed error of user code (a stage, a viscosity model, a pressure solver), kept as the
/// source of a [`SimError`] so that the whole chain of causes survives.
pub type BoxedError = Box<dyn std::error::Error + Send + Sync + 'static>;

/// Everything that can stop a simulation.
///
/// Each variant's message describes its own level only; the cause, where there is one, is
/// [`std::error::Error::source`], so that a caller who prints the chain (as the `sph` command
/// does) prints every cause once.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum SimError {
    /// The scene is invalid.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The simulation went unstable.
    #[error(transparent)]
    Unstable(#[from] InstabilityError),
    /// A solver failed; the cause (`source`) names the particle by stable id or the parameter.
    #[error("solver failed at step {step}, t = {time:.6} s")]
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
    #[error("neighbour search failed at step {step}")]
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
    /// A stage of the pipeline failed with an error of its own (user stages use this through
    /// [`SimError::stage`]), or with an error that does not name the step (the pipeline wraps
    /// those).
    #[error("stage `{stage}` failed at step {step}, t = {time:.6} s")]
    Stage {
        /// Name of the stage ([`crate::Stage::name`]).
        stage: &'static str,
        /// Step number (set by the pipeline when the stage's error leaves it).
        step: u64,
        /// Simulated time at the start of the step (s; set by the pipeline).
        time: f64,
        /// The stage's error, with its own causes.
        #[source]
        source: BoxedError,
    },
    /// A viscosity model (or another model of user code) could not be built or used.
    #[error("viscosity model `{model}` failed")]
    Model {
        /// Name of the model ([`sph_rheology::ViscosityModel::name`]).
        model: &'static str,
        /// The model's error, with its own causes.
        #[source]
        source: BoxedError,
    },
    /// An edit of the pipeline was refused.
    #[error(transparent)]
    Pipeline(#[from] PipelineEditError),
    /// A user stage or callback failed with a message only.
    #[error("{0}")]
    Other(String),
}

impl SimError {
    /// The error `source` of the stage called `stage`, for `Stage::run` of user stages:
    /// `Err(SimError::stage(self.name(), my_error))`. The step and the time are filled in by
    /// the pipeline when the error leaves the stage (0 until then).
    pub fn stage(stage: &'static str, source: impl Into<BoxedError>) -> Self {
        SimError::Stage {
            stage,
            step: 0,
            time: 0.0,
            source: source.into(),
        }
    }

    /// The error `source` of the viscosity model called `model`.
    pub fn model(model: &'static str, source: impl Into<BoxedError>) -> Self {
        SimError::Model {
            model,
            source: source.into(),
        }
    }
}
