//! Writing a run to disk: PLY frames, `stats.csv`, the resolved `scene.json` and checkpoints.

use std::path::{Path, PathBuf};

use sph_io::{CsvWriter, Frame};

use crate::{Checkpoint, Observer, SimError, Simulation, StepStats};

/// Writes `OUT/frames/frame_NNNNN.ply` at every frame, one row of `OUT/stats.csv` per step, and
/// `OUT/scene.json` (the fully resolved scene) at creation. Frames are written atomically, so a
/// run that stops leaves every frame written before intact. With
/// [`Recorder::checkpoint_every`] it also writes `OUT/checkpoint.bin` every so many frames.
pub struct Recorder {
    out: PathBuf,
    stats: CsvWriter,
    frames_written: usize,
    write_frames: bool,
    /// Materials with columns in `stats.csv`.
    materials: usize,
    /// Frames between checkpoints (`None`: no checkpoints).
    checkpoint_every: Option<usize>,
}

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
        let stats = stats(out.join("stats.csv"), &StepStats::columns(materials))?;
        Ok(Self {
            out: out.to_path_buf(),
            stats,
            materials: materials.len(),
            frames_written: 0,
            write_frames,
            checkpoint_every: None,
        })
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

    /// Path of frame `k`.
    pub fn frame_path(out: &Path, k: usize) -> PathBuf {
        out.join("frames").join(format!("frame_{k:05}.ply"))
    }
}

/// Writes the current state of `sim` as a PLY frame.
pub fn write_frame(path: &Path, sim: &Simulation) -> Result<(), SimError> {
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
    sph_io::write_ply(path, &frame)?;
    Ok(())
}

impl Observer for Recorder {
    fn on_step(&mut self, _sim: &Simulation, stats: &StepStats) -> Result<(), SimError> {
        self.stats.write_row(&stats.csv_row(self.materials))?;
        Ok(())
    }

    fn on_frame(&mut self, sim: &Simulation, frame: usize) -> Result<(), SimError> {
        if self.write_frames {
            write_frame(&Self::frame_path(&self.out, frame), sim)?;
            self.frames_written += 1;
        }
        if self
            .checkpoint_every
            .is_some_and(|n| frame > 0 && frame.is_multiple_of(n))
        {
            self.write_checkpoint(sim)?;
        }
        Ok(())
    }
}
