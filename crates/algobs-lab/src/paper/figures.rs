//! The paper's data figures (Figs. 2-4, 6-7 here, 9-14 in [`super::figures_closed`], with the
//! paper's numbers and panel letters) and two beyond it (Figs. B1, B2: files `figB1_...`,
//! `figB2_...`), from the runs; their captions are in [`super::captions`].

use super::captions::{caption, scenario};
use super::figures_closed::{closed_loop, finite_memory_voltage};
use super::runs::{mu_values, OpenLoopRun, PaperResults, FINITE_MEMORY_WINDOW};
use super::summary::Summary;
use crate::plot::{Figure, Panel, Role, Scale, Series};
use crate::simulate::Trajectory;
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

/// One of the two states drawn: which estimate, its axis, its symbol and unit (of the error
/// panels) and its truth.
struct State<'a> {
    of: fn(&Estimate) -> f64,
    axis: &'static str,
    symbol: &'static str,
    unit: &'static str,
    truth: &'a [f64],
}

fn velocity(tr: &Trajectory) -> State<'_> {
    State {
        of: |e| e.velocity,
        axis: VEL,
        symbol: "θ̇",
        unit: "rad/s",
        truth: &tr.omega,
    }
}

fn acceleration(tr: &Trajectory) -> State<'_> {
    State {
        of: |e| e.acceleration,
        axis: ACC,
        symbol: "θ̈",
        unit: "rad/s²",
        truth: &tr.alpha,
    }
}

/// An estimator's line: its role, label and estimates.
type Run<'a> = (Role, &'a str, &'a [Estimate]);
/// A Coulomb estimator's line.
type MuRun<'a> = (Role, &'a str, &'a [Option<CoulombEstimate>]);

/// The backward difference's and the algebraic observer's lines of a run.
fn both(run: &OpenLoopRun) -> [Run<'_>; 2] {
    [
        (Role::BackwardDifference, BD, &run.backward),
        (Role::Algebraic, ALG, &run.algebraic),
    ]
}

/// The Coulomb estimates from both estimators' states.
fn both_mu(run: &OpenLoopRun) -> [MuRun<'_>; 2] {
    [
        (
            Role::BackwardDifference,
            "from numerical states",
            &run.coulomb_backward,
        ),
        (
            Role::Algebraic,
            "from algebraic states",
            &run.coulomb_algebraic,
        ),
    ]
}

