//! Reading CSV logs.

use super::fast;
use super::row::{self, FieldError, Header};
use super::{BadSamples, Columns, Log, LogError, Stamp};
use crate::write;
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

/// [`parse_csv`] with a policy for bad samples (NaN or infinite positions or inputs): the
/// rows of [`CsvRows`] collected.
pub fn parse_csv_with(
    source_name: &str,
    reader: impl Read,
    columns: &Columns,
    policy: BadSamples,
) -> Result<Log, LogError> {
    let mut rows = CsvRows::new(source_name, reader, columns, policy)?;
    let mut log = Log::default();
    while let Some(r) = rows.next_row()? {
        log.t.push(r.t);
        log.stamp.push(r.stamp);
        log.position.push(r.position);
        log.input.push(r.input);
        log.line.push(r.line);
    }
    Ok(log)
}

/// One row of a log as read.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LogRow {
    /// Where it came from (the line of a CSV file, the element of a MAT variable).
    pub line: u64,
    /// Its time stamp as read.
    pub stamp: Stamp,
    /// Time.
    pub t: f64,
    /// Position.
    pub position: f64,
    /// Input.
    pub input: f64,
}

type Source<R> = LineEnds<io::Chain<io::Cursor<Vec<u8>>, io::BufReader<R>>>;

/// A CSV log read row by row in constant memory, with the checks of [`parse_csv_with`].
///
/// The delimiter is `columns.delimiter`, or told from the header line
/// ([`row::detect_delimiter`]); blank lines and lines that start with `#` are skipped; a row
/// with more fields than the header, a field that is not UTF-8 and a last row without a line
/// end (the data cut inside it) are errors naming the line; the time must increase strictly.
/// The common log (no quotes, `\n` or `\r\n` line ends, numbers) is read by a fast path
/// ([`super::fast`]) until a line it does not take; the `csv` crate's reader reads the rest
/// (or all of a log whose header holds a quote), the rows and errors alike either way.
pub struct CsvRows<R: Read> {
    mode: Mode<R>,
    state: State,
}

enum Mode<R: Read> {
    Fast(fast::Body<io::BufReader<R>>),
    General(General<R>),
    /// (Only while the one gives way to the other.)
    Switching,
}

/// The `csv` crate's reader, from the start of the data or from a line of the fast path's.
struct General<R: Read> {
    rdr: ::csv::Reader<Source<R>>,
    /// The record's buffers, kept from row to row.
    bytes: Option<::csv::ByteRecord>,
    /// Added to the reader's line numbers and byte positions: the log's.
    line_shift: u64,
    byte_shift: u64,
}

/// What the rows' checks keep, whichever path reads them.
struct State {
    name: String,
    delimiter: u8,
    width: usize,
    idx: [Option<usize>; 3],
    names: [String; 3],
    policy: BadSamples,
    last_data: Option<u64>,
    prev: Option<(f64, Stamp)>,
    rows: u64,
}

impl<R: Read> CsvRows<R> {
    /// Read the header of `reader` (named `source_name` in errors) and find the columns.
    pub fn new(
        source_name: &str,
        reader: R,
        columns: &Columns,
        policy: BadSamples,
    ) -> Result<Self, LogError> {
        Self::open(source_name, reader, columns, policy, true)
    }

