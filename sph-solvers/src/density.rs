//! SPH density summation over fluid neighbours, mirror images and boundary particles.

use rayon::prelude::*;

use crate::{FluidParticles, StepContext};

/// `rho_i = m_i W(0) + sum_j m_j W_ij + sum_g m_s(g) W_ig + rho0_i sum_b V_b W_ib`: fluid
/// neighbours `j`, mirror images `g` of fluid particles `s(g)` across container faces, and
/// boundary particles `b` of obstacles with volumes `V_b` (MODEL.md sections 2 and 5).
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
            ctx.for_ghost(i, |_, s, w, _| sum += mass[s] * w);
            let mut boundary = 0.0;
            ctx.for_boundary(i, |b, w, _| boundary += volume[b] * w);
            *rho = sum + rest[i] * boundary;
        });
}
