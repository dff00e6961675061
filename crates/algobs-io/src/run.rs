//! The estimator factory and "estimate a log": which estimator, its options, the samples it gets, the output rows.

use crate::identify::Identification;
use crate::read::Log;
use crate::words::{self, Opt};
use crate::write::push_number;
use algobs::params::Num;
use algobs::{
    AlgebraicConfig, AlgebraicObserver, BackwardDifference, Estimate, FiniteMemoryConfig,
    FiniteMemoryObserver, InputModel, MotorParams, ParamError, Sample, StateEstimator,
};
use std::fmt;
use std::io::{self, Write};

/// The estimators `estimate` can run on a log.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EstimatorKind {
    /// The sliding-window observer ([`FiniteMemoryObserver`]) with this window (s); an infinite
    /// window is the growing-window observer ([`algobs::GrowingWindowObserver`]).
    FiniteMemory {
        /// Window length (s).
        window: f64,
    },
    /// The paper's algebraic observer ([`AlgebraicObserver`]).
    Algebraic,
    /// The backward difference ([`BackwardDifference`]).
    BackwardDifference,
}

impl fmt::Display for EstimatorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EstimatorKind::FiniteMemory { window } => {
                write!(f, "finite-memory (window {window} s)")
            }
            EstimatorKind::Algebraic => f.write_str("algebraic"),
            EstimatorKind::BackwardDifference => f.write_str("backward-difference"),
        }
    }
}

/// How to estimate from a log.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EstimateOptions {
    /// Which estimator.
    pub kind: EstimatorKind,
    /// The motor model.
    pub params: MotorParams,
    /// Start-up time of the algebraic observer (s).
    pub startup: f64,
    /// How the input acts between samples. For [`InputModel::ZeroOrderHold`] the log's row `k`
    /// is taken as the value output at `t[k]` and held until `t[k+1]`.
    pub input_model: InputModel,
    /// Coulomb coefficient for the finite-memory observer's friction-switch model (0: none).
    pub coulomb: f64,
    /// Velocity below which the finite-memory observer takes the motor as at rest.
    pub direction_threshold: f64,
    /// Nominal sampling step of the finite-memory observer (s): it sizes the observer's
    /// first buffers; the estimates use the samples' own times. 0: the log's nominal step
    /// ([`crate::pipeline::Pipeline`]).
    pub step: f64,
    /// The finite-memory observer's arithmetic: [`Precision::F32`] runs the single-precision
    /// core as a controller would ([`crate::single`]); only for a finite window.
    pub precision: Precision,
    /// Load-step detection ([`algobs::LoadStepObserver`]): its likelihood-ratio threshold and
    /// smallest step (rad/s^2); `None`: the plain window. Finite-memory, finite window, f64.
    pub detect_steps: Option<(f64, f64)>,
    /// The finite-memory observer (causal, finite window, f64) reports from a (re)start on
    /// once its samples span this (s), its window growing into the full one
    /// ([`FiniteMemoryConfig::with_startup`]); `None`: once they span the window.
    pub grow_from: Option<f64>,
    /// Record each estimate's velocity bound factor ([`crate::pipeline::Output::velocity_factor`];
    /// costs an `O(N)` re-sum per row on uniform windows).
    pub bounds: bool,
}

/// The arithmetic of the finite-memory observer on a log.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Precision {
    /// Double precision (the default).
    #[default]
    F64,
    /// Single precision on steps and position increments ([`algobs::FiniteMemoryF32`]).
    F32,
}

impl EstimateOptions {
    /// Options for `kind` on motor `params` with the defaults (start-up 0.05 s, smooth input).
    pub fn new(kind: EstimatorKind, params: MotorParams) -> Self {
        Self {
            kind,
            params,
            startup: AlgebraicConfig::DEFAULT_STARTUP,
            input_model: InputModel::Smooth,
            coulomb: 0.0,
            direction_threshold: 0.0,
            step: 0.0,
            precision: Precision::F64,
            detect_steps: None,
            grow_from: None,
            bounds: false,
        }
    }

