//! A position loop as firmware would run it: the PD controller of the paper (eqs. 22-27) closed
//! on the finite-memory observer's velocity, one `update` and one `control` per sample, nothing
//! allocated in the loop (the observer's buffers are sized once, before it).
//!
//! The motor is simulated here with its exact sampled model under the held voltage (plus
//! Coulomb friction as a constant opposing the motion over each step, evaluated at the step's
//! start), with a seeded position noise; only time, noisy position and the held voltage reach
//! the observer. `cargo run --release -p algobs --example control_loop` prints the tracking
//! error and exits non-zero if the loop does not follow the reference.
use algobs::{
    FiniteMemoryConfig, FiniteMemoryObserver, InputModel, MotorParams, PdConfig, PdController,
    Sample, StateEstimator,
};

/// A small portable noise source (xorshift64*, then a sum of uniforms), enough for a demo.
struct Noise(u64);

impl Noise {
    fn next(&mut self) -> f64 {
        let mut sum = 0.0;
        for _ in 0..12 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            let r = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
            sum += (r >> 11) as f64 / (1u64 << 53) as f64;
        }
        sum - 6.0
    }
}

/// The rest-to-rest reference of ERRATA over [0, 1] s: position, velocity.
fn reference(t: f64, amplitude: f64) -> (f64, f64) {
    let p = t.clamp(0.0, 1.0);
    let q = 1.0 - p;
    let phi = p.powi(5)
        * (252.0 + p * (-1050.0 + p * (1800.0 + p * (-1575.0 + p * (700.0 - 126.0 * p)))));
    let dphi = if (0.0..=1.0).contains(&t) {
        1260.0 * p.powi(4) * q.powi(5)
    } else {
        0.0
    };
    (amplitude * phi, amplitude * dphi)
}

fn main() -> Result<(), algobs::ParamError> {
    let params = MotorParams::new(61.14, 15.14, 2.0)?;
    let h = 1e-3;
    let mut observer = FiniteMemoryObserver::new(
        FiniteMemoryConfig::new(params, 0.05, h).with_input_model(InputModel::ZeroOrderHold),
    )?;
    let controller = PdController::new(PdConfig::new(params, 80.0))?;
    let (a, b, mu) = (params.a(), params.b(), params.mu());
    let mut noise = Noise(0x9E37_79B9_7F4A_7C15);
    let (mut theta, mut omega, mut held) = (0.0f64, 0.0f64, 0.0f64);
    let (mut sum2, mut count) = (0.0, 0usize);
    let target = core::f64::consts::FRAC_PI_2;
    for k in 0..2000 {
        let t = k as f64 * h;
        // The sensor, then the controller with the voltage that acted up to now.
        let y = theta + 1e-3 * noise.next();
        let estimate = observer.update(Sample::new(t, y, held));
        let (r, dr) = reference(t, target);
        held = controller.control(r, dr, y, &estimate);
        if t >= 0.2 {
            sum2 += (theta - r) * (theta - r);
            count += 1;
        }
        // The motor over [t, t + h] under the held voltage: exact for theta'' + B theta' = c.
        let c = a * held.clamp(-10.0, 10.0) - mu * omega.signum();
        let e = (-b * h).exp();
        let (theta_next, omega_next) = if b > 0.0 {
            (
                theta + (omega - c / b) * (1.0 - e) / b + c / b * h,
                (omega - c / b) * e + c / b,
            )
        } else {
            (theta + omega * h + c * h * h / 2.0, omega + c * h)
        };
        theta = theta_next;
        omega = omega_next;
    }
    let rms = (sum2 / count as f64).sqrt();
    println!(
        "quarter-turn move, PD on the finite-memory velocity: tracking RMS {rms:.3e} rad, final position {theta:.5} rad (target {target:.5})"
    );
    if !(rms < 1e-2 && (theta - target).abs() < 1e-2) {
        eprintln!("error: the loop did not follow the reference");
        std::process::exit(1);
    }
    Ok(())
}
