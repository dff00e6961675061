//! Whether an identified model is physically possible and supported by the data
//! ([`Identification::plausible`]): `A <= 0`, `B` or Coulomb significantly negative, a
//! relative residual above [`MAX_RELATIVE_RESIDUAL`], or `A` within [`GAIN_SIGMAS`]
//! standard deviations of zero are refused.

use super::result::{Friction, Identification};

/// Why an identification is physically impossible or not supported by the data
/// ([`Identification::plausible`]). The messages say why and what data would help; the
/// commands add their own options.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Implausible {
    /// `A <= 0`.
    #[error("A = {a:.6} +- {sd:.3} <= 0, but a motor's input gain is positive: the log does not excite the motor enough for the input to explain its motion (a longer log, a larger input amplitude, or less position noise would help)")]
    NonPositiveGain {
        /// The estimate.
        a: f64,
        /// Its standard deviation.
        sd: f64,
    },
    /// The relative residual above [`MAX_RELATIVE_RESIDUAL`].
    #[error("the model explains too little of the log: relative residual {relative_residual:.3} > {MAX_RELATIVE_RESIDUAL} (the equations are mostly what the model leaves out: position noise, or windows too short for the sampling to resolve, and the estimates then carry a bias their standard deviations do not show; a longer log, a larger input amplitude, or less position noise would help)")]
    UnsupportedFit {
        /// [`Identification::relative_residual`].
        relative_residual: f64,
    },
    /// `A` within [`GAIN_SIGMAS`] standard deviations of zero.
    #[error("A = {a:.6} +- {sd:.3} is not determined by the data (less than {GAIN_SIGMAS} standard deviations from zero): the position noise swamps the motion the input causes (a longer log, a larger input amplitude, or less position noise would help)")]
    UndeterminedGain {
        /// The estimate.
        a: f64,
        /// Its standard deviation.
        sd: f64,
    },
    /// `B` below zero by more than [`SIGN_SIGMAS`] standard deviations.
    #[error("B = {b:.6} +- {sd:.3} < 0 (by more than {SIGN_SIGMAS} standard deviations): negative viscous friction, an unstable motor, is not physical (a longer log, a larger input amplitude, or less position noise would help)")]
    NegativeViscous {
        /// The estimate.
        b: f64,
        /// Its standard deviation.
        sd: f64,
    },
    /// The Coulomb coefficient below zero by more than [`SIGN_SIGMAS`] standard deviations.
    #[error("coulomb = {mu:.6} +- {sd:.3} < 0 (by more than {SIGN_SIGMAS} standard deviations): friction that drives the motion is not physical; the log does not resolve the direction of motion (more reversals, a longer log, a larger input amplitude or less position noise would help)")]
    NegativeCoulomb {
        /// The estimate.
        mu: f64,
        /// Its standard deviation.
        sd: f64,
    },
}

/// The largest relative residual ([`Identification::relative_residual`]) of a supported fit.
/// Measured on the paper's motor (10 s at 1 kHz with reversals, `tests/identify_honest.rs`):
/// at most 0.002, 0.019, 0.097 at position noise 1e-3, 1e-2, 5e-2 (where the intervals
/// hold), 0.83 at noise 1.0 (where A is 4.7 of its standard deviations off); 0.3 lies
/// between. The residual of the whitened equations is noise and
/// model error: when it is most of the equations, the least-squares start is far off
/// (errors in variables) and the simulated instruments built from it are weak.
pub const MAX_RELATIVE_RESIDUAL: f64 = 0.3;

/// `A` must be at least this many standard deviations above zero.
pub const GAIN_SIGMAS: f64 = 3.0;

/// `B` and the Coulomb coefficient may be below zero by at most this many standard deviations
/// (a motor without Coulomb friction gives estimates on both sides of 0).
pub const SIGN_SIGMAS: f64 = 2.0;

