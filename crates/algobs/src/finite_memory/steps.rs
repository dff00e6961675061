//! Unmodelled load steps: the finite-memory observer that notices when the disturbance jumps
//! and models the jump until it has left the window (feature `alloc`).
//!
//! ## Why
//! The window's model holds the disturbance `Gamma` constant over the window. A load torque
//! that steps by `d` at `t_c` (a robot picks something up) breaks it until `t_c` has left the
//! window: for one window span the estimate is biased (on the firmware scenario of
//! `compare --scenario firmware`, a 6 rad/s^2 step costs a 0.05 s window about 0.06 rad/s at
//! its worst).
//!
//! ## The model with a step
//! A step `d` at `t_c` adds to the window's trajectory the solution of `x'' + B x' = -d` for
//! `t > t_c` that starts at rest at `t_c`, `x = -d psi(t - t_c)` (`psi` of `window.rs`). So
//! with one more regressor
//!
//! ```text
//! w_i = b0 + b1 tau_i + b2 psi(tau_i) + b3 q_i,     q_i = psi(t_i - t_c) for t_i > t_c, else 0
//! b3 = -d,   b2 = -(B b1 + Gamma),   (tau anchored at the newest sample t_k: psi(0) = psi'(0) = 0)
//! theta'(t_k) = z'(t_k) + b1 + b3 psi'(t_k - t_c)
//! Gamma + d   = -(b2 + B b1) - b3,   theta''(t_k) = A u_k - B theta'(t_k) - (Gamma + d)
//! ```
//!
//! the window is exact again for every trajectory with a constant disturbance that steps at
//! `t_c` (and for one that does not: `b3 = 0`), and least squares is again the Gauss-Markov
//! estimate. Once `t_c` has left the window the plain window is exact and serves again.
//!
//! ## Detection: a generalised likelihood ratio
//! While no step is modelled, every sample tests the hypothesis "a step at `t_c`" for every
//! sample time `t_c` of the window's recent part (at least [`MIN_AFTER`] samples after it, at
//! most 3/4 of the window before the newest). For white position noise of variance `sigma^2`
//! twice the log-likelihood ratio of a step at `t_c` against none is
//!
//! ```text
//! Lambda(t_c) = (q' r)^2 / (sigma^2 q_perp' q_perp),       d_hat = -(q' r)/(q_perp' q_perp)
//! ```
//!
//! with `r` the plain window's residuals and `q_perp` the part of `q` that `(1, tau, psi)`
//! cannot explain (`q_perp' q_perp = q'q - |L^-1 X'q|^2`, `L L' = X'X`): `chi^2(1)` for each
//! `t_c` when there is no step. `sigma^2` is the plain window's residual variance
//! `RSS/(n - 3)`. The sums for all `t_c` come from one backward pass, since `q` is a
//! combination of the window's own regressors after `t_c`:
//! `psi(tau + D) = psi(D) + psi'(D) tau + e^(-B D) psi(tau)` (`D = t_k - t_c`).
//!
//! A step is declared at the `t_c` of the largest `Lambda` when
//! - `Lambda` exceeds the threshold ([`DEFAULT_STEP_THRESHOLD`]), the step is at least the
//!   smallest one asked for (`|d_hat| >= min_step`), and `t_c` is a tenth of the window old
//!   (so that the window after it can tell `d`);
//! - the same `t_c` (to 4.5 steps) has passed at [`CONFIRM`] consecutive samples: a real
//!   step's evidence grows at a fixed time, an artefact's wanders;
//! - the motor has moved one way over the whole window: a reversal or a standstill brings
//!   the switch model's own errors (stiction, a late direction), which a step would only
//!   mimic, and the test is not run there;
//! - the window moves by at least [`MIN_STEPS_MOVED`] steps of the position's resolution (the
//!   smallest change between two samples seen): a quantized position that moves a few counts
//!   per window is a staircase, which the test would take for steps.
//!
//! Once declared, the step time is refined at every sample (the sample time within three
//! samples of it with the largest `Lambda`), the step is modelled while `Lambda(t_c)` stays
//! above half the threshold (a false alarm fades) and `t_c` is in the window, and its
//! estimate is served only where it has the smaller mean-square error: the plain and the
//! stepped fits are nested, so `E (v_plain - v_step)^2 = bias^2 + var_step - var_plain`, and
//! the stepped velocity wins when `(v_plain - v_step)^2 > 2 sigma^2 (g' M4^-1 g - g3' M3^-1
//! g3)`.
//!
//! A false alarm costs no bias (the extra regressor is exact for no step too), only variance.
//! Measured on the firmware scenario of `compare --scenario firmware` (8 kHz, 8192 counts per
//! revolution, `mu = 2`, a 6 rad/s^2 step on `[2.5, 3.2)` s; the lab's `tests/load_steps.rs`):
//! with a 0.05 s window both edges of the load are found 16 and 12 ms after them (their times
//! to 1.5 ms), the velocity RMS in the 0.2 s after the step is 1.13e-2 rad/s instead of
//! 1.74e-2, one false alarm in the 3.7 s of reversals (2.9e-3 there instead of 2.4e-3), none
//! in the creep (unchanged); with a 0.08 s window 1.12e-2 instead of 3.34e-2 after the step,
//! the reversals and the creep unchanged. Each sample re-sums the window: so it is an option
//! (`--detect-steps`), off by default.
//!
//! ## Cost
//! The plain observer runs as always (its estimate is the output whenever no step is
//! modelled); the test and the stepped estimate re-sum the window at every sample, `O(N)`
//! per sample with one `exp` per sample of the window: a host-side option (`--detect-steps`),
//! not for a microcontroller's loop.

