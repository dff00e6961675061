//! The one row parser of CSV logs, used by the file reader ([`super::csv`]) and by
//! [`crate::stream`] alike, so that quoting, a UTF-8 byte-order mark, CRLF line ends, blank
//! lines and extra columns behave the same through `estimate` and `stream`:
//! - **fields**: split by the `csv` crate's parser (`csv-core`) with one configuration
//!   ([`builder`] for files, [`Splitter`] line by line: RFC 4180 quoting, `\n`, `\r` or
//!   `\r\n` line ends, a leading UTF-8 BOM dropped, every field trimmed of ASCII whitespace,
//!   rows of any length);
//! - **columns**: looked up by name in the header ([`Header`]); other columns are ignored;
//! - **numbers**: [`parse_row`] reads the time, position and input of a row (a bad position or
//!   input is kept under [`BadSamples::Restart`], a bad time never) and the time's
//!   [`Stamp`] from its text.

use super::{BadSamples, Stamp};
use csv::StringRecord;

/// The `csv` configuration of every log reader: fields separated by `delimiter`, any row
/// length (checked against the header by the readers), fields trimmed, lines that start with
/// `#` skipped as comments.
pub fn builder(delimiter: u8) -> csv::ReaderBuilder {
    let mut b = csv::ReaderBuilder::new();
    // Fields are trimmed where they are read ([`Header::new`], [`is_blank`], [`parse_row`]):
    // the csv crate's trimming copies every record.
    b.flexible(true).delimiter(delimiter).comment(Some(COMMENT));
    b
}

/// The first byte of a comment line.
pub const COMMENT: u8 = b'#';

/// The delimiters that [`detect_delimiter`] recognises.
const CANDIDATES: [(u8, &str); 3] = [(b',', "','"), (b';', "';'"), (b'\t', "tab")];

/// A delimiter's name in messages (`','`, `';'`, `tab`).
pub fn delimiter_name(d: u8) -> String {
    match CANDIDATES.iter().find(|c| c.0 == d) {
        Some(c) => c.1.to_string(),
        None => format!("'{}'", d as char),
    }
}

/// The delimiter of a file whose header is `header`: `given` when set, else the one of `,`,
/// `;` and tab that the header holds outside quotes (`,` for a one-column header); a header
/// that holds several is ambiguous (the message names `--delimiter`).
pub fn detect_delimiter(header: &[u8], given: Option<u8>) -> Result<u8, String> {
    if let Some(d) = given {
        return Ok(d);
    }
    let mut quoted = false;
    let mut seen = [false; 3];
    for &b in header {
        if b == b'"' {
            quoted = !quoted;
        } else if !quoted {
            for (k, c) in CANDIDATES.iter().enumerate() {
                seen[k] |= b == c.0;
            }
        }
    }
    let found: Vec<_> = (0..3).filter(|&k| seen[k]).map(|k| CANDIDATES[k]).collect();
    match found.as_slice() {
        [] => Ok(b','),
        [one] => Ok(one.0),
        several => {
            let names: Vec<_> = several.iter().map(|c| c.1).collect();
            Err(format!(
                "the header line holds {}: which one separates the columns is ambiguous; give it with --delimiter (e.g. --delimiter '{}')",
                names.join(" and "),
                if several[1].0 == b'\t' { "tab".to_string() } else { (several[1].0 as char).to_string() }
            ))
        }
    }
}

/// Whether a line (its bytes) is blank or a comment, which come before the header or between
/// rows and are skipped.
pub fn is_skipped_line(line: &[u8]) -> bool {
    let t = line.trim_ascii();
    t.is_empty() || t[0] == COMMENT
}

/// A text from the input fit for a message: control characters escaped (`\u{1b}`, `\n`:
/// no terminal escape reaches the user's screen) and cut to 60 characters, then `...`.
pub fn preview(text: &str) -> String {
    bounded(text, 60)
}

