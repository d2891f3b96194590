//! The queries: [`CompactHashGrid::query_self`] (the grid's own particles, walked cell by cell
//! in parallel chunks) and [`CompactHashGrid::query`] (other points, walked in order), their
//! reusable scratch, and the assembly of the CSR lists from the chunks' buffers.

use rayon::prelude::*;
use sph_kernels::math::{Real, Vector};

use super::CompactHashGrid;
use super::build::check_positive;
use super::scan::{Search, Worker};
use crate::morton::morton_decode;
use crate::parallel::CHUNK;
use crate::{NeighborError, NeighborLists, check_finite};

/// Number of query points per work chunk of the cross query.
const QUERY_CHUNK: usize = 512;

/// Reusable buffers of the queries (behind a mutex because queries take `&self`).
#[derive(Debug, Default)]
pub(super) struct Scratch {
    pub(super) bufs: Vec<Vec<u32>>,
    pub(super) counts: Vec<u32>,
}

impl Scratch {
    pub(super) fn heap_bytes(&self) -> usize {
        self.bufs.capacity() * std::mem::size_of::<Vec<u32>>()
            + self.bufs.iter().map(|b| b.capacity() * 4).sum::<usize>()
            + self.counts.capacity() * 4
    }
}

impl CompactHashGrid {
    /// Validates a query radius against the grid.
    fn check_radius(&self, radius: Real) -> Result<(), NeighborError> {
        check_positive("radius", radius)?;
        if radius > self.cell_size {
            return Err(NeighborError::RadiusExceedsCell {
                radius: radius as f64,
                cell_size: self.cell_size as f64,
            });
        }
        Ok(())
    }

    /// Takes the scratch buffers (or fresh ones while another query holds them).
    fn take_scratch(&self) -> Scratch {
        match self.scratch.try_lock() {
            Ok(mut s) => std::mem::take(&mut *s),
            Err(_) => Scratch::default(),
        }
    }

    fn return_scratch(&self, s: Scratch) {
        if let Ok(mut slot) = self.scratch.try_lock() {
            *slot = s;
        }
    }

    /// Neighbour lists of the grid's own particles: for each particle `i` of the set the grid was
    /// built from, every `j != i` with `|x_i - x_j| < radius` (minimum image on periodic axes), in
    /// the order described in the [module docs](super). `positions` must be the positions the
    /// grid was (re)built from: the scan reads the grid's own cell-ordered copy of them, so only
    /// the length is checked. `out`'s allocations are reused.
    ///
    /// Errors: [`NeighborError::InvalidRadius`], [`NeighborError::RadiusExceedsCell`] for
    /// `radius > cell_size`, [`NeighborError::LengthMismatch`], and
    /// [`NeighborError::TooManyPairs`] beyond `u32::MAX` pairs.
    pub fn query_self(
        &self,
        positions: &[Vector],
        radius: Real,
        out: &mut NeighborLists,
    ) -> Result<(), NeighborError> {
        self.check_radius(radius)?;
        let n = self.len;
        if positions.len() != n {
            return Err(NeighborError::LengthMismatch {
                expected: n,
                got: positions.len(),
            });
        }
        let search = Search {
            radius,
            r2: radius * radius,
        };
        let mut scratch = self.take_scratch();
        let nchunks = self.chunks.len() - 1;
        scratch.bufs.resize_with(nchunks, Vec::new);
        scratch.counts.resize(n, 0);

        // Pass 1: every chunk of cells fills its buffer and its part of the counts (in sorted
        // order).
        {
            let mut count_parts: Vec<&mut [u32]> = Vec::with_capacity(nchunks);
            let mut rest: &mut [u32] = &mut scratch.counts[..n];
            for c in 0..nchunks {
                let len = (self.cell_start[self.chunks[c + 1] as usize]
                    - self.cell_start[self.chunks[c] as usize]) as usize;
                let (head, tail) = rest.split_at_mut(len);
                count_parts.push(head);
                rest = tail;
            }
            scratch
                .bufs
                .par_iter_mut()
                .zip(count_parts.into_par_iter())
                .enumerate()
                .for_each(|(c, (buf, counts))| {
                    self.self_chunk(
                        &search,
                        self.chunks[c] as usize..self.chunks[c + 1] as usize,
                        counts,
                        buf,
                    )
                });
        }
        let total: u64 = scratch.bufs.par_iter().map(|b| b.len() as u64).sum();
        if total > u32::MAX as u64 {
            self.return_scratch(scratch);
            return Err(NeighborError::TooManyPairs { count: total });
        }

        // Pass 2: counts to offsets (scatter by particle index, prefix sum).
        let (offsets, indices) = out.raw_mut();
        offsets.resize(n + 1, 0);
        offsets[0] = 0;
        self.scatter_counts(&scratch.counts, offsets);
        prefix_sum(&mut offsets[1..]);

        // Pass 3: move every list to its place.
        indices.resize(total as usize, 0);
        self.scatter_lists(&scratch.bufs, &scratch.counts, offsets, indices);
        self.return_scratch(scratch);
        Ok(())
    }

