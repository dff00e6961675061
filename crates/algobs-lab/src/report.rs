//! The `paper` command's outputs: data as CSV, figures, `summary.json`, `report.md` and a
//! self-contained `report.html`.

use crate::output::{number, write_atomically, write_bytes, WriteError};
use crate::paper::{claims, figures, Claim, OpenLoopRun, PaperResults, Summary, PNG_FIGURES};
use crate::plot::PlotError;
use crate::simulate::ClosedLoopRun;
use std::path::Path;

/// Why the outputs could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A file could not be written.
    #[error(transparent)]
    Write(#[from] WriteError),
    /// A figure could not be drawn.
    #[error(transparent)]
    Plot(#[from] PlotError),
}

fn csv_file(
    path: &Path,
    header: &str,
    rows: impl Iterator<Item = Vec<f64>>,
) -> Result<(), WriteError> {
    write_atomically(path, |w: &mut dyn std::io::Write| {
        let e = |source| WriteError {
            path: path.to_path_buf(),
            source,
        };
        writeln!(w, "{header}").map_err(e)?;
        for row in rows {
            let line: Vec<String> = row
                .iter()
                .map(|&x| {
                    if x.is_finite() {
                        number(x)
                    } else {
                        String::new()
                    }
                })
                .collect();
            writeln!(w, "{}", line.join(",")).map_err(e)?;
        }
        Ok(())
    })
}

fn or_nan(ready: bool, x: f64) -> f64 {
    if ready {
        x
    } else {
        f64::NAN
    }
}

fn open_loop_csv(path: &Path, r: &OpenLoopRun) -> Result<(), WriteError> {
    let tr = &r.trajectory;
    csv_file(
        path,
        "t,input,theta,omega,alpha,measured,velocity_algebraic,acceleration_algebraic,velocity_backward_difference,acceleration_backward_difference,mu_algebraic,mu_backward_difference",
        (0..tr.t.len()).map(|k| {
            let (a, b) = (r.algebraic[k], r.backward[k]);
            let mu = |c: Option<algobs::CoulombEstimate>| c.map_or(f64::NAN, |c| c.disturbance);
            vec![
                tr.t[k],
                tr.input[k],
                tr.theta[k],
                tr.omega[k],
                tr.alpha[k],
                tr.measured[k],
                or_nan(a.ready, a.velocity),
                or_nan(a.ready, a.acceleration),
                or_nan(b.ready, b.velocity),
                or_nan(b.ready, b.acceleration),
                mu(r.coulomb_algebraic[k]),
                mu(r.coulomb_backward[k]),
            ]
        }),
    )
}

fn closed_loop_csv(path: &Path, runs: [&ClosedLoopRun; 2]) -> Result<(), WriteError> {
    let t = &runs[0].trajectory.t;
    csv_file(
        path,
        "t,reference,theta_algebraic,measured_algebraic,velocity_estimate_algebraic,voltage_algebraic,theta_backward_difference,measured_backward_difference,velocity_estimate_backward_difference,voltage_backward_difference",
        (0..t.len()).map(|k| {
            let mut row = vec![t[k], runs[0].reference[k]];
            for r in runs {
                let e = r.estimates[k];
                row.extend([r.trajectory.theta[k], r.trajectory.measured[k], or_nan(e.ready, e.velocity), r.command[k]]);
            }
            row
        }),
    )
}

fn fmt(x: f64) -> String {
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
                if k.pass { "pass" } else { "**FAIL**" }
            );
        }
    }
    md
}

