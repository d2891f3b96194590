//! The one module of the crate with `unsafe` code: the self query's parallel writes of the
//! counts and the lists, produced in cell order, to their places in the CSR arrays, which are in
//! particle order.
//!
//! Safe Rust cannot hand parallel workers plain mutable access to positions of one slice that are
//! disjoint but interleaved (`sorted[s] + 1` for the counts, `offsets[i]..offsets[i + 1]` for
//! the lists): the chunks of cells do not own contiguous parts of the destination. The writes go
//! through a raw pointer instead, and are sound because
//!
//! 1. every index written is within the destination: checked by an `assert!` on every write
//!    (the length of the destination is taken before the parallel section);
//! 2. no element is written twice, hence never by two threads: `sorted` is a permutation of
//!    `0..len` (an invariant of [`CompactHashGrid`], established where it is built from the
//!    sorted (key, index) pairs, each index once, and checked here in debug builds), so each
//!    particle `i` is handled by exactly one slot `s` of exactly one chunk, and its destination
//!    range `offsets[i]..offsets[i] + count` lies before `offsets[i + 1]` (also asserted), so
//!    the ranges of distinct particles are disjoint;
//! 3. the destination is exclusively borrowed for the whole parallel section (`&mut` in the
//!    functions' signatures) and is not read while it is written; the sources are other
//!    allocations, so no copy overlaps its destination.
//!
//! A safe version was measured: relaxed atomic stores of each particle's count and list place
//! by particle index in the chunks' pass, then a gather of the lists by blocks of particles into
//! contiguous parts of the CSR arrays. It gave the same lists at 2-8% more CPU time per self
//! query (100k and 1M particles), so these writes stay.

use rayon::prelude::*;

use super::CompactHashGrid;

/// Raw pointer to a slice that parallel workers write at disjoint positions; built from an
/// exclusive borrow that outlives the parallel section.
#[derive(Clone, Copy)]
struct SharedMut<T> {
    ptr: *mut T,
    len: usize,
}

// SAFETY: the pointer is only written through `write` and `copy_from`, which check the bounds;
// the callers below guarantee (module docs, point 2) that no two threads touch the same element
// and hold the exclusive borrow of the slice for the whole parallel section (point 3).
unsafe impl<T: Send> Send for SharedMut<T> {}
// SAFETY: as for `Send`: shared references to a `SharedMut` only ever write disjoint elements.
unsafe impl<T: Send> Sync for SharedMut<T> {}

impl<T: Copy> SharedMut<T> {
    fn new(s: &mut [T]) -> Self {
        Self {
            ptr: s.as_mut_ptr(),
            len: s.len(),
        }
    }

    /// Writes `v` at `i`.
    ///
    /// # Safety
    /// No other thread accesses element `i` concurrently (the bounds are checked here).
    #[inline(always)]
    unsafe fn write(&self, i: usize, v: T) {
        assert!(i < self.len);
        // SAFETY: `i` is within the slice (asserted); exclusive access to element `i` is
        // guaranteed by the caller.
        unsafe { self.ptr.add(i).write(v) }
    }

    /// Copies `src` to `at..at + src.len()`.
    ///
    /// # Safety
    /// No other thread accesses that range concurrently (the bounds are checked here).
    #[inline(always)]
    unsafe fn copy_from(&self, at: usize, src: &[T]) {
        assert!(at <= self.len && src.len() <= self.len - at);
        // SAFETY: the range is within the slice (asserted); exclusive access to it is guaranteed
        // by the caller; `src` cannot overlap it, since the slice is exclusively borrowed by the
        // caller of `new`.
        unsafe { std::ptr::copy_nonoverlapping(src.as_ptr(), self.ptr.add(at), src.len()) }
    }
}

/// Whether `perm` holds every index of `0..perm.len()` once (the check of debug builds).
fn is_permutation(perm: &[u32]) -> bool {
    let mut seen = vec![false; perm.len()];
    perm.iter().all(|&i| {
        seen.get_mut(i as usize)
            .is_some_and(|s| !std::mem::replace(s, true))
    })
}

impl CompactHashGrid {
    /// Slot range (in `sorted`) of self-query chunk `c`.
    #[inline]
    fn chunk_slots(&self, c: usize) -> std::ops::Range<usize> {
        self.cell_start[self.chunks[c] as usize] as usize
            ..self.cell_start[self.chunks[c + 1] as usize] as usize
    }

    /// Writes the count of every slot `s` (`counts`, in cell order) to
    /// `offsets[sorted[s] + 1]`, one parallel task per self-query chunk.
    pub(super) fn scatter_counts(&self, counts: &[u32], offsets: &mut [u32]) {
        debug_assert!(is_permutation(&self.sorted));
        let off = SharedMut::new(offsets);
        (0..self.chunks.len() - 1).into_par_iter().for_each(|c| {
            for s in self.chunk_slots(c) {
                // SAFETY: `sorted` is a permutation of 0..n (module docs, point 2), so every
                // index i + 1 in 1..=n is written by exactly one slot s; bounds are checked.
                unsafe { off.write(self.sorted[s] as usize + 1, counts[s]) };
            }
        });
    }

    /// Moves the lists of every chunk (`bufs[c]`, the lists of its slots one after the other,
    /// `counts[s]` long) to `indices[offsets[i]..]` for particle `i = sorted[s]`, one parallel
    /// task per chunk. `offsets` is the prefix sum of the counts scattered by
    /// [`scatter_counts`](Self::scatter_counts).
    pub(super) fn scatter_lists(
        &self,
        bufs: &[Vec<u32>],
        counts: &[u32],
        offsets: &[u32],
        indices: &mut [u32],
    ) {
        debug_assert!(is_permutation(&self.sorted));
        let dst = SharedMut::new(indices);
        bufs.par_iter().enumerate().for_each(|(c, buf)| {
            let mut at = 0usize;
            for s in self.chunk_slots(c) {
                let len = counts[s] as usize;
                let i = self.sorted[s] as usize;
                let start = offsets[i] as usize;
                assert!(start + len <= offsets[i + 1] as usize);
                // SAFETY: the ranges offsets[i]..offsets[i] + len lie below offsets[i + 1]
                // (asserted) and are therefore disjoint for distinct i, and each i is handled by
                // exactly one slot s (module docs, point 2); bounds are checked.
                unsafe { dst.copy_from(start, &buf[at..at + len]) };
                at += len;
            }
        });
    }
}
