//! The schema of `summary.json` and the numbers that fill it.

use super::drift::{Drift, FirstEstimate};
use super::runs::{
    mu_errors, reversal_flagged_fraction, state_errors, ControlMetrics, ControlRun,
    InitialConditionCase, OpenLoopRun, PaperConfig, PaperResults, FINITE_MEMORY_WINDOW,
};
use crate::metrics::{max_abs, rms};
use algobs::{
    CoulombEstimate, Estimate, FiniteMemoryConfig, FiniteMemoryKernels, MotorParams, PdConfig,
};
use serde::Serialize;

/// A pair of numbers keyed by estimator, as in `summary.json`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ByEstimator {
    /// The paper's algebraic observer.
    pub algebraic: f64,
    /// The backward difference.
    pub backward_difference: f64,
}

/// `open_loop.noiseless` of `summary.json` (algebraic observer; the backward difference's for reference).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct OpenNoiseless {
    /// On `[0.05, 2] s`.
    pub velocity_max_abs_error: f64,
    /// On `[0.5, 2] s`.
    pub velocity_max_abs_error_after_0_5s: f64,
    /// On `[0.05, 2] s`.
    pub acceleration_max_abs_error: f64,
    /// On `[0.5, 2] s`.
    pub acceleration_max_abs_error_after_0_5s: f64,
    /// The backward difference's max velocity error on `[0.05, 2] s`.
    pub backward_difference_velocity_max_abs_error: f64,
    /// The backward difference's max acceleration error on `[0.05, 2] s`.
    pub backward_difference_acceleration_max_abs_error: f64,
    /// Claim 1: max |algebraic - backward difference| velocity on `[0.05, 2] s`.
    pub velocity_max_abs_difference: f64,
    /// Claim 1: max |algebraic - backward difference| acceleration on `[0.05, 2] s`.
    pub acceleration_max_abs_difference: f64,
    /// RMS of the velocity difference on `[0.05, 2] s`.
    pub velocity_rms_difference: f64,
    /// RMS of the acceleration difference on `[0.05, 2] s`.
    pub acceleration_rms_difference: f64,
    /// Why the velocity difference is what it is: the backward difference's half-step lag.
    pub backward_difference_half_step: HalfStepLag,
}

/// The backward difference lags by half a step: its velocity error is `h/2 theta''` (to first
/// order), largest where the acceleration is.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct HalfStepLag {
    /// Time of the largest |velocity difference| on `[0.05, 2] s` (s).
    pub t: f64,
    /// The true acceleration there (rad/s^2).
    pub acceleration: f64,
    /// `h/2` times it (rad/s): the backward difference's predicted velocity error there.
    pub predicted_difference: f64,
    /// The measured |velocity difference| there (rad/s).
    pub difference: f64,
}

/// `open_loop.noisy` of `summary.json`, on `[0.1, 2] s`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct OpenNoisy {
    /// Velocity RMS error.
    pub velocity_rms_error: ByEstimator,
    /// Acceleration RMS error.
    pub acceleration_rms_error: ByEstimator,
    /// Velocity max error.
    pub velocity_max_abs_error: ByEstimator,
    /// Acceleration max error.
    pub acceleration_max_abs_error: ByEstimator,
}

/// `open_loop` of `summary.json`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct OpenSummary {
    /// Without noise.
    pub noiseless: OpenNoiseless,
    /// With noise.
    pub noisy: OpenNoisy,
}

/// `friction.noiseless` of `summary.json`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FrictionNoiseless {
    /// On `[0.5, 2] s`.
    pub mu_max_abs_error_after_0_5s: ByEstimator,
    /// On `[0.05, 2] s`.
    pub mu_max_abs_error: ByEstimator,
    /// On `[0.05, 1] s`, while the Bezier input moves.
    pub mu_max_abs_error_during_move: ByEstimator,
    /// On `[1.05, 2] s`, after the move.
    pub mu_max_abs_error_after_move: ByEstimator,
}

/// `friction.noisy` of `summary.json`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FrictionNoisy {
    /// On `[0.1, 2] s`.
    pub mu_rms_error: ByEstimator,
    /// Fraction of the estimates that the reversal check flags (the motor never reverses: any
    /// flag is the estimated velocity's noise crossing zero).
    pub reversal_flagged_fraction: ByEstimator,
}

/// `friction` of `summary.json`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FrictionSummary {
    /// The true Coulomb coefficient.
    pub mu: f64,
    /// Without noise.
    pub noiseless: FrictionNoiseless,
    /// With noise.
    pub noisy: FrictionNoisy,
}

/// One noise level of `control` in `summary.json`, over `[0, 2] s`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ControlLevel {
    /// RMS of reference minus true position.
    pub tracking_rms_error: ByEstimator,
    /// Max |reference minus true position|.
    pub tracking_max_error: ByEstimator,
    /// RMS of the voltage.
    pub voltage_rms: ByEstimator,
    /// Total variation of the voltage.
    pub voltage_total_variation: ByEstimator,
    /// Fraction of samples at the amplifier's limit.
    pub saturated_fraction: ByEstimator,
    /// Why the algebraic PD's tracking error drifts after the move.
    pub algebraic_drift: Drift,
    /// The algebraic PD's voltage at the observer's first estimate.
    pub algebraic_first_estimate: FirstEstimate,
}

