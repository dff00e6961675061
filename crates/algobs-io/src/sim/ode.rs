//! Fixed-step Dormand-Prince integration (Simulink's `ode5`).
//!
//! Six stages, fifth order, no error estimate and no step control (ERRATA, "Integration"):
//!
//! ```text
//! c = 0, 1/5, 3/10, 4/5, 8/9, 1
//! a21 = 1/5; a31 = 3/40, a32 = 9/40; a41 = 44/45, a42 = -56/15, a43 = 32/9;
//! a51 = 19372/6561, a52 = -25360/2187, a53 = 64448/6561, a54 = -212/729;
//! a61 = 9017/3168, a62 = -355/33, a63 = 46732/5247, a64 = 49/176, a65 = -5103/18656;
//! b = 35/384, 0, 500/1113, 125/192, -2187/6784, 11/84
//! ```
//!
//! Written by hand: it is 30 lines, and the adaptive solvers of the ODE crates would not
//! reproduce Simulink's fixed-step scheme. Global error `O(h^5)` on smooth right-hand sides
//! (tested below); a discontinuity inside a step (a friction reversal) drops it to `O(h)` locally.

const C: [f64; 6] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0];
const A: [[f64; 5]; 6] = [
    [0.0, 0.0, 0.0, 0.0, 0.0],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
    ],
];
const B: [f64; 6] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
];

/// One `ode5` step of `x' = f(t, x)` from `(t, x)` over `h`.
pub fn dormand_prince_step<const N: usize>(
    f: &mut impl FnMut(f64, &[f64; N]) -> [f64; N],
    t: f64,
    x: &[f64; N],
    h: f64,
) -> [f64; N] {
    let mut k = [[0.0; N]; 6];
    for s in 0..6 {
        let mut xs = *x;
        for (j, kj) in k.iter().enumerate().take(s) {
            let a = A[s][j];
            if a != 0.0 {
                for i in 0..N {
                    xs[i] += h * a * kj[i];
                }
            }
        }
        k[s] = f(t + C[s] * h, &xs);
    }
    let mut out = *x;
    for (s, ks) in k.iter().enumerate() {
        for i in 0..N {
            out[i] += h * B[s] * ks[i];
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tableau_is_consistent() {
        assert!((B.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        for s in 0..6 {
            assert!((A[s].iter().sum::<f64>() - C[s]).abs() < 1e-14, "row {s}");
        }
    }

    #[test]
    fn fifth_order_on_a_harmonic_oscillator() {
        let err = |n: usize| {
            let h = 1.0 / n as f64;
            let mut x = [1.0, 0.0];
            let mut f = |_t: f64, x: &[f64; 2]| [x[1], -x[0]];
            for k in 0..n {
                x = dormand_prince_step(&mut f, k as f64 * h, &x, h);
            }
            (x[0] - 1f64.cos()).abs()
        };
        let ratio = err(10) / err(20);
        assert!(ratio > 25.0 && ratio < 40.0, "ratio {ratio}");
    }
}
