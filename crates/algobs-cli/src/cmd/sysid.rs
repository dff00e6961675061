//! `algobs identify --sysid`: WPILib SysId's gains kS, kV, kA, from a SysIdRoutineLog routine
//! found in a DataLog (fitted by output error), or from the model identified from any log.

use super::identify::{identified, row};
use super::warn;
use crate::args::IdentifyArgs;
use algobs_io::identify::json::IdentifyJson;
use algobs_io::identify::sysid::{fit_tests, from_model, SysId};
use algobs_io::pipeline;
use algobs_io::read::routine::{has_routine, read_routine, Routine};
use algobs_io::read::{source, Columns};
use anyhow::Result;
use serde_json::json;
use std::fmt::Write as _;

/// Run `identify --sysid`.
pub fn run(args: &IdentifyArgs) -> Result<()> {
    let src = source::open(&args.input)?;
    let name = src.name.clone();
    let defaults = Columns::default();
    let named =
        args.columns.position_col != defaults.position || args.columns.input_col != defaults.input;
    if src.format == source::Format::Wpilog && !named {
        let bytes = src.bytes()?;
        if has_routine(&bytes) || args.motor.is_some() {
            let routine = read_routine(&name, &bytes, args.motor.as_deref())?;
            return routine_report(args, &name, &routine);
        }
    }
    let (id, _) = identified(args)?;
    let mut p = vec![id.a, id.b];
    match (id.coulomb, id.offset, id.coulomb_plus_offset) {
        (Some(mu), Some(c), _) => p.extend([mu, c]),
        (_, _, Some(k)) => p.push(k),
        _ => {}
    }
    let s = from_model(&p, &id.covariance);
    let unit = "unit of position";
    if args.json {
        let mut v = serde_json::to_value(IdentifyJson::new(&id, args.gain))?;
        v["sysid"] = serde_json::to_value(&s)?;
        v["sysid_units"] = units(unit);
        return super::print(&format!("{}\n", serde_json::to_string_pretty(&v)?));
    }
    let mut t = format!(
        "SysId gains of the model identified from {name} ({} windows, modulating functions):\n",
        id.windows
    );
    gains(&mut t, &s, unit);
    if let Some(note) = &id.note {
        writeln!(t, "Note: {note}")?;
    }
    super::print(&t)
}

/// The gains' units for a position in `unit`.
fn units(unit: &str) -> serde_json::Value {
    json!({"kS": "V", "kV": format!("V s/{unit}"), "kA": format!("V s^2/{unit}"), "kOffset": "V"})
}

fn gains(t: &mut String, s: &SysId, unit: &str) {
    t.push_str("  model: V = kS sgn(v) + kV v + kA a + kOffset\n");
    let (g, sd) = (&s.gains, &s.std);
    row(t, "kS", Some(g.ks), sd.ks, "V");
    row(t, "kV", Some(g.kv), sd.kv, &format!("V s/{unit}"));
    row(t, "kA", Some(g.ka), sd.ka, &format!("V s^2/{unit}"));
    if let (Some(k), Some(e)) = (g.koffset, sd.koffset) {
        row(t, "kOffset", Some(k), e, "V");
    }
}

/// Fit and print a routine's gains.
fn routine_report(args: &IdentifyArgs, name: &str, r: &Routine) -> Result<()> {
    let prep = args.columns.prep()?;
    let mut tests = Vec::with_capacity(r.tests.len());
    for (_, test) in &r.tests {
        let (data, _, warnings) = pipeline::prepare(test, prep, name, None)?;
        warn(warnings);
        tests.push(data);
    }
    let forward = tests.iter().any(|t| t.input.iter().any(|&u| u > 0.0));
    let backward = tests.iter().any(|t| t.input.iter().any(|&u| u < 0.0));
    let s = fit_tests(&tests, forward && backward)?;
    let unit = if prep.position_scale.is_some() || r.unit.is_empty() {
        "unit of position".to_string()
    } else {
        r.unit.clone()
    };
    let listed: Vec<serde_json::Value> = r
        .tests
        .iter()
        .map(|(state, l)| json!({"state": state, "samples": l.len()}))
        .collect();
    if args.json {
        let v = json!({
            "sysid": s,
            "sysid_units": units(&unit),
            "routine": r.name,
            "motor": r.motor,
            "tests": listed,
        });
        return super::print(&format!("{}\n", serde_json::to_string_pretty(&v)?));
    }
    let mut t = format!(
        "SysId gains from {name} (routine '{}', motor '{}': {} tests, {} samples; output error on the position):\n",
        r.name,
        r.motor,
        r.tests.len(),
        s.samples
    );
    gains(&mut t, &s, &unit);
    let list: Vec<String> = r
        .tests
        .iter()
        .map(|(st, l)| format!("{st} ({} samples)", l.len()))
        .collect();
    writeln!(t, "Tests: {}", list.join(", "))?;
    if let Some(rms) = s.residual_rms {
        writeln!(t, "Fit: position residual RMS {rms:.3e} {unit}")?;
    }
    super::print(&t)
}
