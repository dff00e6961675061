//! The pipeline on columns in memory (a binding's arrays) instead of a file: each row checked
//! as the file reader checks it ([`crate::read::columns`]), then through [`Pipeline::push`],
//! so the results are those of `algobs estimate` on a log of the same numbers.

use super::file::FileError;
use super::{Output, Pipeline, Prep};
use crate::read::columns::{check_lengths, check_row, stamp_as_read};
use crate::read::BadSamples;
use crate::run::{EstimateOptions, WindowTooLong};

/// Refuse a finite `window` longer than the times' span ([`WindowTooLong::check`]; twice it
/// for the two-sided estimate). Only when both ends are finite: a bad time is the row
/// check's error.
pub fn check_window_span(
    t: &[f64],
    window: Option<f64>,
    prep: &Prep,
    two_sided: bool,
) -> Result<(), WindowTooLong> {
    if let (Some(w), Some(&first), Some(&last)) = (window, t.first(), t.last()) {
        if first.is_finite() && last.is_finite() {
            let span =
                stamp_as_read(last).since(&stamp_as_read(first)) * prep.time_scale.unwrap_or(1.0);
            WindowTooLong::check(w, span, two_sided)?;
        }
    }
    Ok(())
}

/// Run the pipeline over the columns `t`, `position`, `input` (named `names` in messages; row
/// `k` is line `first_line + k` in every message, so a binding passing 0 reports 0-based
/// indices), calling `each` with every row's results in order; the pipeline is returned for
/// its warnings and counts. The rows are checked one by one as they go (as `estimate`
/// streaming a CSV file does): a bad row (NaN, a time that does not increase, a gap, a wrap
/// jump) stops the run with the reader's or the pipeline's error. A finite `window` longer
/// than the columns' time span (`--window`) is an error (checked first, as `estimate` does for
/// a whole log). The time stamps are those the CSV reader makes of the numbers' shortest
/// digits ([`stamp_as_read`]), so the results are `algobs estimate`'s on a CSV file of the same
/// numbers (written as Python's `repr` writes them), bit for bit.
#[allow(clippy::too_many_arguments)]
pub fn run_columns(
    t: &[f64],
    position: &[f64],
    input: &[f64],
    names: [&str; 3],
    first_line: u64,
    options: EstimateOptions,
    prep: Prep,
    window: Option<f64>,
    source_name: &str,
    each: &mut dyn FnMut(&Output),
) -> Result<Pipeline, FileError> {
    check_lengths(source_name, names, [t.len(), position.len(), input.len()])?;
    check_window_span(t, window, &prep, false)?;
    let policy: BadSamples = prep.policy;
    let mut pipe = Pipeline::new(options, prep, source_name);
    for k in 0..t.len() {
        let line = first_line + k as u64;
        let row = [t[k], position[k], input[k]];
        check_row(
            source_name,
            names,
            line,
            row,
            (k > 0).then(|| t[k - 1]),
            policy,
        )?;
        let o = pipe.push(line, stamp_as_read(row[0]), row[1], row[2])?;
        each(&o);
    }
    Ok(pipe)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::read::Log;
    use crate::run::EstimatorKind;
    use crate::sim::{open_loop, Plant, RunSpec, Signal};
    use algobs::MotorParams;

    fn options() -> EstimateOptions {
        let model = MotorParams::new(61.14, 15.14, 0.0).unwrap();
        EstimateOptions::new(EstimatorKind::FiniteMemory { window: 0.1 }, model)
    }

    #[test]
    fn columns_give_the_rows_of_the_whole_log_run() {
        let params = MotorParams::new(61.14, 15.14, 2.0).unwrap();
        let spec = RunSpec::new(1e-3, 0.5)
            .starting_at([100.0, 0.0])
            .with_noise(1e-3, 1);
        let traj = open_loop(&Plant::new(params), &Signal::paper_input(1.0), &spec);
        let mut log = Log::from_columns(traj.t.clone(), traj.measured.clone(), traj.input.clone());
        log.line = (0..log.len() as u64).collect();
        let (rows, _) = super::super::run(&log, options(), Prep::default(), "arrays").unwrap();
        let mut got = Vec::new();
        let names = ["t", "position", "input"];
        let (t, x, u) = (&traj.t, &traj.measured, &traj.input);
        run_columns(
            t,
            x,
            u,
            names,
            0,
            options(),
            Prep::default(),
            Some(0.1),
            "arrays",
            &mut |o| got.push(*o),
        )
        .unwrap();
        assert_eq!(got, rows);
        assert!(got.last().unwrap().estimate.ready);
    }

    #[test]
    fn errors_name_the_row_from_first_line() {
        let t: Vec<f64> = (0..300).map(|k| k as f64 * 1e-3).collect();
        let mut x = vec![0.0; 300];
        let u = vec![0.0; 300];
        x[200] = f64::NAN;
        let names = ["t", "position", "input"];
        let run = |t: &[f64], x: &[f64], w: f64| {
            run_columns(
                t,
                x,
                &u,
                names,
                0,
                options(),
                Prep::default(),
                Some(w),
                "arrays",
                &mut |_| {},
            )
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default()
        };
        let e = run(&t, &x, 0.1);
        assert!(e.contains("index 200, argument 'position'"), "{e}");
        let e = run(&t, &x, 1.0);
        assert!(e.contains("window 1 s is longer than the log"), "{e}");
        let mut t2 = t.clone();
        t2[10] = t2[9];
        let e = run(&t2, &u, 0.1);
        assert!(
            e.contains("index 10") && e.contains("does not increase"),
            "{e}"
        );
    }
}
