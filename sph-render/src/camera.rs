//! Where particles land in a picture: bounding boxes, the view (orthographic along an axis or
//! perspective) and the camera that fits a box into a viewport.

/// A coordinate axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Axis {
    /// The x axis.
    X,
    /// The y axis (up in the scenes, against gravity).
    Y,
    /// The z axis.
    Z,
}

/// How the camera projects.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Projection {
    /// Parallel projection looking down the axis from its positive side: `z` shows x to the
    /// right and y up, `x` shows -z to the right and y up, `y` (from above) shows x to the
    /// right and -z up.
    Orthographic(Axis),
    /// Perspective from a point above, right of and in front of the box, as seen from the
    /// positive side of the axis, far enough away to see the whole box.
    Perspective(Axis),
}

/// An axis-aligned box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// The least corner.
    pub min: [f64; 3],
    /// The largest corner.
    pub max: [f64; 3],
}

impl Bounds {
    /// The box around the finite positions, `None` when there is none.
    pub fn of(positions: &[[f64; 3]]) -> Option<Self> {
        let mut finite = positions.iter().filter(|p| p.iter().all(|c| c.is_finite()));
        let first = *finite.next()?;
        Some(finite.fold(
            Bounds {
                min: first,
                max: first,
            },
            |b, p| b.union(&Bounds { min: *p, max: *p }),
        ))
    }

    /// The smallest box holding both.
    pub fn union(&self, other: &Bounds) -> Bounds {
        Bounds {
            min: std::array::from_fn(|i| self.min[i].min(other.min[i])),
            max: std::array::from_fn(|i| self.max[i].max(other.max[i])),
        }
    }

    /// The box grown by `margin` on every side.
    pub fn grown(&self, margin: f64) -> Bounds {
        Bounds {
            min: self.min.map(|c| c - margin),
            max: self.max.map(|c| c + margin),
        }
    }

    fn center(&self) -> [f64; 3] {
        std::array::from_fn(|i| 0.5 * (self.min[i] + self.max[i]))
    }

    fn corners(&self) -> [[f64; 3]; 8] {
        std::array::from_fn(|k| {
            std::array::from_fn(|i| {
                if k & (1 << i) == 0 {
                    self.min[i]
                } else {
                    self.max[i]
                }
            })
        })
    }
}

type V3 = [f64; 3];

fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn normalized(a: V3) -> V3 {
    let n = dot(a, a).sqrt();
    a.map(|c| c / n)
}

/// Screen right, screen up and towards the viewer for a view down `axis`.
fn axis_frame(axis: Axis) -> (V3, V3, V3) {
    match axis {
        Axis::Z => ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]),
        Axis::X => ([0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]),
        Axis::Y => ([1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]),
    }
}

/// A point projected into the viewport.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projected {
    /// Horizontal pixel coordinate (0 at the left edge of the viewport).
    pub x: f64,
    /// Vertical pixel coordinate (0 at the top edge).
    pub y: f64,
    /// Distance from the viewer along the view direction (larger is farther).
    pub depth: f64,
    /// Pixels per metre at that point (the size of a particle of radius 1).
    pub pixels_per_metre: f64,
}

/// A camera fitted to a box and a viewport: the whole box is in view, centred, with a margin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    right: V3,
    up: V3,
    toward: V3,
    /// Orthographic: the box centre; perspective: the eye.
    origin: V3,
    perspective: bool,
    /// Pixels per metre (orthographic) or focal length in pixels (perspective).
    scale: f64,
    half_width: f64,
    half_height: f64,
}

/// Free pixels kept between the box and the edges of the viewport.
const MARGIN: f64 = 6.0;

impl Camera {
    /// The camera of `projection` that shows all of `bounds` in a viewport of `width` x
    /// `height` pixels.
    pub fn fit(projection: Projection, bounds: &Bounds, width: u32, height: u32) -> Self {
        let half_width = 0.5 * f64::from(width);
        let half_height = 0.5 * f64::from(height);
        let usable_w = (half_width - MARGIN).max(1.0);
        let usable_h = (half_height - MARGIN).max(1.0);
        let center = bounds.center();
        let (perspective, right, up, toward, origin) = match projection {
            Projection::Orthographic(axis) => {
                let (right, up, toward) = axis_frame(axis);
                (false, right, up, toward, center)
            }
            Projection::Perspective(axis) => {
                let (r, u, t) = axis_frame(axis);
                let toward = normalized(std::array::from_fn(|i| t[i] + 0.6 * r[i] + 0.5 * u[i]));
                let right = normalized(cross(u, toward));
                let up = cross(toward, right);
                let half_diagonal =
                    0.5 * dot(sub(bounds.max, bounds.min), sub(bounds.max, bounds.min)).sqrt();
                let distance = 2.5 * half_diagonal.max(1e-12);
                let eye = std::array::from_fn(|i| center[i] + distance * toward[i]);
                (true, right, up, toward, eye)
            }
        };
        let mut camera = Camera {
            right,
            up,
            toward,
            origin,
            perspective,
            scale: 1.0,
            half_width,
            half_height,
        };
        // With scale 1, the largest extent of a corner from the centre, per screen axis.
        let (mut ext_x, mut ext_y) = (0.0f64, 0.0f64);
        // The centre projects to the middle of the viewport in both projections.
        for corner in bounds.corners() {
            let p = camera.raw(corner);
            ext_x = ext_x.max(p.0.abs());
            ext_y = ext_y.max(p.1.abs());
        }
        let fits = |extent: f64, usable: f64| {
            if extent > 0.0 && extent.is_finite() {
                usable / extent
            } else {
                f64::INFINITY
            }
        };
        let scale = fits(ext_x, usable_w).min(fits(ext_y, usable_h));
        camera.scale = if scale.is_finite() { scale } else { 1.0 };
        camera
    }

