//! Test support for the estimators of this folder: an integrator independent of their exact
//! sampled model (the classical fourth-order Runge-Kutta method, in sub-steps) and a fixed
//! Gaussian generator (xorshift64, Box-Muller), so that the logs are the same on every machine;
//! and a motor's log made with them.

extern crate std;
use std::vec::Vec;

use crate::estimator::Sample;

/// `x` advanced over `[t, t + h]` by `sub` RK4 steps of `x' = f(t, x)`.
pub(super) fn rk4(
    f: impl Fn(f64, [f64; 2]) -> [f64; 2],
    mut x: [f64; 2],
    t: f64,
    h: f64,
    sub: usize,
) -> [f64; 2] {
    let dt = h / sub as f64;
    for i in 0..sub {
        let s = t + i as f64 * dt;
        let k1 = f(s, x);
        let k2 = f(
            s + dt / 2.0,
            [x[0] + dt / 2.0 * k1[0], x[1] + dt / 2.0 * k1[1]],
        );
        let k3 = f(
            s + dt / 2.0,
            [x[0] + dt / 2.0 * k2[0], x[1] + dt / 2.0 * k2[1]],
        );
        let k4 = f(s + dt, [x[0] + dt * k3[0], x[1] + dt * k3[1]]);
        for j in 0..2 {
            x[j] += dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
    }
    x
}

/// Standard normal numbers from a xorshift64 state (Box-Muller on two uniforms in (0, 1)).
pub(super) struct Gaussian(pub(super) u64);

impl Gaussian {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        ((self.0 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// `sigma` times a standard normal number.
    pub(super) fn sample(&mut self, sigma: f64) -> f64 {
        sigma
            * libm::sqrt(-2.0 * libm::log(self.uniform()))
            * libm::cos(2.0 * core::f64::consts::PI * self.uniform())
    }
}

/// `theta'' + b theta' + mu sign(theta') + gamma = a V` by [`rk4`], 16 sub-steps per sample
/// (independent of the estimators' exact sampled model), from rest,
/// `V = v0 + 0.9 sin(2 pi 0.5 t)`, at the times given; white position noise `sigma`
/// ([`Gaussian`], a fixed seed). The samples and the true velocities.
pub(super) fn sine_log(
    a: f64,
    b: f64,
    times: &[f64],
    v0: f64,
    mu: f64,
    gamma: f64,
    sigma: f64,
) -> (Vec<Sample>, Vec<f64>) {
    let input = |t: f64| v0 + 0.9 * (2.0 * core::f64::consts::PI * 0.5 * t).sin();
    let f = |s: f64, x: [f64; 2]| {
        [
            x[1],
            a * input(s) - b * x[1] - mu * x[1].signum() * (x[1] != 0.0) as u8 as f64 - gamma,
        ]
    };
    let mut x = [0.0f64, 0.0];
    let mut noise = Gaussian(0x2545_f491_4f6c_dd1d);
    let (mut samples, mut truth) = (Vec::new(), Vec::new());
    for (k, &t) in times.iter().enumerate() {
        samples.push(Sample::new(t, x[0] + noise.sample(sigma), input(t)));
        truth.push(x[1]);
        if k + 1 < times.len() {
            x = rk4(f, x, t, times[k + 1] - t, 16);
        }
    }
    (samples, truth)
}
