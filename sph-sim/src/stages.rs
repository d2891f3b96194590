//! The pipeline and its built-in stages.
//!
//! A [`Pipeline`] is an ordered list of boxed [`Stage`]s assembled from the scene: a scene
//! without boundaries has no boundary correction stage, an inviscid one no viscosity work. User
//! code can insert, replace or remove stages by name.

use sph_kernels::math::{Real, Vector};
use sph_kernels::{Kernel, KernelChoice, KernelVisitor};
use sph_neighbors::{CompactHashGrid, morton_permutation};
use sph_solvers::{Neighborhood, SavedState, StateError, compute_density, parallel};

use crate::{InstabilityError, PipelineError, SimError, StepStats, UnknownStage, World};

/// Wraps a solver error with the step and time it happened at.
fn solver_failed(step: u64, time: Real) -> impl Fn(sph_solvers::SolverError) -> SimError {
    move |source| SimError::Solver {
        step,
        time: time as f64,
        source,
    }
}

/// One stage of the time step.
///
/// # The step's contract
///
/// A stage reads and writes the [`World`]; its fields are public. The built-in stages run in
/// this order (those in parentheses only where the scene needs them) and own these fields:
///
/// | stage | writes | reads |
/// |---|---|---|
/// | `neighbors` | particle order (every `reorder_interval` steps), `neighborhood` lists, ghosts | positions |
/// | `kernel` | `neighborhood` kernel values and gradients per pair | positions, lists |
/// | `density` | `fluid.density` | masses, kernel cache |
/// | `divergence` / `equation-of-state` | `fluid.velocity` (DFSPH), `fluid.pressure` (WCSPH) | density |
/// | (`strain-rate`, `rheology`) | fields `shear_rate`, `fluid.viscosity` | velocities |
/// | `forces` | `fluid.acceleration`: **overwritten** with gravity, then viscosity added | velocities, viscosity |
/// | `time-step` | `world.dt`, `world.flow_dt` | velocities, accelerations |
/// | `predict` | `fluid.velocity += dt * acceleration` | accelerations |
/// | `pressure` | `fluid.velocity` (pressure correction), `fluid.pressure` | predicted velocities |
/// | `advect` | `fluid.position` | velocities |
/// | (`boundary-correction`) | positions and velocities near walls | positions |
/// | `stability` | nothing (stops the run) | positions, velocities |
///
/// What this means for a user stage:
///
/// - **A force** goes *after* `forces` and *before* `time-step`, and *adds* to
///   `fluid.acceleration` (m/s^2, per unit mass). A stage before `forces` has no effect on the
///   accelerations, since `forces` overwrites them; one after `predict` acts only in the next
///   step.
/// - **Neighbour data** (`world.neighborhood`, [`World::parts`] for a
///   [`sph_solvers::StepContext`]) is valid from `kernel` until `advect` moves the particles.
///   Particle indices change when `neighbors` reorders the particles; `fluid.id` is stable.
/// - **Per-particle fields of a stage's own** go into `fluid.scalars`
///   ([`sph_solvers::FluidParticles::scalar_mut_or_insert`]): they are reordered with the
///   particles and written into the frames.
/// - **Errors** of a stage's own are reported with [`SimError::stage`], which keeps the error's
///   chain of causes.
///
/// State a stage keeps between steps (anything in `self` that the next step reads) must be in
/// a checkpoint: such a stage implements [`Stage::save_state`] and [`Stage::restore_state`].
/// Caches that the stage rebuilds from the world before reading them are not state.
pub trait Stage: Send {
    /// Name, used for timing reports and to address the stage in the pipeline.
    fn name(&self) -> &'static str;
    /// Runs the stage on the world, recording what it measured in `stats`.
    fn run(&mut self, world: &mut World, stats: &mut StepStats) -> Result<(), SimError>;
    /// The state the stage carries from one step into the next, for a checkpoint. Stages
    /// without such state keep the default, which saves nothing.
    fn save_state(&self) -> SavedState {
        SavedState::new()
    }
    /// Restores what [`Stage::save_state`] returned. The default accepts only an empty state.
    fn restore_state(&mut self, state: SavedState) -> Result<(), StateError> {
        state.finish()
    }
}

