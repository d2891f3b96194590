//! Built-in scenes, runnable by name from the command line (`sph run NAME`).

pub mod thesis;

use sph_kernels::KernelChoice;
use sph_kernels::math::Real;

use crate::SceneBuilder;
use crate::scene::{Boundary, Material, PressureConfig, Scene, SettleConfig, TimeStepConfig};

/// Name and one-line description of every built-in scene, the default first.
pub const BUILTIN: [(&str, &str); 8] = [
    (
        "dam-break",
        "3D dam break: a 0.5 x 0.8 x 0.6 m water column collapses in a 1.6 x 1.0 x 0.6 m tank (15k particles, 2 s)",
    ),
    (
        "hydrostatic",
        "water column 0.4 m deep at rest on a floor, periodic sideways (0.2 x 0.2 m): pressure against rho0 g (H - y)",
    ),
    (
        "martin-moyce",
        "quasi-2D column collapse of Martin & Moyce (1952), a = 2.25 in, height 2a, periodic in z, water",
    ),
    (
        "bench-dam-break",
        "benchmark: 32^3 = 32,768 particles (r = 0.0125) in a 2.0 x 1.2 x 0.8 m tank, DFSPH, fixed dt = 2 ms",
    ),
    (
        "falling-blocks",
        "E1 A: shear-thinning and shear-thickening 0.5 m blocks fall 5 m onto a floor (Cross, 10-25 m^2/s; 2k particles, about 4 min)",
    ),
    (
        "falling-blocks-low",
        "E1 B: the blocks of E1 fall 0.1 m (Cross, 1-16 m^2/s; 2k particles, about 2 min)",
    ),
    (
        "dam-break-pair",
        "E2: columns of the two Cross fluids fall 5 m and break towards each other in a closed box (10-25 m^2/s; 2k particles, about 4 min)",
    ),
    (
        "column-sphere",
        "E3: a column of each Cross fluid falls onto a fixed sphere (15-30 m^2/s; 3k particles, about 4 min)",
    ),
];

/// The default scene of `sph run`.
pub const DEFAULT: &str = "dam-break";

/// The built-in scene called `name`.
pub fn builtin(name: &str) -> Option<Scene> {
    Some(match name {
        "dam-break" => dam_break(),
        "hydrostatic" => hydrostatic(0.01, 0.4),
        "martin-moyce" => martin_moyce(20, 6),
        "bench-dam-break" => bench_dam_break(),
        "falling-blocks" => thesis::falling_blocks(
            "falling-blocks",
            5.0,
            10.0,
            25.0,
            thesis::BUILT_IN_RESOLUTION,
        ),
        "falling-blocks-low" => thesis::falling_blocks(
            "falling-blocks-low",
            0.1,
            1.0,
            16.0,
            thesis::BUILT_IN_RESOLUTION,
        ),
        "dam-break-pair" => thesis::dam_break_pair(5.0, thesis::BUILT_IN_RESOLUTION),
        "column-sphere" => thesis::column_sphere(thesis::BUILT_IN_RESOLUTION),
        _ => return None,
    })
}

fn dam_break() -> Scene {
    SceneBuilder::new("dam-break")
        .description("Water column collapsing in a closed tank, DFSPH with adaptive time step.")
        .particle_radius(0.0125)
        .material(Material::water())
        .fluid_box("water", [0.0, 0.0, 0.0], [0.5, 0.8, 0.6])
        .container([0.0, 0.0, 0.0], [1.6, 1.0, 0.6])
        .end_time(2.0)
        .fps(30.0)
        .build_unchecked()
}

