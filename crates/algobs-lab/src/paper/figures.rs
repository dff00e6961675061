//! The paper's data figures (Figs. 2-4, 6-7 here, 9-14 in [`super::figures_closed`], with the
//! paper's numbers and panel letters) and two beyond it (Figs. B1, B2: files `figB1_...`,
//! `figB2_...`), from the runs; their captions are in [`super::captions`].

use super::captions::{caption, scenario};
use super::figures_closed::{closed_loop, finite_memory_voltage};
use super::runs::{mu_values, OpenLoopRun, PaperResults, FINITE_MEMORY_WINDOW};
use super::summary::Summary;
use crate::plot::{Figure, Panel, Role, Series};
use algobs::{CoulombEstimate, Estimate};

/// A figure of the report: the drawing, its number and caption, the claims it supports.
#[derive(Clone, Debug)]
pub struct PaperFigure {
    /// The drawing (its `name` is the file stem).
    pub figure: Figure,
    /// "Fig. 3" (the paper's number), or "Fig. B1" beyond the paper.
    pub label: String,
    /// What it shows and what it supports, with the numbers.
    pub caption: String,
    /// The claims it supports.
    pub claims: Vec<u8>,
    /// Beyond the paper (the finite-memory observer).
    pub beyond: bool,
}

fn ys(est: &[Estimate], f: fn(&Estimate) -> f64) -> Vec<f64> {
    est.iter()
        .map(|e| if e.ready { f(e) } else { f64::NAN })
        .collect()
}

fn mus(c: &[Option<CoulombEstimate>]) -> Vec<f64> {
    mu_values(c).iter().map(|m| m.unwrap_or(f64::NAN)).collect()
}

pub(super) fn minus(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(a, b)| a - b).collect()
}

const VEL: &str = "velocity θ̇ (rad/s)";
const ACC: &str = "acceleration θ̈ (rad/s²)";
const MU: &str = "Coulomb coefficient μ (rad/s²)";
const BD: &str = "backward difference";
const ALG: &str = "algebraic observer";

