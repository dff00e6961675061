//! # algobs-py: the native half of the `algobs` Python package
//!
//! `python/algobs/__init__.py` is the API (keyword arguments, docstrings, result objects);
//! this module is the thin layer under it, on `algobs-io`, the library of the command line:
//! - `estimate` runs [`algobs_io::pipeline::columns::run_columns`], the per-sample path of
//!   `algobs estimate` on the arrays, each row checked as the file reader checks it, so the
//!   numbers are the CLI's for a log of the same numbers;
//! - `identify` is `algobs identify` ([`algobs_io::pipeline::prepare`], then
//!   [`algobs_io::identify::identify`]), its result the CLI's `--json` object;
//! - `Streamer` ([`observer`]) is one [`algobs_io::pipeline::Pipeline`] fed row by row (the
//!   CLI's row convention: the same row of a log goes in), usable from any thread;
//! - `read_log` is the CLI's reader, `simulate` the paper's motor ([`algobs_io::sim`]).
//!
//! Errors are `ValueError`s with the CLI's explanation, the flags named as the keyword
//! arguments (`--max-gap` as `max_gap`) and, for arrays, a 0-based index instead of a line
//! number ([`errors`]). A panic (a bug) is caught and raised as `RuntimeError`, never an
//! abort. Batch work runs with the GIL released.

use algobs::{InputModel, MotorParams};
use algobs_io::identify::json::IdentifyJson;
use algobs_io::identify::{check_gain, identify as identify_log, IdentifyError, IdentifyOptions};
use algobs_io::pipeline::columns::{check_window_span, run_columns};
use algobs_io::pipeline::{self, Output, Pipeline, Prep};
use algobs_io::read::{self, log_from_columns, BadSamples, Columns};
use algobs_io::run::{EstimateOptions, Estimator, EstimatorSpec};
use algobs_io::sim::{open_loop, Plant, RunSpec, Signal};
use numpy::{IntoPyArray, PyArray1, PyArrayMethods, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::path::PathBuf;

mod auto;
mod batch;
mod errors;
mod observer;

use errors::{detached, value_error, PyErrLater};

/// The name of the arrays in messages.
pub(crate) const ARRAYS: &str = algobs_io::words::ARRAYS;
/// The keyword arguments that name the three columns.
pub(crate) const NAMES: [&str; 3] = ["t", "position", "input"];

/// The value `keyword=name` names among `choices`, else a ValueError ending in `help`.
fn choose<T: Copy>(keyword: &str, name: &str, choices: &[(&str, T)], help: &str) -> PyResult<T> {
    choices
        .iter()
        .find(|(n, _)| *n == name)
        .map(|&(_, v)| v)
        .ok_or_else(|| PyValueError::new_err(format!("{keyword}={name:?}: {help}")))
}

pub(crate) fn input_model(name: &str) -> PyResult<InputModel> {
    let choices = [
        ("smooth", InputModel::Smooth),
        ("hold", InputModel::ZeroOrderHold),
    ];
    let help = "must be \"smooth\" (a sampled smooth input) or \"hold\" (row k's input held until row k+1)";
    choose("input_model", name, &choices, help)
}

fn policy(name: &str) -> PyResult<BadSamples> {
    let choices = [
        ("error", BadSamples::Error),
        ("restart", BadSamples::Restart),
    ];
    let help = "must be \"error\" (refuse the log) or \"restart\" (restart the estimators after a NaN sample or a gap)";
    choose("on_bad_sample", name, &choices, help)
}

fn estimator(name: &str) -> PyResult<Estimator> {
    let choices = [
        ("finite-memory", Estimator::FiniteMemory),
        ("finite_memory", Estimator::FiniteMemory),
        ("algebraic", Estimator::Algebraic),
        ("backward-difference", Estimator::BackwardDifference),
        ("backward_difference", Estimator::BackwardDifference),
    ];
    let help = "must be \"finite-memory\", \"algebraic\" or \"backward-difference\"";
    choose("estimator", name, &choices, help)
}

/// The preprocessing keyword arguments (a dict from `_api.py`'s `_prep`).
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
pub(crate) struct PrepArgs {
    time_scale: Option<f64>,
    position_scale: Option<f64>,
    input_scale: Option<f64>,
    wrap: Option<f64>,
    max_gap: Option<f64>,
    on_bad_sample: String,
}

impl PrepArgs {
    /// The preprocessing options with the nominal step `step`, checked (the CLI's
    /// `ColumnArgs::prep`).
    pub(crate) fn prep(&self, step: Option<f64>) -> PyResult<Prep> {
        let prep = Prep {
            time_scale: self.time_scale,
            position_scale: self.position_scale,
            input_scale: self.input_scale,
            wrap: self.wrap,
            max_gap: self.max_gap,
            step,
            policy: policy(&self.on_bad_sample)?,
        };
        prep.check().map_err(value_error)?;
        prep.check_step().map_err(value_error)?;
        Ok(prep)
    }
}

/// The estimator's keyword arguments (a dict from `_api.py`'s `_spec`).
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
pub(crate) struct SpecArgs {
    a: f64,
    b: f64,
    estimator: String,
    window: f64,
    mu: Option<f64>,
    input_model: String,
    direction_threshold: f64,
    startup: Option<f64>,
}

impl SpecArgs {
    /// The span from which the finite-memory observer with a finite window reports (its
    /// window growing into the full one): `startup`, or 0.05 s for the automatic window;
    /// `None`: once the window is full.
    pub(crate) fn grow_from(&self, auto: bool) -> Option<f64> {
        let fm = matches!(estimator(&self.estimator), Ok(Estimator::FiniteMemory));
        if !fm || !(auto || self.window.is_finite()) {
            return None;
        }
        match (self.startup, auto) {
            (Some(s), _) => Some(s),
            (None, true) => Some(algobs::AlgebraicConfig::DEFAULT_STARTUP),
            (None, false) => None,
        }
    }

    /// The estimator settings as the CLI's `EstimatorArgs::spec`, and the options they give.
    pub(crate) fn options(&self) -> PyResult<(EstimatorSpec, EstimateOptions)> {
        let spec = EstimatorSpec {
            estimator: estimator(&self.estimator)?,
            a: Some(self.a),
            b: Some(self.b),
            window: self.window,
            mu: self.mu.unwrap_or(0.0),
            direction_threshold: self.direction_threshold,
            startup: self
                .startup
                .unwrap_or(algobs::AlgebraicConfig::DEFAULT_STARTUP),
            grow_from: None,
        };
        let options = spec
            .options(input_model(&self.input_model)?, None)
            .map_err(value_error)?;
        Ok((spec, options))
    }
}

type Columns5<'py> = (
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<bool>>,
    Bound<'py, PyArray1<bool>>,
);

