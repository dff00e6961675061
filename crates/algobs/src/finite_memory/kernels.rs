//! The precomputed kernels of a uniform window (the Gauss-Markov FIR of the module docs of
//! [`super`]): the bound of a uniform grid, the batch path, the centred smoother, and the
//! uniform fast path of the causal observer.

use alloc::vec;
use alloc::vec::Vec;

use super::FiniteMemoryConfig;
use crate::estimator::{InputModel, PerOutput};
use crate::params::ParamError;
use crate::phi::{phi, StepModel};

/// The precomputed kernels of one window (immutable; share them between observers).
#[derive(Clone, Debug, PartialEq)]
pub struct FiniteMemoryKernels {
    config: FiniteMemoryConfig,
    /// Position kernels for velocity, acceleration, disturbance; index 0 is the oldest sample.
    position: [Vec<f64>; 3],
    /// Input kernels, same layout.
    input: [Vec<f64>; 3],
    /// `g'(X'X)^-1 g` for the three outputs.
    variance_factor: [f64; 3],
}

impl FiniteMemoryKernels {
    /// Compute the kernels (allocates `6 N` numbers).
    pub fn new(config: FiniteMemoryConfig) -> Result<Self, ParamError> {
        config.validate()?;
        let (a, b, h) = (config.params().a(), config.params().b(), config.step());
        let n1 = config.samples();
        let n = n1 - 1;
        let t_end = n as f64 * h;
        // Columns of X, scaled by 1, 1/T, 1/T^2 for conditioning (the scale cancels in k).
        let col = |j: usize| {
            let tau = j as f64 * h;
            let u = tau / t_end;
            [1.0, u * phi(1, b * tau), -u * u * phi(2, b * tau)]
        };
        let mut xtx = [[0.0; 3]; 3];
        for j in 0..n1 {
            let x = col(j);
            for r in 0..3 {
                for c in 0..3 {
                    xtx[r][c] += x[r] * x[c];
                }
            }
        }
        // The estimate is for sample `at` of the window (the end for the causal observer).
        let at = n - config.lag();
        let t_at = at as f64 * h;
        let e = libm::exp(-b * t_at);
        // g in the scaled parametrisation beta_s = (c0, c1 T, Gamma T^2).
        let g_vel = [0.0, e / t_end, -t_at * phi(1, b * t_at) / (t_end * t_end)];
        let g_acc = [
            0.0,
            -b * e / t_end,
            (b * t_at * phi(1, b * t_at) - 1.0) / (t_end * t_end),
        ];
        let g_dist = [0.0, 0.0, 1.0 / (t_end * t_end)];
        let gs = [g_vel, g_acc, g_dist];
        let mut position: [Vec<f64>; 3] = [vec![0.0; n1], vec![0.0; n1], vec![0.0; n1]];
        let mut variance_factor = [0.0; 3];
        for (q, g) in gs.iter().enumerate() {
            let coef = super::sliding::solve(xtx, *g).ok_or(ParamError::Singular {
                what: "the window's regression cannot separate its three unknowns",
            })?;
            variance_factor[q] = g[0] * coef[0] + g[1] * coef[1] + g[2] * coef[2];
            for (j, k) in position[q].iter_mut().enumerate() {
                let x = col(j);
                *k = x[0] * coef[0] + x[1] * coef[1] + x[2] * coef[2];
            }
        }
        // Sampled model over one step.
        let step = StepModel::new(a, b, h);
        let phi_m = [[step.f[0][0], step.f[0][1]], [0.0, step.f[1][1]]];
        let (g0, g1) = (step.g0, step.g1);
        let gd = [g0[0] - g1[0], g0[1] - g1[1]];
        let dot = |p: [f64; 2], q: [f64; 2]| p[0] * q[0] + p[1] * q[1];
        // Phi' v.
        let adj = |v: [f64; 2]| [phi_m[0][0] * v[0], phi_m[0][1] * v[0] + phi_m[1][1] * v[1]];
        // Weight of input sample i on a functional whose adjoint vectors are `cur` at i and
        // `next` at i + 1, `last` its last sample: a held input carries sample i over the step
        // ending at i (G0); a linear one splits it between the step ending at i (G1) and the
        // step starting at i (G0 - G1).
        let weight =
            |i: usize, last: usize, cur: [f64; 2], next: [f64; 2]| match config.input_model() {
                InputModel::ZeroOrderHold => {
                    if i >= 1 {
                        dot(g0, cur)
                    } else {
                        0.0
                    }
                }
                InputModel::Smooth => {
                    (if i >= 1 { dot(g1, cur) } else { 0.0 })
                        + if i < last { dot(gd, next) } else { 0.0 }
                }
            };
        // Input weights on a linear functional d of the state at sample `at`, from the backward
        // (adjoint) recursion: cur = (Phi')^(at-i) d.
        let end_weights = |d: [f64; 2]| {
            let mut w = vec![0.0; n1];
            let (mut cur, mut next) = (d, [0.0; 2]);
            for i in (0..=at).rev() {
                w[i] = weight(i, at, cur, next);
                next = cur;
                cur = adj(cur);
            }
            w
        };
        let l_vel = end_weights([0.0, 1.0]);
        let mut input: [Vec<f64>; 3] = [vec![0.0; n1], vec![0.0; n1], vec![0.0; n1]];
        for q in 0..3 {
            // (L'k)_i = sum_(j >= i) L_ji k_j by the adjoint recursion lambda_i = c k_i + Phi' lambda_(i+1).
            let k = &position[q];
            let mut lam = [0.0; 2];
            let mut lam_next = [0.0; 2];
            let mut ltk = vec![0.0; n1];
            for i in (0..n1).rev() {
                let prev = lam;
                let pl = adj(prev);
                lam = [k[i] + pl[0], pl[1]];
                if i < n {
                    lam_next = prev;
                }
                ltk[i] = weight(i, n, lam, lam_next);
            }
            for i in 0..n1 {
                let l = match q {
                    0 => l_vel[i],
                    1 => -b * l_vel[i] + if i == at { a } else { 0.0 },
                    _ => 0.0,
                };
                input[q][i] = l - ltk[i];
            }
        }
        Ok(Self {
            config,
            position,
            input,
            variance_factor,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &FiniteMemoryConfig {
        &self.config
    }

    /// Samples per window.
    pub fn len(&self) -> usize {
        self.position[0].len()
    }

    /// Never true: a window holds at least four samples.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Position kernels, oldest sample first.
    pub fn position_kernels(&self) -> PerOutput<&[f64]> {
        PerOutput::from_array(self.position.each_ref().map(|v| v.as_slice()))
    }

    /// Input kernels, oldest sample first.
    pub fn input_kernels(&self) -> PerOutput<&[f64]> {
        PerOutput::from_array(self.input.each_ref().map(|v| v.as_slice()))
    }

    /// The raw kernels (velocity, acceleration, disturbance), for the sliding form.
    pub(crate) fn raw(&self) -> (&[Vec<f64>; 3], &[Vec<f64>; 3]) {
        (&self.position, &self.input)
    }

    /// Standard deviations of the estimates for white position noise of standard deviation
    /// `sigma`: `sigma sqrt(g'(X'X)^-1 g)`, the Cramer-Rao bound of the window's model on the
    /// uniform grid for Gaussian noise, which this estimator attains.
    pub fn bound(&self, sigma: f64) -> PerOutput<f64> {
        PerOutput::from_array(self.variance_factor.map(|v| sigma * libm::sqrt(v.max(0.0))))
    }
}
