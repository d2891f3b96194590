//! `sph render` and `sph plot`: PNG pictures of a finished run's frames and statistics.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::ValueEnum;
use sph_render::{Axis, Field, MeshView, Projection, RenderSettings, RunOutput, render_mesh};

/// The axis a view looks down.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ViewAxis {
    /// From +x: -z to the right, y up.
    X,
    /// From above (+y): x to the right, -z up.
    Y,
    /// From +z: x to the right, y up.
    Z,
}

impl ViewAxis {
    fn axis(self) -> Axis {
        match self {
            ViewAxis::X => Axis::X,
            ViewAxis::Y => Axis::Y,
            ViewAxis::Z => Axis::Z,
        }
    }
}

/// Options of `sph render`.
#[derive(Debug, clap::Args)]
pub struct RenderArgs {
    /// The output folder of `sph run` (with frames/ and scene.json).
    #[arg(value_name = "OUT")]
    pub out: PathBuf,

    /// Draw only frame K (the K of frame_K.ply).
    #[arg(long, value_name = "K", conflicts_with_all = ["every", "sheet"])]
    pub frame: Option<usize>,

    /// Draw every N-th frame, starting with the first (default: every frame).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..), conflicts_with = "sheet")]
    pub every: Option<u64>,

    /// Draw one contact sheet of several frames, evenly spread over the run, with their times.
    #[arg(long)]
    pub sheet: bool,

    /// Draw the liquid surface instead of the particles (reconstructed as `sph surface` does,
    /// coloured by the field interpolated to it), into OUT/render/surface by default.
    #[arg(long, conflicts_with = "sheet")]
    pub surface: bool,

    /// Frames on the contact sheet.
    #[arg(long, value_name = "N", default_value_t = 6, requires = "sheet",
          value_parser = clap::value_parser!(u64).range(1..=64))]
    pub sheet_frames: u64,

    /// Field to colour by: speed, density-error, density, pressure, viscosity, shear-rate,
    /// temperature, material, or the name of any property of the frames.
    #[arg(long, value_name = "FIELD", default_value = "speed")]
    pub color: String,

    /// Axis to look down.
    #[arg(long, value_enum, value_name = "AXIS", default_value = "z")]
    pub view: ViewAxis,

    /// Perspective from above, right of and in front of the particles (seen from the
    /// --view side) instead of an orthographic view.
    #[arg(long)]
    pub perspective: bool,

    /// Picture width in pixels (default 960, 1440 for a sheet).
    #[arg(long, value_name = "PIXELS")]
    pub width: Option<u32>,

    /// Picture height in pixels (default 720, 900 for a sheet).
    #[arg(long, value_name = "PIXELS")]
    pub height: Option<u32>,

    /// Colour range (default: the field's range over all frames drawn).
    #[arg(long, num_args = 2, value_names = ["MIN", "MAX"], allow_negative_numbers = true)]
    pub range: Option<Vec<f64>>,

    /// Where to write: a folder for frames (default OUT/render), a file for a sheet
    /// (default OUT/render/sheet.png).
    #[arg(long, value_name = "PATH")]
    pub output: Option<PathBuf>,
}

/// Options of `sph plot`.
#[derive(Debug, clap::Args)]
pub struct PlotArgs {
    /// The output folder of `sph run` (with stats.csv).
    #[arg(value_name = "OUT")]
    pub out: PathBuf,

    /// Plot width in pixels.
    #[arg(long, value_name = "PIXELS", default_value_t = 900)]
    pub width: u32,

    /// Plot height in pixels.
    #[arg(long, value_name = "PIXELS", default_value_t = 500)]
    pub height: u32,

    /// Folder for the plots (default OUT/plots).
    #[arg(long, value_name = "DIR")]
    pub output: Option<PathBuf>,
}

/// Runs `sph render`.
pub fn render(args: &RenderArgs) -> Result<()> {
    let run = RunOutput::open(&args.out)?;
    let (width, height) = if args.sheet { (1440, 900) } else { (960, 720) };
    let range = match args.range.as_deref() {
        Some(&[min, max]) => Some((min, max)),
        _ => None,
    };
    let settings = RenderSettings {
        field: Field::parse(&args.color)?,
        projection: if args.perspective {
            Projection::Perspective(args.view.axis())
        } else {
            Projection::Orthographic(args.view.axis())
        },
        width: args.width.unwrap_or(width),
        height: args.height.unwrap_or(height),
        range,
    };
    if args.sheet {
        let frames = run.spread(args.sheet_frames as usize);
        let path = args
            .output
            .clone()
            .unwrap_or_else(|| args.out.join("render").join("sheet.png"));
        sph_render::render_contact_sheet(&run, &frames, &settings, &path)
            .with_context(|| format!("cannot draw the contact sheet of {}", args.out.display()))?;
        println!(
            "Wrote a contact sheet of {} frames coloured by {} to {}",
            frames.len(),
            args.color,
            path.display()
        );
        return Ok(());
    }
    let frames = match (args.frame, args.every) {
        (Some(k), _) => vec![run.frame(k)?],
        (None, every) => run.every(every.unwrap_or(1) as usize),
    };
    let default_dir = match args.surface {
        true => args.out.join("render").join("surface"),
        false => args.out.join("render"),
    };
    let dir = args.output.clone().unwrap_or(default_dir);
    let written = if args.surface {
        render_surfaces(&run, &frames, &settings, &dir)
    } else {
        sph_render::render_frames(&run, &frames, &settings, &dir).map_err(Into::into)
    }
    .with_context(|| format!("cannot draw the frames of {}", args.out.display()))?;
    match written.as_slice() {
        [one] => println!("Wrote {} (coloured by {})", one.display(), args.color),
        [first, .., last] => println!(
            "Wrote {} pictures coloured by {} to {} ({} to {})",
            written.len(),
            args.color,
            dir.display(),
            name(first),
            name(last)
        ),
        [] => {}
    }
    Ok(())
}

/// `sph render --surface`: each frame's surface, coloured by the field interpolated from the
/// particles to its vertices.
fn render_surfaces(
    run: &RunOutput,
    frames: &[&sph_render::FrameFile],
    settings: &RenderSettings,
    dir: &std::path::Path,
) -> Result<Vec<PathBuf>> {
    let surface = sph_surface::SurfaceSettings::from_run(run.dir())?;
    sph_render::render_frames_with(run, frames, settings, dir, |frame, style, _, caption| {
        let origin = frame.path.display().to_string();
        let fields = [("value", frame.values.as_slice())];
        let mesh = sph_surface::reconstruct(&origin, &frame.positions, &fields, &surface)?;
        let view = MeshView {
            vertices: &mesh.vertices,
            normals: &mesh.normals,
            values: &mesh.fields[0].values,
            triangles: &mesh.triangles,
        };
        Ok(render_mesh(&view, style, caption))
    })
}

fn name(path: &std::path::Path) -> String {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Runs `sph plot`.
pub fn plot(args: &PlotArgs) -> Result<()> {
    let dir = args
        .output
        .clone()
        .unwrap_or_else(|| args.out.join("plots"));
    let written = sph_render::plot_stats(&args.out, &dir, args.width, args.height)?;
    let names: Vec<String> = written.iter().map(|p| name(p)).collect();
    println!(
        "Wrote {} plots to {}: {}",
        written.len(),
        dir.display(),
        names.join(", ")
    );
    Ok(())
}
