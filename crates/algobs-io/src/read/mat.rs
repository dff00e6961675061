//! Reading MATLAB level-5 MAT-files.

use super::mat5::{Value, Var};
use super::{BadSamples, Columns, Log, LogError, Stamp};

/// Read a MATLAB level-5 MAT-file ([`super::mat5`]): the three columns name variables, each a
/// real numeric vector of the same length (any numeric class), a struct's field (`s.t`), or a
/// matrix's column (`data:2`, 1-based); a v7.3 (HDF5) file gets the hint to save it with `-v7`.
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
    if bytes.starts_with(b"MATLAB 7.3 MAT-file")
        || bytes.get(512..520) == Some(b"\x89HDF\r\n\x1a\n")
    {
        return Err(LogError::NotMat {
            source_name: name(),
            reason: "it is a v7.3 MAT-file (HDF5), which algobs does not read: save it again from MATLAB with save(FILE, VARIABLES, '-v7')".into(),
        });
    }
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
    let vars = super::mat5::parse(bytes).map_err(|e| LogError::NotMat {
        source_name: name(),
        reason: if e.starts_with(super::mat5::TOO_BIG) {
            e
        } else {
            format!("it is truncated or corrupt ({e})")
        },
    })?;
    let mut vectors = Vec::new();
    for (col, role) in [
        (&columns.time, "time"),
        (&columns.position, "position"),
        (&columns.input, "input"),
    ] {
        vectors.push(column(&vars, col, role).map_err(|e| e.into_log_error(name(), col))?);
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
        if let (Some(&prev), BadSamples::Error) = (log.t.last(), policy) {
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
            // (The padding counts from the element's start: one after a compressed element
            // need not be aligned.)
            Some(e) if e <= bytes.len() => {
                at = if kind == 15 {
                    e
                } else {
                    at + (e - at).div_ceil(8) * 8
                }
            }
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

/// Why a MAT column cannot be had.
enum ColumnError {
    Missing { role: &'static str, found: String },
    Shape(String),
    Type,
}

impl ColumnError {
    fn into_log_error(self, source_name: String, col: &str) -> LogError {
        let variable = col.to_string();
        match self {
            ColumnError::Missing { role, found } => LogError::MissingVariable {
                source_name,
                variable: super::row::preview(&variable),
                role,
                found,
            },
            ColumnError::Shape(shape) => LogError::WrongShape {
                source_name,
                variable,
                shape,
            },
            ColumnError::Type => LogError::WrongType {
                source_name,
                variable,
            },
        }
    }
}

/// The names a value offers in messages: a struct's fields as `s.field`.
fn names(prefix: &str, v: &Value) -> Vec<String> {
    match v {
        Value::Struct { fields, .. } => fields
            .iter()
            .flat_map(|(f, vs)| match vs.as_slice() {
                [one] => names(&format!("{prefix}.{f}"), one),
                _ => vec![format!("{prefix}.{f}")],
            })
            .collect(),
        _ => vec![prefix.to_string()],
    }
}

/// The column a name picks: a variable, a struct's field (`s.field`, nested), and a matrix's
/// column (`data:2`, 1-based as in MATLAB).
fn column(vars: &[Var], col: &str, role: &'static str) -> Result<Vec<f64>, ColumnError> {
    let (path, index) = match col.rsplit_once(':') {
        Some((p, i)) => match i.parse::<usize>() {
            Ok(i) if i >= 1 => (p, Some(i)),
            _ => (col, None),
        },
        None => (col, None),
    };
    let mut parts = path.split('.');
    let first = parts.next().unwrap_or("");
    let all = || {
        let all: Vec<String> = vars.iter().flat_map(|v| names(&v.name, &v.value)).collect();
        super::row::preview_list(all.iter().map(String::as_str))
    };
    let mut value = &vars
        .iter()
        .find(|v| v.name == first)
        .ok_or_else(|| ColumnError::Missing { role, found: all() })?
        .value;
    for field in parts {
        let found = match value {
            Value::Struct { fields, .. } => fields.iter().find(|f| f.0 == field),
            _ => None,
        };
        value = match found.map(|f| f.1.as_slice()) {
            Some([one]) => one,
            Some(_) => {
                return Err(ColumnError::Shape(
                    "a struct array; index one element: save it as a 1x1 struct".into(),
                ))
            }
            None => return Err(ColumnError::Missing { role, found: all() }),
        };
    }
    let Value::Numeric {
        dims,
        real,
        complex: false,
    } = value
    else {
        return Err(ColumnError::Type);
    };
    let shape = dims
        .iter()
        .map(|d| d.to_string())
        .collect::<Vec<_>>()
        .join("x");
    match index {
        Some(j) => {
            let rows = dims.first().copied().unwrap_or(0);
            let cols = real.len().checked_div(rows).unwrap_or(0);
            if dims.len() != 2 || j > cols {
                return Err(ColumnError::Shape(format!(
                    "{shape}; it has no column {j} (columns are 1 to {cols})"
                )));
            }
            Ok(real[(j - 1) * rows..j * rows].to_vec())
        }
        None => {
            let is_vector = dims.len() == 2 && (dims[0] == 1 || dims[1] == 1) || dims.len() == 1;
            if !is_vector {
                let hint = if dims.len() == 2 {
                    format!(
                        "{shape}; pick a column with '{path}:1' to '{path}:{}'",
                        dims[1]
                    )
                } else {
                    shape
                };
                return Err(ColumnError::Shape(hint));
            }
            Ok(real.clone())
        }
    }
}
