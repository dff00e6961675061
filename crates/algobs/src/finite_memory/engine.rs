//! The engine of the causal finite-memory estimate: the ring, the zero-state response, the two
//! accumulators, the uniform fast path, the queue for long windows (`engine/queue.rs`; the
//! derivation is in `window.rs`).

// `!(x > y)` is meant: it is true for NaN as well.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::psi::Psi;
use super::sums::{
    Accumulator, Outputs, WindowSlot, MIN_SAMPLES, QUEUE_MAX_BT, SLIDING_MAX_BT, SPAN_SLACK,
    STEP_TOLERANCE, UNIFORM_TOLERANCE,
};
pub(crate) use super::uniform::Uniform;
use crate::estimator::InputModel;
use crate::phi::phi_0123;
use queue::Queue;

/// The finite-memory estimator on actual time stamps (see the module documentation). Inputs
/// enter as the effective input (after the friction-switch model's shift, done by the caller)
/// together with the direction that shift used, so that a replay can redo it.
#[derive(Clone, Debug)]
pub(crate) struct TimeWindow<S> {
    a: f64,
    b: f64,
    model: InputModel,
    /// `mu / A`: the switch model's shift of the input per unit of direction.
    coulomb_over_a: f64,
    /// `T (1 + slack)` and `T (1 - slack)`; the start-up span (with the slack) from which
    /// estimates are reported, at most `span_ready`.
    span_keep: f64,
    span_ready: f64,
    span_report: f64,
    /// `psi` and `psi'` (their series for small `B T`, else the closed form).
    psi: Psi,
    sliding: bool,
    cap: usize,
    // The step model in use: its step, `F_01 = h phi1`, `F_11 = e^(-B h)`, `G0`, `G1`.
    h: f64,
    f01: f64,
    f11: f64,
    /// Derivatives of `F_01`, `F_11`, `G0`, `G1` with respect to the step, for the first-order
    /// correction of a shared model (`d/dh [h^k phi_k(B h)] = h^(k-1) phi_(k-1)(B h)`).
    df: [f64; 2],
    dg0: [f64; 2],
    dg1: [f64; 2],
    g0: [f64; 2],
    g1: [f64; 2],
    /// The ring of the window's samples (its length is the capacity).
    ring: S,
    head_slot: usize,
    tail_slot: usize,
    /// Samples since the (re)start, and the index of the window's oldest.
    count: u64,
    tail: u64,
    t_base: f64,
    y_base: f64,
    last_t: f64,
    /// Time of the first sample of the current filling (the start, or the first sample after
    /// a step longer than the window).
    t_fill: f64,
    u_prev: f64,
    acc: [Accumulator; 2],
    serving: usize,
    shortened: u64,
    /// Windows ending at or before this time (relative, as `last_t`) lack a sample that was
    /// pushed out early for room: they are not reported.
    short_until: f64,
    /// Estimates since the (re)start.
    estimates: u64,
    /// The uniform fast path (see the module docs): the kernels' sliding form at the nominal
    /// step, its state, that step and the kernels' sample count.
    uniform: Option<Uniform>,
    /// Index of the newest sample whose step was off the nominal one (or that started a fill).
    last_irregular: u64,
    /// Whether the accumulators are kept up to date (off while the fast path serves).
    live: bool,
    /// The queue that slides the sums where the accumulators cannot (`B T > SLIDING_MAX_BT`),
    /// and whether it serves.
    queue: Queue,
    queue_on: bool,
}

