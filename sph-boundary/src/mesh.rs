//! Closed triangle meshes and a strict reader for the OBJ subset they need.

use std::path::{Path, PathBuf};

use sph_kernels::math::{Real, Vector};

use crate::error::{BoundaryError, ObjProblem};

/// Name used in errors for meshes that do not come from a file.
const IN_MEMORY: &str = "<string>";

/// A triangle mesh bounding a solid. Triangles are vertex index triples; counter-clockwise
/// seen from outside (right-hand rule) means the triangle normal points out of the solid.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TriangleMesh {
    /// Vertex positions.
    pub vertices: Vec<Vector>,
    /// Vertex indices of each triangle.
    pub triangles: Vec<[u32; 3]>,
}

impl TriangleMesh {
    /// A mesh from vertices and triangles, checked (see [`TriangleMesh::validate`]) and oriented
    /// outward (see [`TriangleMesh::orient_outward`]).
    pub fn new(vertices: Vec<Vector>, triangles: Vec<[u32; 3]>) -> Result<Self, BoundaryError> {
        let mut mesh = Self {
            vertices,
            triangles,
        };
        mesh.validate()?;
        mesh.orient_outward()?;
        Ok(mesh)
    }

    /// Reads a mesh from an OBJ file: `v` lines (three coordinates, further numbers such as `w`
    /// or vertex colours ignored) and `f` lines (three or more vertices, each `i`, `i/t`,
    /// `i//n` or `i/t/n`, negative `i` counting back from the last vertex defined so far),
    /// polygons triangulated as fans around their first vertex. Other statements (`vt`, `vn`,
    /// `o`, `g`, `s`, `usemtl`, ...) and `#` comments are ignored. The mesh is checked and
    /// oriented outward.
    pub fn read_obj(path: impl AsRef<Path>) -> Result<Self, BoundaryError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|error| BoundaryError::Io {
            path: path.to_path_buf(),
            error,
        })?;
        parse_obj(&text, path)
    }

    /// Parses OBJ text as [`TriangleMesh::read_obj`] does; errors name the source `<string>`.
    pub fn from_obj_str(text: &str) -> Result<Self, BoundaryError> {
        parse_obj(text, Path::new(IN_MEMORY))
    }

    /// Checks that every vertex is finite, every index is in range, and that the mesh has at
    /// least 4 vertices and one triangle.
    pub fn validate(&self) -> Result<(), BoundaryError> {
        self.validate_named(Path::new(IN_MEMORY))
    }

    fn validate_named(&self, path: &Path) -> Result<(), BoundaryError> {
        let degenerate = |reason: String| BoundaryError::DegenerateMesh {
            path: path.to_path_buf(),
            reason,
        };
        if self.vertices.len() < 4 {
            return Err(degenerate(format!(
                "{} vertices, a closed mesh needs at least 4",
                self.vertices.len()
            )));
        }
        if self.triangles.is_empty() {
            return Err(degenerate("no faces".into()));
        }
        if let Some(i) = self.vertices.iter().position(|v| !v.is_finite()) {
            return Err(degenerate(format!("vertex {i} is not finite")));
        }
        let n = self.vertices.len();
        for (t, tri) in self.triangles.iter().enumerate() {
            if let Some(&i) = tri.iter().find(|&&i| i as usize >= n) {
                return Err(degenerate(format!(
                    "triangle {t} refers to vertex {i}, only {n} vertices"
                )));
            }
        }
        Ok(())
    }

    /// Signed enclosed volume (divergence theorem): positive when the triangles are wound
    /// counter-clockwise seen from outside. Only meaningful for a closed mesh; indices must be
    /// valid.
    pub fn signed_volume(&self) -> Real {
        // Relative to the first vertex, for accuracy far from the origin.
        let o = self.vertices.first().copied().unwrap_or(Vector::ZERO);
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| self.vertices[i as usize] - o);
                a.dot(b.cross(c))
            })
            .sum::<Real>()
            / 6.0
    }

    /// Total surface area.
    pub fn area(&self) -> Real {
        (0..self.triangles.len())
            .map(|t| self.triangle_area(t))
            .sum()
    }

    /// Area of triangle `t`.
    pub fn triangle_area(&self, t: usize) -> Real {
        let [a, b, c] = self.corners(t);
        0.5 * (b - a).cross(c - a).length()
    }

    /// Unit normal of triangle `t` by the right-hand rule, zero for a degenerate triangle.
    pub fn triangle_normal(&self, t: usize) -> Vector {
        let [a, b, c] = self.corners(t);
        (b - a).cross(c - a).normalize_or_zero()
    }

    /// Corner positions of triangle `t`.
    pub fn corners(&self, t: usize) -> [Vector; 3] {
        self.triangles[t].map(|i| self.vertices[i as usize])
    }

    /// Reverses the winding of every triangle if the signed volume is negative, so that the
    /// triangle normals point out of the solid; returns whether it did. Errors if the enclosed
    /// volume is zero (relative to the bounding box), where the orientation is undefined: a
    /// flat or open mesh.
    pub fn orient_outward(&mut self) -> Result<bool, BoundaryError> {
        self.orient_outward_named(Path::new(IN_MEMORY))
    }

    fn orient_outward_named(&mut self, path: &Path) -> Result<bool, BoundaryError> {
        let volume = self.signed_volume();
        let extent = sph_kernels::math::Aabb::from_points(&self.vertices)
            .map(|b| b.size().max_element())
            .unwrap_or(0.0);
        let tolerance = 1.0e-9 * extent * extent * extent;
        if !volume.is_finite() || volume.abs() <= tolerance {
            return Err(BoundaryError::DegenerateMesh {
                path: path.to_path_buf(),
                reason: format!("enclosed volume {volume} is zero, the orientation is undefined"),
            });
        }
        if volume < 0.0 {
            for t in &mut self.triangles {
                t.swap(1, 2);
            }
            Ok(true)
        } else {
            Ok(false)
        }
    }
}

