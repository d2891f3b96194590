//! The per-point search: the gather over the stencil's cells, skipping those beyond the radius,
//! and the vectorised scan of a cell's candidates.

use sph_kernels::math::{Real, Vector};

use super::CompactHashGrid;
use super::cells::{AXIS_CAP, AxisMap, floor_i64};
use super::stencil::{AxisList, StencilCache};
use crate::morton::morton_encode;

/// Search parameters shared by the per-particle gathers of one query.
pub(super) struct Search {
    pub(super) radius: Real,
    pub(super) r2: Real,
}

/// One point's cell lists and their periodic images, for
/// [`gather_lists`](CompactHashGrid::gather_lists).
struct General<'a> {
    r2: Real,
    x: Vector,
    skip: u32,
    lists: &'a [AxisList; 3],
    images: &'a [[Real; AXIS_CAP]; 3],
    reach2: Real,
}

/// Candidates per block of the distance scan.
const SCAN_BLOCK: usize = 64;

/// Per-worker state of a query: the stencil cache and the distance block (kept out of the
/// per-cell scan so that it is not re-initialised for every cell).
pub(super) struct Worker {
    pub(super) cache: StencilCache,
    d2: [Real; SCAN_BLOCK],
}

impl Worker {
    pub(super) fn new() -> Self {
        Self {
            cache: StencilCache::new(),
            d2: [0.0; SCAN_BLOCK],
        }
    }
}

