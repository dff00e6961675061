//! `algobs compare`: every estimator on the same samples, several scenarios and noise levels,
//! RMS and max errors against the simulator's truth, next to the Cramer-Rao bound.
//!
//! Scenarios (the paper's motor, 1 kHz): the paper's open loop (2 s); a sinusoidal input with
//! direction reversals (4 s); the closed loop of the paper, where each estimator closes its
//! own PD loop (2 s); and a 10-minute run with reversals (noise 1e-3 only). Noise 1e-4, 1e-3,
//! 1e-2; windows 0.02, 0.05, 0.1, 0.2 s for the windowed estimators. Errors are taken from
//! 0.25 s on (past every start-up). The finite-memory observer is given the Coulomb coefficient
//! for its friction-switch model (direction threshold 0.05 rad/s); the Kalman filter is tuned
//! as [`KalmanFilter::tuned`] says.

use crate::baselines::{JacobiDifferentiator, KalmanFilter};
use crate::metrics::error_stats;
use crate::plant::Plant;
use crate::plot::{Figure, Panel, Series};
use crate::signal::Signal;
use crate::simulate::{closed_loop, open_loop, RunSpec, Trajectory};
use algobs::{
    AlgebraicConfig, AlgebraicObserver, BackwardDifference, Estimate, FiniteMemoryConfig,
    FiniteMemoryKernels, FiniteMemoryObserver, GrowingWindowConfig, GrowingWindowObserver,
    InputModel, MotorParams, PdConfig, PdController, StateEstimator,
};
use serde::Serialize;

/// One row of the comparison.
#[derive(Clone, Debug, Serialize)]
pub struct Row {
    /// Scenario.
    pub scenario: String,
    /// Position noise (standard deviation).
    pub noise: f64,
    /// Estimator.
    pub estimator: String,
    /// Window (s), for windowed estimators.
    pub window: Option<f64>,
    /// Velocity RMS error (rad/s).
    pub velocity_rms: f64,
    /// Velocity max error (rad/s).
    pub velocity_max: f64,
    /// Acceleration RMS error (rad/s^2).
    pub acceleration_rms: f64,
    /// Cramer-Rao bound of the finite-memory model for this window (velocity, rad/s).
    pub bound: Option<f64>,
}

/// The windows compared.
pub const WINDOWS: [f64; 4] = [0.02, 0.05, 0.1, 0.2];
/// The noise levels compared.
pub const NOISES: [f64; 3] = [1e-4, 1e-3, 1e-2];

