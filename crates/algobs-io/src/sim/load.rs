//! Open-loop runs with what the observers' model leaves out: a load torque that changes with
//! time (a step on a time window, or a sine), an input given as any function of time (a
//! two-part input), and an encoder's quantization of the position.
//!
//! The load `d(t)` (rad/s^2, acceleration units like `Gamma`) enters the plant as a
//! time-varying friction offset: `theta'' = A sat(V) - B theta' - F - d(t)`, with Karnopp's
//! stick band seeing it ([`Plant::friction`] with `offset = d(t)`), so a load that the drive
//! cannot overcome holds the motor at rest. The truth `alpha` includes it.

use super::noise::GaussianNoise;
use super::ode::dormand_prince_step;
use super::plant::Plant;
use super::simulate::{RunSpec, Trajectory};

/// A load torque (acceleration units, opposing positive motion when positive).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Load {
    /// No load.
    None,
    /// `value` on `[start, end)`, 0 elsewhere. Each integration step takes the value at its
    /// start time (so a window whose ends lie on the sampling grid is applied exactly, with no
    /// step straddling an edge).
    Window {
        /// Start (s).
        start: f64,
        /// End (s), excluded.
        end: f64,
        /// Load (rad/s^2).
        value: f64,
    },
    /// `amplitude sin(2 pi frequency t + phase)`, evaluated at every integrator stage.
    Sine {
        /// Amplitude (rad/s^2).
        amplitude: f64,
        /// Frequency (Hz).
        frequency: f64,
        /// Phase (rad).
        phase: f64,
    },
}

impl Load {
    /// The load at time `t` inside the integration step that starts at `step_start`.
    pub fn at(&self, t: f64, step_start: f64) -> f64 {
        match *self {
            Load::None => 0.0,
            Load::Window { start, end, value } => {
                if step_start >= start && step_start < end {
                    value
                } else {
                    0.0
                }
            }
            Load::Sine {
                amplitude,
                frequency,
                phase,
            } => amplitude * libm::sin(2.0 * core::f64::consts::PI * frequency * t + phase),
        }
    }
}

/// An encoder's reading of `theta` with `counts` counts per revolution: the count
/// `floor(theta / q)` times `q = 2 pi / counts` (rad); `None` keeps the position unquantized.
pub fn quantize(theta: f64, counts: Option<f64>) -> f64 {
    match counts {
        Some(c) => {
            let q = 2.0 * core::f64::consts::PI / c;
            libm::floor(theta / q) * q
        }
        None => theta,
    }
}

/// [`super::open_loop`] with the input any function of time, a load torque, and the measured
/// position (truth plus the spec's Gaussian noise) quantized to `counts` counts per revolution.
pub fn open_loop_loaded(
    plant: &Plant,
    input: &dyn Fn(f64) -> f64,
    load: &Load,
    counts: Option<f64>,
    spec: &RunSpec,
) -> Trajectory {
    let mut noise = GaussianNoise::new(spec.noise, spec.seed);
    let n = spec.samples();
    let mut traj = Trajectory::default();
    let mut x = spec.initial;
    let accel = |t: f64, step_start: f64, omega: f64| {
        let with_load = Plant {
            offset: plant.offset + load.at(t, step_start),
            ..*plant
        };
        with_load.acceleration(omega, input(t))
    };
    for k in 0..n {
        let t = k as f64 * spec.step;
        let v = plant.saturate(input(t));
        let measured = quantize(x[0] + noise.sample(), counts);
        traj.t.push(t);
        traj.theta.push(x[0]);
        traj.omega.push(x[1]);
        traj.alpha.push(accel(t, t, x[1]));
        traj.input.push(v);
        traj.measured.push(measured);
        let mut f = |s: f64, x: &[f64; 2]| [x[1], accel(s, t, x[1])];
        x = dormand_prince_step(&mut f, t, &x, spec.step);
    }
    traj
}

#[cfg(test)]
mod tests {
    use super::*;
    use algobs::MotorParams;

    #[test]
    fn a_window_load_slows_the_motor_and_quantization_floors() {
        let plant = Plant::new(MotorParams::PAPER);
        let spec = RunSpec::new(1e-3, 1.0);
        let free = open_loop_loaded(&plant, &|_| 0.5, &Load::None, None, &spec);
        let load = Load::Window {
            start: 0.5,
            end: 0.7,
            value: 6.0,
        };
        let loaded = open_loop_loaded(&plant, &|_| 0.5, &load, Some(8192.0), &spec);
        assert_eq!(free.omega[500], loaded.omega[500]);
        assert!(loaded.omega[700] < free.omega[700] - 0.1);
        // The truth's acceleration carries the load.
        let p = MotorParams::PAPER;
        let expected = p.a() * 0.5 - p.b() * loaded.omega[600] - p.mu() - 6.0;
        assert!((loaded.alpha[600] - expected).abs() < 1e-12);
        assert!(
            (loaded.alpha[800]
                - (expected + 6.0 - p.b() * (loaded.omega[800] - loaded.omega[600])))
                .abs()
                < 1e-12
        );
        let q = 2.0 * core::f64::consts::PI / 8192.0;
        for (m, th) in loaded.measured.iter().zip(&loaded.theta) {
            assert!(*m <= *th && th - m < q);
            assert!(((m / q) - (m / q).round()).abs() < 1e-9);
        }
    }
}
