//! The triangle mesh of a surface and its per-vertex fields.

use std::collections::HashMap;

use crate::geometry::{cross, dot, sub};

/// A field of the particles interpolated to the vertices of a surface.
#[derive(Debug, Clone, PartialEq)]
pub struct VertexField {
    /// The particles' field it comes from (`temperature`, `speed`, ...).
    pub name: String,
    /// One value per vertex.
    pub values: Vec<f64>,
}

/// A closed triangle mesh around the fluid, oriented outwards, with per-vertex normals and
/// fields.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SurfaceMesh {
    /// Vertex positions (m).
    pub vertices: Vec<[f64; 3]>,
    /// Unit normal per vertex (area-weighted mean of the adjacent triangles), pointing out of
    /// the fluid.
    pub normals: Vec<[f64; 3]>,
    /// Triangles as indices into `vertices`, counter-clockwise seen from outside.
    pub triangles: Vec<[usize; 3]>,
    /// Fields interpolated to the vertices, in the order asked for.
    pub fields: Vec<VertexField>,
    /// The simulated time of the frame it was made from (s), if known.
    pub time: Option<f64>,
}

impl SurfaceMesh {
    /// The field named `name`, if the mesh has it.
    pub fn field(&self, name: &str) -> Option<&[f64]> {
        self.fields
            .iter()
            .find(|f| f.name == name)
            .map(|f| f.values.as_slice())
    }

    /// The volume the mesh encloses (m^3), by the divergence theorem over its triangles:
    /// `sum (a . (b x c)) / 6`. Positive for an outward-oriented closed mesh.
    pub fn enclosed_volume(&self) -> f64 {
        self.triangles
            .iter()
            .map(|&[a, b, c]| {
                let (a, b, c) = (self.vertices[a], self.vertices[b], self.vertices[c]);
                dot(a, cross(b, c)) / 6.0
            })
            .sum()
    }

    /// The total area of the triangles (m^2).
    pub fn area(&self) -> f64 {
        self.triangles
            .iter()
            .map(|&[a, b, c]| {
                let (a, b, c) = (self.vertices[a], self.vertices[b], self.vertices[c]);
                let n = cross(sub(b, a), sub(c, a));
                0.5 * dot(n, n).sqrt()
            })
            .sum()
    }

    /// Whether the mesh is closed and consistently oriented: every directed edge `a -> b` of a
    /// triangle appears once, and its reverse `b -> a` once, in another triangle.
    pub fn is_closed(&self) -> bool {
        let mut edges: HashMap<(usize, usize), u32> = HashMap::new();
        for &[a, b, c] in &self.triangles {
            for edge in [(a, b), (b, c), (c, a)] {
                *edges.entry(edge).or_default() += 1;
            }
        }
        edges
            .iter()
            .all(|(&(a, b), &n)| n == 1 && edges.get(&(b, a)) == Some(&1))
    }
}
