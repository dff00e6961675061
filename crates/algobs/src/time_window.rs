//! The finite-memory estimate on the samples' own time stamps: exact on any grid, O(1) per
//! sample (amortised), of minimum variance on those times.
//!
//! ## The window's model on an uneven grid
//! The window at the newest sample `t_k` holds the samples with `t_k - T <= t_i <= t_k` (a
//! closed span, with a relative slack of `1e-6 T` on the left so that a uniform grid whose
//! `T` is a multiple of the step holds `T/h + 1` samples whatever the rounding of its stamps;
//! the count varies with the grid). Let `z(t)` be the zero-state response of
//! `z'' + B z' = A u(t)` to the input since the (re)start, `u(t)` interpolated between the
//! samples by the [`InputModel`] (linear for `Smooth`, held for `ZeroOrderHold`), computed
//! step by step with the exact sampled model of each step's own length `h_i`
//! ([`crate::phi::StepModel`]: `z_(i+1) = F(h_i) z_i + w(h_i)`). Every trajectory of
//! `theta'' + B theta' + Gamma = A u` with a constant `Gamma` differs from `z` by a solution
//! of `x'' + B x' = -Gamma`, and relative to any anchor time `a` (`tau = t - a`) those are
//! (derivation in [`psi`]'s docs)
//!
//! ```text
//! theta(t) - z(t) = b0 + b1 tau + b2 psi(tau),          psi(tau) = (e^(-B tau) - 1 + B tau)/B^2
//! b1 = theta'(a) - z'(a),   b2 = -(B b1 + Gamma)        (psi = r of the design notes; tau^2/2 at B = 0)
//! ```
//!
//! So the window is a linear regression of `w_i = y_i - z(t_i)` on `(1, tau_i, psi(tau_i))`
//! with three unknowns, exact for every initial state and every constant disturbance, and the
//! estimates at `t_k` are linear in `(b1, b2)`:
//!
//! ```text
//! theta'(t_k)  = z'(t_k) + b1 + b2 psi'(tau_k),       psi'(tau) = (1 - e^(-B tau))/B
//! theta''(t_k) = A u_k - B z'(t_k) + b2 psi''(tau_k), psi''(tau) = e^(-B tau)
//! Gamma        = -(b2 + B b1)
//! ```
//!
//! (the acceleration is the model's `A u_k - B theta' - Gamma` just before `t_k`, as for the
//! uniform kernels). Least squares on the window is the Gauss-Markov estimate for white
//! position noise: unbiased for every trajectory and of minimum variance among such
//! estimators, and for Gaussian noise its variance `sigma^2 g' V^-1 g` is the Cramer-Rao bound
//! of the window on these very time stamps ([`TimeWindow::bound_factors`]): `V` is the centred
//! `2 x 2` Gram matrix of `(tau, psi)` (the intercept `b0` eliminated), `g = (1, psi'(tau_k))`
//! for the velocity, `(0, psi''(tau_k))` for the acceleration and `(B, 1)` for `Gamma`. On a
//! uniform grid this is the same estimate as the precomputed kernels of
//! [`crate::FiniteMemoryKernels`] (same window, same model, same projection).
//!
//! ## Sliding sums
//! The normal equations need nine sums over the window: `N`, `S tau`, `S tau^2`, `S psi`,
//! `S tau psi`, `S psi^2`, `S w`, `S tau w`, `S psi w`. With a fixed anchor they are plain
//! sums of per-sample numbers: a sample that enters adds its terms, one that leaves subtracts
//! the same numbers (recomputed bit for bit from what the ring stores), whatever the steps.
//! `e^(-B tau_i)` is the product of the per-step factors `e^(-B h)` since the anchor (stored
//! per sample). Two accumulators take turns, as in [`crate::sliding`]: each is anchored at
//! its first sample, fills for one window span, serves (holds exactly the window) for one span
//! and is then started afresh, so no sum lives longer than two spans and rounding never
//! accumulates over a run; positions enter relative to the accumulator's first `w`, so an
//! encoder offset or hours of turning one way cost nothing. The solve is a centred `2 x 2`
//! system (Cramer's rule): a few dozen flops and two divisions per sample. Where the window
//! is very long against the motor's time constant (`B T > 6`) the exponential part of `psi`
//! near the window's start would sink below the rounding of the sums, and the observer
//! re-sums the window at every sample instead (O(N), anchored at the window's oldest sample;
//! also the reference the tests compare the sliding sums with).
//!
//! ## The uniform fast path
//! Where the window is a uniform grid at the nominal step (every step in it within `1e-7` of
//! it, and as many samples as the precomputed kernels have), the estimate is the same as the
//! kernels' FIR ([`crate::FiniteMemoryKernels`]: the same window and model), and the kernels'
//! own O(1) sliding form ([`crate::sliding`]) computes it for half the cost; the accumulators
//! then rest. The first step off the nominal one restarts the kernels' sliding form, and the
//! accumulators are rebuilt from the ring (O(N), once; with the zero-state response afresh
//! from the window's oldest sample, a different free motion that the regression absorbs).
//! The two computations agree to rounding (about `1e-11` rad/s, a test), not bit for bit;
//! which one serves depends only on the samples, so every run of the same samples gives the
//! same numbers.
//!
//! ## Steps and time
//! Times enter relative to the first sample since the (re)start and positions relative to its
//! position. Each step's model is computed from the step itself; steps that agree to a
//! relative `1e-7` share one model (a uniform log pays for one, even with f64 stamps at
//! `t = 1e5 s`, whose 1 ms steps vary by `2e-8` of themselves). A model off by `delta` of its
//! step perturbs the state by about `delta h (theta', theta'')` per step; what happened before
//! the window is a change of its initial state, to which the estimate is blind, so only the
//! window's own steps count, and the velocity moves by about `delta` of itself. A sample whose time does not increase is
//! rejected (state unchanged). Steps of any length are exact; what a gap does to the window
//! (fewer samples, or none) is the caller's decision to accept or to restart.
//!
//! ## Start-up and sample count
//! After a (re)start nothing is reported until the samples span the window (`t_k - t_start >=
//! T`, with the same slack), and never while the window holds fewer than [`MIN_SAMPLES`]
//! samples. A step longer than the window empties it: it fills afresh from the sample after
//! the step, as after a restart (the zero-state response goes on), and reports again once the
//! new samples span the window. A shorter gap only leaves the window with fewer samples. The window holds at
//! most `capacity` samples: when more arrive within one span the oldest leave early (the
//! window is shorter, still exact, and [`TimeWindow::shortened`] counts such samples).

