//! Motor logs: reading them with validation (CSV and MAT-files behind one row parser, [`row`],
//! which `stream` uses too); the estimators they can run are [`crate::run`]'s, running them
//! row by row is [`crate::pipeline`]'s.
//!
//! A log is a table with a time column, a position column and an input column (names chosen by
//! the caller). Reading refuses, with a message naming the file, the line and the column:
//! an empty file, a header without rows, a missing column (listing the columns found), a short
//! row, text that is not a number, NaN or infinity, and a time that does not increase strictly.
//! The time column is the truth: any sampling rate, any (increasing) spacing; each stamp is
//! also kept as read ([`Stamp`]), so that subtracting the first loses no digit.

use crate::words;
use algobs::InputModel;
use std::io;
use std::path::Path;

pub mod align;
pub mod cdr;
pub mod columns;
pub mod csv;
mod decimal;
mod fast;
pub mod mat;
pub mod mat5;
pub mod mcap;
#[cfg(feature = "parquet")]
pub mod parquet;
pub mod routine;
pub mod row;
pub mod source;
pub mod wpilog;

pub use self::columns::log_from_columns;
pub use self::csv::{parse_csv, parse_csv_with, read_csv, CsvRows, LogRow};
pub use self::mat::{parse_mat, parse_mat_with};

/// Names of the three columns of a log.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Columns {
    /// Time column (s).
    pub time: String,
    /// Position column.
    pub position: String,
    /// Input column.
    pub input: String,
    /// The CSV delimiter; `None`: told from the header ([`row::detect_delimiter`]).
    pub delimiter: Option<u8>,
    /// How the input is aligned to the position's stamps where the two are separate streams
    /// (MCAP topics, DataLog entries: [`align`]).
    pub input_model: InputModel,
}

impl Default for Columns {
    fn default() -> Self {
        Self {
            time: "t".into(),
            position: "position".into(),
            input: "input".into(),
            delimiter: None,
            input_model: InputModel::Smooth,
        }
    }
}

/// A validated log.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Log {
    /// Sample times, strictly increasing (under [`BadSamples::Restart`] a row whose time does
    /// not increase is kept, for the pipeline to take as a bad sample).
    pub t: Vec<f64>,
    /// Positions (NaN only for a bad sample accepted by [`BadSamples::Restart`]).
    pub position: Vec<f64>,
    /// Inputs (same).
    pub input: Vec<f64>,
    /// Where each sample came from, for messages: the line of a CSV file, the element (from 1)
    /// of a MAT variable.
    pub line: Vec<u64>,
    /// The time stamps as read, without the rounding of `t` ([`Stamp`]); may be empty (a log
    /// built from its columns), then [`Log::stamp`] takes them from `t`.
    pub stamp: Vec<Stamp>,
}

/// A time stamp kept as an integer part and a fraction, so that the differences of big stamps
/// (Unix-epoch seconds, `t ~ 1.7e9`, where an `f64` keeps only about 2.4e-7 s) lose none of the
/// digits of the text: [`Stamp::since`] computes `(int - int0) + (frac - frac0)`.
///
/// A decimal text (`[+-]digits[.digits]`, at most 18 integer digits) is split at its point and
/// each part parsed on its own; any other number (exponent notation, more digits, a MAT-file's
/// `f64`) is split from its `f64` value (`trunc` and the exact remainder), so it keeps the
/// `f64`'s resolution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stamp {
    /// Whole seconds (in the log's time unit).
    pub int: i64,
    /// The fraction, with the sign of the number, `|frac| < 1`.
    pub frac: f64,
}

impl Stamp {
    /// A stamp from an `f64` (exact split).
    pub fn from_f64(v: f64) -> Self {
        if v.is_finite() && v.abs() < 9.0e18 {
            let i = v.trunc();
            Self {
                int: i as i64,
                frac: v - i,
            }
        } else {
            Self { int: 0, frac: v }
        }
    }

    /// A stamp from a number's text and its parsed value `v` (see the type's documentation).
    pub fn parse(text: &str, v: f64) -> Self {
        let t = text.trim();
        let (neg, body) = match t.as_bytes().first() {
            Some(b'-') => (true, &t[1..]),
            Some(b'+') => (false, &t[1..]),
            _ => (false, t),
        };
        let (ip, fp) = body.split_once('.').unwrap_or((body, ""));
        let digits = |s: &str| s.bytes().all(|b| b.is_ascii_digit());
        if !(digits(ip) && digits(fp)) || ip.len() > 18 || (ip.is_empty() && fp.is_empty()) {
            return Self::from_f64(v);
        }
        let int: i64 = if ip.is_empty() {
            0
        } else {
            match ip.parse() {
                Ok(i) => i,
                Err(_) => return Self::from_f64(v),
            }
        };
        // ".ddd" parses as "0.ddd" does (no allocation per row).
        let frac: f64 = if fp.is_empty() {
            0.0
        } else {
            body[ip.len()..].parse().unwrap_or(0.0)
        };
        if neg {
            Self {
                int: -int,
                frac: -frac,
            }
        } else {
            Self { int, frac }
        }
    }

