//! Deterministic parallel building blocks.
//!
//! Results must not depend on the thread count, so floating-point reductions are done over
//! fixed-size chunks in a fixed order, never with rayon's adaptive `sum`.

use rayon::prelude::*;
use sph_kernels::math::Real;

/// Particles per work item of the parallel loops over particles: the grain shared with the
/// neighbour search, which explains it.
pub use sph_neighbors::parallel::CHUNK;

/// Sum of `f(i)` over `0..n`, identical for any number of threads: partial sums over fixed
/// chunks of [`CHUNK`] indices, then added in chunk order.
pub fn deterministic_sum(n: usize, f: impl Fn(usize) -> Real + Sync) -> Real {
    let partial: Vec<Real> = (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| (c * CHUNK..((c + 1) * CHUNK).min(n)).map(&f).sum::<Real>())
        .collect();
    partial.iter().sum()
}

/// Maximum of `f(i)` over `0..n` (0 for `n == 0`); exact, so thread-independent by nature.
/// NaN values win, so that instabilities are not hidden.
pub fn max_of(n: usize, f: impl Fn(usize) -> Real + Sync) -> Real {
    (0..n)
        .into_par_iter()
        .with_min_len(CHUNK)
        .map(&f)
        .reduce(|| 0.0, |a, b| if a.is_nan() || a > b { a } else { b })
}

/// Splits a per-pair array into the mutable sub-slices that belong to consecutive blocks of
/// [`CHUNK`] query particles, so that blocks can be filled in parallel.
pub fn split_pairs_by_blocks<'a, T>(mut data: &'a mut [T], offsets: &[u32]) -> Vec<&'a mut [T]> {
    let n = offsets.len().saturating_sub(1);
    let mut out = Vec::with_capacity(n.div_ceil(CHUNK));
    let mut start = 0usize;
    for c in 0..n.div_ceil(CHUNK) {
        let end = offsets[((c + 1) * CHUNK).min(n)] as usize;
        let (head, tail) = std::mem::take(&mut data).split_at_mut(end - start);
        out.push(head);
        data = tail;
        start = end;
    }
    out
}

/// Fills a per-pair array (aligned with CSR lists of `offsets`) in parallel: pair `k` of query
/// particle `i` gets `f(i, k)`. Work goes in blocks of [`CHUNK`] query particles, so the result
/// does not depend on the thread count.
pub fn fill_pairs<T: Send>(data: &mut [T], offsets: &[u32], f: impl Fn(usize, usize) -> T + Sync) {
    let n = offsets.len().saturating_sub(1);
    split_pairs_by_blocks(data, offsets)
        .into_par_iter()
        .enumerate()
        .for_each(|(block, out)| {
            let start = offsets[block * CHUNK] as usize;
            for i in block * CHUNK..((block + 1) * CHUNK).min(n) {
                for k in offsets[i] as usize..offsets[i + 1] as usize {
                    out[k - start] = f(i, k);
                }
            }
        });
}
