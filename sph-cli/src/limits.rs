//! The limits a scene must keep before `sph run` or `sph check` builds it: its estimated
//! memory within `--max-memory`, and a frame rate its time steps can follow.

use anyhow::{Result, anyhow};
use sph_sim::{Scene, SceneError, SceneSize, sizing};

use crate::format;

/// Default `--max-memory`, in GiB: 16 GiB leaves a third of a 24 GiB machine to the system and
/// to the growth of the ghost lists as the fluid spreads along the walls. At the default
/// support that is about 10.7 million fluid particles.
pub const DEFAULT_MAX_MEMORY_GIB: f64 = 16.0;

const GIB: f64 = 1024.0 * 1024.0 * 1024.0;

/// The memory limit, shared by `sph run` and `sph check`.
#[derive(Debug, Clone, clap::Args)]
pub struct MemoryLimit {
    /// Refuse scenes estimated to need more memory than this, in GiB (before allocating).
    #[arg(long, value_name = "GIB", default_value_t = DEFAULT_MAX_MEMORY_GIB,
          value_parser = crate::positive, allow_negative_numbers = true)]
    pub max_memory: f64,
}

/// Bytes as GiB, MiB or kiB.
pub fn bytes(n: u64) -> String {
    let x = n as f64;
    if x >= GIB {
        format!("{:.1} GiB", x / GIB)
    } else if x >= 1024.0 * 1024.0 {
        format!("{:.1} MiB", x / (1024.0 * 1024.0))
    } else {
        format!("{:.1} kiB", x / 1024.0)
    }
}

/// Sizes the scene and checks it against the limits. `fps_from_command_line` names `--fps`
/// instead of the scene's `fps` when the frame rate is refused.
pub fn check(
    scene: &Scene,
    origin: &str,
    limit: &MemoryLimit,
    fps_from_command_line: bool,
) -> Result<SceneSize> {
    let size = SceneSize::estimate(scene, origin)?;
    if size.memory_bytes as f64 > limit.max_memory * GIB {
        return Err(anyhow!(SceneError::new(
            origin,
            "particle_radius",
            format!(
                "at r = {} m the scene has {} fluid and {} boundary particles, an estimated {} \
                 of memory, more than the limit of {} GiB (raise it with --max-memory GIB, or \
                 take a larger particle_radius)",
                scene.particle_radius,
                format::count(size.fluid_particles()),
                format::count(size.boundary_particles()),
                bytes(size.memory_bytes),
                limit.max_memory
            ),
        )));
    }
    sizing::check_frame_rate(scene, origin).map_err(|e| {
        if fps_from_command_line {
            anyhow!("--fps: {}", e.reason)
        } else {
            anyhow!(e)
        }
    })?;
    Ok(size)
}
