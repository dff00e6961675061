//! The streaming observers' native class: one [`Pipeline`] fed row by row.
//!
//! Python shares objects between threads freely: any thread may call a method, and the last
//! reference may go in any thread, which then frees the object. So the class is `Send` and
//! `Sync`: its state sits behind a mutex (PyO3's `frozen` class with a lock, the pattern of
//! its guide), every method takes the lock for its whole call, and dropping it anywhere frees
//! it. Two threads using one observer at once are serialised: each call is a whole row, in
//! the order the calls take the lock (a thread waiting for it lets go of the interpreter
//! meanwhile).

use crate::errors::{panic_error, value_error};
use crate::{PrepArgs, SpecArgs, ARRAYS, NAMES};
use algobs_io::pipeline::{Pipeline, Prep};
use algobs_io::read::columns::{check_row, stamp_as_read};
use algobs_io::run::EstimateOptions;
use pyo3::prelude::*;
use pyo3::sync::MutexExt;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::{Mutex, MutexGuard, PoisonError};

/// What `update` returns: velocity, acceleration, disturbance (NaN where not ready), ready,
/// restarted, and the warnings the row raised (None when it raised none).
type Row = (f64, f64, f64, bool, bool, Option<Vec<String>>);

/// One pipeline fed row by row (the streaming estimators of `algobs`): `update(t, position,
/// input)` takes a log's row as `algobs estimate` reads it and returns (velocity,
/// acceleration, disturbance, ready, restarted, warnings). Usable from any thread (see the
/// module docs).
#[pyclass(frozen, module = "algobs._algobs")]
pub(crate) struct Streamer {
    state: Mutex<State>,
}

/// The mutable part of a [`Streamer`].
struct State {
    options: EstimateOptions,
    prep: Prep,
    pipe: Pipeline,
    row: u64,
    last_t: Option<f64>,
}

impl Streamer {
    /// The state, locked for the caller's call. (A panic inside a call is caught before it
    /// can poison the lock; should one ever poison it, the state is plain data and is used
    /// as it is, as a panic under PyO3's own borrow flag would leave it.)
    fn state(&self, py: Python<'_>) -> MutexGuard<'_, State> {
        self.state
            .lock_py_attached(py)
            .unwrap_or_else(PoisonError::into_inner)
    }
}

fn warnings(pipe: &mut Pipeline) -> Vec<String> {
    pipe.take_warnings()
}

#[pymethods]
impl Streamer {
    #[new]
    #[pyo3(signature = (spec, step, prep))]
    fn new(spec: SpecArgs, step: Option<f64>, prep: PrepArgs) -> PyResult<Self> {
        let prep = prep.prep(step)?;
        let (_, options) = spec.options()?;
        Ok(Self {
            state: Mutex::new(State {
                options,
                prep,
                pipe: Pipeline::new(options, prep, ARRAYS),
                row: 0,
                last_t: None,
            }),
        })
    }

    /// Feed one row; on an error the state is unchanged.
    fn update(&self, py: Python<'_>, t: f64, position: f64, input: f64) -> PyResult<Row> {
        let mut guard = self.state(py);
        let s = &mut *guard;
        let line = s.row;
        let row = [t, position, input];
        let (prep, last_t, pipe) = (&s.prep, s.last_t, &mut s.pipe);
        let r = catch_unwind(AssertUnwindSafe(|| {
            check_row(ARRAYS, NAMES, line, row, last_t, prep.policy).map_err(|e| e.to_string())?;
            pipe.push(line, stamp_as_read(t), position, input)
                .map_err(|e| e.to_string())
        }));
        let o = match r {
            Ok(Ok(o)) => o,
            Ok(Err(m)) => return Err(value_error(m)),
            Err(p) => return Err(panic_error(p)),
        };
        s.row += 1;
        s.last_t = Some(t);
        let w = Some(warnings(&mut s.pipe)).filter(|w| !w.is_empty());
        let e = o.estimate;
        let nan = f64::NAN;
        Ok(if e.ready {
            (
                e.velocity,
                e.acceleration,
                e.disturbance.unwrap_or(nan),
                true,
                o.restarted,
                w,
            )
        } else {
            (nan, nan, nan, false, o.restarted, w)
        })
    }

    /// Forget every row: the next row starts afresh, as the first row of a log.
    fn reset(&self, py: Python<'_>) {
        let mut s = self.state(py);
        s.pipe = Pipeline::new(s.options, s.prep, ARRAYS);
        s.row = 0;
        s.last_t = None;
    }

    /// Rows fed since the start or the last reset.
    #[getter]
    fn rows(&self, py: Python<'_>) -> u64 {
        self.state(py).row
    }

    /// Warnings raised since the last call (or the last `update`, which returns its own).
    fn take_warnings(&self, py: Python<'_>) -> Vec<String> {
        warnings(&mut self.state(py).pipe)
    }
}
