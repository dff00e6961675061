//! The arguments shared by the commands (clap structs) and their conversion to the library's
//! options.

use algobs::InputModel;
use algobs_io::pipeline::{Prep, PrepError};
use algobs_io::read::{BadSamples, Columns};
use algobs_io::run::{Estimator, EstimatorSpec};
use clap::{Args, ValueEnum};
use std::path::PathBuf;

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum EstimatorArg {
    /// The sliding-window (finite-memory) observer: exact on samples, minimum variance.
    FiniteMemory,
    /// The paper's algebraic observer.
    Algebraic,
    /// Backward difference (Simulink's Derivative block), once and twice.
    BackwardDifference,
}

/// A `compare` scenario run on its own.
#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum ScenarioArg {
    /// The firmware estimators (ODrive, moteus, SimpleFOC) on a quantized 8 kHz log with a
    /// load step, creep and reversals.
    Firmware,
    /// `estimate --two-sided` against the Kalman (Rauch-Tung-Striebel) smoother and filter on
    /// the same model, and the causal observer, on three noisy logs.
    Offline,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum InputModelArg {
    /// The input is a smooth signal sampled at the rows' times.
    Smooth,
    /// The input of a row is held until the next row (a digital controller's output).
    Hold,
}

impl InputModelArg {
    pub fn model(self) -> InputModel {
        match self {
            InputModelArg::Smooth => InputModel::Smooth,
            InputModelArg::Hold => InputModel::ZeroOrderHold,
        }
    }
}

#[derive(Args, Clone)]
pub struct ColumnArgs {
    /// Name of the time column (seconds, or see --time-scale), or of the MAT variable (a
    /// struct's field as s.t, a matrix's column as data:1, 1-based). Not used for an MCAP
    /// file or a DataLog, whose samples carry their stamps.
    #[arg(long, default_value = "t")]
    pub time_col: String,
    /// Name of the position column; in an MCAP file TOPIC.FIELD
    /// (/joint_states.position[motor], an array's element by the message's name list or by
    /// index), in a WPILib DataLog an entry (/motor/position, an array's element as
    /// NAME[INDEX]).
    #[arg(long, default_value = "position")]
    pub position_col: String,
    /// Name of the input column (as --position-col: /motor/voltage.data in an MCAP file).
    #[arg(long, default_value = "input")]
    pub input_col: String,
    /// The CSV delimiter: `,`, `;`, `tab` or any one character. Default: told from the header
    /// line (`,`, `;` or tab, whichever it holds).
    #[arg(long, value_parser = parse_delimiter, value_name = "CHAR")]
    pub delimiter: Option<u8>,
    /// How the input acts between rows; where position and input are separate streams (MCAP
    /// topics, DataLog entries), also how the input is aligned to the position's stamps
    /// (hold: the last input at or before the stamp; smooth: interpolated).
    #[arg(long, value_enum, default_value = "smooth")]
    pub input_model: InputModelArg,
    /// A NaN or infinite position or input, a time that does not increase, or a gap in time
    /// (a step over --max-gap): `error` refuses the log naming the row; `restart` restarts
    /// the estimators there (a bad row is skipped), flags the rows in a `restarted` column and
    /// warns with the count.
    #[arg(long, value_enum, default_value = "error")]
    pub on_bad_sample: BadSampleArg,
    /// The log's time times S is in seconds (e.g. 1e-3 for a log in milliseconds). The echoed
    /// `t` column stays the log's value.
    #[arg(long, value_name = "S")]
    pub time_scale: Option<f64>,
    /// The log's position (after --wrap) times S is in the model's unit (e.g.
    /// 0.0015339807878856412 = 2 pi/4096 for counts of a 4096-count encoder with A, B in rad).
    /// The echoed `position` column stays the log's value; the estimates are in the model's
    /// unit.
    #[arg(long, value_name = "S")]
    pub position_scale: Option<f64>,
    /// The log's input times S is in the model's unit (A's). The echoed `input` column stays
    /// the log's value.
    #[arg(long, value_name = "S")]
    pub input_scale: Option<f64>,
    /// The position wraps modulo P (a counter; P in the log's unit, before --position-scale,
    /// e.g. 65536 for a 16-bit counter): it is unwrapped exactly, at any speed below P/2 per
    /// step.
    #[arg(long, value_name = "P")]
    pub wrap: Option<f64>,
    /// A step longer than this (s, after --time-scale) is a gap: an error, or a restart with
    /// --on-bad-sample restart; shorter steps are simply uneven steps. Default: a quarter of
    /// --window (at least twice the log's nominal step, the median of its first three
    /// intervals, which are not judged as gaps); for --window inf, the other estimators and
    /// identify, 50 times the nominal step.
    #[arg(long, value_name = "SECONDS")]
    pub max_gap: Option<f64>,
}