/// A water column of depth `depth` at rest on a floor, periodic sideways over a 0.2 x 0.2 m
/// footprint (an infinitely wide tank), particle radius `r`: the configuration of the
/// hydrostatic validation (`sph-sim/tests/hydrostatic.rs`). The particles settle for 16 s
/// before `t = 0` (see the description); gravity is ramped up over 0.3 s and a viscosity of
/// 0.01 m^2/s damps the run; neither changes the static solution. DFSPH solves ten times
/// tighter than its defaults. The floor is the bottom of a box of height `depth + 0.1` m whose
/// side walls are left out across the periodic axes.
pub fn hydrostatic(r: Real, depth: Real) -> Scene {
    SceneBuilder::new("hydrostatic")
        .description(
            "Hydrostatic tank (VALIDATION.md section 1), periodic sideways: pressure should \
             follow rho0 g (H - y) and the floor should carry the fluid's weight, and the fluid \
             should stay at rest. The particles settle for 16 s before t = 0 (gravity ramped \
             up over 0.3 s, velocities damped, nu = 0.001 m^2/s): the top layer of the lattice \
             gives way once perturbed, and the settled arrangement is the one at rest \
             (ARCHITECTURE.md, Known limitations). The run's viscosity, 0.01 m^2/s, damps what \
             remains. DFSPH solves to 0.001% density and 0.01% divergence error, ten times \
             below the defaults, so that the solve's stopping level stays below what the \
             rest state is asked to show (VALIDATION.md 1a).",
        )
        .settle(SettleConfig {
            viscosity: Some(0.001),
            ..SettleConfig::new(16.0)
        })
        .pressure(PressureConfig::dfsph_with_tolerances(1e-5, 1e-4))
        .particle_radius(r)
        .material(Material {
            viscosity: 0.01,
            ..Material::water()
        })
        .gravity_ramp(0.3)
        .periodic(
            [0.0, 0.0, 0.0],
            [0.2, depth + 0.1, 0.2],
            [true, false, true],
        )
        .fluid_box("water", [0.0, 0.0, 0.0], [0.2, depth, 0.2])
        .container([0.0, 0.0, 0.0], [0.2, depth + 0.1, 0.2])
        .end_time(1.0)
        .fps(20.0)
        .build_unchecked()
}

/// Column width `a` of the Martin & Moyce (1952) experiment (2.25 in).
pub const MARTIN_MOYCE_A: Real = 0.05715;

/// Length of the Martin & Moyce tank in units of `a`. The measurements reach `Z/a = 14`; the
/// tank is long enough that a front running up to 10% ahead of them is still a free surge,
/// clear of the end wall, at the last measured time.
pub const MARTIN_MOYCE_TANK_LENGTH: Real = 18.0;

/// Martin & Moyce (1952) column collapse, quasi-2D: a column of width `a` and height `2a`,
/// `per_a` particles across `a`, a periodic slab `layers` particles thick in z, in a tank
/// [`MARTIN_MOYCE_TANK_LENGTH`] `a` long and 3a high, water (`nu = 1e-6 m^2/s`) with no-slip walls. Runs to
/// `T = t sqrt(2g/a) = 9.5`.
pub fn martin_moyce(per_a: usize, layers: usize) -> Scene {
    let a = MARTIN_MOYCE_A;
    let dx = a / per_a as Real;
    let thickness = layers as Real * dx;
    let g: Real = 9.81;
    let end = 9.5 / (2.0 * g / a).sqrt();
    SceneBuilder::new("martin-moyce")
        .description(
            "Martin & Moyce (1952), Phil. Trans. R. Soc. A 244: collapse of a liquid column of \
             width a = 2.25 in and height 2a. Compare the surge front Z/a against \
             T = t sqrt(2 g / a) with data/martin_moyce_1952_n2_2.csv.",
        )
        .particle_radius(0.5 * dx)
        .material(Material::water())
        .periodic([0.0, 0.0, 0.0], [0.0, 0.0, thickness], [false, false, true])
        .fluid_box("water", [0.0, 0.0, 0.0], [a, 2.0 * a, thickness])
        .boundary(Boundary::Container {
            min: [0.0, 0.0, 0.0],
            max: [MARTIN_MOYCE_TANK_LENGTH * a, 3.0 * a, thickness],
            open: Vec::new(),
            moving: Vec::new(),
        })
        .end_time(end)
        .fps(200.0)
        .build_unchecked()
}

fn bench_dam_break() -> Scene {
    // The benchmark runs the configuration of the reference timings (SPlisHSPlasH: cubic
    // spline, both DFSPH solvers, 0.05% density and 0.1% divergence error), not the defaults
    // (Wendland C2, 0.01%), so that the two can be compared side by side.
    let pressure = PressureConfig::dfsph_with_tolerances(0.0005, 0.001);
    SceneBuilder::new("bench-dam-break")
        .description(
            "Benchmark for side-by-side comparisons: r = 0.0125, a 0.8 m cube of 32^3 particles \
             in the corner of a 2.0 x 1.2 x 0.8 m tank, cubic spline h = 0.05, DFSPH with 0.05% \
             density and 0.1% divergence error, fixed dt = 0.002 s; time 200 steps after 5 \
             warm-up steps.",
        )
        .particle_radius(0.0125)
        .material(Material {
            viscosity: 0.0,
            ..Material::water()
        })
        .fluid_box("water", [0.0, 0.0, 0.0], [0.8, 0.8, 0.8])
        .container([0.0, 0.0, 0.0], [2.0, 1.2, 0.8])
        .kernel(KernelChoice::CubicSpline, 2.0)
        .pressure(pressure)
        .time_step(TimeStepConfig::Fixed { dt: 0.002 })
        .end_time(0.41)
        .fps(25.0)
        .build_unchecked()
}
