//! Reading Parquet files (arrow-rs's `parquet` crate, its row reader): the three columns by
//! name as in a CSV file (exactly, else in any case), any numeric type; a floating-point time
//! stamped as the CSV reader stamps its shortest digits ([`super::columns::stamp_as_read`]),
//! so that a Parquet file and a CSV file of the same doubles give the same numbers; an integer
//! time exact, a timestamp type in seconds (its milli- or microseconds kept exact). A null is a
//! NaN: a bad sample.

use super::columns::stamp_as_read;
use super::row::{preview, preview_list};
use super::{BadSamples, Columns, Log, LogError, Stamp};
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::record::Field;

fn not_readable(source_name: &str, reason: String) -> LogError {
    LogError::NotReadable {
        source_name: source_name.to_string(),
        format: "Parquet",
        reason,
    }
}

/// A field's number and the stamp it makes as a time; `None` for a type that is not a
/// number.
fn number(f: &Field) -> Option<(f64, Stamp)> {
    let int = |i: i64| Some((i as f64, Stamp { int: i, frac: 0.0 }));
    let per = |i: i64, n: i64| {
        let (s, r) = (i.div_euclid(n), i.rem_euclid(n));
        let frac = r as f64 / n as f64;
        Some((s as f64 + frac, Stamp { int: s, frac }))
    };
    match *f {
        Field::Double(v) => Some((v, stamp_as_read(v))),
        Field::Float(v) => Some((v as f64, stamp_as_read(v as f64))),
        Field::Null => Some((f64::NAN, Stamp::from_f64(f64::NAN))),
        Field::Bool(b) => int(b as i64),
        Field::Byte(v) => int(v as i64),
        Field::Short(v) => int(v as i64),
        Field::Int(v) => int(v as i64),
        Field::Long(v) => int(v),
        Field::UByte(v) => int(v as i64),
        Field::UShort(v) => int(v as i64),
        Field::UInt(v) => int(v as i64),
        Field::ULong(v) => int(v as i64),
        Field::TimestampMillis(v) => per(v, 1000),
        Field::TimestampMicros(v) => per(v, 1_000_000),
        _ => None,
    }
}

/// Read a Parquet file; see the module docs.
pub fn parse_parquet(
    source_name: &str,
    bytes: Vec<u8>,
    columns: &Columns,
    policy: BadSamples,
) -> Result<Log, LogError> {
    let reader = SerializedFileReader::new(bytes::Bytes::from(bytes))
        .map_err(|e| not_readable(source_name, e.to_string()))?;
    let names: Vec<String> = reader
        .metadata()
        .file_metadata()
        .schema_descr()
        .columns()
        .iter()
        .map(|c| c.path().string())
        .collect();
    let wanted = [
        (&columns.time, "time"),
        (&columns.position, "position"),
        (&columns.input, "input"),
    ];
    let mut index = [0usize; 3];
    for (j, (col, role)) in wanted.iter().enumerate() {
        index[j] = names
            .iter()
            .position(|n| n == *col)
            .or_else(|| names.iter().position(|n| n.eq_ignore_ascii_case(col)))
            .ok_or_else(|| LogError::MissingStream {
                source_name: source_name.to_string(),
                kind: "column",
                name: preview(col),
                role,
                found: preview_list(names.iter().map(String::as_str)),
            })?;
    }
    let rows = reader
        .get_row_iter(None)
        .map_err(|e| not_readable(source_name, e.to_string()))?;
    let mut log = Log::default();
    let names3: [&str; 3] = [&names[index[0]], &names[index[1]], &names[index[2]]];
    for (k, row) in rows.enumerate() {
        let row = row.map_err(|e| not_readable(source_name, format!("row {}: {e}", k + 1)))?;
        let line = k as u64 + 1;
        let fields: Vec<&Field> = row.get_column_iter().map(|(_, f)| f).collect();
        let mut vals = [(0.0, Stamp::from_f64(0.0)); 3];
        for j in 0..3 {
            let f = fields.get(index[j]).copied().unwrap_or(&Field::Null);
            vals[j] = number(f).ok_or_else(|| LogError::NotANumber {
                source_name: source_name.to_string(),
                line,
                column: names3[j].to_string(),
                text: preview(&f.to_string()),
            })?;
        }
        let prev = log.t.last().copied();
        super::columns::check_row(
            source_name,
            names3,
            line,
            [vals[0].0, vals[1].0, vals[2].0],
            prev,
            policy,
        )?;
        log.t.push(vals[0].0);
        log.stamp.push(vals[0].1);
        log.position.push(vals[1].0);
        log.input.push(vals[2].0);
        log.line.push(line);
    }
    if log.is_empty() {
        return Err(LogError::NoRows {
            source_name: source_name.to_string(),
        });
    }
    Ok(log)
}
