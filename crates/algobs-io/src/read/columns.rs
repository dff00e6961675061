//! A log from columns in memory (a binding's arrays), checked as a file's columns are: every
//! time finite and strictly increasing, every position and input finite (a bad position or
//! input, and a time that does not increase, kept as a bad sample under
//! [`BadSamples::Restart`], for the pipeline to judge), at least one row, the three columns
//! of one length.
//! The errors are the file reader's ([`LogError`]), with `first_line + k` as row `k`'s line
//! (a binding passes 0, so that its messages give the 0-based index).

use super::{BadSamples, Log, LogError, Stamp};

/// Check the columns `t`, `position`, `input` (named `names` in messages, e.g. the keyword
/// arguments of a binding) and make them a [`Log`]; row `k` is line `first_line + k` in
/// messages and in [`Log::line`] (so in the pipeline's errors too). The time stamps are those
/// of a CSV file of the same numbers ([`stamp_as_read`]).
pub fn log_from_columns(
    source_name: &str,
    t: Vec<f64>,
    position: Vec<f64>,
    input: Vec<f64>,
    names: [&str; 3],
    policy: BadSamples,
    first_line: u64,
) -> Result<Log, LogError> {
    check_lengths(source_name, names, [t.len(), position.len(), input.len()])?;
    for k in 0..t.len() {
        let prev = (k > 0).then(|| t[k - 1]);
        let row = [t[k], position[k], input[k]];
        check_row(source_name, names, first_line + k as u64, row, prev, policy)?;
    }
    let line = (0..t.len() as u64).map(|k| first_line + k).collect();
    let stamp = t.iter().map(|&v| stamp_as_read(v)).collect();
    Ok(Log {
        t,
        position,
        input,
        line,
        stamp,
    })
}

/// The stamp the CSV reader makes of `v` written in its shortest round-trip digits (as
/// Python's `repr`, pandas' `to_csv` and `algobs estimate`'s output write it): the digits'
/// integer part and fraction ([`Stamp::parse`]). Columns stamped so give the numbers of
/// `algobs estimate` on such a CSV file bit for bit ([`Stamp::from_f64`] differs from it in
/// the last bits of the fraction for `|v| >= 1`).
pub fn stamp_as_read(v: f64) -> Stamp {
    if !v.is_finite() {
        return Stamp::from_f64(v);
    }
    let mut b = ryu::Buffer::new();
    Stamp::parse(b.format_finite(v), v)
}

/// Check that the three columns (of lengths `lens`, named `names`) have one length, at least
/// one row.
pub fn check_lengths(
    source_name: &str,
    names: [&str; 3],
    lens: [usize; 3],
) -> Result<(), LogError> {
    for j in 1..3 {
        if lens[j] != lens[0] {
            return Err(LogError::WrongShape {
                source_name: source_name.to_string(),
                variable: names[j].to_string(),
                shape: format!("{} elements where '{}' has {}", lens[j], names[0], lens[0]),
            });
        }
    }
    if lens[0] == 0 {
        return Err(LogError::NoRows {
            source_name: source_name.to_string(),
        });
    }
    Ok(())
}

/// Check one row of in-memory columns (`row`: time, position, input; `previous`: the time of
/// the row before), as [`log_from_columns`] does for each: the time finite and above the
/// previous one, the position and input finite unless `policy` keeps bad samples.
pub fn check_row(
    source_name: &str,
    names: [&str; 3],
    line: u64,
    row: [f64; 3],
    previous: Option<f64>,
    policy: BadSamples,
) -> Result<(), LogError> {
    for (j, v) in row.into_iter().enumerate() {
        // A bad position or input is kept for BadSamples::Restart; a bad time never is.
        if !v.is_finite() && (j == 0 || policy == BadSamples::Error) {
            return Err(LogError::NotFinite {
                source_name: source_name.to_string(),
                line,
                column: names[j].to_string(),
                text: v.to_string(),
            });
        }
    }
    match previous {
        // (Under BadSamples::Restart the pipeline takes such a row as a bad one.)
        Some(p) if row[0] <= p && policy == BadSamples::Error => Err(LogError::TimeNotIncreasing {
            source_name: source_name.to_string(),
            line,
            column: names[0].to_string(),
            value: row[0],
            previous: p,
        }),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const NAMES: [&str; 3] = ["t", "position", "input"];

    fn check(t: &[f64], x: &[f64], u: &[f64], policy: BadSamples) -> Result<Log, String> {
        log_from_columns(
            "arrays",
            t.to_vec(),
            x.to_vec(),
            u.to_vec(),
            NAMES,
            policy,
            0,
        )
        .map_err(|e| e.to_string())
    }

    #[test]
    fn a_good_log_keeps_its_columns_and_numbers_rows_from_first_line() {
        let log = check(&[0.0, 0.5], &[1.0, 2.0], &[3.0, 4.0], BadSamples::Error).unwrap();
        assert_eq!(log.line, vec![0, 1]);
        assert_eq!(log.position, vec![1.0, 2.0]);
        assert_eq!(log.stamp(1).since(&log.stamp(0)), 0.5);
    }

    #[test]
    fn stamps_are_those_of_the_shortest_digits() {
        let s = stamp_as_read(1000.1);
        assert_eq!((s.int, s.frac), (1000, 0.1));
        assert_ne!(Stamp::from_f64(1000.1).frac, 0.1);
        assert_eq!(stamp_as_read(0.25), Stamp::from_f64(0.25));
        assert_eq!(stamp_as_read(1e-7), Stamp::from_f64(1e-7));
    }

    #[test]
    fn bad_columns_name_the_row_and_column() {
        let e = check(
            &[0.0, 1.0, 2.0],
            &[0.0, f64::NAN, 1.0],
            &[0.0; 3],
            BadSamples::Error,
        )
        .unwrap_err();
        assert!(
            e.contains("line 1, column 'position'") && e.contains("finite"),
            "{e}"
        );
        let e = check(&[0.0, 1.0, 0.5], &[0.0; 3], &[0.0; 3], BadSamples::Error).unwrap_err();
        assert!(
            e.contains("line 2") && e.contains("does not increase"),
            "{e}"
        );
        let e = check(&[0.0, 1.0], &[0.0; 3], &[0.0; 2], BadSamples::Error).unwrap_err();
        assert!(e.contains("'position'") && e.contains("3 elements"), "{e}");
        let e = check(&[], &[], &[], BadSamples::Error).unwrap_err();
        assert!(e.contains("no data rows"), "{e}");
        let e = check(&[0.0, f64::NAN], &[0.0; 2], &[0.0; 2], BadSamples::Restart).unwrap_err();
        assert!(e.contains("column 't'"), "{e}");
        let log = check(
            &[0.0, 1.0],
            &[0.0, f64::NAN],
            &[0.0; 2],
            BadSamples::Restart,
        )
        .unwrap();
        assert!(log.is_bad(1));
    }
}
