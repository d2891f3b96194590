use sph_sim::{Simulation, scenes};
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let r: f64 = a[1].parse().unwrap();
    let nu: f64 = a[2].parse().unwrap();
    let t_end: f64 = a[3].parse().unwrap();
    let dtmax: f64 = a[4].parse().unwrap();
    let ramp: f64 = a[5].parse().unwrap();
    let tol: f64 = a.get(6).map(|s| s.parse().unwrap()).unwrap_or(0.0005);
    let wc = a.get(7).is_some();
    let depth = 0.4;
    let mut scene = scenes::hydrostatic(r, depth);
    scene.materials[0].viscosity = nu;
    scene.gravity_ramp = ramp;
    scene.time_step = sph_sim::scene::TimeStepConfig::Adaptive {
        cfl: 0.6,
        min: 1e-7,
        max: dtmax,
    };
    if let sph_sim::scene::PressureConfig::Dfsph {
        density_tolerance, ..
    } = &mut scene.pressure
    {
        *density_tolerance = tol;
    }
    if wc {
        scene = scene.with_pressure_solver("wcsph").unwrap();
    }
    if std::env::var("PER").is_ok() {
        scene.periodic = Some(sph_sim::scene::PeriodicDomain {
            min: [0.0; 3],
            max: [0.2, 1.0, 0.2],
            axes: [true, false, true],
        });
    }
    let mut sim = Simulation::new(&scene).unwrap();
    let t0 = std::time::Instant::now();
    let mut its = 0usize;
    let mut steps = 0;
    let mut pavg = vec![0.0; sim.fluid().len()];
    let mut navg = 0;
    while sim.time() < t_end {
        let s = sim.step().unwrap();
        its += s.pressure_iterations;
        steps += 1;
        if sim.time() > t_end - 0.2 {
            let f = sim.fluid();
            for i in 0..f.len() {
                pavg[f.id[i] as usize] += f.pressure[i];
            }
            navg += 1;
        }
    }
    let f = sim.fluid();
    let h = scene.support_radius();
    let g = 9.81;
    let top = f.position.iter().map(|p| p.y).fold(f64::MIN, f64::max) + r;
    let (mut num, mut den, mut rho_sum, mut cnt) = (0.0, 0.0, 0.0, 0);
    for i in 0..f.len() {
        let y = f.position[i].y;
        if y < depth - 2.0 * h {
            let pr = 1000.0 * g * (depth - y);
            num += (pavg[f.id[i] as usize] / navg as f64 - pr).powi(2);
            den += pr * pr;
            rho_sum += f.density[i];
            cnt += 1;
        }
    }
    let mut layers = vec![(0.0, 0.0, 0usize); 25];
    for i in 0..f.len() {
        let y = f.position[i].y;
        let l = ((y / (2.0 * r)) as usize).min(24);
        layers[l].0 += pavg[f.id[i] as usize] / navg as f64;
        layers[l].1 += 1000.0 * g * (depth - y);
        layers[l].2 += 1;
    }
    for (l, (a, b, c)) in layers.iter().enumerate() {
        if *c > 0 {
            println!("  layer {l}: p/ref {:.4} n {c}", a / b);
        }
    }
    for i in (0..f.len()).step_by(97).take(0) {
        let y = f.position[i].y;
        println!(
            "  y {:.3} pavg {:.1} p {:.1} ref {:.1} x {:.3} z {:.3}",
            y,
            pavg[f.id[i] as usize] / navg as f64,
            f.pressure[i],
            1000.0 * g * (depth - y),
            f.position[i].x,
            f.position[i].z
        );
    }
    let st = sim.last_stats();
    let vmax = f.max_speed();
    let vrms = (f.velocity.iter().map(|v| v.length_squared()).sum::<f64>() / f.len() as f64).sqrt();
    println!(
        "r {r} nu {nu} t {t_end} dtmax {dtmax}: n {} steps {} it/step {:.1} wall {:.1}s | top {:.4} rho_int-1 {:.2e} pL2 {:.4} floor {:.4} vmax {:.2e} vrms {:.2e} (bound {:.2e})",
        f.len(),
        steps,
        its as f64 / steps as f64,
        t0.elapsed().as_secs_f64(),
        top,
        rho_sum / cnt as f64 / 1000.0 - 1.0,
        (num / den).sqrt(),
        -st.boundary_force.y / (sim.fluid_mass() * g),
        vmax,
        vrms,
        1e-3 * (g * depth).sqrt()
    );
}
