//! Walls of a box-shaped container on the fluid lattice.

use sph_kernels::math::{Aabb, Real, Vector};

use crate::BoundaryParticles;
use crate::error::{BoundaryError, ROUNDING, check_count, check_layers, check_length};

/// Which of the six faces of a box container carry a wall.
///
/// Switch a pair off on a periodic axis, and the top face off for an open tank.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Walls {
    /// Walls at `inner.min` on the x, y, z axes.
    pub min: [bool; 3],
    /// Walls at `inner.max` on the x, y, z axes.
    pub max: [bool; 3],
}

impl Default for Walls {
    fn default() -> Self {
        Self::ALL
    }
}

impl Walls {
    /// All six walls: a closed box.
    pub const ALL: Walls = Walls {
        min: [true; 3],
        max: [true; 3],
    };

    /// No wall.
    pub const NONE: Walls = Walls {
        min: [false; 3],
        max: [false; 3],
    };

    /// These walls without the one at `inner.max` on `axis` (an open top when `axis` points up).
    ///
    /// `axis` is 0, 1 or 2; other values leave the walls unchanged.
    pub fn without_max(mut self, axis: usize) -> Self {
        if let Some(w) = self.max.get_mut(axis) {
            *w = false;
        }
        self
    }

    /// These walls without the one at `inner.min` on `axis` (0, 1 or 2; others are ignored).
    pub fn without_min(mut self, axis: usize) -> Self {
        if let Some(w) = self.min.get_mut(axis) {
            *w = false;
        }
        self
    }

    /// These walls without both walls on every axis flagged in `periodic`.
    pub fn without_periodic(mut self, periodic: [bool; 3]) -> Self {
        for (axis, &p) in periodic.iter().enumerate() {
            if p {
                self.min[axis] = false;
                self.max[axis] = false;
            }
        }
        self
    }
}

/// Leftover, in spacings, above which the slab between the last fluid lattice cell and the
/// `max` face gets a lattice line of its own.
///
/// Below it the line is left out, so that sizes within round-off (or a little more) of a
/// multiple of the spacing keep the plain lattice: without the line a point of the slab is at
/// most `(1 + EXTRA_LINE_THRESHOLD) / 2 = 0.525` spacings from the lines on either side of it
/// at a wall, and `0.5 + EXTRA_LINE_THRESHOLD = 0.55` spacings from the last line at an open
/// face.
const EXTRA_LINE_THRESHOLD: Real = 0.05;

/// The lines of one axis inside the box (the tangential lines of the walls on the other
/// axes): the fluid lattice cells that fit, and where the extra line of the leftover slab lies,
/// if there is one.
struct InteriorLines {
    /// Fluid lattice cells `[min + i spacing, min + (i + 1) spacing]` that fit inside
    /// `[min, max]` (a float, so that absurd sizes can be refused before allocating).
    cells: Real,
    /// The centre of the leftover slab `[min + cells spacing, max]`, when it gets a line.
    extra: Option<Real>,
}

impl InteriorLines {
    fn new(min: Real, max: Real, spacing: Real, walled: bool) -> Self {
        // The tolerance keeps sizes that are multiples of the spacing exact despite round-off.
        let cells = ((max - min) / spacing + ROUNDING).floor().max(0.0);
        let slab = min + cells * spacing;
        // An axis without walls and too thin for a cell still needs one line, or the walls on
        // the other axes would have nothing to stand on.
        let needed = max - slab > EXTRA_LINE_THRESHOLD * spacing || (cells == 0.0 && !walled);
        Self {
            cells,
            extra: needed.then_some(0.5 * (slab + max)),
        }
    }

    /// How many lines lie inside the box.
    fn count(&self) -> Real {
        self.cells + if self.extra.is_some() { 1.0 } else { 0.0 }
    }
}

/// Where the lattice lines of one axis lie: the lines inside the box, then the wall layers
/// outside each face that has a wall.
struct AxisLattice {
    /// Coordinates, ascending.
    coords: Vec<Real>,
    /// Inward face normal component of each coordinate: +1 below `min`, -1 above `max`, 0
    /// inside.
    side: Vec<i8>,
}

