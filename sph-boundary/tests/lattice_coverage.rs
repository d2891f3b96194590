//! Property tests of the lattice samplers ([`box_container`], [`plane_patch`]) at arbitrary
//! sizes, most of them not multiples of the spacing, and at arbitrary offsets: walls close every
//! face, edge and corner, particles keep their distance, normals point into the fluid, and plane
//! patches cover exactly their rectangle.
//!
//! Coverage is measured tangentially, per axis: a point of a face is covered within `d` when a
//! first-layer particle of that face lies within `d` of it along each in-plane axis (the
//! Chebyshev distance in the plane of the face). A square lattice of spacing `s` covers its
//! plane within `s / 2` in this sense.

mod common;

use std::collections::HashMap;

use common::{PointGrid, ROUNDING, Rng, all_unit, min, tol};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use sph_boundary::{BoundaryParticles, PlanePatch, Walls, box_container, plane_patch};
use sph_kernels::math::{Aabb, Real, Vector, vector};

/// Largest tangential distance, in spacings, from a point of a walled face of a box container
/// to the face's first layer: half a spacing, plus up to half of a leftover that is too thin to
/// get a lattice line of its own (a twentieth of a spacing at most).
const BOX_COVERAGE: Real = 0.55;

/// Smallest distance between two particles, in spacings.
const SEPARATION: Real = 0.5;

// ---------------------------------------------------------------------------------------------
// Helpers

/// Points of a plane given by two in-plane coordinates, bucketed by cells of `cell` for
/// Chebyshev nearest-point queries.
struct PlanarPoints {
    cell: Real,
    buckets: HashMap<[i64; 2], Vec<[Real; 2]>>,
}

impl PlanarPoints {
    fn new(points: impl IntoIterator<Item = [Real; 2]>, cell: Real) -> Self {
        let mut buckets: HashMap<[i64; 2], Vec<[Real; 2]>> = HashMap::new();
        for p in points {
            buckets.entry(Self::key(p, cell)).or_default().push(p);
        }
        Self { cell, buckets }
    }

    fn key(p: [Real; 2], cell: Real) -> [i64; 2] {
        p.map(|c| (c / cell).floor() as i64)
    }

    /// Chebyshev distance from `q` to the nearest point, or infinity if none lies within two
    /// cells (which is all the callers need to know).
    fn chebyshev_nearest(&self, q: [Real; 2]) -> Real {
        let [i, j] = Self::key(q, self.cell);
        let mut best = Real::INFINITY;
        for di in -2..=2 {
            for dj in -2..=2 {
                for p in self.buckets.get(&[i + di, j + dj]).into_iter().flatten() {
                    best = best.min((p[0] - q[0]).abs().max((p[1] - q[1]).abs()));
                }
            }
        }
        if best <= 2.0 * self.cell {
            best
        } else {
            Real::INFINITY
        }
    }

    /// The distinct values of coordinate `c`, ascending (values within `eps` merged).
    fn coordinates(&self, c: usize, eps: Real) -> Vec<Real> {
        let mut v: Vec<Real> = self.buckets.values().flatten().map(|p| p[c]).collect();
        v.sort_by(Real::total_cmp);
        v.dedup_by(|a, b| (*a - *b).abs() < eps);
        v
    }
}

/// Query coordinates along one in-plane axis of a face spanning `[lo, hi]`: both ends, the
/// midpoints between consecutive particle coordinates that fall inside (where a 1D lattice is
/// farthest from its lines), and `random` uniform ones.
fn probe_coordinates(
    lines: &[Real],
    lo: Real,
    hi: Real,
    random: usize,
    rng: &mut Rng,
) -> Vec<Real> {
    let mut q = vec![lo, hi];
    q.extend(
        lines
            .windows(2)
            .map(|w| 0.5 * (w[0] + w[1]))
            .filter(|&m| (lo..=hi).contains(&m)),
    );
    q.extend((0..random).map(|_| rng.range(lo, hi)));
    q
}

