//! Generalised-Newtonian rheology: viscosity laws of the shear rate, their scene configuration
//! and the steady channel flows that validate them.
//!
//! A [`ViscosityModel`] maps the shear-rate magnitude `gamma_dot` (1/s) to the **kinematic**
//! viscosity `nu` (m^2/s). The built-in laws are those of OpenFOAM's generalised-Newtonian
//! family, written for `nu`:
//!
//! | model | law | OpenFOAM |
//! |---|---|---|
//! | [`Newtonian`] | `nu` | `Newtonian` |
//! | [`CrossModel`] | `nu_inf + (nu_0 - nu_inf) / (1 + (K g)^n)` | `CrossPowerLaw` |
//! | [`CarreauModel`] | `nu_inf + (nu_0 - nu_inf) (1 + (K g)^a)^((n-1)/a)`, capped | `BirdCarreau` |
//! | [`PowerLaw`] | `k g^(n-1)` within `[nu_min, nu_max]` | `powerLaw` |
//! | [`HerschelBulkley`] | `(tau_y / g)(1 - e^(-m g)) + k g^(n-1)`, capped | `HerschelBulkley` |
//! | [`Casson`] | `(sqrt(tau_y / g)(1 - e^(-sqrt(m g))) + sqrt(nu_p))^2`, capped | `Casson` |
//! | [`Tabulated`] | measured points, linear in `log g`-`log nu` | `strainRateFunction` |
//!
//! Every model is finite and positive for every finite shear rate, whatever the size of its
//! exponents, and knows its [`ViscosityBounds`] (the largest viscosity fixes the explicit
//! viscous time step) and its [`Trend`]. A scene describes a material's rheology with a
//! [`RheologyConfig`], in kinematic or dynamic units; [`RheologyConfig::build`] is the one
//! place where dynamic values are divided by the density. The [`channel`] module solves steady
//! plane-channel flow of any model, the reference of the rheology validation cases.
//!
//! ```
//! use sph_rheology::{RheologyConfig, Trend, ViscosityModel};
//!
//! // Chocolate-like Casson fluid, in the units of a rheometer (Pa, Pa s).
//! let json = r#"{"model": "casson", "units": "dynamic", "yield_stress": 10.0,
//!                "plastic_viscosity": 2.0, "regularisation": 100.0, "viscosity_max": 1000.0}"#;
//! let config: RheologyConfig = serde_json::from_str(json).unwrap();
//! let model = config.build(1300.0).unwrap(); // density, kg/m^3
//! assert_eq!(model.name(), "casson");
//! assert_eq!(model.trend(), Trend::Thinning);
//!
//! // At high shear the viscosity tends to the plastic one, 2 / 1300 m^2/s.
//! let nu = model.viscosity(1e6);
//! assert!((nu / (2.0 / 1300.0) - 1.0).abs() < 0.01);
//! assert!(model.viscosity(0.0) <= model.bounds().max);
//!
//! // A law from another crate is a `ViscosityModel` too.
//! #[derive(Debug)]
//! struct Honey;
//! impl ViscosityModel for Honey {
//!     fn name(&self) -> &'static str { "honey" }
//!     fn viscosity(&self, _shear_rate: f64) -> f64 { 7e-3 }
//!     fn bounds(&self) -> sph_rheology::ViscosityBounds {
//!         sph_rheology::ViscosityBounds::constant(7e-3)
//!     }
//! }
//! let laws: Vec<Box<dyn ViscosityModel>> = vec![model, Box::new(Honey)];
//! assert!(laws[1].is_newtonian());
//! ```
#![warn(missing_docs)]
#![forbid(unsafe_code)]
// `x as Real` is a no-op in double precision but a conversion under `sph-kernels/f32`.
#![allow(clippy::unnecessary_cast)]

pub mod channel;
mod config;
mod error;
mod models;
mod numerics;

use std::fmt;

pub use config::{
    CarreauConfig, CassonConfig, CrossConfig, HerschelBulkleyConfig, NewtonianConfig,
    PowerLawConfig, RheologyConfig, TabulatedConfig, Units,
};
pub use error::RheologyError;
pub use models::{
    CarreauModel, Casson, CrossModel, HerschelBulkley, Newtonian, PowerLaw, Tabulated,
};
/// The workspace's scalar type (`f64`), from `sph_kernels::math`.
pub use sph_kernels::math::Real;