// `!(x > y)` is meant: it is true for NaN as well; the small matrices are indexed as in the
// formulas.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

use alloc::collections::VecDeque;
use alloc::vec::Vec;

use super::psi::{psi_of, psi_prime_of};
use super::sums::SPAN_SLACK;
use super::window::direction_of;
use super::{FiniteMemoryConfig, FiniteMemoryObserver};
use crate::estimator::{Estimate, InputModel, Sample, StateEstimator};
use crate::params::{in_range, ParamError};
use crate::phi::StepModel;

/// The default threshold of the likelihood ratio (see the module docs).
pub const DEFAULT_STEP_THRESHOLD: f64 = 25.0;
/// Fewest samples after a candidate step time.
pub const MIN_AFTER: usize = 8;
/// How far (in samples) a modelled step's time is refined at each sample.
const REFINE_SPREAD: usize = 3;
/// Fewest steps of the position's resolution a window must move for the test to run.
pub const MIN_STEPS_MOVED: f64 = 32.0;
/// Consecutive samples a candidate step time must pass the test (see `update`).
pub const CONFIRM: usize = 8;
/// How far (in steps) a candidate may move between those samples and count as the same.
const CONFIRM_SPREAD: f64 = 4.5;
/// The latest candidate step time is this fraction of the window before the newest sample.
const MAX_BACK: f64 = 0.75;

/// One sample of the detector's window: relative time and position, and the step into it
/// (`F_01`, `F_11` and the input's effect on position and velocity).
#[derive(Clone, Copy, Debug)]
struct Slot {
    t: f64,
    y: f64,
    f01: f64,
    f11: f64,
    wp: f64,
    wv: f64,
}

/// The plain window's fit on the current window (see `LoadStepObserver::plain_fit`).
#[derive(Clone, Copy, Debug)]
struct PlainFit {
    l: [[f64; 3]; 3],
    beta: [f64; 3],
    sigma2: f64,
}

/// The finite-memory observer with load-step detection (see the module docs).
#[derive(Clone, Debug)]
pub struct LoadStepObserver {
    base: FiniteMemoryObserver,
    a: f64,
    b: f64,
    model: InputModel,
    coulomb: f64,
    coulomb_over_a: f64,
    dir_threshold: f64,
    span: f64,
    span_keep: f64,
    cap: usize,
    threshold: f64,
    min_step: f64,
    ring: VecDeque<Slot>,
    /// The step model in use and its step (`NaN`: none yet).
    h: f64,
    step_model: StepModel,
    t0: f64,
    y0: f64,
    last_t: f64,
    u_prev: f64,
    /// The direction the base observer's switch model uses for the next sample, and since when.
    direction: f64,
    direction_since: f64,
    /// The smallest nonzero change of the position between two samples seen.
    resolution: f64,
    /// The modelled step's time (relative), if any.
    step: Option<f64>,
    /// A candidate step time and the consecutive samples it has passed the test.
    pending: Option<(f64, usize)>,
    /// Consecutive samples a candidate must pass.
    confirm: usize,
    detections: u64,
    /// Scratch: `tau`, `psi`, `w` of the window.
    tau: Vec<f64>,
    psi: Vec<f64>,
    w: Vec<f64>,
}

