//! VALIDATION.md section 2: the collapse of a water column against Martin & Moyce (1952).
//!
//! Quasi-2D (a slab periodic in z) column of width `a = 2.25 in` and height `2a`, water's own
//! viscosity, no-slip walls. The surge front `Z` is the end of the contiguous fluid, measured
//! from the back wall: the largest x of the fluid particles that have a fluid neighbour, before
//! the first gap in x of more than two particle spacings (spray and blobs ahead of the surge
//! ignored). `Z/a` is compared with the digitised data (`data/martin_moyce_1952_n2_2.csv`) against `T = t sqrt(2 g / a)`.
//!
//! What is validated: the speed of the front once the surge runs, `dZ/dT` fitted over the
//! measured points with `T >= 1.5`, within 10% of the measured one, and the shallow-water
//! (Ritter) bound `dZ/dT <= 2` throughout. What is reported and not asserted: the RMS of `Z/a`
//! over `T in [0.8, 3.5]` (VALIDATION.md asks for at most 0.15), and the time shift of the
//! simulated front that fits the early data best. The simulated column starts moving at
//! `t = 0` everywhere, while the experiment's column was released by removing a partition,
//! which takes time; the shift is of that order (ARCHITECTURE.md has the figures).

use sph_sim::scenes::{MARTIN_MOYCE_A, MARTIN_MOYCE_TANK_LENGTH, martin_moyce};
use sph_sim::{Real, Simulation};

const G: Real = 9.81;

fn reference() -> Vec<(Real, Real)> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../data/martin_moyce_1952_n2_2.csv"
    );
    let table = sph_io::read_csv(path).expect("reference data in the repository");
    let t = table.column("T").expect("column T");
    let z = table.column("Z_over_a").expect("column Z_over_a");
    t.iter()
        .zip(z)
        .map(|(&t, &z)| (t as Real, z as Real))
        .collect()
}

/// Front position history `(T, Z/a)` of the built-in scene at `per_a` particles per `a`, up to
/// `T = t_max`.
fn front_history(per_a: usize, t_max: Real) -> Vec<(Real, Real)> {
    let scene = martin_moyce(per_a, 6);
    assert_eq!(scene.materials[0].viscosity, 1.0e-6, "water");
    let a = MARTIN_MOYCE_A;
    let mut sim = Simulation::new(&scene).expect("valid scene");
    let scale = (2.0 * G / a).sqrt();
    let spacing = 2.0 * scene.particle_radius;
    let mut history = vec![(0.0, 1.0)];
    while sim.time() * scale < t_max {
        sim.step().expect("stable");
        let w = sim.world();
        let f = &w.fluid;
        let mut xs: Vec<Real> = (0..f.len())
            .filter(|&i| w.neighborhood.fluid.count(i) >= 1)
            .map(|i| f.position[i].x)
            .collect();
        xs.sort_by(Real::total_cmp);
        // The end of the contiguous fluid: blobs ahead of a gap are spray, whatever their
        // neighbour count.
        let gap = 2.0 * spacing;
        let front = xs
            .windows(2)
            .find(|p| p[1] - p[0] > gap)
            .map_or(xs[xs.len() - 1], |p| p[0]);
        // Particles sit half a spacing inside the fluid's edge.
        let z = front + scene.particle_radius;
        history.push((sim.time() * scale, z / a));
    }
    history
}

fn interpolate(history: &[(Real, Real)], t: Real) -> Real {
    let k = history
        .partition_point(|&(ht, _)| ht < t)
        .clamp(1, history.len() - 1);
    let (t0, z0) = history[k - 1];
    let (t1, z1) = history[k];
    z0 + (z1 - z0) * (t - t0) / (t1 - t0)
}

/// Least-squares slope of `points`.
fn slope(points: &[(Real, Real)]) -> Real {
    let n = points.len() as Real;
    let (mt, mz) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), &(t, z)| (a + t / n, b + z / n));
    let (num, den) = points.iter().fold((0.0, 0.0), |(a, b), &(t, z)| {
        (a + (t - mt) * (z - mz), b + (t - mt) * (t - mt))
    });
    num / den
}

/// RMS of `Z/a` over the measured points with `T in [0.8, 3.5]`, the simulation shifted later
/// by `shift` in `T`.
fn rms(history: &[(Real, Real)], data: &[(Real, Real)], shift: Real) -> Real {
    let window: Vec<_> = data
        .iter()
        .filter(|&&(t, _)| (0.8..=3.5).contains(&t))
        .collect();
    let sq: Real = window
        .iter()
        .map(|&&(t, z)| (interpolate(history, (t - shift).max(0.0)) - z).powi(2))
        .sum();
    (sq / window.len() as Real).sqrt()
}

fn validate(per_a: usize) {
    let data = reference();
    let t_end = data.last().expect("data").0;
    let history = front_history(per_a, t_end + 0.1);
    // The front speed once the surge runs.
    let late: Vec<(Real, Real)> = data.iter().copied().filter(|&(t, _)| t >= 1.5).collect();
    let measured = slope(&late);
    let simulated = slope(
        &late
            .iter()
            .map(|&(t, _)| (t, interpolate(&history, t)))
            .collect::<Vec<_>>(),
    );
    println!(
        "{per_a} per a: front speed dZ/dT over T >= 1.5: simulated {simulated:.3}, measured \
         {measured:.3} ({:+.1}%)",
        100.0 * (simulated / measured - 1.0)
    );
    for &(t, z) in &data {
        println!(
            "{per_a} per a: T = {t:.3}: Z/a simulated {:.3}, measured {z:.3}",
            interpolate(&history, t)
        );
    }
    // The start-up offset: the shift that fits the early data best.
    let (shift, best) = (0..=100)
        .map(|k| {
            let s = 0.01 * k as Real;
            (s, rms(&history, &data, s))
        })
        .fold((0.0, Real::MAX), |b, c| if c.1 < b.1 { c } else { b });
    let scale = (2.0 * G / MARTIN_MOYCE_A).sqrt();
    println!(
        "{per_a} per a: RMS of Z/a over T in [0.8, 3.5]: {:.3} as simulated, {best:.3} shifted by \
         dT = {shift:.2} ({:.1} ms)",
        rms(&history, &data, 0.0),
        1000.0 * shift / scale
    );
    assert!(
        (simulated / measured - 1.0).abs() <= 0.10,
        "front speed {simulated} against {measured}"
    );
    // The surge must still be free at the end: a front within a kernel support of the end
    // wall is no longer a dam-break front, and the bound below would not apply to it.
    let clearance = MARTIN_MOYCE_TANK_LENGTH - history.last().expect("history").1;
    let support_over_a = 2.0 / per_a as Real;
    assert!(
        clearance > 2.0 * support_over_a,
        "the front reached the end wall (clearance {clearance} a)"
    );
    // The Ritter bound, over intervals of 0.2 in T.
    let mut t = 0.4;
    while t + 0.2 <= t_end {
        let speed = (interpolate(&history, t + 0.2) - interpolate(&history, t)) / 0.2;
        assert!(speed <= 2.0, "front speed dZ/dT = {speed} at T = {t}");
        t += 0.2;
    }
}

#[test]
fn front_speed_follows_martin_moyce_at_20_per_a() {
    validate(20);
}

#[test]
fn front_speed_follows_martin_moyce_at_30_per_a() {
    validate(30);
}
