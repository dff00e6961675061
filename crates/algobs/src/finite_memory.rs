//! A finite-memory (sliding-window) algebraic observer: exact on samples, minimum variance.
//!
//! ## Model inside a window
//! Over a window of `N = n + 1` samples `t_j = t_0 + j h` (`tau_j = j h`, `T = n h`), with the
//! input known and a constant disturbance `Gamma`, every sampled trajectory of
//! `theta'' + B theta' + Gamma = A u` is exactly
//!
//! ```text
//! theta_j = c0 + c1 tau_j phi1(-B tau_j) - Gamma tau_j^2 phi2(-B tau_j) + (L u)_j
//! ```
//!
//! with `c0 = theta(t_0)`, `c1 = theta'(t_0)`, `phi1(-x) = (1 - e^-x)/x`,
//! `phi2(-x) = (x - 1 + e^-x)/x^2` (so `tau phi1(-B tau) = (1 - e^(-B tau))/B` and
//! `tau^2 phi2(-B tau) = r(tau) = tau/B - (1 - e^(-B tau))/B^2` of the design notes, both well
//! defined at `B = 0`), and `L` the zero-state response of the *sampled* model to the window's
//! inputs, computed exactly for the input's behaviour between samples ([`InputModel`]):
//! with `x = B h`, `Phi = [[1, h phi1(-x)], [0, e^-x]]`, `G0 = A h [h phi2(-x), phi1(-x)]`,
//! `G1 = A h [h phi3(-x), phi2(-x)]`,
//! - zero-order hold (the sample's input acted over the interval ending at it):
//!   `s_(j+1) = Phi s_j + G0 u_(j+1)`;
//! - smooth input (linear between samples, first-order hold):
//!   `s_(j+1) = Phi s_j + (G0 - G1) u_j + G1 u_(j+1)`.
//!
//! So `y = X beta + L u + noise` with `beta = (c0, c1, Gamma)`.
//!
//! ## Estimator
//! Velocity, acceleration and disturbance at the window's end are `q = g' beta + l' u`
//! (velocity: `g = (0, e^-BT, -T phi1(-BT))`, `l` the zero-state velocity; acceleration:
//! `theta'' = A u_n - B theta' - Gamma`; disturbance: `g = (0, 0, 1)`). Every linear estimator
//! that is exact for all `beta` (the annihilation principle of the paper, over a moving window)
//! is `q = k'(y - L u) + l'u` with `X'k = g`; the one of least variance under white position noise
//! is the Gauss-Markov choice `k = X (X'X)^-1 g`, with variance `sigma^2 g'(X'X)^-1 g`, which for
//! Gaussian noise is the Cramer-Rao bound of the window ([`FiniteMemoryKernels::bound`]). It is
//! two FIR kernels per output: `k` on the positions and `m = l - L'k` on the inputs, computed once
//! (in `O(N)`, with the adjoint recursion of the sampled model for `L'k`). References:
//! Fliess & Sira-Ramirez (ESAIM COCV 2003) for the annihilation; Shmaliy (IEEE TSP 2009) for
//! unbiased finite-memory estimators.
//!
//! ## The causal observer on real time stamps
//! The kernels above are those of a uniform grid. The causal observer (`lag = 0`) computes the
//! same estimate on the samples' own times instead, whatever the steps (jitter, rounded
//! stamps, dropped samples, gaps): the window is the span `[t_k - T, t_k]`, the model is the
//! same regression, and its nine sums slide in O(1) per sample; the derivation is in the
//! module docs of `time_window.rs` beside this file. On a uniform grid it equals the
//! kernels' FIR to rounding. The centred smoother (`lag > 0`) runs the kernels' direct FIR and
//! needs a uniform grid: it restarts where a step is more than 10 % off `step`.
//!
//! ## Floating point
//! `k` sums to zero (`1'k = g_0 = 0`), so the newest position is subtracted before the dot
//! product of the direct FIR; the causal observer takes positions relative to the first one
//! since its (re)start and to each accumulator's first: a constant added to `theta` (an
//! encoder offset, or hours of turning one way) leaves the estimate unchanged in floating
//! point as well.
//!
//! ## Friction reversals and standstill
//! With [`FiniteMemoryConfig::coulomb`] set (`mu > 0`), the Coulomb friction `mu sign(theta')`
//! is moved into the input: each sample's input is stored as `u - (mu/A) s`, with `s` the
//! direction of the latest velocity estimate (`+1`, `-1`, or `0` when its magnitude is below
//! [`FiniteMemoryConfig::direction_threshold`]). The remaining `Gamma` is then the offset
//! (plus any error in `mu`), which is constant across a reversal, and the window stays exact
//! through it. At standstill (`s = 0`) the static friction is whatever balances the drive; it
//! is constant while the input is, and is then absorbed by `Gamma`. Without `coulomb`, a window
//! that straddles a reversal is biased until the reversal has left it (one window).
//!
//! ## Validity
//! The causal observer accepts any increasing times; what to do with a gap is the caller's
//! decision (`reset` restarts). A start, a restart, and a step longer than the window report
//! nothing until the samples span the window again.

