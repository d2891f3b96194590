//! A scene's size before it is built: particle counts from closed forms of its shapes, the
//! memory a run of it needs, and its time steps, so that a program can refuse a scene that does
//! not fit before anything is allocated.

use sph_boundary::TriangleMesh;
use sph_kernels::math::{Aabb, Real};

use crate::SceneError;
use crate::scene::{Boundary, FluidShape, Scene, TimeStepConfig};
use crate::setup::{self, MAX_EXTENT_SPACINGS};

/// Bytes per fluid particle besides its neighbour pairs: the particle fields, the pressure
/// solver's per-particle state, the grid and the reordering buffers.
pub const FLUID_PARTICLE_BYTES: Real = 256.0;

/// Bytes per neighbour pair of a fluid particle (neighbour index, cached kernel value and
/// gradient), with a margin for the ghost lists near container faces.
pub const PAIR_BYTES: Real = 40.0;

/// Bytes per boundary particle of an obstacle (position, normal, velocity, volume, its grid).
pub const BOUNDARY_PARTICLE_BYTES: Real = 128.0;

/// Memory a run needs besides its particles: the program, thread stacks, buffers.
pub const BASE_BYTES: Real = 16.0 * 1024.0 * 1024.0;

/// What a scene amounts to, estimated from its description alone.
///
/// Fluid boxes are counted exactly (the sampler's whole layers), balls and obstacles from
/// their volumes and surfaces. The memory estimate is
/// `BASE_BYTES + fluid (FLUID_PARTICLE_BYTES + n PAIR_BYTES) + boundary BOUNDARY_PARTICLE_BYTES`
/// with `n = 4/3 pi support_ratio^3` neighbours per particle; it is about 10% above the peak
/// memory measured for the dam break at 15k and 123k particles (1.45 kB per particle).
#[derive(Debug, Clone, PartialEq)]
pub struct SceneSize {
    /// Particles of each fluid block, in the order of `Scene::fluids`.
    pub fluid_blocks: Vec<u64>,
    /// Boundary particles of each boundary, in the order of `Scene::boundaries` (0 for
    /// containers, whose faces are mirror walls without particles).
    pub boundaries: Vec<u64>,
    /// Estimated peak memory of a run (bytes).
    pub memory_bytes: u64,
    /// The first time step (s).
    pub first_dt: Real,
    /// The longest time step the scene allows: the fixed step, or `time_step.max` (s).
    pub largest_dt: Real,
}

impl SceneSize {
    /// Sizes a validated scene without sampling it. Mesh obstacles are read for their area.
    /// `origin` names the scene in errors, as in [`crate::Simulation::with_origin`].
    pub fn estimate(scene: &Scene, origin: &str) -> Result<SceneSize, SceneError> {
        setup::validate(scene, origin)?;
        let fluid_blocks: Vec<u64> = (0..scene.fluids.len())
            .map(|i| fluid_block_particles(scene, i) as u64)
            .collect();
        let boundaries = scene
            .boundaries
            .iter()
            .enumerate()
            .map(|(i, b)| boundary_particles(scene, origin, i, b).map(|n| n as u64))
            .collect::<Result<Vec<u64>, SceneError>>()?;
        let fluid: u64 = fluid_blocks.iter().sum();
        let boundary: u64 = boundaries.iter().sum();
        let neighbours = 4.0 / 3.0 * std::f64::consts::PI as Real * scene.support_ratio.powi(3);
        let memory = BASE_BYTES
            + fluid as Real * (FLUID_PARTICLE_BYTES + neighbours * PAIR_BYTES)
            + boundary as Real * BOUNDARY_PARTICLE_BYTES;
        Ok(SceneSize {
            fluid_blocks,
            boundaries,
            memory_bytes: memory as u64,
            first_dt: setup::first_time_step(scene),
            largest_dt: largest_time_step(scene),
        })
    }

    /// Fluid particles of all blocks.
    pub fn fluid_particles(&self) -> u64 {
        self.fluid_blocks.iter().sum()
    }

    /// Boundary particles of all obstacles.
    pub fn boundary_particles(&self) -> u64 {
        self.boundaries.iter().sum()
    }
}

/// The longest step the scene allows: its fixed step, or the adaptive step's `max`.
pub fn largest_time_step(scene: &Scene) -> Real {
    match scene.time_step {
        TimeStepConfig::Fixed { dt } => dt,
        TimeStepConfig::Adaptive { max, .. } => max,
    }
}

