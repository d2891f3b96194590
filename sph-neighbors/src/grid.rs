//! Uniform grid with compact hashing: the production neighbour search.
//!
//! # Design
//!
//! Space is cut into cubic cells of edge `cell_size` (normally the kernel support radius `h`),
//! so that all neighbours of a particle within `radius <= cell_size` lie in the 3 x 3 x 3 block
//! of cells around its own cell. Only occupied cells are stored ("compact hashing"):
//!
//! 1. Every particle gets integer cell coordinates `floor(x / cell_size)`, taken relative to the
//!    lowest occupied cell, and from them a 63-bit Morton (z-order) key ([`crate::morton`]).
//! 2. The (key, particle index) pairs are sorted in parallel, ties broken by index, so the order
//!    is deterministic. When the key and the index fit one 64-bit word together (sets narrower
//!    than 2^14 cells per axis at a million particles) they are packed into it, which halves the
//!    sort's memory traffic. After a Morton reordering of the particles
//!    ([`crate::morton_permutation`] uses the same key) the input is already sorted and the sort
//!    costs little.
//! 3. Runs of equal keys become the occupied cells: `cell_start[c]..cell_start[c + 1]` is the
//!    range of cell `c` in the array of sorted particle indices.
//! 4. An open-addressing hash table (linear probing, load factor at most 1/2, Fibonacci hashing
//!    of the Morton key, 16-byte entries) maps a cell's key to its slot `c`.
//! 5. The coordinates are copied into cell order as three arrays (x, y, z), so the candidate
//!    scan of a cell reads contiguous memory, needs no index indirection and vectorises.
//!
//! All steps but the hash-table fill (a few nanoseconds per *cell*) run in parallel with rayon.
//! [`CompactHashGrid::rebuild`] repeats them in the grid's existing allocations. Memory: about
//! 40 bytes per particle for the grid proper (index, coordinate copy, sort buffer, cells, table)
//! plus the queries' reusable scratch, which holds a copy of the last lists
//! ([`CompactHashGrid::heap_bytes`] counts everything).
//!
//! # Queries
//!
//! [`CompactHashGrid::query_self`] walks the occupied cells in parallel, in chunks of about
//! a thousand particles. The particle ranges of a cell's 27 stencil cells are looked up once per
//! cell (a step of one cell along +x keeps 18 of them and looks up only the 9 new ones) and
//! shared by all its particles, whose candidates are therefore read from a few kilobytes that
//! stay in cache whatever the particles' order in memory. Per particle, stencil cells whose box
//! lies farther than `radius` from the particle are skipped (about a quarter of the 27 for
//! `radius = cell_size`). The candidates of a cell are scanned in blocks: squared distances in
//! a vectorised loop, then the hits taken from a bit mask. Each chunk writes its lists to its
//! own reusable buffer; a parallel pass then moves them to their place in the CSR arrays, whose
//! offsets come from a prefix sum of the counts. Every candidate is tested exactly once (a
//! two-pass count-then-fill would test it twice: the distance pass is over 90% of the query
//! time, the move under 10%), and `out`'s allocations are reused.
//!
//! [`CompactHashGrid::query`] (query points that are not the grid's particles, e.g. fluid
//! particles against a static boundary grid) walks the query points in order, in chunks, and
//! reuses the stencil of the previous point while consecutive points share a cell, which after a
//! Morton reordering of the query set is most of the time; a stencil with no occupied cell (a
//! fluid particle far from the walls) ends the point's search at once.
//!
//! # Order of each list
//!
//! The neighbours of a particle are grouped by cell; cells are visited by increasing z offset,
//! then y, then x, from the particle's own cell (on a periodic axis whose whole period the
//! search reaches, by increasing cell index instead), and within a cell by increasing particle
//! index. The order depends only on the positions, never on the number of threads or on
//! chunking.
//!
//! # Exactness
//!
//! The result equals the brute-force definition `|x_i - x_j| < radius` evaluated with the same
//! floating-point expression as [`crate::oracle`]. Rounding in the cell coordinates is covered by
//! widening the per-axis cell range and the cell-skipping test by a few ulps of the coordinate,
//! so particles exactly on cell faces, edges and corners are never missed; cells two away are
//! then visited only in the rare cases where rounding could put a neighbour there.
//!
//! # Periodic axes
//!
//! On a periodic axis of length `L` the grid has `n = floor(L / cell_size)` cells of width
//! `L / n >= cell_size`, positions are wrapped into the box before their cell is computed, and
//! cell indices wrap around, so the cells at both ends are neighbours. A stencil that would visit
//! the same wrapped cell twice (fewer than three cells along the axis) visits it once.
//! Separations use the minimum image ([`Periodicity::separation`]).

