//! Baselines a user would compare against, fed the same samples as the algebraic observers.
//!
//! - [`KalmanFilter`]: the Kalman filter on the same model with the disturbance as a state,
//!   `x = (theta, theta', Gamma)`, exact sampled dynamics, measurement noise variance from the
//!   true noise, a random-walk `Gamma` whose intensity is stated ([`KalmanFilter::new`]), started
//!   from a wrong state (the first position, zero velocity, zero disturbance) with a wide
//!   covariance, as a real user would start it.
//! - [`JacobiDifferentiator`]: the model-free algebraic differentiator (Mboup, Join, Fliess,
//!   Numerical Algorithms 2009): a least-squares polynomial fit of degree `N` over a sliding
//!   window with the Jacobi weight `u^kappa (1-u)^mu`, differentiated at the window's end
//!   (causal, no delay). It uses no model: no input, no parameters.

// Small-matrix algebra reads best with indices.
#![allow(clippy::needless_range_loop)]

use algobs::phi::StepModel;
use algobs::{Estimate, InputModel, MotorParams, Sample, StateEstimator};

/// Kalman filter on `(theta, theta', Gamma)`; see the module documentation.
#[derive(Clone, Debug)]
pub struct KalmanFilter {
    params: MotorParams,
    input_model: InputModel,
    r: f64,
    q_gamma: f64,
    p0: [f64; 3],
    x: [f64; 3],
    p: [[f64; 3]; 3],
    last: Option<Sample>,
}

impl KalmanFilter {
    /// Measurement noise `sigma` (the true one), disturbance random walk of intensity
    /// `q_gamma` ((rad/s^2)^2 per second), initial standard deviations `p0` of the wrong start.
    pub fn new(
        params: MotorParams,
        input_model: InputModel,
        sigma: f64,
        q_gamma: f64,
        p0: [f64; 3],
    ) -> Self {
        Self {
            params,
            input_model,
            r: (sigma * sigma).max(1e-18),
            q_gamma,
            p0,
            x: [0.0; 3],
            p: [[0.0; 3]; 3],
            last: None,
        }
    }

    /// The tuning used in `compare`: the true noise, a `Gamma` random walk that would move it by
    /// `2 mu` (a reversal's jump) in one second, start at zero velocity and disturbance with
    /// standard deviations 10 rad/s and 10 rad/s^2.
    pub fn tuned(params: MotorParams, input_model: InputModel, sigma: f64) -> Self {
        let jump = 2.0 * params.mu().max(0.1);
        Self::new(
            params,
            input_model,
            sigma,
            jump * jump,
            [sigma.max(1e-6), 10.0, 10.0],
        )
    }
}

impl StateEstimator for KalmanFilter {
    fn update(&mut self, s: Sample) -> Estimate {
        if !s.is_finite() || self.last.is_some_and(|l| s.t <= l.t) {
            return Estimate::NOT_READY;
        }
        let (a, b) = (self.params.a(), self.params.b());
        match self.last {
            None => {
                self.x = [s.position, 0.0, 0.0];
                self.p = [[0.0; 3]; 3];
                for i in 0..3 {
                    self.p[i][i] = self.p0[i] * self.p0[i];
                }
            }
            Some(prev) => {
                let h = s.t - prev.t;
                let m = StepModel::new(a, b, h);
                let (f, w) = (m.f, m.input_effect(self.input_model, prev.input, s.input));
                let nx: [f64; 3] = core::array::from_fn(|i| {
                    (0..3).map(|j| f[i][j] * self.x[j]).sum::<f64>() + w[i]
                });
                let fp: [[f64; 3]; 3] = core::array::from_fn(|i| {
                    core::array::from_fn(|j| (0..3).map(|k| f[i][k] * self.p[k][j]).sum())
                });
                let mut np: [[f64; 3]; 3] = core::array::from_fn(|i| {
                    core::array::from_fn(|j| (0..3).map(|k| fp[i][k] * f[j][k]).sum())
                });
                // Random-walk disturbance, integrated over the step (its effect on theta and
                // theta' neglected to first order).
                np[2][2] += self.q_gamma * h;
                self.x = nx;
                self.p = np;
            }
        }
        // Measurement update (Joseph form).
        let sk = self.p[0][0] + self.r;
        let k: [f64; 3] = core::array::from_fn(|i| self.p[i][0] / sk);
        let innov = s.position - self.x[0];
        for i in 0..3 {
            self.x[i] += k[i] * innov;
        }
        let m: [[f64; 3]; 3] = core::array::from_fn(|i| {
            core::array::from_fn(
                |j| if i == j { 1.0 } else { 0.0 } - if j == 0 { k[i] } else { 0.0 },
            )
        });
        let mp: [[f64; 3]; 3] = core::array::from_fn(|i| {
            core::array::from_fn(|j| (0..3).map(|q| m[i][q] * self.p[q][j]).sum())
        });
        self.p = core::array::from_fn(|i| {
            core::array::from_fn(|j| {
                (0..3).map(|q| mp[i][q] * m[j][q]).sum::<f64>() + k[i] * k[j] * self.r
            })
        });
        self.last = Some(s);
        let [_, v, g] = self.x;
        Estimate::ready(v, a * s.input - b * v - g).with_disturbance(g)
    }