    /// `self - earlier` in the log's time unit.
    pub fn since(&self, earlier: &Stamp) -> f64 {
        // (The same rounding of the same integer either way; the `i64` one is cheaper.)
        let whole = match self.int.checked_sub(earlier.int) {
            Some(d) => d as f64,
            None => (self.int as i128 - earlier.int as i128) as f64,
        };
        whole + (self.frac - earlier.frac)
    }
}

/// What to do with a bad sample (NaN or infinite position or input) or a gap in time (a step
/// over the maximum gap, `--max-gap`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum BadSamples {
    /// Refuse the log, naming the row (the default).
    #[default]
    Error,
    /// Keep the log; the estimators restart after each bad sample or gap, the output flags the
    /// rows where they restarted, and identification skips the windows that contain one. A row
    /// whose time does not increase is a bad sample too (skipped); a time stamp glitched ahead
    /// is taken as a gap when it comes, and as a bad sample once the next row's time is later
    /// than the one before it ([`crate::pipeline::Prepared::voids_previous`]).
    Restart,
}

impl Log {
    /// A log from its columns (lines numbered from 2, as in a CSV file with a header).
    pub fn from_columns(t: Vec<f64>, position: Vec<f64>, input: Vec<f64>) -> Self {
        let line = (0..t.len() as u64).map(|k| k + 2).collect();
        Self {
            t,
            position,
            input,
            line,
            stamp: Vec::new(),
        }
    }

    /// The time stamp of sample `k` as read ([`Stamp`]).
    pub fn stamp(&self, k: usize) -> Stamp {
        if self.stamp.len() == self.t.len() {
            self.stamp[k]
        } else {
            Stamp::from_f64(self.t[k])
        }
    }

    /// The samples `range` as a log of their own.
    pub fn slice(&self, range: std::ops::Range<usize>) -> Self {
        Self {
            t: self.t[range.clone()].to_vec(),
            position: self.position[range.clone()].to_vec(),
            input: self.input[range.clone()].to_vec(),
            line: self.line[range.clone()].to_vec(),
            stamp: if self.stamp.len() == self.t.len() {
                self.stamp[range].to_vec()
            } else {
                Vec::new()
            },
        }
    }

    /// Whether sample `k` is bad (a NaN or infinite position or input).
    pub fn is_bad(&self, k: usize) -> bool {
        !(self.position[k].is_finite() && self.input[k].is_finite())
    }

    /// The samples that follow a gap: `t[k] - t[k-1] > max_gap`.
    pub fn gaps(&self, max_gap: f64) -> Vec<usize> {
        (1..self.len())
            .filter(|&k| self.t[k] - self.t[k - 1] > max_gap)
            .collect()
    }

    /// Where the estimators must start afresh: after a bad sample, and after a gap (a step over
    /// `max_gap`).
    pub fn restarts(&self, max_gap: f64) -> Vec<bool> {
        let mut r = vec![false; self.len()];
        for k in self.gaps(max_gap) {
            r[k] = true;
        }
        for (k, restart) in r.iter_mut().enumerate().skip(1) {
            if self.is_bad(k - 1) && !self.is_bad(k) {
                *restart = true;
            }
        }
        r
    }

    /// The mean time step, `(t_last - t_first) / (n - 1)` (0 for fewer than two samples).
    pub fn mean_step(&self) -> f64 {
        if self.len() < 2 {
            return 0.0;
        }
        (self.t[self.len() - 1] - self.t[0]) / (self.len() - 1) as f64
    }