#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum BadSampleArg {
    /// Refuse the log.
    Error,
    /// Restart the estimators after the bad sample or gap.
    Restart,
}

impl ColumnArgs {
    pub fn policy(&self) -> BadSamples {
        match self.on_bad_sample {
            BadSampleArg::Error => BadSamples::Error,
            BadSampleArg::Restart => BadSamples::Restart,
        }
    }

    /// The preprocessing options, checked.
    pub fn prep(&self) -> Result<Prep, PrepError> {
        let prep = Prep {
            time_scale: self.time_scale,
            position_scale: self.position_scale,
            input_scale: self.input_scale,
            wrap: self.wrap,
            max_gap: self.max_gap,
            step: None,
            policy: self.policy(),
        };
        prep.check()?;
        Ok(prep)
    }

    pub fn columns(&self) -> Columns {
        Columns {
            time: self.time_col.clone(),
            position: self.position_col.clone(),
            input: self.input_col.clone(),
            delimiter: self.delimiter,
            input_model: self.input_model.model(),
        }
    }
}

#[derive(Args, Clone)]
pub struct EstimatorArgs {
    /// Model input gain A (rad/(V s^2), for the position in rad and the input in V), > 0.
    #[arg(long)]
    pub a: Option<f64>,
    /// Model viscous coefficient B (1/s), >= 0.
    #[arg(long)]
    pub b: Option<f64>,
    /// Which estimator.
    #[arg(long, value_enum, default_value = "finite-memory")]
    pub estimator: EstimatorArg,
    /// Window of the finite-memory observer (s; default 0.1); `inf`: the growing window (all
    /// data since the last restart, which happens at each reversal); `auto` (estimate): the
    /// window whose own predicted velocity error is least on this log (the window's
    /// Cramer-Rao factor times its residual; see algobs_io::auto_window), said on stderr,
    /// causal (growing from --startup, default 0.05 s) or with --two-sided.
    #[arg(long, value_name = "SECONDS|auto")]
    pub window: Option<WindowArg>,
    /// Coulomb coefficient mu (rad/s^2) for the finite-memory observer's friction-switch
    /// model; 0 (the default) leaves the friction to the constant disturbance term.
    #[arg(long)]
    pub mu: Option<f64>,
    /// With --mu: the velocity below which the finite-memory observer takes the motor as at
    /// rest (default 0).
    #[arg(long)]
    pub direction_threshold: Option<f64>,
    /// Start-up time of the algebraic observer and of --window inf (s, >= 0; default 0.05);
    /// for a finite --window, the span from which the finite-memory observer reports, its
    /// window growing into --window (default: the window itself; 0.05 with --window auto).
    #[arg(long, value_name = "SECONDS")]
    pub startup: Option<f64>,
    /// Arithmetic of the finite-memory observer: `f32` runs the single-precision core on the
    /// steps and position increments, as a microcontroller computes it (finite --window only).
    #[arg(long, value_enum, default_value = "f64")]
    pub precision: PrecisionArg,
    /// Detect unmodelled load steps (a generalised likelihood ratio on the window's residuals,
    /// while the motor moves one way) and model each until it has left the window: follows a
    /// load step in a fraction of the window, at some cost in noise at low speed (finite-memory
    /// observer, finite --window, f64; see algobs::LoadStepObserver).
    #[arg(long)]
    pub detect_steps: bool,
    /// With --detect-steps: the likelihood-ratio threshold (>= 1; larger: fewer false alarms,
    /// later detections).
    #[arg(long, default_value_t = algobs::finite_memory::DEFAULT_STEP_THRESHOLD, requires = "detect_steps")]
    pub step_threshold: f64,
    /// With --detect-steps: the smallest load step to model (rad/s^2, >= 0).
    #[arg(long, default_value_t = 0.0, requires = "detect_steps")]
    pub min_step: f64,
}

