//! The finite-memory estimate on the samples' own time stamps: exact on any grid, O(1) per
//! sample (amortised), of minimum variance on those times.
//!
//! ## The window's model on an uneven grid
//! The window at the newest sample `t_k` holds the samples with `t_k - T <= t_i <= t_k` (a
//! closed span, with a relative slack of `1e-6 T` on the left so that a uniform grid whose
//! `T` is a multiple of the step holds `T/h + 1` samples whatever the rounding of its stamps;
//! the count varies with the grid). Let `z(t)` be the zero-state response of
//! `z'' + B z' = A u(t)` to the input since some time before the window (each accumulator
//! below keeps its own, started with it), `u(t)` interpolated between the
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
//! per sample). Two accumulators take turns, as in [`super::sliding`]: each is anchored at
//! its first sample, fills for one window span, serves (holds exactly the window) for one span
//! and is then started afresh, so no sum lives longer than two spans and rounding never
//! accumulates over a run. Each accumulator also keeps its own zero-state response `z`,
//! started at zero with it (a response from another start differs by a free motion, which
//! the regression absorbs), so `z` and `w` stay the size of the motion over two spans and an
//! absurd input leaves with the accumulator that saw it; positions enter relative to the
//! accumulator's first `w`, so an encoder offset or hours of turning one way cost nothing
//! (a test: an input of 1e300 is forgotten two spans later). The solve is a centred `2 x 2`
//! system (Cramer's rule): a few dozen flops and two divisions per sample. Where the window
//! is very long against the motor's time constant (`B T > 4.6`) the exponential part of
//! `psi` near the window's start sinks towards the rounding of sums anchored before it
//! (their relative precision is about `eps e^(2 B T)`: `5e-10` in the bound at `B T = 3`):
//! there the queue below slides the sums. The window re-summed at every sample (O(N),
//! anchored at the window's oldest sample: [`WindowObserver::force_direct`]) is the reference
//! the tests compare both with, and serves beyond `B T = 200`.
//!
//! ## The queue (long windows)
//! For `4.6 < B T <= 200` (`engine/queue.rs`) the sums slide in amortised O(1) per sample,
//! with no term small against what it is added to.
//!
//! *The basis.* For any anchor `a`, `psi(t - a) = (e^(-B (t - a)) - 1 + B (t - a))/B^2`, so
//! the columns `(1, tau_a, psi(tau_a))` span the same space as `(1, tau, E)` with
//! `tau = t - t_b` and `E = e^(-B (t - t_b))`, for any `t_b`: the least-squares fit, its
//! estimates and its bound are the same in either basis. Writing `w = c0 + c1 tau + c2 E`,
//! the model above gives `c1 = b1 + b2/B = -Gamma/B` and `c2 = b2 e^(-B (t_b - a))/B^2`, so
//!
//! ```text
//! theta'(t_k) = z'(t_k) + c1 - B c2 E_k,   Gamma = -B c1,   theta''(t_k) = A u_k - B theta'(t_k) - Gamma
//! ```
//!
//! and the bound's `g` is `(1, -B E_k)` for the velocity, `(0, B^2 E_k)` for the acceleration
//! and `(B, 0)` for `Gamma`, `V` the centred Gram matrix of `(tau, E)`. The solve is the same
//! Cramer's rule on the sums times `N` (one division).
//!
//! *The anchor.* `t_b` is the first sample of the back (below), never before the window's
//! oldest sample: on the window `E` runs from `e^(-B T)` at the newest up to `e^(B T)` at the
//! oldest, largest where the exponential column carries its information (the window's first
//! `1/B`). Anchored before the window, as the accumulators are, that part shrinks below the
//! rounding of the rest; anchored after it, it dominates, and the centred Gram matrix of
//! `(tau, E)` (two columns far from collinear) keeps the conditioning of the problem itself.
//! The range of `E^2`, `e^(-2 B T)` to `e^(2 B T)`, stays within `f64` (its sums over `1e7`
//! samples, and the solve's products) up to `B T = 200`.
//!
//! *Front and back.* The window is a front, the samples it held at the latest flip, followed
//! by a back, the samples since (a queue of two stacks). The back's sums take one addition
//! per sample. The front's terms (`tau < 0`, `E >= 1`, `w`) do not change between flips, so
//! the sums from any front sample to the front's end (suffix sums) are plain sums: computed
//! at the flip from the front's last sample back to its oldest, and kept at every third
//! sample, in the spare fields of that slot and the next two (`w[1]`, `f`, `e[1]`: the slot
//! stays 72 bytes). The window's sums are the back's, plus the suffix sums at the oldest
//! sample's next checkpoint, plus the (at most two) samples before it. When the front is
//! empty, the window but its newest sample becomes the front (`N` additions) and the newest
//! starts a new back; the front it makes lasts until its samples have left, about one
//! window span, so each sample enters one back and one flip's pass: O(1) amortised (per
//! sample one addition to the back, at most two more, two merges and the solve).
//!
//! *The response.* `w = y - z` needs one `z` for all the window's samples. Each back starts a
//! response of its own at its first sample (0 there, so `w = y`); the front's samples keep
//! their `w` in the previous back's. At `t_b` the two differ by the front's state `(zp, zv)`,
//! and after it by that state's free motion (`x'' + B x' = 0`, which the sampled model
//! follows to rounding): `z_front = z_back + zp + zv (1 - E)/B`. So a back sample's `w` in the
//! front's response, relative to the front's reference `w_f`, is
//! `(w - w_b) + (w_b - w_f - zp - zv/B) + (zv/B) E` (`w_b` the back's first `w`): in the basis,
//! added as each sample enters the back; and the front's velocity is `z_back' + zv E`. Each
//! response serves two spans (the back's, then the front's), so `z` and `w` stay the size of
//! the motion over two spans and an absurd input leaves with the responses that saw it (a
//! test: an input of `1e300` is forgotten three spans later). When the stored directions
//! change (the switch model's start-up backfill) and before the re-sum takes over
//! (`force_direct`), one response runs afresh from the window's oldest sample (O(N), once).
//!
//! *Stored terms.* A back slot keeps its `E` (`e[0]`, a running product of the steps'
//! `e^(-B h)` from the back's first sample) and its `w` in the back's response (`w[0]`); the
//! flip turns them in place into the front's terms (`E` divided by the old back's `E` at the
//! new `t_b`, `w` less the front's reference), which later samples read as they are.
//!
//! *Agreement* with the re-sum (tests, three minutes at 1 kHz with `+-20 %` jitter, gaps, a
//! reset, reversals under the switch model and a `1e4` rad offset): velocity to `7e-13` of
//! itself at `B T = 15` and `2e-11` at `B T = 46`, acceleration to `4e-14`, the disturbance to
//! `6e-10` of `max(|Gamma|, 1)` and the bounds to `2e-10` (the re-sum's own rounding: its
//! `(tau, psi)` basis is the worse conditioned).
//!
//! ## The uniform fast path
//! Where the window is a uniform grid at the nominal step (every step in it within `1e-7` of
//! it, as many samples as the precomputed kernels have, and a span within `5e-8` of theirs:
//! f64 rounding of the stamps passes, a clock off by a larger constant fraction does not;
//! within it the kernels' velocity is off by at most that fraction of itself), the
//! estimate is the same as the
//! kernels' FIR ([`crate::FiniteMemoryKernels`]: the same window and model), and the kernels'
//! own O(1) sliding form ([`super::sliding`]) computes it for half the cost; the accumulators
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
//! relative `1e-7` share one model, corrected to first order in their difference (with
//! `d/dh [h^k phi_k(B h)] = h^(k-1) phi_(k-1)(B h)`), so a uniform log pays for one model
//! whatever the rounding of its stamps. A model off by `delta` of its step would perturb the
//! state by about `delta h (theta', theta'')` per step; what happened before the window is a
//! change of its initial state, to which the estimate is blind, so only the window's own
//! steps count: uncorrected, the velocity would move by about `delta` of itself; corrected,
//! by about `delta^2` (a test: a clock 5e-8 fast at 100 rad/s, 4e-10 rad/s).
//! A reset forgets the step model too, so what
//! follows it depends on nothing before it. A sample whose time does not increase is
//! rejected (state unchanged). Steps of any length are exact; what a gap does to the window
//! (fewer samples, or none) is the caller's decision to accept or to restart.
//!
//! ## Start-up and sample count
//! After a (re)start nothing is reported until the samples span the window (`t_k - t_start >=
//! T`, with the same slack; or the shorter start-up span of
//! [`FiniteMemoryConfig::with_startup`], from which the estimate is that of the window that
//! exists, all samples since the start, growing into the full one), and never while the window holds fewer than
//! [`MIN_SAMPLES`](super::MIN_SAMPLES) samples. A step longer than the window empties it: it fills afresh from the sample after
//! the step, as after a restart, and reports again once the new samples span the window. A
//! shorter gap only leaves the window with fewer samples. The window holds at most the
//! ring's length of samples: when more arrive within one span the oldest leave early,
//! [`TimeWindow::shortened`] counts them, and no window that misses one is reported (a fixed
//! ring that is too small gives samples without an estimate, never a shorter window in
//! silence). [`super::FiniteMemoryObserver`], which owns its ring, grows it instead.