    /// The mean of the steps up to `max_gap` (gaps left out); [`Log::mean_step`] when every
    /// step is a gap.
    pub fn mean_step_within(&self, max_gap: f64) -> f64 {
        let (mut sum, mut n) = (0.0, 0usize);
        for w in self.t.windows(2) {
            let d = w[1] - w[0];
            if d <= max_gap {
                sum += d;
                n += 1;
            }
        }
        if n > 0 {
            sum / n as f64
        } else {
            self.mean_step()
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether there is no sample.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
}

/// Why a log could not be read.
#[derive(Debug, thiserror::Error)]
pub enum LogError {
    /// The file could not be opened or read.
    #[error("{source_name}: cannot read: {error}")]
    Io {
        /// The file.
        source_name: String,
        /// What went wrong.
        error: io::Error,
    },
    /// The CSV itself is malformed.
    #[error("{}: malformed CSV: {message}", words::at(source_name, *line))]
    Csv {
        /// The file.
        source_name: String,
        /// 1-based line number.
        line: u64,
        /// The parser's message.
        message: String,
    },
    /// No header line.
    #[error(
        "{source_name}: the file is empty (expected a header line with the columns {expected})"
    )]
    Empty {
        /// The file.
        source_name: String,
        /// The columns looked for.
        expected: String,
    },
    /// A header but no data.
    #[error("{}the file has a header but no data rows", words::of(source_name))]
    NoRows {
        /// The file.
        source_name: String,
    },
    /// A requested column is not in the header.
    #[error(
        "{}no column named '{column}' ({role}); the columns found are: {found}{hint}",
        words::of(source_name)
    )]
    MissingColumn {
        /// The file.
        source_name: String,
        /// The name looked for.
        column: String,
        /// Which of time, position, input it was for.
        role: &'static str,
        /// The header's columns, comma-separated.
        found: String,
        /// What may be meant ([`row::MissingColumn::hint`]).
        hint: Box<row::ColumnHint>,
    },
    /// A requested variable is not in a MAT-file.
    #[error(
        "{source_name}: no variable named '{variable}' ({role}); the variables found are: {found} (a struct's field as s.t, a matrix's column as data:1); give its name with {}",
        words::name(words::Opt::column_for(role))
    )]
    MissingVariable {
        /// The file.
        source_name: String,
        /// The name looked for.
        variable: String,
        /// Which of time, position, input it was for.
        role: &'static str,
        /// The file's variables (and struct fields), comma-separated.
        found: String,
    },
    /// A row refused as a whole (more fields than the header, text that is not UTF-8, the
    /// data ending inside it): the same words as `stream`'s.
    #[error("{}: {reason}", words::at(source_name, *line))]
    BadRow {
        /// The file.
        source_name: String,
        /// 1-based line number.
        line: u64,
        /// What is wrong.
        reason: String,
    },
    /// The delimiter cannot be told from the header.
    #[error("{source_name}: {reason}")]
    Delimiter {
        /// The file.
        source_name: String,
        /// Why.
        reason: String,
    },
    /// A row has fewer fields than the header.
    #[error("{}: the row has {found} fields, the header has {expected} ({} is missing)", words::at(source_name, *line), words::column(source_name, column))]
    ShortRow {
        /// The file.
        source_name: String,
        /// 1-based line number.
        line: u64,
        /// Fields in the row.
        found: usize,
        /// Fields in the header.
        expected: usize,
        /// The first missing column.
        column: String,
    },
    /// A field is not a number.
    #[error(
        "{}, {}: '{text}' is not a number{}",
        words::at(source_name, *line),
        words::column(source_name, column),
        row::number_hint(text)
    )]
    NotANumber {
        /// The file.
        source_name: String,
        /// 1-based line number.
        line: u64,
        /// The column.
        column: String,
        /// The text found.
        text: String,
    },
    /// A field is NaN or infinite (or overflows).
    #[error("{}, {}: '{text}' is not a finite number", words::at(source_name, *line), words::column(source_name, column))]
    NotFinite {
        /// The file.
        source_name: String,
        /// 1-based line number.
        line: u64,
        /// The column.
        column: String,
        /// The text found.
        text: String,
    },
    /// Not a readable level-5 MAT-file.
    #[error("{source_name}: not a readable MATLAB level-5 MAT-file: {reason}")]
    NotMat {
        /// The file.
        source_name: String,
        /// Why.
        reason: String,
    },
    /// A MAT variable is not a vector (or its length differs from the time's).
    #[error("{source_name}: variable '{variable}' has the wrong shape ({shape}); expected a vector as long as the time")]
    WrongShape {
        /// The file.
        source_name: String,
        /// The variable.
        variable: String,
        /// Its shape.
        shape: String,
    },
    /// A MAT variable is not real numeric data.
    #[error("{source_name}: variable '{variable}' is not a real numeric array")]
    WrongType {
        /// The file.
        source_name: String,
        /// The variable.
        variable: String,
    },
    /// A named stream (an MCAP topic's field, a DataLog entry) is not in the log.
    #[error(
        "{source_name}: no {kind} named '{name}' ({role}); the log holds: {found}; give one with {}",
        words::name(words::Opt::column_for(role))
    )]
    MissingStream {
        /// The file.
        source_name: String,
        /// What was looked for: "topic field", "entry".
        kind: &'static str,
        /// The name looked for (quoted with [`row::preview`]).
        name: String,
        /// Which of position, input it was for.
        role: &'static str,
        /// What the log holds ([`row::preview_list`]).
        found: String,
    },
    /// Not a readable file of its format (MCAP, DataLog, Parquet).
    #[error("{source_name}: not a readable {format} file: {reason}")]
    NotReadable {
        /// The file.
        source_name: String,
        /// The format.
        format: &'static str,
        /// Why.
        reason: String,
    },
    /// Position and input streams that share no time: no position stamp has an input.
    #[error("{source_name}: no position sample of '{position}' ({} samples) has an input of '{input}' ({} samples) at or before its time (the streams do not overlap in time)", counts[0], counts[1])]
    NoOverlap {
        /// The file.
        source_name: String,
        /// The position stream.
        position: String,
        /// The input stream.
        input: String,
        /// Their numbers of samples.
        counts: [usize; 2],
    },
    /// Time does not increase strictly.
    #[error("{}, {}: time {value} does not increase (previous{}: {previous}); times must be strictly increasing", words::at(source_name, *line), words::column(source_name, column), if source_name == words::ARRAYS { "" } else { " row" })]
    TimeNotIncreasing {
        /// The file.
        source_name: String,
        /// 1-based line number.
        line: u64,
        /// The time column.
        column: String,
        /// This row's time.
        value: f64,
        /// The previous row's time.
        previous: f64,
    },
}