/// A generalised-Newtonian viscosity law: kinematic viscosity as a function of the shear-rate
/// magnitude.
///
/// The trait is object safe; stages hold models as `Box<dyn ViscosityModel>` or
/// `Arc<dyn ViscosityModel>`, and a law defined in another crate only has to implement the
/// three required methods.
pub trait ViscosityModel: Send + Sync + fmt::Debug {
    /// Short model name, the `"model"` tag of the scene, e.g. `"cross"`.
    fn name(&self) -> &'static str;

    /// Kinematic viscosity, m^2/s, at the shear rate `shear_rate`, 1/s.
    ///
    /// The shear rate is a magnitude: a negative value is treated as its absolute value. For
    /// every finite input (and `+inf`, taken as the high-shear limit) the result is finite,
    /// positive and within [`bounds`](Self::bounds); a NaN input gives NaN, so that a broken
    /// velocity field is not hidden.
    fn viscosity(&self, shear_rate: Real) -> Real;

    /// Smallest and largest viscosity over all shear rates in `[0, inf)`: finite, with
    /// `0 < min <= max`, and `min <= viscosity(g) <= max` for every `g`. The explicit time step
    /// uses `max`, so that the viscosity cannot exceed the value the step was sized for one
    /// step later. Built-in models give the infimum and supremum (attained or approached) except
    /// where their documentation says the bound is only an enclosure.
    fn bounds(&self) -> ViscosityBounds;

    /// Whether the viscosity does not depend on the shear rate: Newtonian fluids, and the exact
    /// Newtonian limits of the other laws (Cross with `n = 0` or `K = 0`, Carreau with `n = 1`,
    /// ...). The default compares the bounds.
    fn is_newtonian(&self) -> bool {
        let b = self.bounds();
        b.min == b.max
    }

    /// How the viscosity changes with the shear rate. The default, [`Trend::Mixed`], promises
    /// nothing.
    fn trend(&self) -> Trend {
        Trend::Mixed
    }
}

/// The range of a model's viscosity over all shear rates, m^2/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViscosityBounds {
    /// Smallest viscosity (infimum), m^2/s.
    pub min: Real,
    /// Largest viscosity (supremum), m^2/s.
    pub max: Real,
}

impl ViscosityBounds {
    /// The bounds of a constant viscosity `nu`.
    pub const fn constant(nu: Real) -> Self {
        Self { min: nu, max: nu }
    }

    /// `nu` limited to `[min, max]`; NaN stays NaN.
    #[inline]
    pub fn clamp(&self, nu: Real) -> Real {
        // `Real::clamp` would panic on inverted bounds; the comparisons below cannot, and they
        // let NaN through.
        if nu < self.min {
            self.min
        } else if nu > self.max {
            self.max
        } else {
            nu
        }
    }

    /// The single viscosity of a law whose bounds coincide (a Newtonian limit), if they do.
    #[inline]
    pub fn constant_value(&self) -> Option<Real> {
        (self.min == self.max).then_some(self.min)
    }

    /// Whether `min <= nu <= max`.
    pub fn contains(&self, nu: Real) -> bool {
        self.min <= nu && nu <= self.max
    }
}

/// The direction in which a model's viscosity changes with the shear rate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Trend {
    /// The viscosity does not depend on the shear rate.
    Constant,
    /// Shear-thinning: the viscosity never increases with the shear rate (and is not constant).
    Thinning,
    /// Shear-thickening: the viscosity never decreases with the shear rate (and is not
    /// constant).
    Thickening,
    /// Neither, or not known: the viscosity may rise over some shear rates and fall over
    /// others.
    Mixed,
}

impl Trend {
    /// The trend of a law that is monotone in the direction `sign` (negative: thinning,
    /// positive: thickening) unless its bounds make it constant.
    pub(crate) fn monotone(bounds: ViscosityBounds, sign: Real) -> Self {
        if bounds.min == bounds.max || sign == 0.0 {
            Trend::Constant
        } else if sign < 0.0 {
            Trend::Thinning
        } else {
            Trend::Thickening
        }
    }
}
