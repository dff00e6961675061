//! The options and results of an identification, and why it fails.

use super::equations::Columns;
use super::gls::Fit;
use super::windows::MIN_WINDOW_SAMPLES;
use algobs::InputModel;
use serde::Serialize;

/// Options of [`super::identify`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IdentifyOptions {
    /// Length of each modulating window (s).
    pub window: f64,
    /// Exponent `m` of `w = (u(1-u))^m` (3 to 12; the skewed members use `m - 1` and `m + 2`).
    pub order: u32,
    /// Length of the centred window of the direction estimate (s).
    pub direction_window: f64,
    /// How the input acts between samples.
    pub input_model: InputModel,
    /// A step longer than this (s) is a gap: the windows that contain one are left out
    /// (infinite: none).
    pub max_gap: f64,
    /// The instrumental-variable passes after least squares ([`super::iv`]); `false` stops at
    /// the least-squares start (for comparison).
    pub instruments: bool,
}

impl Default for IdentifyOptions {
    fn default() -> Self {
        Self {
            window: 0.5,
            order: 4,
            direction_window: 0.02,
            input_model: InputModel::ZeroOrderHold,
            max_gap: f64::INFINITY,
            instruments: true,
        }
    }
}

/// The identified model, with standard deviations. Its friction is the fields `coulomb`,
/// `offset` and `coulomb_plus_offset` (those of `identify --json`), or one [`Friction`]
/// ([`Identification::friction`]).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Identification {
    /// Input gain `A`.
    pub a: f64,
    /// Viscous coefficient `B`.
    pub b: f64,
    /// Coulomb coefficient `mu`; None when not separable from the offset.
    pub coulomb: Option<f64>,
    /// Constant offset `c` of the disturbance; None when not separable.
    pub offset: Option<f64>,
    /// `mu s + c` for the one direction `s` of the data, when `mu` and `c` are not separable.
    pub coulomb_plus_offset: Option<f64>,
    /// Standard deviations of the estimates.
    pub std: Std,
    /// Covariance of the estimated parameters (in the order above, 3x3 or 4x4).
    pub covariance: Vec<Vec<f64>>,
    /// Number of windows (equations).
    pub windows: usize,
    /// RMS of the equation residuals.
    pub residual_rms: f64,
    /// Fit quality: the RMS of the (whitened) equation residuals over the RMS of the
    /// equations' left-hand sides (0 for an exact fit; about 1 when the model explains
    /// nothing).
    pub relative_residual: f64,
    /// Fraction of the samples moving forward, backward.
    pub direction_fractions: [f64; 2],
    /// Why some parameters are missing.
    pub note: Option<String>,
    /// The model with viscous and Coulomb friction per direction, when the data turns both ways.
    pub per_direction: Option<PerDirection>,
}

/// `theta'' + B+- theta' + mu+- sign(theta') = A V` with separate forward (+) and backward (-)
/// friction (the offset is absorbed: `mu+ = mu + c`, `mu- = mu - c` for a symmetric model).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PerDirection {
    /// Input gain.
    pub a: f64,
    /// Viscous coefficient moving forward, backward.
    pub b: [f64; 2],
    /// Coulomb coefficient moving forward, backward (both positive for friction opposing motion).
    pub coulomb: [f64; 2],
    /// Standard deviations, same layout (forward, backward).
    pub std: PerDirectionStd,
}

/// Standard deviations of an [`Identification`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Std {
    /// Of `A`.
    pub a: f64,
    /// Of `B`.
    pub b: f64,
    /// Of the Coulomb coefficient (NaN when it is not separable from the offset).
    pub coulomb: f64,
    /// Of the offset, or of `coulomb_plus_offset` when the two are not separable.
    pub offset: f64,
}

impl Std {
    pub(super) fn from_array([a, b, coulomb, offset]: [f64; 4]) -> Self {
        Self {
            a,
            b,
            coulomb,
            offset,
        }
    }
}

/// Standard deviations of a [`PerDirection`] model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PerDirectionStd {
    /// Of `A`.
    pub a: f64,
    /// Of `B` forward, backward.
    pub b: [f64; 2],
    /// Of the Coulomb coefficient forward, backward.
    pub coulomb: [f64; 2],
}

/// The friction of an identified model: Coulomb friction `mu` and offset `c` apart when the
/// data turns both ways, their sum `mu s + c` for the one direction `s` of the data when it
/// turns (almost) only one way (then `int w sign(theta') = s int w`: one column).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Friction {
    /// `mu` and `c` apart.
    Separate {
        /// The Coulomb coefficient `mu`.
        coulomb: f64,
        /// The constant offset `c`.
        offset: f64,
    },
    /// `mu s + c` only.
    Combined {
        /// `mu s + c`.
        coulomb_plus_offset: f64,
    },
}

impl Friction {
    /// As [`Identification`]'s fields `coulomb`, `offset`, `coulomb_plus_offset`.
    fn fields(self) -> (Option<f64>, Option<f64>, Option<f64>) {
        match self {
            Friction::Separate { coulomb, offset } => (Some(coulomb), Some(offset), None),
            Friction::Combined {
                coulomb_plus_offset,
            } => (None, None, Some(coulomb_plus_offset)),
        }
    }
}

