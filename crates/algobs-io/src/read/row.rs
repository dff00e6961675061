//! The one row parser of CSV logs, used by the file reader ([`super::csv`]) and by
//! [`crate::stream`] alike, so that quoting, a UTF-8 byte-order mark, CRLF line ends, blank
//! lines and extra columns behave the same through `estimate` and `stream`:
//! - **fields**: split by the `csv` crate with one configuration ([`builder`]: RFC 4180
//!   quoting, `\n`, `\r` or `\r\n` line ends, a leading UTF-8 BOM dropped, every field trimmed,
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

/// Split one line (without or with its line end) into `record`, as the file reader splits a
/// file's lines; a blank line gives a record with one empty field ([`is_blank`]).
pub fn split_line(line: &str, record: &mut StringRecord) -> Result<(), csv::Error> {
    let mut rdr = builder()
        .has_headers(false)
        .buffer_capacity(line.len() + 1)
        .from_reader(line.as_bytes());
    if !rdr.read_record(record)? {
        record.clear();
        record.push_field("");
    }
    Ok(())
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
    fn quoting_bom_crlf_and_extra_columns() {
        let mut r = StringRecord::new();
        split_line("\u{feff}\"t\", position ,\"in,put\",x\r\n", &mut r).unwrap();
        let h = Header::new(&r);
        assert_eq!(h.found(), "t, position, in,put, x");
        assert_eq!(h.find("in,put", "input"), Ok(2));
        split_line("  ", &mut r).unwrap();
        assert!(is_blank(&r));
        split_line("\"1.5\",2,3,junk", &mut r).unwrap();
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
