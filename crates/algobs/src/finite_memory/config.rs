//! The configuration of the finite-memory observers (no allocation: the no-heap
//! [`super::WindowObserver`] takes it too).

use crate::estimator::InputModel;
use crate::params::{in_range, non_negative, positive, MotorParams, ParamError};

/// Configuration of a [`crate::FiniteMemoryObserver`] (and of a [`super::WindowObserver`]):
/// built with [`FiniteMemoryConfig::new`] and the `with_*` methods, checked by the observer's
/// `new` (or [`FiniteMemoryConfig::validate`]).
///
/// ```
/// use algobs::{FiniteMemoryConfig, InputModel, MotorParams};
/// let config = FiniteMemoryConfig::new(MotorParams::PAPER, 0.1, 1e-3)
///     .with_input_model(InputModel::ZeroOrderHold)
///     .with_friction_switch(true)
///     .with_direction_threshold(0.05);
/// assert_eq!(config.coulomb(), 2.0); // the model's mu
/// assert!(config.validate().is_ok());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FiniteMemoryConfig {
    params: MotorParams,
    window: f64,
    step: f64,
    input_model: InputModel,
    friction_switch: bool,
    direction_threshold: f64,
    lag: usize,
    max_samples: usize,
    startup: Option<f64>,
}

impl FiniteMemoryConfig {
    /// Window length `T` (s) and nominal step `h` (s) for the motor `params`; smooth input, no
    /// friction-switch model, direction threshold 0, causal (lag 0), default capacity.
    pub fn new(params: MotorParams, window: f64, step: f64) -> Self {
        Self {
            params,
            window,
            step,
            input_model: InputModel::Smooth,
            friction_switch: false,
            direction_threshold: 0.0,
            lag: 0,
            max_samples: 0,
            startup: None,
        }
    }

    /// How the input acts between samples ([`InputModel`]).
    pub fn with_input_model(mut self, input_model: InputModel) -> Self {
        self.input_model = input_model;
        self
    }

    /// Model the Coulomb friction's switch at reversals, with the model's `mu`
    /// ([`MotorParams::mu`]; its one home): each sample's input is shifted by `-(mu/A) s`,
    /// `s` the latest estimated direction. Off by default (the friction is then part of the
    /// constant disturbance, biased for a window after each reversal).
    pub fn with_friction_switch(mut self, on: bool) -> Self {
        self.friction_switch = on;
        self
    }

    /// The friction-switch model with the Coulomb coefficient `mu` (`>= 0`; it becomes the
    /// model's `mu`, checked by the observer's `new`), on when `mu > 0`: shorthand for
    /// [`MotorParams::with_mu`] and [`Self::with_friction_switch`].
    pub fn with_coulomb(mut self, mu: f64) -> Self {
        self.params = self.params.with_mu_unchecked(mu);
        self.friction_switch = mu > 0.0;
        self
    }

    /// Velocity magnitude below which the direction is taken as 0 (standstill), `>= 0`.
    pub fn with_direction_threshold(mut self, threshold: f64) -> Self {
        self.direction_threshold = threshold;
        self
    }

    /// Samples between the window's end and the time the estimate is for: 0 for the causal
    /// observer (the estimate is for the newest sample), `n/2` for a centred smoother whose
    /// estimate is for the middle of the window (delayed by `lag` samples, lower variance; for
    /// logs, not loops; uniform grid only). Exactness holds for any lag.
    pub fn with_lag(mut self, lag: usize) -> Self {
        self.lag = lag;
        self
    }

    /// Most samples the causal [`crate::FiniteMemoryObserver`]'s ring grows to (0: the
    /// default, [`crate::finite_memory::MAX_SLOTS`]); a window that would need more gives no
    /// estimate. (A [`super::WindowObserver`]'s ring is the storage it is given.)
    pub fn with_max_samples(mut self, max_samples: usize) -> Self {
        self.max_samples = max_samples;
        self
    }

