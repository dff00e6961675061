//! The paper's experiments as data: scenarios, runs, the numbers behind every claim, figures.
//!
//! - Open loop (paper Figs. 2-4, 6-7): the motor of ERRATA (`A = 61.14`, `B = 15.14`,
//!   `mu = 2.0`) from `theta(0) = 100`, `theta'(0) = 0`, driven by `V = 0.8 + 1.0 phi(t)` over
//!   2 s, sampled at 1 kHz, without noise and with position noise of standard deviation 1e-3.
//!   The algebraic observer and the backward difference see the same samples.
//! - Closed loop (Figs. 9-14): a quarter-turn rest-to-rest Bezier reference over `[0, 1] s`
//!   from rest at 0, PD with both poles at `-80 rad/s` and Coulomb compensation, each estimator
//!   closing its own loop, with and without noise.
//!
//! [`run`] produces a [`PaperResults`]; [`Summary`] holds the numbers written to `summary.json`;
//! [`claims`] turns them into the rows of the report, each with a threshold fixed here, in
//! code, before any result is seen.

use crate::metrics::{error_stats, max_abs, rms, saturated_fraction, total_variation, ErrorStats};
use crate::plant::Plant;
use crate::plot::{Figure, Panel, Series};
use crate::signal::Signal;
use crate::simulate::{closed_loop, open_loop, ClosedLoopRun, RunSpec, Trajectory};
use algobs::{
    AlgebraicConfig, AlgebraicObserver, BackwardDifference, CoulombEstimate, CoulombEstimator,
    Estimate, FiniteMemoryConfig, FiniteMemoryKernels, FiniteMemoryObserver, GrowingWindowConfig,
    GrowingWindowObserver, InputModel, MotorParams, PdConfig, PdController, StateEstimator,
};
use serde::Serialize;

/// Everything that defines the paper's experiments.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PaperConfig {
    /// Motor: `A`.
    pub a: f64,
    /// Motor: `B`.
    pub b: f64,
    /// Motor: Coulomb `mu`.
    pub mu: f64,
    /// Open-loop input amplitude `Vbar` in `V = 0.8 + Vbar phi(t)` (ERRATA: not given; 1.0 V).
    pub input_amplitude: f64,
    /// Open-loop initial position.
    pub theta0: f64,
    /// Open-loop initial velocity.
    pub omega0: f64,
    /// Duration of every run (s).
    pub duration: f64,
    /// Integration and sampling step (s).
    pub step: f64,
    /// Position noise of the noisy runs (standard deviation).
    pub noise: f64,
    /// Noise seed.
    pub seed: u64,
    /// Start-up time of the algebraic observer (s).
    pub startup: f64,
    /// Closed loop: pole location `a` (1/s).
    pub pole: f64,
    /// Closed loop: reference move (rad), a Bezier move from 0 over `[0, 1] s`.
    pub reference_amplitude: f64,
}

impl Default for PaperConfig {
    fn default() -> Self {
        Self {
            a: 61.14,
            b: 15.14,
            mu: 2.0,
            input_amplitude: 1.0,
            theta0: 100.0,
            omega0: 0.0,
            duration: 2.0,
            step: 1e-3,
            noise: 1e-3,
            seed: 1,
            startup: AlgebraicConfig::DEFAULT_STARTUP,
            pole: 80.0,
            reference_amplitude: core::f64::consts::FRAC_PI_2,
        }
    }
}

impl PaperConfig {
    /// The motor.
    pub fn params(&self) -> Result<MotorParams, algobs::ParamError> {
        MotorParams::new(self.a, self.b, self.mu)
    }

    fn spec(&self, initial: [f64; 2], noise: f64) -> RunSpec {
        RunSpec {
            step: self.step,
            duration: self.duration,
            initial,
            noise,
            seed: self.seed,
        }
    }

    /// The closed-loop reference.
    pub fn reference(&self) -> Signal {
        Signal::Bezier {
            offset: 0.0,
            amplitude: self.reference_amplitude,
            t0: 0.0,
            tf: 1.0,
        }
    }
}

