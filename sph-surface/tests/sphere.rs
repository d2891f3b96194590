//! A ball of particles gives a closed surface at the ball's radius enclosing its volume, with
//! the particles' fields at its vertices.

use sph_surface::{SurfaceError, SurfaceSettings, reconstruct};

/// Particle radius (m).
const R: f64 = 0.01;

/// The particles of a simple cubic lattice of spacing `2 R` within `radius` of `centre`.
fn ball(centre: [f64; 3], radius: f64) -> Vec<[f64; 3]> {
    let n = (radius / (2.0 * R)).ceil() as i32;
    let mut points = Vec::new();
    for i in -n..=n {
        for j in -n..=n {
            for k in -n..=n {
                let d = [i, j, k].map(|c| f64::from(c) * 2.0 * R);
                if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() <= radius {
                    points.push([centre[0] + d[0], centre[1] + d[1], centre[2] + d[2]]);
                }
            }
        }
    }
    points
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// The sphere a lattice ball stands for: each particle fills a cube of edge `2 R`, so the
/// ball's volume is `n (2R)^3`, and its radius that of a sphere of that volume.
fn equivalent_radius(particles: usize) -> f64 {
    (particles as f64 * (2.0 * R).powi(3) * 3.0 / (4.0 * std::f64::consts::PI)).cbrt()
}

#[test]
fn ball_gives_a_closed_sphere_of_its_volume() -> Result<(), SurfaceError> {
    let centre = [0.1, -0.2, 0.3];
    let particles = ball(centre, 20.0 * R);
    assert!(
        particles.len() > 3000 && particles.len() < 6000,
        "{}",
        particles.len()
    );
    let settings = SurfaceSettings::new(R, 4.0 * R);
    let mesh = reconstruct("ball", &particles, &[], &settings)?;
    assert!(
        mesh.triangles.len() > 1000,
        "{} triangles",
        mesh.triangles.len()
    );
    assert!(mesh.is_closed(), "the surface has open or doubled edges");

    let radius = equivalent_radius(particles.len());
    let distances: Vec<f64> = mesh.vertices.iter().map(|&v| distance(v, centre)).collect();
    let (min, max) = distances
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), &d| {
            (lo.min(d), hi.max(d))
        });
    println!(
        "{} particles, {} vertices at {min:.5} to {max:.5} m from the centre; sphere radius {radius:.5} m",
        particles.len(),
        mesh.vertices.len()
    );
    // Every vertex within one particle radius of the sphere.
    for (v, d) in mesh.vertices.iter().zip(&distances) {
        assert!(
            (d - radius).abs() < R,
            "vertex {v:?} at {d} m, sphere {radius} m"
        );
    }

    // The volume by the divergence theorem within 5% of the sphere's, and positive: the
    // triangles face outwards.
    let volume = mesh.enclosed_volume();
    let sphere = 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3);
    println!(
        "enclosed volume {volume:.4e} m^3, sphere {sphere:.4e} m^3 ({:+.2}%)",
        100.0 * (volume / sphere - 1.0)
    );
    assert!(
        (volume / sphere - 1.0).abs() < 0.05,
        "volume {volume}, sphere {sphere}"
    );

    // Normals point outwards: every one away from the centre, and on average within a few
    // degrees of the radial direction (the lattice ball's surface is terraced, so single
    // normals lean by up to 45 degrees).
    let mut mean_cos = 0.0;
    for (v, n) in mesh.vertices.iter().zip(&mesh.normals) {
        let out = [v[0] - centre[0], v[1] - centre[1], v[2] - centre[2]];
        let cos = (out[0] * n[0] + out[1] * n[1] + out[2] * n[2]) / distance(*v, centre);
        assert!(cos > 0.0, "normal {n:?} at {v:?} points inwards");
        mean_cos += cos / mesh.vertices.len() as f64;
    }
    println!("mean cosine between normal and radius {mean_cos:.4}");
    assert!(mean_cos > 0.95, "mean cosine {mean_cos}");
    Ok(())
}

#[test]
fn linear_fields_are_reproduced_at_the_vertices() -> Result<(), SurfaceError> {
    let centre = [0.0, 0.0, 0.0];
    let particles = ball(centre, 8.0 * R);
    // A temperature rising along x and a field varying along all three axes.
    let temperature: Vec<f64> = particles.iter().map(|p| 20.0 + 500.0 * p[0]).collect();
    let mixed: Vec<f64> = particles
        .iter()
        .map(|p| 1.0 - 3.0 * p[0] + 2.0 * p[1] + 7.0 * p[2])
        .collect();
    let constant = vec![4.5; particles.len()];
    let fields = [
        ("temperature", temperature.as_slice()),
        ("mixed", mixed.as_slice()),
        ("constant", constant.as_slice()),
    ];
    let mesh = reconstruct(
        "ball",
        &particles,
        &fields,
        &SurfaceSettings::new(R, 4.0 * R),
    )?;
    assert_eq!(mesh.fields.len(), 3);
    let t = mesh.field("temperature").unwrap();
    let m = mesh.field("mixed").unwrap();
    let c = mesh.field("constant").unwrap();
    let mut worst = [0.0f64; 3];
    for (k, v) in mesh.vertices.iter().enumerate() {
        worst[0] = worst[0].max((t[k] - (20.0 + 500.0 * v[0])).abs());
        worst[1] = worst[1].max((m[k] - (1.0 - 3.0 * v[0] + 2.0 * v[1] + 7.0 * v[2])).abs());
        worst[2] = worst[2].max((c[k] - 4.5).abs());
    }
    println!(
        "largest errors: temperature {:.2e}, mixed {:.2e}, constant {:.2e}",
        worst[0], worst[1], worst[2]
    );
    // Exact up to round-off: the fit is linear.
    assert!(worst[0] < 1e-9, "temperature off by {}", worst[0]);
    assert!(worst[1] < 1e-9, "mixed off by {}", worst[1]);
    assert!(worst[2] < 1e-12, "constant off by {}", worst[2]);
    Ok(())
}
