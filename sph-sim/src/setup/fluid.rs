//! The fluid: blocks sampled on their lattices (whole layers in boxes), masses calibrated on
//! each block's lattice, and the checks that need the particles (a block that is empty, reaches
//! outside the domain or overlaps a wall).

use sph_boundary::{BoundaryParticles, MirrorWalls};
use sph_kernels::math::{Aabb, Real, Vector};
use sph_kernels::{Kernel, KernelVisitor};
use sph_neighbors::Periodicity;
use sph_solvers::FluidParticles;

use super::v;
use super::validate::Check;
use crate::SceneError;
use crate::scene::{Boundary, FluidShape, Packing, Scene};

/// A fluid lattice: the cell spacing per axis and the cell's basis.
pub(super) struct Lattice {
    pub spacing: Vector,
    pub basis: &'static [Vector],
}

/// The sampled fluid.
pub(super) struct SampledFluid {
    pub fluid: FluidParticles,
    /// The lattice of the largest block, on which the viscosity operator is normalised.
    pub lattice: Lattice,
    /// The fastest initial speed of a block.
    pub max_initial_speed: Real,
}

/// Samples every fluid block of the scene, particles of material `m` starting with viscosity
/// `initial_viscosity[m]`. A block must hold a particle and lie inside `domain` and the
/// periodic domain.
pub(super) fn sample_fluids(
    scene: &Scene,
    c: &Check,
    domain: Option<Aabb>,
    periodicity: &Periodicity,
    initial_viscosity: &[Real],
) -> Result<SampledFluid, SceneError> {
    let dx = scene.spacing();
    let h = scene.support_radius();
    let mut fluid = FluidParticles::default();
    let mut v0_max: Real = 0.0;
    // The lattice of the largest block (cell spacing, basis, particle count): the viscosity
    // operator is normalised on it.
    let mut lattice: (Vector, &'static [Vector], usize) = (Vector::splat(dx), &[Vector::ZERO], 0);
    for (i, block) in scene.fluids.iter().enumerate() {
        let path = format!("fluids[{i}]");
        let material_index = scene
            .materials
            .iter()
            .position(|m| m.name == block.material)
            .expect("validated");
        let material = &scene.materials[material_index];
        let (points, spacing, basis) = sample_fluid(&block.shape, block.packing, dx);
        if points.is_empty() {
            return Err(c.err(
                format!("{path}.shape"),
                format!(
                    "the block holds no particle at spacing {dx} (it is thinner than one spacing)"
                ),
            ));
        }
        for p in &points {
            let outside_domain = domain.is_some_and(|d| !d.contains(*p));
            let outside_period = (0..3).any(|a| {
                periodicity.is_axis_periodic(a)
                    && (p[a] < periodicity.min()[a]
                        || p[a] >= periodicity.min()[a] + periodicity.length()[a])
            });
            if outside_domain || outside_period {
                return Err(c.err(
                    format!("{path}.shape"),
                    format!(
                        "the block reaches outside the domain (particle at [{}, {}, {}])",
                        p.x, p.y, p.z
                    ),
                ));
            }
        }
        let velocity = v(block.velocity);
        v0_max = v0_max.max(velocity.length());
        // Masses such that the block's own lattice has exactly the rest density: a lattice
        // summed with the kernel is not exactly `1 / cell` (0.99997 for the cubic spline at
        // `h = 2 dx`, 0.997 at 2.6 dx, 1.0095 for Wendland C2 at 2.6 dx), and a fluid that
        // starts compressed or expanded springs or sags at the first step.
        if points.len() > lattice.2 {
            lattice = (spacing, basis, points.len());
        }
        let shepard = scene
            .kernel
            .visit(h, Shepard { spacing, basis })
            .map_err(|e| c.kernel(e))?;
        let mass =
            material.density * spacing.x * spacing.y * spacing.z / basis.len() as Real / shepard;
        for p in points {
            let id = fluid.len();
            if id >= u32::MAX as usize {
                return Err(c.err("fluids", "more than 2^32 - 1 particles"));
            }
            fluid.push(
                id as u32,
                material_index as u16,
                p,
                velocity,
                mass,
                material.density,
                initial_viscosity[material_index],
            );
        }
    }
    Ok(SampledFluid {
        fluid,
        lattice: Lattice {
            spacing: lattice.0,
            basis: lattice.1,
        },
        max_initial_speed: v0_max,
    })
}

/// Refuses fluid overlapping walls: any fluid particle closer than `r` to a boundary particle,
/// or beyond a container face but within a support radius of the container.
pub(super) fn check_overlaps(
    scene: &Scene,
    c: &Check,
    fluid: &FluidParticles,
    boundary: &BoundaryParticles,
    walls: &MirrorWalls,
    periodicity: &Periodicity,
) -> Result<(), SceneError> {
    let dx = scene.spacing();
    let r = scene.particle_radius;
    let h = scene.support_radius();
    if !boundary.is_empty() {
        let lists =
            sph_neighbors::cross_neighbors(&fluid.position, &boundary.position, r, periodicity)
                .map_err(|e| {
                    c.caused(
                        "fluids",
                        "the neighbour search between fluid and boundary particles failed",
                        e,
                    )
                })?;
        if let Some(i) = (0..fluid.len()).find(|&i| lists.count(i) > 0) {
            let id = fluid.id[i] as usize;
            let block = block_of(scene, dx, id);
            let p = fluid.position[i];
            return Err(c.err(
                format!("fluids[{block}].shape"),
                format!(
                    "the block overlaps a boundary (particle at [{}, {}, {}] lies within {r} of a wall particle)",
                    p.x, p.y, p.z
                ),
            ));
        }
    }
    for (k, container) in walls.boxes().iter().enumerate() {
        let inner = container.inner();
        let near = inner.expanded(h);
        let outside = |p: Vector| {
            (0..3).any(|a| {
                !periodicity.is_axis_periodic(a) && (p[a] < inner.min[a] || p[a] > inner.max[a])
            })
        };
        let beyond_wall = |p: Vector| {
            (0..3).any(|a| {
                !periodicity.is_axis_periodic(a)
                    && ((container.walls().min[a] && p[a] < inner.min[a])
                        || (container.walls().max[a] && p[a] > inner.max[a]))
            })
        };
        if let Some(i) = (0..fluid.len()).find(|&i| {
            let p = fluid.position[i];
            near.contains(p) && outside(p) && beyond_wall(p)
        }) {
            let block = block_of(scene, dx, fluid.id[i] as usize);
            let p = fluid.position[i];
            let index = scene
                .boundaries
                .iter()
                .enumerate()
                .filter(|(_, b)| matches!(b, Boundary::Container { .. }))
                .nth(k)
                .map_or(0, |(index, _)| index);
            return Err(c.err(
                format!("fluids[{block}].shape"),
                format!(
                    "the block overlaps the walls of boundaries[{index}] (particle at [{}, {}, {}] lies beyond a face of the container)",
                    p.x, p.y, p.z
                ),
            ));
        }
    }
    Ok(())
}

/// Lattice points of a fluid shape at about spacing `dx`, and the volume of each point's cell.
///
/// A box is filled exactly: each edge of length `L` gets `n = round(L / dx)` lattice lines at
/// spacing `L / n`, starting half a spacing inside the faces, so a block that fills a container
/// of any size leaves no gap at its walls (the spacing differs from `dx` by at most `dx / 2n`,
/// under 3% from 17 lines on). An edge shorter than one spacing gets no line, and the block is
/// empty. (With face-centred packing, the same holds for cells of edge `4^(1/3) dx`.) A ball takes the points of the cubic lattice of
/// spacing `dx` aligned with its bounding box that lie inside it.
fn sample_fluid(
    shape: &FluidShape,
    packing: Packing,
    dx: Real,
) -> (Vec<Vector>, Vector, &'static [Vector]) {
    let (min, max) = match shape {
        FluidShape::Box { min, max } => (v(*min), v(*max)),
        FluidShape::Sphere { center, radius } => (
            v(*center) - Vector::splat(*radius),
            v(*center) + Vector::splat(*radius),
        ),
    };
    let (edge, basis) = packing_cell(packing, dx);
    let size = max - min;
    let spacing = match shape {
        FluidShape::Box { .. } => {
            // An edge shorter than a cell leaves the block empty (reported by the caller).
            let cells = |len: Real| box_cells(len, edge).max(0.5);
            Vector::new(
                size.x / cells(size.x),
                size.y / cells(size.y),
                size.z / cells(size.z),
            )
        }
        FluidShape::Sphere { .. } => Vector::splat(edge),
    };
    // A tiny relative slack so that an edge of exactly k cells yields k of them.
    let count = |len: Real, s: Real| ((len / s) * (1.0 + 1e-9)).floor().max(0.0) as usize;
    let (nx, ny, nz) = (
        count(size.x, spacing.x),
        count(size.y, spacing.y),
        count(size.z, spacing.z),
    );
    let mut out = Vec::with_capacity(nx * ny * nz * basis.len());
    for i in 0..nx {
        for j in 0..ny {
            for k in 0..nz {
                for b in basis {
                    let p = min + (Vector::new(i as Real, j as Real, k as Real) + *b) * spacing;
                    let inside = match shape {
                        FluidShape::Box { .. } => true,
                        FluidShape::Sphere { center, radius } => {
                            (p - v(*center)).length() <= *radius
                        }
                    };
                    if inside {
                        out.push(p);
                    }
                }
            }
        }
    }
    (out, spacing, basis)
}

/// The cell edge of a packing at one particle per `dx^3`, and the cell's basis.
pub(crate) fn packing_cell(packing: Packing, dx: Real) -> (Real, &'static [Vector]) {
    let basis: &'static [Vector] = match packing {
        Packing::Cubic => &CUBIC,
        Packing::Hexagonal => &FACE_CENTRED,
    };
    (dx * (basis.len() as Real).cbrt(), basis)
}

