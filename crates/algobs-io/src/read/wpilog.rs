//! Reading WPILib DataLogs (`.wpilog`, the format of allwpilib's `wpiutil/doc/datalog.adoc`,
//! version 1.0), by hand: the format is small and no maintained Rust crate reads it.
//!
//! A DataLog is a header (`WPILOG`, a little-endian `u16` version, a `u32` length and that
//! many bytes of extra header) and records: a bit field byte (bits 0-1: the entry id's length
//! minus 1, bits 2-3: the payload size's, bits 4-6: the timestamp's), then those three
//! little-endian integers and the payload. Entry 0 holds control records: Start (0: entry
//! id, name, type, metadata, each string a `u32` length and UTF-8), Finish (1), Set Metadata
//! (2). Timestamps are integer microseconds.
//!
//! A column is an entry's name (`/motor/position`), an array's element `name[INDEX]`; the
//! numeric types are read: `double`, `float`, `int64`, `boolean` and their arrays. Time is the
//! records' stamps; position and input entries are aligned by [`super::align`].

use super::align::{align, Series};
use super::row::{preview, preview_list};
use super::{BadSamples, Columns, Log, LogError};
use std::collections::HashMap;

/// Microseconds a second: the DataLog's stamps.
const TICKS: i64 = 1_000_000;

/// One entry as its Start record declared it.
#[derive(Clone, Debug)]
pub struct Entry {
    /// Its name.
    pub name: String,
    /// Its type (`double`, `int64[]`, ...).
    pub kind: String,
    /// Its metadata (a unit for a SysIdRoutineLog's entries).
    pub metadata: String,
}

/// A data record: its entry id, stamp (us) and payload.
struct Record<'a> {
    id: u32,
    stamp: i64,
    payload: &'a [u8],
}

fn le(b: &[u8]) -> u64 {
    b.iter().rev().fold(0u64, |acc, &x| (acc << 8) | x as u64)
}

/// The records of a DataLog after its header, or why it cannot be read.
fn records(bytes: &[u8]) -> Result<Vec<Record<'_>>, String> {
    if bytes.len() < 12 || !bytes.starts_with(b"WPILOG") {
        return Err("it does not start with a DataLog header ('WPILOG', 12 bytes)".into());
    }
    let version = u16::from_le_bytes([bytes[6], bytes[7]]);
    if version >> 8 != 1 {
        return Err(format!(
            "its version is {}.{}; algobs reads version 1",
            version >> 8,
            version & 0xff
        ));
    }
    let extra = le(&bytes[8..12]) as usize;
    let mut at = 12usize
        .checked_add(extra)
        .filter(|&a| a <= bytes.len())
        .ok_or("its extra header runs past the end of the file")?;
    let mut out = Vec::new();
    while at < bytes.len() {
        let bits = bytes[at];
        let (n_id, n_size, n_ts) = (
            (bits & 3) as usize + 1,
            ((bits >> 2) & 3) as usize + 1,
            ((bits >> 4) & 7) as usize + 1,
        );
        let head = 1 + n_id + n_size + n_ts;
        let truncated = || format!("it is truncated: the record at byte {at} runs past the end");
        if bytes.len() - at < head {
            return Err(truncated());
        }
        let id = le(&bytes[at + 1..at + 1 + n_id]) as u32;
        let size = le(&bytes[at + 1 + n_id..at + 1 + n_id + n_size]) as usize;
        let stamp = le(&bytes[at + 1 + n_id + n_size..at + head]) as i64;
        let start = at + head;
        let end = start.checked_add(size).filter(|&e| e <= bytes.len());
        let end = end.ok_or_else(truncated)?;
        out.push(Record {
            id,
            stamp,
            payload: &bytes[start..end],
        });
        at = end;
    }
    Ok(out)
}

/// A `u32`-length-prefixed UTF-8 string at `*at` of `p`.
fn string(p: &[u8], at: &mut usize) -> Option<String> {
    let n = le(p.get(*at..*at + 4)?) as usize;
    let s = p.get(*at + 4..(*at + 4).checked_add(n)?)?;
    *at += 4 + n;
    Some(String::from_utf8_lossy(s).into_owned())
}