    /// Screen coordinates at scale 1, relative to the view centre, and the depth.
    fn raw(&self, p: V3) -> (f64, f64, f64) {
        let d = sub(p, self.origin);
        let (u, v, w) = (dot(d, self.right), dot(d, self.up), -dot(d, self.toward));
        if self.perspective {
            (u / w, v / w, w)
        } else {
            (u, v, w)
        }
    }

    /// Where `p` lands, `None` when it is not finite or behind a perspective eye.
    pub fn project(&self, p: [f64; 3]) -> Option<Projected> {
        let (u, v, depth) = self.raw(p);
        if !(u.is_finite() && v.is_finite()) || (self.perspective && depth <= 0.0) {
            return None;
        }
        let pixels_per_metre = if self.perspective {
            self.scale / depth
        } else {
            self.scale
        };
        Some(Projected {
            x: self.half_width + self.scale * u,
            y: self.half_height - self.scale * v,
            depth,
            pixels_per_metre,
        })
    }

    /// The world direction of `v` given in screen coordinates (right, up, towards the
    /// viewer), for lights fixed to the screen.
    pub fn screen_to_world(&self, v: [f64; 3]) -> [f64; 3] {
        std::array::from_fn(|i| v[0] * self.right[i] + v[1] * self.up[i] + v[2] * self.toward[i])
    }

    /// The direction towards the viewer (unit vector), for shading.
    pub fn toward_viewer(&self) -> [f64; 3] {
        self.toward
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BOX: Bounds = Bounds {
        min: [0.0, 0.0, 0.0],
        max: [2.0, 1.0, 0.5],
    };

    #[test]
    fn orthographic_z_fits_the_box_with_x_right_and_y_up() {
        let cam = Camera::fit(Projection::Orthographic(Axis::Z), &BOX, 212, 212);
        // 200 usable pixels over 2 m: 100 px/m, centred at (106, 106).
        let p = cam.project([0.0, 0.0, 0.0]).unwrap();
        assert!(
            (p.x - 6.0).abs() < 1e-9 && (p.y - 156.0).abs() < 1e-9,
            "{p:?}"
        );
        let q = cam.project([2.0, 1.0, 0.5]).unwrap();
        assert!(
            (q.x - 206.0).abs() < 1e-9 && (q.y - 56.0).abs() < 1e-9,
            "{q:?}"
        );
        assert!(q.depth < p.depth, "larger z is nearer the viewer");
        assert!((p.pixels_per_metre - 100.0).abs() < 1e-9);
    }

    #[test]
    fn the_other_axes_show_their_planes() {
        let x = Camera::fit(Projection::Orthographic(Axis::X), &BOX, 100, 100);
        let a = x.project([1.0, 0.5, 0.0]).unwrap();
        let b = x.project([1.0, 0.5, 0.5]).unwrap();
        assert!(b.x < a.x, "from +x, +z is to the left");
        let y = Camera::fit(Projection::Orthographic(Axis::Y), &BOX, 100, 100);
        let a = y.project([0.0, 0.5, 0.25]).unwrap();
        let b = y.project([2.0, 0.5, 0.25]).unwrap();
        assert!(b.x > a.x && (a.y - b.y).abs() < 1e-9);
    }

    #[test]
    fn perspective_keeps_every_corner_in_view_and_shrinks_far_points() {
        let cam = Camera::fit(Projection::Perspective(Axis::Z), &BOX, 320, 240);
        for corner in BOX.corners() {
            let p = cam.project(corner).unwrap();
            assert!(
                (0.0..=320.0).contains(&p.x) && (0.0..=240.0).contains(&p.y),
                "{p:?}"
            );
        }
        let near = cam.project([1.0, 0.5, 0.5]).unwrap();
        let far = cam.project([1.0, 0.5, 0.0]).unwrap();
        assert!(far.depth > near.depth && far.pixels_per_metre < near.pixels_per_metre);
    }

    #[test]
    fn bounds_skip_non_finite_positions() {
        let b = Bounds::of(&[[1.0, 2.0, 3.0], [f64::NAN, 0.0, 0.0], [-1.0, 5.0, 3.0]]).unwrap();
        assert_eq!(b.min, [-1.0, 2.0, 3.0]);
        assert_eq!(b.max, [1.0, 5.0, 3.0]);
        assert!(Bounds::of(&[]).is_none());
    }
}
