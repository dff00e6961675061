//! The runs as CSV files (`open_loop_*.csv`, `closed_loop_*.csv`).

use crate::output::{number, write_atomically, WriteError};
use crate::paper::OpenLoopRun;
use crate::simulate::ClosedLoopRun;
use std::path::Path;

fn csv_file(
    path: &Path,
    header: &str,
    rows: impl Iterator<Item = Vec<f64>>,
) -> Result<(), WriteError> {
    write_atomically(path, |w: &mut dyn std::io::Write| {
        let e = |source| WriteError {
            path: path.to_path_buf(),
            source,
        };
        writeln!(w, "{header}").map_err(e)?;
        for row in rows {
            let line: Vec<String> = row
                .iter()
                .map(|&x| {
                    if x.is_finite() {
                        number(x)
                    } else {
                        String::new()
                    }
                })
                .collect();
            writeln!(w, "{}", line.join(",")).map_err(e)?;
        }
        Ok(())
    })
}

fn or_nan(ready: bool, x: f64) -> f64 {
    if ready {
        x
    } else {
        f64::NAN
    }
}

pub(super) fn open_loop_csv(path: &Path, r: &OpenLoopRun) -> Result<(), WriteError> {
    let tr = &r.trajectory;
    csv_file(
        path,
        "t,input,theta,omega,alpha,position,velocity_algebraic,acceleration_algebraic,velocity_backward_difference,acceleration_backward_difference,mu_algebraic,mu_backward_difference",
        (0..tr.t.len()).map(|k| {
            let (a, b) = (r.algebraic[k], r.backward[k]);
            let mu = |c: Option<algobs::CoulombEstimate>| c.map_or(f64::NAN, |c| c.disturbance);
            vec![
                tr.t[k],
                tr.input[k],
                tr.theta[k],
                tr.omega[k],
                tr.alpha[k],
                tr.measured[k],
                or_nan(a.ready, a.velocity),
                or_nan(a.ready, a.acceleration),
                or_nan(b.ready, b.velocity),
                or_nan(b.ready, b.acceleration),
                mu(r.coulomb_algebraic[k]),
                mu(r.coulomb_backward[k]),
            ]
        }),
    )
}

pub(super) fn closed_loop_csv(path: &Path, runs: [&ClosedLoopRun; 2]) -> Result<(), WriteError> {
    let t = &runs[0].trajectory.t;
    csv_file(
        path,
        "t,reference,theta_algebraic,measured_algebraic,velocity_estimate_algebraic,voltage_algebraic,theta_backward_difference,measured_backward_difference,velocity_estimate_backward_difference,voltage_backward_difference",
        (0..t.len()).map(|k| {
            let mut row = vec![t[k], runs[0].reference[k]];
            for r in runs {
                let e = r.estimates[k];
                row.extend([r.trajectory.theta[k], r.trajectory.measured[k], or_nan(e.ready, e.velocity), r.command[k]]);
            }
            row
        }),
    )
}
