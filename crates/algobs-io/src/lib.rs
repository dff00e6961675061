//! # algobs-io: the user path of `algobs` — motor logs in, estimates out
//!
//! Everything a user (or a binding) needs to run the estimators of [`algobs`] on data, with no
//! plotting stack in the dependency tree: reading logs, the estimator factory, the one
//! per-sample path of `algobs estimate` and `algobs stream`, identification, output writing,
//! and the simulation of the paper's motor.
//!
//! ```
//! use algobs::{InputModel, MotorParams};
//! use algobs_io::pipeline::{self, Prep};
//! use algobs_io::read::Log;
//! use algobs_io::run::{EstimateOptions, EstimatorKind};
//! use algobs_io::sim::{open_loop, Plant, RunSpec, Signal};
//!
//! // Half a second of the paper's motor at 1 kHz, no noise.
//! let params = MotorParams::new(61.14, 15.14, 2.0).unwrap();
//! let spec = RunSpec::new(1e-3, 0.5).starting_at([100.0, 0.0]);
//! let traj = open_loop(&Plant::new(params), &Signal::paper_input(1.0), &spec);
//! let log = Log::from_columns(traj.t.clone(), traj.measured.clone(), traj.input.clone());
//!
//! // The finite-memory observer (window 0.1 s), through the path `algobs estimate` uses.
//! let model = MotorParams::new(61.14, 15.14, 0.0).unwrap();
//! let mut options = EstimateOptions::new(EstimatorKind::FiniteMemory { window: 0.1 }, model);
//! options.input_model = InputModel::Smooth;
//! let (rows, _pipeline) = pipeline::run(&log, options, Prep::default(), "simulated").unwrap();
//! let last = rows.last().unwrap().estimate;
//! assert!(last.ready);
//! assert!((last.velocity - traj.omega[traj.omega.len() - 1]).abs() < 1e-3);
//! ```
//!
//! ## Modules
//! - [`read`]: motor logs (CSV with a header, MATLAB level-5 MAT-files) with validation,
//!   behind one row parser ([`read::row`]) that `stream` uses too;
//! - [`run`]: the estimator factory ([`run::EstimatorKind`], [`run::EstimateOptions`],
//!   checked by [`run::EstimatorSpec`]), the samples a log gives, `estimate`'s output rows;
//! - [`pipeline`]: the one per-sample path of `estimate` and `stream` (time base, units,
//!   unwrapping, gaps, held input, the estimator, output rows);
//! - [`stream`]: line-by-line estimation for a live rig;
//! - [`two_sided`]: `--two-sided`, the centred estimate over a log the pipeline has read
//!   ([`two_sided::apply`]) or a fixed lag behind a stream ([`two_sided::Lagged`]), and the
//!   `velocity_std` column;
//! - [`single`]: `--precision f32`, the single-precision core on the rows' steps;
//! - [`identify`]: A, B, Coulomb friction and offset from a log (modulating functions), with
//!   its small dense linear algebra ([`identify::linalg`]);
//! - [`write`](mod@write): atomic file writing and CSV number formatting;
//! - [`decimate`]: min/max per pixel column for figures of long logs;
//! - [`sim`]: the DC motor, its inputs, noise, and open- and closed-loop runs.
//!
//! ## What the bindings call
//! - **Python** (`crates/algobs-py`): [`read::read_log_with`] (a file to a [`read::Log`]),
//!   [`pipeline::run`] with [`run::EstimateOptions`] (a log to estimates, exactly what
//!   `algobs estimate` computes), [`pipeline::columns::run_columns`] (the same on arrays,
//!   each row checked as the reader checks it; `crates/algobs-py` calls it),
//!   [`read::log_from_columns`] (arrays to a checked [`read::Log`], e.g. for identify),
//!   [`stream::Stream::push`] (one line at a time),
//!   [`identify::identify`], and [`sim::open_loop`] / [`sim::closed_loop`] for test data.
//! - **C**: the core crate's streaming estimators directly (`algobs`: a config, `new`,
//!   `update(sample)`); for files, [`pipeline::Pipeline::push`] row by row, which owns the
//!   time base, units and gaps.
#![forbid(unsafe_code)]

pub mod auto_window;
pub mod decimate;
pub mod identify;
pub mod pipeline;
pub mod read;
pub mod run;
pub mod sim;
pub mod single;
pub mod stream;
pub mod two_sided;
pub mod words;
pub mod write;