impl LoadStepObserver {
    /// The observer for `config` (causal: `lag = 0`) that models steps of the disturbance of
    /// at least `min_step` (rad/s^2, `>= 0`) whose likelihood ratio exceeds `threshold`
    /// (`>= 1`; [`DEFAULT_STEP_THRESHOLD`]).
    pub fn new(
        config: FiniteMemoryConfig,
        threshold: f64,
        min_step: f64,
    ) -> Result<Self, ParamError> {
        in_range(
            "lag (step detection runs on the causal observer)",
            config.lag() as f64,
            0.0,
            0.0,
        )?;
        in_range("step-detection threshold", threshold, 1.0, 1e12)?;
        in_range("smallest load step (rad/s^2)", min_step, 0.0, 1e12)?;
        let base = FiniteMemoryObserver::new(config)?;
        let p = config.params();
        let cap = config.capacity();
        Ok(Self {
            base,
            a: p.a(),
            b: p.b(),
            model: config.input_model(),
            coulomb: config.coulomb(),
            coulomb_over_a: config.coulomb() / p.a(),
            dir_threshold: config.direction_threshold(),
            span: config.window(),
            span_keep: config.window() * (1.0 + SPAN_SLACK),
            cap,
            threshold,
            min_step,
            ring: VecDeque::with_capacity(cap + 1),
            h: f64::NAN,
            step_model: StepModel::new(p.a(), p.b(), config.step()),
            t0: 0.0,
            y0: 0.0,
            last_t: 0.0,
            u_prev: 0.0,
            direction: 0.0,
            direction_since: 0.0,
            resolution: f64::INFINITY,
            step: None,
            pending: None,
            confirm: CONFIRM,
            detections: 0,
            tau: Vec::with_capacity(cap + 1),
            psi: Vec::with_capacity(cap + 1),
            w: Vec::with_capacity(cap + 1),
        })
    }

    /// Whether the window's motion spans at least [`MIN_STEPS_MOVED`] of the position's
    /// resolution (the smallest change between two samples seen): with fewer, a quantized
    /// position's staircase looks like a step to the test.
    fn moves_enough(&self) -> bool {
        match (self.ring.front(), self.ring.back()) {
            (Some(a), Some(b)) => (b.y - a.y).abs() >= MIN_STEPS_MOVED * self.resolution,
            _ => false,
        }
    }

    /// Fewest samples after a candidate step time: [`MIN_AFTER`], and a fifth of the window.
    fn min_after(&self) -> usize {
        let nominal = self.cap.saturating_sub(8) / 2;
        MIN_AFTER.max(nominal / 10)
    }

    /// With a candidate step time confirmed at `samples` consecutive samples (>= 1; default
    /// [`CONFIRM`]).
    pub fn with_confirmation(mut self, samples: usize) -> Self {
        self.confirm = samples.max(1);
        self
    }

    /// Steps detected since construction.
    pub fn detections(&self) -> u64 {
        self.detections
    }

    /// The modelled step's time (the samples' time base), while one is in the window.
    pub fn modelled_step(&self) -> Option<f64> {
        self.step.map(|t| t + self.t0)
    }

    /// The plain observer underneath.
    pub fn base(&self) -> &FiniteMemoryObserver {
        &self.base
    }

    /// Record the sample (relative time `t`, position `y`, effective input `u_eff`) in the
    /// detector's window; `false` when its time does not increase (rejected).
    fn record(&mut self, t: f64, y: f64, u_eff: f64) -> bool {
        let slot = if self.ring.is_empty() {
            Slot {
                t,
                y,
                f01: 0.0,
                f11: 1.0,
                wp: 0.0,
                wv: 0.0,
            }
        } else {
            let h = t - self.last_t;
            if !(h > 0.0) {
                return false;
            }
            if h != self.h {
                self.h = h;
                self.step_model = StepModel::new(self.a, self.b, h);
            }
            let [wp, wv, _] = self.step_model.input_effect(self.model, self.u_prev, u_eff);
            let f = self.step_model.transition();
            Slot {
                t,
                y,
                f01: f[0][1],
                f11: f[1][1],
                wp,
                wv,
            }
        };
        if let Some(prev) = self.ring.back() {
            // The position's resolution: the smallest change between samples seen.
            let dy = (y - prev.y).abs();
            if dy > 0.0 && dy < self.resolution {
                self.resolution = dy;
            }
        }
        self.last_t = t;
        self.u_prev = u_eff;
        self.ring.push_back(slot);
        // The window of the base observer: the span, at most `capacity` samples.
        let keep_from = t - self.span_keep;
        while self.ring.len() > self.cap || self.ring.front().is_some_and(|s| s.t < keep_from) {
            self.ring.pop_front();
        }
        true
    }