/// One open-loop run with both estimators and the Coulomb estimates from each.
#[derive(Clone, Debug)]
pub struct OpenLoopRun {
    /// Plant and sensor.
    pub trajectory: Trajectory,
    /// Algebraic observer.
    pub algebraic: Vec<Estimate>,
    /// Backward difference.
    pub backward: Vec<Estimate>,
    /// Coulomb estimate (eq. 21) from the algebraic states.
    pub coulomb_algebraic: Vec<Option<CoulombEstimate>>,
    /// Coulomb estimate (eq. 21) from the backward-difference states.
    pub coulomb_backward: Vec<Option<CoulombEstimate>>,
    /// Beyond the paper: the finite-memory observer ([`FINITE_MEMORY_WINDOW`], no switch model,
    /// so that its disturbance estimate is an estimate of `mu`).
    pub finite_memory: Vec<Estimate>,
    /// Beyond the paper: the growing-window observer (all data since the start).
    pub growing_window: Vec<Estimate>,
}

/// Window of the finite-memory observer in the paper's experiments (s).
pub const FINITE_MEMORY_WINDOW: f64 = 0.1;

fn finite_memory(
    params: MotorParams,
    step: f64,
    input_model: InputModel,
) -> Result<FiniteMemoryObserver, algobs::ParamError> {
    let mut c = FiniteMemoryConfig::new(params, FINITE_MEMORY_WINDOW, step);
    c.input_model = input_model;
    FiniteMemoryObserver::new(c)
}

/// Run the open-loop scenario from `initial` with position noise `noise`.
pub fn open_loop_run(
    cfg: &PaperConfig,
    params: MotorParams,
    initial: [f64; 2],
    noise: f64,
) -> Result<OpenLoopRun, algobs::ParamError> {
    let plant = Plant::new(params);
    let traj = open_loop(
        &plant,
        &Signal::paper_input(cfg.input_amplitude),
        &cfg.spec(initial, noise),
    );
    let mut alg = AlgebraicObserver::new(AlgebraicConfig::new(params).with_startup(cfg.startup)?);
    let mut bd = BackwardDifference::new();
    let mut ca = CoulombEstimator::new(params);
    let mut cb = CoulombEstimator::new(params);
    let mut fm = finite_memory(params, cfg.step, InputModel::Smooth)?;
    let mut gw = GrowingWindowObserver::new(GrowingWindowConfig {
        startup: cfg.startup,
        ..GrowingWindowConfig::new(params)
    })?;
    let mut run = OpenLoopRun {
        growing_window: Vec::with_capacity(traj.t.len()),
        finite_memory: Vec::with_capacity(traj.t.len()),
        algebraic: Vec::with_capacity(traj.t.len()),
        backward: Vec::with_capacity(traj.t.len()),
        coulomb_algebraic: Vec::with_capacity(traj.t.len()),
        coulomb_backward: Vec::with_capacity(traj.t.len()),
        trajectory: Trajectory::default(),
    };
    for s in traj.samples() {
        let (ea, eb) = (alg.update(s), bd.update(s));
        run.coulomb_algebraic.push(ca.update(s.input, &ea));
        run.coulomb_backward.push(cb.update(s.input, &eb));
        run.algebraic.push(ea);
        run.backward.push(eb);
        run.finite_memory.push(fm.update(s));
        run.growing_window.push(gw.update(s));
    }
    run.trajectory = traj;
    Ok(run)
}

/// A closed-loop run of one estimator.
#[derive(Clone, Debug)]
pub struct ControlRun {
    /// The run.
    pub run: ClosedLoopRun,
    /// Its metrics over `[0, duration]`.
    pub metrics: ControlMetrics,
}

/// Which estimator closes the loop.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LoopEstimator {
    /// The paper's algebraic observer (input held between samples).
    Algebraic,
    /// The backward difference.
    BackwardDifference,
    /// Beyond the paper: the finite-memory observer (input held between samples).
    FiniteMemory,
}

/// Run the closed loop with `estimator`, noise `noise`, and the Coulomb compensation `coulomb`.
pub fn control_run(
    cfg: &PaperConfig,
    params: MotorParams,
    estimator: LoopEstimator,
    noise: f64,
    coulomb: f64,
) -> Result<ControlRun, algobs::ParamError> {
    let plant = Plant::new(params);
    let mut pd = PdConfig::new(params, cfg.pole)?;
    pd.coulomb = algobs::params::non_negative("Coulomb compensation", coulomb)?;
    let controller = PdController::new(pd)?;
    let mut est: Box<dyn StateEstimator> = match estimator {
        LoopEstimator::Algebraic => Box::new(AlgebraicObserver::new(
            AlgebraicConfig::new(params)
                .with_startup(cfg.startup)?
                .with_input_model(InputModel::ZeroOrderHold),
        )),
        LoopEstimator::BackwardDifference => Box::new(BackwardDifference::new()),
        LoopEstimator::FiniteMemory => {
            Box::new(finite_memory(params, cfg.step, InputModel::ZeroOrderHold)?)
        }
    };
    let run = closed_loop(
        &plant,
        &controller,
        est.as_mut(),
        &cfg.reference(),
        &cfg.spec([0.0, 0.0], noise),
    );
    let metrics = ControlMetrics::of(&run, plant.limit);
    Ok(ControlRun { run, metrics })
}