/// A numpy array of `n` zeros of `dtype`, by numpy itself: where the memory cannot be had,
/// numpy's `MemoryError` (not a panic).
fn zeros<'py, T: numpy::Element>(
    py: Python<'py>,
    n: usize,
    dtype: &str,
) -> PyResult<Bound<'py, PyArray1<T>>> {
    let a = py.import("numpy")?.getattr("zeros")?.call1((n, dtype))?;
    Ok(a.cast_into::<PyArray1<T>>()?)
}

/// The results of the rows, written into the output arrays (NaN where not ready).
pub(crate) struct Out<'a> {
    pub(crate) velocity: &'a mut [f64],
    pub(crate) acceleration: &'a mut [f64],
    pub(crate) disturbance: &'a mut [f64],
    pub(crate) ready: &'a mut [bool],
    pub(crate) restarted: &'a mut [bool],
}

impl Out<'_> {
    pub(crate) fn set(&mut self, k: usize, o: &Output) {
        let e = &o.estimate;
        let nan = f64::NAN;
        self.velocity[k] = if e.ready { e.velocity } else { nan };
        self.acceleration[k] = if e.ready { e.acceleration } else { nan };
        self.disturbance[k] = e.disturbance.filter(|_| e.ready).unwrap_or(nan);
        self.ready[k] = e.ready;
        self.restarted[k] = o.restarted;
    }
}