/// `--window`: seconds (`inf` for the growing window) or `auto`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum WindowArg {
    /// A window of this many seconds.
    Seconds(f64),
    /// Chosen from the log (algobs_io::auto_window).
    Auto,
}

impl std::str::FromStr for WindowArg {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        if s.trim().eq_ignore_ascii_case("auto") {
            return Ok(Self::Auto);
        }
        s.trim()
            .parse::<f64>()
            .map(Self::Seconds)
            .map_err(|_| format!("{s:?} is not a number of seconds, inf or auto"))
    }
}

/// `--precision`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum PrecisionArg {
    /// Double precision.
    F64,
    /// Single precision, as on a microcontroller's FPU.
    F32,
}

impl EstimatorArgs {
    /// The estimate options of [`EstimatorSpec::options`] with `--precision` applied (refused
    /// for an estimator other than the finite-memory one with a finite window).
    pub fn options(
        &self,
        input_model: algobs::InputModel,
        id: Option<&algobs_io::identify::Identification>,
    ) -> anyhow::Result<algobs_io::run::EstimateOptions> {
        self.refuse_unused()?;
        let mut options = self.spec().options(input_model, id)?;
        if self.precision == PrecisionArg::F32 {
            options
                .set_precision(algobs_io::run::Precision::F32)
                .map_err(anyhow::Error::msg)?;
        }
        if self.detect_steps {
            options
                .set_detect_steps(self.step_threshold, self.min_step)
                .map_err(anyhow::Error::msg)?;
        }
        Ok(options)
    }

    /// An option given for an estimator that has no use for it is refused (it would change
    /// nothing in silence).
    fn refuse_unused(&self) -> anyhow::Result<()> {
        let name = match self.estimator {
            EstimatorArg::FiniteMemory => "finite-memory",
            EstimatorArg::Algebraic => "algebraic",
            EstimatorArg::BackwardDifference => "backward-difference",
        };
        let fm = self.estimator == EstimatorArg::FiniteMemory;
        if !fm && self.window.is_some() {
            anyhow::bail!("--window is the finite-memory observer's window: --estimator {name} has none (leave --window out)");
        }
        if !fm && self.mu.is_some() {
            anyhow::bail!("--mu is the finite-memory observer's friction-switch model: --estimator {name} has none (leave --mu out)");
        }
        if self.direction_threshold.is_some() && !(fm && self.mu.is_some_and(|m| m > 0.0)) {
            anyhow::bail!("--direction-threshold is the standstill of the friction switch: it applies with --mu > 0 and the finite-memory observer");
        }
        if self.startup.is_some() && self.estimator == EstimatorArg::BackwardDifference {
            anyhow::bail!("--startup is the start-up of the algebraic and the finite-memory observers: --estimator {name} has none (leave --startup out)");
        }
        if self.grow_from().is_some() && self.precision == PrecisionArg::F32 {
            anyhow::bail!("--startup with a finite --window (and --window auto) grows the window in f64: leave --startup out for --precision f32 (it reports once its window is full)");
        }
        Ok(())
    }

    /// Whether the window is `auto`.
    pub fn auto_window(&self) -> bool {
        self.window == Some(WindowArg::Auto)
    }

    /// The window's seconds as given (`auto`: none yet).
    pub fn window_seconds(&self) -> Option<f64> {
        match self.window {
            Some(WindowArg::Seconds(w)) => Some(w),
            _ => None,
        }
    }

