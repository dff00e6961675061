//! The Kalman filter on the model with the disturbance as a state, and its Rauch-Tung-Striebel
//! smoother for recorded logs ([`rts_smooth`]); see [`crate::baselines`].
//!
//! ## The smoother
//! The filter's forward pass keeps, at each sample `k`, the predicted state and covariance
//! `x_k|k-1, P_k|k-1`, the filtered `x_k|k, P_k|k` and the transition `F_k` into `k`. The
//! backward pass (Rauch, Tung and Striebel, AIAA J. 1965; Sarkka, *Bayesian Filtering and
//! Smoothing*, 2013, Theorem 8.2) is
//!
//! ```text
//! C_k     = P_k|k F_k+1' P_k+1|k^-1
//! x_k|N   = x_k|k + C_k (x_k+1|N - x_k+1|k)          (x_N|N = the filter's last state)
//! ```
//!
//! the minimum-variance estimate from the whole log for the filter's stochastic model (exact
//! sampled dynamics, white position noise, `Gamma` a random walk). `P_k+1|k^-1` is applied by a
//! Cholesky solve (`C_k' = P_k+1|k^-1 F_k+1 P_k|k`, `P` symmetric).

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

type M3 = [[f64; 3]; 3];

/// The filter's record of one sample for the smoother: predicted and filtered state and
/// covariance, and the transition into the sample (`None` at the first).
#[derive(Clone, Copy, Debug)]
struct Step {
    x_pred: [f64; 3],
    p_pred: M3,
    x: [f64; 3],
    p: M3,
    f: Option<M3>,
}

impl KalmanFilter {
    /// The prediction to `s` (the initial state at the first sample); the transition used.
    fn predict(&mut self, s: Sample) -> Option<M3> {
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
                return Some(f);
            }
        }
        None
    }

    /// The measurement update at `s` (Joseph form).
    fn correct(&mut self, s: Sample) {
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
    }

    /// The estimate of state `x` at `s`.
    fn estimate(&self, s: Sample, x: [f64; 3]) -> Estimate {
        let (a, b) = (self.params.a(), self.params.b());
        let [_, v, g] = x;
        Estimate::ready(v, a * s.input - b * v - g).with_disturbance(g)
    }
}

impl StateEstimator for KalmanFilter {
    fn update(&mut self, s: Sample) -> Estimate {
        if !s.is_finite() || self.last.is_some_and(|l| s.t <= l.t) {
            return Estimate::NOT_READY;
        }
        self.predict(s);
        self.correct(s);
        self.estimate(s, self.x)
    }

    fn reset(&mut self) {
        self.last = None;
    }
}

/// The Rauch-Tung-Striebel smoother of `filter`'s model over a recorded segment (finite
/// samples, increasing times; see the module docs): the estimate at every sample from the
/// whole segment. `filter` is used as configured (its state is reset first).
pub fn rts_smooth(filter: &KalmanFilter, samples: &[Sample]) -> Vec<Estimate> {
    let mut kf = filter.clone();
    kf.reset();
    let mut steps: Vec<Step> = Vec::with_capacity(samples.len());
    for &s in samples {
        assert!(
            s.is_finite() && kf.last.is_none_or(|l| s.t > l.t),
            "a segment of finite samples at increasing times"
        );
        let f = kf.predict(s);
        let (x_pred, p_pred) = (kf.x, kf.p);
        kf.correct(s);
        steps.push(Step {
            x_pred,
            p_pred,
            x: kf.x,
            p: kf.p,
            f,
        });
    }
    let n = steps.len();
    let mut smoothed = vec![[0.0; 3]; n];
    if n == 0 {
        return Vec::new();
    }
    smoothed[n - 1] = steps[n - 1].x;
    for k in (0..n - 1).rev() {
        let next = &steps[k + 1];
        let f = next
            .f
            .expect("a transition into every sample after the first");
        // C' = P_pred^-1 (F P_k|k), column by column.
        let fp: M3 = core::array::from_fn(|i| {
            core::array::from_fn(|j| (0..3).map(|q| f[i][q] * steps[k].p[q][j]).sum())
        });
        let ct: M3 = cholesky_solve(&next.p_pred, &fp);
        let d: [f64; 3] = core::array::from_fn(|i| smoothed[k + 1][i] - next.x_pred[i]);
        smoothed[k] =
            core::array::from_fn(|i| steps[k].x[i] + (0..3).map(|j| ct[j][i] * d[j]).sum::<f64>());
    }
    samples
        .iter()
        .zip(&smoothed)
        .map(|(s, x)| kf.estimate(*s, *x))
        .collect()
}