/// What a control engineer measures of a closed-loop run, over the whole run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ControlMetrics {
    /// RMS of reference minus true position.
    pub tracking_rms_error: f64,
    /// Largest |reference - true position|.
    pub tracking_max_error: f64,
    /// RMS of the commanded voltage.
    pub voltage_rms: f64,
    /// `sum |V[k+1] - V[k]|`.
    pub voltage_total_variation: f64,
    /// Fraction of samples with the voltage at the amplifier's limit.
    pub saturated_fraction: f64,
}

impl ControlMetrics {
    /// The metrics of a run with amplifier limit `limit`.
    pub fn of(run: &ClosedLoopRun, limit: f64) -> Self {
        let err: Vec<f64> = run
            .reference
            .iter()
            .zip(&run.trajectory.theta)
            .map(|(r, x)| r - x)
            .collect();
        Self {
            tracking_rms_error: rms(&err),
            tracking_max_error: max_abs(&err),
            voltage_rms: rms(&run.command),
            voltage_total_variation: total_variation(&run.command),
            saturated_fraction: saturated_fraction(&run.command, limit),
        }
    }
}

/// All runs of the paper.
#[derive(Clone, Debug)]
pub struct PaperResults {
    /// The configuration.
    pub config: PaperConfig,
    /// Open loop without noise.
    pub open_noiseless: OpenLoopRun,
    /// Open loop with noise.
    pub open_noisy: OpenLoopRun,
    /// Closed loops: `[noiseless, noisy]` x `[algebraic, backward difference]`.
    pub control: [[ControlRun; 2]; 2],
    /// Beyond the paper: the loop closed on the finite-memory observer, `[noiseless, noisy]`.
    pub control_finite_memory: [ControlRun; 2],
    /// The same noiseless loops without Coulomb compensation (to show its sign is right).
    pub control_uncompensated: [ControlRun; 2],
    /// Coulomb value used by the controllers' compensation: the algebraic open-loop estimate.
    pub compensation_mu: f64,
    /// Claim 5: noiseless velocity error on `[0.05, 2] s` for other initial states and disturbances.
    pub initial_conditions: Vec<InitialConditionCase>,
}

/// One noiseless open-loop case of the initial-condition study.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct InitialConditionCase {
    /// Initial position.
    pub theta0: f64,
    /// Initial velocity.
    pub omega0: f64,
    /// Coulomb coefficient.
    pub mu: f64,
    /// Max velocity error on `[0.05, 2] s`.
    pub velocity_max_abs_error: f64,
    /// Max acceleration error on `[0.05, 2] s`.
    pub acceleration_max_abs_error: f64,
}

