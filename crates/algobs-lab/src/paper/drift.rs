//! What the closed-loop figures show beyond the paper's claims. Why the algebraic PD's
//! tracking error drifts after the move (Figs. 10 and 13): the sampling intervals where the
//! motor's friction is not the constant `mu` of the observer's model (the motor stopped or
//! reversed inside them), the observer's velocity error before and after, and the same loop
//! on a motor without Coulomb friction. And the algebraic PD's voltage step at the observer's
//! first estimate (Fig. 11).

use super::runs::ControlRun;
use super::summary::ByEstimator;
use algobs::{MotorParams, PdConfig};
use serde::Serialize;

/// The start of the run (s) where position noise can turn the motor while the observer
/// starts; the friction changes are counted before and after it.
pub const EARLY: f64 = 0.1;

/// The end of the run over which the final errors are averaged (s).
pub const LAST: f64 = 0.1;

/// `control.<noise level>.algebraic_drift` of `summary.json`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Drift {
    /// Sampling intervals in the first [`EARLY`] s over which the friction was not the
    /// constant `+mu` that the algebraic observer's model assumes (the motor stopped or
    /// reversed inside them).
    pub friction_changes_early: usize,
    /// The same after [`EARLY`] s.
    pub friction_changes_later: usize,
    /// Start of the first such interval after [`EARLY`] s (s; NaN when there is none).
    pub first_friction_change: f64,
    /// The observer's largest |velocity error| from [`EARLY`] s to that interval (rad/s).
    pub velocity_max_abs_error_before: f64,
    /// The observer's mean velocity error over the last [`LAST`] s (rad/s).
    pub velocity_error_at_end: f64,
    /// Mean tracking error `theta* - theta` over the last [`LAST`] s with the algebraic PD (rad).
    pub tracking_error_at_end: f64,
    /// The same with the numerical PD (rad).
    pub backward_difference_tracking_error_at_end: f64,
    /// The same with the algebraic PD on the motor without Coulomb friction (rad).
    pub frictionless_tracking_error_at_end: f64,
    /// The first sample after [`EARLY`] s where the voltage chatters: it changes sign, and
    /// again within [`CHATTER`] samples (s; NaN when it never does). Near the target the
    /// compensation takes the PD's sign, which flips from sample to sample.
    pub chatter_from: ByEstimator,
    /// The last such sample (s; NaN when none).
    pub chatter_until: ByEstimator,
    /// From when to the end the algebraic observer's velocity estimate stays beyond the
    /// compensation's threshold, so that the compensation keeps its sign (s; NaN when the
    /// last estimate is within the threshold).
    pub estimate_beyond_threshold_from: f64,
}

/// Sign changes of the voltage at most this many samples apart are a chatter.
pub const CHATTER: usize = 3;

/// The samples after [`EARLY`] s where a loop's voltage changes sign within [`CHATTER`]
/// samples of another change.
fn chatter(r: &ControlRun) -> Vec<usize> {
    let (t, v) = (&r.run.trajectory.t, &r.run.command);
    let flips: Vec<usize> = (1..v.len())
        .filter(|&k| t[k] >= EARLY && v[k] * v[k - 1] < 0.0)
        .collect();
    let near = |i: usize| {
        (i > 0 && flips[i] - flips[i - 1] <= CHATTER)
            || (i + 1 < flips.len() && flips[i + 1] - flips[i] <= CHATTER)
    };
    (0..flips.len())
        .filter(|&i| near(i))
        .map(|i| flips[i])
        .collect()
}

/// The friction over each sampling interval `[t[k], t[k+1])` of a run, from its true
/// velocities and the input held over the interval: with a constant friction `F` the exact
/// solution of `theta'' + B theta' + F = A V` gives
/// `omega[k+1] = omega[k] e^(-B h) + (A V - F) (1 - e^(-B h)) / B`, solved here for `F`.
pub fn interval_friction(run: &ControlRun, params: MotorParams) -> Vec<f64> {
    let tr = &run.run.trajectory;
    let (a, b) = (params.a(), params.b());
    (1..tr.t.len())
        .map(|k| {
            let h = tr.t[k] - tr.t[k - 1];
            let (w0, w1) = (tr.omega[k - 1], tr.omega[k]);
            let slope = if b * h > 1e-9 {
                let e = (-b * h).exp();
                b * (w1 - w0 * e) / (1.0 - e)
            } else {
                (w1 - w0) / h + b * 0.5 * (w0 + w1)
            };
            a * tr.input[k] - slope
        })
        .collect()
}

