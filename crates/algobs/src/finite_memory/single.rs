//! The causal finite-memory estimate in single precision, for a microcontroller's FPU: the
//! same regression as [`super::WindowObserver`] (derivation in `window.rs`), arranged so that
//! `f32` loses nothing a controller would notice.
//!
//! ## What `f32` cannot hold, and what replaces it
//! - **Absolute time.** `ulp(3600 s) = 2.4e-4 s`: after an hour at 8 kHz an `f32` clock no
//!   longer advances by a step. The observer takes the *step since the previous sample*
//!   (`dt`, e.g. timer ticks times the tick, [`crate::WrappingCounter`]) and keeps each
//!   accumulator's own time `tau` as a compensated sum of the steps (below), so no time is
//!   ever larger than two window spans.
//! - **Absolute position.** `ulp(1e4 turns) = 3.9e-3 rad`, five encoder counts at 8192 per
//!   revolution. The observer takes the *position increment* `dy` (from counts: the counter's
//!   wrap-safe difference times the scale, exact) and keeps each accumulator's position
//!   relative to its own first sample, again compensated.
//! - **Sliding sums.** A running sum that adds a term and subtracts the same term a window
//!   later does not return to where it was in floating point: each operation leaves a rounding
//!   of `eps |S|` (`eps = 6e-8`), a random walk over the accumulator's life. Every running sum
//!   here (the nine of the normal equations, `tau`, the position and the zero-state position)
//!   is a compensated pair `(hi, lo)` updated by Knuth's TwoSum, so it holds the exact sum of
//!   its rounded terms to about `eps^2`; what is left is the rounding of each term, `eps` of
//!   the term and independent from sample to sample. (The uniform kernels' sliding form, whose
//!   coefficients can be `1e6` times the kernel they sum to, is not used in `f32`.)
//! - **Anchors.** An accumulator started at `t_s` anchors `tau` at `t_s + T` (one span ahead),
//!   so that while it serves (from `t_s + T` to `t_s + 2 T`) its window lies in
//!   `tau in [-T, T]` and the window's centre within `T/2` of the anchor. The centred Gram
//!   matrix then loses at most a factor 4 to the centring and 16 to the correlation of `tau`
//!   and `psi` (`1 - rho^2 >= 1/16`), instead of 25 and 135 for an anchor at the first sample:
//!   about `1e-6` relative in the solve, `1e-5` rad/s at 10 rad/s.
//!
//! ## The estimate
//! As in `window.rs`: each accumulator keeps the zero-state response `z` of
//! `z'' + B z' = A u` since its first sample (the exact sampled model of each step,
//! [`crate::StepModel`]'s `F` and `G`, recomputed whenever the step differs from the previous
//! one, so any jitter is exact), regresses `w = y - z` on `(1, tau, psi(tau))` with
//! `psi(tau) = (e^(-B tau) - 1 + B tau)/B^2`, and gives
//!
//! ```text
//! theta'(t_k)  = z'(t_k) + b1 + b2 psi'(tau_k),     psi'(tau) = (1 - e^(-B tau))/B
//! Gamma        = -(b2 + B b1)
//! theta''(t_k) = A u_k - B theta'(t_k) - Gamma      (u_k after the switch model's shift)
//! ```
//!
//! `psi` and `psi'` use their series `tau^2 phi_2(-x)`, `tau phi_1(-x)` (`x = B tau`) for
//! `|x| < 0.5` and `expm1` otherwise, so neither cancels. Two accumulators take turns as in
//! `window.rs`; a sample's three numbers per accumulator (`tau`, `psi`, `w`) are stored in its
//! [`SlotF32`] (24 bytes) and subtracted bit for bit when it leaves. `B T` is limited to 3 in
//! `f32` (`e^(B tau)` spans `e^(+-B T)` over an accumulator's life; beyond, use the `f64`
//! observer or a shorter window).
//!
//! ## Friction switch, start-up, gaps
//! The switch model moves `mu sign(theta')` into the input, with the direction of the latest
//! estimate (`0` before the first; unlike the `f64` observer there is no replay of the first
//! window: it would need the raw samples in every slot, and a motor that starts at rest needs
//! none). Nothing is reported until the samples since the (re)start span the window; a step
//! longer than the window starts a fill afresh; a full ring pushes its oldest sample out early
//! ([`FiniteMemoryF32::shortened`] counts them), and no window that misses one is reported
//! (a ring too small for the samples gives no estimate there, never a shorter window in
//! silence). A sample
//! with a non-finite value or a step that is not positive is rejected and leaves the state
//! unchanged.
//!
//! ## Overflow
//! A finite sample can still be too large for `f32`: an input near `3e38 / A` (`A u`
//! overflows), or an increment from about `1e35` (the regression's coefficients, or the
//! acceleration from them, overflow). It is taken (what overflows depends on the window's
//! samples and the model, not on the sample alone), but no estimate is reported while a
//! non-finite number is in play: an accumulator that holds one reports nothing until it
//! restarts, at most two windows after the sample, and from then on the estimates are those of
//! a run without it. An estimate is never reported with a non-finite value.
//!
//! ## Cost
//! Per sample: two TwoSum updates of ten running sums, two `psi` series, the `2 x 2` solve
//! with two divisions; on an uneven grid also the step's model (one `expf` when `B h >= 0.5`,
//! else a short series). No branch depends on the data except the window's bookkeeping and
//! the estimate's finiteness.

