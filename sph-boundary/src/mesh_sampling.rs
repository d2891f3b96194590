//! Surface sampling of triangle meshes.

use std::collections::{BTreeMap, HashMap};
use std::path::PathBuf;

use sph_kernels::math::{Matrix, Real, Vector};

use crate::error::{BoundaryError, ROUNDING, check_count, check_layers, check_length};
use crate::{BoundaryParticles, TriangleMesh};

/// Candidate points are generated this many times denser than the spacing, then thinned.
const CANDIDATES_PER_SPACING: Real = 4.0;
/// Minimum distance between particles, in spacings. Greedy thinning at exactly the spacing
/// leaves a sparse packing (0.78 particles per spacing^2 on a cube); at 0.95 it gives about one
/// per spacing^2 (0.95) with a mean nearest-neighbour distance of 0.98 spacings.
const MIN_DISTANCE_FACTOR: Real = 0.95;
/// Adjacent triangles whose normals differ by more than this angle (cosine) form a feature edge
/// whose points are placed before the others, so that edges and corners are kept sharp.
const FEATURE_COS: Real = 0.866; // about cos 30 degrees
/// Largest inward offset of an edge or corner point, in units of the layer depth (very sharp
/// edges would otherwise push it far away).
const MAX_OFFSET_FACTOR: Real = 4.0;

/// A point on the surface with its particle normal and the offset direction along which inner
/// layers move inward (`m . n_t = 1` for every adjacent triangle normal `n_t`, so that layer
/// depths are measured from each adjacent face).
#[derive(Clone, Copy)]
struct Candidate {
    point: Vector,
    normal: Vector,
    offset: Vector,
}

/// Least-squares direction `m` with `m . n_i = 1` for the weighted normals, regularised so that
/// a smooth vertex (all normals alike) gets `m ~ n`.
fn offset_direction(normals: &[(Vector, Real)]) -> Vector {
    let total: Real = normals.iter().map(|&(_, w)| w).sum();
    if total <= 0.0 {
        return Vector::ZERO;
    }
    let mut a = Matrix::from_diagonal(Vector::splat(1.0e-6 * total));
    let mut b = Vector::ZERO;
    for &(n, w) in normals {
        a += Matrix::from_cols(n * n.x, n * n.y, n * n.z) * w;
        b += n * w;
    }
    let m = a.inverse() * b;
    let len = m.length();
    if !m.is_finite() || len == 0.0 {
        return Vector::ZERO;
    }
    if len > MAX_OFFSET_FACTOR {
        m * (MAX_OFFSET_FACTOR / len)
    } else {
        m
    }
}

/// Whether some pair of the normals differs by more than the feature angle.
fn is_feature(normals: &[(Vector, Real)]) -> bool {
    normals
        .iter()
        .enumerate()
        .any(|(i, a)| normals[i + 1..].iter().any(|b| a.0.dot(b.0) < FEATURE_COS))
}

/// A fast hasher for integer cell keys (FxHash-style multiply-rotate); the maps are only
/// queried, never iterated, so the hash does not affect the result.
#[derive(Default, Clone, Copy)]
struct CellHasher(u64);

impl std::hash::Hasher for CellHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(u64::from(b));
        }
    }

    fn write_u64(&mut self, x: u64) {
        self.0 = (self.0.rotate_left(5) ^ x).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }

    fn write_i64(&mut self, x: i64) {
        self.write_u64(x as u64);
    }

    fn write_usize(&mut self, x: usize) {
        self.write_u64(x as u64);
    }
}

type CellMap<V> = HashMap<[i64; 3], V, std::hash::BuildHasherDefault<CellHasher>>;

/// Fraction of the layer depth by which an inset candidate may be closer to the surface than
/// the depth (candidates of one face moved inward near a convex edge end up too close to the
/// other face and are dropped; the edge's own candidates take their place).
const DEPTH_TOLERANCE: Real = 0.01;

/// Closest point of triangle `abc` to `p` (Ericson, Real-Time Collision Detection, 5.1.5).
fn closest_point_on_triangle(p: Vector, a: Vector, b: Vector, c: Vector) -> Vector {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let d3 = ab.dot(bp);
    let d4 = ac.dot(bp);
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let d5 = ab.dot(cp);
    let d6 = ac.dot(cp);
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = 1.0 / (va + vb + vc);
    a + ab * (vb * denom) + ac * (vc * denom)
}