    /// The span from which the finite-memory observer with a finite window reports (`None`:
    /// once its window is full): `--startup`, or 0.05 s for `--window auto`.
    fn grow_from(&self) -> Option<f64> {
        let finite = match self.window {
            Some(WindowArg::Seconds(w)) => w.is_finite(),
            _ => true,
        };
        if self.estimator != EstimatorArg::FiniteMemory || !finite {
            return None;
        }
        match (self.startup, self.auto_window()) {
            (Some(s), _) => Some(s),
            (None, true) => Some(algobs::AlgebraicConfig::DEFAULT_STARTUP),
            (None, false) => None,
        }
    }

    /// The estimator as the user gave it (checked by [`EstimatorSpec::options`]).
    pub fn spec(&self) -> EstimatorSpec {
        EstimatorSpec {
            estimator: match self.estimator {
                EstimatorArg::FiniteMemory => Estimator::FiniteMemory,
                EstimatorArg::Algebraic => Estimator::Algebraic,
                EstimatorArg::BackwardDifference => Estimator::BackwardDifference,
            },
            a: self.a,
            b: self.b,
            // (auto: a provisional window, for the preprocessing before the choice.)
            window: self.window_seconds().unwrap_or(0.1),
            mu: self.mu.unwrap_or(0.0),
            direction_threshold: self.direction_threshold.unwrap_or(0.0),
            startup: self
                .startup
                .unwrap_or(algobs::AlgebraicConfig::DEFAULT_STARTUP),
            grow_from: self.grow_from(),
        }
    }
}