impl Identification {
    /// `Ok` when the model is physically possible and supported by the data: the relative
    /// residual at most [`MAX_RELATIVE_RESIDUAL`], `A > 0` and at
    /// least [`GAIN_SIGMAS`] standard deviations from zero, `B` and the Coulomb coefficient
    /// not below zero by more than [`SIGN_SIGMAS`] standard deviations (a small negative
    /// value within the noise of a motor without that friction passes; the estimators use
    /// `max(0, coulomb)`). The first failed rule is the error.
    pub fn plausible(&self) -> Result<(), Implausible> {
        let (a, sd) = (self.a, self.std.a);
        let r = self.relative_residual;
        if r.is_nan() || r > MAX_RELATIVE_RESIDUAL {
            return Err(Implausible::UnsupportedFit {
                relative_residual: self.relative_residual,
            });
        }
        if a.is_nan() || a <= 0.0 {
            return Err(Implausible::NonPositiveGain { a, sd });
        }
        if sd.is_nan() || a < GAIN_SIGMAS * sd {
            return Err(Implausible::UndeterminedGain { a, sd });
        }
        let (b, sd) = (self.b, self.std.b);
        if b + SIGN_SIGMAS * sd < 0.0 {
            return Err(Implausible::NegativeViscous { b, sd });
        }
        if let Some(Friction::Separate { coulomb: mu, .. }) = self.friction() {
            let sd = self.std.coulomb;
            if mu + SIGN_SIGMAS * sd < 0.0 {
                return Err(Implausible::NegativeCoulomb { mu, sd });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::identify::result::Std;

    #[test]
    fn implausible_models_are_named() {
        let id = |a: f64, b: f64, mu: f64, rel: f64| Identification {
            a,
            b,
            coulomb: Some(mu),
            offset: Some(0.0),
            coulomb_plus_offset: None,
            std: Std::from_array([1.0, 1.0, 1.0, 1.0]),
            covariance: vec![vec![0.0; 4]; 4],
            windows: 20,
            residual_rms: 0.0,
            relative_residual: rel,
            direction_fractions: [0.5, 0.5],
            note: None,
            per_direction: None,
        };
        assert_eq!(id(60.0, 15.0, 2.0, 0.01).plausible(), Ok(()));
        // Within the noise of zero friction: passes.
        assert_eq!(id(60.0, -1.9, -1.9, 0.01).plausible(), Ok(()));
        let err = |x: Identification| x.plausible().unwrap_err();
        assert!(matches!(
            err(id(-60.0, 15.0, 2.0, 0.01)),
            Implausible::NonPositiveGain { .. }
        ));
        assert!(matches!(
            err(id(0.0, 15.0, 2.0, 0.01)),
            Implausible::NonPositiveGain { .. }
        ));
        assert!(matches!(
            err(id(2.9, 15.0, 2.0, 0.01)),
            Implausible::UndeterminedGain { .. }
        ));
        assert_eq!(id(3.1, 15.0, 2.0, 0.01).plausible(), Ok(()));
        assert!(matches!(
            err(id(60.0, -2.1, 2.0, 0.01)),
            Implausible::NegativeViscous { .. }
        ));
        assert!(matches!(
            err(id(60.0, 15.0, -2.1, 0.01)),
            Implausible::NegativeCoulomb { .. }
        ));
        assert!(matches!(
            err(id(60.0, 15.0, 2.0, 0.31)),
            Implausible::UnsupportedFit { .. }
        ));
        assert!(matches!(
            err(id(60.0, 15.0, 2.0, f64::NAN)),
            Implausible::UnsupportedFit { .. }
        ));
        assert_eq!(id(60.0, 15.0, 2.0, 0.29).plausible(), Ok(()));
        let msg = err(id(-60.0, 15.0, 2.0, 0.01)).to_string();
        assert!(
            msg.contains("A = -60.") && msg.contains("<= 0") && msg.contains("longer log"),
            "{msg}"
        );
    }
}
