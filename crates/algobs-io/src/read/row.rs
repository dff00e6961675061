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

/// The `csv` configuration of every log reader: any row length, fields trimmed.
pub fn builder() -> csv::ReaderBuilder {
    let mut b = csv::ReaderBuilder::new();
    b.flexible(true).trim(csv::Trim::All);
    b
}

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
    /// A splitter for a new stream.
    pub fn new() -> Self {
        Self {
            rdr: csv_core::Reader::new(),
            input: Vec::new(),
            out: vec![0; 256],
            ends: vec![0; 16],
        }
    }

    /// Split one line (with or without its line end) into `record`; a blank line gives a
    /// record with one empty field ([`is_blank`]).
    pub fn split(&mut self, line: &str, record: &mut StringRecord) {
        use csv_core::ReadRecordResult as R;
        self.input.clear();
        self.input
            .extend_from_slice(line.trim_end_matches(['\r', '\n']).as_bytes());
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
        for &end in &self.ends[..nend] {
            let field = String::from_utf8_lossy(&self.out[start..end]);
            record.push_field(field.trim_matches(|c: char| c.is_ascii_whitespace()));
            start = end;
        }
        if nend == 0 {
            record.push_field("");
        }
    }
}

/// Whether a record is a blank line.
pub fn is_blank(record: &StringRecord) -> bool {
    record.is_empty() || (record.len() == 1 && record[0].is_empty())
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
}

impl Header {
    /// The header of a record.
    pub fn new(record: &StringRecord) -> Self {
        Self {
            names: record.iter().map(str::to_string).collect(),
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

    /// The columns, comma-separated.
    pub fn found(&self) -> String {
        self.names.join(", ")
    }

    /// The index of column `name` (for `role`: time, position or input).
    pub fn find(&self, name: &str, role: &'static str) -> Result<usize, MissingColumn> {
        self.names
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| MissingColumn {
                column: name.to_string(),
                role,
                found: self.found(),
            })
    }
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
        let text = record.get(i).ok_or(FieldError::Short {
            column,
            found: record.len(),
        })?;
        values[column] = parse_number(text, column > 0 && policy == BadSamples::Restart).map_err(
            |not_a_number| {
                let text = text.to_string();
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
