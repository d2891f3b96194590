//! JSON files whose errors name the file, the JSON path of the offending value and the
//! reason.

use std::path::{Path, PathBuf};

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::IoError;
use crate::fs::{read_file, write_file_atomic};

fn json_error(path: &Path, json_path: String, error: &serde_json::Error) -> IoError {
    let full = error.to_string();
    // serde_json appends " at line L column C"; the location has fields of its own.
    let suffix = format!(" at line {} column {}", error.line(), error.column());
    let reason = full.strip_suffix(&suffix).unwrap_or(&full).to_string();
    IoError::Json {
        path: path.to_path_buf(),
        json_path,
        line: error.line(),
        column: error.column(),
        reason,
        category: error.classify().into(),
    }
}

fn deserialize<'de, R, T>(mut de: serde_json::Deserializer<R>, path: &Path) -> Result<T, IoError>
where
    R: serde_json::de::Read<'de>,
    T: DeserializeOwned,
{
    let value: T = serde_path_to_error::deserialize(&mut de)
        .map_err(|e| json_error(path, e.path().to_string(), e.inner()))?;
    // Trailing characters after the value are an error too.
    de.end().map_err(|e| json_error(path, ".".into(), &e))?;
    Ok(value)
}

/// Parses JSON `text` into a `T`; `origin` (a file name, `<command line>`, ...) names the
/// text in errors.
///
/// # Errors
///
/// [`IoError::Json`] naming `origin`, the JSON path of the offending value (e.g.
/// `fluids[0].material.viscosity`), the line and column, and the reason: syntax error, wrong
/// type, unknown field (with `#[serde(deny_unknown_fields)]`), missing field, invalid value,
/// trailing characters.
pub fn parse_json<T: DeserializeOwned>(text: &str, origin: &str) -> Result<T, IoError> {
    deserialize(
        serde_json::Deserializer::from_str(text),
        &PathBuf::from(origin),
    )
}

/// Reads the JSON file `path` into a `T`.
///
/// ```
/// #[derive(Debug, serde::Deserialize)]
/// #[serde(deny_unknown_fields)]
/// struct Material {
///     #[allow(dead_code)]
///     viscosity: f64,
/// }
///
/// let path = std::env::temp_dir().join(format!("sph_io_json_doc_{}.json", std::process::id()));
/// std::fs::write(&path, r#"{ "viscosity": "high" }"#).unwrap();
/// let err = sph_io::read_json::<Material>(&path).unwrap_err().to_string();
/// assert!(err.contains("sph_io_json_doc_"), "{err}");
/// assert!(err.contains("`viscosity`"), "{err}");
/// assert!(err.contains("invalid type: string \"high\", expected f64"), "{err}");
/// # std::fs::remove_file(&path).unwrap();
/// ```
///
/// # Errors
///
/// [`IoError::Io`] if the file cannot be read, [`IoError::Json`] as for [`parse_json`]
/// (invalid UTF-8 included).
pub fn read_json<T: DeserializeOwned>(path: impl AsRef<Path>) -> Result<T, IoError> {
    let path = path.as_ref();
    let bytes = read_file(path)?;
    deserialize(serde_json::Deserializer::from_slice(&bytes), path)
}

/// Writes `value` as pretty-printed JSON (with a final newline) to `path`, atomically like
/// [`crate::write_ply`].
///
/// # Errors
///
/// [`IoError::Json`] naming the JSON path of a value that cannot be serialised (e.g. a map
/// with non-string keys), [`IoError::Io`] if the file cannot be written.
pub fn write_json_pretty<T: Serialize + ?Sized>(
    path: impl AsRef<Path>,
    value: &T,
) -> Result<(), IoError> {
    let path = path.as_ref();
    let mut bytes = Vec::with_capacity(4096);
    let mut ser = serde_json::Serializer::pretty(&mut bytes);
    serde_path_to_error::serialize(value, &mut ser)
        .map_err(|e| json_error(path, e.path().to_string(), e.inner()))?;
    bytes.push(b'\n');
    write_file_atomic(path, &bytes)
}
