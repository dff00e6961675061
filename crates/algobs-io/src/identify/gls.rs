//! Generalised least squares on the windows' equations: the start of the estimate.
//!
//! The windows do not overlap, so only the equations of one window share noise; under white
//! position noise of level `sigma` their covariance is `sigma^2 S` with
//! `S_pq = sum_k (w_p'' - B w_p')(w_q'' - B w_q') dt^2` (the noise of `y - B f_w1`, the part of
//! the residual that position noise puts there), and generalised least squares whitens each
//! window with the Cholesky factor `L` of `S` ([`Whitening`]): `L^-1 y = L^-1 X p + e` with
//! `e` white. `S` depends on `B`, so [`start`] fits twice, the second time with the first's
//! `B`. This start is biased under position noise (errors in variables in the friction
//! column, `directions.rs`) and its covariance `s^2 (X'X)^-1` too narrow; the
//! instrumental-variable passes ([`super::iv`]) correct both.

use super::equations::{Equation, System};
use super::linalg::{cholesky, forward, least_squares};

/// A fit: the parameters, their covariance, the residual RMS and the relative residual
/// ([`super::Identification::relative_residual`]).
pub(super) struct Fit {
    /// The estimate.
    pub p: Vec<f64>,
    /// Its covariance.
    pub cov: Vec<Vec<f64>>,
    /// RMS of the (whitened) residuals.
    pub residual_rms: f64,
    /// `residual_rms` over the RMS of the (whitened) left-hand sides.
    pub relative_residual: f64,
}

impl Fit {
    /// The standard deviation of parameter `i`.
    pub fn sd(&self, i: usize) -> f64 {
        self.cov[i][i].max(0.0).sqrt()
    }
}

/// One window's whitening: the Cholesky factor `L` of its noise covariance `S`.
pub(super) struct Whitening(Vec<Vec<f64>>);

impl Whitening {
    /// The factor of the window of equations `block` for the viscous coefficient `b`; `None`
    /// when `S` is not positive definite.
    pub fn of(block: &[Equation], b: f64) -> Option<Self> {
        let g: Vec<Vec<f64>> = block
            .iter()
            .map(|e| {
                e.noise_w2
                    .iter()
                    .zip(&e.noise_w1)
                    .map(|(w2, w1)| w2 - b * w1)
                    .collect()
            })
            .collect();
        let mut s = vec![vec![0.0; block.len()]; block.len()];
        for p in 0..block.len() {
            for q in 0..block.len() {
                s[p][q] = g[p].iter().zip(&g[q]).map(|(a, c)| a * c).sum();
            }
        }
        cholesky(&s).map(Self)
    }

    /// The whitened rows `L^-1 M` of a window's matrix `M` (one row per equation).
    pub fn rows(&self, raw: &[Vec<f64>]) -> Vec<Vec<f64>> {
        let cols = raw[0].len();
        let wc: Vec<Vec<f64>> = (0..cols)
            .map(|c| forward(&self.0, &raw.iter().map(|r| r[c]).collect::<Vec<_>>()))
            .collect();
        (0..raw.len())
            .map(|i| (0..cols).map(|c| wc[c][i]).collect())
            .collect()
    }

    /// The whitened left-hand sides `L^-1 y` of the window's equations.
    pub fn lhs(&self, block: &[Equation]) -> Vec<f64> {
        let ys: Vec<f64> = block.iter().map(|e| e.y).collect();
        forward(&self.0, &ys)
    }
}

/// Generalised least squares of the rows `rows` over the windows of `system`, each window
/// whitened for the viscous coefficient `b`; `None` when a window's covariance or `X'X` is
/// singular.
pub(super) fn gls(system: &System, rows: &dyn Fn(&Equation) -> Vec<f64>, b: f64) -> Option<Fit> {
    let mut x = Vec::with_capacity(system.eqs.len());
    let mut y = Vec::with_capacity(system.eqs.len());
    for (block, _) in system.windows() {
        let l = Whitening::of(block, b)?;
        let raw: Vec<Vec<f64>> = block.iter().map(rows).collect();
        y.extend(l.lhs(block));
        x.extend(l.rows(&raw));
    }
    let y_rms = (y.iter().map(|v| v * v).sum::<f64>() / y.len() as f64).sqrt();
    least_squares(&x, &y).map(|(p, cov, rms)| Fit {
        p,
        cov,
        residual_rms: rms,
        relative_residual: rms / y_rms,
    })
}

/// The start: [`gls`] with the covariance for `B = 0`, then again with that fit's `B`.
pub(super) fn start(system: &System, rows: &dyn Fn(&Equation) -> Vec<f64>) -> Option<Fit> {
    let first = gls(system, rows, 0.0)?;
    gls(system, rows, first.p[1])
}
