//! Morton (z-order) reordering of particles for memory locality.
//!
//! Particles that are close in space should be close in memory: the neighbour loops of every
//! solver then read their neighbours' data from a few cache lines instead of all over the arrays.
//! [`morton_permutation`] orders particles along a z-order curve of their grid cells, and
//! [`apply_permutation`] moves each per-particle array into that order.
//!
//! The z-order key of a particle is the 3D Morton code (21 bits per axis, interleaved x, y, z)
//! of its integer cell coordinates `floor(x / cell_size)` relative to the lowest cell of the set.
//! It is the same key [`crate::CompactHashGrid`] sorts by (on non-periodic axes), so a grid
//! built right after a reordering finds its input already in cell order, which makes its sort
//! nearly free and its neighbour-list assembly sequential.
//!
//! # Convention
//!
//! A permutation `perm` maps *new* indices to *old* ones: after reordering, new index `k` holds
//! old particle `perm[k]` (a gather). [`invert_permutation`] gives the old-to-new map, which is
//! what translates stored old indices (for example a list of tracked particles) to new ones. A
//! simulation keeps a stable-id array and permutes it with the same `perm`, so ids stay with
//! their particles.

use rayon::prelude::*;
use sph_kernels::math::{Real, Vector};

use crate::NeighborError;
use crate::parallel::CHUNK;

/// Bits per axis of a Morton key.
pub(crate) const MORTON_BITS: u32 = 21;
/// Largest per-axis coordinate a Morton key holds.
pub(crate) const MORTON_MAX: u32 = (1 << MORTON_BITS) - 1;

/// Spreads the low 21 bits of `v` so that bit `b` lands at bit `3b`.
#[inline(always)]
fn spread(v: u32) -> u64 {
    let mut x = (v & MORTON_MAX) as u64;
    x = (x | (x << 32)) & 0x001f_0000_0000_ffff;
    x = (x | (x << 16)) & 0x001f_0000_ff00_00ff;
    x = (x | (x << 8)) & 0x100f_00f0_0f00_f00f;
    x = (x | (x << 4)) & 0x10c3_0c30_c30c_30c3;
    x = (x | (x << 2)) & 0x1249_2492_4924_9249;
    x
}

/// Inverse of [`spread`]: gathers every third bit.
#[inline(always)]
fn compact(v: u64) -> u32 {
    let mut x = v & 0x1249_2492_4924_9249;
    x = (x ^ (x >> 2)) & 0x10c3_0c30_c30c_30c3;
    x = (x ^ (x >> 4)) & 0x100f_00f0_0f00_f00f;
    x = (x ^ (x >> 8)) & 0x001f_0000_ff00_00ff;
    x = (x ^ (x >> 16)) & 0x001f_0000_0000_ffff;
    x = (x ^ (x >> 32)) & 0x001f_ffff;
    x as u32
}

/// Morton code of three coordinates below 2^21 (x in the lowest bit).
#[inline(always)]
pub fn morton_encode(x: u32, y: u32, z: u32) -> u64 {
    spread(x) | (spread(y) << 1) | (spread(z) << 2)
}

/// Inverse of [`morton_encode`].
#[inline(always)]
pub fn morton_decode(key: u64) -> [u32; 3] {
    [compact(key), compact(key >> 1), compact(key >> 2)]
}

/// Permutation that orders particles along a z-order curve of their grid cells of size
/// `cell_size`: new index `k` holds old particle `perm[k]`. Particles in the same cell keep their
/// relative order (ties by old index), so the result is deterministic.
///
/// This never fails: it is a pure reordering hint. Cell coordinates are taken relative to the
/// lowest cell of the finite positions and saturate at 2^21 - 1 per axis (sets wider than 2^21
/// cells are then only partly ordered); non-finite positions sort last. A `cell_size` that is not
/// a positive finite number gives the identity permutation.
pub fn morton_permutation(positions: &[Vector], cell_size: Real) -> Vec<u32> {
    let n = positions.len();
    if n == 0 {
        return Vec::new();
    }
    if !(cell_size.is_finite() && cell_size > 0.0) || n > u32::MAX as usize {
        return (0..n as u32).collect();
    }
    let inv = 1.0 / cell_size;
    let lowest = positions
        .par_iter()
        .with_min_len(CHUNK)
        .filter(|p| p.is_finite())
        .map(|p| *p * inv)
        .reduce(|| Vector::splat(Real::INFINITY), |a, b| a.min(b));
    let lowest = lowest.floor();
    let key_of = |p: &Vector| -> u64 {
        if !p.is_finite() {
            return u64::MAX >> 1;
        }
        let rel = (*p * inv).floor() - lowest;
        let c = |v: Real| -> u32 { v.clamp(0.0, MORTON_MAX as Real) as u32 };
        morton_encode(c(rel.x), c(rel.y), c(rel.z))
    };
    let idx_bits = u64::BITS - ((n - 1) as u64).leading_zeros();
    if 3 * MORTON_BITS + idx_bits <= 64 {
        // Key and index packed in one word: sorting the words sorts by key, then by index.
        let mut packed: Vec<u64> = positions
            .par_iter()
            .with_min_len(CHUNK)
            .enumerate()
            .map(|(i, p)| (key_of(p) << idx_bits) | i as u64)
            .collect();
        packed.par_sort_unstable();
        let mask = (1u64 << idx_bits) - 1;
        packed
            .par_iter()
            .with_min_len(CHUNK)
            .map(|&v| (v & mask) as u32)
            .collect()
    } else {
        let mut pairs: Vec<(u64, u32)> = positions
            .par_iter()
            .with_min_len(CHUNK)
            .enumerate()
            .map(|(i, p)| (key_of(p), i as u32))
            .collect();
        pairs.par_sort_unstable();
        pairs
            .par_iter()
            .with_min_len(CHUNK)
            .map(|&(_, i)| i)
            .collect()
    }
}

