//! Line-by-line estimation for a live rig: CSV in (header first), CSV out, constant memory.
//!
//! Each data line goes through the same per-sample path as `estimate`'s rows
//! ([`crate::pipeline::Pipeline`]), so the output is byte for byte what `estimate` writes for
//! the same log and options, one line out per line in, and a rig can pipe its samples through
//! `algobs stream` and read the estimates back as they come.
//!
//! With [`Stream::set_two_sided`] the rows come out a fixed lag behind, with the two-sided
//! estimate of `estimate --two-sided`, byte for byte where `estimate` accepts the options (a
//! stream cannot refuse a window longer than twice a log it has not seen: rows of a segment
//! shorter than half the window get no estimate and the warning says so)
//! ([`crate::two_sided::Lagged`]); a line in may then give no row or several, and
//! [`Stream::finish`] gives the last ones.

use crate::pipeline::{Pipeline, PipelineError, Prep};
use crate::read::row::{self, FieldError, Header};
use crate::read::{BadSamples, Columns, Stamp};
use crate::run::EstimateOptions;
use crate::two_sided::{self, Lagged, Row};
use algobs::finite_memory::TwoSidedEstimate;
use algobs::ParamError;

/// A line that could not be used.
#[derive(Debug, thiserror::Error)]
pub enum StreamError {
    /// The header lacks a column.
    #[error(
        "stdin: no column named '{column}' ({role}) in the header; the columns found are: {found}{hint}"
    )]
    MissingColumn {
        /// The column.
        column: String,
        /// Its role.
        role: &'static str,
        /// The header's columns.
        found: String,
        /// What may be meant ([`row::MissingColumn::hint`]).
        hint: String,
    },
    /// The header line cannot be used (an ambiguous delimiter, text that is not UTF-8).
    #[error("stdin: line {line}: {reason}")]
    Header {
        /// 1-based line number.
        line: u64,
        /// What is wrong.
        reason: String,
    },
    /// A data line is bad; the stream goes on without it unless asked to stop.
    #[error("stdin: line {line}: {reason}")]
    BadLine {
        /// 1-based line number.
        line: u64,
        /// What is wrong, naming the column.
        reason: String,
    },
    /// A row that stops the run (a gap, a wrap jump, a window too short for the step).
    #[error(transparent)]
    Pipeline(#[from] PipelineError),
    /// A row the two-sided estimate cannot take (it stops the run).
    #[error("stdin: line {line}: {source}")]
    TwoSided {
        /// 1-based line number.
        line: u64,
        /// Why.
        source: ParamError,
    },
}

/// The streaming state: column positions, the pipeline, the previous time stamp.
pub struct Stream {
    idx: Option<[Option<usize>; 3]>,
    /// The header's number of columns.
    width: usize,
    /// The fields of the current line (kept to reuse its buffers).
    record: csv::StringRecord,
    splitter: row::Splitter,
    columns: Columns,
    pipeline: Pipeline,
    policy: BadSamples,
    line: u64,
    last: Option<Stamp>,
    last_t: f64,
    /// The nominal step, which also times the rows when the header has no time column.
    step: Option<f64>,
    time_scale: f64,
    /// Rows used so far.
    rows: u64,
    /// `--two-sided`: the rows waiting for their estimates, and the count without one.
    two_sided: Option<Lagged>,
    two_sided_missing: usize,
    /// `--std`: the `velocity_std` column, with the position noise if given.
    std: Option<Option<f64>>,
}

impl Stream {
    /// A stream for these columns, estimator options and preprocessing. With a nominal step
    /// (`prep.step`) and a header without the time column, row `k` is at `k * step` seconds
    /// (a rig that does not send time; the echoed `t` is that time).
    pub fn new(columns: Columns, options: EstimateOptions, prep: Prep) -> Self {
        Self {
            idx: None,
            width: 0,
            record: csv::StringRecord::new(),
            splitter: row::Splitter::new(),
            columns,
            pipeline: Pipeline::new(options, prep, "stdin"),
            policy: prep.policy,
            line: 0,
            last: None,
            last_t: 0.0,
            step: prep.step,
            time_scale: prep.time_scale.unwrap_or(1.0),
            rows: 0,
            two_sided: None,
            two_sided_missing: 0,
            std: None,
        }
    }

