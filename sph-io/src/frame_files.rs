//! The numbered frame files of a run: `frame_00000.ply`, `frame_00001.ply`, ... in a folder.

use std::path::{Path, PathBuf};

use crate::IoError;

/// The number of a file named `frame_<digits>.<extension>` (`frame_00012.ply` is 12).
pub fn frame_number(name: &str, extension: &str) -> Option<usize> {
    let digits = name
        .strip_prefix("frame_")?
        .strip_suffix(extension)?
        .strip_suffix('.')?;
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    digits.parse().ok()
}

/// The files `frame_<digits>.<extension>` in `dir` with their numbers, in frame order (other
/// files are ignored); none when `dir` does not exist.
///
/// # Errors
///
/// [`IoError::Io`] naming `dir` when it exists but cannot be listed.
pub fn list_frame_files(
    dir: impl AsRef<Path>,
    extension: &str,
) -> Result<Vec<(usize, PathBuf)>, IoError> {
    let dir = dir.as_ref();
    let list_error = |e| IoError::io(dir, "list the folder", e);
    let mut frames = Vec::new();
    let entries = match std::fs::read_dir(dir) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        entries => entries.map_err(list_error)?,
    };
    for entry in entries {
        let entry = entry.map_err(list_error)?;
        if let Some(k) = entry
            .file_name()
            .to_str()
            .and_then(|name| frame_number(name, extension))
        {
            frames.push((k, entry.path()));
        }
    }
    frames.sort_by_key(|f| f.0);
    Ok(frames)
}

/// The frames `out/frames/frame_<digits>.<extension>` of the run in the output folder `out`,
/// in frame order.
///
/// # Errors
///
/// [`IoError::NoFrames`] naming `out/frames` when `out` is not a folder or there is no such
/// frame; [`IoError::Io`] when the folder cannot be listed.
pub fn run_frames(
    out: impl AsRef<Path>,
    extension: &str,
) -> Result<Vec<(usize, PathBuf)>, IoError> {
    let out = out.as_ref();
    let dir = out.join("frames");
    let no_frames = |reason: String| IoError::NoFrames {
        path: dir.clone(),
        reason,
    };
    if !out.is_dir() {
        return Err(no_frames(format!(
            "{} is not a folder (give the output folder of `sph run`)",
            out.display()
        )));
    }
    if !dir.exists() {
        return Err(no_frames(
            "the folder does not exist (was the run made with --no-frames?)".into(),
        ));
    }
    let frames = list_frame_files(&dir, extension)?;
    if frames.is_empty() {
        return Err(no_frames(format!(
            "the folder holds no frame_NNNNN.{extension} file (was the run made with \
             --no-frames, or without {extension} frames?)"
        )));
    }
    Ok(frames)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_numbers_need_the_prefix_digits_and_extension() {
        assert_eq!(frame_number("frame_00012.ply", "ply"), Some(12));
        assert_eq!(frame_number("frame_100000.obj", "obj"), Some(100_000));
        assert_eq!(frame_number("frame_00012.ply", "obj"), None);
        assert_eq!(frame_number("frame_.ply", "ply"), None);
        assert_eq!(frame_number("frame_1a.ply", "ply"), None);
        assert_eq!(frame_number("frame_1ply", "ply"), None);
        assert_eq!(frame_number("shot_00001.ply", "ply"), None);
        // The temporary files of atomic writes.
        assert_eq!(frame_number("frame_0001.ply.tmp", "ply"), None);
        assert_eq!(frame_number(".frame_00001.ply.5.0.tmp", "ply"), None);
    }

    #[test]
    fn frames_are_listed_in_number_order() {
        let dir = std::env::temp_dir().join(format!("sph_io_frame_files_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for name in [
            "frame_00010.ply",
            "frame_00002.ply",
            "frame_00003.vtu",
            "notes.txt",
        ] {
            std::fs::write(dir.join(name), b"").unwrap();
        }
        let found: Vec<usize> = list_frame_files(&dir, "ply")
            .unwrap()
            .into_iter()
            .map(|f| f.0)
            .collect();
        assert_eq!(found, [2, 10]);
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(list_frame_files(&dir, "ply").unwrap().is_empty());
        let e = run_frames(&dir, "ply").unwrap_err().to_string();
        assert!(e.contains("is not a folder"), "{e}");
    }
}
