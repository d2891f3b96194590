//! One picture of a surface mesh: triangles filled with a z-buffer, Lambert-shaded by the
//! interpolated vertex normals and coloured by an interpolated vertex value.

use crate::camera::Camera;
use crate::color::ColorScale;
use crate::image::Image;
use crate::picture::{AMBIENT, DIFFUSE, LIGHT, Style, render_view, shaded};

/// A triangle mesh as the renderer takes it: positions, normals and one value per vertex,
/// triangles as vertex indices (what a reconstructed surface gives).
#[derive(Debug, Clone, Copy)]
pub struct MeshView<'a> {
    /// Vertex positions (m).
    pub vertices: &'a [[f64; 3]],
    /// Unit normal per vertex.
    pub normals: &'a [[f64; 3]],
    /// The value each vertex is coloured by.
    pub values: &'a [f64],
    /// Triangles as indices into `vertices`.
    pub triangles: &'a [[usize; 3]],
}

/// A vertex projected into the viewport.
#[derive(Clone, Copy)]
struct Corner {
    x: f64,
    y: f64,
    depth: f64,
    /// Brightness from the normal.
    shade: f64,
    value: f64,
}

/// Draws `mesh` into the viewport of `width` x `height` pixels at (`left`, `top`) of
/// `image`: every pixel whose centre lies in a triangle takes the nearest triangle's colour
/// (value and brightness interpolated linearly over the triangle). Triangles with an index out
/// of range or a vertex out of view are left out; ties in depth keep the earlier triangle.
pub fn draw_mesh(
    image: &mut Image,
    (left, top, width, height): (i64, i64, u32, u32),
    camera: &Camera,
    mesh: &MeshView<'_>,
    scale: &ColorScale,
) {
    let (w, h) = (width as usize, height as usize);
    let mut depth_buffer = vec![f64::INFINITY; w * h];
    // The particles' light, fixed to the screen.
    let light = camera.screen_to_world(LIGHT);
    let corner = |v: usize| -> Option<Corner> {
        let q = camera.project(*mesh.vertices.get(v)?)?;
        let n = mesh.normals.get(v).copied().unwrap_or([0.0; 3]);
        let lambert = n[0] * light[0] + n[1] * light[1] + n[2] * light[2];
        Some(Corner {
            x: q.x,
            y: q.y,
            depth: q.depth,
            shade: AMBIENT + DIFFUSE * lambert.max(0.0),
            value: mesh.values.get(v).copied().unwrap_or(f64::NAN),
        })
    };
    for t in mesh.triangles {
        let (Some(a), Some(b), Some(c)) = (corner(t[0]), corner(t[1]), corner(t[2])) else {
            continue;
        };
        let area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
        if area == 0.0 || !area.is_finite() {
            continue;
        }
        let x0 = a.x.min(b.x).min(c.x).floor().max(0.0) as usize;
        let x1 = (a.x.max(b.x).max(c.x).ceil() as i64).min(width as i64 - 1);
        let y0 = a.y.min(b.y).min(c.y).floor().max(0.0) as usize;
        let y1 = (a.y.max(b.y).max(c.y).ceil() as i64).min(height as i64 - 1);
        if x1 < 0 || y1 < 0 {
            continue;
        }
        for y in y0..=y1 as usize {
            for x in x0..=x1 as usize {
                let (px, py) = (x as f64 + 0.5, y as f64 + 0.5);
                // Barycentric weights of a, b and c at the pixel centre.
                let wa = ((b.x - px) * (c.y - py) - (b.y - py) * (c.x - px)) / area;
                let wb = ((c.x - px) * (a.y - py) - (c.y - py) * (a.x - px)) / area;
                let wc = 1.0 - wa - wb;
                if wa < 0.0 || wb < 0.0 || wc < 0.0 {
                    continue;
                }
                let depth = wa * a.depth + wb * b.depth + wc * c.depth;
                let k = y * w + x;
                if depth >= depth_buffer[k] {
                    continue;
                }
                depth_buffer[k] = depth;
                let value = wa * a.value + wb * b.value + wc * c.value;
                let shade = wa * a.shade + wb * b.shade + wc * c.shade;
                image.set(
                    left + x as i64,
                    top + y as i64,
                    shaded(scale.color(value), shade),
                );
            }
        }
    }
}

/// A whole picture of a mesh: the shaded surface, the colour bar panel, and `caption` (the
/// time) at the top left; the same layout as [`crate::render_frame`].
pub fn render_mesh(mesh: &MeshView<'_>, style: &Style, caption: &str) -> Image {
    render_view(style, caption, |image, viewport, camera| {
        draw_mesh(image, viewport, camera, mesh, &style.scale);
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::{Axis, Bounds, Projection};
    use crate::picture::{BACKGROUND, BAR_PANEL, CAPTION};

    fn style() -> Style {
        Style {
            projection: Projection::Orthographic(Axis::Z),
            bounds: Bounds {
                min: [-1.0, -1.0, -1.0],
                max: [1.0, 1.0, 1.0],
            },
            scale: ColorScale::Continuous { min: 0.0, max: 1.0 },
            label: "value".into(),
            width: 300,
            height: 220,
        }
    }

    #[test]
    fn the_nearer_triangle_hides_the_farther_one() {
        // Two squares facing the viewer (+z), the near one (z = 0.5) coloured 1, the far one
        // (z = -0.5) coloured 0, the far one listed last and first.
        let square = |z: f64| {
            [
                [-0.5, -0.5, z],
                [0.5, -0.5, z],
                [0.5, 0.5, z],
                [-0.5, 0.5, z],
            ]
        };
        let vertices: Vec<[f64; 3]> = square(0.5).into_iter().chain(square(-0.5)).collect();
        let normals = vec![[0.0, 0.0, 1.0]; 8];
        let values = [1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0];
        let near = [[0, 1, 2], [0, 2, 3]];
        let far = [[4, 5, 6], [4, 6, 7]];
        let style = style();
        let centre = |image: &Image| {
            let view_w = style.width - BAR_PANEL;
            let view_h = style.height - CAPTION;
            image
                .pixel(i64::from(view_w / 2), i64::from(CAPTION + view_h / 2))
                .unwrap()
        };
        let mut pictures = Vec::new();
        for order in [[near, far].concat(), [far, near].concat()] {
            let mesh = MeshView {
                vertices: &vertices,
                normals: &normals,
                values: &values,
                triangles: &order,
            };
            pictures.push(render_mesh(&mesh, &style, "t"));
        }
        let expected = shaded(style.scale.color(1.0), AMBIENT + DIFFUSE * LIGHT[2]);
        assert_eq!(centre(&pictures[0]), expected);
        assert_eq!(centre(&pictures[1]), expected);
        // Outside the squares: the background.
        assert_eq!(
            pictures[0].pixel(20, i64::from(CAPTION) + 5).unwrap(),
            BACKGROUND
        );
    }
}
