//! Mirror walls: the faces of box containers, represented by the mirror images ("ghosts") of the
//! fluid particles near them.
//!
//! A fluid particle closer than the support radius to a face of a container gets an image
//! reflected across that face; close to an edge or a corner it also gets the images reflected
//! across two and three faces. The images carry their source particle's mass, density and
//! pressure. Because the images move with the fluid, a fluid lattice sliding along a flat wall
//! sees exactly the same neighbourhood at every offset (no boundary lattice to ride over), every
//! box size works (nothing has to fit a lattice), and a particle next to a face has a complete
//! neighbourhood, as in the bulk.
//!
//! Velocities of the images (see [`Ghosts`]):
//! - the *mirror* velocity `M v` (the normal component reversed) is the kinematics of the image:
//!   the rate of change of any sum over images, the density above all;
//! - the *no-slip image* `2 v_wall - v` (per reflection) extends the velocity field oddly across
//!   the face, so that a viscosity operator sees the wall velocity exactly at the face.
//!
//! Faces are axis-aligned, so a reflection flips coordinates: the reflection across the faces
//! of several axes is one sign flip per axis.

use sph_kernels::math::{Aabb, Real, Vector};

use crate::error::BoundaryError;
use crate::{BoundaryParticles, Walls};

/// Sign vectors of the eight reflections: bit `a` of the index flips axis `a`.
const SIGNS: [Vector; 8] = {
    let mut s = [Vector::ONE; 8];
    let mut k = 0;
    while k < 8 {
        s[k] = Vector::new(
            if k & 1 != 0 { -1.0 } else { 1.0 },
            if k & 2 != 0 { -1.0 } else { 1.0 },
            if k & 4 != 0 { -1.0 } else { 1.0 },
        );
        k += 1;
    }
    s
};

/// The faces of one box whose inside is the fluid region.
#[derive(Debug, Clone, PartialEq)]
pub struct MirrorBox {
    inner: Aabb,
    walls: Walls,
    /// Whether the box bounds the tangential extent of its faces on each axis (not on periodic
    /// axes, where a face is an infinite plane).
    bounded: [bool; 3],
    /// Tangential velocity of each face, indexed `2 axis + side` (side 0 at `min`, 1 at `max`).
    face_velocity: [Vector; 6],
}

impl MirrorBox {
    /// The faces of `inner` that carry a wall in `walls`, with walls across periodic axes
    /// removed. Faces are bounded by the box on the other axes (a face of an open-top tank ends
    /// at the rim), except along periodic axes.
    pub fn new(inner: Aabb, walls: Walls, periodic: [bool; 3]) -> Result<Self, BoundaryError> {
        if !inner.is_valid() {
            return Err(BoundaryError::InvalidBox {
                min: inner.min.to_array(),
                max: inner.max.to_array(),
            });
        }
        let walls = walls.without_periodic(periodic);
        if walls == Walls::NONE {
            return Err(BoundaryError::Empty {
                what: "mirror container (every face is open or periodic)",
            });
        }
        Ok(Self {
            inner,
            walls,
            bounded: periodic.map(|p| !p),
            face_velocity: [Vector::ZERO; 6],
        })
    }

    /// Sets the velocity of face `2 axis + side` (a Couette lid, a conveyor floor). Faces do not
    /// move along their normal: the velocity must be tangential and finite.
    pub fn with_face_velocity(
        mut self,
        face: usize,
        velocity: Vector,
    ) -> Result<Self, BoundaryError> {
        if face >= 6 {
            return Err(BoundaryError::TooSmall {
                what: "face index",
                value: face as Real,
                spacing: 0.0,
                reason: "faces are numbered 0 to 5",
            });
        }
        if !velocity.is_finite() || velocity[face / 2] != 0.0 {
            return Err(BoundaryError::InvalidVector {
                what: "face velocity (must be finite and tangential to the face)",
                x: velocity.x,
                y: velocity.y,
                z: velocity.z,
            });
        }
        self.face_velocity[face] = velocity;
        Ok(self)
    }

