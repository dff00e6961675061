//! ROS 2 messages: their definitions (the `ros2msg` text an MCAP schema holds) and their CDR
//! encoding (OMG's Common Data Representation, as ROS 2's default middleware writes it),
//! decoded into a tree of values; fields found by a path (`header.stamp.sec`, `data`,
//! `position[motor]`, `position[1]`).
//!
//! A definition is the message's fields, one `TYPE NAME` a line (a default value after the
//! name, a constant `TYPE NAME=VALUE` and `#` comments ignored), then the definitions of the
//! types it uses, each after a line of `=` and `MSG: pkg/Type`. A type is a primitive
//! (`bool`, `byte`, `char`, `int8`...`uint64`, `float32`, `float64`, `string`), a message
//! (`pkg/Type`, `pkg/msg/Type`, `Type` of the same package, `Header` for `std_msgs/Header`),
//! each as an unbounded sequence `T[]`, a bounded one `T[<=N]` or an array `T[N]`.
//!
//! CDR: a 4-byte encapsulation header (`00 01` little-endian, `00 00` big-endian), then the
//! fields in order, each primitive aligned to its size (8 for 64-bit types) counted from the
//! end of the header; a string is a `u32` length (with its NUL) and the bytes, a sequence a
//! `u32` count and the elements, an array the elements alone.

use std::collections::HashMap;

/// A decoded value.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A floating-point number.
    Num(f64),
    /// An integer (`bool`, `byte`, `char` and every integer type; a `uint64` above `i64::MAX`
    /// wraps).
    Int(i64),
    /// A string.
    Text(String),
    /// A sequence or an array.
    List(Vec<Value>),
    /// A message: its fields in order.
    Record(Vec<(String, Value)>),
}

impl Value {
    /// The value as a number, if it is one.
    pub fn number(&self) -> Option<f64> {
        match *self {
            Value::Num(v) => Some(v),
            Value::Int(i) => Some(i as f64),
            _ => None,
        }
    }

    /// A message's field.
    pub fn field(&self, name: &str) -> Option<&Value> {
        match self {
            Value::Record(f) => f.iter().find(|(n, _)| n == name).map(|(_, v)| v),
            _ => None,
        }
    }

    /// The value at `path` (module docs): fields by `.`, list elements by `[INDEX]` or by
    /// `[NAME]`, the index of NAME in the message's `name` list (a JointState's joints).
    pub fn at(&self, path: &str) -> Option<&Value> {
        let mut cur = self;
        for (field, sel) in segments(path)? {
            let parent = cur;
            cur = parent.field(field)?;
            if let Some(sel) = sel {
                let Value::List(items) = cur else { return None };
                let k = match sel.parse::<usize>() {
                    Ok(k) => k,
                    Err(_) => match parent.field("name") {
                        Some(Value::List(names)) => names
                            .iter()
                            .position(|n| matches!(n, Value::Text(t) if t == sel))?,
                        _ => return None,
                    },
                };
                cur = items.get(k)?;
            }
        }
        Some(cur)
    }

    /// The paths of the numbers in this message (arrays by their names where the message has a
    /// `name` list as long, else by index, at most a few of each), for listings.
    pub fn number_paths(&self) -> Vec<String> {
        let mut out = Vec::new();
        leaves(self, "", &mut out);
        out
    }
}

/// At most this many elements of a list are listed.
const LISTED_ELEMENTS: usize = 4;

fn leaves(v: &Value, prefix: &str, out: &mut Vec<String>) {
    let Value::Record(fields) = v else { return };
    let names: Option<Vec<&str>> = match v.field("name") {
        Some(Value::List(n)) => n
            .iter()
            .map(|x| match x {
                Value::Text(t) => Some(t.as_str()),
                _ => None,
            })
            .collect(),
        _ => None,
    };
    for (name, f) in fields {
        let path = if prefix.is_empty() {
            name.clone()
        } else {
            format!("{prefix}.{name}")
        };
        match f {
            Value::Num(_) | Value::Int(_) => out.push(path),
            Value::Record(_) => leaves(f, &path, out),
            Value::List(items) => {
                for (k, item) in items.iter().enumerate().take(LISTED_ELEMENTS) {
                    let sel = match &names {
                        Some(n) if n.len() == items.len() => n[k].to_string(),
                        _ => k.to_string(),
                    };
                    match item {
                        Value::Num(_) | Value::Int(_) => out.push(format!("{path}[{sel}]")),
                        Value::Record(_) => leaves(item, &format!("{path}[{sel}]"), out),
                        _ => {}
                    }
                }
            }
            Value::Text(_) => {}
        }
    }
}