// `!(x > y)` is meant: it is true for NaN as well.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::psi::{psi_f32, psi_prime_f32, series_f32, INV_FACTORIALS_F32, SERIES_X_F32};
use super::sums::{check_ring_len, MIN_SAMPLES};
use super::FiniteMemoryConfig;
use crate::estimator::{InputModel, PerOutput};
use crate::params::{in_range, ParamError};

/// Largest `B T` the single-precision observer accepts (see the module docs).
pub const F32_MAX_BT: f64 = 3.0;

/// Relative slack of the window's span, as in `window.rs` (in `f32`, `tau`'s rounding is
/// `6e-8` of two spans, well inside it).
const SPAN_SLACK: f32 = 1e-6;
/// `|B tau|` below which `psi`, `psi'` and the step model use their series.
const SERIES_X: f32 = SERIES_X_F32;

/// One sample in a [`FiniteMemoryF32`]'s ring (24 bytes): its `tau`, `psi(tau)` and `w` in
/// each accumulator.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SlotF32 {
    tau: [f32; 2],
    psi: [f32; 2],
    w: [f32; 2],
}

/// A compensated sum `hi + lo` (Knuth's TwoSum: `lo` gathers every addition's exact rounding
/// error).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Comp {
    hi: f32,
    lo: f32,
}

impl Comp {
    #[inline(always)]
    fn add(&mut self, x: f32) {
        let s = self.hi + x;
        let bb = s - self.hi;
        let err = (self.hi - (s - bb)) + (x - bb);
        self.hi = s;
        self.lo += err;
    }

    #[inline(always)]
    fn value(&self) -> f32 {
        self.hi + self.lo
    }
}

/// The normal equations' running sums of one accumulator (the count is exact in `u32`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct SumsF32 {
    n: u32,
    st: Comp,
    stt: Comp,
    sp: Comp,
    stp: Comp,
    spp: Comp,
    sw: Comp,
    stw: Comp,
    spw: Comp,
}

impl SumsF32 {
    #[inline(always)]
    fn add(&mut self, tau: f32, psi: f32, w: f32) {
        self.n += 1;
        self.terms(tau, psi, w, 1.0);
    }

    #[inline(always)]
    fn sub(&mut self, tau: f32, psi: f32, w: f32) {
        self.n -= 1;
        self.terms(tau, psi, w, -1.0);
    }

