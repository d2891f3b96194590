//! The output folder of a run as the renderer reads it: the frames, and from `scene.json`
//! the frame rate, the particle radius and the materials.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::RenderError;
use crate::field::{Field, missing};

/// A material as far as pictures need it.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct MaterialInfo {
    /// Name, shown in the colour bar of `--color material`.
    pub name: String,
    /// Rest density (kg/m^3), for the density error.
    pub density: f64,
}

/// What pictures need from a run's `scene.json` (other fields are ignored).
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct SceneInfo {
    /// Particle radius (m), the radius of the discs.
    pub particle_radius: f64,
    /// The materials, in the order of the frames' `material` indices.
    pub materials: Vec<MaterialInfo>,
    /// Frames per simulated second: frame `k` is at `k / fps` when a frame has no time.
    #[serde(default)]
    pub fps: Option<f64>,
}

/// One frame file of a run.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FrameFile {
    /// Its number (`frame_00012.ply` is 12).
    pub index: usize,
    /// Its path.
    pub path: PathBuf,
}

/// A frame read for drawing: positions, the values of one field, and its time.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedFrame {
    /// Its number.
    pub index: usize,
    /// The file it came from.
    pub path: PathBuf,
    /// Simulated time (s): the frame's `comment time`, else `index / fps` of the scene,
    /// else unknown.
    pub time: Option<f64>,
    /// Particle positions (m).
    pub positions: Vec<[f64; 3]>,
    /// The field's value per particle.
    pub values: Vec<f64>,
}

/// The output folder `OUT` of `sph run`: `OUT/frames/frame_NNNNN.ply`, `OUT/scene.json`,
/// `OUT/stats.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutput {
    dir: PathBuf,
    frames: Vec<FrameFile>,
    scene: Option<SceneInfo>,
}

impl RunOutput {
    /// Lists the frames of the run in `dir` (in frame order) and reads its `scene.json`, if
    /// there is one.
    ///
    /// # Errors
    ///
    /// [`RenderError::NoFrames`] when `dir/frames` is missing or holds no frame;
    /// [`RenderError::Io`] when `scene.json` is not valid (file, line, JSON path, reason).
    pub fn open(dir: impl AsRef<Path>) -> Result<Self, RenderError> {
        let dir = dir.as_ref().to_path_buf();
        let frames = sph_io::run_frames(&dir, "ply")
            .map_err(|e| match e {
                sph_io::IoError::NoFrames { path, reason } => {
                    RenderError::NoFrames { path, reason }
                }
                other => RenderError::Io(other),
            })?
            .into_iter()
            .map(|(index, path)| FrameFile { index, path })
            .collect();
        let scene_path = dir.join("scene.json");
        let scene = if scene_path.exists() {
            let scene: SceneInfo = sph_io::read_json(&scene_path)?;
            Some(scene)
        } else {
            None
        };
        Ok(Self { dir, frames, scene })
    }

    /// The run's folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Its frames, in order (never empty).
    pub fn frames(&self) -> &[FrameFile] {
        &self.frames
    }

    /// What `scene.json` says, if the run has one.
    pub fn scene(&self) -> Option<&SceneInfo> {
        self.scene.as_ref()
    }

    /// The path of `scene.json`.
    pub fn scene_path(&self) -> PathBuf {
        self.dir.join("scene.json")
    }

    /// The frame numbered `index`.
    ///
    /// # Errors
    ///
    /// [`RenderError::FrameNotFound`] naming the range of frames there are.
    pub fn frame(&self, index: usize) -> Result<&FrameFile, RenderError> {
        self.frames
            .iter()
            .find(|f| f.index == index)
            .ok_or_else(|| RenderError::FrameNotFound {
                path: self.dir.join("frames"),
                index,
                first: self.frames[0].index,
                last: self.frames[self.frames.len() - 1].index,
            })
    }

    /// Every `every`-th frame, starting with the first.
    pub fn every(&self, every: usize) -> Vec<&FrameFile> {
        self.frames.iter().step_by(every.max(1)).collect()
    }

    /// `count` frames spread evenly from the first to the last (all when there are fewer).
    pub fn spread(&self, count: usize) -> Vec<&FrameFile> {
        let n = self.frames.len();
        if count >= n {
            return self.frames.iter().collect();
        }
        if count <= 1 {
            return vec![&self.frames[0]];
        }
        let mut picked: Vec<usize> = (0..count)
            .map(|k| ((k * (n - 1)) as f64 / (count - 1) as f64).round() as usize)
            .collect();
        picked.dedup();
        picked.into_iter().map(|k| &self.frames[k]).collect()
    }

    /// The radius of the discs: the scene's particle radius, or without `scene.json` half
    /// the mean spacing of `positions` in their bounding box.
    pub fn particle_radius(&self, positions: &[[f64; 3]]) -> f64 {
        if let Some(r) = self
            .scene
            .as_ref()
            .map(|s| s.particle_radius)
            .filter(|r| r.is_finite() && *r > 0.0)
        {
            return r;
        }
        let Some(b) = crate::Bounds::of(positions) else {
            return 1.0;
        };
        let extent: Vec<f64> = (0..3).map(|i| b.max[i] - b.min[i]).collect();
        let largest = extent.iter().copied().fold(0.0, f64::max);
        if largest <= 0.0 {
            return 1.0;
        }
        let volume: f64 = extent.iter().map(|e| e.max(largest * 1e-3)).product();
        0.5 * (volume / positions.len().max(1) as f64).cbrt()
    }

    /// The names for a colour bar of materials (`material 0`, ... without `scene.json`).
    pub fn material_names(&self, count: usize) -> Vec<String> {
        match &self.scene {
            Some(scene) => scene.materials.iter().map(|m| m.name.clone()).collect(),
            None => (0..count).map(|k| format!("material {k}")).collect(),
        }
    }

    /// Reads `frame` with the values of `field`.
    ///
    /// # Errors
    ///
    /// [`RenderError::Io`] for a file that is not a valid PLY frame, and the errors of
    /// [`Field::values`]; all name the frame file.
    pub fn load(&self, frame: &FrameFile, field: &Field) -> Result<LoadedFrame, RenderError> {
        let data = sph_io::read_ply(&frame.path)?;
        let positions = data
            .positions()
            .ok_or_else(|| missing(&data, &frame.path, "x"))?;
        let values = field.values(&data, &frame.path, self.scene(), &self.scene_path())?;
        let time = data.time.or_else(|| {
            self.scene
                .as_ref()
                .and_then(|s| s.fps)
                .filter(|fps| fps.is_finite() && *fps > 0.0)
                .map(|fps| frame.index as f64 / fps)
        });
        Ok(LoadedFrame {
            index: frame.index,
            path: frame.path.clone(),
            time,
            positions,
            values,
        })
    }
}
