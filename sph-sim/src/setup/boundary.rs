//! The scene's walls: the periodic domain, containers as mirror walls, obstacles sampled into
//! boundary particles with their volumes, the domain the fluid must stay in, and whether the
//! fluid is enclosed.

use sph_boundary::{
    BoundaryError, BoundaryParticles, Cylinder, MirrorBox, MirrorWalls, PlanePatch, TriangleMesh,
    Walls,
};
use sph_kernels::math::{Aabb, Real, Vector};
use sph_kernels::{Kernel, KernelVisitor};
use sph_neighbors::{NeighborError, NeighborLists, Periodicity};

use super::v;
use super::validate::Check;
use crate::SceneError;
use crate::scene::{Boundary, FACE_NAMES, FluidShape, MovingFace, Scene, Vec3};

/// The periodic domain of `periodic` (none when the scene has none). Each periodic axis must be
/// at least twice the support radius long.
pub(super) fn periodicity(scene: &Scene, c: &Check) -> Result<Periodicity, SceneError> {
    let Some(p) = &scene.periodic else {
        return Ok(Periodicity::none());
    };
    c.point("periodic.min", p.min)?;
    c.point("periodic.max", p.max)?;
    let periodicity = Periodicity::new(v(p.min), v(p.max), p.axes).map_err(|e| {
        let path = match &e {
            NeighborError::InvalidPeriod { axis, .. } => format!("periodic.max[{axis}]"),
            _ => "periodic".to_string(),
        };
        c.caused(path, "must exceed periodic.min on a periodic axis", e)
    })?;
    let h = scene.support_radius();
    for axis in (0..3).filter(|&a| p.axes[a]) {
        let len = periodicity.length()[axis];
        if len < 2.0 * h {
            return Err(c.err(
                format!("periodic.max[{axis}]"),
                format!("periodic length {len} is shorter than twice the support radius {h}"),
            ));
        }
        c.span(&format!("periodic.max[{axis}]"), len)?;
    }
    Ok(periodicity)
}

/// The fields of a `container` boundary.
pub(super) struct ContainerConfig<'a> {
    pub min: &'a Vec3,
    pub max: &'a Vec3,
    pub open: &'a [String],
    pub moving: &'a [MovingFace],
}

/// The mirror walls of the container at JSON path `p`: faces named in `open` left out, faces of
/// `moving` sliding in their own plane.
pub(super) fn container(
    c: &Check,
    p: &str,
    config: ContainerConfig,
    periodic: [bool; 3],
) -> Result<MirrorBox, SceneError> {
    let ContainerConfig {
        min,
        max,
        open,
        moving,
    } = config;
    c.point(&format!("{p}.min"), *min)?;
    c.point(&format!("{p}.max"), *max)?;
    let mut walls = Walls::ALL;
    for (k, face) in open.iter().enumerate() {
        let Some(index) = FACE_NAMES.iter().position(|f| f == face) else {
            return Err(c.err(
                format!("{p}.open[{k}]"),
                format!("unknown face `{face}`, expected one of {FACE_NAMES:?}"),
            ));
        };
        walls = if index % 2 == 0 {
            walls.without_min(index / 2)
        } else {
            walls.without_max(index / 2)
        };
    }
    let mut container =
        MirrorBox::new(Aabb::new(v(*min), v(*max)), walls, periodic).map_err(|e| match e {
            BoundaryError::InvalidBox { .. } => c.caused(
                format!("{p}.max"),
                format!("must exceed min on every axis, got min {min:?}, max {max:?}"),
                e,
            ),
            _ => c.caused(p, "the container has no wall", e),
        })?;
    for k in 0..3 {
        c.span(&format!("{p}.max[{k}]"), max[k] - min[k])?;
    }
    for (k, m) in moving.iter().enumerate() {
        let path = format!("{p}.moving[{k}]");
        let Some(index) = FACE_NAMES.iter().position(|f| *f == m.face) else {
            return Err(c.err(
                format!("{path}.face"),
                format!("unknown face `{}`, expected one of {FACE_NAMES:?}", m.face),
            ));
        };
        if open.contains(&m.face) {
            return Err(c.err(
                format!("{path}.face"),
                format!("face `{}` is open and cannot move", m.face),
            ));
        }
        container = container
            .with_face_velocity(index, v(m.velocity))
            .map_err(|e| {
                c.caused(
                    format!("{path}.velocity"),
                    format!(
                        "a face slides in its own plane: component {} must be 0 and the others \
                         finite, got {:?}",
                        index / 2,
                        m.velocity
                    ),
                    e,
                )
            })?;
    }
    Ok(container)
}

/// The obstacles of the scene (every boundary but containers) as one set of boundary particles,
/// wrapped into the periodic domain, with their volumes, sorted along a Morton curve.
pub(super) fn obstacles(
    scene: &Scene,
    c: &Check,
    periodicity: &Periodicity,
) -> Result<BoundaryParticles, SceneError> {
    let dx = scene.spacing();
    let h = scene.support_radius();
    let (mut boundary, lattice_ranges) = sample_obstacles(scene, c)?;
    if boundary.is_empty() {
        return Ok(boundary);
    }
    let positions: Vec<Vector> = boundary
        .position
        .iter()
        .map(|&p| periodicity.wrap(p))
        .collect();
    boundary.position = positions;
    let lists = sph_neighbors::self_neighbors(&boundary.position, h, periodicity).map_err(|e| {
        c.caused(
            "boundaries",
            "the neighbour search among the boundary particles failed",
            e,
        )
    })?;
    scene
        .kernel
        .visit(
            h,
            VolumeVisitor {
                boundary: &mut boundary,
                lists: &lists,
                periodicity,
            },
        )
        .map_err(|e| c.kernel(e))?;
    // Akinci's V_b = 1 / sum_k W_bk counts only boundary neighbours, so on a multi-layer
    // lattice wall the surface layer (whose support reaches into the fluid side) gets a
    // volume 18% too large with the cubic spline at h = 4r, and fluid resting on it is
    // 2.6% too dense (see sph-boundary's wall-density tests). A plane patch sampled on the
    // fluid lattice has the exact cell volume (2r)^3, which reproduces the bulk density;
    // curved and mesh boundaries keep Akinci's volumes.
    let cell = dx * dx * dx;
    for range in lattice_ranges {
        boundary.volume[range].iter_mut().for_each(|v| *v = cell);
    }
    // Static for the whole run: sort once along a Morton curve for memory locality.
    let perm = sph_neighbors::morton_permutation(&boundary.position, h);
    boundary
        .permute(&perm)
        .map_err(|e| c.caused("boundaries", "cannot sort the boundary particles", e))?;
    Ok(boundary)
}