use std::sync::Mutex;

use rayon::prelude::*;
use sph_kernels::math::{Real, Vector};

use crate::morton::{MORTON_BITS, morton_decode, morton_encode};
use crate::{NeighborError, NeighborLists, Periodicity, check_finite};

/// Key of an empty hash-table entry (Morton keys use 63 bits at most).
const EMPTY_KEY: u64 = u64::MAX;
/// Slot value for "no such cell".
const NO_SLOT: u32 = u32::MAX;
/// Most cells per axis (the Morton key holds 21 bits per axis).
const MAX_EXTENT: i64 = 1 << MORTON_BITS;
/// Largest absolute cell coordinate: keeps `floor(x / cell_size)` far from the limits of `i64`
/// and, in single precision, coarser than a cell by at most a few ulps.
const MAX_ABS_CELL: Real = if Real::MANTISSA_DIGITS > 30 {
    (1u64 << 40) as Real
} else {
    (1u64 << 23) as Real
};
/// Most cells visited along one axis (the range covers `radius` plus rounding padding, which is
/// capped so the range never exceeds this).
const AXIS_CAP: usize = if Real::MANTISSA_DIGITS > 30 { 6 } else { 16 };
/// Largest offset from the stencil centre along one axis.
const MAX_OFFSET: i64 = (AXIS_CAP as i64 - 1) / 2;
/// Cap on the rounding padding, in cells (reached only far from the origin in single precision).
const MAX_PAD_CELLS: Real = if Real::MANTISSA_DIGITS > 30 { 1.0 } else { 4.0 };
/// Target number of particles per work chunk of the self query.
const SELF_CHUNK: usize = 1024;
/// Number of query points per work chunk of the cross query.
const QUERY_CHUNK: usize = 512;

/// One hash-table entry: a cell's Morton key and its slot in the cell arrays.
#[derive(Debug, Clone, Copy)]
struct Entry {
    key: u64,
    slot: u32,
}

const EMPTY_ENTRY: Entry = Entry {
    key: EMPTY_KEY,
    slot: NO_SLOT,
};

/// How one axis maps coordinates to cells.
#[derive(Debug, Clone, Copy)]
struct AxisMap {
    periodic: bool,
    /// Lower bound of the periodic box (0 on non-periodic axes).
    origin: Real,
    /// Cell width: `cell_size`, or `L / n` on a periodic axis.
    width: Real,
    inv_width: Real,
    /// Number of cells on a periodic axis (0 otherwise).
    cells: i64,
}

impl AxisMap {
    /// Cell-unit coordinate of a (wrapped, on periodic axes) coordinate.
    #[inline(always)]
    fn t(&self, wrapped: Real) -> Real {
        (wrapped - self.origin) * self.inv_width
    }
}

/// Reusable buffers of the queries (behind a mutex because queries take `&self`).
#[derive(Debug, Default)]
struct Scratch {
    bufs: Vec<Vec<u32>>,
    counts: Vec<u32>,
}

impl Scratch {
    fn heap_bytes(&self) -> usize {
        self.bufs.capacity() * std::mem::size_of::<Vec<u32>>()
            + self.bufs.iter().map(|b| b.capacity() * 4).sum::<usize>()
            + self.counts.capacity() * 4
    }
}

/// Raw pointer to a slice that parallel workers write at provably disjoint positions.
#[derive(Clone, Copy)]
struct SharedMut<T> {
    ptr: *mut T,
    len: usize,
}

// SAFETY: the pointer is only written through `write`/`copy_from`, whose callers guarantee that
// no two threads touch the same element and that the slice outlives the parallel section.
unsafe impl<T: Send> Send for SharedMut<T> {}
unsafe impl<T: Send> Sync for SharedMut<T> {}

impl<T: Copy> SharedMut<T> {
    fn new(s: &mut [T]) -> Self {
        Self {
            ptr: s.as_mut_ptr(),
            len: s.len(),
        }
    }

    /// # Safety
    /// `i < len`, and no other thread accesses element `i` concurrently.
    #[inline(always)]
    unsafe fn write(&self, i: usize, v: T) {
        debug_assert!(i < self.len);
        // SAFETY: guaranteed by the caller.
        unsafe { self.ptr.add(i).write(v) }
    }

    /// # Safety
    /// `at + src.len() <= len`, and no other thread accesses that range concurrently.
    #[inline(always)]
    unsafe fn copy_from(&self, at: usize, src: &[T]) {
        debug_assert!(at + src.len() <= self.len);
        // SAFETY: guaranteed by the caller; `src` cannot overlap the destination, which is
        // exclusively borrowed by the caller of `new`.
        unsafe { std::ptr::copy_nonoverlapping(src.as_ptr(), self.ptr.add(at), src.len()) }
    }
}

