//! The Kalman filter on the model with the disturbance as a state; see [`crate::baselines`].

// Small-matrix algebra reads best with indices.
#![allow(clippy::needless_range_loop)]

use algobs::StepModel;
use algobs::{Estimate, InputModel, MotorParams, Sample, StateEstimator};

/// Kalman filter on `(theta, theta', Gamma)`; see [`crate::baselines`].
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
                let (f, w) = (
                    m.transition(),
                    m.input_effect(self.input_model, prev.input, s.input),
                );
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

#[cfg(test)]
mod tests {
    use super::*;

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
