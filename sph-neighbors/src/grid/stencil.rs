//! The stencil of a query point: the cached particle ranges of the 27 cells around a stencil
//! centre (the fast path) and the per-axis lists of cells to visit (the general case).

use sph_kernels::math::Real;

use super::CompactHashGrid;
use super::cells::AXIS_CAP;
use crate::morton::morton_encode;

/// Cells visited along one axis for one particle.
pub(super) struct AxisList {
    pub(super) len: usize,
    /// Key coordinate of the cell (relative to the lowest cell, wrapped on periodic axes).
    pub(super) rel: [u32; AXIS_CAP],
    /// Squared distance from the particle to the cell's slab along this axis.
    pub(super) gap2: [Real; AXIS_CAP],
    /// Position of the cell in the 3 x 3 x 3 stencil around the stencil centre (0, 1, 2), or 3.
    pub(super) digit: [u8; AXIS_CAP],
}

impl AxisList {
    #[inline(always)]
    pub(super) fn new() -> Self {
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
pub(super) struct StencilCache {
    pub(super) centre: [i64; 3],
    /// `(start, end)` of each cell, `dz * 9 + dy * 3 + dx` with offsets `d - 1`; empty for
    /// absent cells.
    pub(super) ranges: [(u32, u32); 27],
    /// Whether any of the 27 cells is occupied.
    pub(super) any: bool,
}

impl StencilCache {
    pub(super) fn new() -> Self {
        Self {
            centre: [i64::MIN; 3],
            ranges: [(0, 0); 27],
            any: false,
        }
    }
}

impl CompactHashGrid {
    /// Cells to visit along axis `a` for a point at cell-unit coordinate `t` in cell `c`, with
    /// stencil digits relative to `centre`; returns the padded search radius in cells.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(super) fn axis_list(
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
    pub(super) fn recentre(&self, cache: &mut StencilCache, centre: [i64; 3]) {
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
}
