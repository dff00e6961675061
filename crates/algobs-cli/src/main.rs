//! `algobs`: algebraic state estimation of DC motors from the command line.
//!
//! Thin wiring only: argument parsing here, everything else in `algobs` and `algobs-lab`.

use algobs::{InputModel, MotorParams};
use algobs_lab::identify::{identify, Identification, IdentifyOptions};
use algobs_lab::log::{self, Columns, EstimateOptions, EstimatorKind, Log};
use algobs_lab::output::{number, write_atomically, WriteError};
use algobs_lab::paper::{self, PaperConfig};
use algobs_lab::pipeline::{self, Prep};
use algobs_lab::plot::{Figure, Panel, Series};
use algobs_lab::report;
use algobs_lab::stream::{Stream, StreamError};
use anyhow::{bail, Context, Result};
use clap::{Args, Parser, Subcommand, ValueEnum};
use serde_json::json;
use std::io::{BufRead, Write};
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
    /// Estimate velocity, acceleration and disturbance from a log (CSV with a header, or a
    /// MATLAB level-5 MAT-file).
    #[command(allow_negative_numbers = true)]
    Estimate(EstimateArgs),
    /// Identify A, B, Coulomb friction and offset from a log (modulating functions).
    #[command(allow_negative_numbers = true)]
    Identify(IdentifyArgs),
    /// Estimate line by line: CSV with a header on stdin, the columns of `estimate` on stdout.
    #[command(allow_negative_numbers = true)]
    Stream(StreamArgs),
    /// Compare every estimator (finite-memory, growing window, the paper's, Kalman, Jacobi,
    /// backward difference) on several scenarios and noise levels, next to the bound.
    Compare {
        /// Output directory.
        #[arg(long, default_value = "out/compare")]
        out: PathBuf,
    },
    /// Batch throughput of every estimator on one synthetic log (best of several runs).
    Bench {
        /// Samples in the log.
        #[arg(long, default_value_t = 1_000_000)]
        samples: usize,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
}

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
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

impl InputModelArg {
    fn model(self) -> InputModel {
        match self {
            InputModelArg::Smooth => InputModel::Smooth,
            InputModelArg::Hold => InputModel::ZeroOrderHold,
        }
    }
}

#[derive(Args, Clone)]
struct ColumnArgs {
    /// Name of the time column (seconds, or see --time-scale), or of the MAT variable.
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
    /// A NaN or infinite position or input, or a gap in time (a step over --max-gap):
    /// `error` refuses the log naming the row; `restart` restarts the estimators there, flags
    /// the rows in a `restarted` column and warns with the count.
    #[arg(long, value_enum, default_value = "error")]
    on_bad_sample: BadSampleArg,
    /// The log's time times S is in seconds (e.g. 1e-3 for a log in milliseconds). The echoed
    /// `t` column stays the log's value.
    #[arg(long, value_name = "S")]
    time_scale: Option<f64>,
    /// The log's position (after --wrap) times S is in the model's unit (e.g.
    /// 0.0015339807878856412 = 2 pi/4096 for counts of a 4096-count encoder with A, B in rad).
    /// The echoed `position` column stays the log's value; the estimates are in the model's
    /// unit.
    #[arg(long, value_name = "S")]
    position_scale: Option<f64>,
    /// The log's input times S is in the model's unit (A's). The echoed `input` column stays
    /// the log's value.
    #[arg(long, value_name = "S")]
    input_scale: Option<f64>,
    /// The position wraps modulo P (a counter; P in the log's unit, before --position-scale,
    /// e.g. 65536 for a 16-bit counter): it is unwrapped exactly, at any speed below P/2 per
    /// step.
    #[arg(long, value_name = "P")]
    wrap: Option<f64>,
    /// A step longer than this (s, after --time-scale) is a gap: an error, or a restart with
    /// --on-bad-sample restart; shorter steps are simply uneven steps. Default: a quarter of
    /// --window (at least twice the log's first step); for --window inf, the other estimators
    /// and identify, 50 times the log's first step.
    #[arg(long, value_name = "SECONDS")]
    max_gap: Option<f64>,
}

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
enum BadSampleArg {
    /// Refuse the log.
    Error,
    /// Restart the estimators after the bad sample or gap.
    Restart,
}