/// Refuses a frame rate with frames closer together than the longest step the scene allows:
/// the run clips its steps to the frame times, so each step would write a frame (`fps` 1e9
/// makes every step a frame of a few nanoseconds). At most `1 / largest_time_step` frames per
/// second are accepted.
pub fn check_frame_rate(scene: &Scene, origin: &str) -> Result<(), SceneError> {
    let (dt, field) = match scene.time_step {
        TimeStepConfig::Fixed { dt } => (dt, "time_step.dt"),
        TimeStepConfig::Adaptive { max, .. } => (max, "time_step.max"),
    };
    // A relative slack, so that a frame every longest step (200 fps at 5 ms) is accepted.
    if scene.fps * dt <= 1.0 + 1e-9 {
        return Ok(());
    }
    Err(SceneError::new(
        origin,
        "fps",
        format!(
            "{} frames per second puts frames {:.3e} s apart, closer than the longest time step \
             ({field} = {dt} s), so every step would write a frame; at most {} frames per \
             second are possible (or lower {field})",
            scene.fps,
            1.0 / scene.fps,
            1.0 / dt
        ),
    ))
}

/// Particles of fluid block `i` of a validated scene: exact for boxes (whole layers per
/// axis), the ball's volume over the particle volume `(2r)^3` for balls.
pub(crate) fn fluid_block_particles(scene: &Scene, i: usize) -> Real {
    let block = &scene.fluids[i];
    let dx = scene.spacing();
    match &block.shape {
        FluidShape::Box { min, max } => {
            let (edge, basis) = setup::packing_cell(block.packing, dx);
            (0..3)
                .map(|k| setup::box_cells(max[k] - min[k], edge))
                .product::<Real>()
                * basis.len() as Real
        }
        FluidShape::Sphere { radius, .. } => {
            (4.0 / 3.0 * std::f64::consts::PI as Real * radius.powi(3) / dx.powi(3)).round()
        }
    }
}

