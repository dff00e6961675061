//! PD position control on an estimated velocity, with Coulomb compensation (paper eqs. 22-27).
//!
//! ```text
//! V_pd = kp (theta* - y) + kv (theta*' - theta'_e)
//! kp = a^2 / A,   kv = (2 a - B) / A                          (eqs. 24-25)
//! V_c  = (mu / A) sign(theta'_e)      if |theta'_e| > threshold
//!      = (mu / A) sign(V_pd)          otherwise                (eqs. 26-27, sign per ERRATA)
//! V    = clamp(V_pd + V_c, -limit, limit)
//! ```
//!
//! `y` is the measured position, `theta*'` the exact derivative of the reference, `a > B/2` the
//! common location `-a` of both closed-loop poles (`s^2 + (kv A + B) s + kp A = (s + a)^2`,
//! eq. 22-23). The compensation `mu/A` volts has the sign of the motion, so that it cancels the
//! friction `mu sign(theta')` (ERRATA: the printed minus sign is the paper's own convention);
//! near zero velocity the direction of motion is unknown and the sign of the PD action (the
//! direction the controller pushes) is used instead. Until the velocity estimate is ready the
//! controller uses `theta'_e = 0`: pure proportional action on the position error plus the
//! reference's velocity feed-forward.

use crate::estimator::Estimate;
use crate::params::{non_negative, positive, MotorParams, ParamError};

/// Configuration of a [`PdController`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PdConfig {
    params: MotorParams,
    pole: f64,
    compensation: bool,
    direction_threshold: f64,
    limit: f64,
}

impl PdConfig {
    /// Default velocity threshold of the compensation: 0.05 rad/s.
    pub const DEFAULT_THRESHOLD: f64 = 0.05;
    /// Default amplifier limit: 10 V.
    pub const DEFAULT_LIMIT: f64 = 10.0;

    /// Poles at `-pole` [1/s] (both at `-a`; `a` must exceed `B/2` so that `kv > 0`), Coulomb
    /// compensation with the model's `mu` ([`MotorParams::mu`]), default threshold and limit.
    pub fn new(params: MotorParams, pole: f64) -> Self {
        Self {
            params,
            pole,
            compensation: true,
            direction_threshold: Self::DEFAULT_THRESHOLD,
            limit: Self::DEFAULT_LIMIT,
        }
    }

    /// Compensate the Coulomb friction with the model's `mu` (eqs. 26-27; on by default).
    pub fn with_compensation(mut self, on: bool) -> Self {
        self.compensation = on;
        self
    }

    /// Velocity magnitude below which the compensation follows the sign of the PD action,
    /// `>= 0`.
    pub fn with_direction_threshold(mut self, threshold: f64) -> Self {
        self.direction_threshold = threshold;
        self
    }

    /// Amplifier limit: the output is clamped to `[-limit, limit]` volts, `> 0`.
    pub fn with_limit(mut self, limit: f64) -> Self {
        self.limit = limit;
        self
    }

    /// The motor model.
    pub fn params(&self) -> MotorParams {
        self.params
    }

    /// The pole `a` (1/s).
    pub fn pole(&self) -> f64 {
        self.pole
    }

    /// The compensation's Coulomb coefficient: the model's `mu`, or 0 without compensation.
    pub fn coulomb(&self) -> f64 {
        if self.compensation {
            self.params.mu()
        } else {
            0.0
        }
    }

    /// The direction threshold (rad/s).
    pub fn direction_threshold(&self) -> f64 {
        self.direction_threshold
    }

    /// The amplifier limit (V).
    pub fn limit(&self) -> f64 {
        self.limit
    }

