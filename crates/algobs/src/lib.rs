//! # algobs: algebraic state estimation for DC motors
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
//! - `FiniteMemoryObserver` (feature `alloc`, on with `std`): the sliding-window observer that is
//!   exact on the samples' own time stamps (uneven steps, dropped samples) and of minimum
//!   variance there, with a friction-switch model for reversals;
//! - [`quadrature`]: the causal, fourth-order, non-uniform quadrature that discretises the
//!   integrator chain.
//!
//! The crate is `#![no_std]` without its default `std` feature and uses [`libm`] for the few
//! transcendental functions it needs. Nothing allocates per sample; only the finite-memory
//! observer allocates, once, at construction (feature `alloc`).
#![no_std]
#![forbid(unsafe_code)]

#[cfg(feature = "std")]
extern crate std;

#[cfg(feature = "alloc")]
extern crate alloc;

pub mod algebraic;
pub mod backward_difference;
pub mod control;
pub mod estimator;
#[cfg(feature = "alloc")]
pub mod finite_memory;
pub mod friction;
pub mod growing_window;
pub mod params;
pub mod phi;
pub mod quadrature;
#[cfg(feature = "alloc")]
pub mod sliding;
#[cfg(feature = "alloc")]
mod time_window;

pub use algebraic::{AlgebraicConfig, AlgebraicObserver, InputModel};
pub use backward_difference::BackwardDifference;
pub use control::{PdConfig, PdController};
pub use estimator::{Estimate, Sample, StateEstimator};
#[cfg(feature = "alloc")]
pub use finite_memory::{FiniteMemoryConfig, FiniteMemoryKernels, FiniteMemoryObserver};
pub use friction::{CoulombEstimate, CoulombEstimator};
pub use growing_window::{GrowingWindowConfig, GrowingWindowObserver};
pub use params::{MotorParams, ParamError};
