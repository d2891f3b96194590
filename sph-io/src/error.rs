//! The error type of the crate.

use std::path::PathBuf;

/// Everything that can go wrong while reading or writing a file of this crate.
///
/// Every message names the file (or, for in-memory text and writers, the origin given by the
/// caller) and the reason; JSON errors also name the JSON path of the offending value, CSV
/// errors the line and column. No function of this crate panics on bad input: it returns one
/// of these.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum IoError {
    /// The operating system refused an operation (open, create, write, rename, ...).
    #[error("{path}: cannot {action}: {error}")]
    Io {
        /// The file or folder concerned.
        path: PathBuf,
        /// What was being done, e.g. `create the temporary file`.
        action: &'static str,
        /// The error reported by the operating system.
        error: std::io::Error,
    },

    /// A particle frame handed to the PLY writer is inconsistent (slice lengths, field names,
    /// comments, ids), or a `.pvd` entry cannot be written (time not finite, bad file name).
    #[error("{path}: invalid particle frame: {reason}")]
    InvalidFrame {
        /// The file that was to be written (`<writer>` for [`crate::write_ply_to`]).
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },

    /// A PLY file could not be read: wrong magic, unsupported format, malformed header,
    /// truncated payload, ...
    #[error("{path}: invalid PLY file: {reason}")]
    Ply {
        /// The file read.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },

    /// A VTK file (`.vtu` frame or `.pvd` collection) could not be read: not XML of the
    /// expected shape, a missing or malformed attribute, truncated appended data, ...
    #[error("{path}: invalid VTK file: {reason}")]
    Vtk {
        /// The file read.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },

    /// A CSV file could not be read, or a row handed to the writer is inconsistent.
    #[error("{path}:{line}: {reason}")]
    Csv {
        /// The file read or written.
        path: PathBuf,
        /// One-based line number in the file (for the writer: the line the row would have
        /// taken).
        line: usize,
        /// What is wrong, naming the column where one is concerned.
        reason: String,
    },

    /// A CSV writer was asked for an invalid header (empty, duplicate or unwritable names).
    #[error("{path}: invalid CSV header: {reason}")]
    CsvHeader {
        /// The file that was to be written.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },

    /// JSON text could not be parsed into the expected type, or a value could not be
    /// serialised.
    #[error(
        "{}{}: {}: {reason}",
        .path.display(),
        json_line_column(*.line, *.column),
        json_where(.json_path)
    )]
    Json {
        /// The file (or the origin given to [`crate::parse_json`]).
        path: PathBuf,
        /// The JSON path of the offending value, e.g. `fluids[0].material.viscosity`
        /// (`.` for the top level).
        json_path: String,
        /// One-based line of the error in the text (0 when unknown, e.g. while writing).
        line: usize,
        /// One-based column of the error in the text (0 when unknown).
        column: usize,
        /// What is wrong: unknown field, wrong type, missing field, syntax error, ...
        reason: String,
        /// The kind of error reported by `serde_json`.
        category: JsonErrorCategory,
    },

    /// A path that should be a folder exists but is something else.
    #[error("{path}: cannot use as an output folder: {reason}")]
    NotADirectory {
        /// The path concerned.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },

    /// The output folder of a run holds no frame of the kind asked for.
    #[error("{path}: no frames: {reason}")]
    NoFrames {
        /// The folder searched (`OUT/frames`).
        path: PathBuf,
        /// Why none was found.
        reason: String,
    },

    /// A path cannot name a file to be written (no file name, e.g. `/` or `..`).
    #[error("{path}: invalid output path: {reason}")]
    InvalidPath {
        /// The path concerned.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
}

/// The kind of a JSON error, mirroring `serde_json::error::Category`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JsonErrorCategory {
    /// Reading or writing the underlying bytes failed.
    Io,
    /// The text is not syntactically valid JSON.
    Syntax,
    /// The text is valid JSON but does not match the expected type (unknown field, wrong
    /// type, missing field, invalid value).
    Data,
    /// The text ended before the value was complete.
    Eof,
}

impl From<serde_json::error::Category> for JsonErrorCategory {
    fn from(c: serde_json::error::Category) -> Self {
        match c {
            serde_json::error::Category::Io => Self::Io,
            serde_json::error::Category::Syntax => Self::Syntax,
            serde_json::error::Category::Data => Self::Data,
            serde_json::error::Category::Eof => Self::Eof,
        }
    }
}

/// `:line:column` when known.
fn json_line_column(line: usize, column: usize) -> String {
    if line == 0 {
        String::new()
    } else {
        format!(":{line}:{column}")
    }
}

/// Where in the JSON document, in words.
fn json_where(json_path: &str) -> String {
    if json_path == "." || json_path.is_empty() {
        "at the top level of the JSON document".to_string()
    } else {
        format!("at JSON path `{json_path}`")
    }
}

impl IoError {
    /// The file (or origin) the error is about.
    pub fn path(&self) -> &std::path::Path {
        match self {
            IoError::Io { path, .. }
            | IoError::InvalidFrame { path, .. }
            | IoError::Ply { path, .. }
            | IoError::Vtk { path, .. }
            | IoError::Csv { path, .. }
            | IoError::CsvHeader { path, .. }
            | IoError::Json { path, .. }
            | IoError::NotADirectory { path, .. }
            | IoError::NoFrames { path, .. }
            | IoError::InvalidPath { path, .. } => path,
        }
    }

    pub(crate) fn io(
        path: impl Into<PathBuf>,
        action: &'static str,
        error: std::io::Error,
    ) -> Self {
        IoError::Io {
            path: path.into(),
            action,
            error,
        }
    }
}