impl ColumnArgs {
    fn policy(&self) -> log::BadSamples {
        match self.on_bad_sample {
            BadSampleArg::Error => log::BadSamples::Error,
            BadSampleArg::Restart => log::BadSamples::Restart,
        }
    }

    /// The preprocessing options, checked.
    fn prep(&self) -> Result<Prep> {
        let positive = |name: &str, v: Option<f64>| -> Result<()> {
            if let Some(x) = v {
                if !(x.is_finite() && x > 0.0) {
                    bail!("{name} {x}: must be a finite number > 0");
                }
            }
            Ok(())
        };
        let non_zero = |name: &str, v: Option<f64>| -> Result<()> {
            if let Some(x) = v {
                if !(x.is_finite() && x != 0.0) {
                    bail!("{name} {x}: must be a finite number other than 0");
                }
            }
            Ok(())
        };
        positive("--time-scale", self.time_scale)?;
        non_zero("--position-scale", self.position_scale)?;
        non_zero("--input-scale", self.input_scale)?;
        positive("--wrap", self.wrap)?;
        positive("--max-gap", self.max_gap)?;
        Ok(Prep {
            time_scale: self.time_scale,
            position_scale: self.position_scale,
            input_scale: self.input_scale,
            wrap: self.wrap,
            max_gap: self.max_gap,
            step: None,
            policy: self.policy(),
        })
    }

    fn columns(&self) -> Columns {
        Columns {
            time: self.time_col.clone(),
            position: self.position_col.clone(),
            input: self.input_col.clone(),
        }
    }
}

#[derive(Args, Clone)]
struct EstimatorArgs {
    /// Model input gain A (1/(V s^2)), > 0.
    #[arg(long)]
    a: Option<f64>,
    /// Model viscous coefficient B (1/s), >= 0.
    #[arg(long)]
    b: Option<f64>,
    /// Which estimator.
    #[arg(long, value_enum, default_value = "finite-memory")]
    estimator: EstimatorArg,
    /// Window of the finite-memory observer (s); `inf`: the growing window (all data since the
    /// last restart, which happens at each reversal).
    #[arg(long, default_value_t = 0.1)]
    window: f64,
    /// Coulomb coefficient mu (1/s^2) for the finite-memory observer's friction-switch model;
    /// 0 leaves the friction to the constant disturbance term.
    #[arg(long, default_value_t = 0.0)]
    mu: f64,
    /// Velocity below which the finite-memory observer takes the motor as at rest.
    #[arg(long, default_value_t = 0.0)]
    direction_threshold: f64,
    /// Start-up time of the algebraic observer (s), >= 0.
    #[arg(long, default_value_t = algobs::AlgebraicConfig::DEFAULT_STARTUP)]
    startup: f64,
}

#[derive(Args)]
struct EstimateArgs {
    /// The log (CSV with a header line, or a .mat file).
    #[arg(long)]
    input: PathBuf,
    #[command(flatten)]
    columns: ColumnArgs,
    #[command(flatten)]
    estimator: EstimatorArgs,
    /// Identify A, B, Coulomb and offset from the log first (no --a/--b needed, and they are
    /// ignored if given); adds the column `friction` (the identified friction at the estimated
    /// direction) and uses the identified Coulomb coefficient for the switch model.
    #[arg(long)]
    identify: bool,
    /// Output CSV file (written only if everything succeeds); stdout when absent.
    #[arg(long)]
    output: Option<PathBuf>,
    /// Also draw position, velocity, acceleration and disturbance (and friction) into this
    /// figure: SVG, or PNG when the name ends in .png.
    #[arg(long)]
    plot: Option<PathBuf>,
}