/// Lattice cells along a box edge of length `len`: `round(len / edge)`, none for an edge
/// shorter than a cell.
pub(crate) fn box_cells(len: Real, edge: Real) -> Real {
    if len < edge * (1.0 - 1e-9) {
        0.0
    } else {
        (len / edge).round()
    }
}

/// The simple cubic lattice: one particle per cell, at its centre.
const CUBIC: [Vector; 1] = [Vector::splat(0.5)];

/// The face-centred cubic lattice: four particles per cell, a quarter cell inside the faces.
const FACE_CENTRED: [Vector; 4] = [
    Vector::new(0.25, 0.25, 0.25),
    Vector::new(0.75, 0.75, 0.25),
    Vector::new(0.75, 0.25, 0.75),
    Vector::new(0.25, 0.75, 0.75),
];

/// The Shepard sum of the scene's kernel on a lattice of cells with a basis.
struct Shepard {
    spacing: Vector,
    basis: &'static [Vector],
}

impl KernelVisitor for Shepard {
    type Output = Real;
    fn visit<K: Kernel>(self, kernel: K) -> Real {
        sph_kernels::LatticeSums::shepard_sum_with_basis(&kernel, self.spacing, self.basis)
    }
}

/// Index of the fluid block that particle id `id` was sampled from.
fn block_of(scene: &Scene, dx: Real, id: usize) -> usize {
    let mut start = 0;
    for (i, b) in scene.fluids.iter().enumerate() {
        start += sample_fluid(&b.shape, b.packing, dx).0.len();
        if id < start {
            return i;
        }
    }
    scene.fluids.len().saturating_sub(1)
}
