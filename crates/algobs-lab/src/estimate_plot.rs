//! `algobs estimate --plot`'s figure: position, velocity, acceleration, and the estimated
//! disturbance (with the identified friction when there is one).

use crate::output::{write_bytes, WriteError};
use crate::plot::{svg_to_png, Figure, Panel, PlotError, Role, Series};
use algobs::Estimate;
use algobs_io::read::Log;
use std::path::Path;

/// Why the figure could not be written.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// Drawing failed.
    #[error(transparent)]
    Plot(#[from] PlotError),
    /// The PNG conversion failed.
    #[error("{0}")]
    Png(String),
    /// The file could not be written.
    #[error(transparent)]
    Write(#[from] WriteError),
}

/// What the figure says of the log's units: the columns' names and the scales that turn them
/// into the model's units. The estimates are in the position column's unit times
/// `--position-scale`, per second of the time column times `--time-scale`
/// ([`algobs_io::pipeline`]): the figure draws the position and the time the same way, so
/// that every panel is in the units its axis names.
#[derive(Clone, Debug, PartialEq)]
pub struct Units {
    /// The log's name, for the title (none when empty).
    pub source: String,
    /// The position column's name: the unit of the log's positions.
    pub position: String,
    /// The time column's name.
    pub time: String,
    /// `--position-scale`.
    pub position_scale: Option<f64>,
    /// `--time-scale`.
    pub time_scale: Option<f64>,
}

impl Default for Units {
    /// The CLI's default columns (`t`, `position`), unscaled.
    fn default() -> Self {
        Self {
            source: String::new(),
            position: "position".into(),
            time: "t".into(),
            position_scale: None,
            time_scale: None,
        }
    }
}

impl Units {
    /// The position's unit: the column's name (bracketed when it is not a plain word), times
    /// the scale: `qm`, `[data:2]`, `1.53×10⁻³ qm`.
    pub fn position_unit(&self) -> String {
        let plain = !self.position.is_empty()
            && self
                .position
                .chars()
                .all(|c| c.is_alphanumeric() || c == '_' || c == '.');
        let name = if plain {
            self.position.clone()
        } else {
            format!("[{}]", self.position)
        };
        match self.position_scale {
            Some(k) if k != 1.0 => format!("{} {name}", crate::paper::num(k)),
            _ => name,
        }
    }

    /// The unit of the position's `n`-th time derivative: `qm`, `qm/s`, `qm/s²`.
    pub fn per_second(&self, n: u8) -> String {
        let u = self.position_unit();
        match n {
            0 => u,
            1 => format!("{u}/s"),
            _ => format!("{u}/s{}", if n == 2 { "²" } else { "³" }),
        }
    }

    /// The title: the log, then what the units are.
    fn title(&self) -> String {
        let mut parts = Vec::new();
        if !self.source.is_empty() {
            parts.push(format!("Estimates from {}", self.source));
        } else {
            parts.push("Estimates from the log".into());
        }
        let col = &self.position;
        parts.push(match self.position_scale {
            Some(k) if k != 1.0 => format!(
                "{}: the log's column {col} times --position-scale {k}",
                self.position_unit()
            ),
            _ => format!("{col}: the unit of the log's column {col}"),
        });
        parts.push(match self.time_scale {
            Some(k) if k != 1.0 => format!("time: the column {} times {k}, in s", self.time),
            _ => format!("time: the column {}, in s", self.time),
        });
        parts.join(" · ")
    }
}

/// The figure of a log's estimates (NaN where an estimate is not ready), drawn in the colour of
/// the default estimator (the finite-memory observer); see [`estimate_figure_with`].
pub fn estimate_figure(
    log: &Log,
    est: &[Estimate],
    friction: Option<&[Option<f64>]>,
    units: &Units,
) -> Figure {
    estimate_figure_for(Role::FiniteMemory, log, est, friction, units)
}

/// The colour role of the estimator `kind` runs (the growing window for `--window inf`).
pub fn role_of(kind: &algobs_io::run::EstimatorKind) -> Role {
    use algobs_io::run::EstimatorKind;
    match kind {
        EstimatorKind::FiniteMemory { window } if window.is_infinite() => Role::GrowingWindow,
        EstimatorKind::FiniteMemory { .. } => Role::FiniteMemory,
        EstimatorKind::Algebraic => Role::Algebraic,
        EstimatorKind::BackwardDifference => Role::BackwardDifference,
    }
}

/// [`estimate_figure_with`] without true values.
pub fn estimate_figure_for(
    role: Role,
    log: &Log,
    est: &[Estimate],
    friction: Option<&[Option<f64>]>,
    units: &Units,
) -> Figure {
    estimate_figure_with(role, log, est, friction, Truth::default(), units)
}

/// True values given with a log (a simulation's, or a reference sensor's), one per row.
#[derive(Clone, Copy, Debug, Default)]
pub struct Truth<'a> {
    /// True velocity.
    pub velocity: Option<&'a [f64]>,
    /// True acceleration.
    pub acceleration: Option<&'a [f64]>,
}