/// The triangles of a mesh binned on a uniform grid by their bounding boxes, to test whether a
/// point lies within a given distance of the surface.
struct TriangleGrid<'a> {
    corners: &'a [[Vector; 3]],
    cell: Real,
    cells: CellMap<Vec<u32>>,
}

impl<'a> TriangleGrid<'a> {
    /// Bins each triangle in the cells its plane crosses, column by column along the axis
    /// closest to its normal (conservatively: a few cells near the triangle that it misses may
    /// list it too), so that large tilted triangles do not fill their whole bounding box.
    fn new(corners: &'a [[Vector; 3]], cell: Real) -> Self {
        let mut cells: CellMap<Vec<u32>> = CellMap::default();
        for (t, c) in corners.iter().enumerate() {
            let lo_p = c[0].min(c[1]).min(c[2]);
            let hi_p = c[0].max(c[1]).max(c[2]);
            let (lo, hi) = (cell_key(lo_p, cell), cell_key(hi_p, cell));
            let n = (c[1] - c[0]).cross(c[2] - c[0]);
            let abs = n.abs();
            // Column axis d: the largest normal component; u, v the others.
            let d = if abs.x >= abs.y && abs.x >= abs.z {
                0
            } else if abs.y >= abs.z {
                1
            } else {
                2
            };
            let (u, v) = ((d + 1) % 3, (d + 2) % 3);
            let offset = n.dot(c[0]);
            for i in lo[u]..=hi[u] {
                for j in lo[v]..=hi[v] {
                    // Range of the plane's d coordinate over the column's square, clipped to
                    // the triangle's bounding box.
                    let mut d_lo = hi_p[d];
                    let mut d_hi = lo_p[d];
                    for (a, b) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
                        let x_u = ((i + a) as Real * cell).clamp(lo_p[u], hi_p[u]);
                        let x_v = ((j + b) as Real * cell).clamp(lo_p[v], hi_p[v]);
                        let x_d = (offset - n[u] * x_u - n[v] * x_v) / n[d];
                        d_lo = d_lo.min(x_d);
                        d_hi = d_hi.max(x_d);
                    }
                    let k_lo = ((d_lo.max(lo_p[d]) / cell).floor() as i64).max(lo[d]);
                    let k_hi = ((d_hi.min(hi_p[d]) / cell).floor() as i64).min(hi[d]);
                    for k in k_lo..=k_hi {
                        let mut key = [0i64; 3];
                        key[u] = i;
                        key[v] = j;
                        key[d] = k;
                        cells.entry(key).or_default().push(t as u32);
                    }
                }
            }
        }
        Self {
            corners,
            cell,
            cells,
        }
    }

    /// Whether some triangle is closer to `p` than `distance` (at most the cell size).
    fn any_closer(&self, p: Vector, distance: Real) -> bool {
        let d2 = distance * distance;
        let [x, y, z] = cell_key(p, self.cell);
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    if let Some(list) = self.cells.get(&[x + dx, y + dy, z + dz]) {
                        for &t in list {
                            let [a, b, c] = self.corners[t as usize];
                            if (closest_point_on_triangle(p, a, b, c) - p).length_squared() < d2 {
                                return true;
                            }
                        }
                    }
                }
            }
        }
        false
    }
}

/// Grid cell of `p` for cell size `cell`.
fn cell_key(p: Vector, cell: Real) -> [i64; 3] {
    (p / cell).floor().to_array().map(|c| c as i64)
}

/// Greedy thinning: accepts a point when no accepted point is closer than `min_distance`.
struct Thinning {
    cell: Real,
    min_distance_sq: Real,
    grid: CellMap<Vec<u32>>,
    out: BoundaryParticles,
}

impl Thinning {
    fn new(min_distance: Real) -> Self {
        Self {
            cell: min_distance,
            // Exact multiples of the distance (lattice-like edges) must pass despite round-off.
            min_distance_sq: (min_distance * (1.0 - ROUNDING)).powi(2),
            grid: CellMap::default(),
            out: BoundaryParticles::new(),
        }
    }

