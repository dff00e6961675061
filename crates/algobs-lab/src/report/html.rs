//! `report.html`: the same report, self-contained, with the figures inline.

use super::markdown::{beyond_markdown, fmt};
use crate::paper::{Claim, Summary};

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

pub(super) fn report_html(s: &Summary, claims: &[Claim], svgs: &[(String, String)]) -> String {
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
            let st = c.check_status(k);
            let (cls, res) = match st {
                crate::paper::Status::Pass => ("pass", st.text()),
                crate::paper::Status::Fail => ("fail", st.text()),
                crate::paper::Status::NotEvaluated => ("na", st.text()),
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
