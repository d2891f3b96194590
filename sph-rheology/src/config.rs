//! Scene configuration of a material's rheology, and the conversion from dynamic units.

use crate::{
    CarreauModel, Casson, CrossModel, HerschelBulkley, Newtonian, PowerLaw, Real, RheologyError,
    Tabulated, ViscosityModel,
};
use serde::{Deserialize, Serialize};

/// The units of a rheology configuration's viscosity-like values.
///
/// | quantity | `kinematic` | `dynamic` |
/// |---|---|---|
/// | viscosities (plateaus, caps, floors, plastic, tabulated) | m^2/s | Pa s |
/// | consistency `k` of a power law of index `n` | m^2 s^(n-2) | Pa s^n |
/// | yield stress | m^2/s^2 (stress / density) | Pa |
///
/// Shear rates (1/s), times (s) and exponents are the same in both.
#[derive(Deserialize, Serialize, Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[serde(rename_all = "kebab-case")]
pub enum Units {
    /// Values per unit density, as the solvers use them.
    Kinematic,
    /// Values as a rheometer reports them; divided by the material's density on
    /// [`RheologyConfig::build`].
    Dynamic,
}

/// A material's rheology as written in a scene: `"rheology": {"model": ..., "units": ...,
/// ...}`, the `"model"` tag choosing the law and the required `"units"` saying how to read its
/// values (no default, so that a value in Pa s is never taken for m^2/s).
///
/// ```json
/// {"model": "newtonian", "units": "dynamic", "viscosity": 1e-3}
/// {"model": "cross", "units": "kinematic", "viscosity_zero": 25.0, "viscosity_infinity": 10.0, "k": 5.0, "n": 10.0}
/// {"model": "carreau", "units": "dynamic", "viscosity_zero": 1.0, "viscosity_infinity": 1e-3, "k": 1.0, "n": 0.5, "a": 2.0}
/// {"model": "power-law", "units": "dynamic", "consistency": 0.5, "n": 0.5, "viscosity_min": 1e-3, "viscosity_max": 10.0}
/// {"model": "herschel-bulkley", "units": "dynamic", "yield_stress": 10.0, "regularisation": 100.0, "consistency": 2.0, "n": 0.6, "viscosity_min": 1e-3, "viscosity_max": 1e3}
/// {"model": "casson", "units": "dynamic", "yield_stress": 10.0, "plastic_viscosity": 2.0, "regularisation": 100.0, "viscosity_max": 1e3}
/// {"model": "tabulated", "units": "dynamic", "points": [[0.1, 20.0], [1.0, 8.0], [10.0, 2.0]]}
/// ```
///
/// Unknown fields are errors. The meaning and range of each field are those of the model's
/// constructor ([`CrossModel::new`], ...), in the configuration's [`Units`].
#[derive(Deserialize, Serialize, Debug, Clone, PartialEq)]
#[serde(tag = "model", rename_all = "kebab-case")]
#[non_exhaustive]
pub enum RheologyConfig {
    /// `"newtonian"`: [`Newtonian`].
    Newtonian(NewtonianConfig),
    /// `"cross"`: [`CrossModel`].
    Cross(CrossConfig),
    /// `"carreau"`: [`CarreauModel`].
    Carreau(CarreauConfig),
    /// `"power-law"`: [`PowerLaw`].
    PowerLaw(PowerLawConfig),
    /// `"herschel-bulkley"`: [`HerschelBulkley`].
    HerschelBulkley(HerschelBulkleyConfig),
    /// `"casson"`: [`Casson`].
    Casson(CassonConfig),
    /// `"tabulated"`: [`Tabulated`].
    Tabulated(TabulatedConfig),
}

/// Fields of a `"newtonian"` rheology.
#[derive(Deserialize, Serialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct NewtonianConfig {
    /// Units of the values.
    pub units: Units,
    /// The viscosity (m^2/s or Pa s).
    pub viscosity: Real,
}

