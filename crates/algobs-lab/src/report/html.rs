//! `report.html`: the same report, one self-contained file: the figures inline as SVG, a
//! numbered caption under each, styles for the screen and for A4 paper.

use super::markdown::{beyond_markdown, configuration, duration, fmt, open_choices, verdict};
use super::Shown;
use crate::paper::{Claim, Status, Summary};

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

const STYLE: &str = "\
body{font-family:'DejaVu Sans',Arial,Helvetica,sans-serif;max-width:62rem;margin:2rem auto;padding:0 1rem;line-height:1.45;color:#111}\
h1{font-size:1.6rem}h2{margin-top:2.2rem;border-bottom:1px solid #ccc}\
table{border-collapse:collapse;font-size:.88rem;margin:.8rem 0}td,th{border:1px solid #bbb;padding:.2rem .45rem;vertical-align:top;text-align:left}\
th{background:#f1f1f1}td.num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}\
.pass{color:#060}.fail{color:#b00;font-weight:bold}.not_evaluated{color:#555;font-style:italic}\
tr.why td{background:#fff3ee;border-left:4px solid #b00}\
.notice{border:2px solid #c80;background:#fff8e6;padding:.6rem 1rem;margin:1rem 0}\
figure{margin:1.6rem 0;break-inside:avoid;page-break-inside:avoid}\
figure svg{display:block;width:100%;height:auto;max-width:100%}\
figcaption{font-size:.92rem;margin-top:.4rem}\
@page{size:A4;margin:14mm}\
@media print{body{max-width:none;margin:0;padding:0;font-size:9.5pt}\
figure svg{max-height:225mm}h2,h3{break-after:avoid}tr{break-inside:avoid}a{color:inherit;text-decoration:none}}";

/// The SVG element of a figure, scalable: its fixed size removed, its viewBox kept.
fn inline_svg(svg: &str) -> String {
    let body = svg.find("<svg").map_or(svg, |i| &svg[i..]);
    let end = body.find('>').unwrap_or(0);
    let (open, rest) = body.split_at(end);
    let open: String = open
        .split(' ')
        .filter(|a| !a.starts_with("width=") && !a.starts_with("height="))
        .collect::<Vec<_>>()
        .join(" ");
    format!("{open} role=\"img\"{rest}")
}

fn claims_table(claims: &[Claim], figs: &[Shown]) -> String {
    let mut h = String::from("<table class=\"claims\"><tr><th>claim</th><th>check</th><th>value</th><th>threshold</th><th>result</th><th>figures</th></tr>");
    for c in claims {
        let rows = c.checks.len() + usize::from(c.explanation.is_some());
        for (i, k) in c.checks.iter().enumerate() {
            h += &if i == 0 {
                format!("<tr id=\"claim-{}\">", c.id)
            } else {
                "<tr>".to_string()
            };
            if i == 0 {
                h += &format!(
                    "<td rowspan=\"{rows}\" title=\"{}\">{}</td>",
                    esc(c.statement),
                    c.id
                );
            }
            let st = c.check_status(k);
            let cls = match st {
                Status::Pass => "pass",
                Status::Fail => "fail",
                Status::NotEvaluated => "not_evaluated",
            };
            h += &format!(
                "<td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"{cls}\">{}</td>",
                esc(&k.what),
                fmt(k.value),
                esc(&k.threshold),
                st.cell()
            );
            if i == 0 {
                let links: Vec<String> = c
                    .figures
                    .iter()
                    .filter_map(|stem| figs.iter().find(|f| f.name == *stem))
                    .map(|f| format!("<a href=\"#{}\">{}</a>", f.name, f.label))
                    .collect();
                h += &format!("<td rowspan=\"{rows}\">{}</td>", links.join("<br>"));
            }
            h += "</tr>";
            if st == Status::Fail {
                if let Some(why) = &c.explanation {
                    h += &format!(
                        "<tr class=\"why\"><td colspan=\"4\"><b>Why it fails:</b> {}</td></tr>",
                        esc(why)
                    );
                }
            }
        }
    }
    h + "</table>"
}

