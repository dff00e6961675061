//! Instrumental variables: the passes after the least-squares start (`gls.rs`).
//!
//! Least squares on the windows' equations is biased under position noise, and its intervals
//! are too narrow. Measured over 60 seeds on the paper's motor (10 s at 1 kHz with reversals,
//! `tests/identify_honest.rs`), the bias comes almost all from the friction column: the
//! direction estimate is wrong near every reversal and often elsewhere
//! (`directions.rs`), and its smoothed copy of the velocity leaks into `B` and `A`
//! (errors in variables: -3.5 % in `A` at position noise 5e-2). With the true direction
//! given, least squares is unbiased to 0.2 % (the position noise in `int w' theta` matters
//! far less). So the passes correct the direction and the instruments, twice, each from the
//! last estimate:
//!
//! 1. **Simulate** the current model `omega' = A V - B omega - mu sign(omega) - c` from the
//!    input alone (no measured position: [`simulate`], exact per piece, Karnopp's stick).
//! 2. **Friction column**: `int w sigma` with `sigma` the simulation's direction (and, at
//!    rest, the fraction `(A V - c)/mu` of `mu` that holds the motor), integrated exactly
//!    between its switches ([`Simulated::signed_integral`]), except where the data tells
//!    the direction reliably (the direction velocity more than 3 of its noise standard
//!    deviations from zero, the noise level from fourth differences,
//!    [`super::noise_level`]), the simulation is moving and not within 1.5 samples of a
//!    turn: there the data's sign overrules (a model that drifts from a real motor, as on
//!    EMPS, where the simulated turns are a few ms off and the simulation's direction alone
//!    gives Fv 193 instead of 200).
//! 3. **Instruments** `Z`: the same rows built from the simulated trajectory (noise free, so
//!    uncorrelated with the equation errors, yet correlated with the regressors), whitened
//!    like the data's; the just-identified IV estimate `p = (Z'X)^-1 Z'y` ([`iv_fit`]). The
//!    instruments from a simulated model are the refined IV of Young (Söderström and Stoica,
//!    *System Identification*, ch. 8): consistent for any instrument model, efficient when
//!    it is the true one.
//!
//! Covariance: the delete-one-window jackknife
//! `V = (G-1)/G sum_g (p_(g) - p_.)(p_(g) - p_.)'` ([`iv_fit`]), a window-clustered
//! estimate: the windows share no noise (white position noise, disjoint windows), the three
//! equations of a window do, and the deterministic model errors (friction at reversals)
//! enter as scatter over windows. Least squares' `s^2 (X'X)^-1` ignores both. With 20
//! windows the jackknife is less optimistic than the clustered sandwich (measured over 300
//! seeds at noise 1e-2: sd over scatter 1.03, 1.03, 0.96 for A, B, coulomb against 1.00,
//! 0.95, 0.94).
//!
//! The model with friction per direction ([`super::PerDirection`]) is identified the same
//! way, in one pass from the single-friction model's simulation: least squares on the data's
//! directions gives B per direction -93 % and coulomb per direction +2200 % at noise 5e-2,
//! since the noisy direction selects the very increments `int w 1{+-} dtheta` it is
//! computed from.

use super::directions::reliable_directions;
use super::equations::{equation, per_direction_row, Columns, Equation, System};
use super::gls::{Fit, Whitening};
use super::linalg::inverse;
use super::modulator::Modulator;
use super::trajectory::{simulate, Simulated};
use crate::read::Log;
use algobs::InputModel;

/// Instrumental-variable passes after the least-squares start.
const IV_PASSES: usize = 2;

/// Within this many sample steps of a turn of the simulation, the simulation's direction is
/// taken over the data's (the sub-sample time of the turn; [`Instruments::mixed_sign`]).
const TURN_STEPS: f64 = 1.5;

/// Sub-steps per sample interval of the instruments' simulation.
const IV_SUBSTEPS: usize = 8;

