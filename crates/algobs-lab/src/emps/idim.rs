//! The EMPS benchmark's reference pipeline (IDIM-LS states), to compare against on the same
//! samples: a 4th-order Butterworth low-pass run forward and backward, central differences for
//! velocity and acceleration (Janot, Gautier, Brunot 2019).
//!
//! The Butterworth filter is two RBJ biquads with the Butterworth quality factors
//! `Q = 1/(2 cos(pi/8))` and `1/(2 cos(3 pi/8))`, which is the bilinear transform of the analogue
//! prototype prewarped at the cut-off. Run forward then backward (zero phase); the ends are
//! padded by odd reflection of 3 periods of the cut-off to tame the transients.

/// One biquad section `b0 + b1 z^-1 + b2 z^-2 / (1 + a1 z^-1 + a2 z^-2)`.
#[derive(Clone, Copy, Debug)]
struct Biquad {
    b: [f64; 3],
    a: [f64; 2],
}

impl Biquad {
    fn lowpass(cutoff: f64, fs: f64, q: f64) -> Self {
        let w0 = 2.0 * std::f64::consts::PI * cutoff / fs;
        let (s, c) = w0.sin_cos();
        let alpha = s / (2.0 * q);
        let a0 = 1.0 + alpha;
        Biquad {
            b: [(1.0 - c) / 2.0 / a0, (1.0 - c) / a0, (1.0 - c) / 2.0 / a0],
            a: [-2.0 * c / a0, (1.0 - alpha) / a0],
        }
    }

    /// Filter in place (direct form II transposed, starting at the first value's steady state).
    fn run(&self, x: &mut [f64]) {
        let Some(&x0) = x.first() else { return };
        // Steady state for a constant input x0 (DC gain 1).
        let mut z1 = x0 * (1.0 - self.b[0]);
        let mut z2 = x0 * (self.b[2] - self.a[1]);
        for v in x.iter_mut() {
            let input = *v;
            let y = self.b[0] * input + z1;
            z1 = self.b[1] * input - self.a[0] * y + z2;
            z2 = self.b[2] * input - self.a[1] * y;
            *v = y;
        }
    }
}

/// Zero-phase 4th-order Butterworth low-pass of `x` sampled at `fs`, cut-off `cutoff` (Hz).
pub fn butterworth_filtfilt(x: &[f64], cutoff: f64, fs: f64) -> Vec<f64> {
    let n = x.len();
    if n < 2 {
        return x.to_vec();
    }
    let pad = ((3.0 * fs / cutoff).round() as usize).min(n - 1);
    // Odd reflection about both ends.
    let mut y = Vec::with_capacity(n + 2 * pad);
    y.extend((1..=pad).rev().map(|i| 2.0 * x[0] - x[i]));
    y.extend_from_slice(x);
    y.extend((1..=pad).map(|i| 2.0 * x[n - 1] - x[n - 1 - i]));
    let sections = [std::f64::consts::PI / 8.0, 3.0 * std::f64::consts::PI / 8.0]
        .map(|t| Biquad::lowpass(cutoff, fs, 1.0 / (2.0 * t.cos())));
    for s in &sections {
        s.run(&mut y);
    }
    y.reverse();
    for s in &sections {
        s.run(&mut y);
    }
    y.reverse();
    y[pad..pad + n].to_vec()
}

/// Central differences of `x` at step `h`: `(x[k+1] - x[k-1]) / 2h` (one-sided at the ends).
pub fn central_difference(x: &[f64], h: f64) -> Vec<f64> {
    let n = x.len();
    (0..n)
        .map(|k| match (k, n) {
            (_, 0 | 1) => 0.0,
            (0, _) => (x[1] - x[0]) / h,
            (k, n) if k == n - 1 => (x[k] - x[k - 1]) / h,
            _ => (x[k + 1] - x[k - 1]) / (2.0 * h),
        })
        .collect()
}

/// Relative error `|f - model| / |f|` over the given sample indices.
pub fn relative_error(f: &[f64], model: &[f64], indices: impl Iterator<Item = usize>) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for k in indices {
        num += (f[k] - model[k]).powi(2);
        den += f[k] * f[k];
    }
    (num / den).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn butterworth_passes_low_and_stops_high_without_phase() {
        let fs = 1000.0;
        let tone = |f: f64| {
            (0..4000)
                .map(|k| (2.0 * std::f64::consts::PI * f * k as f64 / fs).sin())
                .collect::<Vec<f64>>()
        };
        let amp =
            |x: &[f64]| (2.0 * x[1000..3000].iter().map(|v| v * v).sum::<f64>() / 2000.0).sqrt();
        let low = tone(10.0);
        let y = butterworth_filtfilt(&low, 100.0, fs);
        assert!((amp(&y) - 1.0).abs() < 1e-3, "{}", amp(&y));
        // Zero phase: the filtered low tone lies on the original.
        assert!(low[1000..3000]
            .iter()
            .zip(&y[1000..3000])
            .all(|(a, b)| (a - b).abs() < 2e-3));
        // At the cut-off, twice through a 4th-order Butterworth: |H|^2 = 1/2.
        assert!((amp(&butterworth_filtfilt(&tone(100.0), 100.0, fs)) - 0.5).abs() < 0.01);
        assert!(amp(&butterworth_filtfilt(&tone(300.0), 100.0, fs)) < 1e-3);
        assert_eq!(
            central_difference(&[0.0, 1.0, 4.0, 9.0], 1.0),
            vec![1.0, 2.0, 4.0, 5.0]
        );
    }
}
