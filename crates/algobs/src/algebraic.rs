//! The paper's algebraic velocity and acceleration observer (eqs. 12-17, corrected by ERRATA).
//!
//! ## Mathematics
//! Multiplying the Laplace transform of `theta'' + B theta' + Gamma = A V` by `s`, taking the
//! third derivative in `s` (which annihilates the initial conditions and the constant
//! disturbance `Gamma`) and dividing by `s^2` gives, back in time (ERRATA, corrected eq. 13):
//!
//! ```text
//! t^3 theta'(t) = 6 t^2 theta - 18 I1[s theta] + 6 I2[theta]
//!               - B t^3 theta + 6 B I1[s^2 theta] - 6 B I2[s theta]
//!               + A I1[s^3 V] - 3 A I2[s^2 V]
//! ```
//!
//! with `I1[f] = int_0^t f` and `I2[f] = int_0^t int_0^s f`, and (ERRATA, corrected eq. 15)
//!
//! ```text
//! t^3 theta''(t) = (3 t^2 - B t^3) theta' + (-6 t + 3 B t^2) theta + A t^3 V + y1.
//! ```
//!
//! It is run, as ERRATA's real-time form of eqs. (16)-(17), as a chain of integrators that
//! start at zero:
//!
//! ```text
//! z2' = g2 = (6 - 6 B t) theta - 3 A t^2 V                      (y1 = z2)
//! z1' = g1 + z2,   g1 = (-18 t + 6 B t^2) theta + A t^3 V
//! theta'_e  = (6/t - B) theta + z1/t^3
//! theta''_e = (3/t - B) theta'_e + (-6/t^2 + 3 B/t) theta + A V + z2/t^3
//! ```
//!
//! ## Discretisation
//! Each step integrates the chain exactly in structure over `[t[k-1], t[k]]`:
//! `z2 += int g2`, `z1 += int g1 + h z2(t[k-1]) + int (t[k] - r) g2(r) dr`, with the integrals
//! of the cubic through the last four samples (`CubicWeights` in `quadrature.rs`): fourth order on any,
//! possibly jittered, time grid, causal, no delay. The first three intervals are integrated when
//! the fourth sample arrives. Two choices keep it accurate in floating point:
//! - time runs from the first sample (`t = t_k - t_0`) and the position is taken relative to the
//!   first sample (`theta_k - theta_0`): the estimator is exactly invariant to a constant added to
//!   `theta` (ERRATA, Model), so this changes nothing mathematically but removes the
//!   cancellation of `6/t theta` against `z1/t^3` when `theta(0) = 100`;
//! - how the input acts between samples is the caller's to state ([`InputModel`]).
//!
//! ## Validity and accuracy
//! Exact (up to the quadrature error) for every trajectory of the model with any initial state
//! and a *constant* `Gamma`, i.e. while the motor has not reversed since the first sample. On the
//! paper's open-loop scenario at 1 kHz without noise, the velocity error is below `1e-6 rad/s`
//! after 0.05 s (see the lab crate's tests). The division by `t^3` makes the first milliseconds
//! ill-conditioned: no estimate is reported before [`AlgebraicConfig::startup`]. The integrals
//! grow like `t^4` and never forget: this observer is meant for runs of seconds, not hours, and
//! passes position noise straight through its `(6/t - B) theta` term.

use crate::estimator::{Estimate, InputModel, Sample, StateEstimator};
use crate::params::{non_negative, MotorParams, ParamError};
use crate::quadrature::CubicWeights;

/// Configuration of an [`AlgebraicObserver`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlgebraicConfig {
    params: MotorParams,
    startup: f64,
    input_model: InputModel,
}

impl AlgebraicConfig {
    /// Default start-up time: 0.05 s.
    pub const DEFAULT_STARTUP: f64 = 0.05;

    /// A configuration with the default start-up time and a smooth input.
    pub fn new(params: MotorParams) -> Self {
        Self {
            params,
            startup: Self::DEFAULT_STARTUP,
            input_model: InputModel::Smooth,
        }
    }

    /// Set the start-up time in seconds from the first sample during which no estimate is
    /// reported (finite, not negative: checked by [`AlgebraicObserver::new`]).
    pub fn with_startup(mut self, startup: f64) -> Self {
        self.startup = startup;
        self
    }

    /// The motor model.
    pub fn params(&self) -> MotorParams {
        self.params
    }

    /// The start-up time (s).
    pub fn startup(&self) -> f64 {
        self.startup
    }

    /// How the input acts between samples.
    pub fn input_model(&self) -> InputModel {
        self.input_model
    }

    /// Check the configuration.
    pub fn validate(&self) -> Result<(), ParamError> {
        non_negative("startup time", self.startup)?;
        Ok(())
    }

