//! Motor logs: reading them with validation, and the estimators they can run (running them is
//! [`crate::pipeline`]'s, row by row).
//!
//! A log is a table with a time column, a position column and an input column (names chosen by
//! the caller). Reading refuses, with a message naming the file, the line and the column:
//! an empty file, a header without rows, a missing column (listing the columns found), a short
//! row, text that is not a number, NaN or infinity, and a time that does not increase strictly.
//! The time column is the truth: any sampling rate, any (increasing) spacing; each stamp is
//! also kept as read ([`Stamp`]), so that subtracting the first loses no digit.

use algobs::{
    AlgebraicConfig, AlgebraicObserver, BackwardDifference, Estimate, FiniteMemoryConfig,
    FiniteMemoryObserver, InputModel, MotorParams, ParamError, Sample, StateEstimator,
};
use std::fmt;
use std::io::{self, Read, Write};
use std::path::Path;

use crate::output::number;

/// Names of the three columns of a log.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Columns {
    /// Time column (s).
    pub time: String,
    /// Position column.
    pub position: String,
    /// Input column.
    pub input: String,
}

impl Default for Columns {
    fn default() -> Self {
        Self {
            time: "t".into(),
            position: "position".into(),
            input: "input".into(),
        }
    }
}

/// A validated log.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Log {
    /// Sample times, strictly increasing.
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
        let frac: f64 = if fp.is_empty() {
            0.0
        } else {
            format!("0.{fp}").parse().unwrap_or(0.0)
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
        (self.int as i128 - earlier.int as i128) as f64 + (self.frac - earlier.frac)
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
    /// rows where they restarted, and identification skips the windows that contain one.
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
    #[error("{source_name}: line {line}: malformed CSV: {message}")]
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
    #[error("{source_name}: the file has a header but no data rows")]
    NoRows {
        /// The file.
        source_name: String,
    },
    /// A requested column is not in the header.
    #[error("{source_name}: no column named '{column}' ({role}); the columns found are: {found}")]
    MissingColumn {
        /// The file.
        source_name: String,
        /// The name looked for.
        column: String,
        /// Which of time, position, input it was for.
        role: &'static str,
        /// The header's columns, comma-separated.
        found: String,
    },
    /// A row has fewer fields than the header.
    #[error("{source_name}: line {line}: the row has {found} fields, the header has {expected} (column '{column}' is missing)")]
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
    #[error("{source_name}: line {line}, column '{column}': '{text}' is not a number")]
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
    #[error("{source_name}: line {line}, column '{column}': '{text}' is not a finite number")]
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
    /// Time does not increase strictly.
    #[error("{source_name}: line {line}, column '{column}': time {value} does not increase (previous row: {previous}); times must be strictly increasing")]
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

/// Read a log from a file: a MATLAB level-5 MAT-file (by its header, whatever the name) or CSV.
pub fn read_log(path: &Path, columns: &Columns) -> Result<Log, LogError> {
    read_log_with(path, columns, BadSamples::Error)
}

/// [`read_log`] with a policy for bad samples (NaN or infinite positions or inputs); gaps in
/// time are judged by [`crate::pipeline`] (`--max-gap`).
pub fn read_log_with(path: &Path, columns: &Columns, policy: BadSamples) -> Result<Log, LogError> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|error| LogError::Io {
        source_name: name.clone(),
        error,
    })?;
    let looks_mat = bytes.starts_with(b"MATLAB 5.0 MAT-file")
        || path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("mat"));
    let log = if looks_mat {
        parse_mat_with(&name, &bytes, columns, policy)?
    } else {
        parse_csv_with(&name, bytes.as_slice(), columns, policy)?
    };
    Ok(log)
}

/// Read a MATLAB level-5 MAT-file: the three columns name variables, each a real numeric vector
/// of the same length.
pub fn parse_mat(source_name: &str, bytes: &[u8], columns: &Columns) -> Result<Log, LogError> {
    parse_mat_with(source_name, bytes, columns, BadSamples::Error)
}

