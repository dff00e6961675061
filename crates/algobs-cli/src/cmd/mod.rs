//! One file per command: parsing done, each wires the libraries together.

pub mod bench;
pub mod compare;
pub mod estimate;
pub mod firmware;
pub mod identify;
pub mod offline;
pub mod paper;
pub mod response;
pub mod simulate;
pub mod stream;
pub mod sysid;
pub mod udp;

use crate::args::ColumnArgs;
use algobs_io::pipeline::check::Mismatch;
use algobs_io::read::{self, Log};
use algobs_io::write::{short, write_atomically, WriteError};
use anyhow::{Context, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Read the log named by `--input` with the column options.
fn read_log(input: &Path, columns: &ColumnArgs) -> Result<Log> {
    Ok(read::read_log_with(
        input,
        &columns.columns(),
        columns.policy(),
    )?)
}

/// Write `text` to stdout, returning the error (a closed stdout is [`crate::manners`]'s quiet
/// success) where `print!` would panic.
fn print(text: &str) -> Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .context("writing to stdout")
}

/// Write with `write` to `output` (atomically: [`write_atomically`]) or, without one, to
/// stdout.
fn write_output(
    output: Option<&PathBuf>,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<()> {
    match output {
        Some(path) => write_atomically(path, |w: &mut dyn Write| {
            write(w).map_err(|source| WriteError {
                path: path.clone(),
                source,
            })
        })?,
        None => {
            let stdout = std::io::stdout();
            let mut w = std::io::BufWriter::new(stdout.lock());
            write(&mut w)
                .and_then(|()| w.flush())
                .context("writing to stdout")?;
        }
    }
    Ok(())
}

/// Print warnings to stderr.
fn warn(messages: impl IntoIterator<Item = String>) {
    for m in messages {
        eprintln!("warning: {}", shown(&m));
    }
}

/// The warning for a log that contradicts the model given with `--a`/`--b`
/// ([`Mismatch`]), identified on its first `span` seconds; `identify` names the option that
/// identifies the model instead (`estimate` has it, `stream` points to the command).
fn model_warning(m: Mismatch, span: f64, identify: bool) -> String {
    let instead = if identify {
        "--identify (the model from the log)"
    } else {
        "the model from `algobs identify` on such a log"
    };
    let head = format!("the log does not fit the model: identified on its first {span:.3} s");
    match m {
        Mismatch::InputSign { a, given } => format!(
            "{head}, A = {} against --a {}: the input acts the other way; if its sign is flipped, give --input-scale -1; or {instead}",
            short(a),
            short(given)
        ),
        Mismatch::Degrees { a, given, degrees: true } => format!(
            "{head}, A = {} against --a {}, 57.3 times it: the position looks like degrees where the model is per radian; give --position-scale 0.017453292519943295 (pi/180), or {instead}",
            short(a),
            short(given)
        ),
        Mismatch::Degrees { a, given, degrees: false } => format!(
            "{head}, A = {} against --a {}, 1/57.3 of it: the position looks like radians where the model is per degree; give --position-scale 57.29577951308232 (180/pi), or {instead}",
            short(a),
            short(given)
        ),
        Mismatch::Scale { a, given } => format!(
            "{head}, A = {} against --a {}: the position or the input is on another scale than the model's (--position-scale, --input-scale), or the model is another motor's; or {instead}",
            short(a),
            short(given)
        ),
        Mismatch::Viscous { b, given } => format!(
            "{head}, B = {} against --b {}: the model is another motor's (or the time is on another scale: --time-scale); or {instead}",
            short(b),
            short(given)
        ),
    }
}

/// The most characters of one message on stderr.
const MESSAGE: usize = 4096;

/// A message as it may reach the terminal: every control character escaped (text from the
/// input never moves the cursor, clears the screen or retitles the window), at most
/// [`MESSAGE`] characters.
pub fn shown(message: &str) -> String {
    algobs_io::read::row::bounded(message, MESSAGE)
}