/// The largest Chebyshev distance from a point of the rectangle `[lo, hi]` (in-plane
/// coordinates) to `points`, probed at the rectangle's corners, along its edges, at the
/// midpoints between particle lines and at random points.
fn worst_coverage(points: &PlanarPoints, lo: [Real; 2], hi: [Real; 2], rng: &mut Rng) -> Real {
    let eps = 1.0e-6 * points.cell;
    let mut worst: Real = 0.0;
    let probes: [Vec<Real>; 2] = std::array::from_fn(|c| {
        probe_coordinates(&points.coordinates(c, eps), lo[c], hi[c], 8, rng)
    });
    for &u in &probes[0] {
        for &v in &probes[1] {
            worst = worst.max(points.chebyshev_nearest([u, v]));
        }
    }
    for _ in 0..200 {
        let q = [rng.range(lo[0], hi[0]), rng.range(lo[1], hi[1])];
        worst = worst.max(points.chebyshev_nearest(q));
    }
    worst
}

/// A vector from generated `f64` coordinates (the workspace may run in single precision).
fn real_vector(c: [f64; 3]) -> Vector {
    Vector::from_array(c.map(|x| x as Real))
}

/// The two axes other than `a`.
fn tangential(a: usize) -> [usize; 2] {
    [(a + 1) % 3, (a + 2) % 3]
}

/// A box edge length for `spacing`: an arbitrary length in metres (thinner than a spacing
/// included), an integer multiple of the spacing up to round-off, or a multiple plus a
/// leftover just above zero or just below one spacing.
fn edge_length(spacing: Real) -> impl Strategy<Value = Real> {
    prop_oneof![
        3 => (0.01f64..1.8).prop_map(|l| l as Real),
        1 => (1usize..16, -1.0e-9f64..1.0e-9)
            .prop_map(move |(c, e)| (c as Real + e as Real) * spacing),
        1 => (0usize..16, 1.0e-6f64..0.2)
            .prop_map(move |(c, f)| (c as Real + f as Real) * spacing),
        1 => (0usize..16, 0.8f64..0.999_999)
            .prop_map(move |(c, f)| (c as Real + f as Real) * spacing),
    ]
}

/// A container case: spacing, inner box, layers, walls (never all off).
fn container_case() -> impl Strategy<Value = (Real, Aabb, usize, Walls)> {
    (0.03f64..0.25)
        .prop_flat_map(|s| {
            let s = s as Real;
            (
                Just(s),
                prop::array::uniform3(edge_length(s)),
                prop::array::uniform3(-10.0f64..10.0),
                1usize..4,
                prop::array::uniform3(any::<bool>()),
                prop::array::uniform3(any::<bool>()),
            )
        })
        .prop_filter("at least one wall", |(.., lo, hi)| {
            lo.iter().chain(hi).any(|&w| w)
        })
        .prop_map(|(s, size, origin, layers, min, max)| {
            let origin = real_vector(origin);
            let inner = Aabb::new(origin, origin + Vector::from_array(size));
            (s, inner, layers, Walls { min, max })
        })
}

// ---------------------------------------------------------------------------------------------
// Box container

/// (a) Every point of every walled face, its edges and corners included, lies within
/// [`BOX_COVERAGE`] spacings (tangentially) of a first-layer particle of that face.
fn check_box_coverage(
    b: &BoundaryParticles,
    inner: Aabb,
    s: Real,
    walls: Walls,
    seed: u64,
) -> Result<(), TestCaseError> {
    let mut rng = Rng::new(seed);
    for a in 0..3 {
        for (on, layer) in [
            (walls.min[a], inner.min[a] - 0.5 * s),
            (walls.max[a], inner.max[a] + 0.5 * s),
        ] {
            if !on {
                continue;
            }
            let t = tangential(a);
            let first = b
                .position
                .iter()
                .filter(|p| (p[a] - layer).abs() < tol(1.0e-6) * s)
                .map(|p| [p[t[0]], p[t[1]]]);
            let points = PlanarPoints::new(first, s);
            let lo = [inner.min[t[0]], inner.min[t[1]]];
            let hi = [inner.max[t[0]], inner.max[t[1]]];
            let worst = worst_coverage(&points, lo, hi, &mut rng);
            prop_assert!(
                worst <= BOX_COVERAGE * s * (1.0 + tol(1.0e-6)),
                "face {} of axis {a}: a point is {} spacings from the first layer",
                if layer < inner.min[a] { "min" } else { "max" },
                worst / s
            );
        }
    }
    Ok(())
}

