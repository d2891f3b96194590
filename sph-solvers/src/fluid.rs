//! Storage of fluid particles: public structure-of-arrays `Vec`s, declared once in one field
//! list from which the struct, appending, length checks, reordering and the field visitors are
//! generated.

use sph_kernels::math::{Real, Vector};
use sph_neighbors::{apply_permutation, validate_permutation};

use crate::SolverError;
use crate::field::{
    ExtraField, ExtraValue, FieldKey, FieldValue, FieldVisitor, FieldVisitorMut, ScalarField,
    TensorField, VectorField,
};

/// Declares [`FluidParticles`] and [`FluidParticle`] from the list of built-in fields, and the
/// walks over that list. A field added here is appended, checked, reordered and saved in
/// checkpoints with no other edit (and [`FluidParticles::push`] does not compile until it gets a
/// starting value).
macro_rules! fluid_fields {
    ($($(#[$doc:meta])* $field:ident: $ty:ty,)*) => {
        /// Fluid particles, structure of arrays. All `Vec`s have one entry per particle.
        ///
        /// Particle order is not stable (the neighbour search reorders particles along a Morton
        /// curve for memory locality); `id` is: it is assigned once and follows the particle.
        /// Beside the built-in fields, stages add extra fields of scalars, vectors or 3x3
        /// tensors ([`FluidParticles::insert_field`]), which are reordered and saved with them.
        #[derive(Debug, Clone, Default, PartialEq)]
        pub struct FluidParticles {
            $($(#[$doc])* pub $field: Vec<$ty>,)*
            /// Extra scalar fields, created by the stages that need them; written to frames.
            pub scalars: Vec<ScalarField>,
            /// Extra vector fields.
            pub vectors: Vec<VectorField>,
            /// Extra 3x3 tensor fields.
            pub tensors: Vec<TensorField>,
        }

        /// One particle's values of every built-in field, for [`FluidParticles::push_particle`].
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct FluidParticle {
            $($(#[$doc])* pub $field: $ty,)*
        }

        impl FluidParticles {
            /// Names of the built-in fields, in their order.
            pub const BUILT_IN_FIELDS: &'static [&'static str] = &[$(stringify!($field)),*];

            /// Appends one particle; its extra fields start at zero.
            pub fn push_particle(&mut self, particle: FluidParticle) {
                $(self.$field.push(particle.$field);)*
                self.push_extras();
            }

            /// Hands every built-in field, in the order of [`Self::BUILT_IN_FIELDS`], to `visitor`.
            pub fn for_each_built_in<V: FieldVisitor>(&self, visitor: &mut V) -> Result<(), V::Error> {
                $(visitor.visit(stringify!($field), &self.$field)?;)*
                Ok(())
            }

            /// Hands every built-in field, in the order of [`Self::BUILT_IN_FIELDS`], to
            /// `visitor` to change.
            pub fn for_each_built_in_mut<V: FieldVisitorMut>(
                &mut self,
                visitor: &mut V,
            ) -> Result<(), V::Error> {
                $(visitor.visit(stringify!($field), &mut self.$field)?;)*
                Ok(())
            }
        }
    };
}

fluid_fields! {
    /// Stable particle ids.
    id: u32,
    /// Index of the particle's material in the scene's material table.
    material: u16,
    /// Positions (m).
    position: Vector,
    /// Velocities (m/s).
    velocity: Vector,
    /// Non-pressure accelerations of the current step (m/s^2): gravity, viscosity, ...
    acceleration: Vector,
    /// SPH densities (kg/m^3).
    density: Real,
    /// Pressures (Pa): for DFSPH the pressure its density solver applied in the step.
    pressure: Real,
    /// Masses (kg).
    mass: Real,
    /// Rest densities `rho0` (kg/m^3) of the particle's material.
    rest_density: Real,
    /// Kinematic viscosities (m^2/s) used by the viscosity solver in this step.
    viscosity: Real,
}

/// Visits the extra fields of one element type.
fn visit_extras<T: ExtraValue, V: FieldVisitor>(
    fields: &[ExtraField<T>],
    visitor: &mut V,
) -> Result<(), V::Error> {
    fields
        .iter()
        .try_for_each(|f| visitor.visit(&f.name, &f.values))
}

/// Visits the extra fields of one element type, to change.
fn visit_extras_mut<T: ExtraValue, V: FieldVisitorMut>(
    fields: &mut [ExtraField<T>],
    visitor: &mut V,
) -> Result<(), V::Error> {
    fields
        .iter_mut()
        .try_for_each(|f| visitor.visit(&f.name, &mut f.values))
}

/// The first field whose length is not the particle count.
struct CheckLengths(usize);

impl FieldVisitor for CheckLengths {
    type Error = SolverError;
    fn visit<T: FieldValue>(&mut self, name: &str, values: &[T]) -> Result<(), SolverError> {
        if values.len() == self.0 {
            Ok(())
        } else {
            Err(SolverError::FieldLength {
                field: name.to_string(),
                len: values.len(),
                expected: self.0,
            })
        }
    }
}

/// Reorders each field by one permutation, already checked against the particle count.
struct Gather<'a>(&'a [u32]);

impl FieldVisitorMut for Gather<'_> {
    type Error = sph_neighbors::NeighborError;
    fn visit<T: FieldValue>(
        &mut self,
        _name: &str,
        values: &mut Vec<T>,
    ) -> Result<(), Self::Error> {
        apply_permutation(values, self.0, &mut Vec::new())
    }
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

    /// Appends one particle at rest; derived fields start at the rest state (no acceleration,
    /// the rest density, zero pressure) and extra fields at zero.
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
        self.push_particle(FluidParticle {
            id,
            material,
            position,
            velocity,
            acceleration: Vector::ZERO,
            density: rest_density,
            pressure: 0.0,
            mass,
            rest_density,
            viscosity,
        });
    }

    fn push_extras(&mut self) {
        fn zero<T: ExtraValue>(fields: &mut [ExtraField<T>]) {
            fields.iter_mut().for_each(|f| f.values.push(T::ZERO));
        }
        zero(&mut self.scalars);
        zero(&mut self.vectors);
        zero(&mut self.tensors);
    }

    /// Hands every field to `visitor`: the built-in ones in the order of
    /// [`Self::BUILT_IN_FIELDS`], then the extra scalar, vector and tensor fields, each in
    /// their order.
    pub fn for_each_field<V: FieldVisitor>(&self, visitor: &mut V) -> Result<(), V::Error> {
        self.for_each_built_in(visitor)?;
        visit_extras(&self.scalars, visitor)?;
        visit_extras(&self.vectors, visitor)?;
        visit_extras(&self.tensors, visitor)
    }

    /// Hands every field to `visitor` to change, in the order of [`Self::for_each_field`].
    pub fn for_each_field_mut<V: FieldVisitorMut>(
        &mut self,
        visitor: &mut V,
    ) -> Result<(), V::Error> {
        self.for_each_built_in_mut(visitor)?;
        visit_extras_mut(&mut self.scalars, visitor)?;
        visit_extras_mut(&mut self.vectors, visitor)?;
        visit_extras_mut(&mut self.tensors, visitor)
    }

    /// Checks that every field has one entry per particle.
    pub fn check_lengths(&self) -> Result<(), SolverError> {
        self.for_each_field(&mut CheckLengths(self.len()))
    }

    /// Reorders every field: new index `k` takes old particle `perm[k]`. `perm` must be a
    /// permutation of `0..len()` (see `sph_neighbors::morton_permutation`), and every field
    /// must have `len()` entries; otherwise nothing is changed and the error says which.
    pub fn permute(&mut self, perm: &[u32]) -> Result<(), SolverError> {
        self.check_lengths()?;
        if perm.len() != self.len() {
            return Err(SolverError::FieldLength {
                field: "permutation".into(),
                len: perm.len(),
                expected: self.len(),
            });
        }
        validate_permutation(perm)?;
        // Cannot fail now: every length and every entry of `perm` was checked.
        self.for_each_field_mut(&mut Gather(perm))?;
        Ok(())
    }

    /// Adds an extra field named `name`, every particle starting at `initial`, and returns its
    /// key; a field of that name and type that exists already is kept as it is.
    ///
    /// # Errors
    ///
    /// [`SolverError::FieldName`] when a built-in field or an extra field of another type has
    /// the name.
    pub fn insert_field<T: ExtraValue>(
        &mut self,
        name: &'static str,
        initial: T,
    ) -> Result<FieldKey<T>, SolverError> {
        if let Some(key) = self.field_key::<T>(name) {
            return Ok(key);
        }
        if let Some(kind) = self.kind_of(name) {
            return Err(SolverError::FieldName {
                name: name.to_string(),
                kind,
            });
        }
        let n = self.len();
        let fields = T::fields_mut(self);
        fields.push(ExtraField {
            name: name.into(),
            values: vec![initial; n],
        });
        Ok(FieldKey::new(fields.len() - 1))
    }

    /// The key of the extra field `name` of type `T`, if a stage created it (a search by name:
    /// look the key up once, outside loops).
    pub fn field_key<T: ExtraValue>(&self, name: &str) -> Option<FieldKey<T>> {
        T::fields(self)
            .iter()
            .position(|f| f.name == name)
            .map(FieldKey::new)
    }

    /// The values of the extra field of `key`; `None` for a key of another storage.
    pub fn field<T: ExtraValue>(&self, key: FieldKey<T>) -> Option<&[T]> {
        T::fields(self).get(key.slot()).map(|f| f.values.as_slice())
    }

    /// The values of the extra field of `key`, to change; `None` for a key of another storage.
    pub fn field_mut<T: ExtraValue>(&mut self, key: FieldKey<T>) -> Option<&mut [T]> {
        T::fields_mut(self)
            .get_mut(key.slot())
            .map(|f| f.values.as_mut_slice())
    }

    /// What kind of field holds `name`, if any: `"built-in"`, `"scalar"`, `"vector"` or
    /// `"tensor"`.
    fn kind_of(&self, name: &str) -> Option<&'static str> {
        fn has<T>(fields: &[ExtraField<T>], name: &str) -> bool {
            fields.iter().any(|f| f.name == name)
        }
        if Self::BUILT_IN_FIELDS.contains(&name) {
            Some("built-in")
        } else if has(&self.scalars, name) {
            Some("scalar")
        } else if has(&self.vectors, name) {
            Some("vector")
        } else if has(&self.tensors, name) {
            Some("tensor")
        } else {
            None
        }
    }

    /// The named scalar field, if a stage created it.
    pub fn scalar(&self, name: &str) -> Option<&[Real]> {
        self.field(self.field_key::<Real>(name)?)
    }

    /// The named scalar field, created (filled with `initial`) when missing.
    pub fn scalar_mut_or_insert(&mut self, name: &'static str, initial: Real) -> &mut Vec<Real> {
        let n = self.len();
        let index = match self.field_key::<Real>(name) {
            Some(key) => key.slot(),
            None => {
                self.scalars.push(ScalarField {
                    name: name.into(),
                    values: vec![initial; n],
                });
                self.scalars.len() - 1
            }
        };
        &mut self.scalars[index].values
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
