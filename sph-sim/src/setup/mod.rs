//! From a [`Scene`] to particles and solvers, by role: `validate` (the checks that need no
//! particles, and the scene's settings converted into the lower crates' parameter types, each
//! value checked once where it is converted), `materials` (viscosity models), `boundary`
//! (periodic domain, mirror walls, obstacles), `fluid` (sampling and the checks that need the
//! particles), `solvers` (pressure, viscosity, time stepping). Errors are [`SceneError`]s naming
//! the JSON path, with the lower crate's error as their source.

mod boundary;
mod fluid;
mod materials;
mod solvers;
mod validate;

use std::sync::Arc;

use sph_boundary::{BoundaryParticles, MirrorWalls};
use sph_kernels::math::{Aabb, Real, Vector};
use sph_neighbors::Periodicity;
use sph_rheology::ViscosityModel;
use sph_solvers::{
    FluidParticles, NonPressureForce, PressureSolver, TimeStepping, TransportVelocity,
};

pub(crate) use fluid::{box_cells, packing_cell};
pub(crate) use solvers::first_time_step;
pub(crate) use validate::validate;

use crate::SimError;
use crate::scene::{Scene, Vec3};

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

/// Everything built from a scene.
pub(crate) struct Built {
    pub fluid: FluidParticles,
    pub boundary: BoundaryParticles,
    pub walls: MirrorWalls,
    pub periodicity: Periodicity,
    pub domain: Option<Aabb>,
    pub max_speed: Real,
    pub pressure: Box<dyn PressureSolver>,
    pub viscosity: Vec<Box<dyn NonPressureForce>>,
    /// Per material, its model where the viscosity depends on the shear rate; `None` when
    /// every material is Newtonian (the scene then has no strain-rate and rheology stages).
    pub rheology: Option<Vec<Option<Arc<dyn ViscosityModel>>>>,
    /// The transport-velocity shift, where the scene asks for it.
    pub transport: Option<TransportVelocity>,
    pub time_stepping: TimeStepping,
    pub initial_dt: Real,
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
    let checked = validate(scene, origin)?;
    let c = validate::Check::new(scene, origin);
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
    materials::check_custom(scene, &c, custom)?;
    let (periodicity, walls) = (checked.periodicity, checked.walls);
    let h = scene.support_radius();

    // Obstacles and their volumes, and the domain the fluid must stay in.
    let boundary = boundary::obstacles(scene, &c, &periodicity)?;
    let domain = boundary::domain(scene, &walls, &boundary, h);

    // Viscosity models, and the fluid.
    let viscosities = materials::Viscosities::new(scene, checked.rheology, custom);
    let sampled = fluid::sample_fluids(scene, &c, domain, &periodicity, &viscosities.initial)?;
    let fluid = sampled.fluid;
    fluid::check_overlaps(scene, &c, &fluid, &boundary, &walls, &periodicity)?;

    // Instability bound on speed.
    let extent = domain
        .map(|d| d.size().length())
        .or_else(|| Aabb::from_points(&fluid.position).map(|b| b.size().length() + h))
        .unwrap_or(h);
    let g = v(scene.gravity).length();
    let max_speed = scene.max_speed.unwrap_or_else(|| {
        10.0 * (2.0 * g * extent)
            .sqrt()
            .max(sampled.max_initial_speed)
            .max(h / 1.0)
    });

    // Solvers.
    let enclosed = boundary::is_enclosed(scene, &walls, &boundary, &periodicity);
    let sums = scene
        .kernel
        .visit(
            h,
            solvers::Sums {
                dx: scene.spacing(),
            },
        )
        .map_err(|e| c.kernel(e))?;
    let transport = solvers::transport_velocity(
        &c,
        scene,
        enclosed,
        !(walls.is_empty() && boundary.is_empty()),
        &periodicity,
    )?;
    let pressure = solvers::pressure_solver(
        &c,
        checked.pressure,
        &sums,
        enclosed,
        transport.is_some(),
        g * h,
    )?;
    let viscosity = solvers::viscosity_solvers(
        scene,
        &c,
        &sampled.lattice,
        &viscosities.initial,
        viscosities.ceiling,
        checked.artificial,
    )?;
    Ok(Built {
        fluid,
        boundary,
        walls,
        periodicity,
        domain,
        max_speed,
        pressure,
        viscosity,
        rheology: viscosities.rheology,
        transport,
        time_stepping: checked.time_stepping,
        initial_dt: first_time_step(scene),
    })
}
