//! Timings and memory of the neighbour search on dense fluid blocks, and the per-step cost of a
//! small dam-break-like scene (a 32^3 fluid block in a walled box), for comparison with
//! SPlisHSPlasH's 29 ms per step on the same machine.
//!
//! Run with `cargo run --release -p sph-neighbors --example neighbor_stats`.

// `as Real` casts are no-ops in double precision but needed with the `f32` feature.
#![allow(clippy::unnecessary_cast)]

use std::time::Instant;

use sph_kernels::math::{Real, Vector};
use sph_neighbors::{
    CompactHashGrid, NeighborLists, Periodicity, apply_permutation, morton_permutation,
};

/// Particle radius, spacing `2r`, support `h = 4r`.
const R: Real = 0.0125;
const SPACING: Real = 2.0 * R;
const H: Real = 4.0 * R;

/// A dense `n x n x n` block of particles at spacing `2r`, in scan order (x fastest).
fn block(n: usize, origin: Vector) -> Vec<Vector> {
    let mut p = Vec::with_capacity(n * n * n);
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                p.push(origin + (Vector::new(i as Real, j as Real, k as Real) + 0.5) * SPACING);
            }
        }
    }
    p
}

/// `layers` layers of particles at spacing `2r` just outside the walls of the box `[0, size]`.
fn box_walls(size: Vector, layers: i64) -> Vec<Vector> {
    let cells = (size / SPACING).round();
    let (nx, ny, nz) = (cells.x as i64, cells.y as i64, cells.z as i64);
    let mut p = Vec::new();
    for k in -layers..nz + layers {
        for j in -layers..ny + layers {
            for i in -layers..nx + layers {
                let inside = (0..nx).contains(&i) && (0..ny).contains(&j) && (0..nz).contains(&k);
                if !inside {
                    p.push((Vector::new(i as Real, j as Real, k as Real) + 0.5) * SPACING);
                }
            }
        }
    }
    p
}

/// Wall time of `reps` runs of `f` after a warm-up, in milliseconds.
#[derive(Clone, Copy)]
struct Timing {
    median: f64,
    min: f64,
}

impl std::fmt::Display for Timing {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:.2} ms (min {:.2})", self.median, self.min)
    }
}

fn time_ms(reps: usize, mut f: impl FnMut()) -> Timing {
    f();
    let mut t: Vec<f64> = (0..reps)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    t.sort_by(|a, b| a.total_cmp(b));
    Timing {
        median: t[reps / 2],
        min: t[0],
    }
}

fn morton_sorted(mut p: Vec<Vector>) -> Vec<Vector> {
    let perm = morton_permutation(&p, H);
    apply_permutation(&mut p, &perm, &mut Vec::new()).expect("valid permutation");
    p
}

fn dense_case(n: usize, order: &str) {
    let mut p = block(n, Vector::ZERO);
    if order == "morton" {
        p = morton_sorted(p);
    }
    let count = p.len();
    let reps = if count >= 500_000 { 5 } else { 21 };
    let none = Periodicity::none();
    let mut grid = CompactHashGrid::build(&p, H, &none).expect("valid input");
    let mut out = NeighborLists::new();
    grid.query_self(&p, H, &mut out).expect("valid input");
    let build = time_ms(reps, || {
        std::hint::black_box(CompactHashGrid::build(&p, H, &none).expect("valid input"));
    });
    let rebuild = time_ms(reps, || grid.rebuild(&p).expect("valid input"));
    let query = time_ms(reps, || {
        grid.query_self(&p, H, &mut out).expect("valid input")
    });
    let bytes = (grid.heap_bytes() + out.heap_bytes()) as f64 / count as f64;
    let mps = |t: Timing| count as f64 / t.median / 1e3;
    println!(
        "{count:>8} {order:<6} build {build} = {:.1} M/s | rebuild {rebuild} = {:.1} M/s | \
         query_self {query} = {:.1} M/s | rebuild+query {:.2} ms | mean neighbours {:.2} | \
         cells {} | bytes/particle {bytes:.1} (grid {:.1} + lists {:.1})",
        mps(build),
        mps(rebuild),
        mps(query),
        rebuild.median + query.median,
        out.mean_count(),
        grid.occupied_cells(),
        grid.heap_bytes() as f64 / count as f64,
        out.heap_bytes() as f64 / count as f64,
    );
}

fn scene_case(order: &str) {
    let mut fluid = block(32, Vector::ZERO);
    let mut walls = box_walls(Vector::new(2.0, 1.2, 0.8), 2);
    if order == "morton" {
        fluid = morton_sorted(fluid);
        walls = morton_sorted(walls);
    }
    let none = Periodicity::none();
    let boundary = CompactHashGrid::build(&walls, H, &none).expect("valid input");
    let mut fluid_grid = CompactHashGrid::build(&fluid, H, &none).expect("valid input");
    let (mut ff, mut fb, mut bb) = (
        NeighborLists::new(),
        NeighborLists::new(),
        NeighborLists::new(),
    );
    let boundary_once = time_ms(5, || {
        let g = CompactHashGrid::build(&walls, H, &none).expect("valid input");
        g.query_self(&walls, H, &mut bb).expect("valid input");
    });
    let rebuild = time_ms(51, || fluid_grid.rebuild(&fluid).expect("valid input"));
    let query_ff = time_ms(51, || {
        fluid_grid
            .query_self(&fluid, H, &mut ff)
            .expect("valid input")
    });
    let query_fb = time_ms(51, || {
        boundary
            .query(&walls, &fluid, H, &mut fb)
            .expect("valid input")
    });
    let step = time_ms(51, || {
        fluid_grid.rebuild(&fluid).expect("valid input");
        fluid_grid
            .query_self(&fluid, H, &mut ff)
            .expect("valid input");
        boundary
            .query(&walls, &fluid, H, &mut fb)
            .expect("valid input");
    });
    println!(
        "scene ({order}): {} fluid + {} boundary particles: per step {step} \
         [fluid rebuild {rebuild}, fluid->fluid {query_ff}, fluid->boundary {query_fb}]; \
         static boundary build + boundary->boundary, once: {boundary_once}; \
         mean fluid neighbours {:.2} fluid + {:.2} boundary",
        fluid.len(),
        walls.len(),
        ff.mean_count(),
        fb.mean_count(),
    );
}

fn main() {
    println!(
        "neighbour search, spacing {SPACING}, radius = cell size = {H}, {} rayon threads, {} precision; \
         times are medians (and minima) of repeated runs",
        rayon::current_num_threads(),
        if std::mem::size_of::<Real>() == 8 {
            "double"
        } else {
            "single"
        },
    );
    // `neighbor_stats dense` or `neighbor_stats scene` runs one part only.
    let only = std::env::args().nth(1).unwrap_or_default();
    if only != "scene" {
        for n in [22, 47, 100] {
            for order in ["scan", "morton"] {
                dense_case(n, order);
            }
        }
    }
    if only != "dense" {
        for order in ["scan", "morton"] {
            scene_case(order);
        }
    }
}
