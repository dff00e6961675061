//! `algobs compare --scenario offline`: `estimate --two-sided` against the Kalman filter's
//! Rauch-Tung-Striebel smoother given the same A and B, on the three logs of the
//! PyNumDiff comparison (`scripts/compare_pynumdiff.py`, which compares the model-free
//! differentiators of PyNumDiff and scipy and needs Python; this scenario needs nothing but
//! algobs and runs in seconds).
//!
//! Logs ([`logs`], the lab's simulator: Dormand-Prince sub-steps with Karnopp stick-slip,
//! independent of the estimators' exact sampled model; white position noise):
//! (a) the paper's open loop (`A = 61.14`, `B = 15.14`, `mu = 2`, `V = 0.8 + ` the ERRATA
//! Bezier over `[0, 1]` s, from `theta = 100`, rest), 2 s at 1 kHz, noise 1e-3;
//! (b) the same motor from rest under `0.9 sin(2 pi 0.5 t)` (reversals), 4 s at 1 kHz, noise
//! 1e-3; (c) `A = 23.7`, `B = 4.3`, `mu = 1`, the paper's input and start, 2 s at 2 kHz, noise
//! 5e-4. Velocity RMS error from [`FROM`] on.
//!
//! Rows, every estimator given the true `A` and `B` (and the noise, where it takes one):
//! - algobs `--two-sided` through the CLI's path ([`algobs_io::pipeline::run`], then
//!   [`algobs_io::two_sided::apply`]), `--mu` on the reversals log: the window of least mean
//!   `velocity_std` (its own residual-based bound, no truth) from [`WINDOWS`] up to twice the
//!   log, and the truth-best window of the grid;
//! - algobs' causal finite-memory observer, the truth-best window of the grid (one that fills
//!   by [`FROM`], so that every scored row has an estimate);
//! - the Rauch-Tung-Striebel smoother of the Kalman filter ([`crate::baselines::rts_smooth`];
//!   the true noise variance, `Gamma` a random walk whose intensity `q` is tuned on the truth
//!   over [`Q_GRID`]: the most favourable setting for it). It has no Coulomb term: the
//!   friction is in its disturbance, as in a user's usual Kalman filter, while algobs is given
//!   `--mu` on log (b); so on (b) the comparison measures what the friction-switch model is
//!   worth, on (a) and (c) (one direction: the friction a constant) the two estimators alone;
//! - the Kalman filter itself at its own truth-best `q` (causal).

use crate::baselines::{rts_smooth, KalmanFilter};
use crate::plant::Plant;
use crate::plot::{Figure, Panel, Role, Scale, Series};
use crate::signal::Signal;
use crate::simulate::{open_loop, RunSpec, Trajectory};
use algobs::{Estimate, InputModel, MotorParams, StateEstimator};
use algobs_io::pipeline::{self, Prep};
use algobs_io::read::Log;
use algobs_io::run::{EstimateOptions, EstimatorKind};
use serde::Serialize;

/// Errors from this time on (s).
pub const FROM: f64 = 0.3;
/// algobs' window grid (s): up to the log's span (causal) or twice it (two-sided).
pub const WINDOWS: [f64; 13] = [
    0.05, 0.1, 0.2, 0.3, 0.5, 0.8, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0,
];
/// The Kalman filter's and smoother's grid of random-walk intensities `q` of `Gamma`
/// ((rad/s^2)^2 per second): 1e-10 to 1e6, three per decade (at `q -> 0` the smoother tends
/// to the whole log's least squares).
pub const Q_GRID: [f64; 49] = {
    let mut q = [0.0; 49];
    let thirds = [1.0, 2.154_434_690_031_884, 4.641_588_833_612_779];
    let (mut i, mut decade) = (0, 1e-10);
    while i < 49 {
        q[i] = decade * thirds[i % 3];
        if i % 3 == 2 {
            decade *= 10.0;
        }
        i += 1;
    }
    q
};