/// Run every experiment.
pub fn run(
    cfg: &PaperConfig,
    mut progress: impl FnMut(&str),
) -> Result<PaperResults, algobs::ParamError> {
    let params = cfg.params()?;
    let init = [cfg.theta0, cfg.omega0];
    progress("open loop");
    let open_noiseless = open_loop_run(cfg, params, init, 0.0)?;
    let open_noisy = open_loop_run(cfg, params, init, cfg.noise)?;
    // Eq. (26)-(27) compensate with "the previous estimation" of mu: the algebraic estimate's
    // mean over [0.5, 2] s of the noiseless open loop.
    let mus: Vec<f64> = open_noiseless
        .coulomb_algebraic
        .iter()
        .zip(&open_noiseless.trajectory.t)
        .filter(|(c, &t)| t >= 0.5 && c.is_some_and(|c| c.valid))
        .map(|(c, _)| c.unwrap().mu)
        .collect();
    let compensation_mu = if mus.is_empty() {
        params.mu()
    } else {
        mus.iter().sum::<f64>() / mus.len() as f64
    };
    progress("closed loop");
    let mut runs = Vec::new();
    for noise in [0.0, cfg.noise] {
        for e in [LoopEstimator::Algebraic, LoopEstimator::BackwardDifference] {
            runs.push(control_run(cfg, params, e, noise, compensation_mu)?);
        }
    }
    let mut it = runs.into_iter();
    let mut next = || it.next().expect("four runs");
    let control = [[next(), next()], [next(), next()]];
    let control_uncompensated = [
        control_run(cfg, params, LoopEstimator::Algebraic, 0.0, 0.0)?,
        control_run(cfg, params, LoopEstimator::BackwardDifference, 0.0, 0.0)?,
    ];
    let control_finite_memory = [
        control_run(
            cfg,
            params,
            LoopEstimator::FiniteMemory,
            0.0,
            compensation_mu,
        )?,
        control_run(
            cfg,
            params,
            LoopEstimator::FiniteMemory,
            cfg.noise,
            compensation_mu,
        )?,
    ];
    progress("initial conditions");
    let mut initial_conditions = Vec::new();
    for (theta0, omega0, mu) in [
        (0.0, 0.0, cfg.mu),
        (100.0, 0.0, cfg.mu),
        (-1.0e3, 5.0, cfg.mu),
        (37.0, 20.0, cfg.mu),
        (100.0, 0.0, 0.0),
        (100.0, 0.0, 10.0),
    ] {
        let p = params.with_mu(mu)?;
        let r = open_loop_run(cfg, p, [theta0, omega0], 0.0)?;
        let (v, a) = state_errors(&r.trajectory, &r.algebraic, 0.05, cfg.duration);
        initial_conditions.push(InitialConditionCase {
            theta0,
            omega0,
            mu,
            velocity_max_abs_error: v.max_abs,
            acceleration_max_abs_error: a.max_abs,
        });
    }
    Ok(PaperResults {
        config: *cfg,
        open_noiseless,
        open_noisy,
        control,
        control_finite_memory,
        control_uncompensated,
        compensation_mu,
        initial_conditions,
    })
}

/// Velocity and acceleration errors of `est` against the trajectory's truth on `[from, to]`.
pub fn state_errors(
    traj: &Trajectory,
    est: &[Estimate],
    from: f64,
    to: f64,
) -> (ErrorStats, ErrorStats) {
    let v: Vec<Option<f64>> = est.iter().map(|e| e.ready.then_some(e.velocity)).collect();
    let a: Vec<Option<f64>> = est
        .iter()
        .map(|e| e.ready.then_some(e.acceleration))
        .collect();
    (
        error_stats(&traj.t, &v, &traj.omega, from, to),
        error_stats(&traj.t, &a, &traj.alpha, from, to),
    )
}

/// Coulomb error statistics on `[from, to]`: eq. (21) as printed, `mu_e = A V - theta''_e -
/// B theta'_e`, against the true `mu`, for a motor that turns forward (as in the paper's
/// scenario). The reversal flag of [`CoulombEstimator`] is counted separately
/// ([`reversal_flagged_fraction`]): with noisy states it fires on noise, not on a reversal.
pub fn mu_errors(
    traj: &Trajectory,
    c: &[Option<CoulombEstimate>],
    mu: f64,
    from: f64,
    to: f64,
) -> ErrorStats {
    error_stats(&traj.t, &mu_values(c), &vec![mu; traj.t.len()], from, to)
}

/// Eq. (21) values (the signed disturbance), None where the states are not ready.
pub fn mu_values(c: &[Option<CoulombEstimate>]) -> Vec<Option<f64>> {
    c.iter().map(|c| c.map(|c| c.disturbance)).collect()
}

/// Fraction of the ready Coulomb estimates flagged as made after a reversal of the estimated
/// velocity (or before its direction was known).
pub fn reversal_flagged_fraction(c: &[Option<CoulombEstimate>]) -> f64 {
    let ready = c.iter().flatten().count();
    if ready == 0 {
        return 0.0;
    }
    c.iter().flatten().filter(|c| !c.valid).count() as f64 / ready as f64
}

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

