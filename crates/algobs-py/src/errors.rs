//! Errors in the words of the Python API: the CLI's messages with the flags named as the
//! keyword arguments, `ValueError`s made without the GIL and raised once it is held again, and
//! a panic (a bug) as a `RuntimeError`.

use crate::ARRAYS;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// A message of the CLI in the words of the Python API: `--flag-name` as `flag_name`,
/// `--on-bad-sample restart` as `on_bad_sample="restart"`, and with `index` the lines of an
/// array log (numbered from 0) as indices.
pub(crate) fn pythonic(message: &str, index: bool) -> String {
    let mut s = message
        .replace("--on-bad-sample restart", "on_bad_sample=\"restart\"")
        .replace("--input-model hold", "input_model=\"hold\"");
    if index {
        s = s.replace(&format!("{ARRAYS}: "), "");
        s = s
            .replace(" line ", " index ")
            .replace(" lines ", " indices ");
        s = s
            .replace("(line ", "(index ")
            .replace("(lines ", "(indices ");
        if let Some(rest) = s.strip_prefix("line ") {
            s = format!("index {rest}");
        }
        s = s.replace(", column '", ", argument '");
        s = s.replace("(previous row: ", "(previous: ");
    }
    let mut out = String::with_capacity(s.len());
    let mut rest = s.as_str();
    while let Some(i) = rest.find("--") {
        out.push_str(&rest[..i]);
        let after = &rest[i + 2..];
        let n = after
            .find(|c: char| !(c.is_ascii_lowercase() || c == '-'))
            .unwrap_or(after.len());
        if n == 0 {
            out.push_str("--");
        } else {
            out.push_str(&after[..n].replace('-', "_"));
        }
        rest = &after[n..];
    }
    out.push_str(rest);
    out
}

pub(crate) fn value_error(message: impl std::fmt::Display, index: bool) -> PyErr {
    PyValueError::new_err(pythonic(&message.to_string(), index))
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
    index: bool,
}

impl PyErrLater {
    pub(crate) fn new(message: impl std::fmt::Display, index: bool) -> Self {
        Self {
            message: message.to_string(),
            index,
        }
    }

    fn into_py(self) -> PyErr {
        value_error(self.message, self.index)
    }
}