    /// Set the input model.
    pub fn with_input_model(mut self, input_model: InputModel) -> Self {
        self.input_model = input_model;
        self
    }
}

#[derive(Clone, Copy, Debug, Default)]
struct Node {
    /// Time since the first sample.
    tau: f64,
    /// Position relative to the first sample.
    p: f64,
    /// Input at the sample.
    v: f64,
}

/// The paper's algebraic observer of velocity and acceleration; see the module documentation.
#[derive(Clone, Debug)]
pub struct AlgebraicObserver {
    config: AlgebraicConfig,
    /// Number of samples accepted since the last reset.
    count: u64,
    t0: f64,
    theta0: f64,
    /// The last four samples, oldest first (only the first `count` are meaningful while `count < 4`).
    nodes: [Node; 4],
    z1: f64,
    z2: f64,
}

impl AlgebraicObserver {
    /// A new observer.
    pub fn new(config: AlgebraicConfig) -> Result<Self, ParamError> {
        config.validate()?;
        Ok(Self::unchecked(config))
    }

    fn unchecked(config: AlgebraicConfig) -> Self {
        Self {
            config,
            count: 0,
            t0: 0.0,
            theta0: 0.0,
            nodes: [Node::default(); 4],
            z1: 0.0,
            z2: 0.0,
        }
    }

    /// The configuration.
    pub fn config(&self) -> &AlgebraicConfig {
        &self.config
    }

    /// Integrands `g2`, `g1` of the chain at the nodes. For a held input, the value acting over
    /// the interval that ends at node `last` is that node's input.
    fn integrands(&self, last: usize) -> ([f64; 4], [f64; 4]) {
        let (a, b) = (self.config.params.a(), self.config.params.b());
        let held = self.nodes[last].v;
        let mut g2 = [0.0; 4];
        let mut g1 = [0.0; 4];
        for (j, n) in self.nodes.iter().enumerate() {
            let v = match self.config.input_model {
                InputModel::Smooth => n.v,
                InputModel::ZeroOrderHold => held,
            };
            let t = n.tau;
            // ERRATA real-time form: z2' = (6 - 6 B t) theta - 3 A t^2 V.
            g2[j] = (6.0 - 6.0 * b * t) * n.p - 3.0 * a * t * t * v;
            // z1' = (-18 t + 6 B t^2) theta + A t^3 V + z2.
            g1[j] = (-18.0 * t + 6.0 * b * t * t) * n.p + a * t * t * t * v;
        }
        (g2, g1)
    }

    /// Advance the chain over the interval between nodes `last - 1` and `last`.
    fn integrate_interval(&mut self, last: usize) {
        let taus = self.nodes.map(|n| n.tau);
        let (lo, hi) = (taus[last - 1], taus[last]);
        let q = CubicWeights::new(taus, lo, hi);
        let (g2, g1) = self.integrands(last);
        // z1(hi) = z1(lo) + int g1 + int_lo^hi z2, and int_lo^hi z2 = h z2(lo) + int (hi - r) g2(r) dr.
        self.z1 += q.integral(&g1) + (hi - lo) * self.z2 + q.lever_integral(&g2);
        self.z2 += q.integral(&g2);
    }

    fn estimate(&self) -> Estimate {
        let n = self.nodes[3];
        let t = n.tau;
        if self.count < 4 || t < self.config.startup || t <= 0.0 {
            return Estimate::NOT_READY;
        }
        let (a, b) = (self.config.params.a(), self.config.params.b());
        let t3 = t * t * t;
        // Corrected eq. (13): theta' = (6/t - B) theta + z1/t^3.
        let velocity = (6.0 / t - b) * n.p + self.z1 / t3;
        // Smooth: V(t); held: the value that acted up to t, which is also the sample's input.
        let v = n.v;
        // Corrected eq. (15): theta'' = (3/t - B) theta' + (-6/t^2 + 3B/t) theta + A V + y1/t^3.
        let acceleration =
            (3.0 / t - b) * velocity + (-6.0 / (t * t) + 3.0 * b / t) * n.p + a * v + self.z2 / t3;
        // Eq. (18): Gamma = A V - theta'' - B theta'.
        Estimate::ready(velocity, acceleration)
            .with_disturbance(a * v - acceleration - b * velocity)
    }
}

