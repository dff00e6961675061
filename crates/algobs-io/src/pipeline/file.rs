//! `estimate` on a CSV file in bounded memory, in four stages that run side by side, chunk
//! by chunk: the rows are read and parsed on a thread of their own ([`CsvRows`], with the
//! texts of the echoed columns where they are the numbers' shortest forms), estimated on
//! another (the pipeline is sequential; the model check's identification beside it), formatted
//! by a pool of threads ([`super::text`]) and written on the caller's thread in their order as
//! they come, so that the peak memory does not grow with the log. The rows, their checks and
//! the output bytes are those of [`super::run`] and [`super::write_rows`] on the whole log (and
//! of `stream`).

use super::{text, Output, Pipeline, PipelineError};
use crate::read::source::Source;
use crate::read::{BadSamples, Columns, CsvRows, LogError, LogRow, Stamp};
use crate::run::WindowTooLong;
use algobs::Estimate;
use std::collections::BTreeMap;
use std::io::{self, Write};
use std::sync::{mpsc, Mutex};
use std::thread::Scope;

/// A chunk's output buffers: its text and its rows' estimates (with their `restarted` flags).
type Buffers = (Vec<u8>, Vec<(Estimate, bool)>);

/// Rows per chunk.
const CHUNK: usize = 8192;
/// Chunks read ahead of the estimator.
const READ_AHEAD: usize = 3;
/// Chunks estimated and not yet written, at most.
const IN_FLIGHT: usize = 6;
/// Formatting threads, at most.
const FORMATTERS: usize = 3;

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
/// results, in order, on the estimating thread (e.g. a [`crate::decimate::Decimator`] for a
/// figure); `progress` is called after each chunk of rows written.
#[allow(clippy::too_many_arguments)]
pub fn estimate_csv(
    src: Source,
    columns: &Columns,
    policy: BadSamples,
    pipe: Pipeline,
    window: Option<f64>,
    out: &mut dyn Write,
    each: &mut (dyn FnMut(&LogRow, &Output) + Send),
    progress: &mut dyn FnMut(Progress),
) -> Result<Pipeline, FileError> {
    let name = src.name.clone();
    let total = src.size.unwrap_or(0);
    // The header is read here: a missing column fails before anything is written.
    let mut rows = CsvRows::new(&name, src.reader, columns, policy)?;
    let (tx, rx) = mpsc::sync_channel::<Result<Chunk, LogError>>(READ_AHEAD);
    // The chunks written, back to the reader; their buffers, back to the estimator.
    let (free_tx, free_rx) = mpsc::channel::<Chunk>();
    let (spare_tx, spare_rx) = mpsc::channel::<Buffers>();
    let (job_tx, job_rx) = mpsc::sync_channel::<Job>(IN_FLIGHT);
    let job_rx = Mutex::new(job_rx);
    let (done_tx, done_rx) = mpsc::channel::<Job>();
    let restart = pipe.prep().policy == BadSamples::Restart;
    let formatters = std::thread::available_parallelism().map_or(1, |n| n.get().min(FORMATTERS));
    let time_scale = pipe.prep().time_scale;
    std::thread::scope(|scope| {
        scope.spawn(move || read(&mut rows, &tx, &free_rx));
        for _ in 0..formatters {
            let (jobs, done) = (&job_rx, done_tx.clone());
            scope.spawn(move || format(jobs, &done, restart));
        }
        // (Only the formatters send: the channel ends with them, after the estimator's end.)
        drop(done_tx);
        let estimator = scope.spawn(move || estimate(scope, rx, job_tx, &spare_rx, pipe, each));
        // (Owned here: leaving on an error drops them, which stops the other threads.)
        let (done_rx, free_tx, spare_tx) = (done_rx, free_tx, spare_tx);
        write(&done_rx, &free_tx, &spare_tx, out, total, progress)?;
        let (pipe, first, last) = estimator.join().expect("the estimator does not panic")?;
        if let (Some(w), Some(first), Some(last)) = (window.filter(|w| w.is_finite()), first, last)
        {
            WindowTooLong::check(w, last.since(&first) * time_scale.unwrap_or(1.0), false)?;
        }
        Ok(pipe)
    })
}

type Consumed = (Pipeline, Option<Stamp>, Option<Stamp>);

/// Rows read, with their echoed columns' text (taken on the reading thread).
#[derive(Default)]
struct Chunk {
    rows: Vec<LogRow>,
    /// The rows' `t,position,input` texts, one after the other.
    echo: Vec<u8>,
    /// Where each row's text ends in `echo` (where it starts: no text, the row's numbers are
    /// formatted).
    ends: Vec<usize>,
    /// Bytes of the file read so far.
    read: u64,
}

/// A chunk estimated, to format: its rows' estimates and `restarted` flags, and the text
/// they are appended to.
struct Job {
    /// The chunk's place in the log.
    seq: u64,
    chunk: Chunk,
    estimates: Vec<(Estimate, bool)>,
    text: Vec<u8>,
}

