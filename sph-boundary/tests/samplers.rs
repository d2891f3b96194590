//! Spacing, coverage and normals of every sampler.

mod common;

use common::{PointGrid, ROUNDING, Rng, all_unit, max, mean, min, tol};
use proptest::prelude::*;
use sph_boundary::{
    BoundaryParticles, Cylinder, PlanePatch, TriangleMesh, Walls, box_container, cylinder,
    plane_patch, sample_mesh, sphere,
};
use sph_kernels::math::{Aabb, Real, Vector, consts::PI, vector};

// ---------------------------------------------------------------------------------------------
// Box container

/// Leftover slab (in spacings) above which `box_container` adds a tangential line at its
/// centre (documented on `box_container`).
const EXTRA_LINE_THRESHOLD: Real = 0.05;

/// The lines of axis `a` inside `inner` as documented on `box_container`: the fluid lattice
/// `min + (i + 0.5) spacing` of the cells that fit, then the centre of the leftover slab next to
/// `max` when it is wider than `EXTRA_LINE_THRESHOLD` spacings (or when the axis is thinner
/// than a spacing and has no wall).
fn interior_lines(inner: Aabb, spacing: Real, a: usize, walled: bool) -> Vec<Real> {
    let (lo, hi) = (inner.min[a], inner.max[a]);
    let cells = ((hi - lo) / spacing + ROUNDING).floor() as usize;
    let mut lines: Vec<Real> = (0..cells)
        .map(|i| lo + (i as Real + 0.5) * spacing)
        .collect();
    let slab = lo + cells as Real * spacing;
    if hi - slab > EXTRA_LINE_THRESHOLD * spacing || (cells == 0 && !walled) {
        lines.push(0.5 * (slab + hi));
    }
    lines
}

fn check_box(inner: Aabb, spacing: Real, layers: usize, walls: Walls, exact_multiple: bool) {
    let b = box_container(inner, spacing, layers, walls).expect("walls");
    assert!(b.is_consistent());
    let eps = tol(1.0e-6) * spacing;
    let interior: [Vec<Real>; 3] =
        std::array::from_fn(|a| interior_lines(inner, spacing, a, walls.min[a] || walls.max[a]));
    for (a, lines) in interior.iter().enumerate() {
        let cells = ((inner.max[a] - inner.min[a]) / spacing + ROUNDING).floor() as usize;
        if exact_multiple {
            assert_eq!(lines.len(), cells, "no extra line on multiples");
        }
    }
    // Count: lines per axis, minus the fluid region.
    let n = |a: usize| interior[a].len();
    let lines = |a: usize| n(a) + layers * (walls.min[a] as usize + walls.max[a] as usize);
    let expected = lines(0) * lines(1) * lines(2) - n(0) * n(1) * n(2);
    assert_eq!(b.len(), expected);
    assert!(all_unit(&b.normal));
    for (p, n) in b.position.iter().zip(&b.normal) {
        let mut outside = 0;
        for a in 0..3 {
            if p[a] < inner.min[a] {
                assert!(walls.min[a] && n[a] > 0.0, "{p:?} {n:?}");
                let depth = inner.min[a] - p[a];
                let k = (depth / spacing - 0.5).round();
                assert!((depth - (k + 0.5) * spacing).abs() < eps && (k as usize) < layers);
                outside += 1;
            } else if p[a] > inner.max[a] {
                assert!(walls.max[a] && n[a] < 0.0, "{p:?} {n:?}");
                let depth = p[a] - inner.max[a];
                let k = (depth / spacing - 0.5).round();
                assert!((depth - (k + 0.5) * spacing).abs() < eps && (k as usize) < layers);
                outside += 1;
            } else {
                assert_eq!(n[a], 0.0);
                // Tangential lines: the fluid lattice continued, or the leftover slab's line.
                assert!(interior[a].iter().any(|&x| (x - p[a]).abs() < eps), "{p:?}");
            }
        }
        assert!(outside >= 1);
        // The normal points into the fluid region.
        let q = p.clamp(inner.min, inner.max);
        assert!(n.dot(q - *p) > 0.0);
    }
    // Spacing: on multiples never closer than the spacing, and on a full lattice exactly the
    // spacing; otherwise the leftover slab's line may come within half a spacing.
    let grid = PointGrid::new(&b.position, spacing);
    let nn = grid.nearest_neighbor_distances();
    let closest = if exact_multiple { 1.0 } else { 0.5 };
    assert!(
        b.len() == 1 || min(&nn) > closest * spacing * (1.0 - tol(1.0e-6)),
        "{}",
        min(&nn)
    );
    if exact_multiple && layers > 1 {
        // Every particle has a lattice neighbour one spacing away in the next layer. (A single
        // layer can leave a face of one particle, a one-cell box with walls on opposite faces
        // only, whose nearest neighbour lies across the fluid region.)
        assert!(max(&nn) < spacing * (1.0 + tol(1.0e-6)), "{}", max(&nn));
    }
    // Coverage: every point of each face with a wall (and of the face's edges) lies within
    // sqrt(0.5^2 + 2 * 0.5^2) = 0.866 spacings of a particle when the sizes are multiples of the
    // spacing (first layer half a spacing deep, half a spacing away along each tangential
    // axis); otherwise within 0.55 spacings along each tangential axis, so within
    // sqrt(0.5^2 + 2 * 0.55^2) = 0.925 spacings.
    let bound = if exact_multiple { 0.8661 } else { 0.9247 } * spacing;
    let mut rng = Rng::new(7);
    for a in 0..3 {
        for (on, c) in [(walls.min[a], inner.min[a]), (walls.max[a], inner.max[a])] {
            if !on {
                continue;
            }
            for _ in 0..200 {
                let mut q = Vector::ZERO;
                for t in 0..3 {
                    // A quarter of the coordinates on the far edges, next to the leftover slabs.
                    q[t] = if rng.unit() < 0.25 {
                        inner.max[t]
                    } else {
                        rng.range(inner.min[t], inner.max[t])
                    };
                }
                q[a] = c;
                let d = grid.nearest(q, None);
                assert!(d <= bound, "face {a} at {c}: {q:?} is {d} from the wall");
            }
        }
    }
}