/// One face as read, with its line for errors: indices as written.
struct RawFace {
    line: usize,
    indices: Vec<i64>,
    /// Vertices defined before this face, for negative indices.
    defined: usize,
}

fn parse_obj(text: &str, path: &Path) -> Result<TriangleMesh, BoundaryError> {
    let syntax = |line: usize, problem: ObjProblem| BoundaryError::ObjSyntax {
        path: PathBuf::from(path),
        line,
        problem,
    };
    let mut vertices = Vec::new();
    let mut faces = Vec::new();
    for (number, raw_line) in text.lines().enumerate() {
        let line = number + 1;
        let content = raw_line.split('#').next().unwrap_or("");
        let mut tokens = content.split_whitespace();
        match tokens.next() {
            Some("v") => {
                let mut coords = [0.0 as Real; 3];
                let mut count = 0;
                for token in tokens {
                    let value: Real = token.parse().map_err(|_| {
                        syntax(
                            line,
                            ObjProblem::UnparsableNumber {
                                token: token.to_string(),
                            },
                        )
                    })?;
                    if count < 3 {
                        if !value.is_finite() {
                            return Err(syntax(
                                line,
                                ObjProblem::NonFiniteCoordinate {
                                    token: token.to_string(),
                                },
                            ));
                        }
                        coords[count] = value;
                    }
                    count += 1;
                }
                if count < 3 {
                    return Err(syntax(line, ObjProblem::MissingCoordinates { count }));
                }
                vertices.push(Vector::from_array(coords));
            }
            Some("f") => {
                let mut indices = Vec::new();
                for token in tokens {
                    indices.push(parse_face_vertex(token).map_err(|p| syntax(line, p))?);
                }
                if indices.len() < 3 {
                    return Err(syntax(
                        line,
                        ObjProblem::FaceTooShort {
                            count: indices.len(),
                        },
                    ));
                }
                faces.push(RawFace {
                    line,
                    indices,
                    defined: vertices.len(),
                });
            }
            _ => {}
        }
    }
    let total = vertices.len();
    let mut triangles = Vec::new();
    for face in &faces {
        let mut resolved = Vec::with_capacity(face.indices.len());
        for &index in &face.indices {
            let (value, count) = if index < 0 {
                (face.defined as i64 + index, face.defined)
            } else {
                (index - 1, total)
            };
            if value < 0 || value as usize >= count || value > u32::MAX as i64 {
                return Err(syntax(
                    face.line,
                    ObjProblem::IndexOutOfRange {
                        index,
                        vertex_count: count,
                    },
                ));
            }
            resolved.push(value as u32);
        }
        for k in 1..resolved.len() - 1 {
            triangles.push([resolved[0], resolved[k], resolved[k + 1]]);
        }
    }
    let mut mesh = TriangleMesh {
        vertices,
        triangles,
    };
    mesh.validate_named(path)?;
    mesh.orient_outward_named(path)?;
    Ok(mesh)
}

/// The vertex index of a face token `i`, `i/t`, `i//n` or `i/t/n` (texture and normal indices
/// are checked for form and ignored).
fn parse_face_vertex(token: &str) -> Result<i64, ObjProblem> {
    let bad = || ObjProblem::BadFaceVertex {
        token: token.to_string(),
    };
    let mut parts = token.split('/');
    let index: i64 = parts.next().unwrap_or("").parse().map_err(|_| bad())?;
    let mut extra = 0;
    for part in parts {
        extra += 1;
        if extra > 2 || !(part.is_empty() || part.parse::<i64>().is_ok()) {
            return Err(bad());
        }
    }
    if index == 0 {
        return Err(ObjProblem::ZeroIndex);
    }
    Ok(index)
}