#[derive(Args)]
struct IdentifyArgs {
    /// The log (CSV with a header line, or a .mat file).
    #[arg(long)]
    input: PathBuf,
    #[command(flatten)]
    columns: ColumnArgs,
    /// Force or torque per unit of input: also print the physical parameters.
    #[arg(long)]
    gain: Option<f64>,
    /// Length of each modulating window (s).
    #[arg(long, default_value_t = IdentifyOptions::default().window)]
    mf_window: f64,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct StreamArgs {
    #[command(flatten)]
    columns: ColumnArgs,
    #[command(flatten)]
    estimator: EstimatorArgs,
    /// Nominal step of the finite-memory observer (s, after --time-scale); it sizes the
    /// observer's buffers and checks --window (the estimates use the rows' own times).
    /// Default: the first interval. For a rig that does not send time (no time column in the
    /// header), row k is at k times this.
    #[arg(long)]
    step: Option<f64>,
    /// Stop at the first bad line instead of reporting and skipping it.
    #[arg(long)]
    strict: bool,
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Paper { out, seed } => run_paper(&out, seed),
        Command::Estimate(args) => run_estimate(&args),
        Command::Identify(args) => run_identify(&args),
        Command::Stream(args) => run_stream(&args),
        Command::Bench { samples, json } => run_bench(samples, json),
        Command::Compare { out } => run_compare(&out),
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
    println!(
        "Open loop, no noise: velocity error {:.2e} rad/s (after 0.5 s: {:.2e}), acceleration error {:.2e} rad/s^2 (after 0.5 s: {:.2e})",
        n.velocity_max_abs_error, n.velocity_max_abs_error_after_0_5s, n.acceleration_max_abs_error, n.acceleration_max_abs_error_after_0_5s
    );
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

/// Estimator options from the arguments and, when given, an identification.
fn estimate_options(
    args: &EstimatorArgs,
    input_model: InputModel,
    id: Option<&Identification>,
) -> Result<EstimateOptions> {
    let (a, b, mu) = match id {
        Some(id) => (id.a, id.b, id.coulomb.unwrap_or(0.0).max(0.0)),
        None => match (args.a, args.b) {
            (Some(a), Some(b)) => (a, b, args.mu),
            _ => {
                bail!("give the model with --a and --b, or --identify to identify it from the log")
            }
        },
    };
    let params = MotorParams::new(a, b, 0.0).context("invalid model parameters")?;
    if !(args.startup.is_finite() && args.startup >= 0.0) {
        bail!(
            "--startup {} must be a finite number of seconds >= 0",
            args.startup
        );
    }
    if args.window.is_nan() || args.window <= 0.0 {
        bail!(
            "--window {} must be a number of seconds > 0, or inf for the growing window",
            args.window
        );
    }
    let finite_non_negative = |x: f64| x.is_finite() && x >= 0.0;
    if !finite_non_negative(mu) || !finite_non_negative(args.direction_threshold) {
        bail!(
            "--mu {} and --direction-threshold {} must be finite and >= 0",
            mu,
            args.direction_threshold
        );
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
    options.coulomb = mu;
    options.direction_threshold = args.direction_threshold;
    options.input_model = input_model;
    Ok(options)
}

fn read(input: &Path, columns: &ColumnArgs) -> Result<Log> {
    Ok(log::read_log_with(
        input,
        &columns.columns(),
        columns.policy(),
    )?)
}

fn warn(messages: impl IntoIterator<Item = String>) {
    for m in messages {
        eprintln!("warning: {m}");
    }
}

fn run_estimate(args: &EstimateArgs) -> Result<()> {
    for out in args.output.iter().chain(&args.plot) {
        refuse_overwriting_input(&args.input, out)?;
    }
    let prep = args.columns.prep()?;
    let data = read(&args.input, &args.columns)?;
    let name = args.input.display().to_string();
    let model = args.columns.input_model.model();
    let window =
        (args.estimator.estimator == EstimatorArg::FiniteMemory).then_some(args.estimator.window);
    let id = if args.identify {
        // The same preprocessing as the estimates (its warnings come with those).
        let (prepared, max_gap, _) = pipeline::prepare(&data, prep, &name, window)?;
        let opts = IdentifyOptions {
            input_model: model,
            max_gap,
            ..IdentifyOptions::default()
        };
        match identify(&prepared, &opts) {
            Ok(id) => Some(id),
            Err(e @ algobs_lab::identify::IdentifyError::TooShort { .. }) => {
                bail!("identifying the model (--identify): {e}; or give --a and --b instead of --identify")
            }
            Err(e) => return Err(e).context("identifying the model (--identify)"),
        }
    } else {
        None
    };
    let options = estimate_options(&args.estimator, model, id.as_ref())?;
    if let Some(w) = window.filter(|w| w.is_finite()) {
        let span =
            data.stamp(data.len() - 1).since(&data.stamp(0)) * prep.time_scale.unwrap_or(1.0);
        if w > span {
            bail!("--window {w} s is longer than the log ({span} s): use a shorter --window");
        }
    }
    let (outputs, pipe) = pipeline::run(&data, options, prep, &name)?;
    let estimates: Vec<algobs::Estimate> = outputs.iter().map(|o| o.estimate).collect();
    // With an identification: the friction of the identified model at the estimated direction.
    let friction: Option<Vec<Option<f64>>> = id.as_ref().map(|id| {
        let (mu, c) = match (id.coulomb, id.offset, id.coulomb_plus_offset) {
            (Some(mu), Some(c), _) => (mu, c),
            (_, _, Some(k)) => (0.0, k),
            _ => (0.0, 0.0),
        };
        estimates
            .iter()
            .map(|e| e.ready.then(|| mu * sign(e.velocity) + c))
            .collect()
    });
    let friction_text: Option<Vec<String>> = friction.as_ref().map(|f| {
        f.iter()
            .map(|x| x.map(number).unwrap_or_default())
            .collect()
    });
    let write = |w: &mut dyn Write| -> std::io::Result<()> {
        writeln!(w, "{}", pipe.header(friction_text.is_some()))?;
        for (k, o) in outputs.iter().enumerate() {
            let f = friction_text.as_ref().map(|f| f[k].as_str());
            let (t, x, u) = (data.t[k], data.position[k], data.input[k]);
            writeln!(w, "{}", pipe.line(t, x, u, o, f))?;
        }
        Ok(())
    };
    if let Some(path) = &args.plot {
        estimate_figure(&data, &estimates, friction.as_deref(), path)?;
    }
    match &args.output {
        Some(path) => write_atomically(path, |w: &mut dyn Write| {
            write(w).map_err(|source| WriteError {
                path: path.clone(),
                source,
            })
        })?,
        None => {
            let stdout = std::io::stdout();
            let mut w = std::io::BufWriter::new(stdout.lock());
            write(&mut w).context("writing to stdout")?;
            w.flush().context("writing to stdout")?;
        }
    }
    let mut pipe = pipe;
    warn(pipe.take_warnings());
    warn(pipe.preprocessor().restart_summary());
    warn(pipe.missing_summary());
    if let Some(id) = &id {
        eprintln!(
            "identified: A = {:.6}, B = {:.6}, coulomb = {}, offset = {}",
            id.a,
            id.b,
            opt(id.coulomb),
            opt(id.offset)
        );
    }
    Ok(())
}

fn sign(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}

fn opt(x: Option<f64>) -> String {
    x.map_or("not separable".into(), |v| format!("{v:.6}"))
}

fn estimate_figure(
    data: &Log,
    est: &[algobs::Estimate],
    friction: Option<&[Option<f64>]>,
    path: &Path,
) -> Result<()> {
    let t = data.t.clone();
    let ys = |f: &dyn Fn(&algobs::Estimate) -> f64| {
        est.iter()
            .map(|e| if e.ready { f(e) } else { f64::NAN })
            .collect::<Vec<_>>()
    };
    let mut panels = vec![
        Panel::new(
            "Position (measured)",
            "position",
            vec![Series::new("position", t.clone(), data.position.clone())],
        ),
        Panel::new(
            "Estimated velocity",
            "velocity",
            vec![Series::new("velocity", t.clone(), ys(&|e| e.velocity))],
        ),
        Panel::new(
            "Estimated acceleration",
            "acceleration",
            vec![Series::new(
                "acceleration",
                t.clone(),
                ys(&|e| e.acceleration),
            )],
        ),
    ];
    let mut dist = vec![Series::new(
        "estimated disturbance",
        t.clone(),
        ys(&|e| e.disturbance.unwrap_or(f64::NAN)),
    )];
    if let Some(f) = friction {
        dist.push(Series::new(
            "identified friction",
            t.clone(),
            f.iter().map(|x| x.unwrap_or(f64::NAN)).collect(),
        ));
    }
    panels.push(Panel::new(
        "Friction and disturbance (per unit of inertia)",
        "acceleration units",
        dist,
    ));
    let fig = Figure {
        name: "estimate".into(),
        panels,
    };
    let svg = fig.to_svg()?;
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"))
    {
        let png = algobs_lab::plot::svg_to_png(&svg).map_err(anyhow::Error::msg)?;
        algobs_lab::output::write_bytes(path, &png)?;
    } else {
        algobs_lab::output::write_bytes(path, svg.as_bytes())?;
    }
    Ok(())
}

fn run_identify(args: &IdentifyArgs) -> Result<()> {
    if let Some(g) = args.gain {
        if !(g.is_finite() && g > 0.0) {
            bail!("--gain {g} must be a finite number > 0");
        }
    }
    let prep = args.columns.prep()?;
    let raw = read(&args.input, &args.columns)?;
    let name = args.input.display().to_string();
    let (data, max_gap, warnings) = pipeline::prepare(&raw, prep, &name, None)?;
    warn(warnings);
    let opts = IdentifyOptions {
        window: args.mf_window,
        input_model: args.columns.input_model.model(),
        max_gap,
        ..IdentifyOptions::default()
    };
    let id = match identify(&data, &opts) {
        Ok(id) => id,
        Err(e @ algobs_lab::identify::IdentifyError::TooShort { .. }) => {
            bail!("{e}; use a shorter --mf-window or a longer log")
        }
        Err(e) => return Err(e.into()),
    };
    if prep.policy == log::BadSamples::Restart {
        let bad = (0..data.len()).filter(|&k| data.is_bad(k)).count();
        let gaps = data.gaps(max_gap).len();
        if bad + gaps > 0 {
            eprintln!("warning: {name}: {bad} bad sample(s) and {gaps} gap(s); the windows that contain one are left out");
        }
    }
    let nullable = |x: Option<f64>| x.map_or(serde_json::Value::Null, |v| json!(v));
    let sd = |x: f64| {
        if x.is_finite() {
            json!(x)
        } else {
            serde_json::Value::Null
        }
    };
    let separable = id.coulomb.is_some();
    let mut out = json!({
        "A": id.a,
        "B": id.b,
        "coulomb": nullable(id.coulomb),
        "offset": nullable(id.offset),
        "std": {
            "A": sd(id.std[0]),
            "B": sd(id.std[1]),
            "coulomb": if separable { sd(id.std[2]) } else { serde_json::Value::Null },
            "offset": if separable { sd(id.std[3]) } else { serde_json::Value::Null },
        },
        "windows": id.windows,
        "residual_rms": id.residual_rms,
        "direction_fractions": {"forward": id.direction_fractions[0], "backward": id.direction_fractions[1]},
    });
    if let Some(k) = id.coulomb_plus_offset {
        out["coulomb_plus_offset"] = json!(k);
        out["std"]["coulomb_plus_offset"] = sd(id.std[3]);
    }
    if let Some(note) = &id.note {
        out["note"] = json!(note);
    }
    if let Some(pd) = &id.per_direction {
        out["per_direction"] = json!({
            "A": pd.a, "B_forward": pd.b[0], "B_backward": pd.b[1],
            "coulomb_forward": pd.coulomb[0], "coulomb_backward": pd.coulomb[1],
            "std": {"A": pd.std[0], "B_forward": pd.std[1], "B_backward": pd.std[2], "coulomb_forward": pd.std[3], "coulomb_backward": pd.std[4]},
        });
    }
    if let Some(g) = args.gain {
        let (p, s) = id.physical(g);
        out["gain"] = json!(g);
        out["physical"] = json!({"inertia": p.inertia, "viscous": p.viscous, "coulomb": nullable(p.coulomb), "offset": nullable(p.offset)});
        out["physical_std"] = json!({"inertia": s.inertia, "viscous": s.viscous, "coulomb": nullable(s.coulomb), "offset": nullable(s.offset)});
        if let (Some(k), Some(ks)) = (p.coulomb_plus_offset, s.coulomb_plus_offset) {
            out["physical"]["coulomb_plus_offset"] = json!(k);
            out["physical_std"]["coulomb_plus_offset"] = json!(ks);
        }
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    println!(
        "Identified from {} ({} windows of {} s, modulating functions):",
        args.input.display(),
        id.windows,
        opts.window
    );
    let row = |name: &str, v: Option<f64>, s: f64| match v {
        Some(v) => println!("  {name:<10} = {v:>14.6} +- {s:.6}"),
        None => println!("  {name:<10} = {:>14}", "not separable"),
    };
    row("A", Some(id.a), id.std[0]);
    row("B", Some(id.b), id.std[1]);
    row("coulomb", id.coulomb, id.std[2]);
    row("offset", id.offset, id.std[3]);
    if let Some(k) = id.coulomb_plus_offset {
        row("coulomb+offset", Some(k), id.std[3]);
    }
    if let Some(g) = args.gain {
        let (p, s) = id.physical(g);
        println!("Physical (gain {g}):");
        row("inertia", Some(p.inertia), s.inertia);
        row("viscous", Some(p.viscous), s.viscous);
        row("coulomb", p.coulomb, s.coulomb.unwrap_or(f64::NAN));
        row("offset", p.offset, s.offset.unwrap_or(f64::NAN));
        if let Some(k) = p.coulomb_plus_offset {
            row(
                "coulomb+offset",
                Some(k),
                s.coulomb_plus_offset.unwrap_or(f64::NAN),
            );
        }
    }
    if let Some(note) = &id.note {
        println!("Note: {note}");
    }
    Ok(())
}

fn run_stream(args: &StreamArgs) -> Result<()> {
    let mut prep = args.columns.prep()?;
    let options = estimate_options(&args.estimator, args.columns.input_model.model(), None)?;
    if let Some(h) = args.step {
        if !(h.is_finite() && h > 0.0) {
            bail!("--step {h} must be a finite number of seconds > 0");
        }
        prep.step = Some(h);
    }
    let mut stream = Stream::new(args.columns.columns(), options, prep);
    let stdin = std::io::stdin();
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let mut header_written = false;
    let mut skipped = 0u64;
    for line in stdin.lock().lines() {
        let line = line.context("reading stdin")?;
        let pushed = stream.push(&line);
        warn(stream.pipeline().take_warnings());
        match pushed {
            Ok(Some(row)) => writeln!(out, "{row}")?,
            Ok(None) => {
                if !header_written {
                    writeln!(out, "{}", stream.header())?;
                    header_written = true;
                }
            }
            Err(e @ StreamError::BadLine { .. }) if !args.strict => {
                eprintln!("warning: {e} (skipped)");
                skipped += 1;
            }
            Err(e) => return Err(e.into()),
        }
        out.flush()?;
    }
    if skipped > 0 {
        eprintln!("warning: {skipped} bad line(s) skipped");
    }
    warn(stream.pipeline().preprocessor().restart_summary());
    warn(stream.pipeline().missing_summary());
    Ok(())
}

fn run_compare(out: &Path) -> Result<()> {
    let start = Instant::now();
    let bar = indicatif::ProgressBar::new_spinner();
    let c = algobs_lab::compare::run(|s| bar.set_message(format!("comparing: {s}")));
    bar.finish_and_clear();
    let md = format!(
        "# algobs compare\n\nThe paper's motor at 1 kHz; errors from 0.25 s on. See `crates/algobs-lab/src/compare.rs` for the scenarios and the tuning.\n{}",
        algobs_lab::compare::markdown(&c.rows)
    );
    algobs_lab::output::write_bytes(&out.join("compare.md"), md.as_bytes())?;
    algobs_lab::output::write_bytes(
        &out.join("compare.json"),
        serde_json::to_string_pretty(&c.rows)?.as_bytes(),
    )?;
    for f in &c.figures {
        f.write(out, true)?;
    }
    println!("{md}");
    println!(
        "Outputs in {} ({:.1} s).",
        out.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

fn run_bench(samples: usize, json: bool) -> Result<()> {
    if samples < 1000 {
        bail!("--samples {samples}: use at least 1000");
    }
    let rows = algobs_lab::bench::run(samples, 5);
    if json {
        println!("{}", serde_json::to_string_pretty(&rows)?);
    } else {
        println!(
            "{:58} {:>14} {:>10}",
            "estimator (batch, one core, f64)", "samples/s", "ns/sample"
        );
        for r in &rows {
            println!(
                "{:58} {:>14.4e} {:>10.2}",
                r.name, r.samples_per_second, r.ns_per_sample
            );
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
            "{} is the input file; choose another output path (the input is never modified)",
            output.display()
        );
    }
    Ok(())
}
