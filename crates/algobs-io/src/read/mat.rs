//! Reading MATLAB level-5 MAT-files.

use super::{BadSamples, Columns, Log, LogError, Stamp};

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
                hint: String::new(),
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
