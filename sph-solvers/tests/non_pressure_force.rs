//! A force of user code joins the built-in viscosity through the `NonPressureForce` trait: it
//! adds to the accelerations after gravity and the forces before it, and its time-step bound
//! limits the step.

use sph_boundary::BoundaryParticles;
use sph_kernels::math::{Real, Vector, vector};
use sph_kernels::{Kernel, WendlandC2};
use sph_neighbors::{Periodicity, self_neighbors};
use sph_solvers::{
    ExplicitViscosity, FluidParticles, ForceReport, Neighborhood, NonPressureForce, SolverError,
    StepContext, TimeStepping, WallFriction, apply_non_pressure_forces, force_time_step_bounds,
};

const SPACING: Real = 0.02;
const GRAVITY: Vector = Vector::new(0.0, -9.81, 0.0);

/// A linear drag `a = -rate v` toward rest, stable for `dt <= cfl / rate`.
struct Drag {
    rate: Real,
    cfl: Real,
}

impl NonPressureForce for Drag {
    fn name(&self) -> &'static str {
        "drag"
    }

    fn reads(&self) -> Vec<&str> {
        vec!["velocity"]
    }

    fn add_acceleration(
        &mut self,
        fluid: &mut FluidParticles,
        _ctx: &StepContext,
    ) -> Result<ForceReport, SolverError> {
        for (a, v) in fluid.acceleration.iter_mut().zip(&fluid.velocity) {
            *a += -self.rate * *v;
        }
        Ok(ForceReport::default())
    }

    fn max_time_step(&self, _fluid: &FluidParticles, _particle_radius: Real) -> Option<Real> {
        Some(self.cfl / self.rate)
    }
}

/// A force whose call fails.
struct Broken;

impl NonPressureForce for Broken {
    fn name(&self) -> &'static str {
        "broken"
    }

    fn reads(&self) -> Vec<&str> {
        Vec::new()
    }

    fn add_acceleration(
        &mut self,
        _fluid: &mut FluidParticles,
        _ctx: &StepContext,
    ) -> Result<ForceReport, SolverError> {
        Err(SolverError::custom(
            "broken",
            "no coefficient for this fluid",
        ))
    }
}

/// A periodic 4 x 4 x 4 block of a viscous fluid in shear, `v_x` varying with `y`, with its
/// neighbourhood.
fn sheared_block() -> (FluidParticles, Neighborhood) {
    let (rho0, nu) = (1000.0, 1e-3);
    let mut fluid = FluidParticles::default();
    for k in 0..64u32 {
        let x = vector((k % 4) as Real, (k / 4 % 4) as Real, (k / 16) as Real) * SPACING;
        let v = vector((x.y / SPACING).sin() * 0.1, 0.0, 0.0);
        fluid.push(k, 0, x, v, rho0 * SPACING.powi(3), rho0, nu);
    }
    let half = 0.5 * SPACING;
    let periodicity = Periodicity::new(
        Vector::splat(-half),
        Vector::splat(4.0 * SPACING - half),
        [true; 3],
    )
    .expect("valid box");
    let kernel = WendlandC2::new(2.0 * SPACING).expect("valid support");
    let mut neighborhood = Neighborhood {
        support_radius: kernel.support_radius(),
        periodicity,
        fluid: self_neighbors(&fluid.position, kernel.support_radius(), &periodicity)
            .expect("search"),
        ..Neighborhood::default()
    };
    neighborhood.evaluate_kernel(&kernel, &fluid.position, &[]);
    (fluid, neighborhood)
}

fn context<'a>(neighborhood: &'a Neighborhood, boundary: &'a BoundaryParticles) -> StepContext<'a> {
    StepContext {
        neighborhood,
        boundary,
        dt: 1e-3,
        flow_dt: 1e-3,
        body_force: GRAVITY,
        velocity_gradients: None,
    }
}

fn viscosity() -> Box<dyn NonPressureForce> {
    let kernel = WendlandC2::new(2.0 * SPACING).expect("valid support");
    Box::new(ExplicitViscosity::for_kernel(
        WallFriction::NoSlip,
        &kernel,
        SPACING,
    ))
}

