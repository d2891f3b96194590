//! Container walls: boxes of any size hold the fluid, and the wall coupling keeps the density
//! the pressure solver aims at.

use proptest::prelude::*;
use sph_sim::scene::{Boundary, Scene};
use sph_sim::{Material, Real, Simulation};

/// A sealed box of any size with a block of water thrown at its far corner.
fn splash(size: [Real; 3], offset: [Real; 3], r: Real) -> Scene {
    let min = offset;
    let max = [
        offset[0] + size[0],
        offset[1] + size[1],
        offset[2] + size[2],
    ];
    let block_max = [
        min[0] + 0.45 * size[0],
        min[1] + 0.6 * size[1],
        min[2] + 0.5 * size[2],
    ];
    Scene::builder("sealed-splash")
        .particle_radius(r)
        .material(Material::water())
        .fluid(sph_sim::scene::FluidBlock {
            material: "water".into(),
            shape: sph_sim::scene::FluidShape::Box {
                min,
                max: block_max,
            },
            velocity: [2.0, 1.0, 1.5],
            packing: Default::default(),
        })
        .boundary(Boundary::Container {
            min,
            max,
            open: Vec::new(),
            moving: Vec::new(),
        })
        .end_time(0.25)
        .build()
        .expect("valid scene")
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 6, .. ProptestConfig::default() })]

    /// Sizes that are not multiples of the particle spacing, at random offsets: not one particle
    /// leaves the box while the water hits the far walls, edges and corners.
    #[test]
    fn a_sealed_box_of_any_size_keeps_every_particle(
        sx in 0.161..0.33f64,
        sy in 0.12..0.25f64,
        sz in 0.11..0.2f64,
        ox in -1.7..1.7f64,
        oy in -1.7..1.7f64,
        oz in -1.7..1.7f64,
    ) {
        let size = [sx as Real, sy as Real, sz as Real];
        let offset = [ox as Real, oy as Real, oz as Real];
        let scene = splash(size, offset, 0.01);
        let mut sim = Simulation::new(&scene).expect("valid scene");
        let mut corrections = 0;
        sim.run_until(scene.end_time, |sim, _| {
            corrections += sim.last_stats().position_corrections;
            Ok(())
        })
        .expect("stable");
        let outside = sim
            .fluid()
            .position
            .iter()
            .filter(|p| (0..3).any(|a| p[a] < offset[a] || p[a] > offset[a] + size[a]))
            .count();
        prop_assert_eq!(outside, 0, "particles outside the box {:?} at {:?}", size, offset);
    }
}

/// The realised density of the particles next to a wall during an impact against the density
/// the constant-density solve aimed at. A block of water is thrown at the wall `x = 0` at
/// 3 m/s. Wherever the solve leaves pressure on a particle, it has driven the particle's
/// predicted density `rho + dt R(v)` to the rest density; the density summed at the start of
/// the next step, at the advected positions, is the realised one. It differs from the target by
/// the prediction's own error (the step moves the fluid by a third of a spacing here) and by
/// what the average tolerance leaves, in the bulk as at the wall. A coupling that counted the
/// wall's part of the rate twice would leave the particles at the wall under-dense by the
/// wall's share of the compression (of the order of `dt v / dx`, tens of percent here), one
/// that missed it over-dense: the particles at the wall must realise the target as closely as
/// those inside.
#[test]
fn wall_particles_reach_the_target_density_in_an_impact() {
    let r = 0.01;
    let scene = Scene::builder("impact")
        .particle_radius(r)
        .gravity([0.0; 3])
        .material(Material::water())
        .fluid(sph_sim::scene::FluidBlock {
            material: "water".into(),
            shape: sph_sim::scene::FluidShape::Box {
                min: [0.02, 0.0, 0.0],
                max: [0.22, 0.2, 0.2],
            },
            velocity: [-3.0, 0.0, 0.0],
            packing: Default::default(),
        })
        .boundary(Boundary::Container {
            min: [0.0; 3],
            max: [0.5, 0.3, 0.2],
            open: Vec::new(),
            moving: Vec::new(),
        })
        .end_time(0.1)
        .build()
        .expect("valid scene");
    let h = scene.support_radius();
    let mut sim = Simulation::new(&scene).expect("valid scene");
    // Ids of the particles the last solve put under pressure, at the wall and inside.
    let (mut at_wall, mut inside): (Vec<u32>, Vec<u32>) = (Vec::new(), Vec::new());
    let (mut wall_errors, mut inner_errors) = (Vec::new(), Vec::new());
    while sim.time() < 0.04 {
        sim.step().expect("stable");
        let f = sim.fluid();
        for i in 0..f.len() {
            let e = f.density[i] / f.rest_density[i] - 1.0;
            if at_wall.binary_search(&f.id[i]).is_ok() {
                wall_errors.push(e);
            } else if inside.binary_search(&f.id[i]).is_ok() {
                inner_errors.push(e);
            }
        }
        let pressed = |i: usize| f.pressure[i] > 0.0;
        at_wall = (0..f.len())
            .filter(|&i| pressed(i) && f.position[i].x < 2.0 * r)
            .map(|i| f.id[i])
            .collect();
        inside = (0..f.len())
            .filter(|&i| {
                let p = f.position[i];
                pressed(i) && p.x > 2.0 * h && p.y > 2.0 * h && p.y < 0.2 - 2.0 * h
            })
            .map(|i| f.id[i])
            .collect();
        at_wall.sort_unstable();
        inside.sort_unstable();
    }
    let mean = |v: &[Real]| v.iter().sum::<Real>() / v.len().max(1) as Real;
    let (wall, inner) = (mean(&wall_errors), mean(&inner_errors));
    println!(
        "impact at 3 m/s: realised density of the particles under pressure against the rest \
         density: at the wall {wall:+.2e} ({} samples), inside {inner:+.2e} ({} samples)",
        wall_errors.len(),
        inner_errors.len()
    );
    assert!(wall_errors.len() > 1000 && inner_errors.len() > 1000);
    assert!(
        (wall - inner).abs() <= 5.0e-3,
        "the wall realises its target differently: {wall} against {inner} inside"
    );
}
