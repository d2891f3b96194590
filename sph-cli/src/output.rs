//! The output folder of `sph run`: refused when it is a file or already holds something (unless
//! `--overwrite`), and cleared of the frames of an earlier run before a new one writes there.

use std::path::Path;

use anyhow::{Context, Result, bail};

/// Checks that `out` can take a run: it does not exist, or is an empty folder, or `overwrite`
/// is given. Nothing is removed here (see [`remove_old_frames`]).
pub fn check(out: &Path, overwrite: bool) -> Result<()> {
    let shown = out.display();
    let metadata = match std::fs::metadata(out) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(e).with_context(|| format!("{shown}: cannot read the output folder")),
    };
    if !metadata.is_dir() {
        bail!("{shown}: is a file, not a folder (--out names the folder the run writes to)");
    }
    if overwrite {
        return Ok(());
    }
    let mut names: Vec<String> = std::fs::read_dir(out)
        .with_context(|| format!("{shown}: cannot list the output folder"))?
        .map(|entry| entry.map(|e| e.file_name().to_string_lossy().into_owned()))
        .collect::<std::io::Result<_>>()
        .with_context(|| format!("{shown}: cannot list the output folder"))?;
    if names.is_empty() {
        return Ok(());
    }
    names.sort();
    let more = names.len().saturating_sub(3);
    names.truncate(3);
    let listed = if more > 0 {
        format!("{}, and {more} more", names.join(", "))
    } else {
        names.join(", ")
    };
    bail!(
        "{shown}: the output folder is not empty (it holds {listed}); give --overwrite to \
         replace its frames, stats.csv and scene.json, or choose another folder with --out"
    )
}

/// Removes the `frame_NNNNN.ply` and `.vtu` files numbered `first` or later from
/// `OUT/frames` (files of an earlier run, or of a resumed run after its checkpoint), so that
/// the folder holds the frames of this run only, and for a new run (`first` 0) also its
/// `OUT/frames.pvd`; returns how many frames.
pub fn remove_old_frames(out: &Path, first: usize) -> Result<usize> {
    let series = out.join(sph_sim::recording::PVD_FILE);
    if first == 0 {
        match std::fs::remove_file(&series) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                return Err(e).with_context(|| format!("{}: cannot remove", series.display()));
            }
            _ => {}
        }
    }
    let dir = out.join("frames");
    let entries = match std::fs::read_dir(&dir) {
        Ok(entries) => entries,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(0),
        Err(e) => return Err(e).with_context(|| format!("{}: cannot list", dir.display())),
    };
    let mut removed = 0;
    for entry in entries {
        let entry = entry.with_context(|| format!("{}: cannot list", dir.display()))?;
        let name = entry.file_name();
        let Some(name) = name.to_str() else { continue };
        let number = name
            .strip_prefix("frame_")
            .and_then(|s| s.split('.').next())
            .and_then(|n| n.parse::<usize>().ok());
        if sph_sim::recording::is_frame_file_name(name) && number.is_none_or(|k| k >= first) {
            let path = entry.path();
            std::fs::remove_file(&path).with_context(|| {
                format!(
                    "{}: cannot remove the frame of an earlier run",
                    path.display()
                )
            })?;
            removed += 1;
        }
    }
    Ok(removed)
}
