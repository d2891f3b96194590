//! The built-in viscosity laws, one file each.

mod carreau;
mod casson;
mod cross;
mod herschel_bulkley;
mod newtonian;
mod power_law;
mod tabulated;

pub use carreau::CarreauModel;
pub use casson::Casson;
pub use cross::CrossModel;
pub use herschel_bulkley::HerschelBulkley;
pub use newtonian::Newtonian;
pub use power_law::PowerLaw;
pub use tabulated::Tabulated;

use crate::Real;

/// What every law does before its formula: the magnitude of the shear rate, or the value to
/// return at once. That is NaN for a NaN input (a broken velocity field is not hidden), and
/// `constant` for a law at its Newtonian limit.
fn shear_rate_magnitude(shear_rate: Real, constant: Option<Real>) -> Result<Real, Real> {
    let g = shear_rate.abs();
    if g.is_nan() {
        return Err(Real::NAN);
    }
    match constant {
        Some(nu) => Err(nu),
        None => Ok(g),
    }
}