use super::engine::TimeWindow;
#[cfg(feature = "alloc")]
use super::engine::Uniform;
use super::sums::{check_ring_len, WindowSlot};
use super::FiniteMemoryConfig;
use crate::estimator::{Estimate, PerOutput, Sample, StateEstimator};
use crate::params::{in_range, ParamError};

/// The causal finite-memory observer on storage the caller provides: no heap, `no_std`
/// without `alloc`, the same estimate as [`super::FiniteMemoryObserver`] (which wraps one
/// over a `Vec` and adds the uniform fast path), exact on the samples' own time stamps.
///
/// ```
/// use algobs::{FiniteMemoryConfig, MotorParams, Sample, StateEstimator, WindowObserver, WindowSlot};
///
/// let config = FiniteMemoryConfig::new(MotorParams::PAPER, 0.05, 1e-3);
/// // A static ring of config.capacity() samples (2 x 51 + 8 = 110) is enough for any steps
/// // down to half the nominal one.
/// let mut ring = [WindowSlot::default(); 110];
/// let mut observer = WindowObserver::new(config, &mut ring[..])?;
/// let mut last = None;
/// for k in 0..100 {
///     let t = k as f64 * 1e-3;
///     // Coasting at 3 rad/s with V = (B 3 + mu)/A.
///     last = observer
///         .update(Sample::new(t, 3.0 * t, (15.14 * 3.0 + 2.0) / 61.14))
///         .state();
/// }
/// let (velocity, _) = last.unwrap();
/// assert!((velocity - 3.0).abs() < 1e-9);
/// # Ok::<(), algobs::ParamError>(())
/// ```
#[derive(Clone, Debug)]
pub struct WindowObserver<S> {
    window: TimeWindow<S>,
    /// The friction-switch model's `mu` (0: none) and its direction threshold.
    coulomb: f64,
    threshold: f64,
    /// Direction of the latest estimate.
    direction: f64,
}