use alloc::vec;
use alloc::vec::Vec;

use crate::estimator::InputModel;
use crate::estimator::{Estimate, Sample, StateEstimator};
use crate::params::{in_range, non_negative, positive, MotorParams, ParamError};
use crate::sliding::SlidingKernels;
use crate::time_window::{TimeWindow, Uniform};

pub use crate::phi::phi;

/// Configuration of a [`FiniteMemoryObserver`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FiniteMemoryConfig {
    /// The motor model (`A`, `B`).
    pub params: MotorParams,
    /// Window length `T` (s), at least 3 nominal steps: the causal observer's window is the
    /// time span `[t_k - T, t_k]`.
    pub window: f64,
    /// Nominal sampling step `h` (s). The causal observer (`lag = 0`) runs on the samples' own
    /// times, whatever the steps; `step` only sizes its buffers ([`Self::capacity`]). The
    /// uniform kernels ([`FiniteMemoryKernels`]: the bound of a uniform grid, the batch path,
    /// the centred smoother) are for this step.
    pub step: f64,
    /// How the input acts between samples.
    pub input_model: InputModel,
    /// Coulomb coefficient `mu` of the friction-switch model (0: no switch model).
    pub coulomb: f64,
    /// Velocity magnitude below which the direction is taken as 0 (standstill).
    pub direction_threshold: f64,
    /// Samples between the window's end and the time the estimate is for: 0 for the causal
    /// observer (the estimate is for the newest sample), `n/2` for a centred smoother whose
    /// estimate is for the middle of the window (delayed by `lag` samples, lower variance; for
    /// logs, not loops). Exactness holds for any lag.
    pub lag: usize,
    /// Most samples the causal observer's window holds; 0: [`Self::capacity`]'s default,
    /// `2 N + 8` with `N` the samples of a uniform window (room for steps down to half the
    /// nominal one). When more samples arrive within one span, the oldest leave early.
    pub max_samples: usize,
}

impl FiniteMemoryConfig {
    /// A configuration without friction-switch model, smooth input.
    pub fn new(params: MotorParams, window: f64, step: f64) -> Self {
        Self {
            params,
            window,
            step,
            input_model: InputModel::Smooth,
            coulomb: 0.0,
            direction_threshold: 0.0,
            lag: 0,
            max_samples: 0,
        }
    }

    /// The causal observer's ring size: [`Self::max_samples`], or `2 N + 8` when it is 0.
    pub fn capacity(&self) -> usize {
        if self.max_samples > 0 {
            self.max_samples
        } else {
            2 * self.samples() + 8
        }
    }

    /// Number of samples in a window, `round(T/h) + 1`.
    pub fn samples(&self) -> usize {
        libm::round(self.window / self.step) as usize + 1
    }

    /// Check the configuration.
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("window", self.window)?;
        positive("step", self.step)?;
        non_negative("Coulomb coefficient of the switch model", self.coulomb)?;
        non_negative("direction threshold", self.direction_threshold)?;
        // (Samples in a uniform window at the nominal step: round(T/h) + 1.)
        let n = self.window / self.step;
        in_range(
            "window/step (the nominal steps in a window: it holds window/step + 1 samples)",
            n,
            3.0,
            1e7,
        )?;
        in_range(
            "lag (samples between the window's end and the estimate)",
            self.lag as f64,
            0.0,
            self.samples() as f64 - 1.0,
        )?;
        Ok(())
    }
}

/// The precomputed kernels of one window (immutable; share them between observers).
#[derive(Clone, Debug, PartialEq)]
pub struct FiniteMemoryKernels {
    config: FiniteMemoryConfig,
    /// Position kernels for velocity, acceleration, disturbance; index 0 is the oldest sample.
    position: [Vec<f64>; 3],
    /// Input kernels, same layout.
    input: [Vec<f64>; 3],
    /// `g'(X'X)^-1 g` for the three outputs.
    variance_factor: [f64; 3],
}

