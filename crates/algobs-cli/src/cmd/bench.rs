//! `algobs bench`: batch throughput of every estimator.

use algobs_lab::bench::{bytes, BenchError, MAX_SAMPLES};
use anyhow::{bail, Result};
use std::fmt::Write as _;

/// Run the command.
pub fn run(samples: usize, json: bool) -> Result<()> {
    if samples < 1000 {
        bail!("--samples {samples}: use at least 1000");
    }
    let rows = match algobs_lab::bench::run(samples, 5) {
        Ok(rows) => rows,
        Err(BenchError::TooMany { samples, max }) => bail!(
            "--samples {samples}: at most {max} samples (the log and its outputs take {} a sample: {} for this many, {} at the limit)",
            in_bytes(bytes(1)),
            in_bytes(bytes(samples)),
            in_bytes(bytes(max)),
        ),
        Err(BenchError::OutOfMemory { samples }) => bail!(
            "--samples {samples}: out of memory ({} needed); use fewer (at most {MAX_SAMPLES})",
            in_bytes(bytes(samples)),
        ),
    };
    let mut text = String::new();
    if json {
        writeln!(text, "{}", serde_json::to_string_pretty(&rows)?)?;
    } else {
        writeln!(
            text,
            "{:58} {:>14} {:>10}",
            "estimator (batch, one core, f64)", "samples/s", "ns/sample"
        )?;
        for r in &rows {
            writeln!(
                text,
                "{:58} {:>14.4e} {:>10.2}",
                r.name, r.samples_per_second, r.ns_per_sample
            )?;
        }
    }
    super::print(&text)
}

/// A number of bytes in words: `64 bytes`, `640 MB`, `274.9 GB`, `1.18e12 GB`.
fn in_bytes(bytes: u128) -> String {
    let b = bytes as f64;
    if bytes < 1000 {
        format!("{bytes} bytes")
    } else if b < 1e9 {
        format!("{:.0} MB", b / 1e6)
    } else if b < 1e13 {
        format!("{:.1} GB", b / 1e9)
    } else {
        format!("{:.2e} GB", b / 1e9)
    }
}
