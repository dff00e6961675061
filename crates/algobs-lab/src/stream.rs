//! Line-by-line estimation for a live rig: CSV in (header first), CSV out, constant memory.
//!
//! The output is exactly what [`crate::log::write_estimates`] writes for the same log and the
//! same causal estimator (the tests check it), one line out per line in, so a rig can pipe
//! its samples through `algobs stream` and read the estimates back as they come.

use crate::log::{estimate_row, Columns, EstimateOptions, ESTIMATE_HEADER};
use algobs::{InputModel, Sample, StateEstimator};

/// A line that could not be used.
#[derive(Debug, thiserror::Error)]
pub enum StreamError {
    /// The header lacks a column.
    #[error(
        "stdin: no column named '{column}' ({role}) in the header; the columns found are: {found}"
    )]
    MissingColumn {
        /// The column.
        column: String,
        /// Its role.
        role: &'static str,
        /// The header's columns.
        found: String,
    },
    /// A data line is bad; the stream goes on without it unless asked to stop.
    #[error("stdin: line {line}: {reason}")]
    BadLine {
        /// 1-based line number.
        line: u64,
        /// What is wrong, naming the column.
        reason: String,
    },
    /// The estimator could not be built.
    #[error("invalid parameters: {0}")]
    Params(#[from] algobs::ParamError),
}

/// The streaming state: column positions, the estimator, the previous row.
pub struct Stream {
    idx: Option<[usize; 3]>,
    columns: Columns,
    options: EstimateOptions,
    estimator: Option<Box<dyn StateEstimator>>,
    line: u64,
    last_t: Option<f64>,
    previous_input: Option<f64>,
    /// The first sample, held until the second gives the step.
    pending: Option<[f64; 3]>,
}

impl Stream {
    /// A stream for these columns and estimator options. For the finite-memory observer with
    /// `options.step == 0`, the step is taken from the first two samples.
    pub fn new(columns: Columns, options: EstimateOptions) -> Self {
        Self {
            idx: None,
            columns,
            options,
            estimator: None,
            line: 0,
            last_t: None,
            previous_input: None,
            pending: None,
        }
    }

    /// The output's header.
    pub fn header(&self) -> &'static str {
        ESTIMATE_HEADER
    }

    /// Feed one line; `Ok(Some(row))` is the line to print, `Ok(None)` for the header or a blank
    /// line, `Err` for a line that was not used (the state is unchanged, the stream can go on).
    pub fn push(&mut self, text: &str) -> Result<Option<String>, StreamError> {
        self.line += 1;
        let text = text.trim_end_matches(['\r', '\n']);
        let Some(idx) = self.idx else {
            let fields: Vec<&str> = text.split(',').map(str::trim).collect();
            let find = |c: &str, role| {
                fields
                    .iter()
                    .position(|f| *f == c)
                    .ok_or_else(|| StreamError::MissingColumn {
                        column: c.to_string(),
                        role,
                        found: fields.join(", "),
                    })
            };
            self.idx = Some([
                find(&self.columns.time, "time")?,
                find(&self.columns.position, "position")?,
                find(&self.columns.input, "input")?,
            ]);
            return Ok(None);
        };
        if text.trim().is_empty() {
            return Ok(None);
        }
        let line = self.line;
        let bad = |reason: String| StreamError::BadLine { line, reason };
        let fields: Vec<&str> = text.split(',').map(str::trim).collect();
        let names = [
            &self.columns.time,
            &self.columns.position,
            &self.columns.input,
        ];
        let mut v = [0.0; 3];
        for (j, (&i, name)) in idx.iter().zip(names).enumerate() {
            let f = fields.get(i).ok_or_else(|| {
                bad(format!(
                    "column '{name}' is missing (the row has {} fields)",
                    fields.len()
                ))
            })?;
            v[j] = match f.parse::<f64>() {
                Ok(x) if x.is_finite() => x,
                Ok(_) => {
                    return Err(bad(format!(
                        "column '{name}': '{f}' is not a finite number"
                    )))
                }
                Err(_) => return Err(bad(format!("column '{name}': '{f}' is not a number"))),
            };
        }
        if let Some(prev) = self.last_t {
            if v[0] <= prev {
                return Err(bad(format!(
                    "column '{}': time {} does not increase (previous: {prev})",
                    self.columns.time, v[0]
                )));
            }
        }
        if self.estimator.is_none() {
            if self.options.step <= 0.0
                && matches!(
                    self.options.kind,
                    crate::log::EstimatorKind::FiniteMemory { .. }
                )
            {
                // Wait for the second sample to know the step; remember this one.
                if let Some(t0) = self.last_t {
                    self.options.step = crate::log::round_step(v[0] - t0);
                } else {
                    self.last_t = Some(v[0]);
                    self.pending = Some(v);
                    self.previous_input = Some(v[2]);
                    return Ok(Some(estimate_row(
                        v[0],
                        v[1],
                        v[2],
                        &algobs::Estimate::NOT_READY,
                    )));
                }
            }
            self.estimator = Some(self.options.build()?);
            if let Some(p) = self.pending.take() {
                let s = Sample::new(p[0], p[1], p[2]);
                self.estimator.as_mut().expect("built").update(s);
            }
        }
        let input = match self.options.input_model {
            InputModel::Smooth => v[2],
            InputModel::ZeroOrderHold => self.previous_input.unwrap_or(v[2]),
        };
        let e = self
            .estimator
            .as_mut()
            .expect("built")
            .update(Sample::new(v[0], v[1], input));
        self.last_t = Some(v[0]);
        self.previous_input = Some(v[2]);
        Ok(Some(estimate_row(v[0], v[1], v[2], &e)))
    }
}
