//! State that a solver or a pipeline stage keeps from one step to the next (warm starts, the
//! previous step size), in a form a checkpoint can store bit for bit.
//!
//! A [`SavedState`] is an ordered list of named arrays of [`Real`]s. Per-particle arrays are in
//! the current particle order (the order of `FluidParticles`), so they need no reordering on
//! restore; a single number is an array of one; counts are stored exactly up to `2^24`
//! (`f32`) or `2^53` (`f64`).

use sph_kernels::math::Real;
use thiserror::Error;

/// A saved state that does not fit the solver or stage restoring it.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum StateError {
    /// An entry the restoring side needs is absent.
    #[error("entry `{0}` is missing")]
    Missing(String),
    /// An entry has the wrong number of values.
    #[error("entry `{name}` has {len} values, expected {expected}")]
    Length {
        /// The entry.
        name: String,
        /// Its number of values.
        len: usize,
        /// What the restoring side expects.
        expected: String,
    },
    /// An entry the restoring side does not know (state of another solver or version).
    #[error("entry `{0}` is not part of this state")]
    Unexpected(String),
}

/// Named arrays of numbers: what a solver or stage needs to continue exactly where it stopped.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SavedState {
    entries: Vec<(String, Vec<Real>)>,
}

impl SavedState {
    /// No state.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds the entry `name` (builder style).
    pub fn with(mut self, name: impl Into<String>, values: Vec<Real>) -> Self {
        self.push(name, values);
        self
    }

    /// Adds the entry `name`.
    pub fn push(&mut self, name: impl Into<String>, values: Vec<Real>) {
        self.entries.push((name.into(), values));
    }

    /// The entries in the order they were added.
    pub fn entries(&self) -> &[(String, Vec<Real>)] {
        &self.entries
    }

    /// Whether there is no entry.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Removes and returns the entry `name`.
    ///
    /// # Errors
    ///
    /// [`StateError::Missing`] when there is none.
    pub fn take(&mut self, name: &str) -> Result<Vec<Real>, StateError> {
        let i = self
            .entries
            .iter()
            .position(|(n, _)| n == name)
            .ok_or_else(|| StateError::Missing(name.to_string()))?;
        Ok(self.entries.remove(i).1)
    }

    /// Removes and returns the single number `name`.
    ///
    /// # Errors
    ///
    /// [`StateError::Missing`], or [`StateError::Length`] when it is not exactly one value.
    pub fn take_number(&mut self, name: &str) -> Result<Real, StateError> {
        match self.take(name)?.as_slice() {
            [x] => Ok(*x),
            other => Err(StateError::Length {
                name: name.to_string(),
                len: other.len(),
                expected: "1".into(),
            }),
        }
    }

    /// Removes and returns the per-particle array `name`: `particles` values, or none (a state
    /// saved before the first step).
    ///
    /// # Errors
    ///
    /// [`StateError::Missing`], or [`StateError::Length`] for any other length.
    pub fn take_per_particle(
        &mut self,
        name: &str,
        particles: usize,
    ) -> Result<Vec<Real>, StateError> {
        let values = self.take(name)?;
        if values.is_empty() || values.len() == particles {
            Ok(values)
        } else {
            Err(StateError::Length {
                name: name.to_string(),
                len: values.len(),
                expected: format!("{particles} (one per particle) or 0"),
            })
        }
    }

    /// Checks that every entry was taken.
    ///
    /// # Errors
    ///
    /// [`StateError::Unexpected`] naming the first entry left.
    pub fn finish(self) -> Result<(), StateError> {
        match self.entries.into_iter().next() {
            None => Ok(()),
            Some((name, _)) => Err(StateError::Unexpected(name)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entries_are_taken_by_name_and_checked() {
        let mut state = SavedState::new()
            .with("kappa", vec![1.0, 2.0, 3.0])
            .with("dt", vec![0.5]);
        assert_eq!(state.take_number("dt"), Ok(0.5));
        assert_eq!(
            state.clone().take_per_particle("kappa", 4),
            Err(StateError::Length {
                name: "kappa".into(),
                len: 3,
                expected: "4 (one per particle) or 0".into()
            })
        );
        assert_eq!(state.take_per_particle("kappa", 3), Ok(vec![1.0, 2.0, 3.0]));
        assert_eq!(
            state.take("kappa"),
            Err(StateError::Missing("kappa".into()))
        );
        assert_eq!(state.finish(), Ok(()));
        let left = SavedState::new().with("other", vec![]);
        assert_eq!(left.finish(), Err(StateError::Unexpected("other".into())));
        let two = SavedState::new()
            .with("dt", vec![1.0, 2.0])
            .take_number("dt");
        assert!(matches!(two, Err(StateError::Length { len: 2, .. })));
    }
}