/// What the passes use of the data: the log, its windows' equations, how the input acts
/// between samples, where the data tells the direction ([`reliable_directions`]) and the
/// half width (s) around a simulated turn where it does not decide.
pub(super) struct Instruments<'a> {
    log: &'a Log,
    system: &'a System,
    input_model: InputModel,
    reliable: Vec<f64>,
    half: f64,
}

impl<'a> Instruments<'a> {
    /// For the equations `system` of `log`, with the direction window (s) and the typical step
    /// `h` (s) of the identification.
    pub fn new(
        log: &'a Log,
        system: &'a System,
        input_model: InputModel,
        direction_window: f64,
        h: f64,
    ) -> Self {
        Self {
            log,
            system,
            input_model,
            reliable: reliable_directions(log, direction_window, h),
            half: TURN_STEPS * h,
        }
    }

    /// [`IV_PASSES`] passes from the fit `start` in the columns `columns`, each from the last
    /// estimate; a pass that fails (a model that cannot be simulated, a singular `Z'X`)
    /// keeps the estimate so far.
    pub fn refine(&self, columns: Columns, start: Fit) -> Fit {
        let mut best = start;
        for _ in 0..IV_PASSES {
            match self.pass(columns, columns.model(&best.p)) {
                Some(next) => best = next,
                None => break,
            }
        }
        best
    }

    /// One pass: simulate the model `p = [A, B, mu, c]` from the input, build each window's
    /// equations from the simulated position and direction, and use their rows (whitened
    /// like the data's) as instruments; the data's rows take the friction direction of
    /// [`Self::mixed_sign`].
    fn pass(&self, columns: Columns, p: [f64; 4]) -> Option<Fit> {
        let (simulated, sim) = self.simulate(p)?;
        let dir = simulated.directions();
        let t = &self.log.t;
        self.fit_windows(p[1], |block, (lo, hi)| {
            // The data's equations with the simulated friction direction (exact integrals).
            let raw = block
                .iter()
                .zip(&self.system.mods)
                .map(|(e, &md)| {
                    columns.row(&Equation {
                        f_sign: self.mixed_sign(&simulated, md, (lo, hi)),
                        noise_w2: Vec::new(),
                        noise_w1: Vec::new(),
                        ..*e
                    })
                })
                .collect();
            // The instruments: the same rows of the simulated trajectory.
            let inst = self
                .system
                .mods
                .iter()
                .map(|&md| {
                    let mut e = equation(&sim, &dir, lo, hi, md, self.input_model);
                    e.f_sign = simulated.signed_integral(md, t[lo], t[hi]);
                    columns.row(&e)
                })
                .collect();
            (raw, inst)
        })
    }

    /// The model with friction per direction, in one pass with the single-friction model `p`
    /// as the instruments' simulation (any instrument model keeps IV consistent). The
    /// direction of the data's rows is the simulation's, overruled by the data's sign as in
    /// [`Self::mixed_sign`] (per sample: the forward/backward shares of `int w 1{+-} dtheta`
    /// and `int w 1{+-}` need one); the instruments' rows use the simulation's own direction
    /// and trajectory.
    pub fn per_direction(&self, p: [f64; 4]) -> Option<Fit> {
        let (simulated, sim) = self.simulate(p)?;
        let own = simulated.directions();
        let mixed: Vec<f64> = (0..self.log.len())
            .map(|i| {
                self.data_sign(&simulated, i, own[i] != 0.0)
                    .unwrap_or(own[i])
            })
            .collect();
        let mods = &self.system.mods;
        self.fit_windows(p[1], |_, (lo, hi)| {
            let rows = |log: &Log, dir: &[f64]| {
                mods.iter()
                    .map(|&md| per_direction_row(&equation(log, dir, lo, hi, md, self.input_model)))
                    .collect()
            };
            (rows(self.log, &mixed), rows(&sim, &own))
        })
    }

