//! VALIDATION.md section 1: water at rest. Reference `p(y) = rho0 g (H - y)`, floor force equal
//! to the weight, and a fluid at rest that stays at rest.
//!
//! The built-in `hydrostatic` scene: a column 0.4 m deep over a 0.2 x 0.2 m floor, periodic
//! sideways (an infinitely wide tank) or closed by four side walls, gravity ramped up over 0.3 s
//! and a viscosity of 0.01 m^2/s. The runs last 10 s: a mode that grows from round-off needs
//! seconds to show. They step as `sph run` does (`Simulation::run`, at the scene's 20 frames
//! per second), so that the steps shortened to land on a frame are measured too. Pressures and
//! the floor force are averaged over the last 0.2 s of the run; pressures are read through the
//! SPH interpolant `sum_j V_j p_j W_ij / sum_j V_j W_ij`.
//!
//! In every run, DFSPH and WCSPH, the residual speed is asserted below `1e-3 sqrt(g H)` in
//! every second from 1 s on, and neither the largest speed nor the kinetic energy growing. The
//! tanks with a free surface start from the scene's settled particles (`settle`: 16 s before
//! `t = 0` with the run's own solver, jittered sideways, damped, at 0.001 m^2/s): the lattice
//! is not a rest state at a free surface, its top layer sits on the layer below and gives way
//! once perturbed, stirring a lattice-started tank at up to about 1.6e-2 m/s for seconds
//! (ARCHITECTURE.md, "Known limitations", has the analysis and the measurements). With DFSPH
//! they run the scene's own solver settings, 0.001% density and 0.01% divergence error, ten
//! times below the defaults: at the defaults the largest speed at rest is the level at which
//! the constant-density solve stops, a cycle that holds from second to second, and whether its
//! last two seconds come out above its first is a matter of its phase (VALIDATION.md 1a has
//! the figures). The filled boxes have no free surface, start from the lattice and run the
//! solvers' defaults.

use sph_kernels::{Kernel, KernelChoice, KernelVisitor};
use sph_sim::scene::{Boundary, PressureConfig, Scene, SettleConfig};
use sph_sim::{Observer, Real, SimError, Simulation, StepStats, Vector, scenes};

const G: Real = 9.81;
const DEPTH: Real = 0.4;
const R: Real = 0.01;

/// What a run measured.
struct Outcome {
    interior_density_error: Real,
    pressure_l2: Real,
    /// The relative L2 error of the pressure with the mean of the interior taken out of both
    /// it and the reference: for a sealed box, whose pressure level is free.
    pressure_shape_l2: Real,
    floor_force_ratio: Real,
    /// Largest particle speed in each whole second of the run (from 1 s on).
    speed_per_second: Vec<Real>,
    /// Largest speed over the last two seconds.
    final_speed: Real,
    /// Largest kinetic energy of the fluid in each whole second of the run (from 1 s on).
    energy_per_second: Vec<Real>,
    escaped: usize,
    mean_pressure_iterations: Real,
}

/// The SPH interpolant `sum_j V_j f_j W_ij / sum_j V_j W_ij` at every particle, with the
/// scene's kernel.
struct Interpolant<'a> {
    positions: &'a [Vector],
    volumes: &'a [Real],
    values: &'a [Real],
    periodicity: sph_neighbors::Periodicity,
}

impl KernelVisitor for Interpolant<'_> {
    type Output = Vec<Real>;
    fn visit<K: Kernel>(self, kernel: K) -> Vec<Real> {
        let h = kernel.support_radius();
        let lists = sph_neighbors::self_neighbors(self.positions, h, &self.periodicity).unwrap();
        (0..self.positions.len())
            .map(|i| {
                let w0 = self.volumes[i] * kernel.self_value();
                let (mut num, mut den) = (w0 * self.values[i], w0);
                for &j in lists.neighbors(i) {
                    let j = j as usize;
                    let x = self
                        .periodicity
                        .separation(self.positions[i], self.positions[j]);
                    let w = self.volumes[j] * kernel.value_at(x);
                    num += w * self.values[j];
                    den += w;
                }
                num / den
            })
            .collect()
    }
}

