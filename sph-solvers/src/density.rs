//! SPH density summation with the Akinci boundary contribution.

use rayon::prelude::*;

use crate::{FluidParticles, StepContext};

/// `rho_i = m_i W(0) + sum_j m_j W_ij + rho0_i sum_b V_b W_ib` (MODEL.md sections 2 and 5).
pub fn compute_density(fluid: &mut FluidParticles, ctx: &StepContext) {
    let w0 = ctx.neighborhood.self_weight;
    let mass = &fluid.mass;
    let rest = &fluid.rest_density;
    let volume = &ctx.boundary.volume;
    fluid
        .density
        .par_iter_mut()
        .with_min_len(crate::parallel::CHUNK)
        .enumerate()
        .for_each(|(i, rho)| {
            let mut sum = mass[i] * w0;
            ctx.for_fluid(i, |j, w, _| sum += mass[j] * w);
            let mut boundary = 0.0;
            ctx.for_boundary(i, |b, w, _| boundary += volume[b] * w);
            *rho = sum + rest[i] * boundary;
        });
}