    /// The model `p` simulated from the log's input, and as a log (its position for the
    /// log's).
    fn simulate(&self, p: [f64; 4]) -> Option<(Simulated, Log)> {
        let log = self.log;
        let simulated = simulate(&log.t, &log.input, p, self.input_model, IV_SUBSTEPS)?;
        let sim = Log::from_columns(log.t.clone(), simulated.theta.clone(), log.input.clone());
        Some((simulated, sim))
    }

    /// The IV fit of the windows whose data's rows and instruments' rows `rows` gives (for a
    /// window's equations and span), each window whitened for the viscous coefficient `b`;
    /// `None` where it is singular or not finite.
    fn fit_windows(
        &self,
        b: f64,
        rows: impl Fn(&[Equation], (usize, usize)) -> (Vec<Vec<f64>>, Vec<Vec<f64>>),
    ) -> Option<Fit> {
        let mut blocks = Vec::with_capacity(self.system.spans.len());
        for (block, span) in self.system.windows() {
            let l = Whitening::of(block, b)?;
            let (raw, inst) = rows(block, span);
            blocks.push(Block {
                x: l.rows(&raw),
                z: l.rows(&inst),
                y: l.lhs(block),
            });
        }
        let (p, cov, rms, y_rms) = iv_fit(&blocks)?;
        p.iter().all(|v| v.is_finite()).then_some(Fit {
            p,
            cov,
            residual_rms: rms,
            relative_residual: rms / y_rms,
        })
    }

    /// The data's sign at sample `i` where it overrules the simulation, which is `moving`
    /// there: where it is reliable and the simulation does not turn within `half` of it.
    fn data_sign(&self, sim: &Simulated, i: usize, moving: bool) -> Option<f64> {
        let (d, t) = (self.reliable[i], self.log.t[i]);
        (!d.is_nan() && moving && !sim.turns_within(t - self.half, t + self.half)).then_some(d)
    }

    /// `int w sigma` over the window `lo..=hi` for the friction direction that takes the
    /// data's sign where it is reliable and the simulation's `sigma` elsewhere: the
    /// simulation's exact integral plus the trapezoid of `w (sign - sigma_sim)` at the samples
    /// where the data decides ([`Self::data_sign`]; zero wherever the two agree, so exact
    /// there). Within `half` ([`TURN_STEPS`] sample steps) of a turn of the simulation, and
    /// while the simulation is at rest, the simulation decides: the data's sign cannot place
    /// a turn within a sample nor tell the friction that holds a motor at rest, and its
    /// trapezoid would bring back the quadrature error the exact integral removes. Elsewhere
    /// a reliable data sign overrules the simulation (a model that drifts from the motor, as
    /// on a real rig: on EMPS the two disagree on about 6 samples around each of the 32
    /// simulated turns, all within 10 ms of one).
    fn mixed_sign(&self, sim: &Simulated, md: Modulator, (lo, hi): (usize, usize)) -> f64 {
        let t = &self.log.t;
        let (t0, t1) = (t[lo], t[hi]);
        let span = t1 - t0;
        let diff = |i: usize| {
            let own = sim.sigma_at(t[i]);
            match self.data_sign(sim, i, own.abs() >= 1.0) {
                Some(d) => md.eval(((t[i] - t0) / span).clamp(0.0, 1.0)).0 * (d - own),
                None => 0.0,
            }
        };
        let corr: f64 = (lo..hi)
            .map(|j| 0.5 * (diff(j) + diff(j + 1)) * (t[j + 1] - t[j]))
            .sum();
        sim.signed_integral(md, t0, t1) + corr
    }
}

/// An IV fit: estimate, covariance, residual RMS, RMS of `y`.
pub type IvFit = (Vec<f64>, Vec<Vec<f64>>, f64, f64);

/// One window's whitened equations: regressor rows `x`, instrument rows `z`, left-hand sides
/// `y`.
pub struct Block {
    /// Regressors, one row per equation.
    pub x: Vec<Vec<f64>>,
    /// Instruments, same shape.
    pub z: Vec<Vec<f64>>,
    /// Left-hand sides.
    pub y: Vec<f64>,
}

