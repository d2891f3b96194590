//! Solid boundaries: mirror walls for box containers, and Akinci boundary particles for
//! obstacles (samplers, volumes, normals and position correction).
//!
//! A container's faces are mirrors ([`MirrorWalls`]): every step, each fluid particle within a
//! support radius of a face gets its image across the face (and across two or three faces at
//! edges and corners), which the solvers treat as neighbours carrying their source's state
//! ([`Ghosts`]). Any box size works, and fluid slides along a face without lattice friction.
//! Obstacles are sampled with boundary particles, as below.
//!
//! Walls, floors and obstacles are sampled with one or more layers of static particles
//! ([`box_container`], [`plane_patch`], [`sphere`], [`cylinder`], [`sample_mesh`] for closed
//! OBJ meshes), merged into one [`BoundaryParticles`] set ([`BoundaryParticles::append`],
//! [`BoundaryParticles::merge`]), given volumes ([`compute_volumes`]) and used to keep fluid
//! particles out of the solid ([`correct_positions`]). See MODEL.md section 5.
//!
//! ```
//! use sph_boundary::{BoundaryParticles, Walls, box_container, compute_volumes, correct_positions, sphere};
//! use sph_kernels::{CubicSpline, math::{Aabb, Vector, vector}};
//! use sph_neighbors::{Periodicity, oracle::{brute_force_cross, brute_force_self}};
//!
//! let (spacing, h) = (0.1, 0.2);
//! let tank = Aabb::new(Vector::ZERO, vector(1.0, 0.5, 0.8));
//! let walls = box_container(tank, spacing, 2, Walls::ALL.without_max(2))?;
//! let ball = sphere(vector(0.5, 0.25, 0.4), 0.2, spacing, 1)?;
//! let mut boundary = BoundaryParticles::merge([walls, ball]);
//!
//! // Neighbour lists come from the caller (the grid of sph-neighbors in production).
//! let none = Periodicity::none();
//! let lists = brute_force_self(&boundary.position, h, &none);
//! compute_volumes(&mut boundary, &CubicSpline::new(h)?, &lists, &none);
//! assert!(boundary.volume.iter().all(|&v| v > 0.0));
//!
//! // A fluid particle that sank into the floor is pushed back up.
//! let mut fluid = vec![vector(0.25, 0.25, -0.02)];
//! let near = brute_force_cross(&fluid, &boundary.position, h, &none);
//! assert_eq!(correct_positions(&mut fluid, &near, &boundary, h, &none), 1);
//! assert!(fluid[0].z > 0.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # Conventions
//!
//! Every sampler puts its layer `k` (from 0) at depth `(k + 0.5) spacing` inside the solid's
//! surface, with unit normals pointing out of the solid, into the fluid. A fluid particle whose
//! centre sits half a spacing outside the surface, as on a fluid lattice filling a box, is then
//! one spacing from the first layer: [`box_container`] walls continue the fluid lattice
//! `inner.min + (i + 0.5) spacing`. All samplers are deterministic.
//!
//! # Akinci volumes at a flat wall
//!
//! `V_b = 1 / sum_k W_bk` is the inverse number density of the boundary particles, exact inside
//! a uniformly sampled solid (`spacing^3` on a lattice). The surface layer, whose kernel support
//! reaches into the fluid, has fewer boundary neighbours and gets a larger volume. With the
//! customary `h = 2 spacing` a fluid particle of the first layer only sees the first wall layer,
//! so its density is `rho0 (bulk + (V_0 / spacing^3 - 1) P_1)` with `P_1` the kernel sum over one
//! neighbouring lattice plane. Measured by the tests (`tests/wall_density.rs`), lattice
//! fluid on a box floor:
//!
//! | kernel | bulk lattice | 1 layer | 2 layers | 3 layers | `V = spacing^3` |
//! |---|---|---|---|---|---|
//! | cubic spline, first-layer `V_0 / spacing^3` | | 1.427 | 1.176 | 1.176 | 1 |
//! | cubic spline, first fluid layer `rho / rho0` | 1.0000 | 1.0639 | 1.0263 | 1.0263 | 1.0000 |
//! | Wendland C2, first-layer `V_0 / spacing^3` | | 1.285 | 1.104 | 1.104 | 1 |
//! | Wendland C2, first fluid layer `rho / rho0` | 1.0338 | 1.0703 | 1.0471 | 1.0471 | 1.0338 |
//!
//! So Akinci volumes *overestimate* the density of fluid resting on a lattice wall; a third
//! layer changes nothing at `h = 2 spacing` (the first layer's neighbours end with the second
//! layer). The empirical multiplier `gamma ~ 0.7` used with single-layer walls in some codes is
//! `1 / 1.427`, the single-layer cubic-spline excess above; it is specific to that sampling and
//! kernel. For lattice walls [`BoundaryParticles::set_uniform_volume`] with `spacing^3`, the exact
//! cell volume, reproduces the bulk density (the Wendland C2 bulk itself is 3.4 % above `rho0`
//! at `h = 2 spacing`: a property of that kernel on a lattice, not of the wall).
//!
//! No sampling choice removes the excess on principle. The first-layer density is very
//! sensitive to the gap: moving a two-layer wall `0.05 spacing` away from the fluid brings the
//! cubic spline to 0.998 (Wendland C2 needs 0.1 spacing, 0.999), so in a simulation the
//! pressure solver lets the fluid settle a twentieth of a spacing farther from the wall; tuning
//! that offset would be the same kind of fudge as the multiplier. Sampling the wall twice as
//! finely makes it worse (two layers at `spacing / 2` flush with the face: 1.153, four: 1.106
//! with the cubic spline), because the surface deficit of `sum_k W_bk` is a property of the
//! kernel truncation, not of the resolution.
#![warn(missing_docs)]
#![forbid(unsafe_code)]

mod box_container;
mod correction;
mod cylinder;
mod error;
mod mesh;
mod mesh_sampling;
mod mirror;
mod particles;
mod plane;
mod sphere;
mod volume;

pub use box_container::{Walls, box_container};
pub use correction::{
    CONTACT_TOLERANCE, MAX_CORRECTION_PASSES, correct_positions, correct_positions_and_velocities,
};
pub use cylinder::{Cylinder, cylinder};
pub use error::{BoundaryError, ObjProblem};
pub use mesh::TriangleMesh;
pub use mesh_sampling::sample_mesh;
pub use mirror::{Ghosts, MirrorBox, MirrorWalls};
pub use particles::BoundaryParticles;
pub use plane::{PlanePatch, plane_patch};
pub use sphere::sphere;
pub use volume::compute_volumes;