    /// Add `sign` times the sample's terms (`sign = -1` negates exactly: the products are
    /// the same numbers either way).
    #[inline(always)]
    fn terms(&mut self, tau: f32, psi: f32, w: f32, sign: f32) {
        self.st.add(sign * tau);
        self.stt.add(sign * (tau * tau));
        self.sp.add(sign * psi);
        self.stp.add(sign * (tau * psi));
        self.spp.add(sign * (psi * psi));
        self.sw.add(sign * w);
        self.stw.add(sign * (tau * w));
        self.spw.add(sign * (psi * w));
    }

    /// `(b1, b2)` by Cramer's rule on the centred normal equations (as `Sums::solve` in
    /// `sums.rs`); `None` when the window cannot separate its unknowns.
    #[inline(always)]
    fn solve(&self) -> Option<(f32, f32)> {
        let inv_n = 1.0 / self.n as f32;
        let (st, sp, sw) = (self.st.value(), self.sp.value(), self.sw.value());
        let (mt, mp, mw) = (st * inv_n, sp * inv_n, sw * inv_n);
        let vtt = self.stt.value() - st * mt;
        let vtp = self.stp.value() - st * mp;
        let vpp = self.spp.value() - sp * mp;
        let vtw = self.stw.value() - st * mw;
        let vpw = self.spw.value() - sp * mw;
        let det = vtt * vpp - vtp * vtp;
        // (NaN fails the comparison too; f32's own rounding of the determinant is about
        // 1e-6 of `vtt vpp` at the worst anchor, so a smaller one is noise.)
        if !(det > 1e-5 * vtt * vpp) {
            return None;
        }
        let inv = 1.0 / det;
        Some(((vpp * vtw - vtp * vpw) * inv, (vtt * vpw - vtp * vtw) * inv))
    }
}

/// One accumulator: its sums, its own time, position and zero-state response since its first
/// sample.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct AccF32 {
    sums: SumsF32,
    /// `tau` of the newest sample (anchored one span after the first sample).
    tau: Comp,
    /// Position of the newest sample relative to the first.
    y: Comp,
    /// Zero-state response: position (compensated) and velocity.
    zp: Comp,
    zv: f32,
    /// Index (since the restart) of its first sample.
    first: u64,
    active: bool,
}

/// The causal finite-memory observer in `f32` on a ring the caller provides (see the module
/// docs): steps and position increments in, velocity, acceleration and disturbance out.
///
/// ```
/// use algobs::{FiniteMemoryConfig, FiniteMemoryF32, MotorParams, SlotF32};
///
/// // 8 kHz, a 0.05 s window: 401 samples; a few slots more for jitter.
/// let config = FiniteMemoryConfig::new(MotorParams::PAPER, 0.05, 1.25e-4);
/// let mut ring = [SlotF32::default(); 410];
/// let mut observer = FiniteMemoryF32::new(config, &mut ring[..])?;
/// let (h, v) = (1.25e-4_f32, 3.0_f32);
/// let mut last = None;
/// for _ in 0..1000 {
///     // Coasting at 3 rad/s with V = (B 3 + mu)/A: each sample moves by v h.
///     last = observer.update(h, v * h, (15.14 * 3.0 + 2.0) / 61.14);
/// }
/// let estimate = last.unwrap();
/// assert!((estimate.velocity - 3.0).abs() < 1e-4);
/// # Ok::<(), algobs::ParamError>(())
/// ```
#[derive(Clone, Debug)]
pub struct FiniteMemoryF32<S> {
    a: f32,
    b: f32,
    model: InputModel,
    coulomb: f32,
    coulomb_over_a: f32,
    threshold: f32,
    /// `T`, `T (1 + slack)`, `T (1 - slack)`.
    span: f32,
    span_keep: f32,
    span_ready: f32,
    /// The step model in use: its step, `F_01`, `F_11`, `G0`, `G1` (`NaN`: none yet).
    h: f32,
    f01: f32,
    f11: f32,
    g0: [f32; 2],
    g1: [f32; 2],
    ring: S,
    cap: usize,
    head_slot: usize,
    tail_slot: usize,
    count: u64,
    tail: u64,
    /// Whether the current fill has spanned the window.
    ready: bool,
    u_prev: f32,
    acc: [AccF32; 2],
    serving: usize,
    direction: f32,
    shortened: u64,
    /// The time (s) for which the windows still lack a sample pushed out early for room: no
    /// estimate until it has passed.
    short_for: f32,
}

