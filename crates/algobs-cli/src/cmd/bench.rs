//! `algobs bench`: batch throughput of every estimator.

use anyhow::{bail, Result};
use std::fmt::Write as _;

/// Run the command.
pub fn run(samples: usize, json: bool) -> Result<()> {
    if samples < 1000 {
        bail!("--samples {samples}: use at least 1000");
    }
    let rows = algobs_lab::bench::run(samples, 5);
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
