//! Writing a run to disk: PLY frames, `stats.csv` and the resolved `scene.json`.

use std::path::{Path, PathBuf};

use sph_io::{CsvWriter, Frame};

use crate::{Observer, SimError, Simulation, StepStats};

/// Writes `OUT/frames/frame_NNNNN.ply` at every frame, one row of `OUT/stats.csv` per step, and
/// `OUT/scene.json` (the fully resolved scene) at creation. Frames are written atomically, so a
/// run that stops leaves every frame written before intact.
pub struct Recorder {
    out: PathBuf,
    stats: CsvWriter,
    frames_written: usize,
    write_frames: bool,
    /// Materials with columns in `stats.csv`.
    materials: usize,
}

impl Recorder {
    /// Creates the output folder and writes `scene.json`.
    pub fn create(out: &Path, sim: &Simulation, write_frames: bool) -> Result<Self, SimError> {
        sph_io::ensure_dir(out)?;
        if write_frames {
            sph_io::ensure_dir(out.join("frames"))?;
        }
        sph_io::write_json_pretty(out.join("scene.json"), sim.scene())?;
        let materials = sim.tracked_materials();
        let stats = CsvWriter::create(out.join("stats.csv"), &StepStats::columns(materials))?;
        Ok(Self {
            out: out.to_path_buf(),
            stats,
            materials: materials.len(),
            frames_written: 0,
            write_frames,
        })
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
        .chain(f.scalars.iter().map(|s| (s.name, s.values.as_slice())))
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
        Ok(())
    }
}