#[derive(Args)]
pub struct EstimateArgs {
    /// The log (CSV with a header line, or a .mat file).
    #[arg(long)]
    pub input: PathBuf,
    #[command(flatten)]
    pub columns: ColumnArgs,
    #[command(flatten)]
    pub estimator: EstimatorArgs,
    /// The finite-memory observer's window given by its bandwidth instead of --window: the
    /// -3 dB frequency (Hz) of its disturbance estimate's response to a sinusoidal
    /// disturbance, for the model's B (continuous-time limit; `algobs response --bandwidth HZ`
    /// prints the response, `crates/algobs-lab/src/response.rs` the mapping).
    #[arg(long, value_name = "HZ", conflicts_with = "window")]
    pub bandwidth: Option<f64>,
    #[command(flatten)]
    pub offline: OfflineArgs,
    /// Identify A, B, Coulomb and offset from the log first (no --a/--b needed, and they are
    /// ignored if given); adds the column `friction` (the identified friction at the estimated
    /// direction) and uses the identified Coulomb coefficient for the switch model.
    #[arg(long)]
    pub identify: bool,
    /// Output CSV file (written only if everything succeeds, through a temporary file that
    /// replaces it; a FIFO or a device is written in place); stdout when absent or `-`.
    #[arg(long)]
    pub output: Option<PathBuf>,
    /// Also draw position, velocity, acceleration and disturbance (and friction) into this
    /// figure: SVG, or PNG when the name ends in .png.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

impl EstimateArgs {
    /// The estimator's arguments with `--bandwidth` turned into the window it names for the
    /// viscous coefficient `b` (the identified one with --identify, else --b; 0 when neither
    /// is known yet, for the provisional window of --identify's own preprocessing), with a
    /// note on stderr when `note` is set.
    pub fn estimator_for(&self, b: Option<f64>, note: bool) -> anyhow::Result<EstimatorArgs> {
        let mut e = self.estimator.clone();
        let Some(hz) = self.bandwidth else {
            return Ok(e);
        };
        if e.estimator != EstimatorArg::FiniteMemory {
            anyhow::bail!(
                "--bandwidth sets the finite-memory observer's window: use it with --estimator finite-memory"
            );
        }
        let b = match b {
            Some(b) => b,
            None if self.identify => 0.0,
            None => anyhow::bail!("--bandwidth needs the model's --b (or --identify)"),
        };
        let window = algobs_lab::response::window_for_bandwidth(b, hz).ok_or_else(|| {
            anyhow::anyhow!(
                "--bandwidth {hz} must be a number of Hz > 0 (and --b {b} finite and >= 0)"
            )
        })?;
        if note {
            eprintln!("--bandwidth {hz} Hz: window {window:.6} s (B = {b})");
        }
        e.window = Some(WindowArg::Seconds(window));
        Ok(e)
    }
}

#[derive(Args)]
pub struct IdentifyArgs {
    /// The log (CSV with a header line, a .mat file, MCAP, a WPILib DataLog, Parquet).
    #[arg(long)]
    pub input: PathBuf,
    #[command(flatten)]
    pub columns: ColumnArgs,
    /// Force or torque per unit of input: also print the physical parameters.
    #[arg(long)]
    pub gain: Option<f64>,
    /// Length of each modulating window (s). Default: 0.5 s, or a tenth of the log where
    /// that is shorter.
    #[arg(long, value_name = "SECONDS")]
    pub mf_window: Option<f64>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Also report WPILib SysId's gains kS, kV, kA (V = kS sgn(v) + kV v + kA a, in volts and
    /// the position's unit). On a DataLog written by SysIdRoutineLog (and no column options)
    /// the routine's tests are found in the log and fitted by output error.
    #[arg(long)]
    pub sysid: bool,
    /// The motor of a SysIdRoutineLog routine (MOTOR of its voltage-MOTOR-NAME entries),
    /// where the log holds several.
    #[arg(long, value_name = "NAME")]
    pub motor: Option<String>,
}

#[derive(Args)]
pub struct StreamArgs {
    #[command(flatten)]
    pub columns: ColumnArgs,
    #[command(flatten)]
    pub estimator: EstimatorArgs,
    /// Nominal step of the finite-memory observer (s, after --time-scale); it sizes the
    /// observer's first buffers (they grow if the rows come denser) and checks --window (the
    /// estimates use the rows' own times). Default: the median of the first three intervals.
    /// For a rig that does not send time (no time column in the header), row k is at k times
    /// this.
    #[arg(long)]
    pub step: Option<f64>,
    /// Stop at the first bad line instead of reporting and skipping it.
    #[arg(long)]
    pub strict: bool,
    #[command(flatten)]
    pub offline: OfflineArgs,
    /// Also send each output row as one JSON object in a UDP datagram to HOST:PORT (for a live
    /// plot: PlotJuggler's UDP server with the JSON parser, `timestamp` as its time field);
    /// without a value PlotJuggler's default, 127.0.0.1:9870. stdout is written as before.
    #[arg(long, value_name = "HOST:PORT", num_args = 0..=1, default_missing_value = "127.0.0.1:9870")]
    pub udp: Option<String>,
}

/// `--two-sided`, `--std` and `--noise` (of `estimate` and `stream`).
#[derive(Args)]
pub struct OfflineArgs {
    /// The two-sided (centred) estimate for a recorded log: each row's window reaches T/2
    /// before and after it (--window is its whole span T, up to twice the log), exact for the
    /// model and of minimum variance on that window; every row gets an estimate (half windows
    /// at the ends and at restarts). `estimate` reads the whole log, and without --window
    /// chooses it (--window auto); `stream` (--window given, default 0.1) gives the same
    /// rows a fixed lag behind its input: T/2 per pass of the friction switch's directions
    /// (4 passes with --mu, 2 T; 1 without, T/2), in memory of that many rows, the last
    /// ones at the end of the input.
    #[arg(long)]
    pub two_sided: bool,
    /// Add the column `velocity_std`: the velocity's standard deviation, the window's
    /// Cramer-Rao bound times the position noise (--noise, or for --two-sided each window's
    /// residual).
    #[arg(long)]
    pub std: bool,
    /// The position noise's standard deviation (the position's unit) for --std.
    #[arg(long, value_name = "SIGMA", requires = "std")]
    pub noise: Option<f64>,
}

/// A `--delimiter` value: one ASCII character (not a quote, `#` or a line end), or `tab`.
fn parse_delimiter(s: &str) -> Result<u8, String> {
    match s {
        "tab" | "\\t" | "\t" => Ok(b'\t'),
        _ if s.len() == 1 && !matches!(s.as_bytes()[0], b'"' | b'#' | b'\n' | b'\r') => {
            Ok(s.as_bytes()[0])
        }
        _ => Err("one character such as , or ; or tab (not a quote, # or a line end)".into()),
    }
}

/// `simulate --signal`.
#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum DriveArg {
    /// The paper's open-loop input, MEAN + AMPLITUDE phi(t), the rest-to-rest Bezier rise
    /// over [0, 1] s (defaults 0.8 and 1 V): one way, no reversal.
    Paper,
    /// MEAN + AMPLITUDE sin(2 pi FREQUENCY t) (defaults 0.3 V, 0.9 V, 0.5 Hz): reversals.
    Sine,
    /// MEAN + AMPLITUDE (sin(2 pi 1.3 t) + 0.5625 sin(2 pi 3.7 t + 1) + 0.25 sin(2 pi 9.1 t + 2))
    /// (defaults 0.3 and 1.6 V): rich excitation with reversals, for identification.
    Multisine,
    /// A square wave MEAN +- AMPLITUDE at FREQUENCY (defaults 0, 0.5 V, 0.5 Hz), each
    /// sample's value held until the next (read the log with --input-model hold).
    Steps,
}