/// The numbers of a data record of type `kind` (one for a scalar, all for an array); `None`
/// for a type that is not numeric or a payload of the wrong size.
fn numbers(kind: &str, p: &[u8]) -> Option<Vec<f64>> {
    let (base, array) = match kind.strip_suffix("[]") {
        Some(b) => (b, true),
        None => (kind, false),
    };
    let size = match base {
        "double" | "int64" => 8,
        "float" => 4,
        "boolean" => 1,
        _ => return None,
    };
    if p.len() % size != 0 || (!array && p.len() != size) {
        return None;
    }
    Some(
        p.chunks_exact(size)
            .map(|c| match base {
                "double" => f64::from_le_bytes(c.try_into().unwrap_or([0; 8])),
                "float" => f32::from_le_bytes(c.try_into().unwrap_or([0; 4])) as f64,
                "int64" => i64::from_le_bytes(c.try_into().unwrap_or([0; 8])) as f64,
                _ => (c[0] != 0) as u8 as f64,
            })
            .collect(),
    )
}

/// Whether entries of type `kind` hold numbers (or arrays of them).
fn is_numeric(kind: &str) -> bool {
    matches!(
        kind.trim_end_matches("[]"),
        "double" | "float" | "int64" | "boolean"
    )
}

/// A DataLog read whole: its entries by id (the last Start of an id names it) and, per entry
/// id, its data records in file order.
pub struct DataLog<'a> {
    /// The entries by id.
    pub entries: HashMap<u32, Entry>,
    records: Vec<Record<'a>>,
}

impl<'a> DataLog<'a> {
    /// Parse `bytes` (named `source_name` in errors).
    pub fn parse(source_name: &str, bytes: &'a [u8]) -> Result<Self, LogError> {
        let recs = records(bytes).map_err(|reason| LogError::NotReadable {
            source_name: source_name.to_string(),
            format: "WPILib DataLog",
            reason,
        })?;
        let mut entries = HashMap::new();
        let mut data = Vec::new();
        for r in recs {
            if r.id != 0 {
                data.push(r);
                continue;
            }
            // A Start record: kind 0, entry id, name, type, metadata.
            if r.payload.first() == Some(&0) && r.payload.len() >= 5 {
                let id = le(&r.payload[1..5]) as u32;
                let mut at = 5;
                if let (Some(name), Some(kind)) =
                    (string(r.payload, &mut at), string(r.payload, &mut at))
                {
                    let metadata = string(r.payload, &mut at).unwrap_or_default();
                    entries.insert(
                        id,
                        Entry {
                            name,
                            kind,
                            metadata,
                        },
                    );
                }
            }
        }
        Ok(Self {
            entries,
            records: data,
        })
    }

    /// The entries' names, sorted (for messages and for finding a routine's entries).
    pub fn names(&self) -> Vec<&str> {
        let mut v: Vec<&str> = self.entries.values().map(|e| e.name.as_str()).collect();
        v.sort_unstable();
        v.dedup();
        v
    }

    /// The entries that hold numbers, as a column names them (`name`, arrays `name[]`).
    pub fn numeric_names(&self) -> Vec<String> {
        let mut v: Vec<String> = self
            .entries
            .values()
            .filter(|e| is_numeric(&e.kind))
            .map(|e| {
                if e.kind.ends_with("[]") {
                    format!("{}[]", e.name)
                } else {
                    e.name.clone()
                }
            })
            .collect();
        v.sort_unstable();
        v.dedup();
        v
    }

    /// The string records of entry `name` (a `string` entry): stamp and text, in file order.
    pub fn strings(&self, name: &str) -> Vec<(i64, String)> {
        self.records
            .iter()
            .filter(|r| self.entries.get(&r.id).is_some_and(|e| e.name == name))
            .map(|r| (r.stamp, String::from_utf8_lossy(r.payload).into_owned()))
            .collect()
    }

    /// The series of column `column` (an entry's name, or `name[INDEX]` for an array's
    /// element), for `role` in errors.
    pub fn series(
        &self,
        source_name: &str,
        column: &str,
        role: &'static str,
    ) -> Result<Series, LogError> {
        let (entry, index) = split_index(column);
        let ids: Vec<(u32, &Entry)> = self
            .entries
            .iter()
            .filter(|(_, e)| e.name == entry)
            .map(|(&id, e)| (id, e))
            .collect();
        let missing = || LogError::MissingStream {
            source_name: source_name.to_string(),
            kind: "numeric entry",
            name: preview(column),
            role,
            found: preview_list(self.numeric_names().iter().map(String::as_str)),
        };
        if ids.is_empty() || ids.iter().any(|(_, e)| !is_numeric(&e.kind)) {
            return Err(missing());
        }
        if ids
            .iter()
            .any(|(_, e)| e.kind.ends_with("[]") != index.is_some())
        {
            return Err(LogError::NotReadable {
                source_name: source_name.to_string(),
                format: "WPILib DataLog",
                reason: format!(
                    "entry '{}' is of type {}: name {}",
                    preview(entry),
                    preview(&ids[0].1.kind),
                    if index.is_some() {
                        "it without an index"
                    } else {
                        "an element as NAME[INDEX]"
                    }
                ),
            });
        }
        let mut s = Series::named(column);
        for r in &self.records {
            let Some(e) = ids.iter().find(|(id, _)| *id == r.id).map(|(_, e)| e) else {
                continue;
            };
            let Some(vals) = numbers(&e.kind, r.payload) else {
                continue;
            };
            if let Some(v) = vals.get(index.unwrap_or(0)) {
                s.t.push(r.stamp);
                s.v.push(*v);
            }
        }
        // Records of different entries interleave by time; one entry's are in time order
        // except where the writer reordered them: sorted (stable) by stamp.
        let mut order: Vec<usize> = (0..s.t.len()).collect();
        order.sort_by_key(|&k| s.t[k]);
        s.t = order.iter().map(|&k| s.t[k]).collect();
        s.v = order.iter().map(|&k| s.v[k]).collect();
        Ok(s)
    }
}

