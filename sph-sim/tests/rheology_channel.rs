//! VALIDATION.md section 3, generalised-Newtonian channels: a plane channel of width
//! `L = 2b = 1 mm` between no-slip container faces, periodic in x and z, body force
//! `F = 2e-4 m/s^2`, started from rest, against the steady solution of the same model
//! (`sph_rheology::channel::SteadyChannel`: `nu(g) g = F |y|` solved for the shear rate and
//! integrated), with DFSPH and with WCSPH, each at 20 and 30 particles across, with the
//! scene's automatic viscous operator (the stress divergence, for a shear-dependent viscosity);
//! the Cross channel also with the Laplacian, which a scene may name instead.
//!
//! - Power law, `n = 0.5` and `n = 1.5` (viscosity `1e-6 m^2/s` at the wall): relative L2 of
//!   the profile `<= 3%`; the closed form of the unbounded law is printed beside it (the
//!   bounds, which keep the viscosity finite on the centre line, change the centre-line speed by
//!   the printed amount).
//! - Cross and Carreau across their transition (`K g_wall` about 20, about 0 on the centre
//!   line): profile and flow rate within 2%, the shear rate of the rows next to the walls within
//!   10% of the reference shear rate at their height.
//! - Bingham plastic (Herschel-Bulkley with `n = 1`, Papanastasiou regularisation): the plug
//!   half-width from the simulated centre-line speed, `y0 = b - sqrt(2 nu_p u_max / F)`,
//!   within 10% of the closed form `y0 = tau_y / F`, and the profile within 3% of the
//!   regularised model's.
//!
//! Each run goes on until the profile has stopped changing (the error at the end and at
//! three quarters of the run differ by less than a fifth of the tolerance), so that a
//! transient cannot pass for the steady state.

#![allow(clippy::needless_range_loop)] // parallel arrays of one particle set

use sph_rheology::channel::{SteadyChannel, bingham_plug_half_width, power_law_velocity};
use sph_rheology::{
    CarreauConfig, CrossConfig, HerschelBulkleyConfig, PowerLawConfig, RheologyConfig, Units,
};
use sph_sim::scene::{Boundary, PressureConfig, Scene, ViscosityOperator};
use sph_sim::{Material, Real, Simulation};

const L: Real = 1.0e-3;
const B: Real = 0.5 * L;
const F: Real = 2.0e-4;
const RHO: Real = 1000.0;
/// Viscosity at the wall of the power-law cases (m^2/s), and its wall shear rate.
const NU_WALL: Real = 1.0e-6;
const G_WALL: Real = F * B / NU_WALL;

fn power_law(n: Real, viscosity_min: Real, viscosity_max: Real) -> RheologyConfig {
    RheologyConfig::PowerLaw(PowerLawConfig {
        units: Units::Kinematic,
        consistency: NU_WALL * G_WALL.powf(1.0 - n),
        n,
        viscosity_min,
        viscosity_max,
    })
}

/// Time constant of the Carreau case (s): `K gamma_dot_wall` about 40.
const CARREAU_K: Real = 1000.0;
/// Time constant of the Cross case (s): `K gamma_dot_wall` about 21.
const CROSS_K: Real = 300.0;

fn carreau() -> RheologyConfig {
    RheologyConfig::Carreau(CarreauConfig {
        units: Units::Kinematic,
        viscosity_zero: 1.0e-5,
        viscosity_infinity: 1.0e-6,
        k: CARREAU_K,
        n: 0.5,
        a: 2.0,
        viscosity_max: None,
    })
}

fn cross() -> RheologyConfig {
    RheologyConfig::Cross(CrossConfig {
        units: Units::Kinematic,
        viscosity_zero: 1.0e-5,
        viscosity_infinity: 1.0e-6,
        k: CROSS_K,
        n: 1.0,
    })
}

/// Yield stress of the Bingham case (kinematic, m^2/s^2): the plug spans 30% of the half-width.
const TAU_Y: Real = 0.3 * F * B;
/// Plastic viscosity of the Bingham case (m^2/s).
const NU_P: Real = 1.0e-6;

fn bingham() -> RheologyConfig {
    RheologyConfig::HerschelBulkley(HerschelBulkleyConfig {
        units: Units::Kinematic,
        yield_stress: TAU_Y,
        // The plug's viscosity at rest is tau_y m + nu_p = 11 nu_p.
        regularisation: 10.0 * NU_P / TAU_Y,
        consistency: NU_P,
        n: 1.0,
        viscosity_min: None,
        viscosity_max: 1.0e-4,
    })
}

