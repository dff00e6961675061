//! `report.md`: the claims table, the thresholds and why, and the finite-memory observer beside
//! the paper's estimators.

use super::Shown;
use crate::paper::{Claim, Status, Summary, NOT_EVALUATED};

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
                    other => other.cell(),
                }
            );
            if c.check_status(k) == Status::Fail {
                if let Some(why) = &c.explanation {
                    md += &format!("|  | **Why it fails:** {why} |  |  |  |  |\n");
                }
            }
        }
    }
    md
}

/// The settings where the paper is silent, as this run made them (one line each).
pub fn open_choices(s: &Summary) -> Vec<String> {
    let c = &s.config;
    let k = &s.control;
    vec![
        format!("open-loop input amplitude Vbar = {} V in V = 0.8 + Vbar φ(t) (the paper gives no value);", c.input_amplitude),
        format!(
            "closed loop: a rest-to-rest Bézier move of {:.4} rad (a quarter turn) over [0, 1] s from rest, {} s in all, both poles at −a with a = {} rad/s (kp = a²/A = {:.4}, kv = (2a − B)/A = {:.4}): with a = 80 on the paper's motor the backward-difference PD's voltage reaches the ±10 V limits under noise (Fig. 14a), as the paper shows; with a = 40 it does not;",
            c.reference_amplitude, c.duration, c.pole, k.kp, k.kv
        ),
        format!("Coulomb compensation V_c = +(μ/A) sign(θ̇ₑ) (ERRATA's sign; sign(V_pd) below 0.05 rad/s), with μ = {:.4} the algebraic open-loop estimate ('the previous estimation');", k.compensation_mu),
        format!("the algebraic observer reports nothing for its first {} s (the division by t³); until then the loop uses θ̇ₑ = 0;", c.startup),
        "the voltage computed at t_k is held over [t_k, t_k+1), and the observer in the loop is told so (a zero-order-hold input model);".into(),
        format!("the motor is simulated by Dormand-Prince (ode5) at the sampling step {} s; noise is Gaussian on the position, seed {}.", c.step, c.seed),
    ]
}

/// The claims' verdict in one sentence.
pub fn verdict(s: &Summary, claims: &[Claim]) -> String {
    if s.config.is_paper() {
        let passed = claims.iter().filter(|c| c.pass()).count();
        format!(
            "{passed} of {} claims hold in this reproduction.",
            claims.len()
        )
    } else {
        format!(
            "This run is not the paper's configuration ({} differ): every number is shown, but the claims are {NOT_EVALUATED}.",
            s.config.differs_from_paper().join(", ")
        )
    }
}

/// One line of the configuration.
pub fn configuration(s: &Summary) -> String {
    let c = &s.config;
    format!(
        "Motor A = {}, B = {}, μ = {}; open loop V = 0.8 + {} φ(t), θ(0) = {}, θ̇(0) = {}; {} s at {} Hz (step {} s, ode5); position noise σ = {} rad (seed {}). \
         Closed loop: Bézier move of {:.4} rad over [0, 1] s, both poles at −{} (kp = {:.4}, kv = {:.4}), Coulomb compensation with μ = {:.4} (the algebraic open-loop estimate).",
        c.a, c.b, c.mu, c.input_amplitude, c.theta0, c.omega0, c.duration, c.rate(), c.step, c.noise, c.seed, c.reference_amplitude, c.pole, s.control.kp, s.control.kv, s.control.compensation_mu
    )
}

pub(super) fn report_markdown(
    s: &Summary,
    claims: &[Claim],
    figs: &[Shown],
    seconds: Option<f64>,
) -> String {
    let mut md = String::new();
    md += "# Algebraic observers for DC motors: the paper's experiments, reproduced\n\n";
    md += "Mamani, Becedas, Feliu-Batlle, Sira-Ramirez, *Algebraic observers to estimate unmeasured state variables of DC motors*, simulated and checked by algobs.\n\n";
    md += &format!("{}\n\n**{}**\n\n", configuration(s), verdict(s, claims));
    md += "## Claims\n\n";
    let label = |stem: &str| {
        figs.iter()
            .find(|f| f.name == stem)
            .map_or(stem.to_string(), |f| {
                format!(
                    "[{}](#{})",
                    f.label,
                    f.label.to_lowercase().replace('.', "").replace(' ', "-")
                )
            })
    };
    md += &claims_markdown(claims, label);
    md += "\n### The claims, their thresholds and why\n\n";
    for cl in claims {
        md += &format!("{}. *{}* {}\n", cl.id, cl.statement, cl.justification);
    }
    md += "\n## Choices the paper left open\n\n";
    for line in open_choices(s) {
        md += &format!("- {line}\n");
    }
    md += "\n## The paper's figures\n\n";
    let ext = if crate::plot::PNG { "png" } else { "svg" };
    let figure = |f: &Shown| {
        format!(
            "### {}\n\n![{}]({}.{ext})\n\n**{}.** {}\n\n",
            f.label, f.label, f.name, f.label, f.caption
        )
    };
    for f in figs.iter().filter(|f| !f.beyond) {
        md += &figure(f);
    }
    md += &beyond_markdown(s);
    md += "\n";
    for f in figs.iter().filter(|f| f.beyond) {
        md += &figure(f);
    }
    if let Some(sec) = seconds {
        md += &format!("{} ", duration(sec));
    }
    md += "All numbers: `summary.json`; data: `open_loop_*.csv`, `closed_loop_*.csv`; every figure as SVG and PNG beside this file.\n";
    md
}

/// The footer's sentence on the run's duration, `sec` as `algobs paper` prints it.
pub(super) fn duration(sec: f64) -> String {
    format!("The run took {sec:.2} s, from the start of `algobs paper` to the writing of this report: the simulations, the analysis, the data files and the figures (the command prints the same number).")
}

/// The finite-memory observer on the same experiments, next to the paper's two estimators.
pub fn beyond_markdown(s: &Summary) -> String {
    let f = &s.finite_memory;
    let o = &s.open_loop.noisy;
    let c = &s.control.noisy;
    let mut md = format!(
        "\n## Beyond the paper: the finite-memory observer (window {} s)\n\n\
         Same samples, same experiments (`finite_memory` in `summary.json`; Figs. B1 and B2).\n\n\
         | position noise σ = {} rad | finite memory | paper's algebraic | backward difference |\n|---|---|---|---|\n",
        f.window,
        crate::paper::num(s.config.noise)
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
        "acceleration RMS error (rad/s²), open loop",
        f.noisy_acceleration_rms_error,
        o.acceleration_rms_error.algebraic,
        o.acceleration_rms_error.backward_difference,
    );
    md += &row(
        "μ RMS error (rad/s²), open loop",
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
        "\nThe growing-window observer (all data since the start, the paper's observer made optimal) has velocity and acceleration RMS errors {} rad/s and {} rad/s² on the same samples.\n",
        fmt(f.growing_window_noisy_velocity_rms_error),
        fmt(f.growing_window_noisy_acceleration_rms_error)
    );
    md += &format!(
        "\nThe finite-memory velocity RMS error is {:.2} times its Cramér-Rao bound ({} rad/s); without noise its velocity error after the first window is {} rad/s.\n",
        f.noisy_velocity_rms_error / f.noisy_velocity_bound,
        fmt(f.noisy_velocity_bound),
        fmt(f.noiseless_velocity_max_abs_error)
    );
    md
}
