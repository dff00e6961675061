//! The window's sums where `B T > SLIDING_MAX_BT`: a queue of a front and a back, amortised
//! O(1) per sample and free of subtraction (derivation in `window.rs`, "The queue").

use super::TimeWindow;
use crate::finite_memory::sums::{Outputs, Sums, WindowSlot, MIN_SAMPLES};

/// The queue's state (the zero-state response `z` is the first accumulator's, its reference
/// `w` the accumulator's `w_ref`): the front is the window's samples from its oldest up to
/// `front_end` (excluded), with their suffix sums at every third sample in the ring; the back
/// is the samples from `front_end` on, summed relative to the first of them.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct Queue {
    /// Whether the window's sums come from the queue.
    pub(super) on: bool,
    /// Index of the back's first sample.
    pub(super) front_end: u64,
    /// The back's sums: `tau` from its first sample, `w` relative to the response's reference.
    back: Sums,
    /// Time of the back's first sample, and `e^(-B tau)` at the newest.
    back_t: f64,
    back_e: f64,
}

impl Queue {
    pub(super) fn new(on: bool) -> Self {
        Self {
            on,
            ..Self::default()
        }
    }

    /// A back of one sample (index `index`, time `t`, `w` relative to the reference `w`).
    fn start_back(&mut self, index: u64, t: f64, w: f64) {
        self.front_end = index;
        self.back = Sums {
            n: 1.0,
            sw: w,
            ..Sums::default()
        };
        self.back_t = t;
        self.back_e = 1.0;
    }
}

/// The next and the previous slot of a ring of `cap` slots.
#[inline(always)]
fn next(i: usize, cap: usize) -> usize {
    if i + 1 == cap {
        0
    } else {
        i + 1
    }
}

#[inline(always)]
fn prev(i: usize, cap: usize) -> usize {
    if i == 0 {
        cap - 1
    } else {
        i - 1
    }
}

/// A checkpoint: a front sample's suffix sums (without their count) and `e^(-B d)`, `d` from it
/// to the back's first sample, in the spare fields (`w[1]`, `e`) of its slot `s` and the next
/// two.
#[inline(always)]
fn put_checkpoint(ring: &mut [WindowSlot], s: usize, sums: &Sums, g: f64) {
    let cap = ring.len();
    let v = [
        sums.st, sums.stt, sums.sp, sums.stp, sums.spp, sums.sw, sums.stw, sums.spw, g,
    ];
    let mut i = s;
    for k in 0..3 {
        let slot = &mut ring[i];
        slot.w[1] = v[3 * k];
        slot.e = [v[3 * k + 1], v[3 * k + 2]];
        i = next(i, cap);
    }
}

/// The checkpoint at slot `s` ([`put_checkpoint`]), its sums for `n` samples.
#[inline(always)]
fn get_checkpoint(ring: &[WindowSlot], s: usize, n: f64) -> (Sums, f64) {
    let cap = ring.len();
    let (a, b) = (next(s, cap), next(next(s, cap), cap));
    let (x, y, z) = (&ring[s], &ring[a], &ring[b]);
    let sums = Sums {
        n,
        st: x.w[1],
        stt: x.e[0],
        sp: x.e[1],
        stp: y.w[1],
        spp: y.e[0],
        sw: y.e[1],
        stw: z.w[1],
        spw: z.e[0],
    };
    (sums, z.e[1])
}

impl<S: AsRef<[WindowSlot]> + AsMut<[WindowSlot]>> TimeWindow<S> {
    /// Feed one sample to the queue (time and position relative to the start, raw input and
    /// direction, effective input). `None`: not ready.
    #[inline(always)]
    pub(super) fn push_queue(
        &mut self,
        t: f64,
        y: f64,
        u: f64,
        dir: f64,
        u_eff: f64,
    ) -> Option<Outputs> {
        let index = self.count;
        let cap = self.cap;
        // Samples leaving the window: older than the span, or pushed out when it is full.
        let keep_from = t - self.span_keep;
        while self.tail < index {
            let late = self.ring.as_ref()[self.tail_slot].t < keep_from;
            if !late && ((index - self.tail) as usize) < cap {
                break;
            }
            if !late {
                self.shortened += 1;
            }
            self.tail += 1;
            self.tail_slot = next(self.tail_slot, cap);
        }
        let hs = self.head_slot;
        self.ring.as_mut()[hs] = WindowSlot {
            t,
            y,
            u,
            dir,
            w: [y, 0.0],
            f: 1.0,
            e: [0.0; 2],
        };
        self.head_slot = next(hs, cap);
        self.count = index + 1;
        if index == 0 || self.tail == index {
            // The start, or a step longer than the window emptied it: it fills afresh, the
            // response from this sample (where it is 0, so `w = y`).
            self.t_fill = t;
            self.last_irregular = index;
            self.acc[0].start(index, t, y);
            self.acc[1].active = false;
            self.serving = 0;
            self.queue.start_back(index, t, 0.0);
            self.last_t = t;
            self.u_prev = u_eff;
        } else if self.tail >= self.queue.front_end {
            // The front is empty (and samples of the back may have left too): the window
            // becomes the front.
            self.flip();
        } else {
            let [f01, f11, wp, wv] = self.step_input(t - self.last_t, u_eff);
            let z = &mut self.acc[0];
            let zv = z.zv;
            z.zp += f01 * zv + wp;
            z.zv = f11 * zv + wv;
            let (w, w_ref) = (y - z.zp, z.w_ref);
            self.last_t = t;
            self.u_prev = u_eff;
            let slot = &mut self.ring.as_mut()[hs];
            slot.w[0] = w;
            slot.f = f11;
            let q = &mut self.queue;
            q.back_e *= f11;
            let sigma = t - q.back_t;
            let psi = (q.back_e - 1.0 + self.b * sigma) * self.inv_b2;
            q.back.add(sigma, psi, w - w_ref);
        }
        if t - self.t_fill < self.span_ready || self.len() < MIN_SAMPLES {
            return None;
        }
        self.general_output(t, u_eff)
    }