    fn open(
        source_name: &str,
        reader: R,
        columns: &Columns,
        policy: BadSamples,
        fast: bool,
    ) -> Result<Self, LogError> {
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
        let (header_bytes, start) = match fast_header(&head, delimiter).filter(|_| fast) {
            Some(header) => (header, Err((reader, head))),
            None => {
                let ends = LineEnds::new(io::Cursor::new(head).chain(reader));
                let mut rdr = row::builder(delimiter).from_reader(ends);
                let header = rdr
                    .byte_headers()
                    .map_err(|e| csv_err(source_name, e, 0))?
                    .clone();
                let general = General {
                    rdr,
                    bytes: Some(::csv::ByteRecord::new()),
                    line_shift: 0,
                    byte_shift: 0,
                };
                (header, Ok(Mode::General(general)))
            }
        };
        let header_line = header_bytes.position().map_or(1, |p| p.line());
        let header = Header::new(&text(header_bytes).map_err(|reason| LogError::BadRow {
            source_name: name(),
            line: header_line,
            reason,
        })?);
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
                hint: Box::new(m.hint),
            })
        };
        let idx = [
            Some(find(&columns.time, "time")?),
            Some(find(&columns.position, "position")?),
            Some(find(&columns.input, "input")?),
        ];
        let mode = start.unwrap_or_else(|(reader, head)| {
            let idx = idx.map(|i| i.unwrap_or(usize::MAX));
            Mode::Fast(fast::Body::new(reader, delimiter, &head, header.len(), idx))
        });
        let state = State {
            name: name(),
            delimiter,
            width: header.len(),
            idx,
            names: [
                columns.time.clone(),
                columns.position.clone(),
                columns.input.clone(),
            ],
            policy,
            last_data: None,
            prev: None,
            rows: 0,
        };
        Ok(Self { mode, state })
    }

    /// The bytes read so far (for progress).
    pub fn bytes_read(&self) -> u64 {
        match &self.mode {
            Mode::Fast(body) => body.bytes_read(),
            Mode::General(g) => g.byte_shift + g.rdr.position().byte(),
            Mode::Switching => 0,
        }
    }

    /// The next row; `None` at the end (a file without rows is an error).
    pub fn next_row(&mut self) -> Result<Option<LogRow>, LogError> {
        self.next_row_echo(None)
    }

    /// [`CsvRows::next_row`], appending to `echo` the row's time, position and input texts
    /// (`t,position,input`, no line end) when each is what [`crate::write::number`] prints for
    /// its value ([`crate::write::is_shortest`]; on the fast path also texts of 16 and 17
    /// digits shown to be), so that `estimate` echoes them without formatting; nothing
    /// otherwise.
    pub fn next_row_echo(
        &mut self,
        mut echo: Option<&mut Vec<u8>>,
    ) -> Result<Option<LogRow>, LogError> {
        let (line, vals, stamp) = loop {
            match &mut self.mode {
                Mode::Fast(body) => {
                    let st = &mut self.state;
                    let next = body.next().map_err(|e| st.io(e))?;
                    match next {
                        fast::Next::Row(r) => {
                            if let Some(out) = echo.as_deref_mut() {
                                if r.shortest {
                                    push_texts(out, r.texts);
                                }
                            }
                            st.last_data = Some(r.line);
                            break (r.line, r.values, r.stamp);
                        }
                        fast::Next::End => return st.end(false),
                        fast::Next::Other => self.hand_over()?,
                    }
                }
                Mode::General(g) => match g.next(&mut self.state, echo.as_deref_mut())? {
                    Some(r) => break r,
                    None => return self.state.end(g.rdr.get_ref().cut_inside_a_row()),
                },
                Mode::Switching => unreachable!("the reader is always set"),
            }
        };
        self.state.row(line, vals, stamp).map(Some)
    }

    /// Rows appended to `rows` until there are `max`, as [`CsvRows::next_row_echo`] reads
    /// them (with the texts appended to `echo`, and where each row's text ends in `ends`):
    /// `Ok(true)` at the end of the data, `Ok(false)` at `max` rows; on an error, the rows
    /// before it are in `rows`.
    pub fn next_rows(
        &mut self,
        max: usize,
        rows: &mut Vec<LogRow>,
        echo: &mut Vec<u8>,
        ends: &mut Vec<usize>,
    ) -> Result<bool, LogError> {
        while let Mode::Fast(body) = &mut self.mode {
            let st = &mut self.state;
            let row = |line, vals, stamp| {
                st.last_data = Some(line);
                st.row(line, vals, stamp)
            };
            match body.rows(max, rows, echo, ends, row) {
                Ok(fast::Fill::Full) => return Ok(false),
                Ok(fast::Fill::End) => return self.state.end(false).map(|_| true),
                Ok(fast::Fill::Other) => self.hand_over()?,
                Err(Failed::Io(e)) => return Err(self.state.io(e)),
                Err(Failed::Log(e)) => return Err(e),
            }
        }
        while rows.len() < max {
            match self.next_row_echo(Some(echo))? {
                Some(r) => {
                    rows.push(r);
                    ends.push(echo.len());
                }
                None => return Ok(true),
            }
        }
        Ok(false)
    }

    /// The rest of the data (from the fast path's line on) for the general reader.
    fn hand_over(&mut self) -> Result<(), LogError> {
        let Mode::Fast(body) = std::mem::replace(&mut self.mode, Mode::Switching) else {
            unreachable!("only the fast path gives way");
        };
        let (text, reader, line_shift, byte_shift) = body.rest();
        let ends = LineEnds::new(io::Cursor::new(text).chain(reader));
        let mut rdr = row::builder(self.state.delimiter).from_reader(ends);
        // Its own first line.
        rdr.byte_headers()
            .map_err(|e| csv_err(&self.state.name, e, line_shift))?;
        self.mode = Mode::General(General {
            rdr,
            bytes: Some(::csv::ByteRecord::new()),
            line_shift,
            byte_shift,
        });
        Ok(())
    }
}

/// Test access to the general reader alone (the reference for the fast path).
#[cfg(test)]
pub(crate) fn general_rows<R: Read>(
    source_name: &str,
    reader: R,
    columns: &Columns,
    policy: BadSamples,
) -> Result<CsvRows<R>, LogError> {
    CsvRows::open(source_name, reader, columns, policy, false)
}

