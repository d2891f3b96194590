//! The thesis's experiments with shear-dependent fluids (docs/EXPERIMENTS.md E1-E3): a
//! shear-thinning Cross fluid on the low-x side beside a shear-thickening one on the high-x
//! side.
//!
//! The thesis's viscosities (10 to 30 m^2/s, lava or bitumen on metre-sized blocks) are kept.
//! With explicit viscosity they force steps of about `r^2 / nu` (25 us at `r = 2.5 cm`), so
//! the built-in resolutions are coarse (ten particles across half a metre) and each scene
//! states its run time on 2 cores in its description; the implicit viscosity solver is the way
//! to finer ones.

use sph_kernels::math::Real;
use sph_rheology::{CrossConfig, RheologyConfig, Units};

use crate::SceneBuilder;
use crate::scene::{Boundary, Material, Scene};

/// Name of the shear-thinning material of the thesis's scenes.
pub const THINNING: &str = "thinning";
/// Name of the shear-thickening material of the thesis's scenes.
pub const THICKENING: &str = "thickening";

/// The thesis's time constant `K` of both Cross fluids (s).
pub const CROSS_K: Real = 5.0;
/// The thesis's Cross index: `+10` thins, `-10` thickens.
pub const CROSS_INDEX: Real = 10.0;

/// A Cross fluid of the thesis (kinematic units, density 1000 kg/m^3) between the viscosities
/// `low` and `high` (m^2/s): thinning from `high` at rest to `low` under shear, or thickening
/// from `low` at rest to `high`.
pub fn cross_fluid(name: &str, low: Real, high: Real, thinning: bool) -> Material {
    Material::non_newtonian(
        name,
        1000.0,
        RheologyConfig::Cross(CrossConfig {
            units: Units::Kinematic,
            viscosity_zero: high,
            viscosity_infinity: low,
            k: CROSS_K,
            n: if thinning { CROSS_INDEX } else { -CROSS_INDEX },
        }),
    )
}

/// The pair of fluids of a thesis scene, thinning first.
fn fluid_pair(low: Real, high: Real) -> [Material; 2] {
    [
        cross_fluid(THINNING, low, high, true),
        cross_fluid(THICKENING, low, high, false),
    ]
}

/// Edge of the falling blocks of E1 (m).
pub const BLOCK_EDGE: Real = 0.5;

/// Resolution of the built-in thesis scenes: particles per block edge (E1) or across a column
/// (E2, E3).
pub const BUILT_IN_RESOLUTION: usize = 8;

/// The run-time sentence of a scene description: the time measured for the built-in
/// resolution (release build, 2 threads, the 2-core development machine), and how it scales
/// otherwise (particles as the cube of the resolution, the viscous step as its inverse square).
fn run_time(resolution: usize, built_in: usize, unit: &str, measured: &str) -> String {
    let scale = if resolution == built_in {
        String::new()
    } else {
        format!(
            "; at {resolution} {unit} expect about {:.2} times that",
            (resolution as Real / built_in as Real).powi(5)
        )
    };
    format!("At {built_in} {unit} it ran in {measured} on 2 cores{scale}.")
}

/// E1, the falling blocks: two cubes of edge [`BLOCK_EDGE`] side by side, thinning at low x,
/// thickening at high x, their bottoms `drop` metres above the floor of a closed tank, with
/// `per_edge` particles along an edge, viscosities between `low` and `high`. Variant A is
/// `drop = 5`, 10-25 m^2/s; variant B `drop = 0.1`, 1-16 m^2/s. The run ends
/// [`time_on_the_floor`] after impact.
pub fn falling_blocks(name: &str, drop: Real, low: Real, high: Real, per_edge: usize) -> Scene {
    let a = BLOCK_EDGE;
    let dx = a / per_edge as Real;
    let fall = (2.0 * drop / 9.81).sqrt();
    let on_floor = time_on_the_floor(drop);
    let [thin, thick] = fluid_pair(low, high);
    SceneBuilder::new(name)
        .description(format!(
            "E1 (thesis 6.2): two {a} m blocks fall {drop} m onto a floor, Cross fluids between \
             {low} and {high} m^2/s, shear-thinning (n = 10) at low x beside shear-thickening \
             (n = -10) at high x, {on_floor} seconds on the floor. stats.csv has the mean \
             viscosity of each block over time. {}",
            run_time(
                per_edge,
                BUILT_IN_RESOLUTION,
                "particles per edge",
                if drop > 1.0 {
                    "7 min 33 s"
                } else {
                    "10 min 39 s"
                }
            )
        ))
        .particle_radius(0.5 * dx)
        .material(thin)
        .material(thick)
        .fluid_box(THINNING, [0.5, drop, 0.25], [0.5 + a, drop + a, 0.25 + a])
        .fluid_box(THICKENING, [1.5, drop, 0.25], [1.5 + a, drop + a, 0.25 + a])
        .container([0.0, 0.0, 0.0], [2.5, drop + a + 0.3, 1.0])
        .end_time(fall + on_floor)
        .fps(25.0)
        .build_unchecked()
}