/// The warnings of a finished run: the heuristics' and the restarts' summary.
pub(crate) fn warnings_of(pipe: &mut Pipeline) -> Vec<String> {
    let mut w = pipe.take_warnings();
    w.extend(pipe.preprocessor().restart_summary());
    w
}

/// `algobs estimate` on arrays: (velocity, acceleration, disturbance, ready, restarted),
/// warnings. See `algobs.estimate` for the arguments; `exact`: always the CLI's per-sample
/// path (else [`batch::estimate`] where the log allows it).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
#[allow(clippy::type_complexity)]
fn estimate<'py>(
    py: Python<'py>,
    t: PyReadonlyArray1<'py, f64>,
    position: PyReadonlyArray1<'py, f64>,
    input: PyReadonlyArray1<'py, f64>,
    spec: SpecArgs,
    prep: PrepArgs,
    exact: bool,
    precision: &str,
    detect_steps: bool,
    step_threshold: Option<f64>,
    min_step: f64,
    two_sided: bool,
    auto_window: bool,
) -> PyResult<(Columns5<'py>, Vec<String>, Option<f64>)> {
    let prep = prep.prep(None)?;
    let grow_from = spec.grow_from(auto_window);
    let (mut spec, mut options) = spec.options()?;
    options.grow_from = grow_from;
    // The CLI's --precision, --detect-steps and --two-sided (their checks are the CLI's).
    match precision {
        "f64" => {}
        "f32" => options
            .set_precision(algobs_io::run::Precision::F32)
            .map_err(value_error)?,
        other => {
            return Err(PyValueError::new_err(format!(
                "precision={other:?}: it is \"f64\" or \"f32\""
            )))
        }
    }
    if detect_steps {
        let threshold = step_threshold.unwrap_or(algobs::finite_memory::DEFAULT_STEP_THRESHOLD);
        options
            .set_detect_steps(threshold, min_step)
            .map_err(value_error)?;
    } else if step_threshold.is_some() || min_step != 0.0 {
        return Err(PyValueError::new_err(
            "step_threshold and min_step go with detect_steps=True",
        ));
    }
    if two_sided {
        algobs_io::two_sided::check(&options).map_err(value_error)?;
    }
    // The batch form is the plain f64 observer's: anything else takes the per-sample path.
    let exact = exact
        || options.precision != algobs_io::run::Precision::F64
        || options.detect_steps.is_some()
        || options.grow_from.is_some()
        || two_sided;
    let (t, x, u) = (t.as_slice()?, position.as_slice()?, input.as_slice()?);
    // window="auto": the CLI's choice (algobs_io::auto_window) on these columns.
    let chosen = if auto_window {
        let w = auto::choose_window(py, t, x, u, prep, &options, two_sided)?;
        options.kind = algobs_io::run::EstimatorKind::FiniteMemory { window: w };
        spec.window = w;
        Some(w)
    } else {
        None
    };
    // The outputs are numpy's own arrays (numpy asks for huge pages for large ones: far fewer
    // page faults than fresh vectors), written without the GIL.
    let n = t.len();
    let arrays: Columns5<'py> = (
        zeros(py, n, "float64")?,
        zeros(py, n, "float64")?,
        zeros(py, n, "float64")?,
        zeros(py, n, "bool")?,
        zeros(py, n, "bool")?,
    );
    let warnings = {
        let (mut v, mut a, mut d) = (
            arrays.0.readwrite(),
            arrays.1.readwrite(),
            arrays.2.readwrite(),
        );
        let (mut ready, mut restarted) = (arrays.3.readwrite(), arrays.4.readwrite());
        let mut out = Out {
            velocity: v.as_slice_mut()?,
            acceleration: a.as_slice_mut()?,
            disturbance: d.as_slice_mut()?,
            ready: ready.as_slice_mut()?,
            restarted: restarted.as_slice_mut()?,
        };
        detached(py, move || {
            if !exact {
                if let Some(r) = batch::estimate(t, x, u, &options, prep, &mut out) {
                    return r.map_err(PyErrLater::new);
                }
            }
            let window = spec.finite_memory_window();
            if two_sided {
                // The causal pass, then the centred one over the rows it prepared.
                let mut rows = Vec::with_capacity(t.len());
                let mut each = |o: &Output| rows.push(*o);
                // (Its window may be up to twice the log: checked here, not by the causal pass,
                // which checks the arrays' lengths first.)
                if x.len() == t.len() && u.len() == t.len() {
                    check_window_span(t, window, &prep, true).map_err(PyErrLater::new)?;
                }
                let mut pipe =
                    run_columns(t, x, u, NAMES, 0, options, prep, None, ARRAYS, &mut each)
                        .map_err(PyErrLater::new)?;
                algobs_io::two_sided::apply(&mut rows, &options).map_err(PyErrLater::new)?;
                for (k, o) in rows.iter().enumerate() {
                    out.set(k, o);
                }
                return Ok(warnings_of(&mut pipe));
            }
            let mut k = 0;
            let mut each = |o: &Output| {
                out.set(k, o);
                k += 1;
            };
            let mut pipe = run_columns(t, x, u, NAMES, 0, options, prep, window, ARRAYS, &mut each)
                .map_err(PyErrLater::new)?;
            Ok(warnings_of(&mut pipe))
        })?
    };
    Ok((arrays, warnings, chosen))
}

