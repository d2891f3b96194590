//! The [`Pipeline`]: an ordered list of stages, addressed by name, whose declared field access
//! is checked at every edit.

use std::fmt;

use sph_solvers::SavedState;

use super::access::{self, Access};
use super::{PressureStart, Stage};
use crate::{PipelineEditError, PipelineError, SimError, StepStats, UnknownStage, World};

/// An ordered list of stages, addressed by name (each built-in stage type has its name as
/// `NAME`: `pipeline.insert_after(NonPressureForces::NAME, stage)`).
///
/// Every edit is checked: one that names a stage the pipeline does not have fails with an error
/// that names it and lists the stages present, and one after which a stage would read a field
/// that no earlier stage writes and that is not an input of the step
/// ([`Field::STEP_INPUTS`](super::Field::STEP_INPUTS)) fails with an
/// [`AccessError`](super::AccessError) naming the stage and the field. A failed edit leaves the
/// pipeline as it was; an insertion or replacement hands the rejected stage back inside the
/// error ([`PipelineError::into_stage`]).
#[derive(Default)]
pub struct Pipeline {
    stages: Vec<Box<dyn Stage>>,
}

impl Pipeline {
    /// An empty pipeline.
    pub fn new() -> Self {
        Self::default()
    }

    /// Appends a stage; fails (handing it back) if it reads a field that no stage before it
    /// writes.
    pub fn push(&mut self, stage: Box<dyn Stage>) -> Result<(), PipelineError> {
        let at = self.stages.len();
        self.insert_checked(at, stage)
    }

    /// Stage names in order.
    pub fn names(&self) -> Vec<&'static str> {
        self.stages.iter().map(|s| s.name()).collect()
    }

    /// The columns of `stats.csv` the stages record ([`Stage::statistics`]), in pipeline order.
    pub fn statistics(&self) -> Vec<String> {
        self.stages.iter().flat_map(|s| s.statistics()).collect()
    }

    /// Every stage's name and declared access, in order (`None`: the stage declares nothing).
    pub fn access(&self) -> Vec<(&'static str, Option<Access>)> {
        self.stages.iter().map(|s| (s.name(), s.access())).collect()
    }

    /// Checks the declared access of the whole pipeline (see [`Pipeline`]).
    pub fn check(&self) -> Result<(), super::AccessError> {
        access::check(&self.access())
    }

    /// Whether the pipeline has a stage called `name`.
    pub fn contains(&self, name: &str) -> bool {
        self.position(name).is_some()
    }

    fn position(&self, name: &str) -> Option<usize> {
        self.stages.iter().position(|s| s.name() == name)
    }

    /// The index of the stage `name`, or the error that hands `stage` back.
    fn position_for(
        &self,
        name: &str,
        stage: Box<dyn Stage>,
    ) -> Result<(usize, Box<dyn Stage>), PipelineError> {
        match self.position(name) {
            Some(i) => Ok((i, stage)),
            None => {
                let unknown = self.unknown(name, Some(stage.name()));
                Err(PipelineError::new(unknown.into(), stage))
            }
        }
    }

    fn unknown(&self, name: &str, rejected: Option<&'static str>) -> UnknownStage {
        UnknownStage {
            missing: name.to_string(),
            present: self.names(),
            rejected,
        }
    }

    /// Inserts `stage` at index `i` if the pipeline passes its check with it.
    fn insert_checked(&mut self, i: usize, stage: Box<dyn Stage>) -> Result<(), PipelineError> {
        self.stages.insert(i, stage);
        self.check().map_err(|e| {
            let stage = self.stages.remove(i);
            PipelineError::new(e.into(), stage)
        })
    }

    /// Inserts `stage` before the stage called `name`.
    pub fn insert_before(
        &mut self,
        name: &str,
        stage: Box<dyn Stage>,
    ) -> Result<(), PipelineError> {
        let (i, stage) = self.position_for(name, stage)?;
        self.insert_checked(i, stage)
    }

    /// Inserts `stage` after the stage called `name`.
    pub fn insert_after(&mut self, name: &str, stage: Box<dyn Stage>) -> Result<(), PipelineError> {
        let (i, stage) = self.position_for(name, stage)?;
        self.insert_checked(i + 1, stage)
    }

    /// Replaces the stage called `name`, returning the old one.
    pub fn replace(
        &mut self,
        name: &str,
        stage: Box<dyn Stage>,
    ) -> Result<Box<dyn Stage>, PipelineError> {
        let (i, stage) = self.position_for(name, stage)?;
        let old = std::mem::replace(&mut self.stages[i], stage);
        match self.check() {
            Ok(()) => Ok(old),
            Err(e) => {
                let stage = std::mem::replace(&mut self.stages[i], old);
                Err(PipelineError::new(e.into(), stage))
            }
        }
    }

    /// Removes the stage called `name`, returning it; fails, keeping it, if a later stage reads
    /// a field that only it wrote.
    pub fn remove(&mut self, name: &str) -> Result<Box<dyn Stage>, PipelineEditError> {
        let i = self
            .position(name)
            .ok_or_else(|| self.unknown(name, None))?;
        let stage = self.stages.remove(i);
        match self.check() {
            Ok(()) => Ok(stage),
            Err(e) => {
                self.stages.insert(i, stage);
                Err(e.into())
            }
        }
    }

    /// Every stage's name and saved state, in order (for a checkpoint).
    pub(crate) fn save_states(&self) -> Vec<(String, SavedState)> {
        self.stages
            .iter()
            .map(|s| (s.name().to_string(), s.save_state()))
            .collect()
    }

    /// Restores the states [`Pipeline::save_states`] returned: the stage names must be this
    /// pipeline's, in order. On error, names the stage and what is wrong.
    pub(crate) fn restore_states(
        &mut self,
        states: Vec<(String, SavedState)>,
    ) -> Result<(), (String, String)> {
        let saved: Vec<&str> = states.iter().map(|(n, _)| current_name(n)).collect();
        if saved != self.names() {
            return Err((
                "pipeline".into(),
                format!(
                    "the checkpoint's stages are {}, this simulation's are {}",
                    saved.join(" > "),
                    self.names().join(" > ")
                ),
            ));
        }
        for (stage, (name, state)) in self.stages.iter_mut().zip(states) {
            stage
                .restore_state(state)
                .map_err(|e| (format!("stage `{name}`"), e.to_string()))?;
        }
        Ok(())
    }

    /// Runs every stage once, timing each. A stage's error leaves with the stage's name, the
    /// step and the time ([`SimError::Stage`]), unless it names the step and time itself
    /// (solver, neighbour search, instability).
    pub(crate) fn run(&mut self, world: &mut World, stats: &mut StepStats) -> Result<(), SimError> {
        stats.stage_seconds.clear();
        for stage in &mut self.stages {
            let start = std::time::Instant::now();
            stage
                .run(world, stats)
                .map_err(|e| at_step(e, stage.name(), world))?;
            // Gradients of velocities that this stage may have changed are not kept; a stage
            // that declares nothing may have changed anything.
            if !world.velocity_gradients.is_empty()
                && stage
                    .access()
                    .is_none_or(|access| access.changes_velocity_gradient())
            {
                world.velocity_gradients.clear();
            }
            stats
                .stage_seconds
                .push((stage.name(), start.elapsed().as_secs_f64()));
        }
        Ok(())
    }
}

