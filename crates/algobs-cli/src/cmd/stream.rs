//! `algobs stream`: line-by-line estimation, CSV on stdin, the columns of `estimate` on stdout.

use super::{model_warning, warn};
use crate::args::StreamArgs;
use algobs_io::read::source;
use algobs_io::run::SpecError;
use algobs_io::stream::{Stream, StreamError};
use algobs_io::two_sided;
use anyhow::{bail, Context, Result};
use std::io::{BufRead, Write};
use std::path::Path;

/// The warning of the model check, once its verdict is known.
fn mismatch(stream: &mut Stream) -> Option<String> {
    let (m, span) = stream.pipeline().take_mismatch()?;
    Some(model_warning(m, span, false))
}

/// The bad lines reported one by one; the rest are counted.
const SHOWN: u64 = 20;

/// Run the command.
pub fn run(args: &StreamArgs) -> Result<()> {
    if args.estimator.auto_window() {
        bail!("--window auto chooses the window from a whole log: `algobs estimate --window auto --input LOG` says which (on a log of the motor); give it to stream as --window SECONDS");
    }
    let mut prep = args.columns.prep()?;
    let mut options = args
        .estimator
        .options(args.columns.input_model.model(), None)
        .map_err(|e| match e.downcast_ref::<SpecError>() {
            // (stream cannot identify: it has only the rows seen so far.)
            Some(SpecError::NoModel) => anyhow::anyhow!(
                "give the model with --a and --b: `algobs identify --input LOG` on a log of the motor gives them"
            ),
            _ => e,
        })?;
    if args.offline.two_sided {
        two_sided::check(&options).map_err(anyhow::Error::msg)?;
    }
    if args.offline.std {
        two_sided::check_std(args.offline.noise, args.offline.two_sided)
            .map_err(anyhow::Error::msg)?;
    }
    options.bounds = args.offline.std && !args.offline.two_sided;
    if let Some(h) = args.step {
        prep.step = Some(h);
        prep.check_step()?;
    }
    let mut stream = Stream::new(args.columns.columns(), options, prep);
    stream.check_model();
    if args.offline.two_sided {
        stream.set_two_sided().map_err(|e| anyhow::anyhow!("{e}"))?;
    }
    if args.offline.std {
        stream.set_std(args.offline.noise);
    }
    // (gzip-compressed text is read decompressed.)
    let src = source::open(Path::new(source::STDIN))?;
    let whole = match src.format {
        source::Format::Csv => None,
        source::Format::Mat => Some("a MAT-file"),
        source::Format::Mcap => Some("an MCAP file"),
        source::Format::Wpilog => Some("a WPILib DataLog"),
        source::Format::Parquet => Some("a Parquet file"),
    };
    if let Some(what) = whole {
        bail!("stdin holds {what}: stream reads CSV text line by line; give the file to `algobs estimate --input FILE` (which reads it whole) instead");
    }
    let mut udp = args.udp.as_deref().map(super::udp::Udp::new).transpose()?;
    let mut emit =
        |out: &mut std::io::StdoutLock, header: &str, rows: &str| -> std::io::Result<()> {
            writeln!(out, "{rows}")?;
            if let Some(u) = udp.as_mut() {
                u.send(header, rows);
            }
            Ok(())
        };
    let mut header = String::new();
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let mut header_written = false;
    let mut skipped = 0u64;
    let mut input = std::io::BufReader::with_capacity(1 << 16, src.reader);
    let mut line = Vec::new();
    loop {
        line.clear();
        if input
            .read_until(b'\n', &mut line)
            .context("reading stdin")?
            == 0
        {
            break;
        }
        // Bytes, not text: a line that is not UTF-8 is that line's error.
        let pushed = stream.push_bytes(&line);
        warn(stream.pipeline().take_warnings());
        warn(mismatch(&mut stream));
        match pushed {
            Ok(Some(row)) => emit(&mut out, &header, &row)?,
            Ok(None) => {
                if !header_written {
                    header = stream.header();
                    writeln!(out, "{header}")?;
                    header_written = true;
                }
            }
            Err(e @ StreamError::BadLine { .. }) if !args.strict => {
                if skipped < SHOWN {
                    warn([format!("{e} (skipped)")]);
                }
                skipped += 1;
            }
            Err(e) => {
                // The rows that wait for their two-sided estimates come out first, as the end
                // of their segment (as the rows before the error do without --two-sided).
                if let Ok(Some(rows)) = stream.finish() {
                    emit(&mut out, &header, &rows)?;
                    out.flush()?;
                }
                return Err(e.into());
            }
        }
        out.flush()?;
    }
    // The rows still waiting for their two-sided estimates.
    if let Some(rows) = stream.finish()? {
        emit(&mut out, &header, &rows)?;
        out.flush()?;
    }
    stream.pipeline().finish();
    warn(mismatch(&mut stream));
    if skipped > 0 {
        let shown = if skipped > SHOWN {
            format!(" (the first {SHOWN} shown above)")
        } else {
            String::new()
        };
        warn([format!("{skipped} bad line(s) skipped{shown}")]);
    }
    warn(stream.pipeline().preprocessor().restart_summary());
    warn(stream.missing_summary());
    Ok(())
}
