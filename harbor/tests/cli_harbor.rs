//! The `harbor` command end to end, with short runs.

use std::path::PathBuf;
use std::process::Command;

fn harbor(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_harbor"))
        .args(args)
        .output()
        .expect("the harbor binary runs")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("harbor-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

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
