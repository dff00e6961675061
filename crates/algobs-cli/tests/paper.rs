//! `algobs paper` end to end: every output is written and summary.json has the agreed keys.

mod common;
use common::*;

#[test]
fn paper_writes_every_output_with_the_agreed_keys() {
    let (_dir, out, stdout) = run_out(&["paper"], "paper");
    for f in [
        "summary.json",
        "report.md",
        "report.html",
        "open_loop_noiseless.csv",
        "open_loop_noisy.csv",
        "closed_loop_noisy.csv",
        "fig03_noiseless_estimates.svg",
        "fig03_noiseless_estimates.png",
        "fig14_voltage_noisy.svg",
        "figB1_finite_memory_noisy.svg",
        "figB2_voltage_finite_memory_noisy.png",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    // Every figure file is named by the number the report gives it.
    for e in std::fs::read_dir(&out).unwrap() {
        let name = e.unwrap().file_name().into_string().unwrap();
        assert!(!name.contains("04b") && !name.contains("14b"), "{name}");
    }
    let s = read_json(&out.join("summary.json"));
    let num = |path: &str| {
        let mut v = &s;
        for k in path.split('.') {
            v = &v[k];
        }
        v.as_f64().unwrap_or_else(|| panic!("{path} missing"))
    };
    for k in [
        "open_loop.noiseless.velocity_max_abs_error",
        "open_loop.noiseless.velocity_max_abs_error_after_0_5s",
        "open_loop.noiseless.acceleration_max_abs_error",
        "open_loop.noiseless.acceleration_max_abs_error_after_0_5s",
    ] {
        num(k);
    }
    for e in ["algebraic", "backward_difference"] {
        for k in [
            "open_loop.noisy.velocity_rms_error",
            "open_loop.noisy.acceleration_rms_error",
            "friction.noiseless.mu_max_abs_error_after_0_5s",
            "friction.noisy.mu_rms_error",
            "control.noiseless.tracking_rms_error",
            "control.noisy.tracking_rms_error",
            "control.noisy.voltage_total_variation",
            "control.noisy.saturated_fraction",
        ] {
            num(&format!("{k}.{e}"));
        }
    }
    assert!(num("open_loop.noiseless.velocity_max_abs_error") <= 2e-3);
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        html.contains("<svg") && !html.contains("src=\""),
        "self-contained"
    );
    // The report states the duration the command prints, that of the whole run.
    let printed = stdout
        .rsplit_once(" (")
        .and_then(|(_, t)| t.strip_suffix(" s).\n"))
        .unwrap_or_else(|| panic!("no duration in {stdout}"));
    for report in ["report.html", "report.md"] {
        let text = std::fs::read_to_string(out.join(report)).unwrap();
        assert!(
            text.contains(&format!("The run took {printed} s, from the start of")),
            "{report} states {printed} s"
        );
    }
}

#[test]
fn paper_runs_on_another_motor_and_records_it() {
    let (_dir, out, _) = run_out(
        &[
            "paper", "--a", "30", "--b", "5", "--mu", "1", "--noise", "1e-2", "--seed", "3",
            "--rate", "2000", "--pole", "60",
        ],
        "paper",
    );
    let s = read_json(&out.join("summary.json"));
    let c = &s["config"];
    for (k, v) in [
        ("a", 30.0),
        ("b", 5.0),
        ("mu", 1.0),
        ("noise", 1e-2),
        ("pole", 60.0),
    ] {
        assert_eq!(c[k].as_f64(), Some(v), "{k}");
    }
    assert_eq!(c["seed"], 3);
    assert_eq!(s["rate"], 2000.0);
    assert_eq!(c["step"], 5e-4);
    assert_eq!(s["paper_configuration"], false);
    let note = "not evaluated (thresholds set for the paper's motor)";
    assert_eq!(s["claims_status"], note);
    for claim in s["claims"].as_array().unwrap() {
        assert_eq!(claim["status"], "not_evaluated", "{claim}");
        assert!(claim["checks"][0]["value"].is_number(), "{claim}");
    }
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        html.contains(note) && !html.contains("FAIL"),
        "report marks the claims"
    );
    let bad = run(&["paper", "--out", out.to_str().unwrap(), "--rate", "10"]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--rate"));
}

/// Headless Chromium's command (Debian's package `chromium`), or None when it is missing: then
/// the browser test skips with a message, except in CI (`CI=true`), where it fails.
fn chromium() -> Option<(Vec<String>, tempfile::TempDir)> {
    let found = Command::new("chromium")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !found {
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "chromium is missing: CI must install it (apt-get install -y chromium)"
        );
        eprintln!(
            "skipping the browser test: chromium is not installed (apt-get install -y chromium)"
        );
        return None;
    }
    let profile = tempfile::tempdir().unwrap();
    let args = [
        "chromium",
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
    ]
    .iter()
    .map(|s| s.to_string())
    .chain([format!("--user-data-dir={}", profile.path().display())])
    .collect();
    Some((args, profile))
}

