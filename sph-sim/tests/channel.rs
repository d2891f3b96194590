//! VALIDATION.md section 3: plane channel flows between container faces, periodic along the
//! channel (x) and across it (z), against the analytic solutions of `sph_sim::analytic`.
//!
//! - Slip channel: free-slip faces, body force F: plug flow `u = F t`, every particle, for
//!   two viscous times `2 L^2 / nu`.
//! - Poiseuille start-up (Morris, Fox & Zhu 1997: `L = 1 mm`, `nu = 1e-6`, `F = 2e-4`):
//!   relative L2 of the profile `<= 3%` at `t = 0.0225, 0.045, 0.1125 L^2/nu` and `<= 1%` at
//!   `t = 1 L^2/nu` (steady to 5e-5), and at 20 across also at `3 L^2/nu`.
//! - Couette start-up (lid at `v0 = 2.5e-5 m/s`): the same times and tolerances.
//!
//! Each case runs with DFSPH and with WCSPH, with the Laplacian (the default for a constant
//! viscosity) and with the stress operator (the default for a shear-dependent one), at 20 and
//! 40 particles across the channel; the
//! largest error over the sample times must fall with resolution (the observed order is
//! printed: about 2 for both flows). The steady Couette profile is linear, which the operator
//! reproduces exactly, so its steady error is at round-off and time-integration level.

use sph_sim::analytic::{couette_velocity, poiseuille_velocity};
use sph_sim::scene::{
    Boundary, MovingFace, PressureConfig, Scene, ViscosityConfig, ViscosityOperator, WallCondition,
};
use sph_sim::{Material, Real, Simulation};

const L: Real = 1.0e-3;
const NU: Real = 1.0e-6;
const F: Real = 2.0e-4;
const V0: Real = 2.5e-5;
/// Sample times in units of `L^2 / nu` (1 s here). The last two are steady; the last one, run
/// at 20 particles across, shows a mode that grows once the flow is developed (the stress
/// operator's alternating row mode, without its stabilisation, takes the Poiseuille error from
/// 0.36% at 1 to 5.9% at 3).
const TIMES: [Real; 5] = [0.0225, 0.045, 0.1125, 1.0, 3.0];
/// Index of the first steady time of `TIMES`.
const STEADY: usize = 3;
/// Index of the late time of `TIMES`.
const LATE: usize = 4;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Flow {
    Slip,
    Poiseuille,
    Couette,
}

/// A channel of width `width` filled with `n` layers of particles, periodic over 6 x 4
/// spacings in x and z.
fn channel(flow: Flow, n: usize, width: Real, wcsph: bool) -> Scene {
    let dx = width / n as Real;
    channel_at(flow, [0.0; 3], [6.3 * dx, width, 4.2 * dx], dx, wcsph)
}

/// A channel over the box `origin + [0, size]`, periodic in x and z, walled in y, sampled at
/// spacing `dx` (which need not divide the sizes).
fn channel_at(flow: Flow, origin: [Real; 3], size: [Real; 3], dx: Real, wcsph: bool) -> Scene {
    let [lx, width, lz] = size;
    let max = [origin[0] + lx, origin[1] + width, origin[2] + lz];
    let moving = if flow == Flow::Couette {
        vec![MovingFace {
            face: "y_max".into(),
            velocity: [V0, 0.0, 0.0],
        }]
    } else {
        Vec::new()
    };
    let mut scene = Scene::builder(format!("{flow:?}-channel").to_lowercase())
        .particle_radius(0.5 * dx)
        .gravity(if flow == Flow::Couette {
            [0.0; 3]
        } else {
            [F, 0.0, 0.0]
        })
        .periodic(origin, max, [true, false, true])
        .material(Material {
            name: "water".into(),
            density: 1000.0,
            viscosity: NU,
            rheology: None,
        })
        .fluid_box("water", origin, max)
        .boundary(Boundary::Container {
            min: origin,
            max,
            open: Vec::new(),
            moving,
        })
        .viscosity(ViscosityConfig {
            wall: if flow == Flow::Slip {
                WallCondition::Slip
            } else {
                WallCondition::NoSlip
            },
            ..ViscosityConfig::default()
        })
        .end_time(1.0)
        .fps(400.0)
        .build()
        .expect("valid scene");
    if wcsph {
        // Ten times the largest flow speed.
        scene.pressure = PressureConfig::wcsph(10.0 * (F * width * width / (8.0 * NU)).max(V0));
    }
    scene
}

fn exact(flow: Flow, y: Real, t: Real, width: Real) -> Real {
    match flow {
        Flow::Slip => F * t,
        Flow::Poiseuille => poiseuille_velocity(y, t, width, F, NU),
        Flow::Couette => couette_velocity(y, t, width, V0, NU),
    }
}

/// Runs the channel to each time of `times` (in `L^2 / nu`) and returns the relative L2 error
/// of `u_x` over all particles there, and the largest transverse speed seen.
fn profile_errors(scene: &Scene, flow: Flow, width: Real, times: &[Real]) -> (Vec<Real>, Real) {
    profile_errors_at(scene, flow, 0.0, width, times)
}