/// Fields of a `"cross"` rheology ([`CrossModel`]).
#[derive(Deserialize, Serialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CrossConfig {
    /// Units of the values.
    pub units: Units,
    /// `nu_0` (m^2/s or Pa s): the viscosity at rest for `n > 0`, at high shear for `n < 0`.
    pub viscosity_zero: Real,
    /// `nu_inf` (m^2/s or Pa s): the viscosity at high shear for `n > 0`, at rest for `n < 0`.
    pub viscosity_infinity: Real,
    /// The time constant `K`, s.
    pub k: Real,
    /// The exponent `n` (its sign selects thinning or thickening).
    pub n: Real,
}

/// Fields of a `"carreau"` rheology ([`CarreauModel`]).
#[derive(Deserialize, Serialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CarreauConfig {
    /// Units of the values.
    pub units: Units,
    /// `nu_0`, the viscosity at rest (m^2/s or Pa s).
    pub viscosity_zero: Real,
    /// `nu_inf`, the high-shear plateau (m^2/s or Pa s).
    pub viscosity_infinity: Real,
    /// The time constant `K`, s.
    pub k: Real,
    /// The power-law index `n`.
    pub n: Real,
    /// Yasuda's exponent `a`; 2 (Bird-Carreau) when omitted.
    #[serde(default = "default_carreau_a")]
    pub a: Real,
    /// The cap `nu_max` (m^2/s or Pa s); required when `n > 1`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub viscosity_max: Option<Real>,
}

fn default_carreau_a() -> Real {
    CarreauModel::DEFAULT_A
}

/// Fields of a `"power-law"` rheology ([`PowerLaw`]).
#[derive(Deserialize, Serialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PowerLawConfig {
    /// Units of the values.
    pub units: Units,
    /// The consistency `k` (m^2 s^(n-2) or Pa s^n).
    pub consistency: Real,
    /// The flow index `n`.
    pub n: Real,
    /// The floor `nu_min` (m^2/s or Pa s).
    pub viscosity_min: Real,
    /// The cap `nu_max` (m^2/s or Pa s).
    pub viscosity_max: Real,
}

/// Fields of a `"herschel-bulkley"` rheology ([`HerschelBulkley`]).
#[derive(Deserialize, Serialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct HerschelBulkleyConfig {
    /// Units of the values.
    pub units: Units,
    /// The yield stress `tau_y` (m^2/s^2 or Pa).
    pub yield_stress: Real,
    /// Papanastasiou's regularisation time `m`, s.
    pub regularisation: Real,
    /// The consistency `k` (m^2 s^(n-2) or Pa s^n).
    pub consistency: Real,
    /// The flow index `n` (1: Bingham).
    pub n: Real,
    /// The floor `nu_min` (m^2/s or Pa s); required when `n != 1`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub viscosity_min: Option<Real>,
    /// The cap `nu_max` (m^2/s or Pa s).
    pub viscosity_max: Real,
}

/// Fields of a `"casson"` rheology ([`Casson`]).
#[derive(Deserialize, Serialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CassonConfig {
    /// Units of the values.
    pub units: Units,
    /// The yield stress `tau_y` (m^2/s^2 or Pa).
    pub yield_stress: Real,
    /// The plastic viscosity `nu_p` (m^2/s or Pa s).
    pub plastic_viscosity: Real,
    /// The regularisation time `m`, s.
    pub regularisation: Real,
    /// The cap `nu_max` (m^2/s or Pa s).
    pub viscosity_max: Real,
}

/// Fields of a `"tabulated"` rheology ([`Tabulated`]).
#[derive(Deserialize, Serialize, Debug, Clone, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TabulatedConfig {
    /// Units of the viscosities.
    pub units: Units,
    /// The measured points `[shear rate in 1/s, viscosity in m^2/s or Pa s]`, shear rates
    /// strictly increasing.
    pub points: Vec<(Real, Real)>,
}

