//! `.pvd` collections: the list of a run's frame files with their simulated times, which
//! ParaView opens as one time series.
//!
//! ```text
//! <?xml version="1.0"?>
//! <VTKFile type="Collection" version="0.1" byte_order="LittleEndian">
//!   <Collection>
//!     <DataSet timestep="0.0" group="" part="0" file="frames/frame_00000.vtu"/>
//!     <DataSet timestep="0.03333333333333333" group="" part="0" file="frames/frame_00001.vtu"/>
//!   </Collection>
//! </VTKFile>
//! ```
//!
//! File names are relative to the folder of the `.pvd` file (ParaView resolves them so);
//! times are written with the digits that read back to the same f64.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::IoError;
use crate::fs::write_file_atomic;
use crate::xml::{self, TagKind};

/// One data set of a collection: a frame file and its simulated time.
#[derive(Debug, Clone, PartialEq)]
pub struct PvdEntry {
    /// Simulated time in seconds (`timestep`).
    pub time: f64,
    /// The file, relative to the `.pvd` file's folder, with `/` between folders (`file`).
    pub file: String,
}

/// Keeps the list of a run's frames and rewrites the `.pvd` file, atomically, at every
/// [`PvdWriter::push`], so that the series on disk is always valid and lists every frame
/// written so far, also after a crash. Each rewrite writes the whole list (about 90 bytes a
/// frame).
#[derive(Debug)]
pub struct PvdWriter {
    path: PathBuf,
    entries: Vec<PvdEntry>,
}

impl PvdWriter {
    /// Writes an empty collection to `path` (replacing an existing file) and returns the
    /// writer. The folder must exist.
    ///
    /// # Errors
    ///
    /// [`IoError::Io`] or [`IoError::InvalidPath`] naming `path`.
    pub fn create(path: impl AsRef<Path>) -> Result<Self, IoError> {
        let writer = PvdWriter {
            path: path.as_ref().to_path_buf(),
            entries: Vec::new(),
        };
        write_pvd(&writer.path, &writer.entries)?;
        Ok(writer)
    }

    /// Adds the frame `file` at `time` and rewrites the collection.
    ///
    /// ```
    /// let dir = std::env::temp_dir().join(format!("sph_io_pvd_doc_{}", std::process::id()));
    /// sph_io::ensure_dir(&dir)?;
    /// let mut pvd = sph_io::PvdWriter::create(dir.join("frames.pvd"))?;
    /// pvd.push(0.0, "frames/frame_00000.vtu")?;
    /// pvd.push(0.5, "frames/frame_00001.vtu")?;
    /// let entries = sph_io::read_pvd(dir.join("frames.pvd"))?;
    /// assert_eq!(entries[1].time, 0.5);
    /// assert_eq!(entries[1].file, "frames/frame_00001.vtu");
    /// # std::fs::remove_dir_all(&dir).unwrap();
    /// # Ok::<(), sph_io::IoError>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`IoError::InvalidFrame`] naming the `.pvd` file if `time` is not finite or `file` is
    /// empty, absolute or holds a control character (nothing is added then); [`IoError::Io`]
    /// if the file cannot be written.
    pub fn push(&mut self, time: f64, file: impl Into<String>) -> Result<(), IoError> {
        let entry = PvdEntry {
            time,
            file: file.into(),
        };
        check_entry(&entry).map_err(|reason| IoError::InvalidFrame {
            path: self.path.clone(),
            reason,
        })?;
        self.entries.push(entry);
        let written = write_pvd(&self.path, &self.entries);
        if written.is_err() {
            self.entries.pop();
        }
        written
    }

    /// The entries written so far, in order.
    pub fn entries(&self) -> &[PvdEntry] {
        &self.entries
    }

    /// The `.pvd` file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

fn check_entry(entry: &PvdEntry) -> Result<(), String> {
    if !entry.time.is_finite() {
        return Err(format!(
            "the time {} of {:?} is not a finite number",
            entry.time, entry.file
        ));
    }
    if entry.file.is_empty() {
        return Err("a data set has an empty file name".into());
    }
    if let Some(c) = entry.file.chars().find(|c| c.is_control()) {
        return Err(format!(
            "the file name {:?} contains the control character {c:?}",
            entry.file
        ));
    }
    if entry.file.starts_with('/') || Path::new(&entry.file).is_absolute() {
        return Err(format!(
            "the file name {:?} is absolute; it must be relative to the .pvd file's folder",
            entry.file
        ));
    }
    Ok(())
}

/// Writes the collection `entries` to `path`, atomically.
///
/// # Errors
///
/// [`IoError::InvalidFrame`] naming `path` for an entry [`PvdWriter::push`] would refuse,
/// [`IoError::Io`] if the file cannot be written.
pub fn write_pvd(path: impl AsRef<Path>, entries: &[PvdEntry]) -> Result<(), IoError> {
    let path = path.as_ref();
    let mut text = String::with_capacity(160 + 96 * entries.len());
    text.push_str(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" \
         byte_order=\"LittleEndian\">\n  <Collection>\n",
    );
    for entry in entries {
        check_entry(entry).map_err(|reason| IoError::InvalidFrame {
            path: path.to_path_buf(),
            reason,
        })?;
        let _ = writeln!(
            text,
            "    <DataSet timestep=\"{:?}\" group=\"\" part=\"0\" file=\"{}\"/>",
            entry.time,
            xml::escape_attribute(&entry.file)
        );
    }
    text.push_str("  </Collection>\n</VTKFile>\n");
    write_file_atomic(path, text.as_bytes())
}

/// Reads a `.pvd` collection: its data sets in file order.
///
/// # Errors
///
/// [`IoError::Io`] if the file cannot be read, [`IoError::Vtk`] naming the file and the
/// reason if it is not a collection (not XML of that shape, a data set without `file` or
/// with a `timestep` that is not a number).
pub fn read_pvd(path: impl AsRef<Path>) -> Result<Vec<PvdEntry>, IoError> {
    xml::read_vtk_file(path.as_ref(), parse)
}

fn parse(bytes: &[u8]) -> Result<Vec<PvdEntry>, String> {
    let text = std::str::from_utf8(bytes).map_err(|_| "the file is not valid UTF-8 text")?;
    let tags = xml::tags(text)?;
    xml::vtk_root(&tags, "Collection")?;
    if tags.last().map(|t| (t.name, t.kind)) != Some(("VTKFile", TagKind::Close)) {
        return Err("the file does not end with </VTKFile> (truncated?)".into());
    }
    let mut entries = Vec::new();
    for (k, tag) in tags.iter().filter(|t| t.name == "DataSet").enumerate() {
        let what = |reason: String| format!("DataSet {}: {reason}", k + 1);
        let file = tag.require("file").map_err(what)?.to_string();
        let time = match tag.attribute("timestep") {
            None => 0.0,
            Some(_) => tag.parse::<f64>("timestep").map_err(what)?,
        };
        entries.push(PvdEntry { time, file });
    }
    Ok(entries)
}