/// Cells visited along one axis for one particle.
struct AxisList {
    len: usize,
    /// Key coordinate of the cell (relative to the lowest cell, wrapped on periodic axes).
    rel: [u32; AXIS_CAP],
    /// Squared distance from the particle to the cell's slab along this axis.
    gap2: [Real; AXIS_CAP],
    /// Position of the cell in the 3 x 3 x 3 stencil around the stencil centre (0, 1, 2), or 3.
    digit: [u8; AXIS_CAP],
}

impl AxisList {
    #[inline(always)]
    fn new() -> Self {
        Self {
            len: 0,
            rel: [0; AXIS_CAP],
            gap2: [0.0; AXIS_CAP],
            digit: [3; AXIS_CAP],
        }
    }

    #[inline(always)]
    fn push(&mut self, rel: u32, gap2: Real, digit: u8) {
        if self.len < AXIS_CAP {
            self.rel[self.len] = rel;
            self.gap2[self.len] = gap2;
            self.digit[self.len] = digit;
            self.len += 1;
        }
    }
}

/// The particle ranges (in cell order) of the 27 cells around a stencil centre, filled when the
/// centre changes and shared by all query points in the centre's cell.
struct StencilCache {
    centre: [i64; 3],
    /// `(start, end)` of each cell, `dz * 9 + dy * 3 + dx` with offsets `d - 1`; empty for
    /// absent cells.
    ranges: [(u32, u32); 27],
    /// Whether any of the 27 cells is occupied.
    any: bool,
}

impl StencilCache {
    fn new() -> Self {
        Self {
            centre: [i64::MIN; 3],
            ranges: [(0, 0); 27],
            any: false,
        }
    }
}

/// Search parameters shared by the per-particle gathers of one query.
struct Search {
    radius: Real,
    r2: Real,
}

/// Candidates per block of the distance scan.
const SCAN_BLOCK: usize = 64;

/// Per-worker state of a query: the stencil cache and the distance block (kept out of the
/// per-cell scan so that it is not re-initialised for every cell).
struct Worker {
    cache: StencilCache,
    d2: [Real; SCAN_BLOCK],
}

impl Worker {
    fn new() -> Self {
        Self {
            cache: StencilCache::new(),
            d2: [0.0; SCAN_BLOCK],
        }
    }
}

/// Uniform grid with compact hashing over one particle set; see the [module docs](self) for the
/// design, the order of the neighbour lists and the handling of periodic axes.
///
/// Build it once for a static set (boundary particles) or [`rebuild`](Self::rebuild) it every
/// time step for a moving one (the fluid); both reuse the grid's allocations.
pub struct CompactHashGrid {
    cell_size: Real,
    periodicity: Periodicity,
    axes: [AxisMap; 3],
    /// Lowest cell coordinate per axis (0 on periodic axes).
    min_cell: [i64; 3],
    /// Number of cells per axis between the lowest and highest occupied ones (the period's cell
    /// count on periodic axes).
    extent: [i64; 3],
    len: usize,
    packed: Vec<u64>,
    pairs: Vec<(u64, u32)>,
    /// Particle indices sorted by cell.
    sorted: Vec<u32>,
    /// The particles' coordinates in cell order (structure of arrays), so that the candidate scan
    /// reads contiguous memory and vectorises.
    spos: [Vec<Real>; 3],
    /// `cell_start[c]..cell_start[c + 1]` is cell `c`'s range in `sorted` (`cells + 1` entries).
    cell_start: Vec<u32>,
    /// Morton key of each occupied cell, ascending.
    cell_key: Vec<u64>,
    table: Vec<Entry>,
    table_shift: u32,
    /// Cell index boundaries of the self-query work chunks.
    chunks: Vec<u32>,
    scratch: Mutex<Scratch>,
}

impl std::fmt::Debug for CompactHashGrid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CompactHashGrid")
            .field("cell_size", &self.cell_size)
            .field("periodicity", &self.periodicity)
            .field("len", &self.len)
            .field("occupied_cells", &self.occupied_cells())
            .field("extent", &self.extent)
            .finish_non_exhaustive()
    }
}

