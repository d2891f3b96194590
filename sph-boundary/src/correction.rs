//! Position correction of fluid particles that came too close to the boundary.

use rayon::prelude::*;
use sph_kernels::math::{Real, Vector};
use sph_neighbors::parallel::CHUNK;
use sph_neighbors::{NeighborLists, Periodicity};

use crate::BoundaryParticles;

/// Boundary particles closer than `0.5 h (1 - CONTACT_TOLERANCE)` count as too close: a fluid
/// particle resting on a lattice wall is exactly `0.5 h` from the particle below it, and round-off
/// must not make the correction fire there.
pub const CONTACT_TOLERANCE: Real = 1.0e-4;

/// Largest number of times the correction is applied to one particle per call.
pub const MAX_CORRECTION_PASSES: usize = 16;

/// Pushes fluid particles that came closer than `0.5 h` to boundary particles back out
/// (MODEL.md section 5, T 2-23..2-25), and returns how many moved.
///
/// For fluid particle `i` with boundary neighbours `b` (from `fluid_boundary_neighbors`, one list
/// per fluid particle of indices into `boundary`), with `d_b = |x_i - x_b|` recomputed from the
/// current positions (the lists may predate the last advection; build them with a radius of at
/// least `0.5 h` plus the largest displacement since),
///
/// ```text
/// w_b = max(0, (0.5h - d_b) / 0.5h),   n_avg = sum_b w_b n_b,
/// x_i += (sum_b w_b (0.5h - d_b) / sum_b w_b) n_avg / |n_avg|.
/// ```
///
/// One such step moves a particle straight onto the fluid side, but it does not in general
/// reach `0.5 h` from every boundary particle (a particle between four wall particles moves by
/// their average deficit and is still too close). The step is therefore repeated on the same
/// particle, at most [`MAX_CORRECTION_PASSES`] times, until no listed boundary particle is
/// closer than `0.5 h (1 - CONTACT_TOLERANCE)`; the repetitions converge geometrically. A
/// particle that went right through the wall (beyond `0.5 h` of every boundary particle) is
/// not seen, and where `n_avg` vanishes (opposite walls closer than `h`) the particle stays.
///
/// Velocities are the caller's business: leaving them is the customary choice (the pressure
/// solver removes the approach); to also remove the velocity component into the wall, use
/// [`correct_positions_and_velocities`].
///
/// Positions are not wrapped into the periodic box afterwards; wrap them if the caller needs
/// that. Parallel over fluid particles; each is independent, so the result is deterministic.
///
/// # Panics
///
/// If `fluid_boundary_neighbors` does not have one list per fluid particle, or names a boundary
/// particle that does not exist.
pub fn correct_positions(
    fluid_positions: &mut [Vector],
    fluid_boundary_neighbors: &NeighborLists,
    boundary: &BoundaryParticles,
    h: Real,
    periodicity: &Periodicity,
) -> usize {
    check_lengths(fluid_positions.len(), fluid_boundary_neighbors, boundary);
    fluid_positions
        .par_iter_mut()
        .with_min_len(CHUNK)
        .enumerate()
        .map(|(i, x)| {
            let neighbors = fluid_boundary_neighbors.neighbors(i);
            match correct_one(*x, neighbors, boundary, h, periodicity) {
                Some((moved, _)) => {
                    *x = moved;
                    1
                }
                None => 0,
            }
        })
        .sum()
}

/// [`correct_positions`], and for every particle moved, removes the component of its velocity
/// relative to the wall (the mean velocity of the boundary particles that were too close) that
/// points into the wall: with `n` the direction of the last correction step,
/// `v_rel = v_i - v_wall`, `v_i -= min(0, v_rel . n) n`. Tangential motion and motion away
/// from the wall are kept. Returns how many particles moved.
///
/// # Panics
///
/// As [`correct_positions`], and if `fluid_velocities` is not as long as `fluid_positions`.
pub fn correct_positions_and_velocities(
    fluid_positions: &mut [Vector],
    fluid_velocities: &mut [Vector],
    fluid_boundary_neighbors: &NeighborLists,
    boundary: &BoundaryParticles,
    h: Real,
    periodicity: &Periodicity,
) -> usize {
    check_lengths(fluid_positions.len(), fluid_boundary_neighbors, boundary);
    assert_eq!(
        fluid_velocities.len(),
        fluid_positions.len(),
        "correct_positions_and_velocities: one velocity per fluid particle is needed"
    );
    fluid_positions
        .par_iter_mut()
        .zip(fluid_velocities.par_iter_mut())
        .with_min_len(CHUNK)
        .enumerate()
        .map(|(i, (x, v))| {
            let neighbors = fluid_boundary_neighbors.neighbors(i);
            match correct_one(*x, neighbors, boundary, h, periodicity) {
                Some((moved, contact)) => {
                    *x = moved;
                    let approach = (*v - contact.wall_velocity).dot(contact.direction);
                    if approach < 0.0 {
                        *v -= contact.direction * approach;
                    }
                    1
                }
                None => 0,
            }
        })
        .sum()
}

fn check_lengths(fluid: usize, lists: &NeighborLists, boundary: &BoundaryParticles) {
    assert_eq!(
        lists.len(),
        fluid,
        "correct_positions: one neighbour list per fluid particle is needed"
    );
    assert!(
        boundary.normal.len() == boundary.position.len()
            && boundary.velocity.len() == boundary.position.len(),
        "correct_positions: boundary arrays differ in length"
    );
}

/// Direction of the last correction step and the wall velocity there.
struct Contact {
    direction: Vector,
    wall_velocity: Vector,
}

/// The corrected position of one particle and its contact, or `None` if it was not too close.
fn correct_one(
    x: Vector,
    neighbors: &[u32],
    boundary: &BoundaryParticles,
    h: Real,
    periodicity: &Periodicity,
) -> Option<(Vector, Contact)> {
    let half = 0.5 * h;
    let threshold = half * (1.0 - CONTACT_TOLERANCE);
    let mut x = x;
    let mut contact = None;
    for _ in 0..MAX_CORRECTION_PASSES {
        let mut sum_w: Real = 0.0;
        let mut sum_wd: Real = 0.0;
        let mut n_avg = Vector::ZERO;
        let mut v_sum = Vector::ZERO;
        let mut close = 0usize;
        for &b in neighbors {
            let b = b as usize;
            let d = periodicity.separation(x, boundary.position[b]).length();
            if d < threshold {
                let deficit = half - d;
                let w = deficit / half;
                sum_w += w;
                sum_wd += w * deficit;
                n_avg += boundary.normal[b] * w;
                v_sum += boundary.velocity[b];
                close += 1;
            }
        }
        if close == 0 {
            break;
        }
        let len = n_avg.length();
        if !(len > 0.0 && sum_w > 0.0 && len.is_finite()) {
            break;
        }
        let direction = n_avg / len;
        x += direction * (sum_wd / sum_w);
        contact = Some(Contact {
            direction,
            wall_velocity: v_sum / close as Real,
        });
    }
    contact.map(|c| (x, c))
}