#[test]
fn closed_box_is_a_lattice_shell() {
    let s = 0.1;
    let inner = Aabb::new(vector(0.0, 0.0, 0.0), vector(0.8, 0.5, 0.6));
    for layers in 1..=3 {
        check_box(inner, s, layers, Walls::ALL, true);
    }
    // Corners: each of the eight corner particles of the first layer has the diagonal normal.
    let b = box_container(inner, s, 1, Walls::ALL).unwrap();
    let corner = b
        .position
        .iter()
        .position(|p| (*p - vector(-0.05, -0.05, -0.05)).length() < tol(1e-9))
        .expect("corner particle");
    assert!((b.normal[corner] - Vector::ONE.normalize()).length() < tol(1e-12));
}

#[test]
fn open_top_and_periodic_walls_do_not_overhang() {
    let s = 0.1;
    let inner = Aabb::new(vector(0.0, 0.0, 0.0), vector(0.6, 0.4, 0.5));
    // Periodic in x and y, floor only: the floor spans exactly the box sideways, so that its
    // periodic images tile without duplicates.
    let walls = Walls::ALL
        .without_periodic([true, true, false])
        .without_max(2);
    check_box(inner, s, 2, walls, true);
    let b = box_container(inner, s, 2, walls).unwrap();
    let xs: Vec<Real> = b.position.iter().map(|p| p.x).collect();
    assert!((min(&xs) - 0.05).abs() < tol(1e-12) && (max(&xs) - 0.55).abs() < tol(1e-12));
    assert!(b.position.iter().all(|p| p.z < 0.0));
    // Open top: no particle above the box.
    let b = box_container(inner, s, 3, Walls::ALL.without_max(2)).unwrap();
    assert!(b.position.iter().all(|p| p.z < inner.max.z));
    check_box(inner, s, 3, Walls::ALL.without_max(2), true);
}