/// An ordered list of stages, addressed by name.
///
/// Edits that name a stage the pipeline does not have fail with an error that names it and
/// lists the stages present; an insertion or replacement hands the rejected stage back inside
/// the error ([`PipelineError::into_stage`]).
#[derive(Default)]
pub struct Pipeline {
    stages: Vec<Box<dyn Stage>>,
}

impl Pipeline {
    /// An empty pipeline.
    pub fn new() -> Self {
        Self::default()
    }

    /// Appends a stage.
    pub fn push(&mut self, stage: Box<dyn Stage>) {
        self.stages.push(stage);
    }

    /// Stage names in order.
    pub fn names(&self) -> Vec<&'static str> {
        self.stages.iter().map(|s| s.name()).collect()
    }

    /// Whether the pipeline has a stage called `name`.
    pub fn contains(&self, name: &str) -> bool {
        self.position(name).is_some()
    }

    fn position(&self, name: &str) -> Option<usize> {
        self.stages.iter().position(|s| s.name() == name)
    }

    /// The index of the stage `name`, or the error that hands `stage` back.
    fn position_for(
        &self,
        name: &str,
        stage: Box<dyn Stage>,
    ) -> Result<(usize, Box<dyn Stage>), PipelineError> {
        match self.position(name) {
            Some(i) => Ok((i, stage)),
            None => Err(PipelineError::new(name, self.names(), stage)),
        }
    }

    /// Inserts `stage` before the stage called `name`.
    pub fn insert_before(
        &mut self,
        name: &str,
        stage: Box<dyn Stage>,
    ) -> Result<(), PipelineError> {
        let (i, stage) = self.position_for(name, stage)?;
        self.stages.insert(i, stage);
        Ok(())
    }

    /// Inserts `stage` after the stage called `name`.
    pub fn insert_after(&mut self, name: &str, stage: Box<dyn Stage>) -> Result<(), PipelineError> {
        let (i, stage) = self.position_for(name, stage)?;
        self.stages.insert(i + 1, stage);
        Ok(())
    }

    /// Replaces the stage called `name`, returning the old one.
    pub fn replace(
        &mut self,
        name: &str,
        stage: Box<dyn Stage>,
    ) -> Result<Box<dyn Stage>, PipelineError> {
        let (i, stage) = self.position_for(name, stage)?;
        Ok(std::mem::replace(&mut self.stages[i], stage))
    }

    /// Removes the stage called `name`, returning it.
    pub fn remove(&mut self, name: &str) -> Result<Box<dyn Stage>, UnknownStage> {
        match self.position(name) {
            Some(i) => Ok(self.stages.remove(i)),
            None => Err(UnknownStage {
                missing: name.to_string(),
                present: self.names(),
                rejected: None,
            }),
        }
    }

    /// Every stage's name and saved state, in order (for a checkpoint).
    pub(crate) fn save_states(&self) -> Vec<(String, SavedState)> {
        self.stages
            .iter()
            .map(|s| (s.name().to_string(), s.save_state()))
            .collect()
    }

    /// Restores the states [`Pipeline::save_states`] returned: the stage names must be this
    /// pipeline's, in order. On error, names the stage and what is wrong.
    pub(crate) fn restore_states(
        &mut self,
        states: Vec<(String, SavedState)>,
    ) -> Result<(), (String, String)> {
        let saved: Vec<&str> = states.iter().map(|(n, _)| n.as_str()).collect();
        if saved != self.names() {
            return Err((
                "pipeline".into(),
                format!(
                    "the checkpoint's stages are {}, this simulation's are {}",
                    saved.join(" > "),
                    self.names().join(" > ")
                ),
            ));
        }
        for (stage, (name, state)) in self.stages.iter_mut().zip(states) {
            stage
                .restore_state(state)
                .map_err(|e| (format!("stage `{name}`"), e.to_string()))?;
        }
        Ok(())
    }

    /// Runs every stage once, timing each.
    pub(crate) fn run(&mut self, world: &mut World, stats: &mut StepStats) -> Result<(), SimError> {
        stats.stage_seconds.clear();
        for stage in &mut self.stages {
            let start = std::time::Instant::now();
            stage.run(world, stats)?;
            stats
                .stage_seconds
                .push((stage.name(), start.elapsed().as_secs_f64()));
        }
        Ok(())
    }
}

