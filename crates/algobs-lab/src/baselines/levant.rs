//! Levant's robust exact differentiator (arbitrary order), the model-free finite-time
//! differentiator of the sliding-mode school, explicitly or implicitly discretized; see
//! [`crate::baselines`].
//!
//! ## The differentiator
//! For a signal `f` whose `n`-th derivative is Lipschitz with constant `L`, the order-`n`
//! differentiator in its non-recursive form (Levant, Int. J. Control 76, 2003, eq. 6-7;
//! written as by Cruz-Zavala and Moreno) is, with `e = z_0 - f` and `[x]^p = |x|^p sign(x)`,
//!
//! ```text
//! z_i' = -k_i L^((i+1)/(n+1)) [e]^((n-i)/(n+1)) + z_(i+1),    i = 0 .. n-1
//! z_n' = -k_n L sign(e)
//! ```
//!
//! and `z_i` converges in finite time to `f^(i)` (exactly without noise; with noise of size
//! `eps`, to within `O(L^(i/(n+1)) eps^((n+1-i)/(n+1)))`). The gains are Levant's recursive
//! `lambda = (1.1, 1.5, 2, 3, 5, 8)` (`lambda_0` in the last equation) turned into the
//! non-recursive form, `k_i = lambda_(n-i) k_(i-1)^((n-i)/(n-i+1))` with `k_(-1) = 1`: for
//! `n = 2`, `k = (2, 2.12, 1.1)`, the set usually quoted. The velocity is `z_1`, the
//! acceleration `z_2` (from `n = 2` on). It uses no model: no input, no parameters but `L`.
//!
//! ## Discretizations
//! - *Explicit* (forward Euler, the usual one): `z(k+1) = z(k) + h z'(z(k), f(k))` with the
//!   step `h` of the samples' own times. Large `L h` chatters (the sign term's `k_n L h`).
//! - *Implicit* (backward Euler, Mojallizadeh, Brogliato and Acary 2021): the right-hand side
//!   at `k + 1`, with `sign` set-valued at 0. All equations depend on `z` only through
//!   `e(k+1) = z_0(k+1) - f(k+1)`, so the step reduces to one scalar equation: with
//!   `c = z_0 + h z_1 + ... + h^n z_n - f(k+1)` (the predictor, `z` at `k`) and
//!   `g(e) = e + sum_i h^(i+1) k_i L^((i+1)/(n+1)) [e]^((n-i)/(n+1))` (`i = 0 .. n-1`),
//!
//!   ```text
//!   |c| <= h^(n+1) k_n L:  e = 0, sign(e) = c / (h^(n+1) k_n L)
//!   otherwise:             e = sign(c) x, x > 0 the root of g(x) + h^(n+1) k_n L = |c|
//!   ```
//!
//!   (`g` is increasing and `g(x) >= x`, so the root is unique and in `(0, |c|]`: bisection),
//!   and `z(k+1)` follows from `z_n` down (each `z_i(k+1) = z_i(k) + h z_i'` with the new
//!   `e` and `z_(i+1)(k+1)`). It does not chatter at any `L h`.

/// Levant's recursive gains `lambda_0 .. lambda_5` (Levant 2003).
const LAMBDA: [f64; 6] = [1.1, 1.5, 2.0, 3.0, 5.0, 8.0];

use algobs::{Estimate, Sample, StateEstimator};

/// The discretization of [`LevantDifferentiator`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Discretization {
    /// Forward Euler.
    Explicit,
    /// Backward Euler with the set-valued sign.
    Implicit,
}

/// Levant's differentiator of order `n` (1 to 5); see the module docs.
#[derive(Clone, Debug)]
pub struct LevantDifferentiator {
    order: usize,
    lipschitz: f64,
    discretization: Discretization,
    gains: [f64; 6],
    z: [f64; 6],
    last_t: f64,
    started: bool,
}

impl LevantDifferentiator {
    /// Order `order` (1 to 5: the velocity from 1, the acceleration from 2), Lipschitz constant
    /// `lipschitz` (> 0) of the `order`-th derivative of the position.
    pub fn new(order: usize, lipschitz: f64, discretization: Discretization) -> Self {
        let n = order.clamp(1, 5);
        let mut gains = [0.0; 6];
        let mut prev = 1.0f64;
        for (i, g) in gains.iter_mut().enumerate().take(n + 1) {
            let m = n - i; // lambda index
            let p = if m == 0 {
                0.0
            } else {
                m as f64 / (m + 1) as f64
            };
            *g = LAMBDA[m] * prev.powf(p);
            prev = *g;
        }
        Self {
            order: n,
            lipschitz,
            discretization,
            gains,
            z: [0.0; 6],
            last_t: f64::NEG_INFINITY,
            started: false,
        }
    }

    /// The non-recursive gains `k_0 .. k_n`.
    pub fn gains(&self) -> &[f64] {
        &self.gains[..=self.order]
    }

    /// `k_i L^((i+1)/(n+1))` and the exponent `(n-i)/(n+1)` of equation `i`.
    fn term(&self, i: usize) -> (f64, f64) {
        let n1 = (self.order + 1) as f64;
        (
            self.gains[i] * self.lipschitz.powf((i + 1) as f64 / n1),
            (self.order - i) as f64 / n1,
        )
    }

    fn explicit(&mut self, h: f64, f: f64) {
        let e = self.z[0] - f;
        let n = self.order;
        let mut dz = [0.0; 6];
        for (i, d) in dz.iter_mut().enumerate().take(n + 1) {
            let (k, p) = self.term(i);
            let next = if i < n { self.z[i + 1] } else { 0.0 };
            *d = -k * signed_pow(e, p) + next;
        }
        for (z, d) in self.z.iter_mut().zip(dz).take(n + 1) {
            *z += h * d;
        }
    }