/// The just-identified IV estimate `p = (Z'X)^-1 Z'y` over all rows, and its covariance by
/// the delete-one-window jackknife (the windows share no noise; the equations of one window
/// do, with a covariance that the whitening models only for white position noise):
///
/// ```text
/// p_(g) = (Z'X - Z_g'X_g)^-1 (Z'y - Z_g'y_g),   V = (G-1)/G sum_g (p_(g) - p_.)(p_(g) - p_.)'
/// ```
///
/// (`G` windows, `p_.` the mean of the `p_(g)`): asymptotically the window-clustered sandwich
/// `(Z'X)^-1 [sum_g u_g u_g'] (Z'X)^-T`, `u_g = Z_g' e_g`, and with few windows (20 in a
/// 10 s log) less optimistic than it. Columns are scaled to unit norm for conditioning.
/// Returns the estimate, the covariance, the residual RMS and the RMS of `y`; `None` when
/// a `Z'X` is singular or `N <= K`, `G < 2`.
pub fn iv_fit(blocks: &[Block]) -> Option<IvFit> {
    let k = blocks.first()?.x.first()?.len();
    let rows: usize = blocks.iter().map(|b| b.y.len()).sum();
    let g = blocks.len();
    if rows <= k || g < 2 {
        return None;
    }
    let norm = |get: &dyn Fn(&Block) -> &Vec<Vec<f64>>, c: usize| {
        let s: f64 = blocks
            .iter()
            .flat_map(|b| get(b).iter().map(move |r| r[c] * r[c]))
            .sum();
        if s > 0.0 {
            s.sqrt()
        } else {
            1.0
        }
    };
    let sx: Vec<f64> = (0..k).map(|c| norm(&|b: &Block| &b.x, c)).collect();
    let sz: Vec<f64> = (0..k).map(|c| norm(&|b: &Block| &b.z, c)).collect();
    let mut q = vec![vec![0.0; k]; k];
    let mut zy = vec![0.0; k];
    let mut per_block = Vec::with_capacity(g);
    for b in blocks {
        let mut qg = vec![vec![0.0; k]; k];
        let mut zyg = vec![0.0; k];
        for ((xr, zr), &y) in b.x.iter().zip(&b.z).zip(&b.y) {
            for i in 0..k {
                zyg[i] += zr[i] / sz[i] * y;
                for j in 0..k {
                    qg[i][j] += zr[i] / sz[i] * xr[j] / sx[j];
                }
            }
        }
        for i in 0..k {
            zy[i] += zyg[i];
            for j in 0..k {
                q[i][j] += qg[i][j];
            }
        }
        per_block.push((qg, zyg));
    }
    let qi = inverse(&q)?;
    let ps: Vec<f64> = (0..k)
        .map(|i| (0..k).map(|j| qi[i][j] * zy[j]).sum())
        .collect();
    let p: Vec<f64> = ps.iter().zip(&sx).map(|(p, s)| p / s).collect();
    let (mut rss, mut yss) = (0.0, 0.0);
    for b in blocks {
        for (xr, &y) in b.x.iter().zip(&b.y) {
            let e = y - xr.iter().zip(&p).map(|(x, p)| x * p).sum::<f64>();
            rss += e * e;
            yss += y * y;
        }
    }
    // Delete-one-window jackknife: p_(g) from all windows but g.
    let mut reps = Vec::with_capacity(g);
    for (qg, zyg) in &per_block {
        let q1: Vec<Vec<f64>> = (0..k)
            .map(|i| (0..k).map(|j| q[i][j] - qg[i][j]).collect())
            .collect();
        let qi = inverse(&q1)?;
        reps.push(
            (0..k)
                .map(|i| (0..k).map(|j| qi[i][j] * (zy[j] - zyg[j])).sum::<f64>() / sx[i])
                .collect::<Vec<f64>>(),
        );
    }
    let gm = g as f64;
    let mean: Vec<f64> = (0..k)
        .map(|i| reps.iter().map(|r| r[i]).sum::<f64>() / gm)
        .collect();
    let cov: Vec<Vec<f64>> = (0..k)
        .map(|i| {
            (0..k)
                .map(|j| {
                    (gm - 1.0) / gm
                        * reps
                            .iter()
                            .map(|r| (r[i] - mean[i]) * (r[j] - mean[j]))
                            .sum::<f64>()
                })
                .collect()
        })
        .collect();
    let n = rows as f64;
    Some((p, cov, (rss / n).sqrt(), (yss / n).sqrt()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// `y = 2 x1 - 3 x2 + e`, with `x2` measured with an error correlated with `e` (errors in
    /// variables) and the noise shared within windows of 3 rows: IV with the error-free `x2`
    /// as instrument is unbiased where least squares is not, and the window jackknife matches
    /// the scatter over repetitions (a factor `1/(G-1)` for `(G-1)/G`, or rows left out one
    /// at a time instead of windows, would not).
    #[test]
    fn iv_is_unbiased_and_its_jackknife_matches_the_scatter() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let mut normal = move || {
            let (u1, u2): (f64, f64) = (rng.random::<f64>().max(1e-300), rng.random());
            (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
        };
        let reps = 400;
        let (mut est, mut var, mut ols) = (Vec::new(), Vec::new(), Vec::new());
        let (mut est0, mut var0) = (Vec::new(), Vec::new());
        for _ in 0..reps {
            let mut blocks = Vec::new();
            for _ in 0..30 {
                let shared = normal();
                let mut b = Block {
                    x: Vec::new(),
                    z: Vec::new(),
                    y: Vec::new(),
                };
                for _ in 0..3 {
                    let (x1, x2) = (1.0 + normal(), normal());
                    let e = 0.5 * normal() + 0.7 * shared;
                    let d = 0.4 * e + 0.3 * normal();
                    b.y.push(2.0 * x1 - 3.0 * x2 + e);
                    b.x.push(vec![x1, x2 + d]);
                    b.z.push(vec![x1, x2]);
                }
                blocks.push(b);
            }
            let (p, cov, _, _) = iv_fit(&blocks).unwrap();
            est.push(p[1]);
            var.push(cov[1][1]);
            est0.push(p[0]);
            var0.push(cov[0][0]);
            let xs: Vec<Vec<f64>> = blocks.iter().flat_map(|b| b.x.clone()).collect();
            let ys: Vec<f64> = blocks.iter().flat_map(|b| b.y.clone()).collect();
            ols.push(super::super::linalg::least_squares(&xs, &ys).unwrap().0[1]);
        }
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        let m = mean(&est);
        let scatter = est.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (reps - 1) as f64;
        let se = (scatter / reps as f64).sqrt();
        assert!((m + 3.0).abs() < 3.0 * se, "IV mean {m} (se {se})");
        assert!(mean(&ols) + 3.0 > 10.0 * se, "OLS {}", mean(&ols));
        let ratio = mean(&var) / scatter;
        assert!((ratio - 1.0).abs() < 0.15, "sandwich / scatter {ratio}");
        // x1 has a non-zero mean, so the shared noise of a window adds up over its rows: only
        // a jackknife that leaves whole windows out sees it.
        let m0 = mean(&est0);
        let scatter0 = est0.iter().map(|v| (v - m0).powi(2)).sum::<f64>() / (reps - 1) as f64;
        assert!(
            (m0 - 2.0).abs() < 3.0 * (scatter0 / reps as f64).sqrt(),
            "{m0}"
        );
        let ratio0 = mean(&var0) / scatter0;
        assert!((ratio0 - 1.0).abs() < 0.15, "sandwich / scatter {ratio0}");
    }
}
