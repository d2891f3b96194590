//! The checks of a scene that need no particles, and its settings converted into the parameter
//! types of the lower crates. A value that a lower crate takes as a parameter is checked there,
//! once, where it is converted (`boundary`, `materials`, `solvers`); the lower crate's typed
//! error becomes the source of the [`SceneError`] that names the field.

use sph_boundary::MirrorWalls;
use sph_kernels::math::Real;
use sph_neighbors::Periodicity;
use sph_rheology::ViscosityModel;
use sph_solvers::{ArtificialViscosity, TimeStepping};

use super::solvers::{self, PressureParams};
use super::{MAX_COORDINATE_SPACINGS, MAX_EXTENT_SPACINGS, boundary, materials};
use crate::scene::{Boundary, FluidShape, Scene, Vec3};
use crate::{SceneCause, SceneError};

/// The scene's settings in the parameter types of the lower crates, each checked once on the
/// way; what [`super::build`] builds the simulation from.
pub(crate) struct Checked {
    /// The periodic axes of `periodic`.
    pub periodicity: Periodicity,
    /// The containers, as mirror walls.
    pub walls: MirrorWalls,
    /// Per material, the model of its `rheology` (`None` for a Newtonian `viscosity`).
    pub rheology: Vec<Option<Box<dyn ViscosityModel>>>,
    /// The pressure solver's parameters, before the lattice sums are known.
    pub pressure: PressureParams,
    /// The artificial viscosity, where the scene asks for one.
    pub artificial: Option<ArtificialViscosity>,
    /// The time stepping.
    pub time_stepping: TimeStepping,
}

