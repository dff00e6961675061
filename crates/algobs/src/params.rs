//! Motor parameters: the normalised model `theta'' + B theta' + mu sign(theta') = A V`.

use core::fmt;

/// Why a set of parameters was refused. Each variant names the parameter (by the name the
/// configuration gives it) and the value; [`ParamError::OutOfRange`] also gives the range
/// that would be accepted, [`ParamError::Singular`] says what cannot be computed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamError {
    /// The named parameter is NaN or infinite.
    NotFinite(&'static str, f64),
    /// The named parameter must be strictly positive.
    NotPositive(&'static str, f64),
    /// The named parameter must not be negative.
    Negative(&'static str, f64),
    /// The named parameter (or a quantity derived from the parameters, such as the samples in
    /// a window) is outside `[min, max]`.
    OutOfRange {
        /// What is out of range.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The smallest accepted value.
        min: f64,
        /// The largest accepted value.
        max: f64,
    },
    /// The parameters make a computation singular (for example a window whose regression
    /// cannot separate its unknowns).
    Singular {
        /// What is singular, and why.
        what: &'static str,
    },
}

/// A number for a message: plain where that is short, in exponent form for very large or
/// small magnitudes (`1e308`, not its 309 digits).
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let a = self.0.abs();
        if a != 0.0 && a.is_finite() && !(1e-4..1e7).contains(&a) {
            write!(f, "{:e}", self.0)
        } else {
            write!(f, "{}", self.0)
        }
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParamError::NotFinite(name, v) => write!(f, "parameter {name} = {v} is not finite"),
            ParamError::NotPositive(name, v) => {
                write!(
                    f,
                    "parameter {name} = {} must be strictly positive",
                    Num(*v)
                )
            }
            ParamError::Negative(name, v) => {
                write!(f, "parameter {name} = {} must not be negative", Num(*v))
            }
            ParamError::OutOfRange {
                name,
                value,
                min,
                max,
            } => {
                write!(
                    f,
                    "{name} = {} is out of range: it must be in [{}, {}]",
                    Num(*value),
                    Num(*min),
                    Num(*max)
                )
            }
            ParamError::Singular { what } => write!(f, "singular: {what}"),
        }
    }
}

impl core::error::Error for ParamError {}

/// Check that `value` lies in `[min, max]` (NaN does not).
pub fn in_range(name: &'static str, value: f64, min: f64, max: f64) -> Result<f64, ParamError> {
    if value >= min && value <= max {
        Ok(value)
    } else {
        Err(ParamError::OutOfRange {
            name,
            value,
            min,
            max,
        })
    }
}

/// Check that `value` is finite and strictly positive.
pub fn positive(name: &'static str, value: f64) -> Result<f64, ParamError> {
    if !value.is_finite() {
        Err(ParamError::NotFinite(name, value))
    } else if value <= 0.0 {
        Err(ParamError::NotPositive(name, value))
    } else {
        Ok(value)
    }
}

/// Check that `value` is finite and not negative.
pub fn non_negative(name: &'static str, value: f64) -> Result<f64, ParamError> {
    if !value.is_finite() {
        Err(ParamError::NotFinite(name, value))
    } else if value < 0.0 {
        Err(ParamError::Negative(name, value))
    } else {
        Ok(value)
    }
}

/// The normalised motor model of the paper, eq. (4):
///
/// ```text
/// theta'' + B theta' + mu sign(theta') = A V
/// ```
///
/// - `A = K/J = k/(n J)` [V^-1 s^-2]: input gain, strictly positive;
/// - `B = nu/J` [s^-1]: viscous friction over inertia, not negative;
/// - `mu = Gamma_c/(n J)` [rad s^-2]: Coulomb friction coefficient, not negative.
///
/// The defaults are the ERRATA's values for the paper's Harmonic Drive motor:
/// `A = 61.14`, `B = 15.14`, `mu = 2.0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotorParams {
    a: f64,
    b: f64,
    mu: f64,
}

impl Default for MotorParams {
    fn default() -> Self {
        Self::PAPER
    }
}

impl MotorParams {
    /// The paper's motor (ERRATA): `A = 61.14`, `B = 15.14`, `mu = 2.0`.
    pub const PAPER: MotorParams = MotorParams {
        a: 61.14,
        b: 15.14,
        mu: 2.0,
    };

    /// The largest `A` and `mu` a model may have (far beyond any motor in any unit: `A` of
    /// `1e6` rad/(V s^2) in counts of a 2^24-count encoder is `3e12`); beyond, the exact step
    /// models overflow and nothing could be estimated.
    pub const MAX_GAIN: f64 = 1e15;
    /// The largest `B` (a time constant of a nanosecond).
    pub const MAX_VISCOUS: f64 = 1e9;