impl<S: AsRef<[WindowSlot]> + AsMut<[WindowSlot]>> WindowObserver<S> {
    /// An observer for `config` on the ring `ring`, whose length is the most samples a window
    /// holds (at least [`MIN_SAMPLES`](super::MIN_SAMPLES) + 1;
    /// [`FiniteMemoryConfig::capacity`] is the size that holds any steps down to half the
    /// nominal one; `config.max_samples()` is not used). The configuration must be causal
    /// (`lag = 0`).
    pub fn new(config: FiniteMemoryConfig, ring: S) -> Result<Self, ParamError> {
        config.validate()?;
        in_range(
            "lag (the window observer is causal; the centred smoother needs FiniteMemoryObserver)",
            config.lag() as f64,
            0.0,
            0.0,
        )?;
        check_ring_len(ring.as_ref().len())?;
        let p = config.params();
        Ok(Self {
            window: TimeWindow::new(
                p.a(),
                p.b(),
                (config.window(), config.startup()),
                config.input_model(),
                config.coulomb() / p.a(),
                ring,
            ),
            coulomb: config.coulomb(),
            threshold: config.direction_threshold(),
            direction: 0.0,
        })
    }

    /// Serve uniform windows by the precomputed kernels' sliding form (see the module docs).
    #[cfg(feature = "alloc")]
    pub(crate) fn with_uniform(mut self, fast: Uniform) -> Self {
        self.window = self.window.with_uniform(fast);
        self
    }

    /// [`update`](StateEstimator::update) with the direction of motion at the new sample given
    /// by the caller (`+1`, `-1` or `0`) instead of taken from the latest estimate (an encoder's
    /// count direction, or a first pass over a log).
    pub fn update_with_direction(&mut self, s: Sample, direction: f64) -> Estimate {
        self.update_with(s, Some(direction.clamp(-1.0, 1.0)))
    }

