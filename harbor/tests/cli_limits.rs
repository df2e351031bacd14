//! The limits of `harbor/src/limits.rs` on every numeric flag of every subcommand, with the
//! same message wherever a value is given; errors that name the file, flag or `--set`
//! argument the value came from; the scenario keys settable from the command line.

mod cli_support;
use cli_support::*;

const SHIP: [&str; 5] = ["ship-stats", "--tp", "7.5", "--heading", "90"];

/// Before: `ship-stats --hs 100` printed sigmas for a 100 m sea, `--hs 1e308` sigmas of
/// null, `--heading 400` had its own message; `simulate` prefixed "scenario: sea.hs (--hs)".
#[test]
fn ship_stats_and_simulate_refuse_alike() {
    for (flag, value, message) in [
        (
            "--hs",
            "100",
            "error: --hs = 100: the significant wave height (m) must be above 0 to 30",
        ),
        (
            "--hs",
            "1e308",
            "error: --hs = 1e308: the significant wave height (m) must be above 0 to 30",
        ),
        (
            "--hs",
            "nan",
            "error: --hs = NaN: the significant wave height (m) must be above 0 to 30",
        ),
        (
            "--heading",
            "400",
            "error: --heading = 400: the wave heading (deg) must be from -360 to 360",
        ),
        (
            "--tp",
            "0.5",
            "error: --tp = 0.5: the modal wave period Tp (s) must be from 1 to 50",
        ),
    ] {
        let mut ship = vec!["ship-stats", "--hs", "1", "--tp", "7.5", "--heading", "90"];
        let at = ship.iter().position(|a| *a == flag).unwrap();
        ship[at + 1] = value;
        let a = error_line(&harbor(&ship));
        let b = error_line(&harbor(&["simulate", flag, value, "--out", "unused"]));
        assert_eq!(a, message);
        assert_eq!(b, message);
        if flag != "--heading" {
            for sub in ["paper", "sweep"] {
                let c = error_line(&harbor(&[sub, flag, value, "--out", "unused"]));
                assert_eq!(c, message, "{sub}");
            }
        }
    }
    let a = error_line(&harbor(&[
        "ship-stats",
        "--hs",
        "1",
        "--t1",
        "99",
        "--heading",
        "0",
    ]));
    let b = error_line(&harbor(&["simulate", "--t1", "99", "--out", "unused"]));
    assert_eq!(a, b);
    assert_eq!(
        a,
        "error: --t1 = 99: the mean wave period T1 (s) must be from 1 to 40"
    );
}

