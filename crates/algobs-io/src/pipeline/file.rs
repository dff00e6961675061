//! `estimate` on a CSV file in bounded memory: the rows are read and parsed on a thread of
//! their own ([`CsvRows`], in chunks, with the texts of the echoed columns where they are the
//! numbers' shortest forms), estimated and formatted on the caller's, and written as they
//! come, so that the peak memory does not grow with the log and the parsing runs beside
//! the estimator. The rows, their checks and the output bytes are those of
//! [`super::run`] and [`super::write_rows`] on the whole log (and of `stream`).

use super::{Output, Pipeline, PipelineError};
use crate::read::source::Source;
use crate::read::{BadSamples, Columns, CsvRows, LogError, LogRow, Stamp};
use crate::run::WindowTooLong;
use std::io::{self, Write};
use std::sync::mpsc;

/// Rows per chunk between the reading thread and the estimator.
const CHUNK: usize = 4096;
/// Output bytes gathered before each write.
const FLUSH: usize = 1 << 16;

/// Why estimating a file stopped.
#[derive(Debug, thiserror::Error)]
pub enum FileError {
    /// The log is bad (a row, the header, the file).
    #[error(transparent)]
    Log(#[from] LogError),
    /// A row stops the pipeline (a gap, a wrap jump, a window too short for the step).
    #[error(transparent)]
    Pipeline(#[from] PipelineError),
    /// The window is longer than the log.
    #[error(transparent)]
    Window(#[from] WindowTooLong),
    /// Writing the output failed.
    #[error("writing the output: {0}")]
    Write(#[source] io::Error),
}

/// Where the reading is, for progress: bytes read of the file's `total`.
#[derive(Clone, Copy, Debug)]
pub struct Progress {
    /// Bytes read so far (decompressed).
    pub read: u64,
    /// The file's size (0 when not known: a pipe, compressed data).
    pub total: u64,
}

/// Estimate the CSV log `src` ([`crate::read::source::open`]) into `out` (header, then one
/// line per row), row by row; the
/// pipeline is returned for its warnings and counts. A finite `window` longer than the log
/// (`--window`) is an error at the end, after the rows were written (a file output written
/// with [`crate::write::write_atomically`] is then not created). `each` sees every row and its
/// results (e.g. a [`crate::decimate::Decimator`] for a figure); `progress` is called after
/// each chunk of rows.
#[allow(clippy::too_many_arguments)]
pub fn estimate_csv(
    src: Source,
    columns: &Columns,
    policy: BadSamples,
    pipe: Pipeline,
    window: Option<f64>,
    out: &mut dyn Write,
    each: &mut dyn FnMut(&LogRow, &Output),
    progress: &mut dyn FnMut(Progress),
) -> Result<Pipeline, FileError> {
    let name = src.name.clone();
    let total = src.size.unwrap_or(0);
    // The header is read here: a missing column fails before anything is written.
    let mut rows = CsvRows::new(&name, src.reader, columns, policy)?;
    let (tx, rx) = mpsc::sync_channel::<Result<Chunk, LogError>>(4);
    std::thread::scope(|scope| {
        scope.spawn(move || loop {
            let mut chunk = Chunk {
                rows: Vec::with_capacity(CHUNK),
                echo: String::with_capacity(64 * CHUNK),
                ends: Vec::with_capacity(CHUNK),
                read: 0,
            };
            let end = loop {
                match rows.next_row_echo(Some(&mut chunk.echo)) {
                    Ok(Some(r)) => {
                        chunk.rows.push(r);
                        chunk.ends.push(chunk.echo.len());
                        if chunk.rows.len() == CHUNK {
                            break Ok(false);
                        }
                    }
                    Ok(None) => break Ok(true),
                    Err(e) => break Err(e),
                }
            };
            chunk.read = rows.bytes_read();
            let stop = !matches!(end, Ok(false));
            let sent = match end {
                Err(e) if chunk.rows.is_empty() => tx.send(Err(e)),
                Err(e) => tx.send(Ok(chunk)).and_then(|_| tx.send(Err(e))),
                Ok(_) => tx.send(Ok(chunk)),
            };
            // The estimator stopped listening (an error of its own): stop reading.
            if stop || sent.is_err() {
                break;
            }
        });
        let time_scale = pipe.prep().time_scale;
        let result = consume(&rx, pipe, out, total, each, progress);
        // Unblock the reader if it is still sending.
        drop(rx);
        let (pipe, first, last) = result?;
        if let (Some(w), Some(first), Some(last)) = (window.filter(|w| w.is_finite()), first, last)
        {
            WindowTooLong::check(w, last.since(&first) * time_scale.unwrap_or(1.0), false)?;
        }
        Ok(pipe)
    })
}

type Consumed = (Pipeline, Option<Stamp>, Option<Stamp>);

/// Rows read, with their echoed columns' text (formatted on the reading thread).
struct Chunk {
    rows: Vec<LogRow>,
    /// The rows' `t,position,input` texts, one after the other.
    echo: String,
    /// Where each row's text ends in `echo`.
    ends: Vec<usize>,
    /// Bytes of the file read so far.
    read: u64,
}

#[allow(clippy::too_many_arguments)]
fn consume(
    rx: &mpsc::Receiver<Result<Chunk, LogError>>,
    mut pipe: Pipeline,
    out: &mut dyn Write,
    total: u64,
    each: &mut dyn FnMut(&LogRow, &Output),
    progress: &mut dyn FnMut(Progress),
) -> Result<Consumed, FileError> {
    let mut text = String::with_capacity(2 * FLUSH);
    let (mut first, mut last) = (None, None);
    let write = |out: &mut dyn Write, text: &mut String| {
        out.write_all(text.as_bytes()).map_err(FileError::Write)?;
        text.clear();
        Ok::<(), FileError>(())
    };
    for msg in rx.iter() {
        let chunk = msg?;
        if first.is_none() {
            text.push_str(&pipe.header(false));
            text.push('\n');
            first = chunk.rows.first().map(|r| r.stamp);
        }
        let mut start = 0;
        for (r, &end) in chunk.rows.iter().zip(&chunk.ends) {
            let o = pipe.push(r.line, r.stamp, r.position, r.input)?;
            each(r, &o);
            if end > start {
                // The texts as read are the numbers' shortest forms.
                text.push_str(&chunk.echo[start..end]);
                pipe.push_tail(&mut text, &o, None);
            } else {
                pipe.push_line(&mut text, r.t, r.position, r.input, &o, None);
            }
            start = end;
            text.push('\n');
            if text.len() >= FLUSH {
                write(out, &mut text)?;
            }
        }
        last = chunk.rows.last().map(|r| r.stamp).or(last);
        progress(Progress {
            read: chunk.read,
            total,
        });
    }
    write(out, &mut text)?;
    out.flush().map_err(FileError::Write)?;
    pipe.finish();
    Ok((pipe, first, last))
}