    /// The window's `tau` (anchored at the newest sample), `psi`, and `w = y - z` (the
    /// zero-state response from the oldest sample); returns `z'` at the newest.
    fn fill_window(&mut self) -> f64 {
        let t_k = self.ring.back().map_or(0.0, |s| s.t);
        self.tau.clear();
        self.psi.clear();
        self.w.clear();
        let (mut zp, mut zv) = (0.0, 0.0);
        for (i, s) in self.ring.iter().enumerate() {
            if i > 0 {
                zp += s.f01 * zv + s.wp;
                zv = s.f11 * zv + s.wv;
            }
            let tau = s.t - t_k;
            self.tau.push(tau);
            self.w.push(s.y - zp);
        }
        for i in 0..self.tau.len() {
            let p = psi_of(self.b, self.tau[i]);
            self.psi.push(p);
        }
        zv
    }

    /// The scaled regressors `(1, tau/T, psi/T^2)` of sample `i`.
    fn x(&self, i: usize) -> [f64; 3] {
        let t = self.span;
        [1.0, self.tau[i] / t, self.psi[i] / (t * t)]
    }

    /// The likelihood-ratio test of the module docs on the current window: the best candidate
    /// step time and its ratio.
    /// The plain window's fit (`(1, tau/T, psi/T^2)`, scaled): the Cholesky factor of its
    /// normal matrix, its coefficients and its residual variance `RSS/(n - 3)`; computed once
    /// per sample and shared by the test, the evidence and the stepped estimate.
    fn plain_fit(&self) -> Option<PlainFit> {
        let n = self.tau.len();
        let mut m = [[0.0; 3]; 3];
        let mut c = [0.0; 3];
        for i in 0..n {
            let x = self.x(i);
            for r in 0..3 {
                for s in 0..3 {
                    m[r][s] += x[r] * x[s];
                }
                c[r] += x[r] * self.w[i];
            }
        }
        let l = cholesky(m)?;
        let beta = solve(&l, c);
        let rss: f64 = (0..n)
            .map(|i| {
                let r = self.residual(&beta, i);
                r * r
            })
            .sum();
        let sigma2 = rss / (n as f64 - 3.0);
        (sigma2 > 0.0).then_some(PlainFit { l, beta, sigma2 })
    }

    /// Sample `i`'s residual from the plain fit `beta`.
    fn residual(&self, beta: &[f64; 3], i: usize) -> f64 {
        let x = self.x(i);
        self.w[i] - (0..3).map(|k| beta[k] * x[k]).sum::<f64>()
    }

    fn test(&self, fit: &PlainFit) -> Option<(f64, f64)> {
        let n = self.tau.len();
        if n < 2 * MIN_AFTER + 4 {
            return None;
        }
        let PlainFit { l, beta, sigma2 } = *fit;
        // The suffix sums of (x x', x r) from the newest back.
        let t = self.span;
        let mut sxx = [[0.0; 3]; 3];
        let mut sxr = [0.0; 3];
        let mut best: Option<(f64, f64, f64, usize)> = None;
        let latest_back = MAX_BACK * t;
        for i in (0..n).rev() {
            let after = n - 1 - i;
            if after >= MIN_AFTER && -self.tau[i] <= latest_back {
                // Candidate t_c = t_i: q = a0 + a1 (tau/T) + a2 (psi/T^2) over the suffix, in
                // units of T^2 (`psi(tau + D) = psi(D) + psi'(D) tau + e^(-B D) psi(tau)`).
                let d = -self.tau[i];
                let e = libm::exp(-self.b * d);
                let a = [psi_of(self.b, d) / (t * t), psi_prime_of(self.b, d) / t, e];
                let mut xq = [0.0; 3];
                for r in 0..3 {
                    for s in 0..3 {
                        xq[r] += sxx[r][s] * a[s];
                    }
                }
                let qq: f64 = (0..3).map(|r| a[r] * xq[r]).sum();
                let qr: f64 = (0..3).map(|r| a[r] * sxr[r]).sum();
                let v = forward(&l, xq);
                let perp = qq - v.iter().map(|x| x * x).sum::<f64>();
                if perp > 1e-12 * qq {
                    // (sigma^2 is one factor for all: the best ratio is the best Lambda.) The
                    // step's size: `b3 = -d`, in units of T^2.
                    let ratio = qr * qr / perp;
                    if best.is_none_or(|(_, b, _, _)| ratio > b) {
                        best = Some((self.ring[i].t, ratio, qr / perp / (t * t), after));
                    }
                }
            }
            let x = self.x(i);
            let r = self.residual(&beta, i);
            for a in 0..3 {
                for b in 0..3 {
                    sxx[a][b] += x[a] * x[b];
                }
                sxr[a] += x[a] * r;
            }
        }
        // Declared only once the most likely step time is old enough and the step big enough
        // (until then the next sample tests again).
        let (tc, ratio, b3, after) = best?;
        (after >= self.min_after() && b3.abs() >= self.min_step).then_some((tc, ratio / sigma2))
    }