fn mean_over_end(t: &[f64], v: impl Fn(usize) -> f64) -> f64 {
    let end = t[t.len() - 1];
    let k: Vec<usize> = (0..t.len()).filter(|&k| t[k] > end - LAST).collect();
    k.iter().map(|&k| v(k)).sum::<f64>() / k.len().max(1) as f64
}

impl Drift {
    /// The drift of the algebraic loop `alg` (`bd`: the numerical loop, `frictionless`: the
    /// algebraic loop on the motor without Coulomb friction) on the motor `params`.
    pub fn of(
        alg: &ControlRun,
        bd: &ControlRun,
        frictionless: &ControlRun,
        params: MotorParams,
    ) -> Drift {
        let tr = &alg.run.trajectory;
        let tol = 1e-3 * params.mu().abs().max(1.0);
        let changed: Vec<f64> = interval_friction(alg, params)
            .iter()
            .enumerate()
            .filter(|(_, f)| (**f - params.mu()).abs() > tol)
            .map(|(k, _)| tr.t[k])
            .collect();
        let early = changed.iter().filter(|t| **t < EARLY).count();
        let first = changed
            .iter()
            .copied()
            .find(|t| *t >= EARLY)
            .unwrap_or(f64::NAN);
        let until = if first.is_nan() { f64::INFINITY } else { first };
        let velocity_max_abs_error_before = (0..tr.t.len())
            .filter(|&k| tr.t[k] >= EARLY && tr.t[k] <= until && alg.run.estimates[k].ready)
            .map(|k| (alg.run.estimates[k].velocity - tr.omega[k]).abs())
            .fold(0.0, f64::max);
        let tracking = |r: &ControlRun| {
            let tr = &r.run.trajectory;
            mean_over_end(&tr.t, |k| r.run.reference[k] - tr.theta[k])
        };
        let (ra, rb) = (chatter(alg), chatter(bd));
        let at = |r: &ControlRun, k: Option<&usize>| k.map_or(f64::NAN, |&k| r.run.trajectory.t[k]);
        Drift {
            chatter_from: ByEstimator {
                algebraic: at(alg, ra.first()),
                backward_difference: at(bd, rb.first()),
            },
            chatter_until: ByEstimator {
                algebraic: at(alg, ra.last()),
                backward_difference: at(bd, rb.last()),
            },
            estimate_beyond_threshold_from: {
                let beyond = |k: usize| {
                    let e = &alg.run.estimates[k];
                    e.ready && e.velocity.abs() > PdConfig::DEFAULT_THRESHOLD
                };
                let n = tr.t.len();
                let from = (0..n).rev().take_while(|&k| beyond(k)).last();
                from.map_or(f64::NAN, |k| tr.t[k])
            },
            friction_changes_early: early,
            friction_changes_later: changed.len() - early,
            first_friction_change: first,
            velocity_max_abs_error_before,
            velocity_error_at_end: mean_over_end(&tr.t, |k| {
                alg.run.estimates[k].velocity - tr.omega[k]
            }),
            tracking_error_at_end: tracking(alg),
            backward_difference_tracking_error_at_end: tracking(bd),
            frictionless_tracking_error_at_end: tracking(frictionless),
        }
    }
}

/// `control.<noise level>.algebraic_first_estimate` of `summary.json`: the algebraic PD's
/// voltage when the observer's first estimate replaces the velocity 0 of its start-up.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FirstEstimate {
    /// Time of the first estimate (s; NaN when there is none).
    pub t: f64,
    /// The estimate (rad/s).
    pub velocity_estimate: f64,
    /// The voltage of the sample before (V).
    pub voltage_before: f64,
    /// The voltage at the first estimate (V).
    pub voltage: f64,
    /// The voltage of the sample after (V).
    pub voltage_after: f64,
}

impl FirstEstimate {
    /// The first estimate of the loop `r`.
    pub fn of(r: &ControlRun) -> FirstEstimate {
        let (t, v, e) = (&r.run.trajectory.t, &r.run.command, &r.run.estimates);
        let at = |k: usize| v.get(k).copied().unwrap_or(f64::NAN);
        match e.iter().position(|e| e.ready) {
            Some(k) => FirstEstimate {
                t: t[k],
                velocity_estimate: e[k].velocity,
                voltage_before: if k > 0 { at(k - 1) } else { f64::NAN },
                voltage: at(k),
                voltage_after: at(k + 1),
            },
            None => FirstEstimate {
                t: f64::NAN,
                velocity_estimate: f64::NAN,
                voltage_before: f64::NAN,
                voltage: f64::NAN,
                voltage_after: f64::NAN,
            },
        }
    }
}