fn level(runs: &[ControlRun; 2]) -> ControlLevel {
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
        let pd = PdConfig::new(c.params().expect("validated"), c.pole).expect("validated");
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
                noiseless: level(&r.control[0]),
                noisy: level(&r.control[1]),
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
                .map_or(f64::NAN, |k| k.bound(c.noise)[0]);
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

/// One checked number of a claim.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Check {
    /// What is measured.
    pub what: String,
    /// The measured value.
    pub value: f64,
    /// The threshold, as text (`<= 1e-3`, `>= 30`).
    pub threshold: String,
    /// Whether the value meets the threshold.
    pub pass: bool,
}

/// One claim of the paper (ERRATA, "What the paper claims") with its checks.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Claim {
    /// Number in ERRATA's list.
    pub id: u8,
    /// The claim in words.
    pub statement: &'static str,
    /// Why the thresholds are what they are (fixed before looking at the results).
    pub justification: &'static str,
    /// The checks.
    pub checks: Vec<Check>,
    /// Figures that show it (file stems).
    pub figures: Vec<&'static str>,
}

impl Claim {
    /// True when every check passes.
    pub fn pass(&self) -> bool {
        self.checks.iter().all(|c| c.pass)
    }
}

fn at_most(what: &str, value: f64, limit: f64) -> Check {
    Check {
        what: what.into(),
        value,
        threshold: format!("<= {limit:e}"),
        pass: value <= limit,
    }
}

fn at_least(what: &str, value: f64, limit: f64) -> Check {
    Check {
        what: what.into(),
        value,
        threshold: format!(">= {limit:e}"),
        pass: value >= limit,
    }
}

fn between(what: &str, value: f64, lo: f64, hi: f64) -> Check {
    Check {
        what: what.into(),
        value,
        threshold: format!("in [{lo:e}, {hi:e}]"),
        pass: value >= lo && value <= hi,
    }
}

