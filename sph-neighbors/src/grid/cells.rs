//! How coordinates map to cells: the per-axis maps, the home cell of a point and the padded
//! range of cells a search of a given radius visits along one axis.

use sph_kernels::math::{Real, Vector};

use super::CompactHashGrid;
use crate::morton::MORTON_BITS;

/// Most cells per axis (the Morton key holds 21 bits per axis).
pub(super) const MAX_EXTENT: i64 = 1 << MORTON_BITS;
/// Largest absolute cell coordinate: keeps `floor(x / cell_size)` far from the limits of `i64`
/// and, in single precision, coarser than a cell by at most a few ulps.
pub(super) const MAX_ABS_CELL: Real = if Real::MANTISSA_DIGITS > 30 {
    (1u64 << 40) as Real
} else {
    (1u64 << 23) as Real
};
/// Most cells visited along one axis (the range covers `radius` plus rounding padding, which is
/// capped so the range never exceeds this).
pub(super) const AXIS_CAP: usize = if Real::MANTISSA_DIGITS > 30 { 6 } else { 16 };
/// Largest offset from the stencil centre along one axis.
const MAX_OFFSET: i64 = (AXIS_CAP as i64 - 1) / 2;
/// Cap on the rounding padding, in cells (reached only far from the origin in single precision).
const MAX_PAD_CELLS: Real = if Real::MANTISSA_DIGITS > 30 { 1.0 } else { 4.0 };

/// How one axis maps coordinates to cells.
#[derive(Debug, Clone, Copy)]
pub(super) struct AxisMap {
    pub(super) periodic: bool,
    /// Lower bound of the periodic box (0 on non-periodic axes).
    pub(super) origin: Real,
    /// Cell width: `cell_size`, or `L / n` on a periodic axis.
    pub(super) width: Real,
    pub(super) inv_width: Real,
    /// Number of cells on a periodic axis (0 otherwise).
    pub(super) cells: i64,
}

impl AxisMap {
    /// Cell-unit coordinate of a (wrapped, on periodic axes) coordinate.
    #[inline(always)]
    pub(super) fn t(&self, wrapped: Real) -> Real {
        (wrapped - self.origin) * self.inv_width
    }
}

/// `floor(x)` as an integer, without the libm call that `Real::floor` costs on baseline x86-64
/// (no SSE4.1); exact wherever the result fits `i64`, saturating beyond, 0 for NaN.
#[inline(always)]
pub(super) fn floor_i64(x: Real) -> i64 {
    let i = x as i64;
    i.saturating_sub(((i as Real) > x) as i64)
}

/// Key coordinate (relative to the lowest cell, in `0..extent`) of a cell-unit coordinate `t`
/// of one of the grid's own particles along an axis.
#[inline(always)]
pub(super) fn rel_cell(ax: &AxisMap, min_cell: i64, extent: i64, t: Real) -> i64 {
    let c = floor_i64(t);
    if ax.periodic {
        c.clamp(0, ax.cells - 1)
    } else {
        (c - min_cell).clamp(0, extent - 1)
    }
}

impl CompactHashGrid {
    /// Cell-unit coordinates and home cell (absolute, wrapped on periodic axes) of a point, or
    /// `None` if the point is too far from the grid to have neighbours in it.
    #[inline(always)]
    pub(super) fn home(&self, x: Vector) -> Option<([Real; 3], [i64; 3])> {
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

    /// Padded search radius (in cells) and range of cell offsets along axis `a` for a point at
    /// cell-unit coordinate `t` in cell `c`.
    #[inline(always)]
    pub(super) fn axis_range(
        &self,
        a: usize,
        x: Real,
        t: Real,
        c: i64,
        radius: Real,
    ) -> (Real, i64, i64) {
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
}
