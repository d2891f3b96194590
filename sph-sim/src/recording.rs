//! Writing a run to disk: PLY and/or VTU frames (with a `.pvd` series), `stats.csv`, the
//! resolved `scene.json` and checkpoints.
//!
//! Frame `k` is `OUT/frames/frame_<k>.<ext>`, `k` zero-padded to 5 digits (`frame_00000.ply`):
//! a fixed-width number before the extension, the pattern ParaView groups into a sequence and
//! Houdini's `$F5` names. From frame 100000 on the number simply has more digits
//! (`frame_100000.ply`), as `$F5` prints it too; tools that sort names as text would then
//! place it before `frame_10001`, ParaView and Houdini go by the number.

use std::path::{Path, PathBuf};

use sph_io::{CsvWriter, Frame, PvdWriter};

use crate::{Checkpoint, Observer, SimError, Simulation, StepStats};

/// The file format of the frames.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum FrameFormat {
    /// Binary PLY (`frame_NNNNN.ply`), for Houdini, Blender and ParaView.
    #[default]
    Ply,
    /// VTK XML UnstructuredGrid (`frame_NNNNN.vtu`) and the series `OUT/frames.pvd`, for
    /// ParaView.
    Vtk,
    /// Both, side by side.
    Both,
}

impl FrameFormat {
    /// Whether PLY frames are written.
    pub fn ply(self) -> bool {
        matches!(self, FrameFormat::Ply | FrameFormat::Both)
    }

    /// Whether VTU frames and the `.pvd` series are written.
    pub fn vtk(self) -> bool {
        matches!(self, FrameFormat::Vtk | FrameFormat::Both)
    }
}

/// Writes `OUT/frames/frame_NNNNN.ply` (or `.vtu`, see [`FrameFormat`]) at every frame, one row
/// of `OUT/stats.csv` per step, and `OUT/scene.json` (the fully resolved scene) at creation.
/// Frames, the `.pvd` series and `scene.json` are written atomically and `stats.csv` gets
/// whole lines, flushed to disk at every frame, so a run that stops leaves every file valid up
/// to its last frame and step.
/// With [`Recorder::checkpoint_every`] it also writes `OUT/checkpoint.bin` every so many frames.
pub struct Recorder {
    out: PathBuf,
    stats: CsvWriter,
    frames_written: usize,
    write_frames: bool,
    format: FrameFormat,
    /// The series of VTU frames, when they are written.
    pvd: Option<PvdWriter>,
    /// Materials with columns in `stats.csv`.
    materials: usize,
    /// The stages' own columns of `stats.csv` (the pipeline's when the recorder was created).
    stage_columns: Vec<String>,
    /// Frames between checkpoints (`None`: no checkpoints).
    checkpoint_every: Option<usize>,
}

/// The `.pvd` series of the VTU frames, in the output folder (beside `frames/`).
pub const PVD_FILE: &str = "frames.pvd";

impl Recorder {
    /// Creates the output folder and writes `scene.json`.
    pub fn create(out: &Path, sim: &Simulation, write_frames: bool) -> Result<Self, SimError> {
        sph_io::ensure_dir(out)?;
        Self::open(out, sim, write_frames, CsvWriter::create)
    }

    /// Continues the output of a run that `sim` was resumed from (see
    /// [`Simulation::from_checkpoint`]): keeps the rows of `stats.csv` up to the checkpoint's
    /// step and appends after them, rewrites `scene.json` (its end time may have changed);
    /// frames from the checkpoint's next frame on are written over.
    pub fn resume(out: &Path, sim: &Simulation, write_frames: bool) -> Result<Self, SimError> {
        let rows = sim.steps() as usize;
        Self::open(out, sim, write_frames, |path, columns| {
            CsvWriter::resume(path, columns, rows)
        })
    }

    /// Writes `scene.json` and opens `stats.csv` with `stats` (new, or continued).
    fn open(
        out: &Path,
        sim: &Simulation,
        write_frames: bool,
        stats: impl FnOnce(PathBuf, &[String]) -> Result<CsvWriter, sph_io::IoError>,
    ) -> Result<Self, SimError> {
        if write_frames {
            sph_io::ensure_dir(out.join("frames"))?;
        }
        sph_io::write_json_pretty(out.join("scene.json"), sim.scene())?;
        let materials = sim.tracked_materials();
        let stage_columns = sim.pipeline().statistics();
        let stats = stats(
            out.join("stats.csv"),
            &StepStats::columns(materials, &stage_columns),
        )?;
        Ok(Self {
            out: out.to_path_buf(),
            stats,
            materials: materials.len(),
            stage_columns,
            frames_written: 0,
            write_frames,
            format: FrameFormat::Ply,
            pvd: None,
            checkpoint_every: None,
        })
    }

    /// The same recorder writing its frames in `format` (PLY unless changed); for VTK it
    /// writes an empty `OUT/frames.pvd` at once, replacing the series of an earlier run.
    pub fn with_frame_format(mut self, format: FrameFormat) -> Result<Self, SimError> {
        self.format = format;
        self.pvd = if format.vtk() && self.write_frames {
            Some(PvdWriter::create(self.out.join(PVD_FILE))?)
        } else {
            None
        };
        Ok(self)
    }

    /// The format of the frames.
    pub fn frame_format(&self) -> FrameFormat {
        self.format
    }

    /// Writes a checkpoint at every `frames`-th frame (not at frame 0); `None` writes none.
    pub fn checkpoint_every(mut self, frames: Option<usize>) -> Self {
        self.checkpoint_every = frames.filter(|&n| n > 0);
        self
    }