/// Rebuilds the fluid grid and finds fluid-fluid neighbours, the mirror images of the fluid
/// across container faces and their fluid neighbours, and the fluid-boundary neighbours; every
/// `reorder_interval` steps it first sorts the particles along a Morton curve. Its grids are
/// caches, rebuilt from the positions in every step, and the reordering follows the step
/// number: the stage has no state to save.
pub struct NeighborSearch {
    reorder_interval: u32,
    fluid_grid: Option<CompactHashGrid>,
    boundary_grid: Option<CompactHashGrid>,
    ghost_grid: Option<CompactHashGrid>,
}

impl NeighborSearch {
    /// A search; `reorder_interval = 0` never reorders.
    pub fn new(reorder_interval: u32) -> Self {
        Self {
            reorder_interval,
            fluid_grid: None,
            boundary_grid: None,
            ghost_grid: None,
        }
    }
}

struct EvaluateKernel<'a> {
    neighborhood: &'a mut Neighborhood,
    fluid: &'a [Vector],
    boundary: &'a [Vector],
}

impl KernelVisitor for EvaluateKernel<'_> {
    type Output = ();
    fn visit<K: Kernel>(self, kernel: K) {
        self.neighborhood
            .evaluate_kernel(&kernel, self.fluid, self.boundary);
    }
}

impl Stage for NeighborSearch {
    fn name(&self) -> &'static str {
        "neighbors"
    }

    fn run(&mut self, world: &mut World, _stats: &mut StepStats) -> Result<(), SimError> {
        let h = world.neighborhood.support_radius;
        let step = world.step;
        let nerr = |source| SimError::Neighbors { step, source };
        if self.reorder_interval > 0 && (step - 1).is_multiple_of(self.reorder_interval as u64) {
            let perm = morton_permutation(&world.fluid.position, h);
            world
                .reorder_fluid(&perm)
                .map_err(solver_failed(step, world.time))?;
        }
        let periodicity = world.neighborhood.periodicity;
        match &mut self.fluid_grid {
            Some(g) => g.rebuild(&world.fluid.position).map_err(nerr)?,
            None => {
                self.fluid_grid = Some(
                    CompactHashGrid::build(&world.fluid.position, h, &periodicity).map_err(nerr)?,
                )
            }
        }
        let grid = self.fluid_grid.as_ref().expect("built above");
        grid.query_self(&world.fluid.position, h, &mut world.neighborhood.fluid)
            .map_err(nerr)?;
        if !world.walls.is_empty() {
            let nb = &mut world.neighborhood;
            world
                .walls
                .generate(&world.fluid.position, h, &mut nb.ghosts);
            match &mut self.ghost_grid {
                Some(g) => g.rebuild(&nb.ghosts.position).map_err(nerr)?,
                None => {
                    self.ghost_grid = Some(
                        CompactHashGrid::build(&nb.ghosts.position, h, &periodicity)
                            .map_err(nerr)?,
                    )
                }
            }
            let ggrid = self.ghost_grid.as_ref().expect("built above");
            ggrid
                .query(&nb.ghosts.position, &world.fluid.position, h, &mut nb.ghost)
                .map_err(nerr)?;
        }
        if !world.boundary.is_empty() {
            if self.boundary_grid.is_none() {
                self.boundary_grid = Some(
                    CompactHashGrid::build(&world.boundary.position, h, &periodicity)
                        .map_err(nerr)?,
                );
            }
            let bgrid = self.boundary_grid.as_ref().expect("built above");
            bgrid
                .query(
                    &world.boundary.position,
                    &world.fluid.position,
                    h,
                    &mut world.neighborhood.boundary,
                )
                .map_err(nerr)?;
        }
        Ok(())
    }
}

/// Evaluates the kernel value and gradient on every fluid-fluid and fluid-boundary pair of the
/// step's neighbour lists: the one place where the kernel is monomorphised; every later stage
/// reads the per-pair cache.
pub struct KernelEvaluation {
    kernel: KernelChoice,
}

