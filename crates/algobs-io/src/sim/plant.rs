//! The simulated DC motor and amplifier.
//!
//! ```text
//! theta'' = A sat(V) - B theta' - F,   sat(V) = clamp(V, -limit, limit)
//! F = mu sign(theta') + offset                         when |theta'| > band
//! F = clamp(A sat(V) - B theta' - offset, -mu, mu) + offset    when |theta'| <= band
//! ```
//!
//! The second line is Karnopp's stick-slip model: inside a tiny velocity band around zero the
//! Coulomb friction balances the other forces up to its maximum `mu`, so a motor at rest whose
//! net drive `|A V - offset|` is at most `mu` stays at rest (its acceleration is zero), and one
//! driven harder breaks away with the friction `mu` opposing the drive, exactly as
//! `mu sign(theta')` will once it moves. At the paper's start (`theta'(0) = 0`, `A V = 48.9 > mu`)
//! the motor breaks away at once with friction `+mu`, which is the constant disturbance the
//! paper's observer assumes. The band (default `1e-9 rad/s`) only needs to catch the exact
//! zero of a start at rest or a step that lands on zero.

use algobs::params::{non_negative, positive, ParamError};
use algobs::MotorParams;

/// The motor, its friction and its amplifier.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plant {
    /// The model (`A`, `B`, Coulomb `mu`).
    pub params: MotorParams,
    /// Constant offset of the friction (rad/s^2), e.g. gravity or an asymmetry; 0 in the paper.
    pub offset: f64,
    /// Half-width of Karnopp's stick band (rad/s).
    pub stick_band: f64,
    /// Amplifier limit (V).
    pub limit: f64,
}

impl Plant {
    /// The motor `params` with no offset, the default stick band and a 10 V amplifier.
    pub fn new(params: MotorParams) -> Self {
        Self {
            params,
            offset: 0.0,
            stick_band: 1e-9,
            limit: 10.0,
        }
    }

    /// Check the plant's own settings.
    pub fn validate(&self) -> Result<(), ParamError> {
        if !self.offset.is_finite() {
            return Err(ParamError::NotFinite("friction offset", self.offset));
        }
        non_negative("stick band", self.stick_band)?;
        positive("amplifier limit", self.limit)?;
        Ok(())
    }

    /// The amplifier's output for a commanded voltage.
    pub fn saturate(&self, v: f64) -> f64 {
        v.clamp(-self.limit, self.limit)
    }

    /// The friction `F` (Coulomb plus offset) at velocity `omega` under the saturated voltage `v`.
    pub fn friction(&self, omega: f64, v: f64) -> f64 {
        let p = &self.params;
        if omega.abs() > self.stick_band {
            p.mu() * omega.signum() + self.offset
        } else {
            let net = p.a() * v - p.b() * omega - self.offset;
            net.clamp(-p.mu(), p.mu()) + self.offset
        }
    }

    /// `theta''` at velocity `omega` under the commanded voltage `v` (saturated here).
    pub fn acceleration(&self, omega: f64, v: f64) -> f64 {
        let v = self.saturate(v);
        let p = &self.params;
        p.a() * v - p.b() * omega - self.friction(omega, v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn friction_opposes_motion_and_sticks_at_rest() {
        let p = Plant::new(MotorParams::new(10.0, 1.0, 2.0).unwrap());
        assert_eq!(p.friction(1.0, 0.0), 2.0);
        assert_eq!(p.friction(-1.0, 0.0), -2.0);
        // At rest with drive A V = 1 < mu: stuck, zero acceleration.
        assert_eq!(p.acceleration(0.0, 0.1), 0.0);
        // At rest with A V = 5 > mu: breaks away with 5 - 2.
        assert_eq!(p.acceleration(0.0, 0.5), 3.0);
        assert_eq!(p.acceleration(0.0, -0.5), -3.0);
        // Saturation.
        assert_eq!(p.acceleration(1.0, 100.0), 10.0 * 10.0 - 1.0 - 2.0);
    }
}
