//! The uniform fast path of the causal observer: where the window is a uniform grid at the
//! nominal step, the precomputed kernels' sliding form serves (see `window.rs`).

use super::sums::Outputs;

/// The uniform-grid fast path: the kernels' sliding form at the nominal step, its state,
/// that step and the kernels' sample count.
#[cfg(feature = "alloc")]
#[derive(Clone, Debug)]
pub(crate) struct Uniform {
    kernels: super::sliding::SlidingKernels,
    state: super::sliding::SlidingState,
    step: f64,
    samples: usize,
    /// `(samples - 1) step`: the span of a uniform window.
    span: f64,
}

#[cfg(feature = "alloc")]
impl Uniform {
    /// The fast path for windows of `samples` samples at `step`, from the kernels' sliding
    /// form.
    pub(crate) fn new(kernels: super::sliding::SlidingKernels, step: f64, samples: usize) -> Self {
        Self {
            kernels,
            state: super::sliding::SlidingState::default(),
            step,
            samples,
            span: (samples - 1) as f64 * step,
        }
    }

    pub(super) fn step(&self) -> f64 {
        self.step
    }

    pub(super) fn samples(&self) -> usize {
        self.samples
    }

    /// Whether a window from `oldest` to `newest` spans the kernels' span to `5e-8` of it
    /// (plus the resolution of the stamps as they came, `8 eps magnitude`, `magnitude` the size
    /// of the absolute time). Rounded stamps pass, even summed in f64 (`t += h` runs fast or
    /// slow by up to half an ulp per step: 3e-8 of a 1 ms step at `t = 4e5 s`); a clock off
    /// by a constant fraction `delta` of the step passes only for `delta <= 5e-8`, which moves
    /// the kernels' velocity by about `delta` of itself; beyond, the exact general path serves.
    pub(super) fn spans(&self, oldest: f64, newest: f64, magnitude: f64) -> bool {
        (newest - oldest - self.span).abs() <= 5e-8 * self.span + 8.0 * f64::EPSILON * magnitude
    }

    pub(super) fn reset(&mut self) {
        self.state.reset();
    }

    #[inline(always)]
    pub(super) fn update(&mut self, y: f64, u: f64, leaving: (f64, f64)) -> Option<Outputs> {
        self.state.update(&self.kernels, y, u, leaving)
    }
}

/// Without `alloc` there are no precomputed kernels, and so no fast path.
#[cfg(not(feature = "alloc"))]
#[derive(Clone, Debug)]
pub(crate) enum Uniform {}

#[cfg(not(feature = "alloc"))]
impl Uniform {
    pub(super) fn step(&self) -> f64 {
        match *self {}
    }

    pub(super) fn samples(&self) -> usize {
        match *self {}
    }

    pub(super) fn spans(&self, _: f64, _: f64, _: f64) -> bool {
        match *self {}
    }

    pub(super) fn reset(&mut self) {
        match *self {}
    }

    pub(super) fn update(&mut self, _: f64, _: f64, _: (f64, f64)) -> Option<Outputs> {
        match *self {}
    }
}