impl Clone for CompactHashGrid {
    fn clone(&self) -> Self {
        Self {
            cell_size: self.cell_size,
            periodicity: self.periodicity,
            axes: self.axes,
            min_cell: self.min_cell,
            extent: self.extent,
            len: self.len,
            packed: Vec::new(),
            pairs: Vec::new(),
            sorted: self.sorted.clone(),
            spos: self.spos.clone(),
            cell_start: self.cell_start.clone(),
            cell_key: self.cell_key.clone(),
            table: self.table.clone(),
            table_shift: self.table_shift,
            chunks: self.chunks.clone(),
            scratch: Mutex::new(Scratch::default()),
        }
    }
}

/// `floor(x)` as an integer, without the libm call that `Real::floor` costs on baseline x86-64
/// (no SSE4.1); exact wherever the result fits `i64`, saturating beyond, 0 for NaN.
#[inline(always)]
fn floor_i64(x: Real) -> i64 {
    let i = x as i64;
    i.saturating_sub(((i as Real) > x) as i64)
}

/// Key coordinate (relative to the lowest cell, in `0..extent`) of a cell-unit coordinate `t`
/// of one of the grid's own particles along an axis.
#[inline(always)]
fn rel_cell(ax: &AxisMap, min_cell: i64, extent: i64, t: Real) -> i64 {
    let c = floor_i64(t);
    if ax.periodic {
        c.clamp(0, ax.cells - 1)
    } else {
        (c - min_cell).clamp(0, extent - 1)
    }
}