#[test]
fn a_custom_force_adds_to_gravity_and_viscosity() {
    let (mut fluid, neighborhood) = sheared_block();
    let boundary = BoundaryParticles::default();
    let ctx = context(&neighborhood, &boundary);
    // Stale accelerations of an earlier step: the forces overwrite them with gravity first.
    fluid
        .acceleration
        .iter_mut()
        .for_each(|a| *a = Vector::splat(7.0));

    let mut only_viscosity = vec![viscosity()];
    apply_non_pressure_forces(&mut only_viscosity, &mut fluid, &ctx).expect("viscosity");
    let viscous = fluid.acceleration.clone();
    assert!(
        viscous.iter().any(|&a| (a - GRAVITY).length() > 1e-6),
        "the shear flow feels its viscosity"
    );

    let rate = 3.0;
    let mut forces = vec![viscosity(), Box::new(Drag { rate, cfl: 0.5 }) as Box<_>];
    apply_non_pressure_forces(&mut forces, &mut fluid, &ctx).expect("viscosity and drag");
    let mut changed = 0;
    for (i, (&a, &before)) in fluid.acceleration.iter().zip(&viscous).enumerate() {
        let drag = -rate * fluid.velocity[i];
        // Added after the viscosity, in the list's order: bit for bit its sum.
        assert_eq!(a, before + drag, "particle {i}");
        if a != before {
            changed += 1;
        }
    }
    assert!(
        changed > 0,
        "the drag changes the accelerations of moving particles"
    );
    assert_eq!(forces[1].reads(), ["velocity"]);
}

#[test]
fn the_time_step_honours_the_bound_of_a_custom_force() {
    let (mut fluid, neighborhood) = sheared_block();
    let boundary = BoundaryParticles::default();
    let ctx = context(&neighborhood, &boundary);
    let stepping = TimeStepping::Adaptive {
        cfl: 0.6,
        min: 1e-9,
        max: 1.0,
    };
    let radius = 0.5 * SPACING;
    let v_max = fluid.max_speed();

    let mut only_viscosity = vec![viscosity()];
    apply_non_pressure_forces(&mut only_viscosity, &mut fluid, &ctx).expect("viscosity");
    let viscous_bound = only_viscosity[0]
        .max_time_step(&fluid, radius)
        .expect("a viscous fluid bounds the step");
    let free = stepping
        .select(
            v_max,
            radius,
            force_time_step_bounds(&only_viscosity, &fluid, radius),
        )
        .expect("a step");

    // A drag stiff enough to bind: its bound is a tenth of the step the others allow.
    let cfl = 0.5;
    let rate = 10.0 * cfl / free;
    let mut forces = vec![viscosity(), Box::new(Drag { rate, cfl }) as Box<_>];
    apply_non_pressure_forces(&mut forces, &mut fluid, &ctx).expect("viscosity and drag");
    let bounds: Vec<Option<Real>> = force_time_step_bounds(&forces, &fluid, radius).collect();
    assert_eq!(bounds, [Some(viscous_bound), Some(cfl / rate)]);
    let dt = stepping
        .select(v_max, radius, bounds.iter().copied())
        .expect("a step");
    assert_eq!(dt, cfl / rate);
    assert!(dt < free);

    // A weak drag leaves the step to the flow and the viscosity.
    let mut weak = vec![viscosity(), Box::new(Drag { rate: 1e-3, cfl }) as Box<_>];
    apply_non_pressure_forces(&mut weak, &mut fluid, &ctx).expect("viscosity and weak drag");
    let dt = stepping
        .select(v_max, radius, force_time_step_bounds(&weak, &fluid, radius))
        .expect("a step");
    assert_eq!(dt, free);
}

#[test]
fn a_failing_force_stops_the_forces_with_its_error() {
    let (mut fluid, neighborhood) = sheared_block();
    let boundary = BoundaryParticles::default();
    let ctx = context(&neighborhood, &boundary);
    let mut forces = vec![
        Box::new(Broken) as Box<dyn NonPressureForce>,
        Box::new(Drag {
            rate: 1.0,
            cfl: 0.5,
        }),
    ];
    let err = apply_non_pressure_forces(&mut forces, &mut fluid, &ctx).expect_err("fails");
    assert!(
        matches!(
            err,
            SolverError::Custom {
                solver: "broken",
                ..
            }
        ),
        "{err:?}"
    );
    let cause = std::error::Error::source(&err)
        .expect("a cause")
        .to_string();
    assert_eq!(cause, "no coefficient for this fluid");
    // The forces after it did not run: the accelerations hold gravity alone.
    assert!(fluid.acceleration.iter().all(|&a| a == GRAVITY));
}

