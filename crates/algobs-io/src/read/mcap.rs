//! Reading MCAP files with ROS 2 messages (a ROS 2 bag since Iron; Foxglove's recordings),
//! through Foxglove's `mcap` crate; the messages decoded by [`super::cdr`].
//!
//! A column is `TOPIC.FIELD`: `/motor/voltage.data`, an array's element by the message's
//! `name` list (`/joint_states.position[motor]`) or by index (`.position[1]`), a nested field
//! by dots. A sample's time is its message's `header.stamp` (`sec` and `nanosec`) where it has
//! one, else the message's log time, both integer nanoseconds, kept exact ([`super::align`]).
//! Position and input may be on different topics at different rates: the input is aligned to
//! the position's stamps by the input model.

use super::align::{align, Series};
use super::cdr::{Schema, Value};
use super::row::{preview, preview_list};
use super::{BadSamples, Columns, Log, LogError};
use std::collections::BTreeMap;

/// Nanoseconds a second.
const TICKS: i64 = 1_000_000_000;

/// `TOPIC.FIELD` as the topic and the field path (a topic name holds no dot).
fn split(column: &str) -> (&str, &str) {
    column.split_once('.').unwrap_or((column, ""))
}

/// A topic as the file declares it.
struct Topic {
    schema: Option<Result<Schema, String>>,
    type_name: String,
    encoding: String,
    /// The number paths of its first message, for listings.
    paths: Option<Vec<String>>,
}

fn not_readable(source_name: &str, reason: String) -> LogError {
    LogError::NotReadable {
        source_name: source_name.to_string(),
        format: "MCAP",
        reason,
    }
}

/// The stamp of a decoded message: `header.stamp` in nanoseconds, or `log_time`.
fn stamp(v: &Value, log_time: u64) -> i64 {
    let get = |p: &str| {
        v.at(p).and_then(|x| match x {
            Value::Int(i) => Some(*i),
            _ => None,
        })
    };
    match (get("header.stamp.sec"), get("header.stamp.nanosec")) {
        (Some(s), Some(ns)) => s * TICKS + ns,
        _ => log_time as i64,
    }
}

/// Read an MCAP file of ROS 2 messages: the position and input columns name topics' fields
/// (module docs), the time column is not used; the input aligned to the position's stamps by
/// `columns.input_model` ([`super::align`]).
pub fn parse_mcap(
    source_name: &str,
    bytes: &[u8],
    columns: &Columns,
    policy: BadSamples,
) -> Result<Log, LogError> {
    let wanted = [(&columns.position, "position"), (&columns.input, "input")];
    let mut series: Vec<Series> = wanted.iter().map(|(c, _)| Series::named(c)).collect();
    let mut topics: BTreeMap<String, Topic> = BTreeMap::new();
    let mut failed = [false; 2];
    let stream =
        mcap::MessageStream::new(bytes).map_err(|e| not_readable(source_name, e.to_string()))?;
    for m in stream {
        let m =
            m.map_err(|e| not_readable(source_name, format!("it is truncated or corrupt ({e})")))?;
        let ch = &m.channel;
        let topic = topics.entry(ch.topic.clone()).or_insert_with(|| {
            let schema = ch.schema.as_ref();
            Topic {
                schema: schema.filter(|_| ch.message_encoding == "cdr").map(|s| {
                    if s.encoding == "ros2msg" {
                        Schema::parse(&s.name, &String::from_utf8_lossy(&s.data))
                    } else {
                        Err(format!(
                            "its schema is '{}', not 'ros2msg'",
                            preview(&s.encoding)
                        ))
                    }
                }),
                type_name: schema.map(|s| s.name.clone()).unwrap_or_default(),
                encoding: ch.message_encoding.clone(),
                paths: None,
            }
        });
        let used: Vec<usize> = (0..wanted.len())
            .filter(|&j| split(wanted[j].0).0 == ch.topic)
            .collect();
        if used.is_empty() && topic.paths.is_some() {
            continue;
        }
        let Some(Ok(schema)) = &topic.schema else {
            if let Some(&j) = used.first() {
                let why = match &topic.schema {
                    Some(Err(e)) => e.clone(),
                    _ => format!(
                        "its messages are encoded as '{}'; algobs reads ROS 2 messages ('cdr' with a 'ros2msg' schema)",
                        preview(&topic.encoding)
                    ),
                };
                return Err(not_readable(
                    source_name,
                    format!(
                        "topic '{}' ({}): {why}",
                        preview(split(wanted[j].0).0),
                        wanted[j].1
                    ),
                ));
            }
            topic.paths = Some(Vec::new());
            continue;
        };
        let value = match schema.decode(&m.data) {
            Ok(v) => v,
            Err(e) if !used.is_empty() => {
                return Err(not_readable(
                    source_name,
                    format!(
                        "message {} of topic '{}': {e}",
                        series[used[0]].t.len() + 1,
                        preview(&ch.topic)
                    ),
                ))
            }
            Err(_) => continue,
        };
        if topic.paths.is_none() {
            topic.paths = Some(value.number_paths());
        }
        for j in used {
            let path = split(wanted[j].0).1;
            match value.at(path).and_then(Value::number) {
                Some(x) => {
                    series[j].t.push(stamp(&value, m.log_time));
                    series[j].v.push(x);
                }
                // (Listed with every topic once the file is read.)
                None => failed[j] = true,
            }
        }
    }
    for (j, s) in series.iter().enumerate() {
        if s.t.is_empty() || failed[j] {
            return Err(missing(source_name, &topics, wanted[j]));
        }
    }
    align(
        source_name,
        &series[0],
        &series[1],
        TICKS,
        columns.input_model,
        policy,
    )
}

/// The error for a column not found: every topic's numeric fields as columns.
fn missing(
    source_name: &str,
    topics: &BTreeMap<String, Topic>,
    (column, role): (&String, &'static str),
) -> LogError {
    let mut found = Vec::new();
    for (name, t) in topics {
        match &t.paths {
            Some(p) if !p.is_empty() => found.extend(p.iter().map(|f| format!("{name}.{f}"))),
            _ => found.push(format!("{name} ({}, not read)", t.type_name)),
        }
    }
    LogError::MissingStream {
        source_name: source_name.to_string(),
        kind: "topic field",
        name: preview(column),
        role,
        found: if found.is_empty() {
            "no messages".into()
        } else {
            preview_list(found.iter().map(String::as_str))
        },
    }
}
