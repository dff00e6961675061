//! `algobs paper`: the paper's experiments, their report and figures, on the paper's motor or
//! on the user's.

use algobs_lab::paper::{self, PaperConfig, NOT_EVALUATED};
use algobs_lab::report;
use anyhow::{bail, Context, Result};
use clap::Args;
use std::path::PathBuf;
use std::time::Instant;

/// The options of `algobs paper` (defaults: the paper's configuration).
#[derive(Args, Debug)]
pub struct PaperArgs {
    /// Output directory.
    #[arg(long, default_value = "out/paper")]
    pub out: PathBuf,
    /// Motor gain A in theta'' + B theta' + Gamma = A V (rad/s^2 per V).
    #[arg(long, allow_negative_numbers = true, default_value_t = PaperConfig::default().a)]
    pub a: f64,
    /// Motor viscous coefficient B (1/s).
    #[arg(long, allow_negative_numbers = true, default_value_t = PaperConfig::default().b)]
    pub b: f64,
    /// Coulomb friction coefficient mu (rad/s^2).
    #[arg(long, allow_negative_numbers = true, default_value_t = PaperConfig::default().mu)]
    pub mu: f64,
    /// Standard deviation of the position noise of the noisy runs (rad).
    #[arg(long, allow_negative_numbers = true, default_value_t = PaperConfig::default().noise)]
    pub noise: f64,
    /// Sampling (and integration) rate (Hz), 100 to 100000.
    #[arg(long, allow_negative_numbers = true, default_value_t = PaperConfig::default().rate())]
    pub rate: f64,
    /// Closed loop: both poles at -P (1/s).
    #[arg(long, allow_negative_numbers = true, default_value_t = PaperConfig::default().pole)]
    pub pole: f64,
    /// Noise seed of the noisy runs.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

impl PaperArgs {
    /// The configuration these options describe, checked.
    pub fn config(&self) -> Result<PaperConfig> {
        let finite = |name: &str, v: f64| -> Result<()> {
            if !v.is_finite() {
                bail!("--{name} must be a finite number, got {v}");
            }
            Ok(())
        };
        for (name, v) in [
            ("a", self.a),
            ("b", self.b),
            ("mu", self.mu),
            ("noise", self.noise),
            ("rate", self.rate),
            ("pole", self.pole),
        ] {
            finite(name, v)?;
        }
        if self.noise < 0.0 {
            bail!(
                "--noise is a standard deviation: it must be >= 0, got {}",
                self.noise
            );
        }
        if !(100.0..=1e5).contains(&self.rate) {
            bail!(
                "--rate must be between 100 and 100000 Hz (the observers start after 0.05 s and the finite-memory window is 0.1 s), got {}",
                self.rate
            );
        }
        if self.pole <= 0.0 {
            bail!(
                "--pole P places both closed-loop poles at -P: P must be > 0, got {}",
                self.pole
            );
        }
        let cfg = PaperConfig {
            a: self.a,
            b: self.b,
            mu: self.mu,
            noise: self.noise,
            step: 1.0 / self.rate,
            pole: self.pole,
            seed: self.seed,
            ..PaperConfig::default()
        };
        check(cfg)
    }
}

fn check(cfg: PaperConfig) -> Result<PaperConfig> {
    cfg.params()
        .map_err(|e| anyhow::anyhow!("the motor (--a, --b, --mu): {e}"))?;
    Ok(cfg)
}

/// Run the command.
pub fn run(args: &PaperArgs) -> Result<()> {
    let start = Instant::now();
    let cfg = args.config()?;
    let out = &args.out;
    let bar = indicatif::ProgressBar::new_spinner();
    let results = paper::run(&cfg, |stage| {
        bar.set_message(format!("simulating: {stage}"))
    })?;
    let (summary, claims, seconds) = report::write_paper(&results, out, Some(start), |stage| {
        bar.set_message(format!("writing {stage}"))
    })
    .with_context(|| format!("writing the outputs into {}", out.display()))?;
    bar.finish_and_clear();
    let n = &summary.open_loop.noiseless;
    let y = &summary.open_loop.noisy;
    println!(
        "Motor A = {}, B = {}, mu = {}; {} Hz; noise {}; poles at -{}; seed {}",
        cfg.a,
        cfg.b,
        cfg.mu,
        cfg.rate(),
        cfg.noise,
        cfg.pole,
        cfg.seed
    );
    println!(
        "Open loop, no noise: velocity error {:.2e} rad/s (after 0.5 s: {:.2e}), acceleration error {:.2e} rad/s^2 (after 0.5 s: {:.2e})",
        n.velocity_max_abs_error, n.velocity_max_abs_error_after_0_5s, n.acceleration_max_abs_error, n.acceleration_max_abs_error_after_0_5s
    );
    println!(
        "Open loop, noise {}: velocity RMS {:.3e} (backward difference {:.3e}), acceleration RMS {:.3e} (backward difference {:.3e})",
        cfg.noise, y.velocity_rms_error.algebraic, y.velocity_rms_error.backward_difference, y.acceleration_rms_error.algebraic, y.acceleration_rms_error.backward_difference
    );
    println!("\n{}", report::claims_markdown(&claims, |f| f.to_string()));
    let verdict = if cfg.is_paper() {
        let passed = claims.iter().filter(|c| c.pass()).count();
        format!("{passed} of {} claims hold.", claims.len())
    } else {
        format!(
            "Claims {NOT_EVALUATED}: this run differs in {}.",
            cfg.differs_from_paper().join(", ")
        )
    };
    // The duration the report states: from the start to the writing of the report.
    println!(
        "{verdict} Outputs in {} ({:.2} s).",
        out.display(),
        seconds.unwrap_or_else(|| start.elapsed().as_secs_f64())
    );
    Ok(())
}