/// `control` of `summary.json`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ControlSummary {
    /// Pole location `a`.
    pub pole: f64,
    /// `kp = a^2/A`.
    pub kp: f64,
    /// `kv = (2a - B)/A`.
    pub kv: f64,
    /// Reference move (rad).
    pub reference_amplitude: f64,
    /// The Coulomb value used by the compensation.
    pub compensation_mu: f64,
    /// Without noise.
    pub noiseless: ControlLevel,
    /// With noise.
    pub noisy: ControlLevel,
    /// Without noise and without compensation: tracking RMS error.
    pub uncompensated_tracking_rms_error: ByEstimator,
}

/// `summary.json`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// The configuration.
    pub config: PaperConfig,
    /// Open-loop state estimation.
    pub open_loop: OpenSummary,
    /// Coulomb estimation.
    pub friction: FrictionSummary,
    /// PD control.
    pub control: ControlSummary,
    /// Claim 5: noiseless velocity errors for other initial states and disturbances.
    pub initial_conditions: Vec<InitialConditionCase>,
    /// Beyond the paper: the finite-memory observer on the same experiments.
    pub finite_memory: FiniteMemorySummary,
}

/// `finite_memory` of `summary.json`: the finite-memory observer on the paper's experiments.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FiniteMemorySummary {
    /// Window (s).
    pub window: f64,
    /// Open loop without noise: max velocity error after the first window (rad/s).
    pub noiseless_velocity_max_abs_error: f64,
    /// Open loop with noise: velocity RMS error on `[0.1, 2] s`.
    pub noisy_velocity_rms_error: f64,
    /// Its Cramer-Rao bound (velocity).
    pub noisy_velocity_bound: f64,
    /// Open loop with noise: acceleration RMS error on `[0.1, 2] s`.
    pub noisy_acceleration_rms_error: f64,
    /// Open loop with noise: RMS error of its disturbance estimate as `mu`, on `[0.1, 2] s`.
    pub noisy_mu_rms_error: f64,
    /// The growing-window observer: velocity RMS error with noise on `[0.1, 2] s`.
    pub growing_window_noisy_velocity_rms_error: f64,
    /// The growing-window observer: acceleration RMS error with noise on `[0.1, 2] s`.
    pub growing_window_noisy_acceleration_rms_error: f64,
    /// Closed loop on it, without noise.
    pub control_noiseless: ControlMetrics,
    /// Closed loop on it, with noise.
    pub control_noisy: ControlMetrics,
}

fn level(runs: &[ControlRun; 2], frictionless: &ControlRun, params: MotorParams) -> ControlLevel {
    let by = |f: fn(&ControlMetrics) -> f64| ByEstimator {
        algebraic: f(&runs[0].metrics),
        backward_difference: f(&runs[1].metrics),
    };
    ControlLevel {
        tracking_rms_error: by(|m| m.tracking_rms_error),
        tracking_max_error: by(|m| m.tracking_max_error),
        voltage_rms: by(|m| m.voltage_rms),
        voltage_total_variation: by(|m| m.voltage_total_variation),
        saturated_fraction: by(|m| m.saturated_fraction),
        algebraic_drift: Drift::of(&runs[0], &runs[1], frictionless, params),
        algebraic_first_estimate: FirstEstimate::of(&runs[0]),
    }
}

