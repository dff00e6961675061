//! Errors in the words of the Python API: the library's messages name its options as the
//! keyword arguments ([`Keywords`]), `ValueError`s made without the GIL are raised once it is
//! held again, and a panic (a bug) is a `RuntimeError`.

use algobs_io::words::{Opt, Words};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// The Python API's words for the library's options: the keyword arguments
/// (`time_scale=1e-3`, `on_bad_sample="restart"`), set when the module is imported.
pub(crate) struct Keywords;

impl Words for Keywords {
    fn name(&self, o: Opt) -> String {
        o.field().to_string()
    }

    fn value(&self, o: Opt, v: &str) -> String {
        // (A number as it is, a text quoted.)
        if v.parse::<f64>().is_ok() {
            format!("{}={v}", o.field())
        } else {
            format!("{}=\"{v}\"", o.field())
        }
    }
}

/// A `ValueError` with the library's message (which names the keywords, and the rows of
/// arrays as indices).
pub(crate) fn value_error(message: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(message.to_string())
}

/// Run `f` with the GIL released; a panic becomes a `RuntimeError`.
pub(crate) fn detached<T: Send>(
    py: Python<'_>,
    f: impl FnOnce() -> Result<T, PyErrLater> + Send,
) -> PyResult<T> {
    let r = py.detach(move || catch_unwind(AssertUnwindSafe(f)));
    match r {
        Ok(Ok(v)) => Ok(v),
        Ok(Err(e)) => Err(e.into_py()),
        Err(p) => Err(panic_error(p)),
    }
}

pub(crate) fn panic_error(p: Box<dyn std::any::Any + Send>) -> PyErr {
    let what = p
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown".into());
    PyRuntimeError::new_err(format!(
        "internal error in algobs (a bug: please report it): {what}"
    ))
}

/// An error made without the GIL, raised once it is held again.
pub(crate) struct PyErrLater {
    message: String,
}

impl PyErrLater {
    pub(crate) fn new(message: impl std::fmt::Display) -> Self {
        Self {
            message: message.to_string(),
        }
    }

    fn into_py(self) -> PyErr {
        value_error(self.message)
    }
}
