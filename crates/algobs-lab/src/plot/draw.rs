//! A [`Figure`] as SVG: the scenario line, then each panel with its title and legend above
//! the data (never over it), ticks chosen here (no `-0`, superscript exponents), the truth
//! dashed underneath, log scales as powers of ten.

use super::ticks::{nice_ticks, power_of_ten, segments, signed_ticks, tick_label};
use super::{Figure, Panel, PlotError, Series, WIDTH};
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Height of the figure's scenario line (px).
const TITLE_H: u32 = 64;
/// Height of one panel, its header included (px).
const PANEL_H: u32 = 540;
/// Text sizes (px, as drawn).
const TITLE_PX: f64 = 30.0;
const PANEL_TITLE_PX: f64 = 28.0;
const LEGEND_PX: f64 = 25.0;
const TICK_PX: f64 = 24.0;
const AXIS_PX: f64 = 26.0;
/// A linear axis with the ticks chosen here.
struct Ticked {
    inner: RangedCoordf64,
    ticks: Vec<f64>,
}

impl Ticked {
    fn new(lo: f64, hi: f64, ticks: Vec<f64>) -> Self {
        Self {
            inner: (lo..hi).into(),
            ticks,
        }
    }
}

impl Ranged for Ticked {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;
    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }
    fn key_points<Hint: KeyPointHint>(&self, _hint: Hint) -> Vec<f64> {
        self.ticks.clone()
    }
    fn range(&self) -> std::ops::Range<f64> {
        self.inner.range()
    }
}

/// Legend sample length (px).
const SAMPLE: i32 = 54;

/// plotters writes `font-size` as the size over 1.24: this is the size that draws `px`.
fn font(px: f64) -> (&'static str, f64) {
    ("DejaVu Sans, sans-serif", px * 1.24)
}

/// Estimated width of `s` drawn at `px` (DejaVu Sans averages about 0.56 em).
fn text_width(s: &str, px: f64) -> i32 {
    let n = s
        .chars()
        .filter(|c| !('\u{300}'..='\u{36f}').contains(c))
        .count();
    (n as f64 * px * 0.56).ceil() as i32
}

fn legend_width(series: &[Series]) -> i32 {
    series
        .iter()
        .filter(|s| !s.label.is_empty())
        .map(|s| SAMPLE + 12 + text_width(&s.label, LEGEND_PX) + 32)
        .sum()
}

/// The vertical axis of a panel: its range (in log10 units when log) and ticks.
struct YAxis {
    log: bool,
    lo: f64,
    hi: f64,
    ticks: Vec<f64>,
    step: f64,
}

fn y_axis(p: &Panel) -> YAxis {
    if p.is_log() {
        let mut hi = f64::NEG_INFINITY;
        let mut lo = f64::INFINITY;
        for s in &p.series {
            let mut a: Vec<f64> =
                s.y.iter()
                    .map(|v| v.abs())
                    .filter(|v| v.is_finite() && *v > 0.0)
                    .collect();
            if a.is_empty() {
                continue;
            }
            a.sort_by(f64::total_cmp);
            hi = hi.max(a[a.len() - 1]);
            lo = lo.min(a[a.len() / 100]);
        }
        // A range given for panels to compare (positive: the absolute values' range).
        if let Some((l, h)) = p.y_range.filter(|(l, h)| *l > 0.0 && h > l) {
            (lo, hi) = (l, h);
        }
        let (mut lo, hi) = if hi.is_finite() {
            (lo.log10().floor(), hi.log10().ceil())
        } else {
            (-1.0, 0.0)
        };
        lo = lo.max(hi - 12.0).min(hi - 1.0);
        let every = if hi - lo > 8.0 { 2.0 } else { 1.0 };
        let ticks = (0..)
            .map(|k| lo + every * k as f64)
            .take_while(|t| *t <= hi)
            .collect();
        return YAxis {
            log: true,
            lo,
            hi,
            ticks,
            step: 1.0,
        };
    }
    let data = p.y_range.or_else(|| p.data_range()).unwrap_or((-1.0, 1.0));
    let (lo, hi) = data;
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.5 * lo.abs().max(1e-12)
    };
    // Data that go below zero get a tick below zero (and likewise above).
    let (ticks, step, (lo, hi)) = signed_ticks((lo - pad, hi + pad), data, 6);
    YAxis {
        log: false,
        lo,
        hi,
        ticks,
        step,
    }
}

