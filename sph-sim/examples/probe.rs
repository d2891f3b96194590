use sph_sim::{Simulation, scenes};
fn main() {
    let name = std::env::args().nth(1).unwrap_or("hydrostatic".into());
    let steps: u64 = std::env::args()
        .nth(2)
        .map(|s| s.parse().unwrap())
        .unwrap_or(200);
    let scene = scenes::builtin(&name).unwrap();
    let mut scene = scene;
    if let Ok(dt) = std::env::var("DTMAX") {
        scene.time_step = sph_sim::scene::TimeStepConfig::Adaptive {
            cfl: 0.6,
            min: 1e-7,
            max: dt.parse().unwrap(),
        };
    }
    if std::env::var("NOWARM").is_ok() {
        if let sph_sim::scene::PressureConfig::Dfsph { warm_start, .. } = &mut scene.pressure {
            *warm_start = false;
        }
    }
    if std::env::var("NODIV").is_ok() {
        if let sph_sim::scene::PressureConfig::Dfsph {
            divergence_solve, ..
        } = &mut scene.pressure
        {
            *divergence_solve = false;
        }
    }
    if let Ok(dt) = std::env::var("FIXED") {
        scene.time_step = sph_sim::scene::TimeStepConfig::Fixed {
            dt: dt.parse().unwrap(),
        };
    }
    if std::env::var("NOG").is_ok() {
        scene.gravity = [0.0; 3];
    }
    if let Ok(nu) = std::env::var("NU") {
        scene.materials[0].viscosity = nu.parse().unwrap();
    }
    if let Ok(r) = std::env::var("RAMP") {
        scene.gravity_ramp = r.parse().unwrap();
    }
    let mut sim = Simulation::new(&scene).unwrap();
    if std::env::var("NOCORR").is_ok() {
        sim.pipeline_mut().remove("boundary-correction");
    }
    println!(
        "fluid {} boundary {} stages {:?}",
        sim.fluid().len(),
        sim.world().boundary.len(),
        sim.stage_names()
    );
    let t0 = std::time::Instant::now();
    {
        let w = sim.world();
        let h = scene.support_radius();
        let bf = sph_neighbors::oracle::brute_force_cross(
            &w.fluid.position,
            &w.boundary.position,
            h,
            &w.neighborhood.periodicity,
        );
        let ff = sph_neighbors::oracle::brute_force_self(
            &w.fluid.position,
            h,
            &w.neighborhood.periodicity,
        );
        let g = sph_neighbors::cross_neighbors(
            &w.fluid.position,
            &w.boundary.position,
            h,
            &w.neighborhood.periodicity,
        )
        .unwrap();
        let gs = sph_neighbors::self_neighbors(&w.fluid.position, h, &w.neighborhood.periodicity)
            .unwrap();
        println!(
            "oracle check: cross {} self {}",
            bf == g.sorted(),
            ff == gs.sorted()
        );
    }
    for s in 0..steps {
        let st = sim.step().unwrap().clone();
        if s % (steps / 10).max(1) == 0 || s == steps - 1 {
            println!(
                "step {} t {:.4} dt {:.2e} it {}/{} err {:.2e}/{:.2e} vmax {:.4} F {:.3?} corr {} wall {:.1}ms",
                st.step,
                st.time,
                st.dt,
                st.pressure_iterations,
                st.divergence_iterations,
                st.mean_density_error,
                st.max_density_error,
                st.max_speed,
                st.boundary_force,
                st.position_corrections,
                st.wall_seconds * 1e3
            );
        }
    }
    let f = sim.fluid();
    let mut idx: Vec<usize> = (0..f.len()).collect();
    idx.sort_by(|&a, &b| {
        f.velocity[b]
            .length()
            .partial_cmp(&f.velocity[a].length())
            .unwrap()
    });
    for &i in idx.iter().take(8) {
        println!(
            "  fast id {} x {:.4?} v {:.4?} rho {:.2} p {:.1} nb {} bnb {}",
            f.id[i],
            f.position[i],
            f.velocity[i],
            f.density[i],
            f.pressure[i],
            sim.world().neighborhood.fluid.count(i),
            sim.world().neighborhood.boundary.count(i)
        );
    }
    println!(
        "weight {:.3} N; {:.1} ms/step",
        sim.fluid_mass() * 9.81,
        t0.elapsed().as_secs_f64() * 1e3 / steps as f64
    );
}
