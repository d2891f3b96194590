//! Time-step selection (MODEL.md section 7).

use sph_kernels::math::Real;

use crate::SolverError;

/// How the step size is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TimeStepping {
    /// The same step every time (benchmarks, convergence studies).
    Fixed {
        /// Step size (s).
        dt: Real,
    },
    /// `dt = min(cfl r / v_max, solver bounds)` clamped to `[min, max]`; falling below `min`
    /// is an error (the simulation is going unstable).
    Adaptive {
        /// CFL factor `c1` of `dt <= c1 r / v_max` (`r` the particle radius).
        cfl: Real,
        /// Lower bound (s).
        min: Real,
        /// Upper bound (s).
        max: Real,
    },
}

impl TimeStepping {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), SolverError> {
        let positive = crate::error::require_positive;
        match *self {
            TimeStepping::Fixed { dt } => positive("dt", dt),
            TimeStepping::Adaptive { cfl, min, max } => {
                positive("cfl", cfl)?;
                positive("min", min)?;
                positive("max", max)?;
                if min > max {
                    return Err(SolverError::InvalidParameter {
                        name: "min",
                        value: min as f64,
                        reason: "must not exceed max",
                    });
                }
                Ok(())
            }
        }
    }

    /// The step size before any velocity is known (the upper bound, or the fixed step).
    pub fn initial(&self) -> Real {
        match *self {
            TimeStepping::Fixed { dt } => dt,
            TimeStepping::Adaptive { max, .. } => max,
        }
    }

    /// Chooses the step from the largest (predicted) speed and the solvers' own bounds.
    pub fn select(
        &self,
        max_speed: Real,
        particle_radius: Real,
        bounds: impl IntoIterator<Item = Option<Real>>,
    ) -> Result<Real, SolverError> {
        match *self {
            TimeStepping::Fixed { dt } => Ok(dt),
            TimeStepping::Adaptive { cfl, min, max } => {
                let mut dt = max;
                if max_speed > 0.0 {
                    dt = dt.min(cfl * particle_radius / max_speed);
                }
                for b in bounds.into_iter().flatten() {
                    dt = dt.min(b);
                }
                if dt < min || dt.is_nan() {
                    return Err(SolverError::TimeStepTooSmall {
                        dt: dt as f64,
                        min: min as f64,
                        max_speed: max_speed as f64,
                    });
                }
                Ok(dt)
            }
        }
    }
}
