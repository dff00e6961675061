//! Figures: stacked panels of line series, written as SVG and, for documents, PNG.
//!
//! SVG comes from `plotters`; PNG is the same SVG rendered by `resvg` (pure Rust) with the
//! system's fonts, so both files show the same figure. PNG needs the crate's `png` feature (on
//! by default, see [`PNG`]); without it [`svg_to_png`] returns an error and the paper's outputs
//! are SVG only.

mod draw;
mod style;
mod ticks;

pub use style::{LineStyle, Role, STYLES};
pub use ticks::{nice_ticks, power_of_ten, tick_label};

use std::path::Path;

use crate::output::{write_bytes, WriteError};

/// One named line.
#[derive(Clone, Debug)]
pub struct Series {
    /// What it is (its colour, width and dash come from [`Role::style`]).
    pub role: Role,
    /// Legend text (none when empty).
    pub label: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates (the line breaks at non-finite points).
    pub y: Vec<f64>,
}

impl Series {
    /// A series from its role, label and points.
    pub fn new(role: Role, label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self {
            role,
            label: label.into(),
            x,
            y,
        }
    }

    /// A horizontal line at `y` over `[x0, x1]`.
    pub fn level(role: Role, label: impl Into<String>, (x0, x1): (f64, f64), y: f64) -> Self {
        Self::new(role, label, vec![x0, x1], vec![y, y])
    }
}

/// The vertical scale of a panel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// Linear.
    Linear,
    /// Logarithmic, of the absolute values.
    Log,
    /// Logarithmic of the absolute values where they span decades (the largest value over the
    /// smallest series median exceeds 30), linear otherwise: for error panels.
    Auto,
}

/// One panel: a title, axis labels and its series.
#[derive(Clone, Debug)]
pub struct Panel {
    /// Title above the panel (with its letter: "(a) ...").
    pub title: String,
    /// Label of the horizontal axis, "quantity (unit)".
    pub x_label: String,
    /// Label of the vertical axis, "quantity (unit)".
    pub y_label: String,
    /// Label of the vertical axis when drawn on a log scale ("|quantity| (unit)").
    pub y_label_log: String,
    /// Vertical scale.
    pub scale: Scale,
    /// A fixed vertical range (linear scale), e.g. shared with the figure's other panels.
    pub y_range: Option<(f64, f64)>,
    /// The lines, drawn in order (the truth first, underneath).
    pub series: Vec<Series>,
}

/// The time axis' label.
pub const TIME: &str = "time t (s)";

impl Panel {
    /// A linear panel over time.
    pub fn new(title: impl Into<String>, y_label: impl Into<String>, series: Vec<Series>) -> Self {
        let y_label = y_label.into();
        Self {
            title: title.into(),
            x_label: TIME.into(),
            y_label_log: y_label.clone(),
            y_label,
            scale: Scale::Linear,
            y_range: None,
            series,
        }
    }

    /// An error panel over time: `quantity` (e.g. "θ̇ₑ − θ̇") in `unit`, on a log scale of its
    /// absolute value where it spans decades ([`Scale::Auto`]).
    pub fn error(
        title: impl Into<String>,
        quantity: &str,
        unit: &str,
        series: Vec<Series>,
    ) -> Self {
        Self {
            y_label_log: format!("|{quantity}| ({unit})"),
            scale: Scale::Auto,
            ..Self::new(title, format!("{quantity} ({unit})"), series)
        }
    }

    /// The same panel on `scale`.
    pub fn scale(mut self, scale: Scale) -> Self {
        self.scale = scale;
        self
    }

    /// Whether the panel is drawn on a log scale.
    pub fn is_log(&self) -> bool {
        match self.scale {
            Scale::Linear => false,
            Scale::Log => true,
            Scale::Auto => {
                let mut max = 0f64;
                let mut min_median = f64::INFINITY;
                for s in &self.series {
                    let mut a: Vec<f64> =
                        s.y.iter()
                            .map(|v| v.abs())
                            .filter(|v| v.is_finite())
                            .collect();
                    if a.is_empty() {
                        continue;
                    }
                    a.sort_by(f64::total_cmp);
                    max = max.max(a[a.len() - 1]);
                    min_median = min_median.min(a[a.len() / 2]);
                }
                max > 0.0 && (min_median <= 0.0 || max / min_median > 30.0)
            }
        }
    }

    /// The range of the panel's finite values.
    fn data_range(&self) -> Option<(f64, f64)> {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in self
            .series
            .iter()
            .flat_map(|s| s.y.iter())
            .filter(|v| v.is_finite())
        {
            lo = lo.min(*v);
            hi = hi.max(*v);
        }
        lo.is_finite().then_some((lo, hi))
    }
}

/// A figure: a title line stating the scenario, then panels in rows of `columns`.
#[derive(Clone, Debug)]
pub struct Figure {
    /// File stem.
    pub name: String,
    /// The scenario, drawn above the panels (motor, noise, window, rate).
    pub title: String,
    /// The panels, row by row.
    pub panels: Vec<Panel>,
    /// Panels per row.
    pub columns: usize,
}

impl Figure {
    /// A one-column figure.
    pub fn new(name: impl Into<String>, title: impl Into<String>, panels: Vec<Panel>) -> Self {
        Self {
            name: name.into(),
            title: title.into(),
            panels,
            columns: 1,
        }
    }

    /// The same figure with `columns` panels per row.
    pub fn columns(mut self, columns: usize) -> Self {
        self.columns = columns.max(1);
        self
    }

    /// The same figure with one vertical range for every linear panel (panels to compare).
    pub fn shared_y(mut self) -> Self {
        let r = self
            .panels
            .iter()
            .filter(|p| !p.is_log())
            .filter_map(|p| p.y_range.or_else(|| p.data_range()))
            .reduce(|a, b| (a.0.min(b.0), a.1.max(b.1)));
        for p in &mut self.panels {
            if !p.is_log() {
                p.y_range = r;
            }
        }
        self
    }
}

/// Width of every figure, SVG and PNG (px).
pub const WIDTH: u32 = 1800;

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

impl Figure {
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
        let fig = Figure::new(
            "t",
            "scenario",
            vec![Panel::new(
                "p",
                "y (1)",
                vec![Series::new(
                    Role::Algebraic,
                    "s",
                    vec![0.0, 1.0],
                    vec![0.0, 1.0],
                )],
            )],
        );
        let png = svg_to_png(&fig.to_svg().unwrap());
        assert_eq!(png.is_ok(), PNG);
        if let Err(e) = png {
            assert!(e.contains("`png` feature"), "{e}");
        }
    }
}