    /// Path of the checkpoint in the output folder `out`.
    pub fn checkpoint_path(out: &Path) -> PathBuf {
        out.join(Checkpoint::FILE_NAME)
    }

    /// Writes the state of `sim` to `OUT/checkpoint.bin` atomically, replacing the previous
    /// checkpoint: the one call for a checkpoint between steps (at a frame, at the end of a
    /// run, on an interrupt). `sph resume OUT` continues from it.
    pub fn write_checkpoint(&self, sim: &Simulation) -> Result<(), SimError> {
        sim.write_checkpoint(&Self::checkpoint_path(&self.out))
    }

    /// Number of frames written.
    pub fn frames_written(&self) -> usize {
        self.frames_written
    }

    /// The output folder.
    pub fn out(&self) -> &Path {
        &self.out
    }

    /// Path of the PLY frame `k`.
    pub fn frame_path(out: &Path, k: usize) -> PathBuf {
        out.join("frames").join(frame_file_name(k, "ply"))
    }

    /// Path of the VTU frame `k`.
    pub fn vtu_frame_path(out: &Path, k: usize) -> PathBuf {
        out.join("frames").join(frame_file_name(k, "vtu"))
    }
}

/// `frame_NNNNN.<extension>`: `k` with at least 5 digits (see the module documentation).
pub fn frame_file_name(k: usize, extension: &str) -> String {
    format!("frame_{k:05}.{extension}")
}

/// Whether `name` is a frame file of a run, `frame_<digits>.ply` or `.vtu`.
pub fn is_frame_file_name(name: &str) -> bool {
    name.strip_prefix("frame_")
        .and_then(|s| s.strip_suffix(".ply").or_else(|| s.strip_suffix(".vtu")))
        .is_some_and(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
}

/// Writes the current state of `sim` as a PLY frame.
pub fn write_frame(path: &Path, sim: &Simulation) -> Result<(), SimError> {
    with_frame(sim, |frame| Ok(sph_io::write_ply(path, frame)?))
}

/// Writes the current state of `sim` as a VTU frame.
pub fn write_vtu_frame(path: &Path, sim: &Simulation) -> Result<(), SimError> {
    with_frame(sim, |frame| Ok(sph_io::write_vtu(path, frame)?))
}

/// Calls `write` with the frame of the current state of `sim`: positions, velocity, density,
/// pressure, ids and, where present, viscosity, the stages' scalar fields and the material.
fn with_frame(
    sim: &Simulation,
    write: impl FnOnce(&Frame<'_>) -> Result<(), SimError>,
) -> Result<(), SimError> {
    let f = sim.fluid();
    // Shear-dependent fluids export the viscosity each particle had in the step; scenes with
    // several materials, or any shear-dependent one, the material index of each particle.
    let tracked = !sim.tracked_materials().is_empty();
    let scalars: Vec<(&str, &[sph_kernels::math::Real])> = tracked
        .then_some(("viscosity", f.viscosity.as_slice()))
        .into_iter()
        .chain(
            f.scalars
                .iter()
                .map(|s| (s.name.as_ref(), s.values.as_slice())),
        )
        .collect();
    let frame = Frame::new(
        sim.time() as f64,
        &f.position,
        &f.velocity,
        &f.density,
        &f.pressure,
        &f.id,
    )
    .with_scalars(&scalars);
    let frame = if tracked || sim.scene().materials.len() > 1 {
        frame.with_material(&f.material)
    } else {
        frame
    };
    write(&frame)
}

impl Observer for Recorder {
    fn on_step(&mut self, _sim: &Simulation, stats: &StepStats) -> Result<(), SimError> {
        self.stats
            .write_row(&stats.csv_row(self.materials, &self.stage_columns))?;
        Ok(())
    }

    fn on_frame(&mut self, sim: &Simulation, frame: usize) -> Result<(), SimError> {
        if self.write_frames {
            if self.format.ply() {
                write_frame(&Self::frame_path(&self.out, frame), sim)?;
            }
            if let Some(pvd) = &mut self.pvd {
                write_vtu_frame(&Self::vtu_frame_path(&self.out, frame), sim)?;
                pvd.push(
                    sim.time() as f64,
                    format!("frames/{}", frame_file_name(frame, "vtu")),
                )?;
            }
            self.frames_written += 1;
        }
        // The rows of the steps up to this frame survive a power cut from here on.
        self.stats.sync()?;
        if self
            .checkpoint_every
            .is_some_and(|n| frame > 0 && frame.is_multiple_of(n))
        {
            self.write_checkpoint(sim)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_numbers_have_five_digits_and_grow_past_99999() {
        assert_eq!(frame_file_name(0, "ply"), "frame_00000.ply");
        assert_eq!(frame_file_name(99_999, "vtu"), "frame_99999.vtu");
        assert_eq!(frame_file_name(100_000, "ply"), "frame_100000.ply");
        assert_eq!(
            Recorder::vtu_frame_path(Path::new("out"), 42),
            Path::new("out/frames/frame_00042.vtu")
        );
    }

    #[test]
    fn frame_files_are_told_from_other_files() {
        for name in ["frame_00000.ply", "frame_123456.vtu"] {
            assert!(is_frame_file_name(name), "{name}");
        }
        for name in [
            "frame_.ply",
            "frame_0001a.ply",
            "frame_00001.obj",
            "frames.pvd",
            "x.ply",
        ] {
            assert!(!is_frame_file_name(name), "{name}");
        }
    }
}
