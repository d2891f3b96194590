//! A pressure solver of your own: a linear equation of state, `p = c^2 (rho - rho0)` (clamped
//! at zero), and the symmetric SPH pressure force.
//!
//! The scene asks for WCSPH, and the solver is then swapped for this one: the pipeline's
//! pressure slots, the `divergence` and `pressure` stages, call whichever solver the world has. Mirror images across the
//! container faces carry the pressure of their source particle. A NaN pressure is reported as
//! the solver's own error, which reaches the caller as the cause of a `SimError::Solver`.
//!
//! `cargo run --release -p sph-sim --example custom_pressure`

use sph_sim::scene::PressureConfig;
use sph_sim::{
    FluidParticles, Material, PressureSolver, Real, Scene, SimError, Simulation, SolveReport,
    SolverError, StepContext, Vector,
};

/// What the solver rejects.
#[derive(Debug, thiserror::Error)]
pub enum EosError {
    /// The speed of sound is not positive and finite.
    #[error("speed of sound {0} m/s must be positive and finite")]
    SpeedOfSound(Real),
    /// A particle's pressure came out non-finite.
    #[error("pressure {pressure} Pa at particle id {id} is not finite")]
    NonFinite {
        /// Stable id of the particle.
        id: u32,
        /// Its pressure.
        pressure: Real,
    },
}

/// A weakly compressible fluid with a linear equation of state.
pub struct LinearEos {
    speed_of_sound: Real,
    /// `p_i / rho_i^2` of the step, from `correct_divergence`.
    p_over_rho2: Vec<Real>,
}

impl LinearEos {
    /// The solver's name.
    pub const NAME: &'static str = "linear-eos";

    /// A solver with the speed of sound `c` (m/s).
    pub fn new(speed_of_sound: Real) -> Result<Self, EosError> {
        if !(speed_of_sound > 0.0 && speed_of_sound.is_finite()) {
            return Err(EosError::SpeedOfSound(speed_of_sound));
        }
        Ok(Self {
            speed_of_sound,
            p_over_rho2: Vec::new(),
        })
    }
}

impl PressureSolver for LinearEos {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn correct_divergence(
        &mut self,
        fluid: &mut FluidParticles,
        _ctx: &StepContext,
    ) -> Result<SolveReport, SolverError> {
        let c2 = self.speed_of_sound * self.speed_of_sound;
        self.p_over_rho2.resize(fluid.len(), 0.0);
        for i in 0..fluid.len() {
            let p = c2 * (fluid.density[i] - fluid.rest_density[i]);
            if !p.is_finite() {
                let error = EosError::NonFinite {
                    id: fluid.id[i],
                    pressure: p,
                };
                return Err(SolverError::custom(Self::NAME, error));
            }
            let p = p.max(0.0);
            fluid.pressure[i] = p;
            self.p_over_rho2[i] = p / (fluid.density[i] * fluid.density[i]);
        }
        Ok(SolveReport::default())
    }

    fn correct_density(
        &mut self,
        fluid: &mut FluidParticles,
        ctx: &StepContext,
    ) -> Result<SolveReport, SolverError> {
        let k = &self.p_over_rho2;
        let m = &fluid.mass;
        for (i, v) in fluid.velocity.iter_mut().enumerate() {
            let mut a = Vector::ZERO;
            ctx.for_fluid(i, |j, _, grad| a -= m[j] * (k[i] + k[j]) * grad);
            ctx.for_ghost(i, |_, s, _, grad| a -= m[s] * (k[i] + k[s]) * grad);
            *v += ctx.dt * a;
        }
        Ok(SolveReport::default())
    }

    fn max_time_step(&self, particle_radius: Real) -> Option<Real> {
        Some(0.4 * 2.0 * particle_radius / self.speed_of_sound)
    }

    fn reorder(&mut self, _perm: &[u32]) {
        // `p_over_rho2` is recomputed every step before it is used.
    }

    fn boundary_force(&self) -> Vector {
        // The example's scene has no obstacles.
        Vector::ZERO
    }
}

/// What a run measured.
pub struct Outcome {
    /// Largest compression `rho / rho0 - 1` of the last step.
    pub max_density_error: Real,
    /// Largest pressure at the end (Pa).
    pub max_pressure: Real,
    /// `rho0 g H` of the column.
    pub hydrostatic_floor: Real,
    /// Largest speed at the end (m/s).
    pub max_speed: Real,
}

/// A 0.1 m deep layer of water at rest in a tank (5 x 5 x 5 particles).
pub fn scene(speed_of_sound: Real) -> Result<Scene, SimError> {
    Ok(Scene::builder("eos-tank")
        .particle_radius(0.01)
        .material(Material::water())
        .fluid_box("water", [0.0; 3], [0.1; 3])
        .container([0.0; 3], [0.1, 0.15, 0.1])
        .pressure(PressureConfig::wcsph(speed_of_sound))
        .end_time(0.05)
        .build()?)
}

/// Builds the simulation with the solver swapped in.
pub fn simulation() -> Result<Simulation, SimError> {
    let c = 15.0;
    let mut sim = Simulation::new(&scene(c)?)?;
    let solver = LinearEos::new(c).map_err(|e| SimError::Solver {
        step: 0,
        time: 0.0,
        source: SolverError::custom(LinearEos::NAME, e),
    })?;
    sim.world_mut().pressure = Box::new(solver);
    Ok(sim)
}

/// The example.
pub fn run() -> Result<Outcome, SimError> {
    let mut sim = simulation()?;
    let end = sim.scene().end_time;
    sim.run_until(end, |_, _| Ok(()))?;
    let f = sim.fluid();
    Ok(Outcome {
        max_density_error: sim.last_stats().max_density_error,
        max_pressure: f.pressure.iter().copied().fold(0.0, Real::max),
        hydrostatic_floor: 1000.0 * 9.81 * 0.1,
        max_speed: f.max_speed(),
    })
}

fn main() -> Result<(), SimError> {
    let out = run()?;
    println!(
        "largest compression {:.3}%, largest pressure {:.0} Pa (rho0 g H = {:.0} Pa), largest \
         speed {:.3} m/s",
        100.0 * out.max_density_error,
        out.max_pressure,
        out.hydrostatic_floor,
        out.max_speed
    );
    Ok(())
}
