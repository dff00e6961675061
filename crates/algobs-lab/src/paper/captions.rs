//! The figures' captions (what each shows, which claim it supports, with the numbers) and the
//! scenario line drawn above each figure.

use super::captions_loop::{tracking_error, voltage_noiseless};
use super::runs::{PaperResults, FINITE_MEMORY_WINDOW};
use super::summary::{ByEstimator, Summary};
use crate::plot::power_of_ten;

/// A number for prose: three significant digits, powers of ten as `10⁻³`.
pub fn num(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let e = x.abs().log10().floor() as i32;
    let m = x / 10f64.powi(e);
    if (m.abs() - 1.0).abs() < 1e-9 && e.abs() >= 3 {
        let sign = if x < 0.0 { "−" } else { "" };
        return format!("{sign}{}", power_of_ten(e));
    }
    if (-2..4).contains(&e) {
        let d = (2 - e).max(0) as usize;
        let s = format!("{x:.d$}");
        // Trailing zeros of a decimal say nothing.
        let s = if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.')
        } else {
            &s
        };
        return s.replace('-', "−");
    }
    format!("{m:.2}×{}", power_of_ten(e)).replace('-', "−")
}

/// A sampling rate for prose: `1 kHz`, `2.5 kHz`, `800 Hz`.
pub(crate) fn rate(hz: f64) -> String {
    if hz >= 1000.0 && (hz / 1000.0).fract() == 0.0 {
        format!("{} kHz", hz / 1000.0)
    } else {
        format!("{hz} Hz")
    }
}

/// The line above a figure: the scenario, the noise, the motor, the sampling rate.
pub fn scenario(r: &PaperResults, what: &str) -> String {
    let c = &r.config;
    let noise = if what.ends_with("noise") && !what.ends_with("no noise") {
        format!(" σ = {} rad (seed {})", num(c.noise), c.seed)
    } else {
        String::new()
    };
    let setup = if what.starts_with("Open") {
        format!(
            "V = 0.8 + {} φ(t) V, θ(0) = {} rad",
            c.input_amplitude, c.theta0
        )
    } else {
        format!("PD, both poles at −{} s⁻¹", c.pole)
    };
    format!(
        "{what}{noise} · {setup} · motor A = {}, B = {}, μ = {} · {}",
        c.a,
        c.b,
        c.mu,
        rate(c.rate())
    )
}

fn ratio(b: &ByEstimator) -> f64 {
    b.backward_difference / b.algebraic
}