/// The paper's claims, checked against the summary. The thresholds are constants of this
/// function, set from the paper's words and the acceptance criteria, not from results.
pub fn claims(s: &Summary) -> Vec<Claim> {
    let o = &s.open_loop;
    let f = &s.friction;
    let c = &s.control;
    let ratio = |b: &ByEstimator| b.backward_difference / b.algebraic;
    vec![
        Claim {
            id: 1,
            statement: "Without noise the algebraic velocity matches the numerical derivative to about 1e-3; the acceleration differs more, because the numerical method differentiates twice.",
            justification: "'Of the order of 1e-3' is read as within a factor 10 either side: [1e-4, 1e-2]. 'Differs more': the acceleration difference must exceed the velocity difference. Also the algebraic estimate must be the accurate one: its own errors within the acceptance limits of part 1 (2e-3 rad/s, 0.1 rad/s^2 on [0.05, 2] s).",
            checks: vec![
                between("max abs velocity difference on [0.05, 2] s (rad/s)", o.noiseless.velocity_max_abs_difference, 1e-4, 1e-2),
                at_least(
                    "acceleration difference / velocity difference",
                    o.noiseless.acceleration_max_abs_difference / o.noiseless.velocity_max_abs_difference,
                    1.0,
                ),
                at_most("algebraic max velocity error on [0.05, 2] s (rad/s)", o.noiseless.velocity_max_abs_error, 2e-3),
                at_most("algebraic max acceleration error on [0.05, 2] s (rad/s^2)", o.noiseless.acceleration_max_abs_error, 0.1),
            ],
            figures: vec!["fig03_noiseless_estimates"],
        },
        Claim {
            id: 2,
            statement: "With position noise of standard deviation 1e-3, numerical derivatives are useless (the acceleration especially) while the algebraic estimates stay accurate without any filter.",
            justification: "Issue acceptance: algebraic velocity RMS <= 0.03 rad/s and 30x better than the backward difference; acceleration RMS <= 0.3 rad/s^2 and 1000x better (RMS over [0.1, 2] s).",
            checks: vec![
                at_most("algebraic velocity RMS error (rad/s)", o.noisy.velocity_rms_error.algebraic, 0.03),
                at_least("backward / algebraic velocity RMS", ratio(&o.noisy.velocity_rms_error), 30.0),
                at_most("algebraic acceleration RMS error (rad/s^2)", o.noisy.acceleration_rms_error.algebraic, 0.3),
                at_least("backward / algebraic acceleration RMS", ratio(&o.noisy.acceleration_rms_error), 1000.0),
            ],
            figures: vec!["fig04_noisy_estimates"],
        },
        Claim {
            id: 3,
            statement: "The Coulomb coefficient estimated with algebraic states is right from (almost) the start and stays right; with numerical states it is wrong until the trajectory ends, and with noise it is unreadable.",
            justification: "'Right': error <= 1e-3 after 0.5 s (issue acceptance) and <= 5 % of mu from 0.05 s on ('almost the start'). 'Wrong until the trajectory ends': the backward-difference error during the move [0.05, 1] s exceeds 5 % of mu. 'Unreadable': with noise, the backward-difference RMS error is 1000x the algebraic one, which is <= 0.3.",
            checks: vec![
                at_most("algebraic mu max error on [0.5, 2] s", f.noiseless.mu_max_abs_error_after_0_5s.algebraic, 1e-3),
                at_most("algebraic mu max error on [0.05, 2] s", f.noiseless.mu_max_abs_error.algebraic, 0.05 * f.mu),
                at_least("backward-difference mu max error on [0.05, 1] s", f.noiseless.mu_max_abs_error_during_move.backward_difference, 0.05 * f.mu),
                at_most("algebraic mu RMS error with noise", f.noisy.mu_rms_error.algebraic, 0.3),
                at_least("backward / algebraic mu RMS with noise", ratio(&f.noisy.mu_rms_error), 1000.0),
            ],
            figures: vec!["fig06_coulomb_noiseless", "fig07_coulomb_noisy"],
        },
        Claim {
            id: 4,
            statement: "In PD control both methods track alike without noise; with noise the numerical PD's voltage is rough and would saturate the amplifier, the algebraic PD's is smooth with less effort.",
            justification: "Issue acceptance: noiseless tracking RMS within 10 %; with noise within 1.5x, backward-difference voltage total variation >= 10x the algebraic one, algebraic voltage never at the limit, and (Fig. 14a) the backward-difference voltage reaches the limit. Compensation must reduce the tracking error (sign check).",
            checks: vec![
                at_most(
                    "noiseless tracking RMS: abs(algebraic / backward - 1)",
                    (c.noiseless.tracking_rms_error.algebraic / c.noiseless.tracking_rms_error.backward_difference - 1.0).abs(),
                    0.1,
                ),
                at_most(
                    "noisy tracking RMS: algebraic / backward",
                    c.noisy.tracking_rms_error.algebraic / c.noisy.tracking_rms_error.backward_difference,
                    1.5,
                ),
                at_least("noisy voltage total variation: backward / algebraic", ratio(&c.noisy.voltage_total_variation), 10.0),
                at_most("noisy algebraic saturated fraction", c.noisy.saturated_fraction.algebraic, 0.0),
                at_least("noisy backward-difference saturated fraction", c.noisy.saturated_fraction.backward_difference, 1e-3),
                at_most(
                    "algebraic tracking RMS with / without compensation",
                    c.noiseless.tracking_rms_error.algebraic / c.uncompensated_tracking_rms_error.algebraic,
                    1.0,
                ),
            ],
            figures: vec!["fig09_tracking_noiseless", "fig11_voltage_noiseless", "fig13_tracking_error_noisy", "fig14_voltage_noisy"],
        },
        Claim {
            id: 5,
            statement: "The method is independent of initial conditions, robust to the constant (Coulomb) disturbance and to zero-mean noise, and needs no filter and no special input.",
            justification: "The part-1 limits (2e-3 rad/s, 0.1 rad/s^2 on [0.05, 2] s) must hold for every initial state and Coulomb value tried (theta0 from -1000 to 100, omega0 from 0 to 20, mu from 0 to 10), with the same unfiltered observer; noise: claim 2.",
            checks: vec![
                at_most(
                    "worst max velocity error over the cases (rad/s)",
                    s.initial_conditions.iter().map(|c| c.velocity_max_abs_error).fold(0.0, f64::max),
                    2e-3,
                ),
                at_most(
                    "worst max acceleration error over the cases (rad/s^2)",
                    s.initial_conditions.iter().map(|c| c.acceleration_max_abs_error).fold(0.0, f64::max),
                    0.1,
                ),
            ],
            figures: vec!["fig02_open_loop"],
        },
    ]
}

fn ys(est: &[Estimate], f: fn(&Estimate) -> f64) -> Vec<f64> {
    est.iter()
        .map(|e| if e.ready { f(e) } else { f64::NAN })
        .collect()
}

fn mus(c: &[Option<CoulombEstimate>]) -> Vec<f64> {
    mu_values(c).iter().map(|m| m.unwrap_or(f64::NAN)).collect()
}

