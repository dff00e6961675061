//! The EMPS benchmark (Janot, Gautier, Brunot 2019): published values and the side-by-side
//! comparison of how well each model explains the measured force `gtau * vir`; [`idim`] is the
//! benchmark's reference pipeline (filtered states by central differences).

pub mod idim;

use crate::identify::Identification;
use crate::log::Log;
use algobs::{
    FiniteMemoryConfig, FiniteMemoryObserver, InputModel, MotorParams, ParamError, StateEstimator,
};
use idim::{butterworth_filtfilt, central_difference, relative_error};
use serde::Serialize;

/// Force per volt of the EMPS drive (N/V).
pub const GTAU: f64 = 35.15065188248547;

/// Load-side parameters `gtau vir = M qdd + Fv qd + Fc sign(qd) + offset`, optionally with
/// viscous and Coulomb friction per direction.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct LoadModel {
    /// Mass M (kg).
    pub inertia: f64,
    /// Viscous Fv (N s/m).
    pub viscous: f64,
    /// Coulomb Fc (N).
    pub coulomb: f64,
    /// Offset (N).
    pub offset: f64,
    /// Per direction `(Fv+, Fc+, Fv-, Fc-)` (offset absorbed), replacing the three above when set.
    pub per_direction: Option<[f64; 4]>,
}

/// The published IDIM-LS identification.
pub const PUBLISHED: LoadModel = LoadModel {
    inertia: 95.1089,
    viscous: 203.5034,
    coulomb: 20.3935,
    offset: -3.1648,
    per_direction: None,
};

/// The published identification with friction per direction (its mass is 95.154 kg).
pub const PUBLISHED_PER_DIRECTION: LoadModel = LoadModel {
    inertia: 95.154,
    viscous: f64::NAN,
    coulomb: f64::NAN,
    offset: 0.0,
    per_direction: Some([166.71, 20.144, 240.42, 20.628]),
};

impl LoadModel {
    /// From an identification and the gain.
    pub fn from_identification(id: &Identification, gain: f64) -> Option<Self> {
        let (p, _) = id.physical(gain);
        Some(Self {
            inertia: p.inertia,
            viscous: p.viscous,
            coulomb: p.coulomb?,
            offset: p.offset?,
            per_direction: None,
        })
    }

    /// The per-direction model of an identification and the gain.
    pub fn per_direction(id: &Identification, gain: f64) -> Option<Self> {
        let pd = id.per_direction.as_ref()?;
        let m = gain / pd.a;
        Some(Self {
            inertia: m,
            viscous: m * 0.5 * (pd.b[0] + pd.b[1]),
            coulomb: m * 0.5 * (pd.coulomb[0] + pd.coulomb[1]),
            offset: m * 0.5 * (pd.coulomb[0] - pd.coulomb[1]),
            per_direction: Some([
                m * pd.b[0],
                m * pd.coulomb[0],
                m * pd.b[1],
                m * pd.coulomb[1],
            ]),
        })
    }

    /// The model's force for the given states.
    pub fn force(&self, velocity: f64, acceleration: f64) -> f64 {
        let s = if velocity > 0.0 {
            1.0
        } else if velocity < 0.0 {
            -1.0
        } else {
            0.0
        };
        match self.per_direction {
            Some([fvp, fcp, fvn, fcn]) => {
                let friction = if s > 0.0 {
                    fvp * velocity + fcp
                } else if s < 0.0 {
                    fvn * velocity - fcn
                } else {
                    0.0
                };
                self.inertia * acceleration + friction
            }
            None => {
                self.inertia * acceleration
                    + self.viscous * velocity
                    + self.coulomb * s
                    + self.offset
            }
        }
    }
}

/// Relative errors of a model's force, with its own states, on the same samples.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Explanation {
    /// Against the measured force `gtau vir` at every 10th sample (the benchmark's decimation).
    pub raw: f64,
    /// Filtered force against filtered model force (4th-order Butterworth at 100 Hz, zero
    /// phase, the benchmark's "parallel filtering"), at the same samples: the benchmark's own
    /// measure (4.08 % published). The published states are already filtered; ours are filtered
    /// as a model force.
    pub filtered: f64,
}

