//! The paper's claims as checks, each with a threshold fixed in code before any result is seen.

use super::summary::{ByEstimator, Summary};
use serde::Serialize;

/// One checked number of a claim.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Check {
    /// What is measured.
    pub what: String,
    /// The measured value.
    pub value: f64,
    /// The threshold, as text (`<= 1e-3`, `>= 30`).
    pub threshold: String,
    /// Whether the value meets the threshold.
    pub pass: bool,
}

/// One claim of the paper (ERRATA, "What the paper claims") with its checks.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Claim {
    /// Number in ERRATA's list.
    pub id: u8,
    /// The claim in words.
    pub statement: &'static str,
    /// Why the thresholds are what they are (fixed before looking at the results).
    pub justification: &'static str,
    /// The checks.
    pub checks: Vec<Check>,
    /// Figures that show it (file stems).
    pub figures: Vec<&'static str>,
    /// False when the configuration is not the paper's: the thresholds were set for the paper's
    /// motor, so the checks are shown but not judged.
    pub evaluated: bool,
    /// Why the claim fails, with the numbers (set where a failure is understood).
    pub explanation: Option<String>,
}

/// What the report says of a claim or a check.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Every threshold met.
    Pass,
    /// A threshold missed.
    Fail,
    /// Not judged: the configuration is not the paper's.
    NotEvaluated,
}

impl Status {
    /// The words of a table's cell (`not evaluated`: the reason is said once, above).
    pub fn cell(self) -> &'static str {
        match self {
            Status::NotEvaluated => "not evaluated",
            other => other.text(),
        }
    }

    /// The words of the report.
    pub fn text(self) -> &'static str {
        match self {
            Status::Pass => "pass",
            Status::Fail => "FAIL",
            Status::NotEvaluated => NOT_EVALUATED,
        }
    }
}

/// What the report says of the claims on a configuration other than the paper's.
pub const NOT_EVALUATED: &str = "not evaluated (thresholds set for the paper's motor)";

impl Claim {
    /// True when every check passes (whether or not the claim is evaluated).
    pub fn pass(&self) -> bool {
        self.checks.iter().all(|c| c.pass)
    }

    /// Pass, fail, or not evaluated.
    pub fn status(&self) -> Status {
        Self::judge(self.evaluated, self.pass())
    }

    /// The status of one of its checks.
    pub fn check_status(&self, c: &Check) -> Status {
        Self::judge(self.evaluated, c.pass)
    }

    fn judge(evaluated: bool, pass: bool) -> Status {
        match (evaluated, pass) {
            (false, _) => Status::NotEvaluated,
            (true, true) => Status::Pass,
            (true, false) => Status::Fail,
        }
    }
}

fn at_most(what: &str, value: f64, limit: f64) -> Check {
    Check {
        what: what.into(),
        value,
        threshold: format!("<= {limit:e}"),
        pass: value <= limit,
    }
}

fn at_least(what: &str, value: f64, limit: f64) -> Check {
    Check {
        what: what.into(),
        value,
        threshold: format!(">= {limit:e}"),
        pass: value >= limit,
    }
}

fn between(what: &str, value: f64, lo: f64, hi: f64) -> Check {
    Check {
        what: what.into(),
        value,
        threshold: format!("in [{lo:e}, {hi:e}]"),
        pass: value >= lo && value <= hi,
    }
}

/// The paper's claims, checked against the summary. The thresholds are constants of this
/// function, set from the paper's words before any result was seen, for the paper's
/// configuration; on any other ([`PaperConfig::is_paper`](super::PaperConfig::is_paper)) the
/// claims are not evaluated.
pub fn claims(s: &Summary) -> Vec<Claim> {
    let mut v = checked(s);
    let evaluated = s.config.is_paper();
    for c in &mut v {
        c.evaluated = evaluated;
        if c.id == 1 && evaluated && !c.pass() {
            c.explanation = Some(half_step_explanation(s));
        }
    }
    v
}

