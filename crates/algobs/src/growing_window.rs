//! The growing-window observer: all data since the last restart, minimum variance, O(1).
//!
//! The same model as the finite-memory observer (`theta'' + B theta' + Gamma = A u`, `Gamma`
//! constant), with the window starting at the first sample (or the last restart) and never
//! closing: the least-squares (Gauss-Markov) estimate of the state `(theta, theta', Gamma)` from
//! every sample so far, which for white Gaussian noise attains the Cramer-Rao bound of all that
//! data, the bound that the paper's observer, using the same data, misses by a factor 60 to 300.
//! It is the paper's observer made optimal.
//!
//! ## Recursion
//! The state moves exactly by the sampled model between samples, `x_k = F_k x_(k-1) + w_k`
//! ([`StepModel`]: `F_k` upper triangular for the step `h_k = t_k - t_(k-1)`, whatever the
//! steps, `w_k` the input's effect for the [`InputModel`]). With no prior the estimate starts
//! in information form about the state `x_0` at the (re)start sample, then turns into a
//! covariance (Kalman) form about the latest state.
//!
//! **Start-up: square-root information about `x_0`.** Unrolling the model,
//!
//! ```text
//! (S1)  x_k = Phi_k x_0 + c_k
//! (S2)  Phi_k = F_k Phi_(k-1),   c_k = F_k c_(k-1) + w_k,   Phi_0 = I, c_0 = 0
//! (S3)  y_i = theta_i = h_i x_0 + c_i[0],   h_i = first row of Phi_i
//! ```
//!
//! ((S2) by inserting `x_(k-1) = Phi_(k-1) x_0 + c_(k-1)` in the step; for this time-invariant
//! model `Phi_k = F(t_k - t_0)`.) Each measurement is thus a linear equation
//! `h_i x_0 = y_i - c_i[0]` in the fixed unknown `x_0`, folded into the upper triangular
//! `R x_0 = d` by three Givens rotations; rotations are orthogonal, so `R'R = sum h_i' h_i` and
//! `R'd = sum h_i' (y_i - c_i[0])` are at every sample the normal equations of all the data,
//! and `x_0^ = R^-1 d` is their least-squares solution. The estimate of the latest state is
//! `x_k^ = Phi_k x_0^ + c_k` (S1): the least-squares estimate of an affine function of the
//! parameters is that function of their estimate (Gauss-Markov), so it is exactly the
//! least-squares estimate of `x_k` from all the data. Between samples only `Phi` and `c` move
//! (S2); `R` and `d` change only by the rotations.
//!
//! **After the start-up: covariance form about `x_k`.** At the first sample with
//! `t_k - t_0 >= startup` (and `R` of full rank) the filter turns into the equivalent
//! covariance form
//!
//! ```text
//! (S4)  x = Phi_k R^-1 d + c_k,   P = S S',   S = Phi_k R^-1
//! ```
//!
//! (`P = Phi_k (R'R)^-1 Phi_k'`, the covariance of (S1) for unit noise, written as `S S'` so that
//! it is symmetric and positive semi-definite by construction), and goes on as a Kalman filter
//! with no process noise, which is recursive least squares and so the same estimate:
//!
//! ```text
//! (C1)  x <- F x + w,   P <- F P F'
//! (C2)  K = P H' / (H P H' + 1),   x <- x + K (y - H x),
//!       P <- (I - K H) P (I - K H)' + K K'   (Joseph form),   H = (1, 0, 0)
//! ```
//!
//! (unit measurement variance: the scale cancels in the estimate). Cost: a few dozen flops per
//! sample, no allocation, `no_std`; sound over 30 minutes in the tests. Positions are taken
//! relative to the first sample of the run.
//!
//! **Why about `x_0` and not about the latest state.** A start-up that kept `R x_k = d` about
//! the latest state, `R <- R F^-1`, would solve the same least-squares problem in the
//! coordinates `x_k = Phi_k x_0 + c_k`, i.e. `R_k = R Phi_k^-1`, but `Phi_k^-1 = F(-(t_k - t_0))`
//! runs the stable motor backwards: its velocity and disturbance columns grow as
//! `e^(B (t_k - t_0))` (and `/B`), so the early samples' rows become nearly proportional in those
//! two columns and `cond(R)` grows as `e^(B t)`. Rounding of relative size `eps e^(B t)` then
//! swamps the information the recent samples carry: measured on `A = 5e4, B = 900` at 10 kHz,
//! the velocity error (floor 2.2e-6 rad/s) is 3.2e-6 at `B startup = 30`, 2.4e-5 at 33, 1.2e-3
//! at 36, 7e-2 at 40, 0.68 rad/s (of 42) at 45, growing as `e^(B startup)`, and past
//! `B startup = 709` the factor overflows and no estimate ever comes (the default start-up
//! 0.05 s with `B = 1e6`). About `x_0`,
//! `Phi_k = F(t_k - t_0)` runs the motor forwards and only shrinks what is uncertain: for `B >= 0`
//! and `tau = t_k - t_0` its entries are `1`, `tau phi_1(B tau) <= min(tau, 1/B)`,
//! `tau^2 phi_2(B tau) <= tau^2/2`, `e^(-B tau) <= 1` and `tau phi_1(B tau)` (`phi.rs`),
//! bounded or polynomial in `tau` for every `B`, so nothing grows exponentially, whatever
//! `B startup` or `B h`, and the noiseless error is the same floor (the smooth input's linear
//! interpolation between samples, `O(h^2)`) for any start-up: in the tests `B = 900` gives 2.7e-6
//! rad/s (6.6e-8 relative) at 10 kHz for `B startup` from 9 to 351, `A = 1e12, B = 1e6` 5e-8 rad/s
//! (1.3e-13 relative) at 1 MHz for `B startup` from 10 to 2000, and 4.4e-8 relative at 10 kHz
//! (`B h = 100`) with the default start-up (`B startup = 5e4`); the noisy spread at `B = 900` is
//! at the Cramer-Rao bound of all the data (pooled ratio 0.99).
//!
//! Limits. When `B tau` is large, `x_0`'s velocity is seen only by the samples within a few
//! `1/B` of the start and is poorly determined on its own; (S1) multiplies its error by
//! `e^(-B tau)`, so the estimate of `x_k` does not suffer, but `S = Phi_k R^-1` in (S4) sums
//! terms larger than the result and can lose leading digits of `P` (not measured separately;
//! `P` only weights the later updates, not the estimate at the switch, and the bound test at
//! `B = 900` shows the weighting intact). `e^(-B tau)` underflows to 0
//! through a few dozen subnormal products, which is harmless. The start-up length itself is
//! limited only by the polynomial growth of `Phi` (as for `B = 0` before).
//!
//! ## Restarts and reversals
//! Its memory never closes, so any time the model does not hold would bias it for good: a
//! reversal flips the Coulomb friction, and the observer restarts when the estimated velocity
//! changes sign (beyond the direction threshold), reporting nothing for `startup` seconds after
//! a (re)start. A motor stuck at rest under a varying input also breaks the model (the static
//! friction follows the input); the estimate is biased until the next restart. For motion with
//! many reversals or stops, the finite-memory observer is the one to use.

