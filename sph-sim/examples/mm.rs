use sph_sim::{scenes, Simulation};
fn main() {
    let per_a: usize = std::env::args().nth(1).unwrap().parse().unwrap();
    let tt: f64 = std::env::args().nth(2).unwrap().parse().unwrap();
    let a = scenes::MARTIN_MOYCE_A;
    let scene = scenes::martin_moyce(per_a, 6);
    let mut sim = Simulation::new(&scene).unwrap();
    let scale = (2.0 * 9.81 / a).sqrt();
    let mut k = 0;
    while sim.time() * scale < tt { let s = sim.step().unwrap().clone(); k += 1; if k % 5 == 0 && k < 200 { println!("T {:.3} dt {:.2e} it {}/{} vmax {:.3} err {:.2e} corr {}", sim.time()*scale, s.dt, s.pressure_iterations, s.divergence_iterations, s.max_speed, s.max_density_error, s.position_corrections); } }
    let w = sim.world(); let f = &w.fluid;
    let mut idx: Vec<usize> = (0..f.len()).collect();
    idx.sort_by(|&x, &y| f.position[y].x.partial_cmp(&f.position[x].x).unwrap());
    for &i in idx.iter().take(10) { println!("x/a {:.3} y/a {:.4} v {:.3?} rho {:.1} nb {} bnb {}", f.position[i].x / a, f.position[i].y / a, f.velocity[i], f.density[i], w.neighborhood.fluid.count(i), w.neighborhood.boundary.count(i)); }
}