/// Every numeric flag of every subcommand is checked against its limit before anything is
/// computed, and the error names the flag and shows the value readably.
#[test]
fn every_numeric_flag_is_checked() {
    let huge = "1152921504606846976"; // 2^60: beyond what JSON readers keep exactly
    let motion = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/measured_motion.csv");
    let motion = s(&motion);
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["simulate", "--hs", "-1"], "--hs"),
        (vec!["simulate", "--t1", "0.5"], "--t1"),
        (vec!["simulate", "--tp", "60"], "--tp"),
        (vec!["simulate", "--components", "0"], "--components"),
        (vec!["simulate", "--components", "1000000"], "--components"),
        (vec!["simulate", "--duration", "0"], "--duration"),
        (vec!["simulate", "--duration", "1e6"], "--duration"),
        (vec!["simulate", "--duration", "inf"], "--duration"),
        (vec!["simulate", "--step", "0"], "--step"),
        (vec!["simulate", "--step", "2"], "--step"),
        (vec!["simulate", "--damping", "-0.1"], "--damping"),
        (vec!["simulate", "--damping", "3"], "--damping"),
        (vec!["simulate", "--heading", "-400"], "--heading"),
        (vec!["simulate", "--seed", huge], "--seed"),
        (vec!["paper", "--seeds", "0"], "--seeds"),
        (vec!["paper", "--seeds", "1001"], "--seeds"),
        (vec!["paper", "--duration", "-5"], "--duration"),
        (vec!["paper", "--step", "1e-9"], "--step"),
        (vec!["sweep", "--step-deg", "0"], "--step-deg"),
        (vec!["sweep", "--step-deg", "-5"], "--step-deg"),
        (vec!["sweep", "--step-deg", "400"], "--step-deg"),
        (vec!["sweep", "--seeds", "0"], "--seeds"),
        (vec!["sweep", "--components", "0"], "--components"),
        (
            vec![
                "ship-stats",
                "--hs",
                "1",
                "--tp",
                "7",
                "--heading",
                "0",
                "--time-domain",
                "0",
            ],
            "--time-domain",
        ),
        (
            vec![
                "ship-stats",
                "--hs",
                "1",
                "--tp",
                "7",
                "--heading",
                "0",
                "--time-domain",
                "1e8",
            ],
            "--time-domain",
        ),
        (
            vec![
                "ship-stats",
                "--hs",
                "1",
                "--tp",
                "7",
                "--heading",
                "0",
                "--time-domain",
                "600",
                "--dt",
                "0",
            ],
            "--dt",
        ),
        (
            vec![
                "ship-stats",
                "--hs",
                "1",
                "--tp",
                "7",
                "--heading",
                "0",
                "--time-domain",
                "600",
                "--dt",
                "-1",
            ],
            "--dt",
        ),
        (
            vec![
                "ship-stats",
                "--hs",
                "1",
                "--tp",
                "7",
                "--heading",
                "0",
                "--time-domain",
                "600",
                "--components",
                "0",
            ],
            "--components",
        ),
        (
            vec![
                "ship-stats",
                "--hs",
                "1",
                "--tp",
                "7",
                "--heading",
                "0",
                "--time-domain",
                "600",
                "--seed",
                huge,
            ],
            "--seed",
        ),
        (
            vec!["measured", "--motion", motion, "--order", "1"],
            "--order",
        ),
        (
            vec!["measured", "--motion", motion, "--order", "7"],
            "--order",
        ),
        (
            vec!["measured", "--motion", motion, "--half-window", "0"],
            "--half-window",
        ),
    ];
    for (mut args, flag) in cases {
        if matches!(args[0], "simulate" | "paper" | "sweep") {
            args.extend(["--out", "unused"]);
        }
        let out = harbor(&args);
        let line = error_line(&out);
        assert!(
            line.starts_with(&format!("error: {flag} = ")) && line.contains(" must be "),
            "{args:?}: {line}"
        );
        // Readable: no number of more than 20 digits.
        let digits = line
            .split(|c: char| !c.is_ascii_digit())
            .map(str::len)
            .max()
            .unwrap_or(0);
        assert!(digits <= 20 && line.len() < 160, "{line}");
        assert!(out.stdout.is_empty(), "{args:?}");
    }
    // Range and shape: the increment must divide 360; the time domain is bounded in samples.
    let line = error_line(&harbor(&["sweep", "--step-deg", "7", "--out", "unused"]));
    assert!(line.contains("--step-deg = 7: must divide 360"), "{line}");
    let line = error_line(&harbor(
        &[
            &SHIP[..],
            &["--hs", "1", "--time-domain", "1e7", "--dt", "0.01"],
        ]
        .concat(),
    ));
    assert!(line.contains("samples, beyond the limit"), "{line}");
    let line = error_line(&harbor(
        &[
            &SHIP[..],
            &["--hs", "1", "--time-domain", "10", "--dt", "20"],
        ]
        .concat(),
    ));
    assert!(
        line.contains("--dt = 20: must be shorter than --time-domain = 10"),
        "{line}"
    );
}

/// Before: "vessel.rao: dir/missing.4: cannot read the file", without the scenario file
/// that named it.
#[test]
fn a_missing_rao_names_the_scenario_file_and_the_resolved_path() {
    let root = tmp("missing-rao");
    std::fs::create_dir_all(root.join("dir")).unwrap();
    std::fs::write(root.join("dir/x.toml"), "[vessel]\nrao = \"missing.4\"\n").unwrap();
    for sub in ["simulate", "paper", "sweep"] {
        let out = command(&[sub, "--config", "dir/x.toml", "--out", "o"])
            .current_dir(&root)
            .output()
            .unwrap();
        let line = error_line(&out);
        let file = std::path::Path::new("dir").join("x.toml");
        let rao = std::path::Path::new("dir").join("missing.4");
        assert!(
            line.starts_with(&format!(
                "error: {}: vessel.rao: {}: ",
                file.display(),
                rao.display()
            )) && line.contains("cannot read"),
            "{sub}: {line}"
        );
    }
    // Given as a flag, the flag is named and the path is the one given.
    let out = command(&["simulate", "--rao", "missing.4", "--out", "o"])
        .current_dir(&root)
        .output()
        .unwrap();
    let line = error_line(&out);
    assert!(
        line.starts_with("error: --rao: missing.4: cannot read"),
        "{line}"
    );
    let _ = std::fs::remove_dir_all(&root);
}