/// `a.b[c].d` as `[("a", None), ("b", Some("c")), ("d", None)]` (a selector may hold dots).
fn segments(path: &str) -> Option<Vec<(&str, Option<&str>)>> {
    let mut out = Vec::new();
    let mut rest = path;
    while !rest.is_empty() {
        let end = rest.find(['.', '[']).unwrap_or(rest.len());
        let field = &rest[..end];
        rest = &rest[end..];
        let mut sel = None;
        if let Some(r) = rest.strip_prefix('[') {
            let close = r.find(']')?;
            sel = Some(&r[..close]);
            rest = &r[close + 1..];
        }
        out.push((field, sel));
        rest = rest.strip_prefix('.').unwrap_or(rest);
    }
    Some(out)
}

/// A field's type.
#[derive(Clone, Debug, PartialEq)]
enum Kind {
    Prim(&'static str, usize),
    Text,
    Msg(String),
}

/// A field: its name, type, and `None` for one value, `Some(None)` for a sequence,
/// `Some(Some(n))` for an array of `n`.
type Field = (String, Kind, Option<Option<usize>>);

/// A message definition with the definitions it uses.
#[derive(Clone, Debug)]
pub struct Schema {
    main: String,
    types: HashMap<String, Vec<Field>>,
}

fn primitive(t: &str) -> Option<(&'static str, usize)> {
    Some(match t {
        "bool" => ("bool", 1),
        "byte" | "char" | "uint8" => ("uint8", 1),
        "int8" => ("int8", 1),
        "int16" => ("int16", 2),
        "uint16" => ("uint16", 2),
        "int32" => ("int32", 4),
        "uint32" => ("uint32", 4),
        "int64" => ("int64", 8),
        "uint64" => ("uint64", 8),
        "float32" => ("float32", 4),
        "float64" => ("float64", 8),
        _ => return None,
    })
}

/// `pkg/msg/Type` as `pkg/Type`.
fn short(name: &str) -> String {
    name.replace("/msg/", "/")
}

impl Schema {
    /// Parse the definition `text` of the message `name` (`sensor_msgs/msg/JointState`).
    pub fn parse(name: &str, text: &str) -> Result<Self, String> {
        let main = short(name);
        let mut types = HashMap::new();
        let mut current = main.clone();
        let mut fields = Vec::new();
        let package = |t: &str| t.split('/').next().unwrap_or("").to_string();
        for raw in text.lines() {
            let line = raw.split('#').next().unwrap_or("").trim();
            if line.starts_with("===") {
                continue;
            }
            if let Some(t) = line.strip_prefix("MSG:") {
                types.insert(current.clone(), std::mem::take(&mut fields));
                current = short(t.trim());
                continue;
            }
            let mut words = line.split_whitespace();
            let (Some(ty), Some(fname)) = (words.next(), words.next()) else {
                continue;
            };
            if fname.contains('=') || words.next().is_some_and(|w| w.starts_with('=')) {
                continue; // a constant
            }
            let (base, count) = match ty.find('[') {
                None => (ty, None),
                Some(i) => {
                    let inner = ty[i + 1..].trim_end_matches(']');
                    let n = if inner.is_empty() || inner.starts_with("<=") {
                        None
                    } else {
                        Some(
                            inner
                                .parse()
                                .map_err(|_| format!("cannot read the type '{ty}'"))?,
                        )
                    };
                    (&ty[..i], Some(n))
                }
            };
            let base = base.split("<=").next().unwrap_or(base);
            let kind = if let Some((p, s)) = primitive(base) {
                Kind::Prim(p, s)
            } else if base == "string" {
                Kind::Text
            } else if base == "wstring" {
                return Err("wide strings (wstring) are not read".into());
            } else if base == "Header" {
                Kind::Msg("std_msgs/Header".into())
            } else if base.contains('/') {
                Kind::Msg(short(base))
            } else {
                Kind::Msg(format!("{}/{base}", package(&current)))
            };
            fields.push((fname.to_string(), kind, count));
        }
        types.insert(current, fields);
        Ok(Self { main, types })
    }

    /// Decode one message's CDR bytes.
    pub fn decode(&self, data: &[u8]) -> Result<Value, String> {
        if data.len() < 4 {
            return Err("the message is shorter than its CDR header".into());
        }
        let little = match data[1] {
            0 => false,
            1 => true,
            k => return Err(format!("the CDR encapsulation {k} is not plain CDR")),
        };
        let mut r = Reader {
            b: &data[4..],
            at: 0,
            little,
        };
        self.message(&self.main, &mut r, 0)
    }

