//! A motor's log to try the tools on, as a rig would write it: the simulator of this module
//! (Dormand-Prince `ode5` on [`Plant`], Karnopp friction, a 10 V amplifier) driven by one of a
//! few inputs, sampled at a rate, the position with white noise and, if asked, an encoder's
//! counts; written as `t,position,input` (the default column names of every reader), with the
//! true position, velocity and acceleration beside them on request. `algobs simulate` and the
//! Python package's `simulate(...).to_csv` write it.

use super::load::quantize;
use super::noise::GaussianNoise;
use super::ode::dormand_prince_step;
use super::plant::Plant;
use super::signal::bezier;
use super::simulate::Trajectory;
use algobs::MotorParams;
use std::f64::consts::PI;
use std::io::{self, Write};

/// The input driving the motor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Drive {
    /// The paper's open-loop input, `mean + amplitude phi(t)` with the rest-to-rest Bezier
    /// polynomial of ERRATA over `[0, 1]` s (one way: no reversal).
    Paper,
    /// `mean + amplitude sin(2 pi frequency t)`.
    Sine,
    /// `mean + amplitude (sin(2 pi 1.3 t) + 0.5625 sin(2 pi 3.7 t + 1) + 0.25 sin(2 pi 9.1 t + 2))`:
    /// rich excitation with reversals (with the defaults, `0.3 + 1.6 sin(..) + 0.9 sin(..) + 0.4 sin(..)`).
    Multisine,
    /// A square wave, `mean + amplitude` for the first half of each period of
    /// `1/frequency`, `mean - amplitude` for the second, each sample's value held until the
    /// next sample (a digital controller's output: read it with the held input model).
    Steps,
}

impl Drive {
    /// Whether the input is held between samples (else smooth).
    pub fn held(&self) -> bool {
        matches!(self, Drive::Steps)
    }

    /// The default `(mean, amplitude, frequency)` of the input.
    pub fn defaults(&self) -> (f64, f64, f64) {
        match self {
            Drive::Paper => (0.8, 1.0, 1.0),
            Drive::Sine => (0.3, 0.9, 0.5),
            Drive::Multisine => (0.3, 1.6, 1.0),
            Drive::Steps => (0.0, 0.5, 0.5),
        }
    }
}

/// What to simulate: the motor, its input, the sampling, the sensor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LogSpec {
    /// The motor (the model and the friction's offset).
    pub plant: Plant,
    /// The input's shape.
    pub drive: Drive,
    /// Its mean and amplitude (V) and frequency (Hz; the paper's input has none).
    pub mean: f64,
    /// See [`LogSpec::mean`].
    pub amplitude: f64,
    /// See [`LogSpec::mean`].
    pub frequency: f64,
    /// Samples per second.
    pub rate: f64,
    /// Seconds (`round(duration rate) + 1` samples from `t = 0`).
    pub duration: f64,
    /// The position noise's standard deviation (rad; 0: none).
    pub noise: f64,
    /// The noise's seed.
    pub seed: u64,
    /// Initial position (rad) and velocity (rad/s).
    pub initial: [f64; 2],
    /// Counts per revolution of an encoder: the position is logged as its count
    /// (`floor(theta / q)`, `q = 2 pi / counts`, of the noisy position), else in rad.
    pub counts: Option<f64>,
}

impl Default for LogSpec {
    /// The paper's motor (A 61.14, B 15.14, mu 2) in its open-loop experiment: 2 s at 1 kHz
    /// from `theta(0) = 100` at rest, `V = 0.8 + phi(t)`, noise 1e-3 rad.
    fn default() -> Self {
        Self::new(Drive::Paper)
    }
}

/// A setting of [`LogSpec`] out of range (its name and value; the front ends say which of
/// their options it is).
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error("{name} {}: {rule}", algobs::params::Num(*value))]
pub struct LogSpecError {
    /// The setting's name (`rate`, `duration`, ...).
    pub name: &'static str,
    /// Its value.
    pub value: f64,
    /// What it must be.
    pub rule: &'static str,
}

/// The most samples a simulated log may have.
pub const MAX_SAMPLES: f64 = 1e8;

impl LogSpec {
    /// The paper's motor and sampling with `drive` at its default mean, amplitude and
    /// frequency.
    pub fn new(drive: Drive) -> Self {
        let (mean, amplitude, frequency) = drive.defaults();
        Self {
            plant: Plant::new(MotorParams::PAPER),
            drive,
            mean,
            amplitude,
            frequency,
            rate: 1000.0,
            duration: 2.0,
            noise: 1e-3,
            seed: 1,
            initial: [100.0, 0.0],
            counts: None,
        }
    }