impl<S: AsRef<[WindowSlot]> + AsMut<[WindowSlot]>> TimeWindow<S> {
    /// An estimator for the model `(a, b)`, window `window` (s), reporting from `startup` (s,
    /// at most the window) on, holding at most `cap` samples.
    pub(crate) fn new(
        a: f64,
        b: f64,
        (window, startup): (f64, f64),
        model: InputModel,
        coulomb_over_a: f64,
        ring: S,
    ) -> Self {
        let cap = ring.as_ref().len();
        let bt = b * window;

        Self {
            a,
            b,
            model,
            coulomb_over_a,
            span_keep: window * (1.0 + SPAN_SLACK),
            span_ready: window * (1.0 - SPAN_SLACK),
            span_report: startup.min(window) * (1.0 - SPAN_SLACK),
            psi: Psi::new(b, window),
            sliding: bt <= SLIDING_MAX_BT,
            cap,
            h: f64::NAN,
            f01: 0.0,
            f11: 1.0,
            df: [0.0; 2],
            dg0: [0.0; 2],
            dg1: [0.0; 2],
            g0: [0.0; 2],
            g1: [0.0; 2],
            ring,
            head_slot: 0,
            tail_slot: 0,
            count: 0,
            tail: 0,
            t_base: 0.0,
            y_base: 0.0,
            last_t: 0.0,
            t_fill: 0.0,
            u_prev: 0.0,
            acc: [Accumulator::default(); 2],
            serving: 0,
            shortened: 0,
            short_until: f64::NEG_INFINITY,
            estimates: 0,
            uniform: None,
            last_irregular: 0,
            live: true,
            queue: Queue::default(),
            queue_on: bt > SLIDING_MAX_BT && bt <= QUEUE_MAX_BT,
        }
    }

    /// Forget everything: the next sample starts afresh.
    pub(crate) fn reset(&mut self) {
        self.count = 0;
        self.tail = 0;
        self.head_slot = 0;
        self.tail_slot = 0;
        self.acc = [Accumulator::default(); 2];
        self.serving = 0;
        self.estimates = 0;
        self.short_until = f64::NEG_INFINITY;
        self.last_irregular = 0;
        self.live = true;
        // (A fresh step model too: what comes after a reset depends on nothing before it.)
        self.h = f64::NAN;
        if let Some(fast) = &mut self.uniform {
            fast.reset();
        }
    }

    /// Estimates since the (re)start.
    pub(crate) fn estimates(&self) -> u64 {
        self.estimates
    }

    /// Serve uniform windows of `fast.samples()` samples at `fast.step()` by the kernels' sliding
    /// form (when the ring can hold such a window, and the sums slide).
    #[cfg(feature = "alloc")]
    pub(crate) fn with_uniform(mut self, fast: Uniform) -> Self {
        if self.sliding && fast.samples() < self.cap {
            self.uniform = Some(fast);
        }
        self
    }

    /// Whether the latest estimate came from the uniform fast path.
    pub(crate) fn serves_uniform(&self) -> bool {
        !self.live
    }

    /// Whether the sums slide, by the accumulators or the queue (else the window is re-summed
    /// at every sample).
    pub(crate) fn is_sliding(&self) -> bool {
        self.sliding || self.queue_on
    }

    /// Re-sum the window at every sample (the reference computation).
    pub(crate) fn force_direct(&mut self) {
        if !self.live && self.count > 0 {
            // (The fast path left `w` and the response behind.)
            self.rebuild();
        }
        if self.queue_on && self.count > 0 {
            // (Its front and back have `w` in two responses; checkpoints in place of `f`.)
            self.rescan_response();
        }
        self.sliding = false;
        self.queue_on = false;
        self.uniform = None;
        self.live = true;
    }

    /// Samples that left the window early because it was full (see the module docs).
    pub(crate) fn shortened(&self) -> u64 {
        self.shortened
    }

    /// Samples in the current window.
    pub(crate) fn len(&self) -> usize {
        if self.count == 0 {
            0
        } else {
            (self.count - self.tail) as usize
        }
    }

    /// Set every stored direction of the window that is 0 to `d` (the friction-switch model's
    /// start-up backfill) and estimate the window again from scratch (the response `z` afresh
    /// from its oldest sample: what left the window before only changes the free motion, which
    /// the regression absorbs); the fast path starts afresh. `None` when there is no estimate.
    #[cold]
    #[inline(never)]
    pub(crate) fn backfill_direction(&mut self, d: f64, threshold: f64) -> Option<Outputs> {
        if self.len() < MIN_SAMPLES {
            return None;
        }
        self.directions_from_fit(d, threshold);
        if let Some(fast) = &mut self.uniform {
            fast.reset();
        }
        self.last_irregular = self.count - 1;
        self.rebuild();
        let newest = self.ring.as_ref()[if self.head_slot == 0 {
            self.cap - 1
        } else {
            self.head_slot - 1
        }];
        let u_eff = newest.u - self.coulomb_over_a * newest.dir;
        self.estimates -= 1; // (the estimate being replaced)
        self.general_output(newest.t, u_eff)
    }

