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
//! The state moves exactly by the sampled model between samples, `x' = F x + w` (`F` upper
//! triangular, `w` the input's effect for the [`InputModel`]). With no prior the estimate
//! starts in information form, a square-root information filter `R x = d` (`R <- R F^-1`,
//! which stays triangular; `d <- d + R' w`; each measurement `y = theta` folded in by three
//! Givens rotations). `F^-1` grows the velocity column by `e^(B h)` per step, which is harmless
//! over the start-up but would overflow over minutes, so at the end of the start-up the filter
//! turns into the equivalent covariance form (`P = (R'R)^-1`, `x = R^-1 d`) and goes on as a
//! Kalman filter with no process noise (`P <- F P F'`, Joseph-form update), where `F` only
//! shrinks. Both forms are the same least-squares estimate. Cost: a few dozen flops per
//! sample, no allocation, `no_std`; sound over 30 minutes in the tests. Positions are taken
//! relative to the first sample of the run.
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

use crate::algebraic::InputModel;
use crate::estimator::{Estimate, Sample, StateEstimator};
use crate::params::{non_negative, MotorParams, ParamError};
use crate::phi::StepModel;

/// Configuration of a [`GrowingWindowObserver`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GrowingWindowConfig {
    /// The motor model.
    pub params: MotorParams,
    /// How the input acts between samples.
    pub input_model: InputModel,
    /// Velocity below which the motor counts as at rest (no direction, no restart).
    pub direction_threshold: f64,
    /// Time after a (re)start during which nothing is reported (s).
    pub startup: f64,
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

    fn validate(&self) -> Result<(), ParamError> {
        non_negative("direction threshold", self.direction_threshold)?;
        non_negative("startup time", self.startup)?;
        Ok(())
    }
}

/// See the module documentation.
#[derive(Clone, Debug)]
pub struct GrowingWindowObserver {
    config: GrowingWindowConfig,
    r: [[f64; 3]; 3],
    d: [f64; 3],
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
        self.cov = None;
        self.started = true;
        self.t0 = s.t;
        self.direction = 0.0;
    }

    /// Move the estimate from the previous sample's time to this one's: `x' = F x + w`.
    fn predict(&mut self, h: f64, u_prev: f64, u: f64) {
        let m = StepModel::new(self.config.params.a(), self.config.params.b(), h);
        let (f, inv, w) = (
            m.f,
            m.f_inv,
            m.input_effect(self.config.input_model, u_prev, u),
        );
        if let Some((x, p)) = &mut self.cov {
            let nx: [f64; 3] =
                core::array::from_fn(|i| (0..3).map(|j| f[i][j] * x[j]).sum::<f64>() + w[i]);
            let fp: [[f64; 3]; 3] = core::array::from_fn(|i| {
                core::array::from_fn(|j| (0..3).map(|k| f[i][k] * p[k][j]).sum())
            });
            *p = core::array::from_fn(|i| {
                core::array::from_fn(|j| (0..3).map(|k| fp[i][k] * f[j][k]).sum())
            });
            *x = nx;
            return;
        }
        // R <- R F^-1 (upper triangular times upper triangular).
        let r = self.r;
        let mut nr = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in i..3 {
                nr[i][j] = (i..=j).map(|k| r[i][k] * inv[k][j]).sum();
            }
        }
        // d <- d + R' w.
        for i in 0..3 {
            self.d[i] += (i..3).map(|j| nr[i][j] * w[j]).sum::<f64>();
        }
        self.r = nr;
    }

    /// Fold the measurement `theta = y` in (unit variance: the scale cancels in the estimate).
    fn measure(&mut self, y: f64) {
        if let Some((x, p)) = &mut self.cov {
            // Kalman update with H = (1, 0, 0), Joseph form: P = (I - K H) P (I - K H)' + K K'.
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
            let ap: [[f64; 3]; 3] = core::array::from_fn(|i| {
                core::array::from_fn(|j| (0..3).map(|m| a[i][m] * p[m][j]).sum())
            });
            *p = core::array::from_fn(|i| {
                core::array::from_fn(|j| {
                    (0..3).map(|m| ap[i][m] * a[j][m]).sum::<f64>() + k[i] * k[j]
                })
            });
            return;
        }
        let mut row = [1.0, 0.0, 0.0];
        let mut rhs = y;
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

    fn solve(&self) -> Option<[f64; 3]> {
        if let Some((x, _)) = &self.cov {
            return Some(*x);
        }
        let mut x = [0.0; 3];
        for i in (0..3).rev() {
            let rii = self.r[i][i];
            if rii.abs() < 1e-300 || !rii.is_finite() {
                return None;
            }
            x[i] = (self.d[i] - (i + 1..3).map(|k| self.r[i][k] * x[k]).sum::<f64>()) / rii;
        }
        Some(x)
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
        if self.cov.is_none() {
            // End of the start-up: to the covariance form, P = R^-1 R^-T.
            let Some(rinv) = invert_upper(&self.r) else {
                return Estimate::NOT_READY;
            };
            let p = core::array::from_fn(|i| {
                core::array::from_fn(|j| (0..3).map(|k| rinv[i][k] * rinv[j][k]).sum())
            });
            self.cov = Some((self.solve().unwrap_or([0.0; 3]), p));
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
