//! Pictures of SPH runs as PNG files, in pure Rust: particle frames drawn as shaded discs
//! coloured by a field (orthographic along an axis or in perspective), contact sheets of
//! several frames, and line plots of `stats.csv`.
//!
//! The renderer takes [`Particles`] (positions and one value per particle), which both a PLY
//! frame ([`RunOutput::load`]) and a running simulation can provide, so the same code draws
//! finished runs and live previews. Text uses an 8x8 bitmap font; pictures of the same input
//! are byte-identical.
//!
//! ```
//! use sph_render::{Axis, Bounds, ColorScale, Particles, Projection, Style, render_frame};
//!
//! let positions = [[0.0, 0.0, 0.0], [0.1, 0.05, 0.0]];
//! let speeds = [0.0, 1.5];
//! let particles = Particles { positions: &positions, values: &speeds, radius: 0.02 };
//! let style = Style {
//!     projection: Projection::Orthographic(Axis::Z),
//!     bounds: Bounds::of(&positions).unwrap().grown(0.02),
//!     scale: ColorScale::spanning(&speeds),
//!     label: "speed (m/s)".into(),
//!     width: 320,
//!     height: 200,
//! };
//! let image = render_frame(&particles, &style, "t = 0.000 s");
//! assert_eq!((image.width(), image.height()), (320, 200));
//! # Ok::<(), sph_render::RenderError>(())
//! ```
#![warn(missing_docs)]
#![forbid(unsafe_code)]

mod camera;
mod color;
mod error;
mod field;
mod image;
mod mesh_picture;
mod picture;
mod plot;
mod run;
mod sequence;
mod sheet;
mod stats_plots;

pub use camera::{Axis, Bounds, Camera, Projected, Projection};
pub use color::{ColorScale, NAN_COLOR, category, continuous, finite_range};
pub use error::RenderError;
pub use field::Field;
pub use image::{GLYPH_SIZE, Image, Rgb, format_number, text_width};
pub use mesh_picture::{MeshView, draw_mesh, render_mesh};
pub use picture::{
    BACKGROUND, BAR_PANEL, CAPTION, MAX_SIZE, MIN_SIZE, Particles, Style, TEXT, check_size,
    draw_caption_and_bar, draw_color_bar, draw_particles, render_frame, render_view, shaded,
    sphere_shade, time_label,
};
pub use plot::{
    INK, LinePlot, MIN_PLOT_SIZE, PLOT_BACKGROUND, Series, render_plot, tick_label, ticks,
};
pub use run::{FrameFile, LoadedFrame, MaterialInfo, RunOutput, SceneInfo};
pub use sequence::{
    MIN_SHEET_SIZE, RenderSettings, check_range, render_contact_sheet, render_frames,
    render_frames_with,
};
pub use sheet::{grid, render_sheet};
pub use stats_plots::plot_stats;
