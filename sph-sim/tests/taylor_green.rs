//! VALIDATION.md section 5: the decaying Taylor-Green vortex, viscosity without walls.
//!
//! A fully periodic cell of side `L` in x and y, four spacings thick in z, starts with
//! `u = -U cos(2 pi x/L) sin(2 pi y/L)`, `v = U sin(2 pi x/L) cos(2 pi y/L)`; max |v| decays as
//! `exp(-8 pi^2 nu t / L^2)`. The decay rate, fitted to the logarithm of the largest speed over
//! one decay time, must be within 2% of the exact one at `Re = U L / nu` of 10 and 100, with
//! DFSPH and WCSPH, at 20 and 40 particles per period (the error falls with resolution; on the
//! lattice the operator's own rate is 1.4% and 0.36% low there).

use sph_sim::analytic::{taylor_green_decay_rate, taylor_green_velocity};
use sph_sim::scene::{PressureConfig, Scene};
use sph_sim::{Material, Real, Simulation, Vector};

const L: Real = 1.0e-3;
const NU: Real = 1.0e-6;

fn cell(n: usize, reynolds: Real, wcsph: bool) -> (Scene, Real) {
    let dx = L / n as Real;
    let thickness = 4.0 * dx;
    let u0 = reynolds * NU / L;
    let mut scene = Scene::builder("taylor-green")
        .particle_radius(0.5 * dx)
        .gravity([0.0; 3])
        .periodic([0.0; 3], [L, L, thickness], [true, true, true])
        .material(Material {
            name: "water".into(),
            density: 1000.0,
            viscosity: NU,
        })
        .fluid_box("water", [0.0; 3], [L, L, thickness])
        .end_time(1.0)
        .fps(1.0e4)
        .build()
        .expect("valid scene");
    if wcsph {
        scene.pressure = PressureConfig::wcsph(10.0 * u0);
    }
    (scene, u0)
}

/// The fitted decay rate of max |v| over one decay time, and the exact one.
fn decay_rate(n: usize, reynolds: Real, wcsph: bool) -> (Real, Real) {
    let (scene, u0) = cell(n, reynolds, wcsph);
    let mut sim = Simulation::new(&scene).expect("valid scene");
    {
        let f = &mut sim.world_mut().fluid;
        for i in 0..f.len() {
            let [u, v, w] = taylor_green_velocity(f.position[i].x, f.position[i].y, 0.0, L, u0, NU);
            f.velocity[i] = Vector::new(u, v, w);
        }
    }
    let exact = taylor_green_decay_rate(L, NU);
    let tau = 1.0 / exact;
    let mut samples: Vec<(Real, Real)> = Vec::new();
    sim.run_until(tau, |sim, _| {
        let t = sim.time();
        if t >= 0.1 * tau {
            samples.push((t, sim.fluid().max_speed().ln()));
        }
        Ok(())
    })
    .expect("stable");
    // Least-squares slope of ln(max |v|) against t.
    let k = samples.len() as Real;
    let (st, sl) = samples
        .iter()
        .fold((0.0, 0.0), |(a, b), &(t, l)| (a + t, b + l));
    let (mt, ml) = (st / k, sl / k);
    let (num, den) = samples.iter().fold((0.0, 0.0), |(a, b), &(t, l)| {
        (a + (t - mt) * (l - ml), b + (t - mt) * (t - mt))
    });
    (-num / den, exact)
}

fn check(reynolds: Real, wcsph: bool) {
    let solver = if wcsph { "WCSPH" } else { "DFSPH" };
    let mut errors = Vec::new();
    for n in [20, 40] {
        let (rate, exact) = decay_rate(n, reynolds, wcsph);
        let error = rate / exact - 1.0;
        println!(
            "Taylor-Green Re = {reynolds} {solver} {n} per period: decay rate {rate:.3} 1/s, \
             exact {exact:.3} 1/s, error {:.2}%",
            100.0 * error
        );
        assert!(error.abs() <= 0.02, "decay rate error {error}");
        errors.push(error.abs());
    }
    println!(
        "Taylor-Green Re = {reynolds} {solver}: observed order {:.2}",
        (errors[0] / errors[1]).log2()
    );
    assert!(errors[1] < errors[0], "the error does not fall: {errors:?}");
}

#[test]
fn taylor_green_re10_dfsph() {
    check(10.0, false);
}

#[test]
fn taylor_green_re100_dfsph() {
    check(100.0, false);
}

#[test]
fn taylor_green_re10_wcsph() {
    check(10.0, true);
}

#[test]
fn taylor_green_re100_wcsph() {
    check(100.0, true);
}
