//! The `rheology` stage: each particle's viscosity from its material's model.

use sph_kernels::math::Real;
use sph_solvers::parallel;

use super::{Access, Field, Stage, StrainRate};
use crate::{SimError, StepStats, World};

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

    fn access(&self) -> Option<Access> {
        Some(Access::new(
            &[Field::Scalar(StrainRate::FIELD)],
            &[Field::Viscosity],
        ))
    }

    fn run(&mut self, world: &mut World, stats: &mut StepStats) -> Result<(), SimError> {
        use rayon::prelude::*;
        let f = &mut world.fluid;
        let n = f.len();
        let Some(rates) = f.scalars.iter().position(|s| s.name == StrainRate::FIELD) else {
            return Err(SimError::stage(
                Self::NAME,
                format!(
                    "the field `{}` is missing: put the `{}` stage before it",
                    StrainRate::FIELD,
                    StrainRate::NAME
                ),
            ));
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
