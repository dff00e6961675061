//! Identification of `A`, `B`, Coulomb friction and offset with modulating functions.
//!
//! ## Mathematics
//! Multiply `theta'' + B theta' + mu sign(theta') + c = A V` by a smooth `w` on a window
//! `[a, a + T]` with `w` and `w'` zero at both ends, integrate, and move the derivatives onto
//! `w` by parts (design notes, section 2):
//!
//! ```text
//! int w'' theta = A int w V + B int w' theta - mu int w sign(theta') - c int w
//! ```
//!
//! Every term is an integral of measured signals; the initial conditions of the window do not
//! appear and the data is never differentiated. Each window gives three such linear
//! equations in `(A, B, mu, c)`, one per modulating function ([`modulators`]). When the data
//! turns (almost) only one way, `int w sign(theta')` and `int w` are the same column: `mu` and
//! `c` cannot be separated, and only their combination is reported ([`Friction`]).
//!
//! ## Steps
//! [`identify`] runs them in this order; each module states its part of the derivation.
//!
//! 1. **Windows** (`windows.rs`): disjoint, of the same number of samples; those that hold a
//!    bad sample or a gap are left out.
//! 2. **Direction** of motion at each sample (`directions.rs`, [`directions`]): the sign of a
//!    short centred modulating-function velocity.
//! 3. **Equations** (`equations.rs`): the integrals of each window, with the quadrature and
//!    its end correction.
//! 4. **Start** (`gls.rs`): generalised least squares, each window whitened with its noise
//!    covariance under white position noise.
//! 5. **Instrumental variables** ([`iv`]): the instruments from the model simulated from the
//!    input alone ([`trajectory`]), the friction direction from the simulation where the data
//!    does not tell it reliably, the covariance by a delete-one-window jackknife.
//! 6. **Per direction** ([`PerDirection`]): viscous and Coulomb friction per direction when
//!    the data turns both ways, the same way.
//!
//! [`Identification::plausible`] refuses a model that is physically impossible or that the
//! log does not support (`verdict.rs`); [`Identification::physical`] gives the physical
//! parameters for a known gain (`physical.rs`).

mod directions;
mod equations;
mod gls;
pub mod iv;
pub mod json;
pub mod linalg;
mod modulator;
mod physical;
mod result;
pub mod sysid;
pub mod trajectory;
mod verdict;
mod windows;

pub use self::directions::{directions, noise_level};
pub use self::modulator::{modulators, Modulator};
pub use self::physical::{check_gain, BadGain, Physical};
pub use self::result::{
    Friction, Identification, IdentifyError, IdentifyOptions, PerDirection, PerDirectionStd, Std,
};
pub use self::verdict::{Implausible, GAIN_SIGMAS, MAX_RELATIVE_RESIDUAL, SIGN_SIGMAS};
pub use self::windows::{left_out_warning, window_for, MIN_WINDOW_SAMPLES};

use self::directions::{direction_fractions, directions_at};
use self::equations::{per_direction_row, Columns, System};
use self::gls::Fit;
use self::iv::Instruments;
use self::windows::Windows;
use crate::read::Log;

/// The smaller of the fractions of the samples moving forward and backward from which the
/// Coulomb friction and the offset are told apart.
const SEPARABLE: f64 = 0.02;

/// Identify the model from a log; see the module documentation.
pub fn identify(log: &Log, opts: &IdentifyOptions) -> Result<Identification, IdentifyError> {
    opts.check()?;
    let windows = Windows::of(log, opts)?;
    let dir = directions_at(log, opts.direction_window, windows.step);
    let fractions = direction_fractions(&dir);
    let mods = modulators(opts.order);
    let system = System::new(log, &dir, windows.spans, mods, opts.input_model);
    let instruments = opts.instruments.then(|| {
        Instruments::new(
            log,
            &system,
            opts.input_model,
            opts.direction_window,
            windows.step,
        )
    });
    let columns = if fractions[0].min(fractions[1]) >= SEPARABLE {
        Columns::Separate
    } else {
        Columns::Combined
    };
    let fit = fit(&system, instruments.as_ref(), columns).ok_or(IdentifyError::Singular)?;
    let per_direction = match columns {
        Columns::Separate => per_direction(&system, instruments.as_ref(), &fit),
        Columns::Combined => None,
    };
    Ok(Identification::from_fit(
        fit,
        columns,
        system.spans.len(),
        fractions,
        per_direction,
    ))
}

/// The model with one friction in `columns`: the least-squares start, then the
/// instrumental-variable passes when there are instruments.
fn fit(system: &System, instruments: Option<&Instruments>, columns: Columns) -> Option<Fit> {
    let start = gls::start(system, &|e| columns.row(e))?;
    Some(match instruments {
        Some(iv) => iv.refine(columns, start),
        None => start,
    })
}

/// The model with friction per direction, from the fit `single` of the separable model:
/// by instrumental variables, or by generalised least squares with its `B` where they fail
/// or there are none.
fn per_direction(
    system: &System,
    instruments: Option<&Instruments>,
    single: &Fit,
) -> Option<PerDirection> {
    instruments
        .and_then(|iv| iv.per_direction(Columns::Separate.model(&single.p)))
        .or_else(|| gls::gls(system, &per_direction_row, single.p[1]))
        .map(PerDirection::from_fit)
}