    fn reset(&mut self) {
        self.last = None;
    }
}

/// Jacobi-weighted polynomial differentiator; see the module documentation.
#[derive(Clone, Debug)]
pub struct JacobiDifferentiator {
    /// Kernels for the first and second derivative at the window's end, oldest sample first.
    kernels: [Vec<f64>; 2],
    ring: Vec<f64>,
    head: usize,
    filled: usize,
    last_t: f64,
}

impl JacobiDifferentiator {
    /// Window `window` s at step `step` s, polynomial degree `degree` (>= 2), weight exponents
    /// `kappa`, `mu` (>= 0).
    pub fn new(window: f64, step: f64, degree: usize, kappa: f64, mu: f64) -> Self {
        let n = ((window / step).round() as usize).max(degree + 1);
        let m = degree + 1;
        // Weighted least squares in x = (tau - T)/T in [-1, 0]: value of d/dt and d2/dt2 at x = 0.
        let t_end = n as f64 * step;
        let mut ata = vec![vec![0.0; m]; m];
        let xs: Vec<f64> = (0..=n).map(|j| j as f64 / n as f64 - 1.0).collect();
        let ws: Vec<f64> = (0..=n)
            .map(|j| {
                let u = j as f64 / n as f64;
                // Strictly positive weights (the ends get a small one) keep the fit defined.
                (u.powf(kappa) * (1.0 - u).powf(mu)).max(1e-6)
            })
            .collect();
        for (x, w) in xs.iter().zip(&ws) {
            for r in 0..m {
                for c in 0..m {
                    ata[r][c] += w * x.powi(r as i32) * x.powi(c as i32);
                }
            }
        }
        let mut kernels = [vec![0.0; n + 1], vec![0.0; n + 1]];
        for (d, g) in [
            (0usize, {
                let mut g = vec![0.0; m];
                g[1] = 1.0 / t_end;
                g
            }),
            (1, {
                let mut g = vec![0.0; m];
                g[2] = 2.0 / (t_end * t_end);
                g
            }),
        ] {
            let coef = crate::linalg::cholesky_solve(&ata, &g).unwrap_or_else(|| vec![0.0; m]);
            for j in 0..=n {
                kernels[d][j] = ws[j] * (0..m).map(|r| coef[r] * xs[j].powi(r as i32)).sum::<f64>();
            }
        }
        Self {
            kernels,
            ring: vec![0.0; 2 * (n + 1)],
            head: 0,
            filled: 0,
            last_t: f64::NEG_INFINITY,
        }
    }
}

impl StateEstimator for JacobiDifferentiator {
    fn update(&mut self, s: Sample) -> Estimate {
        if !s.is_finite() || s.t <= self.last_t {
            return Estimate::NOT_READY;
        }
        self.last_t = s.t;
        let n1 = self.kernels[0].len();
        self.ring[self.head] = s.position;
        self.ring[self.head + n1] = s.position;
        self.head = (self.head + 1) % n1;
        self.filled += 1;
        if self.filled < n1 {
            return Estimate::NOT_READY;
        }
        let w = &self.ring[self.head..self.head + n1];
        let r = w[n1 - 1];
        let d = |k: &[f64]| k.iter().zip(w).map(|(k, y)| k * (y - r)).sum::<f64>();
        Estimate::ready(d(&self.kernels[0]), d(&self.kernels[1]))
    }

    fn reset(&mut self) {
        self.filled = 0;
        self.head = 0;
        self.last_t = f64::NEG_INFINITY;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobi_differentiates_a_quadratic_exactly() {
        let mut j = JacobiDifferentiator::new(0.05, 1e-3, 2, 1.0, 1.0);
        for k in 0..200 {
            let t = k as f64 * 1e-3;
            let e = j.update(Sample::new(t, 3.0 + 2.0 * t + 5.0 * t * t, 0.0));
            if e.ready {
                assert!(
                    (e.velocity - (2.0 + 10.0 * t)).abs() < 1e-8,
                    "{t}: {}",
                    e.velocity
                );
                assert!((e.acceleration - 10.0).abs() < 1e-5);
            }
        }
    }

    #[test]
    fn kalman_converges_on_a_constant_disturbance() {
        let p = MotorParams::new(10.0, 2.0, 0.0).unwrap();
        let mut kf = KalmanFilter::new(p, InputModel::Smooth, 1e-6, 0.0, [1.0, 10.0, 10.0]);
        // theta'' + 2 theta' + 1 = 10 (V = 1): steady velocity 4.5.
        let (mut th, mut om) = (0.0, 0.0);
        let h = 1e-3;
        let mut last = Estimate::NOT_READY;
        for k in 0..5000 {
            let t = k as f64 * h;
            last = kf.update(Sample::new(t, th, 1.0));
            for _ in 0..10 {
                let acc = 10.0 - 2.0 * om - 1.0;
                th += om * h / 10.0 + 0.5 * acc * (h / 10.0) * (h / 10.0);
                om += acc * h / 10.0;
            }
        }
        assert!(
            (last.velocity - om).abs() < 1e-3 && (last.disturbance.unwrap() - 1.0).abs() < 1e-2,
            "{last:?}"
        );
    }
}