    /// Set the step model for a step `h` (every sample on an uneven grid: kept lean).
    fn set_step(&mut self, h: f64) {
        // StepModel's F and G (phi.rs), without its inverse.
        let [e, p1, p2, p3] = phi_0123(self.b * h);
        let ah = self.a * h;
        self.h = h;
        self.f01 = h * p1;
        self.f11 = e;
        self.g0 = [ah * h * p2, ah * p1];
        self.g1 = [ah * h * p3, ah * p2];
        // d F01/dh = e^(-B h), d F11/dh = -B e^(-B h), d G0/dh = A (h phi1, e^(-B h)),
        // d G1/dh = A (h (phi2 - phi3), phi1 - phi2) (from d/dh [h^k phi_k] = h^(k-1) phi_(k-1)
        // with G1 = A (h^3 phi3, h^2 phi2)/h).
        self.df = [e, -self.b * e];
        self.dg0 = [ah * p1, self.a * e];
        self.dg1 = [ah * (p2 - p3), self.a * (p1 - p2)];
    }

    /// Feed one sample (absolute time and position, raw input, the direction its switch-model
    /// shift uses). `None`: rejected (time not increasing; state unchanged) or not ready.
    #[inline(always)]
    pub(crate) fn push(&mut self, t: f64, y: f64, u: f64, dir: f64) -> Option<Outputs> {
        if self.count == 0 {
            self.t_base = t;
            self.y_base = y;
        } else if !(t - self.t_base > self.last_t) {
            return None;
        }
        self.push_relative(t - self.t_base, y - self.y_base, u, dir)
    }