    /// Whether no accepted particle is closer to `p` than the minimum distance.
    fn is_free(&self, p: Vector) -> bool {
        let [x, y, z] = cell_key(p, self.cell);
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    if let Some(list) = self.grid.get(&[x + dx, y + dy, z + dz]) {
                        let near = list.iter().any(|&j| {
                            (self.out.position[j as usize] - p).length_squared()
                                < self.min_distance_sq
                        });
                        if near {
                            return false;
                        }
                    }
                }
            }
        }
        true
    }

    /// Accepts `p` (which must be free).
    fn accept(&mut self, p: Vector, normal: Vector) {
        self.grid
            .entry(cell_key(p, self.cell))
            .or_default()
            .push(self.out.len() as u32);
        self.out.push(p, normal);
    }

    /// Accepts `p` if it is free and deep enough below the surface.
    fn offer(&mut self, p: Vector, normal: Vector, surface: &TriangleGrid, min_depth: Real) {
        // The cheap test first: most candidates fall near an accepted particle.
        if self.is_free(p) && !surface.any_closer(p, min_depth) {
            self.accept(p, normal);
        }
    }
}

/// Particles on the surface of a closed triangle mesh, `layers` layers, layer `k` at depth
/// `(k + 0.5) spacing` inside (the convention of all samplers here, see [`crate::sphere`]).
///
/// Deterministic area-covering sampling with a minimum distance: candidate points are laid
/// on every triangle, edge and vertex at a quarter of the spacing and moved inward to the
/// layer's depth (along the triangle normal, or for edges and vertices along the direction that
/// keeps the depth from every adjacent face); those that end up closer to the surface than the
/// depth (near convex edges and concave corners) are dropped, and the others are accepted
/// greedily when no accepted particle is closer than `0.95 spacing`: first the
/// corners and the points of feature edges (adjacent triangle normals more than 30 degrees
/// apart), so that sharp features are kept, then everything else triangle by triangle. No two
/// particles are closer than `0.95 spacing`, the mean nearest-neighbour distance is about
/// `spacing` (about one particle per `spacing^2` of surface), and every point of the inset
/// surface lies within about `spacing` of a particle.
///
/// Normals are the triangle normals, on edges and vertices the normalised (angle-weighted) sum
/// of the adjacent triangle normals; the winding is taken from the sign of the signed volume, so
/// the normals point out of the solid whichever way the file winds its faces. Degenerate
/// (zero-area) triangles and unreferenced vertices are ignored. Inner layers of strongly concave
/// or thin parts are approximate (the offset surface may fold; the minimum distance still holds).
pub fn sample_mesh(
    mesh: &TriangleMesh,
    spacing: Real,
    layers: usize,
) -> Result<BoundaryParticles, BoundaryError> {
    check_length("spacing", spacing)?;
    check_layers(layers)?;
    mesh.validate()?;
    let volume = mesh.signed_volume();
    let extent = sph_kernels::math::Aabb::from_points(&mesh.vertices)
        .map(|b| b.size().max_element())
        .unwrap_or(0.0);
    if !volume.is_finite() || volume.abs() <= 1.0e-9 * extent * extent * extent {
        return Err(BoundaryError::DegenerateMesh {
            path: PathBuf::from("<string>"),
            reason: format!("enclosed volume {volume} is zero, the orientation is undefined"),
        });
    }
    check_count(
        "mesh",
        2.0 * layers as Real * mesh.area() / (spacing * spacing),
    )?;
    let sign: Real = if volume > 0.0 { 1.0 } else { -1.0 };
    let step = spacing / CANDIDATES_PER_SPACING;

    // Triangle normals; degenerate triangles are dropped.
    let area_tolerance = 1.0e-12 * extent * extent;
    let triangles: Vec<(usize, Vector)> = (0..mesh.triangles.len())
        .filter(|&t| mesh.triangle_area(t) > area_tolerance)
        .map(|t| (t, mesh.triangle_normal(t) * sign))
        .filter(|(_, n)| *n != Vector::ZERO)
        .collect();

    // Adjacency: normals around each vertex (angle-weighted) and each edge.
    let mut vertex_normals: BTreeMap<u32, Vec<(Vector, Real)>> = BTreeMap::new();
    let mut edge_normals: BTreeMap<(u32, u32), Vec<(Vector, Real)>> = BTreeMap::new();
    for &(t, n) in &triangles {
        let idx = mesh.triangles[t];
        let p = mesh.corners(t);
        for c in 0..3 {
            let (a, b) = (p[(c + 1) % 3] - p[c], p[(c + 2) % 3] - p[c]);
            let angle = a.angle_between(b);
            vertex_normals.entry(idx[c]).or_default().push((n, angle));
            let (i, j) = (idx[c], idx[(c + 1) % 3]);
            edge_normals
                .entry((i.min(j), i.max(j)))
                .or_default()
                .push((n, 1.0));
        }
    }

    let mut priority = Vec::new();
    let mut rest = Vec::new();
    for (&v, normals) in &vertex_normals {
        let normal = normals
            .iter()
            .fold(Vector::ZERO, |s, &(n, w)| s + n * w)
            .normalize_or_zero();
        if normal == Vector::ZERO {
            continue;
        }
        let c = Candidate {
            point: mesh.vertices[v as usize],
            normal,
            offset: offset_direction(normals),
        };
        if is_feature(normals) {
            priority.push(c);
        } else {
            rest.push(c);
        }
    }
    let mut feature_edges = Vec::new();
    let mut smooth_edges = Vec::new();
    for (&(i, j), normals) in &edge_normals {
        let normal = normals
            .iter()
            .fold(Vector::ZERO, |s, &(n, _)| s + n)
            .normalize_or_zero();
        if normal == Vector::ZERO {
            continue;
        }
        let offset = offset_direction(normals);
        let (a, b) = (mesh.vertices[i as usize], mesh.vertices[j as usize]);
        let segments = ((b - a).length() / step).ceil().max(1.0) as usize;
        // A boundary edge (one triangle: an open mesh) or a crease is a feature.
        let target = if normals.len() != 2 || is_feature(normals) {
            &mut feature_edges
        } else {
            &mut smooth_edges
        };
        for q in 1..segments {
            target.push(Candidate {
                point: a.lerp(b, q as Real / segments as Real),
                normal,
                offset,
            });
        }
    }
    priority.append(&mut feature_edges);
    rest.append(&mut smooth_edges);
    let corners: Vec<[Vector; 3]> = triangles.iter().map(|&(t, _)| mesh.corners(t)).collect();
    let mut thinning = Thinning::new(spacing * MIN_DISTANCE_FACTOR);
    for k in 0..layers {
        let depth = (k as Real + 0.5) * spacing;
        let surface = TriangleGrid::new(&corners, depth.max(spacing));
        let min_depth = depth * (1.0 - DEPTH_TOLERANCE);
        for c in priority.iter().chain(rest.iter()) {
            thinning.offer(c.point - c.offset * depth, c.normal, &surface, min_depth);
        }
        // Triangle interiors, generated on the fly (they are most of the candidates).
        for &(t, n) in &triangles {
            triangle_interior(mesh.corners(t), step, |point| {
                thinning.offer(point - n * depth, n, &surface, min_depth);
            });
        }
    }
    if thinning.out.is_empty() {
        return Err(BoundaryError::Empty { what: "mesh" });
    }
    Ok(thinning.out)
}

/// Calls `emit` for points strictly inside the triangle, on rows parallel to its longest edge,
/// at most `step` apart along and across the rows.
fn triangle_interior(corners: [Vector; 3], step: Real, mut emit: impl FnMut(Vector)) {
    let longest = (0..3)
        .max_by(|&a, &b| {
            let la = (corners[(a + 1) % 3] - corners[a]).length_squared();
            let lb = (corners[(b + 1) % 3] - corners[b]).length_squared();
            la.total_cmp(&lb)
        })
        .unwrap_or(0);
    let p0 = corners[longest];
    let p1 = corners[(longest + 1) % 3];
    let p2 = corners[(longest + 2) % 3];
    let base = (p1 - p0).length();
    if base <= 0.0 {
        return;
    }
    let height = (p1 - p0).cross(p2 - p0).length() / base;
    let rows = (height / step).ceil().max(1.0) as usize;
    for r in 1..rows {
        let t = r as Real / rows as Real;
        let q0 = p0.lerp(p2, t);
        let q1 = p1.lerp(p2, t);
        let segments = ((q1 - q0).length() / step).ceil().max(1.0) as usize;
        for q in 1..segments {
            emit(q0.lerp(q1, q as Real / segments as Real));
        }
    }
}