/// Samples every obstacle of the scene into one set of boundary particles (volumes not yet
/// computed). Also returns the index ranges of the lattice-sampled objects (plane patches),
/// whose particles sit on a regular lattice of spacing `2r` and so have the exact volume
/// `(2r)^3`.
fn sample_obstacles(
    scene: &Scene,
    c: &Check,
) -> Result<(BoundaryParticles, Vec<std::ops::Range<usize>>), SceneError> {
    let dx = scene.spacing();
    let mut all = BoundaryParticles::default();
    let mut lattice = Vec::new();
    for (i, b) in scene.boundaries.iter().enumerate() {
        let (kind, part) = match b {
            Boundary::Container { .. } => continue,
            Boundary::Plane {
                center,
                normal,
                tangent,
                size,
                layers,
            } => (
                "plane",
                sph_boundary::plane_patch(
                    &PlanePatch {
                        center: v(*center),
                        normal: v(*normal),
                        u_axis: v(*tangent),
                        size: *size,
                    },
                    dx,
                    *layers,
                ),
            ),
            Boundary::Sphere {
                center,
                radius,
                layers,
            } => (
                "sphere",
                sph_boundary::sphere(v(*center), *radius, dx, *layers),
            ),
            Boundary::Cylinder {
                base,
                axis,
                radius,
                height,
                layers,
            } => (
                "cylinder",
                sph_boundary::cylinder(
                    &Cylinder {
                        base: v(*base),
                        axis: v(*axis),
                        radius: *radius,
                        height: *height,
                    },
                    dx,
                    *layers,
                ),
            ),
            Boundary::Mesh {
                path: file,
                scale,
                translate,
                layers,
            } => (
                "mesh",
                TriangleMesh::read_obj(file).and_then(|mut mesh| {
                    for p in &mut mesh.vertices {
                        *p = *p * *scale + v(*translate);
                    }
                    sph_boundary::sample_mesh(&mesh, dx, *layers)
                }),
            ),
        };
        let mut part = part.map_err(|e| {
            c.caused(
                format!("boundaries[{i}]"),
                format!("cannot sample the {kind} at spacing 2r = {dx} m"),
                e,
            )
        })?;
        let start = all.len();
        all.append(&mut part);
        if matches!(b, Boundary::Plane { .. }) {
            lattice.push(start..all.len());
        }
    }
    Ok((all, lattice))
}

struct VolumeVisitor<'a> {
    boundary: &'a mut BoundaryParticles,
    lists: &'a NeighborLists,
    periodicity: &'a Periodicity,
}

impl KernelVisitor for VolumeVisitor<'_> {
    type Output = ();
    fn visit<K: Kernel>(self, kernel: K) {
        sph_boundary::compute_volumes(self.boundary, &kernel, self.lists, self.periodicity);
    }
}

/// The domain the fluid must stay in: the scene's `domain`, else around the containers and the
/// obstacles, a support radius `h` wider.
pub(super) fn domain(
    scene: &Scene,
    walls: &MirrorWalls,
    boundary: &BoundaryParticles,
    h: Real,
) -> Option<Aabb> {
    match &scene.domain {
        Some(d) => Some(Aabb::new(v(d.min), v(d.max))),
        None => walls
            .boxes()
            .iter()
            .map(|b| b.inner())
            .chain(Aabb::from_points(&boundary.position))
            .reduce(|a, b| Aabb::new(a.min.min(b.min), a.max.max(b.max)))
            .map(|b| b.expanded(h)),
    }
}

/// Whether the fluid fills a domain it cannot leave: every axis periodic or closed at both ends
/// by the faces of one container, no obstacle inside, and fluid boxes that add up to the
/// domain's volume (within 0.1%). The pressure solvers then allow tension (see
/// `DfsphParams::enclosed`).
pub(super) fn is_enclosed(
    scene: &Scene,
    walls: &MirrorWalls,
    boundary: &BoundaryParticles,
    periodicity: &Periodicity,
) -> bool {
    if !boundary.is_empty() || walls.boxes().len() > 1 {
        return false;
    }
    let container = walls.boxes().first();
    let mut volume = 1.0;
    for a in 0..3 {
        let length = if periodicity.is_axis_periodic(a) {
            periodicity.length()[a]
        } else if let Some(c) = container.filter(|c| c.walls().min[a] && c.walls().max[a]) {
            c.inner().size()[a]
        } else {
            return false;
        };
        volume *= length;
    }
    let mut fluid = 0.0;
    for block in &scene.fluids {
        match &block.shape {
            FluidShape::Box { min, max } => {
                fluid += (0..3).map(|a| max[a] - min[a]).product::<Real>();
            }
            FluidShape::Sphere { .. } => return false,
        }
    }
    fluid >= 0.999 * volume
}