    /// The streaming estimator these options describe (`step` must be set for finite memory);
    /// `Send`, so that a pipeline can move between threads (the Python observers do).
    pub fn build(&self) -> Result<Box<dyn StateEstimator + Send>, ParamError> {
        if let Some((threshold, min_step)) = self.detect_steps {
            return match self.kind {
                EstimatorKind::FiniteMemory { window }
                    if window.is_finite() && self.precision == Precision::F64 =>
                {
                    Ok(Box::new(algobs::LoadStepObserver::new(
                        self.finite_memory_config(window),
                        threshold,
                        min_step,
                    )?))
                }
                _ => Err(ParamError::Singular {
                    what: "load-step detection runs only the finite-memory observer with a finite window in f64",
                }),
            };
        }
        if self.precision == Precision::F32 {
            return match self.kind {
                EstimatorKind::FiniteMemory { window } if window.is_finite() => Ok(Box::new(
                    crate::single::F32OnSamples::new(self.finite_memory_config(window))?,
                )),
                _ => Err(ParamError::Singular {
                    what:
                        "single precision runs only the finite-memory observer with a finite window",
                }),
            };
        }
        Ok(match self.kind {
            EstimatorKind::FiniteMemory { window } if window == f64::INFINITY => {
                let mut c = algobs::GrowingWindowConfig::new(self.params);
                c = c.with_input_model(self.input_model);
                c = c.with_direction_threshold(self.direction_threshold);
                c = c.with_startup(self.startup);
                Box::new(algobs::GrowingWindowObserver::new(c)?)
            }
            EstimatorKind::FiniteMemory { window } => Box::new(FiniteMemoryObserver::new(
                self.finite_memory_config(window),
            )?),
            EstimatorKind::Algebraic => Box::new(AlgebraicObserver::new(
                AlgebraicConfig::new(self.params)
                    .with_startup(self.startup)
                    .with_input_model(self.input_model),
            )?),
            EstimatorKind::BackwardDifference => Box::new(BackwardDifference::new()),
        })
    }
}

impl EstimateOptions {
    /// Whether the estimator is the finite-memory observer with a finite window.
    fn finite_window(&self) -> bool {
        matches!(self.kind, EstimatorKind::FiniteMemory { window } if window.is_finite())
    }

    /// Set `--precision` (refused, with the reason naming the options, for an estimator other
    /// than the finite-memory one with a finite window).
    pub fn set_precision(&mut self, precision: Precision) -> Result<(), String> {
        if precision == Precision::F32 && !self.finite_window() {
            return Err(format!(
                "{} runs only the finite-memory observer with a finite {} ({} {})",
                words::choice(Opt::Precision, "f32"),
                words::name(Opt::Window),
                words::choice(Opt::Estimator, "finite-memory"),
                words::value(Opt::Window, "SECONDS")
            ));
        }
        self.precision = precision;
        Ok(())
    }

    /// Set `--detect-steps` with its `--step-threshold` and `--min-step` (refused, with the
    /// reason, outside the finite-memory observer with a finite window in f64, and for values
    /// out of range). Call after [`EstimateOptions::set_precision`].
    pub fn set_detect_steps(&mut self, threshold: f64, min_step: f64) -> Result<(), String> {
        if !self.finite_window() || self.precision == Precision::F32 {
            return Err(format!(
                "{} runs only the finite-memory observer with a finite {} in f64 ({} {} {})",
                words::name(Opt::DetectSteps),
                words::name(Opt::Window),
                words::choice(Opt::Estimator, "finite-memory"),
                words::value(Opt::Window, "SECONDS"),
                words::choice(Opt::Precision, "f64")
            ));
        }
        if !(threshold >= 1.0 && threshold.is_finite()) {
            return Err(format!(
                "{} must be a number >= 1",
                words::value(Opt::StepThreshold, Num(threshold))
            ));
        }
        if !(min_step >= 0.0 && min_step.is_finite()) {
            return Err(format!(
                "{} must be a number of rad/s^2 >= 0",
                words::value(Opt::MinStep, Num(min_step))
            ));
        }
        self.detect_steps = Some((threshold, min_step));
        Ok(())
    }

    fn finite_memory_config(&self, window: f64) -> FiniteMemoryConfig {
        let c = FiniteMemoryConfig::new(self.params, window, self.step)
            .with_input_model(self.input_model)
            .with_coulomb(self.coulomb)
            .with_direction_threshold(self.direction_threshold);
        match self.grow_from {
            Some(s) => c.with_startup(s),
            None => c,
        }
    }
}

/// A step measured from time stamps, rounded to the nanosecond (the nominal step: the first
/// interval, the same in `estimate` and `stream`).
pub fn round_step(h: f64) -> f64 {
    let r = (h * 1e9).round() / 1e9;
    if r > 0.0 {
        r
    } else {
        h
    }
}

/// The samples an estimator gets from a log: for a held input, sample `k` carries the value of
/// row `k - 1`, the one that acted over `[t[k-1], t[k])` ([`InputModel::ZeroOrderHold`]).
pub fn samples(log: &Log, input_model: InputModel) -> Vec<Sample> {
    (0..log.len())
        .map(|k| {
            // After a bad sample or a gap the held value is unknown: the sample's own is used
            // (the first sample after a restart only starts the estimator).
            let held = if k > 0 && !log.is_bad(k - 1) {
                k - 1
            } else {
                k
            };
            let v = match input_model {
                InputModel::Smooth => log.input[k],
                InputModel::ZeroOrderHold => log.input[held],
            };
            Sample::new(log.t[k], log.position[k], v)
        })
        .collect()
}