    /// The fluid region.
    pub fn inner(&self) -> Aabb {
        self.inner
    }

    /// The faces that carry a wall.
    pub fn walls(&self) -> Walls {
        self.walls
    }

    /// Velocity of face `2 axis + side`.
    pub fn face_velocity(&self, face: usize) -> Vector {
        self.face_velocity[face]
    }

    /// Whether `x` lies in the box (closed) on every axis the box bounds.
    #[inline(always)]
    fn holds(&self, x: Vector) -> bool {
        (0..3).all(|a| !self.bounded[a] || (x[a] >= self.inner.min[a] && x[a] <= self.inner.max[a]))
    }

    /// Whether `x` lies in the box on every bounded axis other than `axis`.
    #[inline(always)]
    fn beside(&self, x: Vector, axis: usize) -> bool {
        (0..3).all(|a| {
            a == axis
                || !self.bounded[a]
                || (x[a] >= self.inner.min[a] && x[a] <= self.inner.max[a])
        })
    }

    /// Coordinate of face `2 axis + side`.
    #[inline(always)]
    fn face_coordinate(&self, face: usize) -> Real {
        if face.is_multiple_of(2) {
            self.inner.min[face / 2]
        } else {
            self.inner.max[face / 2]
        }
    }

    /// Whether face `2 axis + side` carries a wall.
    #[inline(always)]
    fn has_wall(&self, face: usize) -> bool {
        if face.is_multiple_of(2) {
            self.walls.min[face / 2]
        } else {
            self.walls.max[face / 2]
        }
    }
}

/// The mirror images of the fluid particles of one step (structure of arrays).
///
/// Image `g` is the reflection of fluid particle `source[g]` across the faces of the axes set in
/// `reflect[g]` (bit `a` for axis `a`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Ghosts {
    /// Positions.
    pub position: Vec<Vector>,
    /// Index of the source fluid particle (in the fluid order of the step).
    pub source: Vec<u32>,
    /// Reflected axes, one bit per axis.
    pub reflect: Vec<u8>,
    /// `w` of the no-slip image velocity `s v_source + w`, `s = (-1)^(reflections)`: twice the
    /// face velocity for one reflection (zero at resting walls).
    pub wall_velocity: Vec<Vector>,
}

impl Ghosts {
    /// Number of images.
    #[inline]
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// Whether there are none.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Removes every image, keeping the allocations.
    pub fn clear(&mut self) {
        self.position.clear();
        self.source.clear();
        self.reflect.clear();
        self.wall_velocity.clear();
    }

    /// The mirror image of vector `v` for image `g` (components of the reflected axes
    /// reversed): the image's velocity in the kinematics of the wall.
    #[inline(always)]
    pub fn mirror(&self, g: usize, v: Vector) -> Vector {
        v * SIGNS[self.reflect[g] as usize]
    }

    /// The no-slip image velocity of image `g` for source velocity `v`: `2 v_wall - v` for one
    /// reflection, composed for two and three.
    #[inline(always)]
    pub fn no_slip_image(&self, g: usize, v: Vector) -> Vector {
        if self.reflect[g].count_ones() % 2 == 1 {
            self.wall_velocity[g] - v
        } else {
            self.wall_velocity[g] + v
        }
    }

    /// Heap bytes held.
    pub fn heap_bytes(&self) -> usize {
        self.position.capacity() * std::mem::size_of::<Vector>()
            + self.source.capacity() * 4
            + self.reflect.capacity()
            + self.wall_velocity.capacity() * std::mem::size_of::<Vector>()
    }
}

/// All mirror containers of a scene.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MirrorWalls {
    boxes: Vec<MirrorBox>,
}

impl MirrorWalls {
    /// No walls.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a container.
    pub fn push(&mut self, container: MirrorBox) {
        self.boxes.push(container);
    }

    /// The containers.
    pub fn boxes(&self) -> &[MirrorBox] {
        &self.boxes
    }

    /// Whether there is no container.
    pub fn is_empty(&self) -> bool {
        self.boxes.is_empty()
    }

