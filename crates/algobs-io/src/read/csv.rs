//! Reading CSV logs.

use super::row::{self, FieldError, Header};
use super::{BadSamples, Columns, Log, LogError};
use std::io::{self, BufRead, Read};
use std::path::Path;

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
///
/// The delimiter is `columns.delimiter`, or told from the header line
/// ([`row::detect_delimiter`]); blank lines and lines that start with `#` are skipped; a row
/// with more fields than the header, a field that is not UTF-8 and a last row without a line
/// end (the data cut inside it) are errors naming the line.
pub fn parse_csv_with(
    source_name: &str,
    reader: impl Read,
    columns: &Columns,
    policy: BadSamples,
) -> Result<Log, LogError> {
    let name = || source_name.to_string();
    let io_err = |error: io::Error| LogError::Io {
        source_name: name(),
        error,
    };
    // The header line (the first that is neither blank nor a comment) tells the delimiter.
    let mut reader = io::BufReader::with_capacity(1 << 16, reader);
    let mut head = Vec::new();
    let header_at = loop {
        let at = head.len();
        let n = reader.read_until(b'\n', &mut head).map_err(io_err)?;
        if n == 0 || !row::is_skipped_line(&head[at..]) {
            break at;
        }
    };
    let delimiter =
        row::detect_delimiter(&head[header_at..], columns.delimiter).map_err(|reason| {
            LogError::Delimiter {
                source_name: name(),
                reason,
            }
        })?;
    let ends = LineEnds::new(io::Cursor::new(head).chain(reader));
    let mut rdr = row::builder(delimiter).from_reader(ends);
    let csv_err = |e: ::csv::Error| match e.kind() {
        ::csv::ErrorKind::Io(_) => LogError::Io {
            source_name: name(),
            error: io::Error::other(e.to_string()),
        },
        _ => LogError::Csv {
            source_name: name(),
            line: e.position().map_or(0, |p| p.line()),
            message: e.to_string(),
        },
    };
    let bad_row = |line: u64, reason: String| LogError::BadRow {
        source_name: name(),
        line,
        reason,
    };
    let header_bytes = rdr.byte_headers().map_err(csv_err)?.clone();
    let header_line = header_bytes.position().map_or(1, |p| p.line());
    let header = Header::new(&text(header_bytes).map_err(|r| bad_row(header_line, r))?);
    if header.is_empty() {
        return Err(LogError::Empty {
            source_name: name(),
            expected: format!("{}, {}, {}", columns.time, columns.position, columns.input),
        });
    }
    let find = |col: &str, role: &'static str| {
        header.find(col, role).map_err(|m| LogError::MissingColumn {
            source_name: name(),
            column: m.column,
            role: m.role,
            found: m.found,
            hint: m.hint,
        })
    };
    let idx = [
        Some(find(&columns.time, "time")?),
        Some(find(&columns.position, "position")?),
        Some(find(&columns.input, "input")?),
    ];
    let names = [&columns.time, &columns.position, &columns.input];
    let mut log = Log::default();
    let mut bytes = ::csv::ByteRecord::new();
    let mut last_data = None;
    while rdr.read_byte_record(&mut bytes).map_err(csv_err)? {
        let line = bytes.position().map_or(0, |p| p.line());
        let record = text(std::mem::take(&mut bytes)).map_err(|r| bad_row(line, r))?;
        if row::is_blank(&record) {
            last_data = None;
            bytes = record.into_byte_record();
            continue;
        }
        last_data = Some(line);
        if record.len() > header.len() {
            return Err(bad_row(line, row::long_row(record.len(), header.len())));
        }
        let r = row::parse_row(&record, idx, 0.0, policy).map_err(|e| match e {
            FieldError::Short { column, found } => LogError::ShortRow {
                source_name: name(),
                line,
                found,
                expected: header.len(),
                column: names[column].clone(),
            },
            FieldError::NotANumber { column, text } => LogError::NotANumber {
                source_name: name(),
                line,
                column: names[column].clone(),
                text,
            },
            FieldError::NotFinite { column, text } => LogError::NotFinite {
                source_name: name(),
                line,
                column: names[column].clone(),
                text,
            },
        })?;
        bytes = record.into_byte_record();
        let (vals, stamp) = (r.values, r.stamp);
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
    if let (Some(line), true) = (last_data, rdr.get_ref().cut_inside_a_row()) {
        return Err(bad_row(line, row::NO_LINE_END.into()));
    }
    if log.is_empty() {
        return Err(LogError::NoRows {
            source_name: name(),
        });
    }
    Ok(log)
}

/// A record's fields as text, or why not ([`row::invalid_utf8`]).
fn text(bytes: ::csv::ByteRecord) -> Result<::csv::StringRecord, String> {
    ::csv::StringRecord::from_byte_record(bytes).map_err(|e| {
        let field = e.utf8_error().field();
        row::invalid_utf8(field + 1, &e.into_byte_record()[field])
    })
}

/// A reader that remembers how its data ends: whether the last line is open (no line end
/// after it), and that line's first byte that is not whitespace.
struct LineEnds<R> {
    inner: R,
    /// The first non-blank byte of the open line (`None`: blank so far, or no open line).
    open: Option<u8>,
}

impl<R: Read> LineEnds<R> {
    fn new(inner: R) -> Self {
        Self { inner, open: None }
    }

    /// Whether the data ends inside a line that is neither blank nor a comment.
    fn cut_inside_a_row(&self) -> bool {
        self.open.is_some_and(|b| b != row::COMMENT)
    }
}

impl<R: Read> Read for LineEnds<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = self.inner.read(buf)?;
        let chunk = &buf[..n];
        let tail = match chunk.iter().rposition(|&b| b == b'\n' || b == b'\r') {
            Some(i) => {
                self.open = None;
                &chunk[i + 1..]
            }
            None => chunk,
        };
        if self.open.is_none() {
            self.open = tail.iter().copied().find(|b| !b.is_ascii_whitespace());
        }
        Ok(n)
    }
}