/// Checks every value of the scene that can be checked without sampling, naming the JSON path of
/// the first offending value, and converts the settings the lower crates take.
pub(crate) fn validate(scene: &Scene, origin: &str) -> Result<Checked, SceneError> {
    let c = Check::new(scene, origin);
    if scene.name.trim().is_empty() {
        return Err(c.err("name", "must not be empty"));
    }
    c.positive("particle_radius", scene.particle_radius)?;
    c.positive("support_ratio", scene.support_ratio)?;
    let min_ratio = scene.kernel.min_support_ratio();
    if scene.support_ratio < min_ratio {
        return Err(c.err(
            "support_ratio",
            format!(
                "kernel {} needs a support radius of at least {min_ratio} particle spacings \
                 (its Shepard sum is off by more than 1% below), got {}",
                scene.kernel.name(),
                scene.support_ratio
            ),
        ));
    }
    c.finite3("gravity", scene.gravity)?;
    c.non_negative("gravity_ramp", scene.gravity_ramp)?;
    if let Some(settle) = &scene.settle {
        c.positive("settle.duration", settle.duration)?;
        c.non_negative("settle.damping_time", settle.damping_time)?;
        if !(0.0..=0.25).contains(&settle.jitter) {
            return Err(c.err(
                "settle.jitter",
                format!(
                    "must lie in [0, 0.25] particle spacings, got {}",
                    settle.jitter
                ),
            ));
        }
        if let Some(nu) = settle.viscosity {
            c.positive("settle.viscosity", nu)?;
        }
    }
    let periodicity = boundary::periodicity(scene, &c)?;
    if let Some(d) = &scene.domain {
        c.ordered("domain", d.min, d.max)?;
    }
    if scene.materials.is_empty() {
        return Err(c.err("materials", "at least one material is needed"));
    }
    let mut rheology = Vec::with_capacity(scene.materials.len());
    for i in 0..scene.materials.len() {
        rheology.push(materials::material(scene, &c, i)?);
    }
    if scene.materials.len() > u16::MAX as usize {
        return Err(c.err("materials", "too many materials"));
    }
    if scene.fluids.is_empty() {
        return Err(c.err("fluids", "at least one fluid block is needed"));
    }
    for (i, f) in scene.fluids.iter().enumerate() {
        let p = format!("fluids[{i}]");
        if !scene.materials.iter().any(|m| m.name == f.material) {
            return Err(c.err(
                format!("{p}.material"),
                format!("unknown material `{}`", f.material),
            ));
        }
        c.finite3(&format!("{p}.velocity"), f.velocity)?;
        match &f.shape {
            FluidShape::Box { min, max } => c.ordered(&format!("{p}.shape"), *min, *max)?,
            FluidShape::Sphere { center, radius } => {
                c.point(&format!("{p}.shape.center"), *center)?;
                c.length(&format!("{p}.shape.radius"), *radius)?;
            }
        }
    }
    let mut walls = MirrorWalls::new();
    for (i, b) in scene.boundaries.iter().enumerate() {
        let p = format!("boundaries[{i}]");
        let layers = match b {
            Boundary::Container {
                min,
                max,
                open,
                moving,
            } => {
                let config = boundary::ContainerConfig {
                    min,
                    max,
                    open,
                    moving,
                };
                walls.push(boundary::container(&c, &p, config, periodicity.axes())?);
                1
            }
            Boundary::Plane {
                center,
                normal,
                tangent,
                size,
                layers,
            } => {
                c.point(&format!("{p}.center"), *center)?;
                c.finite3(&format!("{p}.normal"), *normal)?;
                c.finite3(&format!("{p}.tangent"), *tangent)?;
                c.length(&format!("{p}.size[0]"), size[0])?;
                c.length(&format!("{p}.size[1]"), size[1])?;
                *layers
            }
            Boundary::Sphere {
                center,
                radius,
                layers,
            } => {
                c.point(&format!("{p}.center"), *center)?;
                c.length(&format!("{p}.radius"), *radius)?;
                *layers
            }
            Boundary::Cylinder {
                base,
                axis,
                radius,
                height,
                layers,
            } => {
                c.point(&format!("{p}.base"), *base)?;
                c.finite3(&format!("{p}.axis"), *axis)?;
                c.length(&format!("{p}.radius"), *radius)?;
                c.length(&format!("{p}.height"), *height)?;
                *layers
            }
            Boundary::Mesh {
                path,
                scale,
                translate,
                layers,
            } => {
                if path.trim().is_empty() {
                    return Err(c.err(format!("{p}.path"), "must not be empty"));
                }
                c.positive(&format!("{p}.scale"), *scale)?;
                c.point(&format!("{p}.translate"), *translate)?;
                *layers
            }
        };
        if layers == 0 {
            return Err(c.err(format!("{p}.layers"), "must be at least 1"));
        }
    }
    let pressure = solvers::pressure_params(&c, &scene.pressure)?;
    if let crate::scene::PressureConfig::Wcsph {
        transport_velocity: Some(t),
        ..
    } = &scene.pressure
        && let Some(p) = t.background_pressure
    {
        c.positive("pressure.transport_velocity.background_pressure", p)?;
    }
    c.positive("viscosity.cfl", scene.viscosity.cfl)?;
    let artificial = solvers::artificial_viscosity(&c, scene)?;
    let time_stepping = solvers::time_stepping(&c, &scene.time_step)?;
    if !(0.0..=0.5).contains(&scene.boundary_correction) {
        return Err(c.err(
            "boundary_correction",
            format!("must lie in [0, 0.5], got {}", scene.boundary_correction),
        ));
    }
    c.positive("end_time", scene.end_time)?;
    c.positive("fps", scene.fps)?;
    if let Some(s) = scene.max_speed {
        c.positive("max_speed", s)?;
    }
    Ok(Checked {
        periodicity,
        walls,
        rheology,
        pressure,
        artificial,
        time_stepping,
    })
}

/// The checks of single values, each naming its JSON path and the scene's origin.
pub(super) struct Check<'a> {
    origin: &'a str,
    /// Particle spacing `2r`, the yardstick of geometry checks.
    spacing: Real,
}

impl<'a> Check<'a> {
    pub(super) fn new(scene: &Scene, origin: &'a str) -> Self {
        Self {
            origin,
            spacing: scene.spacing(),
        }
    }