    #[inline(always)]
    fn push_relative(&mut self, t: f64, y: f64, u: f64, dir: f64) -> Option<Outputs> {
        let u_eff = u - self.coulomb_over_a * dir;
        if self.queue_on {
            return self.push_queue(t, y, u, dir, u_eff);
        }
        if !self.live {
            if let Some(out) = self.push_fast(t, y, u, dir, u_eff) {
                return out;
            }
        }
        let index = self.count;
        let f = if index == 0 {
            1.0
        } else {
            let h = t - self.last_t;
            if let Some(fast) = &mut self.uniform {
                if !((h - fast.step()).abs() <= UNIFORM_TOLERANCE * fast.step()) {
                    self.last_irregular = index;
                    fast.reset();
                }
            }
            if self.live {
                self.advance_responses(h, u_eff)
            } else {
                // (While the fast path serves, the responses and `w` wait for a rebuild.)
                0.0
            }
        };
        self.last_t = t;
        self.u_prev = u_eff;
        // Samples leaving the window: older than the span, or pushed out when it is full.
        let keep_from = t - self.span_keep;
        while self.tail < index {
            let ts = self.tail_slot;
            let old = self.ring.as_ref()[ts];
            let late = old.t < keep_from;
            if !late && ((index - self.tail) as usize) < self.cap {
                break;
            }
            if !late {
                // (Every window that should still hold it is short: none is reported.)
                self.shortened += 1;
                self.short_until = self.short_until.max(old.t + self.span_keep);
            }
            if self.sliding && self.live {
                for j in 0..2 {
                    let acc = self.acc[j];
                    if acc.active && self.tail >= acc.first {
                        let tau = old.t - acc.anchor;
                        let psi = self.psi.value(tau, old.e[j]);
                        self.acc[j].sums.sub(tau, psi, old.w[j] - acc.w_ref);
                    }
                }
            }
            self.tail += 1;
            self.tail_slot = if ts + 1 == self.cap { 0 } else { ts + 1 };
        }
        if index == 0 || self.tail == index {
            // The start, or a step longer than the window emptied it: it fills afresh, like
            // a restart, with fresh accumulators (awake again if the fast path served).
            self.t_fill = t;
            self.live = true;
            self.acc[0].start(index, t, y);
            self.acc[1].active = false;
            self.serving = 0;
            self.last_irregular = index;
            if let Some(fast) = &mut self.uniform {
                fast.reset();
            }
        }
        let ready = t - self.t_fill >= self.span_ready;
        // Roles: the first accumulator starts with the run and serves from the first estimate;
        // the other starts then and takes over once the window holds nothing older than its
        // first sample, when the first starts afresh; and so on. (Also without sliding sums:
        // each accumulator's response `z` is what makes `w`.)
        if index > 0 && self.live && ready {
            let filler = 1 - self.serving;
            if !self.acc[filler].active {
                self.acc[filler].start(index, t, y);
            } else if self.tail >= self.acc[filler].first {
                let old = self.serving;
                self.serving = filler;
                self.acc[old].start(index, t, y);
            }
        }
        let hs = self.head_slot;
        // The fast path's leaving sample is the one `samples` back (still in its slot).
        let fast_out = match &mut self.uniform {
            Some(fast) => {
                let back_slot = if hs >= fast.samples() {
                    hs - fast.samples()
                } else {
                    hs + self.cap - fast.samples()
                };
                let back = self.ring.as_ref()[back_slot];
                let leaving = (back.y, back.u - self.coulomb_over_a * back.dir);
                fast.update(y, u_eff, leaving)
            }
            None => None,
        };
        let mut slot = WindowSlot {
            t,
            y,
            u,
            dir,
            w: [0.0; 2],
            f,
            e: [0.0; 2],
        };
        if self.live {
            for j in 0..2 {
                let acc = self.acc[j];
                if acc.active {
                    let w = y - acc.zp;
                    slot.w[j] = w;
                    if self.sliding {
                        let e = if acc.first == index { 1.0 } else { acc.e * f };
                        self.acc[j].e = e;
                        slot.e[j] = e;
                        let tau = t - acc.anchor;
                        let psi = self.psi.value(tau, e);
                        self.acc[j].sums.add(tau, psi, w - acc.w_ref);
                    }
                }
            }
        }
        self.ring.as_mut()[hs] = slot;
        self.head_slot = if hs + 1 == self.cap { 0 } else { hs + 1 };
        self.count = index + 1;
        if !(t - self.t_fill >= self.span_report)
            || self.len() < MIN_SAMPLES
            || t <= self.short_until
        {
            return None;
        }
        if let (Some(out), Some(fast)) = (fast_out, &self.uniform) {
            if self.last_irregular <= self.tail
                && self.len() == fast.samples()
                && fast.spans(
                    self.ring.as_ref()[self.tail_slot].t,
                    t,
                    self.t_base.abs() + t,
                )
            {
                // A uniform window at the nominal step: the kernels' sliding form serves, and
                // the accumulators rest until the grid is uneven again.
                self.live = false;
                self.estimates += 1;
                return Some(out);
            }
        }
        if !self.live {
            self.rebuild();
        }
        self.general_output(t, u_eff)
    }

    /// The estimates at the newest sample (time `t`, effective input `u_eff`) from the
    /// accumulators (or the window re-summed).
    #[inline(always)]
    fn general_output(&mut self, t: f64, u_eff: f64) -> Option<Outputs> {
        if self.queue_on {
            return self.queue_output(t, u_eff);
        }
        let (sums, tau_k, e_k) = if self.sliding {
            let acc = &self.acc[self.serving];
            (acc.sums, t - acc.anchor, acc.e)
        } else {
            self.direct_sums()
        };
        let (b1, b2) = sums.solve()?;
        let p1 = self.psi.prime(tau_k, e_k);
        let velocity = self.acc[self.serving].zv + b1 + b2 * p1;
        let constant = -(b2 + self.b * b1);
        let acceleration = self.a * u_eff - self.b * velocity - constant;
        self.estimates += 1;
        Some([velocity, acceleration, constant])
    }