// `!(x > y)` is meant: it is true for NaN as well.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use alloc::vec;
use alloc::vec::Vec;

use crate::estimator::InputModel;
use crate::phi::{phi, phi_0123};
use crate::sliding::{SlidingKernels, SlidingState};

/// Relative slack of the window's span (see the module docs).
const SPAN_SLACK: f64 = 1e-6;
/// Steps that agree to this relative tolerance share one step model.
const STEP_TOLERANCE: f64 = 1e-7;
/// Largest `B T` for the sliding sums (the sums lose about `2 B T e^(B T)` in precision).
const SLIDING_MAX_BT: f64 = 6.0;
/// Below this `B T`, `psi` is computed by its series (the closed form cancels).
const SERIES_BT: f64 = 0.05;
/// Terms of `psi`'s series: `(B tau)^12 / 14!` is below `1e-27` for `B tau <= 0.5`.
const SERIES_TERMS: usize = 12;
/// Fewest samples a window must hold for an estimate (one more than its unknowns).
pub const MIN_SAMPLES: usize = 4;

/// `1/(j + 2)!` for the series of `psi`.
const PSI_SERIES: [f64; SERIES_TERMS] = {
    let mut c = [0.0; SERIES_TERMS];
    let mut fact = 2.0;
    let mut j = 0;
    while j < SERIES_TERMS {
        c[j] = 1.0 / fact;
        fact *= (j + 3) as f64;
        j += 1;
    }
    c
};

