//! Estimate a log from Rust: simulate the paper's motor, write the log as CSV, read it back
//! with the reader `algobs estimate` uses, run the finite-memory observer through the same
//! per-sample path, and compare with the simulation's true velocity.
//!
//! `cargo run --release -p algobs-io --example estimate_log`

use algobs::{InputModel, MotorParams};
use algobs_io::pipeline::{self, Prep};
use algobs_io::read::{read_log, Columns};
use algobs_io::run::{EstimateOptions, EstimatorKind};
use algobs_io::sim::{open_loop, Plant, RunSpec, Signal};
use std::io::Write;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // The paper's motor (A = 61.14, B = 15.14, Coulomb mu = 2) under V = 0.8 + phi(t), 1 s at
    // 1 kHz, position noise 1e-4 rad.
    let params = MotorParams::new(61.14, 15.14, 2.0)?;
    let spec = RunSpec::new(1e-3, 1.0)
        .starting_at([100.0, 0.0])
        .with_noise(1e-4, 1);
    let traj = open_loop(&Plant::new(params), &Signal::paper_input(1.0), &spec);

    // The log a rig would write.
    let path = std::env::temp_dir().join(format!("algobs-example-{}.csv", std::process::id()));
    let mut f = std::io::BufWriter::new(std::fs::File::create(&path)?);
    writeln!(f, "t,position,input")?;
    for k in 0..traj.t.len() {
        writeln!(f, "{},{},{}", traj.t[k], traj.measured[k], traj.input[k])?;
    }
    f.into_inner()?.sync_all()?;

    // Read it back and estimate: the model without friction (the finite-memory observer takes
    // the Coulomb term as part of its constant disturbance).
    let log = read_log(&path, &Columns::default())?;
    std::fs::remove_file(&path)?;
    let model = MotorParams::new(61.14, 15.14, 0.0)?;
    let mut options = EstimateOptions::new(EstimatorKind::FiniteMemory { window: 0.1 }, model);
    options.input_model = InputModel::Smooth;
    let name = path.display().to_string();
    let (rows, pipe) = pipeline::run(&log, options, Prep::default(), &name)?;

    println!("{}", pipe.header(false));
    for k in [0, 99, 100, 500, log.len() - 1] {
        println!(
            "{}",
            pipe.line(log.t[k], log.position[k], log.input[k], &rows[k], None)
        );
    }
    let worst = rows
        .iter()
        .zip(&traj.omega)
        .filter(|(r, _)| r.estimate.ready)
        .map(|(r, w)| (r.estimate.velocity - w).abs())
        .fold(0.0, f64::max);
    println!("max velocity error once ready: {worst:.3e} rad/s");
    if worst.is_nan() || worst >= 0.1 {
        return Err(format!("velocity error {worst} rad/s is too large").into());
    }
    Ok(())
}