impl FiniteMemoryKernels {
    /// Compute the kernels (allocates `6 N` numbers).
    pub fn new(config: FiniteMemoryConfig) -> Result<Self, ParamError> {
        config.validate()?;
        let (a, b, h) = (config.params.a(), config.params.b(), config.step);
        let n1 = config.samples();
        let n = n1 - 1;
        let t_end = n as f64 * h;
        // Columns of X, scaled by 1, 1/T, 1/T^2 for conditioning (the scale cancels in k).
        let col = |j: usize| {
            let tau = j as f64 * h;
            let u = tau / t_end;
            [1.0, u * phi(1, b * tau), -u * u * phi(2, b * tau)]
        };
        let mut xtx = [[0.0; 3]; 3];
        for j in 0..n1 {
            let x = col(j);
            for r in 0..3 {
                for c in 0..3 {
                    xtx[r][c] += x[r] * x[c];
                }
            }
        }
        // The estimate is for sample `at` of the window (the end for the causal observer).
        let at = n - config.lag;
        let t_at = at as f64 * h;
        let e = libm::exp(-b * t_at);
        // g in the scaled parametrisation beta_s = (c0, c1 T, Gamma T^2).
        let g_vel = [0.0, e / t_end, -t_at * phi(1, b * t_at) / (t_end * t_end)];
        let g_acc = [
            0.0,
            -b * e / t_end,
            (b * t_at * phi(1, b * t_at) - 1.0) / (t_end * t_end),
        ];
        let g_dist = [0.0, 0.0, 1.0 / (t_end * t_end)];
        let gs = [g_vel, g_acc, g_dist];
        let mut position: [Vec<f64>; 3] = [vec![0.0; n1], vec![0.0; n1], vec![0.0; n1]];
        let mut variance_factor = [0.0; 3];
        for (q, g) in gs.iter().enumerate() {
            let coef = crate::sliding::solve(xtx, *g).ok_or(ParamError::Singular {
                what: "the window's regression cannot separate its three unknowns",
            })?;
            variance_factor[q] = g[0] * coef[0] + g[1] * coef[1] + g[2] * coef[2];
            for (j, k) in position[q].iter_mut().enumerate() {
                let x = col(j);
                *k = x[0] * coef[0] + x[1] * coef[1] + x[2] * coef[2];
            }
        }
        // Sampled model over one step.
        let step = crate::phi::StepModel::new(a, b, h);
        let phi_m = [[step.f[0][0], step.f[0][1]], [0.0, step.f[1][1]]];
        let (g0, g1) = (step.g0, step.g1);
        let gd = [g0[0] - g1[0], g0[1] - g1[1]];
        let dot = |p: [f64; 2], q: [f64; 2]| p[0] * q[0] + p[1] * q[1];
        // Phi' v.
        let adj = |v: [f64; 2]| [phi_m[0][0] * v[0], phi_m[0][1] * v[0] + phi_m[1][1] * v[1]];
        // Weight of input sample i on a functional whose adjoint vectors are `cur` at i and
        // `next` at i + 1, `last` its last sample: a held input carries sample i over the step
        // ending at i (G0); a linear one splits it between the step ending at i (G1) and the
        // step starting at i (G0 - G1).
        let weight = |i: usize, last: usize, cur: [f64; 2], next: [f64; 2]| match config.input_model
        {
            InputModel::ZeroOrderHold => {
                if i >= 1 {
                    dot(g0, cur)
                } else {
                    0.0
                }
            }
            InputModel::Smooth => {
                (if i >= 1 { dot(g1, cur) } else { 0.0 })
                    + if i < last { dot(gd, next) } else { 0.0 }
            }
        };
        // Input weights on a linear functional d of the state at sample `at`, from the backward
        // (adjoint) recursion: cur = (Phi')^(at-i) d.
        let end_weights = |d: [f64; 2]| {
            let mut w = vec![0.0; n1];
            let (mut cur, mut next) = (d, [0.0; 2]);
            for i in (0..=at).rev() {
                w[i] = weight(i, at, cur, next);
                next = cur;
                cur = adj(cur);
            }
            w
        };
        let l_vel = end_weights([0.0, 1.0]);
        let mut input: [Vec<f64>; 3] = [vec![0.0; n1], vec![0.0; n1], vec![0.0; n1]];
        for q in 0..3 {
            // (L'k)_i = sum_(j >= i) L_ji k_j by the adjoint recursion lambda_i = c k_i + Phi' lambda_(i+1).
            let k = &position[q];
            let mut lam = [0.0; 2];
            let mut lam_next = [0.0; 2];
            let mut ltk = vec![0.0; n1];
            for i in (0..n1).rev() {
                let prev = lam;
                let pl = adj(prev);
                lam = [k[i] + pl[0], pl[1]];
                if i < n {
                    lam_next = prev;
                }
                ltk[i] = weight(i, n, lam, lam_next);
            }
            for i in 0..n1 {
                let l = match q {
                    0 => l_vel[i],
                    1 => -b * l_vel[i] + if i == at { a } else { 0.0 },
                    _ => 0.0,
                };
                input[q][i] = l - ltk[i];
            }
        }
        Ok(Self {
            config,
            position,
            input,
            variance_factor,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &FiniteMemoryConfig {
        &self.config
    }

    /// Samples per window.
    pub fn len(&self) -> usize {
        self.position[0].len()
    }

    /// Never true: a window holds at least four samples.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Position kernels (velocity, acceleration, disturbance), oldest sample first.
    pub fn position_kernels(&self) -> &[Vec<f64>; 3] {
        &self.position
    }

    /// Input kernels, oldest sample first.
    pub fn input_kernels(&self) -> &[Vec<f64>; 3] {
        &self.input
    }

    /// Standard deviations of the (velocity, acceleration, disturbance) estimates for white
    /// position noise of standard deviation `sigma`: `sigma sqrt(g'(X'X)^-1 g)`, the Cramer-Rao
    /// bound of the window's model for Gaussian noise, which this estimator attains.
    pub fn bound(&self, sigma: f64) -> [f64; 3] {
        self.variance_factor.map(|v| sigma * libm::sqrt(v.max(0.0)))
    }
}

/// The sliding-window observer; see the module documentation.
#[derive(Clone, Debug)]
pub struct FiniteMemoryObserver {
    kernels: FiniteMemoryKernels,
    engine: Engine,
    /// The uniform-grid sliding form of the kernels, for [`FiniteMemoryObserver::batch`].
    batch: Option<SlidingKernels>,
    /// Direction of the latest estimate (for the friction-switch model).
    direction: f64,
    restarts: u64,
}

/// How the observer computes: on the samples' own times (causal), or the precomputed kernels
/// of a uniform grid (the centred smoother, `lag > 0`).
// (One per observer, read at every sample: a box would only add an indirection.)
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug)]
enum Engine {
    Time(TimeWindow),
    Lagged(Lagged),
}

/// The direct FIR of the precomputed kernels, for `lag > 0` (uniform grid only).
#[derive(Clone, Debug)]
struct Lagged {
    /// Positions, effective inputs and directions, each a ring of `N` stored twice (at `i` and
    /// `i + N`), so that the window is one contiguous slice.
    y: Vec<f64>,
    u: Vec<f64>,
    dir: Vec<f64>,
    /// Next write index in `0..N`.
    head: usize,
    /// Samples since the last (re)start.
    filled: usize,
    last_t: f64,
}

impl FiniteMemoryObserver {
    /// An observer with its own kernels.
    pub fn new(config: FiniteMemoryConfig) -> Result<Self, ParamError> {
        Ok(Self::with_kernels(FiniteMemoryKernels::new(config)?))
    }

