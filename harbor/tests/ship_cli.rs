//! `harbor ship-stats`: JSON output and clear errors.

use std::process::Command;

fn harbor(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_harbor"))
        .args(args)
        .output()
        .expect("runs")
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
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("Hs"), "{err}");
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
    assert!(!out.status.success() && String::from_utf8_lossy(&out.stderr).contains("heading"));
}
