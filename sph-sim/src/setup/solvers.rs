//! The scene's solvers: pressure, viscosity and time stepping, their parameters converted from
//! the scene and checked by the solvers' own constructors, whose errors are kept as sources.

use sph_kernels::math::{Real, Vector};
use sph_kernels::{Kernel, KernelVisitor, LatticeSums};
use sph_neighbors::Periodicity;
use sph_solvers::{
    ArtificialViscosity, Dfsph, DfsphParams, ExplicitViscosity, NonPressureForce, PairMean,
    PressureSolver, SolverError, StressViscosity, TimeStepping, TransportVelocity, WallFriction,
    Wcsph, WcsphParams,
};

use super::fluid::Lattice;
use super::validate::Check;
use crate::SceneError;
use crate::scene::{
    PressureConfig, Scene, TimeStepConfig, ViscosityMean, ViscosityOperator, WallCondition,
};

/// The pressure solver's parameters from the scene, checked; what depends on the lattice sums
/// and on whether the fluid is enclosed is filled in by [`pressure_solver`].
pub(crate) enum PressureParams {
    /// DFSPH, with the scene's relaxation and minimum density iterations where it gives them.
    Dfsph {
        params: DfsphParams,
        relaxation: Option<Real>,
        min_density_iterations: Option<usize>,
    },
    /// WCSPH.
    Wcsph(WcsphParams),
}

/// The scene fields of `pressure` that the solvers check under the same name.
const PRESSURE_FIELDS: [&str; 7] = [
    "density_tolerance",
    "divergence_tolerance",
    "max_density_iterations",
    "max_divergence_iterations",
    "relaxation",
    "speed_of_sound",
    "exponent",
];

/// A solver's refusal of a pressure parameter, at the scene field of the same name.
fn pressure_error(c: &Check, solver: &str, e: SolverError) -> SceneError {
    let path = match &e {
        SolverError::InvalidParameter { name, .. } if PRESSURE_FIELDS.contains(name) => {
            format!("pressure.{name}")
        }
        _ => "pressure".to_string(),
    };
    c.caused(path, format!("the {solver} solver refuses this value"), e)
}

/// The parameters of `config`, checked by the solver's constructor (with the lattice's values
/// not yet known left at their defaults, and the first density iteration forced).
pub(super) fn pressure_params(
    c: &Check,
    config: &PressureConfig,
) -> Result<PressureParams, SceneError> {
    match *config {
        PressureConfig::Dfsph {
            density_tolerance,
            divergence_tolerance,
            min_density_iterations,
            max_density_iterations,
            min_divergence_iterations,
            max_divergence_iterations,
            divergence_solve,
            warm_start,
            relaxation,
        } => {
            let defaults = DfsphParams::default();
            let params = DfsphParams {
                relaxation: relaxation.unwrap_or(defaults.relaxation),
                density_tolerance,
                divergence_tolerance,
                min_density_iterations: min_density_iterations.unwrap_or(1),
                max_density_iterations,
                min_divergence_iterations,
                max_divergence_iterations,
                divergence_solve,
                warm_start,
                ..defaults
            };
            Dfsph::new(params).map_err(|e| pressure_error(c, "DFSPH", e))?;
            Ok(PressureParams::Dfsph {
                params,
                relaxation,
                min_density_iterations,
            })
        }
        PressureConfig::Wcsph {
            speed_of_sound,
            exponent,
            ..
        } => {
            let params = WcsphParams {
                speed_of_sound,
                exponent,
                ..WcsphParams::default()
            };
            Wcsph::new(params).map_err(|e| pressure_error(c, "WCSPH", e))?;
            Ok(PressureParams::Wcsph(params))
        }
    }
}