/// The figure of a log's estimates made by the estimator `role`: position, velocity,
/// acceleration, and the disturbance (with the identified friction when there is one), in the
/// model's units, which `units` names (those of A and B). Where `truth` gives a true value, it
/// is drawn dashed under the estimate and an error panel (estimate minus truth, log scale
/// where it spans decades) follows. Time runs from the first row, in seconds.
pub fn estimate_figure_with(
    role: Role,
    log: &Log,
    est: &[Estimate],
    friction: Option<&[Option<f64>]>,
    truth: Truth,
    units: &Units,
) -> Figure {
    let ts = units.time_scale.unwrap_or(1.0);
    let t: Vec<f64> = if log.t.is_empty() {
        Vec::new()
    } else {
        let t0 = log.stamp(0);
        (0..log.t.len())
            .map(|k| log.stamp(k).since(&t0) * ts)
            .collect()
    };
    let from_zero = log.t.first().is_none_or(|t| *t == 0.0);
    let ps = units.position_scale.unwrap_or(1.0);
    let (u0, u1, u2) = (
        units.per_second(0),
        units.per_second(1),
        units.per_second(2),
    );
    let ys = |f: &dyn Fn(&Estimate) -> f64| {
        est.iter()
            .map(|e| if e.ready { f(e) } else { f64::NAN })
            .collect::<Vec<_>>()
    };
    let mut panels = vec![Panel::new(
        "Position, measured",
        format!("position θ ({u0})"),
        vec![Series::new(
            Role::Measured,
            "",
            t.clone(),
            log.position.iter().map(|p| p * ps).collect(),
        )],
    )];
    let states = [
        (
            "Velocity",
            format!("velocity θ̇ ({u1})"),
            "θ̇ₑ − θ̇",
            &u1,
            truth.velocity,
            ys(&|e| e.velocity),
        ),
        (
            "Acceleration",
            format!("acceleration θ̈ ({u2})"),
            "θ̈ₑ − θ̈",
            &u2,
            truth.acceleration,
            ys(&|e| e.acceleration),
        ),
    ];
    for (name, label, diff, unit, truth, estimate) in states {
        let mut series = Vec::new();
        if let Some(tr) = truth {
            series.push(Series::new(Role::Truth, "true", t.clone(), tr.to_vec()));
            series.push(Series::new(role, "estimate", t.clone(), estimate.clone()));
        } else {
            series.push(Series::new(role, "", t.clone(), estimate.clone()));
        }
        panels.push(Panel::new(format!("{name}, estimated"), label, series));
        if let Some(tr) = truth {
            let err = estimate.iter().zip(tr).map(|(e, x)| e - x).collect();
            panels.push(Panel::error(
                format!("{name} error against the truth"),
                diff,
                unit,
                vec![Series::new(role, "", t.clone(), err)],
            ));
        }
    }
    let mut dist = vec![Series::new(
        role,
        "estimated disturbance Γ",
        t.clone(),
        ys(&|e| e.disturbance.unwrap_or(f64::NAN)),
    )];
    if let Some(f) = friction {
        dist.push(Series::new(
            Role::Identified,
            "identified friction",
            t.clone(),
            f.iter().map(|x| x.unwrap_or(f64::NAN)).collect(),
        ));
    }
    panels.push(Panel::new(
        "Friction and disturbance, per unit of inertia",
        format!("disturbance Γ ({u2})"),
        dist,
    ));
    let x_label = if from_zero {
        crate::plot::TIME.to_string()
    } else {
        "time since the first row (s)".to_string()
    };
    for (i, p) in panels.iter_mut().enumerate() {
        p.title = format!("({}) {}", (b'a' + i as u8) as char, p.title);
        p.x_label = x_label.clone();
    }
    Figure::new("estimate", units.title(), panels)
}