/// How long E1 runs after impact (s): long enough for the thesis's late claim, the
/// thickening block, its shear died down, ending flatter than the thinning one. At 6 particles
/// per edge it overtakes about two seconds after impact in variant A (`drop` above 1 m: five
/// seconds) and about six and a half in variant B (eight seconds).
pub fn time_on_the_floor(drop: Real) -> Real {
    if drop > 1.0 { 5.0 } else { 8.0 }
}

/// Width of the columns of E2 (m); they are twice as tall.
pub const COLUMN_WIDTH: Real = 0.5;

/// Distance of the E2 columns from the side walls (m).
pub const COLUMN_GAP: Real = 0.25;

/// Length of the E2 box (m).
pub const PAIR_BOX_LENGTH: Real = 3.0;

/// E2, the dam-break pair: two columns `COLUMN_WIDTH` wide and twice as tall, thinning at low x
/// and thickening at high x of a closed box 3 m long and 1 m deep, their bases `drop` metres
/// above the floor and their outer faces [`COLUMN_GAP`] from the walls (a column of 10 m^2/s
/// touching a no-slip wall hangs on it); they fall, break and run towards each other.
/// Viscosities 10-25 m^2/s.
pub fn dam_break_pair(drop: Real, per_width: usize) -> Scene {
    let w = COLUMN_WIDTH;
    let dx = w / per_width as Real;
    let length = PAIR_BOX_LENGTH;
    let g = COLUMN_GAP;
    let fall = (2.0 * drop / 9.81).sqrt();
    let [thin, thick] = fluid_pair(10.0, 25.0);
    SceneBuilder::new("dam-break-pair")
        .description(format!(
            "E2 (thesis fig. 6-4, 6-5): the fluids of E1 (10-25 m^2/s) as two {w} x {} m columns \
             {drop} m above the floor of a closed {length} m box, thinning at low x, \
             thickening at high x, {g} m from the walls. {}",
            2.0 * w,
            run_time(
                per_width,
                BUILT_IN_RESOLUTION,
                "particles across a column",
                "5 min 59 s"
            )
        ))
        .particle_radius(0.5 * dx)
        .material(thin)
        .material(thick)
        .fluid_box(THINNING, [g, drop, g], [g + w, drop + 2.0 * w, g + w])
        .fluid_box(
            THICKENING,
            [length - g - w, drop, g],
            [length - g, drop + 2.0 * w, g + w],
        )
        .container([0.0, 0.0, 0.0], [length, drop + 2.0 * w + 0.3, w + 2.0 * g])
        .end_time(fall + 2.0)
        .fps(25.0)
        .build_unchecked()
}

/// Radius of the spheres of E3 (m).
pub const SPHERE_RADIUS: Real = 0.3;

/// Centres of the two spheres of E3 (thinning side first).
pub const SPHERE_CENTRES: [[Real; 3]; 2] = [[0.6, 0.5, 0.5], [1.8, 0.5, 0.5]];

/// E3, columns onto spheres: a 0.4 x 1.2 x 0.4 m column of each fluid falls from 0.4 m above
/// the top of a fixed sphere of radius [`SPHERE_RADIUS`] (one sphere per fluid, thinning at low
/// x), viscosities 15-30 m^2/s, `per_width` particles across a column.
pub fn column_sphere(per_width: usize) -> Scene {
    let w = 0.4;
    let dx = w / per_width as Real;
    let mut builder = SceneBuilder::new("column-sphere")
        .description(format!(
            "E3 (thesis fig. 6-6): a column of each Cross fluid (15-30 m^2/s) falls onto a fixed \
             sphere of radius {SPHERE_RADIUS} m, thinning at low x, thickening at high x. {}",
            run_time(
                per_width,
                BUILT_IN_RESOLUTION,
                "particles across a column",
                "6 min 30 s"
            )
        ))
        .particle_radius(0.5 * dx);
    for m in fluid_pair(15.0, 30.0) {
        builder = builder.material(m);
    }
    for (name, c) in [THINNING, THICKENING].into_iter().zip(SPHERE_CENTRES) {
        let bottom = c[1] + SPHERE_RADIUS + 0.4;
        builder = builder
            .fluid_box(
                name,
                [c[0] - 0.5 * w, bottom, c[2] - 0.5 * w],
                [c[0] + 0.5 * w, bottom + 3.0 * w, c[2] + 0.5 * w],
            )
            .boundary(Boundary::Sphere {
                center: c,
                radius: SPHERE_RADIUS,
                layers: 3,
            });
    }
    builder
        .container([0.0, 0.0, 0.0], [2.4, 2.8, 1.0])
        .end_time(1.5)
        .fps(25.0)
        .build_unchecked()
}
