//! The captions of the closed-loop figures that explain what the runs show beyond the paper
//! (Figs. 10, 11, 13): each sentence is said only where the run's numbers bear it out, so that
//! a run on another motor gets no explanation its data do not support.

use super::captions::num;
use super::drift::{EARLY, LAST};
use super::runs::PaperConfig;
use super::summary::{ControlLevel, ControlSummary};
use algobs::PdConfig;

fn sign(x: f64) -> &'static str {
    if x < 0.0 {
        "negative"
    } else {
        "positive"
    }
}

fn sign_word(x: f64) -> &'static str {
    if x < 0.0 {
        "below"
    } else {
        "above"
    }
}

/// Figs. 10 (`noise` None) and 13: the tracking errors, and why the algebraic PD's drifts.
pub(super) fn tracking_error(
    lvl: &ControlLevel,
    c: &PaperConfig,
    k: &ControlSummary,
    noise: Option<&str>,
) -> String {
    let d = &lvl.algebraic_drift;
    let what = noise.map_or("without noise".to_string(), |n| format!("with {n}"));
    let mut t = format!(
        "Tracking errors θ* − θ {what}, one scale for both: (a) numerical PD, (b) algebraic PD. Supports claim 4: the same in phase and magnitude during the move (max {} and {} rad).",
        num(lvl.tracking_max_error.backward_difference),
        num(lvl.tracking_max_error.algebraic)
    );
    let end = d.tracking_error_at_end;
    let bd = d.backward_difference_tracking_error_at_end;
    if d.friction_changes_later == 0 {
        t += &format!(
            " Over the last {} s the errors are {} and {} rad: the friction never leaves the constant μ of the algebraic observer's model after {} s.",
            num(LAST),
            num(bd),
            num(end),
            num(EARLY)
        );
        return t;
    }
    t += &format!(
        " After it the algebraic PD's error drifts {} zero, to {} rad over the last {} s (numerical PD: {} rad)",
        sign_word(end),
        num(end),
        num(LAST),
        num(bd)
    );
    t += &match noise {
        None => format!(
            ": near the target the velocity estimate's magnitude is below the compensation's threshold ({} rad/s), the compensation takes the PD's sign and the voltage chatters (Fig. 11), and the motor stops inside {} sampling intervals from t = {} s on. Over those the friction is not the constant μ of the algebraic observer's model, which is exact only while the motor keeps its direction, and its integrals never forget: its velocity error, at most {} rad/s from {} s to then, is {} rad/s over the last {} s, and the PD, steering that estimate to zero, holds the motor off the target.",
            num(PdConfig::DEFAULT_THRESHOLD),
            d.friction_changes_later,
            num(d.first_friction_change),
            num(d.velocity_max_abs_error_before),
            num(EARLY),
            num(d.velocity_error_at_end),
            num(LAST)
        ),
        Some(_) => format!(
            ", for the reason of Fig. 10: the motor stops or reverses inside {} sampling intervals from t = {} s on (and {} in the first {} s, turned by the noise while the observer starts), over which the friction is not the constant μ of the observer's model; its velocity error is {} rad/s over the last {} s.",
            d.friction_changes_later,
            num(d.first_friction_change),
            d.friction_changes_early,
            num(EARLY),
            num(d.velocity_error_at_end),
            num(LAST)
        ),
    };
    let frictionless = d.frictionless_tracking_error_at_end;
    if frictionless.abs() < 0.1 * end.abs() {
        t += &format!(
            " Neither the compensation's μ ({} from the true one) nor the observer's start-up is the cause: on the same motor without Coulomb friction the algebraic PD's error over the last {} s is {} rad.",
            num(k.compensation_mu - c.mu),
            num(LAST),
            num(frictionless)
        );
    } else {
        t += &format!(
            " On the same motor without Coulomb friction the algebraic PD's error over the last {} s is {} rad.",
            num(LAST),
            num(frictionless)
        );
    }
    t
}

/// Fig. 11: the voltages without noise, their chatter near the target and the step at the
/// observer's first estimate.
pub(super) fn voltage_noiseless(k: &ControlSummary, c: &PaperConfig) -> String {
    let (d, e) = (
        &k.noiseless.algebraic_drift,
        &k.noiseless.algebraic_first_estimate,
    );
    let threshold = PdConfig::DEFAULT_THRESHOLD;
    let mut t = format!(
        "Control voltages without noise, one scale for both: (a) numerical PD, (b) algebraic PD. Supports claim 4: alike (RMS {} and {} V).",
        num(k.noiseless.voltage_rms.backward_difference),
        num(k.noiseless.voltage_rms.algebraic)
    );
    let reversals = d.chatter_from;
    if k.compensation_mu > 0.0
        && reversals.algebraic.is_finite()
        && reversals.backward_difference.is_finite()
    {
        t += &format!(
            " Near the target both chatter by the compensation's ±μ/A = ±{} V, from t = {} s (numerical) and {} s (algebraic): the velocity estimate's magnitude is below the compensation's threshold ({} rad/s) and the compensation takes the sign of the PD's output.",
            num(k.compensation_mu / c.a),
            num(reversals.backward_difference),
            num(reversals.algebraic),
            num(threshold)
        );
        let (last, beyond) = (d.chatter_until.algebraic, d.estimate_beyond_threshold_from);
        if last < c.duration - LAST && beyond >= last && beyond - last <= 0.01 {
            t += &format!(
                " The algebraic PD's chatter ends at t = {} s: from t = {} s on its drifting velocity estimate (Fig. 10) is beyond the threshold, and the compensation keeps the estimate's sign.",
                num(last),
                num(beyond)
            );
        }
    }
    if e.voltage * e.voltage_before < 0.0 && e.voltage * e.voltage_after < 0.0 {
        // Below the threshold the compensation has the PD's sign: the voltage's is the PD's.
        let why = match (
            e.velocity_estimate.abs() <= threshold,
            k.compensation_mu > 0.0,
        ) {
            (true, true) => format!(
                ": the PD's output turns {}, and the compensation with it",
                sign(e.voltage)
            ),
            (_, false) => format!(": the PD's output turns {}", sign(e.voltage)),
            (false, true) => String::new(),
        };
        t += &format!(
            " Its one-sample step at t = {} s, from {} to {} V and back to {} V, is the observer's first estimate, {} rad/s, replacing the velocity 0 of its start-up{why}.",
            num(e.t),
            num(e.voltage_before),
            num(e.voltage),
            num(e.voltage_after),
            num(e.velocity_estimate),
        );
    }
    t
}
