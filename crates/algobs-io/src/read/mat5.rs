//! The level-5 MAT-file format (MATLAB's `-v6` and `-v7`), read by hand: the `matfile` crate
//! maps the int32 class to uint32 (refusing any file with an int32 variable) and skips structs.
//! This reader knows every numeric class in any storage type (MATLAB stores an int32 array
//! whose values fit in a byte as bytes), compressed elements (zlib, `flate2`), small data
//! elements, and structs (their fields by name); other classes (char, cell, sparse, objects)
//! are kept as their class's name. Every size is checked against the bytes: a hostile file is
//! an error, never a panic.

use std::io::Read;

/// A variable's value.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A numeric (or logical) array, column-major, as `f64` (int64 beyond 2^53 rounded).
    Numeric {
        /// Its dimensions.
        dims: Vec<usize>,
        /// The real part.
        real: Vec<f64>,
        /// Whether it has an imaginary part.
        complex: bool,
    },
    /// A struct array: per field, one value per element.
    Struct {
        /// Its dimensions.
        dims: Vec<usize>,
        /// The fields in order: name and values.
        fields: Vec<(String, Vec<Value>)>,
    },
    /// Any other class (its name).
    Other(&'static str),
}

/// A top-level variable.
#[derive(Clone, Debug, PartialEq)]
pub struct Var {
    /// Its name.
    pub name: String,
    /// Its value.
    pub value: Value,
}

const MI_MATRIX: u32 = 14;
const MI_COMPRESSED: u32 = 15;
/// Nesting deeper than this (structs in structs) is refused.
const MAX_DEPTH: usize = 32;
/// The most numbers the variables of a MAT-file may hold together (128 MiB as `f64`): a
/// MAT-file is read whole, so its declared sizes are checked against this before the memory
/// is taken.
pub const MAX_NUMBERS: usize = 1 << 24;
/// The most bytes one compressed variable may inflate to (zlib can declare a thousand times
/// the file's size).
pub const MAX_INFLATED: usize = 1 << 27;

struct Reader {
    little: bool,
    /// The numbers the variables may still hold ([`MAX_NUMBERS`]).
    budget: std::cell::Cell<usize>,
}

/// How the refusal of a file for its size begins.
pub const TOO_BIG: &str = "too big to read:";

/// Why a file is refused for its size (the same words for both limits).
fn too_big(what: String) -> String {
    format!("{TOO_BIG} {what}, more than a MAT-file read here may hold ({MAX_NUMBERS} numbers, {} MiB inflated per variable): save only the log's variables, or save the log as CSV, which is read row by row", MAX_INFLATED >> 20)
}

impl Reader {
    fn u32(&self, b: &[u8]) -> u32 {
        let a = [b[0], b[1], b[2], b[3]];
        if self.little {
            u32::from_le_bytes(a)
        } else {
            u32::from_be_bytes(a)
        }
    }