    /// Fills `out` with the images of the fluid particles at `positions` that lie closer than
    /// `reach` (the support radius) to a face of a container they are inside: one image per
    /// such face and one per combination of such faces on different axes (edges, corners).
    ///
    /// A particle is inside a container when it lies in its box on every axis the box bounds;
    /// particles that left it (over an open top) get no images from it. Images are ordered by
    /// source particle, then container, then reflection: the output does not depend on the
    /// thread count.
    pub fn generate(&self, positions: &[Vector], reach: Real, out: &mut Ghosts) {
        out.clear();
        for (i, &x) in positions.iter().enumerate() {
            for b in &self.boxes {
                if !b.holds(x) {
                    continue;
                }
                // Faces within reach, at most two per axis (a box thinner than 2 reach).
                let mut near = [[usize::MAX; 2]; 3];
                let mut any = false;
                for face in 0..6 {
                    if !b.has_wall(face) {
                        continue;
                    }
                    let d = (x[face / 2] - b.face_coordinate(face)).abs();
                    if d < reach {
                        near[face / 2][face % 2] = face;
                        any = true;
                    }
                }
                if !any {
                    continue;
                }
                // Every choice of (no face | one near face) per axis, except no face at all.
                for cx in 0..3 {
                    for cy in 0..3 {
                        for cz in 0..3 {
                            let choice = [cx, cy, cz];
                            let faces: [Option<usize>; 3] = std::array::from_fn(|a| {
                                (choice[a] > 0)
                                    .then(|| near[a][choice[a] - 1])
                                    .filter(|&f| f != usize::MAX)
                            });
                            if (0..3).any(|a| choice[a] > 0 && faces[a].is_none())
                                || faces.iter().all(Option::is_none)
                            {
                                continue;
                            }
                            let mut p = x;
                            let mut mask = 0u8;
                            let mut w = Vector::ZERO;
                            for (a, face) in faces.iter().enumerate() {
                                if let Some(f) = *face {
                                    p[a] = 2.0 * b.face_coordinate(f) - x[a];
                                    mask |= 1 << a;
                                    w = 2.0 * b.face_velocity[f] - w;
                                }
                            }
                            out.position.push(p);
                            out.source.push(i as u32);
                            out.reflect.push(mask);
                            out.wall_velocity.push(w);
                        }
                    }
                }
            }
        }
    }

    /// Puts back every fluid particle that crossed a face, or came closer to it than
    /// `min_distance`, at `min_distance` inside, and removes its velocity component into the
    /// face. Particles beyond a face by more than `window` are taken to be outside the
    /// container (a mirror wall is one-sided) and left alone. Returns how many particles moved:
    /// with a working pressure solver, a rare event.
    pub fn keep_inside(
        &self,
        positions: &mut [Vector],
        velocities: &mut [Vector],
        min_distance: Real,
        window: Real,
    ) -> usize {
        use rayon::prelude::*;
        positions
            .par_iter_mut()
            .zip(velocities.par_iter_mut())
            .with_min_len(sph_neighbors::parallel::CHUNK)
            .map(|(x, v)| {
                let mut moved = false;
                for b in &self.boxes {
                    for face in 0..6 {
                        if !b.has_wall(face) {
                            continue;
                        }
                        let axis = face / 2;
                        if !b.beside(*x, axis) {
                            continue;
                        }
                        // Distance from the face, positive inside.
                        let inward: Real = if face.is_multiple_of(2) { 1.0 } else { -1.0 };
                        let d = inward * (x[axis] - b.face_coordinate(face));
                        if d < min_distance && d > -window {
                            x[axis] = b.face_coordinate(face) + inward * min_distance;
                            if inward * v[axis] < 0.0 {
                                v[axis] = 0.0;
                            }
                            moved = true;
                        }
                    }
                }
                usize::from(moved)
            })
            .sum()
    }

