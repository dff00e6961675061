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

/// The figure of a log's estimates (NaN where an estimate is not ready), drawn in the colour of
/// the default estimator (the finite-memory observer); see [`estimate_figure_with`].
pub fn estimate_figure(log: &Log, est: &[Estimate], friction: Option<&[Option<f64>]>) -> Figure {
    estimate_figure_for(Role::FiniteMemory, log, est, friction)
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
) -> Figure {
    estimate_figure_with(role, log, est, friction, Truth::default())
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
/// model's units (those of A and B: rad and V for the paper's motor). Where `truth` gives a
/// true value, it is drawn dashed under the estimate and an error panel (estimate minus truth,
/// log scale where it spans decades) follows.
pub fn estimate_figure_with(
    role: Role,
    log: &Log,
    est: &[Estimate],
    friction: Option<&[Option<f64>]>,
    truth: Truth,
) -> Figure {
    let t = log.t.clone();
    let ys = |f: &dyn Fn(&Estimate) -> f64| {
        est.iter()
            .map(|e| if e.ready { f(e) } else { f64::NAN })
            .collect::<Vec<_>>()
    };
    let mut panels = vec![Panel::new(
        "Position, measured",
        "position θ (unit)",
        vec![Series::new(
            Role::Measured,
            "",
            t.clone(),
            log.position.clone(),
        )],
    )];
    let states = [
        (
            "Velocity",
            "velocity θ̇ (unit/s)",
            "θ̇ₑ − θ̇",
            "unit/s",
            truth.velocity,
            ys(&|e| e.velocity),
        ),
        (
            "Acceleration",
            "acceleration θ̈ (unit/s²)",
            "θ̈ₑ − θ̈",
            "unit/s²",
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
        "disturbance Γ (unit/s²)",
        dist,
    ));
    for (i, p) in panels.iter_mut().enumerate() {
        p.title = format!("({}) {}", (b'a' + i as u8) as char, p.title);
    }
    Figure::new(
        "estimate",
        "Estimates from the log · unit: the position unit of the model's A and B (rad for the paper's motor)",
        panels,
    )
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
        let plain = estimate_figure(&log, &est, None);
        assert_eq!(plain.panels.len(), 4);
        let truth = Truth {
            velocity: Some(&ones),
            acceleration: Some(&zeros),
        };
        let fig = estimate_figure_with(Role::Algebraic, &log, &est, None, truth);
        assert_eq!(fig.panels.len(), 6);
        assert!(fig.panels[2].title.starts_with("(c) Velocity error"));
        assert!(fig.to_svg().unwrap().contains("θ̇ₑ − θ̇"));
    }
}