    /// `Lambda` of a step at `tc` on the current window (the evidence for a modelled step, as
    /// the window moves on).
    fn evidence(&self, fit: &PlainFit, tc: f64) -> Option<f64> {
        let t = self.span;
        let (mut qq, mut qr) = (0.0, 0.0);
        let mut xq = [0.0; 3];
        // (Only the samples after `tc` carry `q`.)
        let from = self.ring.partition_point(|s| s.t <= tc);
        for i in from..self.tau.len() {
            let x = self.x(i);
            let q = psi_of(self.b, self.ring[i].t - tc) / (t * t);
            qq += q * q;
            qr += q * self.residual(&fit.beta, i);
            for k in 0..3 {
                xq[k] += x[k] * q;
            }
        }
        let v = forward(&fit.l, xq);
        let perp = qq - v.iter().map(|x| x * x).sum::<f64>();
        (perp > 1e-12 * qq).then(|| qr * qr / perp / fit.sigma2)
    }

    /// The estimate with a step at `tc` (the module docs): velocity, acceleration, the
    /// disturbance's constant part after the step.
    fn stepped(&self, fit: &PlainFit, tc: f64, zv: f64, u_eff: f64) -> Option<(f64, f64, f64)> {
        let n = self.tau.len();
        let t = self.span;
        let t_k = self.ring.back()?.t;
        let mut m = [[0.0; 4]; 4];
        let mut c = [0.0; 4];
        for i in 0..n {
            let x3 = self.x(i);
            let dt = self.ring[i].t - tc;
            let q = if dt > 0.0 {
                psi_of(self.b, dt) / (t * t)
            } else {
                0.0
            };
            let x = [x3[0], x3[1], x3[2], q];
            for r in 0..4 {
                for s in 0..4 {
                    m[r][s] += x[r] * x[s];
                }
                c[r] += x[r] * self.w[i];
            }
        }
        let l = cholesky(m)?;
        let beta = solve(&l, c);
        let (b1, b2, b3) = (beta[1] / t, beta[2] / (t * t), beta[3] / (t * t));
        let p1 = psi_prime_of(self.b, t_k - tc);
        let velocity = zv + b1 + b3 * p1;
        // Is the step worth its variance? With `g` the velocity's gradient in the scaled
        // coefficients, the stepped velocity's variance is `sigma^2 |L^-1 g|^2`, the plain
        // one's `sigma^2 |L3^-1 g3|^2` (`L3`: the leading 3 x 3 block of `L`, the plain
        // fit's factor), and `E (v_plain - v_step)^2 = bias^2 + var_step - var_plain` (nested
        // fits; `L3` is the plain fit's own factor). The stepped estimate has the smaller
        // mean-square error when
        // `bias^2 > var_step - var_plain`, i.e. `E diff^2 > 2 (var_step - var_plain)`.
        let g = [0.0, 1.0 / t, 0.0, p1 / (t * t)];
        let var_step: f64 = forward(&l, g).iter().map(|x| x * x).sum();
        let var_plain: f64 = forward(&fit.l, [0.0, 1.0 / t, 0.0])
            .iter()
            .map(|x| x * x)
            .sum();
        let v_plain = zv + fit.beta[1] / t;
        let diff = v_plain - velocity;
        if diff * diff <= 2.0 * fit.sigma2 * (var_step - var_plain) {
            return None;
        }
        let constant = -(b2 + self.b * b1) - b3;
        let acceleration = self.a * u_eff - self.b * velocity - constant;
        Some((velocity, acceleration, constant))
    }
}

