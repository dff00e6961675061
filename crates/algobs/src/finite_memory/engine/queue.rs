//! The window's sums where `SLIDING_MAX_BT < B T <= QUEUE_MAX_BT`: a queue of a front and a
//! back in the basis `(1, tau, E)`, amortised O(1) per sample (derivation in `window.rs`,
//! "The queue").

use super::TimeWindow;
use crate::finite_memory::sums::{Outputs, Sums, WindowSlot, MIN_SAMPLES};

/// The queue's state. The window's sums are relative to the back's first sample `t_b`:
/// `tau = t - t_b`, `E = e^(-B tau)` (the second column, in the `Sums` fields of `psi`), `w`
/// in the front's response relative to its reference. The front is the window's samples from
/// its oldest up to `front_end` (excluded), its suffix sums at every third sample in the
/// ring; the back is the samples from `front_end` on. A back slot keeps its `w` in the back's
/// response (the first accumulator's, started at `t_b`) and its `E` (`e[0]`); the flip turns
/// them into the front's terms in place.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct Queue {
    /// Index of the back's first sample.
    pub(super) front_end: u64,
    /// The back's sums, `w` in the front's response (see `c0`).
    back: Sums,
    /// `t_b`, and `E` at the newest sample.
    back_t: f64,
    back_e: f64,
    /// The front's response less the back's is the free motion `zp + zv psi'(tau)` of the
    /// front's state at `t_b`: the front's `w` (relative to its reference) is the back's
    /// (relative to the first accumulator's `w_ref`) plus `c0 + (zv/B) E`; the front's
    /// velocity is the back's plus `zv E`.
    c0: f64,
    zv: f64,
}