/// [`preview`] to `max` characters.
pub fn bounded(text: &str, max: usize) -> String {
    let mut out = String::with_capacity(text.len().min(max + 8));
    for (n, c) in text.chars().enumerate() {
        if n == max {
            out.push_str("...");
            break;
        }
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

/// A list of names from the input for a message: each [`preview`]ed, comma-separated, at most
/// [`LISTED`] of them (then how many more).
pub fn preview_list<'a>(names: impl IntoIterator<Item = &'a str>) -> String {
    let mut out = String::new();
    let mut n = 0usize;
    for name in names {
        if n < LISTED {
            if n > 0 {
                out.push_str(", ");
            }
            out.push_str(&preview(name));
        }
        n += 1;
    }
    if n > LISTED {
        out.push_str(&format!(", and {} more", n - LISTED));
    }
    out
}

/// The most names a message lists.
pub const LISTED: usize = 30;

/// A hint for a field that is not a number: a decimal comma (`1,5` where a point is read).
pub fn number_hint(text: &str) -> &'static str {
    let (int, frac) = text.split_once(',').unwrap_or(("", ""));
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    let int = int.strip_prefix(['-', '+']).unwrap_or(int);
    if digits(int) && digits(frac) {
        "; it has a decimal comma: numbers are read with a decimal point (convert the file first, e.g. `sed 's/,/./g'` where the columns are separated by ';' or a tab)"
    } else {
        ""
    }
}

/// Why a row is refused, the same words through `estimate` and `stream`: a field that is not
/// valid UTF-8 (1-based `field`, its bytes).
pub fn invalid_utf8(field: usize, bytes: &[u8]) -> String {
    format!(
        "field {field} is not valid UTF-8 text: '{}' (save the file as UTF-8)",
        preview(&String::from_utf8_lossy(bytes.trim_ascii()))
    )
}

/// Why a row is refused: more fields than the header.
pub fn long_row(found: usize, expected: usize) -> String {
    format!("the row has {found} fields, the header has {expected} (a delimiter too many, or a column without a name in the header)")
}

/// Why a row is refused: the data ends inside it (no line end after the last row).
pub const NO_LINE_END: &str =
    "the last row has no line end: the data ends inside it (cut short?); end every row with a newline";

/// Splits lines one at a time as the file reader splits a file: the same `csv-core` parser
/// with the same configuration (quoting, a UTF-8 BOM at the start of the first line, fields
/// trimmed of ASCII whitespace), kept from line to line so that a stream pays for it once.
/// A line is one record: a quote left open at its end closes there.
pub struct Splitter {
    rdr: csv_core::Reader,
    input: Vec<u8>,
    out: Vec<u8>,
    ends: Vec<usize>,
}

impl Default for Splitter {
    fn default() -> Self {
        Self::new()
    }
}

impl Splitter {
    /// A splitter for a new stream (fields separated by `,`).
    pub fn new() -> Self {
        Self::with_delimiter(b',')
    }

    /// A splitter for fields separated by `delimiter`.
    pub fn with_delimiter(delimiter: u8) -> Self {
        Self {
            rdr: csv_core::ReaderBuilder::new()
                .delimiter(delimiter)
                .comment(Some(COMMENT))
                .build(),
            input: Vec::new(),
            out: vec![0; 256],
            ends: vec![0; 16],
        }
    }

    /// Split one line (with or without its line end) into `record`; a blank line gives a
    /// record with one empty field ([`is_blank`]).
    pub fn split(&mut self, line: &str, record: &mut StringRecord) {
        // Text is UTF-8: the fields are too.
        let _ = self.split_bytes(line.as_bytes(), record);
    }