/// `algobs identify` on arrays: the CLI's `--json` object as text, warnings.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn identify<'py>(
    py: Python<'py>,
    t: PyReadonlyArray1<'py, f64>,
    position: PyReadonlyArray1<'py, f64>,
    input: PyReadonlyArray1<'py, f64>,
    gain: Option<f64>,
    mf_window: Option<f64>,
    input_model_name: &str,
    prep: PrepArgs,
) -> PyResult<(String, Vec<String>)> {
    check_gain(gain).map_err(value_error)?;
    let prep = prep.prep(None)?;
    let model = input_model(input_model_name)?;
    let (t, x, u) = (
        t.as_slice()?.to_vec(),
        position.as_slice()?.to_vec(),
        input.as_slice()?.to_vec(),
    );
    detached(py, move || {
        let later = |e: &dyn std::fmt::Display| PyErrLater::new(e);
        let raw =
            log_from_columns(ARRAYS, t, x, u, NAMES, prep.policy, 0).map_err(|e| later(&e))?;
        let (data, max_gap, mut warnings) =
            pipeline::prepare(&raw, prep, ARRAYS, None).map_err(|e| later(&e))?;
        let opts = IdentifyOptions {
            window: mf_window.unwrap_or_else(|| algobs_io::identify::window_for(&data)),
            input_model: model,
            max_gap,
            ..IdentifyOptions::default()
        };
        let id = match identify_log(&data, &opts) {
            Ok(id) => id,
            Err(e @ IdentifyError::TooShort { samples, .. }) => {
                let hint = if samples < algobs_io::identify::MIN_WINDOW_SAMPLES {
                    "give a longer mf_window"
                } else {
                    "a longer log, or a shorter mf_window"
                };
                return Err(later(&format!("{e}; {hint}")));
            }
            Err(e) => return Err(later(&e)),
        };
        // A physically impossible fit, or one the data does not support, is refused as by
        // the CLI (a ValueError saying why and what data would help).
        if let Err(e) = id.plausible() {
            return Err(later(&format!(
                "{e}; or a longer mf_window (fewer, less noisy equations)"
            )));
        }
        if prep.policy == BadSamples::Restart {
            warnings.extend(algobs_io::identify::left_out_warning(
                &data, max_gap, ARRAYS,
            ));
        }
        let json = serde_json::to_string(&IdentifyJson::new(&id, gain)).map_err(|e| later(&e))?;
        Ok((json, warnings))
    })
}

