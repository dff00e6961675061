//! The EMPS benchmark (a real DC-motor-driven axis): identification against the published values.

use algobs_lab::identify::{identify, IdentifyOptions, Physical};
use algobs_lab::log::{read_log, Columns, Log};
use std::path::PathBuf;

const GTAU: f64 = 35.15065188248547;

fn emps_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/emps/DATA_EMPS.mat")
}

/// The EMPS log, or None (with a message) when the data set is not beside the checkout.
fn emps() -> Option<Log> {
    let path = emps_path();
    if !path.exists() {
        eprintln!(
            "skipped: EMPS data set {} not found (../shared/data/emps beside the checkout)",
            path.display()
        );
        return None;
    }
    let cols = Columns {
        time: "t".into(),
        position: "qm".into(),
        input: "vir".into(),
        ..Columns::default()
    };
    Some(read_log(&path, &cols).expect("EMPS data set beside the checkout (../shared/data/emps)"))
}

fn within(x: f64, reference: f64, rel: f64) -> bool {
    (x / reference - 1.0).abs() <= rel
}

/// "M a, Fv a, Fc a, offset a" of two models, each value as `pair` shows the two.
fn side_by_side(a: &Physical, b: &Physical, pair: impl Fn(f64, f64) -> String) -> String {
    let values = |p: &Physical| [p.inertia, p.viscous, p.coulomb.unwrap(), p.offset.unwrap()];
    let (a, b) = (values(a), values(b));
    ["M", "Fv", "Fc", "offset"]
        .iter()
        .enumerate()
        .map(|(i, name)| format!("{name} {}", pair(a[i], b[i])))
        .collect::<Vec<_>>()
        .join(", ")
}

#[test]
fn emps_parameters_match_the_published_ones() {
    let Some(log) = emps() else {
        return;
    };
    assert_eq!(log.len(), 24841);
    let id = identify(&log, &IdentifyOptions::default()).unwrap();
    let (p, s) = id.physical(GTAU);
    println!(
        "{}",
        side_by_side(&p, &s, |x, sd| format!("{x:.3} ({sd:.3})"))
    );
    assert!(
        within(p.inertia, 95.1089, 0.05)
            && within(p.viscous, 203.5034, 0.05)
            && within(p.coulomb.unwrap(), 20.3935, 0.05),
        "{p:?}"
    );
    assert!((p.offset.unwrap() - -3.1648).abs() <= 0.5);
    // Per direction, against the published per-direction fit.
    let pd = id.per_direction.clone().unwrap();
    let m = GTAU / pd.a;
    let got = [
        m,
        m * pd.b[0],
        m * pd.coulomb[0],
        m * pd.b[1],
        m * pd.coulomb[1],
    ];
    println!(
        "per direction: M {:.3}, Fv+ {:.3}, Fc+ {:.3}, Fv- {:.3}, Fc- {:.3}",
        got[0], got[1], got[2], got[3], got[4]
    );
    for (g, r) in got.iter().zip([95.154, 166.71, 20.144, 240.42, 20.628]) {
        assert!(within(*g, r, 0.05), "{got:?}");
    }
}

#[test]
fn emps_halves_agree() {
    let Some(log) = emps() else {
        return;
    };
    let mid = log.len() / 2;
    let (a, b) = (log.slice(0..mid), log.slice(mid..log.len()));
    let ia = identify(&a, &IdentifyOptions::default()).unwrap();
    let ib = identify(&b, &IdentifyOptions::default()).unwrap();
    let (pa, _) = ia.physical(GTAU);
    let (pb, _) = ib.physical(GTAU);
    println!(
        "halves: {}",
        side_by_side(&pa, &pb, |a, b| format!("{a:.3} / {b:.3}"))
    );
    assert!(
        within(pa.inertia, pb.inertia, 0.03)
            && within(pa.viscous, pb.viscous, 0.03)
            && within(pa.coulomb.unwrap(), pb.coulomb.unwrap(), 0.03)
    );
}

#[test]
fn emps_explanation_side_by_side() {
    use algobs_lab::emps::{compare, LoadModel, PUBLISHED, PUBLISHED_PER_DIRECTION};
    let Some(log) = emps() else {
        return;
    };
    let id = identify(&log, &IdentifyOptions::default()).unwrap();
    let one = LoadModel::from_identification(&id, GTAU).unwrap();
    let per = LoadModel::per_direction(&id, GTAU).unwrap();
    // Causal finite-memory states, window 0.05 s, every 10th sample from 0.5 s to the end - 0.5 s.
    let c1 = compare(&log, &one, &PUBLISHED, GTAU, 0.05, 0.5, false).unwrap();
    let c2 = compare(&log, &per, &PUBLISHED_PER_DIRECTION, GTAU, 0.05, 0.5, false).unwrap();
    println!(
        "one friction: algobs {:.4} (raw {:.4}), published {:.4} (raw {:.4})",
        c1.algobs.filtered, c1.algobs.raw, c1.published.filtered, c1.published.raw
    );
    println!(
        "per direction: algobs {:.4} (raw {:.4}), published {:.4} (raw {:.4})",
        c2.algobs.filtered, c2.algobs.raw, c2.published.filtered, c2.published.raw
    );
    // The published pipeline reproduces its own figure (4.08 %).
    assert!((c1.published.filtered - 0.0408).abs() < 0.005);
    // Our identified model (friction per direction) with our estimated states explains the
    // force at least as well as the published fit with its parameters and states.
    assert!(
        c2.algobs.filtered <= c1.published.filtered,
        "{} vs {}",
        c2.algobs.filtered,
        c1.published.filtered
    );
}
