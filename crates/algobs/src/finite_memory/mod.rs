//! A finite-memory (sliding-window) algebraic observer: exact on the samples' own times,
//! minimum variance.
//!
//! Files: `config.rs` ([`FiniteMemoryConfig`]), `window.rs` (the causal estimate on real time
//! stamps, its derivation, and [`WindowObserver`] on caller-provided storage: no heap),
//! `kernels.rs` ([`FiniteMemoryKernels`], the uniform grid's FIR below), `sliding.rs` (their
//! exact O(1) sliding form and the batch path), `observer.rs` ([`FiniteMemoryObserver`]: a
//! window observer on its own storage, the uniform fast path, the centred smoother),
//! `single.rs` ([`FiniteMemoryF32`]: the causal estimate in `f32` for a microcontroller, on
//! steps and position increments).
//!
//! ## Model inside a window
//! Over a window of `N = n + 1` samples `t_j = t_0 + j h` (`tau_j = j h`, `T = n h`), with the
//! input known and a constant disturbance `Gamma`, every sampled trajectory of
//! `theta'' + B theta' + Gamma = A u` is exactly
//!
//! ```text
//! theta_j = c0 + c1 tau_j phi1(-B tau_j) - Gamma tau_j^2 phi2(-B tau_j) + (L u)_j
//! ```
//!
//! with `c0 = theta(t_0)`, `c1 = theta'(t_0)`, `phi1(-x) = (1 - e^-x)/x`,
//! `phi2(-x) = (x - 1 + e^-x)/x^2` (so `tau phi1(-B tau) = (1 - e^(-B tau))/B` and
//! `tau^2 phi2(-B tau) = r(tau) = tau/B - (1 - e^(-B tau))/B^2` of the design notes, both well
//! defined at `B = 0`), and `L` the zero-state response of the *sampled* model to the window's
//! inputs, computed exactly for the input's behaviour between samples ([`crate::InputModel`]):
//! with `x = B h`, `Phi = [[1, h phi1(-x)], [0, e^-x]]`, `G0 = A h [h phi2(-x), phi1(-x)]`,
//! `G1 = A h [h phi3(-x), phi2(-x)]`,
//! - zero-order hold (the sample's input acted over the interval ending at it):
//!   `s_(j+1) = Phi s_j + G0 u_(j+1)`;
//! - smooth input (linear between samples, first-order hold):
//!   `s_(j+1) = Phi s_j + (G0 - G1) u_j + G1 u_(j+1)`.
//!
//! So `y = X beta + L u + noise` with `beta = (c0, c1, Gamma)`.
//!
//! ## Estimator
//! Velocity, acceleration and disturbance at the window's end are `q = g' beta + l' u`
//! (velocity: `g = (0, e^-BT, -T phi1(-BT))`, `l` the zero-state velocity; acceleration:
//! `theta'' = A u_n - B theta' - Gamma`; disturbance: `g = (0, 0, 1)`). Every linear estimator
//! that is exact for all `beta` (the annihilation principle of the paper, over a moving window)
//! is `q = k'(y - L u) + l'u` with `X'k = g`; the one of least variance under white position noise
//! is the Gauss-Markov choice `k = X (X'X)^-1 g`, with variance `sigma^2 g'(X'X)^-1 g`, which for
//! Gaussian noise is the Cramer-Rao bound of the window ([`FiniteMemoryKernels::bound`]). It is
//! two FIR kernels per output: `k` on the positions and `m = l - L'k` on the inputs, computed once
//! (in `O(N)`, with the adjoint recursion of the sampled model for `L'k`). References:
//! Fliess & Sira-Ramirez (ESAIM COCV 2003) for the annihilation; Shmaliy (IEEE TSP 2009) for
//! unbiased finite-memory estimators.
//!
//! ## The causal observer on real time stamps
//! The kernels above are those of a uniform grid. The causal observer (`lag = 0`) computes the
//! same estimate on the samples' own times instead, whatever the steps (jitter, rounded
//! stamps, dropped samples, gaps): the window is the span `[t_k - T, t_k]`, the model is the
//! same regression, and its nine sums slide in O(1) per sample (amortised, by a queue, where
//! the window is long against the motor's time constant); the derivation is in the module
//! docs of `window.rs` beside this file. On a uniform grid it equals the
//! kernels' FIR to rounding. The centred smoother (`lag > 0`) runs the kernels' direct FIR and
//! needs a uniform grid: it restarts where a step is more than 10 % off `step`.
//!
//! ## Floating point
//! `k` sums to zero (`1'k = g_0 = 0`), so the newest position is subtracted before the dot
//! product of the direct FIR; the causal observer takes positions relative to the first one
//! since its (re)start and to each accumulator's first: a constant added to `theta` (an
//! encoder offset, or hours of turning one way) leaves the estimate unchanged in floating
//! point as well.
//!
//! ## Friction reversals and standstill
//! With [`FiniteMemoryConfig::coulomb`] set (`mu > 0`), the Coulomb friction `mu sign(theta')`
//! is moved into the input: each sample's input is stored as `u - (mu/A) s`, with `s` the
//! direction of the latest velocity estimate (`+1`, `-1`, or `0` when its magnitude is below
//! [`FiniteMemoryConfig::direction_threshold`]). The remaining `Gamma` is then the offset
//! (plus any error in `mu`), which is constant across a reversal, and the window stays exact
//! through it. At standstill (`s = 0`) the static friction is whatever balances the drive; it
//! is constant while the input is, and is then absorbed by `Gamma`. Without `coulomb`, a window
//! that straddles a reversal is biased until the reversal has left it (one window).
//!
//! ## Validity
//! The causal observer accepts any increasing times; what to do with a gap is the caller's
//! decision (`reset` restarts). A start, a restart, and a step longer than the window report
//! nothing until the samples span the window again.

mod config;
mod engine;
#[cfg(feature = "alloc")]
mod kernels;
#[cfg(feature = "alloc")]
mod observer;
mod psi;
mod single;
#[cfg(feature = "alloc")]
pub(crate) mod sliding;
#[cfg(feature = "alloc")]
mod steps;
mod sums;
#[cfg(test)]
mod test_motor;
#[cfg(feature = "alloc")]
mod two_sided;
#[cfg(feature = "alloc")]
mod two_sided_lag;
mod uniform;
mod window;

pub use config::FiniteMemoryConfig;
#[cfg(feature = "alloc")]
pub use kernels::FiniteMemoryKernels;
#[cfg(feature = "alloc")]
pub use observer::{FiniteMemoryObserver, INITIAL_SLOTS, KERNEL_SAMPLES, MAX_SLOTS};
pub use single::{check_config_f32, FiniteMemoryF32, SlotF32, F32_MAX_BT};
#[cfg(feature = "alloc")]
pub use steps::{LoadStepObserver, CONFIRM, DEFAULT_STEP_THRESHOLD, MIN_AFTER};
pub use sums::{WindowSlot, MIN_SAMPLES};
#[cfg(feature = "alloc")]
pub use two_sided::{two_sided, two_sided_refined, TwoSidedEstimate};
#[cfg(feature = "alloc")]
pub use two_sided_lag::TwoSidedLag;
pub use window::{direction_of, WindowObserver};
