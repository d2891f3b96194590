//! Building the grid: validation, cell keys, the sort, the cell ranges, the coordinate copy in
//! cell order and the work chunks of the self query (steps 1 to 5 of the [design](super)).

use std::sync::Mutex;

use rayon::prelude::*;
use sph_kernels::math::{Real, Vector};

use super::CompactHashGrid;
use super::cells::{AxisMap, MAX_ABS_CELL, MAX_EXTENT, rel_cell};
use super::queries::Scratch;
use super::table::EMPTY_ENTRY;
use crate::morton::morton_encode;
use crate::parallel::CHUNK;
use crate::{NeighborError, Periodicity, check_finite};

/// Target number of particles per work chunk of the self query.
const SELF_CHUNK: usize = 1024;

/// Validates a radius-like parameter.
pub(super) fn check_positive(what: &'static str, value: Real) -> Result<(), NeighborError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(NeighborError::InvalidRadius {
            what,
            value: value as f64,
        })
    }
}

/// Per-axis minimum and maximum of the cell-unit coordinates on non-periodic axes.
#[derive(Clone, Copy)]
struct Bounds {
    lo: [Real; 3],
    hi: [Real; 3],
    finite: bool,
}

impl Bounds {
    const EMPTY: Self = Self {
        lo: [Real::INFINITY; 3],
        hi: [Real::NEG_INFINITY; 3],
        finite: true,
    };

    fn merge(a: Self, b: Self) -> Self {
        let mut r = a;
        for k in 0..3 {
            r.lo[k] = a.lo[k].min(b.lo[k]);
            r.hi[k] = a.hi[k].max(b.hi[k]);
        }
        r.finite = a.finite && b.finite;
        r
    }
}

impl CompactHashGrid {
    /// Builds the grid of `positions` with cells of edge `cell_size`.
    ///
    /// Errors: [`NeighborError::InvalidRadius`] for a `cell_size` that is not positive and
    /// finite, [`NeighborError::PeriodTooShort`] for a periodic axis shorter than
    /// `2 * cell_size`, [`NeighborError::NonFinitePosition`], [`NeighborError::TooManyParticles`]
    /// beyond `u32::MAX` particles, and [`NeighborError::CoordinateOutOfRange`] for a set wider
    /// than 2^21 cells along an axis (or a coordinate beyond 2^40 cells, 2^23 in single
    /// precision, from the origin). An empty set is valid.
    pub fn build(
        positions: &[Vector],
        cell_size: Real,
        periodicity: &Periodicity,
    ) -> Result<Self, NeighborError> {
        check_positive("cell size", cell_size)?;
        let mut axes = [AxisMap {
            periodic: false,
            origin: 0.0,
            width: cell_size,
            inv_width: 1.0 / cell_size,
            cells: 0,
        }; 3];
        for (a, axis) in axes.iter_mut().enumerate() {
            if !periodicity.is_axis_periodic(a) {
                continue;
            }
            let l = periodicity.length()[a];
            // Periodicity::new guarantees a finite positive length.
            if l < 2.0 * cell_size {
                return Err(NeighborError::PeriodTooShort {
                    axis: a,
                    length: l as f64,
                    radius: cell_size as f64,
                });
            }
            let n = (l / cell_size).floor();
            if n >= MAX_EXTENT as Real {
                return Err(NeighborError::CoordinateOutOfRange {
                    index: 0,
                    coordinate: (periodicity.min()[a] + l) as f64,
                    cell_size: cell_size as f64,
                });
            }
            let n = (n as i64).max(2);
            let width = l / n as Real;
            *axis = AxisMap {
                periodic: true,
                origin: periodicity.min()[a],
                width,
                inv_width: 1.0 / width,
                cells: n,
            };
        }
        let mut grid = Self {
            cell_size,
            periodicity: *periodicity,
            axes,
            min_cell: [0; 3],
            extent: [0; 3],
            len: 0,
            packed: Vec::new(),
            pairs: Vec::new(),
            sorted: Vec::new(),
            spos: [Vec::new(), Vec::new(), Vec::new()],
            wrapped: true,
            cell_start: vec![0],
            cell_key: Vec::new(),
            table: vec![EMPTY_ENTRY; 2],
            table_shift: 63,
            chunks: vec![0],
            scratch: Mutex::new(Scratch::default()),
        };
        grid.rebuild(positions)?;
        Ok(grid)
    }