    /// An observer on precomputed kernels.
    pub fn with_kernels(kernels: FiniteMemoryKernels) -> Self {
        let batch = SlidingKernels::fit(&kernels);
        let n = kernels.len();
        let c = kernels.config;
        let engine = if c.lag == 0 {
            let w = TimeWindow::new(
                c.params.a(),
                c.params.b(),
                c.window,
                c.input_model,
                c.coulomb / c.params.a(),
                c.capacity(),
            );
            Engine::Time(match &batch {
                Some(k) => w.with_uniform(Uniform::new(k.clone(), c.step, n)),
                None => w,
            })
        } else {
            Engine::Lagged(Lagged {
                y: vec![0.0; 2 * n],
                u: vec![0.0; 2 * n],
                dir: vec![0.0; 2 * n],
                head: 0,
                filled: 0,
                last_t: 0.0,
            })
        };
        Self {
            kernels,
            engine,
            batch,
            direction: 0.0,
            restarts: 0,
        }
    }

    /// The kernels of the uniform grid at the configuration's step (the bound, the batch
    /// path and the centred smoother use them).
    pub fn kernels(&self) -> &FiniteMemoryKernels {
        &self.kernels
    }

    /// How many times the centred smoother (`lag > 0`) restarted at a step off its kernels'
    /// step (the causal observer never restarts by itself).
    pub fn restarts(&self) -> u64 {
        self.restarts
    }

