//! A viscosity model of your own: a fluid that thins exponentially with the shear rate.
//!
//! `nu(g) = nu_inf + (nu_0 - nu_inf) exp(-g / g_c)` falls from `nu_0` at rest to `nu_inf` when
//! sheared well beyond `g_c`. The model implements `sph_sim::ViscosityModel` and is given to
//! the material `paint` with `Simulation::with_viscosity_models`; the strain-rate and rheology
//! stages and the viscous time-step bound then use it as they use the built-in laws.
//!
//! `cargo run --release -p sph-sim --example custom_viscosity`

use std::sync::Arc;

use sph_sim::{
    Material, Real, Scene, SimError, Simulation, Trend, ViscosityBounds, ViscosityModel,
};

/// A parameter the model cannot use.
#[derive(Debug, thiserror::Error)]
#[error("`{name}` = {value}: {reason}")]
pub struct ParameterError {
    /// The parameter.
    pub name: &'static str,
    /// Its value.
    pub value: Real,
    /// Why it is rejected.
    pub reason: &'static str,
}

/// `nu(g) = nu_inf + (nu_0 - nu_inf) exp(-g / g_c)`, kinematic viscosities in m^2/s.
#[derive(Debug, Clone, Copy)]
pub struct ExponentialThinning {
    nu_0: Real,
    nu_inf: Real,
    rate: Real,
}

impl ExponentialThinning {
    /// The model's name.
    pub const NAME: &'static str = "exponential-thinning";

    /// Viscosity `nu_0` at rest, `nu_inf` at high shear, transition shear rate `rate` (1/s).
    pub fn new(nu_0: Real, nu_inf: Real, rate: Real) -> Result<Self, ParameterError> {
        let check = |name, value: Real, ok: bool, reason| {
            if ok && value.is_finite() {
                Ok(())
            } else {
                Err(ParameterError {
                    name,
                    value,
                    reason,
                })
            }
        };
        check(
            "nu_inf",
            nu_inf,
            nu_inf > 0.0,
            "must be positive and finite",
        )?;
        check(
            "nu_0",
            nu_0,
            nu_0 >= nu_inf,
            "must be finite and at least nu_inf",
        )?;
        check("rate", rate, rate > 0.0, "must be positive and finite")?;
        Ok(Self { nu_0, nu_inf, rate })
    }
}

impl ViscosityModel for ExponentialThinning {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn viscosity(&self, shear_rate: Real) -> Real {
        // NaN stays NaN, so that a broken velocity field is not hidden; +inf gives nu_inf.
        self.nu_inf + (self.nu_0 - self.nu_inf) * (-shear_rate.abs() / self.rate).exp()
    }

    fn bounds(&self) -> ViscosityBounds {
        ViscosityBounds {
            min: self.nu_inf,
            max: self.nu_0,
        }
    }

    fn trend(&self) -> Trend {
        if self.nu_0 == self.nu_inf {
            Trend::Constant
        } else {
            Trend::Thinning
        }
    }
}

/// What a run measured.
pub struct Outcome {
    /// The model used.
    pub model: ExponentialThinning,
    /// Mean viscosity of the paint in the first and in the last step (m^2/s).
    pub first_mean: Real,
    /// See `first_mean`.
    pub last_mean: Real,
    /// Largest difference between a particle's viscosity and the model at its shear rate, at
    /// the end (m^2/s).
    pub largest_mismatch: Real,
    /// Whether the pipeline had the strain-rate and rheology stages.
    pub stages: Vec<&'static str>,
}

/// A small column of paint collapsing in a tank (140 particles).
pub fn scene() -> Result<Scene, SimError> {
    Ok(Scene::builder("paint-collapse")
        .particle_radius(0.015)
        .material(Material::newtonian("paint", 1200.0, 0.0))
        .fluid_box("paint", [0.0; 3], [0.15, 0.21, 0.12])
        .container([0.0; 3], [0.45, 0.3, 0.12])
        .end_time(0.06)
        .build()?)
}

/// The example.
pub fn run() -> Result<Outcome, SimError> {
    let model = ExponentialThinning::new(2.0e-4, 1.0e-5, 2.0)
        .map_err(|e| SimError::model(ExponentialThinning::NAME, e))?;
    let scene = scene()?;
    let mut sim = Simulation::with_viscosity_models(&scene, &[("paint", Arc::new(model))])?;
    let first = sim.step()?.materials[0].mean_viscosity;
    sim.run_until(scene.end_time, |_, _| Ok(()))?;
    let last = sim.last_stats().materials[0].mean_viscosity;
    let f = sim.fluid();
    let rates = f
        .scalar("shear_rate")
        .ok_or_else(|| SimError::Other("the strain-rate stage wrote no shear rates".into()))?;
    let largest_mismatch = rates
        .iter()
        .zip(&f.viscosity)
        .map(|(&g, &nu)| (nu - model.viscosity(g)).abs())
        .fold(0.0, Real::max);
    Ok(Outcome {
        model,
        first_mean: first,
        last_mean: last,
        largest_mismatch,
        stages: sim.stage_names(),
    })
}

fn main() -> Result<(), SimError> {
    let out = run()?;
    println!(
        "mean viscosity of the paint: {:.3e} m^2/s at the start, {:.3e} m^2/s after the collapse \
         (model between {:.1e} and {:.1e})",
        out.first_mean,
        out.last_mean,
        out.model.bounds().min,
        out.model.bounds().max
    );
    Ok(())
}
