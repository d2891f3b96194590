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

/// Where the lattice lines of one axis lie: the fluid lattice inside the box, then the wall
/// layers outside each face that has a wall.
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
        // Fluid lattice lines min + (i + 0.5) spacing that fit inside the box; the tolerance
        // keeps sizes that are multiples of the spacing exact despite round-off.
        let cells = ((max - min) / spacing + ROUNDING).floor().max(0.0) as usize;
        for i in 0..cells {
            coords.push(min + (i as Real + 0.5) * spacing);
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
/// If an edge of `inner` is not an integer multiple of `spacing`, the lattice still starts at
/// `inner.min` and the wall at `inner.max` keeps its distance to that face, so the last gap on
/// that axis lies between `spacing` and `2 spacing`; no two particles are ever closer than
/// `spacing`.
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
    let mut cells: Real = 1.0;
    for a in 0..3 {
        let c = ((inner.max[a] - inner.min[a]) / spacing).floor();
        let walls_on = (walls.min[a] as usize + walls.max[a] as usize) as Real;
        lines *= c + walls_on * layers as Real;
        cells *= c;
    }
    check_count("box container", lines - cells)?;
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