/// The paper's figures in its order (Figs. 2-4, 6-7, 9-14; Figs. 1, 5 and 8 are diagrams),
/// then the two beyond it.
pub fn figures(r: &PaperResults, s: &Summary) -> Vec<PaperFigure> {
    let (n, y) = (&r.open_noiseless, &r.open_noisy);
    let t = n.trajectory.t.clone();
    let ser = |role: Role, label: &str, v: Vec<f64>| Series::new(role, label, t.clone(), v);
    let truth = |label: &str, v: &[f64]| ser(Role::Truth, label, v.to_vec());
    let vel = |e: &[Estimate]| ys(e, |e| e.velocity);
    let acc = |e: &[Estimate]| ys(e, |e| e.acceleration);
    let span = (t[0], t[t.len() - 1]);
    let mu = r.config.mu;
    let true_mu = || Series::level(Role::Truth, "true μ", span, mu);
    let mu_err = |c: &[Option<CoulombEstimate>]| mus(c).iter().map(|m| m - mu).collect::<Vec<_>>();
    let (nt, yt) = (&n.trajectory, &y.trajectory);
    // Panels (e) and (f) of Figs. 3 and 4: both estimators' errors against the truth.
    let error_panels = |run: &OpenLoopRun, titles: [&str; 2]| {
        let tr = &run.trajectory;
        let pair = |f: fn(&Estimate) -> f64, truth: &[f64]| {
            vec![
                ser(
                    Role::BackwardDifference,
                    BD,
                    minus(&ys(&run.backward, f), truth),
                ),
                ser(Role::Algebraic, ALG, minus(&ys(&run.algebraic, f), truth)),
            ]
        };
        [
            Panel::error(
                titles[0],
                "θ̇ₑ − θ̇",
                "rad/s",
                pair(|e| e.velocity, &tr.omega),
            ),
            Panel::error(
                titles[1],
                "θ̈ₑ − θ̈",
                "rad/s²",
                pair(|e| e.acceleration, &tr.alpha),
            ),
        ]
    };
    let mut figs = Vec::new();
    let mut push = |key: &str, name: &str, fig: Figure| {
        let (label, caption, claims) = caption(key, r, s);
        figs.push(PaperFigure {
            figure: Figure {
                name: name.into(),
                ..fig
            },
            beyond: label.starts_with("Fig. B"),
            label,
            caption,
            claims,
        });
    };
    push(
        "2",
        "fig02_open_loop",
        Figure::new(
            "",
            scenario(r, "Open loop, no noise"),
            vec![
                Panel::new(
                    "(a) Input to the DC motor",
                    "input voltage V (V)",
                    vec![ser(Role::Measured, "", nt.input.clone())],
                ),
                Panel::new(
                    "(b) Response of the DC motor",
                    "position θ (rad)",
                    vec![ser(Role::Measured, "", nt.theta.clone())],
                ),
            ],
        ),
    );
    let [e3, f3] = error_panels(
        n,
        [
            "(e) Velocity error against the truth",
            "(f) Acceleration error against the truth",
        ],
    );
    push(
        "3",
        "fig03_noiseless_estimates",
        Figure::new(
            "",
            scenario(r, "Open loop, no noise"),
            vec![
                Panel::new(
                    "(a) Velocity",
                    VEL,
                    vec![
                        truth("true θ̇", &nt.omega),
                        ser(Role::BackwardDifference, BD, vel(&n.backward)),
                        ser(Role::Algebraic, ALG, vel(&n.algebraic)),
                    ],
                ),
                Panel::new(
                    "(b) Velocity difference, numerical − algebraic",
                    "θ̇ₙ − θ̇ₐ (rad/s)",
                    vec![ser(
                        Role::BackwardDifference,
                        "",
                        minus(&vel(&n.backward), &vel(&n.algebraic)),
                    )],
                ),
                Panel::new(
                    "(c) Acceleration",
                    ACC,
                    vec![
                        truth("true θ̈", &nt.alpha),
                        ser(Role::BackwardDifference, BD, acc(&n.backward)),
                        ser(Role::Algebraic, ALG, acc(&n.algebraic)),
                    ],
                ),
                Panel::new(
                    "(d) Acceleration difference, numerical − algebraic",
                    "θ̈ₙ − θ̈ₐ (rad/s²)",
                    vec![ser(
                        Role::BackwardDifference,
                        "",
                        minus(&acc(&n.backward), &acc(&n.algebraic)),
                    )],
                ),
                e3,
                f3,
            ],
        )
        .columns(2),
    );
    let noisy = scenario(r, "Open loop, position noise");
    let [e4, f4] = error_panels(y, ["(e) Velocity errors", "(f) Acceleration errors"]);
    push(
        "4",
        "fig04_noisy_estimates",
        Figure::new(
            "",
            noisy.clone(),
            vec![
                Panel::new(
                    "(a) Numerical velocity",
                    VEL,
                    vec![
                        truth("true", &yt.omega),
                        ser(Role::BackwardDifference, BD, vel(&y.backward)),
                    ],
                ),
                Panel::new(
                    "(b) Algebraic velocity",
                    VEL,
                    vec![
                        truth("true", &yt.omega),
                        ser(Role::Algebraic, ALG, vel(&y.algebraic)),
                    ],
                ),
                Panel::new(
                    "(c) Numerical acceleration",
                    ACC,
                    vec![
                        truth("true", &yt.alpha),
                        ser(Role::BackwardDifference, BD, acc(&y.backward)),
                    ],
                ),
                Panel::new(
                    "(d) Algebraic acceleration",
                    ACC,
                    vec![
                        truth("true", &yt.alpha),
                        ser(Role::Algebraic, ALG, acc(&y.algebraic)),
                    ],
                ),
                e4,
                f4,
            ],
        )
        .columns(2),
    );
    push(
        "6",
        "fig06_coulomb_noiseless",
        Figure::new(
            "",
            scenario(r, "Open loop, no noise"),
            vec![
                Panel::new(
                    "(a) Estimation of the Coulomb coefficient",
                    MU,
                    vec![
                        true_mu(),
                        ser(
                            Role::BackwardDifference,
                            "from numerical states",
                            mus(&n.coulomb_backward),
                        ),
                        ser(
                            Role::Algebraic,
                            "from algebraic states",
                            mus(&n.coulomb_algebraic),
                        ),
                    ],
                ),
                Panel::error(
                    "(b) Estimation error",
                    "μₑ − μ",
                    "rad/s²",
                    vec![
                        ser(
                            Role::BackwardDifference,
                            "from numerical states",
                            mu_err(&n.coulomb_backward),
                        ),
                        ser(
                            Role::Algebraic,
                            "from algebraic states",
                            mu_err(&n.coulomb_algebraic),
                        ),
                    ],
                ),
            ],
        ),
    );
    push(
        "7",
        "fig07_coulomb_noisy",
        Figure::new(
            "",
            noisy.clone(),
            vec![
                Panel::new(
                    "(a) Numerical estimation",
                    MU,
                    vec![
                        true_mu(),
                        ser(
                            Role::BackwardDifference,
                            "from numerical states",
                            mus(&y.coulomb_backward),
                        ),
                    ],
                ),
                Panel::new(
                    "(b) Algebraic estimation",
                    MU,
                    vec![
                        true_mu(),
                        ser(
                            Role::Algebraic,
                            "from algebraic states",
                            mus(&y.coulomb_algebraic),
                        ),
                    ],
                ),
                Panel::new(
                    "(c) Algebraic estimation error",
                    "μₑ − μ (rad/s²)",
                    vec![ser(Role::Algebraic, "", mu_err(&y.coulomb_algebraic))],
                ),
                Panel::error(
                    "(d) Both errors",
                    "μₑ − μ",
                    "rad/s²",
                    vec![
                        ser(
                            Role::BackwardDifference,
                            "numerical",
                            mu_err(&y.coulomb_backward),
                        ),
                        ser(Role::Algebraic, "algebraic", mu_err(&y.coulomb_algebraic)),
                    ],
                ),
            ],
        )
        .columns(2),
    );
    closed_loop(r, s, &mut push);
    let fm = format!("finite memory ({FINITE_MEMORY_WINDOW} s)");
    push(
        "B1",
        "figB1_finite_memory_noisy",
        Figure::new(
            "",
            noisy,
            vec![
                Panel::new(
                    "(a) Finite-memory velocity",
                    VEL,
                    vec![
                        truth("true", &yt.omega),
                        ser(Role::FiniteMemory, &fm, vel(&y.finite_memory)),
                    ],
                ),
                Panel::new(
                    "(b) Finite-memory acceleration",
                    ACC,
                    vec![
                        truth("true", &yt.alpha),
                        ser(Role::FiniteMemory, &fm, acc(&y.finite_memory)),
                    ],
                ),
                Panel::error(
                    "(c) Velocity errors",
                    "θ̇ₑ − θ̇",
                    "rad/s",
                    vec![
                        ser(Role::Algebraic, ALG, minus(&vel(&y.algebraic), &yt.omega)),
                        ser(
                            Role::FiniteMemory,
                            &fm,
                            minus(&vel(&y.finite_memory), &yt.omega),
                        ),
                    ],
                )
                .scale(crate::plot::Scale::Linear),
                Panel::error(
                    "(d) Acceleration errors",
                    "θ̈ₑ − θ̈",
                    "rad/s²",
                    vec![
                        ser(Role::Algebraic, ALG, minus(&acc(&y.algebraic), &yt.alpha)),
                        ser(
                            Role::FiniteMemory,
                            &fm,
                            minus(&acc(&y.finite_memory), &yt.alpha),
                        ),
                    ],
                )
                .scale(crate::plot::Scale::Linear),
            ],
        )
        .columns(2),
    );
    finite_memory_voltage(r, &mut push);
    figs
}

/// Figures also written as PNG for the README (every figure is, when the `png` feature is on).
pub const PNG_FIGURES: [&str; 4] = [
    "fig03_noiseless_estimates",
    "fig04_noisy_estimates",
    "fig07_coulomb_noisy",
    "fig14_voltage_noisy",
];