fn tank(closed: bool) -> Scene {
    // The built-in scene is the validated configuration; check that it still is.
    let mut scene: Scene = scenes::hydrostatic(R, DEPTH);
    assert_eq!(scene.materials[0].viscosity, 0.01);
    assert_eq!(scene.gravity_ramp, 0.3);
    assert_eq!(
        scene.settle,
        Some(SettleConfig {
            viscosity: Some(0.001),
            ..SettleConfig::new(16.0)
        })
    );
    assert_eq!(
        scene.pressure,
        PressureConfig::dfsph_with_tolerances(1e-5, 1e-4)
    );
    assert_eq!(scene.kernel, KernelChoice::default());
    assert_eq!(
        scene.periodic.as_ref().map(|p| p.axes),
        Some([true, false, true])
    );
    if closed {
        scene.periodic = None;
    }
    scene
}

/// What the steps of a run record, read after every step.
struct Recorder {
    end_time: Real,
    p_sum: Vec<Real>,
    samples: usize,
    floor: Real,
    iterations: usize,
    steps: usize,
    speed_per_second: Vec<Real>,
    window: Real,
    energy_per_second: Vec<Real>,
    energy_window: Real,
}

impl Observer for Recorder {
    fn on_step(&mut self, sim: &Simulation, s: &StepStats) -> Result<(), SimError> {
        self.iterations += s.pressure_iterations;
        self.steps += 1;
        let t = sim.time();
        if t > 1.0 {
            self.window = self.window.max(s.max_speed);
            self.energy_window = self.energy_window.max(s.kinetic_energy);
        }
        if t >= (self.speed_per_second.len() + 2) as Real - 1e-9 {
            self.speed_per_second.push(self.window);
            self.energy_per_second.push(self.energy_window);
            self.window = 0.0;
            self.energy_window = 0.0;
        }
        if t > self.end_time - 0.2 {
            let f = sim.fluid();
            for (id, p) in f.id.iter().zip(&f.pressure) {
                self.p_sum[*id as usize] += p;
            }
            self.floor += -s.boundary_force.y;
            self.samples += 1;
        }
        Ok(())
    }
}

/// Runs the scene as `sph run` does (`Simulation::run`, whose steps land on the scene's frame
/// times) and measures the outcome.
fn run(mut scene: Scene, pressure: PressureConfig, end_time: Real, depth: Real) -> Outcome {
    scene.pressure = pressure;
    let mut sim = Simulation::new(&scene).expect("valid scene");
    let n = sim.fluid().len();
    let mut recorder = Recorder {
        end_time,
        p_sum: vec![0.0; n],
        samples: 0,
        floor: 0.0,
        iterations: 0,
        steps: 0,
        speed_per_second: Vec::new(),
        window: 0.0,
        energy_per_second: Vec::new(),
        energy_window: 0.0,
    };
    sim.run(end_time, &mut recorder).expect("stable");
    let Recorder {
        p_sum,
        samples,
        floor,
        iterations,
        steps,
        speed_per_second,
        energy_per_second,
        ..
    } = recorder;
    let f = sim.fluid();
    let h = scene.support_radius();
    let volumes: Vec<Real> = (0..n).map(|i| f.mass[i] / f.density[i]).collect();
    let mean: Vec<Real> = (0..n)
        .map(|i| p_sum[f.id[i] as usize] / samples as Real)
        .collect();
    let smooth = scene
        .kernel
        .visit(
            h,
            Interpolant {
                positions: &f.position,
                volumes: &volumes,
                values: &mean,
                periodicity: sim.world().neighborhood.periodicity,
            },
        )
        .expect("valid support radius");
    let (mut num, mut den, mut rho, mut count) = (0.0, 0.0, 0.0, 0usize);
    let mut pairs = Vec::new();
    for (i, p) in smooth.iter().enumerate() {
        let y = f.position[i].y;
        if y >= depth - 2.0 * h {
            continue;
        }
        let reference = 1000.0 * G * (depth - y);
        num += (p - reference).powi(2);
        den += reference * reference;
        rho += f.density[i] / f.rest_density[i];
        count += 1;
        pairs.push((*p, reference));
    }
    let mean_p = pairs.iter().map(|(p, _)| p).sum::<Real>() / count as Real;
    let mean_ref = pairs.iter().map(|(_, r)| r).sum::<Real>() / count as Real;
    let (shape_num, shape_den) = pairs.iter().fold((0.0, 0.0), |(n, d), (p, r)| {
        (
            n + (p - mean_p - (r - mean_ref)).powi(2),
            d + (r - mean_ref).powi(2),
        )
    });
    let top = scene
        .boundaries
        .iter()
        .find_map(|b| match b {
            Boundary::Container { max, .. } => Some(max[1]),
            _ => None,
        })
        .expect("a container");
    let escaped = f.position.iter().filter(|p| p.y < 0.0 || p.y > top).count();
    Outcome {
        interior_density_error: (rho / count as Real - 1.0).abs(),
        pressure_l2: (num / den).sqrt(),
        pressure_shape_l2: (shape_num / shape_den).sqrt(),
        floor_force_ratio: floor / samples as Real / (sim.fluid_mass() * G),
        final_speed: speed_per_second[speed_per_second.len().saturating_sub(2)..]
            .iter()
            .copied()
            .fold(0.0, Real::max),
        speed_per_second,
        energy_per_second,
        escaped,
        mean_pressure_iterations: iterations as Real / steps as Real,
    }
}