impl Panel {
    /// The vertical axis as drawn: its ticks and range (in powers of ten on a log scale).
    pub fn y_ticks(&self) -> (Vec<f64>, (f64, f64)) {
        let ax = y_axis(self);
        (ax.ticks, (ax.lo, ax.hi))
    }
}

impl YAxis {
    fn map(&self, v: f64) -> f64 {
        if self.log {
            if v.is_finite() {
                v.abs().max(10f64.powf(self.lo)).log10()
            } else {
                f64::NAN
            }
        } else {
            v
        }
    }

    fn label(&self, v: f64) -> String {
        if self.log {
            power_of_ten(v.round() as i32)
        } else {
            tick_label(v, self.step)
        }
    }
}

impl Figure {
    /// The figure as SVG text, [`WIDTH`] px wide.
    pub fn to_svg(&self) -> Result<String, PlotError> {
        let err = |e: &dyn std::fmt::Display| PlotError::Draw(self.name.clone(), e.to_string());
        let cols = self.columns.max(1);
        let rows = self.panels.len().div_ceil(cols).max(1);
        let panel_w = (WIDTH / cols as u32) as i32;
        // One header height for the figure: one line, or two when a legend does not fit
        // beside its title.
        let two_lines = self
            .panels
            .iter()
            .any(|p| text_width(&p.title, PANEL_TITLE_PX) + legend_width(&p.series) + 60 > panel_w);
        let header = if two_lines { 92 } else { 52 };
        // One width for every panel's tick labels: the plot areas line up.
        let y_area = self
            .panels
            .iter()
            .map(|p| {
                let ax = y_axis(p);
                ax.ticks
                    .iter()
                    .map(|t| text_width(&ax.label(*t), TICK_PX))
                    .max()
                    .unwrap_or(0)
            })
            .max()
            .unwrap_or(0)
            + 30
            + (AXIS_PX * 1.6) as i32;
        let lines = title_lines(&self.title);
        let title_h =
            TITLE_H * lines.len() as u32 * 3 / 4 + TITLE_H / 4 * u32::from(!lines.is_empty());
        let height = title_h + rows as u32 * (PANEL_H + if two_lines { 40 } else { 0 });
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (WIDTH, height)).into_drawing_area();
            root.fill(&WHITE).map_err(|e| err(&e))?;
            let (top, body) = root.split_vertically(title_h);
            for (i, line) in lines.iter().enumerate() {
                top.draw(&Text::new(
                    line.clone(),
                    (24, 18 + 44 * i as i32),
                    font(TITLE_PX).into_font().color(&BLACK),
                ))
                .map_err(|e| err(&e))?;
            }
            let areas = body.split_evenly((rows, cols));
            for (panel, area) in self.panels.iter().zip(areas.iter()) {
                draw_panel(panel, area, header, two_lines, y_area).map_err(|e| err(&e))?;
            }
            root.present().map_err(|e| err(&e))?;
        }
        Ok(svg)
    }
}

/// The scenario line, broken at its " · " separators where it is wider than the figure.
fn title_lines(title: &str) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for part in title.split(" · ").filter(|p| !p.is_empty()) {
        match lines.last_mut() {
            Some(l) if text_width(&format!("{l} · {part}"), TITLE_PX) < WIDTH as i32 - 48 => {
                *l = format!("{l} · {part}");
            }
            _ => lines.push(part.to_string()),
        }
    }
    lines
}