fn report_markdown(s: &Summary, claims: &[Claim], seconds: Option<f64>) -> String {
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

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn report_html(s: &Summary, claims: &[Claim], svgs: &[(String, String)]) -> String {
    let mut h = String::from("<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>algobs paper report</title><style>body{font-family:sans-serif;max-width:1000px;margin:auto}table{border-collapse:collapse}td,th{border:1px solid #999;padding:3px 6px}.fail{color:#b00;font-weight:bold}.pass{color:#070}svg{max-width:100%;height:auto}</style></head><body>");
    h += "<h1>algobs: reproduction of <i>Algebraic observers to estimate unmeasured state variables of DC motors</i></h1>";
    let passed = claims.iter().filter(|c| c.pass()).count();
    h += &format!(
        "<p>Motor A = {}, B = {}, mu = {}; noise {}; closed-loop pole {} and move {:.4} rad. <b>{passed} of {} claims hold.</b></p>",
        s.config.a,
        s.config.b,
        s.config.mu,
        s.config.noise,
        s.config.pole,
        s.config.reference_amplitude,
        claims.len()
    );
    h += "<table><tr><th>claim</th><th>check</th><th>value</th><th>threshold</th><th>result</th><th>figure</th></tr>";
    for c in claims {
        for (i, k) in c.checks.iter().enumerate() {
            let (id, figs) = if i == 0 {
                (
                    format!(
                        "<td rowspan=\"{}\" title=\"{}\">{}</td>",
                        c.checks.len(),
                        html_escape(c.statement),
                        c.id
                    ),
                    format!(
                        "<td rowspan=\"{}\">{}</td>",
                        c.checks.len(),
                        c.figures
                            .iter()
                            .map(|f| format!("<a href=\"#{f}\">{f}</a>"))
                            .collect::<Vec<_>>()
                            .join("<br>")
                    ),
                )
            } else {
                (String::new(), String::new())
            };
            let (cls, res) = if k.pass {
                ("pass", "pass")
            } else {
                ("fail", "FAIL")
            };
            h += &format!("<tr>{id}<td>{}</td><td>{}</td><td>{}</td><td class=\"{cls}\">{res}</td>{figs}</tr>", html_escape(&k.what), fmt(k.value), html_escape(&k.threshold));
        }
    }
    h += "</table><h2>Claims and thresholds</h2><ol>";
    for c in claims {
        h += &format!(
            "<li><i>{}</i> {}</li>",
            html_escape(c.statement),
            html_escape(c.justification)
        );
    }
    h += "</ol>";
    // The markdown table of the finite-memory section, as HTML.
    let beyond = beyond_markdown(s);
    h += "<h2>Beyond the paper: the finite-memory observer</h2><table>";
    for line in beyond
        .lines()
        .filter(|l| l.starts_with('|') && !l.starts_with("|---"))
    {
        let cells: Vec<&str> = line.trim_matches('|').split('|').map(str::trim).collect();
        h += &format!(
            "<tr>{}</tr>",
            cells
                .iter()
                .map(|c| format!("<td>{}</td>", html_escape(c)))
                .collect::<String>()
        );
    }
    h += "</table>";
    if let Some(last) = beyond.lines().rev().find(|l| !l.is_empty()) {
        h += &format!("<p>{}</p>", html_escape(last));
    }
    h += "<h2>Figures</h2>";
    for (name, svg) in svgs {
        // Inline SVG: the page needs no other file and opens offline.
        let body = svg.find("<svg").map_or(svg.as_str(), |i| &svg[i..]);
        h += &format!("<h3 id=\"{name}\">{name}</h3>{body}");
    }
    h += "</body></html>\n";
    h
}

/// Write every output of `paper` into `dir`; `seconds` is the computation time to report.
pub fn write_paper(
    results: &PaperResults,
    dir: &Path,
    seconds: Option<f64>,
    mut progress: impl FnMut(&str),
) -> Result<(Summary, Vec<Claim>), ReportError> {
    let summary = Summary::of(results);
    let claims = claims(&summary);
    progress("data");
    open_loop_csv(
        &dir.join("open_loop_noiseless.csv"),
        &results.open_noiseless,
    )?;
    open_loop_csv(&dir.join("open_loop_noisy.csv"), &results.open_noisy)?;
    for (i, name) in ["closed_loop_noiseless.csv", "closed_loop_noisy.csv"]
        .iter()
        .enumerate()
    {
        closed_loop_csv(
            &dir.join(name),
            [&results.control[i][0].run, &results.control[i][1].run],
        )?;
    }
    progress("figures");
    let mut svgs = Vec::new();
    for fig in figures(results) {
        let png = crate::plot::PNG && PNG_FIGURES.contains(&fig.name.as_str());
        let svg = fig.write(dir, png)?;
        svgs.push((fig.name.clone(), svg));
    }
    progress("report");
    let json = serde_json::to_string_pretty(&summary).expect("summary serialises");
    write_bytes(&dir.join("summary.json"), json.as_bytes())?;
    write_bytes(
        &dir.join("report.md"),
        report_markdown(&summary, &claims, seconds).as_bytes(),
    )?;
    write_bytes(
        &dir.join("report.html"),
        report_html(&summary, &claims, &svgs).as_bytes(),
    )?;
    Ok((summary, claims))
}