    /// Rebuilds the grid for new `positions` (any number of them) with the same cell size and
    /// periodicity, reusing the allocations. Errors as for [`build`](Self::build); after an error
    /// the grid is empty.
    pub fn rebuild(&mut self, positions: &[Vector]) -> Result<(), NeighborError> {
        let result = self.rebuild_inner(positions);
        if result.is_err() {
            self.clear();
        }
        result
    }

    fn clear(&mut self) {
        self.len = 0;
        self.wrapped = true;
        self.sorted.clear();
        for c in &mut self.spos {
            c.clear();
        }
        self.cell_start.clear();
        self.cell_start.push(0);
        self.cell_key.clear();
        self.table.clear();
        self.table.resize(2, EMPTY_ENTRY);
        self.table_shift = 63;
        self.chunks.clear();
        self.chunks.push(0);
        self.min_cell = [0; 3];
        self.extent = [0; 3];
    }

    fn rebuild_inner(&mut self, positions: &[Vector]) -> Result<(), NeighborError> {
        let n = positions.len();
        if n > u32::MAX as usize {
            return Err(NeighborError::TooManyParticles { count: n });
        }
        self.clear();
        if n == 0 {
            return Ok(());
        }
        let axes = self.axes;
        let per = self.periodicity;

        // Pass 1: validation and the bounds of the cell coordinates on non-periodic axes.
        let bounds = positions
            .par_iter()
            .with_min_len(CHUNK)
            .fold(
                || Bounds::EMPTY,
                |mut b, p| {
                    if !p.is_finite() {
                        b.finite = false;
                        return b;
                    }
                    for a in 0..3 {
                        if !axes[a].periodic {
                            let t = axes[a].t(p[a]);
                            b.lo[a] = b.lo[a].min(t);
                            b.hi[a] = b.hi[a].max(t);
                        }
                    }
                    b
                },
            )
            .reduce(|| Bounds::EMPTY, Bounds::merge);
        if !bounds.finite {
            check_finite(positions)?;
        }
        for a in 0..3 {
            if axes[a].periodic {
                self.min_cell[a] = 0;
                self.extent[a] = axes[a].cells;
                continue;
            }
            let (lo, hi) = (bounds.lo[a].floor(), bounds.hi[a].floor());
            let too_far = lo < -MAX_ABS_CELL || hi > MAX_ABS_CELL;
            if too_far || hi - lo >= MAX_EXTENT as Real {
                // Name the particle farthest out on the offending side.
                let target = if lo < -MAX_ABS_CELL {
                    bounds.lo[a]
                } else {
                    bounds.hi[a]
                };
                let index = positions
                    .iter()
                    .position(|p| axes[a].t(p[a]) == target)
                    .unwrap_or(0);
                return Err(NeighborError::CoordinateOutOfRange {
                    index,
                    coordinate: positions[index][a] as f64,
                    cell_size: self.cell_size as f64,
                });
            }
            self.min_cell[a] = lo as i64;
            self.extent[a] = hi as i64 - lo as i64 + 1;
        }
        self.len = n;

        // Pass 2: keys, sort.
        let (min_cell, extent) = (self.min_cell, self.extent);
        let max_rel = extent.iter().map(|&e| (e - 1) as u64).max().unwrap_or(0);
        let coord_bits = u64::BITS - max_rel.leading_zeros();
        let idx_bits = u64::BITS - ((n - 1) as u64).leading_zeros();
        let key_of = |p: &Vector| -> u64 {
            let w = if per.is_periodic() { per.wrap(*p) } else { *p };
            let rel = [0, 1, 2]
                .map(|a| rel_cell(&axes[a], min_cell[a], extent[a], axes[a].t(w[a])) as u32);
            morton_encode(rel[0], rel[1], rel[2])
        };
        self.sorted.clear();
        self.cell_start.clear();
        self.cell_key.clear();
        if 3 * coord_bits + idx_bits <= 64 {
            // Key and index packed in one word: sorting the words sorts by key, then by index.
            self.pairs.clear();
            self.packed.clear();
            self.packed.par_extend(
                positions
                    .par_iter()
                    .with_min_len(CHUNK)
                    .enumerate()
                    .map(|(i, p)| (key_of(p) << idx_bits) | i as u64),
            );
            self.packed.par_sort_unstable();
            let packed: &[u64] = &self.packed;
            let mask = if idx_bits == 0 {
                0
            } else {
                u64::MAX >> (64 - idx_bits)
            };
            self.sorted.par_extend(
                packed
                    .par_iter()
                    .with_min_len(CHUNK)
                    .map(|&v| (v & mask) as u32),
            );
            self.cell_start.par_extend(
                packed
                    .par_iter()
                    .with_min_len(CHUNK)
                    .enumerate()
                    .filter(|&(s, &v)| s == 0 || (v >> idx_bits) != (packed[s - 1] >> idx_bits))
                    .map(|(s, _)| s as u32),
            );
            let starts: &[u32] = &self.cell_start;
            self.cell_key.par_extend(
                starts
                    .par_iter()
                    .with_min_len(CHUNK)
                    .map(|&s| packed[s as usize] >> idx_bits),
            );
        } else {
            self.packed.clear();
            self.pairs.clear();
            self.pairs.par_extend(
                positions
                    .par_iter()
                    .with_min_len(CHUNK)
                    .enumerate()
                    .map(|(i, p)| (key_of(p), i as u32)),
            );
            self.pairs.par_sort_unstable();
            let pairs: &[(u64, u32)] = &self.pairs;
            self.sorted
                .par_extend(pairs.par_iter().with_min_len(CHUNK).map(|&(_, i)| i));
            self.cell_start.par_extend(
                pairs
                    .par_iter()
                    .with_min_len(CHUNK)
                    .enumerate()
                    .filter(|&(s, v)| s == 0 || v.0 != pairs[s - 1].0)
                    .map(|(s, _)| s as u32),
            );
            let starts: &[u32] = &self.cell_start;
            self.cell_key.par_extend(
                starts
                    .par_iter()
                    .with_min_len(CHUNK)
                    .map(|&s| pairs[s as usize].0),
            );
        }
        self.cell_start.push(n as u32);

        // Coordinates in cell order.
        {
            let [sx, sy, sz] = &mut self.spos;
            for c in [&mut *sx, &mut *sy, &mut *sz] {
                c.resize(n, 0.0);
            }
            sx.par_iter_mut()
                .zip(sy.par_iter_mut())
                .zip(sz.par_iter_mut())
                .zip(self.sorted.par_iter())
                .with_min_len(CHUNK)
                .for_each(|(((x, y), z), &i)| {
                    let p = positions[i as usize];
                    (*x, *y, *z) = (p.x, p.y, p.z);
                });
        }

        let periodicity = self.periodicity;
        self.wrapped = !periodicity.is_periodic()
            || positions
                .par_iter()
                .with_min_len(CHUNK)
                .all(|&p| periodicity.wrap(p) == p);

        self.fill_table();
        let cells = self.cell_key.len();

        // Work chunks of the self query: runs of whole cells of about SELF_CHUNK particles.
        self.chunks.clear();
        self.chunks.push(0);
        let mut since = 0usize;
        for c in 0..cells {
            since += (self.cell_start[c + 1] - self.cell_start[c]) as usize;
            if since >= SELF_CHUNK {
                self.chunks.push(c as u32 + 1);
                since = 0;
            }
        }
        if *self.chunks.last().unwrap_or(&0) as usize != cells {
            self.chunks.push(cells as u32);
        }
        Ok(())
    }
}