/// `--model`, `--trolley`, `--method`, `--step`, `--damping` set their keys: the summary
/// records them, with the model's actual parameter values and the program's version.
#[test]
fn the_common_flags_set_the_scenario_and_the_summary_records_it() {
    let dir = tmp("flags");
    let rao = fake_rao(&dir);
    let out = dir.join("dopri");
    ok(&harbor(&[
        "simulate",
        "--rao",
        s(&rao),
        "--model",
        "crane6",
        "--damping",
        "0.1",
        "--method",
        "dopri5",
        "--trolley",
        "held",
        "--duration",
        "3",
        "--components",
        "10",
        "--out",
        s(&out),
    ]));
    let j = json_file(&out.join("summary.json"));
    assert_eq!(j["harbor_version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(j["model"], "crane6");
    assert_eq!(j["method"], "dopri5");
    assert_eq!(j["rtol"], 1e-8);
    assert_eq!(j["atol"], 1e-10);
    assert_eq!(j["max_step_s"], 0.1);
    assert!(j.get("step_s").is_none(), "no rk4 step for dopri5: {j}");
    assert_eq!(j["damping_ratio"], 0.1);
    assert_eq!(j["trolley"]["mode"], "held");
    // b = 2 zeta m_p l^2 sqrt(g / l) with Table 1's m_p = 20000 kg, l = 8 m.
    let b = 2.0 * 0.1 * 20000.0 * 64.0 * (9.81f64 / 8.0).sqrt();
    let got = j["parameters"]["b"]["value"].as_f64().unwrap();
    assert!((got / b - 1.0).abs() < 1e-12, "{got} vs {b}");
    assert_eq!(j["parameters"]["b"]["unit"], "N m s");
    assert_eq!(j["parameters"]["m_p"]["value"], 20000.0);
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let y = csv_column(&csv, "y_m");
    assert!(
        y.iter().all(|v| v.parse::<f64>().unwrap() == 0.0),
        "held trolley moved"
    );

    let out = dir.join("rk4");
    ok(&harbor(&[
        "simulate",
        "--rao",
        s(&rao),
        "--method",
        "rk4",
        "--step",
        "0.02",
        "--trolley",
        "pd",
        "--duration",
        "2",
        "--components",
        "10",
        "--out",
        s(&out),
    ]));
    let j = json_file(&out.join("summary.json"));
    assert_eq!(j["method"], "rk4");
    assert_eq!(j["step_s"], 0.02);
    assert_eq!(j["steps"], 100);
    assert_eq!(j["model"], "crane");
    assert_eq!(j["trolley"]["mode"], "pd");
    assert_eq!(j["trolley"]["kp_n_per_m"], 26000.0);
    assert_eq!(j["parameters"]["l"]["value"], 8.0);
    assert!(j.get("rtol").is_none(), "{j}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Errors found once the scenario is put together name the flag, the `--set` argument or
/// the file that gave the key.
#[test]
fn errors_name_where_the_value_came_from() {
    let line = error_line(&harbor(&["simulate", "--damping", "0.1", "--out", "o"]));
    assert_eq!(
        line,
        "error: crane.damping (--damping) = 0.1: model `crane` has no sway damping b (crane6 has)"
    );
    let line = error_line(&harbor(&[
        "simulate",
        "--model",
        "crane_held",
        "--trolley",
        "free",
        "--out",
        "o",
    ]));
    assert!(
        line.starts_with("error: trolley.mode (--trolley) = \"free\""),
        "{line}"
    );
    let line = error_line(&harbor(&["simulate", "--model", "crane7", "--out", "o"]));
    assert!(
        line.contains("crane.model (--model) = \"crane7\""),
        "{line}"
    );
    let dir = tmp("where");
    let cfg = dir.join("x.toml");
    std::fs::write(&cfg, "[crane]\ndamping = 0.1\n").unwrap();
    let line = error_line(&harbor(&["simulate", "--config", s(&cfg), "--out", "o"]));
    assert!(
        line.starts_with(&format!(
            "error: {}: crane.damping = 0.1: model `crane`",
            cfg.display()
        )),
        "{line}"
    );
    std::fs::write(&cfg, "[simulation]\nduration = 5.0\n").unwrap();
    let line = error_line(&harbor(&[
        "simulate",
        "--config",
        s(&cfg),
        "--set",
        "output.interval=0.7",
        "--out",
        "o",
    ]));
    assert!(
        line.contains("output.interval (--set output.interval=0.7) = 0.7: must divide"),
        "{line}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--set TABLE.KEY=VALUE` reaches every key of the scenario (here the rope, the hoisting
/// and the initial sway, which have no flags of their own), checked like the file.
#[test]
fn set_reaches_every_key() {
    let dir = tmp("set");
    let rao = fake_rao(&dir);
    let out = dir.join("hoist");
    ok(&harbor(&[
        "simulate",
        "--rao",
        s(&rao),
        "--model",
        "crane6",
        "--set",
        "crane.l=6",
        "--set",
        "hoist.profile=move",
        "--set",
        "hoist.to=5",
        "--set",
        "hoist.start=0.5",
        "--set",
        "initial.theta=2",
        "--set",
        "output.interval=0.05",
        "--duration",
        "6",
        "--components",
        "10",
        "--out",
        s(&out),
    ]));
    let j = json_file(&out.join("summary.json"));
    assert_eq!(j["hoist"]["profile"], "move");
    assert_eq!(j["hoist"]["from_m"], 6.0);
    assert_eq!(j["hoist"]["to_m"], 5.0);
    assert_eq!(j["initial"]["theta_deg"], 2.0);
    assert_eq!(j["output_interval_s"], 0.05);
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let l = csv_column(&csv, "l_m");
    assert_eq!(l.len(), 121);
    assert_eq!(l[0].parse::<f64>().unwrap(), 6.0);
    assert!(l[120].parse::<f64>().unwrap() < 5.5, "{}", l[120]);
    let theta0: f64 = csv_column(&csv, "theta_rad")[0].parse().unwrap();
    assert!((theta0 - 2f64.to_radians()).abs() < 1e-15);
    assert_eq!(csv_column(&csv, "t_s")[3], "0.15");

    for (arg, expected) in [
        ("crane.ll=3", "error: --set crane.ll=3: unknown field `ll`"),
        ("seas.hs=1", "error: --set seas.hs=1: unknown field `seas`"),
        (
            "crane.l=-8",
            "crane.l (--set crane.l=-8) = -8: the rope length (m) must be",
        ),
        (
            "sea.hs=big",
            "error: --set sea.hs=big: invalid type: string \"big\"",
        ),
        ("crane.l", "error: --set crane.l: expected TABLE.KEY=VALUE"),
        ("l=3", "error: --set l=3: \"l\" is not TABLE.KEY"),
        (
            "vessel.rao=a.4",
            "error: --set vessel.rao=a.4: give the vessel with --rao",
        ),
    ] {
        let line = error_line(&harbor(&["simulate", "--set", arg, "--out", "o"]));
        assert!(line.contains(expected), "{arg}: {line}");
    }
    let line = error_line(&harbor(&[
        "simulate", "--set", "sea.hs=2", "--hs", "1", "--out", "o",
    ]));
    assert_eq!(
        line,
        "error: --set sea.hs=2 and --hs both set sea.hs; give one"
    );
    let line = error_line(&harbor(&[
        "simulate", "--set", "sea.tp=7", "--t1", "5", "--out", "o",
    ]));
    assert!(line.contains("both set sea.tp"), "{line}");
    let _ = std::fs::remove_dir_all(&dir);
}
