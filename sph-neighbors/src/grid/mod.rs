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
//!
//! # Code map
//!
//! - `cells`: how coordinates map to cells (per-axis maps, the home cell of a point, the padded
//!   range of cells a search visits along an axis).
//! - `build`: [`CompactHashGrid::build`] and [`CompactHashGrid::rebuild`]: validation, keys,
//!   sort, cell ranges, the coordinate copy and the work chunks of the self query.
//! - `table`: the open-addressing hash table from a cell's key to its slot.
//! - `stencil`: the 27-cell stencil cache and the per-axis cell lists of the general case.
//! - `scan`: the per-point gather over the stencil and the vectorised candidate scan.
//! - `queries`: [`CompactHashGrid::query_self`], [`CompactHashGrid::query`] and their reusable
//!   scratch; the CSR assembly.
//! - `csr_fill`: the one module with `unsafe` code: the parallel writes of the self query's
//!   counts and lists to their places in the CSR arrays.

mod build;
mod cells;
// The crate denies `unsafe_code` (lib.rs); this module alone, whose `// SAFETY:` comments give
// each invariant, may use it.
#[allow(unsafe_code)]
mod csr_fill;
mod queries;
mod scan;
mod stencil;
mod table;

use std::sync::Mutex;

use sph_kernels::math::{Real, Vector};

use crate::{NeighborError, NeighborLists, Periodicity};
use cells::AxisMap;
use queries::Scratch;
use table::Entry;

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
    /// Particle indices sorted by cell. Invariant: a permutation of `0..len` (each index once),
    /// which the parallel writes of `csr_fill` rely on for their soundness; only `build`
    /// writes it.
    sorted: Vec<u32>,
    /// The particles' coordinates in cell order (structure of arrays), so that the candidate scan
    /// reads contiguous memory and vectorises.
    spos: [Vec<Real>; 3],
    /// Whether every particle lies in the periodic box, as [`Periodicity::wrap`] leaves it
    /// (always true without periodic axes): then every candidate of a stencil cell has the
    /// cell's periodic image, which the fast scan uses (`scan::gather`).
    wrapped: bool,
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
            wrapped: self.wrapped,
            cell_start: self.cell_start.clone(),
            cell_key: self.cell_key.clone(),
            table: self.table.clone(),
            table_shift: self.table_shift,
            chunks: self.chunks.clone(),
            scratch: Mutex::new(Scratch::default()),
        }
    }
}

impl CompactHashGrid {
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