/// Write a figure to `path`: PNG when the name ends in `.png`, SVG otherwise.
pub fn write_figure(fig: &Figure, path: &Path) -> Result<(), FigureError> {
    let svg = fig.to_svg()?;
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"))
    {
        let png = svg_to_png(&svg).map_err(FigureError::Png)?;
        write_bytes(path, &png)?;
    } else {
        write_bytes(path, svg.as_bytes())?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn each_estimator_keeps_its_colour() {
        use algobs_io::run::EstimatorKind;
        let fm = |window| EstimatorKind::FiniteMemory { window };
        assert_eq!(role_of(&fm(0.1)), Role::FiniteMemory);
        assert_eq!(role_of(&fm(f64::INFINITY)), Role::GrowingWindow);
        assert_eq!(role_of(&EstimatorKind::Algebraic), Role::Algebraic);
        assert_eq!(
            role_of(&EstimatorKind::BackwardDifference),
            Role::BackwardDifference
        );
    }

    use super::*;

    #[test]
    fn truth_adds_an_error_panel_per_state() {
        let t: Vec<f64> = (0..200).map(|k| k as f64 * 1e-3).collect();
        let log = Log::from_columns(t.clone(), t.clone(), vec![0.0; t.len()]);
        let est: Vec<Estimate> = t
            .iter()
            .map(|_| Estimate {
                ready: true,
                velocity: 1.0 + 1e-6,
                acceleration: 0.0,
                disturbance: Some(0.0),
            })
            .collect();
        let ones = vec![1.0; t.len()];
        let zeros = vec![0.0; t.len()];
        let plain = estimate_figure(&log, &est, None, &Units::default());
        assert_eq!(plain.panels.len(), 4);
        let truth = Truth {
            velocity: Some(&ones),
            acceleration: Some(&zeros),
        };
        let fig = estimate_figure_with(Role::Algebraic, &log, &est, None, truth, &Units::default());
        assert_eq!(fig.panels.len(), 6);
        assert!(fig.panels[2].title.starts_with("(c) Velocity error"));
        assert!(fig.to_svg().unwrap().contains("θ̇ₑ − θ̇"));
    }

    #[test]
    fn axes_name_the_log_s_units() {
        // A log in milliseconds and encoder counts, from t = 5000 ms.
        let t: Vec<f64> = (0..100).map(|k| 5000.0 + k as f64).collect();
        let counts: Vec<f64> = (0..100).map(|k| 10.0 * k as f64).collect();
        let log = Log::from_columns(t, counts, vec![0.0; 100]);
        let est: Vec<Estimate> = (0..100)
            .map(|_| Estimate {
                ready: true,
                velocity: 1.0,
                acceleration: 0.0,
                disturbance: Some(0.0),
            })
            .collect();
        let plain = Units {
            source: "DATA_EMPS.mat".into(),
            position: "qm".into(),
            ..Units::default()
        };
        let fig = estimate_figure(&log, &est, None, &plain);
        let labels: Vec<&str> = fig.panels.iter().map(|p| p.y_label.as_str()).collect();
        assert_eq!(
            labels,
            [
                "position θ (qm)",
                "velocity θ̇ (qm/s)",
                "acceleration θ̈ (qm/s²)",
                "disturbance Γ (qm/s²)"
            ]
        );
        assert!(
            fig.title.starts_with("Estimates from DATA_EMPS.mat"),
            "{}",
            fig.title
        );
        assert!(fig.to_svg().unwrap().contains("(qm/s)"));
        // Time from the first row, in seconds: what the estimates are per.
        assert_eq!(fig.panels[0].x_label, "time since the first row (s)");
        let scaled = Units {
            position: "counts".into(),
            position_scale: Some(0.001),
            time_scale: Some(1e-3),
            ..Units::default()
        };
        let fig = estimate_figure(&log, &est, None, &scaled);
        assert_eq!(fig.panels[1].y_label, "velocity θ̇ (10⁻³ counts/s)");
        let p = &fig.panels[0].series[0];
        assert_eq!((p.x[0], p.y[99]), (0.0, 990.0 * 0.001));
        assert!((p.x[99] - 0.099).abs() < 1e-12, "{}", p.x[99]);
        assert!(
            fig.title.contains("times --position-scale 0.001"),
            "{}",
            fig.title
        );
        let odd = Units {
            position: "data:2".into(),
            ..Units::default()
        };
        assert_eq!(odd.per_second(2), "[data:2]/s²");
    }
}
