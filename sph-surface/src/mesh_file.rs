//! Surfaces as files: binary little-endian PLY with normals and the fields as float vertex
//! properties, or Wavefront OBJ with positions and normals only (OBJ has no per-vertex
//! scalars). Both are written atomically.

use std::io::Write;
use std::path::Path;

use crate::{SurfaceError, SurfaceMesh};

/// A file format for surfaces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MeshFormat {
    /// Binary little-endian PLY: `x y z nx ny nz` and one `float` property per field, faces as
    /// `list uchar int vertex_indices`, the frame's time as `comment time`.
    #[default]
    Ply,
    /// Wavefront OBJ: `v`, `vn` and `f a//a b//b c//c`; the fields are not written (the
    /// format has no place for them) and the time is a comment.
    Obj,
}

impl MeshFormat {
    /// The file extension, `ply` or `obj`.
    pub fn extension(self) -> &'static str {
        match self {
            MeshFormat::Ply => "ply",
            MeshFormat::Obj => "obj",
        }
    }

    /// Whether the format carries the per-vertex fields.
    pub fn has_fields(self) -> bool {
        self == MeshFormat::Ply
    }
}

/// The names `x y z nx ny nz` that the geometry takes in a PLY surface.
const GEOMETRY: [&str; 6] = ["x", "y", "z", "nx", "ny", "nz"];

/// Writes `mesh` to `path` in `format`, atomically (a crash leaves the old file or the new
/// one). The folder must exist.
///
/// # Errors
///
/// [`SurfaceError::BadMesh`] for a mesh the format cannot hold (more than `i32::MAX`
/// vertices, a field whose name is not a PLY word or repeats a geometry name, a field of the
/// wrong length); [`SurfaceError::Io`] when the file cannot be written.
pub fn write_mesh(
    path: impl AsRef<Path>,
    mesh: &SurfaceMesh,
    format: MeshFormat,
) -> Result<(), SurfaceError> {
    let path = path.as_ref();
    check(path, mesh, format)?;
    sph_io::write_atomic(path, |out| match format {
        MeshFormat::Ply => write_ply(out, mesh),
        MeshFormat::Obj => write_obj(out, mesh),
    })?;
    Ok(())
}

fn check(path: &Path, mesh: &SurfaceMesh, format: MeshFormat) -> Result<(), SurfaceError> {
    let bad = |reason: String| SurfaceError::BadMesh {
        path: path.to_path_buf(),
        reason,
    };
    let n = mesh.vertices.len();
    if n > i32::MAX as usize {
        return Err(bad(format!(
            "{n} vertices are more than a PLY int index holds"
        )));
    }
    if mesh.normals.len() != n {
        return Err(bad(format!(
            "{} normals for {n} vertices",
            mesh.normals.len()
        )));
    }
    if let Some(t) = mesh.triangles.iter().flatten().find(|&&i| i >= n) {
        return Err(bad(format!("a triangle refers to vertex {t} of {n}")));
    }
    if !format.has_fields() {
        return Ok(());
    }
    for (k, field) in mesh.fields.iter().enumerate() {
        let name = field.name.as_str();
        if name.is_empty() || !name.bytes().all(|b| b.is_ascii_graphic()) {
            return Err(bad(format!(
                "field name `{name}` is not a PLY property name (printable ASCII, no spaces)"
            )));
        }
        if GEOMETRY.contains(&name) || mesh.fields[..k].iter().any(|f| f.name == name) {
            return Err(bad(format!("field name `{name}` is taken twice")));
        }
        if field.values.len() != n {
            return Err(bad(format!(
                "field `{name}` has {} values for {n} vertices",
                field.values.len()
            )));
        }
    }
    Ok(())
}

fn write_ply(out: &mut dyn Write, mesh: &SurfaceMesh) -> std::io::Result<()> {
    let mut header = String::from("ply\nformat binary_little_endian 1.0\n");
    header.push_str("comment liquid surface reconstructed by sph-surface (splashsurf_lib)\n");
    if let Some(t) = mesh.time {
        header.push_str(&format!("comment time {t:e}\n"));
    }
    header.push_str(&format!("element vertex {}\n", mesh.vertices.len()));
    for name in GEOMETRY
        .iter()
        .copied()
        .chain(mesh.fields.iter().map(|f| f.name.as_str()))
    {
        header.push_str(&format!("property float {name}\n"));
    }
    header.push_str(&format!("element face {}\n", mesh.triangles.len()));
    header.push_str("property list uchar int vertex_indices\nend_header\n");
    out.write_all(header.as_bytes())?;
    for (v, (p, n)) in mesh.vertices.iter().zip(&mesh.normals).enumerate() {
        for c in p.iter().chain(n) {
            out.write_all(&(*c as f32).to_le_bytes())?;
        }
        for field in &mesh.fields {
            out.write_all(&(field.values[v] as f32).to_le_bytes())?;
        }
    }
    for t in &mesh.triangles {
        out.write_all(&[3])?;
        for &i in t {
            // Checked against `i32::MAX` vertices before writing.
            out.write_all(&(i as i32).to_le_bytes())?;
        }
    }
    Ok(())
}

fn write_obj(out: &mut dyn Write, mesh: &SurfaceMesh) -> std::io::Result<()> {
    writeln!(
        out,
        "# liquid surface reconstructed by sph-surface (splashsurf_lib)"
    )?;
    if let Some(t) = mesh.time {
        writeln!(out, "# time {t:e}")?;
    }
    for p in &mesh.vertices {
        writeln!(out, "v {} {} {}", p[0], p[1], p[2])?;
    }
    for n in &mesh.normals {
        writeln!(out, "vn {} {} {}", n[0] as f32, n[1] as f32, n[2] as f32)?;
    }
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|i| i + 1);
        writeln!(out, "f {a}//{a} {b}//{b} {c}//{c}")?;
    }
    Ok(())
}
