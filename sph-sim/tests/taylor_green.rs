//! VALIDATION.md section 5: the decaying Taylor-Green vortex, viscosity without walls.
//!
//! A fully periodic cell of side `L` in x and y, six spacings thick in z, starts with
//! `u = -U cos(2 pi x/L) sin(2 pi y/L)`, `v = U sin(2 pi x/L) cos(2 pi y/L)`, whose largest
//! speed decays as `exp(-8 pi^2 nu t / L^2)`. The measured amplitude is the least-squares fit
//! of the particles' velocities to the vortex's shape at their current positions (the largest
//! speed of the fitted field): the largest speed of single particles depends on where
//! particles happen to sit relative to the vortex's maxima, which moves it by a few percent
//! as they travel. The decay rate, the slope of its logarithm over one decay time after a
//! tenth of it, must be within 2% of the exact one.
//!
//! Validated, with the support radius at 3 spacings: `Re = U L / nu = 10` for DFSPH and WCSPH
//! from the particle lattice, and `Re = 100` for WCSPH with the transport velocity
//! (`pressure.transport_velocity`) from particles packed beforehand (below), at two or three
//! resolutions each, with the observed order. Not validated, and stated in docs/VALIDATION.md
//! and ARCHITECTURE.md ("Known limitations"): the default support of 2 spacings (+6.7% at 20
//! per period at `Re = 10`), DFSPH at `Re = 100` (unstable), and `Re = 100` from the lattice.
//! All come from the lattice deforming in the vortex's straining flow.
//!
//! The packed start of the `Re = 100` case is the scene's own settling phase (`settle` with a
//! `damping_time` of 0, as a user's scene would ask for it): the lattice is jittered by up to
//! 5% of a spacing each way and left to the transport shift alone, with the velocities set to
//! zero after every step, for the time sound takes to cross 120 spacings (300 steps of
//! `0.4 dx / c_s`), which spreads the particles evenly without a lattice's directions. From the
//! lattice itself the vortex strains the lattice until its rows give way, a rearrangement that
//! costs up to 28% of the amplitude within the first fifth of a decay time (+5.8%, +19% and
//! +0.9% decay-rate error at 20, 30 and 40 per period).

use sph_sim::analytic::{taylor_green_decay_rate, taylor_green_velocity};
use sph_sim::scene::{PressureConfig, Scene, SettleConfig, TransportVelocityConfig};
use sph_sim::{Material, Observer, Real, SimError, Simulation, StepStats, Vector};

/// Side of the periodic cell (m).
const L: Real = 1.0e-3;
/// Kinematic viscosity (m^2/s).
const NU: Real = 1.0e-6;
/// Support radius in particle spacings.
const SUPPORT: Real = 3.0;
/// Length of the packing, in spacings that sound crosses in that time.
const PACK_CROSSINGS: Real = 120.0;

/// The cell at `n` particles per period, and its amplitude `U`. With `transport`, WCSPH carries
/// the particles with the transport velocity, and the scene packs them before the run.
fn cell(n: usize, reynolds: Real, wcsph: bool, transport: bool) -> (Scene, Real) {
    let dx = L / n as Real;
    // The periodic z length must hold twice the support.
    let thickness = 2.0 * SUPPORT * dx;
    let u0 = reynolds * NU / L;
    let mut scene = Scene::builder("taylor-green")
        .particle_radius(0.5 * dx)
        .kernel(sph_kernels::KernelChoice::WendlandC2, SUPPORT)
        .gravity([0.0; 3])
        .periodic([0.0; 3], [L, L, thickness], [true, true, true])
        .material(Material::newtonian("water", 1000.0, NU))
        .fluid_box("water", [0.0; 3], [L, L, thickness])
        .end_time(1.0)
        .max_speed(100.0 * u0)
        .build()
        .expect("valid scene");
    if wcsph {
        scene.pressure = PressureConfig::wcsph(10.0 * u0);
    }
    if let (
        true,
        PressureConfig::Wcsph {
            transport_velocity, ..
        },
    ) = (transport, &mut scene.pressure)
    {
        *transport_velocity = Some(TransportVelocityConfig::default());
        scene.settle = Some(SettleConfig {
            duration: PACK_CROSSINGS * dx / (10.0 * u0),
            damping_time: 0.0,
            jitter: 0.05,
            viscosity: None,
        });
    }
    (scene, u0)
}

