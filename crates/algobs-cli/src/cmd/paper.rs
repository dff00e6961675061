//! `algobs paper`: the paper's experiments, their report and figures.

use algobs_lab::paper::{self, PaperConfig};
use algobs_lab::report;
use anyhow::{Context, Result};
use std::path::Path;
use std::time::Instant;

/// Run the command.
pub fn run(out: &Path, seed: u64) -> Result<()> {
    let start = Instant::now();
    let cfg = PaperConfig {
        seed,
        ..PaperConfig::default()
    };
    let bar = indicatif::ProgressBar::new_spinner();
    let results = paper::run(&cfg, |stage| {
        bar.set_message(format!("simulating: {stage}"))
    })?;
    let (summary, claims) = report::write_paper(
        &results,
        out,
        Some(start.elapsed().as_secs_f64()),
        |stage| bar.set_message(format!("writing {stage}")),
    )
    .with_context(|| format!("writing the outputs into {}", out.display()))?;
    bar.finish_and_clear();
    let n = &summary.open_loop.noiseless;
    let y = &summary.open_loop.noisy;
    println!(
        "Open loop, no noise: velocity error {:.2e} rad/s (after 0.5 s: {:.2e}), acceleration error {:.2e} rad/s^2 (after 0.5 s: {:.2e})",
        n.velocity_max_abs_error, n.velocity_max_abs_error_after_0_5s, n.acceleration_max_abs_error, n.acceleration_max_abs_error_after_0_5s
    );
    println!(
        "Open loop, noise {}: velocity RMS {:.3e} (backward difference {:.3e}), acceleration RMS {:.3e} (backward difference {:.3e})",
        cfg.noise, y.velocity_rms_error.algebraic, y.velocity_rms_error.backward_difference, y.acceleration_rms_error.algebraic, y.acceleration_rms_error.backward_difference
    );
    println!("\n{}", report::claims_markdown(&claims, |f| f.to_string()));
    let passed = claims.iter().filter(|c| c.pass()).count();
    println!(
        "{passed} of {} claims hold. Outputs in {} ({:.2} s).",
        claims.len(),
        out.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