/// The header record of `head` (the lines up to and including the header line), when the
/// fast path can read the rows after it:
/// [`fast::simple_head`], and the header is the only record of `head` (not a record of the
/// lines after it, as after a first line that the reader takes for a comment).
fn fast_header(head: &[u8], delimiter: u8) -> Option<::csv::ByteRecord> {
    if !fast::simple_head(head, delimiter) {
        return None;
    }
    let mut rdr = row::builder(delimiter).from_reader(head);
    let header = rdr.byte_headers().ok()?.clone();
    let mut more = ::csv::ByteRecord::new();
    match rdr.read_byte_record(&mut more) {
        Ok(false) if !header.is_empty() => Some(header),
        _ => None,
    }
}

/// Why the fast path's rows stopped: reading, or a row.
enum Failed {
    Io(io::Error),
    Log(LogError),
}

impl From<LogError> for Failed {
    fn from(e: LogError) -> Self {
        Failed::Log(e)
    }
}

impl From<io::Error> for Failed {
    fn from(e: io::Error) -> Self {
        Failed::Io(e)
    }
}

/// `t,position,input` from their texts.
fn push_texts(out: &mut Vec<u8>, texts: [&[u8]; 3]) {
    out.extend_from_slice(texts[0]);
    for t in &texts[1..] {
        out.push(b',');
        out.extend_from_slice(t);
    }
}

impl State {
    fn io(&self, e: io::Error) -> LogError {
        LogError::Io {
            source_name: self.name.clone(),
            error: io::Error::other(e.to_string()),
        }
    }

    fn bad_row(&self, line: u64, reason: String) -> LogError {
        LogError::BadRow {
            source_name: self.name.clone(),
            line,
            reason,
        }
    }

    /// The end of the data: an error if it is cut inside a row, or if there was no row.
    fn end(&self, cut: bool) -> Result<Option<LogRow>, LogError> {
        if let (Some(line), true) = (self.last_data, cut) {
            return Err(self.bad_row(line, row::NO_LINE_END.into()));
        }
        if self.rows == 0 {
            return Err(LogError::NoRows {
                source_name: self.name.clone(),
            });
        }
        Ok(None)
    }

    /// A row read: the time must increase (unless bad samples are kept).
    #[inline]
    fn row<E: From<LogError>>(
        &mut self,
        line: u64,
        vals: [f64; 3],
        stamp: Stamp,
    ) -> Result<LogRow, E> {
        if let (Some((prev, prev_stamp)), BadSamples::Error) = (self.prev, self.policy) {
            if stamp.since(&prev_stamp) <= 0.0 {
                return Err(LogError::TimeNotIncreasing {
                    source_name: self.name.clone(),
                    line,
                    column: self.names[0].clone(),
                    value: vals[0],
                    previous: prev,
                }
                .into());
            }
        }
        self.prev = Some((vals[0], stamp));
        self.rows += 1;
        Ok(LogRow {
            line,
            stamp,
            t: vals[0],
            position: vals[1],
            input: vals[2],
        })
    }
}

impl<R: Read> General<R> {
    /// The next row's line, values and stamp; `None` at the end of the data.
    fn next(
        &mut self,
        st: &mut State,
        mut echo: Option<&mut Vec<u8>>,
    ) -> Result<Option<(u64, [f64; 3], Stamp)>, LogError> {
        let name = || st.name.clone();
        loop {
            let mut bytes = self.bytes.take().unwrap_or_default();
            if !self
                .rdr
                .read_byte_record(&mut bytes)
                .map_err(|e| csv_err(&st.name, e, self.line_shift))?
            {
                return Ok(None);
            }
            let line = bytes.position().map_or(0, |p| p.line()) + self.line_shift;
            let record = text(bytes).map_err(|r| st.bad_row(line, r))?;
            if row::is_blank(&record) {
                st.last_data = None;
                self.bytes = Some(record.into_byte_record());
                continue;
            }
            st.last_data = Some(line);
            if record.len() > st.width {
                return Err(st.bad_row(line, row::long_row(record.len(), st.width)));
            }
            let names = &st.names;
            let r = row::parse_row(&record, st.idx, 0.0, st.policy).map_err(|e| match e {
                FieldError::Short { column, found } => LogError::ShortRow {
                    source_name: name(),
                    line,
                    found,
                    expected: st.width,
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
            if let Some(out) = echo.as_deref_mut() {
                let texts = st
                    .idx
                    .map(|i| i.and_then(|i| record.get(i)).map(row::trim).unwrap_or(""));
                if texts.iter().all(|t| write::is_shortest(t)) {
                    push_texts(out, texts.map(str::as_bytes));
                }
            }
            self.bytes = Some(record.into_byte_record());
            return Ok(Some((line, r.values, r.stamp)));
        }
    }
}

fn csv_err(source_name: &str, e: ::csv::Error, line_shift: u64) -> LogError {
    match e.kind() {
        ::csv::ErrorKind::Io(_) => LogError::Io {
            source_name: source_name.to_string(),
            error: io::Error::other(e.to_string()),
        },
        _ => LogError::Csv {
            source_name: source_name.to_string(),
            line: e.position().map_or(0, |p| p.line()) + line_shift,
            message: e.to_string(),
        },
    }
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
