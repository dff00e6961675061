//! `report.md`: the claims table, the thresholds and why, and the finite-memory observer beside
//! the paper's estimators.

use crate::paper::{Claim, Status, Summary};

pub(super) fn fmt(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if x.abs() >= 1e-2 && x.abs() < 1e4 {
        format!("{x:.4}")
    } else {
        format!("{x:.3e}")
    }
}

/// The claims table as markdown; `figure_link` turns a figure stem into the text of its cell.
pub fn claims_markdown(claims: &[Claim], figure_link: impl Fn(&str) -> String) -> String {
    let mut md = String::from(
        "| claim | check | value | threshold | result | figure |\n|---|---|---|---|---|---|\n",
    );
    for c in claims {
        for (i, k) in c.checks.iter().enumerate() {
            let (id, figs) = if i == 0 {
                (
                    format!("{}", c.id),
                    c.figures
                        .iter()
                        .map(|f| figure_link(f))
                        .collect::<Vec<_>>()
                        .join(" "),
                )
            } else {
                (String::new(), String::new())
            };
            md += &format!(
                "| {id} | {} | {} | {} | {} | {figs} |\n",
                k.what,
                fmt(k.value),
                k.threshold,
                match c.check_status(k) {
                    Status::Fail => "**FAIL**",
                    other => other.text(),
                }
            );
        }
    }
    md
}

pub(super) fn report_markdown(s: &Summary, claims: &[Claim], seconds: Option<f64>) -> String {
    let c = &s.config;
    let mut md = String::new();
    md += "# algobs: reproduction of Mamani, Becedas, Feliu-Batlle, Sira-Ramirez, *Algebraic observers to estimate unmeasured state variables of DC motors*\n\n";
    md += &format!(
        "Motor A = {}, B = {}, mu = {} (ERRATA); open loop V = 0.8 + {} phi(t), theta(0) = {}, theta'(0) = {}; {} s at step {} s (ode5); noise {} (seed {}). \
         Closed loop: Bezier move of {:.4} rad over [0, 1] s, both poles at -{} (kp = {:.4}, kv = {:.4}), Coulomb compensation with mu = {:.6} (the algebraic open-loop estimate).\n\n",
        c.a, c.b, c.mu, c.input_amplitude, c.theta0, c.omega0, c.duration, c.step, c.noise, c.seed, c.reference_amplitude, c.pole, s.control.kp, s.control.kv, s.control.compensation_mu
    );
    let passed = claims.iter().filter(|c| c.pass()).count();
    md += &format!(
        "**{passed} of {} claims hold** in this reproduction.\n\n",
        claims.len()
    );
    md += "## Claims\n\n";
    md += &claims_markdown(claims, |f| format!("[{f}]({f}.svg)"));
    md += "\n### Thresholds and why\n\n";
    for cl in claims {
        md += &format!("{}. *{}* {}\n", cl.id, cl.statement, cl.justification);
    }
    md += &beyond_markdown(s);
    if let Some(sec) = seconds {
        md += &format!("\nSimulation and analysis took {sec:.3} s.\n");
    }
    md += "\nAll numbers: `summary.json`; data: `open_loop_*.csv`, `closed_loop_*.csv`.\n";
    md
}

/// The finite-memory observer on the same experiments, next to the paper's two estimators.
pub fn beyond_markdown(s: &Summary) -> String {
    let f = &s.finite_memory;
    let o = &s.open_loop.noisy;
    let c = &s.control.noisy;
    let mut md = format!(
        "\n## Beyond the paper: the finite-memory observer (window {} s)\n\n\
         Same samples, same experiments (`finite_memory` in `summary.json`; figures fig04b and fig14b).\n\n\
         | noise 1e-3 | finite memory | paper's algebraic | backward difference |\n|---|---|---|---|\n",
        f.window
    );
    let row = |name: &str, a: f64, b: f64, c: f64| {
        format!("| {name} | {} | {} | {} |\n", fmt(a), fmt(b), fmt(c))
    };
    md += &row(
        "velocity RMS error (rad/s), open loop",
        f.noisy_velocity_rms_error,
        o.velocity_rms_error.algebraic,
        o.velocity_rms_error.backward_difference,
    );
    md += &row(
        "acceleration RMS error (rad/s^2), open loop",
        f.noisy_acceleration_rms_error,
        o.acceleration_rms_error.algebraic,
        o.acceleration_rms_error.backward_difference,
    );
    md += &row(
        "mu RMS error, open loop",
        f.noisy_mu_rms_error,
        s.friction.noisy.mu_rms_error.algebraic,
        s.friction.noisy.mu_rms_error.backward_difference,
    );
    md += &row(
        "tracking RMS error (rad), closed loop",
        f.control_noisy.tracking_rms_error,
        c.tracking_rms_error.algebraic,
        c.tracking_rms_error.backward_difference,
    );
    md += &row(
        "voltage total variation (V), closed loop",
        f.control_noisy.voltage_total_variation,
        c.voltage_total_variation.algebraic,
        c.voltage_total_variation.backward_difference,
    );
    md += &row(
        "saturated fraction, closed loop",
        f.control_noisy.saturated_fraction,
        c.saturated_fraction.algebraic,
        c.saturated_fraction.backward_difference,
    );
    md += &format!(
        "\nThe growing-window observer (all data since the start, the paper's observer made optimal) has velocity and acceleration RMS errors {} and {} on the same samples.\n",
        fmt(f.growing_window_noisy_velocity_rms_error),
        fmt(f.growing_window_noisy_acceleration_rms_error)
    );
    md += &format!(
        "\nThe finite-memory velocity RMS error is {:.2} times its Cramer-Rao bound ({}); without noise its velocity error after the first window is {}.\n",
        f.noisy_velocity_rms_error / f.noisy_velocity_bound,
        fmt(f.noisy_velocity_bound),
        fmt(f.noiseless_velocity_max_abs_error)
    );
    md
}