    /// Samples that left the causal observer's window early because it held
    /// [`FiniteMemoryConfig::capacity`] samples (the window was shorter than its span there:
    /// still exact, noisier). 0 for the smoother.
    pub fn shortened(&self) -> u64 {
        match &self.engine {
            Engine::Time(w) => w.shortened(),
            Engine::Lagged(_) => 0,
        }
    }

    /// Samples in the current window (causal observer; the smoother's full window otherwise).
    pub fn window_samples(&self) -> usize {
        match &self.engine {
            Engine::Time(w) => w.len(),
            Engine::Lagged(l) => l.filled.min(self.kernels.len()),
        }
    }

    /// For the latest estimate, the standard deviations of velocity, acceleration and
    /// disturbance per unit of white position noise: the Cramer-Rao bound of the window on its
    /// own time stamps, which the causal observer attains (multiply by the noise's standard
    /// deviation). `None` before the first estimate, and for the smoother (see
    /// [`FiniteMemoryKernels::bound`]).
    pub fn bound_factors(&self) -> Option<[f64; 3]> {
        match &self.engine {
            Engine::Time(w) => w.bound_factors(),
            Engine::Lagged(_) => None,
        }
    }

    #[cold]
    fn restart(&mut self) {
        self.direction = 0.0;
        match &mut self.engine {
            Engine::Time(w) => w.reset(),
            Engine::Lagged(l) => {
                l.head = 0;
                l.filled = 0;
            }
        }
    }

    /// Whether the latest estimate came from the uniform kernels' sliding form (the window was
    /// a uniform grid at the nominal step) rather than the general sums; the two agree to
    /// rounding.
    pub fn serves_uniform_kernels(&self) -> bool {
        matches!(&self.engine, Engine::Time(w) if w.serves_uniform())
    }

    /// Whether the observer runs the O(1) sliding update (else it re-sums the window, or runs
    /// the smoother's direct FIR, at every sample).
    pub fn is_sliding(&self) -> bool {
        matches!(&self.engine, Engine::Time(w) if w.is_sliding())
    }

    /// Batch estimation of a uniformly sampled log at the kernels' step (structure of arrays,
    /// no friction-switch model, no restarts): see [`SlidingKernels::batch`]. It is not the
    /// per-sample path (it agrees with it to rounding, about `1e-10`, on a uniform grid): the
    /// command line does not use it. `None` when the kernels have no sliding form.
    pub fn batch(&self, positions: &[f64], inputs: &[f64], out: [&mut [f64]; 3]) -> Option<usize> {
        self.batch.as_ref().map(|k| k.batch(positions, inputs, out))
    }

    /// Re-sum the window at every sample instead of sliding the sums (the reference for
    /// comparisons). An observer that has already run carries on without a break.
    pub fn force_direct(mut self) -> Self {
        if let Engine::Time(w) = &mut self.engine {
            w.force_direct();
        }
        self
    }
}

impl StateEstimator for FiniteMemoryObserver {
    fn update(&mut self, s: Sample) -> Estimate {
        self.update_with(s, None)
    }

    fn reset(&mut self) {
        self.restart();
    }
}

impl FiniteMemoryObserver {
    /// [`update`](StateEstimator::update) with the direction of motion at the new sample given
    /// by the caller (`+1`, `-1` or `0`) instead of taken from the latest estimate: for a
    /// smoother (`lag > 0`), whose own latest estimate is `lag` samples old, or when a better
    /// direction is known (from an encoder's count direction, or a first pass over a log).
    pub fn update_with_direction(&mut self, s: Sample, direction: f64) -> Estimate {
        self.update_with(s, Some(direction.clamp(-1.0, 1.0)))
    }