/// The accelerations `force` adds to the sheared block, after `field` of every particle was
/// scaled by 1.5 (`None`: unchanged).
fn accelerations_with_scaled(
    force: &mut Box<dyn NonPressureForce>,
    field: Option<&str>,
) -> Vec<Vector> {
    let (mut fluid, neighborhood) = sheared_block();
    let boundary = BoundaryParticles::default();
    let ctx = context(&neighborhood, &boundary);
    let scale = |values: &mut Vec<Real>| values.iter_mut().for_each(|x| *x *= 1.5);
    match field {
        None => {}
        Some("velocity") => fluid.velocity.iter_mut().for_each(|v| *v *= 1.5),
        Some("mass") => scale(&mut fluid.mass),
        Some("density") => scale(&mut fluid.density),
        Some("pressure") => scale(&mut fluid.pressure),
        Some("rest_density") => scale(&mut fluid.rest_density),
        Some("viscosity") => scale(&mut fluid.viscosity),
        Some(other) => panic!("no field {other} in this test"),
    }
    apply_non_pressure_forces(std::slice::from_mut(force), &mut fluid, &ctx).expect("force");
    fluid.acceleration
}

#[test]
fn the_viscosity_methods_read_only_the_fields_they_declare() {
    let artificial = sph_solvers::ArtificialViscosity::new(0.5, 20.0).expect("valid");
    for mut force in [
        viscosity(),
        Box::new(artificial) as Box<dyn NonPressureForce>,
    ] {
        let reads: Vec<String> = force.reads().iter().map(|s| s.to_string()).collect();
        assert!(
            reads.iter().any(|f| f == "velocity"),
            "{}: {reads:?}",
            force.name()
        );
        let base = accelerations_with_scaled(&mut force, None);
        for field in [
            "velocity",
            "mass",
            "density",
            "pressure",
            "rest_density",
            "viscosity",
        ] {
            let scaled = accelerations_with_scaled(&mut force, Some(field));
            let declared = reads.iter().any(|f| f == field);
            assert_eq!(
                scaled != base,
                declared,
                "{}: scaling `{field}` (declared: {declared})",
                force.name()
            );
        }
    }
}

/// The stress viscosity reads the velocity gradients a step has already computed
/// (`StepContext::velocity_gradients`) instead of summing them again, with the same result to
/// the bit; gradients of other velocities, or of another wall condition, are not taken for
/// this step's.
#[test]
fn the_stress_viscosity_takes_the_step_s_velocity_gradients() {
    use sph_solvers::StressViscosity;
    use sph_solvers::strain_rate::VelocityGradients;
    let (mut fluid, neighborhood) = sheared_block();
    let boundary = BoundaryParticles::default();
    let accelerations = |fluid: &mut FluidParticles, gradients: Option<&VelocityGradients>| {
        let ctx = StepContext {
            velocity_gradients: gradients,
            ..context(&neighborhood, &boundary)
        };
        let mut force: Box<dyn NonPressureForce> =
            Box::new(StressViscosity::new(WallFriction::NoSlip));
        apply_non_pressure_forces(std::slice::from_mut(&mut force), fluid, &ctx).expect("force");
        fluid.acceleration.clone()
    };
    let summed = accelerations(&mut fluid, None);
    let mut gradients = VelocityGradients::default();
    let ctx = context(&neighborhood, &boundary);
    gradients.compute(&fluid, &ctx, WallFriction::NoSlip);
    assert_eq!(accelerations(&mut fluid, Some(&gradients)), summed);
    // Gradients of velocities half as large, for each condition.
    let halved = |gradients: &mut VelocityGradients, fluid: &mut FluidParticles, wall| {
        let velocity = fluid.velocity.clone();
        fluid.velocity.iter_mut().for_each(|v| *v *= 0.5);
        gradients.compute(fluid, &ctx, wall);
        fluid.velocity = velocity;
    };
    // With this force's condition they are read, and the viscous force changes.
    halved(&mut gradients, &mut fluid, WallFriction::NoSlip);
    assert_ne!(accelerations(&mut fluid, Some(&gradients)), summed);
    // Computed with the slip condition, they are not this force's.
    halved(&mut gradients, &mut fluid, WallFriction::Slip);
    assert_eq!(accelerations(&mut fluid, Some(&gradients)), summed);
    // Cleared: not read.
    halved(&mut gradients, &mut fluid, WallFriction::NoSlip);
    gradients.clear();
    assert!(gradients.is_empty());
    assert_eq!(accelerations(&mut fluid, Some(&gradients)), summed);
}
