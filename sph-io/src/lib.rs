//! Files of the simulation: particle frames as binary PLY (for Houdini, Blender, ParaView) and
//! as VTK XML `.vtu` files with a `.pvd` time series (for ParaView), per-step statistics as
//! CSV, and JSON scene and configuration files.
//!
//! Every function returns [`IoError`] on failure, never panics on bad input, and every error
//! message names the file and the reason (for JSON also the path of the offending value, for
//! CSV the line and column). Files that are written whole (PLY and VTU frames, `.pvd`
//! collections, JSON, the CSV header) are written atomically: to a temporary file in the same
//! folder, then renamed into place ([`write_atomic`]); CSV rows are appended whole.
//!
//! ```
//! use sph_io::{CsvWriter, ensure_dir, read_csv};
//!
//! let dir = std::env::temp_dir().join(format!("sph_io_lib_doc_{}", std::process::id()));
//! ensure_dir(dir.join("frames"))?;
//! let mut stats = CsvWriter::create(dir.join("stats.csv"), &["step", "time"])?;
//! stats.write_row(&[0u64.into(), 0.0f64.into()])?;
//! stats.write_row(&[1u64.into(), 1e-4f64.into()])?;
//! assert_eq!(read_csv(dir.join("stats.csv"))?.len(), 2);
//! # std::fs::remove_dir_all(&dir).unwrap();
//! # Ok::<(), sph_io::IoError>(())
//! ```
#![warn(missing_docs)]
#![forbid(unsafe_code)]

mod csv;
mod error;
mod frame_files;
mod fs;
mod json;
mod ply;
mod pvd;
mod vtu;
mod xml;

pub use csv::{CsvValue, CsvWriter, Table, read_csv};
pub use error::{IoError, JsonErrorCategory};
pub use frame_files::{frame_number, list_frame_files, run_frames};
pub use fs::{ensure_dir, write_atomic, write_file_atomic};
pub use json::{parse_json, read_json, write_json_pretty};
pub use ply::{
    Frame, PlyColumn, PlyData, PlyProperty, PlyScalarType, RESERVED_PLY_NAMES, encode_ply,
    parse_ply, read_ply, write_ply, write_ply_to,
};
pub use pvd::{PvdEntry, PvdWriter, read_pvd, write_pvd};
pub use vtu::{VTU_VELOCITY, VtuArray, VtuData, read_vtu, write_vtu};
