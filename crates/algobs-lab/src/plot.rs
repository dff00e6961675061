//! Figures: stacked panels of line series, written as SVG and, for documents, PNG.
//!
//! SVG comes from `plotters`; PNG is the same SVG rendered by `resvg` (pure Rust) with the
//! system's fonts, so both files show the same figure. PNG needs the crate's `png` feature (on
//! by default, see [`PNG`]); without it [`svg_to_png`] returns an error and the paper's outputs
//! are SVG only.

use plotters::prelude::*;
use std::path::Path;

use crate::output::{write_bytes, WriteError};

/// One named line.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates (non-finite points are skipped).
    pub y: Vec<f64>,
}

impl Series {
    /// A series from its label and points.
    pub fn new(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self {
            label: label.into(),
            x,
            y,
        }
    }
}

/// One panel: a title, axis labels and its series.
#[derive(Clone, Debug)]
pub struct Panel {
    /// Title above the panel.
    pub title: String,
    /// Label of the horizontal axis.
    pub x_label: String,
    /// Label of the vertical axis.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
}

impl Panel {
    /// A panel over time.
    pub fn new(title: impl Into<String>, y_label: impl Into<String>, series: Vec<Series>) -> Self {
        Self {
            title: title.into(),
            x_label: "t [s]".into(),
            y_label: y_label.into(),
            series,
        }
    }
}

/// A figure: panels stacked vertically.
#[derive(Clone, Debug)]
pub struct Figure {
    /// File stem and caption.
    pub name: String,
    /// The panels, top to bottom.
    pub panels: Vec<Panel>,
}

/// Why a figure could not be made.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// Drawing failed.
    #[error("cannot draw figure {0}: {1}")]
    Draw(String, String),
    /// Writing failed.
    #[error(transparent)]
    Write(#[from] WriteError),
}

const COLORS: [RGBColor; 5] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
];

/// A tick label with as many decimals as the axis span needs.
fn tick(v: f64, span: f64) -> String {
    if span > 0.0 && (1e-3..1e5).contains(&span) {
        let decimals = (2.0 - span.log10().floor()).clamp(0.0, 6.0) as usize;
        format!("{v:.decimals$}")
    } else {
        format!("{v:.2e}")
    }
}

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.5 * lo.abs().max(1e-12)
    };
    (lo - pad, hi + pad)
}

impl Figure {
    /// The figure as SVG text.
    pub fn to_svg(&self) -> Result<String, PlotError> {
        let err = |e: &dyn std::fmt::Display| PlotError::Draw(self.name.clone(), e.to_string());
        let mut svg = String::new();
        let rows = self.panels.len().max(1);
        {
            let root =
                SVGBackend::with_string(&mut svg, (900, 300 * rows as u32)).into_drawing_area();
            root.fill(&WHITE).map_err(|e| err(&e))?;
            let areas = root.split_evenly((rows, 1));
            for (panel, area) in self.panels.iter().zip(areas.iter()) {
                let (x0, x1) = range(panel.series.iter().flat_map(|s| s.x.iter().copied()));
                let (y0, y1) = range(panel.series.iter().flat_map(|s| s.y.iter().copied()));
                let mut chart = ChartBuilder::on(area)
                    .caption(&panel.title, ("sans-serif", 18))
                    .margin(10)
                    .x_label_area_size(40)
                    .y_label_area_size(80)
                    .build_cartesian_2d(x0..x1, y0..y1)
                    .map_err(|e| err(&e))?;
                chart
                    .configure_mesh()
                    .x_desc(&panel.x_label)
                    .y_desc(&panel.y_label)
                    .y_label_formatter(&|v| tick(*v, y1 - y0))
                    .draw()
                    .map_err(|e| err(&e))?;
                for (i, s) in panel.series.iter().enumerate() {
                    let color = COLORS[i % COLORS.len()];
                    let pts =
                        s.x.iter()
                            .zip(&s.y)
                            .filter(|(x, y)| x.is_finite() && y.is_finite())
                            .map(|(x, y)| (*x, *y));
                    chart
                        .draw_series(LineSeries::new(pts, color.stroke_width(1)))
                        .map_err(|e| err(&e))?
                        .label(s.label.clone())
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                        });
                }
                if panel.series.iter().any(|s| !s.label.is_empty()) {
                    chart
                        .configure_series_labels()
                        .background_style(WHITE.mix(0.8))
                        .border_style(BLACK)
                        .position(SeriesLabelPosition::UpperRight)
                        .draw()
                        .map_err(|e| err(&e))?;
                }
            }
            root.present().map_err(|e| err(&e))?;
        }
        Ok(svg)
    }

    /// Write `<dir>/<name>.svg`, and `<dir>/<name>.png` when `png` is set; returns the SVG text.
    pub fn write(&self, dir: &Path, png: bool) -> Result<String, PlotError> {
        let svg = self.to_svg()?;
        write_bytes(&dir.join(format!("{}.svg", self.name)), svg.as_bytes())?;
        if png {
            let bytes = svg_to_png(&svg).map_err(|e| PlotError::Draw(self.name.clone(), e))?;
            write_bytes(&dir.join(format!("{}.png", self.name)), &bytes)?;
        }
        Ok(svg)
    }
}

/// Whether this build renders PNG (the `png` feature).
pub const PNG: bool = cfg!(feature = "png");

#[cfg(feature = "png")]
fn fonts() -> std::sync::Arc<resvg::usvg::fontdb::Database> {
    static DB: std::sync::OnceLock<std::sync::Arc<resvg::usvg::fontdb::Database>> =
        std::sync::OnceLock::new();
    DB.get_or_init(|| {
        let mut db = resvg::usvg::fontdb::Database::new();
        db.load_system_fonts();
        db.set_sans_serif_family("DejaVu Sans");
        std::sync::Arc::new(db)
    })
    .clone()
}

/// Render SVG text to PNG bytes (an error when the crate is built without the `png` feature).
#[cfg(not(feature = "png"))]
pub fn svg_to_png(_svg: &str) -> Result<Vec<u8>, String> {
    Err("PNG output needs algobs-lab's `png` feature (resvg); this build writes SVG only".into())
}

/// Render SVG text to PNG bytes (an error when the crate is built without the `png` feature).
#[cfg(feature = "png")]
pub fn svg_to_png(svg: &str) -> Result<Vec<u8>, String> {
    let opt = resvg::usvg::Options {
        fontdb: fonts(),
        ..Default::default()
    };
    let tree = resvg::usvg::Tree::from_str(svg, &opt).map_err(|e| e.to_string())?;
    let size = tree.size().to_int_size();
    let mut pixmap =
        resvg::tiny_skia::Pixmap::new(size.width(), size.height()).ok_or("empty figure")?;
    pixmap.fill(resvg::tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::default(),
        &mut pixmap.as_mut(),
    );
    pixmap.encode_png().map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn png_follows_the_feature() {
        let fig = Figure {
            name: "t".into(),
            panels: vec![Panel::new(
                "p",
                "y",
                vec![Series::new("s", vec![0.0, 1.0], vec![0.0, 1.0])],
            )],
        };
        let png = svg_to_png(&fig.to_svg().unwrap());
        assert_eq!(png.is_ok(), PNG);
        if let Err(e) = png {
            assert!(e.contains("`png` feature"), "{e}");
        }
    }
}
