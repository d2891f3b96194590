use sph_sim::{Material, Scene, Simulation, Vector};
fn main() {
    let l = 0.2;
    let dt: f64 = std::env::var("FIXED")
        .ok()
        .map(|s| s.parse().unwrap())
        .unwrap_or(0.001);
    let scene = Scene::builder("periodic")
        .particle_radius(0.005)
        .gravity([0.0, 0.0, 0.0])
        .material(Material {
            name: "w".into(),
            density: 1000.0,
            viscosity: 0.0,
        })
        .periodic([0.0; 3], [l; 3], [true; 3])
        .fluid_box("w", [0.0; 3], [l; 3])
        .time_step(sph_sim::scene::TimeStepConfig::Fixed { dt })
        .end_time(1.0)
        .max_speed(10.0)
        .build()
        .unwrap();
    let mut scene = scene;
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
    if let Ok(t) = std::env::var("TOL") {
        if let sph_sim::scene::PressureConfig::Dfsph {
            density_tolerance, ..
        } = &mut scene.pressure
        {
            *density_tolerance = t.parse().unwrap();
        }
    }
    if std::env::var("WENDLAND").is_ok() {
        scene.kernel = sph_kernels::KernelChoice::WendlandC2;
        scene.support_ratio = 2.6;
    }
    if std::env::var("WCSPH").is_ok() {
        scene.pressure = sph_sim::scene::PressureConfig::wcsph(5.0);
    }
    let mut sim = Simulation::new(&scene).unwrap();
    {
        let f = &mut sim.world_mut().fluid;
        for i in 0..f.len() {
            let p = f.position[i] * (2.0 * std::f64::consts::PI / l);
            f.velocity[i] = Vector::new(
                p.y.sin() * p.z.cos(),
                p.z.sin() * p.x.cos(),
                p.x.sin() * p.y.cos(),
            ) * 0.1;
        }
    }
    let e0 = sim.fluid().kinetic_energy();
    for s in 0..1000 {
        let st = sim.step().unwrap().clone();
        if s % 100 == 0 {
            println!(
                "step {} KE/KE0 {:.4} it {}/{} err {:.2e} vmax {:.4}",
                st.step,
                st.kinetic_energy / e0,
                st.pressure_iterations,
                st.divergence_iterations,
                st.mean_density_error,
                st.max_speed
            );
        }
    }
}