/// [`parse_mat`] with a policy for bad samples (NaN or infinite positions or inputs).
pub fn parse_mat_with(
    source_name: &str,
    bytes: &[u8],
    columns: &Columns,
    policy: BadSamples,
) -> Result<Log, LogError> {
    let name = || source_name.to_string();
    if !bytes.starts_with(b"MATLAB 5.0 MAT-file") || bytes.len() < 128 {
        return Err(LogError::NotMat {
            source_name: name(),
            reason: "it does not start with a level-5 MAT-file header ('MATLAB 5.0 MAT-file', 128 bytes)".into(),
        });
    }
    check_mat_elements(bytes).map_err(|reason| LogError::NotMat {
        source_name: name(),
        reason,
    })?;
    // The parser is a dependency: a panic inside it on hostile bytes must not take the tool down.
    let parsed = std::panic::catch_unwind(|| matfile::MatFile::parse(bytes));
    let mat = match parsed {
        Ok(Ok(m)) => m,
        Ok(Err(e)) => {
            return Err(LogError::NotMat {
                source_name: name(),
                reason: format!("it is truncated or corrupt ({e})"),
            })
        }
        Err(_) => {
            return Err(LogError::NotMat {
                source_name: name(),
                reason: "it is corrupt (the MAT parser failed)".into(),
            })
        }
    };
    let found = || {
        mat.arrays()
            .iter()
            .map(|a| a.name().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut vectors = Vec::new();
    for (col, role) in [
        (&columns.time, "time"),
        (&columns.position, "position"),
        (&columns.input, "input"),
    ] {
        let arr = mat
            .find_by_name(col)
            .ok_or_else(|| LogError::MissingColumn {
                source_name: name(),
                column: col.clone(),
                role,
                found: found(),
            })?;
        let size = arr.size().clone();
        let is_vector = size.len() == 2 && (size[0] == 1 || size[1] == 1) || size.len() == 1;
        let shape = size
            .iter()
            .map(|d| d.to_string())
            .collect::<Vec<_>>()
            .join("x");
        if !is_vector {
            return Err(LogError::WrongShape {
                source_name: name(),
                variable: col.clone(),
                shape,
            });
        }
        let data = real_f64(arr.data()).ok_or_else(|| LogError::WrongType {
            source_name: name(),
            variable: col.clone(),
        })?;
        vectors.push(data);
    }
    let len = vectors[0].len();
    for (v, col) in vectors
        .iter()
        .zip([&columns.time, &columns.position, &columns.input])
    {
        if v.len() != len {
            return Err(LogError::WrongShape {
                source_name: name(),
                variable: col.clone(),
                shape: format!("{} elements where '{}' has {len}", v.len(), columns.time),
            });
        }
    }
    let mut log = Log::default();
    for k in 0..len {
        let row = k as u64 + 1;
        for (j, (v, col)) in vectors
            .iter()
            .zip([&columns.time, &columns.position, &columns.input])
            .enumerate()
        {
            // A bad position or input is kept for BadSamples::Restart; a bad time never is.
            if !v[k].is_finite() && (j == 0 || policy == BadSamples::Error) {
                return Err(LogError::NotFinite {
                    source_name: name(),
                    line: row,
                    column: col.clone(),
                    text: v[k].to_string(),
                });
            }
        }
        if let Some(&prev) = log.t.last() {
            if vectors[0][k] <= prev {
                return Err(LogError::TimeNotIncreasing {
                    source_name: name(),
                    line: row,
                    column: columns.time.clone(),
                    value: vectors[0][k],
                    previous: prev,
                });
            }
        }
        log.t.push(vectors[0][k]);
        log.stamp.push(Stamp::from_f64(vectors[0][k]));
        log.position.push(vectors[1][k]);
        log.input.push(vectors[2][k]);
        log.line.push(row);
    }
    if log.is_empty() {
        return Err(LogError::NoRows {
            source_name: name(),
        });
    }
    Ok(log)
}

/// Walk the top-level data elements of a level-5 MAT-file: each declared size must fit in the
/// file (the parser itself silently drops a truncated last variable).
fn check_mat_elements(bytes: &[u8]) -> Result<(), String> {
    let little = match &bytes[126..128] {
        b"IM" => true,
        b"MI" => false,
        _ => return Err("its endianness indicator is neither 'IM' nor 'MI'".into()),
    };
    let word = |b: &[u8]| {
        let a = [b[0], b[1], b[2], b[3]];
        if little {
            u32::from_le_bytes(a)
        } else {
            u32::from_be_bytes(a)
        }
    };
    let mut at = 128usize;
    while at < bytes.len() {
        if bytes.len() - at < 8 {
            return Err(format!(
                "it is truncated: {} stray bytes at offset {at}",
                bytes.len() - at
            ));
        }
        let kind = word(&bytes[at..at + 4]);
        let size = word(&bytes[at + 4..at + 8]) as usize;
        let end = at.checked_add(8).and_then(|x| x.checked_add(size));
        match end {
            // Compressed elements (miCOMPRESSED, 15) are not padded to 8 bytes; others are.
            Some(e) if e <= bytes.len() => at = if kind == 15 { e } else { e.div_ceil(8) * 8 },
            _ => {
                return Err(format!(
                    "it is truncated: the element at offset {at} declares {size} bytes, {} remain",
                    bytes.len() - at - 8
                ))
            }
        }
    }
    Ok(())
}

/// A real numeric array as f64; None for complex data.
fn real_f64(d: &matfile::NumericData) -> Option<Vec<f64>> {
    use matfile::NumericData as N;
    fn conv<T: Copy + Into<f64>>(real: &[T], imag: &Option<Vec<T>>) -> Option<Vec<f64>> {
        imag.is_none()
            .then(|| real.iter().map(|&x| x.into()).collect())
    }
    match d {
        N::Double { real, imag } => conv(real, imag),
        N::Single { real, imag } => conv(real, imag),
        N::Int8 { real, imag } => conv(real, imag),
        N::UInt8 { real, imag } => conv(real, imag),
        N::Int16 { real, imag } => conv(real, imag),
        N::UInt16 { real, imag } => conv(real, imag),
        N::Int32 { real, imag } => conv(real, imag),
        N::UInt32 { real, imag } => conv(real, imag),
        N::Int64 { real, imag } => imag
            .is_none()
            .then(|| real.iter().map(|&x| x as f64).collect()),
        N::UInt64 { real, imag } => imag
            .is_none()
            .then(|| real.iter().map(|&x| x as f64).collect()),
    }
}

/// Read a CSV log from a file.
pub fn read_csv(path: &Path, columns: &Columns) -> Result<Log, LogError> {
    let name = path.display().to_string();
    let file = std::fs::File::open(path).map_err(|error| LogError::Io {
        source_name: name.clone(),
        error,
    })?;
    parse_csv(&name, file, columns)
}

/// Read a CSV log from any reader; `source_name` names it in errors.
pub fn parse_csv(source_name: &str, reader: impl Read, columns: &Columns) -> Result<Log, LogError> {
    parse_csv_with(source_name, reader, columns, BadSamples::Error)
}

/// [`parse_csv`] with a policy for bad samples (NaN or infinite positions or inputs).
pub fn parse_csv_with(
    source_name: &str,
    reader: impl Read,
    columns: &Columns,
    policy: BadSamples,
) -> Result<Log, LogError> {
    let mut rdr = csv::ReaderBuilder::new()
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(reader);
    let name = || source_name.to_string();
    let csv_err = |e: csv::Error| match e.kind() {
        csv::ErrorKind::Io(_) => LogError::Io {
            source_name: name(),
            error: io::Error::other(e.to_string()),
        },
        _ => LogError::Csv {
            source_name: name(),
            line: e.position().map_or(0, |p| p.line()),
            message: e.to_string(),
        },
    };
    let header = rdr.headers().map_err(csv_err)?.clone();
    if header.is_empty() || (header.len() == 1 && header[0].is_empty()) {
        return Err(LogError::Empty {
            source_name: name(),
            expected: format!("{}, {}, {}", columns.time, columns.position, columns.input),
        });
    }
    let find = |col: &str, role: &'static str| {
        header
            .iter()
            .position(|h| h == col)
            .ok_or_else(|| LogError::MissingColumn {
                source_name: name(),
                column: col.to_string(),
                role,
                found: header.iter().collect::<Vec<_>>().join(", "),
            })
    };
    let idx = [
        find(&columns.time, "time")?,
        find(&columns.position, "position")?,
        find(&columns.input, "input")?,
    ];
    let names = [&columns.time, &columns.position, &columns.input];
    let mut log = Log::default();
    let mut record = csv::StringRecord::new();
    while rdr.read_record(&mut record).map_err(csv_err)? {
        let line = record.position().map_or(0, |p| p.line());
        if record.len() == 1 && record[0].is_empty() {
            continue; // blank line
        }
        let mut vals = [0.0; 3];
        let mut stamp = Stamp::from_f64(0.0);
        for (j, (&i, col)) in idx.iter().zip(names).enumerate() {
            let text = record.get(i).ok_or_else(|| LogError::ShortRow {
                source_name: name(),
                line,
                found: record.len(),
                expected: header.len(),
                column: col.clone(),
            })?;
            vals[j] =
                parse_number(text, j > 0 && policy == BadSamples::Restart).map_err(|finite| {
                    let (source_name, column, text) = (name(), col.clone(), text.to_string());
                    if finite {
                        LogError::NotANumber {
                            source_name,
                            line,
                            column,
                            text,
                        }
                    } else {
                        LogError::NotFinite {
                            source_name,
                            line,
                            column,
                            text,
                        }
                    }
                })?;
            if j == 0 {
                stamp = Stamp::parse(text, vals[0]);
            }
        }
        if let (Some(&prev), Some(prev_stamp)) = (log.t.last(), log.stamp.last()) {
            if stamp.since(prev_stamp) <= 0.0 {
                return Err(LogError::TimeNotIncreasing {
                    source_name: name(),
                    line,
                    column: columns.time.clone(),
                    value: vals[0],
                    previous: prev,
                });
            }
        }
        log.t.push(vals[0]);
        log.stamp.push(stamp);
        log.position.push(vals[1]);
        log.input.push(vals[2]);
        log.line.push(line);
    }
    if log.is_empty() {
        return Err(LogError::NoRows {
            source_name: name(),
        });
    }
    Ok(log)
}

/// Parse a finite number (or any number when `allow_non_finite`); `Err(true)` for text that is
/// not a number, `Err(false)` for NaN, infinity or overflow.
fn parse_number(text: &str, allow_non_finite: bool) -> Result<f64, bool> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() || allow_non_finite => Ok(v),
        Ok(_) => Err(false),
        Err(_) => Err(true),
    }
}