/// The reading thread: chunks of rows until the end, an error, or the estimator stops
/// listening (an error of its own).
fn read<R: io::Read>(
    rows: &mut CsvRows<R>,
    tx: &mpsc::SyncSender<Result<Chunk, LogError>>,
    free: &mpsc::Receiver<Chunk>,
) {
    loop {
        let mut chunk = free.try_recv().unwrap_or_default();
        chunk.rows.clear();
        chunk.echo.clear();
        chunk.ends.clear();
        let end = rows.next_rows(CHUNK, &mut chunk.rows, &mut chunk.echo, &mut chunk.ends);
        chunk.read = rows.bytes_read();
        let stop = !matches!(end, Ok(false));
        let sent = match end {
            Err(e) if chunk.rows.is_empty() => tx.send(Err(e)),
            Err(e) => tx.send(Ok(chunk)).and_then(|_| tx.send(Err(e))),
            Ok(_) => tx.send(Ok(chunk)),
        };
        if stop || sent.is_err() {
            return;
        }
    }
}

/// The estimating thread: each chunk's rows through the pipeline, then to the formatters,
/// until the rows end (or an error, or the writer stops: its channels closed). The
/// identification of the model check runs on a thread of its own beside the rows after it.
fn estimate<'scope>(
    scope: &'scope Scope<'scope, '_>,
    rx: mpsc::Receiver<Result<Chunk, LogError>>,
    jobs: mpsc::SyncSender<Job>,
    spare: &mpsc::Receiver<Buffers>,
    mut pipe: Pipeline,
    each: &mut (dyn FnMut(&LogRow, &Output) + Send),
) -> Result<Consumed, FileError> {
    let (mut first, mut last) = (None, None);
    pipe.defer_model_check();
    let mut judging = None;
    for (sent, msg) in (0u64..).zip(rx.iter()) {
        let chunk = msg?;
        // At most IN_FLIGHT + 2 buffers: wait for the writer's beyond them.
        let buffers = if sent < IN_FLIGHT as u64 + 2 {
            spare.try_recv().ok()
        } else {
            spare.recv().ok()
        };
        let Some((mut text, mut estimates)) =
            buffers.or_else(|| (sent < IN_FLIGHT as u64 + 2).then(|| (Vec::new(), Vec::new())))
        else {
            // The writer stopped (an error of its own).
            break;
        };
        text.clear();
        estimates.clear();
        if first.is_none() {
            text.extend_from_slice(pipe.header(false).as_bytes());
            text.push(b'\n');
            first = chunk.rows.first().map(|r| r.stamp);
        }
        for r in &chunk.rows {
            let o = pipe.push(r.line, r.stamp, r.position, r.input)?;
            each(r, &o);
            estimates.push((o.estimate, o.restarted));
        }
        if let Some(judgement) = pipe.take_model_check() {
            judging = Some(scope.spawn(move || judgement.verdict()));
        }
        last = chunk.rows.last().map(|r| r.stamp).or(last);
        let job = Job {
            seq: sent,
            chunk,
            estimates,
            text,
        };
        if jobs.send(job).is_err() {
            break;
        }
    }
    pipe.finish();
    // (A log shorter than the check's span is judged at its end.)
    if let Some(judgement) = pipe.take_model_check() {
        pipe.add_mismatch(judgement.verdict());
    }
    if let Some(judging) = judging {
        pipe.add_mismatch(judging.join().expect("the model check does not panic"));
    }
    Ok((pipe, first, last))
}

/// A formatting thread: each job's rows appended to its text, until the jobs end.
fn format(jobs: &Mutex<mpsc::Receiver<Job>>, done: &mpsc::Sender<Job>, restart: bool) {
    loop {
        let job = jobs.lock().map(|rx| rx.recv());
        let Ok(Ok(mut job)) = job else { return };
        let (chunk, text) = (&job.chunk, &mut job.text);
        text.reserve(chunk.rows.len() * 96);
        let mut start = 0;
        for ((r, &end), (e, restarted)) in chunk.rows.iter().zip(&chunk.ends).zip(&job.estimates) {
            if end > start {
                // The texts as read are the numbers' shortest forms.
                text.extend_from_slice(&chunk.echo[start..end]);
            } else {
                text::push_row(text, r.t, r.position, r.input);
            }
            start = end;
            text::push_tail(text, e, restart.then_some(*restarted));
            text.push(b'\n');
        }
        if done.send(job).is_err() {
            return;
        }
    }
}

/// The caller's thread: the formatted chunks written in their order, until the formatters
/// end; each chunk back to the reader and its buffers to the estimator.
fn write(
    done: &mpsc::Receiver<Job>,
    free: &mpsc::Sender<Chunk>,
    spare: &mpsc::Sender<Buffers>,
    out: &mut dyn Write,
    total: u64,
    progress: &mut dyn FnMut(Progress),
) -> Result<(), FileError> {
    let mut next = 0;
    let mut waiting = BTreeMap::new();
    for job in done.iter() {
        waiting.insert(job.seq, job);
        while let Some(job) = waiting.remove(&next) {
            out.write_all(&job.text).map_err(FileError::Write)?;
            next += 1;
            progress(Progress {
                read: job.chunk.read,
                total,
            });
            // (The reader and the estimator may have ended.)
            let _ = spare.send((job.text, job.estimates));
            let _ = free.send(job.chunk);
        }
    }
    out.flush().map_err(FileError::Write)
}

#[cfg(test)]
#[path = "file_tests.rs"]
mod tests;