    /// Check the given model against the stream's first seconds
    /// ([`crate::pipeline::check::ModelCheck`]; the verdict from [`Pipeline::take_mismatch`]).
    pub fn check_model(&mut self) {
        self.pipeline.check_model();
    }

    /// Give the two-sided estimate of `estimate --two-sided`, a fixed lag behind the input
    /// (see the module docs); an error for options without one
    /// ([`crate::two_sided::check`]).
    pub fn set_two_sided(&mut self) -> Result<(), ParamError> {
        self.two_sided = Some(Lagged::new(self.pipeline.options())?);
        Ok(())
    }

    /// Add the column `velocity_std` (`--std`): the velocity's bound times `noise`, or for
    /// the two-sided estimate without `noise` each window's residual
    /// ([`two_sided::velocity_std_text`]). The causal estimate needs `noise` and options with
    /// `bounds`.
    pub fn set_std(&mut self, noise: Option<f64>) {
        self.std = Some(noise);
    }

    /// The output's header.
    pub fn header(&self) -> String {
        let mut h = self.pipeline.header(false);
        if self.std.is_some() {
            h += ",velocity_std";
        }
        h
    }

    /// The warning on the rows without an estimate so far (the pipeline's, or the two-sided
    /// estimate's).
    pub fn missing_summary(&self) -> Option<String> {
        if self.two_sided.is_some() {
            two_sided::missing_warning(self.two_sided_missing, self.rows as usize)
        } else {
            self.pipeline.missing_summary()
        }
    }

    /// The end of the input: the rows still waiting for their two-sided estimates, one per
    /// line (`None` when there are none).
    pub fn finish(&mut self) -> Result<Option<String>, StreamError> {
        self.rows_out(None)
    }

    /// The rows that `row` (`None`: the end of the input) completes, one per line (`None`
    /// when there are none): `row` itself without `--two-sided`.
    fn rows_out(&mut self, row: Option<Row>) -> Result<Option<String>, StreamError> {
        let line = self.line;
        let mut text = String::with_capacity(112);
        let Self {
            two_sided,
            pipeline,
            std,
            two_sided_missing,
            ..
        } = self;
        let mut done = |row: Row, e| {
            Self::add_row(&mut text, pipeline, *std, two_sided_missing, &row, e);
        };
        match (two_sided, row) {
            (None, Some(row)) => {
                done(row, None);
                Ok(())
            }
            (None, None) => Ok(()),
            (Some(lag), Some(row)) => lag.push(row, &mut |row, e| done(row, Some(e))),
            (Some(lag), None) => lag.finish(&mut |row, e| done(row, Some(e))),
        }
        .map_err(|source| StreamError::TwoSided { line, source })?;
        Ok((!text.is_empty()).then_some(text))
    }

    /// One output row's text into `text` (a line end before it if `text` has rows).
    fn add_row(
        text: &mut String,
        pipeline: &Pipeline,
        std: Option<Option<f64>>,
        missing: &mut usize,
        row: &Row,
        two_sided: Option<Option<TwoSidedEstimate>>,
    ) {
        if !text.is_empty() {
            text.push('\n');
        }
        let [t, x, u] = row.echo;
        pipeline.push_line(text, t, x, u, &row.output, None);
        if let Some(noise) = std {
            text.push(',');
            let ts = two_sided.as_ref().map(|e| e.as_ref());
            text.push_str(&two_sided::velocity_std_text(&row.output, ts, noise));
        }
        if two_sided.is_some() && !row.output.estimate.ready {
            *missing += 1;
        }
    }

    /// The pipeline (warnings, counts of missing estimates).
    pub fn pipeline(&mut self) -> &mut Pipeline {
        &mut self.pipeline
    }

