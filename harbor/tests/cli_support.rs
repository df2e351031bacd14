//! Helpers of the `harbor` command-line tests (`mod cli_support;` in each), and a test binary
//! of its own without tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The `harbor` binary with `args`, progress lines off.
pub fn harbor(args: &[&str]) -> Output {
    command(args).output().expect("the harbor binary runs")
}

/// The command, not yet run: progress off unless the test turns it on.
pub fn command(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_harbor"));
    c.args(args).env("HARBOR_PROGRESS_AFTER", "1000000");
    c
}

/// A fresh directory for `name` under the system's temporary directory.
pub fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("harbor-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

pub fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

pub fn stdout(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Asserts success and returns standard output.
pub fn ok(out: &Output) -> String {
    assert!(out.status.success(), "{:?}: {}", out.status, stderr(out));
    stdout(out)
}

/// Asserts the exit status 1 with a one-line `error: ...` and returns that line.
pub fn error_line(out: &Output) -> String {
    let err = stderr(out);
    assert_eq!(out.status.code(), Some(1), "status {:?}: {err}", out.status);
    assert!(!err.contains("panicked"), "{err}");
    assert!(err.starts_with("error: ") && err.ends_with('\n'), "{err:?}");
    assert_eq!(err.lines().count(), 1, "not one line: {err:?}");
    err.trim_end().to_string()
}

/// A small WAMIT `.4` file of a made-up vessel in `dir`: twelve periods, five headings,
/// six motions of moderate size. With it, a run takes milliseconds instead of the built-in
/// vessel's seconds of panel method.
pub fn fake_rao(dir: &Path) -> PathBuf {
    let mut text = String::new();
    for per in [
        3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 12.0, 15.0, 20.0, 30.0f64,
    ] {
        let w = 2.0 * std::f64::consts::PI / per;
        let k = w * w / 9.81;
        for beta in [0.0, 45.0, 90.0, 135.0, 180.0f64] {
            let (s, c) = beta.to_radians().sin_cos();
            let heave = 1.0 / (1.0 + (w / 0.6).powi(4));
            let modes = [
                0.5 * c.abs() * heave,
                0.5 * s.abs() * heave,
                heave,
                0.3 * k * s.abs() * heave,
                0.3 * k * c.abs() * heave,
                0.0,
            ];
            for (i, v) in modes.iter().enumerate() {
                text.push_str(&format!(
                    "{per:.6e} {beta:.6e} {} {v:.6e} 0.0 {v:.6e} 0.0\n",
                    i + 1
                ));
            }
        }
    }
    let p = dir.join("fake.4");
    std::fs::write(&p, text).unwrap();
    p
}

/// The column `name` of a CSV text, as the strings written.
pub fn csv_column(csv: &str, name: &str) -> Vec<String> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let j = header
        .iter()
        .position(|h| *h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"));
    lines
        .map(|l| l.split(',').nth(j).unwrap().to_string())
        .collect()
}

pub fn json_file(path: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    serde_json::from_str(&text).unwrap()
}

pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}