/// The header of `estimate`'s output.
pub const ESTIMATE_HEADER: &str = "t,position,input,velocity,acceleration,ready,disturbance";

/// One row of `estimate`'s output (no newline): the input values echoed exactly, the estimates
/// empty where not ready (and the disturbance empty where the estimator has none).
pub fn estimate_row(t: f64, position: f64, input: f64, e: &Estimate) -> String {
    let mut s = String::with_capacity(112);
    push_estimate_row(&mut s, t, position, input, e);
    s
}

/// [`estimate_row`] appended to `out`.
pub fn push_estimate_row(out: &mut String, t: f64, position: f64, input: f64, e: &Estimate) {
    for (k, x) in [t, position, input].into_iter().enumerate() {
        if k > 0 {
            out.push(',');
        }
        push_number(out, x);
    }
    push_estimates(out, e);
}

/// The estimate columns of [`estimate_row`] (from the comma after the echoed input on).
pub fn push_estimates(out: &mut String, e: &Estimate) {
    if e.ready {
        out.push(',');
        push_number(out, e.velocity);
        out.push(',');
        push_number(out, e.acceleration);
        out.push_str(",1,");
        if let Some(d) = e.disturbance {
            push_number(out, d);
        }
    } else {
        out.push_str(",,,0,");
    }
}

/// Write `estimate`'s output with extra columns after the standard ones (name, one text per row).
pub fn write_estimates_with(
    w: &mut dyn Write,
    log: &Log,
    estimates: &[Estimate],
    extra: &[(&str, Vec<String>)],
) -> io::Result<()> {
    let names: String = extra.iter().map(|(n, _)| format!(",{n}")).collect();
    writeln!(w, "{ESTIMATE_HEADER}{names}")?;
    for (k, e) in estimates.iter().enumerate() {
        let more: String = extra.iter().map(|(_, v)| format!(",{}", v[k])).collect();
        writeln!(
            w,
            "{}{more}",
            estimate_row(log.t[k], log.position[k], log.input[k], e)
        )?;
    }
    Ok(())
}

/// Write `estimate`'s output for a log and its estimates.
pub fn write_estimates(w: &mut dyn Write, log: &Log, estimates: &[Estimate]) -> io::Result<()> {
    writeln!(w, "{ESTIMATE_HEADER}")?;
    for (k, e) in estimates.iter().enumerate() {
        writeln!(
            w,
            "{}",
            estimate_row(log.t[k], log.position[k], log.input[k], e)
        )?;
    }
    Ok(())
}

/// Which estimator, as a user names it (the window is a separate setting).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Estimator {
    /// The sliding-window (finite-memory) observer; `window = inf` is the growing window.
    FiniteMemory,
    /// The paper's algebraic observer.
    Algebraic,
    /// The backward difference.
    BackwardDifference,
}

/// The estimator settings as given by a user (the CLI's flags, a binding's keywords), checked
/// and turned into [`EstimateOptions`] by [`EstimatorSpec::options`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EstimatorSpec {
    /// Which estimator.
    pub estimator: Estimator,
    /// Model input gain A (`None` with an identification).
    pub a: Option<f64>,
    /// Model viscous coefficient B.
    pub b: Option<f64>,
    /// Window of the finite-memory observer (s), `inf` for the growing window.
    pub window: f64,
    /// Coulomb coefficient of the finite-memory observer's friction-switch model.
    pub mu: f64,
    /// Velocity below which the finite-memory observer takes the motor as at rest.
    pub direction_threshold: f64,
    /// Start-up time of the algebraic observer (s).
    pub startup: f64,
    /// For the finite-memory observer with a finite window: report from this span on, the
    /// window growing into the full one ([`EstimateOptions::grow_from`]).
    pub grow_from: Option<f64>,
}

/// Why an [`EstimatorSpec`] is refused (the options in the front end's words).
#[derive(Debug, thiserror::Error)]
pub enum SpecError {
    /// Neither a model nor an identification.
    #[error(
        "give the model with {} and {}, or {} to identify it from the log",
        words::name(Opt::A),
        words::name(Opt::B),
        words::name(Opt::Identify)
    )]
    NoModel,
    /// A or B out of range.
    #[error("invalid model parameters: {0}")]
    Params(ParamError),
    /// A bad start-up time.
    #[error("{} must be a finite number of seconds >= 0", words::value(Opt::Startup, Num(*_0)))]
    Startup(f64),
    /// A bad window.
    #[error("{} must be a number of seconds > 0, or inf for the growing window", words::value(Opt::Window, Num(*_0)))]
    Window(f64),
    /// A bad friction setting.
    #[error("{} and {} must be finite and >= 0", words::value(Opt::Mu, Num(*_0)), words::value(Opt::DirectionThreshold, Num(*_1)))]
    Friction(f64, f64),
}

