//! Criterion benchmark of the compact-hash grid: rebuilding and self-querying dense cubic fluid
//! blocks of about 10k, 100k and 1M particles (spacing `2r`, `r = 0.0125`, search radius and
//! cell size `h = 4r = 0.05`), in scan order and after a Morton reordering.
//!
//! Run with `cargo bench -p sph-neighbors --bench neighbors`.

// `as Real` casts are no-ops in double precision but needed with the `f32` feature.
#![allow(clippy::unnecessary_cast)]

use std::time::Duration;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use sph_kernels::math::{Real, Vector};
use sph_neighbors::{
    CompactHashGrid, NeighborLists, Periodicity, apply_permutation, morton_permutation,
};

const SPACING: Real = 0.025;
const H: Real = 0.05;

fn block(n: usize) -> Vec<Vector> {
    let mut p = Vec::with_capacity(n * n * n);
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                p.push((Vector::new(i as Real, j as Real, k as Real) + 0.5) * SPACING);
            }
        }
    }
    p
}

fn bench(c: &mut Criterion) {
    let none = Periodicity::none();
    for side in [22usize, 47, 100] {
        let scan = block(side);
        let count = scan.len();
        let mut morton = scan.clone();
        let perm = morton_permutation(&morton, H);
        apply_permutation(&mut morton, &perm, &mut Vec::new()).expect("valid permutation");
        let mut group = c.benchmark_group(format!("neighbors_{count}"));
        group.throughput(Throughput::Elements(count as u64));
        if count >= 500_000 {
            group
                .sample_size(10)
                .warm_up_time(Duration::from_secs(1))
                .measurement_time(Duration::from_secs(6));
        } else {
            group
                .warm_up_time(Duration::from_millis(500))
                .measurement_time(Duration::from_secs(3));
        }
        for (order, p) in [("scan", &scan), ("morton", &morton)] {
            let mut grid = CompactHashGrid::build(p, H, &none).expect("valid input");
            group.bench_function(BenchmarkId::new("rebuild", order), |b| {
                b.iter(|| grid.rebuild(p).expect("valid input"))
            });
            let mut out = NeighborLists::new();
            group.bench_function(BenchmarkId::new("query_self", order), |b| {
                b.iter(|| grid.query_self(p, H, &mut out).expect("valid input"))
            });
        }
        group.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