impl Summary {
    /// The numbers of `summary.json`.
    pub fn of(r: &PaperResults) -> Summary {
        let c = &r.config;
        let end = c.duration;
        let n = &r.open_noiseless;
        let (va, aa) = state_errors(&n.trajectory, &n.algebraic, 0.05, end);
        let (va5, aa5) = state_errors(&n.trajectory, &n.algebraic, 0.5, end);
        let (vb, ab) = state_errors(&n.trajectory, &n.backward, 0.05, end);
        let diff = |f: fn(&Estimate) -> f64| {
            let d: Vec<f64> = n
                .trajectory
                .t
                .iter()
                .zip(n.algebraic.iter().zip(&n.backward))
                .filter(|(&t, (a, b))| t >= 0.05 && a.ready && b.ready)
                .map(|(_, (a, b))| f(a) - f(b))
                .collect();
            (max_abs(&d), rms(&d))
        };
        let (dv, da) = (diff(|e| e.velocity), diff(|e| e.acceleration));
        let lag = {
            let tr = &n.trajectory;
            let k = (0..tr.t.len())
                .filter(|&k| tr.t[k] >= 0.05 && n.algebraic[k].ready && n.backward[k].ready)
                .max_by(|&i, &j| {
                    let d = |k: usize| (n.algebraic[k].velocity - n.backward[k].velocity).abs();
                    d(i).total_cmp(&d(j))
                });
            k.map_or(
                HalfStepLag {
                    t: f64::NAN,
                    acceleration: f64::NAN,
                    predicted_difference: f64::NAN,
                    difference: f64::NAN,
                },
                |k| HalfStepLag {
                    t: tr.t[k],
                    acceleration: tr.alpha[k],
                    predicted_difference: 0.5 * c.step * tr.alpha[k].abs(),
                    difference: (n.algebraic[k].velocity - n.backward[k].velocity).abs(),
                },
            )
        };
        let y = &r.open_noisy;
        let (nva, naa) = state_errors(&y.trajectory, &y.algebraic, 0.1, end);
        let (nvb, nab) = state_errors(&y.trajectory, &y.backward, 0.1, end);
        let by = |a: f64, b: f64| ByEstimator {
            algebraic: a,
            backward_difference: b,
        };
        let mu_by = |run: &OpenLoopRun, from: f64, to: f64, rms: bool| {
            let f = |c: &[Option<CoulombEstimate>]| {
                let s = mu_errors(&run.trajectory, c, r.config.mu, from, to);
                if rms {
                    s.rms
                } else {
                    s.max_abs
                }
            };
            by(f(&run.coulomb_algebraic), f(&run.coulomb_backward))
        };
        let params = c.params().expect("validated");
        let pd = PdConfig::new(params, c.pole);
        Summary {
            config: *c,
            open_loop: OpenSummary {
                noiseless: OpenNoiseless {
                    velocity_max_abs_error: va.max_abs,
                    velocity_max_abs_error_after_0_5s: va5.max_abs,
                    acceleration_max_abs_error: aa.max_abs,
                    acceleration_max_abs_error_after_0_5s: aa5.max_abs,
                    backward_difference_velocity_max_abs_error: vb.max_abs,
                    backward_difference_acceleration_max_abs_error: ab.max_abs,
                    velocity_max_abs_difference: dv.0,
                    acceleration_max_abs_difference: da.0,
                    velocity_rms_difference: dv.1,
                    acceleration_rms_difference: da.1,
                    backward_difference_half_step: lag,
                },
                noisy: OpenNoisy {
                    velocity_rms_error: by(nva.rms, nvb.rms),
                    acceleration_rms_error: by(naa.rms, nab.rms),
                    velocity_max_abs_error: by(nva.max_abs, nvb.max_abs),
                    acceleration_max_abs_error: by(naa.max_abs, nab.max_abs),
                },
            },
            friction: FrictionSummary {
                mu: c.mu,
                noiseless: FrictionNoiseless {
                    mu_max_abs_error_after_0_5s: mu_by(n, 0.5, end, false),
                    mu_max_abs_error: mu_by(n, 0.05, end, false),
                    mu_max_abs_error_during_move: mu_by(n, 0.05, 1.0, false),
                    mu_max_abs_error_after_move: mu_by(n, 1.05, end, false),
                },
                noisy: FrictionNoisy {
                    mu_rms_error: mu_by(y, 0.1, end, true),
                    reversal_flagged_fraction: by(
                        reversal_flagged_fraction(&y.coulomb_algebraic),
                        reversal_flagged_fraction(&y.coulomb_backward),
                    ),
                },
            },
            control: ControlSummary {
                pole: c.pole,
                kp: pd.kp(),
                kv: pd.kv(),
                reference_amplitude: c.reference_amplitude,
                compensation_mu: r.compensation_mu,
                noiseless: level(&r.control[0], &r.control_frictionless[0], params),
                noisy: level(&r.control[1], &r.control_frictionless[1], params),
                uncompensated_tracking_rms_error: by(
                    r.control_uncompensated[0].metrics.tracking_rms_error,
                    r.control_uncompensated[1].metrics.tracking_rms_error,
                ),
            },
            initial_conditions: r.initial_conditions.clone(),
            finite_memory: {
                let w = FINITE_MEMORY_WINDOW;
                let (v0, _) = state_errors(&n.trajectory, &n.finite_memory, w, end);
                let (v1, a1) = state_errors(&y.trajectory, &y.finite_memory, 0.1, end);
                let mu: Vec<Option<f64>> = y.finite_memory.iter().map(|e| e.disturbance).collect();
                let mu_err = crate::metrics::error_stats(
                    &y.trajectory.t,
                    &mu,
                    &vec![c.mu; mu.len()],
                    0.1,
                    end,
                );
                let bound = FiniteMemoryKernels::new(FiniteMemoryConfig::new(
                    c.params().expect("validated"),
                    w,
                    c.step,
                ))
                .map_or(f64::NAN, |k| k.bound(c.noise).velocity);
                let (gv, ga) = state_errors(&y.trajectory, &y.growing_window, 0.1, end);
                FiniteMemorySummary {
                    growing_window_noisy_velocity_rms_error: gv.rms,
                    growing_window_noisy_acceleration_rms_error: ga.rms,
                    window: w,
                    noiseless_velocity_max_abs_error: v0.max_abs,
                    noisy_velocity_rms_error: v1.rms,
                    noisy_velocity_bound: bound,
                    noisy_acceleration_rms_error: a1.rms,
                    noisy_mu_rms_error: mu_err.rms,
                    control_noiseless: r.control_finite_memory[0].metrics,
                    control_noisy: r.control_finite_memory[1].metrics,
                }
            },
        }
    }
}