fn report(name: &str, o: &Outcome) {
    println!(
        "{name}: interior |mean rho/rho0 - 1| = {:.2e}, pressure L2 = {:.4} (level removed: \
         {:.4}), floor/weight = {:.4}, escaped = {}, mean pressure iterations = {:.1}",
        o.interior_density_error,
        o.pressure_l2,
        o.pressure_shape_l2,
        o.floor_force_ratio,
        o.escaped,
        o.mean_pressure_iterations
    );
    let per_second =
        |values: &[Real]| -> Vec<String> { values.iter().map(|v| format!("{v:.2e}")).collect() };
    println!(
        "{name}: largest speed per second from t = 1 s (m/s): {:?}",
        per_second(&o.speed_per_second)
    );
    println!(
        "{name}: largest kinetic energy per second from t = 1 s (J): {:?}",
        per_second(&o.energy_per_second)
    );
    println!(
        "{name}: largest speed over the last two seconds {:.1e} m/s",
        o.final_speed
    );
}

/// The DFSPH tolerances of VALIDATION.md section 1 other than the residual speed (see the
/// module documentation).
fn assert_dfsph_tolerances(o: &Outcome, sealed: bool) {
    assert!(
        o.interior_density_error <= 1e-3,
        "mean density error {}",
        o.interior_density_error
    );
    assert_pressure_floor_containment(o, 0.03, sealed);
}

/// Pressure relative L2 within `l2` (with the level removed in a `sealed` box, whose pressure
/// level is free), floor force within 2% of the weight, no escape.
fn assert_pressure_floor_containment(o: &Outcome, l2: Real, sealed: bool) {
    let measured = if sealed {
        o.pressure_shape_l2
    } else {
        o.pressure_l2
    };
    assert!(measured <= l2, "pressure L2 {measured} (sealed: {sealed})");
    assert!(
        (o.floor_force_ratio - 1.0).abs() <= 0.02,
        "floor force / weight {}",
        o.floor_force_ratio
    );
    assert_eq!(o.escaped, 0);
}

/// The built-in tank run with DFSPH for 10 s, as `sph run hydrostatic` runs it: with the
/// scene's own solver settings, which solve ten times tighter than the defaults (see the
/// module documentation).
fn dfsph_tank(closed: bool) -> Outcome {
    let scene = tank(closed);
    let pressure = scene.pressure.clone();
    run(scene, pressure, 10.0, DEPTH)
}

#[test]
fn dfsph_periodic_tank() {
    let o = dfsph_tank(false);
    report("DFSPH periodic", &o);
    assert_dfsph_tolerances(&o, false);
    assert_at_rest(&o, DEPTH);
}

#[test]
fn dfsph_closed_tank() {
    let o = dfsph_tank(true);
    report("DFSPH closed", &o);
    assert_dfsph_tolerances(&o, false);
    assert_at_rest(&o, DEPTH);
}