impl CompactHashGrid {
    /// Appends to `out` the grid particles within the radius of `x` (excluding index `skip`),
    /// with `cache` centred on the point's home cell.
    #[allow(clippy::too_many_arguments, clippy::needless_range_loop)]
    #[inline(always)]
    pub(super) fn gather(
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
        // Particles outside the periodic box: a stencil cell's candidates may be of several
        // images, and each takes its own minimum image.
        if self.periodicity.is_periodic() && !self.wrapped {
            return self.gather_general(search, x, t, home, skip, w, out);
        }
        // The periodic image of each stencil cell, as the offset `L k` that the minimum image
        // subtracts from the separation of the cell's candidates (see `scan`).
        let mut images = [[0.0 as Real; 3]; 3];
        for (a, ax, length) in self.periodic_axes() {
            for d in 0..3 {
                let cell = (cache.centre[a] + d as i64 - 1).rem_euclid(ax.cells);
                images[a][d] = self.cell_image(a, x[a], cell, length);
            }
        }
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
                let mut image = Vector::new(0.0, images[1][dy], images[2][dz]);
                for dx in 0..3 {
                    if gzy + gaps[0][dx] >= reach2 {
                        continue;
                    }
                    let (ca, cb) = cache.ranges[row + dx];
                    if ca == cb {
                        continue;
                    }
                    // Only cells of one image share a scan.
                    if a != b && (ca != b || images[0][dx] != image.x) {
                        self.scan_range(x, image, a, b, home_row, search.r2, skip, d2, out);
                        home_row = false;
                        a = ca;
                    } else if a == b {
                        a = ca;
                    }
                    image.x = images[0][dx];
                    b = cb;
                    home_row |= row + dx == 13;
                }
                if a != b {
                    self.scan_range(x, image, a, b, home_row, search.r2, skip, d2, out);
                }
            }
        }
    }

    /// The periodic axes of the grid: index, cell map and period (none on a grid without
    /// periodicity).
    #[inline(always)]
    fn periodic_axes(&self) -> impl Iterator<Item = (usize, &AxisMap, Real)> {
        let length = self.periodicity.length();
        let any = self.periodicity.is_periodic();
        self.axes
            .iter()
            .enumerate()
            .filter(move |(_, ax)| any && ax.periodic)
            .map(move |(a, ax)| (a, ax, length[a]))
    }

    /// The offset `L k` of the periodic image nearest to `x` of the (wrapped) cell `cell` on
    /// periodic axis `a` of period `length`: `k` rounds the separation of `x` from the cell's
    /// centre in periods.
    #[inline(always)]
    fn cell_image(&self, a: usize, x: Real, cell: i64, length: Real) -> Real {
        let ax = &self.axes[a];
        let mid = ax.origin + (cell as Real + 0.5) * ax.width;
        let k = floor_i64((x - mid) / length + 0.5);
        length * k as Real
    }

    /// [`scan`](Self::scan) of `a..b`, excluding `skip` only if the range holds the home cell.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn scan_range(
        &self,
        x: Vector,
        image: Vector,
        a: u32,
        b: u32,
        home: bool,
        r2: Real,
        skip: u32,
        d2: &mut [Real; SCAN_BLOCK],
        out: &mut Vec<u32>,
    ) {
        if home {
            self.scan::<true, false, false, false>(x, image, a, b, r2, skip, d2, out);
        } else {
            self.scan::<false, false, false, false>(x, image, a, b, r2, skip, d2, out);
        }
    }

    /// The general case of [`gather`](Self::gather): wider ranges (rounding next to faces), a
    /// stencil centre other than the home cell, periodic axes of fewer than 3 cells, particles
    /// outside the periodic box.
    #[allow(clippy::too_many_arguments, clippy::needless_range_loop)]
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
        let mut lists = [AxisList::new(), AxisList::new(), AxisList::new()];
        let mut reaches = [0.0 as Real; 3];
        for a in 0..3 {
            reaches[a] = self.axis_list(
                a,
                x[a],
                t[a],
                home[a],
                w.cache.centre[a],
                search.radius,
                &mut lists[a],
            );
        }
        // Per periodic axis, either the periodic image of each listed cell (the offset `L k`
        // of the fast path, exact for every hit while `2 reach + width < L`: a hit's image is
        // then the one nearest the cell's centre) or, on an axis too short for that ("thin") or
        // for particles outside the box, the minimum image per candidate.
        let mut thin = [false; 3];
        let mut images = [[0.0 as Real; AXIS_CAP]; 3];
        for (a, ax, length) in self.periodic_axes() {
            thin[a] = !self.wrapped || 2.0 * reaches[a] + ax.width >= length;
            if thin[a] {
                continue;
            }
            let list = &lists[a];
            for i in 0..list.len {
                images[a][i] = self.cell_image(a, x[a], list.rel[i] as i64, length);
            }
        }
        let reach = reaches[0].max(reaches[1]).max(reaches[2]);
        let g = General {
            r2: search.r2,
            x,
            skip,
            lists: &lists,
            images: &images,
            reach2: reach * reach,
        };
        match thin {
            [false, false, false] => self.gather_lists::<false, false, false>(&g, w, out),
            [true, false, false] => self.gather_lists::<true, false, false>(&g, w, out),
            [false, true, false] => self.gather_lists::<false, true, false>(&g, w, out),
            [true, true, false] => self.gather_lists::<true, true, false>(&g, w, out),
            [false, false, true] => self.gather_lists::<false, false, true>(&g, w, out),
            [true, false, true] => self.gather_lists::<true, false, true>(&g, w, out),
            [false, true, true] => self.gather_lists::<false, true, true>(&g, w, out),
            [true, true, true] => self.gather_lists::<true, true, true>(&g, w, out),
        }
    }

    /// The cells of [`gather_general`](Self::gather_general)'s lists, with the minimum image
    /// per candidate on the thin axes `TX`, `TY`, `TZ`.
    ///
    /// Consecutive cells of one image whose particle ranges are contiguous in cell order (the
    /// x pairs and the aligned 2 x 2 x 2 blocks of the Morton order) are scanned as one range:
    /// the hits come out in the same order, with one scan's overhead instead of several.
    #[allow(clippy::needless_range_loop)]
    #[inline(always)]
    fn gather_lists<const TX: bool, const TY: bool, const TZ: bool>(
        &self,
        g: &General,
        w: &mut Worker,
        out: &mut Vec<u32>,
    ) {
        let Worker { cache, d2 } = w;
        let [lx, ly, lz] = g.lists;
        let [ix_img, iy_img, iz_img] = g.images;
        let (mut ra, mut rb) = (0u32, 0u32);
        let mut pending = Vector::ZERO;
        for iz in 0..lz.len {
            for iy in 0..ly.len {
                let g_zy = lz.gap2[iz] + ly.gap2[iy];
                if g_zy >= g.reach2 {
                    continue;
                }
                for ix in 0..lx.len {
                    if g_zy + lx.gap2[ix] >= g.reach2 {
                        continue;
                    }
                    let (dx, dy, dz) = (lx.digit[ix], ly.digit[iy], lz.digit[iz]);
                    let (a, b) = if dx < 3 && dy < 3 && dz < 3 {
                        cache.ranges[dz as usize * 9 + dy as usize * 3 + dx as usize]
                    } else {
                        self.cell_range(morton_encode(lx.rel[ix], ly.rel[iy], lz.rel[iz]))
                    };
                    if a == b {
                        continue;
                    }
                    let image = Vector::new(ix_img[ix], iy_img[iy], iz_img[iz]);
                    if a == rb && ra != rb && image == pending {
                        rb = b;
                        continue;
                    }
                    if ra != rb {
                        self.scan::<true, TX, TY, TZ>(g.x, pending, ra, rb, g.r2, g.skip, d2, out);
                    }
                    (ra, rb, pending) = (a, b, image);
                }
            }
        }
        if ra != rb {
            self.scan::<true, TX, TY, TZ>(g.x, pending, ra, rb, g.r2, g.skip, d2, out);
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
    ///
    /// On a periodic grid, `image` is the offset `L k` of the candidates' periodic image on the
    /// axes where the caller knows it for the whole range (one cell, or cells of one image):
    /// the separation is then `(x - p) - L k`, the minimum image's own expression with its
    /// `k`, for every candidate within the radius. Any candidate for which `k` is not the
    /// minimum image lies at least half a period minus half a cell away, beyond the radius,
    /// and is not a hit under either. On the thin axes `TX`, `TY`, `TZ` (whose `image` is
    /// zero) the minimum image is taken per candidate instead.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn scan<const SKIP: bool, const TX: bool, const TY: bool, const TZ: bool>(
        &self,
        x: Vector,
        image: Vector,
        a: u32,
        b: u32,
        r2: Real,
        skip: u32,
        d2: &mut [Real; SCAN_BLOCK],
        out: &mut Vec<u32>,
    ) {
        const BLOCK: usize = SCAN_BLOCK;
        let [sx, sy, sz] = &self.spos;
        let (a, b) = (a as usize, b as usize);
        let (ix, iy, iz) = (image.x, image.y, image.z);
        let mut k0 = a;
        while k0 < b {
            let m = (b - k0).min(BLOCK);
            let (bx, by, bz) = (&sx[k0..k0 + m], &sy[k0..k0 + m], &sz[k0..k0 + m]);
            if TX || TY || TZ {
                // The minimum image per candidate on the thin axes, by the arithmetic of
                // `Periodicity::minimum_image` written out per axis so that the loop has no
                // branch: within one and a half periods (always, for wrapped positions) the
                // image offset is -1, 0 or 1 period by two comparisons. A block with a farther
                // candidate takes the general form instead.
                let (length, inv) = (self.periodicity.length(), self.periodicity.inv_length());
                let near = |s: Real| {
                    (if s >= 0.5 { 1.0 } else { 0.0 }) - (if s <= -0.5 { 1.0 } else { 0.0 })
                };
                let mut far = false;
                for (((d, &px), &py), &pz) in d2.iter_mut().zip(bx).zip(by).zip(bz) {
                    let (mut dx, mut dy, mut dz) =
                        ((x.x - px) - ix, (x.y - py) - iy, (x.z - pz) - iz);
                    if TX {
                        let s = dx * inv.x;
                        far |= s.abs() >= 1.5;
                        dx -= length.x * near(s);
                    }
                    if TY {
                        let s = dy * inv.y;
                        far |= s.abs() >= 1.5;
                        dy -= length.y * near(s);
                    }
                    if TZ {
                        let s = dz * inv.z;
                        far |= s.abs() >= 1.5;
                        dz -= length.z * near(s);
                    }
                    *d = dx * dx + dy * dy + dz * dz;
                }
                if far {
                    for k in 0..m {
                        let d = self
                            .periodicity
                            .separation(x, Vector::new(bx[k], by[k], bz[k]));
                        d2[k] = d.length_squared();
                    }
                }
            } else if self.periodicity.is_periodic() {
                for (((d, &px), &py), &pz) in d2.iter_mut().zip(bx).zip(by).zip(bz) {
                    let (dx, dy, dz) = ((x.x - px) - ix, (x.y - py) - iy, (x.z - pz) - iz);
                    *d = dx * dx + dy * dy + dz * dz;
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
}
