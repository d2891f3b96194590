//! The thesis's experiments E1-E3 (docs/EXPERIMENTS.md) at reduced resolution: each scene's
//! claim as an assertion, from the per-material statistics of the rheology stage and the
//! particle positions.

use sph_sim::scenes::thesis::{
    self, BLOCK_EDGE, COLUMN_GAP, COLUMN_WIDTH, PAIR_BOX_LENGTH, SPHERE_CENTRES, SPHERE_RADIUS,
    THICKENING, THINNING,
};
use sph_sim::{Real, Scene, Simulation};

/// Index of the material called `name`.
fn material(scene: &Scene, name: &str) -> usize {
    scene
        .materials
        .iter()
        .position(|m| m.name == name)
        .expect("material")
}

/// Mean viscosity of each material after every step: `(time, [thinning, thickening])`.
struct History {
    samples: Vec<(Real, [Real; 2])>,
}

impl History {
    fn mean_between(&self, t0: Real, t1: Real, k: usize) -> Real {
        let window: Vec<Real> = self
            .samples
            .iter()
            .filter(|(t, _)| (t0..=t1).contains(t))
            .map(|(_, v)| v[k])
            .collect();
        assert!(!window.is_empty(), "no sample in [{t0}, {t1}]");
        window.iter().sum::<Real>() / window.len() as Real
    }

    fn extreme_between(&self, t0: Real, t1: Real, k: usize, largest: bool) -> Real {
        self.samples
            .iter()
            .filter(|(t, _)| (t0..=t1).contains(t))
            .map(|(_, v)| v[k])
            .fold(if largest { Real::MIN } else { Real::MAX }, |a, b| {
                if largest { a.max(b) } else { a.min(b) }
            })
    }
}

/// Runs `sim` to `t_end`, recording the mean viscosity per material; `probe` sees the
/// simulation after every step.
fn run(sim: &mut Simulation, t_end: Real, mut probe: impl FnMut(&Simulation)) -> History {
    let scene = sim.scene().clone();
    let (thin, thick) = (material(&scene, THINNING), material(&scene, THICKENING));
    let mut samples = Vec::new();
    while sim.time() < t_end {
        let m = sim.step().expect("stable").materials.clone();
        let nu = |k: usize| m.get(k).map_or(Real::NAN, |s| s.mean_viscosity);
        samples.push((sim.time(), [nu(thin), nu(thick)]));
        probe(sim);
    }
    History { samples }
}

/// Footprint of a material on the floor: the area of the x-z extent of its particles in the
/// lowest `layer` metres.
fn footprint(sim: &Simulation, k: usize, layer: Real) -> Real {
    let f = sim.fluid();
    let (mut lo, mut hi) = ([Real::MAX; 2], [Real::MIN; 2]);
    for i in 0..f.len() {
        let p = f.position[i];
        if f.material[i] as usize == k && p.y < layer {
            lo = [lo[0].min(p.x), lo[1].min(p.z)];
            hi = [hi[0].max(p.x), hi[1].max(p.z)];
        }
    }
    ((hi[0] - lo[0]).max(0.0)) * ((hi[1] - lo[1]).max(0.0))
}

/// E1 at 6 particles per edge: in free fall each block keeps its viscosity at rest (the
/// thinning block its upper plateau, the thickening block its lower one); within 0.3 s of
/// impact the thinning block's mean viscosity drops by more than a third of the range and the
/// thickening block's rises by as much. The run goes on for the scene's time on the floor
/// (`thesis::time_on_the_floor`: 5 s in variant A, 8 s in variant B), by the end of which the
/// thickening block, its shear died down (its mean viscosity over the last second below the
/// thinning block's by more than half the range), has the larger footprint by more than 5%:
/// the thesis's later claim.
fn falling_blocks(drop: Real, low: Real, high: Real, settled_in_free_fall: bool) {
    let per_edge = 6;
    let scene = thesis::falling_blocks("falling-blocks", drop, low, high, per_edge);
    let impact = (2.0 * drop / 9.81).sqrt();
    let mut sim = Simulation::new(&scene).expect("valid scene");
    let t_end = scene.end_time;
    let history = run(&mut sim, t_end, |_| {});
    let before = |k| history.mean_between(0.0, 0.9 * impact, k);
    let after_low = history.extreme_between(impact, impact + 0.3, 0, false);
    let after_high = history.extreme_between(impact, impact + 0.3, 1, true);
    let dx = BLOCK_EDGE / per_edge as Real;
    let (thin_area, thick_area) = (footprint(&sim, 0, 2.0 * dx), footprint(&sim, 1, 2.0 * dx));
    let last_second = |k| history.mean_between(t_end - 1.0, t_end, k);
    println!(
        "E1, drop {drop} m: mean viscosity before impact thinning {:.2}, thickening {:.2}; \
         within 0.3 s of impact thinning down to {after_low:.2}, thickening up to \
         {after_high:.2}; over the last second thinning {:.2}, thickening {:.2}; footprints \
         at t = {t_end:.2} s {thin_area:.3} / {thick_area:.3} m^2",
        before(0),
        before(1),
        last_second(0),
        last_second(1),
    );
    let range = high - low;
    if settled_in_free_fall {
        assert!(
            (before(0) - high).abs() < 0.02 * range,
            "thinning block at rest: {}",
            before(0)
        );
        assert!(
            (before(1) - low).abs() < 0.02 * range,
            "thickening block at rest: {}",
            before(1)
        );
    }
    assert!(
        after_low < high - range / 3.0,
        "the thinning block must thin on impact: {after_low}"
    );
    assert!(
        after_high > low + range / 3.0,
        "the thickening block must thicken on impact: {after_high}"
    );
    assert!(
        last_second(1) < last_second(0) - range / 2.0,
        "the thickening block's shear must die down: {} against {}",
        last_second(1),
        last_second(0)
    );
    assert!(
        thick_area > 1.05 * thin_area,
        "the thickening block must end flatter: footprints {thin_area} / {thick_area}"
    );
}

