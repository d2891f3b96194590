//! Prints the lattice sums of every kernel at a few support ratios: the constants behind the
//! particle masses, the viscosity normalisation, its time-step bound, the pressure solver's
//! relaxation and the pressure scale (see `sph_kernels::LatticeSums`).
//!
//! `cargo run --release -p sph-kernels --example lattice_sums`

use sph_kernels::math::Real;
use sph_kernels::{Kernel, KernelChoice, KernelError, KernelVisitor, LatticeSums};

struct Print {
    ratio: Real,
}

impl KernelVisitor for Print {
    type Output = LatticeSums;
    fn visit<K: Kernel>(self, kernel: K) -> LatticeSums {
        let _ = self.ratio;
        LatticeSums::new(&kernel, 1.0, 0.01)
    }
}

fn main() -> Result<(), KernelError> {
    println!(
        "kernel        h/dx  shepard  lap. norm. C  lambda_visc dx^2  ratio  dt nu/dx^2  \
         lambda_p  omega=1.4/lambda_p  gradient M"
    );
    for choice in KernelChoice::ALL {
        for ratio in [2.0, 2.2, 2.6, 3.0] {
            let s = choice.visit(ratio, Print { ratio })?;
            println!(
                "{:<13} {ratio:>4.1}  {:.5}  {:.5}       {:>8.4}          {:.3}  {:.4}      {:.3}     {:.3}               {:.4}",
                choice.name(),
                s.shepard,
                s.laplacian_normalization,
                s.laplacian_eigenvalue,
                s.laplacian_eigenvalue_ratio(),
                2.0 / s.laplacian_eigenvalue,
                s.pressure_eigenvalue,
                1.4 / s.pressure_eigenvalue,
                s.gradient_normalization,
            );
        }
    }
    Ok(())
}