/// The pressure solver: `params` completed with the lattice sums of the scene's kernel and
/// whether the fluid is `enclosed` (tension allowed, no minimum density iteration). Both solvers
/// keep the background `kappa_b = |g| h` (`background`) under an enclosed fluid's least
/// pressure, WCSPH not under a transport velocity (see `DfsphParams::background` and
/// `WcsphParams::background`, which say when each uses it).
pub(super) fn pressure_solver(
    c: &Check,
    params: PressureParams,
    sums: &LatticeSums,
    enclosed: bool,
    transport: bool,
    background: Real,
) -> Result<Box<dyn PressureSolver>, SceneError> {
    Ok(match params {
        PressureParams::Dfsph {
            params,
            relaxation,
            min_density_iterations,
        } => Box::new(
            Dfsph::new(DfsphParams {
                relaxation: relaxation.unwrap_or(1.4 / sums.pressure_eigenvalue),
                pressure_scale: sums.gradient_normalization,
                enclosed,
                background,
                min_density_iterations: min_density_iterations.unwrap_or(if enclosed {
                    0
                } else {
                    1
                }),
                ..params
            })
            .map_err(|e| pressure_error(c, "DFSPH", e))?,
        ),
        PressureParams::Wcsph(params) => Box::new(
            Wcsph::new(WcsphParams {
                gradient_normalization: sums.gradient_normalization,
                clamp: !enclosed,
                lift_to_zero: !transport,
                background,
                ..params
            })
            .map_err(|e| pressure_error(c, "WCSPH", e))?,
        ),
    })
}

/// The transport-velocity shift the scene asks for (`pressure.transport_velocity`), which needs
/// a fluid that fills a domain periodic along every axis, without walls or obstacles: the
/// shift sums over fluid neighbours only.
pub(super) fn transport_velocity(
    c: &Check,
    scene: &Scene,
    enclosed: bool,
    boundaries: bool,
    periodicity: &Periodicity,
) -> Result<Option<TransportVelocity>, SceneError> {
    let PressureConfig::Wcsph {
        speed_of_sound,
        transport_velocity: Some(config),
        ..
    } = &scene.pressure
    else {
        return Ok(None);
    };
    let periodic = (0..3).all(|a| periodicity.is_axis_periodic(a));
    if !(enclosed && periodic && !boundaries) {
        return Err(c.err(
            "pressure.transport_velocity",
            "needs a fluid that fills a domain periodic along every axis, with no walls or \
             obstacles (the shift sums over fluid neighbours only, so a wall or a free surface \
             would pull the particles towards it)",
        ));
    }
    let rho0 = scene
        .materials
        .iter()
        .map(|m| m.density)
        .fold(0.0, Real::max);
    let pressure = config
        .background_pressure
        .unwrap_or(rho0 * speed_of_sound * speed_of_sound);
    TransportVelocity::new(pressure).map(Some).map_err(|e| {
        c.caused(
            "pressure.transport_velocity.background_pressure",
            "the transport velocity refuses this value",
            e,
        )
    })
}

/// The artificial viscosity the scene asks for, checked by its constructor.
pub(super) fn artificial_viscosity(
    c: &Check,
    scene: &Scene,
) -> Result<Option<ArtificialViscosity>, SceneError> {
    let Some(av) = &scene.viscosity.artificial else {
        return Ok(None);
    };
    let speed = scene.artificial_speed_of_sound();
    ArtificialViscosity::new(av.alpha, speed)
        .map(Some)
        .map_err(|e| {
            let path = match &e {
                SolverError::InvalidParameter { name, .. } if name.ends_with("alpha") => {
                    "viscosity.artificial.alpha"
                }
                _ if av.speed_of_sound.is_some() => "viscosity.artificial.speed_of_sound",
                _ => "viscosity.artificial",
            };
            c.caused(path, "the artificial viscosity refuses this value", e)
        })
}

/// The time stepping of `config`, checked by [`TimeStepping::validate`].
pub(super) fn time_stepping(
    c: &Check,
    config: &TimeStepConfig,
) -> Result<TimeStepping, SceneError> {
    let stepping = match *config {
        TimeStepConfig::Adaptive { cfl, min, max } => TimeStepping::Adaptive { cfl, min, max },
        TimeStepConfig::Fixed { dt } => TimeStepping::Fixed { dt },
    };
    stepping.validate().map_err(|e| {
        let path = match &e {
            SolverError::InvalidParameter { name, .. } => format!("time_step.{name}"),
            _ => "time_step".to_string(),
        };
        c.caused(path, "the time stepping refuses this value", e)
    })?;
    Ok(stepping)
}