/// The nine sums of one accumulator (positions `w` relative to its reference).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Sums {
    n: f64,
    st: f64,
    stt: f64,
    sp: f64,
    stp: f64,
    spp: f64,
    sw: f64,
    stw: f64,
    spw: f64,
}

impl Sums {
    #[inline(always)]
    fn add(&mut self, tau: f64, psi: f64, w: f64) {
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
    fn sub(&mut self, tau: f64, psi: f64, w: f64) {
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

    /// The centred Gram matrix `(V_tt, V_tp, V_pp)` and its determinant.
    #[inline(always)]
    fn gram(&self) -> ([f64; 3], f64) {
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
    fn solve(&self) -> Option<(f64, f64)> {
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
struct Accumulator {
    sums: Sums,
    /// Time of its first sample (the anchor of `tau`).
    anchor: f64,
    /// `w` of its first sample.
    w_ref: f64,
    /// `e^(-B tau)` at the newest sample.
    e: f64,
    /// Index (since the restart) of its first sample.
    first: u64,
    active: bool,
}

impl Accumulator {
    fn start(&mut self, index: u64, t: f64, w: f64) {
        *self = Accumulator {
            sums: Sums::default(),
            anchor: t,
            w_ref: w,
            e: 1.0,
            first: index,
            active: true,
        };
    }
}

/// One sample in the ring (one cache line).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Slot {
    /// Time and position, relative to the first sample since the (re)start.
    t: f64,
    y: f64,
    /// Raw input and the direction its switch-model shift used (for a replay).
    u: f64,
    dir: f64,
    /// `w = y - z(t)`.
    w: f64,
    /// `e^(-B h)` of the step ending here.
    f: f64,
    /// `e^(-B tau)` in each accumulator.
    e: [f64; 2],
}

/// The three estimates at the newest sample: velocity, acceleration, constant disturbance.
pub(crate) type Outputs = [f64; 3];

/// The finite-memory estimator on actual time stamps (see the module documentation). Inputs
/// enter as the effective input (after the friction-switch model's shift, done by the caller)
/// together with the direction that shift used, so that a replay can redo it.
#[derive(Clone, Debug)]
pub(crate) struct TimeWindow {
    a: f64,
    b: f64,
    model: InputModel,
    /// `mu / A`: the switch model's shift of the input per unit of direction.
    coulomb_over_a: f64,
    /// `T (1 + slack)` and `T (1 - slack)`.
    span_keep: f64,
    span_ready: f64,
    /// `psi` by its series (small `B T`), else the closed form with `1/B^2`.
    series: bool,
    inv_b: f64,
    inv_b2: f64,
    sliding: bool,
    cap: usize,
    // The step model in use: its step, `F_01 = h phi1`, `F_11 = e^(-B h)`, `G0`, `G1`.
    h: f64,
    f01: f64,
    f11: f64,
    g0: [f64; 2],
    g1: [f64; 2],
    /// The ring of the window's samples.
    ring: Vec<Slot>,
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
    zp: f64,
    zv: f64,
    acc: [Accumulator; 2],
    serving: usize,
    shortened: u64,
    /// Estimates since the (re)start.
    estimates: u64,
    /// The uniform fast path (see the module docs): the kernels' sliding form at the nominal
    /// step, its state, that step and the kernels' sample count.
    uniform: Option<Uniform>,
    /// Index of the newest sample whose step was off the nominal one (or that started a fill).
    last_irregular: u64,
    /// Whether the accumulators are kept up to date (off while the fast path serves).
    live: bool,
}

/// The uniform-grid fast path.
#[derive(Clone, Debug)]
pub(crate) struct Uniform {
    kernels: SlidingKernels,
    state: SlidingState,
    step: f64,
    samples: usize,
}

impl Uniform {
    /// The fast path for windows of `samples` samples at `step`, from the kernels' sliding
    /// form.
    pub(crate) fn new(kernels: SlidingKernels, step: f64, samples: usize) -> Self {
        Self {
            kernels,
            state: SlidingState::default(),
            step,
            samples,
        }
    }
}

impl TimeWindow {
    /// An estimator for the model `(a, b)`, window `window` (s), holding at most `cap` samples.
    pub(crate) fn new(
        a: f64,
        b: f64,
        window: f64,
        model: InputModel,
        coulomb_over_a: f64,
        cap: usize,
    ) -> Self {
        let cap = cap.max(MIN_SAMPLES + 1);
        let bt = b * window;
        let series = bt < SERIES_BT;
        let (inv_b, inv_b2) = if series {
            (0.0, 0.0)
        } else {
            (1.0 / b, 1.0 / (b * b))
        };
        Self {
            a,
            b,
            model,
            coulomb_over_a,
            span_keep: window * (1.0 + SPAN_SLACK),
            span_ready: window * (1.0 - SPAN_SLACK),
            series,
            inv_b,
            inv_b2,
            sliding: bt <= SLIDING_MAX_BT,
            cap,
            h: f64::NAN,
            f01: 0.0,
            f11: 1.0,
            g0: [0.0; 2],
            g1: [0.0; 2],
            ring: vec![Slot::default(); cap],
            head_slot: 0,
            tail_slot: 0,
            count: 0,
            tail: 0,
            t_base: 0.0,
            y_base: 0.0,
            last_t: 0.0,
            t_fill: 0.0,
            u_prev: 0.0,
            zp: 0.0,
            zv: 0.0,
            acc: [Accumulator::default(); 2],
            serving: 0,
            shortened: 0,
            estimates: 0,
            uniform: None,
            last_irregular: 0,
            live: true,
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
        self.last_irregular = 0;
        self.live = true;
        if let Some(fast) = &mut self.uniform {
            fast.state.reset();
        }
    }

    /// Estimates since the (re)start.
    pub(crate) fn estimates(&self) -> u64 {
        self.estimates
    }

    /// Serve uniform windows of `fast.samples` samples at `fast.step` by the kernels' sliding
    /// form (when the ring can hold such a window, and the sums slide).
    pub(crate) fn with_uniform(mut self, fast: Uniform) -> Self {
        if self.sliding && fast.samples < self.cap {
            self.uniform = Some(fast);
        }
        self
    }

    /// Whether the latest estimate came from the uniform fast path.
    pub(crate) fn serves_uniform(&self) -> bool {
        !self.live
    }

    /// Whether the sums slide (else the window is re-summed at every sample).
    pub(crate) fn is_sliding(&self) -> bool {
        self.sliding
    }

    /// Re-sum the window at every sample (the reference computation).
    pub(crate) fn force_direct(&mut self) {
        if !self.live && self.count > 0 {
            // (The fast path left `w` and the response behind.)
            self.rebuild();
        }
        self.sliding = false;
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

    /// Set every stored direction that is 0 to `d` (the friction-switch model's start-up
    /// backfill) and replay the window, which must be everything since the (re)start; returns
    /// the outputs at the newest sample, or `None` when the window is not that.
    #[cold]
    #[inline(never)]
    pub(crate) fn backfill_direction(&mut self, d: f64) -> Option<Outputs> {
        if self.tail != 0 || self.count == 0 {
            return None;
        }
        let m = self.count as usize;
        for slot in &mut self.ring[..m] {
            if slot.dir == 0.0 {
                slot.dir = d;
            }
        }
        let (t_base, y_base) = (self.t_base, self.y_base);
        self.reset();
        let mut out = None;
        for i in 0..m {
            // Sample i sits in slot i (the ring started at slot 0 and has not wrapped).
            let Slot { t, y, u, dir, .. } = self.ring[i];
            out = self.push_relative(t, y, u, dir);
        }
        self.t_base = t_base;
        self.y_base = y_base;
        out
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
    }

    /// `psi(tau)` from `tau` and `e = e^(-B tau)`.
    ///
    /// Derivation: a solution of `x'' + B x' = -Gamma` is `x = c0 + c1 (1 - e^(-B tau))/B -
    /// Gamma r(tau)` with `r(tau) = tau/B - (1 - e^(-B tau))/B^2` (the design notes), and
    /// `r = psi`, `(1 - e^(-B tau))/B = tau - B psi`, so `x = c0 + c1 tau - (B c1 + Gamma) psi`.
    /// For small `B T`, `psi = tau^2 sum_j (-B tau)^j/(j + 2)! = tau^2 phi_2(-B tau)`.
    #[inline(always)]
    fn psi(&self, tau: f64, e: f64) -> f64 {
        if self.series {
            let x = self.b * tau;
            let mut p = PSI_SERIES[SERIES_TERMS - 1];
            for c in PSI_SERIES[..SERIES_TERMS - 1].iter().rev() {
                p = c - x * p;
            }
            tau * tau * p
        } else {
            (e - 1.0 + self.b * tau) * self.inv_b2
        }
    }

    /// `psi'(tau) = (1 - e^(-B tau))/B = tau phi_1(-B tau)`.
    #[inline(always)]
    fn psi_prime(&self, tau: f64, e: f64) -> f64 {
        if self.series {
            tau * phi(1, self.b * tau)
        } else {
            (1.0 - e) * self.inv_b
        }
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
        if !self.live {
            if let Some(out) = self.push_fast(t, y, u, dir, u_eff) {
                return out;
            }
        }
        let index = self.count;
        let f = if index == 0 {
            self.zp = 0.0;
            self.zv = 0.0;
            1.0
        } else {
            let h = t - self.last_t;
            if let Some(fast) = &mut self.uniform {
                if !((h - fast.step).abs() <= STEP_TOLERANCE * fast.step) {
                    self.last_irregular = index;
                    fast.state.reset();
                }
            }
            if self.live {
                self.advance_response(h, u_eff)
            } else {
                // (While the fast path serves, the response and `w` wait for a rebuild.)
                0.0
            }
        };
        self.last_t = t;
        self.u_prev = u_eff;
        let w = y - self.zp;
        // Samples leaving the window: older than the span, or pushed out when it is full.
        let keep_from = t - self.span_keep;
        while self.tail < index {
            let ts = self.tail_slot;
            let old = self.ring[ts];
            let full = (index - self.tail) as usize >= self.cap;
            if !(old.t < keep_from || full) {
                break;
            }
            if full {
                self.shortened += 1;
            }
            if self.sliding && self.live {
                for j in 0..2 {
                    let acc = self.acc[j];
                    if acc.active && self.tail >= acc.first {
                        let tau = old.t - acc.anchor;
                        let psi = self.psi(tau, old.e[j]);
                        self.acc[j].sums.sub(tau, psi, old.w - acc.w_ref);
                    }
                }
            }
            self.tail += 1;
            self.tail_slot = if ts + 1 == self.cap { 0 } else { ts + 1 };
        }
        if self.tail == index && index > 0 {
            // A step longer than the window emptied it: it fills afresh (the response `z`
            // goes on), like a restart, with fresh accumulators.
            self.t_fill = t;
            self.acc[0].start(index, t, w);
            self.acc[1].active = false;
            self.serving = 0;
            self.live = true;
            self.last_irregular = index;
            if let Some(fast) = &mut self.uniform {
                fast.state.reset();
            }
        }
        let ready = t - self.t_fill >= self.span_ready;
        // Roles: the first accumulator starts with the run and serves from the first estimate;
        // the other starts then and takes over once the window holds nothing older than its
        // first sample, when the first starts afresh; and so on.
        if index == 0 {
            self.t_fill = 0.0;
            self.acc[0].start(0, t, w);
            self.acc[1].active = false;
            self.serving = 0;
        } else if self.sliding && self.live && ready {
            let filler = 1 - self.serving;
            if !self.acc[filler].active {
                self.acc[filler].start(index, t, w);
            } else if self.tail >= self.acc[filler].first {
                let old = self.serving;
                self.serving = filler;
                self.acc[old].start(index, t, w);
            }
        }
        let hs = self.head_slot;
        // The fast path's leaving sample is the one `samples` back (still in its slot).
        let fast_out = match &mut self.uniform {
            Some(fast) => {
                let back_slot = if hs >= fast.samples {
                    hs - fast.samples
                } else {
                    hs + self.cap - fast.samples
                };
                let back = self.ring[back_slot];
                let leaving = (back.y, back.u - self.coulomb_over_a * back.dir);
                fast.state.update(&fast.kernels, y, u_eff, leaving)
            }
            None => None,
        };
        let mut slot = Slot {
            t,
            y,
            u,
            dir,
            w,
            f,
            e: [0.0; 2],
        };
        if self.sliding && self.live {
            for j in 0..2 {
                let acc = self.acc[j];
                if acc.active {
                    let e = if acc.first == index { 1.0 } else { acc.e * f };
                    self.acc[j].e = e;
                    slot.e[j] = e;
                    let tau = t - acc.anchor;
                    let psi = self.psi(tau, e);
                    self.acc[j].sums.add(tau, psi, w - acc.w_ref);
                }
            }
        }
        self.ring[hs] = slot;
        self.head_slot = if hs + 1 == self.cap { 0 } else { hs + 1 };
        self.count = index + 1;
        if !ready || self.len() < MIN_SAMPLES {
            return None;
        }
        if let (Some(out), Some(fast)) = (fast_out, &self.uniform) {
            if self.last_irregular <= self.tail && self.len() == fast.samples {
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
        let (sums, tau_k, e_k) = if self.sliding {
            let acc = &self.acc[self.serving];
            (acc.sums, t - acc.anchor, acc.e)
        } else {
            self.direct_sums()
        };
        let (b1, b2) = sums.solve()?;
        let p1 = self.psi_prime(tau_k, e_k);
        let velocity = self.zv + b1 + b2 * p1;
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
        if !((h - fast.step).abs() <= STEP_TOLERANCE * fast.step) {
            return None;
        }
        let index = self.count;
        self.last_t = t;
        self.u_prev = u_eff;
        let keep_from = t - self.span_keep;
        // (The ring holds more than a uniform window: none is pushed out for room.)
        while self.tail < index && self.ring[self.tail_slot].t < keep_from {
            self.tail += 1;
            self.tail_slot = if self.tail_slot + 1 == self.cap {
                0
            } else {
                self.tail_slot + 1
            };
        }
        let hs = self.head_slot;
        let back_slot = if hs >= fast.samples {
            hs - fast.samples
        } else {
            hs + self.cap - fast.samples
        };
        let back = &self.ring[back_slot];
        let leaving = (back.y, back.u - self.coulomb_over_a * back.dir);
        let out = fast.state.update(&fast.kernels, y, u_eff, leaving);
        let slot = &mut self.ring[hs];
        slot.t = t;
        slot.y = y;
        slot.u = u;
        slot.dir = dir;
        self.head_slot = if hs + 1 == self.cap { 0 } else { hs + 1 };
        self.count = index + 1;
        if let Some(out) = out {
            if self.last_irregular <= self.tail && (index + 1 - self.tail) as usize == fast.samples
            {
                self.estimates += 1;
                return Some(Some(out));
            }
        }
        self.rebuild();
        Some(self.general_output(t, u_eff))
    }

    /// The zero-state response over a step `h` to the input `u_eff` (the exact sampled model of
    /// phi.rs, `StepModel::input_effect`); returns the step's `e^(-B h)`.
    #[inline(always)]
    fn advance_response(&mut self, h: f64, u_eff: f64) -> f64 {
        // (NaN in `self.h` fails the comparison: the first step sets the model.)
        if !((h - self.h).abs() <= STEP_TOLERANCE * self.h) {
            self.set_step(h);
        }
        let (wp, wv) = match self.model {
            InputModel::ZeroOrderHold => (self.g0[0] * u_eff, self.g0[1] * u_eff),
            InputModel::Smooth => (
                (self.g0[0] - self.g1[0]) * self.u_prev + self.g1[0] * u_eff,
                (self.g0[1] - self.g1[1]) * self.u_prev + self.g1[1] * u_eff,
            ),
        };
        let zv = self.zv;
        self.zp += self.f01 * zv + wp;
        self.zv = self.f11 * zv + wv;
        self.f11
    }

    /// Take the accumulators up again after the fast path served: the window's sums from
    /// scratch into the first, anchored at the window's oldest sample (it serves; the other
    /// starts at the next estimate, as after a fill).
    #[cold]
    #[inline(never)]
    fn rebuild(&mut self) {
        // The response `z` afresh from the window's oldest sample (a response from another
        // start differs by a free motion, which the regression absorbs), then `w` and the
        // sums, anchored there.
        let mut i = self.tail_slot;
        self.zp = 0.0;
        self.zv = 0.0;
        let (mut prev_t, mut e) = (self.ring[i].t, 1.0);
        let mut first = None;
        for j in 0..self.len() {
            let Slot { t, y, u, dir, .. } = self.ring[i];
            let u_eff = u - self.coulomb_over_a * dir;
            let f = if j == 0 {
                1.0
            } else {
                self.advance_response(t - prev_t, u_eff)
            };
            self.u_prev = u_eff;
            prev_t = t;
            let w = y - self.zp;
            if j > 0 {
                e *= f;
            }
            let (anchor, w_ref) = *first.get_or_insert((t, w));
            let tau = t - anchor;
            let psi = self.psi(tau, e);
            let slot = &mut self.ring[i];
            slot.w = w;
            slot.f = f;
            slot.e[0] = e;
            if j == 0 {
                self.acc[0].start(self.tail, t, w);
            }
            self.acc[0].sums.add(tau, psi, w - w_ref);
            i = if i + 1 == self.cap { 0 } else { i + 1 };
        }
        self.acc[0].e = e;
        self.acc[1].active = false;
        self.serving = 0;
        self.live = true;
    }

    /// The window's sums from scratch, anchored at its oldest sample, with `tau` and
    /// `e^(-B tau)` at the newest.
    fn direct_sums(&self) -> (Sums, f64, f64) {
        let mut s = Sums::default();
        let mut i = self.tail_slot;
        let (anchor, w_ref) = (self.ring[i].t, self.ring[i].w);
        let mut e = 1.0;
        let mut tau = 0.0;
        for j in 0..self.len() {
            let slot = &self.ring[i];
            if j > 0 {
                e *= slot.f;
            }
            tau = slot.t - anchor;
            s.add(tau, self.psi(tau, e), slot.w - w_ref);
            i = if i + 1 == self.cap { 0 } else { i + 1 };
        }
        (s, tau, e)
    }

    /// For the newest estimate, `sqrt(g' V^-1 g)` for velocity, acceleration and constant
    /// disturbance (times the noise's standard deviation: the Cramer-Rao bound of the window on
    /// its own time stamps, which the estimate attains); `None` when there is no estimate.
    pub(crate) fn bound_factors(&self) -> Option<[f64; 3]> {
        if self.count == 0
            || self.last_t - self.t_fill < self.span_ready
            || self.len() < MIN_SAMPLES
        {
            return None;
        }
        let (sums, tau_k, e_k) = if self.sliding && self.live {
            let acc = &self.acc[self.serving];
            (acc.sums, self.last_t - acc.anchor, acc.e)
        } else {
            // From the time stamps alone (the Gram matrix does not depend on the positions).
            let mut s = Sums::default();
            let mut i = self.tail_slot;
            let anchor = self.ring[i].t;
            let (mut tau, mut e) = (0.0, 1.0);
            for _ in 0..self.len() {
                tau = self.ring[i].t - anchor;
                e = libm::exp(-self.b * tau);
                s.add(tau, self.psi(tau, e), 0.0);
                i = if i + 1 == self.cap { 0 } else { i + 1 };
            }
            (s, tau, e)
        };
        let ([vtt, vtp, vpp], det) = sums.gram();
        if !(det > 0.0) {
            return None;
        }
        let p1 = self.psi_prime(tau_k, e_k);
        let b = self.b;
        let quad = |g0: f64, g1: f64| (g0 * g0 * vpp - 2.0 * g0 * g1 * vtp + g1 * g1 * vtt) / det;
        Some([
            libm::sqrt(quad(1.0, p1).max(0.0)),
            libm::sqrt(quad(0.0, e_k).max(0.0)),
            libm::sqrt(quad(b, 1.0).max(0.0)),
        ])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn psi_series_and_closed_form_agree() {
        let b = 3.0;
        let mut s = TimeWindow::new(1.0, b, 0.001, InputModel::Smooth, 0.0, 8);
        assert!(s.series);
        let mut c = TimeWindow::new(1.0, b, 1.0, InputModel::Smooth, 0.0, 8);
        assert!(!c.series);
        for &tau in &[0.01, 0.05, 0.1, 0.15] {
            let e = libm::exp(-b * tau);
            let (ps, pc) = (s.psi(tau, e), c.psi(tau, e));
            assert!((ps - pc).abs() < 1e-11 * pc, "{tau}: {ps} {pc}");
            let (qs, qc) = (s.psi_prime(tau, e), c.psi_prime(tau, e));
            assert!((qs - qc).abs() < 1e-12 * qc, "{tau}: {qs} {qc}");
            // psi'' = e^(-B tau): a central difference of psi'.
            let d = 1e-6;
            let num = (c.psi_prime(tau + d, libm::exp(-b * (tau + d)))
                - c.psi_prime(tau - d, libm::exp(-b * (tau - d))))
                / (2.0 * d);
            assert!((num - e).abs() < 1e-8, "{num} {e}");
            // psi'' + B psi' = 1 (r'' + B r' = 1 of the design notes).
            assert!((e + b * c.psi_prime(tau, e) - 1.0).abs() < 1e-14);
        }
        // B = 0: psi = tau^2/2, psi' = tau.
        s.b = 0.0;
        assert_eq!(s.psi(0.2, 1.0), 0.5 * 0.2 * 0.2);
        assert!((s.psi_prime(0.2, 1.0) - 0.2).abs() < 1e-16);
        c.reset();
    }

    /// Exact on a trajectory of the model on a jittered grid, with the exact sampled response
    /// of a linear input (a second, independent evaluation: the closed-form solution).
    #[test]
    fn exact_on_an_uneven_grid_with_a_linear_input() {
        let (a, b, gamma) = (61.14, 15.14, 2.0);
        // u(t) = u0 + u1 t: theta = p0 + p1 (1 - e^-Bt)/B + particular, particular for
        // theta'' + B theta' = A u - Gamma: q(t) = c2 t^2 + c1 t with 2 c2 B = A u1,
        // 2 c2 + B c1 = A u0 - Gamma.
        let (u0, u1) = (0.7, 0.4);
        let c2 = a * u1 / (2.0 * b);
        let c1 = (a * u0 - gamma - 2.0 * c2) / b;
        let (p0, v0) = (3.0, -1.0);
        let k = v0 - c1; // homogeneous velocity part at 0
        let theta = |t: f64| p0 + k * (1.0 - libm::exp(-b * t)) / b + c2 * t * t + c1 * t;
        let omega = |t: f64| k * libm::exp(-b * t) + 2.0 * c2 * t + c1;
        for direct in [false, true] {
            let mut w = TimeWindow::new(a, b, 0.05, InputModel::Smooth, 0.0, 200);
            if direct {
                w.force_direct();
            }
            let mut t = 0.0;
            let mut worst: f64 = 0.0;
            let mut ready = 0;
            for i in 0..2000 {
                // Deterministic jitter of +-40 % around 1 ms.
                let h = 1e-3 * (1.0 + 0.4 * libm::sin(i as f64 * 1.7));
                if i > 0 {
                    t += h;
                }
                if let Some([v, acc, g]) = w.push(t, theta(t), u0 + u1 * t, 0.0) {
                    ready += 1;
                    worst = worst.max((v - omega(t)).abs());
                    let alpha = a * (u0 + u1 * t) - b * omega(t) - gamma;
                    assert!((acc - alpha).abs() < 1e-6, "{acc} {alpha}");
                    assert!((g - gamma).abs() < 1e-7, "{g}");
                }
            }
            assert!(ready > 1900, "{ready}");
            assert!(worst < 1e-9, "direct {direct}: {worst}");
        }
    }
}