/// One of the three logs.
pub struct OfflineLog {
    /// Its name in the table.
    pub name: &'static str,
    /// The simulated run.
    pub traj: Trajectory,
    /// The true motor.
    pub params: MotorParams,
    /// The Coulomb coefficient algobs is given (`--mu`; 0 where the motor never reverses).
    pub algobs_mu: f64,
    /// The position noise.
    pub noise: f64,
}

/// The logs (see the module docs).
pub fn logs() -> Vec<OfflineLog> {
    let run = |params: MotorParams, input: Signal, duration: f64, rate: f64, start, noise| {
        let spec = RunSpec {
            step: 1.0 / rate,
            duration,
            initial: start,
            noise,
            seed: 16,
        };
        open_loop(&Plant::new(params), &input, &spec)
    };
    let paper = MotorParams::PAPER;
    let small = MotorParams::new(23.7, 4.3, 1.0).expect("valid");
    let sine = Signal::Sine {
        offset: 0.0,
        amplitude: 0.9,
        frequency: 0.5,
        phase: 0.0,
    };
    vec![
        OfflineLog {
            name: "(a) paper open loop, 1 kHz, noise 1e-3",
            traj: run(
                paper,
                Signal::paper_input(1.0),
                2.0,
                1000.0,
                [100.0, 0.0],
                1e-3,
            ),
            params: paper,
            algobs_mu: 0.0,
            noise: 1e-3,
        },
        OfflineLog {
            name: "(b) 0.9 sin(2 pi 0.5 t), reversals, 1 kHz, noise 1e-3",
            traj: run(paper, sine, 4.0, 1000.0, [0.0, 0.0], 1e-3),
            params: paper,
            algobs_mu: paper.mu(),
            noise: 1e-3,
        },
        OfflineLog {
            name: "(c) A 23.7, B 4.3, mu 1, 2 kHz, noise 5e-4",
            traj: run(
                small,
                Signal::paper_input(1.0),
                2.0,
                2000.0,
                [100.0, 0.0],
                5e-4,
            ),
            params: small,
            algobs_mu: 0.0,
            noise: 5e-4,
        },
    ]
}

/// One row of the table.
#[derive(Clone, Debug, Serialize)]
pub struct OfflineRow {
    /// The log.
    pub log: String,
    /// The estimator.
    pub estimator: String,
    /// Its setting.
    pub setting: String,
    /// Velocity RMS error from [`FROM`] on (rad/s).
    pub velocity_rms: f64,
    /// The setting's number: the window (s) for algobs, `q` for the Kalman rows.
    pub value: f64,
}

/// The rows' estimator names.
pub const TWO_SIDED: &str = "algobs --two-sided";
/// The smoother's row.
pub const RTS: &str = "Kalman RTS smoother (true A, B; no Coulomb term)";
/// The filter's row.
pub const KF: &str = "Kalman filter (true A, B; no Coulomb term; causal)";

/// The velocity RMS error from [`FROM`] on (`NaN` if a row there has no estimate).
pub fn rms(traj: &Trajectory, est: &[Estimate]) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for (k, e) in est.iter().enumerate() {
        if traj.t[k] >= FROM {
            if !e.ready {
                return f64::NAN;
            }
            sum += (e.velocity - traj.omega[k]).powi(2);
            n += 1;
        }
    }
    (sum / n as f64).sqrt()
}

/// The model algobs and the Kalman filter are given: the true A and B, no friction term.
fn model(log: &OfflineLog) -> MotorParams {
    MotorParams::new(log.params.a(), log.params.b(), 0.0).expect("valid")
}

/// algobs' estimate through the CLI's path: the causal pass, then (`two_sided`) the centred
/// one; with the mean of the two-sided `velocity_std` (residual-based).
pub fn algobs(log: &OfflineLog, window: f64, two_sided: bool) -> (Vec<Estimate>, f64) {
    let mut options = EstimateOptions::new(EstimatorKind::FiniteMemory { window }, model(log));
    options.coulomb = log.algobs_mu;
    options.input_model = InputModel::Smooth;
    let t = &log.traj;
    let data = Log::from_columns(t.t.clone(), t.measured.clone(), t.input.clone());
    let (mut outputs, _) =
        pipeline::run(&data, options, Prep::default(), "offline").expect("a clean log");
    let mut std_mean = f64::NAN;
    if two_sided {
        let ts = algobs_io::two_sided::apply(&mut outputs, &options).expect("valid options");
        let s: Vec<f64> = ts
            .iter()
            .flatten()
            .map(|e| e.velocity_std(e.residual))
            .collect();
        std_mean = s.iter().sum::<f64>() / s.len() as f64;
    }
    (outputs.iter().map(|o| o.estimate).collect(), std_mean)
}