    /// Check the settings.
    pub fn check(&self) -> Result<(), LogSpecError> {
        let err = |name, value, rule| Err(LogSpecError { name, value, rule });
        let positive = "must be a finite number > 0";
        for (name, v) in [
            ("rate", self.rate),
            ("duration", self.duration),
            ("frequency", self.frequency),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return err(name, v, positive);
            }
        }
        if !(self.noise.is_finite() && self.noise >= 0.0) {
            return err("noise", self.noise, "must be a finite number >= 0");
        }
        for (name, v) in [
            ("mean", self.mean),
            ("amplitude", self.amplitude),
            ("initial position", self.initial[0]),
            ("initial velocity", self.initial[1]),
        ] {
            if !v.is_finite() {
                return err(name, v, "must be finite");
            }
        }
        if let Some(c) = self.counts {
            if !(c.is_finite() && c >= 1.0) {
                return err("counts", c, "must be a finite number >= 1");
            }
        }
        if self.rate * self.duration > MAX_SAMPLES {
            return err(
                "duration",
                self.duration,
                "times the rate makes more than 1e8 samples",
            );
        }
        if self.plant.validate().is_err() {
            return err("offset", self.plant.offset, "must be finite");
        }
        Ok(())
    }

    /// The input at `t`.
    pub fn input(&self, t: f64) -> f64 {
        let w = 2.0 * PI * self.frequency;
        match self.drive {
            Drive::Paper => self.mean + self.amplitude * bezier(t).0,
            Drive::Sine => self.mean + self.amplitude * (w * t).sin(),
            Drive::Multisine => {
                let s = (2.0 * PI * 1.3 * t).sin()
                    + 0.5625 * (2.0 * PI * 3.7 * t + 1.0).sin()
                    + 0.25 * (2.0 * PI * 9.1 * t + 2.0).sin();
                self.mean + self.amplitude * s
            }
            Drive::Steps => {
                let phase = (t * self.frequency).fract();
                let sign = if phase < 0.5 { 1.0 } else { -1.0 };
                self.mean + sign * self.amplitude
            }
        }
    }

    /// Run it (checked first): every sample's time, true state, input, and the sensor's
    /// position (noisy, in rad; [`LogSpec::position_text`] gives the logged value).
    pub fn run(&self) -> Result<Trajectory, LogSpecError> {
        self.check()?;
        let h = 1.0 / self.rate;
        let n = (self.duration * self.rate).round() as usize + 1;
        let mut noise = GaussianNoise::new(self.noise, self.seed);
        let mut traj = Trajectory::default();
        let plant = self.plant;
        let mut x = self.initial;
        // Four ode5 steps per sample (its error is then far below any noise here).
        const SUB: usize = 4;
        for k in 0..n {
            let t = k as f64 * h;
            let v = plant.saturate(self.input(t));
            traj.t.push(t);
            traj.theta.push(x[0]);
            traj.omega.push(x[1]);
            traj.alpha.push(plant.acceleration(x[1], v));
            traj.input.push(v);
            traj.measured.push(x[0] + noise.sample());
            let held = self.drive.held();
            let mut f = |s: f64, x: &[f64; 2]| {
                let u = if held { v } else { self.input(s) };
                [x[1], plant.acceleration(x[1], u)]
            };
            for j in 0..SUB {
                x = dormand_prince_step(&mut f, t + j as f64 * h / SUB as f64, &x, h / SUB as f64);
            }
        }
        Ok(traj)
    }

    /// The header of the log: `t,position,input`, and `theta,velocity,acceleration` (the
    /// truth) with `truth`.
    pub fn header(truth: bool) -> &'static str {
        if truth {
            "t,position,input,theta,velocity,acceleration"
        } else {
            "t,position,input"
        }
    }

    /// Write the log of `traj` (from [`LogSpec::run`]) as CSV: the header, one row per
    /// sample, numbers in their shortest round-trip form (the position as an integer count
    /// with [`LogSpec::counts`]).
    pub fn write(&self, traj: &Trajectory, w: &mut dyn Write, truth: bool) -> io::Result<()> {
        writeln!(w, "{}", Self::header(truth))?;
        let mut line = String::with_capacity(128);
        for k in 0..traj.t.len() {
            line.clear();
            crate::write::push_number(&mut line, traj.t[k]);
            line.push(',');
            match self.counts {
                Some(c) => {
                    let q = 2.0 * PI / c;
                    let count = quantize(traj.measured[k], Some(c)) / q;
                    crate::write::push_number(&mut line, count.round());
                }
                None => crate::write::push_number(&mut line, traj.measured[k]),
            }
            line.push(',');
            crate::write::push_number(&mut line, traj.input[k]);
            if truth {
                for v in [traj.theta[k], traj.omega[k], traj.alpha[k]] {
                    line.push(',');
                    crate::write::push_number(&mut line, v);
                }
            }
            line.push('\n');
            w.write_all(line.as_bytes())?;
        }
        Ok(())
    }
}
