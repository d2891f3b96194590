//! `sph run --preview`: OUT/preview.png, redrawn at every frame from the particles in
//! memory with the renderer of `sph render` (coloured by speed, looking down z).

use std::path::{Path, PathBuf};

use sph_render::{Axis, Bounds, ColorScale, Particles, Projection, Style, render_frame};
use sph_sim::{SimError, Simulation};

/// Size of the preview picture.
const SIZE: (u32, u32) = (800, 600);

/// The live preview of a run.
pub struct Preview {
    path: PathBuf,
    /// The region seen so far: it only grows, so the view does not jump between frames.
    bounds: Option<Bounds>,
}

impl Preview {
    /// A preview written to `out/preview.png`.
    pub fn new(out: &Path) -> Self {
        Self {
            path: out.join("preview.png"),
            bounds: None,
        }
    }

    /// Draws the current particles and replaces the picture atomically.
    pub fn update(&mut self, sim: &Simulation) -> Result<(), SimError> {
        let fluid = sim.fluid();
        let positions: Vec<[f64; 3]> = fluid
            .position
            .iter()
            .map(|p| [crate::real(p.x), crate::real(p.y), crate::real(p.z)])
            .collect();
        let speeds: Vec<f64> = fluid
            .velocity
            .iter()
            .map(|v| crate::real(v.length()))
            .collect();
        let radius = crate::real(sim.scene().particle_radius);
        if let Some(b) = Bounds::of(&positions) {
            let b = b.grown(radius);
            self.bounds = Some(self.bounds.map_or(b, |old| old.union(&b)));
        }
        let Some(bounds) = self.bounds else {
            return Ok(());
        };
        let style = Style {
            projection: Projection::Orthographic(Axis::Z),
            bounds,
            scale: ColorScale::spanning(&speeds),
            label: "speed (m/s)".into(),
            width: SIZE.0,
            height: SIZE.1,
        };
        let particles = Particles {
            positions: &positions,
            values: &speeds,
            radius,
        };
        let caption = format!("t = {:.3} s", crate::real(sim.time()));
        render_frame(&particles, &style, &caption)
            .save_png(&self.path)
            .map_err(|e| SimError::Other(format!("cannot write the preview: {e}")))
    }
}