impl Identification {
    /// The model of the fit `fit` in the columns `columns`, from `windows` windows, with the
    /// fractions of the samples moving forward and backward and the per-direction model.
    pub(super) fn from_fit(
        fit: Fit,
        columns: Columns,
        windows: usize,
        direction_fractions: [f64; 2],
        per_direction: Option<PerDirection>,
    ) -> Self {
        let p = &fit.p;
        let (friction, std, note) = match columns {
            Columns::Separate => (
                Friction::Separate {
                    coulomb: p[2],
                    offset: p[3],
                },
                [fit.sd(0), fit.sd(1), fit.sd(2), fit.sd(3)],
                None,
            ),
            Columns::Combined => (
                Friction::Combined {
                    coulomb_plus_offset: p[2],
                },
                [fit.sd(0), fit.sd(1), f64::NAN, fit.sd(2)],
                Some(inseparable_note(direction_fractions)),
            ),
        };
        let (coulomb, offset, coulomb_plus_offset) = friction.fields();
        Self {
            a: p[0],
            b: p[1],
            coulomb,
            offset,
            coulomb_plus_offset,
            std: Std::from_array(std),
            covariance: fit.cov,
            windows,
            residual_rms: fit.residual_rms,
            relative_residual: fit.relative_residual,
            direction_fractions,
            note,
            per_direction,
        }
    }

    /// The friction as one of its two forms; `None` for a value whose fields hold neither
    /// (never one that [`super::identify`] returns).
    pub fn friction(&self) -> Option<Friction> {
        match (self.coulomb, self.offset, self.coulomb_plus_offset) {
            (Some(coulomb), Some(offset), None) => Some(Friction::Separate { coulomb, offset }),
            (None, None, Some(coulomb_plus_offset)) => Some(Friction::Combined {
                coulomb_plus_offset,
            }),
            _ => None,
        }
    }
}

/// The note of a model whose Coulomb friction and offset are one constant.
fn inseparable_note([fwd, bwd]: [f64; 2]) -> String {
    format!(
        "the motor turns forward in {:.1} % of the samples and backward in {:.1} %: Coulomb friction and offset act as one constant and cannot be separated; coulomb_plus_offset is mu sign(theta') + offset for the main direction ({})",
        100.0 * fwd,
        100.0 * bwd,
        if fwd >= bwd { "forward" } else { "backward" }
    )
}

impl PerDirection {
    /// The model of a fit in the per-direction columns `(A, B+, B-, mu+, mu-)`.
    pub(super) fn from_fit(fit: Fit) -> Self {
        let q = &fit.p;
        PerDirection {
            a: q[0],
            b: [q[1], q[2]],
            coulomb: [q[3], q[4]],
            std: PerDirectionStd {
                a: fit.sd(0),
                b: [fit.sd(1), fit.sd(2)],
                coulomb: [fit.sd(3), fit.sd(4)],
            },
        }
    }
}

/// Why identification failed.
#[derive(Debug, thiserror::Error)]
pub enum IdentifyError {
    /// Too few windows.
    #[error("the log is too short for identification: {windows} windows of {window} s, {samples} samples each (at least {needed} windows of at least {MIN_WINDOW_SAMPLES} samples are needed)")]
    TooShort {
        /// Windows available.
        windows: usize,
        /// Window length.
        window: f64,
        /// Samples in a window at the log's typical step.
        samples: usize,
        /// Windows needed.
        needed: usize,
    },
    /// The equations do not determine the parameters.
    #[error("the data does not determine the parameters (the input does not excite the motor enough: the regressors are dependent)")]
    Singular,
    /// Bad options.
    #[error("invalid identification option: {0}")]
    Options(String),
}

impl IdentifyOptions {
    /// `Ok` for a window and a direction window that are finite and `> 0` and an order from 3
    /// to 12.
    pub(super) fn check(&self) -> Result<(), IdentifyError> {
        if !(self.window.is_finite() && self.window > 0.0)
            || self.order < 3
            || self.order > 12
            || !(self.direction_window.is_finite() && self.direction_window > 0.0)
        {
            return Err(IdentifyError::Options(format!(
                "window {} s and direction window {} s must be > 0 and the order {} between 3 and 12",
                self.window, self.direction_window, self.order
            )));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_friction_is_one_of_its_two_forms() {
        let fit = |n: usize| Fit {
            p: (1..=n).map(|i| i as f64).collect(),
            cov: vec![vec![1.0; n]; n],
            residual_rms: 0.0,
            relative_residual: 0.0,
        };
        let apart = Identification::from_fit(fit(4), Columns::Separate, 8, [0.5, 0.5], None);
        let fields = |id: &Identification| (id.coulomb, id.offset, id.coulomb_plus_offset);
        assert_eq!(fields(&apart), (Some(3.0), Some(4.0), None));
        assert_eq!(
            apart.friction(),
            Some(Friction::Separate {
                coulomb: 3.0,
                offset: 4.0
            })
        );
        let one = Identification::from_fit(fit(3), Columns::Combined, 8, [0.01, 0.99], None);
        assert_eq!(fields(&one), (None, None, Some(3.0)));
        assert_eq!(
            one.friction(),
            Some(Friction::Combined {
                coulomb_plus_offset: 3.0
            })
        );
        assert!(one.std.coulomb.is_nan() && one.std.offset == 1.0);
        assert!(one.note.as_deref().unwrap().ends_with("(backward)"));
        let neither = Identification {
            coulomb_plus_offset: Some(1.0),
            ..apart
        };
        assert_eq!(neither.friction(), None);
    }
}
