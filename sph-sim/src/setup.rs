//! From a [`Scene`] to particles and solvers: validation with precise error locations, fluid
//! and boundary sampling, solver construction.

use sph_boundary::{
    BoundaryParticles, Cylinder, MirrorBox, MirrorWalls, PlanePatch, TriangleMesh, Walls,
};
use sph_kernels::math::{Aabb, Real, Vector};
use sph_kernels::{Kernel, KernelVisitor};
use sph_neighbors::{NeighborLists, Periodicity};
use sph_solvers::{
    ArtificialViscosity, Dfsph, DfsphParams, ExplicitViscosity, FluidParticles, PairMean,
    PressureSolver, TimeStepping, ViscositySolver, WallFriction, Wcsph, WcsphParams,
};

use crate::scene::{
    Boundary, FACE_NAMES, FluidShape, Packing, PressureConfig, Scene, TimeStepConfig, Vec3,
    ViscosityMean, WallCondition,
};
use crate::{SceneError, SimError};
use sph_rheology::ViscosityModel;
use std::sync::Arc;

pub(crate) fn v(a: Vec3) -> Vector {
    Vector::new(a[0], a[1], a[2])
}

/// Most particle spacings a scene's box, ball or obstacle may span along one axis. A million
/// spacings is a trillion particles per filled cube face and beyond the 2^21 cells per axis of
/// the neighbour grid (cell = support radius); larger geometry is a typing error, and sampling
/// or gridding it would not end.
pub(crate) const MAX_EXTENT_SPACINGS: Real = 1.0e6;

/// Farthest a coordinate may lie from the origin, in particle spacings: further out, positions
/// lose the precision of the spacing and the grid's integer cell coordinates overflow.
pub(crate) const MAX_COORDINATE_SPACINGS: Real = 1.0e9;

struct Check<'a> {
    origin: &'a str,
    /// Particle spacing `2r`, the yardstick of geometry checks.
    spacing: Real,
}

impl Check<'_> {
    fn err(&self, path: impl Into<String>, reason: impl Into<String>) -> SceneError {
        SceneError {
            origin: self.origin.to_string(),
            path: path.into(),
            reason: reason.into(),
        }
    }

    /// A kernel that cannot be built at the scene's support radius (`particle_radius` times
    /// twice `support_ratio`; validation rejects such scenes first).
    fn kernel(&self, error: sph_kernels::KernelError) -> SceneError {
        self.err("particle_radius", error.to_string())
    }

    fn positive(&self, path: &str, x: Real) -> Result<(), SceneError> {
        if x > 0.0 && x.is_finite() {
            Ok(())
        } else {
            Err(self.err(path, format!("must be a positive finite number, got {x}")))
        }
    }

    fn non_negative(&self, path: &str, x: Real) -> Result<(), SceneError> {
        if x >= 0.0 && x.is_finite() {
            Ok(())
        } else {
            Err(self.err(
                path,
                format!("must be a non-negative finite number, got {x}"),
            ))
        }
    }

    fn finite3(&self, path: &str, a: Vec3) -> Result<(), SceneError> {
        if a.iter().all(|c| c.is_finite()) {
            Ok(())
        } else {
            Err(self.err(path, format!("must have finite components, got {a:?}")))
        }
    }

    /// A point within reach: finite and within [`MAX_COORDINATE_SPACINGS`] of the origin.
    fn point(&self, path: &str, a: Vec3) -> Result<(), SceneError> {
        self.finite3(path, a)?;
        let reach = MAX_COORDINATE_SPACINGS * self.spacing;
        match a.iter().position(|c| c.abs() > reach) {
            None => Ok(()),
            Some(k) => Err(self.err(
                path,
                format!(
                    "component {k} ({:e}) lies {:.3e} particle spacings from the origin; \
                     coordinates must stay within {MAX_COORDINATE_SPACINGS:.0e} spacings \
                     (spacing 2r = {} m)",
                    a[k],
                    a[k].abs() / self.spacing,
                    self.spacing
                ),
            )),
        }
    }

    /// A positive finite length of at most [`MAX_EXTENT_SPACINGS`] spacings.
    fn length(&self, path: &str, x: Real) -> Result<(), SceneError> {
        self.positive(path, x)?;
        self.span(path, x)
    }

    fn span(&self, path: &str, x: Real) -> Result<(), SceneError> {
        if x <= MAX_EXTENT_SPACINGS * self.spacing {
            Ok(())
        } else {
            Err(self.err(
                path,
                format!(
                    "{x:e} m is {:.3e} particle spacings, more than the \
                     {MAX_EXTENT_SPACINGS:.0e} spacings a scene may span (spacing 2r = {} m)",
                    x / self.spacing,
                    self.spacing
                ),
            ))
        }
    }

    fn ordered(&self, path: &str, min: Vec3, max: Vec3) -> Result<(), SceneError> {
        self.point(&format!("{path}.min"), min)?;
        self.point(&format!("{path}.max"), max)?;
        if !(0..3).all(|k| min[k] < max[k]) {
            return Err(self.err(
                format!("{path}.max"),
                format!("must exceed min on every axis, got min {min:?}, max {max:?}"),
            ));
        }
        for k in 0..3 {
            self.span(&format!("{path}.max[{k}]"), max[k] - min[k])?;
        }
        Ok(())
    }

    fn iterations(&self, path: &str, min: usize, max: usize) -> Result<(), SceneError> {
        if max == 0 || max < min {
            Err(self.err(
                path,
                format!("must be at least 1 and at least the minimum ({min}), got {max}"),
            ))
        } else {
            Ok(())
        }
    }
}

