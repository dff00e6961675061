//! The window summed afresh from the ring: the rebuild after the fast path, the reference
//! computation, and the bound from the time stamps alone.

use super::TimeWindow;
use crate::finite_memory::sums::{Sums, WindowSlot, MIN_SAMPLES};

impl<S: AsRef<[WindowSlot]> + AsMut<[WindowSlot]>> TimeWindow<S> {
    /// Take the accumulators up again after the fast path served (or after the stored
    /// directions changed): the window's sums from scratch into the first, anchored at the
    /// window's oldest sample (it serves; the other starts at the next estimate, as after a
    /// fill). The queue rebuilds its own way.
    #[cold]
    #[inline(never)]
    pub(super) fn rebuild(&mut self) {
        if self.queue_on {
            return self.queue_rebuild();
        }
        // The response `z` afresh from the window's oldest sample (a response from another
        // start differs by a free motion, which the regression absorbs), then `w` and the
        // sums, anchored there.
        let (_, e) = self.rescan(|s, tau, dw, e| {
            let psi = s.psi.value(tau, e);
            s.acc[0].sums.add(tau, psi, dw);
        });
        self.acc[0].e = e;
        self.live = true;
    }

    /// The response `z` afresh from the window's oldest sample through the newest (the first
    /// accumulator restarts there, the second stops), with `w`, `e^(-B h)` and `E` from the
    /// oldest in every slot; `visit(self, tau, w - w_0, E)` after each sample's slot, `tau` and
    /// `w - w_0` relative to the oldest. Returns the newest's time and `E`.
    pub(super) fn rescan(&mut self, mut visit: impl FnMut(&mut Self, f64, f64, f64)) -> (f64, f64) {
        let mut i = self.tail_slot;
        let first = self.ring.as_ref()[i];
        self.acc[0].start(self.tail, first.t, first.y);
        self.acc[1].active = false;
        self.serving = 0;
        let (mut prev_t, mut e) = (first.t, 1.0);
        for j in 0..self.len() {
            let WindowSlot { t, y, u, dir, .. } = self.ring.as_ref()[i];
            let u_eff = u - self.coulomb_over_a * dir;
            let f = if j == 0 {
                1.0
            } else {
                let [f01, f11, wp, wv] = self.step_input(t - prev_t, u_eff);
                let acc = &mut self.acc[0];
                let zv = acc.zv;
                acc.zp += f01 * zv + wp;
                acc.zv = f11 * zv + wv;
                e *= f11;
                f11
            };
            self.u_prev = u_eff;
            prev_t = t;
            let w = y - self.acc[0].zp;
            let slot = &mut self.ring.as_mut()[i];
            slot.w[0] = w;
            slot.f = f;
            slot.e[0] = e;
            visit(self, t - first.t, w - first.y, e);
            i = if i + 1 == self.cap { 0 } else { i + 1 };
        }
        (prev_t, e)
    }

    /// The window's sums from scratch, anchored at its oldest sample, with `tau` and
    /// `e^(-B tau)` at the newest.
    pub(super) fn direct_sums(&self) -> (Sums, f64, f64) {
        let mut s = Sums::default();
        let mut i = self.tail_slot;
        let k = self.serving;
        let (anchor, w_ref) = (self.ring.as_ref()[i].t, self.ring.as_ref()[i].w[k]);
        let mut e = 1.0;
        let mut tau = 0.0;
        for j in 0..self.len() {
            let slot = &self.ring.as_ref()[i];
            if j > 0 {
                e *= slot.f;
            }
            tau = slot.t - anchor;
            s.add(tau, self.psi.value(tau, e), slot.w[k] - w_ref);
            i = if i + 1 == self.cap { 0 } else { i + 1 };
        }
        (s, tau, e)
    }

    /// For the newest estimate, `sqrt(g' V^-1 g)` for velocity, acceleration and constant
    /// disturbance (times the noise's standard deviation: the Cramer-Rao bound of the window on
    /// its own time stamps, which the estimate attains); `None` when there is no estimate.
    pub(crate) fn bound_factors(&self) -> Option<[f64; 3]> {
        if self.count == 0
            || self.last_t - self.t_fill < self.span_report
            || self.len() < MIN_SAMPLES
            || self.last_t <= self.short_until
        {
            return None;
        }
        let (sums, tau_k, e_k) = if self.sliding && self.live {
            let acc = &self.acc[self.serving];
            (acc.sums, self.last_t - acc.anchor, acc.e)
        } else if self.queue_on {
            self.queue_sums(self.last_t)
        } else {
            // From the time stamps alone (the Gram matrix does not depend on the positions).
            let mut s = Sums::default();
            let mut i = self.tail_slot;
            let anchor = self.ring.as_ref()[i].t;
            let (mut tau, mut e) = (0.0, 1.0);
            for _ in 0..self.len() {
                tau = self.ring.as_ref()[i].t - anchor;
                e = libm::exp(-self.b * tau);
                s.add(tau, self.psi.value(tau, e), 0.0);
                i = if i + 1 == self.cap { 0 } else { i + 1 };
            }
            (s, tau, e)
        };
        let ([vtt, vtp, vpp], det) = sums.gram();
        if !(det > 0.0) {
            return None;
        }
        let b = self.b;
        let quad = |g0: f64, g1: f64| (g0 * g0 * vpp - 2.0 * g0 * g1 * vtp + g1 * g1 * vtt) / det;
        let out = if self.queue_on {
            // (The queue's second column is `E`: velocity `b1 - B E b2`, acceleration
            // `B^2 E b2` beside the response, `Gamma = -B b1`.)
            [quad(1.0, -b * e_k), quad(0.0, b * b * e_k), quad(b, 0.0)]
        } else {
            let p1 = self.psi.prime(tau_k, e_k);
            [quad(1.0, p1), quad(0.0, e_k), quad(b, 1.0)]
        };
        // (A variance that rounding made negative or NaN: no bound, rather than 0.)
        if !out.iter().all(|v| *v >= 0.0 && v.is_finite()) {
            return None;
        }
        Some(out.map(libm::sqrt))
    }
}