/// Boundary particles of boundary `i`: layer `k` of an obstacle lies `(k + 1/2) 2r` inside
/// its surface, with one particle per `(2r)^2` of the layer's surface.
fn boundary_particles(
    scene: &Scene,
    origin: &str,
    i: usize,
    boundary: &Boundary,
) -> Result<Real, SceneError> {
    let dx = scene.spacing();
    let pi = std::f64::consts::PI as Real;
    let depth = |k: usize| (k as Real + 0.5) * dx;
    let count = match boundary {
        Boundary::Container { .. } => 0.0,
        Boundary::Plane { size, layers, .. } => {
            *layers as Real * (size[0] / dx).ceil().max(1.0) * (size[1] / dx).ceil().max(1.0)
        }
        Boundary::Sphere { radius, layers, .. } => (0..*layers)
            .map(|k| radius - depth(k))
            .take_while(|&r| r > 0.0)
            .map(|r| (4.0 * pi * r * r / (dx * dx)).round())
            .sum(),
        Boundary::Cylinder {
            radius,
            height,
            layers,
            ..
        } => (0..*layers)
            .map(|k| (radius - depth(k), height - 2.0 * depth(k)))
            .take_while(|&(r, l)| r >= 0.5 * dx && l >= 0.5 * dx)
            .map(|(r, l)| (2.0 * pi * r * l + 2.0 * pi * r * r) / (dx * dx))
            .sum(),
        Boundary::Mesh {
            path,
            scale,
            layers,
            ..
        } => {
            let mesh = TriangleMesh::read_obj(path).map_err(|e| {
                SceneError::new(origin, format!("boundaries[{i}]"), "cannot read the mesh")
                    .caused_by(e)
            })?;
            let extent =
                Aabb::from_points(&mesh.vertices).map_or(0.0, |b| b.size().max_element() * scale);
            if extent.is_nan() || extent > MAX_EXTENT_SPACINGS * dx {
                return Err(SceneError::new(
                    origin,
                    format!("boundaries[{i}].scale"),
                    format!(
                        "the scaled mesh spans {extent} m, {:.3e} particle spacings, more \
                         than the {MAX_EXTENT_SPACINGS:.0e} spacings a scene may span",
                        extent / dx
                    ),
                ));
            }
            *layers as Real * mesh.area() * scale * scale / (dx * dx)
        }
    };
    Ok(count.round())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Boundary, FluidBlock, Packing};
    use crate::{Material, Simulation};

    fn scene_with(fluid: FluidShape, packing: Packing, boundary: Option<Boundary>) -> Scene {
        let mut builder = Scene::builder("sizing")
            .particle_radius(0.01)
            .material(Material::water())
            .fluid(FluidBlock {
                material: "water".into(),
                shape: fluid,
                velocity: [0.0; 3],
                packing,
            })
            .container([-1.0, -1.0, -1.0], [1.0, 1.0, 1.0])
            .end_time(0.01);
        if let Some(b) = boundary {
            builder = builder.boundary(b);
        }
        builder.build_unchecked()
    }

    /// A cube of water of edge `side` in a corner of the container.
    fn cube(side: Real) -> Scene {
        let block = FluidShape::Box {
            min: [0.0; 3],
            max: [side; 3],
        };
        scene_with(block, Packing::Cubic, None)
    }

    fn counts(scene: &Scene) -> (u64, u64, u64, u64) {
        let size = SceneSize::estimate(scene, "test").expect("valid scene");
        let sim = Simulation::new(scene).expect("the scene builds");
        (
            size.fluid_particles(),
            sim.fluid().len() as u64,
            size.boundary_particles(),
            sim.world().boundary.len() as u64,
        )
    }

    #[test]
    fn boxes_are_counted_exactly_in_both_packings() {
        for packing in [Packing::Cubic, Packing::Hexagonal] {
            for max in [[0.2, 0.3, 0.1], [0.213, 0.05, 0.377]] {
                let scene = scene_with(
                    FluidShape::Box {
                        min: [0.0, 0.0, 0.0],
                        max,
                    },
                    packing,
                    None,
                );
                let (estimate, sampled, _, _) = counts(&scene);
                assert_eq!(estimate, sampled, "{packing:?} {max:?}");
            }
        }
    }

    #[test]
    fn balls_and_obstacles_are_counted_within_two_percent() {
        let obstacles = [
            Boundary::Sphere {
                center: [0.5, 0.5, 0.5],
                radius: 0.2,
                layers: 2,
            },
            Boundary::Cylinder {
                base: [0.5, -0.9, 0.5],
                axis: [0.0, 1.0, 0.0],
                radius: 0.15,
                height: 0.5,
                layers: 2,
            },
            Boundary::Plane {
                center: [0.0, -0.9, 0.0],
                normal: [0.0, 1.0, 0.0],
                tangent: [1.0, 0.0, 0.0],
                size: [0.4, 0.33],
                layers: 3,
            },
        ];
        for obstacle in obstacles {
            let scene = scene_with(
                FluidShape::Sphere {
                    center: [-0.5, -0.5, -0.5],
                    radius: 0.2,
                },
                Packing::Cubic,
                Some(obstacle.clone()),
            );
            let (fluid, sampled_fluid, boundary, sampled_boundary) = counts(&scene);
            eprintln!(
                "estimated / sampled: fluid {fluid} / {sampled_fluid}, boundary {boundary} / \
                 {sampled_boundary}"
            );
            let close = |a: u64, b: u64| (a as f64 - b as f64).abs() <= 0.02 * b as f64;
            assert!(close(fluid, sampled_fluid), "{fluid} vs {sampled_fluid}");
            assert!(
                close(boundary, sampled_boundary),
                "{obstacle:?}: {boundary} vs {sampled_boundary}"
            );
        }
    }

    #[test]
    fn memory_grows_with_particles_and_support() {
        let mut scene = cube(0.4);
        let coarse = SceneSize::estimate(&scene, "test").unwrap();
        scene.particle_radius = 0.005;
        let fine = SceneSize::estimate(&scene, "test").unwrap();
        assert_eq!(fine.fluid_particles(), 8 * coarse.fluid_particles());
        let per_particle = (fine.memory_bytes - coarse.memory_bytes) as f64
            / (fine.fluid_particles() - coarse.fluid_particles()) as f64;
        // Not below the peak measured for the dam break at h = 2 (2r), 1.45 kB per particle
        // (15k against 123k particles), and not far above it.
        assert!(
            (1450.0..1.3 * 1450.0).contains(&per_particle),
            "{per_particle}"
        );
        scene.support_ratio = 3.0;
        let wide = SceneSize::estimate(&scene, "test").unwrap();
        assert!(wide.memory_bytes > 2 * fine.memory_bytes);
    }

    #[test]
    fn time_steps_and_frame_rates() {
        let mut scene = cube(0.2);
        let size = SceneSize::estimate(&scene, "test").unwrap();
        assert_eq!(size.largest_dt, 0.005);
        assert!(size.first_dt > 0.0 && size.first_dt <= 0.005);
        scene.fps = 200.0;
        check_frame_rate(&scene, "test").expect("a frame per longest step is fine");
        scene.fps = 1e9;
        let e = check_frame_rate(&scene, "test").unwrap_err();
        assert_eq!(e.path, "fps");
        assert!(e.reason.contains("time_step.max") && e.reason.contains("at most 200"));
        scene.time_step = TimeStepConfig::Fixed { dt: 1e-4 };
        scene.fps = 20000.0;
        let e = check_frame_rate(&scene, "test").unwrap_err();
        assert!(e.reason.contains("time_step.dt") && e.reason.contains("at most 10000"));
        assert_eq!(largest_time_step(&scene), 1e-4);
    }

    #[test]
    fn astronomical_geometry_is_refused_by_its_field() {
        let mut scene = cube(0.2);
        for (x, path, reason) in [
            (1e300, "boundaries[0].max", "from the origin"),
            (1e5, "boundaries[0].max[0]", "spacings a scene may span"),
        ] {
            scene.boundaries[0] = Boundary::Container {
                min: [0.0; 3],
                max: [x, 1.0, 1.0],
                open: Vec::new(),
                moving: Vec::new(),
            };
            let e = SceneSize::estimate(&scene, "test").unwrap_err();
            assert_eq!(e.path, path);
            assert!(e.reason.contains(reason), "{}", e.reason);
            let e = Simulation::new(&scene).err().expect("refused");
            assert!(e.to_string().contains(path), "{e}");
        }
    }
}