/// Why claim 1's velocity difference is above the paper's "order of 1e-3".
pub fn half_step_explanation(s: &Summary) -> String {
    let n = &s.open_loop.noiseless;
    let l = &n.backward_difference_half_step;
    format!(
        "The backward difference lags by half a step: its velocity error is h/2 θ'' = {h:e} s / 2 × {acc:.1} rad/s² = {pred:.2e} rad/s at t = {t:.3} s, where the acceleration is still large; the measured difference there is {diff:.2e} rad/s. \
         The paper's 'order of 1e-3' holds only once the acceleration has decayed (RMS of the difference over [0.05, 2] s: {rms:.1e} rad/s). \
         The algebraic velocity itself is exact to {alg:.1e} rad/s (max error against the truth on [0.05, 2] s): the difference is the backward difference's error.",
        h = s.config.step,
        acc = l.acceleration.abs(),
        pred = l.predicted_difference,
        t = l.t,
        diff = l.difference,
        rms = n.velocity_rms_difference,
        alg = n.velocity_max_abs_error,
    )
}

fn checked(s: &Summary) -> Vec<Claim> {
    let o = &s.open_loop;
    let f = &s.friction;
    let c = &s.control;
    let ratio = |b: &ByEstimator| b.backward_difference / b.algebraic;
    vec![
        Claim {
            id: 1,
            statement: "Without noise the algebraic velocity matches the numerical derivative to about 1e-3; the acceleration differs more, because the numerical method differentiates twice.",
            justification: "'Of the order of 1e-3' is read as within a factor 10 either side: [1e-4, 1e-2]. 'Differs more': the acceleration difference must exceed the velocity difference. Also the algebraic estimate must be the accurate one: its own errors within the limits set for a noiseless observer (2e-3 rad/s, 0.1 rad/s² on [0.05, 2] s).",
            checks: vec![
                between("max abs velocity difference on [0.05, 2] s (rad/s)", o.noiseless.velocity_max_abs_difference, 1e-4, 1e-2),
                at_least(
                    "acceleration difference / velocity difference",
                    o.noiseless.acceleration_max_abs_difference / o.noiseless.velocity_max_abs_difference,
                    1.0,
                ),
                at_most("algebraic max velocity error on [0.05, 2] s (rad/s)", o.noiseless.velocity_max_abs_error, 2e-3),
                at_most("algebraic max acceleration error on [0.05, 2] s (rad/s²)", o.noiseless.acceleration_max_abs_error, 0.1),
            ],
            evaluated: true,
            explanation: None,
            figures: vec!["fig03_noiseless_estimates"],
        },
        Claim {
            id: 2,
            statement: "With position noise of standard deviation 1e-3, numerical derivatives are useless (the acceleration especially) while the algebraic estimates stay accurate without any filter.",
            justification: "Set before the runs: algebraic velocity RMS <= 0.03 rad/s and 30x better than the backward difference; acceleration RMS <= 0.3 rad/s² and 1000x better (RMS over [0.1, 2] s).",
            checks: vec![
                at_most("algebraic velocity RMS error (rad/s)", o.noisy.velocity_rms_error.algebraic, 0.03),
                at_least("backward / algebraic velocity RMS", ratio(&o.noisy.velocity_rms_error), 30.0),
                at_most("algebraic acceleration RMS error (rad/s²)", o.noisy.acceleration_rms_error.algebraic, 0.3),
                at_least("backward / algebraic acceleration RMS", ratio(&o.noisy.acceleration_rms_error), 1000.0),
            ],
            evaluated: true,
            explanation: None,
            figures: vec!["fig04_noisy_estimates"],
        },
        Claim {
            id: 3,
            statement: "The Coulomb coefficient estimated with algebraic states is right from (almost) the start and stays right; with numerical states it is wrong until the trajectory ends, and with noise it is unreadable.",
            justification: "'Right': error <= 1e-3 after 0.5 s and <= 5 % of μ from 0.05 s on ('almost the start'). 'Wrong until the trajectory ends': the backward-difference error during the move [0.05, 1] s exceeds 5 % of μ. 'Unreadable': with noise, the backward-difference RMS error is 1000x the algebraic one, which is <= 0.3.",
            checks: vec![
                at_most("algebraic μ max error on [0.5, 2] s", f.noiseless.mu_max_abs_error_after_0_5s.algebraic, 1e-3),
                at_most("algebraic μ max error on [0.05, 2] s", f.noiseless.mu_max_abs_error.algebraic, 0.05 * f.mu),
                at_least("backward-difference μ max error on [0.05, 1] s", f.noiseless.mu_max_abs_error_during_move.backward_difference, 0.05 * f.mu),
                at_most("algebraic μ RMS error with noise", f.noisy.mu_rms_error.algebraic, 0.3),
                at_least("backward / algebraic μ RMS with noise", ratio(&f.noisy.mu_rms_error), 1000.0),
            ],
            evaluated: true,
            explanation: None,
            figures: vec!["fig06_coulomb_noiseless", "fig07_coulomb_noisy"],
        },
        Claim {
            id: 4,
            statement: "In PD control both methods track alike without noise; with noise the numerical PD's voltage is rough and would saturate the amplifier, the algebraic PD's is smooth with less effort.",
            justification: "Set before the runs: noiseless tracking RMS within 10 %; with noise within 1.5x, backward-difference voltage total variation >= 10x the algebraic one, algebraic voltage never at the limit, and (Fig. 14a) the backward-difference voltage reaches the limit. Compensation must reduce the tracking error (sign check).",
            checks: vec![
                at_most(
                    "noiseless tracking RMS: abs(algebraic / backward - 1)",
                    (c.noiseless.tracking_rms_error.algebraic / c.noiseless.tracking_rms_error.backward_difference - 1.0).abs(),
                    0.1,
                ),
                at_most(
                    "noisy tracking RMS: algebraic / backward",
                    c.noisy.tracking_rms_error.algebraic / c.noisy.tracking_rms_error.backward_difference,
                    1.5,
                ),
                at_least("noisy voltage total variation: backward / algebraic", ratio(&c.noisy.voltage_total_variation), 10.0),
                at_most("noisy algebraic saturated fraction", c.noisy.saturated_fraction.algebraic, 0.0),
                at_least("noisy backward-difference saturated fraction", c.noisy.saturated_fraction.backward_difference, 1e-3),
                at_most(
                    "algebraic tracking RMS with / without compensation",
                    c.noiseless.tracking_rms_error.algebraic / c.uncompensated_tracking_rms_error.algebraic,
                    1.0,
                ),
            ],
            evaluated: true,
            explanation: None,
            figures: vec![
                "fig09_tracking_noiseless",
                "fig10_tracking_error_noiseless",
                "fig11_voltage_noiseless",
                "fig12_tracking_noisy",
                "fig13_tracking_error_noisy",
                "fig14_voltage_noisy",
            ],
        },
        Claim {
            id: 5,
            statement: "The method is independent of initial conditions, robust to the constant (Coulomb) disturbance and to zero-mean noise, and needs no filter and no special input.",
            justification: "The noiseless limits of claim 1 (2e-3 rad/s, 0.1 rad/s² on [0.05, 2] s) must hold for every initial state and Coulomb value tried (θ(0) from -1000 to 100, θ̇(0) from 0 to 20, μ from 0 to 10), with the same unfiltered observer; noise: claim 2.",
            checks: vec![
                at_most(
                    "worst max velocity error over the cases (rad/s)",
                    s.initial_conditions.iter().map(|c| c.velocity_max_abs_error).fold(0.0, f64::max),
                    2e-3,
                ),
                at_most(
                    "worst max acceleration error over the cases (rad/s²)",
                    s.initial_conditions.iter().map(|c| c.acceleration_max_abs_error).fold(0.0, f64::max),
                    0.1,
                ),
            ],
            evaluated: true,
            explanation: None,
            figures: vec!["fig02_open_loop"],
        },
    ]
}
