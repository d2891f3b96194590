//! What a reconstruction needs to know: the particle radius and the kernel's support (from
//! the run's `scene.json`), and the options of the surface itself.

use std::path::Path;

use serde::Deserialize;
use sph_kernels::KernelChoice;

use crate::SurfaceError;

/// Default iso-surface threshold, as a fraction of the rest density (splashsurf's default).
pub const DEFAULT_ISO_THRESHOLD: f64 = 0.6;
/// Default edge of the marching-cubes cells, as a fraction of the particle radius.
pub const DEFAULT_CUBE_SIZE: f64 = 0.5;
/// The smallest cube size accepted (a fraction of the radius): below it the marching-cubes
/// grid grows by the cube of the refinement for no visible gain.
pub const MIN_CUBE_SIZE: f64 = 0.05;
/// The largest cube size accepted (a fraction of the radius): the support radius at the
/// default support is four radii, and cells much wider than a particle lose the surface.
pub const MAX_CUBE_SIZE: f64 = 4.0;
/// The most Laplacian smoothing passes accepted.
pub const MAX_SMOOTHING_ITERATIONS: u32 = 1000;
/// How far each smoothing pass moves a vertex towards the mean of its neighbours.
pub const SMOOTHING_WEIGHT: f64 = 0.5;

/// The settings of one reconstruction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceSettings {
    /// Particle radius `r` (m); particles sit at spacing `2r`.
    pub particle_radius: f64,
    /// The kernel's support radius `h` (m): the scene's `support_ratio * 2r`.
    pub support_radius: f64,
    /// The kernel that interpolates the particles' fields to the vertices (the scene's).
    pub kernel: KernelChoice,
    /// The iso-surface: where the particles' density, summed with splashsurf's kernel, falls
    /// to this fraction of the rest density. In `(0, 1)`.
    pub iso_threshold: f64,
    /// Edge of the marching-cubes cells as a fraction of the particle radius, in
    /// `[MIN_CUBE_SIZE, MAX_CUBE_SIZE]`.
    pub cube_size: f64,
    /// Passes of Laplacian smoothing of the mesh (0: none), each moving every vertex
    /// [`SMOOTHING_WEIGHT`] of the way to the mean of its neighbours. Smoothing shrinks the
    /// surface a little.
    pub smoothing_iterations: u32,
}

/// What the surface needs from a run's `scene.json` (other fields are ignored).
#[derive(Debug, Deserialize)]
struct SceneParticles {
    particle_radius: f64,
    #[serde(default = "default_support_ratio")]
    support_ratio: f64,
    #[serde(default)]
    kernel: KernelChoice,
}

/// The scene format's default `support_ratio`.
fn default_support_ratio() -> f64 {
    2.0
}

impl SurfaceSettings {
    /// Settings for particles of radius `particle_radius` and a kernel of support
    /// `support_radius` (Wendland C2), with the default threshold and cube size and no
    /// smoothing.
    pub fn new(particle_radius: f64, support_radius: f64) -> Self {
        Self {
            particle_radius,
            support_radius,
            kernel: KernelChoice::default(),
            iso_threshold: DEFAULT_ISO_THRESHOLD,
            cube_size: DEFAULT_CUBE_SIZE,
            smoothing_iterations: 0,
        }
    }

    /// The defaults of the run in `out`: radius, support (`support_ratio * 2 r`) and kernel
    /// from `out/scene.json`.
    ///
    /// # Errors
    ///
    /// [`SurfaceError::NoScene`] when `scene.json` is missing, [`SurfaceError::Io`] when it is
    /// not valid JSON or lacks `particle_radius` (file, line, JSON path, reason),
    /// [`SurfaceError::BadSetting`] when its values are out of range.
    pub fn from_run(out: impl AsRef<Path>) -> Result<Self, SurfaceError> {
        let path = out.as_ref().join("scene.json");
        if !path.is_file() {
            return Err(SurfaceError::NoScene {
                reason: if path.exists() {
                    "it is not a file".into()
                } else {
                    "the file does not exist (give the output folder of `sph run`, which \
                     writes it)"
                        .into()
                },
                path,
            });
        }
        let scene: SceneParticles = sph_io::read_json(&path)?;
        let settings = Self {
            kernel: scene.kernel,
            ..Self::new(
                scene.particle_radius,
                scene.support_ratio * 2.0 * scene.particle_radius,
            )
        };
        let origin = path.display().to_string();
        check(
            &origin,
            "particle_radius",
            scene.particle_radius > 0.0,
            || format!("must be positive and finite, got {}", scene.particle_radius),
        )?;
        check(&origin, "support_ratio", scene.support_ratio > 0.0, || {
            format!("must be positive and finite, got {}", scene.support_ratio)
        })?;
        settings.validate(&origin)?;
        Ok(settings)
    }

    /// Checks every setting; `origin` names where they came from in the error.
    ///
    /// # Errors
    ///
    /// [`SurfaceError::BadSetting`] naming the first setting out of range and its range.
    pub fn validate(&self, origin: &str) -> Result<(), SurfaceError> {
        let r = self.particle_radius;
        check(origin, "particle_radius", r > 0.0 && r.is_finite(), || {
            format!("must be positive and finite, got {r}")
        })?;
        let h = self.support_radius;
        check(origin, "support radius", h > r && h.is_finite(), || {
            format!("must be finite and larger than the particle radius {r}, got {h}")
        })?;
        let t = self.iso_threshold;
        check(origin, "iso-threshold", t > 0.0 && t < 1.0, || {
            format!("must lie in (0, 1) (a fraction of the rest density), got {t}")
        })?;
        let c = self.cube_size;
        check(
            origin,
            "cube-size",
            (MIN_CUBE_SIZE..=MAX_CUBE_SIZE).contains(&c),
            || {
                format!(
                    "must lie in [{MIN_CUBE_SIZE}, {MAX_CUBE_SIZE}] (a fraction of the particle \
                     radius), got {c}"
                )
            },
        )?;
        let s = self.smoothing_iterations;
        check(origin, "smoothing", s <= MAX_SMOOTHING_ITERATIONS, || {
            format!("must be at most {MAX_SMOOTHING_ITERATIONS} passes, got {s}")
        })
    }
}

/// `Ok` when `ok`, else the setting's error with the reason `reason()`.
fn check(
    origin: &str,
    setting: &'static str,
    ok: bool,
    reason: impl FnOnce() -> String,
) -> Result<(), SurfaceError> {
    if ok {
        Ok(())
    } else {
        Err(SurfaceError::BadSetting {
            origin: origin.to_string(),
            setting,
            reason: reason(),
        })
    }
}