fn estimators(
    p: MotorParams,
    model: InputModel,
    noise: f64,
    windows: &[f64],
) -> Vec<(String, Option<f64>, Box<dyn StateEstimator>)> {
    let mut v: Vec<(String, Option<f64>, Box<dyn StateEstimator>)> = Vec::new();
    for &w in windows {
        let mut c = FiniteMemoryConfig::new(p, w, 1e-3);
        c.input_model = model;
        c.coulomb = p.mu();
        c.direction_threshold = 0.05;
        v.push((
            "finite-memory".into(),
            Some(w),
            Box::new(FiniteMemoryObserver::new(c).expect("valid")),
        ));
    }
    let mut g = GrowingWindowConfig::new(p);
    g.input_model = model;
    g.direction_threshold = 0.05;
    v.push((
        "growing window (inf)".into(),
        None,
        Box::new(GrowingWindowObserver::new(g).expect("valid")),
    ));
    v.push((
        "paper's algebraic".into(),
        None,
        Box::new(AlgebraicObserver::new(
            AlgebraicConfig::new(p).with_input_model(model),
        )),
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

fn row(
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
    let sv = error_stats(&traj.t, &v, &traj.omega, 0.25, end);
    let sa = error_stats(&traj.t, &a, &traj.alpha, 0.25, end);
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

fn bound(p: MotorParams, window: Option<f64>, name: &str, noise: f64) -> Option<f64> {
    (name == "finite-memory")
        .then(|| {
            FiniteMemoryKernels::new(FiniteMemoryConfig::new(p, window.unwrap_or(0.1), 1e-3))
                .map(|k| k.bound(noise)[0])
                .ok()
        })
        .flatten()
}

/// Everything `compare` measures, with the figures' data (noise 1e-3).
pub struct Comparison {
    /// The table.
    pub rows: Vec<Row>,
    /// Figures.
    pub figures: Vec<Figure>,
}

/// Run every scenario; `progress` is told each scenario's name.
pub fn run(mut progress: impl FnMut(&str)) -> Comparison {
    let p = MotorParams::PAPER;
    let plant = Plant::new(p);
    let mut rows = Vec::new();
    let mut figures = Vec::new();
    let sine = Signal::Sine {
        offset: 0.0,
        amplitude: 0.5,
        frequency: 1.0,
        phase: 0.0,
    };
    let open: [(&str, Signal, f64, [f64; 2]); 2] = [
        (
            "paper open loop",
            Signal::paper_input(1.0),
            2.0,
            [100.0, 0.0],
        ),
        ("sine with reversals", sine, 4.0, [0.0, 0.0]),
    ];
    for (name, input, duration, init) in open {
        progress(name);
        for noise in NOISES {
            let traj = open_loop(
                &plant,
                &input,
                &RunSpec {
                    step: 1e-3,
                    duration,
                    initial: init,
                    noise,
                    seed: 7,
                },
            );
            let samples = traj.samples();
            let mut fig = Vec::new();
            for (est_name, w, mut e) in estimators(p, InputModel::Smooth, noise, &WINDOWS) {
                let est: Vec<Estimate> = samples.iter().map(|s| e.update(*s)).collect();
                rows.push(row(
                    name,
                    noise,
                    &est_name,
                    w,
                    &traj,
                    &est,
                    bound(p, w, &est_name, noise),
                ));
                if noise == 1e-3
                    && (w.is_none() || w == Some(0.1))
                    && est_name != "backward difference"
                {
                    fig.push(Panel::new(
                        format!(
                            "{est_name}{}",
                            w.map_or(String::new(), |w| format!(" ({w} s)"))
                        ),
                        "velocity error [rad/s]",
                        vec![Series::new(
                            "error",
                            traj.t.clone(),
                            est.iter()
                                .zip(&traj.omega)
                                .map(|(e, o)| if e.ready { e.velocity - o } else { f64::NAN })
                                .collect(),
                        )],
                    ));
                }
            }
            if noise == 1e-3 {
                figures.push(Figure {
                    name: format!("compare_{}", name.replace(' ', "_")),
                    panels: fig,
                });
            }
        }
    }
    progress("closed loop");
    let pd = PdController::new(PdConfig::new(p, 80.0).expect("valid")).expect("valid");
    let reference = Signal::Bezier {
        offset: 0.0,
        amplitude: core::f64::consts::FRAC_PI_2,
        t0: 0.0,
        tf: 1.0,
    };
    for noise in NOISES {
        for (est_name, w, mut e) in estimators(p, InputModel::ZeroOrderHold, noise, &WINDOWS) {
            let run = closed_loop(
                &plant,
                &pd,
                e.as_mut(),
                &reference,
                &RunSpec {
                    step: 1e-3,
                    duration: 2.0,
                    initial: [0.0, 0.0],
                    noise,
                    seed: 7,
                },
            );
            rows.push(row(
                "closed loop (own loop)",
                noise,
                &est_name,
                w,
                &run.trajectory,
                &run.estimates,
                bound(p, w, &est_name, noise),
            ));
        }
    }
    progress("10 minutes with reversals");
    let long = open_loop(
        &plant,
        &sine,
        &RunSpec {
            step: 1e-3,
            duration: 600.0,
            initial: [0.0, 0.0],
            noise: 1e-3,
            seed: 7,
        },
    );
    let samples = long.samples();
    for (est_name, w, mut e) in estimators(p, InputModel::Smooth, 1e-3, &[0.1]) {
        let est: Vec<Estimate> = samples.iter().map(|s| e.update(*s)).collect();
        rows.push(row(
            "10 minutes with reversals",
            1e-3,
            &est_name,
            w,
            &long,
            &est,
            bound(p, w, &est_name, 1e-3),
        ));
    }
    Comparison { rows, figures }
}

fn fmt(x: f64) -> String {
    if x.is_nan() {
        "-".into()
    } else {
        format!("{x:.3e}")
    }
}

/// The table as markdown, one section per scenario and noise level.
pub fn markdown(rows: &[Row]) -> String {
    let mut md = String::new();
    let mut last = (String::new(), -1.0);
    for r in rows {
        if (r.scenario.clone(), r.noise) != last {
            md += &format!("\n### {}, noise {:e}\n\n| estimator | window (s) | velocity RMS | velocity max | acceleration RMS | bound (velocity) | RMS / bound |\n|---|---|---|---|---|---|---|\n", r.scenario, r.noise);
            last = (r.scenario.clone(), r.noise);
        }
        let b = r.bound.map_or("-".into(), fmt);
        let ratio = r
            .bound
            .map_or("-".into(), |b| format!("{:.2}", r.velocity_rms / b));
        md += &format!(
            "| {} | {} | {} | {} | {} | {b} | {ratio} |\n",
            r.estimator,
            r.window.map_or("-".into(), |w| w.to_string()),
            fmt(r.velocity_rms),
            fmt(r.velocity_max),
            fmt(r.acceleration_rms)
        );
    }
    md
}
