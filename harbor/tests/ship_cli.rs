//! `harbor ship-stats`: JSON output and clear errors.

use std::process::Command;

fn harbor(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_harbor"))
        .args(args)
        .output()
        .expect("runs")
}

const SIX: [&str; 6] = [
    "sigma_surge_m",
    "sigma_sway_m",
    "sigma_heave_m",
    "sigma_roll_deg",
    "sigma_pitch_deg",
    "sigma_yaw_deg",
];

fn wamit_dir() -> std::path::PathBuf {
    match std::env::var_os("HARBOR_WAMIT_DIR") {
        Some(d) => std::path::PathBuf::from(d),
        None => std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../../shared/data/mss-semisub"),
    }
}

fn json(out: &std::process::Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// Six sigmas, also in the time-domain block; beam sea sways and rolls but neither surges,
/// pitches nor yaws (the hull is symmetric).
#[test]
fn ship_stats_prints_the_six_sigmas() {
    let v = json(&harbor(&[
        "ship-stats",
        "--hs",
        "0.88",
        "--tp",
        "7.5",
        "--heading",
        "90",
        "--time-domain",
        "600",
    ]));
    for key in SIX {
        assert!(v[key].as_f64().is_some_and(f64::is_finite), "{key} in {v}");
        let td = v["time_domain"][key].as_f64();
        assert!(td.is_some_and(f64::is_finite), "time_domain.{key} in {v}");
    }
    let f = |k: &str| v[k].as_f64().unwrap();
    for small in ["sigma_surge_m", "sigma_pitch_deg", "sigma_yaw_deg"] {
        assert!(f("sigma_sway_m") > 1e3 * f(small), "{small}: {v}");
    }
}

/// `--wamit PREFIX` solves the RAOs from the coefficient files: its six sigmas agree with
/// those of `--rao PREFIX.4` within 1 %; `--rao` and `--wamit` together are refused, and so
/// is the `.3` force file given as RAOs.
#[test]
fn ship_stats_from_wamit_coefficients() {
    let d = wamit_dir();
    if !d.join("semisub.4").exists() {
        eprintln!("SKIPPED: {} is absent", d.join("semisub.4").display());
        return;
    }
    let prefix = d.join("semisub").display().to_string();
    let four = d.join("semisub.4").display().to_string();
    let args = ["--hs", "0.88", "--tp", "7.5", "--heading", "45"];
    let a = json(&harbor(
        &[&["ship-stats", "--rao", &four], &args[..]].concat(),
    ));
    let b = json(&harbor(
        &[&["ship-stats", "--wamit", &prefix], &args[..]].concat(),
    ));
    for key in SIX {
        let (x, y) = (a[key].as_f64().unwrap(), b[key].as_f64().unwrap());
        assert!((y / x - 1.0).abs() < 0.01, "{key}: {y} vs {x}");
    }
    assert!(
        b["vessel"].as_str().unwrap().contains("coefficients"),
        "{b}"
    );
    let out = harbor(
        &[
            &["ship-stats", "--rao", &four, "--wamit", &prefix],
            &args[..],
        ]
        .concat(),
    );
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--wamit"));
    let three = d.join("semisub.3").display().to_string();
    let out = harbor(&[&["ship-stats", "--rao", &three], &args[..]].concat());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("semisub.3:") && err.contains("excitation-force"),
        "{err}"
    );
    assert!(out.stdout.is_empty());
}

#[test]
fn ship_stats_prints_the_three_sigmas() {
    let out = harbor(&[
        "ship-stats",
        "--hs",
        "0.88",
        "--tp",
        "7.5",
        "--heading",
        "90",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in ["sigma_heave_m", "sigma_roll_deg", "sigma_pitch_deg"] {
        assert!(v[key].as_f64().is_some_and(f64::is_finite), "{key} in {v}");
    }
    // Beam sea: rolls, does not pitch.
    assert!(v["sigma_roll_deg"].as_f64().unwrap() > 1e3 * v["sigma_pitch_deg"].as_f64().unwrap());
}

#[test]
fn ship_stats_rejects_bad_input_clearly() {
    let out = harbor(&["ship-stats", "--hs", "-1", "--t1", "5.8", "--heading", "90"]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        err,
        "error: --hs = -1: the significant wave height (m) must be above 0 to 30\n"
    );
    assert!(out.stdout.is_empty());
    let out = harbor(&[
        "ship-stats",
        "--rao",
        "missing.4",
        "--hs",
        "1",
        "--t1",
        "5.8",
        "--heading",
        "0",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("missing.4"), "{err}");
    let out = harbor(&[
        "ship-stats",
        "--hs",
        "1",
        "--t1",
        "5.8",
        "--heading",
        "1000",
    ]);
    assert_eq!(
        String::from_utf8_lossy(&out.stderr),
        "error: --heading = 1000: the wave heading (deg) must be from -360 to 360\n"
    );
}
