//! Drawing the frames of a run to PNG files: one picture per frame, or a contact sheet, with
//! the view and the colour range fixed over all frames of one call.

use std::path::{Path, PathBuf};

use crate::RenderError;
use crate::camera::{Bounds, Projection};
use crate::color::{ColorScale, finite_range};
use crate::field::Field;
use crate::image::Image;
use crate::picture::{MIN_SIZE, Particles, Style, check_size, render_frame, time_label};
use crate::run::{FrameFile, LoadedFrame, RunOutput};
use crate::sheet::render_sheet;

/// What to draw and how, for [`render_frames`] and [`render_contact_sheet`].
#[derive(Debug, Clone, PartialEq)]
pub struct RenderSettings {
    /// The field the particles are coloured by.
    pub field: Field,
    /// The projection.
    pub projection: Projection,
    /// Picture width in pixels.
    pub width: u32,
    /// Picture height in pixels.
    pub height: u32,
    /// The colour range; `None`: the range of the field over all frames drawn.
    pub range: Option<(f64, f64)>,
}

/// Checks a `--range MIN MAX`.
///
/// # Errors
///
/// [`RenderError::InvalidOption`] (`--range`) unless both are finite and `min < max`.
pub fn check_range(min: f64, max: f64) -> Result<(), RenderError> {
    if !(min.is_finite() && max.is_finite()) || min >= max {
        return Err(RenderError::InvalidOption {
            option: "--range",
            reason: format!("MIN {min} must be a finite number below MAX {max}"),
        });
    }
    Ok(())
}

/// Reads `frames` once to find the region to frame and the colour scale shared by all.
fn common_style(
    run: &RunOutput,
    frames: &[&FrameFile],
    settings: &RenderSettings,
) -> Result<(Style, f64), RenderError> {
    let mut bounds: Option<Bounds> = None;
    let mut range: Option<(f64, f64)> = None;
    let mut categories = 0usize;
    let mut radius = None;
    for frame in frames {
        let loaded = run.load(frame, &settings.field)?;
        radius.get_or_insert_with(|| run.particle_radius(&loaded.positions));
        if let Some(b) = Bounds::of(&loaded.positions) {
            bounds = Some(bounds.map_or(b, |old| old.union(&b)));
        }
        if let Some((lo, hi)) = finite_range(&loaded.values) {
            range = Some(range.map_or((lo, hi), |(a, b)| (a.min(lo), b.max(hi))));
            categories = categories.max(hi.max(0.0) as usize + 1);
        }
    }
    let radius = radius.unwrap_or(1.0);
    let scale = if settings.field.is_categorical() {
        ColorScale::Categories {
            names: run.material_names(categories),
        }
    } else {
        let (min, max) = settings.range.or(range).unwrap_or((0.0, 1.0));
        ColorScale::Continuous { min, max }
    };
    let bounds = bounds
        .unwrap_or(Bounds {
            min: [0.0; 3],
            max: [0.0; 3],
        })
        .grown(radius);
    let style = Style {
        projection: settings.projection,
        bounds,
        scale,
        label: settings.field.label(),
        width: settings.width,
        height: settings.height,
    };
    Ok((style, radius))
}

fn validate(settings: &RenderSettings, min: (u32, u32)) -> Result<(), RenderError> {
    check_size(settings.width, settings.height, min)?;
    if let Some((min, max)) = settings.range {
        check_range(min, max)?;
    }
    Ok(())
}

fn particles(frame: &LoadedFrame, radius: f64) -> Particles<'_> {
    Particles {
        positions: &frame.positions,
        values: &frame.values,
        radius,
    }
}

/// Draws each of `frames` to `dir/frame_NNNNN.png` (the frame's number), creating `dir`.
/// The view and the colour range are the same for all of them. Returns the files written.
///
/// # Errors
///
/// [`RenderError::InvalidOption`] for a bad size or range, the errors of
/// [`RunOutput::load`] for a frame that cannot be read or lacks the field, and
/// [`RenderError::Io`] when a picture cannot be written.
pub fn render_frames(
    run: &RunOutput,
    frames: &[&FrameFile],
    settings: &RenderSettings,
    dir: &Path,
) -> Result<Vec<PathBuf>, RenderError> {
    render_frames_with(
        run,
        frames,
        settings,
        dir,
        |loaded, style, radius, caption| {
            Ok(render_frame(&particles(loaded, radius), style, caption))
        },
    )
}

/// As [`render_frames`], with each picture drawn by `draw` from the frame (its positions and
/// the field's values), the shared style, the particle radius and the caption: the particles
/// of a frame can be drawn otherwise, as the surface around them for example.
///
/// # Errors
///
/// Those of [`render_frames`], and those of `draw`.
pub fn render_frames_with<E, F>(
    run: &RunOutput,
    frames: &[&FrameFile],
    settings: &RenderSettings,
    dir: &Path,
    mut draw: F,
) -> Result<Vec<PathBuf>, E>
where
    E: From<RenderError>,
    F: FnMut(&LoadedFrame, &Style, f64, &str) -> Result<Image, E>,
{
    validate(settings, MIN_SIZE)?;
    let (style, radius) = common_style(run, frames, settings)?;
    sph_io::ensure_dir(dir).map_err(RenderError::from)?;
    let mut written = Vec::with_capacity(frames.len());
    for frame in frames {
        let loaded = run.load(frame, &settings.field)?;
        let caption = time_label(loaded.time, loaded.index);
        let image = draw(&loaded, &style, radius, &caption)?;
        let path = dir.join(format!("frame_{:05}.png", frame.index));
        image.save_png(&path)?;
        written.push(path);
    }
    Ok(written)
}

/// The smallest contact sheet: room for the colour bar panel and a tile.
pub const MIN_SHEET_SIZE: (u32, u32) = (MIN_SIZE.0 + 60, MIN_SIZE.1 + 40);

/// Draws `frames` into one contact sheet at `path` (its folder is created), each tile with
/// its time, one colour range and view for all.
///
/// # Errors
///
/// As [`render_frames`]; [`RenderError::InvalidOption`] (`--sheet-frames`) when `frames` is
/// empty.
pub fn render_contact_sheet(
    run: &RunOutput,
    frames: &[&FrameFile],
    settings: &RenderSettings,
    path: &Path,
) -> Result<(), RenderError> {
    validate(settings, MIN_SHEET_SIZE)?;
    if frames.is_empty() {
        return Err(RenderError::InvalidOption {
            option: "--sheet-frames",
            reason: "a contact sheet needs at least one frame".into(),
        });
    }
    let (style, radius) = common_style(run, frames, settings)?;
    let loaded = frames
        .iter()
        .map(|f| run.load(f, &settings.field))
        .collect::<Result<Vec<_>, _>>()?;
    let tiles: Vec<(Particles<'_>, String)> = loaded
        .iter()
        .map(|f| (particles(f, radius), time_label(f.time, f.index)))
        .collect();
    let title = format!("{} frames of {}", frames.len(), run.dir().display());
    let image = render_sheet(&tiles, &style, &title);
    if let Some(parent) = path.parent() {
        sph_io::ensure_dir(parent)?;
    }
    image.save_png(path)
}
