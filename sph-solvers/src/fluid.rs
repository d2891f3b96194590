//! Storage of fluid particles: public structure-of-arrays `Vec`s.

use std::borrow::Cow;

use rayon::prelude::*;
use sph_kernels::math::{Real, Vector};

use crate::SolverError;

/// A named per-particle scalar field added by an optional stage (temperature, shear rate, ...).
///
/// Fields travel with the particles when they are reordered and are exported into frames under
/// their name.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalarField {
    /// Name, also the PLY property name: a stage's constant, or read from a checkpoint.
    pub name: Cow<'static, str>,
    /// One value per particle.
    pub values: Vec<Real>,
}

/// Fluid particles, structure of arrays. All `Vec`s have one entry per particle.
///
/// Particle order is not stable (the neighbour search reorders particles along a Morton curve
/// for memory locality); `id` is: it is assigned once and follows the particle.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FluidParticles {
    /// Stable particle ids.
    pub id: Vec<u32>,
    /// Index of the particle's material in the scene's material table.
    pub material: Vec<u16>,
    /// Positions (m).
    pub position: Vec<Vector>,
    /// Velocities (m/s).
    pub velocity: Vec<Vector>,
    /// Non-pressure accelerations of the current step (m/s^2): gravity, viscosity, ...
    pub acceleration: Vec<Vector>,
    /// SPH densities (kg/m^3).
    pub density: Vec<Real>,
    /// Pressures (Pa): for DFSPH the pressure its density solver applied in the step.
    pub pressure: Vec<Real>,
    /// Masses (kg).
    pub mass: Vec<Real>,
    /// Rest densities `rho0` (kg/m^3) of the particle's material.
    pub rest_density: Vec<Real>,
    /// Kinematic viscosities (m^2/s) used by the viscosity solver in this step.
    pub viscosity: Vec<Real>,
    /// Optional named fields, created by the stages that need them.
    pub scalars: Vec<ScalarField>,
}

impl FluidParticles {
    /// Number of particles.
    #[inline]
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// Whether there are none.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Appends one particle at rest; derived fields start at the rest state.
    #[allow(clippy::too_many_arguments)]
    pub fn push(
        &mut self,
        id: u32,
        material: u16,
        position: Vector,
        velocity: Vector,
        mass: Real,
        rest_density: Real,
        viscosity: Real,
    ) {
        self.id.push(id);
        self.material.push(material);
        self.position.push(position);
        self.velocity.push(velocity);
        self.acceleration.push(Vector::ZERO);
        self.density.push(rest_density);
        self.pressure.push(0.0);
        self.mass.push(mass);
        self.rest_density.push(rest_density);
        self.viscosity.push(viscosity);
        for f in &mut self.scalars {
            f.values.push(0.0);
        }
    }

    /// Checks that every field has one entry per particle.
    pub fn check_lengths(&self) -> Result<(), SolverError> {
        let n = self.len();
        let fields: [(&str, usize); 9] = [
            ("id", self.id.len()),
            ("material", self.material.len()),
            ("velocity", self.velocity.len()),
            ("acceleration", self.acceleration.len()),
            ("density", self.density.len()),
            ("pressure", self.pressure.len()),
            ("mass", self.mass.len()),
            ("rest_density", self.rest_density.len()),
            ("viscosity", self.viscosity.len()),
        ];
        for (field, len) in fields.into_iter().chain(
            self.scalars
                .iter()
                .map(|f| (f.name.as_ref(), f.values.len())),
        ) {
            if len != n {
                return Err(SolverError::FieldLength {
                    field: field.to_string(),
                    len,
                    expected: n,
                });
            }
        }
        Ok(())
    }

    /// The named scalar field, if a stage created it.
    pub fn scalar(&self, name: &str) -> Option<&[Real]> {
        self.scalars
            .iter()
            .find(|f| f.name == name)
            .map(|f| f.values.as_slice())
    }

    /// The named scalar field, created (filled with `initial`) when missing.
    pub fn scalar_mut_or_insert(&mut self, name: &'static str, initial: Real) -> &mut Vec<Real> {
        let n = self.len();
        let index = match self.scalars.iter().position(|f| f.name == name) {
            Some(i) => i,
            None => {
                self.scalars.push(ScalarField {
                    name: Cow::Borrowed(name),
                    values: vec![initial; n],
                });
                self.scalars.len() - 1
            }
        };
        &mut self.scalars[index].values
    }

    /// Reorders every field: new index `k` takes old particle `perm[k]`. `perm` must be a
    /// permutation of `0..len()` (see `sph_neighbors::morton_permutation`).
    pub fn permute(&mut self, perm: &[u32]) {
        fn gather<T: Copy + Send + Sync>(v: &mut Vec<T>, perm: &[u32]) {
            let out: Vec<T> = perm.par_iter().map(|&p| v[p as usize]).collect();
            *v = out;
        }
        gather(&mut self.id, perm);
        gather(&mut self.material, perm);
        gather(&mut self.position, perm);
        gather(&mut self.velocity, perm);
        gather(&mut self.acceleration, perm);
        gather(&mut self.density, perm);
        gather(&mut self.pressure, perm);
        gather(&mut self.mass, perm);
        gather(&mut self.rest_density, perm);
        gather(&mut self.viscosity, perm);
        for f in &mut self.scalars {
            gather(&mut f.values, perm);
        }
    }

    /// Largest speed (m/s); NaN if any velocity is NaN.
    pub fn max_speed(&self) -> Real {
        crate::parallel::max_of(self.len(), |i| self.velocity[i].length())
    }

    /// Total kinetic energy `sum m v^2 / 2` (J), thread-count independent.
    pub fn kinetic_energy(&self) -> Real {
        crate::parallel::deterministic_sum(self.len(), |i| {
            0.5 * self.mass[i] * self.velocity[i].length_squared()
        })
    }
}