    /// Check the configuration.
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("pole a", self.pole)?;
        if self.pole * 2.0 <= self.params.b() {
            return Err(ParamError::NotPositive(
                "kv = (2a - B)/A",
                (2.0 * self.pole - self.params.b()) / self.params.a(),
            ));
        }
        non_negative("direction threshold", self.direction_threshold)?;
        positive("amplifier limit", self.limit)?;
        Ok(())
    }

    /// Proportional gain `kp = a^2 / A` (eq. 24).
    pub fn kp(&self) -> f64 {
        self.pole * self.pole / self.params.a()
    }

    /// Derivative gain `kv = (2a - B) / A` (eq. 25).
    pub fn kv(&self) -> f64 {
        (2.0 * self.pole - self.params.b()) / self.params.a()
    }
}

/// The PD law with Coulomb compensation; see the module documentation. Stateless: all it needs
/// is in its arguments, so one controller serves any number of loops.
#[derive(Clone, Copy, Debug)]
pub struct PdController {
    config: PdConfig,
    kp: f64,
    kv: f64,
}

impl PdController {
    /// A controller from a validated configuration.
    pub fn new(config: PdConfig) -> Result<Self, ParamError> {
        config.validate()?;
        Ok(Self {
            config,
            kp: config.kp(),
            kv: config.kv(),
        })
    }

    /// The configuration.
    pub fn config(&self) -> &PdConfig {
        &self.config
    }

    /// The voltage for reference `reference` with exact derivative `reference_velocity`,
    /// measured position `measured` and velocity estimate `state` (0 when not ready).
    pub fn control(
        &self,
        reference: f64,
        reference_velocity: f64,
        measured: f64,
        state: &Estimate,
    ) -> f64 {
        let velocity = if state.ready { state.velocity } else { 0.0 };
        let pd = self.kp * (reference - measured) + self.kv * (reference_velocity - velocity);
        let vc = self.config.coulomb() / self.config.params.a();
        // Eqs. (26)-(27) with ERRATA's sign: the compensation pushes in the direction of motion.
        let direction = if velocity.abs() > self.config.direction_threshold {
            velocity
        } else {
            pd
        };
        let comp = if direction > 0.0 {
            vc
        } else if direction < 0.0 {
            -vc
        } else {
            0.0
        };
        let v = pd + comp;
        if v.is_nan() {
            return 0.0;
        }
        v.clamp(-self.config.limit, self.config.limit)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gains_place_both_poles_at_minus_a() {
        let p = MotorParams::new(61.14, 15.14, 2.0).unwrap();
        let c = PdConfig::new(p, 80.0);
        // s^2 + (kv A + B) s + kp A = s^2 + 2 a s + a^2.
        assert!((c.kv() * p.a() + p.b() - 160.0).abs() < 1e-12);
        assert!((c.kp() * p.a() - 6400.0).abs() < 1e-9);
        assert!(PdController::new(PdConfig::new(p, 7.0)).is_err());
    }

    #[test]
    fn compensation_has_the_sign_of_motion_and_output_is_limited() {
        let p = MotorParams::new(50.0, 10.0, 5.0).unwrap();
        let c = PdController::new(PdConfig::new(p, 20.0)).unwrap();
        // On target, moving forward: only the compensation, +mu/A = +0.1 V, minus kv * v.
        let v = c.control(0.0, 1.0, 0.0, &Estimate::ready(1.0, 0.0));
        assert!((v - 0.1).abs() < 1e-12, "{v}");
        let v = c.control(0.0, -1.0, 0.0, &Estimate::ready(-1.0, 0.0));
        assert!((v + 0.1).abs() < 1e-12, "{v}");
        // At rest, pushed backwards by the position error: compensation follows the PD sign.
        let v = c.control(-0.001, 0.0, 0.0, &Estimate::NOT_READY);
        assert!((v - (-0.001 * c.config().kp() - 0.1)).abs() < 1e-12, "{v}");
        assert_eq!(c.control(1e3, 0.0, 0.0, &Estimate::NOT_READY), 10.0);
        assert_eq!(c.control(-1e3, 0.0, 0.0, &Estimate::NOT_READY), -10.0);
    }
}
