//! The `paper` command's outputs: data as CSV, figures, `summary.json`, `report.md` and a
//! self-contained `report.html`.

mod data;
mod html;
mod markdown;

pub use markdown::{beyond_markdown, claims_markdown};

use crate::output::{write_bytes, WriteError};
use crate::paper::{claims, figures, Claim, PaperResults, Summary, PNG_FIGURES};
use crate::plot::PlotError;
use data::{closed_loop_csv, open_loop_csv};
use html::report_html;
use markdown::report_markdown;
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