#[test]
fn leftover_slab_gets_one_line_at_its_centre() {
    let s = 0.1;
    // x: 4 cells and a leftover of 0.6 spacings; y: 3 cells and 0.03 (below the threshold);
    // z: 2 cells exactly.
    let inner = Aabb::new(vector(0.0, 0.0, 0.0), vector(0.46, 0.303, 0.2));
    for layers in 1..=3 {
        check_box(inner, s, layers, Walls::ALL, false);
        check_box(inner, s, layers, Walls::ALL.without_max(2), false);
        check_box(inner, s, layers, Walls::ALL.without_max(0), false);
    }
    let b = box_container(inner, s, 2, Walls::ALL).unwrap();
    let floor = |a: usize| {
        let mut c: Vec<Real> = b
            .position
            .iter()
            .filter(|p| (p.z + 0.05).abs() < tol(1e-9))
            .map(|p| p[a])
            .collect();
        c.sort_by(Real::total_cmp);
        c.dedup_by(|x, y| (*x - *y).abs() < tol(1e-9));
        c
    };
    let expected_x = [-0.15, -0.05, 0.05, 0.15, 0.25, 0.35, 0.43, 0.51, 0.61];
    let expected_y = [-0.15, -0.05, 0.05, 0.15, 0.25, 0.353, 0.453];
    for (got, want) in [(floor(0), &expected_x[..]), (floor(1), &expected_y[..])] {
        assert_eq!(got.len(), want.len(), "{got:?}");
        assert!(
            got.iter().zip(want).all(|(g, w)| (g - w).abs() < tol(1e-9)),
            "{got:?}"
        );
    }
    // An open far face: the slab's line is 0.03 from the face, nothing beyond it.
    let b = box_container(inner, s, 2, Walls::ALL.without_max(0)).unwrap();
    let xs: Vec<Real> = b.position.iter().map(|p| p.x).collect();
    assert!((max(&xs) - 0.43).abs() < tol(1e-9));
    // A box thinner than a spacing on an axis without walls still has its floor.
    let thin = Aabb::new(vector(0.0, 0.0, 0.0), vector(0.04, 0.3, 0.3));
    let mut floor_only = Walls::NONE;
    floor_only.min[2] = true;
    let b = box_container(thin, s, 1, floor_only).unwrap();
    assert_eq!(b.len(), 3);
    assert!(b.position.iter().all(|p| (p.x - 0.02).abs() < tol(1e-9)));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn box_container_properties(
        spacing in 0.01f64..2.0,
        cells in prop::array::uniform3(1usize..6),
        fraction in prop::array::uniform3(0.0f64..0.99),
        use_fraction in any::<bool>(),
        layers in 1usize..4,
        min_flags in prop::array::uniform3(any::<bool>()),
        max_flags in prop::array::uniform3(any::<bool>()),
        origin in prop::array::uniform3(-10.0f64..10.0),
    ) {
        let spacing = spacing as Real;
        let walls = Walls { min: min_flags, max: max_flags };
        let origin = Vector::from_array(origin.map(|c| c as Real));
        let mut size = Vector::ZERO;
        for a in 0..3 {
            let extra = if use_fraction { fraction[a] as Real } else { 0.0 };
            size[a] = (cells[a] as Real + extra) * spacing;
        }
        let inner = Aabb::new(origin, origin + size);
        if walls == Walls::NONE {
            prop_assert!(box_container(inner, spacing, layers, walls).is_err());
        } else {
            check_box(inner, spacing, layers, walls, !use_fraction);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Plane patch

#[test]
fn plane_patch_lattice_behind_the_surface() {
    let s = 0.05;
    let normal = vector(1.0, 2.0, 2.0) / 3.0;
    let patch = PlanePatch {
        center: vector(0.3, -0.2, 1.0),
        normal: normal * 2.0, // normalised by the sampler
        u_axis: vector(1.0, 0.0, 0.0),
        size: [1.0, 0.6],
    };
    let layers = 3;
    let b = plane_patch(&patch, s, layers).unwrap();
    assert_eq!(b.len(), 3 * 20 * 12);
    assert!(all_unit(&b.normal));
    assert!(b.normal.iter().all(|n| (*n - normal).length() < tol(1e-12)));
    let u = (patch.u_axis - normal * normal.dot(patch.u_axis)).normalize();
    let v = normal.cross(u);
    for p in &b.position {
        let d = (*p - patch.center).dot(normal);
        let k = (-d / s - 0.5).round();
        assert!((-d - (k + 0.5) * s).abs() < tol(1e-9) && k >= 0.0 && (k as usize) < layers);
        // Inside the rectangle, half a spacing from its edges.
        let (a, bb) = ((*p - patch.center).dot(u), (*p - patch.center).dot(v));
        assert!(a.abs() <= 0.5 - 0.5 * s + tol(1e-9) && bb.abs() <= 0.3 - 0.5 * s + tol(1e-9));
    }
    let grid = PointGrid::new(&b.position, s);
    let nn = grid.nearest_neighbor_distances();
    assert!((min(&nn) - s).abs() < tol(1e-9) && (max(&nn) - s).abs() < tol(1e-9));
    // Coverage of the rectangle by the first layer.
    let first: Vec<Vector> = b
        .position
        .iter()
        .copied()
        .filter(|p| ((*p - patch.center).dot(normal) + 0.5 * s).abs() < tol(1e-9))
        .collect();
    let first_grid = PointGrid::new(&first, s);
    let mut rng = Rng::new(3);
    for _ in 0..500 {
        let q = patch.center + u * rng.range(-0.5, 0.5) + v * rng.range(-0.3, 0.3);
        assert!(first_grid.nearest(q, None) <= 0.8661 * s);
    }
}

#[test]
fn plane_patch_side_not_a_multiple_tiles_its_rectangle() {
    // 1.61 m at 0.025: 65 lines at 1.61 / 65 (the old rounding gave 64 lines at 0.025, falling
    // short of each edge by a fifth of a spacing); 0.33 m at 0.05: 7 lines at 0.33 / 7 (the old
    // rounding gave 7 at 0.05, overhanging each edge by a fifth of a spacing); 0.02 m: one line in the middle.
    let s = 0.025;
    let patch = PlanePatch {
        center: vector(0.5, 0.5, 0.0),
        normal: vector(0.0, 0.0, 1.0),
        u_axis: vector(1.0, 0.0, 0.0),
        size: [1.61, 0.02],
    };
    let b = plane_patch(&patch, s, 2).unwrap();
    assert_eq!(b.len(), 2 * 65);
    let xs: Vec<Real> = b.position.iter().map(|p| p.x).collect();
    let step = 1.61 / 65.0;
    assert!((min(&xs) - (0.5 - 0.805 + 0.5 * step)).abs() < tol(1e-9));
    assert!((max(&xs) - (0.5 + 0.805 - 0.5 * step)).abs() < tol(1e-9));
    assert!(b.position.iter().all(|p| (p.y - 0.5).abs() < tol(1e-12)));
    let patch = PlanePatch {
        size: [0.33, 0.6],
        ..patch
    };
    let b = plane_patch(&patch, 0.05, 1).unwrap();
    assert_eq!(b.len(), 7 * 12);
    let xs: Vec<Real> = b.position.iter().map(|p| p.x).collect();
    assert!((max(&xs) - (0.5 + 0.165 - 0.5 * 0.33 / 7.0)).abs() < tol(1e-9));
    // The side that is a multiple keeps the spacing exactly.
    let ys: Vec<Real> = b.position.iter().map(|p| p.y).collect();
    assert!((max(&ys) - (0.5 + 0.3 - 0.025)).abs() < tol(1e-12));
}

// ---------------------------------------------------------------------------------------------
// Sphere

#[test]
fn sphere_shells_are_uniform_and_radial() {
    let s = 0.05;
    let (c, radius, layers) = (vector(1.0, -2.0, 0.5), 0.5, 2);
    let b = sphere(c, radius, s, layers).unwrap();
    assert!(all_unit(&b.normal));
    for k in 0..layers {
        let r = radius - (k as Real + 0.5) * s;
        let shell: Vec<usize> = (0..b.len())
            .filter(|&i| ((b.position[i] - c).length() - r).abs() < tol(1e-9))
            .collect();
        let expected = (4.0 * PI * r * r / (s * s)).round() as usize;
        assert_eq!(shell.len(), expected, "shell {k}");
        let pts: Vec<Vector> = shell.iter().map(|&i| b.position[i]).collect();
        let grid = PointGrid::new(&pts, s);
        let nn = grid.nearest_neighbor_distances();
        assert!(min(&nn) > 0.75 * s, "shell {k}: min nn {}", min(&nn) / s);
        assert!(
            (mean(&nn) / s - 0.95).abs() < 0.12,
            "mean nn {}",
            mean(&nn) / s
        );
        let mut rng = Rng::new(11 + k as u64);
        let mut worst: Real = 0.0;
        for _ in 0..2000 {
            worst = worst.max(grid.nearest(c + rng.direction() * r, None));
        }
        assert!(worst < 0.8 * s, "shell {k}: coverage {}", worst / s);
    }
    assert_eq!(
        b.len(),
        (0..layers)
            .map(|k| {
                let r = radius - (k as Real + 0.5) * s;
                (4.0 * PI * r * r / (s * s)).round() as usize
            })
            .sum::<usize>()
    );
    for (p, n) in b.position.iter().zip(&b.normal) {
        assert!((*n - (*p - c).normalize()).length() < tol(1e-9));
        assert!((*p - c).length() < radius);
    }
}

// ---------------------------------------------------------------------------------------------
// Cylinder

/// Signed distance to a solid cylinder along +z from the origin (negative inside).
fn cylinder_sdf(p: Vector, radius: Real, height: Real) -> Real {
    let radial = (p.x * p.x + p.y * p.y).sqrt() - radius;
    let axial = (-p.z).max(p.z - height);
    if radial > 0.0 && axial > 0.0 {
        (radial * radial + axial * axial).sqrt()
    } else {
        radial.max(axial)
    }
}

#[test]
fn cylinder_surface_sampling() {
    let s = 0.05;
    let (radius, height, layers) = (0.4, 0.9, 2);
    // Tilted axis: compare in the cylinder's own frame.
    let axis = vector(0.0, 1.0, 1.0).normalize();
    let base = vector(0.2, 0.1, -0.3);
    let cyl = Cylinder {
        base,
        axis: axis * 3.0,
        radius,
        height,
    };
    let b = cylinder(&cyl, s, layers).unwrap();
    assert!(b.is_consistent() && all_unit(&b.normal));
    let (e1, e2) = axis.any_orthonormal_pair();
    let local = |p: Vector| {
        let d = p - base;
        vector(d.dot(e1), d.dot(e2), d.dot(axis))
    };
    let local_n = |n: Vector| vector(n.dot(e1), n.dot(e2), n.dot(axis));
    for (p, n) in b.position.iter().zip(&b.normal) {
        let (q, m) = (local(*p), local_n(*n));
        let depth = -cylinder_sdf(q, radius, height);
        let k = (depth / s - 0.5).round();
        assert!((depth - (k + 0.5) * s).abs() < tol(1e-9) && k >= 0.0 && (k as usize) < layers);
        // Out of the solid: the signed distance grows along the normal.
        assert!(cylinder_sdf(q + m * 0.1 * s, radius, height) > cylinder_sdf(q, radius, height));
    }
    let pos_local: Vec<Vector> = b.position.iter().map(|&p| local(p)).collect();
    let grid = PointGrid::new(&pos_local, s);
    let nn = grid.nearest_neighbor_distances();
    assert!(min(&nn) > 0.7 * s, "min nn {}", min(&nn) / s);
    assert!(max(&nn) < 1.2 * s, "max nn {}", max(&nn) / s);
    // Coverage of the first layer's surface: mantle and caps of the inset cylinder.
    let first: Vec<Vector> = pos_local
        .iter()
        .copied()
        .filter(|q| (cylinder_sdf(*q, radius, height) + 0.5 * s).abs() < tol(1e-9))
        .collect();
    let first_grid = PointGrid::new(&first, s);
    let (r0, z0, z1) = (radius - 0.5 * s, 0.5 * s, height - 0.5 * s);
    let mut rng = Rng::new(5);
    let mut worst: Real = 0.0;
    for i in 0..3000 {
        let phi = rng.range(0.0, 2.0 * PI);
        let q = match i % 3 {
            0 => vector(r0 * phi.cos(), r0 * phi.sin(), rng.range(z0, z1)),
            _ => {
                let rho = r0 * rng.unit().sqrt();
                let z = if i % 3 == 1 { z0 } else { z1 };
                vector(rho * phi.cos(), rho * phi.sin(), z)
            }
        };
        worst = worst.max(first_grid.nearest(q, None));
    }
    assert!(worst < 0.85 * s, "coverage {}", worst / s);
}

// ---------------------------------------------------------------------------------------------
// Meshes

/// Signed distance to a convex polytope given by its outward face planes (exact inside).
fn polytope_sdf(p: Vector, planes: &[(Vector, Real)]) -> Real {
    planes
        .iter()
        .map(|&(n, d)| n.dot(p) - d)
        .fold(Real::NEG_INFINITY, Real::max)
}

fn planes_of(mesh: &TriangleMesh) -> Vec<(Vector, Real)> {
    let mut planes: Vec<(Vector, Real)> = Vec::new();
    for t in 0..mesh.triangles.len() {
        let n = mesh.triangle_normal(t);
        let d = n.dot(mesh.corners(t)[0]);
        if !planes
            .iter()
            .any(|&(m, e)| (m - n).length() < tol(1e-9) && (e - d).abs() < tol(1e-9))
        {
            planes.push((n, d));
        }
    }
    planes
}

/// Checks a sampling of a convex mesh: spacing, depth of each layer, normals out of the solid,
/// and coverage of the first layer's inset surface.
fn check_convex_mesh(mesh: &TriangleMesh, b: &BoundaryParticles, s: Real, layers: usize) {
    let planes = planes_of(mesh);
    assert!(b.is_consistent() && all_unit(&b.normal));
    for (p, n) in b.position.iter().zip(&b.normal) {
        let sdf = polytope_sdf(*p, &planes);
        // The sampler drops candidates more than 1 % shallower than the layer depth.
        assert!(sdf < -0.5 * s * 0.99, "{p:?} at {sdf}");
        assert!(
            sdf > -(layers as Real - 0.5) * s - tol(1e-3 * s),
            "{p:?} at {sdf}"
        );
        assert!(
            polytope_sdf(*p + *n * 0.1 * s, &planes) > sdf,
            "normal {n:?} at {p:?}"
        );
    }
    let grid = PointGrid::new(&b.position, s);
    let nn = grid.nearest_neighbor_distances();
    assert!(
        min(&nn) >= 0.95 * s * (1.0 - tol(1e-5)),
        "min nn {}",
        min(&nn) / s
    );
    assert!(
        (mean(&nn) / s - 1.0).abs() < 0.1,
        "mean nn {}",
        mean(&nn) / s
    );
    // Coverage: random points of each face, moved to the first layer's depth, clipped to the
    // inset polytope.
    let first: Vec<Vector> = b
        .position
        .iter()
        .copied()
        .filter(|p| polytope_sdf(*p, &planes) > -s)
        .collect();
    let first_grid = PointGrid::new(&first, s);
    let mut rng = Rng::new(99);
    let mut worst: Real = 0.0;
    let mut tested = 0;
    while tested < 3000 {
        let t = (rng.next_u64() % mesh.triangles.len() as u64) as usize;
        let [a, bb, c] = mesh.corners(t);
        let (mut u, mut v) = (rng.unit(), rng.unit());
        if u + v > 1.0 {
            (u, v) = (1.0 - u, 1.0 - v);
        }
        let q = a + (bb - a) * u + (c - a) * v - mesh.triangle_normal(t) * 0.5 * s;
        if polytope_sdf(q, &planes) > -0.5 * s + tol(1e-9) {
            continue; // beyond the inset face, near an edge
        }
        tested += 1;
        worst = worst.max(first_grid.nearest(q, None));
    }
    assert!(worst < 1.2 * s, "coverage {}", worst / s);
}

#[test]
fn cube_obj_file_is_sampled_with_outward_normals() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/cube.obj");
    let mesh = TriangleMesh::read_obj(path).unwrap();
    assert_eq!(mesh.vertices.len(), 8);
    assert_eq!(mesh.triangles.len(), 12);
    assert!((mesh.signed_volume() - 1.0).abs() < tol(1e-12));
    assert!((mesh.area() - 6.0).abs() < tol(1e-12));
    let s = 0.1;
    for layers in [1, 2] {
        let b = sample_mesh(&mesh, s, layers).unwrap();
        check_convex_mesh(&mesh, &b, s, layers);
        // About one particle per spacing^2 of each inset surface.
        let inset: Real = (0..layers)
            .map(|k| {
                let e = 1.0 - 2.0 * (k as Real + 0.5) * s;
                6.0 * e * e / (s * s)
            })
            .sum();
        let ratio = b.len() as Real / inset;
        assert!(
            (0.85..1.15).contains(&ratio),
            "{} particles, {ratio}",
            b.len()
        );
        // Deterministic.
        assert_eq!(b, sample_mesh(&mesh, s, layers).unwrap());
    }
    // The corners are kept: a particle sits on each inset corner.
    let b = sample_mesh(&mesh, s, 1).unwrap();
    for corner in 0..8 {
        let c = vector(
            if corner & 1 == 0 { 0.05 } else { 0.95 },
            if corner & 2 == 0 { 0.05 } else { 0.95 },
            if corner & 4 == 0 { 0.05 } else { 0.95 },
        );
        let i = b
            .position
            .iter()
            .position(|p| (*p - c).length() < tol(1e-3 * s))
            .expect("corner particle");
        let diagonal = (c - Vector::splat(0.5)).normalize();
        assert!((b.normal[i] - diagonal).length() < tol(1e-9));
    }
}

/// An icosahedron of circumradius ~1.9 as OBJ text, every face wound clockwise seen from
/// outside (inward normals) unless `outward`.
fn icosahedron_obj(outward: bool) -> String {
    let phi = (1.0 + (5.0 as Real).sqrt()) / 2.0;
    let mut v = Vec::new();
    for a in [-1.0, 1.0] {
        for b in [-phi, phi] {
            v.push(vector(0.0, a, b));
            v.push(vector(a, b, 0.0));
            v.push(vector(b, 0.0, a));
        }
    }
    let mut text = String::from("# icosahedron\n");
    for p in &v {
        text += &format!("v {} {} {}\n", p.x, p.y, p.z);
    }
    let edge = |i: usize, j: usize| ((v[i] - v[j]).length() - 2.0).abs() < tol(1e-9);
    for i in 0..12 {
        for j in i + 1..12 {
            for k in j + 1..12 {
                if edge(i, j) && edge(j, k) && edge(i, k) {
                    let n = (v[j] - v[i]).cross(v[k] - v[i]);
                    let ccw = n.dot(v[i]) > 0.0;
                    let (b, c) = if ccw == outward { (j, k) } else { (k, j) };
                    text += &format!("f {} {} {}\n", i + 1, b + 1, c + 1);
                }
            }
        }
    }
    text
}

#[test]
fn inward_wound_mesh_is_flipped() {
    let inward = TriangleMesh::from_obj_str(&icosahedron_obj(false)).unwrap();
    let outward = TriangleMesh::from_obj_str(&icosahedron_obj(true)).unwrap();
    assert_eq!(inward.triangles.len(), 20);
    assert!(inward.signed_volume() > 0.0 && outward.signed_volume() > 0.0);
    let s = 0.15;
    for mesh in [&inward, &outward] {
        let b = sample_mesh(mesh, s, 2).unwrap();
        check_convex_mesh(mesh, &b, s, 2);
    }
    // Sampling a mesh built in code with inward winding (orientation not fixed) still gives
    // outward normals.
    let mut raw = inward.clone();
    for t in &mut raw.triangles {
        t.swap(1, 2);
    }
    assert!(raw.signed_volume() < 0.0);
    let b = sample_mesh(&raw, s, 1).unwrap();
    check_convex_mesh(&inward, &b, s, 1);
}

// ---------------------------------------------------------------------------------------------
// Merging

#[test]
fn samplings_merge_into_one_set() {
    let s = 0.1;
    let walls = box_container(
        Aabb::new(Vector::ZERO, vector(2.0, 1.0, 1.0)),
        s,
        2,
        Walls::ALL.without_max(2),
    )
    .unwrap();
    let mut ball = sphere(vector(1.0, 0.5, 0.5), 0.25, s, 1).unwrap();
    ball.set_velocity(vector(0.0, 0.0, 1.0));
    let (nw, nb) = (walls.len(), ball.len());
    let mut merged = BoundaryParticles::merge([walls.clone(), ball.clone()]);
    assert_eq!(merged.len(), nw + nb);
    assert!(merged.is_consistent());
    assert_eq!(&merged.position[..nw], &walls.position[..]);
    assert_eq!(&merged.normal[nw..], &ball.normal[..]);
    assert!(merged.velocity[nw..].iter().all(|v| v.z == 1.0));
    assert!(merged.velocity[..nw].iter().all(|v| *v == Vector::ZERO));
    let mut more = plane_patch(
        &PlanePatch {
            center: vector(1.0, 0.5, 1.5),
            normal: vector(0.0, 0.0, -1.0),
            u_axis: vector(1.0, 0.0, 0.0),
            size: [1.0, 1.0],
        },
        s,
        1,
    )
    .unwrap();
    let np = more.len();
    merged.append(&mut more);
    assert!(more.is_empty());
    assert_eq!(merged.len(), nw + nb + np);
    assert!(merged.is_consistent());
}

/// An L-shaped prism (non-convex: one concave edge), the L polygon fanned from its reflex
/// vertex.
fn l_prism_obj() -> String {
    let l = [
        (1.0, 1.0),
        (1.0, 2.0),
        (0.0, 2.0),
        (0.0, 0.0),
        (2.0, 0.0),
        (2.0, 1.0),
    ];
    let mut text = String::new();
    for z in [0.0, 1.0] {
        for (x, y) in l {
            text += &format!("v {x} {y} {z}\n");
        }
    }
    // Bottom (1..6) reversed, top (7..12) counter-clockwise, sides as quads.
    text += "f 1 6 5 4 3 2\nf 7 8 9 10 11 12\n";
    for i in 0..6 {
        let j = (i + 1) % 6;
        text += &format!("f {} {} {} {}\n", i + 1, j + 1, j + 7, i + 7);
    }
    text
}

/// Distance from a point inside the L prism to its surface.
fn l_prism_depth(p: Vector) -> Real {
    let l = [
        (1.0, 1.0),
        (1.0, 2.0),
        (0.0, 2.0),
        (0.0, 0.0),
        (2.0, 0.0),
        (2.0, 1.0),
    ];
    let mut d = p.z.min(1.0 - p.z);
    for i in 0..6 {
        let (a, b) = (l[i], l[(i + 1) % 6]);
        let (a, b) = (vector(a.0, a.1, 0.0), vector(b.0, b.1, 0.0));
        let q = vector(p.x, p.y, 0.0);
        let t = ((q - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
        d = d.min((q - (a + (b - a) * t)).length());
    }
    d
}

fn inside_l_prism(p: Vector) -> bool {
    let in_l = (0.0..2.0).contains(&p.x) && (0.0..2.0).contains(&p.y) && !(p.x > 1.0 && p.y > 1.0);
    in_l && (0.0..1.0).contains(&p.z)
}

#[test]
fn non_convex_mesh_keeps_depth_and_outward_normals() {
    let mesh = TriangleMesh::from_obj_str(&l_prism_obj()).unwrap();
    assert!((mesh.signed_volume() - 3.0).abs() < tol(1e-12));
    let s = 0.1;
    let layers = 2;
    let b = sample_mesh(&mesh, s, layers).unwrap();
    assert!(all_unit(&b.normal));
    for (p, n) in b.position.iter().zip(&b.normal) {
        assert!(inside_l_prism(*p), "{p:?}");
        let depth = l_prism_depth(*p);
        assert!(
            depth > 0.5 * s * 0.99 - tol(1e-12),
            "{p:?} at depth {depth}"
        );
        // Inner layers meet at a mitre in the concave edge, sqrt(2) deeper than elsewhere (as
        // in the corners of the box container).
        let mitre = if (p.x - 1.0).abs().max((p.y - 1.0).abs()) < layers as Real * s {
            Real::sqrt(2.0)
        } else {
            1.0
        };
        assert!(
            depth < mitre * (layers as Real - 0.5) * s + tol(1e-9),
            "{p:?} at depth {depth}"
        );
        // Out of the solid: towards the surface (or out of it).
        let q = *p + *n * 0.2 * s;
        assert!(
            !inside_l_prism(q) || l_prism_depth(q) < depth,
            "{p:?} {n:?}"
        );
    }
    let grid = PointGrid::new(&b.position, s);
    let nn = grid.nearest_neighbor_distances();
    assert!(min(&nn) >= 0.95 * s * (1.0 - tol(1e-5)));
    assert!(
        (mean(&nn) / s - 1.0).abs() < 0.1,
        "mean nn {}",
        mean(&nn) / s
    );
    // The concave edge (x = 1 or y = 1 at the reflex corner) is covered at the first depth.
    let first: Vec<Vector> = b
        .position
        .iter()
        .copied()
        .filter(|p| l_prism_depth(*p) < s)
        .collect();
    let first_grid = PointGrid::new(&first, s);
    for i in 0..=16 {
        let z = 0.05 + 0.9 * i as Real / 16.0;
        let q = vector(1.05, 1.05, z);
        assert!(first_grid.nearest(q, None) < 1.2 * s, "{q:?}");
    }
}