    fn message(&self, name: &str, r: &mut Reader, depth: usize) -> Result<Value, String> {
        if depth > 32 {
            return Err("message types nest too deep".into());
        }
        let fields = self
            .types
            .get(name)
            .or_else(|| {
                // A bare name of another package: the one definition of that name.
                let last = name.rsplit('/').next()?;
                let mut m = self
                    .types
                    .iter()
                    .filter(|(k, _)| k.rsplit('/').next() == Some(last));
                let one = m.next()?;
                m.next().is_none().then_some(one.1)
            })
            .ok_or_else(|| format!("the definition of '{name}' is missing from the schema"))?;
        let mut out = Vec::with_capacity(fields.len());
        for (fname, kind, count) in fields {
            let v = match count {
                None => self.one(kind, r, depth)?,
                Some(n) => {
                    let n = match n {
                        Some(n) => *n,
                        None => r.uint(4)? as usize,
                    };
                    if n > r.b.len() {
                        return Err(format!("field '{fname}' claims {n} elements"));
                    }
                    let mut items = Vec::with_capacity(n);
                    for _ in 0..n {
                        items.push(self.one(kind, r, depth)?);
                    }
                    Value::List(items)
                }
            };
            out.push((fname.clone(), v));
        }
        Ok(Value::Record(out))
    }

    fn one(&self, kind: &Kind, r: &mut Reader, depth: usize) -> Result<Value, String> {
        Ok(match kind {
            Kind::Prim(p, size) => {
                let u = r.uint(*size)?;
                match *p {
                    "float32" => Value::Num(f32::from_bits(u as u32) as f64),
                    "float64" => Value::Num(f64::from_bits(u)),
                    "int8" => Value::Int(u as u8 as i8 as i64),
                    "int16" => Value::Int(u as u16 as i16 as i64),
                    "int32" => Value::Int(u as u32 as i32 as i64),
                    _ => Value::Int(u as i64),
                }
            }
            Kind::Text => {
                let n = r.uint(4)? as usize;
                let bytes = r.take(n)?;
                let bytes = bytes.strip_suffix(&[0]).unwrap_or(bytes);
                Value::Text(String::from_utf8_lossy(bytes).into_owned())
            }
            Kind::Msg(m) => self.message(m, r, depth + 1)?,
        })
    }
}

struct Reader<'a> {
    b: &'a [u8],
    at: usize,
    little: bool,
}

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Result<&[u8], String> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.b.len());
        let end = end.ok_or("the message ends inside a field")?;
        let s = &self.b[self.at..end];
        self.at = end;
        Ok(s)
    }

    /// An unsigned integer of `size` bytes, aligned to `size`.
    fn uint(&mut self, size: usize) -> Result<u64, String> {
        self.at = self.at.div_ceil(size) * size;
        let little = self.little;
        let b = self.take(size)?;
        Ok(if little {
            b.iter().rev().fold(0, |a, &x| (a << 8) | x as u64)
        } else {
            b.iter().fold(0, |a, &x| (a << 8) | x as u64)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const JOINT_STATE: &str = "std_msgs/Header header\nstring[] name\nfloat64[] position\n\
        float64[] velocity\nfloat64[] effort\n\
        ================================================================================\n\
        MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n\
        ================================================================================\n\
        MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n";

    #[test]
    fn a_joint_state_decodes_and_its_fields_are_found_by_name() {
        let s = Schema::parse("sensor_msgs/msg/JointState", JOINT_STATE).unwrap();
        let mut b = vec![0, 1, 0, 0];
        b.extend(7i32.to_le_bytes()); // sec
        b.extend(9u32.to_le_bytes()); // nanosec
        b.extend(1u32.to_le_bytes()); // frame_id: ""
        b.push(0);
        b.extend([0; 3]); // align 4
        b.extend(2u32.to_le_bytes()); // names
        for n in ["arm", "motor"] {
            b.extend((n.len() as u32 + 1).to_le_bytes());
            b.extend(n.as_bytes());
            b.push(0);
            while b.len() % 4 != 0 {
                b.push(0);
            }
        }
        b.extend(2u32.to_le_bytes()); // position
        while (b.len() - 4) % 8 != 0 {
            b.push(0);
        }
        b.extend(1.5f64.to_le_bytes());
        b.extend(2.5f64.to_le_bytes());
        for _ in 0..2 {
            b.extend(0u32.to_le_bytes());
        }
        let v = s.decode(&b).unwrap();
        assert_eq!(v.at("position[motor]").and_then(Value::number), Some(2.5));
        assert_eq!(v.at("position[0]").and_then(Value::number), Some(1.5));
        assert_eq!(
            v.at("header.stamp.nanosec").and_then(Value::number),
            Some(9.0)
        );
        assert_eq!(v.at("position[leg]"), None);
        let paths = v.number_paths();
        assert!(paths.contains(&"position[motor]".to_string()), "{paths:?}");
        assert!(s.decode(&b[..20]).is_err());
    }
}
