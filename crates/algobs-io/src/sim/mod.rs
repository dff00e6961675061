//! Simulation of the paper's motor, as the experiments and the bindings' test data need it:
//! - [`ode`]: the fixed-step Dormand-Prince integrator (Simulink's `ode5`);
//! - [`plant`]: the DC motor with viscous and Coulomb (Karnopp stick-slip) friction and a
//!   saturating amplifier;
//! - [`signal`]: inputs and references (the rest-to-rest Bezier polynomial, constants, sines);
//! - [`noise`]: seeded, portable Gaussian measurement noise;
//! - [`simulate`]: open- and closed-loop runs that feed estimators only what a sensor gives;
//! - [`load`]: open-loop runs with a load torque (a window or a sine), any input function and
//!   an encoder's quantization;
//! - [`log`]: a log to try the tools on (`algobs simulate`): the motor, an input shape, the
//!   sampling and the sensor, written as `t,position,input`.

pub mod load;
pub mod log;
pub mod noise;
pub mod ode;
pub mod plant;
pub mod signal;
pub mod simulate;

pub use self::plant::Plant;
pub use self::signal::Signal;
pub use self::simulate::{closed_loop, open_loop, ClosedLoopRun, RunSpec, Trajectory};
