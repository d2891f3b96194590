//! The frames of a run (`OUT/frames/frame_NNNNN.ply`) and their surfaces
//! (`OUT/surface/frame_NNNNN.ply` or `.obj`).

use std::path::{Path, PathBuf};

use sph_io::{PlyData, read_ply};

use crate::{MeshFormat, SurfaceError, SurfaceMesh, SurfaceSettings, reconstruct};

/// One frame file of a run.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FrameFile {
    /// Its number (`frame_00012.ply` is 12).
    pub index: usize,
    /// Its path.
    pub path: PathBuf,
}

/// Which fields of a frame go to the vertices.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum FieldSelection {
    /// `speed` (from `vx vy vz`) and every floating-point property of the frame but the
    /// position (`vx vy vz density pressure`, `viscosity`, `temperature`, ...); integer
    /// properties (`id`, `material`) are categories and are left out.
    #[default]
    All,
    /// These, in this order (`speed` or property names).
    Only(Vec<String>),
}

/// The derived field `speed`, `|(vx, vy, vz)|`.
pub const SPEED: &str = "speed";

/// The PLY frames of the run in `out` (`out/frames/frame_NNNNN.ply`), in frame order.
///
/// # Errors
///
/// [`SurfaceError::Io`] with [`sph_io::IoError::NoFrames`] when `out` is not a folder, or
/// `out/frames` is missing or holds no PLY frame.
pub fn list_frames(out: impl AsRef<Path>) -> Result<Vec<FrameFile>, SurfaceError> {
    Ok(sph_io::run_frames(out, "ply")?
        .into_iter()
        .map(|(index, path)| FrameFile { index, path })
        .collect())
}

/// The frame numbered `index` of `frames` (the list of the run in `out`).
///
/// # Errors
///
/// [`SurfaceError::FrameNotFound`] naming the frames present.
pub fn find_frame(
    out: impl AsRef<Path>,
    frames: &[FrameFile],
    index: usize,
) -> Result<&FrameFile, SurfaceError> {
    frames
        .iter()
        .find(|f| f.index == index)
        .ok_or_else(|| SurfaceError::FrameNotFound {
            path: out.as_ref().join("frames"),
            index,
            first: frames.first().map_or(0, |f| f.index),
            last: frames.last().map_or(0, |f| f.index),
        })
}

/// Removes the surfaces numbered `first` or later (`out/surface/frame_NNNNN.ply` and
/// `.obj`), those of an earlier run in the same folder; returns how many.
///
/// # Errors
///
/// [`SurfaceError::Io`] naming the file or folder that could not be listed or removed.
pub fn remove_surfaces(out: impl AsRef<Path>, first: usize) -> Result<usize, SurfaceError> {
    let dir = out.as_ref().join("surface");
    let io = |path: &Path, action, error| {
        SurfaceError::Io(sph_io::IoError::Io {
            path: path.to_path_buf(),
            action,
            error,
        })
    };
    let entries = match std::fs::read_dir(&dir) {
        Ok(entries) => entries,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(0),
        Err(e) => return Err(io(&dir, "list the folder", e)),
    };
    let mut removed = 0;
    for entry in entries {
        let entry = entry.map_err(|e| io(&dir, "list the folder", e))?;
        let name = entry.file_name();
        let Some(name) = name.to_str() else { continue };
        let number = [MeshFormat::Ply, MeshFormat::Obj]
            .iter()
            .find_map(|f| sph_io::frame_number(name, f.extension()));
        if number.is_some_and(|k| k >= first) {
            let path = entry.path();
            std::fs::remove_file(&path).map_err(|e| io(&path, "remove the surface", e))?;
            removed += 1;
        }
    }
    Ok(removed)
}

/// Where the surface of frame `index` of the run in `out` goes:
/// `out/surface/frame_NNNNN.<ply|obj>`.
pub fn surface_path(out: impl AsRef<Path>, index: usize, format: MeshFormat) -> PathBuf {
    out.as_ref()
        .join("surface")
        .join(format!("frame_{index:05}.{}", format.extension()))
}

/// The surface of the PLY frame at `path`, with the fields of `selection` at its vertices
/// and the frame's time.
///
/// # Errors
///
/// [`SurfaceError::Io`] when the frame cannot be read, [`SurfaceError::MissingField`] for a
/// field (or a coordinate) the frame lacks, [`SurfaceError::BadParticles`] for an integer
/// field asked for or a frame without particles, and the errors of [`reconstruct`].
pub fn reconstruct_frame(
    path: impl AsRef<Path>,
    settings: &SurfaceSettings,
    selection: &FieldSelection,
) -> Result<SurfaceMesh, SurfaceError> {
    let path = path.as_ref();
    let origin = path.display().to_string();
    let frame = read_ply(path)?;
    let missing = |field: &str| SurfaceError::MissingField {
        origin: origin.clone(),
        field: field.to_string(),
        available: available(&frame),
    };
    let positions = frame.positions().ok_or_else(|| {
        missing(
            ["x", "y", "z"]
                .into_iter()
                .find(|c| frame.column(c).is_none())
                .unwrap_or("x"),
        )
    })?;
    let names: Vec<String> = match selection {
        FieldSelection::All => {
            let mut names = Vec::new();
            if frame.velocities().is_some() {
                names.push(SPEED.to_string());
            }
            names.extend(
                frame
                    .properties
                    .iter()
                    .filter(|p| !p.ty.is_integer() && !["x", "y", "z"].contains(&p.name.as_str()))
                    .map(|p| p.name.clone()),
            );
            names
        }
        FieldSelection::Only(names) => names.clone(),
    };
    let mut columns: Vec<(String, Vec<f64>)> = Vec::with_capacity(names.len());
    for name in names {
        let values = if name == SPEED && frame.column(SPEED).is_none() {
            let velocities = frame.velocities().ok_or_else(|| missing(SPEED))?;
            velocities
                .iter()
                .map(|v| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt())
                .collect()
        } else {
            match frame.property_type(&name) {
                None => return Err(missing(&name)),
                Some(ty) if ty.is_integer() => {
                    return Err(SurfaceError::BadParticles {
                        origin,
                        reason: format!(
                            "field `{name}` is an integer property ({}), a category or an id \
                             that cannot be interpolated between particles",
                            ty.name()
                        ),
                    });
                }
                Some(_) => frame
                    .column(&name)
                    .map(<[f64]>::to_vec)
                    .ok_or_else(|| missing(&name))?,
            }
        };
        columns.push((name, values));
    }
    let fields: Vec<(&str, &[f64])> = columns
        .iter()
        .map(|(n, v)| (n.as_str(), v.as_slice()))
        .collect();
    let mut mesh = reconstruct(&origin, &positions, &fields, settings)?;
    mesh.time = frame.time;
    Ok(mesh)
}

/// The fields a frame offers, comma-separated, `speed` first where it can be derived.
fn available(frame: &PlyData) -> String {
    let mut names: Vec<&str> = Vec::new();
    if frame.velocities().is_some() && frame.column(SPEED).is_none() {
        names.push(SPEED);
    }
    names.extend(frame.properties.iter().map(|p| p.name.as_str()));
    names.join(", ")
}
