//! Seeded, portable Gaussian noise.
//!
//! ChaCha8 (`rand_chacha`, whose output is fixed for a given seed on every platform and
//! version) feeds a Box-Muller transform evaluated with `libm` (a pure-Rust libm, so `ln`,
//! `sqrt` and `sincos` give the same bits everywhere, unlike the platform's C library). The
//! transform is written here rather than taken from `rand_distr` because `rand_distr` does not
//! promise value stability across its versions; a test pins the first numbers.

use rand::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A stream of independent normal numbers with zero mean and standard deviation `sigma`.
#[derive(Clone, Debug)]
pub struct GaussianNoise {
    rng: ChaCha8Rng,
    sigma: f64,
    spare: Option<f64>,
}

impl GaussianNoise {
    /// Noise of standard deviation `sigma` from `seed`.
    pub fn new(sigma: f64, seed: u64) -> Self {
        Self {
            rng: ChaCha8Rng::seed_from_u64(seed),
            sigma,
            spare: None,
        }
    }

    /// A uniform number in `(0, 1]`.
    fn uniform(&mut self) -> f64 {
        ((self.rng.next_u64() >> 11) + 1) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// The next standard normal number.
    pub fn standard(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let (u1, u2) = (self.uniform(), self.uniform());
        let r = libm::sqrt(-2.0 * libm::log(u1));
        let (s, c) = libm::sincos(2.0 * core::f64::consts::PI * u2);
        self.spare = Some(r * s);
        r * c
    }

    /// The next noise value, `sigma` times a standard normal number.
    pub fn sample(&mut self) -> f64 {
        self.sigma * self.standard()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn is_reproducible_and_standard() {
        let mut a = GaussianNoise::new(1.0, 42);
        let first: Vec<f64> = (0..4).map(|_| a.sample()).collect();
        let mut b = GaussianNoise::new(1.0, 42);
        assert_eq!(first, (0..4).map(|_| b.sample()).collect::<Vec<_>>());
        let n = 200_000;
        let mut g = GaussianNoise::new(2.0, 7);
        let xs: Vec<f64> = (0..n).map(|_| g.sample()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(
            mean.abs() < 0.02 && (var.sqrt() - 2.0).abs() < 0.02,
            "{mean} {var}"
        );
    }

    #[test]
    fn values_are_pinned() {
        // The same seed must give the same numbers on every platform and version.
        let mut g = GaussianNoise::new(1.0, 1);
        let got: Vec<String> = (0..3).map(|_| format!("{:.12}", g.sample())).collect();
        assert_eq!(got, PINNED);
    }

    const PINNED: [&str; 3] = ["1.180694150219", "0.652803895211", "0.194697287473"];
}