/// The viscosity solvers in the order they act: the materials' viscosity (only when a material
/// is viscous) with the scene's operator, the Laplacian normalised on the `lattice` of the
/// largest block or the stress divergence, then the `artificial` viscosity (only when the scene
/// asks for it).
pub(super) fn viscosity_solvers(
    scene: &Scene,
    c: &Check,
    lattice: &Lattice,
    initial_viscosity: &[Real],
    viscosity_ceiling: Option<Real>,
    artificial: Option<ArtificialViscosity>,
) -> Result<Vec<Box<dyn NonPressureForce>>, SceneError> {
    let wall = match scene.viscosity.wall {
        WallCondition::NoSlip => WallFriction::NoSlip,
        WallCondition::Slip => WallFriction::Slip,
    };
    let mut viscosity: Vec<Box<dyn NonPressureForce>> = Vec::new();
    // A viscosity that changes during the run (a ceiling is set) varies from particle to
    // particle: the automatic choice is then the operator that conserves angular momentum.
    let stress = match scene.viscosity.operator {
        ViscosityOperator::Auto => viscosity_ceiling.is_some(),
        ViscosityOperator::Stress => true,
        ViscosityOperator::Laplacian => false,
    };
    if initial_viscosity.iter().any(|&nu| nu > 0.0) && stress {
        let mut s = StressViscosity::new(wall);
        s.cfl = scene.viscosity.cfl;
        s.viscosity_ceiling = viscosity_ceiling;
        viscosity.push(Box::new(s));
    } else if initial_viscosity.iter().any(|&nu| nu > 0.0) {
        let mut s = scene
            .kernel
            .visit(
                scene.support_radius(),
                Normalised {
                    wall,
                    spacing: lattice.spacing,
                    basis: lattice.basis,
                },
            )
            .map_err(|e| c.kernel(e))?;
        s.mean = match scene.viscosity.mean {
            ViscosityMean::Arithmetic => PairMean::Arithmetic,
            ViscosityMean::Harmonic => PairMean::Harmonic,
        };
        s.cfl = scene.viscosity.cfl;
        s.viscosity_ceiling = viscosity_ceiling;
        viscosity.push(Box::new(s));
    }
    if let Some(mut s) = artificial {
        s.wall = wall;
        s.cfl = scene.viscosity.cfl;
        viscosity.push(Box::new(s));
    }
    Ok(viscosity)
}

/// The Morris viscosity normalised on a lattice of cells with a basis.
struct Normalised {
    wall: WallFriction,
    spacing: Vector,
    basis: &'static [Vector],
}

impl KernelVisitor for Normalised {
    type Output = ExplicitViscosity;
    fn visit<K: Kernel>(self, kernel: K) -> ExplicitViscosity {
        ExplicitViscosity::for_lattice(self.wall, &kernel, self.spacing, self.basis)
    }
}

/// The lattice sums of the scene's kernel at spacing `dx` (see `sph_kernels::LatticeSums`).
pub(super) struct Sums {
    pub dx: Real,
}

impl KernelVisitor for Sums {
    type Output = LatticeSums;
    fn visit<K: Kernel>(self, kernel: K) -> LatticeSums {
        LatticeSums::new(&kernel, self.dx, 0.01)
    }
}

/// The first step: the fixed step, or the CFL step of the free-fall speed over the fluid's
/// height (the velocity field is still at rest, so the CFL condition alone would allow the
/// largest step).
pub(crate) fn first_time_step(scene: &Scene) -> Real {
    match scene.time_step {
        TimeStepConfig::Fixed { dt } => dt,
        TimeStepConfig::Adaptive { cfl, min, max } => {
            let speed = scene.default_speed_of_sound() / 10.0;
            (cfl * scene.particle_radius / speed).clamp(min, max)
        }
    }
}