/// The estimators `estimate` can run on a log.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EstimatorKind {
    /// The sliding-window observer ([`FiniteMemoryObserver`]) with this window (s); an infinite
    /// window is the growing-window observer ([`algobs::GrowingWindowObserver`]).
    FiniteMemory {
        /// Window length (s).
        window: f64,
    },
    /// The paper's algebraic observer ([`AlgebraicObserver`]).
    Algebraic,
    /// The backward difference ([`BackwardDifference`]).
    BackwardDifference,
}

impl fmt::Display for EstimatorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EstimatorKind::FiniteMemory { window } => {
                write!(f, "finite-memory (window {window} s)")
            }
            EstimatorKind::Algebraic => f.write_str("algebraic"),
            EstimatorKind::BackwardDifference => f.write_str("backward-difference"),
        }
    }
}

/// How to estimate from a log.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EstimateOptions {
    /// Which estimator.
    pub kind: EstimatorKind,
    /// The motor model.
    pub params: MotorParams,
    /// Start-up time of the algebraic observer (s).
    pub startup: f64,
    /// How the input acts between samples. For [`InputModel::ZeroOrderHold`] the log's row `k`
    /// is taken as the value output at `t[k]` and held until `t[k+1]`.
    pub input_model: InputModel,
    /// Coulomb coefficient for the finite-memory observer's friction-switch model (0: none).
    pub coulomb: f64,
    /// Velocity below which the finite-memory observer takes the motor as at rest.
    pub direction_threshold: f64,
    /// Nominal sampling step of the finite-memory observer (s): it sizes the observer's
    /// buffers; the estimates use the samples' own times. 0: the log's first interval
    /// ([`crate::pipeline::Pipeline`]).
    pub step: f64,
}

