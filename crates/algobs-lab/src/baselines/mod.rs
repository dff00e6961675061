//! Baselines a user would compare against, fed the same samples as the algebraic observers.
//!
//! - [`KalmanFilter`]: the Kalman filter on the same model with the disturbance as a state,
//!   `x = (theta, theta', Gamma)`, exact sampled dynamics, measurement noise variance from the
//!   true noise, a random-walk `Gamma` whose intensity is stated ([`KalmanFilter::new`]), started
//!   from a wrong state (the first position, zero velocity, zero disturbance) with a wide
//!   covariance, as a real user would start it.
//! - [`JacobiDifferentiator`]: the model-free algebraic differentiator (Mboup, Join, Fliess,
//!   Numerical Algorithms 2009): a least-squares polynomial fit of degree `N` over a sliding
//!   window with the Jacobi weight `u^kappa (1-u)^mu`, differentiated at the window's end
//!   (causal, no delay). It uses no model: no input, no parameters.
//! - [`LevantDifferentiator`]: Levant's robust exact differentiator (sliding modes, finite
//!   time), any order, explicit or implicit Euler; no model, one parameter `L` (the Lipschitz
//!   constant of the highest derivative), which `compare` tunes on the truth.
//!
//! The velocity estimators built into motor-controller firmware, each written from its
//! firmware's source (named in its file), model-free, velocity only (they report acceleration 0):
//! - [`OdrivePll`]: ODrive v3's encoder PLL (bandwidth in rad/s, default 1000);
//! - [`MoteusPll`]: moteus' second-order PLL (natural frequency in Hz, 100 here);
//! - [`SimpleFocVelocity`]: SimpleFOC's `delta angle / delta t` and first-order low-pass
//!   (`Tf`, default 5 ms).

mod jacobi;
mod kalman;
mod levant;
mod moteus;
mod odrive;
mod simplefoc;

pub use jacobi::JacobiDifferentiator;
pub use kalman::{rts_smooth, KalmanFilter};
pub use levant::{Discretization, LevantDifferentiator};
pub use moteus::MoteusPll;
pub use odrive::OdrivePll;
pub use simplefoc::SimpleFocVelocity;