// 3x3 matrix algebra reads best with indices.
#![allow(clippy::needless_range_loop)]

use crate::estimator::InputModel;
use crate::estimator::{Estimate, Sample, StateEstimator};
use crate::params::{non_negative, MotorParams, ParamError};
use crate::phi::StepModel;

/// Configuration of a [`GrowingWindowObserver`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GrowingWindowConfig {
    params: MotorParams,
    input_model: InputModel,
    direction_threshold: f64,
    startup: f64,
}

impl GrowingWindowConfig {
    /// Smooth input, no switch model, start-up 0.05 s.
    pub fn new(params: MotorParams) -> Self {
        Self {
            params,
            input_model: InputModel::Smooth,
            direction_threshold: 0.0,
            startup: 0.05,
        }
    }

    /// How the input acts between samples.
    pub fn with_input_model(mut self, input_model: InputModel) -> Self {
        self.input_model = input_model;
        self
    }

    /// Velocity below which the motor counts as at rest (no direction, no restart), `>= 0`.
    pub fn with_direction_threshold(mut self, threshold: f64) -> Self {
        self.direction_threshold = threshold;
        self
    }

    /// Time after a (re)start during which nothing is reported (s), `>= 0`.
    pub fn with_startup(mut self, startup: f64) -> Self {
        self.startup = startup;
        self
    }

    /// The motor model.
    pub fn params(&self) -> MotorParams {
        self.params
    }

    /// How the input acts between samples.
    pub fn input_model(&self) -> InputModel {
        self.input_model
    }

    /// The direction threshold.
    pub fn direction_threshold(&self) -> f64 {
        self.direction_threshold
    }

    /// The start-up time (s).
    pub fn startup(&self) -> f64 {
        self.startup
    }

    /// Check the configuration.
    pub fn validate(&self) -> Result<(), ParamError> {
        non_negative("direction threshold", self.direction_threshold)?;
        non_negative("startup time", self.startup)?;
        Ok(())
    }
}

