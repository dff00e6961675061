//! `algobs compare`: every estimator on the same samples, several scenarios and noise levels,
//! RMS and max errors against the simulator's truth, next to the Cramer-Rao bound.
//!
//! Scenarios (the paper's motor, 1 kHz): the paper's open loop (2 s); a sinusoidal input with
//! direction reversals (4 s); the closed loop of the paper, where each estimator closes its
//! own PD loop (2 s); and a 10-minute run with reversals (noise 1e-3 only). Noise 1e-4, 1e-3,
//! 1e-2; windows 0.02, 0.05, 0.1, 0.2 s for the windowed estimators. Errors are taken from
//! 0.25 s on (past every start-up). The finite-memory observer is given the Coulomb coefficient
//! for its friction-switch model (direction threshold 0.05 rad/s); the Kalman filter is tuned
//! as [`KalmanFilter::tuned`](crate::baselines::KalmanFilter::tuned) says.
//!
//! [`firmware`] is the separate scenario of `algobs compare --scenario firmware`: the
//! velocity estimators of ODrive, moteus and SimpleFOC on a quantized 8 kHz log with a load step.
//! [`offline`] is `--scenario offline`: `estimate --two-sided` against the Kalman smoother on
//! the same model.
//!
//! Levant's differentiator (second order, explicit and implicit Euler) is in the open-loop
//! scenarios with its `L` tuned on the truth ([`lineup::levant_tuned`]: the least velocity
//! RMS over `L = 10^(k/4)`, 1 to 1e10); not in the closed loop, where tuning it would mean a
//! closed-loop run per `L`.

pub mod firmware;
mod lineup;
pub mod offline;
mod table;

pub use table::markdown;

use crate::baselines::Discretization;
use crate::plant::Plant;
use crate::plot::{Figure, Panel, Role, Series};
use crate::signal::Signal;
use crate::simulate::{closed_loop, open_loop, RunSpec};
use algobs::{Estimate, InputModel, MotorParams, PdConfig, PdController};
use lineup::{bound, estimators, levant_tuned, row};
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

/// Errors are taken (and drawn) from this time on (s), past every start-up.
pub const FROM: f64 = 0.25;

/// The windows compared.
pub const WINDOWS: [f64; 4] = [0.02, 0.05, 0.1, 0.2];
/// The noise levels compared.
pub const NOISES: [f64; 3] = [1e-4, 1e-3, 1e-2];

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
                &RunSpec::new(1e-3, duration)
                    .starting_at(init)
                    .with_noise(noise, 7),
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
                    let letter = (b'a' + fig.len() as u8) as char;
                    fig.push(Panel::new(
                        format!(
                            "({letter}) {est_name}{}",
                            w.map_or(String::new(), |w| format!(" ({w} s)"))
                        ),
                        "velocity error θ̇ₑ − θ̇ (rad/s)",
                        vec![Series::new(
                            Role::of_estimator(&est_name),
                            "",
                            traj.t.clone(),
                            est.iter()
                                .zip(&traj.omega)
                                .zip(&traj.t)
                                .map(|((e, o), &t)| {
                                    if e.ready && t >= FROM {
                                        e.velocity - o
                                    } else {
                                        f64::NAN
                                    }
                                })
                                .collect(),
                        )],
                    ));
                }
            }
            for disc in [Discretization::Explicit, Discretization::Implicit] {
                rows.push(levant_tuned(name, noise, &traj, disc).0);
            }
            if noise == 1e-3 {
                figures.push(
                    Figure::new(
                        format!("compare_{}", name.replace(' ', "_")),
                        format!(
                            "{name} · position noise σ = 10⁻³ rad · the paper's motor (A = {}, B = {}, μ = {}) · 1 kHz · from t = {FROM} s, one scale for all",
                            p.a(),
                            p.b(),
                            p.mu()
                        ),
                        fig,
                    )
                    .columns(2)
                    .shared_y(),
                );
            }
        }
    }
    progress("closed loop");
    let pd = PdController::new(PdConfig::new(p, 80.0)).expect("valid");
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
                &RunSpec::new(1e-3, 2.0).with_noise(noise, 7),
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
        &RunSpec::new(1e-3, 600.0).with_noise(1e-3, 7),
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
