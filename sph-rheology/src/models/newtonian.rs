//! Constant viscosity.

use crate::error::Check;
use crate::{Real, RheologyError, Trend, ViscosityBounds, ViscosityModel};

/// A Newtonian fluid: the viscosity does not depend on the shear rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Newtonian {
    viscosity: Real,
}

impl Newtonian {
    /// The model's name, the `"model"` tag of its configuration.
    pub const NAME: &'static str = "newtonian";

    /// A fluid of kinematic viscosity `viscosity` (m^2/s, finite and `> 0`).
    pub fn new(viscosity: Real) -> Result<Self, RheologyError> {
        let check = Check { model: Self::NAME };
        Ok(Self {
            viscosity: check.positive("viscosity", viscosity)?,
        })
    }

    /// The kinematic viscosity, m^2/s.
    pub fn kinematic_viscosity(&self) -> Real {
        self.viscosity
    }
}

impl ViscosityModel for Newtonian {
    fn name(&self) -> &'static str {
        Self::NAME
    }

    fn viscosity(&self, shear_rate: Real) -> Real {
        if shear_rate.is_nan() {
            Real::NAN
        } else {
            self.viscosity
        }
    }

    fn bounds(&self) -> ViscosityBounds {
        ViscosityBounds::constant(self.viscosity)
    }

    fn is_newtonian(&self) -> bool {
        true
    }

    fn trend(&self) -> Trend {
        Trend::Constant
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_and_validated() {
        let water = Newtonian::new(1e-6).unwrap();
        for g in [0.0, -3.0, 1.0, 1e12, Real::INFINITY] {
            assert_eq!(water.viscosity(g), 1e-6);
        }
        assert!(water.viscosity(Real::NAN).is_nan());
        assert_eq!(water.bounds(), ViscosityBounds::constant(1e-6));
        assert!(water.is_newtonian());
        let err = Newtonian::new(0.0).unwrap_err();
        assert_eq!(
            err.to_string(),
            "newtonian: field `viscosity`: 0 is not positive"
        );
    }
}