    /// The tag at the start of `b`: (type, data, bytes taken including padding).
    fn element<'a>(&self, b: &'a [u8], padded: bool) -> Result<(u32, &'a [u8], usize), String> {
        if b.len() < 8 {
            return Err(format!("a data element is cut short ({} bytes)", b.len()));
        }
        let first = self.u32(b);
        if first >> 16 != 0 {
            // Small data element: type and size in one word, up to 4 bytes of data.
            let (kind, size) = (first & 0xffff, (first >> 16) as usize);
            if size > 4 {
                return Err(format!("a small data element declares {size} bytes"));
            }
            return Ok((kind, &b[4..4 + size], 8));
        }
        let size = self.u32(&b[4..]) as usize;
        let end = 8usize
            .checked_add(size)
            .filter(|&e| e <= b.len())
            .ok_or_else(|| {
                format!(
                    "a data element declares {size} bytes, {} remain",
                    b.len() - 8
                )
            })?;
        let taken = if padded { end.div_ceil(8) * 8 } else { end };
        Ok((first, &b[8..end], taken.min(b.len())))
    }

    /// The bytes per number of a numeric storage type.
    fn width(kind: u32) -> Result<usize, String> {
        match kind {
            1 | 2 => Ok(1),
            3 | 4 => Ok(2),
            5..=7 => Ok(4),
            9 | 12 | 13 => Ok(8),
            _ => Err(format!("numeric data of storage type {kind}")),
        }
    }

    /// A numeric subelement as `f64`s, whatever its storage type.
    fn numbers(&self, kind: u32, d: &[u8]) -> Result<Vec<f64>, String> {
        let width = Self::width(kind)?;
        let word = |c: &[u8]| -> [u8; 8] {
            let mut a = [0u8; 8];
            if self.little {
                a[..width].copy_from_slice(c);
            } else {
                a[8 - width..].copy_from_slice(c);
            }
            a
        };
        let conv = |c: &[u8]| -> f64 {
            let a = word(c);
            let (le, be) = (u64::from_le_bytes(a), u64::from_be_bytes(a));
            let v = if self.little { le } else { be };
            match kind {
                1 => v as u8 as i8 as f64,
                2 => v as u8 as f64,
                3 => v as u16 as i16 as f64,
                4 => v as u16 as f64,
                5 => v as u32 as i32 as f64,
                6 => v as u32 as f64,
                7 => f32::from_bits(v as u32) as f64,
                9 => f64::from_bits(v),
                12 => v as i64 as f64,
                _ => v as f64,
            }
        };
        Ok(d.chunks_exact(width).map(conv).collect())
    }

    /// A miMATRIX element's body: its name and value.
    fn matrix(&self, body: &[u8], depth: usize) -> Result<(String, Value), String> {
        if depth > MAX_DEPTH {
            return Err("structs nested too deep".into());
        }
        if body.is_empty() {
            return Ok((String::new(), Value::Other("empty")));
        }
        let mut at = 0;
        let mut next = || -> Result<(u32, &[u8]), String> {
            let (kind, data, taken) = self.element(&body[at..], true)?;
            at += taken;
            Ok((kind, data))
        };
        let (_, flags) = next()?;
        if flags.len() < 8 {
            return Err("the array flags are cut short".into());
        }
        let word = self.u32(flags);
        let (class, complex) = (word & 0xff, word & 0x0800 != 0);
        let (dkind, d) = next()?;
        let dims: Vec<usize> = self
            .numbers(dkind, d)?
            .iter()
            .map(|&x| if x >= 0.0 { x as usize } else { 0 })
            .collect();
        let (_, name) = next()?;
        let name = String::from_utf8_lossy(name).into_owned();
        let count = dims.iter().try_fold(1usize, |a, &b| a.checked_mul(b));
        let value = match class {
            6..=15 => {
                let (kind, re) = next()?;
                // (The budget is checked before the numbers are made.)
                let left = self.budget.get();
                if re.len() / Self::width(kind)? > left || count.is_none_or(|c| c > left) {
                    return Err(too_big(format!(
                        "variable '{}' declares {dims:?} numbers",
                        super::row::preview(&name)
                    )));
                }
                let real = self.numbers(kind, re)?;
                self.budget.set(left.saturating_sub(real.len()));
                if Some(real.len()) != count {
                    return Err(format!(
                        "'{name}' holds {} numbers for its dimensions {dims:?}",
                        real.len()
                    ));
                }
                Value::Numeric {
                    dims,
                    real,
                    complex,
                }
            }
            2 => {
                let (_, len) = next()?;
                let len = self.numbers(5, len)?.first().copied().unwrap_or(0.0) as usize;
                let (_, names) = next()?;
                if len == 0 || names.len() % len != 0 {
                    return Err(format!("struct '{name}' has a bad field name length"));
                }
                let names: Vec<String> = names
                    .chunks(len)
                    .map(|c| {
                        let end = c.iter().position(|&b| b == 0).unwrap_or(c.len());
                        String::from_utf8_lossy(&c[..end]).into_owned()
                    })
                    .collect();
                let n = count.ok_or("a struct of too many elements")?;
                let mut fields: Vec<(String, Vec<Value>)> =
                    names.into_iter().map(|f| (f, Vec::new())).collect();
                for _ in 0..n {
                    for f in fields.iter_mut() {
                        let (kind, b) = next()?;
                        if kind != MI_MATRIX {
                            return Err(format!("field '{}' is not an array", f.0));
                        }
                        f.1.push(self.matrix(b, depth + 1)?.1);
                    }
                }
                Value::Struct { dims, fields }
            }
            1 => Value::Other("cell array"),
            3 => Value::Other("object"),
            4 => Value::Other("char array"),
            5 => Value::Other("sparse matrix"),
            _ => Value::Other("unknown class"),
        };
        Ok((name, value))
    }
}

/// The variables of a level-5 MAT-file (its 128-byte header checked by the caller).
pub fn parse(bytes: &[u8]) -> Result<Vec<Var>, String> {
    let little = match bytes.get(126..128) {
        Some(b"IM") => true,
        Some(b"MI") => false,
        _ => return Err("its endianness indicator is neither 'IM' nor 'MI'".into()),
    };
    let r = Reader {
        little,
        budget: std::cell::Cell::new(MAX_NUMBERS),
    };
    let mut vars = Vec::new();
    let mut at = 128;
    while at < bytes.len() {
        let (kind, data, taken) = r.element(&bytes[at..], false)?;
        at += if kind == MI_COMPRESSED {
            taken
        } else {
            taken.div_ceil(8) * 8
        };
        let inflated;
        let (kind, body) = if kind == MI_COMPRESSED {
            let mut out = Vec::new();
            flate2::read::ZlibDecoder::new(data)
                .take(MAX_INFLATED as u64 + 1)
                .read_to_end(&mut out)
                .map_err(|e| format!("a compressed variable does not inflate ({e})"))?;
            if out.len() > MAX_INFLATED {
                return Err(too_big(format!(
                    "a compressed variable inflates to more than {} MiB",
                    MAX_INFLATED >> 20
                )));
            }
            inflated = out;
            let (k, b, _) = r.element(&inflated, true)?;
            (k, b)
        } else {
            (kind, data)
        };
        if kind == MI_MATRIX {
            let (name, value) = r.matrix(body, 0)?;
            vars.push(Var { name, value });
        }
    }
    Ok(vars)
}