impl KernelEvaluation {
    /// Evaluation of the given kernel.
    pub fn new(kernel: KernelChoice) -> Self {
        Self { kernel }
    }
}

impl Stage for KernelEvaluation {
    fn name(&self) -> &'static str {
        "kernel"
    }

    fn run(&mut self, world: &mut World, _stats: &mut StepStats) -> Result<(), SimError> {
        let h = world.neighborhood.support_radius;
        self.kernel
            .visit(
                h,
                EvaluateKernel {
                    neighborhood: &mut world.neighborhood,
                    fluid: &world.fluid.position,
                    boundary: &world.boundary.position,
                },
            )
            .map_err(|e| SimError::stage(self.name(), e))
    }
}

/// SPH density summation with the boundary contribution, and the density-error statistics.
pub struct DensitySummation;

impl Stage for DensitySummation {
    fn name(&self) -> &'static str {
        "density"
    }

    fn run(&mut self, world: &mut World, stats: &mut StepStats) -> Result<(), SimError> {
        let parts = world.parts();
        compute_density(parts.fluid, &parts.ctx);
        let f = &world.fluid;
        let n = f.len();
        let compression = |i: usize| (f.density[i] / f.rest_density[i] - 1.0).max(0.0);
        stats.mean_density_error = parallel::deterministic_sum(n, compression) / n.max(1) as Real;
        stats.max_density_error = parallel::max_of(n, compression);
        Ok(())
    }
}

/// First call of the pressure solver in a step (DFSPH: divergence-free solve; WCSPH: equation of
/// state).
pub struct PressureStart {
    name: &'static str,
}

impl PressureStart {
    /// The stage for a solver called `solver` (`"dfsph"` or another).
    pub fn new(solver: &str) -> Self {
        Self {
            name: if solver == "dfsph" {
                "divergence"
            } else {
                "equation-of-state"
            },
        }
    }
}

impl Stage for PressureStart {
    fn name(&self) -> &'static str {
        self.name
    }

    fn run(&mut self, world: &mut World, stats: &mut StepStats) -> Result<(), SimError> {
        let fail = solver_failed(world.step, world.time);
        let parts = world.parts();
        let report = parts
            .pressure
            .correct_divergence(parts.fluid, &parts.ctx)
            .map_err(fail)?;
        stats.divergence_iterations = report.iterations;
        stats.divergence_solver_error = report.error;
        Ok(())
    }
}

/// Non-pressure accelerations: gravity (body force), for viscous scenes the explicit viscosity
/// solver, and the artificial viscosity where the scene has one.
pub struct NonPressureForces;

impl Stage for NonPressureForces {
    fn name(&self) -> &'static str {
        "forces"
    }

    fn run(&mut self, world: &mut World, _stats: &mut StepStats) -> Result<(), SimError> {
        let g = world.current_gravity();
        world.fluid.acceleration.iter_mut().for_each(|a| *a = g);
        let fail = solver_failed(world.step, world.time);
        let parts = world.parts();
        for visc in parts.viscosity {
            visc.add_acceleration(parts.fluid, &parts.ctx)
                .map_err(&fail)?;
        }
        Ok(())
    }
}

/// Chooses the step size from the predicted speeds and the solvers' bounds (MODEL.md section 7)
/// and, for iterative pressure solvers, from their iteration count: the step shrinks by 20%
/// after a step that needed more than [`TimeStepSelection::MAX_ITERATIONS`] iterations and
/// grows by at most 10% per step otherwise (as the iteration-steered CFL of SPlisHSPlasH), since
/// a step that compresses the fluid by much more than the tolerance costs many iterations and
/// makes the correction violent.
#[derive(Default)]
pub struct TimeStepSelection {
    /// The step chosen last, before it was shortened to land on a frame.
    chosen: Real,
}

impl TimeStepSelection {
    /// Pressure iterations above which the next step shrinks.
    pub const MAX_ITERATIONS: usize = 20;
    /// Pressure iterations below which the next step may grow.
    pub const MIN_ITERATIONS: usize = 5;
}