fn kalman(log: &OfflineLog, q: f64) -> KalmanFilter {
    KalmanFilter::new(
        model(log),
        InputModel::Smooth,
        log.noise,
        q,
        [log.noise, 10.0, 10.0],
    )
}

/// The smoother's estimates at intensity `q`.
pub fn smoother(log: &OfflineLog, q: f64) -> Vec<Estimate> {
    rts_smooth(&kalman(log, q), &log.traj.samples())
}

fn filter(log: &OfflineLog, q: f64) -> Vec<Estimate> {
    let mut kf = kalman(log, q);
    log.traj.samples().iter().map(|s| kf.update(*s)).collect()
}

/// The truth-best `q` of the grid for `run` and its RMS.
fn best_q(log: &OfflineLog, run: impl Fn(&OfflineLog, f64) -> Vec<Estimate>) -> (f64, f64) {
    Q_GRID
        .iter()
        .map(|&q| (q, rms(&log.traj, &run(log, q))))
        .filter(|(_, e)| e.is_finite())
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("a finite error on the grid")
}

/// Every row, log by log (`progress` is told each log).
pub fn run(mut progress: impl FnMut(&str)) -> Vec<OfflineRow> {
    let mut rows = Vec::new();
    for log in logs() {
        progress(log.name);
        let span = log.traj.t[log.traj.t.len() - 1] - log.traj.t[0];
        let row =
            |estimator: &str, setting: String, (value, velocity_rms): (f64, f64)| OfflineRow {
                log: log.name.into(),
                estimator: estimator.into(),
                setting,
                velocity_rms,
                value,
            };
        let grid: Vec<(f64, f64, f64)> = WINDOWS
            .iter()
            .filter(|&&w| w <= 2.0 * span + 1e-9)
            .map(|&w| {
                let (e, s) = algobs(&log, w, true);
                (w, rms(&log.traj, &e), s)
            })
            .collect();
        let pick = grid
            .iter()
            .min_by(|a, b| a.2.total_cmp(&b.2))
            .expect("a window");
        let oracle = grid
            .iter()
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .expect("a window");
        let mu = if log.algobs_mu > 0.0 {
            format!(", --mu {}", log.algobs_mu)
        } else {
            String::new()
        };
        rows.push(row(
            TWO_SIDED,
            format!(
                "window {} s{mu} (least mean velocity_std, no truth)",
                pick.0
            ),
            (pick.0, pick.1),
        ));
        rows.push(row(
            TWO_SIDED,
            format!("window {} s{mu} (truth-best of the grid)", oracle.0),
            (oracle.0, oracle.1),
        ));
        let causal = WINDOWS
            .iter()
            .filter(|&&w| w <= span + 1e-9)
            .map(|&w| (w, rms(&log.traj, &algobs(&log, w, false).0)))
            .filter(|(_, e)| e.is_finite())
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .expect("a window");
        rows.push(row(
            "algobs finite-memory (causal)",
            format!(
                "window {} s{mu} (truth-best of the grid; it must fill by {FROM} s)",
                causal.0
            ),
            causal,
        ));
        let q = best_q(&log, smoother);
        rows.push(row(
            RTS,
            format!("q {:.3e} (truth-best of the grid)", q.0),
            q,
        ));
        let qf = best_q(&log, filter);
        rows.push(row(
            KF,
            format!("q {:.3e} (truth-best of the grid)", qf.0),
            qf,
        ));
    }
    rows
}