#[derive(Args)]
pub struct SimulateArgs {
    /// The log to write (CSV: t,position,input); stdout when absent or `-`.
    #[arg(long)]
    pub output: Option<PathBuf>,
    /// The motor's input gain A (rad/(V s^2)), > 0.
    #[arg(long, default_value_t = algobs::MotorParams::PAPER.a())]
    pub a: f64,
    /// The motor's viscous coefficient B (1/s), >= 0.
    #[arg(long, default_value_t = algobs::MotorParams::PAPER.b())]
    pub b: f64,
    /// The Coulomb friction mu (rad/s^2), >= 0 (Karnopp's stick-slip model at rest).
    #[arg(long, default_value_t = algobs::MotorParams::PAPER.mu())]
    pub mu: f64,
    /// A constant friction offset (rad/s^2), e.g. gravity.
    #[arg(long, default_value_t = 0.0)]
    pub offset: f64,
    /// The input's shape.
    #[arg(long, value_enum, default_value = "paper")]
    pub signal: DriveArg,
    /// The input's mean (V); default per --signal.
    #[arg(long, value_name = "V")]
    pub mean: Option<f64>,
    /// The input's amplitude (V); default per --signal.
    #[arg(long, value_name = "V")]
    pub amplitude: Option<f64>,
    /// The input's frequency (Hz) for sine and steps; default per --signal.
    #[arg(long, value_name = "HZ")]
    pub frequency: Option<f64>,
    /// Samples per second.
    #[arg(long, default_value_t = 1000.0, value_name = "HZ")]
    pub rate: f64,
    /// Seconds of log (round(duration rate) + 1 samples from t = 0).
    #[arg(long, default_value_t = 2.0, value_name = "SECONDS")]
    pub duration: f64,
    /// The position noise's standard deviation (rad), white and Gaussian.
    #[arg(long, default_value_t = 1e-3, value_name = "SIGMA")]
    pub noise: f64,
    /// The noise's seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Log the position as the count of an encoder with this many counts per revolution
    /// (integers; read them back with --position-scale 2pi/COUNTS), instead of rad.
    #[arg(long, value_name = "COUNTS")]
    pub counts: Option<f64>,
    /// The initial position (rad); the motor starts at rest.
    #[arg(long, default_value_t = 100.0, value_name = "RAD")]
    pub theta0: f64,
    /// Add the true position, velocity and acceleration (columns theta, velocity,
    /// acceleration).
    #[arg(long)]
    pub truth: bool,
}