/// The error `error` of the stage `name`, with the step and time of `world`.
fn at_step(error: SimError, name: &'static str, world: &World) -> SimError {
    let (step, time) = (world.clock.step, world.clock.time as f64);
    match error {
        SimError::Stage { stage, source, .. } => SimError::Stage {
            stage,
            step,
            time,
            source,
        },
        e @ (SimError::Solver { .. } | SimError::Neighbors { .. } | SimError::Unstable(_)) => e,
        other => SimError::Stage {
            stage: name,
            step,
            time,
            source: Box::new(other),
        },
    }
}

/// The name a stage has now for a name saved in a checkpoint: the pressure solver's first
/// stage was called `equation-of-state` under WCSPH before it took one name for both solvers.
fn current_name(saved: &str) -> &str {
    match saved {
        "equation-of-state" => PressureStart::NAME,
        other => other,
    }
}

impl fmt::Display for Pipeline {
    /// One line per stage: its name and what it reads and writes, or `(undeclared)`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (name, access) in self.access() {
            match access {
                Some(access) => writeln!(f, "{name}: {access}")?,
                None => writeln!(f, "{name}: (undeclared)")?,
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stages::DensitySummation;

    /// Two stages, put in without the access check (only their names matter here).
    fn divergence_after_density() -> Pipeline {
        Pipeline {
            stages: vec![Box::new(DensitySummation), Box::new(PressureStart)],
        }
    }

    #[test]
    fn a_checkpoint_of_the_wcsph_stage_names_restores() {
        let saved = |first: &str| {
            vec![
                (DensitySummation::NAME.to_string(), SavedState::new()),
                (first.to_string(), SavedState::new()),
            ]
        };
        let mut pipeline = divergence_after_density();
        assert_eq!(pipeline.restore_states(saved("equation-of-state")), Ok(()));
        assert_eq!(pipeline.restore_states(saved(PressureStart::NAME)), Ok(()));
        let (what, why) = pipeline
            .restore_states(saved("viscosity"))
            .expect_err("another stage");
        assert_eq!(what, "pipeline");
        assert!(why.contains("density > viscosity"), "{why}");
    }
}