fn channel(
    rheology: &RheologyConfig,
    n: usize,
    wcsph: bool,
    end: Real,
    operator: ViscosityOperator,
) -> Scene {
    let dx = L / n as Real;
    let max = [6.3 * dx, L, 4.2 * dx];
    let mut scene = Scene::builder("rheology-channel")
        .particle_radius(0.5 * dx)
        .gravity([F, 0.0, 0.0])
        .periodic([0.0; 3], max, [true, false, true])
        .material(Material::non_newtonian("fluid", RHO, rheology.clone()))
        .fluid_box("fluid", [0.0; 3], max)
        .boundary(Boundary::Container {
            min: [0.0; 3],
            max,
            open: Vec::new(),
            moving: Vec::new(),
        })
        .end_time(end)
        .fps(10.0)
        .build()
        .expect("valid scene");
    if wcsph {
        scene.pressure = PressureConfig::wcsph(1.0e-3);
    }
    scene.viscosity.operator = operator;
    scene
}

/// What a run measured against its reference.
struct Outcome {
    /// Relative L2 of `u_x` at three quarters of the run and at its end.
    l2: [Real; 2],
    /// Relative error of the flow rate at the end.
    flow_rate: Real,
    /// Relative error of the mean shear rate of the rows next to the walls against the
    /// reference at their heights, at the end.
    wall_shear_rate: Real,
    /// Largest simulated `u_x` at the end (m/s).
    max_speed: Real,
}

fn run(
    rheology: &RheologyConfig,
    n: usize,
    wcsph: bool,
    end: Real,
    operator: ViscosityOperator,
) -> Outcome {
    let model = rheology.build(RHO).expect("model");
    let reference = SteadyChannel::new(model.as_ref(), B, F).expect("reference");
    let scene = channel(rheology, n, wcsph, end, operator);
    let dx = L / n as Real;
    let mut sim = Simulation::new(&scene).expect("valid scene");
    let mut l2 = [0.0; 2];
    for (k, t) in [0.75 * end, end].into_iter().enumerate() {
        sim.run_until(t, |_, _| Ok(())).expect("stable");
        let f = sim.fluid();
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..f.len() {
            let u = reference.velocity(f.position[i].y - B);
            num += (f.velocity[i].x - u).powi(2);
            den += u * u;
        }
        l2[k] = (num / den).sqrt();
    }
    let f = sim.fluid();
    let count = f.len() as Real;
    let q = f.velocity.iter().map(|v| v.x).sum::<Real>() / count * L;
    let rates = f.scalar("shear_rate").expect("shear-rate field");
    let (mut sim_rate, mut ref_rate, mut rows) = (0.0, 0.0, 0);
    for i in 0..f.len() {
        let y = f.position[i].y;
        if y < dx || y > L - dx {
            sim_rate += rates[i];
            ref_rate += reference.shear_rate(y - B);
            rows += 1;
        }
    }
    assert!(rows > 0);
    Outcome {
        l2,
        flow_rate: (q / reference.flow_rate() - 1.0).abs(),
        wall_shear_rate: (sim_rate / ref_rate - 1.0).abs(),
        max_speed: f.velocity.iter().map(|v| v.x).fold(0.0, Real::max),
    }
}

/// Particles across the channel, for either solver: the two resolutions of VALIDATION.md. In
/// these uniform channels the fluid is never compressed and neither pressure solver acts, so
/// the two solvers give the same numbers (measured on 2026-12-15); the WCSPH runs check that
/// this stays so at both resolutions.
const RESOLUTIONS: [usize; 2] = [20, 30];

fn solver(wcsph: bool) -> &'static str {
    if wcsph { "WCSPH" } else { "DFSPH" }
}

fn check_power_law(n: Real, wcsph: bool) {
    let rheology = if n < 1.0 {
        power_law(n, 1.0e-7, 3.0e-6)
    } else {
        power_law(n, 2.0e-7, 2.0e-6)
    };
    let k = NU_WALL * G_WALL.powf(1.0 - n);
    let model = rheology.build(RHO).expect("model");
    let reference = SteadyChannel::new(model.as_ref(), B, F).expect("reference");
    let closed = power_law_velocity(0.0, B, F, k, n);
    println!(
        "power law n = {n}: centre-line speed of the bounded law {:.5e}, unbounded closed form \
         {closed:.5e} ({:+.3}%)",
        reference.max_velocity(),
        100.0 * (reference.max_velocity() / closed - 1.0)
    );
    for across in RESOLUTIONS {
        let o = run(&rheology, across, wcsph, 2.0, ViscosityOperator::Auto);
        println!(
            "power law n = {n}, {} {across} across: relative L2 {:.4} at 1.5 s, {:.4} at 2 s; \
             flow rate {:.4}, wall-row shear rate {:.4}",
            solver(wcsph),
            o.l2[0],
            o.l2[1],
            o.flow_rate,
            o.wall_shear_rate
        );
        assert!(o.l2[1] <= 0.03, "profile L2 {}", o.l2[1]);
        assert!((o.l2[1] - o.l2[0]).abs() <= 0.006, "not steady: {:?}", o.l2);
    }
}