    /// Boundary particles on the faces (one layer at the face, normals into the fluid,
    /// spacing `spacing`), for drawing the walls: mirror walls have no particles of their own.
    pub fn outline(&self, spacing: Real) -> Result<BoundaryParticles, BoundaryError> {
        let mut out = BoundaryParticles::new();
        for b in &self.boxes {
            let mut part = crate::box_container(b.inner, spacing, 1, b.walls)?;
            out.append(&mut part);
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_box() -> MirrorWalls {
        let mut w = MirrorWalls::new();
        w.push(
            MirrorBox::new(Aabb::new(Vector::ZERO, Vector::ONE), Walls::ALL, [false; 3]).unwrap(),
        );
        w
    }

    #[test]
    fn faces_edges_and_corners_give_one_two_and_seven_images() {
        let w = unit_box();
        let mut g = Ghosts::default();
        w.generate(&[Vector::new(0.5, 0.05, 0.5)], 0.1, &mut g);
        assert_eq!(g.len(), 1);
        assert_eq!(g.position[0], Vector::new(0.5, -0.05, 0.5));
        w.generate(&[Vector::new(0.05, 0.05, 0.5)], 0.1, &mut g);
        assert_eq!(g.len(), 3);
        w.generate(&[Vector::new(0.05, 0.95, 0.02)], 0.1, &mut g);
        assert_eq!(g.len(), 7);
        assert!(g.position.contains(&Vector::new(-0.05, 1.05, -0.02)));
        w.generate(&[Vector::new(0.5, 0.5, 0.5)], 0.1, &mut g);
        assert!(g.is_empty());
    }

    #[test]
    fn image_velocities() {
        let mut w = MirrorWalls::new();
        let lid = Vector::new(2.0, 0.0, 0.0);
        w.push(
            MirrorBox::new(
                Aabb::new(Vector::ZERO, Vector::ONE),
                Walls::ALL,
                [true, false, true],
            )
            .unwrap()
            .with_face_velocity(3, lid)
            .unwrap(),
        );
        let mut g = Ghosts::default();
        w.generate(&[Vector::new(0.5, 0.95, 0.5)], 0.1, &mut g);
        assert_eq!(g.len(), 1);
        let v = Vector::new(1.5, 0.3, -0.2);
        assert_eq!(g.mirror(0, v), Vector::new(1.5, -0.3, -0.2));
        // Halfway between the particle and its image the no-slip image averages to the lid.
        assert_eq!(0.5 * (v + g.no_slip_image(0, v)), lid);
        // Walls across periodic axes are removed: a particle near x = 0 has no x image.
        w.generate(&[Vector::new(0.01, 0.5, 0.5)], 0.1, &mut g);
        assert!(g.is_empty());
    }

    #[test]
    fn particles_are_put_back_inside() {
        let w = unit_box();
        let mut x = vec![Vector::new(0.5, -0.01, 0.5), Vector::new(0.5, 0.5, 0.5)];
        let mut v = vec![Vector::new(0.1, -1.0, 0.0), Vector::new(0.0, -1.0, 0.0)];
        assert_eq!(w.keep_inside(&mut x, &mut v, 0.001, 0.05), 1);
        assert_eq!(x[0], Vector::new(0.5, 0.001, 0.5));
        assert_eq!(v[0], Vector::new(0.1, 0.0, 0.0));
        assert_eq!(x[1], Vector::new(0.5, 0.5, 0.5));
        // Far outside: not this container's particle.
        let mut x = vec![Vector::new(0.5, -0.2, 0.5)];
        assert_eq!(w.keep_inside(&mut x, &mut v[..1], 0.001, 0.05), 0);
    }

    #[test]
    fn moving_faces_must_move_tangentially() {
        let b =
            MirrorBox::new(Aabb::new(Vector::ZERO, Vector::ONE), Walls::ALL, [false; 3]).unwrap();
        assert!(
            b.clone()
                .with_face_velocity(3, Vector::new(0.0, 1.0, 0.0))
                .is_err()
        );
        assert!(b.clone().with_face_velocity(6, Vector::ZERO).is_err());
        assert!(b.with_face_velocity(3, Vector::new(1.0, 0.0, 0.0)).is_ok());
    }
}
