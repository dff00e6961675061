//! Exact O(1) sliding update of the finite-memory kernels.
//!
//! ## Why it works
//! The position kernels are exact combinations of `1, i, s^i` over the window index `i`
//! (`0` the oldest sample, `n` the newest, `s = e^(-B h)`): the columns of the regression are
//! `1`, `(1 - s^i)/B` and `r(i h)`. The input kernels are `m_j = l_j - sum_(i >= j) k_i g(i - j)`,
//! with `g(d)` the position `d` samples after the sample whose input acts: once that input
//! has acted the motor coasts, so `g(d)` is in the span of `1, s^d` for `d >= 1` (and for
//! `d = 0` too under zero-order hold; with smooth input `g(0)` is off that curve, which adds a
//! multiple of `k_j`, itself in the basis), and so is `l_j`, the target's own response, away
//! from the newest sample. The sum over `i = j..n` of each product of a term of `k` and a term
//! of `g` is a combination of `1, j, j^2, s^j, s^(n-j)`: the one product that could give
//! `j s^(n-j)`, the `i` term of `k` with the `s^d` term of `g`, is `sum_(d=0..M) (j + d) s^d`
//! (`M = n - j`), whose parts in `j s^(M+1)`, `-j/(1-s)` from `j (1 - s^(M+1))/(1-s)` and
//! `+j/(1-s)` from `-M s^(M+1)/(1-s)`, cancel. The oldest sample needs no tap of its own: what
//! its input did before the window is a change of the window's initial state, for which the
//! estimator is exact, so it shifts `l_0` and `(L'k)_0` equally. The newest sample has one:
//! the target depends on the newest input directly (the acceleration through `A u_n`), and
//! with smooth input the window's end cuts the interpolation (under zero-order hold the
//! velocity's and the disturbance's taps are zero).
//! So every output is a combination of eight sliding sums, `sum_i b(i) x[i]` for those basis
//! functions, and the newest input; each sum is updated in O(1) when the window moves by one
//! sample (`P` are the polynomial sums, `E1 = sum s^i x`, `E2 = sum s^(n-i) x`):
//!
//! ```text
//! P0' = P0 - x_old + x_new
//! P1' = P1 - P0 + x_old + n x_new
//! P2' = P2 - 2 P1 + P0 - x_old + n^2 x_new
//! E1' = (E1 - x_old)/s + s^n x_new
//! E2' = s E2 - s^(n+1) x_old + x_new
//! ```
//!
//! The fit of the kernels on this basis is checked at construction (relative residual below
//! `1e-8`; it is at most `5e-10` for motors with `B` from 0.5 to 40 1/s, steps from 0.1 to
//! 2 ms and windows from 0.05 to 1 s, for both input models, wherever the conditioning checks
//! accept the window); when it fails (`B T` tiny or huge, a lag) the observer keeps the direct
//! FIR.
//!
//! ## Why it stays exact
//! The polynomial sums accumulate rounding errors additively and `E1` multiplies them by `1/s`
//! per step: left alone, any sliding recursion drifts. Here two accumulators take turns: each
//! starts empty, fills for one window, serves for one window, and is then thrown away and
//! started again, so no accumulator lives longer than two windows; errors grow by at most
//! `e^(2 B T)` from rounding level and never accumulate over a run (the tests compare with the
//! direct FIR over ten minutes). Positions enter relative to a recent one (the accumulator's
//! first sample, or the one just before it): small numbers, whatever the encoder offset.
//! Coefficients may be at most `1e6` times the kernel they sum to (cancellation).

use alloc::vec::Vec;

use super::FiniteMemoryKernels;

/// Basis functions per channel: position (3), input (5).
const POS: usize = 3;
const INP: usize = 5;
/// Terms of an output: the sums and the newest input.
const TERMS: usize = POS + INP + 1;