    #[inline(always)] // (into `update` and `update_with_direction`: no call in between)
    fn update_with(&mut self, s: Sample, given_direction: Option<f64>) -> Estimate {
        if !s.is_finite() {
            return Estimate::NOT_READY;
        }
        let (coulomb, threshold, lag) = {
            let c = &self.kernels.config;
            (c.coulomb, c.direction_threshold, c.lag)
        };
        let direction = given_direction.unwrap_or(self.direction);
        // The direction the newest sample's switch model used (after a backfill, its new one).
        let mut newest_direction = direction;
        let out = match &mut self.engine {
            Engine::Time(w) => {
                let Some(mut out) = w.push(s.t, s.position, s.input, direction) else {
                    return Estimate::NOT_READY;
                };
                newest_direction = direction;
                if coulomb > 0.0 && given_direction.is_none() && w.estimates() == 1 {
                    // The first window since the (re)start was stored with direction 0
                    // (unknown): give its samples the direction of the first estimate and
                    // estimate again, so that a start in motion is not biased for two windows.
                    let d1 = direction_of(out[0], threshold);
                    if d1 != 0.0 {
                        if let Some(o) = w.backfill_direction(d1) {
                            out = o;
                            newest_direction = d1;
                        }
                    }
                }
                out
            }
            Engine::Lagged(_) => match self.update_lagged(s, direction, given_direction) {
                Some(out) => out,
                None => return Estimate::NOT_READY,
            },
        };
        let [velocity, acceleration, constant] = out;
        self.direction = direction_of(velocity, threshold);
        // Total disturbance: the switch model's friction at the estimate's sample plus the
        // estimated constant part.
        let friction = match &self.engine {
            _ if coulomb == 0.0 => 0.0,
            Engine::Time(_) => coulomb * newest_direction,
            Engine::Lagged(l) => {
                let n = self.kernels.len();
                let at = l.head + n - 1 - lag;
                coulomb * l.dir[if at < n { at } else { at - n }]
            }
        };
        Estimate::ready(velocity, acceleration).with_disturbance(constant + friction)
    }

    /// The centred smoother's update: the direct FIR of the uniform kernels, restarting at a
    /// step more than 10 % off the kernels' step.
    fn update_lagged(
        &mut self,
        s: Sample,
        direction: f64,
        given_direction: Option<f64>,
    ) -> Option<[f64; 3]> {
        let cfg = self.kernels.config;
        let n = self.kernels.len();
        let Engine::Lagged(l) = &mut self.engine else {
            return None;
        };
        if l.filled > 0 {
            let dt = s.t - l.last_t;
            if dt <= 0.0 {
                return None;
            }
            if (dt - cfg.step).abs() > 0.1 * cfg.step {
                l.head = 0;
                l.filled = 0;
                self.direction = 0.0;
                self.restarts += 1;
            }
        }
        l.last_t = s.t;
        let u = s.input - cfg.coulomb / cfg.params.a() * direction;
        let head = l.head;
        let next = if head + 1 == n { 0 } else { head + 1 };
        for (ring, v) in [
            (&mut l.y, s.position),
            (&mut l.u, u),
            (&mut l.dir, direction),
        ] {
            ring[head] = v;
            ring[head + n] = v;
        }
        l.head = next;
        l.filled = l.filled.saturating_add(1);
        if l.filled < n {
            return None;
        }
        let mut out = direct_fir(&self.kernels, &l.y[next..next + n], &l.u[next..next + n]);
        if l.filled == n && cfg.coulomb > 0.0 && given_direction.is_none() {
            // As for the causal observer: backfill the first window's unknown directions.
            let d1 = direction_of(out[0], cfg.direction_threshold);
            if d1 != 0.0 {
                let shift = -cfg.coulomb / cfg.params.a() * d1;
                for i in 0..2 * n {
                    if l.dir[i] == 0.0 {
                        l.dir[i] = d1;
                        l.u[i] += shift;
                    }
                }
                out = direct_fir(&self.kernels, &l.y[next..next + n], &l.u[next..next + n]);
            }
        }
        Some(out)
    }
}

/// The direction of motion for the switch model: the sign of `velocity` beyond `threshold`
/// (`>= 0`), else 0 (standstill, or not sure).
fn direction_of(velocity: f64, threshold: f64) -> f64 {
    if velocity > threshold && velocity > 0.0 {
        1.0
    } else if velocity < -threshold && velocity < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// The direct FIR over a full window (oldest first): positions relative to the newest, so that
/// a constant added to them changes nothing. (With a lag, the estimate is for the sample `lag`
/// steps before the newest.)
fn direct_fir(kernels: &FiniteMemoryKernels, ys: &[f64], us: &[f64]) -> [f64; 3] {
    let reference = ys[ys.len() - 1];
    core::array::from_fn(|q| {
        let (kp, ki) = (&kernels.position[q], &kernels.input[q]);
        kp.iter()
            .zip(ys)
            .zip(ki.iter().zip(us))
            .map(|((k, y), (m, u))| k * (y - reference) + m * u)
            .sum()
    })
}
