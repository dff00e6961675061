//! The paper's figures (Figs. 2-4, 6-7, 9-14) and two beyond it, from the runs.

use super::runs::{mu_values, PaperResults, FINITE_MEMORY_WINDOW};
use crate::plot::{Figure, Panel, Series};
use crate::simulate::ClosedLoopRun;
use algobs::{CoulombEstimate, Estimate};

fn ys(est: &[Estimate], f: fn(&Estimate) -> f64) -> Vec<f64> {
    est.iter()
        .map(|e| if e.ready { f(e) } else { f64::NAN })
        .collect()
}

fn mus(c: &[Option<CoulombEstimate>]) -> Vec<f64> {
    mu_values(c).iter().map(|m| m.unwrap_or(f64::NAN)).collect()
}

/// The paper's figures (Figs. 2-4, 6-7, 9-14; Figs. 1, 5 and 8 are diagrams).
pub fn figures(r: &PaperResults) -> Vec<Figure> {
    let n = &r.open_noiseless;
    let y = &r.open_noisy;
    let t = n.trajectory.t.clone();
    let s = |label: &str, v: Vec<f64>| Series::new(label, t.clone(), v);
    let diff = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(a, b)| a - b).collect::<Vec<_>>();
    let vel = |e: &[Estimate]| ys(e, |e| e.velocity);
    let acc = |e: &[Estimate]| ys(e, |e| e.acceleration);
    let mu = r.config.mu;
    let err_mu = |c: &[Option<CoulombEstimate>]| mus(c).iter().map(|m| m - mu).collect::<Vec<_>>();
    let mut figs = vec![
        Figure {
            name: "fig02_open_loop".into(),
            panels: vec![
                Panel::new(
                    "Fig. 2(a) Input to the DC motor",
                    "V [V]",
                    vec![s("V", n.trajectory.input.clone())],
                ),
                Panel::new(
                    "Fig. 2(b) Response of the DC motor",
                    "theta [rad]",
                    vec![s("theta", n.trajectory.theta.clone())],
                ),
            ],
        },
        Figure {
            name: "fig03_noiseless_estimates".into(),
            panels: vec![
                Panel::new(
                    "Fig. 3(a) Velocity: algebraic and numerical (no noise)",
                    "rad/s",
                    vec![
                        s("algebraic", vel(&n.algebraic)),
                        s("backward difference", vel(&n.backward)),
                    ],
                ),
                Panel::new(
                    "Fig. 3(b) Velocity difference, numerical - algebraic",
                    "rad/s",
                    vec![s("difference", diff(&vel(&n.backward), &vel(&n.algebraic)))],
                ),
                Panel::new(
                    "Fig. 3(c) Acceleration: algebraic and numerical (no noise)",
                    "rad/s^2",
                    vec![
                        s("algebraic", acc(&n.algebraic)),
                        s("backward difference", acc(&n.backward)),
                    ],
                ),
                Panel::new(
                    "Fig. 3(d) Acceleration difference, numerical - algebraic",
                    "rad/s^2",
                    vec![s("difference", diff(&acc(&n.backward), &acc(&n.algebraic)))],
                ),
            ],
        },
        Figure {
            name: "fig04_noisy_estimates".into(),
            panels: vec![
                Panel::new(
                    "Fig. 4(a) Numerical velocity (noise 1e-3)",
                    "rad/s",
                    vec![
                        s("backward difference", vel(&y.backward)),
                        s("true", y.trajectory.omega.clone()),
                    ],
                ),
                Panel::new(
                    "Fig. 4(b) Algebraic velocity (noise 1e-3)",
                    "rad/s",
                    vec![
                        s("algebraic", vel(&y.algebraic)),
                        s("true", y.trajectory.omega.clone()),
                    ],
                ),
                Panel::new(
                    "Fig. 4(c) Numerical acceleration (noise 1e-3)",
                    "rad/s^2",
                    vec![
                        s("backward difference", acc(&y.backward)),
                        s("true", y.trajectory.alpha.clone()),
                    ],
                ),
                Panel::new(
                    "Fig. 4(d) Algebraic acceleration (noise 1e-3)",
                    "rad/s^2",
                    vec![
                        s("algebraic", acc(&y.algebraic)),
                        s("true", y.trajectory.alpha.clone()),
                    ],
                ),
            ],
        },
        Figure {
            name: "fig06_coulomb_noiseless".into(),
            panels: vec![
                Panel::new(
                    "Fig. 6(a) Coulomb coefficient estimate (no noise)",
                    "mu [rad/s^2]",
                    vec![
                        s("algebraic states", mus(&n.coulomb_algebraic)),
                        s("numerical states", mus(&n.coulomb_backward)),
                    ],
                ),
                Panel::new(
                    "Fig. 6(b) Estimation error",
                    "rad/s^2",
                    vec![
                        s("algebraic states", err_mu(&n.coulomb_algebraic)),
                        s("numerical states", err_mu(&n.coulomb_backward)),
                    ],
                ),
            ],
        },
        Figure {
            name: "fig07_coulomb_noisy".into(),
            panels: vec![
                Panel::new(
                    "Fig. 7(a) Coulomb estimate from numerical states (noise 1e-3)",
                    "mu [rad/s^2]",
                    vec![s("numerical states", mus(&y.coulomb_backward))],
                ),
                Panel::new(
                    "Fig. 7(b) Coulomb estimate from algebraic states (noise 1e-3)",
                    "mu [rad/s^2]",
                    vec![s("algebraic states", mus(&y.coulomb_algebraic))],
                ),
                Panel::new(
                    "Fig. 7(c) Algebraic estimation error",
                    "rad/s^2",
                    vec![s("error", err_mu(&y.coulomb_algebraic))],
                ),
            ],
        },
    ];
    figs.push(Figure {
        name: "fig04b_finite_memory_noisy".into(),
        panels: vec![
            Panel::new(
                format!("Beyond the paper: finite-memory velocity, window {FINITE_MEMORY_WINDOW} s (noise 1e-3)"),
                "rad/s",
                vec![s("finite memory", vel(&y.finite_memory)), s("true", y.trajectory.omega.clone())],
            ),
            Panel::new(
                "Beyond the paper: finite-memory acceleration (noise 1e-3)",
                "rad/s^2",
                vec![s("finite memory", acc(&y.finite_memory)), s("true", y.trajectory.alpha.clone())],
            ),
        ],
    });
    {
        let fr = &r.control_finite_memory[1].run;
        figs.push(Figure {
            name: "fig14b_voltage_finite_memory_noisy".into(),
            panels: vec![Panel::new(
                "Beyond the paper: control voltage, PD on the finite-memory observer (noise 1e-3)",
                "V [V]",
                vec![Series::new(
                    "finite-memory PD",
                    fr.trajectory.t.clone(),
                    fr.command.clone(),
                )],
            )],
        });
    }
    for (i, (label, runs)) in [("no noise", &r.control[0]), ("noise 1e-3", &r.control[1])]
        .into_iter()
        .enumerate()
    {
        let (ta, tb) = (&runs[0].run, &runs[1].run);
        let ct = ta.trajectory.t.clone();
        let cs = |l: &str, v: Vec<f64>| Series::new(l, ct.clone(), v);
        let err = |r: &ClosedLoopRun| {
            r.reference
                .iter()
                .zip(&r.trajectory.theta)
                .map(|(a, b)| a - b)
                .collect::<Vec<_>>()
        };
        let (ft, fe, fv) = if i == 0 { (9, 10, 11) } else { (12, 13, 14) };
        let tag = if i == 0 { "noiseless" } else { "noisy" };
        figs.push(Figure {
            name: format!("fig{ft:02}_tracking_{tag}"),
            panels: vec![Panel::new(
                format!("Fig. {ft} Trajectory tracking ({label})"),
                "theta [rad]",
                vec![
                    cs("reference", ta.reference.clone()),
                    cs("numerical PD", tb.trajectory.theta.clone()),
                    cs("algebraic PD", ta.trajectory.theta.clone()),
                ],
            )],
        });
        figs.push(Figure {
            name: format!("fig{fe:02}_tracking_error_{tag}"),
            panels: vec![
                Panel::new(
                    format!("Fig. {fe}(a) Tracking error, numerical PD ({label})"),
                    "rad",
                    vec![cs("numerical PD", err(tb))],
                ),
                Panel::new(
                    format!("Fig. {fe}(b) Tracking error, algebraic PD ({label})"),
                    "rad",
                    vec![cs("algebraic PD", err(ta))],
                ),
            ],
        });
        figs.push(Figure {
            name: format!("fig{fv:02}_voltage_{tag}"),
            panels: vec![
                Panel::new(
                    format!("Fig. {fv}(a) Control voltage, numerical PD ({label})"),
                    "V [V]",
                    vec![cs("numerical PD", tb.command.clone())],
                ),
                Panel::new(
                    format!("Fig. {fv}(b) Control voltage, algebraic PD ({label})"),
                    "V [V]",
                    vec![cs("algebraic PD", ta.command.clone())],
                ),
            ],
        });
    }
    figs
}

/// Figures also written as PNG (for the README).
pub const PNG_FIGURES: [&str; 4] = [
    "fig03_noiseless_estimates",
    "fig04_noisy_estimates",
    "fig07_coulomb_noisy",
    "fig14_voltage_noisy",
];
