//! The fields particles can be coloured by, and how each is read from a PLY frame.

use std::path::Path;

use sph_io::PlyData;

use crate::RenderError;
use crate::run::SceneInfo;

/// A per-particle quantity to colour by.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Field {
    /// `|v|` from `vx`, `vy`, `vz` (m/s).
    Speed,
    /// `density / rest density - 1`, the rest density of each particle's material from
    /// `scene.json`.
    DensityError,
    /// `density` (kg/m^3).
    Density,
    /// `pressure` (Pa).
    Pressure,
    /// `viscosity`, kinematic (m^2/s).
    Viscosity,
    /// `shear_rate` (1/s).
    ShearRate,
    /// `temperature`.
    Temperature,
    /// `material`, the index into the scene's materials, drawn with a colour per material.
    Material,
    /// Any other property of the frames, by its PLY name (e.g. `vy`).
    Property(String),
}

impl Field {
    /// The field of a command-line name: `speed`, `density-error`, `density`, `pressure`,
    /// `viscosity`, `shear-rate`, `temperature`, `material`, or any PLY property name
    /// (whether the frames have it is checked when they are read).
    ///
    /// # Errors
    ///
    /// [`RenderError::InvalidOption`] (`--color`) for a name that cannot be a property.
    pub fn parse(name: &str) -> Result<Self, RenderError> {
        Ok(match name {
            "speed" => Field::Speed,
            "density-error" => Field::DensityError,
            "density" => Field::Density,
            "pressure" => Field::Pressure,
            "viscosity" => Field::Viscosity,
            "shear-rate" | "shear_rate" => Field::ShearRate,
            "temperature" => Field::Temperature,
            "material" => Field::Material,
            other => {
                let plain = other
                    .chars()
                    .next()
                    .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
                    && other.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
                if !plain {
                    return Err(RenderError::InvalidOption {
                        option: "--color",
                        reason: format!(
                            "`{other}` is not a field: use speed, density-error, density, \
                             pressure, viscosity, shear-rate, temperature, material or the \
                             name of a property of the frames"
                        ),
                    });
                }
                Field::Property(other.to_string())
            }
        })
    }

    /// The text above the colour bar, with the unit.
    pub fn label(&self) -> String {
        match self {
            Field::Speed => "speed (m/s)".into(),
            Field::DensityError => "density error (rho/rho0 - 1)".into(),
            Field::Density => "density (kg/m^3)".into(),
            Field::Pressure => "pressure (Pa)".into(),
            Field::Viscosity => "viscosity (m^2/s)".into(),
            Field::ShearRate => "shear rate (1/s)".into(),
            Field::Temperature => "temperature".into(),
            Field::Material => "material".into(),
            Field::Property(name) => name.clone(),
        }
    }

    /// Whether the field is drawn with a colour per category rather than a range.
    pub fn is_categorical(&self) -> bool {
        matches!(self, Field::Material)
    }

    /// The value of the field for every particle of `frame` (read from `path`), with the
    /// run's scene (read from `scene_path`) where there is one.
    ///
    /// # Errors
    ///
    /// [`RenderError::MissingField`] naming `path` when the frame lacks the columns;
    /// [`RenderError::SceneInfo`] when the density error has no rest densities;
    /// [`RenderError::BadFrame`] when a material index has no material in the scene.
    pub fn values(
        &self,
        frame: &PlyData,
        path: &Path,
        scene: Option<&SceneInfo>,
        scene_path: &Path,
    ) -> Result<Vec<f64>, RenderError> {
        let column = |name: &str| frame.column(name).ok_or_else(|| missing(frame, path, name));
        match self {
            Field::Speed => {
                let (x, y, z) = (column("vx")?, column("vy")?, column("vz")?);
                Ok(x.iter()
                    .zip(y)
                    .zip(z)
                    .map(|((x, y), z)| (x * x + y * y + z * z).sqrt())
                    .collect())
            }
            Field::DensityError => {
                let density = column("density")?;
                let scene = scene.ok_or_else(|| RenderError::SceneInfo {
                    path: scene_path.to_path_buf(),
                    reason: "the density error needs the rest density of each material, from \
                             the run's scene.json, which is missing"
                        .into(),
                })?;
                let materials = self.materials(frame, path, scene)?;
                Ok(density
                    .iter()
                    .zip(materials)
                    .map(|(rho, m)| rho / scene.materials[m].density - 1.0)
                    .collect())
            }
            Field::Material => {
                let materials = match scene {
                    Some(scene) => self.materials(frame, path, scene)?,
                    None => material_column(frame, path)?,
                };
                Ok(materials.into_iter().map(|m| m as f64).collect())
            }
            Field::Density => Ok(column("density")?.to_vec()),
            Field::Pressure => Ok(column("pressure")?.to_vec()),
            Field::Viscosity => Ok(column("viscosity")?.to_vec()),
            Field::ShearRate => Ok(column("shear_rate")?.to_vec()),
            Field::Temperature => Ok(column("temperature")?.to_vec()),
            Field::Property(name) => Ok(column(name)?.to_vec()),
        }
    }

    /// Each particle's material index, checked against the scene's materials. Frames of a
    /// scene with one Newtonian material carry no `material` property: all are material 0.
    fn materials(
        &self,
        frame: &PlyData,
        path: &Path,
        scene: &SceneInfo,
    ) -> Result<Vec<usize>, RenderError> {
        let materials = if frame.column("material").is_none() && scene.materials.len() == 1 {
            vec![0; frame.vertex_count]
        } else {
            material_column(frame, path)?
        };
        if let Some((i, m)) = materials
            .iter()
            .enumerate()
            .find(|(_, m)| **m >= scene.materials.len())
        {
            return Err(RenderError::BadFrame {
                path: path.to_path_buf(),
                reason: format!(
                    "particle {i} has material {m}, but the scene has {} material(s)",
                    scene.materials.len()
                ),
            });
        }
        Ok(materials)
    }
}

fn material_column(frame: &PlyData, path: &Path) -> Result<Vec<usize>, RenderError> {
    let values = frame
        .column("material")
        .ok_or_else(|| missing(frame, path, "material"))?;
    values
        .iter()
        .enumerate()
        .map(|(i, &m)| {
            if m >= 0.0 && m.fract() == 0.0 && m <= f64::from(u16::MAX) {
                Ok(m as usize)
            } else {
                Err(RenderError::BadFrame {
                    path: path.to_path_buf(),
                    reason: format!("particle {i} has the material index {m}"),
                })
            }
        })
        .collect()
}

/// The error for a frame without the property `name`.
pub(crate) fn missing(frame: &PlyData, path: &Path, name: &str) -> RenderError {
    RenderError::MissingField {
        path: path.to_path_buf(),
        field: name.to_string(),
        available: frame
            .properties
            .iter()
            .map(|p| p.name.as_str())
            .collect::<Vec<_>>()
            .join(", "),
    }
}