/// The paper's figures in its order (Figs. 2-4, 6-7, 9-14; Figs. 1, 5 and 8 are diagrams),
/// then the two beyond it.
pub fn figures(r: &PaperResults, s: &Summary) -> Vec<PaperFigure> {
    let (n, y) = (&r.open_noiseless, &r.open_noisy);
    let t = n.trajectory.t.clone();
    let ser = |role: Role, label: &str, v: Vec<f64>| Series::new(role, label, t.clone(), v);
    let span = (t[0], t[t.len() - 1]);
    let mu = r.config.mu;
    let mu_err = |c: &[Option<CoulombEstimate>]| mus(c).iter().map(|m| m - mu).collect::<Vec<_>>();
    let (nt, yt) = (&n.trajectory, &y.trajectory);
    // A state's truth (labelled `truth`) and the runs' estimates of it.
    let estimates = |title: &str, q: &State, truth: &str, runs: &[Run]| {
        let mut v = vec![ser(Role::Truth, truth, q.truth.to_vec())];
        v.extend(runs.iter().map(|&(role, l, e)| ser(role, l, ys(e, q.of))));
        Panel::new(title, q.axis, v)
    };
    // The runs' errors against the state's truth.
    let errors = |title: &str, q: &State, runs: &[Run]| {
        let v = runs
            .iter()
            .map(|&(role, l, e)| ser(role, l, minus(&ys(e, q.of), q.truth)));
        let quantity = format!("{}ₑ − {}", q.symbol, q.symbol);
        Panel::error(title, &quantity, q.unit, v.collect())
    };
    // The noiseless run's backward difference less its algebraic estimate.
    let difference = |title: &str, q: &State| {
        let d = minus(&ys(&n.backward, q.of), &ys(&n.algebraic, q.of));
        let axis = format!("{}ₙ − {}ₐ ({})", q.symbol, q.symbol, q.unit);
        Panel::new(title, axis, vec![ser(Role::BackwardDifference, "", d)])
    };
    // The true μ and the runs' estimates of it.
    let mu_estimates = |title: &str, runs: &[MuRun]| {
        let mut v = vec![Series::level(Role::Truth, "true μ", span, mu)];
        v.extend(runs.iter().map(|&(role, l, c)| ser(role, l, mus(c))));
        Panel::new(title, MU, v)
    };
    let mu_errors = |title: &str, runs: &[MuRun]| {
        let v = runs.iter().map(|&(role, l, c)| ser(role, l, mu_err(c)));
        Panel::error(title, "μₑ − μ", "rad/s²", v.collect())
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
    let (vn, an) = (velocity(nt), acceleration(nt));
    let panels = vec![
        estimates("(a) Velocity", &vn, "true θ̇", &both(n)),
        difference("(b) Velocity difference, numerical − algebraic", &vn),
        estimates("(c) Acceleration", &an, "true θ̈", &both(n)),
        difference("(d) Acceleration difference, numerical − algebraic", &an),
        errors("(e) Velocity error against the truth", &vn, &both(n)),
        errors("(f) Acceleration error against the truth", &an, &both(n)),
    ];
    let open = scenario(r, "Open loop, no noise");
    push(
        "3",
        "fig03_noiseless_estimates",
        Figure::new("", open.clone(), panels).columns(2),
    );
    let (vy, ay) = (velocity(yt), acceleration(yt));
    let [numerical, algebraic] = both(y);
    let panels = vec![
        estimates("(a) Numerical velocity", &vy, "true", &[numerical]),
        estimates("(b) Algebraic velocity", &vy, "true", &[algebraic]),
        estimates("(c) Numerical acceleration", &ay, "true", &[numerical]),
        estimates("(d) Algebraic acceleration", &ay, "true", &[algebraic]),
        errors("(e) Velocity errors", &vy, &both(y)),
        errors("(f) Acceleration errors", &ay, &both(y)),
    ];
    let noisy = scenario(r, "Open loop, position noise");
    push(
        "4",
        "fig04_noisy_estimates",
        Figure::new("", noisy.clone(), panels).columns(2),
    );
    let panels = vec![
        mu_estimates("(a) Estimation of the Coulomb coefficient", &both_mu(n)),
        mu_errors("(b) Estimation error", &both_mu(n)),
    ];
    push(
        "6",
        "fig06_coulomb_noiseless",
        Figure::new("", open, panels),
    );
    let [from_numerical, from_algebraic] = both_mu(y);
    let panels = vec![
        mu_estimates("(a) Numerical estimation", &[from_numerical]),
        mu_estimates("(b) Algebraic estimation", &[from_algebraic]),
        Panel::new(
            "(c) Algebraic estimation error",
            "μₑ − μ (rad/s²)",
            vec![ser(Role::Algebraic, "", mu_err(&y.coulomb_algebraic))],
        ),
        mu_errors(
            "(d) Both errors",
            &[
                (Role::BackwardDifference, "numerical", &y.coulomb_backward),
                (Role::Algebraic, "algebraic", &y.coulomb_algebraic),
            ],
        ),
    ];
    push(
        "7",
        "fig07_coulomb_noisy",
        Figure::new("", noisy.clone(), panels).columns(2),
    );
    closed_loop(r, s, &mut push);
    let fm = format!("finite memory ({FINITE_MEMORY_WINDOW} s)");
    let finite = (Role::FiniteMemory, &fm[..], &y.finite_memory[..]);
    let panels = vec![
        estimates("(a) Finite-memory velocity", &vy, "true", &[finite]),
        estimates("(b) Finite-memory acceleration", &ay, "true", &[finite]),
        errors("(c) Velocity errors", &vy, &[algebraic, finite]).scale(Scale::Linear),
        errors("(d) Acceleration errors", &ay, &[algebraic, finite]).scale(Scale::Linear),
    ];
    push(
        "B1",
        "figB1_finite_memory_noisy",
        Figure::new("", noisy, panels).columns(2),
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