/// (b) No two particles closer than [`SEPARATION`] spacings.
fn check_separation(b: &BoundaryParticles, s: Real) -> Result<(), TestCaseError> {
    if b.len() > 1 {
        let nn = PointGrid::new(&b.position, s).nearest_neighbor_distances();
        prop_assert!(
            min(&nn) >= SEPARATION * s * (1.0 - tol(1.0e-6)),
            "two particles {} spacings apart",
            min(&nn) / s
        );
    }
    Ok(())
}

/// (c) Normals are unit, point into the fluid, and are the normalised sum of the inward
/// normals of the walled faces the particle lies beyond; each particle lies beyond at least
/// one walled face, at the depth of a layer.
fn check_box_normals(
    b: &BoundaryParticles,
    inner: Aabb,
    s: Real,
    layers: usize,
    walls: Walls,
) -> Result<(), TestCaseError> {
    prop_assert!(b.is_consistent());
    prop_assert!(all_unit(&b.normal));
    let eps = tol(1.0e-6) * s;
    for (p, n) in b.position.iter().zip(&b.normal) {
        let mut inward = Vector::ZERO;
        for a in 0..3 {
            let depth = if p[a] < inner.min[a] {
                prop_assert!(walls.min[a], "{p:?} beyond the open min face of axis {a}");
                inward[a] = 1.0;
                inner.min[a] - p[a]
            } else if p[a] > inner.max[a] {
                prop_assert!(walls.max[a], "{p:?} beyond the open max face of axis {a}");
                inward[a] = -1.0;
                p[a] - inner.max[a]
            } else {
                continue;
            };
            let k = (depth / s - 0.5).round();
            prop_assert!(
                (depth - (k + 0.5) * s).abs() < eps && k >= 0.0 && (k as usize) < layers,
                "{p:?} at depth {} spacings on axis {a}",
                depth / s
            );
        }
        prop_assert!(inward != Vector::ZERO, "{p:?} inside the fluid region");
        prop_assert!(
            (*n - inward.normalize()).length() < tol(1.0e-12),
            "{p:?}: normal {n:?}"
        );
        // Moving along the normal brings the particle closer to the fluid region.
        let q = p.clamp(inner.min, inner.max);
        prop_assert!(n.dot(q - *p) > 0.0, "{p:?}: normal {n:?}");
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn container_walls_close_every_face_edge_and_corner(
        (s, inner, layers, walls) in container_case(),
        seed in any::<u64>(),
    ) {
        let b = box_container(inner, s, layers, walls).expect("walls");
        check_box_coverage(&b, inner, s, walls, seed)?;
    }

    #[test]
    fn container_particles_keep_half_a_spacing_apart(
        (s, inner, layers, walls) in container_case(),
    ) {
        let b = box_container(inner, s, layers, walls).expect("walls");
        check_separation(&b, s)?;
    }

    #[test]
    fn container_normals_are_unit_and_point_into_the_fluid(
        (s, inner, layers, walls) in container_case(),
    ) {
        let b = box_container(inner, s, layers, walls).expect("walls");
        check_box_normals(&b, inner, s, layers, walls)?;
    }
}

/// The tank of the defect report: 1.61 m long at spacing 0.025 (64.4 spacings), open at the
/// top. Its floor used to miss a strip along the far edge.
#[test]
fn tank_of_non_multiple_length_is_closed() {
    let s = 0.025;
    let inner = Aabb::new(vector(0.0, 0.0, 0.0), vector(1.61, 0.6, 0.8));
    for walls in [Walls::ALL, Walls::ALL.without_max(2)] {
        let b = box_container(inner, s, 3, walls).unwrap();
        check_box_coverage(&b, inner, s, walls, 1).unwrap();
        check_separation(&b, s).unwrap();
        check_box_normals(&b, inner, s, 3, walls).unwrap();
        // A fluid particle at the far edge of the floor is half a spacing above a floor particle
        // (vertically below it to within half a spacing).
        let edge = vector(1.61 - 0.5 * s, 0.3 - 0.5 * s, 0.5 * s);
        let below = b
            .position
            .iter()
            .filter(|p| (p.z + 0.5 * s).abs() < 1.0e-9)
            .map(|p| (p.x - edge.x).abs().max((p.y - edge.y).abs()))
            .fold(Real::INFINITY, Real::min);
        assert!(below <= 0.5 * s + 1.0e-9, "{below}");
    }
}

// ---------------------------------------------------------------------------------------------
// Plane patch

/// A patch case: spacing, patch (random orientation, sizes in metres or near multiples of the
/// spacing), layers.
fn patch_case() -> impl Strategy<Value = (Real, PlanePatch, usize)> {
    (0.03f64..0.25)
        .prop_flat_map(|s| {
            let s = s as Real;
            (
                Just(s),
                prop::array::uniform2(edge_length(s)),
                prop::array::uniform3(-10.0f64..10.0),
                prop::array::uniform3(-1.0f64..1.0),
                prop::array::uniform3(-1.0f64..1.0),
                1usize..4,
            )
        })
        .prop_filter("independent directions", |(_, _, _, n, u, _)| {
            let (n, u) = (real_vector(*n), real_vector(*u));
            n.length() > 0.1
                && u.length() > 0.1
                && n.normalize().cross(u.normalize()).length() > 0.1
        })
        .prop_map(|(s, size, center, normal, u_axis, layers)| {
            let patch = PlanePatch {
                center: real_vector(center),
                normal: real_vector(normal),
                u_axis: real_vector(u_axis),
                size,
            };
            (s, patch, layers)
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// (d) The first layer covers the rectangle within half a spacing and no particle's cell
    /// (half the actual in-plane spacing around it) overhangs the rectangle; the lines are
    /// evenly spaced at most one spacing apart, layers lie at their depths, normals equal the
    /// patch normal, and particles keep half a spacing apart.
    #[test]
    fn plane_patch_covers_exactly_its_rectangle(
        (s, patch, layers) in patch_case(),
        seed in any::<u64>(),
    ) {
        let b = plane_patch(&patch, s, layers).expect("patch");
        prop_assert!(b.is_consistent() && all_unit(&b.normal));
        let n = patch.normal.normalize();
        let u = (patch.u_axis - n * n.dot(patch.u_axis)).normalize();
        let v = n.cross(u);
        prop_assert!(b.normal.iter().all(|m| (*m - n).length() < tol(1.0e-12)));
        let eps = tol(1.0e-6) * s;
        let local = |p: Vector| {
            let d = p - patch.center;
            [d.dot(u), d.dot(v), -d.dot(n)]
        };
        for p in &b.position {
            let depth = local(*p)[2];
            let k = (depth / s - 0.5).round();
            prop_assert!(
                (depth - (k + 0.5) * s).abs() < eps && k >= 0.0 && (k as usize) < layers,
                "depth {} spacings",
                depth / s
            );
        }
        let first = PlanarPoints::new(
            b.position
                .iter()
                .map(|p| local(*p))
                .filter(|q| (q[2] - 0.5 * s).abs() < eps)
                .map(|q| [q[0], q[1]]),
            s,
        );
        let half = [0.5 * patch.size[0], 0.5 * patch.size[1]];
        let mut rng = Rng::new(seed);
        let worst = worst_coverage(&first, [-half[0], -half[1]], half, &mut rng);
        prop_assert!(
            // A side within the rounding tolerance above a multiple counts as a multiple.
            worst <= 0.5 * s * (1.0 + 2.0 * ROUNDING),
            "a point of the rectangle is {} spacings from the first layer",
            worst / s
        );
        for (c, (&size, &edge)) in patch.size.iter().zip(&half).enumerate() {
            let lines = first.coordinates(c, eps);
            // Evenly spaced, at most one spacing apart.
            let step = if lines.len() > 1 {
                (lines[lines.len() - 1] - lines[0]) / (lines.len() - 1) as Real
            } else {
                size
            };
            prop_assert!(
                lines.len() == 1 || step <= s * (1.0 + 2.0 * ROUNDING),
                "step {step}"
            );
            for (i, &x) in lines.iter().enumerate() {
                prop_assert!((x - (lines[0] + i as Real * step)).abs() < eps, "uneven lines");
            }
            // No overhang: the outermost lines are half a step inside the edges.
            let (lo, hi) = (lines[0], lines[lines.len() - 1]);
            prop_assert!(
                lo - 0.5 * step >= -edge - eps && hi + 0.5 * step <= edge + eps,
                "side {c} of {size}: lines span [{lo}, {hi}] at step {step}"
            );
        }
        check_separation(&b, s)?;
    }
}
