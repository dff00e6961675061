//! The streaming estimator interface: one sample of position and input in, one estimate out.

/// How the input behaves between two samples: one meaning for every estimator.
///
/// A [`Sample`]'s `input` at `t_k` is
/// - [`InputModel::Smooth`]: the value at `t_k` of a smooth signal (a logged analogue input, a
///   simulation's input). Each estimator interpolates between samples to its own order: the
///   paper's observer integrates the cubic through the last four samples (its quadrature), the
///   model-based observers (finite memory, growing window) the straight line between two,
///   for which their sampled model is exact. The acceleration at `t_k` is the model's, with
///   the input's value at `t_k`.
/// - [`InputModel::ZeroOrderHold`]: a piecewise-constant input, as a digital controller's
///   output through a zero-order hold, and the sample's `input` is the value that was held
///   over the interval *ending* at that sample, `(t_(k-1), t_k]`: what a control loop knows
///   when it samples at `t_k`, before it computes its next output. The acceleration reported
///   at `t_k` is the one just *before* `t_k`, under that input. The first sample's input is
///   not used. A log whose row `k` holds the output computed at `t_k` and held until `t_(k+1)`
///   (what a controller writes) is shifted by one row to this convention: the user-path
///   library's pipeline does it for `--input-model hold`, so there row `k`'s reported
///   acceleration is the one under row `k - 1`'s command.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum InputModel {
    /// A smooth input sampled at the sample times.
    #[default]
    Smooth,
    /// A held input; a sample carries the value held over the interval ending at it.
    ZeroOrderHold,
}

/// One value for each of the three estimates (a bound, a kernel, an output array).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PerOutput<T> {
    /// For the velocity `theta'`.
    pub velocity: T,
    /// For the acceleration `theta''`.
    pub acceleration: T,
    /// For the disturbance `Gamma`.
    pub disturbance: T,
}

impl<T> PerOutput<T> {
    /// From the three values in the order velocity, acceleration, disturbance.
    pub fn from_array([velocity, acceleration, disturbance]: [T; 3]) -> Self {
        Self {
            velocity,
            acceleration,
            disturbance,
        }
    }

    /// Apply `f` to each value.
    pub fn map<U>(self, mut f: impl FnMut(T) -> U) -> PerOutput<U> {
        PerOutput {
            velocity: f(self.velocity),
            acceleration: f(self.acceleration),
            disturbance: f(self.disturbance),
        }
    }
}

/// One measurement: time, measured position and input voltage.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Sample {
    /// Time of the sample in seconds. Must increase strictly from one sample to the next.
    pub t: f64,
    /// Measured position `theta` (rad, or whatever length unit the model uses).
    pub position: f64,
    /// Input `V` at time `t` (volts). How the input behaves between samples is a property of
    /// the estimator's configuration (see [`InputModel`]).
    pub input: f64,
}

impl Sample {
    /// A sample from its three values.
    pub const fn new(t: f64, position: f64, input: f64) -> Self {
        Self { t, position, input }
    }

    /// True when all three values are finite.
    pub fn is_finite(&self) -> bool {
        self.t.is_finite() && self.position.is_finite() && self.input.is_finite()
    }
}

/// What an estimator reports after a sample.
///
/// When `ready` is false the estimator has no estimate yet (start-up, or the sample was
/// rejected) and `velocity` and `acceleration` are `0.0`; they are never NaN or infinite.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Estimate {
    /// Estimated velocity `theta'`.
    pub velocity: f64,
    /// Estimated acceleration `theta''`.
    pub acceleration: f64,
    /// Estimated disturbance `Gamma` (friction and offset, in the units of `theta''`), when the
    /// estimator estimates it.
    pub disturbance: Option<f64>,
    /// Whether `velocity` and `acceleration` are estimates.
    pub ready: bool,
}

impl Estimate {
    /// The "no estimate" value: zeros, not ready.
    pub const NOT_READY: Estimate = Estimate {
        velocity: 0.0,
        acceleration: 0.0,
        disturbance: None,
        ready: false,
    };

    /// A ready estimate, or [`Estimate::NOT_READY`] when either value is not finite.
    pub fn ready(velocity: f64, acceleration: f64) -> Self {
        if velocity.is_finite() && acceleration.is_finite() {
            Estimate {
                velocity,
                acceleration,
                disturbance: None,
                ready: true,
            }
        } else {
            Estimate::NOT_READY
        }
    }

    /// The same estimate with a disturbance estimate (dropped if not finite).
    pub fn with_disturbance(mut self, disturbance: f64) -> Self {
        if self.ready && disturbance.is_finite() {
            self.disturbance = Some(disturbance);
        }
        self
    }

    /// `Some((velocity, acceleration))` when ready.
    pub fn state(&self) -> Option<(f64, f64)> {
        self.ready.then_some((self.velocity, self.acceleration))
    }
}

/// A causal streaming estimator of velocity and acceleration.
///
/// Implementations allocate nothing in [`update`](StateEstimator::update) and never return a
/// non-finite number. A sample that is not finite, or whose time does not increase, is
/// rejected: the estimator's state is left as it was and the result is not ready.
pub trait StateEstimator {
    /// Feed one sample, get the estimate at that sample's time.
    fn update(&mut self, sample: Sample) -> Estimate;

    /// Forget everything: the next sample starts a new estimation.
    fn reset(&mut self);

    /// For the latest estimate, the standard deviations of velocity, acceleration and
    /// disturbance per unit of white position noise (the Cramer-Rao bound it attains), where
    /// the estimator knows them; `None` otherwise (the default).
    fn bound_factors(&self) -> Option<PerOutput<f64>> {
        None
    }

    /// Run [`update`](StateEstimator::update) over a slice; `out` gets one estimate per sample
    /// (extra entries of `out` are left untouched; extra samples are not processed).
    fn block(&mut self, samples: &[Sample], out: &mut [Estimate]) {
        for (s, o) in samples.iter().zip(out.iter_mut()) {
            *o = self.update(*s);
        }
    }
}
