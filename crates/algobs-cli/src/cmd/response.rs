//! `algobs response`: the finite-memory observer's frequency response
//! (`algobs_lab::response`, where the derivation is).

use anyhow::{bail, Context, Result};
use clap::Args;
use std::path::PathBuf;

#[derive(Args)]
pub struct ResponseArgs {
    /// Window of the finite-memory observer (s); default 0.1 (estimate's).
    #[arg(long, conflicts_with = "bandwidth")]
    pub window: Option<f64>,
    /// The window given by its bandwidth: the -3 dB frequency (Hz) of the disturbance
    /// estimate's response to a sinusoidal disturbance (continuous-time limit; see
    /// `crates/algobs-lab/src/response.rs`).
    #[arg(long, value_name = "HZ")]
    pub bandwidth: Option<f64>,
    /// Viscous coefficient B (1/s) of the model (A does not enter); default the paper's.
    #[arg(long, default_value_t = algobs::MotorParams::PAPER.b())]
    pub b: f64,
    /// Sampling rate (Hz) of the uniform grid.
    #[arg(long, default_value_t = 1000.0)]
    pub rate: f64,
    /// Also draw the response into this figure: SVG, or PNG when the name ends in .png.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    /// Print JSON instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// Run the command.
pub fn run(args: &ResponseArgs) -> Result<()> {
    use algobs_lab::response;
    if !(args.rate.is_finite() && args.rate > 0.0) {
        bail!("--rate {} must be a number of Hz > 0", args.rate);
    }
    if !(args.b.is_finite() && args.b >= 0.0) {
        bail!("--b {} must be finite and >= 0", args.b);
    }
    let window = match (args.window, args.bandwidth) {
        (Some(w), _) => w,
        (None, Some(hz)) => response::window_for_bandwidth(args.b, hz)
            .with_context(|| format!("--bandwidth {hz} must be a number of Hz > 0"))?,
        (None, None) => 0.1,
    };
    if !(window.is_finite() && window > 0.0) {
        bail!("--window {window} must be a number of seconds > 0");
    }
    let png = match args.plot.as_ref().map(|p| {
        (
            p,
            p.extension()
                .and_then(|e| e.to_str())
                .unwrap_or("")
                .to_ascii_lowercase(),
        )
    }) {
        Some((_, e)) if e == "svg" => false,
        Some((_, e)) if e == "png" => true,
        Some((p, _)) => bail!(
            "--plot {}: the figure's format comes from its extension: name it .svg or .png",
            p.display()
        ),
        None => false,
    };
    let r = response::response(
        args.b,
        window,
        args.rate,
        &response::default_frequencies(args.rate),
    )
    .with_context(|| format!("--window {window} s at --rate {} Hz", args.rate))?;
    if let Some(p) = &args.plot {
        let svg = response::figure(&r)?.to_svg()?;
        if png {
            let bytes = algobs_lab::plot::svg_to_png(&svg).map_err(anyhow::Error::msg)?;
            algobs_lab::output::write_bytes(p, &bytes)?;
        } else {
            algobs_lab::output::write_bytes(p, svg.as_bytes())?;
        }
    }
    let mut text = if args.json {
        serde_json::to_string_pretty(&r)? + "\n"
    } else {
        response::table(&r)
    };
    if let (Some(hz), false) = (args.bandwidth, args.json) {
        text = format!("--bandwidth {hz} Hz: window {window:.6} s\n{text}");
    }
    super::print(&text)
}
