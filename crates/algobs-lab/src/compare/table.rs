//! The comparison as a markdown table.

use super::Row;

fn fmt(x: f64) -> String {
    if x.is_nan() {
        "-".into()
    } else {
        format!("{x:.3e}")
    }
}

/// The table as markdown, one section per scenario and noise level.
pub fn markdown(rows: &[Row]) -> String {
    let mut md = String::new();
    let mut last = (String::new(), -1.0);
    for r in rows {
        if (r.scenario.clone(), r.noise) != last {
            md += &format!("\n### {}, noise {:e}\n\n| estimator | window (s) | velocity RMS | velocity max | acceleration RMS | bound (velocity) | RMS / bound |\n|---|---|---|---|---|---|---|\n", r.scenario, r.noise);
            last = (r.scenario.clone(), r.noise);
        }
        let b = r.bound.map_or("-".into(), fmt);
        let ratio = r
            .bound
            .map_or("-".into(), |b| format!("{:.2}", r.velocity_rms / b));
        md += &format!(
            "| {} | {} | {} | {} | {} | {b} | {ratio} |\n",
            r.estimator,
            r.window.map_or("-".into(), |w| w.to_string()),
            fmt(r.velocity_rms),
            fmt(r.velocity_max),
            fmt(r.acceleration_rms)
        );
    }
    md
}