/// A closed box completely filled with water: no free surface, so the constraints are
/// two-sided and the pressure level is free. The solver keeps a background pressure
/// `rho0 |g| h` under its least pressure (`DfsphParams::background`) and reports pressures
/// measured from the least, under the lid; the pressure is compared with `rho0 g (H - y)` with
/// the level of both taken out. It stays in the box, carries its weight, matches that pressure
/// and stays at rest for 10 s: below `1e-3 sqrt(g H)` in every second from 1 s on, and no
/// faster in the last two seconds than in the first. (With the least pressure at zero, as
/// before the background, a mode under the lid grew from round-off, from 2.6e-6 m/s at 1.25 s
/// to 3.2e-3 m/s at 5.25 s.)
#[test]
fn dfsph_full_closed_box() {
    let o = run(full_box(), PressureConfig::dfsph(), 10.0, FULL_HEIGHT);
    report("DFSPH full box", &o);
    assert_dfsph_tolerances(&o, true);
    assert_at_rest(&o, FULL_HEIGHT);
}

/// VALIDATION.md's residual speed: below `1e-3 sqrt(g H)` in every whole second from 1 s on,
/// and no faster in the last two seconds than in the first; and a kinetic energy that does
/// not grow either (see [`assert_energy_not_growing`]).
fn assert_at_rest(o: &Outcome, height: Real) {
    assert_below_residual_speed(o, height);
    assert!(
        o.final_speed <= o.speed_per_second[0],
        "residual speed grows: {:?}",
        o.speed_per_second
    );
    assert_energy_not_growing(o);
}

/// The largest speed below `1e-3 sqrt(g H)` in every whole second from 1 s on.
fn assert_below_residual_speed(o: &Outcome, height: Real) {
    let tolerance = 1e-3 * (G * height).sqrt();
    for (second, speed) in o.speed_per_second.iter().enumerate() {
        assert!(
            *speed < tolerance,
            "largest speed {speed} m/s in second {} above {tolerance}",
            second + 1
        );
    }
}

/// A mode that grows, in the whole fluid: the largest kinetic energy of the last two seconds at
/// most that of the second second. The largest speed is one particle's; the energy is every
/// particle's, and a growing mode raises both.
fn assert_energy_not_growing(o: &Outcome) {
    let e = &o.energy_per_second;
    let last = e[e.len().saturating_sub(2)..]
        .iter()
        .copied()
        .fold(0.0, Real::max);
    assert!(last <= e[0], "kinetic energy grows: {e:?}");
}

const FULL_HEIGHT: Real = 0.3;

fn full_box() -> Scene {
    // No free surface: the lattice is at rest as it is, and the test starts from it.
    let mut scene = unsettled(tank(true));
    scene.fluids[0].shape = sph_sim::scene::FluidShape::Box {
        min: [0.0; 3],
        max: [0.2, FULL_HEIGHT, 0.2],
    };
    scene.boundaries = vec![Boundary::Container {
        min: [0.0; 3],
        max: [0.2, FULL_HEIGHT, 0.2],
        open: Vec::new(),
        moving: Vec::new(),
    }];
    scene
}

/// The scene started from the lattice, for the filled boxes: with no free surface the lattice
/// is at rest as it is.
fn unsettled(mut scene: Scene) -> Scene {
    scene.settle = None;
    scene
}

/// The WCSPH tolerances of VALIDATION.md section 1 for speed of sound `c`.
fn assert_wcsph_tolerances(o: &Outcome, c: Real) {
    // Tait: rho/rho0 - 1 ~ p / (rho0 c^2) for small compression; averaged over the interior
    // (y < H - 2h) the expected compression is g (H - mean y) / c^2.
    let h = 4.0 * R;
    let mean_depth = 0.5 * (DEPTH + 2.0 * h);
    let expected = G * mean_depth / (c * c);
    assert!(
        (o.interior_density_error - expected).abs() <= 0.25 * expected,
        "compression {} vs g H / c^2 estimate {expected}",
        o.interior_density_error
    );
    assert_pressure_floor_containment(o, 0.10, false);
}

/// The built-in tank run with WCSPH for 10 s, as `sph run hydrostatic --solver wcsph` runs it:
/// settled for 16 s with WCSPH itself, at its acoustic step. (Started instead from the
/// arrangement DFSPH settles into, the periodic tank breathes: the column starts at the rest
/// density, not at the compression of the state equation, and the settled density's
/// residuals of 1e-4 become pressure waves; its vertical mode then moves at 6.9e-3 m/s in the
/// second second and is still at 3.1e-3 m/s in the tenth, with no side walls to damp it. The
/// settling phase damps it out before `t = 0`.)
fn wcsph_tank(closed: bool) -> (Outcome, Real) {
    let c = 10.0 * (2.0 * G * DEPTH).sqrt();
    (run(tank(closed), PressureConfig::wcsph(c), 10.0, DEPTH), c)
}

