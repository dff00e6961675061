//! # algobs-lab: the research side of `algobs`: the paper's experiments, baselines, metrics, plots
//!
//! Research:
//! - [`paper`]: the paper's experiments as data: the runs, `summary.json`, the claims with their
//!   thresholds, the figures;
//! - [`compare`]: `algobs compare`: every estimator on the same samples against the truth;
//! - [`baselines`]: what a user would compare against: Kalman filter, Jacobi differentiator;
//! - [`emps`]: the EMPS benchmark: published values and how well each model explains the force;
//! - [`idim`]: EMPS's reference pipeline (Butterworth filter, central differences), in [`emps`];
//! - [`bench`](mod@bench): `algobs bench`: batch throughput of every estimator in one process;
//! - [`metrics`]: error statistics over time ranges, control-effort measures;
//! - [`plot`]: figures as SVG, and PNG with the `png` feature (on by default; resvg);
//! - [`estimate_plot`]: the figure of `algobs estimate --plot`;
//! - [`response`]: `algobs response`: the finite-memory observer's frequency response, from
//!   its kernels; the window of a `--bandwidth`;
//! - [`report`]: the `paper` command's outputs: CSV data, figures, `summary.json`, `report.md`,
//!   `report.html`.
//!
//! Simulation, from [`algobs_io`] (re-exported under the lab's old names):
//! - [`ode`]: the fixed-step Dormand-Prince integrator (Simulink's `ode5`);
//! - [`plant`]: the simulated DC motor (viscous and Coulomb friction) and amplifier;
//! - [`signal`]: inputs and references as functions of time, with their exact derivatives;
//! - [`noise`]: seeded, portable Gaussian measurement noise;
//! - [`simulate`]: open- and closed-loop runs that feed estimators only what a sensor gives.
//!
//! The user path, from [`algobs_io`] (re-exported likewise):
//! - [`log`]: reading motor logs (CSV, MAT) with validation, and the estimators they can run;
//! - [`pipeline`]: the per-sample path shared by `estimate` and `stream`;
//! - [`stream`]: line-by-line estimation for a live rig;
//! - [`identify`]: identification of `A`, `B`, Coulomb friction and offset;
//! - [`linalg`]: the small dense least squares of [`identify`];
//! - [`output`]: atomic file writing and numbers that read back exactly.
#![forbid(unsafe_code)]

pub mod baselines;
pub mod bench;
pub mod compare;
pub mod emps;
pub mod estimate_plot;
pub mod metrics;
pub mod paper;
pub mod plot;
pub mod report;
pub mod response;

pub use algobs_io::identify::{self, linalg};
pub use algobs_io::sim::{noise, ode, plant, signal, simulate};
pub use algobs_io::write as output;
pub use algobs_io::{pipeline, stream};
pub use emps::idim;

/// Motor logs and the estimators they can run: [`algobs_io::read`] and [`algobs_io::run`].
pub mod log {
    pub use algobs_io::read::*;
    pub use algobs_io::run::*;
}
