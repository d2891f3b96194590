//! Neighbour lists in compressed sparse row (CSR) form.

use std::ops::Range;

/// Neighbour lists of a set of query particles, in compressed sparse row form: the neighbours of
/// query particle `i` are `indices[offsets[i]..offsets[i + 1]]`.
///
/// The flat layout lets solvers keep per-pair data (kernel values, gradients) in arrays aligned
/// with [`NeighborLists::indices`], addressed by [`NeighborLists::range`].
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct NeighborLists {
    offsets: Vec<u32>,
    indices: Vec<u32>,
}

impl NeighborLists {
    /// Lists for zero query particles.
    pub fn new() -> Self {
        Self {
            offsets: vec![0],
            indices: Vec::new(),
        }
    }

    /// Builds lists from raw CSR arrays. `offsets` must start at 0, be non-decreasing and end at
    /// `indices.len()`; returns `None` otherwise.
    pub fn from_raw(offsets: Vec<u32>, indices: Vec<u32>) -> Option<Self> {
        let well_formed = offsets.first() == Some(&0)
            && offsets.windows(2).all(|w| w[0] <= w[1])
            && offsets.last().map(|&o| o as usize) == Some(indices.len());
        well_formed.then_some(Self { offsets, indices })
    }

    /// Builds lists from one `Vec` per query particle (used by oracles and tests).
    pub fn from_nested(lists: &[Vec<u32>]) -> Self {
        let mut offsets = Vec::with_capacity(lists.len() + 1);
        let mut indices = Vec::with_capacity(lists.iter().map(Vec::len).sum());
        offsets.push(0);
        for l in lists {
            indices.extend_from_slice(l);
            offsets.push(indices.len() as u32);
        }
        Self { offsets, indices }
    }

    /// Number of query particles.
    #[inline]
    pub fn len(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// Whether there are no query particles.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Total number of (query, neighbour) pairs.
    #[inline]
    pub fn pair_count(&self) -> usize {
        self.indices.len()
    }

    /// Neighbours of query particle `i`.
    #[inline(always)]
    pub fn neighbors(&self, i: usize) -> &[u32] {
        &self.indices[self.range(i)]
    }

    /// Number of neighbours of query particle `i`.
    #[inline(always)]
    pub fn count(&self, i: usize) -> usize {
        (self.offsets[i + 1] - self.offsets[i]) as usize
    }

    /// Position of query particle `i`'s neighbours in the flat arrays.
    #[inline(always)]
    pub fn range(&self, i: usize) -> Range<usize> {
        self.offsets[i] as usize..self.offsets[i + 1] as usize
    }

    /// The CSR offsets (`len() + 1` entries).
    #[inline]
    pub fn offsets(&self) -> &[u32] {
        &self.offsets
    }

    /// The flat neighbour indices.
    #[inline]
    pub fn indices(&self) -> &[u32] {
        &self.indices
    }

    /// Mean number of neighbours per query particle (0 for no particles).
    pub fn mean_count(&self) -> f64 {
        if self.is_empty() {
            0.0
        } else {
            self.pair_count() as f64 / self.len() as f64
        }
    }

    /// Heap bytes held by the lists.
    pub fn heap_bytes(&self) -> usize {
        (self.offsets.capacity() + self.indices.capacity()) * std::mem::size_of::<u32>()
    }

    /// Mutable access to the raw arrays for builders in this crate, which keep them well formed.
    pub(crate) fn raw_mut(&mut self) -> (&mut Vec<u32>, &mut Vec<u32>) {
        (&mut self.offsets, &mut self.indices)
    }

    /// Each list sorted by index, for comparisons in tests.
    pub fn sorted(&self) -> Self {
        let mut out = self.clone();
        for i in 0..out.len() {
            let r = out.range(i);
            out.indices[r].sort_unstable();
        }
        out
    }
}