fn figure(f: &Shown) -> String {
    let claims = if f.claims.is_empty() {
        String::new()
    } else {
        let ids: Vec<String> = f.claims.iter().map(|c| c.to_string()).collect();
        format!(" data-claims=\"{}\"", ids.join(" "))
    };
    format!(
        "<figure id=\"{}\" data-label=\"{}\"{claims}>{}<figcaption><b>{}.</b> {}</figcaption></figure>",
        f.name,
        f.label,
        inline_svg(&f.svg),
        f.label,
        f.claims.iter().fold(esc(&f.caption), |c, n| c.replace(
            &format!("Supports claim {n}"),
            &format!("Supports <a href=\"#claim-{n}\">claim {n}</a>")
        ))
    )
}

fn markdown_table(md: &str) -> String {
    let mut h = String::from("<table>");
    let mut first = true;
    for line in md
        .lines()
        .filter(|l| l.starts_with('|') && !l.starts_with("|---"))
    {
        let cells: Vec<&str> = line.trim_matches('|').split('|').map(str::trim).collect();
        let tag = if first { "th" } else { "td" };
        first = false;
        h += "<tr>";
        for (i, c) in cells.iter().enumerate() {
            let cls = if i > 0 && tag == "td" {
                " class=\"num\""
            } else {
                ""
            };
            h += &format!("<{tag}{cls}>{}</{tag}>", esc(c).replace('`', ""));
        }
        h += "</tr>";
    }
    h + "</table>"
}

pub(super) fn report_html(
    s: &Summary,
    claims: &[Claim],
    figs: &[Shown],
    seconds: Option<f64>,
) -> String {
    let mut h = format!("<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>Algebraic observers for DC motors: the paper's experiments, reproduced</title><style>{STYLE}</style></head><body>");
    h += "<h1>Algebraic observers for DC motors: the paper's experiments, reproduced</h1>";
    h += "<p>Mamani, Becedas, Feliu-Batlle, Sira-Ramirez, <i>Algebraic observers to estimate unmeasured state variables of DC motors</i>: every experiment simulated, every claim checked against a threshold fixed before the runs.</p>";
    h += &format!("<p>{}</p>", esc(&configuration(s)));
    let v = esc(&verdict(s, claims));
    if s.config.is_paper() {
        h += &format!("<p><b>{v}</b></p>");
    } else {
        h += &format!("<p class=\"notice\"><b>{v}</b></p>");
    }
    h += "<h2>1. Claims</h2>";
    h += &claims_table(claims, figs);
    h += "<h2>2. The claims, their thresholds and why</h2><ol>";
    for c in claims {
        h += &format!(
            "<li><i>{}</i> {}</li>",
            esc(c.statement),
            esc(c.justification)
        );
    }
    h += "</ol><h2>3. Choices the paper left open</h2><ul>";
    for line in open_choices(s) {
        h += &format!("<li>{}</li>", esc(&line));
    }
    h += "</ul><h2>4. The paper's figures</h2><p>Every figure of the paper follows with its number and panel letters (Fig. 1, the amplifier's circuit, aside); Figs. 5 and 8 are its block diagrams, drawn. Dashed black: the truth (or the reference), drawn underneath; one colour per estimator in every figure.</p>";
    for f in figs.iter().filter(|f| !f.beyond) {
        h += &figure(f);
    }
    let beyond = beyond_markdown(s);
    h += "<h2>5. Beyond the paper: the finite-memory observer</h2>";
    h += &markdown_table(&beyond);
    for p in beyond
        .lines()
        .filter(|l| !l.is_empty() && !l.starts_with('|') && !l.starts_with('#'))
    {
        h += &format!("<p>{}</p>", esc(p).replace('`', ""));
    }
    for f in figs.iter().filter(|f| f.beyond) {
        h += &figure(f);
    }
    h += "<h2>Files</h2><p>All numbers: summary.json; data: open_loop_*.csv, closed_loop_*.csv; every figure as SVG and PNG beside this file; the same report in markdown: report.md.";
    if let Some(sec) = seconds {
        h += &format!(" {}", esc(&duration(sec)).replace('`', ""));
    }
    h += "</p></body></html>\n";
    h
}