/// Both models side by side.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Comparison {
    /// Our identified parameters with the finite-memory observer's states.
    pub algobs: Explanation,
    /// The published parameters with the published pipeline's states.
    pub published: Explanation,
    /// Our parameters.
    pub algobs_model: LoadModel,
}

/// Compare on the log (position in m, input in V, 1 kHz): both models explain `gain * input`
/// at every 10th sample from `skip` seconds after the start to `skip` before the end.
pub fn compare(
    log: &Log,
    ours: &LoadModel,
    reference: &LoadModel,
    gain: f64,
    window: f64,
    skip: f64,
    centred: bool,
) -> Result<Comparison, ParamError> {
    let h = log.mean_step();
    let force: Vec<f64> = log.input.iter().map(|v| gain * v).collect();
    let force_f = butterworth_filtfilt(&force, 100.0, 1.0 / h);
    // Published pipeline: filtered position, central differences.
    let qf = butterworth_filtfilt(&log.position, 100.0, 1.0 / h);
    let qd = central_difference(&qf, h);
    let qdd = central_difference(&qd, h);
    let published: Vec<f64> = qd
        .iter()
        .zip(&qdd)
        .map(|(v, a)| reference.force(*v, *a))
        .collect();
    // Ours: the finite-memory observer on the identified model (held input, switch model).
    let params = MotorParams::new(gain / ours.inertia, ours.viscous / ours.inertia, 0.0)?;
    let mut cfg = FiniteMemoryConfig::new(params, window, h);
    cfg = cfg.with_input_model(InputModel::ZeroOrderHold);
    cfg = cfg.with_coulomb(ours.coulomb / ours.inertia);
    cfg = cfg.with_direction_threshold(1e-3);
    if centred {
        cfg = cfg.with_lag((cfg.samples() - 1) / 2);
    }
    let mut obs = FiniteMemoryObserver::new(cfg)?;
    let samples = crate::log::samples(log, InputModel::ZeroOrderHold);
    // Directions from a first, causal pass (its own switch model and standstill threshold).
    let mut causal_cfg = cfg;
    causal_cfg = causal_cfg.with_lag(0);
    let mut causal = FiniteMemoryObserver::new(causal_cfg)?;
    let dir: Vec<f64> = samples
        .iter()
        .map(|s| {
            let e = causal.update(*s);
            if e.ready && e.velocity.abs() > cfg.direction_threshold() {
                e.velocity.signum()
            } else {
                0.0
            }
        })
        .collect();
    let mut algobs = vec![f64::NAN; log.len()];
    for (k, s) in samples.iter().enumerate() {
        let e = obs.update_with_direction(*s, dir[k]);
        if e.ready {
            algobs[k - cfg.lag()] = ours.force(e.velocity, e.acceleration);
        }
    }
    let (t0, t1) = (log.t[0] + skip, log.t[log.len() - 1] - skip);
    let idx = || {
        (0..log.len())
            .step_by(10)
            .filter(|&k| log.t[k] >= t0 && log.t[k] <= t1 && algobs[k].is_finite())
    };
    // Our model force filtered like the measured one (the edges, not ready, held at their
    // neighbours' values before filtering; they are outside the compared samples).
    let first = algobs.iter().position(|v| v.is_finite()).unwrap_or(0);
    let last = algobs.iter().rposition(|v| v.is_finite()).unwrap_or(0);
    let held: Vec<f64> = (0..log.len())
        .map(|k| algobs[k.clamp(first, last)])
        .collect();
    let algobs_f = butterworth_filtfilt(&held, 100.0, 1.0 / h);
    let explain = |m: &[f64], mf: &[f64]| Explanation {
        raw: relative_error(&force, m, idx()),
        filtered: relative_error(&force_f, mf, idx()),
    };
    Ok(Comparison {
        algobs: explain(&algobs, &algobs_f),
        published: explain(&published, &published),
        algobs_model: *ours,
    })
}
