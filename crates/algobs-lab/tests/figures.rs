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
    // A caption supports a claim exactly when the claim lists the figure.
    let claims = paper::claims(&s);
    for f in &figs {
        for c in &claims {
            assert_eq!(
                f.claims.contains(&c.id),
                c.figures.contains(&f.figure.name.as_str()),
                "{} and claim {}",
                f.label,
                c.id
            );
        }
    }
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
    // Fig. 11's one-sample step: the observer's first estimate turns the voltage negative.
    let e = &s.control.noiseless.algebraic_first_estimate;
    assert!(
        (e.t - cfg.startup).abs() < 1e-9 && e.voltage < 0.0 && e.voltage_before > 0.0,
        "{e:?}"
    );
    let fig11 = figs.iter().find(|f| f.label == "Fig. 11").unwrap();
    assert!(fig11.caption.contains(&num(e.voltage)), "{}", fig11.caption);
    // Without noise, the observer is exact until the motor first stops.
    let d = &s.control.noiseless.algebraic_drift;
    assert!(d.velocity_max_abs_error_before < 1e-6, "{d:?}");
    assert_eq!(
        d.friction_changes_early, 1,
        "only the first interval, at rest"
    );
}

#[test]
fn the_beyond_table_names_the_run_s_noise_and_its_units() {
    let cfg = PaperConfig {
        noise: 1e-2,
        ..PaperConfig::default()
    };
    let r = paper::run(&cfg, |_| {}).unwrap();
    let md = algobs_lab::report::beyond_markdown(&Summary::of(&r));
    assert!(md.contains("| position noise σ = 0.01 rad |"), "{md}");
    assert!(!md.contains("1e-3") && !md.contains("^2"), "{md}");
    assert!(md.contains("μ RMS error (rad/s²)"), "{md}");
}

#[test]
fn a_motor_without_coulomb_friction_gets_no_drift_explanation() {
    let cfg = PaperConfig {
        mu: 0.0,
        ..PaperConfig::default()
    };
    let r = paper::run(&cfg, |_| {}).unwrap();
    let s = Summary::of(&r);
    assert_eq!(
        s.control.noiseless.algebraic_drift.friction_changes_later,
        0
    );
    for f in paper::figures(&r, &s) {
        assert!(!f.caption.contains("NaN"), "{}: {}", f.label, f.caption);
        if ["Fig. 10", "Fig. 11", "Fig. 13"].contains(&f.label.as_str()) {
            for words in ["drifts", "chatter", "stops inside"] {
                assert!(!f.caption.contains(words), "{}: {}", f.label, f.caption);
            }
        }
    }
}