impl EstimatorSpec {
    /// The window when the estimator is the finite-memory one.
    pub fn finite_memory_window(&self) -> Option<f64> {
        (self.estimator == Estimator::FiniteMemory).then_some(self.window)
    }

    /// Checked options for `input_model`; with an identification its A, B and Coulomb
    /// coefficient (negative taken as 0) replace `a`, `b` and `mu`.
    pub fn options(
        &self,
        input_model: InputModel,
        id: Option<&Identification>,
    ) -> Result<EstimateOptions, SpecError> {
        let (a, b, mu) = match id {
            Some(id) => (id.a, id.b, id.coulomb.unwrap_or(0.0).max(0.0)),
            None => match (self.a, self.b) {
                (Some(a), Some(b)) => (a, b, self.mu),
                _ => return Err(SpecError::NoModel),
            },
        };
        let params = MotorParams::new(a, b, 0.0).map_err(SpecError::Params)?;
        if !(self.startup.is_finite() && self.startup >= 0.0) {
            return Err(SpecError::Startup(self.startup));
        }
        if self.window.is_nan() || self.window <= 0.0 {
            return Err(SpecError::Window(self.window));
        }
        let finite_non_negative = |x: f64| x.is_finite() && x >= 0.0;
        if !finite_non_negative(mu) || !finite_non_negative(self.direction_threshold) {
            return Err(SpecError::Friction(mu, self.direction_threshold));
        }
        let kind = match self.estimator {
            Estimator::FiniteMemory => EstimatorKind::FiniteMemory {
                window: self.window,
            },
            Estimator::Algebraic => EstimatorKind::Algebraic,
            Estimator::BackwardDifference => EstimatorKind::BackwardDifference,
        };
        let mut options = EstimateOptions::new(kind, params);
        options.startup = self.startup;
        if let Some(g) = self.grow_from {
            if !(g.is_finite() && g >= 0.0) {
                return Err(SpecError::Startup(g));
            }
            options.grow_from = Some(g);
        }
        options.coulomb = mu;
        options.direction_threshold = self.direction_threshold;
        options.input_model = input_model;
        Ok(options)
    }
}

/// The friction of an identified model at each estimate's direction (`None` where the estimate
/// is not ready): `mu sign(velocity) + offset`, or the inseparable `coulomb + offset` alone.
pub fn identified_friction(id: &Identification, estimates: &[Estimate]) -> Vec<Option<f64>> {
    let (mu, c) = match (id.coulomb, id.offset, id.coulomb_plus_offset) {
        (Some(mu), Some(c), _) => (mu, c),
        (_, _, Some(k)) => (0.0, k),
        _ => (0.0, 0.0),
    };
    let sign = |v: f64| {
        if v > 0.0 {
            1.0
        } else if v < 0.0 {
            -1.0
        } else {
            0.0
        }
    };
    estimates
        .iter()
        .map(|e| e.ready.then(|| mu * sign(e.velocity) + c))
        .collect()
}

/// A finite window longer than the log.
#[derive(Debug, thiserror::Error)]
#[error("{} s is longer than {}", words::value(Opt::Window, Num(*window)), if *two_sided {
    format!("twice the log's span of {} s, the longest window {} can use (each row's window then covers the whole log): use {} <= {}", Num(*span), words::name(Opt::TwoSided), words::name(Opt::Window), Num(2.0 * span))
} else {
    format!("the log ({} s): use a shorter {}", Num(*span), words::name(Opt::Window))
})]
pub struct WindowTooLong {
    /// The window (s).
    pub window: f64,
    /// The log's span (s).
    pub span: f64,
    /// For the two-sided estimate, whose window may be up to twice the log's span.
    pub two_sided: bool,
}

impl WindowTooLong {
    /// Refuse a finite `window` longer than the log's `span` (twice it for the two-sided
    /// estimate); an infinite window always fits.
    pub fn check(window: f64, span: f64, two_sided: bool) -> Result<(), Self> {
        let limit = if two_sided { 2.0 * span } else { span };
        if window.is_finite() && window > limit {
            return Err(Self {
                window,
                span,
                two_sided,
            });
        }
        Ok(())
    }
}

/// Refuse a finite window longer than the log's span (its stamps' difference times the time
/// scale; twice that with `two_sided`, see [`WindowTooLong::check`]); `None` always fits.
pub fn check_window(
    window: Option<f64>,
    log: &Log,
    time_scale: Option<f64>,
    two_sided: bool,
) -> Result<(), WindowTooLong> {
    if let Some(w) = window {
        let span = log.stamp(log.len() - 1).since(&log.stamp(0)) * time_scale.unwrap_or(1.0);
        WindowTooLong::check(w, span, two_sided)?;
    }
    Ok(())
}
