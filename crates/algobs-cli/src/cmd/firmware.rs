//! `algobs compare --scenario firmware`: the firmware velocity estimators (ODrive, moteus,
//! SimpleFOC) against the finite-memory observer on a quantized 8 kHz log with a load step
//! (`algobs_lab::compare::firmware`).

use anyhow::Result;
use std::path::Path;
use std::time::Instant;

/// Run the scenario: print the table, write `compare_firmware.md`, `.json` and the figure
/// (`.svg`, `.png`) into `out`.
pub fn run(out: &Path) -> Result<()> {
    use algobs_lab::compare::firmware;
    let start = Instant::now();
    let bar = indicatif::ProgressBar::new_spinner();
    let rows = firmware::run(|s| bar.set_message(format!("comparing: {s}")));
    bar.finish_and_clear();
    let md = format!(
        "# algobs compare --scenario firmware\n\nThe paper's motor (A 61.14, B 15.14, mu 2) from rest, 8 kHz, 8192 counts per revolution, input 0.9 sin(2 pi 0.5 t) then (from 4 s) 0.045 + 0.03 sin(2 pi 0.25 t), a 6 rad/s^2 load torque on [2.5, 3.2) s. Velocity RMS error (rad/s) per phase: reversals [0.3, 4) s without [2.5, 2.7) and [3.2, 3.4); [2.5, 2.7); creep [4.3, 8]. Truth-tuned: the grid setting of least geometric mean of the three. See `crates/algobs-lab/src/compare/firmware.rs`.\n\n{}",
        firmware::markdown(&rows)
    );
    algobs_lab::output::write_bytes(&out.join("compare_firmware.md"), md.as_bytes())?;
    algobs_lab::output::write_bytes(
        &out.join("compare_firmware.json"),
        serde_json::to_string_pretty(&rows)?.as_bytes(),
    )?;
    firmware::figure().write(out, algobs_lab::plot::PNG)?;
    super::print(&format!(
        "{md}\nOutputs in {} ({:.1} s).\n",
        out.display(),
        start.elapsed().as_secs_f64()
    ))
}