/// See the module documentation.
#[derive(Clone, Debug)]
pub struct GrowingWindowObserver {
    config: GrowingWindowConfig,
    /// Start-up (information form) about the state at the (re)start sample: `R x_0 = d`.
    r: [[f64; 3]; 3],
    d: [f64; 3],
    /// Start-up: the state at the latest sample is `x_k = Phi x_0 + c` (S1).
    phi: [[f64; 3]; 3],
    c: [f64; 3],
    /// Covariance form, once the start-up is over: estimate and covariance.
    cov: Option<([f64; 3], [[f64; 3]; 3])>,
    started: bool,
    t0: f64,
    last_t: f64,
    last_u: f64,
    theta0: f64,
    direction: f64,
    restarts: u64,
}

impl GrowingWindowObserver {
    /// A new observer.
    pub fn new(config: GrowingWindowConfig) -> Result<Self, ParamError> {
        config.validate()?;
        Ok(Self {
            config,
            r: [[0.0; 3]; 3],
            d: [0.0; 3],
            phi: IDENTITY,
            c: [0.0; 3],
            cov: None,
            started: false,
            t0: 0.0,
            last_t: 0.0,
            last_u: 0.0,
            theta0: 0.0,
            direction: 0.0,
            restarts: 0,
        })
    }

    /// How many times a reversal restarted it.
    pub fn restarts(&self) -> u64 {
        self.restarts
    }

    fn restart_at(&mut self, s: &Sample) {
        self.r = [[0.0; 3]; 3];
        self.d = [0.0; 3];
        self.phi = IDENTITY;
        self.c = [0.0; 3];
        self.cov = None;
        self.started = true;
        self.t0 = s.t;
        self.direction = 0.0;
    }

    /// Move the estimate from the previous sample's time to this one's: `x' = F x + w`.
    fn predict(&mut self, h: f64, u_prev: f64, u: f64) {
        let m = StepModel::new(self.config.params.a(), self.config.params.b(), h);
        let (f, w) = (m.f, m.input_effect(self.config.input_model, u_prev, u));
        if let Some((x, p)) = &mut self.cov {
            // (C1): x <- F x + w, P <- F P F'.
            *x = add(&mul_vec(&f, x), &w);
            *p = mul_t(&mul(&f, p), &f);
            return;
        }
        // (S2): Phi <- F Phi, c <- F c + w; R and d (about x0) do not move.
        self.phi = mul(&f, &self.phi);
        self.c = add(&mul_vec(&f, &self.c), &w);
    }

    /// Fold the measurement `theta = y` in (unit variance: the scale cancels in the estimate).
    fn measure(&mut self, y: f64) {
        if let Some((x, p)) = &mut self.cov {
            // (C2): Kalman update with H = (1, 0, 0), Joseph form:
            // P = (I - K H) P (I - K H)' + K K'.
            let s = p[0][0] + 1.0;
            let k: [f64; 3] = core::array::from_fn(|i| p[i][0] / s);
            let innov = y - x[0];
            for i in 0..3 {
                x[i] += k[i] * innov;
            }
            let a: [[f64; 3]; 3] = core::array::from_fn(|i| {
                core::array::from_fn(
                    |j| if i == j { 1.0 } else { 0.0 } - if j == 0 { k[i] } else { 0.0 },
                )
            });
            let ap = mul(&a, p);
            *p = core::array::from_fn(|i| {
                core::array::from_fn(|j| {
                    (0..3).map(|m| ap[i][m] * a[j][m]).sum::<f64>() + k[i] * k[j]
                })
            });
            return;
        }
        // (S3): theta = (H Phi) x0 + c[0]: the row H Phi = first row of Phi, the right-hand
        // side y - c[0], folded into R x0 = d by three Givens rotations.
        let mut row = self.phi[0];
        let mut rhs = y - self.c[0];
        for j in 0..3 {
            let (a, b) = (self.r[j][j], row[j]);
            if b == 0.0 {
                continue;
            }
            let rad = libm::hypot(a, b);
            let (c, s) = (a / rad, b / rad);
            for k in j..3 {
                let (rk, nk) = (self.r[j][k], row[k]);
                self.r[j][k] = c * rk + s * nk;
                row[k] = -s * rk + c * nk;
            }
            let (dj, nj) = (self.d[j], rhs);
            self.d[j] = c * dj + s * nj;
            rhs = -s * dj + c * nj;
        }
    }