/// Validates a radius-like parameter.
fn check_positive(what: &'static str, value: Real) -> Result<(), NeighborError> {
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
            self.sorted
                .par_extend(packed.par_iter().map(|&v| (v & mask) as u32));
            self.cell_start.par_extend(
                packed
                    .par_iter()
                    .enumerate()
                    .filter(|&(s, &v)| s == 0 || (v >> idx_bits) != (packed[s - 1] >> idx_bits))
                    .map(|(s, _)| s as u32),
            );
            let starts: &[u32] = &self.cell_start;
            self.cell_key
                .par_extend(starts.par_iter().map(|&s| packed[s as usize] >> idx_bits));
        } else {
            self.packed.clear();
            self.pairs.clear();
            self.pairs.par_extend(
                positions
                    .par_iter()
                    .enumerate()
                    .map(|(i, p)| (key_of(p), i as u32)),
            );
            self.pairs.par_sort_unstable();
            let pairs: &[(u64, u32)] = &self.pairs;
            self.sorted.par_extend(pairs.par_iter().map(|&(_, i)| i));
            self.cell_start.par_extend(
                pairs
                    .par_iter()
                    .enumerate()
                    .filter(|&(s, v)| s == 0 || v.0 != pairs[s - 1].0)
                    .map(|(s, _)| s as u32),
            );
            let starts: &[u32] = &self.cell_start;
            self.cell_key
                .par_extend(starts.par_iter().map(|&s| pairs[s as usize].0));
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
                .for_each(|(((x, y), z), &i)| {
                    let p = positions[i as usize];
                    (*x, *y, *z) = (p.x, p.y, p.z);
                });
        }

        // Hash table: power-of-two size, load factor at most 1/2.
        let cells = self.cell_key.len();
        let size = (2 * cells).next_power_of_two().max(2);
        self.table.clear();
        self.table.resize(size, EMPTY_ENTRY);
        self.table_shift = 64 - size.trailing_zeros();
        let mask = size - 1;
        for (slot, &key) in self.cell_key.iter().enumerate() {
            let mut h = self.hash(key);
            while self.table[h].key != EMPTY_KEY {
                h = (h + 1) & mask;
            }
            self.table[h] = Entry {
                key,
                slot: slot as u32,
            };
        }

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

    #[inline(always)]
    fn hash(&self, key: u64) -> usize {
        (key.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> self.table_shift) as usize
    }

    /// Slot of the cell with Morton key `key`, or [`NO_SLOT`].
    #[inline(always)]
    fn lookup(&self, key: u64) -> u32 {
        let mask = self.table.len() - 1;
        let mut h = self.hash(key);
        loop {
            let e = self.table[h];
            if e.key == key {
                return e.slot;
            }
            if e.key == EMPTY_KEY {
                return NO_SLOT;
            }
            h = (h + 1) & mask;
        }
    }

    /// Cell edge length given at construction.
    pub fn cell_size(&self) -> Real {
        self.cell_size
    }

    /// The periodicity the grid was built with.
    pub fn periodicity(&self) -> &Periodicity {
        &self.periodicity
    }

    /// Number of occupied cells.
    pub fn occupied_cells(&self) -> usize {
        self.cell_key.len()
    }

    /// Number of particles in the grid.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the grid holds no particle.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Particle indices in cell order (cells by Morton key, then particles by index).
    pub fn sorted_indices(&self) -> &[u32] {
        &self.sorted
    }

    /// Heap bytes held by the grid, including the sort buffers and the queries' reusable scratch.
    pub fn heap_bytes(&self) -> usize {
        let scratch = self.scratch.lock().map(|s| s.heap_bytes()).unwrap_or(0);
        self.packed.capacity() * 8
            + self.pairs.capacity() * std::mem::size_of::<(u64, u32)>()
            + self.sorted.capacity() * 4
            + self
                .spos
                .iter()
                .map(|c| c.capacity() * std::mem::size_of::<Real>())
                .sum::<usize>()
            + self.cell_start.capacity() * 4
            + self.cell_key.capacity() * 8
            + self.table.capacity() * std::mem::size_of::<Entry>()
            + self.chunks.capacity() * 4
            + scratch
    }

    /// Frees the queries' reusable scratch buffers (they hold about as much as the last lists);
    /// the next query allocates them again.
    pub fn release_scratch(&mut self) {
        if let Ok(s) = self.scratch.get_mut() {
            *s = Scratch::default();
        }
    }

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
    /// the order described in the [module docs](self). `positions` must be the positions the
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
        {
            let off = SharedMut::new(offsets);
            let counts = &scratch.counts;
            (0..nchunks).into_par_iter().for_each(|c| {
                let range = self.cell_start[self.chunks[c] as usize] as usize
                    ..self.cell_start[self.chunks[c + 1] as usize] as usize;
                for s in range {
                    // SAFETY: `sorted` is a permutation of 0..n, so every index i + 1 in 1..=n is
                    // written by exactly one slot s, and `offsets` has n + 1 elements.
                    unsafe { off.write(self.sorted[s] as usize + 1, counts[s]) };
                }
            });
        }
        prefix_sum(&mut offsets[1..]);

        // Pass 3: move every list to its place.
        indices.resize(total as usize, 0);
        {
            let dst = SharedMut::new(indices);
            let offsets: &[u32] = offsets;
            let counts = &scratch.counts;
            scratch.bufs.par_iter().enumerate().for_each(|(c, buf)| {
                let range = self.cell_start[self.chunks[c] as usize] as usize
                    ..self.cell_start[self.chunks[c + 1] as usize] as usize;
                let mut at = 0usize;
                for s in range {
                    let len = counts[s] as usize;
                    let i = self.sorted[s] as usize;
                    // SAFETY: the ranges offsets[i]..offsets[i] + counts(i) are disjoint for
                    // distinct i (prefix sum of the counts) and lie within `indices`, whose
                    // length is the total count; each i is handled by exactly one slot s.
                    unsafe { dst.copy_from(offsets[i] as usize, &buf[at..at + len]) };
                    at += len;
                }
            });
        }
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

    /// Cell-unit coordinates and home cell (absolute, wrapped on periodic axes) of a point, or
    /// `None` if the point is too far from the grid to have neighbours in it.
    #[inline(always)]
    fn home(&self, x: Vector) -> Option<([Real; 3], [i64; 3])> {
        let w = if self.periodicity.is_periodic() {
            self.periodicity.wrap(x)
        } else {
            x
        };
        let mut t = [0.0; 3];
        let mut c = [0i64; 3];
        for a in 0..3 {
            let ax = &self.axes[a];
            t[a] = ax.t(w[a]);
            if ax.periodic {
                c[a] = floor_i64(t[a]).clamp(0, ax.cells - 1);
            } else {
                let margin = (MAX_OFFSET + 1) as Real;
                let lo = self.min_cell[a] as Real - margin;
                let hi = (self.min_cell[a] + self.extent[a]) as Real + margin;
                if !(t[a] >= lo && t[a] <= hi) {
                    return None;
                }
                c[a] = floor_i64(t[a]);
            }
        }
        Some((t, c))
    }

    /// Cells to visit along axis `a` for a point at cell-unit coordinate `t` in cell `c`, with
    /// stencil digits relative to `centre`; returns the padded search radius in cells.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn axis_list(
        &self,
        a: usize,
        x: Real,
        t: Real,
        c: i64,
        centre: i64,
        radius: Real,
        list: &mut AxisList,
    ) -> Real {
        let ax = &self.axes[a];
        let (r_cells, lo, hi) = self.axis_range(a, x, t, c, radius);
        let gap2 = |d: i64| -> Real {
            let g = if d < 0 {
                t - (c + d + 1) as Real
            } else if d > 0 {
                (c + d) as Real - t
            } else {
                0.0
            };
            let g = g.max(0.0) * ax.width;
            g * g
        };
        if ax.periodic {
            let n = ax.cells;
            if hi - lo + 1 >= n {
                for j in 0..n {
                    let diff = (j - centre).rem_euclid(n);
                    let digit = if diff == 0 {
                        1
                    } else if diff == 1 {
                        2
                    } else if diff == n - 1 {
                        0
                    } else {
                        3
                    };
                    list.push(j as u32, 0.0, digit);
                }
            } else {
                for d in lo..=hi {
                    let j = (c + d).rem_euclid(n);
                    let diff = (j - centre).rem_euclid(n);
                    let digit = if diff == 0 {
                        1
                    } else if diff == 1 {
                        2
                    } else if diff == n - 1 {
                        0
                    } else {
                        3
                    };
                    list.push(j as u32, gap2(d), digit);
                }
            }
        } else {
            for d in lo..=hi {
                let rel = c + d - self.min_cell[a];
                if rel < 0 || rel >= self.extent[a] {
                    continue;
                }
                let dd = c + d - centre;
                let digit = if (-1..=1).contains(&dd) {
                    (dd + 1) as u8
                } else {
                    3
                };
                list.push(rel as u32, gap2(d), digit);
            }
        }
        r_cells * ax.width
    }

    /// Points the cache at the cells around `centre` (absolute cell coordinates, wrapped on
    /// periodic axes), looking the 27 cells up if the centre changed.
    #[allow(clippy::needless_range_loop)]
    #[inline]
    fn recentre(&self, cache: &mut StencilCache, centre: [i64; 3]) {
        if cache.centre == centre {
            return;
        }
        // A step of one cell along +x (consecutive cells of a scan-ordered or Morton-ordered
        // set) keeps two thirds of the stencil: shift it and look up only the new column.
        let step_x = cache.centre[0].checked_add(1) == Some(centre[0])
            && cache.centre[1] == centre[1]
            && cache.centre[2] == centre[2]
            && !(self.axes[0].periodic && self.axes[0].cells < 3);
        cache.centre = centre;
        let mut rel = [[None::<u32>; 3]; 3];
        for a in 0..3 {
            let ax = &self.axes[a];
            for d in 0..3 {
                let c = centre[a] + d as i64 - 1;
                let r = if ax.periodic {
                    c.rem_euclid(ax.cells)
                } else {
                    c - self.min_cell[a]
                };
                if (0..self.extent[a]).contains(&r) {
                    rel[a][d] = Some(r as u32);
                }
            }
        }
        cache.any = false;
        let first_dx = if step_x { 2 } else { 0 };
        for dz in 0..3 {
            for dy in 0..3 {
                if step_x {
                    let row = dz * 9 + dy * 3;
                    cache.ranges[row] = cache.ranges[row + 1];
                    cache.ranges[row + 1] = cache.ranges[row + 2];
                    cache.any |= cache.ranges[row].0 != cache.ranges[row].1;
                    cache.any |= cache.ranges[row + 1].0 != cache.ranges[row + 1].1;
                }
                for dx in first_dx..3 {
                    let range = match (rel[0][dx], rel[1][dy], rel[2][dz]) {
                        (Some(x), Some(y), Some(z)) => self.cell_range(morton_encode(x, y, z)),
                        _ => (0, 0),
                    };
                    cache.any |= range.0 != range.1;
                    cache.ranges[dz * 9 + dy * 3 + dx] = range;
                }
            }
        }
    }

    /// `(start, end)` of the cell with Morton key `key` in cell order (empty if absent).
    #[inline(always)]
    fn cell_range(&self, key: u64) -> (u32, u32) {
        let slot = self.lookup(key);
        if slot == NO_SLOT {
            (0, 0)
        } else {
            (
                self.cell_start[slot as usize],
                self.cell_start[slot as usize + 1],
            )
        }
    }

    /// Appends to `out` the grid particles within the radius of `x` (excluding index `skip`),
    /// with `cache` centred on the point's home cell.
    #[allow(clippy::too_many_arguments, clippy::needless_range_loop)]
    #[inline(always)]
    fn gather(
        &self,
        search: &Search,
        x: Vector,
        t: [Real; 3],
        home: [i64; 3],
        skip: u32,
        w: &mut Worker,
        out: &mut Vec<u32>,
    ) {
        let Worker { cache, d2 } = w;
        if !cache.any {
            return;
        }
        // Fast path: the padded range stays within the 3 x 3 x 3 stencil on every axis (always,
        // but for rounding cases next to cell faces and periodic axes of fewer than 3 cells).
        let mut gaps = [[0.0 as Real; 3]; 3];
        let mut reach: Real = 0.0;
        let mut fast = home == cache.centre;
        for a in 0..3 {
            let ax = &self.axes[a];
            let (r_cells, lo, hi) = self.axis_range(a, x[a], t[a], home[a], search.radius);
            reach = reach.max(r_cells * ax.width);
            fast &= lo >= -1 && hi <= 1 && (!ax.periodic || ax.cells >= 3);
            let c = home[a] as Real;
            let below = (t[a] - c).max(0.0) * ax.width;
            let above = (c + 1.0 - t[a]).max(0.0) * ax.width;
            gaps[a] = [
                if lo <= -1 {
                    below * below
                } else {
                    Real::INFINITY
                },
                0.0,
                if hi >= 1 {
                    above * above
                } else {
                    Real::INFINITY
                },
            ];
        }
        if !fast {
            return self.gather_general(search, x, t, home, skip, w, out);
        }
        let reach2 = reach * reach;
        for dz in 0..3 {
            let gz = gaps[2][dz];
            if gz >= reach2 {
                continue;
            }
            for dy in 0..3 {
                let gzy = gz + gaps[1][dy];
                if gzy >= reach2 {
                    continue;
                }
                // Cells adjacent along x are often adjacent in cell order too (the x bit is the
                // lowest of the Morton key): their ranges are merged into one scan, which keeps
                // the documented order and saves per-scan overhead.
                let row = dz * 9 + dy * 3;
                let (mut a, mut b, mut home_row) = (0u32, 0u32, false);
                for dx in 0..3 {
                    if gzy + gaps[0][dx] >= reach2 {
                        continue;
                    }
                    let (ca, cb) = cache.ranges[row + dx];
                    if ca == cb {
                        continue;
                    }
                    if a != b && ca != b {
                        self.scan_range(x, a, b, home_row, search.r2, skip, d2, out);
                        home_row = false;
                        a = ca;
                    } else if a == b {
                        a = ca;
                    }
                    b = cb;
                    home_row |= row + dx == 13;
                }
                if a != b {
                    self.scan_range(x, a, b, home_row, search.r2, skip, d2, out);
                }
            }
        }
    }

    /// [`scan`](Self::scan) of `a..b`, excluding `skip` only if the range holds the home cell.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn scan_range(
        &self,
        x: Vector,
        a: u32,
        b: u32,
        home: bool,
        r2: Real,
        skip: u32,
        d2: &mut [Real; SCAN_BLOCK],
        out: &mut Vec<u32>,
    ) {
        if home {
            self.scan::<true>(x, a as usize, b as usize, r2, skip, d2, out);
        } else {
            self.scan::<false>(x, a as usize, b as usize, r2, skip, d2, out);
        }
    }

    /// Padded search radius (in cells) and range of cell offsets along axis `a` for a point at
    /// cell-unit coordinate `t` in cell `c`.
    #[inline(always)]
    fn axis_range(&self, a: usize, x: Real, t: Real, c: i64, radius: Real) -> (Real, i64, i64) {
        let ax = &self.axes[a];
        let eps = Real::EPSILON;
        let mut pad = t.abs() + 2.0;
        if ax.periodic {
            pad += x.abs() * ax.inv_width + ax.cells as Real;
        }
        let pad = (4.0 * eps * pad).min(MAX_PAD_CELLS);
        let r_cells = radius * ax.inv_width * (1.0 + 8.0 * eps) + pad;
        let lo = (floor_i64(t - r_cells) - c).max(-MAX_OFFSET);
        let hi = (floor_i64(t + r_cells) - c).min(MAX_OFFSET);
        (r_cells, lo, hi)
    }

    /// The general case of [`gather`](Self::gather): wider ranges (rounding next to faces), a
    /// stencil centre other than the home cell, periodic axes of fewer than 3 cells.
    #[allow(clippy::too_many_arguments)]
    #[inline(never)]
    fn gather_general(
        &self,
        search: &Search,
        x: Vector,
        t: [Real; 3],
        home: [i64; 3],
        skip: u32,
        w: &mut Worker,
        out: &mut Vec<u32>,
    ) {
        let Worker { cache, d2 } = w;
        let mut lists = [AxisList::new(), AxisList::new(), AxisList::new()];
        let mut reach: Real = 0.0;
        for a in 0..3 {
            let r = self.axis_list(
                a,
                x[a],
                t[a],
                home[a],
                cache.centre[a],
                search.radius,
                &mut lists[a],
            );
            reach = reach.max(r);
        }
        let reach2 = reach * reach;
        let [lx, ly, lz] = &lists;
        for iz in 0..lz.len {
            for iy in 0..ly.len {
                let g_zy = lz.gap2[iz] + ly.gap2[iy];
                if g_zy >= reach2 {
                    continue;
                }
                for ix in 0..lx.len {
                    if g_zy + lx.gap2[ix] >= reach2 {
                        continue;
                    }
                    let (dx, dy, dz) = (lx.digit[ix], ly.digit[iy], lz.digit[iz]);
                    let (a, b) = if dx < 3 && dy < 3 && dz < 3 {
                        cache.ranges[dz as usize * 9 + dy as usize * 3 + dx as usize]
                    } else {
                        self.cell_range(morton_encode(lx.rel[ix], ly.rel[iy], lz.rel[iz]))
                    };
                    self.scan::<true>(x, a as usize, b as usize, search.r2, skip, d2, out);
                }
            }
        }
    }

    /// Appends the particles `a..b` (in cell order) within `sqrt(r2)` of `x`, excluding index
    /// `skip` if `SKIP`.
    ///
    /// The squared distances of a block of candidates are computed first, in a loop the compiler
    /// vectorises, with exactly the expression of [`Periodicity::separation`] and
    /// `length_squared` (so the result is bit-identical to the oracle); the hits are then
    /// extracted from a bit mask, which costs per hit rather than per candidate and has no
    /// unpredictable branch.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn scan<const SKIP: bool>(
        &self,
        x: Vector,
        a: usize,
        b: usize,
        r2: Real,
        skip: u32,
        d2: &mut [Real; SCAN_BLOCK],
        out: &mut Vec<u32>,
    ) {
        const BLOCK: usize = SCAN_BLOCK;
        let [sx, sy, sz] = &self.spos;
        let mut k0 = a;
        while k0 < b {
            let m = (b - k0).min(BLOCK);
            let (bx, by, bz) = (&sx[k0..k0 + m], &sy[k0..k0 + m], &sz[k0..k0 + m]);
            if self.periodicity.is_periodic() {
                for k in 0..m {
                    let d = self
                        .periodicity
                        .separation(x, Vector::new(bx[k], by[k], bz[k]));
                    d2[k] = d.length_squared();
                }
            } else {
                for (((d, &px), &py), &pz) in d2.iter_mut().zip(bx).zip(by).zip(bz) {
                    let (dx, dy, dz) = (x.x - px, x.y - py, x.z - pz);
                    *d = dx * dx + dy * dy + dz * dz;
                }
            }
            // Groups of 8 with constant shifts compile to packed compares and mask moves; lanes
            // past `m` hold stale values and are masked off.
            let mut mask = 0u64;
            for (g, group) in d2.chunks_exact(8).enumerate().take(m.div_ceil(8)) {
                let mut bits = 0u64;
                for (i, &d) in group.iter().enumerate() {
                    bits |= ((d < r2) as u64) << i;
                }
                mask |= bits << (8 * g);
            }
            if m < 64 {
                mask &= (1u64 << m) - 1;
            }
            let ids = &self.sorted[k0..k0 + m];
            while mask != 0 {
                let j = ids[mask.trailing_zeros() as usize];
                mask &= mask - 1;
                if !SKIP || j != skip {
                    out.push(j);
                }
            }
            k0 += m;
        }
    }

    /// Neighbour lists of arbitrary query points: for each of `query_positions`, every particle
    /// `j` of the grid's set with `|q - x_j| < radius` (minimum image on periodic axes), in the
    /// order described in the [module docs](self). `grid_positions` must be the positions the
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
        if query_positions.par_iter().any(|p| !p.is_finite()) {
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

/// Neighbour lists of a particle set with itself (`j != i`, `|x_i - x_j| < radius`), through a
/// [`CompactHashGrid`] with cell size `radius`.
pub fn self_neighbors(
    positions: &[Vector],
    radius: Real,
    periodicity: &Periodicity,
) -> Result<NeighborLists, NeighborError> {
    let grid = CompactHashGrid::build(positions, radius, periodicity)?;
    let mut out = NeighborLists::new();
    grid.query_self(positions, radius, &mut out)?;
    Ok(out)
}

/// For each of `queries`, the indices of the `targets` within `radius`, through a
/// [`CompactHashGrid`] over `targets` with cell size `radius`.
pub fn cross_neighbors(
    queries: &[Vector],
    targets: &[Vector],
    radius: Real,
    periodicity: &Periodicity,
) -> Result<NeighborLists, NeighborError> {
    let grid = CompactHashGrid::build(targets, radius, periodicity)?;
    let mut out = NeighborLists::new();
    grid.query(targets, queries, radius, &mut out)?;
    Ok(out)
}
