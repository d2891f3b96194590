//! The open-addressing hash table from an occupied cell's Morton key to its slot in the cell
//! arrays: linear probing, load factor at most 1/2, Fibonacci hashing, 16-byte entries.

use super::CompactHashGrid;

/// Key of an empty hash-table entry (Morton keys use 63 bits at most).
const EMPTY_KEY: u64 = u64::MAX;
/// Slot value for "no such cell".
const NO_SLOT: u32 = u32::MAX;

/// One hash-table entry: a cell's Morton key and its slot in the cell arrays.
#[derive(Debug, Clone, Copy)]
pub(super) struct Entry {
    key: u64,
    slot: u32,
}

pub(super) const EMPTY_ENTRY: Entry = Entry {
    key: EMPTY_KEY,
    slot: NO_SLOT,
};

impl CompactHashGrid {
    /// Fills the table with the keys of `cell_key` (a power-of-two size, load factor at most
    /// 1/2).
    pub(super) fn fill_table(&mut self) {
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

    /// `(start, end)` of the cell with Morton key `key` in cell order (empty if absent).
    #[inline(always)]
    pub(super) fn cell_range(&self, key: u64) -> (u32, u32) {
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
}