impl Queue {
    /// A back of one sample (index `index`, time `t`, `w` relative to the back's reference
    /// `w`), the front's response less the back's being `(zp, zv)` at it (see the fields;
    /// `c0` here the back's reference `w` less the front's, less `zp`).
    fn start_back(&mut self, index: u64, t: f64, w: f64, [c0, zv]: [f64; 2], inv_b: f64) {
        self.front_end = index;
        (self.c0, self.zv) = (c0 - zv * inv_b, zv);
        let w = w + c0;
        self.back = Sums {
            n: 1.0,
            sp: 1.0,
            spp: 1.0,
            sw: w,
            spw: w,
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

/// A checkpoint: a front sample's suffix sums (without their count) in the fields `w[1]`, `f`,
/// `e[1]` of its slot `s` and the next two.
#[inline(always)]
fn put_checkpoint(ring: &mut [WindowSlot], s: usize, sums: &Sums) {
    let cap = ring.len();
    let (a, b) = (next(s, cap), next(next(s, cap), cap));
    (ring[s].w[1], ring[s].f, ring[s].e[1]) = (sums.st, sums.stt, sums.sp);
    (ring[a].w[1], ring[a].f, ring[a].e[1]) = (sums.stp, sums.spp, sums.sw);
    (ring[b].w[1], ring[b].f, ring[b].e[1]) = (sums.stw, sums.spw, 0.0);
}

/// The checkpoint at slot `s` ([`put_checkpoint`]), its sums for `n` samples.
#[inline(always)]
fn get_checkpoint(ring: &[WindowSlot], s: usize, n: f64) -> Sums {
    let cap = ring.len();
    let (a, b) = (next(s, cap), next(next(s, cap), cap));
    let (x, y, z) = (&ring[s], &ring[a], &ring[b]);
    Sums {
        n,
        st: x.w[1],
        stt: x.f,
        sp: x.e[1],
        stp: y.w[1],
        spp: y.f,
        sw: y.e[1],
        stw: z.w[1],
        spw: z.f,
    }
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
            let old_t = self.ring.as_ref()[self.tail_slot].t;
            let late = old_t < keep_from;
            if !late && ((index - self.tail) as usize) < cap {
                break;
            }
            if !late {
                // (Every window that should still hold it is short: none is reported.)
                self.shortened += 1;
                self.short_until = self.short_until.max(old_t + self.span_keep);
            }
            self.tail += 1;
            self.tail_slot = next(self.tail_slot, cap);
        }
        let hs = self.head_slot;
        self.head_slot = next(hs, cap);
        self.count = index + 1;
        if index == 0 || self.tail == index {
            // The start, or a step longer than the window emptied it: it fills afresh, the
            // response from this sample (where it is 0, so `w = y`).
            self.ring.as_mut()[hs] = WindowSlot {
                t,
                y,
                u,
                dir,
                w: [y, 0.0],
                f: 0.0,
                e: [1.0, 0.0],
            };
            self.t_fill = t;
            self.last_irregular = index;
            self.acc[0].start(index, t, y);
            self.acc[1].active = false;
            self.serving = 0;
            self.queue
                .start_back(index, t, 0.0, [0.0; 2], self.psi.inv_b());
            self.last_t = t;
            self.u_prev = u_eff;
        } else {
            let [f01, f11, wp, wv] = self.step_input(t - self.last_t, u_eff);
            let z = &mut self.acc[0];
            let zv = z.zv;
            z.zp += f01 * zv + wp;
            z.zv = f11 * zv + wv;
            let (w, w_ref) = (y - z.zp, z.w_ref);
            self.last_t = t;
            self.u_prev = u_eff;
            let q = &mut self.queue;
            let e = q.back_e * f11;
            let slot = &mut self.ring.as_mut()[hs];
            (slot.t, slot.y, slot.u, slot.dir) = (t, y, u, dir);
            slot.w[0] = w;
            slot.e[0] = e;
            if self.tail >= q.front_end {
                // The front is empty (and samples of the back may have left too): the
                // window but this sample becomes the front, this sample the back.
                self.flip_at_newest(1.0 / e);
            } else {
                q.back_e = e;
                let w = w - w_ref + q.c0 + q.zv * self.psi.inv_b() * e;
                q.back.add(t - q.back_t, e, w);
            }
        }
        if t - self.t_fill < self.span_report || self.len() < MIN_SAMPLES || t <= self.short_until {
            return None;
        }
        self.general_output(t, u_eff)
    }

    /// The flip of the queue at the newest sample `X` (in the ring, its `w` in the back's
    /// response): the window but `X` becomes the front, in the back's response (`k`: `E` at
    /// `X` relative to the back's first sample, inverted); `X` starts a new back, with a
    /// response afresh from it (0 there, so its `w` is its `y`).
    fn flip_at_newest(&mut self, k: f64) {
        let newest = self.count - 1;
        let z = self.acc[0];
        self.front_sums(newest, k, z.w_ref);
        let x = &mut self.ring.as_mut()[prev(self.head_slot, self.cap)];
        x.w[0] = x.y;
        x.e[0] = 1.0;
        let (tx, yx) = (x.t, x.y);
        self.acc[0].start(newest, tx, yx);
        let c0 = yx - z.w_ref - z.zp;
        self.queue
            .start_back(newest, tx, 0.0, [c0, z.zv], self.psi.inv_b());
    }

    /// The whole window afresh in one response (after its stored directions changed, or
    /// before the re-summed reference takes over): the response `z` from the window's oldest
    /// sample (a response from another start differs by a free motion, which the regression
    /// absorbs), `w`, `e^(-B h)` and `E` from the oldest in every slot; then the window but its
    /// newest sample is the front, the newest the back, in that response.
    #[cold]
    #[inline(never)]
    pub(super) fn queue_rebuild(&mut self) {
        let cap = self.cap;
        let newest = self.count - 1;
        let e = self.rescan_response();
        let r = self.acc[0].w_ref;
        if newest > self.tail {
            self.front_sums(newest, 1.0 / e, r);
        }
        let x = &mut self.ring.as_mut()[prev(self.head_slot, cap)];
        let w = x.w[0] - r;
        x.e[0] = 1.0;
        self.queue
            .start_back(newest, x.t, w, [0.0; 2], self.psi.inv_b());
    }

    /// The response `z` afresh from the window's oldest sample through the newest, with `w`,
    /// `e^(-B h)` and `E` from the oldest in every slot (the layout the re-summed reference
    /// reads); returns `E` at the newest.
    pub(super) fn rescan_response(&mut self) -> f64 {
        let (last_t, e) = self.rescan(|_, _, _, _| {});
        self.last_t = last_t;
        e
    }

    /// The front's suffix sums, from its last sample (before `front_end`) back to the
    /// window's oldest, kept at every third (O(N), once per window span): plain sums, since
    /// every term is relative to the new back's first sample, the newest (`tau < 0`,
    /// `E >= 1`). Each slot's `E` (`e[0]`, relative to an earlier sample: `k` is `1/E` of the
    /// newest there) and `w` (`w[0]`, less the front's reference `r`) become the front's terms
    /// in place.
    #[inline(never)]
    fn front_sums(&mut self, front_end: u64, k: f64, r: f64) {
        let cap = self.cap;
        let tb = self.last_t;
        let ring = self.ring.as_mut();
        let mut s = self.tail_slot + (front_end - self.tail) as usize;
        if s >= cap {
            s -= cap;
        }
        let mut sums = Sums::default();
        let mut to_checkpoint = 3;
        for _ in self.tail..front_end {
            s = prev(s, cap);
            let slot = &mut ring[s];
            slot.e[0] *= k;
            slot.w[0] -= r;
            sums.add(slot.t - tb, slot.e[0], slot.w[0]);
            to_checkpoint -= 1;
            if to_checkpoint == 0 {
                put_checkpoint(ring, s, &sums);
                to_checkpoint = 3;
            }
        }
    }

    /// The estimates at the newest sample (time `t`, effective input `u_eff`) from the queue's
    /// sums (see `window.rs`, "The queue": the second column is `E`, so the velocity is
    /// `z' + b1 - B E b2` and `Gamma = -B b1`; `z'` the front's response's).
    #[inline(always)]
    pub(super) fn queue_output(&mut self, t: f64, u_eff: f64) -> Option<Outputs> {
        let (sums, _, e_k) = self.queue_sums(t);
        let (b1, b2) = sums.solve_scaled()?;
        let zv = self.acc[0].zv + self.queue.zv * e_k;
        let velocity = zv + b1 - self.b * e_k * b2;
        let constant = -self.b * b1;
        let acceleration = self.a * u_eff - self.b * velocity - constant;
        self.estimates += 1;
        Some([velocity, acceleration, constant])
    }

    /// The window's sums in the basis `(1, tau, E)` relative to the back's first sample, with
    /// `tau` and `E` at the newest (time `t_new`): the front's suffix sums from the oldest's
    /// next checkpoint, the back's, and the (at most two) samples before the checkpoint.
    #[inline(always)]
    pub(super) fn queue_sums(&self, t_new: f64) -> (Sums, f64, f64) {
        let q = &self.queue;
        let ring = self.ring.as_ref();
        let (tail, fe) = (self.tail, q.front_end);
        let mut sums = q.back;
        let out = (t_new - q.back_t, q.back_e);
        if tail >= fe {
            return (sums, out.0, out.1);
        }
        // Samples before the checkpoint (or before the back's first sample).
        let k = (fe - tail) % 3;
        let mut s = self.tail_slot;
        for _ in 0..k {
            let slot = &ring[s];
            sums.add(slot.t - q.back_t, slot.e[0], slot.w[0]);
            s = next(s, self.cap);
        }
        if tail + k < fe {
            sums = sums.merged(&get_checkpoint(ring, s, (fe - tail - k) as f64));
        }
        (sums, out.0, out.1)
    }
}
