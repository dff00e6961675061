//! Test support for the estimators of this folder: an integrator independent of their exact
//! sampled model (the classical fourth-order Runge-Kutta method, in sub-steps) and a fixed
//! Gaussian generator (xorshift64, Box-Muller), so that the logs are the same on every machine.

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
