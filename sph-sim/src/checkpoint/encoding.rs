//! The bytes of a checkpoint file: little-endian integers, `Real`s as their little-endian bit
//! patterns (no text round trip), length-prefixed strings and arrays, and an FNV-1a checksum.

use std::convert::Infallible;

use sph_kernels::math::{Matrix, Real, Vector};
use sph_solvers::{Column, ColumnMut, FieldValue, FieldVisitor, FieldVisitorMut};

use super::CheckpointError;

/// Bytes of one `Real` (8 for `f64`, 4 under the `f32` feature).
pub(super) const REAL_BYTES: usize = std::mem::size_of::<Real>();

/// FNV-1a, 64 bits: detects a damaged file (not an attack).
pub(super) fn checksum(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// Appends values to a byte buffer.
#[derive(Default)]
pub(super) struct Encoder {
    pub(super) bytes: Vec<u8>,
}

impl Encoder {
    pub(super) fn u8(&mut self, x: u8) {
        self.bytes.push(x);
    }

    pub(super) fn u32(&mut self, x: u32) {
        self.bytes.extend_from_slice(&x.to_le_bytes());
    }

    pub(super) fn u64(&mut self, x: u64) {
        self.bytes.extend_from_slice(&x.to_le_bytes());
    }

    pub(super) fn len(&mut self, n: usize) {
        self.u64(n as u64);
    }

    pub(super) fn real(&mut self, x: Real) {
        self.bytes.extend_from_slice(&x.to_le_bytes());
    }

    pub(super) fn str(&mut self, s: &str) {
        self.len(s.len());
        self.bytes.extend_from_slice(s.as_bytes());
    }

    /// Values only, no length (the particle count is written once).
    pub(super) fn reals(&mut self, xs: &[Real]) {
        xs.iter().for_each(|&x| self.real(x));
    }

    pub(super) fn vectors(&mut self, xs: &[Vector]) {
        for v in xs {
            self.real(v.x);
            self.real(v.y);
            self.real(v.z);
        }
    }

    /// One particle field's values by their type, no length (the particle count is written
    /// once); tensors column by column.
    pub(super) fn column(&mut self, column: Column<'_>) {
        match column {
            Column::U32(xs) => xs.iter().for_each(|&x| self.u32(x)),
            Column::U16(xs) => xs
                .iter()
                .for_each(|&x| self.bytes.extend_from_slice(&x.to_le_bytes())),
            Column::Real(xs) => self.reals(xs),
            Column::Vector(xs) => self.vectors(xs),
            Column::Matrix(xs) => xs.iter().for_each(|m| self.reals(&m.to_cols_array())),
        }
    }
}

/// Writes every field it visits into the encoder, in visiting order.
pub(super) struct WriteFields<'a>(pub(super) &'a mut Encoder);

impl FieldVisitor for WriteFields<'_> {
    type Error = Infallible;
    fn visit<T: FieldValue>(&mut self, _name: &str, values: &[T]) -> Result<(), Infallible> {
        self.0.column(T::column(values));
        Ok(())
    }
}

/// Reads `n` values of every field it visits from the decoder, in visiting order.
pub(super) struct ReadFields<'a, 'b> {
    pub(super) decoder: &'a mut Decoder<'b>,
    pub(super) n: usize,
}

impl FieldVisitorMut for ReadFields<'_, '_> {
    type Error = CheckpointError;
    fn visit<T: FieldValue>(
        &mut self,
        name: &str,
        values: &mut Vec<T>,
    ) -> Result<(), CheckpointError> {
        let what = format!("the field {name}");
        self.decoder.column(T::column_mut(values), self.n, &what)
    }
}

/// Reads values back, naming the file and what it was reading when the bytes run out.
pub(super) struct Decoder<'a> {
    bytes: &'a [u8],
    origin: &'a str,
}

impl<'a> Decoder<'a> {
    pub(super) fn new(bytes: &'a [u8], origin: &'a str) -> Self {
        Self { bytes, origin }
    }

    pub(super) fn is_empty(&self) -> bool {
        self.bytes.is_empty()
    }

    pub(super) fn remaining(&self) -> usize {
        self.bytes.len()
    }

