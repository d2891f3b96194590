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
