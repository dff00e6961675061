//! # algobs: algebraic state estimation for DC motors
//!
//! ```
//! use algobs::{FiniteMemoryConfig, FiniteMemoryObserver, MotorParams, Sample, StateEstimator};
//!
//! // The paper's motor: theta'' + B theta' + mu sign(theta') = A V.
//! let params = MotorParams::new(61.14, 15.14, 2.0)?;
//! // A 0.1 s window; the nominal step (1 ms) only sizes the buffers: any steps are exact.
//! let mut observer = FiniteMemoryObserver::new(FiniteMemoryConfig::new(params, 0.1, 1e-3))?;
//! // Turning at 2 rad/s against the friction: V = (B 2 + mu)/A holds the speed. The log's
//! // time stamps are uneven (a jittered clock).
//! let volts = (15.14 * 2.0 + 2.0) / 61.14;
//! let mut t = 0.0;
//! for k in 0..300 {
//!     t += 1e-3 * (1.0 + 0.2 * ((k * 37 % 11) as f64 / 10.0 - 0.5));
//!     let estimate = observer.update(Sample::new(t, 5.0 + 2.0 * t, volts));
//!     if let Some((velocity, acceleration)) = estimate.state() {
//!         assert!((velocity - 2.0).abs() < 1e-9 && acceleration.abs() < 1e-6);
//!         // The friction (and any offset), in acceleration units:
//!         assert!((estimate.disturbance.unwrap() - 2.0).abs() < 1e-6);
//!     }
//! }
//! # Ok::<(), algobs::ParamError>(())
//! ```
//!
//! A DC motor driven by a current-controlled servo amplifier obeys
//!
//! ```text
//! theta'' + B theta' + Gamma = A V
//! ```
//!
//! (paper eq. 4; `A = k/(n J)`, `B = nu/J`, `Gamma = mu sign(theta')` the Coulomb friction).
//! Only the position `theta` and the input voltage `V` are measured. This crate holds what a
//! user embeds in a control loop:
//!
//! - [`MotorParams`]: the normalised model, from physical or normalised values, validated;
//! - [`StateEstimator`]: one small streaming trait, one [`Sample`] in, one [`Estimate`] out;
//! - [`AlgebraicObserver`]: the paper's algebraic velocity and acceleration observer
//!   (eqs. 13 and 15 in the corrected form of ERRATA, run as the real-time integrator chain);
//! - [`BackwardDifference`]: the paper's baseline (Simulink's Derivative block, once and twice);
//! - [`FiniteMemoryObserver`] (feature `alloc`, on with `std`): the sliding-window observer
//!   that is exact on the samples' own time stamps (uneven steps, dropped samples) and of
//!   minimum variance there, with a friction-switch model for reversals; [`WindowObserver`] is
//!   the same estimate on a ring the caller provides ([`WindowSlot`]s), with no heap at all;
//!   [`FiniteMemoryF32`] is it in single precision for a microcontroller's FPU, on steps and
//!   position increments ([`WrappingCounter`] for encoder and timer registers);
//! - [`GrowingWindowObserver`]: the window that never closes (all data since the last
//!   reversal), at the Cramer-Rao bound of all that data;
//! - [`finite_memory::two_sided`] (feature `alloc`): the same exact regression on a window
//!   centred at each sample of a recorded log, and [`finite_memory::TwoSidedLag`], the same
//!   numbers as a stream a fixed lag behind it;
//! - [`finite_memory::LoadStepObserver`]: the window with a load-step detector;
//! - [`CoulombEstimator`] (eq. 21) and [`PdController`] (eqs. 22-27);
//! - [`StepModel`]: the exact sampled model of one step, which every model-based estimator
//!   here shares (and a Kalman filter could use).
//!
//! The crate is `#![no_std]` without its default `std` feature and uses [`libm`] for the few
//! transcendental functions it needs. Nothing allocates per sample; only the finite-memory
//! observer allocates, once, at construction (feature `alloc`).
#![no_std]
#![forbid(unsafe_code)]

// The README's Rust snippets are doctests too.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
struct ReadmeDoctests;

#[cfg(feature = "std")]
extern crate std;

#[cfg(feature = "alloc")]
extern crate alloc;

pub mod algebraic;
pub mod backward_difference;
pub mod control;
pub mod counter;
pub mod estimator;
pub mod finite_memory;
pub mod friction;
pub mod growing_window;
pub mod linalg;
pub mod params;
mod phi;
mod quadrature;

pub use algebraic::{AlgebraicConfig, AlgebraicObserver};
pub use backward_difference::BackwardDifference;
pub use control::{PdConfig, PdController};
pub use counter::WrappingCounter;
pub use estimator::{Estimate, InputModel, PerOutput, Sample, StateEstimator};
pub use finite_memory::{FiniteMemoryConfig, FiniteMemoryF32, SlotF32, WindowObserver, WindowSlot};
#[cfg(feature = "alloc")]
pub use finite_memory::{FiniteMemoryKernels, FiniteMemoryObserver, LoadStepObserver};
pub use friction::{CoulombEstimate, CoulombEstimator};
pub use growing_window::{GrowingWindowConfig, GrowingWindowObserver};
pub use params::{MotorParams, ParamError};
pub use phi::StepModel;