/// `P^-1 B` for a symmetric positive definite 3x3 `P` (Cholesky `P = L L'`).
fn cholesky_solve(p: &M3, rhs: &M3) -> M3 {
    let mut l = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..=i {
            let s: f64 = p[i][j] - (0..j).map(|q| l[i][q] * l[j][q]).sum::<f64>();
            l[i][j] = if i == j {
                s.max(0.0).sqrt()
            } else {
                s / l[j][j]
            };
        }
    }
    let mut out = [[0.0; 3]; 3];
    for c in 0..3 {
        // L y = b, then L' x = y.
        let mut y = [0.0; 3];
        for i in 0..3 {
            y[i] = (rhs[i][c] - (0..i).map(|q| l[i][q] * y[q]).sum::<f64>()) / l[i][i];
        }
        for i in (0..3).rev() {
            out[i][c] = (y[i] - (i + 1..3).map(|q| l[q][i] * out[q][c]).sum::<f64>()) / l[i][i];
        }
    }
    out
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

    /// A noisy log of `theta'' + B theta' + gamma = A V` (Dormand-Prince with 20 sub-steps, not
    /// the filter's sampled model), 1 kHz, `V = 0.5 + 0.3 sin(2 pi 2 t)`.
    fn noisy_log(n: usize, sigma: f64) -> (Vec<Sample>, Vec<f64>) {
        let (a, b, gamma) = (61.14, 15.14, 1.5);
        let input = |t: f64| 0.5 + 0.3 * (2.0 * core::f64::consts::PI * 2.0 * t).sin();
        let mut f = |t: f64, x: &[f64; 2]| [x[1], a * input(t) - b * x[1] - gamma];
        let mut noise = crate::noise::GaussianNoise::new(sigma, 4);
        let (mut x, h) = ([0.0f64, 0.0], 1e-3);
        let (mut samples, mut truth) = (Vec::new(), Vec::new());
        for k in 0..n {
            let t = k as f64 * h;
            samples.push(Sample::new(t, x[0] + noise.sample(), input(t)));
            truth.push(x[1]);
            for j in 0..20 {
                x = crate::ode::dormand_prince_step(&mut f, t + j as f64 * h / 20.0, &x, h / 20.0);
            }
        }
        (samples, truth)
    }

    #[test]
    fn rts_with_a_constant_disturbance_is_the_whole_log_least_squares() {
        // With Gamma constant (q = 0) and a diffuse prior, the smoother's estimate at every
        // sample is the least-squares fit of (theta0, theta'0, Gamma) to the whole log: what
        // algobs' two-sided estimate gives with a window covering the whole log (twice its
        // span). Two different algorithms, the same numbers.
        let (samples, truth) = noisy_log(1001, 1e-3);
        let p = MotorParams::new(61.14, 15.14, 0.0).unwrap();
        let kf = KalmanFilter::new(p, InputModel::Smooth, 1e-3, 0.0, [1e3, 1e3, 1e3]);
        let rts = rts_smooth(&kf, &samples);
        let config = algobs::FiniteMemoryConfig::new(p, 2.0, 1e-3);
        let ls = algobs::finite_memory::two_sided(&config, &samples, &vec![0.0; 1001]).unwrap();
        let (mut worst, mut err) = (0.0f64, 0.0f64);
        for k in 0..1001 {
            let l = ls[k].unwrap();
            worst = worst.max((rts[k].velocity - l.velocity).abs());
            worst = worst.max((rts[k].disturbance.unwrap() - l.disturbance).abs() / 10.0);
            err = err.max((rts[k].velocity - truth[k]).abs());
        }
        assert!(worst < 1e-6, "smoother vs least squares: {worst}");
        assert!(err < 5e-3, "smoother vs truth: {err}");
    }

    #[test]
    fn the_smoother_beats_the_filter_most_at_the_start() {
        let (samples, truth) = noisy_log(2000, 1e-3);
        let p = MotorParams::new(61.14, 15.14, 0.0).unwrap();
        let kf = KalmanFilter::tuned(p, InputModel::Smooth, 1e-3);
        let rts = rts_smooth(&kf, &samples);
        let mut filter = kf.clone();
        let fwd: Vec<Estimate> = samples.iter().map(|s| filter.update(*s)).collect();
        let rms = |e: &[Estimate], r: core::ops::Range<usize>| {
            let n = r.len() as f64;
            (r.map(|k| (e[k].velocity - truth[k]).powi(2)).sum::<f64>() / n).sqrt()
        };
        let (start, rest) = (
            (rms(&rts, 0..50), rms(&fwd, 0..50)),
            (rms(&rts, 300..2000), rms(&fwd, 300..2000)),
        );
        assert!(start.0 < 0.05 * start.1, "first 50 samples: {start:?}");
        assert!(rest.0 < 0.7 * rest.1, "from 0.3 s: {rest:?}");
    }
}