/// A log read by the CLI's reader (CSV, MAT, MCAP, DataLog, Parquet): (t, position, input);
/// `input_model` aligns an input stream to the position's stamps (MCAP, DataLog).
#[pyfunction]
#[allow(clippy::type_complexity, clippy::too_many_arguments)]
#[pyo3(signature = (path, time_col, position_col, input_col, delimiter, on_bad_sample, input_model="smooth"))]
fn read_log<'py>(
    py: Python<'py>,
    path: PathBuf,
    time_col: String,
    position_col: String,
    input_col: String,
    delimiter: Option<String>,
    on_bad_sample: &str,
    input_model: &str,
) -> PyResult<(
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
)> {
    let policy = policy(on_bad_sample)?;
    let model = self::input_model(input_model)?;
    let delimiter = match delimiter.as_deref() {
        None => None,
        Some("tab" | "\t") => Some(b'\t'),
        Some(d) if d.len() == 1 && !matches!(d.as_bytes()[0], b'"' | b'#' | b'\n' | b'\r') => {
            Some(d.as_bytes()[0])
        }
        Some(d) => {
            return Err(PyValueError::new_err(format!(
                "delimiter={d:?}: one character such as , or ; or \"tab\" (not a quote, # or a line end)"
            )))
        }
    };
    let columns = Columns {
        time: time_col,
        position: position_col,
        input: input_col,
        delimiter,
        input_model: model,
    };
    let log = detached(py, move || {
        read::read_log_with(&path, &columns, policy).map_err(PyErrLater::new)
    })?;
    Ok((
        log.t.into_pyarray(py),
        log.position.into_pyarray(py),
        log.input.into_pyarray(py),
    ))
}

/// The paper's motor in open loop (ode5): (t, theta, omega, alpha, input, measured).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
#[allow(clippy::type_complexity)]
fn simulate<'py>(
    py: Python<'py>,
    a: f64,
    b: f64,
    mu: f64,
    offset: f64,
    rate: f64,
    duration: f64,
    noise: f64,
    seed: u64,
    initial_position: f64,
    initial_velocity: f64,
    amplitude: f64,
    sine_frequency: Option<f64>,
) -> PyResult<Vec<Bound<'py, PyArray1<f64>>>> {
    let params = MotorParams::new(a, b, mu).map_err(value_error)?;
    let mut plant = Plant::new(params);
    plant.offset = offset;
    plant.validate().map_err(value_error)?;
    let finite_positive = |name: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(PyValueError::new_err(format!(
                "{name}={v}: must be a finite number > 0"
            )))
        }
    };
    finite_positive("rate", rate)?;
    finite_positive("duration", duration)?;
    if !(noise.is_finite() && noise >= 0.0) {
        return Err(PyValueError::new_err(format!(
            "noise={noise}: must be a finite number >= 0 (the position noise's standard deviation)"
        )));
    }
    if !(initial_position.is_finite() && initial_velocity.is_finite() && amplitude.is_finite()) {
        return Err(PyValueError::new_err(
            "initial_position, initial_velocity and amplitude must be finite",
        ));
    }
    if duration * rate > 1e9 {
        return Err(PyValueError::new_err(format!(
            "duration={duration} at rate={rate} is more than 1e9 samples"
        )));
    }
    let signal = match sine_frequency {
        None => Signal::paper_input(amplitude),
        Some(f) => {
            finite_positive("sine_frequency", f)?;
            Signal::Sine {
                offset: 0.0,
                amplitude,
                frequency: f,
                phase: 0.0,
            }
        }
    };
    let spec = RunSpec {
        step: 1.0 / rate,
        duration,
        initial: [initial_position, initial_velocity],
        noise,
        seed,
    };
    let traj = detached(py, move || Ok(open_loop(&plant, &signal, &spec)))?;
    Ok(vec![
        traj.t.into_pyarray(py),
        traj.theta.into_pyarray(py),
        traj.omega.into_pyarray(py),
        traj.alpha.into_pyarray(py),
        traj.input.into_pyarray(py),
        traj.measured.into_pyarray(py),
    ])
}

/// The native module of the `algobs` package (its API is `algobs`, `python/algobs/`).
#[pymodule]
fn _algobs(m: &Bound<'_, PyModule>) -> PyResult<()> {
    // (Every message of the library names the options as this API's keywords.)
    algobs_io::words::set(&errors::Keywords);
    m.add_function(wrap_pyfunction!(estimate, m)?)?;
    m.add_function(wrap_pyfunction!(identify, m)?)?;
    m.add_function(wrap_pyfunction!(read_log, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_class::<observer::Streamer>()?;
    Ok(())
}