/// Solve a small dense system by Gaussian elimination with partial pivoting.
pub(crate) fn solve<const N: usize>(mut a: [[f64; N]; N], mut b: [f64; N]) -> Option<[f64; N]> {
    for c in 0..N {
        let p = (c..N).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        a.swap(c, p);
        b.swap(c, p);
        let pivot = a[c][c];
        if pivot == 0.0 || !pivot.is_finite() {
            return None;
        }
        for r in c + 1..N {
            let f = a[r][c] / pivot;
            let row = a[c];
            for (x, y) in a[r].iter_mut().zip(row).skip(c) {
                *x -= f * y;
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = [0.0; N];
    for r in (0..N).rev() {
        let mut s = b[r];
        for k in r + 1..N {
            s -= a[r][k] * x[k];
        }
        x[r] = s / a[r][r];
    }
    Some(x)
}

/// Least-squares coefficients of `kernel[i]` on `basis(i)` for `i` in `range`, by modified
/// Gram-Schmidt (the normal equations would square the basis' condition number).
fn fit<const N: usize>(
    kernel: &[f64],
    range: core::ops::Range<usize>,
    basis: impl Fn(usize) -> [f64; N],
) -> Option<[f64; N]> {
    let rows: Vec<usize> = range.collect();
    let mut q: Vec<[f64; N]> = rows.iter().map(|&i| basis(i)).collect();
    let mut r = [[0.0; N]; N];
    for j in 0..N {
        for k in 0..j {
            let d: f64 = q.iter().map(|v| v[k] * v[j]).sum();
            r[k][j] = d;
            for v in q.iter_mut() {
                v[j] -= d * v[k];
            }
        }
        let norm = libm::sqrt(q.iter().map(|v| v[j] * v[j]).sum::<f64>());
        if norm.is_nan() || norm <= 0.0 {
            return None;
        }
        r[j][j] = norm;
        for v in q.iter_mut() {
            v[j] /= norm;
        }
    }
    // Solve R c = Q' kernel.
    let mut qt = [0.0; N];
    for (v, &i) in q.iter().zip(&rows) {
        for j in 0..N {
            qt[j] += v[j] * kernel[i];
        }
    }
    let mut c = [0.0; N];
    for j in (0..N).rev() {
        let mut x = qt[j];
        for k in j + 1..N {
            x -= r[j][k] * c[k];
        }
        c[j] = x / r[j][j];
    }
    Some(c)
}

/// The kernels as coefficients of the sliding sums (immutable, computed once).
#[derive(Clone, Debug, PartialEq)]
pub struct SlidingKernels {
    n: usize,
    s: f64,
    /// `1/s`.
    inv_s: f64,
    /// Weights of the sample at index `i = 0..=n` while filling: `(i, i^2, s^i, s^(n-i))`.
    weights: Vec<[f64; 4]>,
    /// The model's `A` and `B` (the acceleration is derived from them).
    a: f64,
    b: f64,
    /// Velocity and constant-disturbance coefficients side by side on each of the [`TERMS`]
    /// terms, `(P0, P1, E1)` of positions, `(P0, P1, P2, E1, E2)` of inputs and the newest
    /// input's tap (so that both outputs are one pass of paired multiply-adds).
    vd: [[f64; 2]; TERMS],
    /// `n`, `n^2`, `s^n`, `s^(n+1)` as floats (for the slide).
    nf: f64,
    nf2: f64,
    sn: f64,
    sn1: f64,
}

impl SlidingKernels {
    /// The sliding form of the kernels of a causal window (lag 0): their coefficients on the
    /// basis of the module documentation, with the model's `A`, `B` and `s = e^(-B h)` taken from
    /// the kernels' configuration; `None` when the window has a lag or the kernels are not (to
    /// `1e-8` relative, with bounded cancellation and rounding growth) in the basis.
    pub fn fit(kernels: &FiniteMemoryKernels) -> Option<Self> {
        let config = kernels.config();
        if config.lag() != 0 {
            return None;
        }
        let (a, b) = (config.params().a(), config.params().b());
        let s = libm::exp(-b * config.step());
        let (position, input) = kernels.raw();
        let n = position[0].len() - 1;
        if n < 8 || !(s > 0.0 && s < 1.0 - 1e-6) {
            return None;
        }
        let nf = n as f64;
        // Error growth of E1 over two windows: keep it below 1e4.
        if libm::pow(1.0 / s, 2.0 * nf) > 1e4 {
            return None;
        }
        let pow: Vec<f64> = (0..=n + 1).map(|i| libm::pow(s, i as f64)).collect();
        let pb = |i: usize| [1.0, i as f64 / nf, pow[i]];
        let ib = |i: usize| {
            let x = i as f64 / nf;
            [1.0, x, x * x, pow[i], pow[n - i]]
        };
        let mut out = SlidingKernels {
            n,
            s,
            inv_s: 1.0 / s,
            a,
            b,
            vd: [[0.0; 2]; TERMS],
            nf,
            nf2: nf * nf,
            sn: pow[n],
            sn1: pow[n + 1],
            weights: (0..=n)
                .map(|i| {
                    let fi = i as f64;
                    [fi, fi * fi, pow[i], pow[n - i]]
                })
                .collect(),
        };
        // (The acceleration kernels are fitted too, as a check: the outputs derive the
        // acceleration from the other two.)
        for q in 0..3 {
            let cp = fit(&position[q], 0..n + 1, pb)?;
            let ci = fit(&input[q], 0..n, ib)?;
            let eval_p = |i: usize| pb(i).iter().zip(&cp).map(|(a, b)| a * b).sum::<f64>();
            let eval_i = |i: usize| ib(i).iter().zip(&ci).map(|(a, b)| a * b).sum::<f64>();
            let tap = input[q][n] - eval_i(n);
            let scale_p = position[q].iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let scale_i = input[q].iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for i in 0..=n {
                let fit_i = eval_i(i) + if i == n { tap } else { 0.0 };
                if (eval_p(i) - position[q][i]).abs() > 1e-8 * scale_p
                    || (fit_i - input[q][i]).abs() > 1e-8 * scale_i.max(f64::MIN_POSITIVE)
                {
                    return None;
                }
            }
            // Cancellation: the basis terms must not be much larger than the kernel they sum to
            // (the basis degenerates as B T goes to 0), or the sums' rounding would show.
            let amplification = ci.iter().map(|c| c.abs()).sum::<f64>()
                / scale_i.max(f64::MIN_POSITIVE)
                + cp.iter().map(|c| c.abs()).sum::<f64>() / scale_p;
            if amplification > 1e6 {
                return None;
            }
            // Raw sums use i and i^2: scale the coefficients of x = i/n back.
            let terms = [
                cp[0],
                cp[1] / nf,
                cp[2],
                ci[0],
                ci[1] / nf,
                ci[2] / (nf * nf),
                ci[3],
                ci[4],
                tap,
            ];
            let lane = match q {
                0 => 0,
                2 => 1,
                _ => continue,
            };
            for (slot, c) in out.vd.iter_mut().zip(terms) {
                slot[lane] = c;
            }
        }
        Some(out)
    }
}

/// The eight sums of one window (see the module documentation), positions relative to
/// `reference`.
#[derive(Clone, Copy, Debug, Default)]
struct Sums {
    reference: f64,
    /// (P0, P1, E1) of positions.
    y: [f64; POS],
    /// (P0, P1, P2, E1, E2) of inputs.
    u: [f64; INP],
}

impl Sums {
    fn start(reference: f64) -> Self {
        Self {
            reference,
            ..Self::default()
        }
    }

    /// Add a sample at window index `i` while filling.
    #[inline(always)]
    fn fill(&mut self, k: &SlidingKernels, i: usize, y: f64, u: f64) {
        let [fi, fi2, si, sni] = k.weights[i];
        let yr = y - self.reference;
        self.y[0] += yr;
        self.y[1] += fi * yr;
        self.y[2] += si * yr;
        self.u[0] += u;
        self.u[1] += fi * u;
        self.u[2] += fi2 * u;
        self.u[3] += si * u;
        self.u[4] += sni * u;
    }

    /// Slide a full window by one sample: `(old_y, old_u)` leaves, `(y, u)` enters (the
    /// recursions of the module documentation).
    #[inline(always)]
    fn slide(&mut self, k: &SlidingKernels, y: f64, u: f64, old_y: f64, old_u: f64) {
        let nf = k.nf;
        let (s, inv_s, sn, sn1) = (k.s, k.inv_s, k.sn, k.sn1);
        let (yr, oy) = (y - self.reference, old_y - self.reference);
        let [p0, p1, e1] = self.y;
        // Each polynomial sum's own old value enters last, so that the chain carried from one
        // update to the next is one addition (the rest can run ahead).
        self.y = [
            (yr - oy) + p0,
            (oy + nf * yr - p0) + p1,
            (e1 - oy) * inv_s + sn * yr,
        ];
        let [q0, q1, q2, f1, f2] = self.u;
        let ou = old_u;
        self.u = [
            (u - ou) + q0,
            (ou + nf * u - q0) + q1,
            (q0 - 2.0 * q1 - ou + k.nf2 * u) + q2,
            (f1 - ou) * inv_s + sn * u,
            (u - sn1 * ou) + s * f2,
        ];
    }

    /// Velocity, acceleration and constant disturbance of the window (`newest_u` for the
    /// newest sample's tap). The acceleration follows from the other two by the model,
    /// `theta'' = A u_newest - B theta' - Gamma`, which the kernels satisfy exactly at lag 0.
    #[inline(always)]
    fn outputs(&self, k: &SlidingKernels, newest_u: f64) -> [f64; 3] {
        let c = &k.vd;
        let x = [
            self.y[0], self.y[1], self.y[2], self.u[0], self.u[1], self.u[2], self.u[3], self.u[4],
            newest_u,
        ];
        // Two partial sums per output (shorter chains), each a pair (velocity, disturbance):
        // one paired multiply-add per term.
        let (mut a, mut b) = ([0.0f64; 2], [0.0f64; 2]);
        for j in 0..5 {
            a[0] += c[j][0] * x[j];
            a[1] += c[j][1] * x[j];
        }
        for j in 5..TERMS {
            b[0] += c[j][0] * x[j];
            b[1] += c[j][1] * x[j];
        }
        let (v, d) = (a[0] + b[0], a[1] + b[1]);
        [v, k.a * newest_u - k.b * v - d, d]
    }
}

/// The mutable part: two accumulators taking turns (see the module documentation). While
/// warming up, `serving` fills; afterwards `serving` slides and answers while `filling` fills
/// the next window from scratch, and when it is full it takes over.
#[derive(Clone, Debug, Default)]
pub struct SlidingState {
    serving: Sums,
    filling: Sums,
    /// Samples in `filling` (in `serving` while not `warm`).
    age: usize,
    warm: bool,
}

impl SlidingState {
    /// Forget everything.
    pub fn reset(&mut self) {
        *self = Self::default();
    }

    /// Add the sample `(y, u)`. `leaving` is the sample that leaves the window (ignored until
    /// a full window has been seen). Returns the three outputs once a full window has been
    /// seen.
    #[inline(always)]
    pub fn update(
        &mut self,
        k: &SlidingKernels,
        y: f64,
        u: f64,
        leaving: (f64, f64),
    ) -> Option<[f64; 3]> {
        if self.warm {
            self.serving.slide(k, y, u, leaving.0, leaving.1);
            self.filling.fill(k, self.age, y, u);
            self.age += 1;
            let out = self.serving.outputs(k, u);
            if self.age > k.n {
                // The fresh sums hold the same window: they serve from now on, and the old
                // ones (two windows old) are dropped.
                self.serving = self.filling;
                self.filling = Sums::start(y);
                self.age = 0;
            }
            Some(out)
        } else {
            if self.age == 0 {
                self.serving = Sums::start(y);
            }
            self.serving.fill(k, self.age, y, u);
            self.age += 1;
            if self.age <= k.n {
                return None;
            }
            self.warm = true;
            self.filling = Sums::start(y);
            self.age = 0;
            Some(self.serving.outputs(k, u))
        }
    }
}

/// Lanes of the batch path: independent stretches of the log processed in lockstep, so that
/// the compiler can keep the eight sums of several stretches in vector registers.
const LANES: usize = 8;

impl SlidingKernels {
    /// Batch estimation over a uniformly sampled log (structure of arrays): the outputs
    /// (velocity, acceleration, disturbance) for every sample `k >= n`, equal to the direct FIR
    /// on the window ending at `k`; `out[q][k]` for `k < n` is set to 0. Returns `n`, the first
    /// index with an estimate.
    ///
    /// The log is cut into eight stretches handled in lockstep; each stretch's sums are rebuilt
    /// from the window before `E1`'s rounding can grow by more than 100 (and at least every
    /// two windows), so nothing drifts.
    /// No friction-switch model (the inputs are used as given) and no restart: for logs with
    /// gaps or reversals use the streaming observer. Panics if the slices' lengths differ.
    pub fn batch(&self, y: &[f64], u: &[f64], out: [&mut [f64]; 3]) -> usize {
        let len = y.len();
        assert!(
            u.len() == len && out.iter().all(|o| o.len() == len),
            "slices of equal length"
        );
        let n = self.n;
        let [o0, o1, o2] = out;
        for o in [&mut *o0, &mut *o1, &mut *o2] {
            for v in o.iter_mut().take(n.min(len)) {
                *v = 0.0;
            }
        }
        if len <= n {
            return n;
        }
        // Outputs n..len, split into LANES stretches of `seg` outputs.
        let total = len - n;
        let seg = total.div_ceil(LANES);
        let start: [usize; LANES] = core::array::from_fn(|l| n + l * seg);
        let nf = n as f64;
        let (s, inv_s, sn, sn1) = (self.s, self.inv_s, self.sn, self.sn1);
        // Rebuild the sums when the unstable E1 recursion could have grown rounding errors by
        // 100 (s^-period <= 100), and at least every two windows (the polynomial sums' rounding
        // adds up); never more often than every window (the fit keeps e^(2 B T) <= 1e4).
        let period = ((libm::log(1e2) / -libm::log(s)) as usize).clamp(n + 1, 2 * (n + 1));
        // Sums as [component][lane], so that each update is one operation across the lanes.
        let mut ys = [[0.0f64; LANES]; POS];
        let mut us = [[0.0f64; LANES]; INP];
        let mut reference = [0.0f64; LANES];
        // Acceleration from the other two outputs (the kernels satisfy it exactly, lag 0):
        // theta'' = A u_newest - B theta' - Gamma.
        let (ka, kb) = (self.a, self.b);
        for k in 0..seg {
            // Global index of each lane's output (clamped for the last, shorter lane).
            let g: [usize; LANES] = core::array::from_fn(|l| (start[l] + k).min(len - 1));
            if k % period == 0 {
                // Rebuild the sums of the window [g - n, g] from scratch.
                for l in 0..LANES {
                    let w0 = g[l] - n;
                    reference[l] = y[w0];
                    let (mut yl, mut ul) = ([0.0; POS], [0.0; INP]);
                    for i in 0..=n {
                        let (yi, ui) = (y[w0 + i] - reference[l], u[w0 + i]);
                        let [fi, fi2, si, sni] = self.weights[i];
                        yl[0] += yi;
                        yl[1] += fi * yi;
                        yl[2] += si * yi;
                        ul[0] += ui;
                        ul[1] += fi * ui;
                        ul[2] += fi2 * ui;
                        ul[3] += si * ui;
                        ul[4] += sni * ui;
                    }
                    for c in 0..POS {
                        ys[c][l] = yl[c];
                    }
                    for c in 0..INP {
                        us[c][l] = ul[c];
                    }
                }
            } else {
                let yn: [f64; LANES] = core::array::from_fn(|l| y[g[l]] - reference[l]);
                let un: [f64; LANES] = core::array::from_fn(|l| u[g[l]]);
                let oy: [f64; LANES] = core::array::from_fn(|l| y[g[l] - n - 1] - reference[l]);
                let ou: [f64; LANES] = core::array::from_fn(|l| u[g[l] - n - 1]);
                for l in 0..LANES {
                    let (p0, p1, e1) = (ys[0][l], ys[1][l], ys[2][l]);
                    ys[0][l] = p0 - oy[l] + yn[l];
                    ys[1][l] = p1 - p0 + oy[l] + nf * yn[l];
                    ys[2][l] = (e1 - oy[l]) * inv_s + sn * yn[l];
                    let (q0, q1, q2, f1, f2) = (us[0][l], us[1][l], us[2][l], us[3][l], us[4][l]);
                    us[0][l] = q0 - ou[l] + un[l];
                    us[1][l] = q1 - q0 + ou[l] + nf * un[l];
                    us[2][l] = q2 - 2.0 * q1 + q0 - ou[l] + nf * nf * un[l];
                    us[3][l] = (f1 - ou[l]) * inv_s + sn * un[l];
                    us[4][l] = s * f2 - sn1 * ou[l] + un[l];
                }
            }
            let newest: [f64; LANES] = core::array::from_fn(|l| u[g[l]]);
            let mut r = [[0.0f64; LANES]; 2];
            for (o, rq) in r.iter_mut().enumerate() {
                let c = self.vd.map(|pair| pair[o]);
                for l in 0..LANES {
                    rq[l] = c[0] * ys[0][l]
                        + c[1] * ys[1][l]
                        + c[2] * ys[2][l]
                        + c[3] * us[0][l]
                        + c[4] * us[1][l]
                        + c[5] * us[2][l]
                        + c[6] * us[3][l]
                        + c[7] * us[4][l]
                        + c[8] * newest[l];
                }
            }
            for l in 0..LANES {
                if start[l] + k < len {
                    let (v, d) = (r[0][l], r[1][l]);
                    o0[g[l]] = v;
                    o1[g[l]] = ka * newest[l] - kb * v - d;
                    o2[g[l]] = d;
                }
            }
        }
        n
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::finite_memory::{FiniteMemoryConfig, FiniteMemoryKernels};
    use crate::{InputModel, MotorParams};

    /// Largest relative residual of the fit of the (velocity, acceleration, disturbance)
    /// kernels on the basis of the module documentation: position on `1, i, s^i` over the
    /// whole window, input on `1, i, i^2, s^i, s^(n-i)` over all samples but the newest.
    fn basis_residual(k: &FiniteMemoryKernels, s: f64) -> f64 {
        let (pos, inp) = k.raw();
        let n = pos[0].len() - 1;
        let nf = n as f64;
        let pow: Vec<f64> = (0..=n + 1).map(|i| libm::pow(s, i as f64)).collect();
        let pb = |i: usize| [1.0, i as f64 / nf, pow[i]];
        let ib = |i: usize| {
            let x = i as f64 / nf;
            [1.0, x, x * x, pow[i], pow[n - i]]
        };
        let mut worst = 0.0f64;
        for q in 0..3 {
            let cp = fit(&pos[q], 0..n + 1, pb).unwrap();
            let ci = fit(&inp[q], 0..n, ib).unwrap();
            let sp = pos[q].iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let si = inp[q].iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for (i, kp) in pos[q].iter().enumerate() {
                let e = pb(i).iter().zip(&cp).map(|(a, b)| a * b).sum::<f64>() - kp;
                worst = worst.max(e.abs() / sp);
            }
            for (i, m) in inp[q].iter().enumerate().take(n) {
                let e = ib(i).iter().zip(&ci).map(|(a, b)| a * b).sum::<f64>() - m;
                worst = worst.max(e.abs() / si);
            }
        }
        worst
    }

    #[test]
    fn kernels_lie_in_the_basis() {
        // The basis (no `i s^(n-i)` term, no tap at the oldest sample) holds to rounding for
        // slow to fast motors, fine to coarse steps and short to long windows, for both input
        // models; a wrong sign or power in the basis would leave residuals of order 1.
        let mut worst = 0.0f64;
        for b in [0.5, 2.0, 15.14, 40.0] {
            for h in [1e-4, 1e-3, 2e-3] {
                for window in [0.05, 0.1, 0.3, 1.0] {
                    for model in [InputModel::Smooth, InputModel::ZeroOrderHold] {
                        let params = MotorParams::new(61.14, b, 0.0).unwrap();
                        let mut c = FiniteMemoryConfig::new(params, window, h);
                        c = c.with_input_model(model);
                        let Ok(k) = FiniteMemoryKernels::new(c) else {
                            continue;
                        };
                        let s = libm::exp(-b * h);
                        if SlidingKernels::fit(&k).is_none() {
                            continue; // (the conditioning checks refused it: direct FIR)
                        }
                        let r = basis_residual(&k, s);
                        assert!(
                            r < 1e-9,
                            "B {b} h {h} T {window} {model:?}: residual {r:.1e}"
                        );
                        worst = worst.max(r);
                    }
                }
            }
        }
        std::println!("largest relative residual of the basis fit: {worst:.1e}");
        // The paper's motor (B = 15): the sliding form exists for T from 0.02 s (B T = 0.3)
        // to 0.3 s (above, e^(2 B T) > 1e4 and the direct FIR is kept).
        for (model, window) in [
            (InputModel::Smooth, 0.1),
            (InputModel::ZeroOrderHold, 0.1),
            (InputModel::ZeroOrderHold, 0.05),
            (InputModel::Smooth, 0.2),
            (InputModel::Smooth, 0.3),
        ] {
            let mut c = FiniteMemoryConfig::new(MotorParams::PAPER, window, 1e-3);
            c = c.with_input_model(model);
            let k = FiniteMemoryKernels::new(c).unwrap();
            assert!(SlidingKernels::fit(&k).is_some(), "{model:?} {window}");
        }
        // Where the fit is refused, and why: B T = 0.03 (a slow motor on a short window) is too
        // degenerate for the sums; e^(2 B T) > 1e4 (a fast motor on a long one) would let E1's
        // rounding grow too much.
        for (b, window, refused) in [(15.14, 0.02, false), (0.5, 0.05, true), (40.0, 0.3, true)] {
            let params = MotorParams::new(61.14, b, 0.0).unwrap();
            let k =
                FiniteMemoryKernels::new(FiniteMemoryConfig::new(params, window, 1e-3)).unwrap();
            let fit = SlidingKernels::fit(&k);
            assert_eq!(fit.is_none(), refused, "B {b} T {window}");
        }
    }
}
