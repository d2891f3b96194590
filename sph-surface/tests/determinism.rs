//! The same particles give the same surface, bit for bit, with any number of threads, also
//! where splashsurf_lib splits the domain into subdomains processed in parallel.

use sph_surface::{SurfaceMesh, SurfaceSettings, reconstruct};

const R: f64 = 0.01;

/// A wavy slab 40 x 3 x 40 particles, wide enough (80 radii, 160 cubes of half a radius) for
/// splashsurf_lib's subdomains of 64 cubes.
fn slab() -> Vec<[f64; 3]> {
    let mut points = Vec::new();
    for i in 0..40 {
        for j in 0..3 {
            for k in 0..40 {
                let (x, z) = (f64::from(i) * 2.0 * R, f64::from(k) * 2.0 * R);
                let y = f64::from(j) * 2.0 * R + 0.02 * (x * 9.0).sin() * (z * 7.0).cos();
                points.push([x, y, z]);
            }
        }
    }
    points
}

fn surface_with_threads(threads: usize, particles: &[[f64; 3]], speed: &[f64]) -> SurfaceMesh {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let settings = SurfaceSettings::new(R, 4.0 * R);
    pool.install(|| reconstruct("slab", particles, &[("speed", speed)], &settings))
        .unwrap()
}

#[test]
fn surfaces_do_not_depend_on_the_thread_count() {
    let particles = slab();
    let speed: Vec<f64> = particles.iter().map(|p| p[0] * p[2] + p[1]).collect();
    let one = surface_with_threads(1, &particles, &speed);
    assert!(one.is_closed());
    assert!(
        one.triangles.len() > 10_000,
        "{} triangles",
        one.triangles.len()
    );
    for threads in [2, 3, 4] {
        let many = surface_with_threads(threads, &particles, &speed);
        assert_eq!(one.vertices.len(), many.vertices.len(), "{threads} threads");
        assert!(
            one == many,
            "the surface with {threads} threads differs from one thread's"
        );
    }
}