type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;
type DrawResult = Result<(), DrawingAreaErrorKind<std::io::Error>>;

fn draw_header(p: &Panel, head: &Area, two_lines: bool) -> DrawResult {
    let (w, _) = head.dim_in_pixel();
    head.draw(&Text::new(
        p.title.clone(),
        (20, 14),
        font(PANEL_TITLE_PX)
            .into_font()
            .style(FontStyle::Bold)
            .color(&BLACK),
    ))?;
    let y = if two_lines { 70 } else { 30 };
    let mut x = if two_lines {
        20
    } else {
        w as i32 - 10 - legend_width(&p.series)
    };
    for s in p.series.iter().filter(|s| !s.label.is_empty()) {
        let st = s.role.style();
        let style = st.color.stroke_width(st.width + 1);
        if st.dashed {
            for k in 0..3 {
                let x0 = x + k * 20;
                head.draw(&PathElement::new(vec![(x0, y), (x0 + 12, y)], style))?;
            }
        } else {
            head.draw(&PathElement::new(vec![(x, y), (x + SAMPLE, y)], style))?;
        }
        let pos = Pos::new(HPos::Left, VPos::Center);
        head.draw(&Text::new(
            s.label.clone(),
            (x + SAMPLE + 12, y),
            font(LEGEND_PX).into_font().color(&BLACK).pos(pos),
        ))?;
        x += SAMPLE + 12 + text_width(&s.label, LEGEND_PX) + 32;
    }
    Ok(())
}

fn draw_panel(p: &Panel, area: &Area, header: u32, two_lines: bool, y_area: i32) -> DrawResult {
    let (head, plot) = area.split_vertically(header);
    draw_header(p, &head, two_lines)?;
    let ax = y_axis(p);
    let (mut x0, mut x1) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in p
        .series
        .iter()
        .flat_map(|s| s.x.iter())
        .filter(|v| v.is_finite())
    {
        x0 = x0.min(*v);
        x1 = x1.max(*v);
    }
    if x1.partial_cmp(&x0) != Some(std::cmp::Ordering::Greater) {
        (x0, x1) = (0.0, 1.0);
    }
    let (xt, xstep) = nice_ticks(x0, x1, 8);
    let y_label = if ax.log { &p.y_label_log } else { &p.y_label };
    let mut chart = ChartBuilder::on(&plot)
        .margin_left(16)
        .margin_right(56)
        .margin_top(6)
        .x_label_area_size(84)
        .y_label_area_size(y_area)
        .build_cartesian_2d(
            Ticked::new(x0, x1, xt),
            Ticked::new(ax.lo, ax.hi, ax.ticks.clone()),
        )?;
    let xfmt = |v: &f64| tick_label(*v, xstep);
    let yfmt = |v: &f64| ax.label(*v);
    chart
        .configure_mesh()
        .bold_line_style(RGBColor(222, 222, 222).stroke_width(1))
        .light_line_style(TRANSPARENT)
        .axis_style(BLACK.stroke_width(2))
        .set_all_tick_mark_size(8)
        .label_style(font(TICK_PX))
        .axis_desc_style(font(AXIS_PX))
        .x_desc(&p.x_label)
        .y_desc(y_label)
        .x_label_formatter(&xfmt)
        .y_label_formatter(&yfmt)
        .draw()?;
    let columns = plot
        .dim_in_pixel()
        .0
        .saturating_sub(y_area as u32 + 72)
        .max(100) as usize;
    for s in &p.series {
        let st = s.role.style();
        let style = st.color.stroke_width(st.width);
        let y: Vec<f64> = s.y.iter().map(|v| ax.map(*v)).collect();
        for seg in segments(&s.x, &y, (x0, x1), columns) {
            if st.dashed {
                chart.draw_series(DashedLineSeries::new(seg, 14, 9, style))?;
            } else {
                chart.draw_series(LineSeries::new(seg, style))?;
            }
        }
    }
    Ok(())
}
