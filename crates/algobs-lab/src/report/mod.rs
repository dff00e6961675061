//! The `paper` command's outputs: data as CSV, figures, `summary.json`, `report.md` and a
//! self-contained `report.html`.

mod data;
mod diagrams;
mod html;
mod markdown;

pub use markdown::{beyond_markdown, claims_markdown};

use crate::output::{write_bytes, WriteError};
use crate::paper::{
    claims, figures, Claim, PaperFigure, PaperResults, Status, Summary, NOT_EVALUATED,
};
use crate::plot::PlotError;
use data::{closed_loop_csv, open_loop_csv};
use html::report_html;
use markdown::report_markdown;
use serde::Serialize;
use std::path::Path;
use std::time::Instant;

/// A figure or diagram of the report, in the report's order.
pub(crate) struct Shown {
    /// File stem and anchor.
    pub name: String,
    /// "Fig. 3".
    pub label: String,
    /// What it shows and what it supports.
    pub caption: String,
    /// The claims it supports.
    pub claims: Vec<u8>,
    /// Beyond the paper.
    pub beyond: bool,
    /// The SVG text.
    pub svg: String,
}

/// `summary.json`: the summary's keys, then what was run and what the claims came to.
#[derive(Serialize)]
struct SummaryFile<'a> {
    #[serde(flatten)]
    summary: &'a Summary,
    /// Sampling rate (Hz), `1 / config.step`.
    rate: f64,
    /// Whether the run is the paper's configuration (the seed aside).
    paper_configuration: bool,
    /// The settings that differ from the paper's.
    differs_from_paper: Vec<&'static str>,
    /// `evaluated`, or `not evaluated (thresholds set for the paper's motor)`.
    claims_status: &'static str,
    /// Every claim: its status and its checks.
    claims: Vec<ClaimFile<'a>>,
}

#[derive(Serialize)]
struct ClaimFile<'a> {
    id: u8,
    status: Status,
    explanation: Option<&'a str>,
    checks: Vec<CheckFile<'a>>,
}

#[derive(Serialize)]
struct CheckFile<'a> {
    what: &'a str,
    value: f64,
    threshold: &'a str,
    status: Status,
}

impl<'a> SummaryFile<'a> {
    fn new(summary: &'a Summary, claims: &'a [Claim]) -> Self {
        let paper = summary.config.is_paper();
        SummaryFile {
            summary,
            rate: summary.config.rate(),
            paper_configuration: paper,
            differs_from_paper: summary.config.differs_from_paper(),
            claims_status: if paper { "evaluated" } else { NOT_EVALUATED },
            claims: claims
                .iter()
                .map(|c| ClaimFile {
                    id: c.id,
                    status: c.status(),
                    explanation: c.explanation.as_deref(),
                    checks: c
                        .checks
                        .iter()
                        .map(|k| CheckFile {
                            what: &k.what,
                            value: k.value,
                            threshold: &k.threshold,
                            status: c.check_status(k),
                        })
                        .collect(),
                })
                .collect(),
        }
    }
}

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

/// Write every output of `paper` into `dir`. With `started` (when the run began: before the
/// simulations), the report states the time from then to the writing of the report, which is
/// also returned (s) for the caller to print.
pub fn write_paper(
    results: &PaperResults,
    dir: &Path,
    started: Option<Instant>,
    mut progress: impl FnMut(&str),
) -> Result<(Summary, Vec<Claim>, Option<f64>), ReportError> {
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
    let figs = figures(results, &summary);
    let svgs = write_figures(&figs, dir)?;
    let mut shown: Vec<Shown> = figs
        .into_iter()
        .zip(svgs)
        .map(|(f, svg)| Shown {
            name: f.figure.name,
            label: f.label,
            caption: f.caption,
            claims: f.claims,
            beyond: f.beyond,
            svg,
        })
        .collect();
    let c = &results.config;
    for (after, name, svg, caption) in [
        ("Fig. 4", "fig05_observer_scheme", diagrams::observer_scheme(c), "Scheme of the algebraic observers' implementation: the measured position θₘ and the input V enter iterated integrals (no derivative is taken), the states follow by a division by t³ once t exceeds the start-up time, and the Coulomb estimate of eq. (21) is built on them. A diagram: no claim rests on it.".to_string()),
        ("Fig. 7", "fig08_closed_loop", diagrams::closed_loop_scheme(c, summary.control.kp, summary.control.kv), format!("The PD loop with Coulomb compensation closed on the observer's velocity estimate θ̇ₑ (in Figs. 9-14 the numerical PD uses the backward difference in its place); the compensation takes the sign of θ̇ₑ, or of the PD's output V_pd while |θ̇ₑ| is at most {} rad/s (eqs. 26-27); the voltage is saturated at ±10 V and held between samples. A diagram: no claim rests on it.", crate::paper::num(algobs::PdConfig::DEFAULT_THRESHOLD))),
    ] {
        write_bytes(&dir.join(format!("{name}.svg")), svg.as_bytes())?;
        if crate::plot::PNG {
            let png = crate::plot::svg_to_png(&svg)
                .map_err(|e| PlotError::Draw(name.into(), e))?;
            write_bytes(&dir.join(format!("{name}.png")), &png)?;
        }
        let at = shown.iter().position(|f| f.label == after).map_or(shown.len(), |i| i + 1);
        let label = if name.starts_with("fig05") { "Fig. 5" } else { "Fig. 8" };
        shown.insert(
            at,
            Shown {
                name: name.into(),
                label: label.into(),
                caption,
                claims: vec![],
                beyond: false,
                svg,
            },
        );
    }
    progress("report");
    // Everything but the report's own two files, which take milliseconds.
    let seconds = started.map(|t| t.elapsed().as_secs_f64());
    let json = serde_json::to_string_pretty(&SummaryFile::new(&summary, &claims))
        .expect("summary serialises");
    write_bytes(&dir.join("summary.json"), json.as_bytes())?;
    write_bytes(
        &dir.join("report.md"),
        report_markdown(&summary, &claims, &shown, seconds).as_bytes(),
    )?;
    write_bytes(
        &dir.join("report.html"),
        report_html(&summary, &claims, &shown, seconds).as_bytes(),
    )?;
    Ok((summary, claims, seconds))
}

/// Write every figure as SVG, and as PNG when the build renders PNG, on two threads; returns
/// the SVG texts in order.
fn write_figures(figs: &[PaperFigure], dir: &Path) -> Result<Vec<String>, PlotError> {
    let half = figs.len().div_ceil(2);
    let (a, b) = figs.split_at(half);
    let run = |part: &[PaperFigure]| -> Result<Vec<String>, PlotError> {
        part.iter()
            .map(|f| f.figure.write(dir, crate::plot::PNG))
            .collect()
    };
    let (ra, rb) = std::thread::scope(|sc| {
        let h = sc.spawn(|| run(b));
        (run(a), h.join().expect("figure thread"))
    });
    let mut svgs = ra?;
    svgs.extend(rb?);
    Ok(svgs)
}
