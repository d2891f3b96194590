//! The state a pipeline works on.

use sph_boundary::{BoundaryParticles, MirrorWalls};
use sph_kernels::KernelChoice;
use sph_kernels::math::{Aabb, Real, Vector};
use sph_solvers::strain_rate::VelocityGradients;
use sph_solvers::{
    FluidParticles, Neighborhood, NonPressureForce, PressureSolver, SolverError, StepContext,
    TimeStepping,
};

/// Everything the stages of a [`crate::Pipeline`] read and write, in three parts: the state a
/// step changes (particles, the step's neighbourhood, the solvers), the read-only step
/// parameters ([`StepParameters`]) and the [`Clock`]. Fields are public so that user stages can
/// work on them.
pub struct World {
    /// Fluid particles.
    pub fluid: FluidParticles,
    /// Boundary particles of obstacles (static; possibly none).
    pub boundary: BoundaryParticles,
    /// Container faces, represented by mirror images of the fluid (possibly none).
    pub walls: MirrorWalls,
    /// Neighbour lists and kernel caches of the current step.
    pub neighborhood: Neighborhood,
    /// Pressure solver.
    pub pressure: Box<dyn PressureSolver>,
    /// Non-pressure forces in the order the `forces` stage adds them after gravity: the
    /// material's viscosity, then an artificial viscosity (empty for inviscid scenes), then
    /// forces of user code pushed here ([`crate::Simulation::add_force`]).
    pub forces: Vec<Box<dyn NonPressureForce>>,
    /// What the scene fixes for every step; no stage changes it.
    pub params: StepParameters,
    /// Time, step number and step size.
    pub clock: Clock,
    /// The corrected velocity gradients of the current velocities, when a stage of this step
    /// has computed them (the `strain-rate` stage); empty otherwise. The pipeline empties them
    /// after every stage that moves the particles or changes their velocities, densities or
    /// neighbourhoods (or declares no access), so that a solver reading them through
    /// [`StepContext::velocity_gradients`] never reads stale ones.
    pub velocity_gradients: VelocityGradients,
}

/// The parameters of a step that the scene fixes: no stage writes them.
#[derive(Debug, Clone)]
pub struct StepParameters {
    /// Time-step control.
    pub time_stepping: TimeStepping,
    /// Gravity / body force per unit mass (m/s^2).
    pub gravity: Vector,
    /// Time over which gravity ramps up (s, 0 = none).
    pub gravity_ramp: Real,
    /// Particle radius `r` (m).
    pub particle_radius: Real,
    /// Kernel (evaluated by the `kernel` stage, which holds its own copy; here for user code).
    pub kernel: KernelChoice,
    /// Region the fluid must stay in (non-periodic axes only).
    pub domain: Option<Aabb>,
    /// Speed beyond which the run is unstable (m/s).
    pub max_speed: Real,
}

/// The simulation's clock, and the one message a step leaves for the next.
#[derive(Debug, Clone, Default)]
pub struct Clock {
    /// Simulated time at the start of the current step (s).
    pub time: Real,
    /// Number of the current step (from 1 while a step runs; steps completed otherwise).
    pub step: u64,
    /// Current step size (s): the previous step's until the `time-step` stage chooses anew.
    pub dt: Real,
    /// The step the CFL condition and the pressure solver alone would allow (s), chosen with
    /// `dt` by the `time-step` stage, and shortened in the same ratio when `dt` lands on
    /// [`Clock::next_stop`]; longer than `dt` only when a viscous bound is the binding one.
    pub flow_dt: Real,
    /// Time the current step must not pass (the next frame or the end of the run), if any,
    /// set by [`crate::Simulation::run`]; the adaptive step (and `flow_dt`) is shortened to
    /// land on it.
    pub next_stop: Option<Real>,
    /// Iterations of the constant-density solve in the previous step: written by
    /// [`crate::Simulation::step`] from the step's statistics, read by the `time-step` stage to
    /// steer the adaptive step of iterative solvers.
    pub last_pressure_iterations: usize,
}

/// Disjoint borrows of a [`World`] for a solver call (see [`World::parts`]).
pub struct WorldParts<'a> {
    /// The fluid, to be updated.
    pub fluid: &'a mut FluidParticles,
    /// The pressure solver.
    pub pressure: &'a mut dyn PressureSolver,
    /// The non-pressure forces.
    pub forces: &'a mut [Box<dyn NonPressureForce>],
    /// Neighbourhood, boundary and step size.
    pub ctx: StepContext<'a>,
}

impl World {
    /// The world split into what a solver call borrows: the fluid and the solvers mutably, the
    /// rest as the step context.
    pub fn parts(&mut self) -> WorldParts<'_> {
        let body_force = self.current_gravity();
        WorldParts {
            fluid: &mut self.fluid,
            pressure: self.pressure.as_mut(),
            forces: &mut self.forces,
            ctx: StepContext {
                neighborhood: &self.neighborhood,
                boundary: &self.boundary,
                dt: self.clock.dt,
                flow_dt: self.clock.flow_dt.max(self.clock.dt),
                body_force,
                velocity_gradients: (!self.velocity_gradients.is_empty())
                    .then_some(&self.velocity_gradients),
            },
        }
    }

    /// Gravity at the current time, with the ramp applied.
    pub fn current_gravity(&self) -> Vector {
        let (gravity, ramp, time) = (
            self.params.gravity,
            self.params.gravity_ramp,
            self.clock.time,
        );
        if ramp > 0.0 && time < ramp {
            let s = 0.5 * (1.0 - (sph_kernels::math::consts::PI * time / ramp).cos());
            gravity * s
        } else {
            gravity
        }
    }

    /// Support radius `h` (m).
    pub fn support_radius(&self) -> Real {
        self.neighborhood.support_radius
    }

    /// Reorders the fluid, every field of it (new index `k` takes old particle `perm[k]`), and
    /// hands the same permutation to the pressure and viscosity solvers, so that their
    /// per-particle state (warm starts) follows the particles. The `neighbors` stage calls it
    /// with a Morton order.
    ///
    /// # Errors
    ///
    /// As [`FluidParticles::permute`]: `perm` is not a permutation of the particles, or a field
    /// has the wrong length; nothing is changed then.
    pub fn reorder_fluid(&mut self, perm: &[u32]) -> Result<(), SolverError> {
        self.fluid.permute(perm)?;
        self.pressure.reorder(perm);
        for force in &mut self.forces {
            force.reorder(perm);
        }
        Ok(())
    }
}