    /// Make the whole window but its newest sample the front and that sample the back: the
    /// response `z` afresh from the window's oldest sample (a response from another start
    /// differs by a free motion, which the regression absorbs), `w` and the step factors in
    /// every slot, then the front's suffix sums from its last sample back to its oldest, kept
    /// at every third (O(N), once per window span).
    #[inline(never)]
    pub(super) fn flip(&mut self) {
        let cap = self.cap;
        let newest = self.count - 1;
        let mut i = self.tail_slot;
        let first = self.ring.as_ref()[i];
        self.acc[0].start(self.tail, first.t, first.y);
        self.acc[1].active = false;
        self.serving = 0;
        // Forward: the response, `w`, and each step's `e^(-B h)`, `psi'(h)` and `psi(h)`
        // (from the step model: accurate to rounding, as the suffix sums compound them
        // over the front), the last two in the spare fields until the backward pass.
        let mut prev_t = first.t;
        for j in self.tail..=newest {
            let WindowSlot { t, y, u, dir, .. } = self.ring.as_ref()[i];
            let u_eff = u - self.coulomb_over_a * dir;
            let (f, p, q) = if j == self.tail {
                (1.0, 0.0, 0.0)
            } else {
                let h = t - prev_t;
                let [f01, f11, wp, wv] = self.step_input(h, u_eff);
                let z = &mut self.acc[0];
                let zv = z.zv;
                z.zp += f01 * zv + wp;
                z.zv = f11 * zv + wv;
                (f11, f01, self.step_psi(h))
            };
            self.u_prev = u_eff;
            prev_t = t;
            let zp = self.acc[0].zp;
            let slot = &mut self.ring.as_mut()[i];
            slot.w = [y - zp, p];
            slot.f = f;
            slot.e[0] = q;
            i = next(i, cap);
        }
        self.last_t = prev_t;
        let r = self.acc[0].w_ref;
        // Backward over the front: `sums` holds the samples from `j` to the front's end
        // relative to `j`, `g = e^(-B (t_b - t_j))` with `t_b` the back's first sample.
        let ring = self.ring.as_mut();
        let xs = prev(i, cap);
        let x = ring[xs];
        let (mut t_next, mut f_next, mut p_next, mut q_next) = (x.t, x.f, x.w[1], x.e[0]);
        let mut sums = Sums::default();
        let mut g = 1.0;
        let mut s = prev(xs, cap);
        let mut to_checkpoint = 3;
        for _ in self.tail..newest {
            let slot = ring[s];
            sums = sums.shifted(t_next - slot.t, f_next, p_next, q_next);
            sums.n += 1.0;
            sums.sw += slot.w[0] - r;
            g *= f_next;
            (t_next, f_next, p_next, q_next) = (slot.t, slot.f, slot.w[1], slot.e[0]);
            to_checkpoint -= 1;
            if to_checkpoint == 0 {
                put_checkpoint(ring, s, &sums, g);
                to_checkpoint = 3;
            }
            s = prev(s, cap);
        }
        self.queue.start_back(newest, x.t, x.w[0] - r);
    }

    /// `psi(h)` over a step `h` from the step model just set for it (`h^2 phi_2(-B h) =
    /// G0_0 / A`, corrected to first order like the model: `d psi / dh = psi'(h) = F_01`).
    #[inline(always)]
    fn step_psi(&self, h: f64) -> f64 {
        (self.g0[0] + (h - self.h) * self.dg0[0]) / self.a
    }

    /// The window's sums relative to its oldest sample, with `tau` and `e^(-B tau)` at the
    /// newest (time `t_new`): the suffix sums of the front from the oldest's next checkpoint,
    /// the back shifted to that checkpoint, and the (at most two) samples before it, one step
    /// at a time.
    #[inline(never)]
    pub(super) fn queue_sums(&self, t_new: f64) -> (Sums, f64, f64) {
        let q = &self.queue;
        let ring = self.ring.as_ref();
        let (tail, fe) = (self.tail, q.front_end);
        if tail >= fe {
            return (q.back, t_new - q.back_t, q.back_e);
        }
        let (b, inv_b, inv_b2) = (self.b, self.inv_b, self.inv_b2);
        // Samples before the checkpoint (or before the back's first sample).
        let k = (fe - tail) % 3;
        let mut s = self.tail_slot + k as usize;
        if s >= self.cap {
            s -= self.cap;
        }
        let (mut sums, mut g) = if tail + k < fe {
            let (front, gc) = get_checkpoint(ring, s, (fe - tail - k) as f64);
            let d = q.back_t - ring[s].t;
            let back = q
                .back
                .shifted(d, gc, (1.0 - gc) * inv_b, (gc - 1.0 + b * d) * inv_b2);
            (front.merged(&back), gc)
        } else {
            (q.back, 1.0)
        };
        let r = self.acc[0].w_ref;
        let (mut t_next, mut f_next) = (ring[s].t, ring[s].f);
        for _ in 0..k {
            s = prev(s, self.cap);
            let slot = &ring[s];
            let h = t_next - slot.t;
            sums = sums.shifted(
                h,
                f_next,
                (1.0 - f_next) * inv_b,
                (f_next - 1.0 + b * h) * inv_b2,
            );
            sums.n += 1.0;
            sums.sw += slot.w[0] - r;
            g *= f_next;
            (t_next, f_next) = (slot.t, slot.f);
        }
        (sums, t_new - t_next, g * q.back_e)
    }
}
