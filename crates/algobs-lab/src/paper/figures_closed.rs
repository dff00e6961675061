//! The closed-loop figures: the paper's Figs. 9-14 and, beyond it, Fig. B2 (the loop closed
//! on the finite-memory observer); their captions are in [`super::captions`].

use super::captions::{num, scenario};
use super::drift::LAST;
use super::figures::minus;
use super::runs::PaperResults;
use super::summary::Summary;
use crate::plant::Plant;
use crate::plot::{Figure, Panel, Role, Series};
use crate::simulate::ClosedLoopRun;

/// What adds a figure to the report: its caption key, file stem and drawing.
pub(super) type Push<'a> = dyn FnMut(&str, &str, Figure) + 'a;

/// Figs. 9-14: tracking, tracking errors and voltages, without and with noise.
pub(super) fn closed_loop(r: &PaperResults, s: &Summary, push: &mut Push) {
    let limit = Plant::new(r.config.params().expect("validated")).limit;
    for (i, runs) in r.control.iter().enumerate() {
        let (ta, tb) = (&runs[0].run, &runs[1].run);
        let ct = ta.trajectory.t.clone();
        let cs = |role: Role, l: &str, v: Vec<f64>| Series::new(role, l, ct.clone(), v);
        let err = |r: &ClosedLoopRun| minus(&r.reference, &r.trajectory.theta);
        let (ft, fe, fv) = if i == 0 { (9, 10, 11) } else { (12, 13, 14) };
        let drift = if i == 0 {
            &s.control.noiseless.algebraic_drift
        } else {
            &s.control.noisy.algebraic_drift
        };
        let tag = if i == 0 { "noiseless" } else { "noisy" };
        let title = scenario(
            r,
            if i == 0 {
                "Closed loop, no noise"
            } else {
                "Closed loop, position noise"
            },
        );
        push(
            &ft.to_string(),
            &format!("fig{ft:02}_tracking_{tag}"),
            Figure::new(
                "",
                title.clone(),
                vec![Panel::new(
                    "Trajectory tracking",
                    "position θ (rad)",
                    vec![
                        cs(Role::Reference, "reference θ*", ta.reference.clone()),
                        cs(
                            Role::BackwardDifference,
                            "numerical PD",
                            tb.trajectory.theta.clone(),
                        ),
                        cs(Role::Algebraic, "algebraic PD", ta.trajectory.theta.clone()),
                    ],
                )],
            ),
        );
        push(
            &fe.to_string(),
            &format!("fig{fe:02}_tracking_error_{tag}"),
            Figure::new(
                "",
                title.clone(),
                vec![
                    Panel::new(
                        "(a) Tracking error with the numerical PD",
                        "tracking error θ* − θ (rad)",
                        vec![cs(Role::BackwardDifference, "", err(tb))],
                    ),
                    Panel::new(
                        format!(
                            "(b) Tracking error with the algebraic PD: {} {} rad (mean of the last {} s)",
                            if drift.friction_changes_later > 0 {
                                "drifts to"
                            } else {
                                "ends at"
                            },
                            num(drift.tracking_error_at_end),
                            num(LAST)
                        ),
                        "tracking error θ* − θ (rad)",
                        vec![cs(Role::Algebraic, "", err(ta))],
                    ),
                ],
            )
            .shared_y(),
        );
        let lim = |v: f64, l: &str| Series::level(Role::Limit, l, (ct[0], ct[ct.len() - 1]), v);
        let volt = |role: Role, run: &ClosedLoopRun| {
            let mut v = vec![cs(role, "", run.command.clone())];
            if i == 1 {
                v.push(lim(limit, &format!("amplifier limit ±{limit} V")));
                v.push(lim(-limit, ""));
            }
            v
        };
        push(
            &fv.to_string(),
            &format!("fig{fv:02}_voltage_{tag}"),
            Figure::new(
                "",
                title,
                vec![
                    Panel::new(
                        "(a) Input voltage with the numerical PD",
                        "input voltage V (V)",
                        volt(Role::BackwardDifference, tb),
                    ),
                    Panel::new(
                        "(b) Input voltage with the algebraic PD",
                        "input voltage V (V)",
                        volt(Role::Algebraic, ta),
                    ),
                ],
            )
            .shared_y(),
        );
    }
}

/// Fig. B2: the voltage of the loop closed on the finite-memory observer, with noise.
pub(super) fn finite_memory_voltage(r: &PaperResults, push: &mut Push) {
    let limit = Plant::new(r.config.params().expect("validated")).limit;
    let fr = &r.control_finite_memory[1].run;
    let ft = fr.trajectory.t.clone();
    let lim = |v: f64, l: &str| Series::level(Role::Limit, l, (ft[0], ft[ft.len() - 1]), v);
    push(
        "B2",
        "figB2_voltage_finite_memory_noisy",
        Figure::new(
            "",
            scenario(r, "Closed loop, position noise"),
            vec![Panel::new(
                "Input voltage with the PD on the finite-memory observer",
                "input voltage V (V)",
                vec![
                    Series::new(
                        Role::FiniteMemory,
                        "finite-memory PD",
                        ft.clone(),
                        fr.command.clone(),
                    ),
                    lim(limit, &format!("amplifier limit ±{limit} V")),
                    lim(-limit, ""),
                ],
            )],
        ),
    );
}
