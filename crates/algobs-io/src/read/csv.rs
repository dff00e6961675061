//! Reading CSV logs.

use super::row::{self, FieldError, Header};
use super::{BadSamples, Columns, Log, LogError};
use std::io::{self, Read};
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
pub fn parse_csv_with(
    source_name: &str,
    reader: impl Read,
    columns: &Columns,
    policy: BadSamples,
) -> Result<Log, LogError> {
    let mut rdr = row::builder().from_reader(reader);
    let name = || source_name.to_string();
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
    let header = Header::new(rdr.headers().map_err(csv_err)?);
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
        })
    };
    let idx = [
        Some(find(&columns.time, "time")?),
        Some(find(&columns.position, "position")?),
        Some(find(&columns.input, "input")?),
    ];
    let names = [&columns.time, &columns.position, &columns.input];
    let mut log = Log::default();
    let mut record = ::csv::StringRecord::new();
    while rdr.read_record(&mut record).map_err(csv_err)? {
        let line = record.position().map_or(0, |p| p.line());
        if row::is_blank(&record) {
            continue;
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
    if log.is_empty() {
        return Err(LogError::NoRows {
            source_name: name(),
        });
    }
    Ok(log)
}