/// As `profile_errors`, for a channel whose lower wall is at `y = bottom`.
fn profile_errors_at(
    scene: &Scene,
    flow: Flow,
    bottom: Real,
    width: Real,
    times: &[Real],
) -> (Vec<Real>, Real) {
    let mut sim = Simulation::new(scene).expect("valid scene");
    let scale = width * width / NU;
    let mut errors = Vec::new();
    let mut transverse: Real = 0.0;
    for &t in times {
        sim.run_until(t * scale, |_, _| Ok(())).expect("stable");
        let f = sim.fluid();
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..f.len() {
            let u = exact(flow, f.position[i].y - bottom, sim.time(), width);
            num += (f.velocity[i].x - u).powi(2);
            den += u * u;
            transverse = transverse.max(f.velocity[i].y.abs().max(f.velocity[i].z.abs()));
        }
        errors.push((num / den).sqrt());
    }
    (errors, transverse)
}

fn check(flow: Flow, wcsph: bool, operator: ViscosityOperator) {
    let solver = if wcsph { "WCSPH" } else { "DFSPH" };
    let solver = format!("{solver}, {operator:?}");
    let mut largest = Vec::new();
    for n in [20, 40] {
        let mut scene = channel(flow, n, L, wcsph);
        scene.viscosity.operator = operator;
        // The late time at the coarse resolution only: the finer run costs eight times more
        // per viscous time.
        let times = if n == 20 { &TIMES[..] } else { &TIMES[..LATE] };
        let (errors, transverse) = profile_errors(&scene, flow, L, times);
        println!(
            "{flow:?} {solver} {n} across: relative L2 at t = {times:?} L^2/nu: {errors:.5?}, \
             largest transverse speed {transverse:.2e} m/s"
        );
        for (k, (&t, &e)) in times.iter().zip(&errors).enumerate() {
            let tolerance = if k >= STEADY { 0.01 } else { 0.03 };
            assert!(
                e <= tolerance,
                "{flow:?} {solver} n = {n}, t = {t} L^2/nu: error {e} above {tolerance}"
            );
        }
        largest.push(errors[..LATE].iter().copied().fold(0.0, Real::max));
    }
    let order = (largest[0] / largest[1]).log2();
    println!("{flow:?} {solver}: observed order of the largest error: {order:.2}");
    assert!(
        largest[1] < largest[0],
        "{flow:?} {solver}: the error does not fall with resolution: {largest:?}"
    );
}

#[test]
fn poiseuille_dfsph() {
    check(Flow::Poiseuille, false, ViscosityOperator::Laplacian);
}

#[test]
fn poiseuille_wcsph() {
    check(Flow::Poiseuille, true, ViscosityOperator::Laplacian);
}

#[test]
fn couette_dfsph() {
    check(Flow::Couette, false, ViscosityOperator::Laplacian);
}

#[test]
fn couette_wcsph() {
    check(Flow::Couette, true, ViscosityOperator::Laplacian);
}

#[test]
fn poiseuille_stress_dfsph() {
    check(Flow::Poiseuille, false, ViscosityOperator::Stress);
}

#[test]
fn poiseuille_stress_wcsph() {
    check(Flow::Poiseuille, true, ViscosityOperator::Stress);
}

#[test]
fn couette_stress_dfsph() {
    check(Flow::Couette, false, ViscosityOperator::Stress);
}

#[test]
fn couette_stress_wcsph() {
    check(Flow::Couette, true, ViscosityOperator::Stress);
}

/// Free-slip faces: every particle follows `u = F t` within 1% for two viscous times.
fn slip(wcsph: bool) {
    let scene = channel(Flow::Slip, 20, L, wcsph);
    let mut sim = Simulation::new(&scene).expect("valid scene");
    let mut worst: Real = 0.0;
    let end = 2.0 * L * L / NU;
    sim.run_until(end, |sim, _| {
        let t = sim.time();
        if t > 0.0 {
            for v in &sim.fluid().velocity {
                worst = worst.max((v.x - F * t).abs() / (F * t));
                worst = worst.max(v.y.abs().max(v.z.abs()) / (F * t));
            }
        }
        Ok(())
    })
    .expect("stable");
    println!("slip channel: largest relative deviation from F t over 2 L^2/nu: {worst:.2e}");
    assert!(worst <= 0.01, "deviation {worst}");
}

#[test]
fn slip_channel_dfsph() {
    slip(false);
}

#[test]
fn slip_channel_wcsph() {
    slip(true);
}

/// A channel that fits no lattice: width 0.97 mm at 20.3 spacings, periodic lengths of 6.3 and
/// 4.2 spacings, the box at an odd offset. The fluid fills it with whole layers (the spacing
/// adjusts by up to half a spacing per axis) and the Poiseuille start-up keeps the tolerances.
#[test]
fn poiseuille_off_lattice() {
    let width = 0.97e-3;
    let dx = width / 20.3;
    let origin = [0.31e-3, -0.57e-3, 0.11e-3];
    for wcsph in [false, true] {
        let scene = channel_at(
            Flow::Poiseuille,
            origin,
            [6.3 * dx, width, 4.2 * dx],
            dx,
            wcsph,
        );
        let (errors, _) = profile_errors_at(&scene, Flow::Poiseuille, origin[1], width, &TIMES);
        let solver = if wcsph { "WCSPH" } else { "DFSPH" };
        println!(
            "Poiseuille {solver} off the lattice: relative L2 at t = {TIMES:?} L^2/nu: {errors:.5?}"
        );
        for (k, &e) in errors.iter().enumerate() {
            let tolerance = if k >= STEADY { 0.01 } else { 0.03 };
            assert!(
                e <= tolerance,
                "{solver} t = {} L^2/nu: error {e}",
                TIMES[k]
            );
        }
    }
}
