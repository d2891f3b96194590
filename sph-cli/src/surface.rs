//! `sph surface` and `sph run --surface`: liquid surfaces of a run's frames as meshes in
//! `OUT/surface/`, with the particles' fields at the vertices.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::ValueEnum;
use sph_sim::{SimError, Simulation};
use sph_surface::{
    FieldSelection, MeshFormat, SurfaceMesh, SurfaceSettings, find_frame, list_frames,
    reconstruct_frame, surface_path, write_mesh,
};

/// The file format of the surfaces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SurfaceFormat {
    /// Binary PLY with the fields as float vertex properties (Blender, Houdini, ParaView).
    Ply,
    /// Wavefront OBJ: geometry and normals only (OBJ has no per-vertex scalars).
    Obj,
}

impl From<SurfaceFormat> for MeshFormat {
    fn from(format: SurfaceFormat) -> Self {
        match format {
            SurfaceFormat::Ply => MeshFormat::Ply,
            SurfaceFormat::Obj => MeshFormat::Obj,
        }
    }
}

/// Options of `sph surface`.
#[derive(Debug, clap::Args)]
pub struct SurfaceArgs {
    /// The output folder of `sph run` (with frames/ and scene.json).
    #[arg(value_name = "OUT")]
    pub out: PathBuf,

    /// The frame to reconstruct: its number K (of frame_K.ply), or `all`.
    #[arg(long, value_name = "K|all", default_value = "all", value_parser = frame_choice)]
    pub frame: FrameChoice,

    /// File format of the surfaces.
    #[arg(long, value_enum, value_name = "FORMAT", default_value = "ply")]
    pub format: SurfaceFormat,

    /// Fields at the vertices, comma-separated (`speed` or properties of the frames; default:
    /// speed and every floating-point property). PLY only.
    #[arg(
        long,
        value_name = "A,B",
        value_delimiter = ',',
        conflicts_with = "no_fields"
    )]
    pub fields: Option<Vec<String>>,

    /// No fields at the vertices, only the geometry.
    #[arg(long)]
    pub no_fields: bool,

    /// Iso-surface threshold, as a fraction of the rest density.
    #[arg(long, value_name = "FRACTION", default_value_t = sph_surface::DEFAULT_ISO_THRESHOLD)]
    pub iso_threshold: f64,

    /// Edge of the marching-cubes cells, as a fraction of the particle radius.
    #[arg(long, value_name = "FRACTION", default_value_t = sph_surface::DEFAULT_CUBE_SIZE)]
    pub cube_size: f64,

    /// Passes of Laplacian smoothing of the mesh (each moves a vertex half way to the mean of
    /// its neighbours; it shrinks the surface a little).
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub smoothing: u32,
}

/// The frames of `sph surface --frame`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrameChoice {
    /// Every frame of the run.
    All,
    /// The frame with this number.
    One(usize),
}

/// `all` or a frame number.
fn frame_choice(s: &str) -> Result<FrameChoice, String> {
    if s.trim() == "all" {
        return Ok(FrameChoice::All);
    }
    s.trim()
        .parse::<usize>()
        .map(FrameChoice::One)
        .map_err(|_| format!("must be a frame number or `all`, got `{s}`"))
}

/// Runs `sph surface`.
pub fn surface(args: &SurfaceArgs) -> Result<()> {
    let out = &args.out;
    let frames = list_frames(out)?;
    let settings = SurfaceSettings {
        iso_threshold: args.iso_threshold,
        cube_size: args.cube_size,
        smoothing_iterations: args.smoothing,
        ..SurfaceSettings::from_run(out)?
    };
    settings.validate("command line")?;
    let format = MeshFormat::from(args.format);
    if !format.has_fields() && args.fields.is_some() {
        anyhow::bail!(
            "--fields: OBJ files have no per-vertex values; use --format ply for the fields"
        );
    }
    let selection = match (&args.fields, args.no_fields || !format.has_fields()) {
        (_, true) => FieldSelection::Only(Vec::new()),
        (Some(names), false) => FieldSelection::Only(names.clone()),
        (None, false) => FieldSelection::All,
    };
    let chosen = match args.frame {
        FrameChoice::One(k) => vec![find_frame(out, &frames, k)?.clone()],
        FrameChoice::All => frames,
    };
    let dir = out.join("surface");
    sph_io::ensure_dir(&dir)?;
    let mut triangles = (usize::MAX, 0);
    let mut fields = Vec::new();
    for frame in &chosen {
        let mesh = reconstruct_frame(&frame.path, &settings, &selection)?;
        write_mesh(surface_path(out, frame.index, format), &mesh, format)?;
        triangles = (
            triangles.0.min(mesh.triangles.len()),
            triangles.1.max(mesh.triangles.len()),
        );
        fields = mesh.fields.iter().map(|f| f.name.clone()).collect();
    }
    let (first, last) = (&chosen[0], &chosen[chosen.len() - 1]);
    let count = |n: usize| crate::format::count(n as u64);
    let what = if chosen.len() == 1 {
        format!(
            "Wrote the surface of frame {} to {}",
            first.index,
            surface_path(out, first.index, format).display()
        )
    } else {
        format!(
            "Wrote {} surfaces to {} (frame_{:05}.{ext} to frame_{:05}.{ext})",
            chosen.len(),
            dir.display(),
            first.index,
            last.index,
            ext = format.extension()
        )
    };
    let size = if triangles.0 == triangles.1 {
        format!("{} triangles", count(triangles.0))
    } else {
        format!("{} to {} triangles", count(triangles.0), count(triangles.1))
    };
    let carried = if !format.has_fields() {
        "no fields (OBJ has no per-vertex values)".to_string()
    } else if fields.is_empty() {
        "no fields".to_string()
    } else {
        format!("fields {}", fields.join(", "))
    };
    println!("{what}: {size}, {carried}");
    Ok(())
}

/// `sph run --surface`: the surface of each PLY frame, reconstructed as it is written, into
/// `OUT/surface/frame_NNNNN.ply` with the default settings of `sph surface`.
pub struct LiveSurface {
    out: PathBuf,
    settings: SurfaceSettings,
}

impl LiveSurface {
    /// Surfaces of the run of `sim` in `out`, with its particle radius, support and kernel.
    pub fn new(out: &Path, sim: &Simulation) -> Result<Self> {
        let scene = sim.scene();
        let settings = SurfaceSettings {
            kernel: scene.kernel,
            ..SurfaceSettings::new(
                crate::real(scene.particle_radius),
                crate::real(scene.support_radius()),
            )
        };
        settings.validate(&scene.name)?;
        let dir = out.join("surface");
        sph_io::ensure_dir(&dir).with_context(|| "--surface: cannot make the surface folder")?;
        Ok(Self {
            out: out.to_path_buf(),
            settings,
        })
    }

    /// Reconstructs the PLY frame `frame` just written and writes its surface.
    pub fn update(&self, frame: usize) -> Result<(), SimError> {
        let path = sph_sim::Recorder::frame_path(&self.out, frame);
        let mesh: SurfaceMesh = reconstruct_frame(&path, &self.settings, &FieldSelection::All)
            .map_err(|e| SimError::stage("surface", e))?;
        write_mesh(
            surface_path(&self.out, frame, MeshFormat::Ply),
            &mesh,
            MeshFormat::Ply,
        )
        .map_err(|e| SimError::stage("surface", e))
    }
}
