//! `algobs identify`: A, B, Coulomb friction and offset from a log.

use super::{read_log, warn};
use crate::args::IdentifyArgs;
use algobs_io::identify::json::{IdentifyJson, UNITS};
use algobs_io::identify::{
    check_gain, identify, left_out_warning, window_for, Identification, IdentifyError,
    IdentifyOptions, MIN_WINDOW_SAMPLES,
};
use algobs_io::pipeline;
use algobs_io::read::BadSamples;
use anyhow::{bail, Result};
use std::fmt::Write as _;

/// Run the command.
pub fn run(args: &IdentifyArgs) -> Result<()> {
    if args.sysid {
        return super::sysid::run(args);
    }
    let (id, opts) = identified(args)?;
    report(args, &id, &opts)
}

/// The model identified from the log, and the options it was identified with.
pub fn identified(args: &IdentifyArgs) -> Result<(Identification, IdentifyOptions)> {
    check_gain(args.gain)?;
    let prep = args.columns.prep()?;
    let raw = read_log(&args.input, &args.columns)?;
    let name = args.input.display().to_string();
    let (data, max_gap, warnings) = pipeline::prepare(&raw, prep, &name, None)?;
    warn(warnings);
    let opts = IdentifyOptions {
        window: args.mf_window.unwrap_or_else(|| window_for(&data)),
        input_model: args.columns.input_model.model(),
        max_gap,
        ..IdentifyOptions::default()
    };
    let id = match identify(&data, &opts) {
        Ok(id) => id,
        Err(e @ IdentifyError::TooShort { samples, .. }) => {
            let step = data.mean_step_within(max_gap);
            if samples < MIN_WINDOW_SAMPLES {
                bail!(
                    "{e}; give a longer --mf-window (at this log's step, {MIN_WINDOW_SAMPLES} samples take {} s)",
                    algobs_io::write::short(MIN_WINDOW_SAMPLES as f64 * step)
                )
            }
            bail!("{e}; a longer log, or a shorter --mf-window")
        }
        Err(e) => return Err(e.into()),
    };
    // A physically impossible model, or one the data does not support, is an error.
    if let Err(e) = id.plausible() {
        bail!("{e}; or a longer --mf-window (fewer, less noisy equations)");
    }
    if prep.policy == BadSamples::Restart {
        warn(left_out_warning(&data, max_gap, &name));
    }
    Ok((id, opts))
}

/// Print the identified model (text, or JSON with `--json`).
fn report(args: &IdentifyArgs, id: &Identification, opts: &IdentifyOptions) -> Result<()> {
    let mut text = String::new();
    if args.json {
        let out = IdentifyJson::new(id, args.gain);
        writeln!(text, "{}", serde_json::to_string_pretty(&out)?)?;
        return super::print(&text);
    }
    writeln!(
        text,
        "Identified from {} ({} windows of {} s, modulating functions):",
        args.input.display(),
        id.windows,
        opts.window
    )?;
    writeln!(
        text,
        "  model: theta'' + B theta' + coulomb sign(theta') + offset = A V"
    )?;
    let u = UNITS;
    let t = &mut text;
    row(t, "A", Some(id.a), id.std.a, u.a);
    row(t, "B", Some(id.b), id.std.b, u.b);
    row(t, "coulomb", id.coulomb, id.std.coulomb, u.coulomb);
    row(t, "offset", id.offset, id.std.offset, u.coulomb);
    if let Some(k) = id.coulomb_plus_offset {
        row(t, "coulomb+offset", Some(k), id.std.offset, u.coulomb);
    }
    if let Some(pd) = &id.per_direction {
        writeln!(
            t,
            "Per direction (theta'' + B+- theta' + coulomb+- sign(theta') = A V, forward +, backward -):"
        )?;
        row(t, "A", Some(pd.a), pd.std.a, u.a);
        row(t, "B+", Some(pd.b[0]), pd.std.b[0], u.b);
        row(t, "B-", Some(pd.b[1]), pd.std.b[1], u.b);
        row(
            t,
            "coulomb+",
            Some(pd.coulomb[0]),
            pd.std.coulomb[0],
            u.coulomb,
        );
        row(
            t,
            "coulomb-",
            Some(pd.coulomb[1]),
            pd.std.coulomb[1],
            u.coulomb,
        );
    }
    writeln!(
        t,
        "Fit: relative residual {:.3e} (residual RMS over the equations' RMS; 0 is exact), residual RMS {:.3e}; moving forward {:.1} %, backward {:.1} % of the samples",
        id.relative_residual,
        id.residual_rms,
        100.0 * id.direction_fractions[0],
        100.0 * id.direction_fractions[1]
    )?;
    writeln!(
        t,
        "Units: for the position in rad, the input in V and the time in s (after --position-scale, --input-scale, --time-scale); read rad and V as your units otherwise."
    )?;
    if let Some(g) = args.gain {
        let (p, s) = id.physical(g);
        writeln!(
            t,
            "Physical (gain {g}, force or torque per unit of input; in the gain's units):"
        )?;
        row(t, "inertia", Some(p.inertia), s.inertia, "");
        row(t, "viscous", Some(p.viscous), s.viscous, "");
        row(t, "coulomb", p.coulomb, s.coulomb.unwrap_or(f64::NAN), "");
        row(t, "offset", p.offset, s.offset.unwrap_or(f64::NAN), "");
        if let Some(k) = p.coulomb_plus_offset {
            let sk = s.coulomb_plus_offset.unwrap_or(f64::NAN);
            row(t, "coulomb+offset", Some(k), sk, "");
        }
    }
    if let Some(note) = &id.note {
        writeln!(t, "Note: {note}")?;
    }
    super::print(&text)
}

/// One parameter's line: its value, standard deviation and unit, or "not separable".
pub fn row(text: &mut String, name: &str, v: Option<f64>, s: f64, unit: &str) {
    let line = match v {
        Some(v) => format!("  {name:<14} = {v:>14.6} +- {s:<12.6} {unit}"),
        None => format!("  {name:<14} = {:>14}", "not separable"),
    };
    text.push_str(line.trim_end());
    text.push('\n');
}