/// The table, one section per log, each estimator's RMS and its ratio to algobs' two-sided
/// estimate at the window it chose without the truth.
pub fn markdown(rows: &[OfflineRow]) -> String {
    let mut s = String::new();
    let mut logs: Vec<&str> = rows.iter().map(|r| r.log.as_str()).collect();
    logs.dedup();
    for log in logs {
        let of: Vec<&OfflineRow> = rows.iter().filter(|r| r.log == log).collect();
        let base = of[0].velocity_rms;
        s += &format!("\n### {log}\n\n| estimator | setting | velocity RMS (rad/s) | / algobs --two-sided |\n| --- | --- | --- | --- |\n");
        for r in of {
            s += &format!(
                "| {} | {} | {:.3e} | {:.2} |\n",
                r.estimator,
                r.setting,
                r.velocity_rms,
                r.velocity_rms / base
            );
        }
    }
    s
}

/// The figure `compare_offline`: on the reversals log (b), the true velocity, then the
/// velocity error over time of algobs' two-sided estimate (the window it chose), the RTS
/// smoother and the Kalman filter (each at its truth-best `q`), and algobs' causal observer
/// (window 0.2 s), on one log scale.
pub fn figure(rows: &[OfflineRow]) -> Figure {
    let logs = logs();
    let log = &logs[1];
    let t = &log.traj;
    let value = |estimator: &str| {
        rows.iter()
            .find(|r| r.log == log.name && r.estimator == estimator)
            .map(|r| r.value)
            .expect("the rows of run()")
    };
    let (window, q_rts, q_kf) = (value(TWO_SIDED), value(RTS), value(KF));
    let error = |e: Vec<Estimate>| -> Vec<f64> {
        e.iter()
            .zip(&t.omega)
            .zip(&t.t)
            .map(|((e, w), &tt)| {
                if tt >= FROM && e.ready {
                    e.velocity - w
                } else {
                    f64::NAN
                }
            })
            .collect()
    };
    let runs = [
        (
            format!("algobs --two-sided, window {window} s, --mu 2"),
            Role::FiniteMemory,
            error(algobs(log, window, true).0),
        ),
        (
            format!("Kalman RTS smoother (true A, B; no Coulomb term), q {q_rts:.2e}"),
            Role::Kalman,
            error(smoother(log, q_rts)),
        ),
        (
            "algobs finite-memory (causal), window 0.2 s, --mu 2".to_string(),
            Role::GrowingWindow,
            error(algobs(log, 0.2, false).0),
        ),
        (
            format!("Kalman filter (true A, B; no Coulomb term; causal), q {q_kf:.2e}"),
            Role::Jacobi,
            error(filter(log, q_kf)),
        ),
    ];
    let mut panels = vec![Panel::new(
        "(a) true velocity",
        "θ̇ (rad/s)",
        vec![Series::new(Role::Truth, "", t.t.clone(), t.omega.clone())],
    )];
    let mut errors: Vec<Panel> = runs
        .into_iter()
        .enumerate()
        .map(|(i, (name, role, e))| {
            Panel::error(
                format!("({}) {name}", (b'b' + i as u8) as char),
                "θ̇ₑ − θ̇",
                "rad/s",
                vec![Series::new(role, "", t.t.clone(), e)],
            )
            .scale(Scale::Log)
        })
        .collect();
    // One log scale: from the least 1st percentile of the panels' |error| to the largest.
    let range = errors
        .iter()
        .filter_map(|p| {
            let mut a: Vec<f64> = p.series[0]
                .y
                .iter()
                .map(|y| y.abs())
                .filter(|y| y.is_finite() && *y > 0.0)
                .collect();
            a.sort_by(f64::total_cmp);
            (!a.is_empty()).then(|| (a[a.len() / 100], a[a.len() - 1]))
        })
        .reduce(|a, b| (a.0.min(b.0), a.1.max(b.1)));
    for p in &mut errors {
        p.y_range = range;
    }
    panels.extend(errors);
    Figure::new(
        "compare_offline",
        format!(
            "offline scenario · the paper's motor (A = 61.14, B = 15.14, μ = 2) under 0.9 sin(2π 0.5 t), reversals · 1 kHz · noise 1e-3 rad · errors from {FROM} s, one scale"
        ),
        panels,
    )
    .columns(1)
}
