//! The error type of the crate.

use std::path::PathBuf;

use sph_io::IoError;

/// Everything that can go wrong while drawing a run: every message names the file or the
/// option concerned and the reason.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// Reading a frame, `stats.csv` or `scene.json`, or writing an image, failed.
    #[error(transparent)]
    Io(#[from] IoError),

    /// The output folder of a run holds no frame.
    #[error("{path}: no frames to draw: {reason}")]
    NoFrames {
        /// The folder searched (`OUT/frames`).
        path: PathBuf,
        /// Why none was found.
        reason: String,
    },

    /// A frame asked for by number does not exist.
    #[error("{path}: there is no frame {index} (the run has frames {first} to {last})")]
    FrameNotFound {
        /// The frames folder.
        path: PathBuf,
        /// The frame number asked for.
        index: usize,
        /// The first frame number present.
        first: usize,
        /// The last frame number present.
        last: usize,
    },

    /// A frame lacks the field to colour by (or the positions).
    #[error("{path}: the frame has no field `{field}` (it has: {available})")]
    MissingField {
        /// The frame file.
        path: PathBuf,
        /// The field asked for.
        field: String,
        /// The fields the frame has, comma-separated.
        available: String,
    },

    /// A frame's content does not fit the run (e.g. a material index the scene lacks).
    #[error("{path}: {reason}")]
    BadFrame {
        /// The frame file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },

    /// `scene.json` is missing or lacks what a field needs (the rest densities).
    #[error("{path}: {reason}")]
    SceneInfo {
        /// The scene file of the run.
        path: PathBuf,
        /// What is missing or wrong.
        reason: String,
    },

    /// `stats.csv` is missing, empty or has no column to plot.
    #[error("{path}: cannot plot: {reason}")]
    Stats {
        /// The statistics file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },

    /// A drawing option is out of range (image size, colour range, frame selection).
    #[error("{option}: {reason}")]
    InvalidOption {
        /// The option, as the command line spells it (e.g. `--range`).
        option: &'static str,
        /// What is wrong with its value.
        reason: String,
    },

    /// The PNG encoder refused the image.
    #[error("{path}: cannot encode the PNG image: {reason}")]
    Png {
        /// The image file that was to be written.
        path: PathBuf,
        /// The encoder's message.
        reason: String,
    },
}
