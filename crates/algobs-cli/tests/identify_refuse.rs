//! `identify` and `estimate --identify` refuse a model that is physically impossible or that
//! the log does not support, with the reason and what data would help, and every
//! option a hint names exists.

mod common;
use common::*;

use algobs::MotorParams;
use algobs_io::sim::noise::GaussianNoise;
use algobs_io::sim::ode::dormand_prince_step;
use algobs_io::sim::Plant;

fn input(t: f64) -> f64 {
    0.9 * (2.0 * PI * 0.5 * t).sin() + 0.3 * (2.0 * PI * 3.1 * t).sin()
}

/// The paper's motor (A 61.14, B 15.14, Coulomb 2), 10 s at 1 kHz with reversals, with position
/// noise `noise`, the input column multiplied by `input_sign`, as CSV at `path`.
fn write_log(path: &Path, noise: f64, input_sign: f64) {
    let plant = Plant::new(MotorParams::new(61.14, 15.14, 2.0).unwrap());
    let mut g = GaussianNoise::new(noise, 1);
    let mut x = [0.0f64, 0.0];
    let mut f = |t: f64, x: &[f64; 2]| [x[1], plant.acceleration(x[1], input(t))];
    let mut text = String::from("t,position,input\n");
    for k in 0..=10_000 {
        let t = k as f64 * 1e-3;
        text += &format!("{t},{},{}\n", x[0] + g.sample(), input_sign * input(t));
        for j in 0..20 {
            x = dormand_prince_step(&mut f, t + j as f64 * 5e-5, &x, 5e-5);
        }
    }
    std::fs::write(path, text).unwrap();
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// `identify` on the log (`--input-model smooth`), then `extra`.
fn identify(p: &str, extra: &[&str]) -> Output {
    run(&[
        &["identify", "--input", p, "--input-model", "smooth"][..],
        extra,
    ]
    .concat())
}

/// `estimate --identify` on the log (`--input-model smooth`).
fn estimate_identified(p: &str) -> Output {
    run(&[
        "estimate",
        "--input",
        p,
        "--identify",
        "--input-model",
        "smooth",
    ])
}

#[test]
fn noise_one_is_refused_by_identify_and_estimate() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("noisy.csv");
    write_log(&p, 1.0, 1.0);
    let p = p.to_str().unwrap();
    for extra in [&[][..], &["--json"][..]] {
        let o = identify(p, extra);
        let e = stderr(&o);
        assert!(!o.status.success(), "{e}");
        assert!(
            o.stdout.is_empty(),
            "{}",
            String::from_utf8_lossy(&o.stdout)
        );
        for needle in ["relative residual", "longer log", "--mf-window"] {
            assert!(e.contains(needle), "{needle}: {e}");
        }
    }
    let o = estimate_identified(p);
    let e = stderr(&o);
    assert!(!o.status.success(), "{e}");
    for needle in ["--identify", "relative residual", "--a and --b"] {
        assert!(e.contains(needle), "{needle}: {e}");
    }
}

#[test]
fn a_negative_gain_is_refused_with_its_value() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("flipped.csv");
    write_log(&p, 1e-3, -1.0);
    let p = p.to_str().unwrap();
    let o = identify(p, &[]);
    let e = stderr(&o);
    assert!(!o.status.success(), "{e}");
    assert!(e.contains("A = -61.") && e.contains("<= 0"), "{e}");
    let o = estimate_identified(p);
    assert!(
        !o.status.success() && stderr(&o).contains("<= 0"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn a_supported_log_is_identified_and_estimated() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("ok.csv");
    write_log(&p, 1e-2, 1.0);
    let p = p.to_str().unwrap();
    let o = identify(p, &["--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let a = j["A"].as_f64().unwrap();
    let sd = j["std"]["A"].as_f64().unwrap();
    assert!((a - 61.14).abs() < 4.0 * sd, "{a} +- {sd}");
    let o = estimate_identified(p);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn the_hints_name_options_that_exist() {
    let help = |cmd: &str| String::from_utf8(run(&[cmd, "--help"]).stdout).unwrap();
    assert!(help("identify").contains("--mf-window"));
    let h = help("estimate");
    for opt in ["--a <", "--b <", "--mu <", "--identify"] {
        assert!(h.contains(opt), "{opt}: {h}");
    }
}