/// `name[INDEX]` as the name and the index; a name without one as itself.
fn split_index(column: &str) -> (&str, Option<usize>) {
    if let Some(open) = column.rfind('[') {
        if let Some(inner) = column[open + 1..].strip_suffix(']') {
            if let Ok(i) = inner.parse() {
                return (&column[..open], Some(i));
            }
        }
    }
    (column, None)
}

/// Read a DataLog: the position and input columns name entries (module docs), the time comes
/// from the records' stamps (the time column is not used); the input aligned to the
/// position's stamps by `columns.input_model` ([`super::align`]).
pub fn parse_wpilog(
    source_name: &str,
    bytes: &[u8],
    columns: &Columns,
    policy: BadSamples,
) -> Result<Log, LogError> {
    let log = DataLog::parse(source_name, bytes)?;
    let x = log.series(source_name, &columns.position, "position")?;
    let u = log.series(source_name, &columns.input, "input")?;
    align(source_name, &x, &u, TICKS, columns.input_model, policy)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A record with 1-byte id, 1-byte size and 4-byte stamp.
    fn record(id: u8, stamp: u32, payload: &[u8]) -> Vec<u8> {
        let mut r = vec![0x30, id, payload.len() as u8];
        r.extend_from_slice(&stamp.to_le_bytes());
        r.extend_from_slice(payload);
        r
    }

    fn start(id: u8, name: &str, kind: &str) -> Vec<u8> {
        let mut p = vec![0u8];
        p.extend_from_slice(&(id as u32).to_le_bytes());
        for s in [name, kind, ""] {
            p.extend_from_slice(&(s.len() as u32).to_le_bytes());
            p.extend_from_slice(s.as_bytes());
        }
        record(0, 0, &p)
    }

    fn file() -> Vec<u8> {
        let mut b = b"WPILOG\x00\x01\x00\x00\x00\x00".to_vec();
        b.extend(start(1, "/x", "double"));
        b.extend(start(2, "/u", "int64[]"));
        for k in 0..4u32 {
            b.extend(record(1, 1000 * k, &(k as f64).to_le_bytes()));
            let mut p = (7i64).to_le_bytes().to_vec();
            p.extend_from_slice(&(10 * k as i64).to_le_bytes());
            b.extend(record(2, 1000 * k, &p));
        }
        b
    }

    #[test]
    fn entries_and_array_elements_are_columns() {
        let cols = Columns {
            position: "/x".into(),
            input: "/u[1]".into(),
            ..Columns::default()
        };
        let log = parse_wpilog("f.wpilog", &file(), &cols, BadSamples::Error).unwrap();
        assert_eq!(log.t, vec![0.0, 1e-3, 2e-3, 3e-3]);
        assert_eq!(log.input, vec![0.0, 10.0, 20.0, 30.0]);
        assert_eq!(log.position, vec![0.0, 1.0, 2.0, 3.0]);
    }

    #[test]
    fn a_missing_entry_lists_the_entries() {
        let cols = Columns {
            position: "/pos".into(),
            input: "/u[1]".into(),
            ..Columns::default()
        };
        let e = parse_wpilog("f.wpilog", &file(), &cols, BadSamples::Error).unwrap_err();
        let m = e.to_string();
        assert!(m.contains("'/pos'") && m.contains("/u[], /x"), "{m}");
        let mut cut = file();
        cut.truncate(cut.len() - 3);
        let m = parse_wpilog("f.wpilog", &cut, &cols, BadSamples::Error).unwrap_err();
        assert!(m.to_string().contains("truncated"), "{m}");
    }
}
