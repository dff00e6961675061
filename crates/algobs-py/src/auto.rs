//! `window="auto"`: the CLI's choice of the window ([`algobs_io::auto_window`]) on arrays.

use crate::errors::{detached, PyErrLater};
use crate::ARRAYS;
use algobs_io::run::EstimateOptions;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// The window of least predicted velocity error on the columns (the GIL released).
pub(crate) fn choose_window(
    py: Python<'_>,
    t: &[f64],
    x: &[f64],
    u: &[f64],
    prep: algobs_io::pipeline::Prep,
    options: &EstimateOptions,
    two_sided: bool,
) -> PyResult<f64> {
    if !matches!(
        options.kind,
        algobs_io::run::EstimatorKind::FiniteMemory { window } if window.is_finite()
    ) || options.precision != algobs_io::run::Precision::F64
        || options.detect_steps.is_some()
    {
        return Err(PyValueError::new_err(
            "window=\"auto\" chooses the finite-memory observer's window, in f64 without detect_steps",
        ));
    }
    if x.len() != t.len() || u.len() != t.len() {
        return Err(PyValueError::new_err(format!(
            "t, position and input must have one length (they have {}, {} and {})",
            t.len(),
            x.len(),
            u.len()
        )));
    }
    let log = algobs_io::read::Log::from_columns(t.to_vec(), x.to_vec(), u.to_vec());
    detached(py, move || {
        algobs_io::auto_window::choose(&log, prep, ARRAYS, options, two_sided, &mut |_, _| {})
            .map(|c| c.window)
            .map_err(PyErrLater::new)
    })
}
