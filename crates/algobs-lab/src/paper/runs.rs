//! The runs: the configuration, the open- and closed-loop simulations with every estimator,
//! and the error statistics of their estimates.

use crate::metrics::{error_stats, max_abs, rms, saturated_fraction, total_variation, ErrorStats};
use crate::plant::Plant;
use crate::signal::Signal;
use crate::simulate::{closed_loop, open_loop, ClosedLoopRun, RunSpec, Trajectory};
use algobs::{
    AlgebraicConfig, AlgebraicObserver, BackwardDifference, CoulombEstimate, CoulombEstimator,
    Estimate, FiniteMemoryConfig, FiniteMemoryObserver, GrowingWindowConfig, GrowingWindowObserver,
    InputModel, MotorParams, PdConfig, PdController, StateEstimator,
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
    /// The settings a user can change (motor, noise, sampling rate, closed-loop pole) that
    /// differ from the paper's, by name (`a`, `b`, `mu`, `noise`, `rate`, `pole`); the seed is
    /// not among them: the claims' thresholds hold for any noise realisation.
    pub fn differs_from_paper(&self) -> Vec<&'static str> {
        let p = Self::default();
        let same = |x: f64, y: f64| x == y || (x - y).abs() <= 1e-12 * y.abs();
        [
            ("a", self.a, p.a),
            ("b", self.b, p.b),
            ("mu", self.mu, p.mu),
            ("noise", self.noise, p.noise),
            ("rate", 1.0 / self.step, 1.0 / p.step),
            ("pole", self.pole, p.pole),
            ("input_amplitude", self.input_amplitude, p.input_amplitude),
            ("theta0", self.theta0, p.theta0),
            ("omega0", self.omega0, p.omega0),
            ("duration", self.duration, p.duration),
            (
                "reference_amplitude",
                self.reference_amplitude,
                p.reference_amplitude,
            ),
        ]
        .into_iter()
        .filter(|(_, x, y)| !same(*x, *y))
        .map(|(n, _, _)| n)
        .collect()
    }

    /// True when the claims' thresholds apply: every setting but the seed is the paper's.
    pub fn is_paper(&self) -> bool {
        self.differs_from_paper().is_empty()
    }

    /// Sampling rate (Hz).
    pub fn rate(&self) -> f64 {
        1.0 / self.step
    }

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
    c = c.with_input_model(input_model);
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
    let mut alg = AlgebraicObserver::new(AlgebraicConfig::new(params).with_startup(cfg.startup))?;
    let mut bd = BackwardDifference::new();
    let mut ca = CoulombEstimator::new(params);
    let mut cb = CoulombEstimator::new(params);
    let mut fm = finite_memory(params, cfg.step, InputModel::Smooth)?;
    let mut gw =
        GrowingWindowObserver::new(GrowingWindowConfig::new(params).with_startup(cfg.startup))?;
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
    // The compensation uses `coulomb` (the estimate) as the controller's model of mu.
    let controller = PdController::new(PdConfig::new(params.with_mu(coulomb)?, cfg.pole))?;
    let mut est: Box<dyn StateEstimator> = match estimator {
        LoopEstimator::Algebraic => Box::new(AlgebraicObserver::new(
            AlgebraicConfig::new(params)
                .with_startup(cfg.startup)
                .with_input_model(InputModel::ZeroOrderHold),
        )?),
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
    /// The algebraic loops on the motor without Coulomb friction, `[noiseless, noisy]` (what
    /// the friction does to the algebraic PD's tracking error after the move).
    pub control_frictionless: [ControlRun; 2],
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
        // A motor without Coulomb friction gives an estimate of zero to rounding, either sign.
        (mus.iter().sum::<f64>() / mus.len() as f64).max(0.0)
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
    let smooth = params.with_mu(0.0)?;
    let control_frictionless = [
        control_run(cfg, smooth, LoopEstimator::Algebraic, 0.0, 0.0)?,
        control_run(cfg, smooth, LoopEstimator::Algebraic, cfg.noise, 0.0)?,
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
        control_frictionless,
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
