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

mod jacobi;
mod kalman;

pub use jacobi::JacobiDifferentiator;
pub use kalman::KalmanFilter;
