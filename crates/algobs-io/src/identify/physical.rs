//! Physical parameters from a known gain `G` (force or torque per unit input): multiplying
//! the model `theta'' + B theta' + mu sign(theta') + c = A V` by `G/A` gives the force balance
//! `J theta'' + F_v theta' + F_c sign(theta') + F_0 = G V` with `J = G/A` (inertia),
//! `F_v = G B/A` (viscous), `F_c = G mu/A` (Coulomb), `F_0 = G c/A` (offset); their standard
//! deviations by the delta method on the covariance of `(A, B, mu, c)`.

use super::result::{Friction, Identification};
use serde::Serialize;

/// Physical parameters from a gain `G` (force or torque per unit input).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Physical {
    /// `G / A`.
    pub inertia: f64,
    /// `G B / A`.
    pub viscous: f64,
    /// `G mu / A`.
    pub coulomb: Option<f64>,
    /// `G c / A`.
    pub offset: Option<f64>,
    /// `G (mu s + c) / A`, when not separable.
    pub coulomb_plus_offset: Option<f64>,
}

/// A gain (force or torque per unit of input) that is not a finite number > 0.
#[derive(Debug, thiserror::Error)]
#[error("{} must be a finite number > 0", crate::words::value(crate::words::Opt::Gain, algobs::params::Num(*_0)))]
pub struct BadGain(pub f64);

/// Check a gain for [`Identification::physical`], when given.
pub fn check_gain(gain: Option<f64>) -> Result<(), BadGain> {
    match gain {
        Some(g) if !(g.is_finite() && g > 0.0) => Err(BadGain(g)),
        _ => Ok(()),
    }
}

impl Identification {
    /// Physical values and their standard deviations (delta method on the covariance).
    pub fn physical(&self, gain: f64) -> (Physical, Physical) {
        let (a, b) = (self.a, self.b);
        let c = &self.covariance;
        let n = c.len();
        // The standard deviation of a function with the gradient `grad` with respect to
        // (A, B, third, [fourth]).
        let sd = |grad: &[f64]| -> f64 {
            let mut v = 0.0;
            for (i, gi) in grad.iter().enumerate() {
                for (j, gj) in grad.iter().enumerate() {
                    v += gi * gj * c[i][j];
                }
            }
            v.max(0.0).sqrt()
        };
        // `G x / A` for the parameter `idx` of value `x`, and its standard deviation:
        // d(G x / A) = G/A dx - G x / A^2 dA.
        let ratio = |idx: usize, x: f64| {
            let mut g = vec![0.0; n];
            g[0] = -gain * x / (a * a);
            g[idx] += gain / a;
            (gain * x / a, sd(&g))
        };
        let inertia = {
            let mut g = vec![0.0; n];
            g[0] = -gain / (a * a);
            (gain / a, sd(&g))
        };
        let viscous = ratio(1, b);
        let (coulomb, offset, coulomb_plus_offset) = match self.friction() {
            Some(Friction::Separate { coulomb, offset }) => {
                (Some(ratio(2, coulomb)), Some(ratio(3, offset)), None)
            }
            Some(Friction::Combined {
                coulomb_plus_offset,
            }) => (None, None, Some(ratio(2, coulomb_plus_offset))),
            None => (None, None, None),
        };
        let part = |pick: fn((f64, f64)) -> f64| Physical {
            inertia: pick(inertia),
            viscous: pick(viscous),
            coulomb: coulomb.map(pick),
            offset: offset.map(pick),
            coulomb_plus_offset: coulomb_plus_offset.map(pick),
        };
        (part(|v| v.0), part(|v| v.1))
    }
}
