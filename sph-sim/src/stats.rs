//! Per-step statistics.

use sph_kernels::math::{Real, Vector};

/// Statistics of one material in one step, recorded by the rheology stage.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct MaterialStats {
    /// Fluid particles of the material.
    pub particles: usize,
    /// Mean kinematic viscosity of its particles (m^2/s); NaN without particles.
    pub mean_viscosity: Real,
    /// Mean shear rate of its particles (1/s); NaN without particles.
    pub mean_shear_rate: Real,
}

/// What one time step did and measured. One row of `stats.csv`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StepStats {
    /// Step number, from 1.
    pub step: u64,
    /// Simulated time at the end of the step (s).
    pub time: Real,
    /// Step size (s).
    pub dt: Real,
    /// Iterations of the constant-density (pressure) solver.
    pub pressure_iterations: usize,
    /// Iterations of the divergence-free solver.
    pub divergence_iterations: usize,
    /// Final average error the density solver reached (fraction of `rho0`).
    pub pressure_solver_error: Real,
    /// Final average error of the divergence solver (fraction of `rho0 / dt`).
    pub divergence_solver_error: Real,
    /// Mean compression `max(rho_i / rho0_i - 1, 0)` of the SPH densities summed at the start of
    /// the step (fraction).
    pub mean_density_error: Real,
    /// Largest compression of the same densities (fraction).
    pub max_density_error: Real,
    /// Largest particle speed after the step (m/s).
    pub max_speed: Real,
    /// Kinetic energy after the step (J).
    pub kinetic_energy: Real,
    /// Fluid particles moved by the boundary position correction.
    pub position_corrections: usize,
    /// Pressure force of the fluid on all boundaries (N).
    pub boundary_force: Vector,
    /// Wall time of the whole step (s).
    pub wall_seconds: f64,
    /// Wall time of each stage, in pipeline order (s).
    pub stage_seconds: Vec<(&'static str, f64)>,
    /// Per material, in the scene's order, for scenes with a shear-dependent viscosity (empty
    /// otherwise).
    pub materials: Vec<MaterialStats>,
    /// Values stages recorded for their own columns ([`crate::Stage::statistics`]), by column
    /// name, in the order they were recorded.
    pub recorded: Vec<(String, f64)>,
}

impl StepStats {
    /// Records `value` in the column `column` of this step's row; the column must be one that
    /// the recording stage names in [`crate::Stage::statistics`] (other names are not
    /// written). A second value for the same column replaces the first.
    pub fn record(&mut self, column: &str, value: f64) {
        match self.recorded.iter_mut().find(|(c, _)| c == column) {
            Some((_, v)) => *v = value,
            None => self.recorded.push((column.to_string(), value)),
        }
    }

    /// The value a stage recorded in `column` this step, if any.
    pub fn recorded(&self, column: &str) -> Option<f64> {
        self.recorded
            .iter()
            .find(|(c, _)| c == column)
            .map(|&(_, v)| v)
    }

    /// Column names of `stats.csv`, in order.
    pub const COLUMNS: [&'static str; 14] = [
        "step",
        "time",
        "dt",
        "pressure_iterations",
        "divergence_iterations",
        "mean_density_error",
        "max_density_error",
        "max_speed",
        "kinetic_energy",
        "position_corrections",
        "wall_seconds",
        "boundary_force_x",
        "boundary_force_y",
        "boundary_force_z",
    ];

    /// Column names of `stats.csv`: [`Self::COLUMNS`], then `mean_viscosity_<name>` and
    /// `mean_shear_rate_<name>` for each material of `per_material`, in order (the scene's
    /// materials when it tracks them, see `Simulation::tracked_materials`), then the stages'
    /// own columns `stage_columns` ([`crate::Pipeline::statistics`]).
    pub fn columns<S: AsRef<str>>(per_material: &[S], stage_columns: &[String]) -> Vec<String> {
        let mut columns: Vec<String> = Self::COLUMNS.iter().map(|c| c.to_string()).collect();
        for name in per_material {
            columns.push(format!("mean_viscosity_{}", name.as_ref()));
            columns.push(format!("mean_shear_rate_{}", name.as_ref()));
        }
        columns.extend(stage_columns.iter().cloned());
        columns
    }

    /// The row of `stats.csv` for the header [`Self::columns`] of `materials` materials and
    /// the stages' columns `stage_columns`: a material or a column the step did not record is
    /// written as NaN.
    pub fn csv_row(&self, materials: usize, stage_columns: &[String]) -> Vec<sph_io::CsvValue> {
        let mut row = self.fixed_row();
        for m in 0..materials {
            let s = self.materials.get(m).copied().unwrap_or(MaterialStats {
                particles: 0,
                mean_viscosity: Real::NAN,
                mean_shear_rate: Real::NAN,
            });
            row.push((s.mean_viscosity as f64).into());
            row.push((s.mean_shear_rate as f64).into());
        }
        for column in stage_columns {
            row.push(self.recorded(column).unwrap_or(f64::NAN).into());
        }
        row
    }

    fn fixed_row(&self) -> Vec<sph_io::CsvValue> {
        vec![
            self.step.into(),
            (self.time as f64).into(),
            (self.dt as f64).into(),
            self.pressure_iterations.into(),
            self.divergence_iterations.into(),
            (self.mean_density_error as f64).into(),
            (self.max_density_error as f64).into(),
            (self.max_speed as f64).into(),
            (self.kinetic_energy as f64).into(),
            self.position_corrections.into(),
            self.wall_seconds.into(),
            (self.boundary_force.x as f64).into(),
            (self.boundary_force.y as f64).into(),
            (self.boundary_force.z as f64).into(),
        ]
    }
}

/// Running totals over a run, for the final summary.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunSummary {
    /// Steps taken.
    pub steps: u64,
    /// Sum of pressure iterations.
    pub pressure_iterations: u64,
    /// Sum of divergence iterations.
    pub divergence_iterations: u64,
    /// Sum of mean density errors (for the mean over steps).
    pub density_error_sum: f64,
    /// Wall time inside steps (s).
    pub step_seconds: f64,
    /// Wall time per stage name (s), in pipeline order.
    pub stage_seconds: Vec<(&'static str, f64)>,
}

impl RunSummary {
    /// Adds one step.
    pub fn add(&mut self, s: &StepStats) {
        self.steps += 1;
        self.pressure_iterations += s.pressure_iterations as u64;
        self.divergence_iterations += s.divergence_iterations as u64;
        self.density_error_sum += s.mean_density_error as f64;
        self.step_seconds += s.wall_seconds;
        for &(name, t) in &s.stage_seconds {
            match self.stage_seconds.iter_mut().find(|(n, _)| *n == name) {
                Some(e) => e.1 += t,
                None => self.stage_seconds.push((name, t)),
            }
        }
    }

    /// Mean pressure iterations per step.
    pub fn mean_pressure_iterations(&self) -> f64 {
        self.pressure_iterations as f64 / self.steps.max(1) as f64
    }

    /// Mean divergence iterations per step.
    pub fn mean_divergence_iterations(&self) -> f64 {
        self.divergence_iterations as f64 / self.steps.max(1) as f64
    }

    /// Mean over steps of the mean density error.
    pub fn mean_density_error(&self) -> f64 {
        self.density_error_sum / self.steps.max(1) as f64
    }
}
