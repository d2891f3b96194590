//! One DFSPH step of the built-in `bench-dam-break` scene (32,768 fluid particles, fixed
//! `dt = 2 ms`): `cargo bench -p sph-sim --bench dfsph_step`.
//!
//! The simulation is built once and warmed up with 5 steps; every iteration then advances it
//! by one more step, so the dam keeps collapsing while it is measured. That is intended: the
//! number is the cost of a step of an evolving flow, as in `sph bench`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use sph_sim::{Simulation, scenes};

fn dfsph_step(c: &mut Criterion) {
    let scene = scenes::builtin("bench-dam-break").expect("bench-dam-break is built in");
    let mut sim = Simulation::with_origin(&scene, "built-in scene bench-dam-break")
        .expect("the benchmark scene is valid");
    for _ in 0..5 {
        sim.step().expect("warm-up step");
    }
    let mut group = c.benchmark_group("dfsph");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5));
    group.bench_function("bench-dam-break step", |b| {
        b.iter(|| {
            let stats = sim.step().expect("step");
            black_box(stats.pressure_iterations)
        })
    });
    group.finish();
}

criterion_group!(benches, dfsph_step);
criterion_main!(benches);