    /// An error of the scene at `path`.
    pub(super) fn err(&self, path: impl Into<String>, reason: impl Into<String>) -> SceneError {
        SceneError::new(self.origin, path, reason)
    }

    /// An error at `path` that a lower crate's error `cause` explains.
    pub(super) fn caused(
        &self,
        path: impl Into<String>,
        reason: impl Into<String>,
        cause: impl Into<SceneCause>,
    ) -> SceneError {
        self.err(path, reason).caused_by(cause)
    }

    /// A kernel that cannot be built at the scene's support radius (`particle_radius` times
    /// twice `support_ratio`).
    pub(super) fn kernel(&self, error: sph_kernels::KernelError) -> SceneError {
        self.caused(
            "particle_radius",
            "the kernel cannot be built at this particle radius and support ratio",
            error,
        )
    }

    pub(super) fn positive(&self, path: &str, x: Real) -> Result<(), SceneError> {
        if x > 0.0 && x.is_finite() {
            Ok(())
        } else {
            Err(self.err(path, format!("must be a positive finite number, got {x}")))
        }
    }

    pub(super) fn non_negative(&self, path: &str, x: Real) -> Result<(), SceneError> {
        if x >= 0.0 && x.is_finite() {
            Ok(())
        } else {
            Err(self.err(
                path,
                format!("must be a non-negative finite number, got {x}"),
            ))
        }
    }

    pub(super) fn finite3(&self, path: &str, a: Vec3) -> Result<(), SceneError> {
        if a.iter().all(|c| c.is_finite()) {
            Ok(())
        } else {
            Err(self.err(path, format!("must have finite components, got {a:?}")))
        }
    }

    /// A point within reach: finite and within [`MAX_COORDINATE_SPACINGS`] of the origin.
    pub(super) fn point(&self, path: &str, a: Vec3) -> Result<(), SceneError> {
        self.finite3(path, a)?;
        let reach = MAX_COORDINATE_SPACINGS * self.spacing;
        match a.iter().position(|c| c.abs() > reach) {
            None => Ok(()),
            Some(k) => Err(self.err(
                path,
                format!(
                    "component {k} ({:e}) lies {:.3e} particle spacings from the origin; \
                     coordinates must stay within {MAX_COORDINATE_SPACINGS:.0e} spacings \
                     (spacing 2r = {} m)",
                    a[k],
                    a[k].abs() / self.spacing,
                    self.spacing
                ),
            )),
        }
    }

    /// A positive finite length of at most [`MAX_EXTENT_SPACINGS`] spacings.
    pub(super) fn length(&self, path: &str, x: Real) -> Result<(), SceneError> {
        self.positive(path, x)?;
        self.span(path, x)
    }

    pub(super) fn span(&self, path: &str, x: Real) -> Result<(), SceneError> {
        if x <= MAX_EXTENT_SPACINGS * self.spacing {
            Ok(())
        } else {
            Err(self.err(
                path,
                format!(
                    "{x:e} m is {:.3e} particle spacings, more than the \
                     {MAX_EXTENT_SPACINGS:.0e} spacings a scene may span (spacing 2r = {} m)",
                    x / self.spacing,
                    self.spacing
                ),
            ))
        }
    }

    /// A box with corners within reach, `min < max` on every axis and edges of at most
    /// [`MAX_EXTENT_SPACINGS`] spacings.
    pub(super) fn ordered(&self, path: &str, min: Vec3, max: Vec3) -> Result<(), SceneError> {
        self.point(&format!("{path}.min"), min)?;
        self.point(&format!("{path}.max"), max)?;
        if !(0..3).all(|k| min[k] < max[k]) {
            return Err(self.err(
                format!("{path}.max"),
                format!("must exceed min on every axis, got min {min:?}, max {max:?}"),
            ));
        }
        for k in 0..3 {
            self.span(&format!("{path}.max[{k}]"), max[k] - min[k])?;
        }
        Ok(())
    }
}