impl RheologyConfig {
    /// The units of the configuration's values.
    pub fn units(&self) -> Units {
        match self {
            RheologyConfig::Newtonian(c) => c.units,
            RheologyConfig::Cross(c) => c.units,
            RheologyConfig::Carreau(c) => c.units,
            RheologyConfig::PowerLaw(c) => c.units,
            RheologyConfig::HerschelBulkley(c) => c.units,
            RheologyConfig::Casson(c) => c.units,
            RheologyConfig::Tabulated(c) => c.units,
        }
    }

    /// The `"model"` tag, e.g. `"power-law"` (the built model's [`ViscosityModel::name`]).
    pub fn model(&self) -> &'static str {
        match self {
            RheologyConfig::Newtonian(_) => Newtonian::NAME,
            RheologyConfig::Cross(_) => CrossModel::NAME,
            RheologyConfig::Carreau(_) => CarreauModel::NAME,
            RheologyConfig::PowerLaw(_) => PowerLaw::NAME,
            RheologyConfig::HerschelBulkley(_) => HerschelBulkley::NAME,
            RheologyConfig::Casson(_) => Casson::NAME,
            RheologyConfig::Tabulated(_) => Tabulated::NAME,
        }
    }

    /// The viscosity model of a material of density `density` (kg/m^3, finite and `> 0`,
    /// checked in both units).
    ///
    /// In [`Units::Dynamic`] every viscosity, consistency and yield stress is divided by the
    /// density here, and only here; shear rates, times and exponents are kept. Parameters are
    /// validated in the configuration's own units, so errors quote the values as written
    /// (unless the division itself overflows or underflows, when they quote its result).
    pub fn build(&self, density: Real) -> Result<Box<dyn ViscosityModel>, RheologyError> {
        if !density.is_finite() {
            return Err(RheologyError::InvalidDensity {
                value: density,
                reason: "is not finite",
            });
        }
        if density <= 0.0 {
            return Err(RheologyError::InvalidDensity {
                value: density,
                reason: "is not positive",
            });
        }
        match self.units() {
            Units::Kinematic => self.build_divided_by(1.0),
            Units::Dynamic => {
                // Validation in the units of the scene, then the conversion.
                self.build_divided_by(1.0)?;
                self.build_divided_by(density)
            }
        }
    }

    /// The model with every density-dependent value divided by `rho` (1 for kinematic units,
    /// where the division is exact).
    fn build_divided_by(&self, rho: Real) -> Result<Box<dyn ViscosityModel>, RheologyError> {
        let per_rho = |value: Real| value / rho;
        Ok(match self {
            RheologyConfig::Newtonian(c) => Box::new(Newtonian::new(per_rho(c.viscosity))?),
            RheologyConfig::Cross(c) => Box::new(CrossModel::new(
                per_rho(c.viscosity_zero),
                per_rho(c.viscosity_infinity),
                c.k,
                c.n,
            )?),
            RheologyConfig::Carreau(c) => Box::new(CarreauModel::new(
                per_rho(c.viscosity_zero),
                per_rho(c.viscosity_infinity),
                c.k,
                c.n,
                c.a,
                c.viscosity_max.map(per_rho),
            )?),
            RheologyConfig::PowerLaw(c) => Box::new(PowerLaw::new(
                per_rho(c.consistency),
                c.n,
                per_rho(c.viscosity_min),
                per_rho(c.viscosity_max),
            )?),
            RheologyConfig::HerschelBulkley(c) => Box::new(HerschelBulkley::new(
                per_rho(c.yield_stress),
                c.regularisation,
                per_rho(c.consistency),
                c.n,
                c.viscosity_min.map(per_rho),
                per_rho(c.viscosity_max),
            )?),
            RheologyConfig::Casson(c) => Box::new(Casson::new(
                per_rho(c.yield_stress),
                per_rho(c.plastic_viscosity),
                c.regularisation,
                per_rho(c.viscosity_max),
            )?),
            RheologyConfig::Tabulated(c) => {
                let points: Vec<(Real, Real)> =
                    c.points.iter().map(|&(g, nu)| (g, per_rho(nu))).collect();
                Box::new(Tabulated::new(&points)?)
            }
        })
    }
}
