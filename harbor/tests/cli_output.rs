//! No silent failure at the end of the pipe: a full or closed standard output ends `harbor`
//! with a one-line error (or, for a pipe closed by its reader, quietly with status 141),
//! never a panic, and the result files are written first.

mod cli_support;
use cli_support::*;
use std::process::Stdio;

/// Every subcommand, its help and the version, as run in these tests (short runs on a small
/// made-up vessel), with the file each writes, if any.
fn commands(dir: &std::path::Path) -> Vec<(Vec<String>, Option<std::path::PathBuf>)> {
    let rao = fake_rao(dir);
    let rao = s(&rao).to_string();
    let motion = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/measured_motion.csv");
    let out = |n: &str| dir.join(n);
    let v = |a: &[&str]| a.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    vec![
        (
            v(&[
                "ship-stats",
                "--rao",
                &rao,
                "--hs",
                "1",
                "--tp",
                "7",
                "--heading",
                "45",
            ]),
            None,
        ),
        (
            v(&[
                "simulate",
                "--rao",
                &rao,
                "--duration",
                "2",
                "--components",
                "10",
                "--out",
                s(&out("sim")),
            ]),
            Some(out("sim").join("summary.json")),
        ),
        (
            v(&[
                "paper",
                "--rao",
                &rao,
                "--duration",
                "2",
                "--seeds",
                "1",
                "--components",
                "10",
                "--out",
                s(&out("paper")),
            ]),
            Some(out("paper").join("paper.json")),
        ),
        (
            v(&[
                "sweep",
                "--rao",
                &rao,
                "--duration",
                "2",
                "--seeds",
                "1",
                "--step-deg",
                "90",
                "--components",
                "10",
                "--out",
                s(&out("sweep")),
            ]),
            Some(out("sweep").join("sweep.json")),
        ),
        (
            v(&[
                "measured",
                "--motion",
                s(&motion),
                "--out",
                s(&out("measured")),
            ]),
            Some(out("measured").join("summary.json")),
        ),
        (
            v(&[
                "response",
                "--rao",
                &rao,
                "--trolley",
                "held",
                "--out",
                s(&out("response")),
            ]),
            Some(out("response").join("response_raos.csv")),
        ),
        (
            v(&[
                "operability",
                "--rao",
                &rao,
                "--trolley",
                "held",
                "--heading-step",
                "90",
                "--out",
                s(&out("operability")),
            ]),
            Some(out("operability").join("operability.csv")),
        ),
        (v(&["--help"]), None),
        (v(&["--version"]), None),
        (v(&["simulate", "--help"]), None),
    ]
}

/// Before: `harbor simulate ... > /dev/full` panicked "failed printing to stdout" (status
/// 101), `--help > /dev/full` ended with status 0 and nothing written.
#[cfg(target_os = "linux")]
#[test]
fn a_full_standard_output_is_a_one_line_error() {
    let dir = tmp("full");
    for (args, file) in commands(&dir) {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .expect("/dev/full on Linux");
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = command(&a).stdout(full).output().unwrap();
        let line = error_line(&out);
        assert!(
            line.starts_with("error: cannot write to standard output: ")
                && line.contains("No space left on device"),
            "{args:?}: {line}"
        );
        if let Some(f) = file {
            assert!(f.exists(), "{args:?}: {} not written first", f.display());
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A pipe whose reader has gone (`harbor ... | head -1` after head exits): status 141, as a
/// shell reports a program that SIGPIPE ended, and no message; the files are written.
#[test]
fn a_closed_pipe_ends_quietly_with_status_141() {
    let dir = tmp("pipe");
    let rao = fake_rao(&dir);
    let out_dir = dir.join("sim");
    // Long enough (tenths of a second) that the pipe is closed before the report is written.
    let mut child = command(&[
        "simulate",
        "--rao",
        s(&rao),
        "--duration",
        "60",
        "--components",
        "10",
        "--out",
        s(&out_dir),
    ])
    .stdout(Stdio::piped())
    .stderr(Stdio::piped())
    .spawn()
    .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(141), "{}", stderr(&out));
    assert_eq!(stderr(&out), "");
    assert!(out_dir.join("summary.json").exists());
    assert!(out_dir.join("timeseries.csv").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// An error with standard error full too: status 1, no panic (status 101).
#[cfg(target_os = "linux")]
#[test]
fn a_full_standard_error_keeps_the_status() {
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let out = command(&["simulate", "--hs", "100", "--out", "unused"])
        .stderr(full)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    // A command line that cannot be parsed: clap's status 2, its message lost.
    let out = command(&["simulate", "--no-such-flag"])
        .stderr(full)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}
