//! The paper's baseline: Simulink's Derivative block, a backward difference between samples.
//!
//! ```text
//! theta'_n[k]  = (theta[k] - theta[k-1]) / (t[k] - t[k-1]),  theta'_n[0] = 0
//! theta''_n[k] = (theta'_n[k] - theta'_n[k-1]) / (t[k] - t[k-1]),  theta''_n[0] = 0
//! ```
//!
//! (ERRATA, "Numerical derivative used in Simulink": the same block applied twice for the
//! acceleration). Its error is `O(h)` in the derivatives plus the noise amplified by `1/h`
//! (velocity) and `1/h^2` (acceleration): with position noise of standard deviation `sigma` at
//! step `h`, the velocity error has standard deviation `sqrt(2) sigma / h` and the acceleration
//! `sqrt(6) sigma / h^2`. It is ready from the third sample on (the first two outputs of the
//! Simulink block are its initial zeros, not estimates).

use crate::estimator::{Estimate, Sample, StateEstimator};

/// Backward-difference velocity and acceleration; see the module documentation.
#[derive(Clone, Debug, Default)]
pub struct BackwardDifference {
    count: u64,
    last: Sample,
    last_velocity: f64,
}

impl BackwardDifference {
    /// A new differentiator.
    pub fn new() -> Self {
        Self::default()
    }
}

impl StateEstimator for BackwardDifference {
    fn update(&mut self, s: Sample) -> Estimate {
        if !s.is_finite() || (self.count > 0 && s.t <= self.last.t) {
            return Estimate::NOT_READY;
        }
        let (velocity, acceleration) = if self.count == 0 {
            (0.0, 0.0)
        } else {
            let h = s.t - self.last.t;
            let v = (s.position - self.last.position) / h;
            let a = if self.count == 1 {
                0.0
            } else {
                (v - self.last_velocity) / h
            };
            (v, a)
        };
        if !(velocity.is_finite() && acceleration.is_finite()) {
            return Estimate::NOT_READY;
        }
        self.count = self.count.saturating_add(1);
        self.last = s;
        self.last_velocity = velocity;
        if self.count >= 3 {
            Estimate::ready(velocity, acceleration)
        } else {
            Estimate::NOT_READY
        }
    }

    fn reset(&mut self) {
        *self = Self::default();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn differences_a_parabola() {
        // theta = t^2 / 2 + 3 t: backward velocity = t - h/2 + 3, acceleration = 1.
        let h = 0.01;
        let mut d = BackwardDifference::new();
        for k in 0..10 {
            let t = k as f64 * h;
            let e = d.update(Sample::new(t, t * t / 2.0 + 3.0 * t, 0.0));
            assert_eq!(e.ready, k >= 2);
            if e.ready {
                assert!((e.velocity - (t - h / 2.0 + 3.0)).abs() < 1e-12);
                assert!((e.acceleration - 1.0).abs() < 1e-9);
            }
        }
    }
}