impl Stage for TimeStepSelection {
    fn name(&self) -> &'static str {
        "time-step"
    }

    fn save_state(&self) -> SavedState {
        SavedState::new().with("chosen", vec![self.chosen])
    }

    fn restore_state(&mut self, mut state: SavedState) -> Result<(), StateError> {
        self.chosen = state.take_number("chosen")?;
        state.finish()
    }

    fn run(&mut self, world: &mut World, stats: &mut StepStats) -> Result<(), SimError> {
        let f = &world.fluid;
        let dt_prev = if self.chosen > 0.0 {
            self.chosen
        } else {
            world.dt
        };
        let v_max = parallel::max_of(f.len(), |i| {
            (f.velocity[i] + dt_prev * f.acceleration[i]).length()
        });
        let r = world.particle_radius;
        let bounds = std::iter::once(world.pressure.max_time_step(r))
            .chain(world.viscosity.iter().map(|v| v.max_time_step(f, r)));
        let steer = match world.time_stepping {
            sph_solvers::TimeStepping::Adaptive { .. } if world.step > 1 => {
                let it = world.last_pressure_iterations;
                if it > Self::MAX_ITERATIONS {
                    Some(0.8 * dt_prev)
                } else if it < Self::MIN_ITERATIONS {
                    Some(1.1 * dt_prev)
                } else {
                    Some(dt_prev)
                }
            }
            sph_solvers::TimeStepping::Adaptive { .. } => Some(dt_prev),
            _ => None,
        };
        let pressure_bound = world.pressure.max_time_step(r);
        world.dt = world
            .time_stepping
            .select(v_max, r, bounds.chain([steer]))
            .map_err(solver_failed(world.step, world.time))?;
        world.flow_dt = world
            .time_stepping
            .select(v_max, r, [pressure_bound, steer])
            .unwrap_or(world.dt)
            .max(world.dt);
        self.chosen = world.dt;
        // Land on the next frame or the end of the run rather than step past it (adaptive
        // stepping only; a fixed step stays fixed). A remainder below 1% of the step is merged
        // into the step before, so no sliver steps arise.
        if let (sph_solvers::TimeStepping::Adaptive { .. }, Some(stop)) =
            (world.time_stepping, world.next_stop)
        {
            let remaining = stop - world.time;
            if remaining > 0.0 && remaining < 1.01 * world.dt {
                world.dt = remaining;
            } else if remaining > 0.0 && remaining < 2.0 * world.dt {
                world.dt = 0.5 * remaining;
            }
        }
        stats.dt = world.dt;
        Ok(())
    }
}

/// `v* = v + dt a`, then the implicit viscosity correction if the solver has one.
pub struct VelocityPrediction;

impl Stage for VelocityPrediction {
    fn name(&self) -> &'static str {
        "predict"
    }

    fn run(&mut self, world: &mut World, _stats: &mut StepStats) -> Result<(), SimError> {
        use rayon::prelude::*;
        let dt = world.dt;
        let acc = &world.fluid.acceleration;
        world
            .fluid
            .velocity
            .par_iter_mut()
            .zip(acc.par_iter())
            .with_min_len(parallel::CHUNK)
            .for_each(|(v, a)| *v += dt * *a);
        let fail = solver_failed(world.step, world.time);
        let parts = world.parts();
        for visc in parts.viscosity {
            visc.correct_velocity(parts.fluid, &parts.ctx)
                .map_err(&fail)?;
        }
        Ok(())
    }
}

/// Second call of the pressure solver (DFSPH: constant-density solve; WCSPH: pressure
/// acceleration).
pub struct PressureSolve;

impl Stage for PressureSolve {
    fn name(&self) -> &'static str {
        "pressure"
    }

    fn run(&mut self, world: &mut World, stats: &mut StepStats) -> Result<(), SimError> {
        let fail = solver_failed(world.step, world.time);
        let parts = world.parts();
        let report = parts
            .pressure
            .correct_density(parts.fluid, &parts.ctx)
            .map_err(fail)?;
        stats.pressure_iterations = report.iterations;
        stats.pressure_solver_error = report.error;
        stats.boundary_force = world.pressure.boundary_force();
        Ok(())
    }
}

/// `x += dt v`, wrapped into the periodic box.
pub struct Advection;

