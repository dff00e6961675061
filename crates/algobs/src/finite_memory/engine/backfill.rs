//! The friction switch's directions in the first window since a (re)start, from its fit.
//!
//! The samples of the first window were stored with direction 0 (nothing was estimated yet).
//! The window's fit gives the whole trajectory over it, not only its end: with the response
//! `z` from the window's oldest sample and `tau` from there, the velocity at each sample is
//! `theta'(t_i) = z'(t_i) + b1 + b2 psi'(tau_i)` (`window.rs`). So each sample's direction is
//! that velocity's, and a window that holds a reversal before its first estimate gets the
//! directions on both sides of it (one direction for all, the first estimate's, would bias the
//! window until it has left). Where the fit's velocity is within the direction threshold, the
//! first estimate's direction stays (a start from rest that breaks away at once moves with the
//! friction of its direction). Two passes: the directions from the first estimate's
//! direction, then from the fit with those.

use super::TimeWindow;
use crate::finite_memory::sums::{Sums, WindowSlot, MIN_SAMPLES};
use crate::finite_memory::window::direction_of;

/// Fits of the first window that set its directions.
const PASSES: usize = 2;

impl<S: AsRef<[WindowSlot]> + AsMut<[WindowSlot]>> TimeWindow<S> {
    /// Set every stored direction of the window from the fit (see the module docs), starting
    /// from `d` where none is known; `threshold` is the direction threshold.
    pub(super) fn directions_from_fit(&mut self, d: f64, threshold: f64) {
        if self.len() < MIN_SAMPLES {
            return;
        }
        let mut i = self.tail_slot;
        for _ in 0..self.len() {
            let slot = &mut self.ring.as_mut()[i];
            if slot.dir == 0.0 {
                slot.dir = d;
            }
            i = if i + 1 == self.cap { 0 } else { i + 1 };
        }
        for _ in 0..PASSES {
            let Some((b1, b2)) = self.walk(None).solve() else {
                return;
            };
            self.walk(Some((b1, b2, threshold)));
        }
    }

    /// One walk over the window from its oldest sample with the stored directions: the
    /// response `z`, and the sums of the regression anchored there; with a fit `(b1, b2)`
    /// and a threshold, each sample's direction set to that of its velocity by the fit (the
    /// response still computed with the directions the fit used).
    fn walk(&mut self, fit: Option<(f64, f64, f64)>) -> Sums {
        let mut sums = Sums::default();
        let mut i = self.tail_slot;
        let first = self.ring.as_ref()[i];
        let (mut zp, mut zv, mut e, mut prev_t) = (0.0, 0.0, 1.0, first.t);
        let mut u_prev = first.u - self.coulomb_over_a * first.dir;
        for j in 0..self.len() {
            let WindowSlot { t, y, u, dir, .. } = self.ring.as_ref()[i];
            let u_eff = u - self.coulomb_over_a * dir;
            if j > 0 {
                self.u_prev = u_prev;
                let [f01, f11, wp, wv] = self.step_input(t - prev_t, u_eff);
                zp += f01 * zv + wp;
                zv = f11 * zv + wv;
                e *= f11;
            }
            u_prev = u_eff;
            prev_t = t;
            let tau = t - first.t;
            sums.add(tau, self.psi.value(tau, e), (y - zp) - first.y);
            if let Some((b1, b2, threshold)) = fit {
                // (Where the fit's velocity is within the threshold, the direction stays:
                // the first estimate's, as for a start at rest that breaks away.)
                let v = zv + b1 + b2 * self.psi.prime(tau, e);
                let d = direction_of(v, threshold);
                if d != 0.0 {
                    self.ring.as_mut()[i].dir = d;
                }
            }
            i = if i + 1 == self.cap { 0 } else { i + 1 };
        }
        sums
    }
}