    /// [`Splitter::split`] for a line's bytes; a field that is not UTF-8 is refused with
    /// [`invalid_utf8`]'s words (the record is then incomplete).
    pub fn split_bytes(&mut self, line: &[u8], record: &mut StringRecord) -> Result<(), String> {
        use csv_core::ReadRecordResult as R;
        let mut line = line;
        while let [rest @ .., b'\r' | b'\n'] = line {
            line = rest;
        }
        self.input.clear();
        self.input.extend_from_slice(line);
        self.input.push(b'\n');
        let (mut at, mut nout, mut nend) = (0, 0, 0);
        loop {
            let (res, i, o, e) = self.rdr.read_record(
                &self.input[at..],
                &mut self.out[nout..],
                &mut self.ends[nend..],
            );
            (at, nout, nend) = (at + i, nout + o, nend + e);
            match res {
                R::OutputFull => self.out.resize(2 * self.out.len(), 0),
                R::OutputEndsFull => self.ends.resize(2 * self.ends.len(), 0),
                R::Record => break,
                // A blank line (the parser skips it) or a quote left open: end the record here.
                R::InputEmpty if at >= self.input.len() && nend == 0 && nout == 0 => break,
                R::InputEmpty | R::End => {
                    let (res, _, o, e) =
                        self.rdr
                            .read_record(&[], &mut self.out[nout..], &mut self.ends[nend..]);
                    (nout, nend) = (nout + o, nend + e);
                    if matches!(res, R::OutputFull | R::OutputEndsFull) {
                        self.out.resize(2 * self.out.len(), 0);
                        self.ends.resize(2 * self.ends.len(), 0);
                        continue;
                    }
                    self.rdr.reset();
                    break;
                }
            }
        }
        record.clear();
        let mut start = 0;
        for (k, &end) in self.ends[..nend].iter().enumerate() {
            let bytes = &self.out[start..end];
            let field = std::str::from_utf8(bytes).map_err(|_| invalid_utf8(k + 1, bytes))?;
            record.push_field(field.trim_matches(|c: char| c.is_ascii_whitespace()));
            start = end;
        }
        if nend == 0 {
            record.push_field("");
        }
        Ok(())
    }
}

/// Whether a record is a blank line.
pub fn is_blank(record: &StringRecord) -> bool {
    record.is_empty() || (record.len() == 1 && trim(&record[0]).is_empty())
}

/// A field without its leading and trailing ASCII whitespace.
pub fn trim(field: &str) -> &str {
    field.trim_matches(|c: char| c.is_ascii_whitespace())
}

/// A header's column names.
#[derive(Clone, Debug, Default)]
pub struct Header {
    names: Vec<String>,
}

/// A column the header lacks.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MissingColumn {
    /// The name looked for.
    pub column: String,
    /// Which of time, position, input it was for.
    pub role: &'static str,
    /// The header's columns, comma-separated.
    pub found: String,
    /// What may be meant, to append to the message (empty, or starting with a space or `;`):
    /// a close name ("did you mean", with the option that picks it), or a header of numbers
    /// (a file without a header line).
    pub hint: String,
}

impl Header {
    /// The header of a record.
    pub fn new(record: &StringRecord) -> Self {
        Self {
            names: record.iter().map(|f| trim(f).to_string()).collect(),
        }
    }

    /// Whether the header is empty (an empty file or a blank first line).
    pub fn is_empty(&self) -> bool {
        self.names.is_empty() || (self.names.len() == 1 && self.names[0].is_empty())
    }

    /// Number of columns.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// The columns, comma-separated ([`preview_list`]).
    pub fn found(&self) -> String {
        preview_list(self.names.iter().map(String::as_str))
    }

    /// The index of column `name` (for `role`: time, position or input): the column of that
    /// name, else the one column whose name differs only in case.
    pub fn find(&self, name: &str, role: &'static str) -> Result<usize, MissingColumn> {
        if let Some(i) = self.names.iter().position(|h| h == name) {
            return Ok(i);
        }
        let folded: Vec<usize> = (0..self.names.len())
            .filter(|&i| self.names[i].eq_ignore_ascii_case(name))
            .collect();
        if let [i] = folded.as_slice() {
            return Ok(*i);
        }
        Err(MissingColumn {
            column: preview(name),
            role,
            found: self.found(),
            hint: self.hint(name, role),
        })
    }

    fn hint(&self, name: &str, role: &str) -> String {
        let numeric = self.names.iter().all(|h| parse_number(h, true).is_ok());
        if numeric {
            return "; the first line holds numbers, not column names: the file seems to have no header line (add one naming the columns)".into();
        }
        let lower = name.to_ascii_lowercase();
        let close = |h: &String| {
            let l = h.to_ascii_lowercase();
            l.starts_with(&lower) || lower.starts_with(&l) || edit_distance(&l, &lower) <= 2
        };
        match self
            .names
            .iter()
            .filter(|h| !h.is_empty())
            .find(|h| close(h))
        {
            Some(h) => {
                let h = preview(h);
                let shown = if h.contains(|c: char| c.is_whitespace() || c == '\'') {
                    format!("\"{h}\"")
                } else {
                    h.clone()
                };
                format!(" (did you mean '{h}'? --{role}-col {shown})")
            }
            None => format!("; give its name with --{role}-col"),
        }
    }
}

