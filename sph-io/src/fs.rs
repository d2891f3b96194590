//! File-system helpers: output folders and atomic writes.

use std::ffi::OsString;
use std::fs::{self, File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::IoError;

/// Creates the folder `path` and all its missing parents; succeeds if it already exists.
///
/// # Errors
///
/// [`IoError::NotADirectory`] when `path` (or a parent) exists but is not a folder,
/// [`IoError::Io`] when the operating system refuses to create it. Both name the path.
pub fn ensure_dir(path: impl AsRef<Path>) -> Result<(), IoError> {
    let path = path.as_ref();
    if path.as_os_str().is_empty() {
        return Ok(()); // the current folder
    }
    if let Ok(meta) = fs::metadata(path) {
        return if meta.is_dir() {
            Ok(())
        } else {
            Err(IoError::NotADirectory {
                path: path.to_path_buf(),
                reason: "it exists and is not a folder".into(),
            })
        };
    }
    if let Err(error) = fs::create_dir_all(path) {
        // A parent that is a file gives an obscure OS message; say what is wrong.
        if let Some(file) = path.ancestors().skip(1).find(|a| a.is_file()) {
            return Err(IoError::NotADirectory {
                path: path.to_path_buf(),
                reason: format!("its parent {} is a file, not a folder", file.display()),
            });
        }
        // Another process may have created it between the check and the call.
        if path.is_dir() {
            return Ok(());
        }
        return Err(IoError::io(path, "create the folder", error));
    }
    Ok(())
}

/// Writes `bytes` to `path` atomically: to a temporary file in the same folder, flushed to
/// disk, then renamed over `path`. Readers never see a half-written file, and a crash leaves
/// either the old file or the new one (plus, at worst, a hidden `.*.tmp` file).
///
/// The folder must exist (see [`ensure_dir`]). [`write_atomic`] streams instead of taking the
/// whole content.
///
/// # Errors
///
/// [`IoError::InvalidPath`] if `path` has no file name, [`IoError::Io`] naming `path` and the
/// step that failed otherwise. The temporary file is removed on failure.
pub fn write_file_atomic(path: impl AsRef<Path>, bytes: &[u8]) -> Result<(), IoError> {
    write_atomic(path, |out| out.write_all(bytes))
}

/// Writes `path` atomically from what `write` puts into the (buffered) writer it is given:
/// the bytes go to a hidden temporary file in the same folder, which is flushed to disk and
/// renamed over `path` only once `write` has returned `Ok`. If `write` or any later step
/// fails, the temporary file is removed and `path` keeps its earlier content (or stays
/// absent).
///
/// ```
/// use std::io::{BufWriter, Write};
///
/// let path = std::env::temp_dir().join(format!("sph_io_atomic_doc_{}.txt", std::process::id()));
/// sph_io::write_atomic(&path, |out| writeln!(out, "kept"))?;
/// let failed = sph_io::write_atomic(&path, |out| {
///     writeln!(out, "half")?;
///     Err(std::io::Error::other("the encoder gave up"))
/// });
/// assert!(failed.is_err());
/// assert_eq!(std::fs::read_to_string(&path).unwrap(), "kept\n");
/// # std::fs::remove_file(&path).unwrap();
/// # Ok::<(), sph_io::IoError>(())
/// ```
///
/// # Errors
///
/// [`IoError::InvalidPath`] if `path` has no file name; [`IoError::Io`] naming `path` and the
/// step that failed (an error of `write` is reported as `write the temporary file`).
pub fn write_atomic<F>(path: impl AsRef<Path>, write: F) -> Result<(), IoError>
where
    F: FnOnce(&mut dyn Write) -> std::io::Result<()>,
{
    let path = path.as_ref();
    let tmp = temp_path(path)?;
    let result = write_and_rename(path, &tmp, write);
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

fn write_and_rename<F>(path: &Path, tmp: &Path, write: F) -> Result<(), IoError>
where
    F: FnOnce(&mut dyn Write) -> std::io::Result<()>,
{
    let file = OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(tmp)
        .map_err(|e| IoError::io(path, "create the temporary file", e))?;
    let mut out = BufWriter::with_capacity(1 << 16, file);
    write(&mut out)
        .and_then(|()| out.flush())
        .map_err(|e| IoError::io(path, "write the temporary file", e))?;
    let file = out
        .into_inner()
        .map_err(|e| IoError::io(path, "write the temporary file", e.into_error()))?;
    file.sync_data()
        .map_err(|e| IoError::io(path, "flush the temporary file to disk", e))?;
    drop::<File>(file);
    fs::rename(tmp, path).map_err(|e| IoError::io(path, "rename the temporary file into place", e))
}

/// `dir/.name.<pid>.<n>.tmp` next to `path`.
fn temp_path(path: &Path) -> Result<PathBuf, IoError> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let name = path.file_name().ok_or_else(|| IoError::InvalidPath {
        path: path.to_path_buf(),
        reason: "it does not end in a file name".into(),
    })?;
    let mut tmp_name = OsString::from(".");
    tmp_name.push(name);
    tmp_name.push(format!(
        ".{}.{}.tmp",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    Ok(path.with_file_name(tmp_name))
}

/// Reads a whole file, naming it in the error.
pub(crate) fn read_file(path: &Path) -> Result<Vec<u8>, IoError> {
    fs::read(path).map_err(|e| IoError::io(path, "read the file", e))
}