/// The figure's label ("Fig. 3"), caption and claims, for the paper's figure `key` ("2" to
/// "14", or "B1", "B2" beyond the paper).
pub fn caption(key: &str, r: &PaperResults, s: &Summary) -> (String, String, Vec<u8>) {
    let c = &r.config;
    let o = &s.open_loop;
    let f = &s.friction;
    let k = &s.control;
    let noise = format!("position noise of standard deviation {} rad", num(c.noise));
    let (text, claims): (String, Vec<u8>) = match key {
        "2" => (
            format!("Input and response of the simulated motor. (a) The input V = 0.8 + {} φ(t) V, φ the paper's Bézier step over [0, 1] s. (b) The position θ from θ(0) = {} rad, θ̇(0) = {}. Every open-loop estimate (Figs. 3, 4, 6, 7) is made from these samples. Supports claim 5: the observers are not told the initial state.", c.input_amplitude, c.theta0, c.omega0),
            vec![5],
        ),
        "3" => {
            let l = &o.noiseless.backward_difference_half_step;
            (format!("Velocity and acceleration without noise, numerical (backward difference) and algebraic. (a) Both velocities over the true one (dashed): superimposed. (b) Their difference, at most {} rad/s. (c), (d) The same for the acceleration (difference up to {} rad/s²). (e), (f) Each estimate's error against the simulator's truth. Supports claim 1, which fails as stated: the difference is the backward difference's half-step lag, h/2 θ'' = {} rad/s at t = {} s where θ'' = {} rad/s², not the paper's 'order of 10⁻³'; panel (e) shows the algebraic velocity is the exact one (error at most {} rad/s).",
                num(o.noiseless.velocity_max_abs_difference), num(o.noiseless.acceleration_max_abs_difference), num(l.predicted_difference), num(l.t), num(l.acceleration), num(o.noiseless.velocity_max_abs_error)),
             vec![1])
        }
        "4" => (
            format!("Velocity and acceleration with {noise}, without any filter. (a) Backward-difference velocity, (b) algebraic velocity, (c) backward-difference acceleration, (d) algebraic acceleration, each over the truth (dashed). (e), (f) The errors of both against the truth. Supports claim 2: velocity RMS error {} rad/s against {} ({} times smaller), acceleration {} rad/s² against {} ({} times smaller), on [0.1, 2] s.",
                num(o.noisy.velocity_rms_error.algebraic), num(o.noisy.velocity_rms_error.backward_difference), num(ratio(&o.noisy.velocity_rms_error)),
                num(o.noisy.acceleration_rms_error.algebraic), num(o.noisy.acceleration_rms_error.backward_difference), num(ratio(&o.noisy.acceleration_rms_error))),
            vec![2],
        ),
        "6" => (
            format!("The Coulomb coefficient from eq. (21) without noise. (a) From the numerical and from the algebraic states, over the true μ = {} (dashed). (b) Their errors. Supports claim 3: from the algebraic states the error is at most {} after 0.5 s (and {} from 0.05 s on); from the numerical states it reaches {} during the move [0.05, 1] s.",
                c.mu, num(f.noiseless.mu_max_abs_error_after_0_5s.algebraic), num(f.noiseless.mu_max_abs_error.algebraic), num(f.noiseless.mu_max_abs_error_during_move.backward_difference)),
            vec![3],
        ),
        "7" => (
            format!("The Coulomb coefficient with {noise}. (a) From the numerical states: unreadable. (b) From the algebraic states, over the true μ (dashed). (c) The algebraic estimate's error. (d) Both errors. Supports claim 3: RMS error {} from the algebraic states, {} times smaller than from the numerical ones.",
                num(f.noisy.mu_rms_error.algebraic), num(ratio(&f.noisy.mu_rms_error))),
            vec![3],
        ),
        "9" | "12" => {
            let (lvl, what, next) = if key == "9" { (&k.noiseless, "without noise".to_string(), 10) } else { (&k.noisy, format!("with {noise}"), 13) };
            (format!("Trajectory tracking {what}: the reference θ* (a rest-to-rest Bézier move of {} rad over [0, 1] s, dashed), the response with the numerical PD and with the algebraic PD (kp = {}, kv = {}, Coulomb compensation with μ = {}), superimposed at this scale (their errors: Fig. {next}). Supports claim 4: tracking RMS error {} rad (numerical PD) and {} rad (algebraic PD).",
                num(c.reference_amplitude), num(k.kp), num(k.kv), num(k.compensation_mu), num(lvl.tracking_rms_error.backward_difference), num(lvl.tracking_rms_error.algebraic)), vec![4])
        }
        "10" => (tracking_error(&k.noiseless, c, k, None), vec![4]),
        "13" => (tracking_error(&k.noisy, c, k, Some(&noise)), vec![4]),
        "11" => (voltage_noiseless(k, c), vec![4]),
        "14" => (
            format!("Control voltages with {noise}, one scale for both, with the amplifier's limits (dashed): (a) numerical PD, rough, at the limit {} % of the time; (b) algebraic PD, smooth, never at the limit ({} % of the time). Supports claim 4: total variation {} V against {} V ({} times smaller).",
                num(100.0 * k.noisy.saturated_fraction.backward_difference), num(100.0 * k.noisy.saturated_fraction.algebraic),
                num(k.noisy.voltage_total_variation.backward_difference), num(k.noisy.voltage_total_variation.algebraic), num(ratio(&k.noisy.voltage_total_variation))),
            vec![4],
        ),
        "B1" => {
            let m = &s.finite_memory;
            (format!("Beyond the paper: the finite-memory observer (window {FINITE_MEMORY_WINDOW} s) on the samples of Fig. 4. (a) Velocity, (b) acceleration over the truth (dashed); (c), (d) its errors beside the algebraic observer's. Velocity RMS error {} rad/s ({:.2} times its Cramér-Rao bound {}), acceleration {} rad/s².",
                num(m.noisy_velocity_rms_error), m.noisy_velocity_rms_error / m.noisy_velocity_bound, num(m.noisy_velocity_bound), num(m.noisy_acceleration_rms_error)), vec![])
        }
        "B2" => {
            let m = &s.finite_memory.control_noisy;
            (format!("Beyond the paper: the control voltage of the PD closed on the finite-memory observer, with {noise} (compare Fig. 14). Total variation {} V, at the limit {} % of the time; tracking RMS error {} rad.",
                num(m.voltage_total_variation), num(100.0 * m.saturated_fraction), num(m.tracking_rms_error)), vec![])
        }
        other => (String::new(), vec![other.parse().unwrap_or(0)]),
    };
    (format!("Fig. {key}"), text, claims)
}

#[cfg(test)]
mod tests {
    use super::num;

    #[test]
    fn numbers_read_well() {
        assert_eq!(num(0.0110606), "0.0111");
        assert_eq!(num(126.77), "127");
        assert_eq!(num(1e-3), "10⁻³");
        assert_eq!(num(6.846e-7), "6.85×10⁻⁷");
        assert_eq!(num(2.0), "2");
        assert_eq!(num(0.05), "0.05");
        assert_eq!(num(-0.0801), "−0.0801");
    }
}
