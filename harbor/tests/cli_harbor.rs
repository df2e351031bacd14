//! The `harbor` command end to end, with short runs.

mod cli_support;
use cli_support::*;
use std::path::PathBuf;

#[test]
fn simulate_writes_reproducible_outputs() {
    let (a, b) = (tmp("sim-a"), tmp("sim-b"));
    for d in [&a, &b] {
        let out = harbor(&[
            "simulate",
            "--heading",
            "45",
            "--duration",
            "5",
            "--seed",
            "3",
            "--out",
            d.to_str().unwrap(),
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(String::from_utf8_lossy(&out.stdout).contains("delta"));
    }
    for f in [
        "timeseries.csv",
        "summary.json",
        "ship_motion.svg",
        "trolley_sway.png",
    ] {
        let x = std::fs::read(a.join(f)).unwrap();
        assert_eq!(
            x,
            std::fs::read(b.join(f)).unwrap(),
            "{f} differs between runs"
        );
    }
    let csv = std::fs::read_to_string(a.join("timeseries.csv")).unwrap();
    assert!(
        csv.starts_with("t_s,z_m,phi_rad,psi_rad,x_s_m,y_s_m,chi_rad,y_m,theta_rad,delta_rad,"),
        "{}",
        csv.lines().next().unwrap_or_default()
    );
    assert_eq!(csv.lines().count(), 1 + 51);
    // Times are exact multiples of the output interval, printed to its decimals.
    let times: Vec<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(&times[..4], ["0.0", "0.1", "0.2", "0.3"]);
    for (k, t) in times.iter().enumerate() {
        assert_eq!(*t, format!("{:.1}", k as f64 / 10.0), "row {k}");
    }
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}

#[test]
fn bad_configs_are_named_errors() {
    let d = tmp("bad");
    std::fs::create_dir_all(&d).unwrap();
    let cfg = d.join("bad.toml");
    std::fs::write(&cfg, "[sea]\nhs = 0.9\nheadng = 90\n").unwrap();
    let out = harbor(&[
        "simulate",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        d.to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("headng") && err.contains("bad.toml"), "{err}");
    std::fs::write(&cfg, "[crane]\nl = -8\n").unwrap();
    let out = harbor(&[
        "simulate",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        d.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("crane.l"), "{err}");
    let out = harbor(&["simulate", "--hs", "-1", "--out", d.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("--hs"), "{err}");
    let out = harbor(&[
        "simulate",
        "--rao",
        "missing.4",
        "--duration",
        "1",
        "--out",
        d.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("missing.4"), "{err}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn paper_writes_figures_table_and_index() {
    let d = tmp("paper");
    let out = harbor(&[
        "paper",
        "--duration",
        "10",
        "--seeds",
        "2",
        "--components",
        "30",
        "--out",
        d.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("(iii) conclusion") && stdout.contains("of 2"),
        "{stdout}"
    );
    for n in 5..=10 {
        let found = std::fs::read_dir(&d)
            .unwrap()
            .filter_map(Result::ok)
            .any(|e| {
                e.file_name()
                    .to_string_lossy()
                    .starts_with(&format!("fig{n}_"))
            });
        assert!(found, "fig{n} missing");
    }
    let html = std::fs::read_to_string(d.join("index.html")).unwrap();
    assert!(html.contains("fig5_ship_beam.png") && html.contains("<table>"));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn sweep_and_measured_run() {
    let d = tmp("sweep");
    let out = harbor(&[
        "sweep",
        "--duration",
        "4",
        "--seeds",
        "1",
        "--step-deg",
        "90",
        "--components",
        "20",
        "--out",
        d.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json = std::fs::read_to_string(d.join("sweep.json")).unwrap();
    assert!(json.contains("recommended_heading_deg"));
    assert!(d.join("sweep_polar.png").exists());
    let out = harbor(&["sweep", "--step-deg", "7", "--out", d.to_str().unwrap()]);
    assert!(!out.status.success());
    let motion = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data/measured_motion.csv");
    let out = harbor(&[
        "measured",
        "--motion",
        motion.to_str().unwrap(),
        "--out",
        d.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(d.join("sway.csv").exists());
    let _ = std::fs::remove_dir_all(&d);
}

/// The heading column of sweep.csv and the headings of sweep.json are the decimals meant:
/// 187.2, not 13 * 14.4 = 187.20000000000002.
#[test]
fn sweep_headings_are_exact() {
    let d = tmp("sweep-exact");
    let rao = fake_rao(&d);
    ok(&harbor(&[
        "sweep",
        "--rao",
        s(&rao),
        "--step-deg",
        "14.4",
        "--seeds",
        "1",
        "--duration",
        "1",
        "--components",
        "10",
        "--out",
        s(&d),
    ]));
    let csv = std::fs::read_to_string(d.join("sweep.csv")).unwrap();
    let h = csv_column(&csv, "heading_deg");
    assert_eq!(h.len(), 25);
    for (k, v) in h.iter().enumerate() {
        assert_eq!(*v, format!("{:.1}", k as f64 * 144.0 / 10.0), "row {k}");
    }
    assert_eq!(h[13], "187.2");
    // Tiny values in exponent form, every digit kept.
    for v in csv_column(&csv, "rms_roll_deg") {
        assert!(v.len() < 26 && v.parse::<f64>().is_ok(), "{v}");
    }
    let j = json_file(&d.join("sweep.json"));
    assert_eq!(j["headings"][13]["heading_deg"], 187.2);
    assert_eq!(j["harbor_version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(j["step_deg"], 14.4);
    let best = j["recommended_heading_deg"].as_f64().unwrap();
    let total = |i: usize| j["headings"][i]["rms_total_sway_deg"].as_f64().unwrap();
    let i_best = (0..25)
        .find(|&i| j["headings"][i]["heading_deg"] == best)
        .unwrap();
    assert!((0..25).all(|i| total(i) >= total(i_best)));
    let svg = std::fs::read_to_string(d.join("sweep_polar.svg")).unwrap();
    assert!(
        svg.contains(&format!("recommended {best}")),
        "the mark is missing"
    );
    assert!(svg.contains("RMS longitudinal sway theta") && svg.contains("RMS lateral sway delta"));
    let _ = std::fs::remove_dir_all(&d);
}

/// sway.csv of `measured` prints the sample times as sampled (0.35, not
/// 0.35000000000000003).
#[test]
fn measured_times_are_exact() {
    let d = tmp("measured-exact");
    let motion = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data/measured_motion.csv");
    ok(&harbor(&[
        "measured",
        "--motion",
        s(&motion),
        "--out",
        s(&d),
    ]));
    let csv = std::fs::read_to_string(d.join("sway.csv")).unwrap();
    let t = csv_column(&csv, "t_s");
    assert_eq!(t.len(), 6001);
    for (k, v) in t.iter().enumerate() {
        assert_eq!(*v, format!("{:.2}", k as f64 / 100.0), "row {k}");
    }
    let j = json_file(&d.join("summary.json"));
    assert_eq!(j["harbor_version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(j["parameters"]["l"]["value"], 8.0);
    let _ = std::fs::remove_dir_all(&d);
}

/// Progress on standard error, when it is not a terminal: plain lines once the run has taken
/// HARBOR_PROGRESS_AFTER seconds (2 by default), and a last line; nothing for a short run.
#[test]
fn long_runs_show_progress_lines() {
    let d = tmp("progress");
    let rao = fake_rao(&d);
    let runs: [(&str, Vec<&str>, &str); 3] = [
        ("simulate", vec!["--duration", "20"], " %, "),
        (
            "paper",
            vec!["--duration", "5", "--seeds", "1"],
            "of 3 runs",
        ),
        (
            "sweep",
            vec!["--duration", "2", "--seeds", "2", "--step-deg", "90"],
            "of 8 runs",
        ),
    ];
    for (sub, extra, counted) in runs {
        let out_dir = d.join(sub);
        let mut args = vec![
            sub,
            "--rao",
            s(&rao),
            "--components",
            "10",
            "--out",
            s(&out_dir),
        ];
        args.extend(extra);
        let out = command(&args)
            .env("HARBOR_PROGRESS_AFTER", "0")
            .output()
            .unwrap();
        ok(&out);
        let err = stderr(&out);
        let lines: Vec<&str> = err.lines().collect();
        assert!(lines.len() >= 2, "{sub}: {err}");
        assert!(
            lines.iter().all(|l| l.starts_with(&format!("{sub}: "))),
            "{err}"
        );
        assert!(
            err.contains(counted) && err.contains(" elapsed"),
            "{sub}: {err}"
        );
        assert!(
            lines[lines.len() - 1].starts_with(&format!("{sub}: done in ")),
            "{err}"
        );
        // The default delay: a run this short shows nothing.
        let out = command(&args)
            .env_remove("HARBOR_PROGRESS_AFTER")
            .output()
            .unwrap();
        ok(&out);
        assert_eq!(stderr(&out), "", "{sub}");
        // A setting that is not a number of seconds is an error, not a silent default.
        let out = command(&args)
            .env("HARBOR_PROGRESS_AFTER", "soon")
            .output()
            .unwrap();
        assert_eq!(
            error_line(&out),
            "error: HARBOR_PROGRESS_AFTER = \"soon\": expected seconds, e.g. 0 or 2"
        );
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// A channel that is zero (here pitch in a beam sea, 1e-19 rad from rounding) or constant
/// (the held trolley) is drawn on a readable axis with a note; before, every tick read "0".
#[test]
fn flat_channels_are_drawn_with_a_note() {
    let d = tmp("flat");
    let rao = fake_rao(&d);
    ok(&harbor(&[
        "simulate",
        "--rao",
        s(&rao),
        "--heading",
        "90",
        "--trolley",
        "held",
        "--set",
        "trolley.y0=2",
        "--duration",
        "5",
        "--components",
        "10",
        "--out",
        s(&d),
    ]));
    let ship = std::fs::read_to_string(d.join("ship_motion.svg")).unwrap();
    assert!(
        ship.contains("zero to rounding") || ship.contains("identically zero"),
        "no note on the pitch panel"
    );
    let sway = std::fs::read_to_string(d.join("trolley_sway.svg")).unwrap();
    assert!(sway.contains("constant: 2"), "no note on the held trolley");
    // The axis of the zero panel runs from -1 to 1 in steps that differ.
    let label = |t: &str| ship.lines().any(|l| l.trim() == t);
    assert!(label("-0.6") && label("0.6"), "tick labels");
    let _ = std::fs::remove_dir_all(&d);
}
