//! `algobs`: algebraic state estimation of DC motors from the command line.
//!
//! Thin wiring only: argument parsing here, everything else in `algobs` and `algobs-lab`.

use algobs::{InputModel, MotorParams};
use algobs_lab::log::{self, Columns, EstimateOptions, EstimatorKind};
use algobs_lab::output::{write_atomically, WriteError};
use algobs_lab::paper::{self, PaperConfig};
use algobs_lab::report;
use anyhow::{bail, Context, Result};
use clap::{Args, Parser, Subcommand, ValueEnum};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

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

#[derive(Subcommand)]
enum Command {
    /// Reproduce the paper: open-loop estimation, Coulomb friction, PD control; data, figures,
    /// summary.json and a report with every claim checked.
    Paper {
        /// Output directory.
        #[arg(long, default_value = "out/paper")]
        out: PathBuf,
        /// Noise seed of the noisy runs.
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
    /// Estimate velocity and acceleration from a log (CSV with a header).
    Estimate(EstimateArgs),
}

#[derive(Clone, Copy, ValueEnum)]
enum EstimatorArg {
    /// The sliding-window (finite-memory) observer: exact on samples, minimum variance.
    FiniteMemory,
    /// The paper's algebraic observer.
    Algebraic,
    /// Backward difference (Simulink's Derivative block), once and twice.
    BackwardDifference,
}

#[derive(Clone, Copy, ValueEnum)]
enum InputModelArg {
    /// The input is a smooth signal sampled at the rows' times.
    Smooth,
    /// The input of a row is held until the next row (a digital controller's output).
    Hold,
}

#[derive(Args)]
struct EstimateArgs {
    /// The log (CSV with a header line).
    #[arg(long)]
    input: PathBuf,
    /// Model input gain A (1/(V s^2)), > 0.
    #[arg(long)]
    a: f64,
    /// Model viscous coefficient B (1/s), >= 0.
    #[arg(long)]
    b: f64,
    /// Which estimator.
    #[arg(long, value_enum, default_value = "finite-memory")]
    estimator: EstimatorArg,
    /// Window of the finite-memory observer (s).
    #[arg(long, default_value_t = 0.1)]
    window: f64,
    /// Coulomb coefficient mu (1/s^2) for the finite-memory observer's friction-switch model;
    /// 0 leaves the friction to the constant disturbance term.
    #[arg(long, default_value_t = 0.0)]
    mu: f64,
    /// Velocity below which the finite-memory observer takes the motor as at rest.
    #[arg(long, default_value_t = 0.0)]
    direction_threshold: f64,
    /// Name of the time column (seconds).
    #[arg(long, default_value = "t")]
    time_col: String,
    /// Name of the position column.
    #[arg(long, default_value = "position")]
    position_col: String,
    /// Name of the input column.
    #[arg(long, default_value = "input")]
    input_col: String,
    /// How the input acts between rows.
    #[arg(long, value_enum, default_value = "smooth")]
    input_model: InputModelArg,
    /// Start-up time of the algebraic observer (s), >= 0.
    #[arg(long, default_value_t = algobs::AlgebraicConfig::DEFAULT_STARTUP)]
    startup: f64,
    /// Output CSV file (written only if everything succeeds); stdout when absent.
    #[arg(long)]
    output: Option<PathBuf>,
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Paper { out, seed } => run_paper(&out, seed),
        Command::Estimate(args) => run_estimate(&args),
    };
    if let Err(e) = result {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}

fn run_paper(out: &Path, seed: u64) -> Result<()> {
    let start = Instant::now();
    let cfg = PaperConfig {
        seed,
        ..PaperConfig::default()
    };
    let bar = indicatif::ProgressBar::new_spinner();
    let results = paper::run(&cfg, |stage| {
        bar.set_message(format!("simulating: {stage}"))
    })?;
    let (summary, claims) = report::write_paper(
        &results,
        out,
        Some(start.elapsed().as_secs_f64()),
        |stage| bar.set_message(format!("writing {stage}")),
    )
    .with_context(|| format!("writing the outputs into {}", out.display()))?;
    bar.finish_and_clear();
    let n = &summary.open_loop.noiseless;
    let y = &summary.open_loop.noisy;
    println!("Open loop, no noise: velocity error {:.2e} rad/s (after 0.5 s: {:.2e}), acceleration error {:.2e} rad/s^2 (after 0.5 s: {:.2e})", n.velocity_max_abs_error, n.velocity_max_abs_error_after_0_5s, n.acceleration_max_abs_error, n.acceleration_max_abs_error_after_0_5s);
    println!(
        "Open loop, noise {}: velocity RMS {:.3e} (backward difference {:.3e}), acceleration RMS {:.3e} (backward difference {:.3e})",
        cfg.noise, y.velocity_rms_error.algebraic, y.velocity_rms_error.backward_difference, y.acceleration_rms_error.algebraic, y.acceleration_rms_error.backward_difference
    );
    println!("\n{}", report::claims_markdown(&claims, |f| f.to_string()));
    let passed = claims.iter().filter(|c| c.pass()).count();
    println!(
        "{passed} of {} claims hold. Outputs in {} ({:.2} s).",
        claims.len(),
        out.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

fn run_estimate(args: &EstimateArgs) -> Result<()> {
    let params = MotorParams::new(args.a, args.b, 0.0).context("invalid model parameters")?;
    if !(args.startup.is_finite() && args.startup >= 0.0) {
        bail!(
            "--startup {} must be a finite number of seconds >= 0",
            args.startup
        );
    }
    if let Some(out) = &args.output {
        refuse_overwriting_input(&args.input, out)?;
    }
    let columns = Columns {
        time: args.time_col.clone(),
        position: args.position_col.clone(),
        input: args.input_col.clone(),
    };
    let data = log::read_csv(&args.input, &columns)?;
    if !(args.window.is_finite() && args.window > 0.0) {
        bail!("--window {} must be a finite number of seconds > 0 (the growing window, inf, is not available yet)", args.window);
    }
    let kind = match args.estimator {
        EstimatorArg::FiniteMemory => EstimatorKind::FiniteMemory {
            window: args.window,
        },
        EstimatorArg::Algebraic => EstimatorKind::Algebraic,
        EstimatorArg::BackwardDifference => EstimatorKind::BackwardDifference,
    };
    let mut options = EstimateOptions::new(kind, params);
    options.startup = args.startup;
    options.coulomb = args.mu;
    options.direction_threshold = args.direction_threshold;
    options.input_model = match args.input_model {
        InputModelArg::Smooth => InputModel::Smooth,
        InputModelArg::Hold => InputModel::ZeroOrderHold,
    };
    let estimates = log::estimate(&data, &options)?;
    match &args.output {
        Some(path) => write_atomically(path, |w: &mut dyn Write| {
            log::write_estimates(w, &data, &estimates).map_err(|source| WriteError {
                path: path.clone(),
                source,
            })
        })?,
        None => {
            let stdout = std::io::stdout();
            let mut w = std::io::BufWriter::new(stdout.lock());
            log::write_estimates(&mut w, &data, &estimates).context("writing to stdout")?;
            w.flush().context("writing to stdout")?;
        }
    }
    Ok(())
}

/// Refuse an output path that is the input file.
fn refuse_overwriting_input(input: &Path, output: &Path) -> Result<()> {
    let same = match (std::fs::canonicalize(input), std::fs::canonicalize(output)) {
        (Ok(a), Ok(b)) => a == b,
        _ => input == output,
    };
    if same {
        bail!(
            "--output {} is the input file; choose another path (the input is never modified)",
            output.display()
        );
    }
    Ok(())
}
