//! `algobs compare`: every estimator on several scenarios and noise levels.

use anyhow::Result;
use std::path::Path;
use std::time::Instant;

/// Run the command.
pub fn run(out: &Path) -> Result<()> {
    let start = Instant::now();
    let bar = indicatif::ProgressBar::new_spinner();
    let c = algobs_lab::compare::run(|s| bar.set_message(format!("comparing: {s}")));
    bar.finish_and_clear();
    let md = format!(
        "# algobs compare\n\nThe paper's motor at 1 kHz; errors from 0.25 s on. See `crates/algobs-lab/src/compare/` for the scenarios (`mod.rs`) and the tuning (`lineup.rs`).\n{}",
        algobs_lab::compare::markdown(&c.rows)
    );
    algobs_lab::output::write_bytes(&out.join("compare.md"), md.as_bytes())?;
    algobs_lab::output::write_bytes(
        &out.join("compare.json"),
        serde_json::to_string_pretty(&c.rows)?.as_bytes(),
    )?;
    for f in &c.figures {
        f.write(out, true)?;
    }
    super::print(&format!(
        "{md}\nOutputs in {} ({:.1} s).\n",
        out.display(),
        start.elapsed().as_secs_f64()
    ))
}