/// The edit distance of two short names (Levenshtein, by characters).
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, &cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// Why a row's fields could not be read; `column` is 0, 1, 2 for time, position, input.
#[derive(Clone, Debug, PartialEq)]
pub enum FieldError {
    /// The row has no field for the column.
    Short {
        /// The column (0, 1, 2).
        column: usize,
        /// Fields in the row.
        found: usize,
    },
    /// The field is not a number.
    NotANumber {
        /// The column (0, 1, 2).
        column: usize,
        /// The text.
        text: String,
    },
    /// The field is NaN or infinite (or overflows).
    NotFinite {
        /// The column (0, 1, 2).
        column: usize,
        /// The text.
        text: String,
    },
}

/// A row's time, position and input, and the time's stamp as read.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    /// Time, position, input.
    pub values: [f64; 3],
    /// The time as read ([`Stamp`]).
    pub stamp: Stamp,
}

/// Read a row: `idx` gives the fields of time, position and input; a time of `None` takes
/// `time` instead (a rig that does not send time).
pub fn parse_row(
    record: &StringRecord,
    idx: [Option<usize>; 3],
    time: f64,
    policy: BadSamples,
) -> Result<Row, FieldError> {
    let mut values = [time, 0.0, 0.0];
    let mut stamp = Stamp::from_f64(time);
    for (column, i) in idx.iter().enumerate() {
        let Some(i) = *i else { continue };
        let text = trim(record.get(i).ok_or(FieldError::Short {
            column,
            found: record.len(),
        })?);
        values[column] = parse_number(text, column > 0 && policy == BadSamples::Restart).map_err(
            |not_a_number| {
                let text = preview(text);
                if not_a_number {
                    FieldError::NotANumber { column, text }
                } else {
                    FieldError::NotFinite { column, text }
                }
            },
        )?;
        if column == 0 {
            stamp = Stamp::parse(text, values[0]);
        }
    }
    Ok(Row { values, stamp })
}

/// Parse a finite number (or any number when `allow_non_finite`); `Err(true)` for text that is
/// not a number, `Err(false)` for NaN, infinity or overflow.
pub fn parse_number(text: &str, allow_non_finite: bool) -> Result<f64, bool> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() || allow_non_finite => Ok(v),
        Ok(_) => Err(false),
        Err(_) => Err(true),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_quote_left_open_ends_with_its_line() {
        let (mut sp, mut r) = (Splitter::new(), StringRecord::new());
        sp.split("1,\"2", &mut r);
        assert_eq!(r.iter().collect::<Vec<_>>(), ["1", "2"]);
        sp.split("3,4", &mut r);
        assert_eq!(r.iter().collect::<Vec<_>>(), ["3", "4"]);
        let long = "x".repeat(1000);
        sp.split(&format!("{long},{long}"), &mut r);
        assert_eq!(r.len(), 2);
        assert_eq!(&r[1], long);
    }

    #[test]
    fn quoting_bom_crlf_and_extra_columns() {
        let mut r = StringRecord::new();
        let mut sp = Splitter::new();
        sp.split("\u{feff}\"t\", position ,\"in,put\",x\r\n", &mut r);
        let h = Header::new(&r);
        assert_eq!(h.found(), "t, position, in,put, x");
        assert_eq!(h.find("in,put", "input"), Ok(2));
        sp.split("  ", &mut r);
        assert!(is_blank(&r));
        sp.split("\"1.5\",2,3,junk", &mut r);
        let row = parse_row(&r, [Some(0), Some(1), Some(2)], 0.0, BadSamples::Error).unwrap();
        assert_eq!(row.values, [1.5, 2.0, 3.0]);
        let e = parse_row(&r, [Some(0), Some(7), Some(2)], 0.0, BadSamples::Error);
        assert_eq!(
            e,
            Err(FieldError::Short {
                column: 1,
                found: 4
            })
        );
    }
}
