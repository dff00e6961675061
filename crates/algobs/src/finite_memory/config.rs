//! The configuration of the finite-memory observers (no allocation: the no-heap
//! [`super::WindowObserver`] takes it too).

use crate::estimator::InputModel;
use crate::params::{in_range, non_negative, positive, MotorParams, ParamError};

/// Configuration of a [`crate::FiniteMemoryObserver`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FiniteMemoryConfig {
    /// The motor model (`A`, `B`).
    pub params: MotorParams,
    /// Window length `T` (s), at least 3 nominal steps: the causal observer's window is the
    /// time span `[t_k - T, t_k]`.
    pub window: f64,
    /// Nominal sampling step `h` (s). The causal observer (`lag = 0`) runs on the samples' own
    /// times, whatever the steps; `step` only sizes its buffers ([`Self::capacity`]). The
    /// uniform kernels ([`crate::FiniteMemoryKernels`]: the bound of a uniform grid, the batch path,
    /// the centred smoother) are for this step.
    pub step: f64,
    /// How the input acts between samples.
    pub input_model: InputModel,
    /// Coulomb coefficient `mu` of the friction-switch model (0: no switch model).
    pub coulomb: f64,
    /// Velocity magnitude below which the direction is taken as 0 (standstill).
    pub direction_threshold: f64,
    /// Samples between the window's end and the time the estimate is for: 0 for the causal
    /// observer (the estimate is for the newest sample), `n/2` for a centred smoother whose
    /// estimate is for the middle of the window (delayed by `lag` samples, lower variance; for
    /// logs, not loops). Exactness holds for any lag.
    pub lag: usize,
    /// Most samples the causal observer's window holds; 0: [`Self::capacity`]'s default,
    /// `2 N + 8` with `N` the samples of a uniform window (room for steps down to half the
    /// nominal one). When more samples arrive within one span, the oldest leave early.
    pub max_samples: usize,
}

impl FiniteMemoryConfig {
    /// A configuration without friction-switch model, smooth input.
    pub fn new(params: MotorParams, window: f64, step: f64) -> Self {
        Self {
            params,
            window,
            step,
            input_model: InputModel::Smooth,
            coulomb: 0.0,
            direction_threshold: 0.0,
            lag: 0,
            max_samples: 0,
        }
    }

    /// The causal observer's ring size: [`Self::max_samples`], or `2 N + 8` when it is 0.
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
        positive("window", self.window)?;
        positive("step", self.step)?;
        non_negative("Coulomb coefficient of the switch model", self.coulomb)?;
        non_negative("direction threshold", self.direction_threshold)?;
        // (Samples in a uniform window at the nominal step: round(T/h) + 1.)
        let n = self.window / self.step;
        in_range(
            "window/step (the nominal steps in a window: it holds window/step + 1 samples)",
            n,
            3.0,
            1e7,
        )?;
        in_range(
            "lag (samples between the window's end and the estimate)",
            self.lag as f64,
            0.0,
            self.samples() as f64 - 1.0,
        )?;
        Ok(())
    }
}
