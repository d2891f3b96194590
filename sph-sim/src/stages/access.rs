//! Declared field access: which fields of the world a stage reads and which it writes, and the
//! check that every field a stage reads is there when it runs.

use std::fmt;

/// A field of the [`crate::World`] that stages read and write.
///
/// The particle fields are the arrays of [`sph_solvers::FluidParticles`]; the step's
/// neighbourhood is two fields (the lists, and the kernel values on them); the step size is
/// one. A stage's own per-particle values are [`Field::Scalar`], by the name they have in
/// `fluid.scalars` and in the frames. Reordering the particles (the `neighbors` stage) moves
/// every field together and writes none.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Field {
    /// `fluid.position` (m).
    Position,
    /// `fluid.velocity` (m/s).
    Velocity,
    /// `fluid.acceleration` (m/s^2).
    Acceleration,
    /// `fluid.density` (kg/m^3).
    Density,
    /// `fluid.pressure` (Pa).
    Pressure,
    /// `fluid.viscosity`, each particle's kinematic viscosity (m^2/s).
    Viscosity,
    /// `fluid.mass` (kg).
    Mass,
    /// `fluid.rest_density` (kg/m^3).
    RestDensity,
    /// The step's neighbour lists and mirror images (`world.neighborhood`, without the kernel
    /// values).
    NeighborLists,
    /// The kernel values and gradients per pair of the neighbour lists.
    KernelCache,
    /// The step size `world.clock.dt` and `world.clock.flow_dt`.
    TimeStep,
    /// The corrected velocity gradients of the current velocities (`world.velocity_gradients`),
    /// which the pipeline empties after any stage that changes what they are computed from.
    VelocityGradient,
    /// A named per-particle field of `fluid.scalars`, such as `shear_rate`.
    Scalar(&'static str),
}

impl Field {
    /// The fields a step starts from: what the previous step (or the scene) left and nothing in
    /// the step has to compute first. Every other field must be written by an earlier stage of
    /// the same step before a stage reads it.
    pub const STEP_INPUTS: &'static [Field] = &[
        Field::Position,
        Field::Velocity,
        Field::Viscosity,
        Field::Mass,
        Field::RestDensity,
        Field::TimeStep,
    ];

    /// Whether a step starts with this field in place ([`Field::STEP_INPUTS`]).
    pub fn is_step_input(self) -> bool {
        Self::STEP_INPUTS.contains(&self)
    }

    /// The field's name: the particle array's or the scalar field's.
    pub fn name(self) -> &'static str {
        match self {
            Field::Position => "position",
            Field::Velocity => "velocity",
            Field::Acceleration => "acceleration",
            Field::Density => "density",
            Field::Pressure => "pressure",
            Field::Viscosity => "viscosity",
            Field::Mass => "mass",
            Field::RestDensity => "rest_density",
            Field::NeighborLists => "neighbor_lists",
            Field::KernelCache => "kernel_cache",
            Field::TimeStep => "dt",
            Field::VelocityGradient => "velocity_gradient",
            Field::Scalar(name) => name,
        }
    }
}

impl fmt::Display for Field {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// What a stage declares it reads and writes ([`crate::Stage::access`]).
///
/// A field a stage both reads and writes (velocity in the pressure solve) is in both lists;
/// reading it needs an earlier writer or a step input, as for any read.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Access {
    /// The fields the stage reads.
    pub reads: Vec<Field>,
    /// The fields the stage writes.
    pub writes: Vec<Field>,
}

impl Access {
    /// The access of a stage that reads `reads` and writes `writes`.
    pub fn new(reads: &[Field], writes: &[Field]) -> Self {
        Self {
            reads: reads.to_vec(),
            writes: writes.to_vec(),
        }
    }

    /// Whether the stage writes a field that the velocity gradients are computed from (the
    /// positions, velocities, densities or masses, or the neighbourhood), so that gradients
    /// computed before it are stale after it.
    pub fn changes_velocity_gradient(&self) -> bool {
        self.writes.iter().any(|f| {
            matches!(
                f,
                Field::Position
                    | Field::Velocity
                    | Field::Density
                    | Field::Mass
                    | Field::NeighborLists
                    | Field::KernelCache
            )
        })
    }
}

/// Lists fields by name, comma-separated, or `-` for none.
fn list(fields: &[Field]) -> String {
    if fields.is_empty() {
        return "-".into();
    }
    let names: Vec<&str> = fields.iter().map(|f| f.name()).collect();
    names.join(", ")
}

impl fmt::Display for Access {
    /// `reads a, b; writes c` (`-` for an empty list).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "reads {}; writes {}",
            list(&self.reads),
            list(&self.writes)
        )
    }
}

/// A stage reads a field that no stage before it writes and that is not an input of the step
/// ([`Field::STEP_INPUTS`]).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "stage `{stage}` reads `{field}`, which no stage before it writes and which is not an input \
     of the step (stages: {})",
    .stages.join(", ")
)]
pub struct AccessError {
    /// The stage that reads the field.
    pub stage: &'static str,
    /// The field it reads.
    pub field: Field,
    /// The stages of the pipeline that was checked, in order.
    pub stages: Vec<&'static str>,
}

/// Checks a sequence of stages' declared access, in order: every field a declared stage reads
/// is a step input or written by an earlier declared stage. A stage that declares nothing
/// (`None`) is not checked, and since it may write anything, reads after it are not either.
pub(crate) fn check(stages: &[(&'static str, Option<Access>)]) -> Result<(), AccessError> {
    let mut written: Vec<Field> = Vec::new();
    let mut undeclared_before = false;
    for (name, access) in stages {
        let Some(access) = access else {
            undeclared_before = true;
            continue;
        };
        let missing = access
            .reads
            .iter()
            .find(|f| !f.is_step_input() && !written.contains(f));
        if let (false, Some(&field)) = (undeclared_before, missing) {
            return Err(AccessError {
                stage: name,
                field,
                stages: stages.iter().map(|(n, _)| *n).collect(),
            });
        }
        written.extend(access.writes.iter().copied());
    }
    Ok(())
}
