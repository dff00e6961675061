//! `algobs identify --json`'s object, as a `Serialize` struct. The keys are declared in the
//! order `serde_json` sorts a map's keys (byte order), the order the output has always had;
//! `None` fields marked `skip` are absent, the others are `null`.

use super::Identification;
use serde::Serialize;

/// The whole object.
#[derive(Clone, Debug, Serialize)]
pub struct IdentifyJson {
    /// A (1/(V s^2)).
    #[serde(rename = "A")]
    pub a: f64,
    /// B (1/s).
    #[serde(rename = "B")]
    pub b: f64,
    /// Coulomb coefficient; null when not separable from the offset.
    pub coulomb: Option<f64>,
    /// Coulomb plus offset, when they are not separable.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coulomb_plus_offset: Option<f64>,
    /// Fractions of the windows moving forward and backward.
    pub direction_fractions: Directions,
    /// The gain given (`--gain`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gain: Option<f64>,
    /// A note on the identification.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
    /// Offset; null when not separable.
    pub offset: Option<f64>,
    /// The per-direction model, when identified.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub per_direction: Option<PerDirectionJson>,
    /// The physical parameters (with `--gain`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub physical: Option<PhysicalJson>,
    /// Their standard deviations.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub physical_std: Option<PhysicalJson>,
    /// Fit quality ([`Identification::relative_residual`]).
    pub relative_residual: f64,
    /// RMS of the residuals.
    pub residual_rms: f64,
    /// Standard deviations of the model's parameters.
    pub std: StdJson,
    /// The units of the model's parameters ([`UNITS`]).
    pub units: Units,
    /// Windows used.
    pub windows: usize,
}

/// The units of the model's parameters, for the position in rad, the input in V and the time in
/// s (after `--time-scale`, `--position-scale`, `--input-scale`; for other units, read rad and
/// V as those).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Units {
    /// Of A.
    #[serde(rename = "A")]
    pub a: &'static str,
    /// Of B (and B per direction).
    #[serde(rename = "B")]
    pub b: &'static str,
    /// Of the Coulomb coefficient, the offset and their sum (acceleration).
    pub coulomb: &'static str,
}

/// The units of the model's parameters.
pub const UNITS: Units = Units {
    a: "rad/(V s^2)",
    b: "1/s",
    coulomb: "rad/s^2",
};

/// Forward and backward fractions.
#[derive(Clone, Debug, Serialize)]
pub struct Directions {
    /// Backward.
    pub backward: f64,
    /// Forward.
    pub forward: f64,
}

/// Standard deviations (null where not finite or not separable).
#[derive(Clone, Debug, Serialize)]
pub struct StdJson {
    /// Of A.
    #[serde(rename = "A")]
    pub a: Option<f64>,
    /// Of B.
    #[serde(rename = "B")]
    pub b: Option<f64>,
    /// Of the Coulomb coefficient.
    pub coulomb: Option<f64>,
    /// Of Coulomb plus offset, when not separable.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coulomb_plus_offset: Option<Option<f64>>,
    /// Of the offset.
    pub offset: Option<f64>,
}

/// The per-direction values (or their standard deviations).
#[derive(Clone, Debug, Serialize)]
pub struct PerDirectionValues {
    /// A.
    #[serde(rename = "A")]
    pub a: f64,
    /// B moving backward.
    #[serde(rename = "B_backward")]
    pub b_backward: f64,
    /// B moving forward.
    #[serde(rename = "B_forward")]
    pub b_forward: f64,
    /// Coulomb moving backward.
    pub coulomb_backward: f64,
    /// Coulomb moving forward.
    pub coulomb_forward: f64,
}

impl PerDirectionValues {
    fn of(a: f64, b: [f64; 2], coulomb: [f64; 2]) -> Self {
        Self {
            a,
            b_backward: b[1],
            b_forward: b[0],
            coulomb_backward: coulomb[1],
            coulomb_forward: coulomb[0],
        }
    }
}

/// The per-direction model: its values and, under `std`, their standard deviations.
#[derive(Clone, Debug, Serialize)]
pub struct PerDirectionJson {
    /// The values.
    #[serde(flatten)]
    pub values: PerDirectionValues,
    /// Their standard deviations.
    pub std: PerDirectionValues,
}

/// Physical parameters (or their standard deviations).
#[derive(Clone, Debug, Serialize)]
pub struct PhysicalJson {
    /// Coulomb friction.
    pub coulomb: Option<f64>,
    /// Coulomb plus offset, when not separable.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coulomb_plus_offset: Option<f64>,
    /// Inertia.
    pub inertia: f64,
    /// Offset.
    pub offset: Option<f64>,
    /// Viscous coefficient.
    pub viscous: f64,
}

impl IdentifyJson {
    /// The object for an identification and, when given, the gain (force or torque per unit
    /// of input).
    pub fn new(id: &Identification, gain: Option<f64>) -> Self {
        let sd = |x: f64| x.is_finite().then_some(x);
        let separable = id.coulomb.is_some();
        let (physical, physical_std) = match gain {
            Some(g) => {
                let (p, s) = id.physical(g);
                let both = p.coulomb_plus_offset.is_some() && s.coulomb_plus_offset.is_some();
                let phys = |inertia, viscous, coulomb, offset, k: Option<f64>| PhysicalJson {
                    coulomb,
                    coulomb_plus_offset: k.filter(|_| both),
                    inertia,
                    offset,
                    viscous,
                };
                (
                    Some(phys(
                        p.inertia,
                        p.viscous,
                        p.coulomb,
                        p.offset,
                        p.coulomb_plus_offset,
                    )),
                    Some(phys(
                        s.inertia,
                        s.viscous,
                        s.coulomb,
                        s.offset,
                        s.coulomb_plus_offset,
                    )),
                )
            }
            None => (None, None),
        };
        Self {
            a: id.a,
            b: id.b,
            coulomb: id.coulomb,
            coulomb_plus_offset: id.coulomb_plus_offset,
            direction_fractions: Directions {
                backward: id.direction_fractions[1],
                forward: id.direction_fractions[0],
            },
            gain,
            note: id.note.clone(),
            offset: id.offset,
            per_direction: id.per_direction.as_ref().map(|pd| PerDirectionJson {
                values: PerDirectionValues::of(pd.a, pd.b, pd.coulomb),
                std: PerDirectionValues::of(pd.std.a, pd.std.b, pd.std.coulomb),
            }),
            physical,
            physical_std,
            relative_residual: id.relative_residual,
            residual_rms: id.residual_rms,
            std: StdJson {
                a: sd(id.std.a),
                b: sd(id.std.b),
                coulomb: if separable { sd(id.std.coulomb) } else { None },
                coulomb_plus_offset: id.coulomb_plus_offset.map(|_| sd(id.std.offset)),
                offset: if separable { sd(id.std.offset) } else { None },
            },
            units: UNITS,
            windows: id.windows,
        }
    }
}