#[test]
fn e1_falling_blocks_variant_a() {
    falling_blocks(5.0, 10.0, 25.0, true);
}

#[test]
fn e1_falling_blocks_variant_b() {
    // The 0.14 s fall is shorter than the blocks' start-up (the first pressure solves shear
    // them at the rates where the viscosity switches), so the viscosity in free fall is not
    // asserted; the impact and the late claim are.
    falling_blocks(0.1, 1.0, 16.0, false);
}

/// E2 at 6 particles across a column: after the columns land, the thinning fluid's front runs
/// further towards the middle than the thickening fluid's (distances from the columns' inner
/// faces).
#[test]
fn e2_dam_break_pair_thinning_runs_first() {
    let scene = thesis::dam_break_pair(5.0, 6);
    let (w, g, length) = (COLUMN_WIDTH, COLUMN_GAP, PAIR_BOX_LENGTH);
    let mut sim = Simulation::new(&scene).expect("valid scene");
    let impact = (2.0 * 5.0 / 9.81 as Real).sqrt();
    let (thin, thick) = (material(&scene, THINNING), material(&scene, THICKENING));
    let mut fronts = Vec::new();
    let history = run(&mut sim, scene.end_time, |s| {
        let f = s.fluid();
        let (mut a, mut b): (Real, Real) = (Real::MIN, Real::MIN);
        for i in 0..f.len() {
            let k = f.material[i] as usize;
            if k == thin {
                a = a.max(f.position[i].x - (g + w));
            } else if k == thick {
                b = b.max((length - g - w) - f.position[i].x);
            }
        }
        fronts.push((s.time(), a, b));
    });
    let at = |t: Real| fronts.iter().find(|f| f.0 >= t).copied().expect("sample");
    for dt in [0.1, 0.2, 0.4, 0.8, 1.2, 1.6] {
        let (t, a, b) = at(impact + dt);
        println!("E2: t = {t:.2} s: thinning front {a:.3} m, thickening front {b:.3} m");
    }
    let (_, a, b) = at(impact + 0.3);
    println!(
        "E2: mean viscosity 0.3 s after impact thinning {:.2}, thickening {:.2}",
        history.mean_between(impact, impact + 0.3, 0),
        history.mean_between(impact, impact + 0.3, 1)
    );
    assert!(
        a > b,
        "the thinning fluid must run ahead early: {a} against {b}"
    );
}

/// E3 at 6 particles across a column: while the fluid runs over the spheres, the thinning
/// fluid stays thin and the thickening fluid stays thick (mean viscosity of the particles
/// within 2 particle spacings of each sphere's surface).
#[test]
fn e3_column_sphere_keeps_its_viscosity_in_contact() {
    let per_width = 6;
    let scene = thesis::column_sphere(per_width);
    let dx = 0.4 / per_width as Real;
    let mut sim = Simulation::new(&scene).expect("valid scene");
    let mut contact: Vec<(Real, [Real; 2])> = Vec::new();
    run(&mut sim, scene.end_time, |s| {
        let f = s.fluid();
        let mut sums = [(0.0, 0); 2];
        for i in 0..f.len() {
            let k = f.material[i] as usize;
            let c = SPHERE_CENTRES[k.min(1)];
            let d = (f.position[i] - sph_sim::Vector::new(c[0], c[1], c[2])).length();
            if d < SPHERE_RADIUS + 2.0 * dx {
                sums[k.min(1)].0 += f.viscosity[i];
                sums[k.min(1)].1 += 1;
            }
        }
        if sums[0].1 > 0 && sums[1].1 > 0 {
            contact.push((
                s.time(),
                [sums[0].0 / sums[0].1 as Real, sums[1].0 / sums[1].1 as Real],
            ));
        }
    });
    assert!(!contact.is_empty(), "no contact");
    let n = contact.len() as Real;
    let mean = |k: usize| contact.iter().map(|c| c.1[k]).sum::<Real>() / n;
    println!(
        "E3: contact from t = {:.2} s: mean viscosity of the fluid at the spheres thinning \
         {:.2}, thickening {:.2} m^2/s",
        contact[0].0,
        mean(0),
        mean(1)
    );
    assert!(
        mean(0) < 22.5,
        "the thinning fluid must stay thin: {}",
        mean(0)
    );
    assert!(
        mean(1) > 22.5,
        "the thickening fluid must stay thick: {}",
        mean(1)
    );
}
