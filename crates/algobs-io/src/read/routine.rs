//! A SysId routine in a DataLog written by WPILib's `SysIdRoutineLog`: its tests found from
//! the log itself. The entry `sysid-test-state-NAME` holds the test being run (`quasistatic-
//! forward`, `dynamic-reverse`, ..., `none` between tests); a test is a run of one state, from
//! its first record to the next record of another state; the motors' entries are
//! `voltage-MOTOR-NAME`, `position-MOTOR-NAME` (and `velocity-`, not used: a controller
//! reports it filtered and late). Each test becomes a log of its own, from its first sample,
//! with the voltage held between samples (a loop's output acts until the next loop), and the
//! pauses between tests are no gaps: each test starts afresh (from rest).

use super::align::{align, Series};
use super::row::{preview, preview_list};
use super::wpilog::DataLog;
use super::{BadSamples, Log, LogError};
use crate::words::{self, Opt};
use algobs::InputModel;

/// The prefix of a routine's state entry.
pub const STATE_PREFIX: &str = "sysid-test-state-";

/// A routine's tests for one motor.
#[derive(Clone, Debug)]
pub struct Routine {
    /// The routine's name (`NAME` of its state entry).
    pub name: String,
    /// The motor (`MOTOR`).
    pub motor: String,
    /// The position's unit as the log declares it (`turn`, `meter`), or empty.
    pub unit: String,
    /// The tests: state and log.
    pub tests: Vec<(String, Log)>,
}

fn not_routine(source_name: &str, reason: String) -> LogError {
    LogError::NotReadable {
        source_name: source_name.to_string(),
        format: "SysId routine (WPILib DataLog)",
        reason,
    }
}

/// Whether the DataLog `bytes` holds a SysIdRoutineLog routine.
pub fn has_routine(bytes: &[u8]) -> bool {
    DataLog::parse("", bytes).is_ok_and(|d| d.names().iter().any(|n| n.starts_with(STATE_PREFIX)))
}

/// The routine's tests for `motor` (the MOTOR of its entries, or `MOTOR-NAME`; needed where
/// the log holds several motors or routines).
pub fn read_routine(
    source_name: &str,
    bytes: &[u8],
    motor: Option<&str>,
) -> Result<Routine, LogError> {
    let log = DataLog::parse(source_name, bytes)?;
    let names = log.names();
    let routines: Vec<&str> = names
        .iter()
        .filter_map(|n| n.strip_prefix(STATE_PREFIX))
        .collect();
    if routines.is_empty() {
        return Err(not_routine(
            source_name,
            format!(
                "it has no entry {STATE_PREFIX}NAME of a SysIdRoutineLog; its entries are: {}",
                preview_list(names.iter().copied())
            ),
        ));
    }
    // Every (routine, motor) pair with a voltage and a position entry.
    let mut pairs = Vec::new();
    for r in &routines {
        let tail = format!("-{r}");
        for n in &names {
            if let Some(m) = n
                .strip_prefix("voltage-")
                .and_then(|m| m.strip_suffix(tail.as_str()))
            {
                if names.contains(&format!("position-{m}{tail}").as_str()) {
                    pairs.push((r.to_string(), m.to_string()));
                }
            }
        }
    }
    let chosen: Vec<&(String, String)> = pairs
        .iter()
        .filter(|(r, m)| motor.is_none_or(|w| w == m || w == format!("{m}-{r}")))
        .collect();
    let listed = || {
        let all: Vec<String> = pairs
            .iter()
            .map(|(r, m)| format!("{m} (routine {r})"))
            .collect();
        preview_list(all.iter().map(String::as_str))
    };
    let (routine, motor) = match chosen.as_slice() {
        [one] => (*one).clone(),
        [] if pairs.is_empty() => {
            return Err(not_routine(
                source_name,
                format!(
                    "the routine {} has no motor with entries voltage-MOTOR-NAME and position-MOTOR-NAME; its entries are: {}",
                    preview(routines[0]),
                    preview_list(names.iter().copied())
                ),
            ))
        }
        [] => {
            return Err(not_routine(
                source_name,
                format!("no motor named '{}'; the motors are: {}", preview(motor.unwrap_or("")), listed()),
            ))
        }
        _ => {
            return Err(not_routine(
                source_name,
                format!("it holds several motors: {}; choose one with {}", listed(), words::name(Opt::Motor)),
            ))
        }
    };
    let (v_name, x_name) = (
        format!("voltage-{motor}-{routine}"),
        format!("position-{motor}-{routine}"),
    );
    let u = log.series(source_name, &v_name, "input")?;
    let x = log.series(source_name, &x_name, "position")?;
    let unit = log
        .entries
        .values()
        .find(|e| e.name == x_name)
        .map(|e| e.metadata.clone())
        .unwrap_or_default();
    let mut states = log.strings(&format!("{STATE_PREFIX}{routine}"));
    states.sort_by_key(|s| s.0);
    // The tests: runs of one state other than "none", each up to the next other state.
    let mut runs: Vec<(String, i64, i64)> = Vec::new();
    for (k, (t, s)) in states.iter().enumerate() {
        if k > 0 && states[k - 1].1 == *s {
            continue;
        }
        if let Some(last) = runs.last_mut() {
            if last.2 == i64::MAX {
                last.2 = *t;
            }
        }
        if s != "none" && !s.is_empty() {
            runs.push((s.clone(), *t, i64::MAX));
        }
    }
    let part = |s: &Series, (a, b): (i64, i64)| {
        let keep: Vec<usize> = (0..s.t.len())
            .filter(|&k| s.t[k] >= a && s.t[k] < b)
            .collect();
        Series {
            name: s.name.clone(),
            t: keep.iter().map(|&k| s.t[k]).collect(),
            v: keep.iter().map(|&k| s.v[k]).collect(),
        }
    };
    let mut tests = Vec::new();
    for (state, a, b) in runs {
        let (xs, us) = (part(&x, (a, b)), part(&u, (a, b)));
        if xs.t.len() < 3 {
            continue;
        }
        let test = align(
            source_name,
            &xs,
            &us,
            1_000_000,
            InputModel::ZeroOrderHold,
            BadSamples::Error,
        )?;
        tests.push((state, test));
    }
    if tests.is_empty() {
        return Err(not_routine(
            source_name,
            format!(
                "the routine {} logged no test with samples of {}",
                preview(&routine),
                preview(&x_name)
            ),
        ));
    }
    Ok(Routine {
        name: routine,
        motor,
        unit,
        tests,
    })
}
