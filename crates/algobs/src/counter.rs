//! Wrap-safe differences of free-running counters: an encoder's count register, a timer's
//! microsecond ticks.
//!
//! A controller reads a 16- or 32-bit counter that wraps; what the estimators need is the
//! change since the previous reading. In two's complement the wrapped difference
//! `now - last (mod 2^bits)`, read as a signed number, is the true change whenever that change
//! is less than half the counter's range (`2^15` counts for a 16-bit register), whatever
//! the wraps in between:
//!
//! ```
//! use algobs::WrappingCounter;
//!
//! let mut encoder = WrappingCounter::new(16);
//! assert_eq!(encoder.delta(65_530), 0); // the first reading is the reference
//! assert_eq!(encoder.delta(4), 10); // 65_530 -> 65_535 -> 0 -> 4: ten counts forward
//! assert_eq!(encoder.delta(65_534), -6); // and back through the wrap
//! ```
//!
//! With [`crate::FiniteMemoryF32`] the position increment is `delta as f32 * scale` (exact
//! for any increment below `2^24` counts) and the step is `ticks as f32 * tick` (seconds per
//! tick), so neither an encoder offset nor hours of running costs precision.

/// A free-running counter of `bits` bits (1 to 32) read as increments (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct WrappingCounter {
    shift: u32,
    last: Option<u32>,
}

impl WrappingCounter {
    /// A counter of `bits` bits (clamped to 1..=32); the first reading is the reference.
    pub const fn new(bits: u32) -> Self {
        let bits = if bits < 1 {
            1
        } else if bits > 32 {
            32
        } else {
            bits
        };
        Self {
            shift: 32 - bits,
            last: None,
        }
    }

    /// The change since the previous reading (0 for the first): `now - last` modulo
    /// `2^bits`, as a signed number in `[-2^(bits-1), 2^(bits-1))`. Bits of `now` above
    /// the counter's width are ignored.
    pub fn delta(&mut self, now: u32) -> i32 {
        let now = now << self.shift;
        let d = match self.last {
            // (Shifted to the top of 32 bits, the wrapping difference is the signed change
            // times 2^shift; the arithmetic shift back divides exactly.)
            Some(last) => (now.wrapping_sub(last) as i32) >> self.shift,
            None => 0,
        };
        self.last = Some(now);
        d
    }

    /// Forget the reference: the next reading is a first one.
    pub fn reset(&mut self) {
        self.last = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wraps_at_every_width() {
        for bits in [8u32, 12, 16, 24, 32] {
            let modulus = 1u64 << bits;
            let mut c = WrappingCounter::new(bits);
            let mut truth: i64 = 3;
            c.delta((truth as u64 % modulus) as u32);
            // Steps up to just below half the range, forward and back, through many wraps.
            let half = (modulus / 2) as i64;
            for (k, step) in [1, half - 1, -(half - 1), 7, -3, half / 3, -(half / 2)]
                .iter()
                .cycle()
                .take(200)
                .enumerate()
            {
                truth += step;
                let reading = truth.rem_euclid(modulus as i64) as u64 as u32;
                // High garbage bits above the width are ignored.
                let garbage = if bits < 32 { (k as u32) << bits } else { 0 };
                assert_eq!(c.delta(reading | garbage) as i64, *step, "bits {bits}");
            }
        }
    }

    #[test]
    fn reset_makes_a_new_reference() {
        let mut c = WrappingCounter::new(32);
        c.delta(10);
        assert_eq!(c.delta(15), 5);
        c.reset();
        assert_eq!(c.delta(1_000), 0);
        assert_eq!(c.delta(u32::MAX), -1_001);
    }
}