#[test]
fn power_law_thinning_n_0_5_dfsph() {
    check_power_law(0.5, false);
}

#[test]
fn power_law_thinning_n_0_5_wcsph() {
    check_power_law(0.5, true);
}

#[test]
fn power_law_thickening_n_1_5_dfsph() {
    check_power_law(1.5, false);
}

#[test]
fn power_law_thickening_n_1_5_wcsph() {
    check_power_law(1.5, true);
}

fn check_cross(wcsph: bool) {
    check_transition("Cross", cross(), CROSS_K, wcsph, ViscosityOperator::Auto);
}

fn check_transition(
    name: &str,
    rheology: RheologyConfig,
    k: Real,
    wcsph: bool,
    operator: ViscosityOperator,
) {
    let model = rheology.build(RHO).expect("model");
    let reference = SteadyChannel::new(model.as_ref(), B, F).expect("reference");
    println!(
        "{name}: K g_wall = {:.1}, wall viscosity {:.3e} m^2/s",
        k * reference.wall_shear_rate(),
        model.viscosity(reference.wall_shear_rate())
    );
    for across in RESOLUTIONS {
        let o = run(&rheology, across, wcsph, 2.0, operator);
        println!(
            "{name}, {} {operator:?} {across} across: relative L2 {:.4} at 1.5 s, {:.4} at 2 s; \
             flow rate {:.4}, wall-row shear rate {:.4}",
            solver(wcsph),
            o.l2[0],
            o.l2[1],
            o.flow_rate,
            o.wall_shear_rate
        );
        assert!(o.l2[1] <= 0.02, "profile L2 {}", o.l2[1]);
        assert!(o.flow_rate <= 0.02, "flow rate {}", o.flow_rate);
        assert!(
            o.wall_shear_rate <= 0.10,
            "wall shear rate {}",
            o.wall_shear_rate
        );
        assert!((o.l2[1] - o.l2[0]).abs() <= 0.004, "not steady: {:?}", o.l2);
    }
}

#[test]
fn cross_across_its_transition_dfsph() {
    check_cross(false);
}

#[test]
fn cross_across_its_transition_wcsph() {
    check_cross(true);
}

/// The Laplacian operator, which a scene may name instead of the automatic stress operator,
/// with the pair mean of the viscosity it uses (harmonic).
#[test]
fn cross_across_its_transition_laplacian_dfsph() {
    check_transition(
        "Cross",
        cross(),
        CROSS_K,
        false,
        ViscosityOperator::Laplacian,
    );
}

#[test]
fn carreau_across_its_transition_dfsph() {
    check_transition(
        "Carreau",
        carreau(),
        CARREAU_K,
        false,
        ViscosityOperator::Auto,
    );
}

#[test]
fn carreau_across_its_transition_wcsph() {
    check_transition(
        "Carreau",
        carreau(),
        CARREAU_K,
        true,
        ViscosityOperator::Auto,
    );
}

fn check_bingham(wcsph: bool) {
    let rheology = bingham();
    let model = rheology.build(RHO).expect("model");
    let reference = SteadyChannel::new(model.as_ref(), B, F).expect("reference");
    let y0 = bingham_plug_half_width(TAU_Y, F);
    let plug = |u_max: Real| B - (2.0 * NU_P * u_max / F).sqrt();
    println!(
        "Bingham: closed-form plug half-width {:.4} b; from the regularised reference's \
         centre-line speed {:.4} b",
        y0 / B,
        plug(reference.max_velocity()) / B
    );
    for across in RESOLUTIONS {
        let o = run(&rheology, across, wcsph, 2.0, ViscosityOperator::Auto);
        let measured = plug(o.max_speed);
        println!(
            "Bingham, {} {across} across: plug half-width {:.4} b ({:+.2}% of the closed \
             form); relative L2 {:.4} at 1.5 s, {:.4} at 2 s; flow rate {:.4}",
            solver(wcsph),
            measured / B,
            100.0 * (measured / y0 - 1.0),
            o.l2[0],
            o.l2[1],
            o.flow_rate
        );
        assert!(
            (measured / y0 - 1.0).abs() <= 0.10,
            "plug {measured} against {y0}"
        );
        assert!(o.l2[1] <= 0.03, "profile L2 {}", o.l2[1]);
        assert!((o.l2[1] - o.l2[0]).abs() <= 0.006, "not steady: {:?}", o.l2);
    }
}

#[test]
fn bingham_plug_dfsph() {
    check_bingham(false);
}

#[test]
fn bingham_plug_wcsph() {
    check_bingham(true);
}
