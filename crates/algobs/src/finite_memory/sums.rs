//! The sums of the window's normal equations and the ring's slots (see `window.rs`).

// `!(x > y)` is meant: it is true for NaN as well.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::params::{in_range, ParamError};

/// Relative slack of the window's span (see the module docs).
pub(super) const SPAN_SLACK: f64 = 1e-6;
/// Steps that agree to this relative tolerance share one step model, corrected to first order
/// in their difference (so the velocity moves by about the square of it).
pub(super) const STEP_TOLERANCE: f64 = 1e-7;
/// A window counts as uniform for the fast path when its steps agree with the nominal one to
/// this relative tolerance: f64 stamps up to `4e5 s` at 1 kHz, whose steps vary by their
/// rounding (an error of the size of that rounding); a clock off by a constant fraction
/// `delta <= 1e-7` of the nominal step moves the fast path's velocity by about `delta` of
/// itself.
pub(super) const UNIFORM_TOLERANCE: f64 = 1e-7;
/// Largest `B T` for the two accumulators: their relative precision is about `eps e^(2 B T)`
/// (measured: 5e-10 in the bound at `B T = 3`, 2.5e-7 at 5.9), so at most `1e4 eps` here;
/// beyond, the queue (see `window.rs`).
pub(super) const SLIDING_MAX_BT: f64 = 4.6;
/// Largest `B T` for the queue: its second column `E` spans `e^(-B T)` to `e^(B T)`, and up to
/// here `E^2` stays in the normal range, its sums over `1e7` samples and the solve's products
/// far from overflow; beyond, the window is re-summed at every sample.
pub(super) const QUEUE_MAX_BT: f64 = 200.0;
/// Fewest samples a window must hold for an estimate (one more than its unknowns).
pub const MIN_SAMPLES: usize = 4;

/// A ring of `len` slots for a window observer: at least [`MIN_SAMPLES`] + 1.
pub(super) fn check_ring_len(len: usize) -> Result<(), ParamError> {
    in_range(
        "ring length (samples a window can hold)",
        len as f64,
        (MIN_SAMPLES + 1) as f64,
        1e12,
    )?;
    Ok(())
}

/// The nine sums of one accumulator (positions `w` relative to its reference).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct Sums {
    pub(super) n: f64,
    pub(super) st: f64,
    pub(super) stt: f64,
    pub(super) sp: f64,
    pub(super) stp: f64,
    pub(super) spp: f64,
    pub(super) sw: f64,
    pub(super) stw: f64,
    pub(super) spw: f64,
}

impl Sums {
    #[inline(always)]
    pub(super) fn add(&mut self, tau: f64, psi: f64, w: f64) {
        self.n += 1.0;
        self.st += tau;
        self.stt += tau * tau;
        self.sp += psi;
        self.stp += tau * psi;
        self.spp += psi * psi;
        self.sw += w;
        self.stw += tau * w;
        self.spw += psi * w;
    }

    #[inline(always)]
    pub(super) fn sub(&mut self, tau: f64, psi: f64, w: f64) {
        self.n -= 1.0;
        self.st -= tau;
        self.stt -= tau * tau;
        self.sp -= psi;
        self.stp -= tau * psi;
        self.spp -= psi * psi;
        self.sw -= w;
        self.stw -= tau * w;
        self.spw -= psi * w;
    }

    /// The sums of both sample sets (relative to the same anchor).
    #[inline(always)]
    pub(super) fn merged(&self, o: &Sums) -> Sums {
        Sums {
            n: self.n + o.n,
            st: self.st + o.st,
            stt: self.stt + o.stt,
            sp: self.sp + o.sp,
            stp: self.stp + o.stp,
            spp: self.spp + o.spp,
            sw: self.sw + o.sw,
            stw: self.stw + o.stw,
            spw: self.spw + o.spw,
        }
    }

    /// [`Sums::solve`] with one division (its centred sums times `N`; for the queue, whose
    /// estimate is the same to rounding).
    #[inline(always)]
    pub(super) fn solve_scaled(&self) -> Option<(f64, f64)> {
        let n = self.n;
        let vtt = n * self.stt - self.st * self.st;
        let vtp = n * self.stp - self.st * self.sp;
        let vpp = n * self.spp - self.sp * self.sp;
        let vtw = n * self.stw - self.st * self.sw;
        let vpw = n * self.spw - self.sp * self.sw;
        let det = vtt * vpp - vtp * vtp;
        // (NaN fails the comparison too.)
        if !(det > 1e-13 * vtt * vpp) {
            return None;
        }
        let inv = 1.0 / det;
        Some(((vpp * vtw - vtp * vpw) * inv, (vtt * vpw - vtp * vtw) * inv))
    }