    /// The fast path's sample: a step at the nominal one while the fast path serves. Only the
    /// ring's raw values and the kernels' sliding form are kept up; `false` (nothing changed)
    /// when the step is off the nominal one. When the window is no longer one the fast path
    /// can serve, the accumulators are rebuilt and answer.
    #[inline(always)]
    fn push_fast(
        &mut self,
        t: f64,
        y: f64,
        u: f64,
        dir: f64,
        u_eff: f64,
    ) -> Option<Option<Outputs>> {
        let fast = self.uniform.as_mut()?;
        let h = t - self.last_t;
        if !((h - fast.step()).abs() <= UNIFORM_TOLERANCE * fast.step()) {
            return None;
        }
        let index = self.count;
        self.last_t = t;
        self.u_prev = u_eff;
        let keep_from = t - self.span_keep;
        // (The ring holds more than a uniform window: none is pushed out for room.)
        while self.tail < index && self.ring.as_ref()[self.tail_slot].t < keep_from {
            self.tail += 1;
            self.tail_slot = if self.tail_slot + 1 == self.cap {
                0
            } else {
                self.tail_slot + 1
            };
        }
        let hs = self.head_slot;
        let back_slot = if hs >= fast.samples() {
            hs - fast.samples()
        } else {
            hs + self.cap - fast.samples()
        };
        let back = &self.ring.as_ref()[back_slot];
        let leaving = (back.y, back.u - self.coulomb_over_a * back.dir);
        let out = fast.update(y, u_eff, leaving);
        let slot = &mut self.ring.as_mut()[hs];
        slot.t = t;
        slot.y = y;
        slot.u = u;
        slot.dir = dir;
        self.head_slot = if hs + 1 == self.cap { 0 } else { hs + 1 };
        self.count = index + 1;
        if let Some(out) = out {
            if self.last_irregular <= self.tail
                && (index + 1 - self.tail) as usize == fast.samples()
                && fast.spans(
                    self.ring.as_ref()[self.tail_slot].t,
                    t,
                    self.t_base.abs() + t,
                )
            {
                self.estimates += 1;
                return Some(Some(out));
            }
        }
        // No longer a window the fast path can serve: the accumulators take over (and, like
        // the general path, answer only for a window that spans the span and holds enough).
        self.rebuild();
        if t - self.t_fill < self.span_report || self.len() < MIN_SAMPLES {
            return Some(None);
        }
        Some(self.general_output(t, u_eff))
    }

    /// The model over a step `h`: `(F_01, F_11)` and the input's effect (the exact sampled
    /// model of phi.rs, `StepModel::input_effect`), the step model set for `h` when it moved
    /// by more than the tolerance.
    #[inline(always)]
    pub(super) fn step_input(&mut self, h: f64, u_eff: f64) -> [f64; 4] {
        // (NaN in `self.h` fails the comparison: the first step sets the model.)
        if !((h - self.h).abs() <= STEP_TOLERANCE * self.h) {
            self.set_step(h);
        }
        // A model shared by steps within the tolerance, corrected to first order in the
        // difference (what is left is of the order of its square: 1e-14 of a step).
        let d = h - self.h;
        let (f01, f11) = (self.f01 + d * self.df[0], self.f11 + d * self.df[1]);
        let g0 = [self.g0[0] + d * self.dg0[0], self.g0[1] + d * self.dg0[1]];
        let (wp, wv) = match self.model {
            InputModel::ZeroOrderHold => (g0[0] * u_eff, g0[1] * u_eff),
            InputModel::Smooth => {
                let g1 = [self.g1[0] + d * self.dg1[0], self.g1[1] + d * self.dg1[1]];
                (
                    (g0[0] - g1[0]) * self.u_prev + g1[0] * u_eff,
                    (g0[1] - g1[1]) * self.u_prev + g1[1] * u_eff,
                )
            }
        };
        [f01, f11, wp, wv]
    }

    /// Every active accumulator's zero-state response over a step `h` to the input `u_eff`;
    /// returns the step's `e^(-B h)`.
    #[inline(always)]
    fn advance_responses(&mut self, h: f64, u_eff: f64) -> f64 {
        let [f01, f11, wp, wv] = self.step_input(h, u_eff);
        for acc in self.acc.iter_mut().filter(|a| a.active) {
            let zv = acc.zv;
            acc.zp += f01 * zv + wp;
            acc.zv = f11 * zv + wv;
        }
        f11
    }
}

mod backfill;
#[cfg(feature = "alloc")]
mod grow;
mod queue;
mod rescan;

#[cfg(test)]
#[path = "engine_tests.rs"]
mod tests;