    #[inline(always)]
    fn update_with(&mut self, s: Sample, given_direction: Option<f64>) -> Estimate {
        if !s.is_finite() {
            return Estimate::NOT_READY;
        }
        let direction = given_direction.unwrap_or(self.direction);
        let Some(mut out) = self.window.push(s.t, s.position, s.input, direction) else {
            return Estimate::NOT_READY;
        };
        // The direction the newest sample's switch model used (after a backfill, its new one).
        let mut newest = direction;
        if self.coulomb > 0.0 && given_direction.is_none() && self.window.estimates() == 1 {
            // The first window since the (re)start was stored with direction 0 (unknown): give
            // its samples the direction of the first estimate and estimate again, so that a
            // start in motion is not biased for two windows.
            let d1 = direction_of(out[0], self.threshold);
            if d1 != 0.0 {
                if let Some(o) = self.window.backfill_direction(d1, self.threshold) {
                    out = o;
                    newest = d1;
                }
            }
        }
        let [velocity, acceleration, constant] = out;
        // (Only the switch model uses the direction: without it the next sample need not wait
        // for this estimate.)
        if self.coulomb > 0.0 {
            self.direction = direction_of(velocity, self.threshold);
        }
        // Total disturbance: the switch model's friction at the newest sample plus the
        // estimated constant part.
        let friction = if self.coulomb == 0.0 {
            0.0
        } else {
            self.coulomb * newest
        };
        Estimate::ready(velocity, acceleration).with_disturbance(constant + friction)
    }

    /// For the latest estimate, the standard deviations of velocity, acceleration and
    /// disturbance per unit of white position noise: the Cramer-Rao bound of the window on its
    /// own time stamps, which the estimate attains. `None` before the first estimate.
    pub fn bound_factors(&self) -> Option<PerOutput<f64>> {
        self.window.bound_factors().map(PerOutput::from_array)
    }

    /// Samples that left the window early because the ring was full.
    pub fn shortened(&self) -> u64 {
        self.window.shortened()
    }

    /// Samples in the current window.
    pub fn window_samples(&self) -> usize {
        self.window.len()
    }

    /// Whether the sums slide, by the accumulators or (for `B T > 4.6`) the queue; else the
    /// window is re-summed at every sample.
    pub fn is_sliding(&self) -> bool {
        self.window.is_sliding()
    }

    /// Re-sum the window at every sample (the reference computation); carries on without a
    /// break.
    pub fn force_direct(&mut self) {
        self.window.force_direct();
    }

    /// Whether the latest estimate came from the uniform kernels' sliding form.
    pub fn serves_uniform_kernels(&self) -> bool {
        self.window.serves_uniform()
    }
}

#[cfg(feature = "alloc")]
impl WindowObserver<alloc::vec::Vec<WindowSlot>> {
    /// Before a sample at time `t`: when it would push a sample still inside its window out of
    /// the ring for room, grow the ring (it doubles, up to `limit` slots). `false` when the
    /// ring is at `limit` or the memory cannot be had: the sample then shortens the window, and
    /// the windows that miss a sample are not reported.
    pub(crate) fn make_room(&mut self, t: f64, limit: usize) -> bool {
        if !self.window.would_shorten(t) {
            return true;
        }
        let cap = self.window.capacity();
        let new_cap = cap.saturating_mul(2).min(limit);
        new_cap > cap && self.window.grow(new_cap)
    }

    /// The ring's length (the most samples its window holds now).
    pub(crate) fn capacity(&self) -> usize {
        self.window.capacity()
    }
}

impl<S: AsRef<[WindowSlot]> + AsMut<[WindowSlot]>> StateEstimator for WindowObserver<S> {
    fn update(&mut self, s: Sample) -> Estimate {
        self.update_with(s, None)
    }

    fn reset(&mut self) {
        self.window.reset();
        self.direction = 0.0;
    }

    fn bound_factors(&self) -> Option<PerOutput<f64>> {
        WindowObserver::bound_factors(self)
    }
}

/// The direction of motion for the switch model: the sign of `velocity` beyond `threshold`
/// (`>= 0`), else 0 (standstill, or not sure).
pub fn direction_of(velocity: f64, threshold: f64) -> f64 {
    if velocity > threshold && velocity > 0.0 {
        1.0
    } else if velocity < -threshold && velocity < 0.0 {
        -1.0
    } else {
        0.0
    }
}
