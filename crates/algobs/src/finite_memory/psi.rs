//! `psi`, the disturbance's column of every window's regression, in each form the
//! estimators need (one file: the f64 engine's from `e^(-B tau)`, the re-summing estimators'
//! from `tau` alone, the f32 core's).
//!
//! Derivation: a solution of `x'' + B x' = -Gamma` is `x = c0 + c1 (1 - e^(-B tau))/B -
//! Gamma r(tau)` with `r(tau) = tau/B - (1 - e^(-B tau))/B^2` (the design notes), and
//! `r = psi`, `(1 - e^(-B tau))/B = tau - B psi`, so `x = c0 + c1 tau - (B c1 + Gamma) psi`:
//!
//! ```text
//! psi(tau)  = (e^(-B tau) - 1 + B tau)/B^2 = tau^2 phi_2(-B tau) = tau^2 sum_j (-B tau)^j/(j + 2)!
//! psi'(tau) = (1 - e^(-B tau))/B           = tau phi_1(-B tau)
//! ```
//!
//! (`psi = tau^2/2` and `psi' = tau` at `B = 0`). Each form takes the series where the closed
//! form would cancel.

use crate::phi::phi;

/// Below this `B T`, `psi` is computed by its series (the closed form cancels).
pub(super) const SERIES_BT: f64 = 0.05;
/// Terms of `psi`'s series: `(B tau)^12 / 14!` is below `1e-27` for `B tau <= 0.5`.
pub(super) const SERIES_TERMS: usize = 12;

/// `1/(j + 2)!` for the series of `psi`.
pub(super) const PSI_SERIES: [f64; SERIES_TERMS] = {
    let mut c = [0.0; SERIES_TERMS];
    let mut fact = 2.0;
    let mut j = 0;
    while j < SERIES_TERMS {
        c[j] = 1.0 / fact;
        fact *= (j + 3) as f64;
        j += 1;
    }
    c
};

/// `psi` and `psi'` of one window (its `B` and `B T`): the series for the whole window when
/// `B T` is small, else the closed form from `e = e^(-B tau)`, which the engine keeps as a
/// product of per-step factors.
#[derive(Clone, Copy, Debug)]
pub(super) struct Psi {
    b: f64,
    series: bool,
    inv_b: f64,
    inv_b2: f64,
}

impl Psi {
    /// For the viscous coefficient `b` and a window of `window` s.
    pub(super) fn new(b: f64, window: f64) -> Self {
        let series = b * window < SERIES_BT;
        let (inv_b, inv_b2) = if series {
            (0.0, 0.0)
        } else {
            (1.0 / b, 1.0 / (b * b))
        };
        Self {
            b,
            series,
            inv_b,
            inv_b2,
        }
    }

    /// Whether the series serves (small `B T`).
    #[cfg(test)]
    pub(super) fn series(&self) -> bool {
        self.series
    }

    /// `1/B` (0 with the series).
    pub(super) fn inv_b(&self) -> f64 {
        self.inv_b
    }

    /// `psi(tau)` from `tau` and `e = e^(-B tau)`.
    #[inline(always)]
    pub(super) fn value(&self, tau: f64, e: f64) -> f64 {
        if self.series {
            let x = self.b * tau;
            let mut p = PSI_SERIES[SERIES_TERMS - 1];
            for c in PSI_SERIES[..SERIES_TERMS - 1].iter().rev() {
                p = c - x * p;
            }
            tau * tau * p
        } else {
            (e - 1.0 + self.b * tau) * self.inv_b2
        }
    }

    /// `psi'(tau)` from `tau` and `e = e^(-B tau)`.
    #[inline(always)]
    pub(super) fn prime(&self, tau: f64, e: f64) -> f64 {
        if self.series {
            tau * phi(1, self.b * tau)
        } else {
            (1.0 - e) * self.inv_b
        }
    }
}

/// `psi(tau)` from `tau` alone: its series for `|B tau| < 0.05`, else `expm1`, so that
/// neither form cancels (for the estimators that re-sum their window).
#[cfg(feature = "alloc")]
#[inline]
pub(super) fn psi_of(b: f64, tau: f64) -> f64 {
    let x = b * tau;
    if x.abs() < SERIES_BT {
        let mut p = PSI_SERIES[SERIES_TERMS - 1];
        for c in PSI_SERIES[..SERIES_TERMS - 1].iter().rev() {
            p = c - x * p;
        }
        tau * tau * p
    } else {
        (libm::expm1(-x) + x) / (b * b)
    }
}

/// `psi'(tau)` from `tau` alone (`tau (1 - B tau/2)` below `1e-8`).
#[cfg(feature = "alloc")]
#[inline]
pub(super) fn psi_prime_of(b: f64, tau: f64) -> f64 {
    let x = b * tau;
    if x.abs() < 1e-8 {
        tau * (1.0 - 0.5 * x)
    } else {
        -libm::expm1(-x) / b
    }
}

/// `|B tau|` below which the f32 forms use their series.
pub(super) const SERIES_X_F32: f32 = 0.5;

/// `1/k!`, `k = 2..=11`, in `f32`: the series' coefficients. `psi = tau^2 sum_j (-x)^j/(j + 2)!`
/// takes the first nine, to `f32` precision for `|x| < 0.5` (`0.5^9/11! = 5e-11`); the step
/// model's `phi3 = sum_j (-x)^j/(j + 3)!` the last nine (`0.5^8/11! = 1e-10`).
pub(super) const INV_FACTORIALS_F32: [f32; 10] = [
    1.0 / 2.0,
    1.0 / 6.0,
    1.0 / 24.0,
    1.0 / 120.0,
    1.0 / 720.0,
    1.0 / 5040.0,
    1.0 / 40320.0,
    1.0 / 362880.0,
    1.0 / 3628800.0,
    1.0 / 39916800.0,
];

/// `psi`'s coefficients, `1/(j + 2)!`, `j = 0..9`.
const PSI_SERIES_F32: &[f32] = INV_FACTORIALS_F32.split_at(9).0;

/// `sum_j (-x)^j c_j` by Horner, in `f32`.
#[inline(always)]
pub(super) fn series_f32(x: f32, c: &[f32]) -> f32 {
    let mut p = 0.0;
    for &cj in c.iter().rev() {
        p = cj - x * p;
    }
    p
}

/// `psi(tau)` in `f32`: the series for `|B tau| < 0.5`, else `expm1f`.
#[inline(always)]
pub(super) fn psi_f32(b: f32, tau: f32) -> f32 {
    let x = b * tau;
    if x.abs() < SERIES_X_F32 {
        tau * tau * series_f32(x, PSI_SERIES_F32)
    } else {
        (libm::expm1f(-x) + x) / (b * b)
    }
}

/// `psi'(tau)` in `f32`.
#[inline(always)]
pub(super) fn psi_prime_f32(b: f32, tau: f32) -> f32 {
    let x = b * tau;
    if x.abs() < SERIES_X_F32 {
        // phi_1 = 1 - x phi_2.
        tau * (1.0 - x * series_f32(x, PSI_SERIES_F32))
    } else {
        -libm::expm1f(-x) / b
    }
}