impl<S: AsRef<[SlotF32]> + AsMut<[SlotF32]>> FiniteMemoryF32<S> {
    /// An observer for `config` (its model, window, input model and switch model; its step
    /// and `max_samples` are not used) on the ring `ring`, whose length is the most samples a
    /// window holds (at least [`MIN_SAMPLES`] + 1; `T/h + 1` for a grid at step `h`, plus a
    /// few for jitter). The configuration must be causal (`lag = 0`) with `B T <=`
    /// [`F32_MAX_BT`] ([`check_config_f32`] checks it alone).
    pub fn new(config: FiniteMemoryConfig, ring: S) -> Result<Self, ParamError> {
        check_config_f32(&config)?;
        check_ring_len(ring.as_ref().len())?;
        let p = config.params();
        let window = config.window();
        let cap = ring.as_ref().len();
        Ok(Self {
            a: p.a() as f32,
            b: p.b() as f32,
            model: config.input_model(),
            coulomb: config.coulomb() as f32,
            coulomb_over_a: (config.coulomb() / p.a()) as f32,
            threshold: config.direction_threshold() as f32,
            span: window as f32,
            span_keep: (window * (1.0 + SPAN_SLACK as f64)) as f32,
            span_ready: (window * (1.0 - SPAN_SLACK as f64)) as f32,
            h: f32::NAN,
            f01: 0.0,
            f11: 1.0,
            g0: [0.0; 2],
            g1: [0.0; 2],
            ring,
            cap,
            head_slot: 0,
            tail_slot: 0,
            count: 0,
            tail: 0,
            ready: false,
            u_prev: 0.0,
            acc: [AccF32::default(); 2],
            serving: 0,
            direction: 0.0,
            shortened: 0,
            short_for: 0.0,
        })
    }