    /// Lists of the particles in the cells `cells` (a chunk), in sorted order.
    fn self_chunk(
        &self,
        search: &Search,
        cells: std::ops::Range<usize>,
        counts: &mut [u32],
        buf: &mut Vec<u32>,
    ) {
        buf.clear();
        let mut w = Worker::new();
        let base = self.cell_start[cells.start] as usize;
        for c in cells {
            let rel = morton_decode(self.cell_key[c]);
            let centre = [0, 1, 2].map(|a| rel[a] as i64 + self.min_cell[a]);
            self.recentre(&mut w.cache, centre);
            for s in self.cell_start[c] as usize..self.cell_start[c + 1] as usize {
                let i = self.sorted[s];
                let before = buf.len();
                let x = Vector::new(self.spos[0][s], self.spos[1][s], self.spos[2][s]);
                if let Some((t, home)) = self.home(x) {
                    self.gather(search, x, t, home, i, &mut w, buf);
                }
                counts[s - base] = (buf.len() - before) as u32;
            }
        }
    }

    /// Neighbour lists of arbitrary query points: for each of `query_positions`, every particle
    /// `j` of the grid's set with `|q - x_j| < radius` (minimum image on periodic axes), in the
    /// order described in the [module docs](super). `grid_positions` must be the positions the
    /// grid was (re)built from (only the length is checked, as for
    /// [`query_self`](Self::query_self)). `out`'s allocations are reused.
    ///
    /// Errors: [`NeighborError::InvalidRadius`], [`NeighborError::RadiusExceedsCell`],
    /// [`NeighborError::LengthMismatch`] for `grid_positions`,
    /// [`NeighborError::NonFinitePosition`] for a query point (indexed in `query_positions`),
    /// [`NeighborError::TooManyParticles`] beyond `u32::MAX` query points, and
    /// [`NeighborError::TooManyPairs`].
    pub fn query(
        &self,
        grid_positions: &[Vector],
        query_positions: &[Vector],
        radius: Real,
        out: &mut NeighborLists,
    ) -> Result<(), NeighborError> {
        self.check_radius(radius)?;
        if grid_positions.len() != self.len {
            return Err(NeighborError::LengthMismatch {
                expected: self.len,
                got: grid_positions.len(),
            });
        }
        let m = query_positions.len();
        if m >= u32::MAX as usize {
            return Err(NeighborError::TooManyParticles { count: m });
        }
        if query_positions
            .par_iter()
            .with_min_len(CHUNK)
            .any(|p| !p.is_finite())
        {
            check_finite(query_positions)?;
        }
        let search = Search {
            radius,
            r2: radius * radius,
        };
        let mut scratch = self.take_scratch();
        let nchunks = m.div_ceil(QUERY_CHUNK);
        scratch.bufs.resize_with(nchunks, Vec::new);
        let (offsets, indices) = out.raw_mut();
        offsets.resize(m + 1, 0);
        offsets[0] = 0;
        offsets[1..]
            .par_chunks_mut(QUERY_CHUNK)
            .zip(query_positions.par_chunks(QUERY_CHUNK))
            .zip(scratch.bufs.par_iter_mut())
            .with_min_len(CHUNK / QUERY_CHUNK)
            .for_each(|((counts, queries), buf)| {
                buf.clear();
                let mut w = Worker::new();
                for (count, &q) in counts.iter_mut().zip(queries) {
                    let before = buf.len();
                    let found = if self.is_empty() { None } else { self.home(q) };
                    if let Some((t, home)) = found {
                        self.recentre(&mut w.cache, home);
                        self.gather(&search, q, t, home, u32::MAX, &mut w, buf);
                    }
                    *count = (buf.len() - before) as u32;
                }
            });
        let total: u64 = scratch.bufs.par_iter().map(|b| b.len() as u64).sum();
        if total > u32::MAX as u64 {
            offsets.clear();
            offsets.push(0);
            indices.clear();
            self.return_scratch(scratch);
            return Err(NeighborError::TooManyPairs { count: total });
        }
        prefix_sum(&mut offsets[1..]);
        indices.resize(total as usize, 0);
        let mut parts: Vec<&mut [u32]> = Vec::with_capacity(nchunks);
        let mut rest: &mut [u32] = indices;
        for b in &scratch.bufs {
            let (head, tail) = rest.split_at_mut(b.len());
            parts.push(head);
            rest = tail;
        }
        parts
            .into_par_iter()
            .zip(scratch.bufs.par_iter())
            .for_each(|(dst, src)| dst.copy_from_slice(src));
        self.return_scratch(scratch);
        Ok(())
    }
}

/// In-place inclusive prefix sum (the caller guarantees the total fits `u32`), in parallel
/// blocks for long arrays.
fn prefix_sum(v: &mut [u32]) {
    const BLOCK: usize = 1 << 16;
    if v.len() <= 2 * BLOCK {
        let mut acc = 0u32;
        for x in v {
            acc += *x;
            *x = acc;
        }
        return;
    }
    let sums: Vec<u32> = v
        .par_chunks_mut(BLOCK)
        .map(|b| {
            let mut acc = 0u32;
            for x in b.iter_mut() {
                acc += *x;
                *x = acc;
            }
            acc
        })
        .collect();
    let mut carry = Vec::with_capacity(sums.len());
    let mut acc = 0u32;
    for s in sums {
        carry.push(acc);
        acc += s;
    }
    v.par_chunks_mut(BLOCK)
        .zip(carry.into_par_iter())
        .for_each(|(b, c)| {
            if c != 0 {
                for x in b {
                    *x += c;
                }
            }
        });
}
