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
/// the default estimator (the finite-memory observer); see [`estimate_figure_for`].
pub fn estimate_figure(log: &Log, est: &[Estimate], friction: Option<&[Option<f64>]>) -> Figure {
    estimate_figure_for(Role::FiniteMemory, log, est, friction)
}

/// The figure of a log's estimates made by the estimator `role`: position, velocity,
/// acceleration, and the disturbance (with the identified friction when there is one), in the
/// model's units (those of A and B: rad and V for the paper's motor).
pub fn estimate_figure_for(
    role: Role,
    log: &Log,
    est: &[Estimate],
    friction: Option<&[Option<f64>]>,
) -> Figure {
    let t = log.t.clone();
    let ys = |f: &dyn Fn(&Estimate) -> f64| {
        est.iter()
            .map(|e| if e.ready { f(e) } else { f64::NAN })
            .collect::<Vec<_>>()
    };
    let mut panels = vec![
        Panel::new(
            "(a) Position, measured",
            "position θ (unit)",
            vec![Series::new(
                Role::Measured,
                "",
                t.clone(),
                log.position.clone(),
            )],
        ),
        Panel::new(
            "(b) Velocity, estimated",
            "velocity θ̇ (unit/s)",
            vec![Series::new(role, "", t.clone(), ys(&|e| e.velocity))],
        ),
        Panel::new(
            "(c) Acceleration, estimated",
            "acceleration θ̈ (unit/s²)",
            vec![Series::new(role, "", t.clone(), ys(&|e| e.acceleration))],
        ),
    ];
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
        "(d) Friction and disturbance, per unit of inertia",
        "disturbance Γ (unit/s²)",
        dist,
    ));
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
