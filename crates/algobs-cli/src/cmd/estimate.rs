//! `algobs estimate`: velocity, acceleration and disturbance from a log.

use super::{model_warning, warn, write_output};
use crate::args::EstimateArgs;
use algobs_io::auto_window;
use algobs_io::decimate::{self, Decimator};
use algobs_io::identify::{identify, window_for, IdentifyError, IdentifyOptions};
use algobs_io::pipeline::file::{FileError, Progress};
use algobs_io::pipeline::{self, Pipeline, Prep};
use algobs_io::read::{self, source, LogRow};
use algobs_io::run::{check_window, identified_friction, EstimateOptions, EstimatorKind};
use algobs_io::two_sided;
use algobs_io::write::{number, refuse_overwriting, write_atomically, WriteError};
use algobs_lab::estimate_plot::{estimate_figure_for, role_of, write_figure, Units};
use anyhow::{bail, Context, Result};
use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::time::Instant;

/// Run the command.
pub fn run(args: &EstimateArgs) -> Result<()> {
    // `--output -` is stdout.
    let output = args.output.as_ref().filter(|p| p.as_os_str() != "-");
    for out in output.iter().copied().chain(&args.plot) {
        refuse_overwriting(&args.input, out)?;
    }
    if let Some(plot) = &args.plot {
        let ext = plot.extension().and_then(|e| e.to_str()).unwrap_or("");
        if !ext.eq_ignore_ascii_case("svg") && !ext.eq_ignore_ascii_case("png") {
            bail!(
                "--plot {}: the figure's format comes from its extension: name it .svg or .png",
                plot.display()
            );
        }
        if let Some(out) = output {
            if refuse_overwriting(out, plot).is_err() {
                bail!(
                    "--output and --plot both name {}: give them different files",
                    plot.display()
                );
            }
        }
    }
    let prep = args.columns.prep()?;
    // The log is read once, from its start (a pipe or stdin as well as a file).
    let src = source::open(&args.input)?;
    // Without --identify nothing needs the whole log: a CSV log streams through (a figure
    // from the rows a min/max decimation keeps).
    // (--two-sided and --std need the whole log too.)
    if !args.identify
        && !auto_window_asked(args)
        && !args.offline.two_sided
        && !args.offline.std
        && src.format == source::Format::Csv
    {
        return streamed(args, src, output, prep);
    }
    let name = src.name.clone();
    let data = read::read_source(src, &args.columns.columns(), args.columns.policy())?;
    let model = args.columns.input_model.model();
    // (With --bandwidth and --identify: a provisional window for the identification's own
    // preprocessing, the estimates' window from the identified B below.)
    let estimator = args.estimator_for(args.estimator.b, !args.identify)?;
    let spec = estimator.spec();
    let window = spec.finite_memory_window();
    let id = if args.identify {
        // The same preprocessing as the estimates (its warnings come with those).
        let (prepared, max_gap, _) = pipeline::prepare(&data, prep, &name, window)?;
        let opts = IdentifyOptions {
            window: window_for(&prepared),
            input_model: model,
            max_gap,
            ..IdentifyOptions::default()
        };
        match identify(&prepared, &opts) {
            Ok(id) => match id.plausible() {
                Ok(()) => Some(id),
                Err(e) => bail!(
                    "identifying the model (--identify): {e}; or give --a and --b (and --mu) instead of --identify"
                ),
            },
            Err(e @ IdentifyError::TooShort { .. }) => {
                bail!("identifying the model (--identify): {e}; a longer log, or give --a and --b instead of --identify")
            }
            Err(e) => return Err(e).context("identifying the model (--identify)"),
        }
    } else {
        None
    };
    let (estimator, window) = match &id {
        Some(id) if args.bandwidth.is_some() => {
            let e = args.estimator_for(Some(id.b), true)?;
            let w = e.spec().finite_memory_window();
            (e, w)
        }
        _ => (estimator, window),
    };
    let mut options = estimator.options(model, id.as_ref())?;
    if args.offline.two_sided {
        two_sided::check(&options).map_err(anyhow::Error::msg)?;
    }
    let window = if auto_window_asked(args) {
        // (The causal estimate grows from the start-up, --startup or 0.05 s; for --two-sided
        // it gives the friction switch's first directions from then on.)
        options.grow_from = options
            .grow_from
            .or(Some(algobs::AlgebraicConfig::DEFAULT_STARTUP));
        let w = choose_window(args, &data, prep, &name, &options)?;
        options.kind = EstimatorKind::FiniteMemory { window: w };
        Some(w)
    } else {
        window
    };
    options.bounds = args.offline.std && !args.offline.two_sided;
    // The estimator's colour in the figure (the same table as every figure's).
    let role = role_of(&options.kind);
    check_window(window, &data, prep.time_scale, args.offline.two_sided)?;
    let mut pipe = Pipeline::new(options, prep, &name);
    if id.is_none() {
        pipe.check_model();
    }
    let (mut outputs, mut pipe) = pipe.run_log(&data)?;
    // --two-sided: the second, centred pass over the rows the causal pass prepared.
    let two_sided = if args.offline.two_sided {
        Some(two_sided::apply(&mut outputs, &options).map_err(|e| anyhow::anyhow!("{e}"))?)
    } else {
        None
    };
    let std_text = velocity_std_column(args, &outputs, two_sided.as_deref())?;
    let estimates: Vec<algobs::Estimate> = outputs.iter().map(|o| o.estimate).collect();
    // With an identification: the friction of the identified model at the estimated direction.
    let friction = id.as_ref().map(|id| identified_friction(id, &estimates));
    let friction_text: Option<Vec<String>> = friction.as_ref().map(|f| {
        f.iter()
            .map(|x| x.map(number).unwrap_or_default())
            .collect()
    });
    let write = |w: &mut dyn Write| {
        pipeline::write_rows_with(
            w,
            &pipe,
            &data,
            &outputs,
            friction_text.as_deref(),
            std_text.as_deref().map(|c| ("velocity_std", c)),
        )
    };
    if let Some(path) = &args.plot {
        // A long log is drawn through the min and max of each pixel column.
        let (log, est, fr) = decimate::for_figure(&data, &estimates, friction.as_deref());
        let units = figure_units(args, prep);
        write_figure(
            &estimate_figure_for(role, &log, &est, fr.as_deref(), &units),
            path,
        )?;
    }
    write_output(output, write)?;
    warn(pipe.take_warnings());
    warn(
        pipe.take_mismatch()
            .map(|(m, span)| model_warning(m, span, true)),
    );
    warn(pipe.preprocessor().restart_summary());
    if two_sided.is_some() {
        // (The causal pass's start-up counts do not apply to the centred estimate.)
        let missing = outputs.iter().filter(|o| !o.estimate.ready).count();
        warn(two_sided::missing_warning(missing, outputs.len()));
    } else {
        warn(pipe.missing_summary());
    }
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

/// Whether the window is chosen from the log: `--window auto`, and `--two-sided` with neither
/// `--window` nor `--bandwidth` (the finite-memory observer).
fn auto_window_asked(args: &EstimateArgs) -> bool {
    args.estimator.auto_window()
        || (args.offline.two_sided
            && args.estimator.window.is_none()
            && args.bandwidth.is_none()
            && args.estimator.estimator == crate::args::EstimatorArg::FiniteMemory)
}

/// `--window auto`: the window of least predicted velocity error on this log
/// ([`auto_window::choose`]), said on stderr with the candidates' span.
fn choose_window(
    args: &EstimateArgs,
    data: &read::Log,
    prep: Prep,
    name: &str,
    options: &EstimateOptions,
) -> Result<f64> {
    if !matches!(options.kind, EstimatorKind::FiniteMemory { .. }) {
        bail!("--window auto chooses the finite-memory observer's window: use it with --estimator finite-memory");
    }
    if options.precision != algobs_io::run::Precision::F64 || options.detect_steps.is_some() {
        bail!("--window auto runs the finite-memory observer in f64 without --detect-steps (give --window SECONDS for those)");
    }
    // (A bar of the candidates on a terminal.)
    let bar = std::io::stderr().is_terminal().then(|| {
        let style = indicatif::ProgressStyle::with_template(
            "choosing the window {wide_bar} {pos}/{len} windows {elapsed}, {eta} left",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
        indicatif::ProgressBar::new(0).with_style(style)
    });
    let choice = auto_window::choose(
        data,
        prep,
        name,
        options,
        args.offline.two_sided,
        &mut |done, of| {
            if let Some(b) = &bar {
                b.set_length(of as u64);
                b.set_position(done as u64);
            }
        },
    )
    .context("choosing the window (--window auto)")?;
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let (first, last) = (
        choice.candidates[0].0,
        choice.candidates.last().map_or(0.0, |c| c.0),
    );
    // (The window in full: `--window` with it, and `--startup` with the start-up, gives the
    // same estimates.)
    eprintln!(
        "window auto: {} s, {} (predicted velocity error {:.3e} in the position's unit per s; {} candidates, {:.3} to {:.3} s)",
        number(choice.window),
        if args.offline.two_sided { "two-sided" } else { "causal, growing from --startup" },
        choice.predicted,
        choice.candidates.len(),
        first,
        last
    );
    Ok(choice.window)
}

/// The `velocity_std` column of `--std`: the velocity's bound factor (per unit of position
/// noise) times the noise, `--noise` or, for `--two-sided`, each window's own residual.
fn velocity_std_column(
    args: &EstimateArgs,
    outputs: &[pipeline::Output],
    two_sided: Option<&[Option<algobs::finite_memory::TwoSidedEstimate>]>,
) -> Result<Option<Vec<String>>> {
    if !args.offline.std {
        return Ok(None);
    }
    two_sided::check_std(args.offline.noise, two_sided.is_some()).map_err(anyhow::Error::msg)?;
    Ok(Some(
        outputs
            .iter()
            .enumerate()
            .map(|(k, o)| {
                let ts = two_sided.map(|ts| ts[k].as_ref());
                two_sided::velocity_std_text(o, ts, args.offline.noise)
            })
            .collect(),
    ))
}

/// `estimate` on a CSV file in bounded memory ([`pipeline::file::estimate_csv`]), the figure
/// (`--plot`) from a [`Decimator`].
fn streamed(
    args: &EstimateArgs,
    src: source::Source,
    output: Option<&PathBuf>,
    prep: Prep,
) -> Result<()> {
    let estimator = args.estimator_for(args.estimator.b, true)?;
    let spec = estimator.spec();
    let options = estimator.options(args.columns.input_model.model(), None)?;
    let role = role_of(&options.kind);
    let window = spec.finite_memory_window();
    let mut bar = Bar::new();
    let mut figure = args
        .plot
        .as_ref()
        .map(|_| Decimator::new(decimate::COLUMNS));
    let mut src = Some(src);
    let mut run = |w: &mut dyn Write| {
        let (columns, policy) = (args.columns.columns(), args.columns.policy());
        let src = src.take().expect("the log is read once");
        let mut pipe = Pipeline::new(options, prep, &src.name);
        pipe.check_model();
        let mut progress = |p: Progress| bar.show(p);
        let mut each = |r: &LogRow, o: &pipeline::Output| {
            if let Some(d) = figure.as_mut() {
                d.push(r, &o.estimate);
            }
        };
        pipeline::file::estimate_csv(
            src,
            &columns,
            policy,
            pipe,
            window,
            w,
            &mut each,
            &mut progress,
        )
    };
    let pipe = match output {
        Some(path) => {
            let mut pipe = None;
            write_atomically(path, |w: &mut dyn Write| -> Result<()> {
                pipe = Some(run(w).map_err(|e| {
                    match e {
                        FileError::Write(source) => WriteError {
                            path: path.clone(),
                            source,
                        }
                        .into(),
                        e => anyhow::Error::from(e),
                    }
                })?);
                Ok(())
            })?;
            pipe.expect("written")
        }
        None => {
            let stdout = std::io::stdout();
            let mut w = stdout.lock();
            run(&mut w).map_err(|e| match e {
                FileError::Write(source) => {
                    anyhow::Error::from(source).context("writing to stdout")
                }
                e => e.into(),
            })?
        }
    };
    bar.finish();
    if let (Some(path), Some(d)) = (&args.plot, figure) {
        let (log, est) = d.finish();
        let units = figure_units(args, prep);
        write_figure(&estimate_figure_for(role, &log, &est, None, &units), path)?;
    }
    let mut pipe = pipe;
    warn(pipe.take_warnings());
    warn(
        pipe.take_mismatch()
            .map(|(m, span)| model_warning(m, span, true)),
    );
    warn(pipe.preprocessor().restart_summary());
    warn(pipe.missing_summary());
    Ok(())
}

/// The units the figure names: the log's position and time columns and their scales.
fn figure_units(args: &EstimateArgs, prep: Prep) -> Units {
    Units {
        source: args
            .input
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned()),
        position: args.columns.position_col.clone(),
        time: args.columns.time_col.clone(),
        position_scale: prep.position_scale,
        time_scale: prep.time_scale,
    }
}

/// A progress bar on stderr for a run over a second, only when stderr is a terminal.
struct Bar {
    start: Instant,
    bar: Option<indicatif::ProgressBar>,
    terminal: bool,
}

impl Bar {
    fn new() -> Self {
        Self {
            start: Instant::now(),
            bar: None,
            terminal: std::io::stderr().is_terminal(),
        }
    }

    fn show(&mut self, p: Progress) {
        if self.bar.is_none() && self.terminal && self.start.elapsed().as_secs_f64() > 1.0 {
            // (Of a pipe or compressed data the size is not known: a count of bytes.)
            let (template, bar) = if p.total > 0 {
                (
                    "estimating {wide_bar} {bytes}/{total_bytes} {elapsed}, {eta} left",
                    indicatif::ProgressBar::new(p.total),
                )
            } else {
                (
                    "estimating {spinner} {bytes} {elapsed}",
                    indicatif::ProgressBar::new_spinner(),
                )
            };
            let style = indicatif::ProgressStyle::with_template(template)
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
            self.bar = Some(bar.with_style(style));
        }
        if let Some(b) = &self.bar {
            b.set_position(p.read);
        }
    }

    fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

fn opt(x: Option<f64>) -> String {
    x.map_or("not separable".into(), |v| format!("{v:.6}"))
}