    fn implicit(&mut self, h: f64, f: f64) {
        let n = self.order;
        // The predictor c and the coefficients of g.
        let mut c = -f;
        let mut hp = 1.0;
        for i in 0..=n {
            c += hp * self.z[i];
            hp *= h;
        }
        let (kn, _) = self.term(n);
        let dead = h.powi(n as i32 + 1) * kn;
        let coef: Vec<(f64, f64)> = (0..n)
            .map(|i| {
                let (k, p) = self.term(i);
                (h.powi(i as i32 + 1) * k, p)
            })
            .collect();
        let (e, s) = if c.abs() <= dead {
            (0.0, c / dead)
        } else {
            let target = c.abs() - dead;
            let g = |x: f64| x + coef.iter().map(|(a, p)| a * x.powf(*p)).sum::<f64>();
            // g(x) >= x: the root lies in (0, target]; bisection to a bracket, Newton after.
            let (mut lo, mut hi) = (0.0, target);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if g(mid) > target {
                    hi = mid;
                } else {
                    lo = mid;
                }
                if hi - lo <= 1e-15 * hi.max(1e-300) {
                    break;
                }
            }
            (c.signum() * 0.5 * (lo + hi), c.signum())
        };
        // z(k+1) from z_n down.
        let mut next = 0.0;
        for i in (0..=n).rev() {
            let (k, p) = self.term(i);
            let sig = if i == n { s } else { signed_pow(e, p) };
            let dz = -k * sig + if i < n { next } else { 0.0 };
            self.z[i] += h * dz;
            next = self.z[i];
        }
    }
}

/// `|x|^p sign(x)` (`sign` for `p = 0`).
fn signed_pow(x: f64, p: f64) -> f64 {
    if p == 0.0 {
        x.signum() * (x != 0.0) as u8 as f64
    } else {
        x.signum() * x.abs().powf(p)
    }
}

impl StateEstimator for LevantDifferentiator {
    fn update(&mut self, s: Sample) -> Estimate {
        if !s.is_finite() || s.t <= self.last_t {
            return Estimate::NOT_READY;
        }
        if !self.started {
            // From the first position, every derivative 0 (as a user would start it).
            self.z = [0.0; 6];
            self.z[0] = s.position;
            self.started = true;
        } else {
            let h = s.t - self.last_t;
            match self.discretization {
                Discretization::Explicit => self.explicit(h, s.position),
                Discretization::Implicit => self.implicit(h, s.position),
            }
        }
        self.last_t = s.t;
        let acceleration = if self.order >= 2 { self.z[2] } else { 0.0 };
        Estimate::ready(self.z[1], acceleration)
    }

    fn reset(&mut self) {
        self.started = false;
        self.last_t = f64::NEG_INFINITY;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The gains Levant's papers quote for the second order: 2, 2.12, 1.1.
    #[test]
    fn second_order_gains_are_levants() {
        let d = LevantDifferentiator::new(2, 1.0, Discretization::Explicit);
        let k = d.gains();
        assert!((k[0] - 2.0).abs() < 1e-12);
        assert!((k[1] - 1.5 * 2f64.sqrt()).abs() < 1e-12, "{}", k[1]);
        assert!((k[2] - 1.1).abs() < 1e-12);
        let d1 = LevantDifferentiator::new(1, 1.0, Discretization::Explicit);
        assert!((d1.gains()[0] - 1.5).abs() < 1e-12 && (d1.gains()[1] - 1.1).abs() < 1e-12);
    }

    /// On `sin t` (every derivative bounded by 1, so L = 1 is enough and 4 a margin), both
    /// discretizations converge to the velocity `cos t` and the acceleration `-sin t`: within
    /// a few 1e-3 after 5 s at 1 kHz, noiseless.
    #[test]
    fn both_discretizations_converge_to_the_derivatives() {
        for disc in [Discretization::Explicit, Discretization::Implicit] {
            let mut d = LevantDifferentiator::new(2, 4.0, disc);
            let (mut ev, mut ea) = (0f64, 0f64);
            for k in 0..10_000 {
                let t = k as f64 * 1e-3;
                let e = d.update(Sample::new(t, t.sin(), 0.0));
                if t >= 5.0 {
                    ev = ev.max((e.velocity - t.cos()).abs());
                    ea = ea.max((e.acceleration + t.sin()).abs());
                }
            }
            assert!(ev < 5e-3 && ea < 5e-2, "{disc:?}: {ev} {ea}");
        }
    }

    /// The implicit step solves its equation: the new state satisfies the backward-Euler
    /// relations with the e it found (a sign error in any term would break one).
    #[test]
    fn the_implicit_step_is_backward_euler() {
        let mut d = LevantDifferentiator::new(2, 50.0, Discretization::Implicit);
        d.update(Sample::new(0.0, 1.0, 0.0));
        d.z = [1.0, 0.3, -0.2, 0.0, 0.0, 0.0];
        let before = d.z;
        let (h, f) = (1e-2, 1.2);
        d.implicit(h, f);
        let e = d.z[0] - f;
        let (k0, p0) = d.term(0);
        let (k1, p1) = d.term(1);
        let r0 = before[0] + h * (-k0 * signed_pow(e, p0) + d.z[1]) - d.z[0];
        let r1 = before[1] + h * (-k1 * signed_pow(e, p1) + d.z[2]) - d.z[1];
        let (k2, _) = d.term(2);
        let r2 = before[2] + h * (-k2 * e.signum()) - d.z[2];
        assert!(e != 0.0);
        assert!(
            r0.abs() < 1e-12 && r1.abs() < 1e-12 && r2.abs() < 1e-12,
            "{r0} {r1} {r2}"
        );
    }
}