    /// Feed one sample: `dt` the time since the previous sample (s; ignored for the first
    /// since a (re)start), `dy` the position's change since the previous sample (rad; the
    /// first sample's is ignored too), `input` the sample's input, in the same row convention
    /// as [`crate::Sample`]. `None` until the samples span the window, for a rejected sample
    /// (a non-finite value, or `dt <= 0` after the first), which changes nothing, and while a
    /// sample too large for `f32` is in play (at most two windows; see the module docs): a
    /// returned estimate is always finite.
    pub fn update(&mut self, dt: f32, dy: f32, input: f32) -> Option<PerOutput<f32>> {
        if !(dt.is_finite() && dy.is_finite() && input.is_finite()) {
            return None;
        }
        let first_of_run = self.count == 0;
        if !first_of_run && !(dt > 0.0) {
            return None;
        }
        let index = self.count;
        let u_eff = input - self.coulomb_over_a * self.direction;
        let fresh_fill = first_of_run || dt > self.span_keep;
        if fresh_fill {
            // The start, or a step longer than the window emptied it: a fill afresh.
            self.tail = index;
            self.tail_slot = self.head_slot;
            self.ready = false;
            self.serving = 0;
            self.acc[1].active = false;
            self.short_for = 0.0;
            self.start(0, index);
        } else {
            self.advance(dt, dy, u_eff);
            self.short_for -= dt;
            self.evict(index);
            let filling = &self.acc[self.serving];
            // (During the first fill the serving accumulator started with it, one span
            // before its anchor.)
            if !self.ready && filling.tau.value() + self.span >= self.span_ready {
                self.ready = true;
            }
            if self.ready {
                // Roles as in `window.rs`: the other accumulator starts at the first estimate
                // and serves once the window holds nothing older than its first sample.
                let filler = 1 - self.serving;
                if !self.acc[filler].active {
                    self.start(filler, index);
                } else if self.tail >= self.acc[filler].first {
                    let old = self.serving;
                    self.serving = filler;
                    self.start(old, index);
                }
            }
        }
        self.u_prev = u_eff;
        // The newest sample's terms in every active accumulator, and its slot.
        let mut slot = SlotF32::default();
        for j in 0..2 {
            let acc = &mut self.acc[j];
            if acc.active {
                let tau = acc.tau.value();
                let w = (acc.y.hi - acc.zp.hi) + (acc.y.lo - acc.zp.lo);
                let psi = psi_f32(self.b, tau);
                acc.sums.add(tau, psi, w);
                slot.tau[j] = tau;
                slot.psi[j] = psi;
                slot.w[j] = w;
            }
        }
        let hs = self.head_slot;
        self.ring.as_mut()[hs] = slot;
        self.head_slot = if hs + 1 == self.cap { 0 } else { hs + 1 };
        self.count = index + 1;
        if !self.ready || ((self.count - self.tail) as usize) < MIN_SAMPLES || self.short_for > 0.0
        {
            return None;
        }
        let acc = &self.acc[self.serving];
        let (b1, b2) = acc.sums.solve()?;
        let velocity = acc.zv + b1 + b2 * psi_prime_f32(self.b, acc.tau.value());
        let constant = -(b2 + self.b * b1);
        let acceleration = self.a * u_eff - self.b * velocity - constant;
        // The switch model's friction at this sample (the direction its input used), then the
        // direction for the next one.
        let disturbance = constant + self.coulomb * self.direction;
        // An overflow in play (module docs): no estimate, and the direction stays. (`x * 0` is
        // a zero for a finite `x` and NaN for an infinite or NaN one: one test for the three.)
        if velocity * 0.0 + acceleration * 0.0 + disturbance * 0.0 != 0.0 {
            return None;
        }
        self.direction = direction_of(velocity, self.threshold);
        Some(PerOutput {
            velocity,
            acceleration,
            disturbance,
        })
    }

    /// Forget everything: the next sample starts afresh (its `dt` and `dy` are ignored).
    pub fn reset(&mut self) {
        self.count = 0;
        self.tail = 0;
        self.head_slot = 0;
        self.tail_slot = 0;
        self.acc = [AccF32::default(); 2];
        self.serving = 0;
        self.ready = false;
        self.direction = 0.0;
        self.short_for = 0.0;
        self.h = f32::NAN;
    }

    /// Samples that left the window early because the ring was full.
    pub fn shortened(&self) -> u64 {
        self.shortened
    }

    /// Samples in the current window.
    pub fn window_samples(&self) -> usize {
        (self.count - self.tail) as usize
    }

    /// Start accumulator `j` at the sample `index` (being pushed): `tau = -T`, position and
    /// response 0.
    fn start(&mut self, j: usize, index: u64) {
        let mut tau = Comp::default();
        tau.add(-self.span);
        self.acc[j] = AccF32 {
            tau,
            first: index,
            active: true,
            ..AccF32::default()
        };
    }

    /// Advance every active accumulator over a step `dt` with position change `dy` and the
    /// new sample's effective input `u_eff` (the exact sampled model, `phi.rs`).
    #[inline(always)]
    fn advance(&mut self, dt: f32, dy: f32, u_eff: f32) {
        if dt != self.h {
            self.set_step(dt);
        }
        let (wp, wv) = match self.model {
            InputModel::ZeroOrderHold => (self.g0[0] * u_eff, self.g0[1] * u_eff),
            InputModel::Smooth => (
                (self.g0[0] - self.g1[0]) * self.u_prev + self.g1[0] * u_eff,
                (self.g0[1] - self.g1[1]) * self.u_prev + self.g1[1] * u_eff,
            ),
        };
        let (f01, f11) = (self.f01, self.f11);
        for acc in self.acc.iter_mut().filter(|a| a.active) {
            let zv = acc.zv;
            acc.zp.add(f01 * zv + wp);
            acc.zv = f11 * zv + wv;
            acc.tau.add(dt);
            acc.y.add(dy);
        }
    }