/// The paper's figures (Figs. 2-4, 6-7, 9-14; Figs. 1, 5 and 8 are diagrams).
pub fn figures(r: &PaperResults) -> Vec<Figure> {
    let n = &r.open_noiseless;
    let y = &r.open_noisy;
    let t = n.trajectory.t.clone();
    let s = |label: &str, v: Vec<f64>| Series::new(label, t.clone(), v);
    let diff = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(a, b)| a - b).collect::<Vec<_>>();
    let vel = |e: &[Estimate]| ys(e, |e| e.velocity);
    let acc = |e: &[Estimate]| ys(e, |e| e.acceleration);
    let mu = r.config.mu;
    let err_mu = |c: &[Option<CoulombEstimate>]| mus(c).iter().map(|m| m - mu).collect::<Vec<_>>();
    let mut figs = vec![
        Figure {
            name: "fig02_open_loop".into(),
            panels: vec![
                Panel::new(
                    "Fig. 2(a) Input to the DC motor",
                    "V [V]",
                    vec![s("V", n.trajectory.input.clone())],
                ),
                Panel::new(
                    "Fig. 2(b) Response of the DC motor",
                    "theta [rad]",
                    vec![s("theta", n.trajectory.theta.clone())],
                ),
            ],
        },
        Figure {
            name: "fig03_noiseless_estimates".into(),
            panels: vec![
                Panel::new(
                    "Fig. 3(a) Velocity: algebraic and numerical (no noise)",
                    "rad/s",
                    vec![
                        s("algebraic", vel(&n.algebraic)),
                        s("backward difference", vel(&n.backward)),
                    ],
                ),
                Panel::new(
                    "Fig. 3(b) Velocity difference, numerical - algebraic",
                    "rad/s",
                    vec![s("difference", diff(&vel(&n.backward), &vel(&n.algebraic)))],
                ),
                Panel::new(
                    "Fig. 3(c) Acceleration: algebraic and numerical (no noise)",
                    "rad/s^2",
                    vec![
                        s("algebraic", acc(&n.algebraic)),
                        s("backward difference", acc(&n.backward)),
                    ],
                ),
                Panel::new(
                    "Fig. 3(d) Acceleration difference, numerical - algebraic",
                    "rad/s^2",
                    vec![s("difference", diff(&acc(&n.backward), &acc(&n.algebraic)))],
                ),
            ],
        },
        Figure {
            name: "fig04_noisy_estimates".into(),
            panels: vec![
                Panel::new(
                    "Fig. 4(a) Numerical velocity (noise 1e-3)",
                    "rad/s",
                    vec![
                        s("backward difference", vel(&y.backward)),
                        s("true", y.trajectory.omega.clone()),
                    ],
                ),
                Panel::new(
                    "Fig. 4(b) Algebraic velocity (noise 1e-3)",
                    "rad/s",
                    vec![
                        s("algebraic", vel(&y.algebraic)),
                        s("true", y.trajectory.omega.clone()),
                    ],
                ),
                Panel::new(
                    "Fig. 4(c) Numerical acceleration (noise 1e-3)",
                    "rad/s^2",
                    vec![
                        s("backward difference", acc(&y.backward)),
                        s("true", y.trajectory.alpha.clone()),
                    ],
                ),
                Panel::new(
                    "Fig. 4(d) Algebraic acceleration (noise 1e-3)",
                    "rad/s^2",
                    vec![
                        s("algebraic", acc(&y.algebraic)),
                        s("true", y.trajectory.alpha.clone()),
                    ],
                ),
            ],
        },
        Figure {
            name: "fig06_coulomb_noiseless".into(),
            panels: vec![
                Panel::new(
                    "Fig. 6(a) Coulomb coefficient estimate (no noise)",
                    "mu [rad/s^2]",
                    vec![
                        s("algebraic states", mus(&n.coulomb_algebraic)),
                        s("numerical states", mus(&n.coulomb_backward)),
                    ],
                ),
                Panel::new(
                    "Fig. 6(b) Estimation error",
                    "rad/s^2",
                    vec![
                        s("algebraic states", err_mu(&n.coulomb_algebraic)),
                        s("numerical states", err_mu(&n.coulomb_backward)),
                    ],
                ),
            ],
        },
        Figure {
            name: "fig07_coulomb_noisy".into(),
            panels: vec![
                Panel::new(
                    "Fig. 7(a) Coulomb estimate from numerical states (noise 1e-3)",
                    "mu [rad/s^2]",
                    vec![s("numerical states", mus(&y.coulomb_backward))],
                ),
                Panel::new(
                    "Fig. 7(b) Coulomb estimate from algebraic states (noise 1e-3)",
                    "mu [rad/s^2]",
                    vec![s("algebraic states", mus(&y.coulomb_algebraic))],
                ),
                Panel::new(
                    "Fig. 7(c) Algebraic estimation error",
                    "rad/s^2",
                    vec![s("error", err_mu(&y.coulomb_algebraic))],
                ),
            ],
        },
    ];
    figs.push(Figure {
        name: "fig04b_finite_memory_noisy".into(),
        panels: vec![
            Panel::new(
                format!("Beyond the paper: finite-memory velocity, window {FINITE_MEMORY_WINDOW} s (noise 1e-3)"),
                "rad/s",
                vec![s("finite memory", vel(&y.finite_memory)), s("true", y.trajectory.omega.clone())],
            ),
            Panel::new(
                "Beyond the paper: finite-memory acceleration (noise 1e-3)",
                "rad/s^2",
                vec![s("finite memory", acc(&y.finite_memory)), s("true", y.trajectory.alpha.clone())],
            ),
        ],
    });
    {
        let fr = &r.control_finite_memory[1].run;
        figs.push(Figure {
            name: "fig14b_voltage_finite_memory_noisy".into(),
            panels: vec![Panel::new(
                "Beyond the paper: control voltage, PD on the finite-memory observer (noise 1e-3)",
                "V [V]",
                vec![Series::new(
                    "finite-memory PD",
                    fr.trajectory.t.clone(),
                    fr.command.clone(),
                )],
            )],
        });
    }
    for (i, (label, runs)) in [("no noise", &r.control[0]), ("noise 1e-3", &r.control[1])]
        .into_iter()
        .enumerate()
    {
        let (ta, tb) = (&runs[0].run, &runs[1].run);
        let ct = ta.trajectory.t.clone();
        let cs = |l: &str, v: Vec<f64>| Series::new(l, ct.clone(), v);
        let err = |r: &ClosedLoopRun| {
            r.reference
                .iter()
                .zip(&r.trajectory.theta)
                .map(|(a, b)| a - b)
                .collect::<Vec<_>>()
        };
        let (ft, fe, fv) = if i == 0 { (9, 10, 11) } else { (12, 13, 14) };
        let tag = if i == 0 { "noiseless" } else { "noisy" };
        figs.push(Figure {
            name: format!("fig{ft:02}_tracking_{tag}"),
            panels: vec![Panel::new(
                format!("Fig. {ft} Trajectory tracking ({label})"),
                "theta [rad]",
                vec![
                    cs("reference", ta.reference.clone()),
                    cs("numerical PD", tb.trajectory.theta.clone()),
                    cs("algebraic PD", ta.trajectory.theta.clone()),
                ],
            )],
        });
        figs.push(Figure {
            name: format!("fig{fe:02}_tracking_error_{tag}"),
            panels: vec![
                Panel::new(
                    format!("Fig. {fe}(a) Tracking error, numerical PD ({label})"),
                    "rad",
                    vec![cs("numerical PD", err(tb))],
                ),
                Panel::new(
                    format!("Fig. {fe}(b) Tracking error, algebraic PD ({label})"),
                    "rad",
                    vec![cs("algebraic PD", err(ta))],
                ),
            ],
        });
        figs.push(Figure {
            name: format!("fig{fv:02}_voltage_{tag}"),
            panels: vec![
                Panel::new(
                    format!("Fig. {fv}(a) Control voltage, numerical PD ({label})"),
                    "V [V]",
                    vec![cs("numerical PD", tb.command.clone())],
                ),
                Panel::new(
                    format!("Fig. {fv}(b) Control voltage, algebraic PD ({label})"),
                    "V [V]",
                    vec![cs("algebraic PD", ta.command.clone())],
                ),
            ],
        });
    }
    figs
}

/// Figures also written as PNG (for the README).
pub const PNG_FIGURES: [&str; 4] = [
    "fig03_noiseless_estimates",
    "fig04_noisy_estimates",
    "fig07_coulomb_noisy",
    "fig14_voltage_noisy",
];