/// Checks every value of the scene that can be checked without sampling, naming the JSON path of
/// the first offending value.
pub(crate) fn validate(scene: &Scene, origin: &str) -> Result<(), SceneError> {
    let c = Check {
        origin,
        spacing: scene.spacing(),
    };
    if scene.name.trim().is_empty() {
        return Err(c.err("name", "must not be empty"));
    }
    c.positive("particle_radius", scene.particle_radius)?;
    c.positive("support_ratio", scene.support_ratio)?;
    let min_ratio = scene.kernel.min_support_ratio();
    if scene.support_ratio < min_ratio {
        return Err(c.err(
            "support_ratio",
            format!(
                "kernel {} needs a support radius of at least {min_ratio} particle spacings \
                 (its Shepard sum is off by more than 1% below), got {}",
                scene.kernel.name(),
                scene.support_ratio
            ),
        ));
    }
    c.finite3("gravity", scene.gravity)?;
    c.non_negative("gravity_ramp", scene.gravity_ramp)?;
    if let Some(p) = &scene.periodic {
        let h = scene.support_radius();
        c.point("periodic.min", p.min)?;
        c.point("periodic.max", p.max)?;
        for axis in 0..3 {
            if !p.axes[axis] {
                continue;
            }
            let len = p.max[axis] - p.min[axis];
            if !(len.is_finite() && len > 0.0) {
                return Err(c.err(
                    format!("periodic.max[{axis}]"),
                    format!("must exceed periodic.min[{axis}] on a periodic axis"),
                ));
            }
            if len < 2.0 * h {
                return Err(c.err(
                    format!("periodic.max[{axis}]"),
                    format!("periodic length {len} is shorter than twice the support radius {h}"),
                ));
            }
            c.span(&format!("periodic.max[{axis}]"), len)?;
        }
    }
    if let Some(d) = &scene.domain {
        c.ordered("domain", d.min, d.max)?;
    }
    if scene.materials.is_empty() {
        return Err(c.err("materials", "at least one material is needed"));
    }
    for (i, m) in scene.materials.iter().enumerate() {
        let p = format!("materials[{i}]");
        if m.name.trim().is_empty() {
            return Err(c.err(format!("{p}.name"), "must not be empty"));
        }
        if scene.materials[..i].iter().any(|o| o.name == m.name) {
            return Err(c.err(
                format!("{p}.name"),
                format!("duplicate material name `{}`", m.name),
            ));
        }
        if let Some(ch) = m
            .name
            .chars()
            .find(|&ch| ch == ',' || ch == '"' || ch.is_control())
        {
            return Err(c.err(
                format!("{p}.name"),
                format!("{ch:?} is not allowed (material names head columns of stats.csv)"),
            ));
        }
        c.positive(&format!("{p}.density"), m.density)?;
        c.non_negative(&format!("{p}.viscosity"), m.viscosity)?;
        if let Some(rheology) = &m.rheology {
            if m.viscosity != 0.0 {
                return Err(c.err(
                    format!("{p}.viscosity"),
                    "give either `viscosity` (a Newtonian fluid) or `rheology`, not both",
                ));
            }
            rheology
                .build(m.density)
                .map_err(|e| c.err(format!("{p}.rheology"), e.to_string()))?;
        }
    }
    if scene.materials.len() > u16::MAX as usize {
        return Err(c.err("materials", "too many materials"));
    }
    if scene.fluids.is_empty() {
        return Err(c.err("fluids", "at least one fluid block is needed"));
    }
    for (i, f) in scene.fluids.iter().enumerate() {
        let p = format!("fluids[{i}]");
        if !scene.materials.iter().any(|m| m.name == f.material) {
            return Err(c.err(
                format!("{p}.material"),
                format!("unknown material `{}`", f.material),
            ));
        }
        c.finite3(&format!("{p}.velocity"), f.velocity)?;
        match &f.shape {
            FluidShape::Box { min, max } => c.ordered(&format!("{p}.shape"), *min, *max)?,
            FluidShape::Sphere { center, radius } => {
                c.point(&format!("{p}.shape.center"), *center)?;
                c.length(&format!("{p}.shape.radius"), *radius)?;
            }
        }
    }
    for (i, b) in scene.boundaries.iter().enumerate() {
        let p = format!("boundaries[{i}]");
        let layers = match b {
            Boundary::Container {
                min,
                max,
                open,
                moving,
            } => {
                c.ordered(&p, *min, *max)?;
                for (k, face) in open.iter().enumerate() {
                    if !FACE_NAMES.contains(&face.as_str()) {
                        return Err(c.err(
                            format!("{p}.open[{k}]"),
                            format!("unknown face `{face}`, expected one of {FACE_NAMES:?}"),
                        ));
                    }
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
                    c.finite3(&format!("{path}.velocity"), m.velocity)?;
                    if m.velocity[index / 2] != 0.0 {
                        return Err(c.err(
                            format!("{path}.velocity"),
                            format!(
                                "a face slides in its own plane: component {} must be 0, got {}",
                                index / 2,
                                m.velocity[index / 2]
                            ),
                        ));
                    }
                }
                1
            }
            Boundary::Plane {
                center,
                normal,
                tangent,
                size,
                layers,
            } => {
                c.point(&format!("{p}.center"), *center)?;
                c.finite3(&format!("{p}.normal"), *normal)?;
                c.finite3(&format!("{p}.tangent"), *tangent)?;
                c.length(&format!("{p}.size[0]"), size[0])?;
                c.length(&format!("{p}.size[1]"), size[1])?;
                *layers
            }
            Boundary::Sphere {
                center,
                radius,
                layers,
            } => {
                c.point(&format!("{p}.center"), *center)?;
                c.length(&format!("{p}.radius"), *radius)?;
                *layers
            }
            Boundary::Cylinder {
                base,
                axis,
                radius,
                height,
                layers,
            } => {
                c.point(&format!("{p}.base"), *base)?;
                c.finite3(&format!("{p}.axis"), *axis)?;
                c.length(&format!("{p}.radius"), *radius)?;
                c.length(&format!("{p}.height"), *height)?;
                *layers
            }
            Boundary::Mesh {
                path,
                scale,
                translate,
                layers,
            } => {
                if path.trim().is_empty() {
                    return Err(c.err(format!("{p}.path"), "must not be empty"));
                }
                c.positive(&format!("{p}.scale"), *scale)?;
                c.point(&format!("{p}.translate"), *translate)?;
                *layers
            }
        };
        if layers == 0 {
            return Err(c.err(format!("{p}.layers"), "must be at least 1"));
        }
    }
    match &scene.pressure {
        PressureConfig::Dfsph {
            density_tolerance,
            divergence_tolerance,
            min_density_iterations,
            max_density_iterations,
            min_divergence_iterations,
            max_divergence_iterations,
            relaxation,
            ..
        } => {
            if let Some(relaxation) = relaxation
                && !(*relaxation > 0.0 && *relaxation <= 1.0)
            {
                return Err(c.err(
                    "pressure.relaxation",
                    format!("must lie in (0, 1], got {relaxation}"),
                ));
            }
            c.positive("pressure.density_tolerance", *density_tolerance)?;
            c.positive("pressure.divergence_tolerance", *divergence_tolerance)?;
            c.iterations(
                "pressure.max_density_iterations",
                min_density_iterations.unwrap_or(1),
                *max_density_iterations,
            )?;
            c.iterations(
                "pressure.max_divergence_iterations",
                *min_divergence_iterations,
                *max_divergence_iterations,
            )?;
        }
        PressureConfig::Wcsph {
            speed_of_sound,
            exponent,
        } => {
            c.positive("pressure.speed_of_sound", *speed_of_sound)?;
            c.positive("pressure.exponent", *exponent)?;
        }
    }
    c.positive("viscosity.cfl", scene.viscosity.cfl)?;
    if let Some(av) = &scene.viscosity.artificial {
        c.positive("viscosity.artificial.alpha", av.alpha)?;
        if let Some(speed) = av.speed_of_sound {
            c.positive("viscosity.artificial.speed_of_sound", speed)?;
        }
    }
    match &scene.time_step {
        TimeStepConfig::Adaptive { cfl, min, max } => {
            c.positive("time_step.cfl", *cfl)?;
            c.positive("time_step.min", *min)?;
            c.positive("time_step.max", *max)?;
            if min > max {
                return Err(c.err(
                    "time_step.min",
                    format!("must not exceed time_step.max ({max}), got {min}"),
                ));
            }
        }
        TimeStepConfig::Fixed { dt } => c.positive("time_step.dt", *dt)?,
    }
    if !(0.0..=0.5).contains(&scene.boundary_correction) {
        return Err(c.err(
            "boundary_correction",
            format!("must lie in [0, 0.5], got {}", scene.boundary_correction),
        ));
    }
    c.positive("end_time", scene.end_time)?;
    c.positive("fps", scene.fps)?;
    if let Some(s) = scene.max_speed {
        c.positive("max_speed", s)?;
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

/// The lattice sums of the scene's kernel at spacing `dx` (see `sph_kernels::LatticeSums`).
struct Sums {
    dx: Real,
}

impl KernelVisitor for Sums {
    type Output = sph_kernels::LatticeSums;
    fn visit<K: Kernel>(self, kernel: K) -> sph_kernels::LatticeSums {
        sph_kernels::LatticeSums::new(&kernel, self.dx, 0.01)
    }
}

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

/// The walls of a container, with open faces and periodic axes left out.
fn container_walls(open: &[String], periodic: [bool; 3]) -> Walls {
    let mut walls = Walls::ALL.without_periodic(periodic);
    for face in open {
        if let Some(k) = FACE_NAMES.iter().position(|f| f == face) {
            walls = if k % 2 == 0 {
                walls.without_min(k / 2)
            } else {
                walls.without_max(k / 2)
            };
        }
    }
    walls
}

/// The mirror walls of the scene's containers.
fn mirror_walls(
    scene: &Scene,
    origin: &str,
    periodic: [bool; 3],
) -> Result<MirrorWalls, SceneError> {
    let mut walls = MirrorWalls::new();
    for (i, b) in scene.boundaries.iter().enumerate() {
        let Boundary::Container {
            min,
            max,
            open,
            moving,
        } = b
        else {
            continue;
        };
        let wrap = |e: sph_boundary::BoundaryError| SceneError {
            origin: origin.to_string(),
            path: format!("boundaries[{i}]"),
            reason: e.to_string(),
        };
        let mut container = MirrorBox::new(
            Aabb::new(v(*min), v(*max)),
            container_walls(open, [false; 3]),
            periodic,
        )
        .map_err(wrap)?;
        for m in moving {
            let face = FACE_NAMES
                .iter()
                .position(|f| *f == m.face)
                .expect("validated");
            container = container
                .with_face_velocity(face, v(m.velocity))
                .map_err(wrap)?;
        }
        walls.push(container);
    }
    Ok(walls)
}

/// Samples every obstacle of the scene (every boundary but containers) into one set of boundary
/// particles (volumes not yet computed). Also returns the index ranges of the lattice-sampled
/// objects (plane patches), whose particles sit on a regular lattice of spacing `2r` and so have
/// the exact volume `(2r)^3`.
fn sample_boundaries(
    scene: &Scene,
    origin: &str,
) -> Result<(BoundaryParticles, Vec<std::ops::Range<usize>>), SceneError> {
    let dx = scene.spacing();
    let mut all = BoundaryParticles::default();
    let mut lattice = Vec::new();
    for (i, b) in scene.boundaries.iter().enumerate() {
        let path = format!("boundaries[{i}]");
        let wrap = |e: sph_boundary::BoundaryError| SceneError {
            origin: origin.to_string(),
            path: path.clone(),
            reason: e.to_string(),
        };
        let mut part = match b {
            Boundary::Container { .. } => continue,
            Boundary::Plane {
                center,
                normal,
                tangent,
                size,
                layers,
            } => sph_boundary::plane_patch(
                &PlanePatch {
                    center: v(*center),
                    normal: v(*normal),
                    u_axis: v(*tangent),
                    size: *size,
                },
                dx,
                *layers,
            ),
            Boundary::Sphere {
                center,
                radius,
                layers,
            } => sph_boundary::sphere(v(*center), *radius, dx, *layers),
            Boundary::Cylinder {
                base,
                axis,
                radius,
                height,
                layers,
            } => sph_boundary::cylinder(
                &Cylinder {
                    base: v(*base),
                    axis: v(*axis),
                    radius: *radius,
                    height: *height,
                },
                dx,
                *layers,
            ),
            Boundary::Mesh {
                path: file,
                scale,
                translate,
                layers,
            } => TriangleMesh::read_obj(file).and_then(|mut mesh| {
                for p in &mut mesh.vertices {
                    *p = *p * *scale + v(*translate);
                }
                sph_boundary::sample_mesh(&mesh, dx, *layers)
            }),
        }
        .map_err(wrap)?;
        let start = all.len();
        all.append(&mut part);
        if matches!(b, Boundary::Plane { .. }) {
            lattice.push(start..all.len());
        }
    }
    Ok((all, lattice))
}

/// Everything built from a scene.
pub(crate) struct Built {
    pub fluid: FluidParticles,
    pub boundary: BoundaryParticles,
    pub walls: MirrorWalls,
    pub periodicity: Periodicity,
    pub domain: Option<Aabb>,
    pub max_speed: Real,
    pub pressure: Box<dyn PressureSolver>,
    pub viscosity: Vec<Box<dyn ViscositySolver>>,
    /// Per material, its model where the viscosity depends on the shear rate; `None` when
    /// every material is Newtonian (the scene then has no strain-rate and rheology stages).
    pub rheology: Option<Vec<Option<Arc<dyn ViscosityModel>>>>,
    pub time_stepping: TimeStepping,
    pub initial_dt: Real,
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

/// Validates the scene, samples fluid and boundaries, and builds the solvers.
///
/// `custom` gives materials, by name, a viscosity model of the caller's in place of their
/// `viscosity` or `rheology`.
pub(crate) fn build(
    scene: &Scene,
    origin: &str,
    custom: &[(&str, Arc<dyn ViscosityModel>)],
) -> Result<Built, SimError> {
    validate(scene, origin)?;
    let c = Check {
        origin,
        spacing: scene.spacing(),
    };
    // Particle ids are `u32`: refuse before sampling, not after allocating.
    let fluid_estimate: Real = (0..scene.fluids.len())
        .map(|i| crate::sizing::fluid_block_particles(scene, i))
        .sum();
    if fluid_estimate >= u32::MAX as Real {
        return Err(c
            .err(
                "fluids",
                format!("about {fluid_estimate:.3e} particles, more than 2^32 - 1"),
            )
            .into());
    }
    for (name, model) in custom {
        if !scene.materials.iter().any(|m| m.name == *name) {
            let names: Vec<&str> = scene.materials.iter().map(|m| m.name.as_str()).collect();
            return Err(c
                .err(
                    "materials",
                    format!(
                        "no material `{name}` for the viscosity model `{}` (the materials are {})",
                        model.name(),
                        names.join(", ")
                    ),
                )
                .into());
        }
        let b = model.bounds();
        if !(b.min.is_finite() && b.max.is_finite() && b.min > 0.0 && b.min <= b.max) {
            return Err(c
                .err(
                    "materials",
                    format!(
                        "the viscosity model `{}` of material `{name}` has bounds [{}, {}] m^2/s; \
                         they must be finite with 0 < min <= max",
                        model.name(),
                        b.min,
                        b.max
                    ),
                )
                .into());
        }
    }
    let dx = scene.spacing();
    let r = scene.particle_radius;
    let h = scene.support_radius();
    let periodicity = match &scene.periodic {
        Some(p) => Periodicity::new(v(p.min), v(p.max), p.axes)
            .map_err(|e| c.err("periodic", e.to_string()))?,
        None => Periodicity::none(),
    };
    let periodic_axes = periodicity.axes();

    // Container faces, obstacles and the obstacles' volumes.
    let walls = mirror_walls(scene, origin, periodic_axes)?;
    let (mut boundary, lattice_ranges) = sample_boundaries(scene, origin)?;
    if !boundary.is_empty() {
        let positions: Vec<Vector> = boundary
            .position
            .iter()
            .map(|&p| periodicity.wrap(p))
            .collect();
        boundary.position = positions;
        let lists = sph_neighbors::self_neighbors(&boundary.position, h, &periodicity)
            .map_err(|e| c.err("boundaries", e.to_string()))?;
        scene
            .kernel
            .visit(
                h,
                VolumeVisitor {
                    boundary: &mut boundary,
                    lists: &lists,
                    periodicity: &periodicity,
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
        boundary.permute(&perm)?;
    }

    // Domain the fluid must stay in: around the containers and the obstacles.
    let domain = match &scene.domain {
        Some(d) => Some(Aabb::new(v(d.min), v(d.max))),
        None => walls
            .boxes()
            .iter()
            .map(|b| b.inner())
            .chain(Aabb::from_points(&boundary.position))
            .reduce(|a, b| Aabb::new(a.min.min(b.min), a.max.max(b.max)))
            .map(|b| b.expanded(h)),
    };

    // Viscosity models, and the viscosity a particle of each material starts with (its
    // model's value at rest). Newtonian limits (a Cross fluid with n = 0, ...) count as constant.
    let mut models: Vec<Option<Arc<dyn ViscosityModel>>> = Vec::new();
    let mut initial_viscosity: Vec<Real> = Vec::new();
    for (i, m) in scene.materials.iter().enumerate() {
        if let Some((_, model)) = custom.iter().find(|(name, _)| *name == m.name) {
            initial_viscosity.push(model.viscosity(0.0));
            models.push((!model.is_newtonian()).then(|| model.clone()));
            continue;
        }
        match &m.rheology {
            Some(config) => {
                let model = Arc::<dyn ViscosityModel>::from(
                    config
                        .build(m.density)
                        .map_err(|e| c.err(format!("materials[{i}].rheology"), e.to_string()))?,
                );
                initial_viscosity.push(model.viscosity(0.0));
                models.push((!model.is_newtonian()).then_some(model));
            }
            None => {
                initial_viscosity.push(m.viscosity);
                models.push(None);
            }
        }
    }
    // The largest viscosity any particle can reach, which bounds the explicit step.
    let viscosity_ceiling = models.iter().any(Option::is_some).then(|| {
        models
            .iter()
            .zip(&initial_viscosity)
            .map(|(model, &nu0)| model.as_ref().map_or(nu0, |m| m.bounds().max))
            .fold(0.0, Real::max)
    });
    let rheology = viscosity_ceiling.is_some().then_some(models);

    // Fluid.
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
            return Err(c
                .err(
                    format!("{path}.shape"),
                    format!("the block holds no particle at spacing {dx} (it is thinner than one spacing)"),
                )
                .into());
        }
        for p in &points {
            let outside_domain = domain.is_some_and(|d| !d.contains(*p));
            let outside_period = (0..3).any(|a| {
                periodicity.is_axis_periodic(a)
                    && (p[a] < periodicity.min()[a]
                        || p[a] >= periodicity.min()[a] + periodicity.length()[a])
            });
            if outside_domain || outside_period {
                return Err(c
                    .err(
                        format!("{path}.shape"),
                        format!(
                            "the block reaches outside the domain (particle at [{}, {}, {}])",
                            p.x, p.y, p.z
                        ),
                    )
                    .into());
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
                return Err(c.err("fluids", "more than 2^32 - 1 particles").into());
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

    // Fluid overlapping walls: any fluid particle closer than r to a boundary particle, or
    // beyond a container face but within a support radius of the container.
    if !boundary.is_empty() {
        let lists =
            sph_neighbors::cross_neighbors(&fluid.position, &boundary.position, r, &periodicity)
                .map_err(|e| c.err("fluids", e.to_string()))?;
        if let Some(i) = (0..fluid.len()).find(|&i| lists.count(i) > 0) {
            let id = fluid.id[i] as usize;
            let block = block_of(scene, dx, id);
            let p = fluid.position[i];
            return Err(c
                .err(
                    format!("fluids[{block}].shape"),
                    format!(
                        "the block overlaps a boundary (particle at [{}, {}, {}] lies within {r} of a wall particle)",
                        p.x, p.y, p.z
                    ),
                )
                .into());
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
            return Err(c
                .err(
                    format!("fluids[{block}].shape"),
                    format!(
                        "the block overlaps the walls of boundaries[{index}] (particle at [{}, {}, {}] lies beyond a face of the container)",
                        p.x, p.y, p.z
                    ),
                )
                .into());
        }
    }

    // Instability bound on speed.
    let extent = domain
        .map(|d| d.size().length())
        .or_else(|| Aabb::from_points(&fluid.position).map(|b| b.size().length() + h))
        .unwrap_or(h);
    let g = v(scene.gravity).length();
    let max_speed = scene
        .max_speed
        .unwrap_or_else(|| 10.0 * (2.0 * g * extent).sqrt().max(v0_max).max(h / 1.0));

    // Solvers.
    let enclosed = is_enclosed(scene, &walls, &boundary, &periodicity);
    let sums = scene
        .kernel
        .visit(h, Sums { dx })
        .map_err(|e| c.kernel(e))?;
    let pressure: Box<dyn PressureSolver> = match scene.pressure {
        PressureConfig::Dfsph {
            density_tolerance,
            divergence_tolerance,
            min_density_iterations,
            max_density_iterations,
            min_divergence_iterations,
            max_divergence_iterations,
            divergence_solve,
            warm_start,
            relaxation,
        } => Box::new(
            Dfsph::new(DfsphParams {
                relaxation: relaxation.unwrap_or(1.4 / sums.pressure_eigenvalue),
                pressure_scale: sums.gradient_normalization,
                enclosed,
                density_tolerance,
                divergence_tolerance,
                min_density_iterations: min_density_iterations.unwrap_or(if enclosed {
                    0
                } else {
                    1
                }),
                max_density_iterations,
                min_divergence_iterations,
                max_divergence_iterations,
                divergence_solve,
                warm_start,
                ..DfsphParams::default()
            })
            .map_err(|e| c.err("pressure", e.to_string()))?,
        ),
        PressureConfig::Wcsph {
            speed_of_sound,
            exponent,
        } => Box::new(
            Wcsph::new(WcsphParams {
                speed_of_sound,
                exponent,
                gradient_normalization: sums.gradient_normalization,
                clamp: !enclosed,
                ..WcsphParams::default()
            })
            .map_err(|e| c.err("pressure", e.to_string()))?,
        ),
    };
    // Viscosity solvers in the order they act: the material's Laplacian viscosity (only when a
    // material is viscous), then the artificial viscosity (only when the scene asks for it).
    let wall = match scene.viscosity.wall {
        WallCondition::NoSlip => WallFriction::NoSlip,
        WallCondition::Slip => WallFriction::Slip,
    };
    let mut viscosity: Vec<Box<dyn ViscositySolver>> = Vec::new();
    if initial_viscosity.iter().any(|&nu| nu > 0.0) {
        struct Normalised {
            wall: WallFriction,
            spacing: Vector,
            basis: &'static [Vector],
        }
        impl KernelVisitor for Normalised {
            type Output = ExplicitViscosity;
            fn visit<K: Kernel>(self, kernel: K) -> ExplicitViscosity {
                ExplicitViscosity::for_lattice(self.wall, &kernel, self.spacing, self.basis)
            }
        }
        let (spacing, basis, _) = lattice;
        let mut s = scene
            .kernel
            .visit(
                h,
                Normalised {
                    wall,
                    spacing,
                    basis,
                },
            )
            .map_err(|e| c.kernel(e))?;
        s.mean = match scene.viscosity.mean {
            ViscosityMean::Arithmetic => PairMean::Arithmetic,
            ViscosityMean::Harmonic => PairMean::Harmonic,
        };
        s.cfl = scene.viscosity.cfl;
        s.viscosity_ceiling = viscosity_ceiling;
        viscosity.push(Box::new(s));
    }
    if let Some(av) = scene.viscosity.artificial {
        let mut s = ArtificialViscosity::new(av.alpha, scene.artificial_speed_of_sound())
            .map_err(|e| c.err("viscosity.artificial", e.to_string()))?;
        s.wall = wall;
        s.cfl = scene.viscosity.cfl;
        viscosity.push(Box::new(s));
    }
    let time_stepping = match scene.time_step {
        TimeStepConfig::Adaptive { cfl, min, max } => TimeStepping::Adaptive { cfl, min, max },
        TimeStepConfig::Fixed { dt } => TimeStepping::Fixed { dt },
    };
    time_stepping
        .validate()
        .map_err(|e| c.err("time_step", e.to_string()))?;
    let initial_dt = first_time_step(scene);
    Ok(Built {
        fluid,
        boundary,
        walls,
        periodicity,
        domain,
        max_speed,
        pressure,
        viscosity,
        rheology,
        time_stepping,
        initial_dt,
    })
}

/// The first step: the fixed step, or the CFL step of the free-fall speed over the fluid's
/// height (the velocity field is still at rest, so the CFL condition alone would allow the
/// largest step).
pub(crate) fn first_time_step(scene: &Scene) -> Real {
    match scene.time_step {
        TimeStepConfig::Fixed { dt } => dt,
        TimeStepConfig::Adaptive { cfl, min, max } => {
            let speed = scene.default_speed_of_sound() / 10.0;
            (cfl * scene.particle_radius / speed).clamp(min, max)
        }
    }
}

/// Whether the fluid fills a domain it cannot leave: every axis periodic or closed at both ends
/// by the faces of one container, no obstacle inside, and fluid boxes that add up to the
/// domain's volume (within 0.1%). The pressure solvers then allow tension (see
/// `DfsphParams::enclosed`).
fn is_enclosed(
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
