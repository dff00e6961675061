//! The paper's figures as data: their files are named by the numbers the report gives them,
//! and Figs. 10 and 13 show the algebraic PD's drift below zero, which the runs explain.

use algobs_lab::paper::{self, num, PaperConfig, Summary};

#[test]
fn figure_files_are_named_by_their_numbers() {
    let cfg = PaperConfig::default();
    let r = paper::run(&cfg, |_| {}).unwrap();
    let s = Summary::of(&r);
    let figs = paper::figures(&r, &s);
    let mut beyond = 0;
    for f in &figs {
        let n = f.label.strip_prefix("Fig. ").expect("a label");
        let stem = match n.parse::<u32>() {
            Ok(k) => format!("fig{k:02}_"),
            Err(_) => format!("fig{n}_"),
        };
        assert!(
            f.figure.name.starts_with(&stem),
            "{} is {}",
            f.label,
            f.figure.name
        );
        beyond += usize::from(f.beyond);
        assert_eq!(f.beyond, n.starts_with('B'), "{}", f.label);
    }
    assert_eq!(beyond, 2, "Figs. B1 and B2");
}

#[test]
fn the_algebraic_pds_drift_is_shown_and_explained() {
    let cfg = PaperConfig::default();
    let r = paper::run(&cfg, |_| {}).unwrap();
    let s = Summary::of(&r);
    let figs = paper::figures(&r, &s);
    let levels = [
        (&s.control.noiseless, "Fig. 10"),
        (&s.control.noisy, "Fig. 13"),
    ];
    for (level, label) in levels {
        let d = &level.algebraic_drift;
        // The drift: the algebraic PD ends below the target, the numerical one does not.
        assert!(d.tracking_error_at_end < -1e-3, "{label}: {d:?}");
        assert!(
            d.backward_difference_tracking_error_at_end.abs() < 0.1 * d.tracking_error_at_end.abs(),
            "{label}: {d:?}"
        );
        // Its cause: the friction leaves the observer's constant mu once the motor stops near
        // the target; the observer's velocity error follows, and without Coulomb friction the
        // drift is gone.
        assert!(
            d.friction_changes_later > 10 && (0.85..1.0).contains(&d.first_friction_change),
            "{label}: {d:?}"
        );
        assert!(d.velocity_error_at_end < -0.05, "{label}: {d:?}");
        assert!(
            d.frictionless_tracking_error_at_end.abs() < 0.05 * d.tracking_error_at_end.abs(),
            "{label}: {d:?}"
        );
        // The figure: ticks below zero, the data inside the axis, the drift in panel (b)'s title.
        let f = figs.iter().find(|f| f.label == label).unwrap();
        for p in &f.figure.panels {
            let (ticks, (lo, _)) = p.y_ticks();
            assert!(
                ticks.iter().any(|t| *t < 0.0),
                "{label} {}: {ticks:?}",
                p.title
            );
            let min = p
                .series
                .iter()
                .flat_map(|s| s.y.iter())
                .fold(f64::INFINITY, |a, b| a.min(*b));
            assert!(
                min >= lo && min < 0.0,
                "{label} {}: {min} below {lo}",
                p.title
            );
        }
        assert!(
            f.figure.panels[1]
                .title
                .contains(&num(d.tracking_error_at_end)),
            "{}",
            f.figure.panels[1].title
        );
        assert!(
            f.caption.contains(&num(d.tracking_error_at_end))
                && f.caption.contains(&num(d.velocity_error_at_end))
                && f.caption
                    .contains(&num(d.frictionless_tracking_error_at_end)),
            "{}",
            f.caption
        );
    }
    // Without noise, the observer is exact until the motor first stops.
    let d = &s.control.noiseless.algebraic_drift;
    assert!(d.velocity_max_abs_error_before < 1e-6, "{d:?}");
    assert_eq!(
        d.friction_changes_early, 1,
        "only the first interval, at rest"
    );
}
