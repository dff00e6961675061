//! `algobs`: algebraic state estimation of DC motors from the command line.
//!
//! Thin wiring only: argument parsing here and in [`args`], one file per command in [`cmd`],
//! everything else in `algobs`, `algobs-io` and `algobs-lab`.

mod args;
mod cmd;
mod manners;

use args::{EstimateArgs, IdentifyArgs, StreamArgs};
use clap::{Parser, Subcommand};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "algobs",
    version,
    about = "Algebraic (non-asymptotic) state estimation of DC motors"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// `identify --on-bad-sample`'s help (it writes no rows).
const IDENTIFY_BAD_SAMPLE: &str = "A NaN or infinite position or input, a time that does not increase, or a gap in time (a step over --max-gap): `error` refuses the log naming the row; `restart` leaves out the modulating windows that hold one, and warns with the count";

/// `stream --time-col`'s help (it reads CSV text).
const STREAM_TIME_COL: &str = "Name of the time column (seconds, or see --time-scale); a header without it takes row k at k times --step";

#[derive(Subcommand)]
enum Command {
    /// Reproduce the paper: open-loop estimation, Coulomb friction, PD control; data, figures,
    /// summary.json and a report with every claim checked.
    Paper(cmd::paper::PaperArgs),
    /// Write a log of the simulated motor (t,position,input; the paper's open-loop experiment
    /// by default) to try the other commands on.
    #[command(allow_negative_numbers = true)]
    Simulate(args::SimulateArgs),
    /// Estimate velocity, acceleration and disturbance from a log (CSV with a header, or a
    /// MATLAB level-5 MAT-file; `-` for stdin; gzip read as it is). One row out per row in;
    /// the rows of the first window (the start-up) have `ready` 0 and no estimate.
    #[command(allow_negative_numbers = true)]
    Estimate(EstimateArgs),
    /// Identify A, B, Coulomb friction and offset from a log (modulating functions).
    #[command(
        allow_negative_numbers = true,
        mut_arg("on_bad_sample", |a| a.help(IDENTIFY_BAD_SAMPLE))
    )]
    Identify(IdentifyArgs),
    /// Estimate line by line: CSV with a header on stdin (gzip read as it is), the columns of
    /// `estimate` on stdout, one line out per line in; the rows of the first window (the
    /// start-up) have `ready` 0 and no estimate.
    #[command(
        allow_negative_numbers = true,
        mut_arg("time_col", |a| a.help(STREAM_TIME_COL))
    )]
    Stream(StreamArgs),
    /// Compare every estimator (finite-memory, growing window, the paper's, Kalman, Jacobi,
    /// backward difference) on several scenarios and noise levels, next to the bound.
    Compare {
        /// Output directory.
        #[arg(long, default_value = "out/compare")]
        out: PathBuf,
        /// One scenario instead of the standard set: `firmware`, the velocity estimators of
        /// ODrive, moteus and SimpleFOC on a quantized 8 kHz log with a load step; `offline`,
        /// `estimate --two-sided` against the Kalman smoother on the same model.
        #[arg(long, value_enum)]
        scenario: Option<args::ScenarioArg>,
    },
    /// The finite-memory observer's frequency response: position noise to velocity, and the
    /// disturbance estimate's gain, phase, -3 dB bandwidth and delay (table, --plot SVG).
    Response(cmd::response::ResponseArgs),
    /// Batch throughput of every estimator on one synthetic log (best of several runs).
    Bench {
        /// Samples in the log: 1000 to 10000000 (64 bytes each).
        #[arg(long, default_value_t = 1_000_000)]
        samples: usize,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
}

fn main() {
    manners::install();
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Paper(args) => cmd::paper::run(&args),
        Command::Simulate(args) => cmd::simulate::run(&args),
        Command::Estimate(args) => cmd::estimate::run(&args),
        Command::Identify(args) => cmd::identify::run(&args),
        Command::Stream(args) => cmd::stream::run(&args),
        Command::Bench { samples, json } => cmd::bench::run(samples, json),
        Command::Response(args) => cmd::response::run(&args),
        Command::Compare {
            out,
            scenario: Some(args::ScenarioArg::Firmware),
        } => cmd::firmware::run(&out),
        Command::Compare {
            out,
            scenario: Some(args::ScenarioArg::Offline),
        } => cmd::offline::run(&out),
        Command::Compare {
            out,
            scenario: None,
        } => cmd::compare::run(&out),
    };
    if let Err(e) = result {
        if manners::is_broken_pipe(&e) {
            // The reader of stdout went away (`| head`): a quiet success, as ripgrep does.
            std::process::exit(0);
        }
        eprintln!("error: {}", cmd::shown(&format!("{e:#}")));
        std::process::exit(1);
    }
}