/// Run chromium with `args`, at most 120 s; its stdout.
fn run_chromium(base: &[String], args: &[String]) -> String {
    let mut child = Command::new(&base[0])
        .args(&base[1..])
        .args(args)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let mut stdout = child.stdout.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut stdout, &mut s).unwrap();
        s
    });
    let start = std::time::Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed().as_secs() > 120 {
            child.kill().unwrap();
            panic!("chromium did not finish in 120 s");
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    reader.join().unwrap()
}

/// The page with a script that writes each figure's drawn size and caption into the DOM.
const PROBE: &str = "<script>(function(){var out=[].map.call(document.querySelectorAll('figure'),function(f){var g=f.querySelector('svg,img');var r=g?g.getBoundingClientRect():{width:0,height:0};var c=f.querySelector('figcaption');return{id:f.id,label:f.getAttribute('data-label'),w:r.width,h:r.height,fh:f.getBoundingClientRect().height,caption:c?c.textContent:''};});var p=document.createElement('pre');p.id='probe';p.textContent=JSON.stringify(out);document.body.appendChild(p);})();</script>";

fn probe(base: &[String], page: &std::path::Path, width: u32) -> Vec<serde_json::Value> {
    let dom = run_chromium(
        base,
        &[
            format!("--window-size={width},1200"),
            "--dump-dom".into(),
            format!("file://{}", page.display()),
        ],
    );
    let start = dom.find("<pre id=\"probe\">").expect("the probe ran") + 16;
    let end = start + dom[start..].find("</pre>").unwrap();
    let json = dom[start..end]
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&amp;", "&");
    serde_json::from_str::<serde_json::Value>(&json)
        .unwrap()
        .as_array()
        .unwrap()
        .clone()
}

#[test]
fn report_renders_in_chromium_with_every_figure_captioned() {
    // The browser's profile lives as long as the test.
    let Some((base, _profile)) = chromium() else {
        return;
    };
    let (dir, out, _) = run_out(&["paper"], "paper");
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    for words in [
        "Why it fails",
        "h/2 θ''",
        "Choices the paper left open",
        "Beyond the paper",
        "@media print",
        "break-inside:avoid",
    ] {
        assert!(html.contains(words), "{words}");
    }
    assert!(!html.to_lowercase().contains("issue"), "internal wording");
    // On screen, and with the print styles applied at the width of an A4 page's text (182 mm).
    let screen = dir.path().join("screen.html");
    std::fs::write(&screen, html.replace("</body>", &format!("{PROBE}</body>"))).unwrap();
    let print = dir.path().join("print.html");
    let as_print = html
        .replace("@media print{", "@media all{")
        .replace("</body>", &format!("{PROBE}</body>"));
    std::fs::write(&print, as_print).unwrap();
    let paper = [
        "2", "3", "4", "5", "6", "7", "8", "9", "10", "11", "12", "13", "14",
    ];
    let want: Vec<String> = paper
        .iter()
        .chain(&["B1", "B2"])
        .map(|n| format!("Fig. {n}"))
        .collect();
    for (page, width, max_h) in [(&screen, 1200, f64::INFINITY), (&print, 688, 1017.0)] {
        let figs = probe(&base, page, width);
        let labels: Vec<&str> = figs.iter().map(|f| f["label"].as_str().unwrap()).collect();
        assert_eq!(
            labels, want,
            "the paper's figures in its order, then beyond it"
        );
        for f in &figs {
            let (w, h) = (f["w"].as_f64().unwrap(), f["h"].as_f64().unwrap());
            assert!(w > 300.0 && h > 150.0, "{} is drawn: {w} x {h}", f["id"]);
            let fh = f["fh"].as_f64().unwrap();
            assert!(
                fh <= max_h,
                "{} and its caption fit an A4 page: {fh} px high",
                f["id"]
            );
            let caption = f["caption"].as_str().unwrap();
            let label = f["label"].as_str().unwrap();
            assert!(
                caption.starts_with(&format!("{label}. ")) && caption.len() > 80,
                "{caption}"
            );
            if !["B", " 5", " 8"].iter().any(|d| label.contains(d)) {
                assert!(caption.contains("Supports claim"), "{caption}");
            }
        }
    }
    let pdf = dir.path().join("report.pdf");
    run_chromium(
        &base,
        &[
            "--no-pdf-header-footer".into(),
            format!("--print-to-pdf={}", pdf.display()),
            format!("file://{}", out.join("report.html").display()),
        ],
    );
    let bytes = std::fs::read(&pdf).unwrap();
    let pages = bytes.windows(10).filter(|w| w == b"/Type /Pag").count();
    assert!(pages >= 8, "the report prints on A4 pages: {pages}");
}
