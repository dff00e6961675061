//! A ring of its own that grows with the samples (feature `alloc`): the window never loses a
//! sample for room while the storage can grow.

use super::TimeWindow;
use crate::finite_memory::sums::WindowSlot;
use alloc::vec::Vec;

impl TimeWindow<Vec<WindowSlot>> {
    /// Whether a sample at absolute time `t` would push a sample still inside its window out
    /// of the ring for room (the ring holds as many samples as it can, and its oldest is not
    /// yet older than the span).
    pub(crate) fn would_shorten(&self, t: f64) -> bool {
        self.count > 0
            && self.len() >= self.cap
            && !(self.ring[self.tail_slot].t < t - self.t_base - self.span_keep)
    }

    /// The ring's length.
    pub(crate) fn capacity(&self) -> usize {
        self.cap
    }

    /// Grow the ring to `new_cap` slots (more than it has), keeping every slot's content and
    /// its distance from the head (the uniform fast path reads the slot `samples` behind the
    /// head, which may lie behind the window's oldest). `false`, and nothing changed, when the
    /// memory cannot be had.
    pub(crate) fn grow(&mut self, new_cap: usize) -> bool {
        if new_cap <= self.cap {
            return false;
        }
        let mut ring: Vec<WindowSlot> = Vec::new();
        if ring.try_reserve_exact(new_cap).is_err() {
            return false;
        }
        // Oldest slot first: the one at the head (the next to be written) and on around.
        let (newer, older) = self.ring.split_at(self.head_slot);
        ring.extend_from_slice(older);
        ring.extend_from_slice(newer);
        ring.resize(new_cap, WindowSlot::default());
        let shift = self.cap - self.head_slot;
        self.tail_slot = (self.tail_slot + shift) % self.cap;
        self.head_slot = self.cap;
        self.cap = new_cap;
        self.ring = ring;
        true
    }
}
