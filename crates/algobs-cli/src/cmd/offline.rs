//! `algobs compare --scenario offline`: `estimate --two-sided` against the Kalman smoother and
//! filter on the same model (`algobs_lab::compare::offline`).

use anyhow::Result;
use std::path::Path;
use std::time::Instant;

/// Run the scenario: print the table, write `compare_offline.md`, `.json` and the figure
/// (`.svg`, `.png`) into `out`.
pub fn run(out: &Path) -> Result<()> {
    use algobs_lab::compare::offline;
    let start = Instant::now();
    let bar = indicatif::ProgressBar::new_spinner();
    let rows = offline::run(|s| bar.set_message(format!("comparing: {s}")));
    bar.finish_and_clear();
    let md = format!(
        "# algobs compare --scenario offline\n\n`estimate --two-sided` against the Rauch-Tung-Striebel smoother of the Kalman filter (the true A and B, the true noise, no Coulomb term: the friction in its disturbance, a random walk of intensity q tuned on the truth; algobs is given --mu on the reversals log), the filter itself and algobs' causal observer. Velocity RMS error (rad/s) from {} s on. See `crates/algobs-lab/src/compare/offline.rs`; the model-free offline differentiators (PyNumDiff, scipy) are in `scripts/compare_pynumdiff.sh`.\n{}",
        offline::FROM,
        offline::markdown(&rows)
    );
    algobs_lab::output::write_bytes(&out.join("compare_offline.md"), md.as_bytes())?;
    algobs_lab::output::write_bytes(
        &out.join("compare_offline.json"),
        serde_json::to_string_pretty(&rows)?.as_bytes(),
    )?;
    offline::figure(&rows).write(out, algobs_lab::plot::PNG)?;
    super::print(&format!(
        "{md}\nOutputs in {} ({:.1} s).\n",
        out.display(),
        start.elapsed().as_secs_f64()
    ))
}
