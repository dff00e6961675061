//! How a message names the user's options and the log's rows: the library's errors and
//! warnings carry their values and say the options by [`Opt`]; each front end names them in
//! its own words ([`Words`]: the CLI its flags, `--time-scale 1e-3`; the Python package its
//! keywords, `time_scale=1e-3`), set once with [`set`]. The library's own default names them
//! as its option fields ([`Fields`]: `time_scale 1e-3`).
//!
//! A log's rows are lines of a file, or indices of arrays in memory (a binding's, whose
//! source is named [`ARRAYS`]): [`at`] says "`log.csv`: line 12" or "index 10", [`column`]
//! "column 'position'" or "argument 'position'".

use std::sync::OnceLock;

/// An option of the user path, as a message names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum Opt {
    A,
    B,
    Mu,
    DirectionThreshold,
    Window,
    Estimator,
    Startup,
    Precision,
    DetectSteps,
    StepThreshold,
    MinStep,
    TwoSided,
    Std,
    Noise,
    Identify,
    TimeScale,
    PositionScale,
    InputScale,
    Wrap,
    MaxGap,
    Step,
    OnBadSample,
    InputModel,
    Delimiter,
    TimeCol,
    PositionCol,
    InputCol,
    Gain,
    MfWindow,
    Sysid,
    Motor,
    Udp,
}

impl Opt {
    /// The option's field name in the library's options (`time_scale`): also the Python
    /// keyword.
    pub fn field(self) -> &'static str {
        match self {
            Opt::A => "a",
            Opt::B => "b",
            Opt::Mu => "mu",
            Opt::DirectionThreshold => "direction_threshold",
            Opt::Window => "window",
            Opt::Estimator => "estimator",
            Opt::Startup => "startup",
            Opt::Precision => "precision",
            Opt::DetectSteps => "detect_steps",
            Opt::StepThreshold => "step_threshold",
            Opt::MinStep => "min_step",
            Opt::TwoSided => "two_sided",
            Opt::Std => "std",
            Opt::Noise => "noise",
            Opt::Identify => "identify",
            Opt::TimeScale => "time_scale",
            Opt::PositionScale => "position_scale",
            Opt::InputScale => "input_scale",
            Opt::Wrap => "wrap",
            Opt::MaxGap => "max_gap",
            Opt::Step => "step",
            Opt::OnBadSample => "on_bad_sample",
            Opt::InputModel => "input_model",
            Opt::Delimiter => "delimiter",
            Opt::TimeCol => "time_col",
            Opt::PositionCol => "position_col",
            Opt::InputCol => "input_col",
            Opt::Gain => "gain",
            Opt::MfWindow => "mf_window",
            Opt::Sysid => "sysid",
            Opt::Motor => "motor",
            Opt::Udp => "udp",
        }
    }

    /// The column option for a role of [`crate::read::row::MissingColumn`] (`time`,
    /// `position`, `input`).
    pub fn column_for(role: &str) -> Opt {
        match role {
            "time" => Opt::TimeCol,
            "position" => Opt::PositionCol,
            _ => Opt::InputCol,
        }
    }
}

/// A front end's words for options.
pub trait Words: Sync {
    /// The option's name (`--time-scale`, `time_scale`).
    fn name(&self, o: Opt) -> String;
    /// The option with a number or a text for its value (`--time-scale 1e-3`,
    /// `time_scale=1e-3`).
    fn value(&self, o: Opt, v: &str) -> String {
        format!("{} {v}", self.name(o))
    }
    /// The option set to one of its choices (`--on-bad-sample restart`,
    /// `on_bad_sample="restart"`); a flag's `true`.
    fn choice(&self, o: Opt, v: &str) -> String {
        self.value(o, v)
    }
}

/// The library's own words: the option fields' names.
pub struct Fields;

impl Words for Fields {
    fn name(&self, o: Opt) -> String {
        o.field().to_string()
    }
}

static WORDS: OnceLock<&'static dyn Words> = OnceLock::new();

/// Name the options in `words` from now on, in every message (once per process: a later call
/// changes nothing).
pub fn set(words: &'static dyn Words) {
    let _ = WORDS.set(words);
}

fn words() -> &'static dyn Words {
    *WORDS.get().unwrap_or(&(&Fields as &'static dyn Words))
}

/// An option's name in the words set.
pub fn name(o: Opt) -> String {
    words().name(o)
}

/// An option with a value, in the words set.
pub fn value(o: Opt, v: impl std::fmt::Display) -> String {
    words().value(o, &v.to_string())
}

/// An option set to one of its choices, in the words set.
pub fn choice(o: Opt, v: &str) -> String {
    words().choice(o, v)
}

/// The source name of arrays in memory: their rows are indices (from 0), not lines.
pub const ARRAYS: &str = "arrays";

/// Where in the log: "`source`: line `line`", or for [`ARRAYS`] "index `line`".
pub fn at(source: &str, line: u64) -> String {
    if source == ARRAYS {
        format!("index {line}")
    } else {
        format!("{source}: line {line}")
    }
}

/// The rows' word in a list ("lines", or "indices" for [`ARRAYS`]).
pub fn rows(source: &str) -> &'static str {
    if source == ARRAYS {
        "indices"
    } else {
        "lines"
    }
}

/// A column of the log: "column 'x'", or for [`ARRAYS`] "argument 'x'".
pub fn column(source: &str, name: &str) -> String {
    if source == ARRAYS {
        format!("argument '{name}'")
    } else {
        format!("column '{name}'")
    }
}

/// The log's name before a message about it as a whole ("`source`: ", nothing for
/// [`ARRAYS`]).
pub fn of(source: &str) -> String {
    if source == ARRAYS {
        String::new()
    } else {
        format!("{source}: ")
    }
}
