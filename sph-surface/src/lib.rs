//! Liquid surfaces of SPH particles, for renderers: a closed triangle mesh around the fluid
//! (splashsurf_lib's marching cubes on the particles' density), per-vertex fields interpolated
//! from the particles with the scene's kernel (temperature, viscosity, speed, any scalar of a
//! frame), written as binary PLY (with the fields as float vertex properties, which Blender
//! and Houdini read as attributes) or OBJ (geometry and normals only: OBJ has no per-vertex
//! scalars).
//!
//! ```
//! use sph_surface::{SurfaceSettings, reconstruct};
//!
//! // A 6 x 6 x 6 block of particles of radius 0.01 m, with a temperature rising along x.
//! let r = 0.01;
//! let mut positions = Vec::new();
//! for i in 0..6 {
//!     for j in 0..6 {
//!         for k in 0..6 {
//!             positions.push([(2 * i) as f64 * r, (2 * j) as f64 * r, (2 * k) as f64 * r]);
//!         }
//!     }
//! }
//! let temperature: Vec<f64> = positions.iter().map(|p| 20.0 + 100.0 * p[0]).collect();
//! let settings = SurfaceSettings::new(r, 4.0 * r);
//! let mesh = reconstruct("block", &positions, &[("temperature", &temperature)], &settings)?;
//! assert!(mesh.is_closed());
//! assert!(mesh.enclosed_volume() > 0.0);
//! assert_eq!(mesh.field("temperature").unwrap().len(), mesh.vertices.len());
//! # Ok::<(), sph_surface::SurfaceError>(())
//! ```
#![warn(missing_docs)]
#![forbid(unsafe_code)]

mod error;
mod frames;
mod geometry;
mod interpolate;
mod mesh;
mod mesh_file;
mod reconstruct;
mod settings;

pub use error::SurfaceError;
pub use frames::{
    FieldSelection, FrameFile, SPEED, find_frame, list_frames, reconstruct_frame, remove_surfaces,
    surface_path,
};
pub use interpolate::interpolate_fields;
pub use mesh::{SurfaceMesh, VertexField};
pub use mesh_file::{MeshFormat, write_mesh};
pub use reconstruct::reconstruct;
pub use settings::{
    DEFAULT_CUBE_SIZE, DEFAULT_ISO_THRESHOLD, MAX_CUBE_SIZE, MAX_SMOOTHING_ITERATIONS,
    MIN_CUBE_SIZE, SMOOTHING_WEIGHT, SurfaceSettings,
};