/// Checks that `perm` is a bijection of `0..perm.len()`.
pub fn validate_permutation(perm: &[u32]) -> Result<(), NeighborError> {
    invert_permutation(perm).map(|_| ())
}

/// The inverse permutation: `inv[perm[k]] = k`, i.e. the new index of each old particle.
/// Fails with [`NeighborError::InvalidPermutation`] if `perm` is not a bijection of
/// `0..perm.len()`.
pub fn invert_permutation(perm: &[u32]) -> Result<Vec<u32>, NeighborError> {
    let len = perm.len();
    if len > u32::MAX as usize {
        return Err(NeighborError::InvalidPermutation {
            len,
            reason: "longer than the 32-bit index limit".into(),
        });
    }
    let mut inv = vec![u32::MAX; len];
    for (k, &p) in perm.iter().enumerate() {
        let Some(slot) = inv.get_mut(p as usize) else {
            return Err(NeighborError::InvalidPermutation {
                len,
                reason: format!("entry {k} is {p}, out of range"),
            });
        };
        if *slot != u32::MAX {
            return Err(NeighborError::InvalidPermutation {
                len,
                reason: format!("value {p} appears at {} and at {k}", *slot),
            });
        }
        *slot = k as u32;
    }
    Ok(inv)
}

/// Reorders `data` by `perm` (new index `k` takes old element `perm[k]`), gathering in parallel
/// into `scratch` and swapping it in, so that repeated calls allocate nothing once `scratch` is
/// large enough. After the call `scratch` holds the old order.
///
/// Checks that the lengths match and that every entry is in range
/// ([`NeighborError::InvalidPermutation`] otherwise) but, to stay cheap when many arrays are
/// permuted with the same `perm`, not that `perm` is a bijection: check that once with
/// [`validate_permutation`].
pub fn apply_permutation<T: Copy + Send + Sync>(
    data: &mut Vec<T>,
    perm: &[u32],
    scratch: &mut Vec<T>,
) -> Result<(), NeighborError> {
    let n = data.len();
    if perm.len() != n {
        return Err(NeighborError::InvalidPermutation {
            len: perm.len(),
            reason: format!("permutation length differs from the data length {n}"),
        });
    }
    if let Some(k) = perm
        .par_iter()
        .with_min_len(CHUNK)
        .position_first(|&p| p as usize >= n)
    {
        return Err(NeighborError::InvalidPermutation {
            len: n,
            reason: format!("entry {k} is {}, out of range", perm[k]),
        });
    }
    scratch.clear();
    let src: &[T] = data;
    scratch.par_extend(
        perm.par_iter()
            .with_min_len(CHUNK)
            .map(|&p| src[p as usize]),
    );
    std::mem::swap(data, scratch);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn morton_roundtrip() {
        for &(x, y, z) in &[
            (0, 0, 0),
            (1, 2, 3),
            (MORTON_MAX, 0, 7),
            (12345, MORTON_MAX, 999_999),
        ] {
            assert_eq!(morton_decode(morton_encode(x, y, z)), [x, y, z]);
        }
        assert_eq!(morton_encode(1, 0, 0), 1);
        assert_eq!(morton_encode(0, 1, 0), 2);
        assert_eq!(morton_encode(0, 0, 1), 4);
        assert_eq!(
            morton_encode(MORTON_MAX, MORTON_MAX, MORTON_MAX),
            (1u64 << 63) - 1
        );
    }

    #[test]
    fn invalid_permutations() {
        assert!(validate_permutation(&[0, 1, 2]).is_ok());
        assert!(validate_permutation(&[]).is_ok());
        assert!(matches!(
            validate_permutation(&[0, 0]),
            Err(NeighborError::InvalidPermutation { .. })
        ));
        assert!(matches!(
            validate_permutation(&[0, 2]),
            Err(NeighborError::InvalidPermutation { .. })
        ));
        let mut d = vec![1.0, 2.0];
        let mut s = Vec::new();
        assert!(apply_permutation(&mut d, &[0], &mut s).is_err());
        assert!(apply_permutation(&mut d, &[0, 5], &mut s).is_err());
        apply_permutation(&mut d, &[1, 0], &mut s).unwrap();
        assert_eq!(d, vec![2.0, 1.0]);
    }
}
