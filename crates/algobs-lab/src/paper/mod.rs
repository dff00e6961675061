//! The paper's experiments as data: scenarios, runs, the numbers behind every claim, figures.
//!
//! - Open loop (paper Figs. 2-4, 6-7): the motor of ERRATA (`A = 61.14`, `B = 15.14`,
//!   `mu = 2.0`) from `theta(0) = 100`, `theta'(0) = 0`, driven by `V = 0.8 + 1.0 phi(t)` over
//!   2 s, sampled at 1 kHz, without noise and with position noise of standard deviation 1e-3.
//!   The algebraic observer and the backward difference see the same samples.
//! - Closed loop (Figs. 9-14): a quarter-turn rest-to-rest Bezier reference over `[0, 1] s`
//!   from rest at 0, PD with both poles at `-80 rad/s` and Coulomb compensation, each estimator
//!   closing its own loop, with and without noise.
//!
//! [`run`] produces a [`PaperResults`]; [`Summary`] holds the numbers written to `summary.json`;
//! [`claims()`] turns them into the rows of the report, each with a threshold fixed here, in
//! code, before any result is seen.

mod captions;
mod captions_loop;
mod claims;
mod drift;
mod figures;
mod figures_closed;
mod runs;
mod summary;

pub use captions::num;
pub(crate) use captions::rate;
pub use claims::{claims, half_step_explanation, Check, Claim, Status, NOT_EVALUATED};
pub use drift::{interval_friction, Drift, FirstEstimate};
pub use figures::{figures, PaperFigure, PNG_FIGURES};
pub use runs::{
    control_run, mu_errors, mu_values, open_loop_run, reversal_flagged_fraction, run, state_errors,
    ControlMetrics, ControlRun, InitialConditionCase, LoopEstimator, OpenLoopRun, PaperConfig,
    PaperResults, FINITE_MEMORY_WINDOW,
};
pub use summary::{
    ByEstimator, ControlLevel, ControlSummary, FiniteMemorySummary, FrictionNoiseless,
    FrictionNoisy, FrictionSummary, OpenNoiseless, OpenNoisy, OpenSummary, Summary,
};