impl AxisLattice {
    fn new(
        min: Real,
        max: Real,
        spacing: Real,
        layers: usize,
        wall_min: bool,
        wall_max: bool,
    ) -> Self {
        let mut coords = Vec::new();
        let mut side = Vec::new();
        if wall_min {
            for k in (0..layers).rev() {
                coords.push(min - (k as Real + 0.5) * spacing);
                side.push(1);
            }
        }
        let interior = InteriorLines::new(min, max, spacing, wall_min || wall_max);
        for i in 0..interior.cells as usize {
            coords.push(min + (i as Real + 0.5) * spacing);
            side.push(0);
        }
        if let Some(x) = interior.extra {
            coords.push(x);
            side.push(0);
        }
        if wall_max {
            for k in 0..layers {
                coords.push(max + (k as Real + 0.5) * spacing);
                side.push(-1);
            }
        }
        Self { coords, side }
    }
}

/// Walls of a box container whose inside `inner` is the fluid region.
///
/// The particles are the points of the fluid lattice `inner.min + (i + 0.5) spacing`, continued
/// outside the box, that lie outside `inner` beyond a face with a wall: layer `k` (from 0) sits
/// at distance `(k + 0.5) spacing` outside its face, so a fluid lattice filling the box and
/// these walls form one lattice. Along a face's tangential directions a wall extends over the
/// edges and corners shared with the other walls that are on, so that the container is closed;
/// it does not extend past a face without a wall (periodic axes, an open top).
///
/// Normals: the inward normal of the face (pointing into the fluid); on edges and corners the
/// normalised sum of the inward normals of the faces the particle lies beyond.
///
/// # Sizes that are not multiples of the spacing
///
/// The lattice still starts at `inner.min` and every wall layer keeps its depth outside its
/// face, so on an axis whose edge is `c spacing + g` (`0 < g < spacing`) a slab of width `g`
/// is left between the last fluid lattice cell and the `max` face. When `g` exceeds a twentieth
/// of the spacing, the walls on the other axes get one extra tangential line at the slab's
/// centre, `inner.max - g / 2`: it is `(spacing + g) / 2` (between 0.525 and 1 spacing) from
/// the last lattice line and from the first wall layer at `max`, and `g / 2` from an open `max`
/// face. (An axis thinner than a spacing has no lattice cell; its slab is the whole edge, and
/// an axis without walls gets its centre line in any case.) As a result:
///
/// - every point of a walled face, its edges and corners included, is within 0.55 spacings,
///   along each tangential axis, of a particle of the face's first layer (0.5 on multiples);
/// - no two particles are closer than half a spacing (one spacing on multiples);
/// - when every edge is a multiple of the spacing (up to round-off), no extra line is added
///   and the walls are the plain lattice above.
///
/// The extra line makes the walls denser than the lattice near that slab: a uniform lattice
/// volume `spacing^3` overestimates the wall there.
///
/// The particles are ordered by x, then y, then z lattice line; volumes are zero and velocities
/// zero.
pub fn box_container(
    inner: Aabb,
    spacing: Real,
    layers: usize,
    walls: Walls,
) -> Result<BoundaryParticles, BoundaryError> {
    check_length("spacing", spacing)?;
    check_layers(layers)?;
    if !inner.is_valid() {
        return Err(BoundaryError::InvalidBox {
            min: inner.min.to_array(),
            max: inner.max.to_array(),
        });
    }
    let mut lines: Real = 1.0;
    let mut interior: Real = 1.0;
    for a in 0..3 {
        let walled = walls.min[a] || walls.max[a];
        let n = InteriorLines::new(inner.min[a], inner.max[a], spacing, walled).count();
        let walls_on = (walls.min[a] as usize + walls.max[a] as usize) as Real;
        lines *= n + walls_on * layers as Real;
        interior *= n;
    }
    check_count("box container", lines - interior)?;
    let axes: [AxisLattice; 3] = std::array::from_fn(|a| {
        AxisLattice::new(
            inner.min[a],
            inner.max[a],
            spacing,
            layers,
            walls.min[a],
            walls.max[a],
        )
    });
    let mut out = BoundaryParticles::new();
    let [ax, ay, az] = &axes;
    for (&x, &sx) in ax.coords.iter().zip(&ax.side) {
        for (&y, &sy) in ay.coords.iter().zip(&ay.side) {
            for (&z, &sz) in az.coords.iter().zip(&az.side) {
                if sx == 0 && sy == 0 && sz == 0 {
                    continue; // fluid region
                }
                let n = Vector::new(Real::from(sx), Real::from(sy), Real::from(sz));
                out.push(Vector::new(x, y, z), n.normalize());
            }
        }
    }
    if out.is_empty() {
        return Err(BoundaryError::Empty {
            what: "box container",
        });
    }
    Ok(out)
}