impl StateEstimator for AlgebraicObserver {
    fn update(&mut self, s: Sample) -> Estimate {
        if !s.is_finite() {
            return Estimate::NOT_READY;
        }
        if self.count == 0 {
            self.t0 = s.t;
            self.theta0 = s.position;
        }
        let node = Node {
            tau: s.t - self.t0,
            p: s.position - self.theta0,
            v: s.input,
        };
        if self.count > 0 {
            let newest = (self.count.min(4) - 1) as usize;
            if node.tau <= self.nodes[newest].tau {
                return Estimate::NOT_READY;
            }
        }
        if self.count < 4 {
            self.nodes[self.count as usize] = node;
            self.count += 1;
            if self.count == 4 {
                // The first three intervals, with the cubic through the first four samples.
                for last in 1..4 {
                    self.integrate_interval(last);
                }
            }
        } else {
            self.nodes = [self.nodes[1], self.nodes[2], self.nodes[3], node];
            self.count = self.count.saturating_add(1);
            self.integrate_interval(3);
        }
        self.estimate()
    }

    fn reset(&mut self) {
        *self = Self::unchecked(self.config);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exact solution of theta'' + B theta' + G = A V for constant V: a closed form to test
    /// against without any integrator.
    fn exact(a: f64, b: f64, g: f64, v: f64, th0: f64, om0: f64, t: f64) -> (f64, f64, f64) {
        let f = a * v - g; // constant drive
        let w_inf = f / b;
        let e = libm::exp(-b * t);
        let om = w_inf + (om0 - w_inf) * e;
        let th = th0 + w_inf * t + (om0 - w_inf) * (1.0 - e) / b;
        let acc = f - b * om;
        (th, om, acc)
    }

    fn run(cfg: AlgebraicConfig, th0: f64, om0: f64, g: f64, v: f64, h: f64) -> f64 {
        let p = cfg.params;
        let mut obs = AlgebraicObserver::new(cfg).unwrap();
        let mut worst: f64 = 0.0;
        let mut k = 0;
        loop {
            let t = 3.0 + k as f64 * h; // a clock that does not start at zero
            if t > 4.0 {
                break;
            }
            let (th, om, acc) = exact(p.a(), p.b(), g, v, th0, om0, t - 3.0);
            let e = obs.update(Sample::new(t, th, v));
            if t - 3.0 >= 0.1 {
                assert!(e.ready);
                worst = worst
                    .max((e.velocity - om).abs())
                    .max((e.acceleration - acc).abs() / 10.0);
            } else if t - 3.0 < cfg.startup {
                assert!(!e.ready);
            }
            k += 1;
        }
        worst
    }

    #[test]
    fn exact_for_any_initial_state_and_constant_disturbance() {
        let cfg = AlgebraicConfig::new(MotorParams::new(61.14, 15.14, 2.0).unwrap());
        for (th0, om0, g) in [
            (0.0, 0.0, 2.0),
            (100.0, 3.0, 2.0),
            (-5.0, 10.0, -1.0),
            (1e3, 0.5, 0.0),
        ] {
            let w = run(cfg, th0, om0, g, 0.8, 1e-3);
            assert!(w < 1e-6, "theta0 {th0} omega0 {om0} Gamma {g}: {w}");
        }
    }

    #[test]
    fn a_wrong_model_is_detected() {
        // The same data with B off by 10 %: the estimate must be visibly wrong, so the tests
        // above do check the model terms.
        let p = MotorParams::new(61.14, 15.14, 2.0).unwrap();
        let mut cfg = AlgebraicConfig::new(MotorParams::new(61.14, 16.65, 2.0).unwrap());
        cfg.startup = 0.05;
        let mut obs = AlgebraicObserver::new(cfg).unwrap();
        let mut err: f64 = 0.0;
        for k in 0..1000 {
            let t = k as f64 * 1e-3;
            let (th, om, _) = exact(p.a(), p.b(), 2.0, 0.8, 0.0, 0.0, t);
            let e = obs.update(Sample::new(t, th, 0.8));
            if e.ready {
                err = err.max((e.velocity - om).abs());
            }
        }
        assert!(err > 1e-2, "{err}");
    }

    #[test]
    fn rejects_non_finite_and_non_increasing_samples() {
        let mut obs = AlgebraicObserver::new(AlgebraicConfig::new(MotorParams::PAPER)).unwrap();
        for k in 0..100 {
            obs.update(Sample::new(k as f64 * 1e-3, 0.0, 0.0));
        }
        let before = obs.clone();
        assert!(!obs.update(Sample::new(0.2, f64::NAN, 0.0)).ready);
        assert!(!obs.update(Sample::new(0.05, 0.0, 0.0)).ready);
        assert!(!obs.update(Sample::new(0.099, 0.0, 0.0)).ready);
        assert_eq!(obs.z1, before.z1);
        assert_eq!(obs.count, before.count);
        assert!(obs.update(Sample::new(0.1, 0.0, 0.0)).ready);
    }
}