    /// The next `n` bytes.
    pub(super) fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], CheckpointError> {
        if n > self.bytes.len() {
            return Err(CheckpointError::Truncated {
                origin: self.origin.to_string(),
                what: what.to_string(),
            });
        }
        let (head, rest) = self.bytes.split_at(n);
        self.bytes = rest;
        Ok(head)
    }

    fn array<const N: usize>(&mut self, what: &str) -> Result<[u8; N], CheckpointError> {
        let mut out = [0u8; N];
        out.copy_from_slice(self.take(N, what)?);
        Ok(out)
    }

    pub(super) fn u8(&mut self, what: &str) -> Result<u8, CheckpointError> {
        Ok(self.array::<1>(what)?[0])
    }

    pub(super) fn u32(&mut self, what: &str) -> Result<u32, CheckpointError> {
        Ok(u32::from_le_bytes(self.array(what)?))
    }

    pub(super) fn u64(&mut self, what: &str) -> Result<u64, CheckpointError> {
        Ok(u64::from_le_bytes(self.array(what)?))
    }

    pub(super) fn real(&mut self, what: &str) -> Result<Real, CheckpointError> {
        Ok(Real::from_le_bytes(self.array::<REAL_BYTES>(what)?))
    }

    /// A count of items of `item_bytes` each that must fit in what is left of the file, so
    /// that a damaged count cannot make the reader allocate without bound.
    pub(super) fn len(&mut self, item_bytes: usize, what: &str) -> Result<usize, CheckpointError> {
        let n = self.u64(what)?;
        let fits = usize::try_from(n)
            .ok()
            .filter(|&n| n.saturating_mul(item_bytes.max(1)) <= self.bytes.len());
        fits.ok_or_else(|| CheckpointError::Truncated {
            origin: self.origin.to_string(),
            what: format!("{what} ({n} entries announced)"),
        })
    }

    pub(super) fn string(&mut self, what: &str) -> Result<String, CheckpointError> {
        let n = self.len(1, what)?;
        let bytes = self.take(n, what)?;
        String::from_utf8(bytes.to_vec()).map_err(|_| CheckpointError::Invalid {
            origin: self.origin.to_string(),
            what: what.to_string(),
            reason: "not UTF-8 text".into(),
        })
    }

    pub(super) fn reals(&mut self, n: usize, what: &str) -> Result<Vec<Real>, CheckpointError> {
        let bytes = self.take(n.saturating_mul(REAL_BYTES), what)?;
        Ok(bytes
            .chunks_exact(REAL_BYTES)
            .map(|c| {
                let mut a = [0u8; REAL_BYTES];
                a.copy_from_slice(c);
                Real::from_le_bytes(a)
            })
            .collect())
    }

    pub(super) fn vectors(&mut self, n: usize, what: &str) -> Result<Vec<Vector>, CheckpointError> {
        let xs = self.reals(n.saturating_mul(3), what)?;
        Ok(xs
            .chunks_exact(3)
            .map(|c| Vector::new(c[0], c[1], c[2]))
            .collect())
    }

    /// `n` values of a particle field of the column's type, replacing its contents.
    pub(super) fn column(
        &mut self,
        column: ColumnMut<'_>,
        n: usize,
        what: &str,
    ) -> Result<(), CheckpointError> {
        match column {
            ColumnMut::U32(v) => *v = self.u32s(n, what)?,
            ColumnMut::U16(v) => *v = self.u16s(n, what)?,
            ColumnMut::Real(v) => *v = self.reals(n, what)?,
            ColumnMut::Vector(v) => *v = self.vectors(n, what)?,
            ColumnMut::Matrix(v) => {
                *v = self
                    .reals(n.saturating_mul(9), what)?
                    .chunks_exact(9)
                    .map(Matrix::from_cols_slice)
                    .collect()
            }
        }
        Ok(())
    }

    pub(super) fn u32s(&mut self, n: usize, what: &str) -> Result<Vec<u32>, CheckpointError> {
        let bytes = self.take(n.saturating_mul(4), what)?;
        Ok(bytes
            .chunks_exact(4)
            .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect())
    }

    pub(super) fn u16s(&mut self, n: usize, what: &str) -> Result<Vec<u16>, CheckpointError> {
        let bytes = self.take(n.saturating_mul(2), what)?;
        Ok(bytes
            .chunks_exact(2)
            .map(|c| u16::from_le_bytes([c[0], c[1]]))
            .collect())
    }
}
