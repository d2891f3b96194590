//! Per-particle fields of [`crate::FluidParticles`]: the element types a field may have, typed
//! views of a field for code that stores or prints it, visitors over every field, and the extra
//! fields that stages add, with typed keys.
//!
//! Every operation that must touch each field (appending a particle, checking lengths,
//! reordering, saving a checkpoint) goes through [`crate::FluidParticles::for_each_field`] or
//! [`crate::FluidParticles::for_each_field_mut`], which walk the one field list, so a field
//! added to that list is reordered, checked and saved without further edits.

use std::borrow::Cow;
use std::fmt::Debug;
use std::marker::PhantomData;

use sph_kernels::math::{Matrix, Real, Vector};

use crate::FluidParticles;

/// A field's values, typed, for code that stores or prints fields (a checkpoint).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Column<'a> {
    /// `u32` values (stable ids).
    U32(&'a [u32]),
    /// `u16` values (material indices).
    U16(&'a [u16]),
    /// Scalars.
    Real(&'a [Real]),
    /// Vectors.
    Vector(&'a [Vector]),
    /// 3x3 tensors.
    Matrix(&'a [Matrix]),
}

/// A field's values, typed and growable, for code that fills fields (reading a checkpoint).
#[derive(Debug)]
pub enum ColumnMut<'a> {
    /// `u32` values (stable ids).
    U32(&'a mut Vec<u32>),
    /// `u16` values (material indices).
    U16(&'a mut Vec<u16>),
    /// Scalars.
    Real(&'a mut Vec<Real>),
    /// Vectors.
    Vector(&'a mut Vec<Vector>),
    /// 3x3 tensors.
    Matrix(&'a mut Vec<Matrix>),
}

/// An element type of a per-particle field.
pub trait FieldValue: Copy + Debug + PartialEq + Send + Sync + 'static {
    /// The typed view of `values`.
    fn column(values: &[Self]) -> Column<'_>;
    /// The typed, growable view of `values`.
    fn column_mut(values: &mut Vec<Self>) -> ColumnMut<'_>;
}

macro_rules! field_value {
    ($($ty:ty => $variant:ident),* $(,)?) => {
        $(impl FieldValue for $ty {
            fn column(values: &[Self]) -> Column<'_> {
                Column::$variant(values)
            }
            fn column_mut(values: &mut Vec<Self>) -> ColumnMut<'_> {
                ColumnMut::$variant(values)
            }
        })*
    };
}

field_value!(u32 => U32, u16 => U16, Real => Real, Vector => Vector, Matrix => Matrix);

/// Reads every field of a [`FluidParticles`] ([`FluidParticles::for_each_field`]).
pub trait FieldVisitor {
    /// Stops the walk when returned.
    type Error;
    /// Called once per field, with its name (a built-in field's name is its Rust name).
    fn visit<T: FieldValue>(&mut self, name: &str, values: &[T]) -> Result<(), Self::Error>;
}

/// Changes every field of a [`FluidParticles`] ([`FluidParticles::for_each_field_mut`]).
pub trait FieldVisitorMut {
    /// Stops the walk when returned.
    type Error;
    /// Called once per field, with its name (a built-in field's name is its Rust name).
    fn visit<T: FieldValue>(&mut self, name: &str, values: &mut Vec<T>) -> Result<(), Self::Error>;
}

/// A named per-particle field that a stage adds (temperature, shear rate, a strain-rate tensor,
/// normals, ...).
///
/// Extra fields travel with the particles when they are reordered and are saved in
/// checkpoints; scalar ones are also written into frames under their name.
#[derive(Debug, Clone, PartialEq)]
pub struct ExtraField<T> {
    /// Name: a stage's constant, or read from a checkpoint. Scalar fields are exported under it.
    pub name: Cow<'static, str>,
    /// One value per particle.
    pub values: Vec<T>,
}

/// An extra scalar field (the name-based access of frames and user stages).
pub type ScalarField = ExtraField<Real>;
/// An extra vector field.
pub type VectorField = ExtraField<Vector>;
/// An extra 3x3 tensor field.
pub type TensorField = ExtraField<Matrix>;

/// An element type that extra fields may have: [`Real`], [`Vector`] and [`Matrix`]. Each has
/// its own list in [`FluidParticles`] (`scalars`, `vectors`, `tensors`).
pub trait ExtraValue: FieldValue {
    /// The value a particle appended by [`FluidParticles::push`] starts with.
    const ZERO: Self;
    /// The list of extra fields of this type.
    fn fields(particles: &FluidParticles) -> &Vec<ExtraField<Self>>;
    /// The list of extra fields of this type, to change.
    fn fields_mut(particles: &mut FluidParticles) -> &mut Vec<ExtraField<Self>>;
}

macro_rules! extra_value {
    ($($ty:ty => $list:ident, $zero:expr);* $(;)?) => {
        $(impl ExtraValue for $ty {
            const ZERO: Self = $zero;
            fn fields(particles: &FluidParticles) -> &Vec<ExtraField<Self>> {
                &particles.$list
            }
            fn fields_mut(particles: &mut FluidParticles) -> &mut Vec<ExtraField<Self>> {
                &mut particles.$list
            }
        })*
    };
}

extra_value!(Real => scalars, 0.0; Vector => vectors, Vector::ZERO; Matrix => tensors, Matrix::ZERO);

/// A typed handle on an extra field, from [`FluidParticles::insert_field`] or
/// [`FluidParticles::field_key`]: the field's position in the list of its type, so that a stage
/// finds its field without comparing names.
///
/// A key stays valid for the storage that gave it, its clones and a storage restored from its
/// checkpoint (extra fields keep their order and are never removed by this crate); code that
/// removes extra fields from the public lists invalidates the keys of the fields after them.
pub struct FieldKey<T> {
    slot: usize,
    marker: PhantomData<fn() -> T>,
}

impl<T> FieldKey<T> {
    pub(crate) fn new(slot: usize) -> Self {
        Self {
            slot,
            marker: PhantomData,
        }
    }

    pub(crate) fn slot(self) -> usize {
        self.slot
    }
}

// Derives would require `T: Clone`, ...; the key holds no `T`.
impl<T> Clone for FieldKey<T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<T> Copy for FieldKey<T> {}
impl<T> PartialEq for FieldKey<T> {
    fn eq(&self, other: &Self) -> bool {
        self.slot == other.slot
    }
}
impl<T> Eq for FieldKey<T> {}
impl<T> Debug for FieldKey<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "FieldKey<{}>({})", std::any::type_name::<T>(), self.slot)
    }
}