impl Stage for Advection {
    fn name(&self) -> &'static str {
        "advect"
    }

    fn run(&mut self, world: &mut World, _stats: &mut StepStats) -> Result<(), SimError> {
        use rayon::prelude::*;
        let dt = world.dt;
        let per = world.neighborhood.periodicity;
        let vel = &world.fluid.velocity;
        world
            .fluid
            .position
            .par_iter_mut()
            .zip(vel.par_iter())
            .with_min_len(parallel::CHUNK)
            .for_each(|(x, v)| *x = per.wrap(*x + dt * *v));
        Ok(())
    }
}

/// Keeps the fluid out of the walls: puts back inside every particle that crossed a container
/// face (or came closer to it than a tenth of the particle radius), and applies the position
/// correction of MODEL.md section 5 against obstacles with the threshold distance
/// `fraction * h` (MODEL.md uses `0.5 h`; 0 switches it off).
pub struct BoundaryCorrection {
    /// Threshold against obstacles, as a fraction of the support radius.
    pub fraction: Real,
}

impl Stage for BoundaryCorrection {
    fn name(&self) -> &'static str {
        "boundary-correction"
    }

    fn run(&mut self, world: &mut World, stats: &mut StepStats) -> Result<(), SimError> {
        let h = world.neighborhood.support_radius;
        let mut moved = 0;
        if !world.walls.is_empty() {
            moved += world.walls.keep_inside(
                &mut world.fluid.position,
                &mut world.fluid.velocity,
                0.1 * world.particle_radius,
                h,
            );
        }
        if self.fraction > 0.0 && world.neighborhood.boundary.len() == world.fluid.len() {
            // The routine corrects within half of the length it is given.
            let length = 2.0 * self.fraction * h;
            moved += sph_boundary::correct_positions_and_velocities(
                &mut world.fluid.position,
                &mut world.fluid.velocity,
                &world.neighborhood.boundary,
                &world.boundary,
                length,
                &world.neighborhood.periodicity,
            );
        }
        stats.position_corrections = moved;
        Ok(())
    }
}

/// Stops the run when a particle has a non-finite state, moves faster than the scene's bound, or
/// leaves the domain. Reports the first offender in particle order by its stable id.
pub struct StabilityCheck;

impl Stage for StabilityCheck {
    fn name(&self) -> &'static str {
        "stability"
    }

    fn run(&mut self, world: &mut World, stats: &mut StepStats) -> Result<(), SimError> {
        use rayon::prelude::*;
        let f = &world.fluid;
        let limit = world.max_speed;
        let per = world.neighborhood.periodicity;
        let domain = world.domain;
        let problem = (0..f.len()).into_par_iter().find_first(|&i| {
            let (x, v) = (f.position[i], f.velocity[i]);
            !x.is_finite()
                || !v.is_finite()
                || v.length() > limit
                || domain.is_some_and(|d| {
                    (0..3).any(|a| !per.is_axis_periodic(a) && (x[a] < d.min[a] || x[a] > d.max[a]))
                })
        });
        if let Some(i) = problem {
            let (x, v) = (f.position[i], f.velocity[i]);
            let reason = if !x.is_finite() || !v.is_finite() {
                format!("non-finite state (position {x}, velocity {v})")
            } else if v.length() > limit {
                format!(
                    "speed {:.4} m/s exceeds the bound {limit:.4} m/s",
                    v.length()
                )
            } else {
                format!("left the domain at {x}")
            };
            return Err(InstabilityError {
                step: world.step,
                time: world.time as f64,
                particle: f.id[i],
                reason,
            }
            .into());
        }
        stats.max_speed = f.max_speed();
        stats.kinetic_energy = f.kinetic_energy();
        Ok(())
    }
}

/// The shear rate of every fluid particle, into the field [`StrainRate::FIELD`]: the corrected
/// velocity gradient over fluid, mirror and boundary neighbours (walls at their velocity shear
/// the fluid), `gamma_dot = sqrt(0.5 D:D)` with `D = grad v + grad v^T`
/// (`sph_solvers::strain_rate`). Assembled only for scenes with a shear-dependent viscosity,
/// after the divergence-free solve, so that the viscosity follows the corrected velocities.
pub struct StrainRate {
    wall: sph_solvers::WallFriction,
}

