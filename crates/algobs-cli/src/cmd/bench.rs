//! `algobs bench`: batch throughput of every estimator.

use anyhow::{bail, Result};

/// Run the command.
pub fn run(samples: usize, json: bool) -> Result<()> {
    if samples < 1000 {
        bail!("--samples {samples}: use at least 1000");
    }
    let rows = algobs_lab::bench::run(samples, 5);
    if json {
        println!("{}", serde_json::to_string_pretty(&rows)?);
    } else {
        println!(
            "{:58} {:>14} {:>10}",
            "estimator (batch, one core, f64)", "samples/s", "ns/sample"
        );
        for r in &rows {
            println!(
                "{:58} {:>14.4e} {:>10.2}",
                r.name, r.samples_per_second, r.ns_per_sample
            );
        }
    }
    Ok(())
}