#[test]
fn wcsph_periodic_tank() {
    let (o, c) = wcsph_tank(false);
    report("WCSPH periodic", &o);
    assert_wcsph_tolerances(&o, c);
    assert_at_rest(&o, DEPTH);
}

/// The closed tank with WCSPH. It is the one that needs the scene's 16 s of settling: settled
/// for 8 s, one particle of its top layer next to a side wall was still creeping sideways along
/// the surface, its speed rising from 2.2e-4 m/s in the second second to 3.0e-4 m/s in the
/// tenth (and, followed for 30 s, peaking at 3.2e-4 m/s at 12 s) while the kinetic energy fell.
/// Settled for 16 s it falls in every second, from 1.52e-4 to 1.07e-4 m/s.
#[test]
fn wcsph_closed_tank() {
    let (o, c) = wcsph_tank(true);
    report("WCSPH closed", &o);
    assert_wcsph_tolerances(&o, c);
    assert_at_rest(&o, DEPTH);
}

/// The filled box with WCSPH: the state equation's pressure shifted so that its least value is
/// zero (the level is free in a sealed box), with the background `rho0 |g| h` added in the
/// force (`WcsphParams::background`). The mean density is the rest density here, so the
/// compression check of the open tanks does not apply; pressure (level removed), floor force,
/// containment and the rest state do. The mode under the lid that the background removes shows
/// within three seconds: without it the largest speed rose from 7.3e-5 m/s in the second
/// second to 8.7e-4 m/s in the third.
#[test]
fn wcsph_full_closed_box() {
    let c = 10.0 * (2.0 * G * FULL_HEIGHT).sqrt();
    let o = run(full_box(), PressureConfig::wcsph(c), 10.0, FULL_HEIGHT);
    report("WCSPH full box", &o);
    assert_pressure_floor_containment(&o, 0.10, true);
    assert_at_rest(&o, FULL_HEIGHT);
}

/// A step shortened to land on a frame (`Simulation::run`, as `sph run` steps) is not a viscous
/// one: the constant-density solve removes the same share of the density error in it as in the
/// steps around it (the whole error here, where no viscous bound binds). When it counted as a
/// step that a viscous bound had shortened, only part of the error already present was
/// removed, that part fell below the tolerance, the solve stopped after its warm start (half
/// the previous pressure) and the column fell for two steps: the periodic tank from the lattice
/// at 50 frames per second moved at up to 1.85e-2 m/s from 0.35 s to 0.6 s (after its gravity
/// ramp), 6.1e-4 m/s since. Every step of that interval stays below VALIDATION.md's
/// `1e-3 sqrt(g H)`.
#[test]
fn dfsph_tank_holds_still_across_frame_steps() {
    struct Largest {
        from: Real,
        speed: Real,
        landed: usize,
        last_dt: Real,
    }
    impl Observer for Largest {
        fn on_step(&mut self, sim: &Simulation, s: &StepStats) -> Result<(), SimError> {
            if sim.time() > self.from {
                self.speed = self.speed.max(s.max_speed);
                self.landed += usize::from(s.dt < 0.9 * self.last_dt);
            }
            self.last_dt = s.dt;
            Ok(())
        }
    }
    let mut scene = unsettled(tank(false));
    scene.pressure = PressureConfig::dfsph();
    scene.fps = 50.0;
    let mut sim = Simulation::new(&scene).expect("valid scene");
    let mut largest = Largest {
        from: 0.35,
        speed: 0.0,
        landed: 0,
        last_dt: 0.0,
    };
    sim.run(0.6, &mut largest).expect("stable");
    let tolerance = 1e-3 * (G * DEPTH).sqrt();
    println!(
        "DFSPH periodic tank at 50 frames per second: largest speed {:.2e} m/s from 0.35 s \
         to 0.6 s, {} steps shortened to land",
        largest.speed, largest.landed
    );
    assert!(largest.landed >= 10, "{} landing steps", largest.landed);
    assert!(
        largest.speed < tolerance,
        "largest speed {} m/s above {tolerance}",
        largest.speed
    );
}
