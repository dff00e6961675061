//! # algobs-lab: simulation, experiments, metrics, I/O and plots around `algobs`
//!
//! The user path (logs, the estimator factory, `estimate`/`stream`'s pipeline, identification,
//! output writing) and the simulation live in [`algobs_io`]; they are re-exported here under
//! their old names ([`log`], [`pipeline`], [`stream`], [`identify`], [`linalg`], [`output`],
//! [`ode`], [`plant`], [`signal`], [`noise`], [`simulate`]). The research side:
//! - [`metrics`]: error statistics over time ranges, control-effort measures;
//! - [`plot`]: figures (SVG, and PNG for documents); [`estimate_plot`]: `estimate --plot`'s;
//! - [`paper`]: the paper's experiments as data, their summary and figures.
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