impl EstimateOptions {
    /// Options for `kind` on motor `params` with the defaults (start-up 0.05 s, smooth input).
    pub fn new(kind: EstimatorKind, params: MotorParams) -> Self {
        Self {
            kind,
            params,
            startup: AlgebraicConfig::DEFAULT_STARTUP,
            input_model: InputModel::Smooth,
            coulomb: 0.0,
            direction_threshold: 0.0,
            step: 0.0,
        }
    }

    /// The streaming estimator these options describe (`step` must be set for finite memory).
    pub fn build(&self) -> Result<Box<dyn StateEstimator>, ParamError> {
        Ok(match self.kind {
            EstimatorKind::FiniteMemory { window } if window == f64::INFINITY => {
                let mut c = algobs::GrowingWindowConfig::new(self.params);
                c.input_model = self.input_model;
                c.direction_threshold = self.direction_threshold;
                c.startup = self.startup;
                Box::new(algobs::GrowingWindowObserver::new(c)?)
            }
            EstimatorKind::FiniteMemory { window } => {
                let mut c = FiniteMemoryConfig::new(self.params, window, self.step);
                c.input_model = self.input_model;
                c.coulomb = self.coulomb;
                c.direction_threshold = self.direction_threshold;
                Box::new(FiniteMemoryObserver::new(c)?)
            }
            EstimatorKind::Algebraic => Box::new(AlgebraicObserver::new(
                AlgebraicConfig::new(self.params)
                    .with_startup(self.startup)?
                    .with_input_model(self.input_model),
            )),
            EstimatorKind::BackwardDifference => Box::new(BackwardDifference::new()),
        })
    }
}

