//! One file per command: parsing done, each wires the libraries together.

pub mod bench;
pub mod compare;
pub mod estimate;
pub mod firmware;
pub mod identify;
pub mod offline;
pub mod paper;
pub mod response;
pub mod stream;

use crate::args::ColumnArgs;
use algobs_io::read::{self, Log};
use anyhow::{Context, Result};
use std::io::Write;
use std::path::Path;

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

/// Print warnings to stderr.
fn warn(messages: impl IntoIterator<Item = String>) {
    for m in messages {
        eprintln!("warning: {}", shown(&m));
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