/// The amplitude of the vortex that fits the particles' velocities best (m/s).
fn fitted_amplitude(sim: &Simulation) -> Real {
    let f = sim.fluid();
    let (mut num, mut den) = (0.0, 0.0);
    for (x, v) in f.position.iter().zip(&f.velocity) {
        let [u, w, _] = taylor_green_velocity(x.x, x.y, 0.0, L, 1.0, NU);
        num += v.x * u + v.y * w;
        den += u * u + w * w;
    }
    num / den
}

/// The measured decay rate over one decay time, and the exact one (1/s). With `transport`,
/// WCSPH carries the particles with the transport velocity, from a packed start.
fn decay_rate(n: usize, reynolds: Real, wcsph: bool, transport: bool) -> (Real, Real) {
    let (scene, u0) = cell(n, reynolds, wcsph, transport);
    let mut sim = Simulation::new(&scene).expect("valid scene and packing");
    let start = sim.time();
    {
        let f = &mut sim.world_mut().fluid;
        for i in 0..f.len() {
            let [u, v, w] = taylor_green_velocity(f.position[i].x, f.position[i].y, 0.0, L, u0, NU);
            f.velocity[i] = Vector::new(u, v, w);
        }
    }
    let exact = taylor_green_decay_rate(L, NU);
    let tau = 1.0 / exact;
    // Sampled after every step (the scene's frames are longer than the run).
    struct Samples {
        start: Real,
        from: Real,
        points: Vec<(Real, Real)>,
    }
    impl Observer for Samples {
        fn on_step(&mut self, sim: &Simulation, _: &StepStats) -> Result<(), SimError> {
            let t = sim.time() - self.start;
            if t >= self.from {
                self.points.push((t, fitted_amplitude(sim).ln()));
            }
            Ok(())
        }
    }
    let mut observer = Samples {
        start,
        from: 0.1 * tau,
        points: Vec::new(),
    };
    sim.run(start + tau, &mut observer).expect("stable");
    let samples = observer.points;
    assert!(samples.len() >= 10, "only {} samples", samples.len());
    // Least-squares slope of ln(amplitude) against t.
    let k = samples.len() as Real;
    let (st, sl) = samples
        .iter()
        .fold((0.0, 0.0), |(a, b), &(t, l)| (a + t, b + l));
    let (mt, ml) = (st / k, sl / k);
    let (num, den) = samples.iter().fold((0.0, 0.0), |(a, b), &(t, l)| {
        (a + (t - mt) * (l - ml), b + (t - mt) * (t - mt))
    });
    (-num / den, exact)
}

/// Asserts the decay rate at each resolution within 2%, and the error falling with resolution.
fn check(reynolds: Real, wcsph: bool, transport: bool, resolutions: &[usize]) {
    let solver = match (wcsph, transport) {
        (false, _) => "DFSPH",
        (true, false) => "WCSPH",
        (true, true) => "WCSPH with the transport velocity",
    };
    let mut errors = Vec::new();
    for &n in resolutions {
        let (rate, exact) = decay_rate(n, reynolds, wcsph, transport);
        let error = rate / exact - 1.0;
        println!(
            "Taylor-Green Re = {reynolds} {solver} {n} per period: decay rate {rate:.3} 1/s, \
             exact {exact:.3} 1/s, error {:.2}%",
            100.0 * error
        );
        assert!(
            error.abs() <= 0.02,
            "decay rate error {error} at {n} per period"
        );
        errors.push((n, error.abs()));
    }
    for pair in errors.windows(2) {
        let ((n0, e0), (n1, e1)) = (pair[0], pair[1]);
        println!(
            "Taylor-Green Re = {reynolds} {solver}: observed order {:.2} from {n0} to {n1}",
            (e0 / e1).ln() / (n1 as Real / n0 as Real).ln()
        );
        assert!(e1 < e0, "the error does not fall: {errors:?}");
    }
}

#[test]
fn taylor_green_re10_dfsph() {
    check(10.0, false, false, &[20, 30, 40]);
}

#[test]
fn taylor_green_re10_wcsph() {
    check(10.0, true, false, &[30, 40]);
}

#[test]
fn taylor_green_re100_wcsph_transport_velocity() {
    check(100.0, true, true, &[20, 30, 40]);
}