    /// The least-squares estimate `x0 = R^-1 d` of the state at the (re)start (start-up only).
    fn solve_x0(&self) -> Option<[f64; 3]> {
        let mut x = [0.0; 3];
        for i in (0..3).rev() {
            let rii = self.r[i][i];
            if rii.abs() < 1e-300 || !rii.is_finite() {
                return None;
            }
            x[i] = (self.d[i] - (i + 1..3).map(|k| self.r[i][k] * x[k]).sum::<f64>()) / rii;
        }
        x.iter().all(|v| v.is_finite()).then_some(x)
    }

    /// The estimate at the latest sample: (S1) `x = Phi x0 + c` in the start-up, else the
    /// covariance form's.
    fn solve(&self) -> Option<[f64; 3]> {
        if let Some((x, _)) = &self.cov {
            return Some(*x);
        }
        let x0 = self.solve_x0()?;
        Some(add(&mul_vec(&self.phi, &x0), &self.c))
    }

    /// End of the start-up, (S4): to the covariance form at the latest sample,
    /// `x = Phi x0 + c`, `P = S S'` with `S = Phi R^-1`.
    fn enter_covariance_form(&mut self) -> Option<()> {
        let x = self.solve()?;
        let s = mul(&self.phi, &invert_upper(&self.r)?);
        let p = mul_t(&s, &s);
        if !p.iter().flatten().all(|v| v.is_finite()) {
            return None;
        }
        self.cov = Some((x, p));
        Some(())
    }
}

impl StateEstimator for GrowingWindowObserver {
    fn update(&mut self, s: Sample) -> Estimate {
        if !s.is_finite() || (self.started && s.t <= self.last_t) {
            return Estimate::NOT_READY;
        }
        let cfg = self.config;
        let (a, b) = (cfg.params.a(), cfg.params.b());
        if !self.started {
            self.theta0 = s.position;
            self.restart_at(&s);
        }
        let u = s.input;
        if self.r[0][0] != 0.0 || self.t0 != s.t {
            self.predict(s.t - self.last_t, self.last_u, u);
        }
        self.measure(s.position - self.theta0);
        self.last_t = s.t;
        self.last_u = u;
        if s.t - self.t0 < cfg.startup {
            return Estimate::NOT_READY;
        }
        let Some([_, velocity, gamma]) = self.solve() else {
            return Estimate::NOT_READY;
        };
        if self.cov.is_none() && self.enter_covariance_form().is_none() {
            return Estimate::NOT_READY;
        }
        // theta'' = A u - B theta' - Gamma (the input acting at the sample).
        let acceleration = a * u - b * velocity - gamma;
        let direction = if velocity.abs() > cfg.direction_threshold && velocity != 0.0 {
            velocity.signum()
        } else {
            0.0
        };
        if direction != 0.0 && self.direction != 0.0 && direction != self.direction {
            // A reversal breaks the constant-Gamma model: start again from this sample.
            self.restarts += 1;
            self.restart_at(&s);
            self.measure(s.position - self.theta0);
            return Estimate::NOT_READY;
        }
        if direction != 0.0 {
            self.direction = direction;
        }
        Estimate::ready(velocity, acceleration).with_disturbance(gamma)
    }

    fn reset(&mut self) {
        self.started = false;
        self.r = [[0.0; 3]; 3];
        self.d = [0.0; 3];
        self.phi = IDENTITY;
        self.c = [0.0; 3];
        self.cov = None;
        self.direction = 0.0;
    }
}

/// Inverse of an upper triangular 3x3 matrix (None if singular).
fn invert_upper(r: &[[f64; 3]; 3]) -> Option<[[f64; 3]; 3]> {
    let mut inv = [[0.0; 3]; 3];
    for j in 0..3 {
        for i in (0..=j).rev() {
            if r[i][i] == 0.0 || !r[i][i].is_finite() {
                return None;
            }
            let e = if i == j { 1.0 } else { 0.0 };
            inv[i][j] = (e - (i + 1..=j).map(|k| r[i][k] * inv[k][j]).sum::<f64>()) / r[i][i];
        }
    }
    Some(inv)
}

const IDENTITY: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// `M N`.
fn mul(m: &[[f64; 3]; 3], n: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    core::array::from_fn(|i| core::array::from_fn(|j| (0..3).map(|k| m[i][k] * n[k][j]).sum()))
}

/// `M N'`.
fn mul_t(m: &[[f64; 3]; 3], n: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    core::array::from_fn(|i| core::array::from_fn(|j| (0..3).map(|k| m[i][k] * n[j][k]).sum()))
}

/// `M v`.
fn mul_vec(m: &[[f64; 3]; 3], v: &[f64; 3]) -> [f64; 3] {
    core::array::from_fn(|i| (0..3).map(|k| m[i][k] * v[k]).sum())
}

fn add(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    core::array::from_fn(|i| a[i] + b[i])
}