    /// Normalised parameters, validated: `0 < A <= MAX_GAIN`, `0 <= B <= MAX_VISCOUS`,
    /// `0 <= mu <= MAX_GAIN`.
    pub fn new(a: f64, b: f64, mu: f64) -> Result<Self, ParamError> {
        Ok(Self {
            a: in_range("A", positive("A", a)?, 0.0, Self::MAX_GAIN)?,
            b: in_range("B", non_negative("B", b)?, 0.0, Self::MAX_VISCOUS)?,
            mu: in_range("mu", non_negative("mu", mu)?, 0.0, Self::MAX_GAIN)?,
        })
    }

    /// From physical values (paper eqs. 1-4):
    /// `inertia` J [kg m^2], `viscous` nu [N m s], `torque_constant` k [N m/V] of the motor and
    /// amplifier together, `gear_ratio` n, and `coulomb_torque` Gamma_c [N m] (on the motor
    /// side, as in eq. 1). Gives `A = k/(n J)`, `B = nu/J`, `mu = Gamma_c/(n J)`.
    pub fn from_physical(
        inertia: f64,
        viscous: f64,
        torque_constant: f64,
        gear_ratio: f64,
        coulomb_torque: f64,
    ) -> Result<Self, ParamError> {
        let j = positive("J (inertia)", inertia)?;
        let nu = non_negative("nu (viscous friction)", viscous)?;
        let k = positive("k (torque constant)", torque_constant)?;
        let n = positive("n (gear ratio)", gear_ratio)?;
        let gc = non_negative("Gamma_c (Coulomb torque)", coulomb_torque)?;
        Self::new(k / (n * j), nu / j, gc / (n * j))
    }

    /// Input gain `A`.
    pub fn a(&self) -> f64 {
        self.a
    }

    /// Viscous coefficient `B`.
    pub fn b(&self) -> f64 {
        self.b
    }

    /// Coulomb coefficient `mu`.
    pub fn mu(&self) -> f64 {
        self.mu
    }

    /// The same motor with another Coulomb coefficient, not checked (a configuration's
    /// `validate` checks it).
    pub(crate) fn with_mu_unchecked(self, mu: f64) -> Self {
        Self { mu, ..self }
    }

    /// The same motor with another Coulomb coefficient (validated).
    pub fn with_mu(self, mu: f64) -> Result<Self, ParamError> {
        Self::new(self.a, self.b, mu)
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;

    #[test]
    fn physical_values_of_errata_give_the_paper_defaults() {
        // ERRATA: J = 6.87e-5, nu = 1.04e-3, k = 0.21, n = 50 give A = 61.14, B = 15.14.
        let p = MotorParams::from_physical(6.87e-5, 1.04e-3, 0.21, 50.0, 0.0).unwrap();
        assert!((p.a() - 61.14).abs() < 0.01, "A = {}", p.a());
        assert!((p.b() - 15.14).abs() < 0.01, "B = {}", p.b());
        let p = MotorParams::from_physical(2.0, 1.0, 3.0, 5.0, 7.0).unwrap();
        assert_eq!((p.a(), p.b(), p.mu()), (0.3, 0.5, 0.7));
    }

    #[test]
    fn invalid_values_are_refused() {
        assert!(matches!(
            MotorParams::new(0.0, 1.0, 0.0),
            Err(ParamError::NotPositive("A", _))
        ));
        assert!(matches!(
            MotorParams::new(-1.0, 1.0, 0.0),
            Err(ParamError::NotPositive("A", _))
        ));
        assert!(matches!(
            MotorParams::new(1.0, -1.0, 0.0),
            Err(ParamError::Negative("B", _))
        ));
        assert!(matches!(
            MotorParams::new(f64::NAN, 1.0, 0.0),
            Err(ParamError::NotFinite("A", _))
        ));
        assert!(matches!(
            MotorParams::new(1.0, f64::INFINITY, 0.0),
            Err(ParamError::NotFinite("B", _))
        ));
        assert!(matches!(
            MotorParams::new(1.0, 1.0, -0.1),
            Err(ParamError::Negative("mu", _))
        ));
        assert!(MotorParams::new(1.0, 0.0, 0.0).is_ok());
        let e = in_range("window samples", 2.0, 4.0, 1e7).unwrap_err();
        assert_eq!(
            std::format!("{e}"),
            "window samples = 2 is out of range: it must be in [4, 1e7]"
        );
        assert!(in_range("x", f64::NAN, 0.0, 1.0).is_err());
        assert!(MotorParams::from_physical(0.0, 1.0, 1.0, 1.0, 0.0).is_err());
    }
}
