//! Coulomb friction from estimated states (paper eqs. 18-21).
//!
//! With `theta'' + B theta' + mu sign(theta') = A V` and estimates of `theta'` and `theta''`,
//! the disturbance is read off the model (eq. 18):
//!
//! ```text
//! Gamma_e = A V - theta''_e - B theta'_e         (= mu sign(theta'))
//! mu_e    = Gamma_e sign(theta')                 (eq. 21 while the motor turns one way)
//! ```
//!
//! Eq. (21) is only meaningful while the motor keeps turning in the direction it first
//! turned: the paper's observer assumes a constant disturbance since its start. The estimator
//! therefore records that direction (the sign of the first estimated velocity whose magnitude
//! exceeds [`CoulombEstimator::DIRECTION_THRESHOLD`]) and, once an estimated velocity of the
//! opposite sign beyond that threshold is seen, flags every later value as not valid instead of
//! printing a wrong number silently.
//!
//! The accuracy is that of the state estimates: an error `e_v` in velocity and `e_a` in
//! acceleration gives an error `e_a + B e_v` in `mu`.

use crate::estimator::Estimate;
use crate::params::MotorParams;

/// One Coulomb estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoulombEstimate {
    /// The estimated disturbance `Gamma_e = A V - theta''_e - B theta'_e` (eq. 18), signed.
    pub disturbance: f64,
    /// `mu_e = Gamma_e sign(direction)` (eq. 21); meaningful only when `valid`.
    pub mu: f64,
    /// Direction of motion assumed by eq. (21): +1 or -1, 0 while not yet known.
    pub direction: i8,
    /// False once the motor has reversed (or before its direction is known).
    pub valid: bool,
}

/// Streaming Coulomb estimator on top of any state estimator; see the module documentation.
#[derive(Clone, Debug)]
pub struct CoulombEstimator {
    params: MotorParams,
    direction: i8,
    reversed: bool,
}

impl CoulombEstimator {
    /// Velocity magnitude (rad/s) above which the sign of the estimated velocity is trusted as
    /// the direction of motion.
    pub const DIRECTION_THRESHOLD: f64 = 1e-3;

    /// A new estimator for the motor `params` (its `mu` is not used).
    pub fn new(params: MotorParams) -> Self {
        Self {
            params,
            direction: 0,
            reversed: false,
        }
    }

    /// Whether a reversal has been seen.
    pub fn reversed(&self) -> bool {
        self.reversed
    }

    /// The estimate from the input `input` that acted on the motor at the estimate's time and
    /// the state estimate `state`; `None` while the state estimate is not ready.
    pub fn update(&mut self, input: f64, state: &Estimate) -> Option<CoulombEstimate> {
        if !state.ready || !input.is_finite() {
            return None;
        }
        let v = state.velocity;
        if v.abs() > Self::DIRECTION_THRESHOLD {
            let s = if v > 0.0 { 1 } else { -1 };
            if self.direction == 0 {
                self.direction = s;
            } else if s != self.direction {
                self.reversed = true;
            }
        }
        // Eq. (18): Gamma = A V - theta'' - B theta'.
        let disturbance = self.params.a() * input - state.acceleration - self.params.b() * v;
        Some(CoulombEstimate {
            disturbance,
            mu: disturbance * f64::from(self.direction),
            direction: self.direction,
            valid: self.direction != 0 && !self.reversed,
        })
    }

    /// Forget the direction and the reversal flag.
    pub fn reset(&mut self) {
        self.direction = 0;
        self.reversed = false;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_disturbance_off_the_model_and_flags_reversals() {
        let p = MotorParams::new(2.0, 3.0, 0.0).unwrap();
        let mut c = CoulombEstimator::new(p);
        assert!(c.update(1.0, &Estimate::NOT_READY).is_none());
        // V = 1, theta' = 0.1, theta'' = 0.5: Gamma = 2 - 0.5 - 0.3 = 1.2.
        let e = c.update(1.0, &Estimate::ready(0.1, 0.5)).unwrap();
        assert!((e.disturbance - 1.2).abs() < 1e-12 && (e.mu - 1.2).abs() < 1e-12 && e.valid);
        // Turning backwards with Gamma = -1.2: mu = 1.2 would be right, but eq. (21) as used by
        // an observer with memory is not, so the value is flagged.
        let e = c.update(-1.0, &Estimate::ready(-0.1, -0.5)).unwrap();
        assert!((e.disturbance + 1.2).abs() < 1e-12 && !e.valid && c.reversed());
    }

    #[test]
    fn negative_direction_gives_positive_mu() {
        let p = MotorParams::new(2.0, 3.0, 0.0).unwrap();
        let mut c = CoulombEstimator::new(p);
        let e = c.update(-1.0, &Estimate::ready(-0.1, -0.5)).unwrap();
        assert!((e.mu - 1.2).abs() < 1e-12 && e.valid && e.direction == -1);
    }
}