/// A step measured from time stamps, rounded to the nanosecond (the nominal step: the first
/// interval, the same in `estimate` and `stream`).
pub fn round_step(h: f64) -> f64 {
    let r = (h * 1e9).round() / 1e9;
    if r > 0.0 {
        r
    } else {
        h
    }
}

/// The samples an estimator gets from a log: for a held input, sample `k` carries the value of
/// row `k - 1`, the one that acted over `[t[k-1], t[k])` ([`InputModel::ZeroOrderHold`]).
pub fn samples(log: &Log, input_model: InputModel) -> Vec<Sample> {
    (0..log.len())
        .map(|k| {
            // After a bad sample or a gap the held value is unknown: the sample's own is used
            // (the first sample after a restart only starts the estimator).
            let held = if k > 0 && !log.is_bad(k - 1) {
                k - 1
            } else {
                k
            };
            let v = match input_model {
                InputModel::Smooth => log.input[k],
                InputModel::ZeroOrderHold => log.input[held],
            };
            Sample::new(log.t[k], log.position[k], v)
        })
        .collect()
}

/// The header of `estimate`'s output.
pub const ESTIMATE_HEADER: &str = "t,position,input,velocity,acceleration,ready,disturbance";

/// One row of `estimate`'s output (no newline): the input values echoed exactly, the estimates
/// empty where not ready (and the disturbance empty where the estimator has none).
pub fn estimate_row(t: f64, position: f64, input: f64, e: &Estimate) -> String {
    let head = format!("{},{},{}", number(t), number(position), number(input));
    if e.ready {
        let d = e.disturbance.map(number).unwrap_or_default();
        let (v, a) = (number(e.velocity), number(e.acceleration));
        format!("{head},{v},{a},1,{d}")
    } else {
        format!("{head},,,0,")
    }
}

/// Write `estimate`'s output with extra columns after the standard ones (name, one text per row).
pub fn write_estimates_with(
    w: &mut dyn Write,
    log: &Log,
    estimates: &[Estimate],
    extra: &[(&str, Vec<String>)],
) -> io::Result<()> {
    let names: String = extra.iter().map(|(n, _)| format!(",{n}")).collect();
    writeln!(w, "{ESTIMATE_HEADER}{names}")?;
    for (k, e) in estimates.iter().enumerate() {
        let more: String = extra.iter().map(|(_, v)| format!(",{}", v[k])).collect();
        writeln!(
            w,
            "{}{more}",
            estimate_row(log.t[k], log.position[k], log.input[k], e)
        )?;
    }
    Ok(())
}

/// Write `estimate`'s output for a log and its estimates.
pub fn write_estimates(w: &mut dyn Write, log: &Log, estimates: &[Estimate]) -> io::Result<()> {
    writeln!(w, "{ESTIMATE_HEADER}")?;
    for (k, e) in estimates.iter().enumerate() {
        writeln!(
            w,
            "{}",
            estimate_row(log.t[k], log.position[k], log.input[k], e)
        )?;
    }
    Ok(())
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