    /// The centred Gram matrix `(V_tt, V_tp, V_pp)` and its determinant.
    #[inline(always)]
    pub(super) fn gram(&self) -> ([f64; 3], f64) {
        let inv_n = 1.0 / self.n;
        let (mt, mp) = (self.st * inv_n, self.sp * inv_n);
        let vtt = self.stt - self.st * mt;
        let vtp = self.stp - self.st * mp;
        let vpp = self.spp - self.sp * mp;
        ([vtt, vtp, vpp], vtt * vpp - vtp * vtp)
    }

    /// The least-squares `(b1, b2)`: Cramer's rule on the centred normal equations. `None`
    /// when the window cannot separate its three unknowns (fewer than three distinct times,
    /// or a Gram matrix singular to rounding).
    #[inline(always)]
    pub(super) fn solve(&self) -> Option<(f64, f64)> {
        let inv_n = 1.0 / self.n;
        let (mt, mp, mw) = (self.st * inv_n, self.sp * inv_n, self.sw * inv_n);
        let vtt = self.stt - self.st * mt;
        let vtp = self.stp - self.st * mp;
        let vpp = self.spp - self.sp * mp;
        let vtw = self.stw - self.st * mw;
        let vpw = self.spw - self.sp * mw;
        let det = vtt * vpp - vtp * vtp;
        // (NaN fails the comparison too.)
        if !(det > 1e-13 * vtt * vpp) {
            return None;
        }
        let inv = 1.0 / det;
        Some(((vpp * vtw - vtp * vpw) * inv, (vtt * vpw - vtp * vtw) * inv))
    }
}

/// One accumulator: the sums of the samples since its first, minus those that left.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct Accumulator {
    pub(super) sums: Sums,
    /// Time of its first sample (the anchor of `tau`).
    pub(super) anchor: f64,
    /// `w` of its first sample.
    pub(super) w_ref: f64,
    /// `e^(-B tau)` at the newest sample.
    pub(super) e: f64,
    /// Index (since the restart) of its first sample.
    pub(super) first: u64,
    pub(super) active: bool,
    /// Its own zero-state response `z` (position, velocity) since its first sample: bounded by
    /// the motion over two spans, and an outlier in the input leaves with the accumulator.
    pub(super) zp: f64,
    pub(super) zv: f64,
}

impl Accumulator {
    /// Start at sample `index` (time `t`, position `y`): `z` is 0 there, so `w = y`.
    pub(super) fn start(&mut self, index: u64, t: f64, y: f64) {
        *self = Accumulator {
            sums: Sums::default(),
            anchor: t,
            w_ref: y,
            e: 1.0,
            first: index,
            active: true,
            zp: 0.0,
            zv: 0.0,
        };
    }
}

/// One sample in a [`crate::WindowObserver`]'s ring (72 bytes): the storage a caller
/// provides for a no-heap observer, e.g. `[WindowSlot::default(); 220]` for a 0.1 s window at
/// 1 kHz (see [`crate::FiniteMemoryConfig::capacity`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WindowSlot {
    /// Time and position, relative to the first sample since the (re)start.
    pub(super) t: f64,
    pub(super) y: f64,
    /// Raw input and the direction its switch-model shift used (for a replay).
    pub(super) u: f64,
    pub(super) dir: f64,
    /// `w = y - z(t)` in each accumulator (the queue: `w[0]` in the back's response, then
    /// the front's term).
    pub(super) w: [f64; 2],
    /// `e^(-B h)` of the step ending here.
    pub(super) f: f64,
    /// `e^(-B tau)` in each accumulator (the queue: `e[0]` is `E` from the back's first
    /// sample; `w[1]`, `f`, `e[1]` of every third front sample and the next two hold the
    /// front's suffix sums, see `window.rs`).
    pub(super) e: [f64; 2],
}

/// The three estimates at the newest sample: velocity, acceleration, constant disturbance.
pub(crate) type Outputs = [f64; 3];
