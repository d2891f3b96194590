//! The scene's materials: their names, densities and viscosities checked, their rheologies
//! turned into viscosity models, and the viscosity each material starts with.

use std::sync::Arc;

use sph_kernels::math::Real;
use sph_rheology::{RheologyError, ViscosityModel};

use super::validate::Check;
use crate::SceneError;
use crate::scene::Scene;

/// Checks material `i` of the scene and builds the model of its `rheology` (`None` for a
/// Newtonian `viscosity`). The rheology's own error, which names its field, is the source.
pub(super) fn material(
    scene: &Scene,
    c: &Check,
    i: usize,
) -> Result<Option<Box<dyn ViscosityModel>>, SceneError> {
    let m = &scene.materials[i];
    let p = format!("materials[{i}]");
    if m.name.trim().is_empty() {
        return Err(c.err(format!("{p}.name"), "must not be empty"));
    }
    if scene.materials[..i].iter().any(|o| o.name == m.name) {
        return Err(c.err(
            format!("{p}.name"),
            format!("duplicate material name `{}`", m.name),
        ));
    }
    if let Some(ch) = m
        .name
        .chars()
        .find(|&ch| ch == ',' || ch == '"' || ch.is_control())
    {
        return Err(c.err(
            format!("{p}.name"),
            format!("{ch:?} is not allowed (material names head columns of stats.csv)"),
        ));
    }
    c.positive(&format!("{p}.density"), m.density)?;
    c.non_negative(&format!("{p}.viscosity"), m.viscosity)?;
    let Some(rheology) = &m.rheology else {
        return Ok(None);
    };
    if m.viscosity != 0.0 {
        return Err(c.err(
            format!("{p}.viscosity"),
            "give either `viscosity` (a Newtonian fluid) or `rheology`, not both",
        ));
    }
    rheology.build(m.density).map(Some).map_err(|e| {
        let path = match &e {
            RheologyError::InvalidParameter { field, .. }
            | RheologyError::MissingParameter { field, .. } => format!("{p}.rheology.{field}"),
            RheologyError::InvalidPoint { index, .. } => format!("{p}.rheology.points[{index}]"),
            RheologyError::EmptyTable => format!("{p}.rheology.points"),
            RheologyError::InvalidDensity { .. } => format!("{p}.density"),
            _ => format!("{p}.rheology"),
        };
        c.caused(
            path,
            format!("invalid rheology of material `{}`", m.name),
            e,
        )
    })
}

/// The viscosity of each material: the models of the shear-dependent ones, the value a particle
/// starts with (its model's value at rest) and the largest any particle can reach.
pub(super) struct Viscosities {
    /// Per material, its model where the viscosity depends on the shear rate; `None` when every
    /// material is Newtonian (the scene then has no strain-rate and rheology stages).
    pub rheology: Option<Vec<Option<Arc<dyn ViscosityModel>>>>,
    /// Per material, the viscosity its particles start with.
    pub initial: Vec<Real>,
    /// The largest viscosity any particle can reach, which bounds the explicit step; `None`
    /// when every material is Newtonian.
    pub ceiling: Option<Real>,
}

impl Viscosities {
    /// The materials' viscosities from the models of their rheologies (`configured`, from
    /// validation), with `custom` models of the caller's in place of a material's own.
    /// Newtonian limits (a Cross fluid with n = 0, ...) count as constant.
    pub(super) fn new(
        scene: &Scene,
        configured: Vec<Option<Box<dyn ViscosityModel>>>,
        custom: &[(&str, Arc<dyn ViscosityModel>)],
    ) -> Self {
        let mut models: Vec<Option<Arc<dyn ViscosityModel>>> = Vec::new();
        let mut initial: Vec<Real> = Vec::new();
        for (m, configured) in scene.materials.iter().zip(configured) {
            if let Some((_, model)) = custom.iter().find(|(name, _)| *name == m.name) {
                initial.push(model.viscosity(0.0));
                models.push((!model.is_newtonian()).then(|| model.clone()));
                continue;
            }
            match configured {
                Some(model) => {
                    let model = Arc::<dyn ViscosityModel>::from(model);
                    initial.push(model.viscosity(0.0));
                    models.push((!model.is_newtonian()).then_some(model));
                }
                None => {
                    initial.push(m.viscosity);
                    models.push(None);
                }
            }
        }
        let ceiling = models.iter().any(Option::is_some).then(|| {
            models
                .iter()
                .zip(&initial)
                .map(|(model, &nu0)| model.as_ref().map_or(nu0, |m| m.bounds().max))
                .fold(0.0, Real::max)
        });
        Self {
            rheology: ceiling.is_some().then_some(models),
            initial,
            ceiling,
        }
    }
}

/// Checks the caller's models: each names a material of the scene and has finite bounds with
/// `0 < min <= max`.
pub(super) fn check_custom(
    scene: &Scene,
    c: &Check,
    custom: &[(&str, Arc<dyn ViscosityModel>)],
) -> Result<(), SceneError> {
    for (name, model) in custom {
        if !scene.materials.iter().any(|m| m.name == *name) {
            let names: Vec<&str> = scene.materials.iter().map(|m| m.name.as_str()).collect();
            return Err(c.err(
                "materials",
                format!(
                    "no material `{name}` for the viscosity model `{}` (the materials are {})",
                    model.name(),
                    names.join(", ")
                ),
            ));
        }
        let b = model.bounds();
        if !(b.min.is_finite() && b.max.is_finite() && b.min > 0.0 && b.min <= b.max) {
            return Err(c.err(
                "materials",
                format!(
                    "the viscosity model `{}` of material `{name}` has bounds [{}, {}] m^2/s; \
                     they must be finite with 0 < min <= max",
                    model.name(),
                    b.min,
                    b.max
                ),
            ));
        }
    }
    Ok(())
}