impl StrainRate {
    /// Stage name.
    pub const NAME: &'static str = "strain-rate";
    /// Name of the per-particle field it writes (1/s), also the PLY property.
    pub const FIELD: &'static str = "shear_rate";

    /// The stage for walls with friction `wall` (the viscosity's wall condition).
    pub fn new(wall: sph_solvers::WallFriction) -> Self {
        Self { wall }
    }
}

impl Stage for StrainRate {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn run(&mut self, world: &mut World, _stats: &mut StepStats) -> Result<(), SimError> {
        let mut rates = std::mem::take(world.fluid.scalar_mut_or_insert(Self::FIELD, 0.0));
        rates.resize(world.fluid.len(), 0.0);
        let parts = world.parts();
        sph_solvers::strain_rate::compute_shear_rates(
            parts.fluid,
            &parts.ctx,
            self.wall,
            &mut rates,
        );
        *world.fluid.scalar_mut_or_insert(Self::FIELD, 0.0) = rates;
        Ok(())
    }
}

/// Fills each fluid particle's viscosity from its material's [`sph_rheology::ViscosityModel`]
/// at the particle's shear rate (field [`StrainRate::FIELD`]), times the per-particle factor
/// [`Rheology::FACTOR_FIELD`] where some stage (temperature) provides one; particles of
/// materials without a model keep their constant viscosity. Records the mean viscosity and
/// shear rate per material in [`StepStats::materials`].
pub struct Rheology {
    /// Per material of the scene, its model if its viscosity depends on the shear rate.
    models: Vec<Option<std::sync::Arc<dyn sph_rheology::ViscosityModel>>>,
}

impl Rheology {
    /// Stage name.
    pub const NAME: &'static str = "rheology";
    /// Optional per-particle field multiplying the model's viscosity (dimensionless), written
    /// by a stage before this one, such as a temperature dependence.
    pub const FACTOR_FIELD: &'static str = "viscosity_factor";

    /// The stage for the scene's materials, in the scene's order (`None`: constant viscosity).
    pub fn new(models: Vec<Option<std::sync::Arc<dyn sph_rheology::ViscosityModel>>>) -> Self {
        Self { models }
    }
}

impl Stage for Rheology {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn run(&mut self, world: &mut World, stats: &mut StepStats) -> Result<(), SimError> {
        use rayon::prelude::*;
        let f = &mut world.fluid;
        let n = f.len();
        let Some(rates) = f.scalars.iter().position(|s| s.name == StrainRate::FIELD) else {
            return Err(SimError::Other(format!(
                "stage `{}` needs the field `{}`: put the `{}` stage before it",
                Self::NAME,
                StrainRate::FIELD,
                StrainRate::NAME
            )));
        };
        let factor = f.scalars.iter().position(|s| s.name == Self::FACTOR_FIELD);
        let (rates, factor) = (
            &f.scalars[rates].values,
            factor.map(|k| &f.scalars[k].values),
        );
        let models = &self.models;
        let material = &f.material;
        f.viscosity
            .par_iter_mut()
            .enumerate()
            .with_min_len(parallel::CHUNK)
            .for_each(|(i, nu)| {
                if let Some(Some(model)) = models.get(material[i] as usize) {
                    let scale = factor.map_or(1.0, |k| k[i]);
                    *nu = model.viscosity(rates[i]) * scale;
                }
            });
        stats.materials = (0..models.len())
            .map(|m| {
                let of = |i: usize| material[i] as usize == m;
                let count = (0..n).filter(|&i| of(i)).count();
                let mean = |value: &(dyn Fn(usize) -> Real + Sync)| {
                    parallel::deterministic_sum(n, |i| if of(i) { value(i) } else { 0.0 })
                        / count as Real
                };
                crate::stats::MaterialStats {
                    particles: count,
                    mean_viscosity: if count > 0 {
                        mean(&|i| f.viscosity[i])
                    } else {
                        Real::NAN
                    },
                    mean_shear_rate: if count > 0 {
                        mean(&|i| rates[i])
                    } else {
                        Real::NAN
                    },
                }
            })
            .collect();
        Ok(())
    }
}