    /// Samples leaving the window before the newest (`index`): older than the span, or pushed
    /// out when the ring is full. Times come from the serving accumulator, which holds every
    /// sample of the window.
    #[inline(always)]
    fn evict(&mut self, index: u64) {
        let s = self.serving;
        let keep_from = self.acc[s].tau.value() - self.span_keep;
        while self.tail < index {
            let ts = self.tail_slot;
            let old = self.ring.as_ref()[ts];
            let late = old.tau[s] < keep_from;
            // (The newest sample needs a slot too.)
            if !late && ((index - self.tail) as usize) < self.cap {
                break;
            }
            if !late {
                // (Every window that should still hold it is short: none is reported.)
                self.shortened += 1;
                self.short_for = self.short_for.max(old.tau[s] - keep_from);
            }
            for j in 0..2 {
                let acc = &mut self.acc[j];
                if acc.active && self.tail >= acc.first {
                    acc.sums.sub(old.tau[j], old.psi[j], old.w[j]);
                }
            }
            self.tail += 1;
            self.tail_slot = if ts + 1 == self.cap { 0 } else { ts + 1 };
        }
    }

    /// The exact sampled model over a step `h` (`StepModel` in `phi.rs`: `F_01 = h phi1`,
    /// `F_11 = e^(-B h)`, `G0 = A h (h phi2, phi1)`, `G1 = A h (h phi3, phi2)`).
    fn set_step(&mut self, h: f32) {
        let [e, p1, p2, p3] = phi_0123(self.b * h);
        let ah = self.a * h;
        self.h = h;
        self.f01 = h * p1;
        self.f11 = e;
        self.g0 = [ah * h * p2, ah * p1];
        self.g1 = [ah * h * p3, ah * p2];
    }
}

/// What [`FiniteMemoryF32::new`] asks of a configuration (all but the ring): a valid one
/// ([`FiniteMemoryConfig::validate`]), causal (`lag = 0`), with `B T <=` [`F32_MAX_BT`].
pub fn check_config_f32(config: &FiniteMemoryConfig) -> Result<(), ParamError> {
    config.validate()?;
    in_range(
        "lag (the f32 observer is causal)",
        config.lag() as f64,
        0.0,
        0.0,
    )?;
    in_range(
        "B T (viscous coefficient times window; f32 needs at most 3: a shorter window, or the f64 observer)",
        config.params().b() * config.window(),
        0.0,
        F32_MAX_BT,
    )
    .map(|_| ())
}

/// `[e^-x, phi1, phi2, phi3]` at `-x` (`phi.rs`'s `phi_0123` in `f32`): `phi3`'s series for
/// `x < 0.5` and the recursion `phi_(k-1) = 1/(k-1)! - x phi_k` down, else `expf` and
/// `phi_(k+1) = (1/k! - phi_k)/x` up.
fn phi_0123(x: f32) -> [f32; 4] {
    if x < SERIES_X {
        // 1/(j + 3)!, j = 0..8.
        let p3 = series_f32(x, &INV_FACTORIALS_F32[1..]);
        let p2 = 0.5 - x * p3;
        let p1 = 1.0 - x * p2;
        [1.0 - x * p1, p1, p2, p3]
    } else {
        let e = libm::expf(-x);
        let p1 = -libm::expm1f(-x) / x;
        let p2 = (1.0 - p1) / x;
        let p3 = (0.5 - p2) / x;
        [e, p1, p2, p3]
    }
}

/// The switch model's direction: the sign of `velocity` beyond `threshold`, else 0.
#[inline(always)]
fn direction_of(velocity: f32, threshold: f32) -> f32 {
    if velocity > threshold && velocity > 0.0 {
        1.0
    } else if velocity < -threshold && velocity < 0.0 {
        -1.0
    } else {
        0.0
    }
}

#[cfg(test)]
#[path = "single_tests.rs"]
mod tests;
