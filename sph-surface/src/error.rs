//! The error type of the crate.

use std::path::PathBuf;

use sph_io::IoError;

/// Everything that can go wrong while making or writing a surface: every message names the
/// file, field or setting concerned and the reason.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SurfaceError {
    /// Reading a frame or `scene.json`, or writing a mesh, failed; also a run without PLY
    /// frames (`IoError::NoFrames`).
    #[error(transparent)]
    Io(#[from] IoError),

    /// The run's `scene.json` is missing.
    #[error("{path}: cannot read the scene: {reason}")]
    NoScene {
        /// The path of `scene.json`.
        path: PathBuf,
        /// Why it cannot be used.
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

    /// A frame lacks a field asked for (or the positions).
    #[error("{origin}: the frame has no field `{field}` (it has: {available})")]
    MissingField {
        /// The frame file, or the caller's name for in-memory particles.
        origin: String,
        /// The field asked for.
        field: String,
        /// The fields the frame has, comma-separated.
        available: String,
    },

    /// The particles cannot be reconstructed: none at all, a non-finite position, a field of
    /// the wrong length.
    #[error("{origin}: {reason}")]
    BadParticles {
        /// The frame file, or the caller's name for in-memory particles.
        origin: String,
        /// What is wrong.
        reason: String,
    },

    /// A setting is out of its range (radius, support, threshold, cube size, smoothing).
    #[error("{origin}: `{setting}` {reason}")]
    BadSetting {
        /// Where the setting came from (`scene.json`'s path, or `options`).
        origin: String,
        /// The setting's name, as the command line or `scene.json` spells it.
        setting: &'static str,
        /// What is wrong with its value.
        reason: String,
    },

    /// splashsurf_lib failed to reconstruct the surface.
    #[error("{origin}: the surface reconstruction failed")]
    Reconstruction {
        /// The frame file, or the caller's name for in-memory particles.
        origin: String,
        /// The library's error, with its causes.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },

    /// A mesh that the file format cannot hold.
    #[error("{path}: cannot write the surface: {reason}")]
    BadMesh {
        /// The file that was to be written.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
}