    /// Feed one line (with or without its line end); `Ok(Some(rows))` is the text to print
    /// (one row per line in; with [`Stream::set_two_sided`] the rows this line completes, one
    /// or more lines), `Ok(None)` for the header, a blank line or a comment (`#`), or a row
    /// that waits, `Err(BadLine)` for a line that was not used (the state is unchanged, the
    /// stream can go on), any other `Err` stops the run ([`Stream::finish`] still gives the
    /// rows that wait, as the end of their segment).
    pub fn push(&mut self, text: &str) -> Result<Option<String>, StreamError> {
        self.push_line(text.as_bytes(), false)
    }

    /// [`Stream::push`] for a line's bytes as read, line end included: a field that is not
    /// UTF-8 and a data line without a line end (the input ended inside it) are bad lines, in
    /// the words of the file reader's errors.
    pub fn push_bytes(&mut self, line: &[u8]) -> Result<Option<String>, StreamError> {
        self.push_line(line, true)
    }

    fn push_line(&mut self, text: &[u8], needs_end: bool) -> Result<Option<String>, StreamError> {
        self.line += 1;
        let line = self.line;
        let bad = |reason: String| StreamError::BadLine { line, reason };
        let Some(idx) = self.idx else {
            if row::is_skipped_line(text) {
                return Ok(None);
            }
            let header_err = |reason| StreamError::Header { line, reason };
            let d = row::detect_delimiter(text, self.columns.delimiter).map_err(header_err)?;
            self.splitter = row::Splitter::with_delimiter(d);
            let record = &mut self.record;
            self.splitter
                .split_bytes(text, record)
                .map_err(header_err)?;
            let header = Header::new(record);
            self.width = header.len();
            let find = |c: &str, role| {
                header
                    .find(c, role)
                    .map_err(|m| StreamError::MissingColumn {
                        column: m.column,
                        role: m.role,
                        found: m.found,
                        hint: m.hint,
                    })
            };
            let time = match (find(&self.columns.time, "time"), self.step) {
                (Ok(i), _) => Some(i),
                // No time column: with a step, row k is at k * step.
                (Err(_), Some(_)) => None,
                (Err(e), None) => return Err(e),
            };
            self.idx = Some([
                time,
                Some(find(&self.columns.position, "position")?),
                Some(find(&self.columns.input, "input")?),
            ]);
            return Ok(None);
        };
        let record = &mut self.record;
        self.splitter.split_bytes(text, record).map_err(bad)?;
        if row::is_blank(record) {
            return Ok(None);
        }
        if record.len() > self.width {
            return Err(bad(row::long_row(record.len(), self.width)));
        }
        let names = [
            &self.columns.time,
            &self.columns.position,
            &self.columns.input,
        ];
        // Synthesised time, in seconds: the time scale does not apply.
        let h = self.step.unwrap_or(1.0) / self.time_scale;
        let r = row::parse_row(record, idx, self.rows as f64 * h, self.policy).map_err(|e| {
            bad(match e {
                FieldError::Short { column, found } => format!(
                    "column '{}' is missing (the row has {found} fields)",
                    names[column]
                ),
                FieldError::NotANumber { column, text } => format!(
                    "column '{}': '{text}' is not a number{}",
                    names[column],
                    row::number_hint(&text)
                ),
                FieldError::NotFinite { column, text } => {
                    format!(
                        "column '{}': '{text}' is not a finite number",
                        names[column]
                    )
                }
            })
        })?;
        let (v, stamp) = (r.values, r.stamp);
        // (Under BadSamples::Restart the pipeline takes such a row as a bad one.)
        if let (Some(prev), BadSamples::Error) = (self.last, self.policy) {
            if stamp.since(&prev) <= 0.0 {
                return Err(bad(format!(
                    "column '{}': time {} does not increase (previous: {})",
                    self.columns.time, v[0], self.last_t
                )));
            }
        }
        if needs_end && !text.ends_with(b"\n") && !text.ends_with(b"\r") {
            return Err(bad(row::NO_LINE_END.into()));
        }
        let out = self.pipeline.push(line, stamp, v[1], v[2])?;
        self.rows += 1;
        self.last = Some(stamp);
        self.last_t = v[0];
        let row = Row {
            echo: [v[0], v[1], v[2]],
            output: out,
        };
        // (With --two-sided the row may wait: then the caller prints nothing for now.)
        self.rows_out(Some(row))
    }
}
