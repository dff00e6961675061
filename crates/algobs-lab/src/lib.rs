//! # algobs-lab: simulation, experiments, metrics, I/O and plots around `algobs`
//!
//! - [`ode`]: the fixed-step Dormand-Prince integrator (Simulink's `ode5`);
//! - [`plant`]: the DC motor with viscous and Coulomb (Karnopp stick-slip) friction and a
//!   saturating amplifier;
//! - [`signal`]: inputs and references (the rest-to-rest Bezier polynomial, constants, sines);
//! - [`noise`]: seeded, portable Gaussian measurement noise;
//! - [`simulate`]: open- and closed-loop runs that feed estimators only what a sensor gives;
//! - [`metrics`]: error statistics over time ranges, control-effort measures;
//! - [`log`]: reading motor logs (CSV) with validation, and running estimators on them;
//! - [`pipeline`]: the per-sample path of `estimate` and `stream` (time base, units,
//!   unwrapping, gaps, held input, the estimator, output rows);
//! - [`output`]: atomic file writing and CSV number formatting;
//! - [`plot`]: figures (SVG, and PNG for documents);
//! - [`paper`]: the paper's experiments as data, their summary and figures.
#![forbid(unsafe_code)]

pub mod baselines;
pub mod bench;
pub mod compare;
pub mod emps;
pub mod identify;
pub mod idim;
pub mod linalg;
pub mod log;
pub mod metrics;
pub mod noise;
pub mod ode;
pub mod output;
pub mod paper;
pub mod pipeline;
pub mod plant;
pub mod plot;
pub mod report;
pub mod signal;
pub mod simulate;
pub mod stream;