impl StateEstimator for LoadStepObserver {
    fn update(&mut self, s: Sample) -> Estimate {
        if !s.is_finite() {
            return self.base.update(s);
        }
        if self.ring.is_empty() {
            self.t0 = s.t;
            self.y0 = s.position;
        }
        let (t, y) = (s.t - self.t0, s.position - self.y0);
        let dir = self.direction;
        let u_eff = s.input - self.coulomb_over_a * dir;
        let est = self.base.update(s);
        if !self.record(t, y, u_eff) {
            return est;
        }
        if est.ready {
            let d = direction_of(est.velocity, self.dir_threshold);
            if d != self.direction {
                self.direction_since = t;
            }
            self.direction = d;
        } else {
            // (A start, a restart after a long step: nothing is modelled.)
            self.step = None;
            self.pending = None;
            return est;
        }
        if let Some(tc) = self.step {
            if t - self.span_keep > tc {
                // The step has left the window: the plain window is exact again.
                self.step = None;
                return est;
            }
        }
        // The test assumes the window's model exact but for the step: it runs only while the
        // motor has moved one way over the whole window (a reversal or a standstill in it
        // brings the switch model's own errors, which a step would only mimic).
        if self.step.is_none()
            && (self.direction == 0.0
                || t - self.direction_since <= self.span_keep
                || !self.moves_enough())
        {
            self.pending = None;
            return est;
        }
        let zv = self.fill_window();
        let Some(fit) = self.plain_fit() else {
            self.pending = None;
            return est;
        };
        if let Some(tc) = self.step {
            // The step time refined as the evidence grows: the sample time within
            // `REFINE_SPREAD` samples of it with the largest Lambda. A step the window no
            // longer supports (a false alarm fades) leaves the plain window.
            let i = self.ring.partition_point(|s| s.t < tc);
            let lo = i.saturating_sub(REFINE_SPREAD);
            let hi = (i + REFINE_SPREAD + 1).min(self.ring.len());
            let best = (lo..hi)
                .filter_map(|j| {
                    let t = self.ring[j].t;
                    self.evidence(&fit, t).map(|l| (t, l))
                })
                .max_by(|a, b| a.1.total_cmp(&b.1));
            match best {
                Some((t, l)) if l > 0.5 * self.threshold => self.step = Some(t),
                _ => {
                    self.step = None;
                    return est;
                }
            }
        }
        if self.step.is_none() {
            // A step is declared when the same step time (to a few samples) passes the test at
            // CONFIRM consecutive samples: a real step's evidence grows at a fixed time, an
            // artefact's (quantization, a reversal) wanders.
            match self.test(&fit) {
                Some((tc, lambda)) if lambda > self.threshold => {
                    let same = self
                        .pending
                        .is_some_and(|(p, _)| (p - tc).abs() <= CONFIRM_SPREAD * self.h);
                    let count = if same {
                        self.pending.map_or(1, |(_, c)| c + 1)
                    } else {
                        1
                    };
                    self.pending = Some((tc, count));
                    if count < self.confirm {
                        return est;
                    }
                    self.pending = None;
                    self.step = Some(tc);
                    self.detections += 1;
                }
                _ => {
                    self.pending = None;
                    return est;
                }
            }
        }
        let tc = self.step.expect("set above");
        match self.stepped(&fit, tc, zv, u_eff) {
            Some((velocity, acceleration, constant)) => Estimate::ready(velocity, acceleration)
                .with_disturbance(constant + self.coulomb * dir),
            None => est,
        }
    }

    fn reset(&mut self) {
        self.base.reset();
        self.ring.clear();
        self.step = None;
        self.pending = None;
        self.direction = 0.0;
        self.h = f64::NAN;
    }
}

/// The Cholesky factor `L` (`L L' = m`) of a symmetric positive definite matrix; `None` when
/// it is not (to rounding): [`crate::linalg::cholesky`].
fn cholesky<const N: usize>(mut m: [[f64; N]; N]) -> Option<[[f64; N]; N]> {
    crate::linalg::cholesky(m.as_flattened_mut(), N).then_some(m)
}

/// `L^-1 v` ([`crate::linalg::forward`]).
fn forward<const N: usize>(l: &[[f64; N]; N], mut v: [f64; N]) -> [f64; N] {
    crate::linalg::forward(l.as_flattened(), N, &mut v);
    v
}

/// `(L L')^-1 v`.
fn solve<const N: usize>(l: &[[f64; N]; N], v: [f64; N]) -> [f64; N] {
    let y = forward(l, v);
    let mut x = [0.0; N];
    for i in (0..N).rev() {
        let mut s = y[i];
        for k in i + 1..N {
            s -= l[k][i] * x[k];
        }
        x[i] = s / l[i][i];
    }
    x
}

#[cfg(test)]
#[path = "steps_tests.rs"]
mod tests;
