//! Open- and closed-loop simulation: the plant integrated by `ode5`, sampled every step, with
//! position noise, feeding estimators only what a sensor gives (time, noisy position, input).

use super::noise::GaussianNoise;
use super::ode::dormand_prince_step;
use super::plant::Plant;
use super::signal::Signal;
use algobs::{Estimate, PdController, Sample, StateEstimator};

/// Time grid and measurement of a simulation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunSpec {
    /// Integration and sampling step (s).
    pub step: f64,
    /// Duration (s); the run has `round(duration/step) + 1` samples, `t = 0` included.
    pub duration: f64,
    /// Initial position and velocity.
    pub initial: [f64; 2],
    /// Standard deviation of the additive Gaussian position noise (0: none).
    pub noise: f64,
    /// Seed of the noise.
    pub seed: u64,
}

impl RunSpec {
    /// `duration` s at the step `step`, from rest at 0, without noise (seed 1).
    pub fn new(step: f64, duration: f64) -> Self {
        Self {
            step,
            duration,
            initial: [0.0, 0.0],
            noise: 0.0,
            seed: 1,
        }
    }

    /// The same run from the position and velocity `initial`.
    pub fn starting_at(self, initial: [f64; 2]) -> Self {
        Self { initial, ..self }
    }

    /// The same run with position noise of standard deviation `noise` from the seed `seed`.
    pub fn with_noise(self, noise: f64, seed: u64) -> Self {
        Self {
            noise,
            seed,
            ..self
        }
    }

    /// Number of samples.
    pub fn samples(&self) -> usize {
        (self.duration / self.step).round() as usize + 1
    }
}

/// A simulated run: true states and what the sensor saw, one entry per sample.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trajectory {
    /// Sample times.
    pub t: Vec<f64>,
    /// True position.
    pub theta: Vec<f64>,
    /// True velocity.
    pub omega: Vec<f64>,
    /// True acceleration at the sample (for a held input: just before the sample, under the
    /// input that acted up to it, which is what the estimators are given).
    pub alpha: Vec<f64>,
    /// Applied (saturated) input: for a smooth input its value at the sample; in closed loop the
    /// value held over the interval ending at the sample.
    pub input: Vec<f64>,
    /// Measured position: `theta` plus noise.
    pub measured: Vec<f64>,
}

impl Trajectory {
    /// The samples an estimator is given.
    pub fn samples(&self) -> Vec<Sample> {
        (0..self.t.len())
            .map(|k| Sample::new(self.t[k], self.measured[k], self.input[k]))
            .collect()
    }

    fn push(&mut self, t: f64, x: [f64; 2], alpha: f64, input: f64, measured: f64) {
        self.t.push(t);
        self.theta.push(x[0]);
        self.omega.push(x[1]);
        self.alpha.push(alpha);
        self.input.push(input);
        self.measured.push(measured);
    }
}

/// Simulate the plant driven by the input signal `input` (saturated by the amplifier).
pub fn open_loop(plant: &Plant, input: &Signal, spec: &RunSpec) -> Trajectory {
    let mut noise = GaussianNoise::new(spec.noise, spec.seed);
    let n = spec.samples();
    let mut traj = Trajectory::default();
    let mut x = spec.initial;
    let mut f = |t: f64, x: &[f64; 2]| [x[1], plant.acceleration(x[1], input.value(t))];
    for k in 0..n {
        let t = k as f64 * spec.step;
        let v = plant.saturate(input.value(t));
        traj.push(t, x, plant.acceleration(x[1], v), v, x[0] + noise.sample());
        x = dormand_prince_step(&mut f, t, &x, spec.step);
    }
    traj
}

/// [`open_loop`] sampled at the given times (any increasing grid: jittered, rounded, with
/// dropped samples), integrated by `ode5` with `substeps` equal sub-steps per interval (a
/// tight tolerance: the integrator is independent of the estimators' exact step models), with
/// noise of standard deviation `noise` from `seed`. The initial state is at `times[0]`.
pub fn open_loop_at(
    plant: &Plant,
    input: &Signal,
    times: &[f64],
    initial: [f64; 2],
    substeps: usize,
    noise: f64,
    seed: u64,
) -> Trajectory {
    let mut noise = GaussianNoise::new(noise, seed);
    let mut traj = Trajectory::default();
    let mut x = initial;
    let mut f = |t: f64, x: &[f64; 2]| [x[1], plant.acceleration(x[1], input.value(t))];
    for (k, &t) in times.iter().enumerate() {
        let v = plant.saturate(input.value(t));
        traj.push(t, x, plant.acceleration(x[1], v), v, x[0] + noise.sample());
        if let Some(&next) = times.get(k + 1) {
            let h = (next - t) / substeps.max(1) as f64;
            for j in 0..substeps.max(1) {
                x = dormand_prince_step(&mut f, t + j as f64 * h, &x, h);
            }
        }
    }
    traj
}

/// Sample times from 0 to `duration`: nominal step `step`, each step scaled by a uniform
/// factor in `[1 - jitter, 1 + jitter]`, and each sample after the first dropped with
/// probability `drop` (seeded; the steps are the independent draws of a portable generator).
pub fn jittered_times(step: f64, duration: f64, jitter: f64, drop: f64, seed: u64) -> Vec<f64> {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut times = vec![0.0];
    let mut t = 0.0;
    loop {
        let r: f64 = rng.random();
        t += step * (1.0 + jitter * (2.0 * r - 1.0));
        if t > duration {
            break;
        }
        let d: f64 = rng.random();
        if d >= drop {
            times.push(t);
        }
    }
    times
}

/// A closed-loop run: the trajectory, the estimates the controller used and the reference.
#[derive(Clone, Debug, Default)]
pub struct ClosedLoopRun {
    /// Plant and sensor.
    pub trajectory: Trajectory,
    /// The estimator's output at each sample.
    pub estimates: Vec<Estimate>,
    /// Reference position at each sample.
    pub reference: Vec<f64>,
    /// Commanded voltage computed at each sample and held until the next one (before the
    /// amplifier's saturation; the controller already limits it to the same range).
    pub command: Vec<f64>,
}

/// Close the loop: at each `t[k]` the sensor reads `y[k] = theta(t[k]) + noise`, the estimator
/// gets `(t[k], y[k], V[k-1])` (the voltage that acted up to `t[k]`, 0 before the first
/// command), the controller computes `V[k]` from the reference and the estimate, and the plant
/// integrates one `ode5` step with `V[k]` held over `[t[k], t[k+1])`.
pub fn closed_loop(
    plant: &Plant,
    controller: &PdController,
    estimator: &mut dyn StateEstimator,
    reference: &Signal,
    spec: &RunSpec,
) -> ClosedLoopRun {
    let mut noise = GaussianNoise::new(spec.noise, spec.seed);
    let n = spec.samples();
    let mut run = ClosedLoopRun::default();
    let mut x = spec.initial;
    let mut held = 0.0;
    for k in 0..n {
        let t = k as f64 * spec.step;
        let y = x[0] + noise.sample();
        let applied = plant.saturate(held);
        run.trajectory
            .push(t, x, plant.acceleration(x[1], applied), applied, y);
        let est = estimator.update(Sample::new(t, y, applied));
        let (r, dr, _) = reference.eval(t);
        let v = controller.control(r, dr, y, &est);
        run.estimates.push(est);
        run.reference.push(r);
        run.command.push(v);
        held = v;
        let u = plant.saturate(v);
        let mut f = |_t: f64, x: &[f64; 2]| [x[1], plant.acceleration(x[1], u)];
        x = dormand_prince_step(&mut f, t, &x, spec.step);
    }
    run
}