    /// Report from a (re)start on once the samples span `startup` (s, `>= 0`) instead of the
    /// whole window: until they span the window the estimate is that of the window that
    /// exists (all samples since the start, the same regression: exact, of minimum variance
    /// for those samples, its larger bound reported), which then grows into the window. The
    /// causal observers; a `startup` beyond the window is the window.
    pub fn with_startup(mut self, startup: f64) -> Self {
        self.startup = Some(startup);
        self
    }

    /// The span of samples from which the causal observer reports: the window, or
    /// [`Self::with_startup`]'s if shorter.
    pub fn startup(&self) -> f64 {
        match self.startup {
            Some(s) if s < self.window => s,
            _ => self.window,
        }
    }

    /// The motor model.
    pub fn params(&self) -> MotorParams {
        self.params
    }

    /// Window length `T` (s): the causal observer's window is the time span `[t_k - T, t_k]`.
    pub fn window(&self) -> f64 {
        self.window
    }

    /// Nominal sampling step `h` (s). The causal observer (`lag = 0`) runs on the samples' own
    /// times, whatever the steps; `step` only sizes its first buffers ([`Self::capacity`]). The
    /// uniform kernels ([`crate::FiniteMemoryKernels`]: the bound of a uniform grid, the batch
    /// path, the centred smoother, the uniform fast path) are for this step.
    pub fn step(&self) -> f64 {
        self.step
    }

    /// How the input acts between samples.
    pub fn input_model(&self) -> InputModel {
        self.input_model
    }

    /// Whether the friction-switch model is on.
    pub fn friction_switch(&self) -> bool {
        self.friction_switch
    }

    /// The switch model's Coulomb coefficient: the model's `mu` when the switch is on, else 0.
    pub fn coulomb(&self) -> f64 {
        if self.friction_switch {
            self.params.mu()
        } else {
            0.0
        }
    }

    /// The direction threshold.
    pub fn direction_threshold(&self) -> f64 {
        self.direction_threshold
    }

    /// The lag (samples).
    pub fn lag(&self) -> usize {
        self.lag
    }

    /// The capacity asked for (0: the default).
    pub fn max_samples(&self) -> usize {
        self.max_samples
    }

    /// A ring size for the causal observer that holds any steps down to half the nominal one:
    /// [`Self::max_samples`], or `2 N + 8` when it is 0. A [`super::WindowObserver`] on a ring
    /// of this length reports no estimate where the steps come denser (the windows that would
    /// miss a sample); [`crate::FiniteMemoryObserver`] starts with it (at most
    /// [`crate::finite_memory::INITIAL_SLOTS`]) and grows its ring as the samples demand.
    pub fn capacity(&self) -> usize {
        if self.max_samples > 0 {
            self.max_samples
        } else {
            2 * self.samples() + 8
        }
    }

    /// Number of samples in a window, `round(T/h) + 1`.
    pub fn samples(&self) -> usize {
        libm::round(self.window / self.step) as usize + 1
    }

    /// Check the configuration.
    pub fn validate(&self) -> Result<(), ParamError> {
        MotorParams::new(self.params.a(), self.params.b(), self.params.mu())?;
        positive("window", self.window)?;
        positive("step", self.step)?;
        non_negative("direction threshold", self.direction_threshold)?;
        if let Some(startup) = self.startup {
            non_negative("start-up span", startup)?;
        }
        // (Samples in a uniform window at the nominal step: round(T/h) + 1.)
        let n = self.window / self.step;
        in_range(
            "window/step (the nominal steps in a window: it holds window/step + 1 samples)",
            n,
            3.0,
            1e7,
        )?;
        if self.max_samples != 0 {
            in_range(
                "max_samples (most samples a window holds; 0 for the default)",
                self.max_samples as f64,
                (super::MIN_SAMPLES + 1) as f64,
                1e12,
            )?;
        }
        in_range(
            "lag (samples between the window's end and the estimate)",
            self.lag as f64,
            0.0,
            self.samples() as f64 - 1.0,
        )?;
        Ok(())
    }
}
