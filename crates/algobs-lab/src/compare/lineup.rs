//! The estimators compared, each as the user would configure it, and one row of errors.

use super::Row;
use crate::baselines::{Discretization, JacobiDifferentiator, KalmanFilter, LevantDifferentiator};
use crate::metrics::error_stats;
use crate::simulate::Trajectory;
use algobs::{
    AlgebraicConfig, AlgebraicObserver, BackwardDifference, Estimate, FiniteMemoryConfig,
    FiniteMemoryKernels, FiniteMemoryObserver, GrowingWindowConfig, GrowingWindowObserver,
    InputModel, MotorParams, StateEstimator,
};

pub(super) fn estimators(
    p: MotorParams,
    model: InputModel,
    noise: f64,
    windows: &[f64],
) -> Vec<(String, Option<f64>, Box<dyn StateEstimator>)> {
    let mut v: Vec<(String, Option<f64>, Box<dyn StateEstimator>)> = Vec::new();
    for &w in windows {
        let mut c = FiniteMemoryConfig::new(p, w, 1e-3);
        c = c.with_input_model(model);
        c = c.with_coulomb(p.mu());
        c = c.with_direction_threshold(0.05);
        v.push((
            "finite-memory".into(),
            Some(w),
            Box::new(FiniteMemoryObserver::new(c).expect("valid")),
        ));
    }
    let mut g = GrowingWindowConfig::new(p);
    g = g.with_input_model(model);
    g = g.with_direction_threshold(0.05);
    v.push((
        "growing window (inf)".into(),
        None,
        Box::new(GrowingWindowObserver::new(g).expect("valid")),
    ));
    v.push((
        "paper's algebraic".into(),
        None,
        Box::new(
            AlgebraicObserver::new(AlgebraicConfig::new(p).with_input_model(model))
                .expect("valid configuration"),
        ),
    ));
    v.push((
        "Kalman filter".into(),
        None,
        Box::new(KalmanFilter::tuned(p, model, noise)),
    ));
    for &w in windows {
        v.push((
            "Jacobi differentiator".into(),
            Some(w),
            Box::new(JacobiDifferentiator::new(w, 1e-3, 2, 1.0, 1.0)),
        ));
    }
    v.push((
        "backward difference".into(),
        None,
        Box::new(BackwardDifference::new()),
    ));
    v
}

pub(super) fn row(
    scenario: &str,
    noise: f64,
    name: &str,
    window: Option<f64>,
    traj: &Trajectory,
    est: &[Estimate],
    bound: Option<f64>,
) -> Row {
    let end = *traj.t.last().unwrap_or(&0.0);
    let v: Vec<Option<f64>> = est.iter().map(|e| e.ready.then_some(e.velocity)).collect();
    let a: Vec<Option<f64>> = est
        .iter()
        .map(|e| e.ready.then_some(e.acceleration))
        .collect();
    let sv = error_stats(&traj.t, &v, &traj.omega, super::FROM, end);
    let sa = error_stats(&traj.t, &a, &traj.alpha, super::FROM, end);
    Row {
        scenario: scenario.into(),
        noise,
        estimator: name.into(),
        window,
        velocity_rms: sv.rms,
        velocity_max: sv.max_abs,
        acceleration_rms: sa.rms,
        bound,
    }
}

pub(super) fn bound(p: MotorParams, window: Option<f64>, name: &str, noise: f64) -> Option<f64> {
    (name == "finite-memory")
        .then(|| {
            FiniteMemoryKernels::new(FiniteMemoryConfig::new(p, window.unwrap_or(0.1), 1e-3))
                .map(|k| k.bound(noise).velocity)
                .ok()
        })
        .flatten()
}

/// Levant's second-order differentiator with `discretization`, its `L` tuned on the truth:
/// the least velocity RMS from [`super::FROM`] on over `L = 10^(k/4)`, `k = 0 .. 40` (1 to
/// 1e10), which no user without the truth could do. Its row (the `L` in the name) and
/// estimates.
pub(super) fn levant_tuned(
    scenario: &str,
    noise: f64,
    traj: &Trajectory,
    discretization: Discretization,
) -> (Row, Vec<Estimate>) {
    let samples = traj.samples();
    let label = match discretization {
        Discretization::Explicit => "explicit",
        Discretization::Implicit => "implicit",
    };
    (0..=40)
        .map(|k| {
            let l = 10f64.powf(k as f64 / 4.0);
            let mut d = LevantDifferentiator::new(2, l, discretization);
            let est: Vec<Estimate> = samples.iter().map(|s| d.update(*s)).collect();
            let name =
                format!("Levant differentiator (2nd order, {label}; L = {l:.3e}, truth-tuned)");
            (row(scenario, noise, &name, None, traj, &est, None), est)
        })
        .filter(|(r, _)| r.velocity_rms.is_finite())
        .min_by(|a, b| a.0.velocity_rms.total_cmp(&b.0.velocity_rms))
        .expect("a finite L on the grid")
}