/// Read a log from a file: a MATLAB level-5 MAT-file, an MCAP file (ROS 2 messages), a WPILib
/// DataLog or a Parquet file (each by its first bytes, whatever the name), or CSV.
pub fn read_log(path: &Path, columns: &Columns) -> Result<Log, LogError> {
    read_log_with(path, columns, BadSamples::Error)
}

/// [`read_log`] with a policy for bad samples (NaN or infinite positions or inputs); gaps in
/// time are judged by [`crate::pipeline`] (`--max-gap`). `path` may be `-` (standard input),
/// a pipe or a FIFO ([`source::open`]: read once), and gzip-compressed.
pub fn read_log_with(path: &Path, columns: &Columns, policy: BadSamples) -> Result<Log, LogError> {
    read_source(source::open(path)?, columns, policy)
}

/// The whole log from an opened [`source::Source`].
pub fn read_source(
    src: source::Source,
    columns: &Columns,
    policy: BadSamples,
) -> Result<Log, LogError> {
    let name = src.name.clone();
    match src.format {
        source::Format::Mat => parse_mat_with(&name, &src.bytes()?, columns, policy),
        source::Format::Csv => parse_csv_with(&name, src.reader, columns, policy),
        source::Format::Mcap => mcap::parse_mcap(&name, &src.bytes()?, columns, policy),
        source::Format::Wpilog => wpilog::parse_wpilog(&name, &src.bytes()?, columns, policy),
        #[cfg(feature = "parquet")]
        source::Format::Parquet => parquet::parse_parquet(&name, src.bytes()?, columns, policy),
        #[cfg(not(feature = "parquet"))]
        source::Format::Parquet => Err(LogError::NotReadable {
            source_name: name,
            format: "Parquet",
            reason:
                "this build of algobs has no Parquet reader (its feature `parquet` was left out)"
                    .into(),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Log, LogError> {
        parse_csv("log.csv", text.as_bytes(), &Columns::default())
    }

    #[test]
    fn reads_a_log_in_any_column_order() {
        let log = parse("input,t,position,extra\n1,0,5,x\n2,0.5,6,y\n").unwrap();
        assert_eq!(log.t, vec![0.0, 0.5]);
        assert_eq!(log.position, vec![5.0, 6.0]);
        assert_eq!(log.input, vec![1.0, 2.0]);
    }

    #[test]
    fn bad_logs_name_the_line_and_column() {
        let msg = |t: &str| parse(t).unwrap_err().to_string();
        assert!(msg("").contains("empty"), "{}", msg(""));
        assert!(msg("t,position,input\n").contains("no data rows"));
        let m = msg("t,pos,input\n0,1,2\n");
        assert!(
            m.contains("'position'") && m.contains("t, pos, input"),
            "{m}"
        );
        let m = msg("t,position,input\n0,1,2\n0.1,abc,2\n");
        assert!(
            m.contains("line 3") && m.contains("'position'") && m.contains("abc"),
            "{m}"
        );
        let m = msg("t,position,input\n0,1,NaN\n");
        assert!(
            m.contains("line 2") && m.contains("'input'") && m.contains("finite"),
            "{m}"
        );
        let m = msg("t,position,input\n0,1,1e999\n");
        assert!(m.contains("finite"), "{m}");
        let m = msg("t,position,input\n0,1,2\n0,1,2\n");
        assert!(
            m.contains("line 3") && m.contains("does not increase"),
            "{m}"
        );
        let m = msg("t,position,input\n0,1,2\n-1,1,2\n");
        assert!(
            m.contains("line 3") && m.contains("does not increase"),
            "{m}"
        );
        let m = msg("t,position,input\n0,1,2\n0.1,1\n");
        assert!(m.contains("line 3") && m.contains("'input'"), "{m}");
    }
}
